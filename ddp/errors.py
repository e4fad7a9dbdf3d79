"""Errors users see: bad input (exit 2, ``FILE:LINE:COL: message``), an output that cannot be
written (exit 2) and "no result" (exit 1).

Library code raises these; only the CLI turns them into exit codes and stderr lines.
"""

from __future__ import annotations

import errno
from dataclasses import dataclass
from pathlib import Path


class DDPError(Exception):
    """Base class of the errors the ``ddp`` command reports without a traceback."""

    exit_code: int = 2


@dataclass
class InputError(DDPError):
    """Malformed user input: a file, a row, a column (or a line and column) and a message.

    ``line`` and ``col`` are 1-based. For tables, ``line`` is the 1-based row of the data
    (the header is row 0) and ``column`` names the offending column.
    """

    path: str | Path | None
    message: str
    line: int = 1
    col: int = 1
    column: str | None = None

    exit_code = 2

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        where = str(self.path) if self.path is not None else "<input>"
        text = self.message
        if self.column is not None and f"'{self.column}'" not in text:
            text = f"column '{self.column}': {text}"
        return f"{where}:{self.line}:{self.col}: {text}"

    def __reduce__(self) -> tuple:
        # picklable with its fields (a worker process or a Ray task sends it back)
        return (type(self), (self.path, self.message, self.line, self.col, self.column))


class NoResult(DDPError):
    """A well-formed request that yields nothing (unsolvable, timed out, goal not reached)."""

    exit_code = 1


# errno values that mean "this output cannot be written here" (not a bug): a full disk or
# quota, a file-size limit, no permission, a read-only file system
OUTPUT_ERRNOS = frozenset(
    getattr(errno, name)
    for name in ("ENOSPC", "EDQUOT", "EFBIG", "EACCES", "EPERM", "EROFS")
    if hasattr(errno, name)
)


@dataclass
class OutputError(DDPError):
    """An output that cannot be written (disk full, file too large, no permission);
    ``kept`` says what survived, e.g. the records of a run up to the failure."""

    path: str | Path | None
    reason: str
    kept: str = ""

    exit_code = 2

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f" {self.path}" if self.path not in (None, "") else ""
        return f"cannot write{where}: {self.reason}" + (f"; {self.kept}" if self.kept else "")

    def __reduce__(self) -> tuple:
        return (type(self), (self.path, self.reason, self.kept))

    @classmethod
    def from_os_error(
        cls, exc: OSError, path: str | Path | None = None, kept: str = ""
    ) -> OutputError:
        """From an OSError of a writer: its file (else ``path``), its reason and errno."""
        reason = exc.strerror or str(exc) or type(exc).__name__
        if exc.errno is not None:
            reason = f"{reason} (errno {exc.errno}, {errno.errorcode.get(exc.errno, '?')})"
        return cls(exc.filename or path, reason, kept)
