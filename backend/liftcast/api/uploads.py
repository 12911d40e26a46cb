"""Multipart upload helpers shared by the upload routes."""

from __future__ import annotations

import json
from typing import Any

from fastapi import UploadFile

from liftcast.errors import InputError


async def read_uploads(files: list[UploadFile], limit: int) -> list[tuple[str, bytes]]:
    """Read uploaded files, refusing a total over ``limit`` bytes (the body-size middleware
    refuses larger declared bodies before they are read)."""
    out, total = [], 0
    for f in files:
        data = await f.read(limit + 1 - total)
        total += len(data)
        if total > limit:
            raise InputError("files", f"upload over the limit of {limit} bytes")
        out.append((f.filename or "upload", data))
    return out


def parse_options(options: str) -> dict[str, Any]:
    """Reader options given as a JSON object in a form field."""
    try:
        opts = json.loads(options)
    except json.JSONDecodeError as exc:
        raise InputError("options", f"not valid JSON: {exc.msg}") from exc
    if not isinstance(opts, dict):
        raise InputError("options", "must be a JSON object")
    return opts


async def read_import_form(
    files: list[UploadFile], options: str, limit: int
) -> tuple[list[tuple[str, bytes]], dict[str, Any]]:
    """The ``(filename, bytes)`` uploads and the reader options of an import form.

    The options are parsed first, so a malformed options field is refused before any
    file is read; the files are read as :func:`read_uploads` (at most ``limit`` bytes).
    """
    opts = parse_options(options)
    return await read_uploads(files, limit), opts
