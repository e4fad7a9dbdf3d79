"""Errors users see: bad input (exit 2, ``FILE:LINE:COL: message``) and "no result" (exit 1).

Library code raises these; only the CLI turns them into exit codes and stderr lines.
"""

from __future__ import annotations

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


class NoResult(DDPError):
    """A well-formed request that yields nothing (unsolvable, timed out, goal not reached)."""

    exit_code = 1
