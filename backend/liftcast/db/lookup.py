"""Look-ups of one row by id, or by a key that is a row id or a name (one path segment)."""

from __future__ import annotations

from typing import ClassVar, Protocol, TypeVar

from sqlalchemy import select
from sqlalchemy.orm import InstrumentedAttribute, Session

from liftcast.db.base import Base
from liftcast.errors import NotFound

#: Largest id treated as a row id (ids beyond any database integer are names).
MAX_ROW_ID = 2**53


class Named(Protocol):
    """A mapped class (integer primary key) with a ``name`` column."""

    name: ClassVar[InstrumentedAttribute[str]]


Row = TypeVar("Row", bound=Base)
NamedRow = TypeVar("NamedRow", bound=Named)


def is_row_id(key: str | int) -> bool:
    """True when ``key`` is a positive integer that fits every database's integer type."""
    if isinstance(key, int):
        return 0 < key <= MAX_ROW_ID
    return key.isascii() and key.isdigit() and len(key) <= 16 and 0 < int(key) <= MAX_ROW_ID


def name_taken(session: Session, model: type[Named], name: str) -> bool:
    """True when a row of ``model`` is named ``name``."""
    return session.scalars(select(model).where(model.name == name)).first() is not None


def get_by_id(session: Session, model: type[Row], row_id: int, kind: str) -> Row:
    """The row of ``model`` with primary key ``row_id``; :class:`~liftcast.errors.NotFound`
    (``kind``, ``row_id``) if there is none."""
    row = session.get(model, row_id)
    if row is None:
        raise NotFound(kind, row_id)
    return row


def get_by_id_or_name(
    session: Session, model: type[NamedRow], key: str | int, kind: str
) -> NamedRow:
    """The row of ``model`` whose id is ``key`` (when it is one) or else whose name is ``key``.

    A key that looks like an id but matches no row is looked up as a name, so rows may be
    named with digits. Raises :class:`~liftcast.errors.NotFound` (``kind``, ``key``) when
    neither matches.
    """
    row = session.get(model, int(key)) if is_row_id(key) else None
    if row is None:
        row = session.scalars(select(model).where(model.name == str(key))).first()
    if row is None:
        raise NotFound(kind, key)
    return row
