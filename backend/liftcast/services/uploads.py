"""Uploaded files for the importers: unpacked into a temporary folder and read there.

A reader is called as ``reader(folder, names, options)`` with the names of the files it
may open in ``folder``; its errors are reported with the folder cut from paths, so users
see the names of the files they uploaded.
"""

from __future__ import annotations

import tempfile
import zipfile
from collections.abc import Callable
from io import BytesIO
from pathlib import Path
from typing import Any, TypeVar

from liftcast.errors import InputError

T = TypeVar("T")

#: A format reader: ``(folder, file names in it, reader options) -> what it read``.
Reader = Callable[[Path, list[str], dict[str, Any]], T]


def unpack_uploads(uploads: list[tuple[str, bytes]], folder: Path) -> list[str]:
    """Write uploads to ``folder``; zip archives are expanded (no paths outside it)."""
    names: list[str] = []
    for filename, data in uploads:
        base = Path(filename or "upload").name
        if base.lower().endswith(".zip"):
            try:
                with zipfile.ZipFile(BytesIO(data)) as z:
                    for info in z.infolist():
                        if info.is_dir():
                            continue
                        inner = Path(info.filename).name
                        (folder / inner).write_bytes(z.read(info))
                        names.append(inner)
            except zipfile.BadZipFile as exc:
                raise InputError("file", f"{base}: not a valid zip archive") from exc
        else:
            (folder / base).write_bytes(data)
            names.append(base)
    if not names:
        raise InputError("file", "no file uploaded")
    return names


def without_folder(exc: Exception, folder: Path) -> InputError:
    """The reader's error as an InputError, with the temporary folder cut from paths so the
    user sees the names of the files they uploaded."""
    prefix = f"{folder}/"
    if isinstance(exc, InputError):
        return InputError(exc.field, exc.message.replace(prefix, ""),
                          source=exc.source.replace(prefix, "") if exc.source else None)
    field = getattr(exc, "field", None)
    return InputError(field if isinstance(field, str) else "file", str(exc).replace(prefix, ""))


def read_uploaded(
    uploads: list[tuple[str, bytes]],
    reader: Reader[T],
    options: dict[str, Any] | None,
    errors: tuple[type[Exception], ...],
) -> T:
    """Unpack ``uploads`` (``(filename, bytes)``) into a temporary folder and read them.

    ``errors`` are the exception types of the reader that mean bad input; they become
    :class:`~liftcast.errors.InputError` (see :func:`without_folder`). The folder is
    removed when the reader returns.
    """
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        files = unpack_uploads(uploads, folder)
        try:
            return reader(folder, files, dict(options or {}))
        except errors as exc:
            raise without_folder(exc, folder) from exc
