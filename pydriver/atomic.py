"""Atomic file writes, the one implementation every result, table and checkpoint uses.

A file is written to a temporary beside it, flushed, fsync'd and renamed over the target: a reader (or a
resumed sweep) sees the old file or the whole new one, never half of it, and a failure (a full disk, a kill)
leaves no temporary behind. An error names the file: the OSError of a failed write() carries no file name.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any


def write_atomic(path: str | os.PathLike[str], write: Callable[[IO[Any]], object], binary: bool = False) -> None:
    """Call write(handle) on a temporary file in path's folder, then rename it to path."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", newline="") as handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        if (
            exc.filename is None and exc.errno is not None
        ):  # a failed write() or fsync() names no file: the target, for the message
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        raise
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    write_atomic(path, lambda handle: handle.write(text))


def write_json_atomic(
    path: str | os.PathLike, payload: Any, default: Callable[[Any], Any] | None = None, indent: int = 1
) -> None:
    write_atomic(path, lambda handle: json.dump(payload, handle, indent=indent, default=default))


def write_csv_atomic(path: str | os.PathLike, header: list[str], rows: list[list[object]]) -> None:
    def write(handle: IO[str]) -> None:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)

    write_atomic(path, write)
