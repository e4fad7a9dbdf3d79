"""Office mail-delivery problems of any size for ``domains/pddl/office/domain.pddl``.

Rooms are ``rooma``, ``roomb``, ... (``roomaa`` after ``roomz``), each with one door
``doora``, ``doorb``, ... opening on the corridor, matching arena names. Letters lie in
rooms and are addressed to other rooms; the goal is every letter delivered. Doors named
in ``blocked`` start out impassable (``(blocked doorX)``: ``go-in-rm`` cannot use them).
Placement is drawn from a seeded ``numpy.random.Generator``, so a size and a seed fix the
problem.

``python -m ddp.domains.office.problems [DIR]`` writes ``office-{2,5,20,50}.pddl``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

DOMAIN_DIR = Path(__file__).resolve().parents[3] / "domains" / "pddl" / "office"
STANDARD_SIZES = (2, 5, 20, 50)


def suffix(index: int) -> str:
    """0 → ``a``, 25 → ``z``, 26 → ``aa`` (spreadsheet-style column names)."""
    letters = ""
    index += 1
    while index:
        index, rest = divmod(index - 1, 26)
        letters = chr(ord("a") + rest) + letters
    return letters


@dataclass(frozen=True)
class OfficeProblem:
    """One problem as plain data; ``to_pddl()`` gives its text."""

    name: str
    rooms: tuple[str, ...]
    doors: tuple[str, ...]
    # letter -> (room it lies in, or None when the robot carries it; destination room)
    letters: dict[str, tuple[str | None, str]]
    start: str = "corridor"  # "corridor", or a room the robot starts in
    blocked: tuple[str, ...] = ()  # doors that cannot be passed

    def init(self) -> list[str]:
        facts = ["(in-corridor)"] if self.start == "corridor" else [f"(in-room {self.start})"]
        facts += [f"(door-of {d} {r})" for d, r in zip(self.doors, self.rooms, strict=True)]
        facts += [f"(blocked {d})" for d in self.blocked]
        for letter, (here, there) in self.letters.items():
            holds = f"(carrying {letter})" if here is None else f"(letter-at {letter} {here})"
            facts += [holds, f"(destination {letter} {there})"]
        return facts

    def goals(self) -> list[str]:
        return [f"(delivered {letter})" for letter in self.letters]

    def to_pddl(self) -> str:
        def block(items: list[str], per_line: int) -> str:
            rows = [" ".join(items[i : i + per_line]) for i in range(0, len(items), per_line)]
            return "\n    ".join(rows)

        objects = [
            block(list(self.rooms), 10) + " - room",
            block(list(self.doors), 10) + " - door",
        ]
        if self.letters:
            objects.append(block(list(self.letters), 10) + " - letter")
        blocked = f", blocked doors: {len(self.blocked)}" if self.blocked else ""
        return (
            f"; {len(self.rooms)} rooms on one corridor, letters to deliver: "
            f"{len(self.letters)}{blocked}.\n"
            f"(define (problem {self.name})\n"
            "  (:domain office)\n"
            "  (:objects\n    " + "\n    ".join(objects) + ")\n"
            "  (:init\n    " + block(self.init(), 4) + ")\n"
            "  (:goal (and\n    " + block(self.goals(), 4) + ")))\n"
        )


def office_problem(
    rooms: int,
    letters: int | None = None,
    seed: int = 0,
    start: str = "corridor",
    blocked: tuple[str, ...] = (),
) -> OfficeProblem:
    """A problem with ``rooms`` rooms (>= 2), ``letters`` letters and ``blocked`` doors.

    By default there are ``rooms // 2`` letters below 10 rooms and ``rooms // 5`` from 10 on,
    and no door is blocked.
    """
    if rooms < 2:
        raise ValueError("an office problem needs at least 2 rooms")
    count = max(1, rooms // 2 if rooms < 10 else rooms // 5) if letters is None else letters
    names = tuple(f"room{suffix(i)}" for i in range(rooms))
    doors = tuple(f"door{suffix(i)}" for i in range(rooms))
    if start != "corridor" and start not in names:
        raise ValueError(f"start {start!r} is neither 'corridor' nor a room")
    unknown = [d for d in blocked if d not in doors]
    if unknown:
        raise ValueError(f"blocked {', '.join(unknown)}: not a door of {rooms} rooms")
    rng = np.random.default_rng(seed)
    placed = {}
    for k in range(count):
        here, there = rng.choice(rooms, size=2, replace=False)
        placed[f"letter{k + 1}"] = (names[int(here)], names[int(there)])
    return OfficeProblem(f"office-{rooms}", names, doors, placed, start, tuple(blocked))


def write_standard_problems(directory: Path | None = None) -> list[Path]:
    """Write ``office-{2,5,20,50}.pddl`` (seed 0) into ``directory``."""
    target = directory or DOMAIN_DIR / "problems"
    target.mkdir(parents=True, exist_ok=True)
    paths = []
    for size in STANDARD_SIZES:
        path = target / f"office-{size}.pddl"
        path.write_text(office_problem(size).to_pddl(), encoding="utf-8")
        paths.append(path)
    return paths


if __name__ == "__main__":
    for written in write_standard_problems(Path(sys.argv[1]) if len(sys.argv) > 1 else None):
        print(written)
