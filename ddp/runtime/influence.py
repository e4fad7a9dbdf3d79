"""Influence matrices (paper Sec. 5, Table 2): behaviors × operator schemas, in 1/s.

```
# rows: behaviors; columns: operator schemas (PDDL action names); values in [-40, 40], 1/s
behavior         go-to-door  go-in-rm  leave-rm
CloseToDoor      5           5         0
FollowLeftWall   -5          -5        0
Wander           -2          -2        0
```
Whitespace-separated, ``#`` comments, the first non-comment line is the header (starting
with ``behavior``); behaviors not listed have 0 everywhere.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ddp.errors import InputError

LIMIT = 40.0


@dataclass(frozen=True)
class InfluenceMatrix:
    operators: tuple[str, ...]
    rows: dict[str, tuple[float, ...]]  # behavior -> value per operator
    path: Path | None = None

    @classmethod
    def load(
        cls,
        path: str | Path,
        behaviors: Iterable[str] | None = None,
        operators: Iterable[str] | None = None,
    ) -> InfluenceMatrix:
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise InputError(p, f"cannot read influence matrix: {exc.strerror or exc}") from None
        return cls.parse(text, p, behaviors, operators)

    @classmethod
    def parse(
        cls,
        text: str,
        path: str | Path | None = None,
        behaviors: Iterable[str] | None = None,
        operators: Iterable[str] | None = None,
    ) -> InfluenceMatrix:
        p = Path(path) if path is not None else None
        known_b = set(behaviors) if behaviors is not None else None
        known_o = {o.lower() for o in operators} if operators is not None else None
        header: list[str] | None = None
        rows: dict[str, tuple[float, ...]] = {}
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.split("#", 1)[0]
            cells = [(m.group(), m.start() + 1) for m in re.finditer(r"\S+", line)]
            if not cells:
                continue
            if header is None:
                if cells[0][0].lower() != "behavior":
                    raise InputError(
                        p, "the header line must start with 'behavior'", lineno, cells[0][1]
                    )
                header = [c for c, _ in cells[1:]]
                if not header:
                    raise InputError(p, "the header names no operator schema", lineno, 1)
                for name, col in cells[1:]:
                    if known_o is not None and name.lower() not in known_o:
                        raise InputError(
                            p,
                            f"unknown operator '{name}' (known: {', '.join(sorted(known_o))})",
                            lineno,
                            col,
                        )
                if len(set(header)) != len(header):
                    raise InputError(p, "duplicate operator in the header", lineno, 1)
                continue
            name, col = cells[0]
            if known_b is not None and name not in known_b:
                raise InputError(
                    p,
                    f"unknown behavior '{name}' (known: {', '.join(sorted(known_b))})",
                    lineno,
                    col,
                )
            if name in rows:
                raise InputError(p, f"behavior '{name}' appears twice", lineno, col)
            if len(cells) - 1 != len(header):
                raise InputError(
                    p,
                    f"row '{name}' has {len(cells) - 1} values, the header has {len(header)} operators",
                    lineno,
                    cells[-1][1] if len(cells) > 1 else col,
                )
            values = []
            for cell, ccol in cells[1:]:
                try:
                    v = float(cell)
                except ValueError:
                    raise InputError(p, f"'{cell}' is not a number", lineno, ccol) from None
                if not math.isfinite(v) or abs(v) > LIMIT:
                    raise InputError(
                        p, f"value {cell} outside [-{LIMIT:g}, {LIMIT:g}] (1/s)", lineno, ccol
                    )
                values.append(v)
            rows[name] = tuple(values)
        if header is None:
            raise InputError(p, "empty influence matrix: no header line 'behavior OP ...'", 1, 1)
        return cls(tuple(header), rows, p)

    def has(self, schema: str) -> bool:
        """Whether operator ``schema`` has a column (names compare case-insensitively)."""
        return schema.lower() in (o.lower() for o in self.operators)

    def column(self, schema: str, behaviors: Sequence[str]) -> np.ndarray:
        """The influence of operator ``schema`` on each of ``behaviors`` (0 if not listed)."""
        lowered = [o.lower() for o in self.operators]
        key = schema.lower()
        if key not in lowered:
            raise KeyError(f"operator '{schema}' not in the influence matrix")
        j = lowered.index(key)
        return np.array([self.rows.get(b, (0.0,) * len(self.operators))[j] for b in behaviors])


def domain_actions(domain: Path) -> list[str]:
    """Action names declared in a PDDL domain file (``(:action NAME``)."""
    text = domain.read_text(encoding="utf-8")
    return re.findall(r"\(:action\s+([^\s()]+)", text, flags=re.IGNORECASE)


def check_file(path: str | Path, behaviors: Iterable[str] | None = None) -> str:
    """``ddp check``: an influence matrix, against ``behaviors`` (a domain's inventory) and,
    if a ``domain.pddl`` lies next to it, that domain's actions."""
    p = Path(path)
    domain = p.with_name("domain.pddl")
    operators = domain_actions(domain) if domain.exists() else None
    matrix = InfluenceMatrix.load(p, behaviors=behaviors, operators=operators)
    return f"influence matrix: {len(matrix.rows)} behaviors x {len(matrix.operators)} operators"
