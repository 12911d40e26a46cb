"""Line-oriented reading of ASCII spectral files (SWAN, Octopus): a cursor over the
file's non-blank lines that keeps their numbers, so that every error names the line."""

from __future__ import annotations

import gzip
from pathlib import Path

from liftcast.errors import InputError


def read_text(path: Path) -> str:
    """The file's text (``.gz`` decompressed); undecodable bytes become U+FFFD."""
    try:
        if path.suffix == ".gz":
            with gzip.open(path, "rt", encoding="ascii", errors="replace") as fh:
                return fh.read()
        return path.read_text(encoding="ascii", errors="replace")
    except (OSError, EOFError) as exc:
        raise InputError("$", f"cannot read file: {exc}", source=str(path)) from None


class TokenLines:
    """Tokenised lines ``(1-based line number, tokens)`` read in order.

    ``strip`` are characters removed around a token before it is parsed as a number
    (Octopus quotes some of its numbers).
    """

    strip = ""

    def __init__(self, items: list[tuple[int, list[str]]], src: str) -> None:
        self.src = src
        self.items = items
        self.pos = 0

    def peek(self) -> list[str] | None:
        return self.items[self.pos][1] if self.pos < len(self.items) else None

    def next(self, field: str, what: str) -> tuple[int, list[str]]:
        if self.pos >= len(self.items):
            raise InputError(field, f"file ends where {what} was expected", source=self.src)
        item = self.items[self.pos]
        self.pos += 1
        return item

    def error(self, field: str, lineno: int, message: str) -> InputError:
        return InputError(field, f"line {lineno}: {message}", source=self.src)

    def number(self, tok: str, field: str, lineno: int) -> float:
        try:
            return float(tok.strip(self.strip) if self.strip else tok)
        except ValueError:
            raise self.error(field, lineno, f"not a number: {tok!r}") from None
