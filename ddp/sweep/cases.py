"""What a sweep runs: seeds as written on the command line, the cases (scenario × floor ×
seed), their validation before any run starts, and the sweep's own directory.

>>> parse_seeds("0-3")
[0, 1, 2, 3]
>>> parse_seeds("3,5,7-9")
[3, 5, 7, 8, 9]
>>> parse_seeds("5-2")
Traceback (most recent call last):
...
ddp.errors.InputError: --seeds:1:1: '5-2': a range runs upwards (FIRST-LAST, FIRST <= LAST)
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ddp.errors import InputError

MAX_SEED = 2**32 - 1
MAX_CASES = 1_000_000
_ITEM = re.compile(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?")


def parse_seeds(text: str, where: str = "--seeds") -> list[int]:
    """``0-99``, ``3,5,7-9``: the seeds in the order written; errors at their column."""
    seeds: list[int] = []
    seen: set[int] = set()
    col = 1
    if not text.strip():
        raise InputError(where, "no seeds: give e.g. 0-99 or 3,5,7-9")
    for part in text.split(","):
        m = _ITEM.fullmatch(part)
        if m is None:
            raise InputError(
                where, f"'{part.strip()}': not a seed or a range (N, FIRST-LAST)", 1, col
            )
        first = int(m.group(1))
        last = int(m.group(2)) if m.group(2) is not None else first
        if last > MAX_SEED or first > MAX_SEED:
            raise InputError(where, f"'{part.strip()}': seeds are 0 to {MAX_SEED}", 1, col)
        if last < first:
            raise InputError(
                where,
                f"'{part.strip()}': a range runs upwards (FIRST-LAST, FIRST <= LAST)",
                1,
                col,
            )
        if len(seeds) + last - first + 1 > MAX_CASES:
            raise InputError(where, f"more than {MAX_CASES} seeds", 1, col)
        for s in range(first, last + 1):
            if s in seen:
                raise InputError(where, f"seed {s} is given twice", 1, col)
            seen.add(s)
            seeds.append(s)
        col += len(part) + 1
    return seeds


@dataclass(frozen=True)
class Case:
    """One run of a sweep: a scenario on a floor with a seed, and its run directory."""

    index: int  # its place in the sweep (the summary's order)
    name: str  # its run directory's name in the sweep directory: ``<floor>-seed<N>``
    scenario: str  # the scenario folder or file
    floor: str  # the floor's name (the arena file's stem; the scenario's own: "scenario")
    arena: str | None  # the arena file replacing the scenario's, or None
    seed: int
    deliveries: tuple[str, ...] = ()  # the domain's errands (the office: letter1=roomb)
    seconds: float | None = None  # simulated seconds (None: the scenario's)
    sweep_dir: str = ""  # the sweep's directory (run directories and attempt marks)

    @property
    def run_dir(self) -> Path:
        return Path(self.sweep_dir) / self.name


def floor_names(arenas: Sequence[str | Path | None]) -> list[str]:
    """A distinct name per floor: the file's stem, ``-2``, ``-3``, … for a repeated stem.

    >>> floor_names(["a/floor.toml", "b/floor.toml", "c/other.toml", None])
    ['floor', 'floor-2', 'other', 'scenario']
    """
    names: list[str] = []
    for arena in arenas:
        stem = "scenario" if arena is None else Path(arena).stem
        name, k = stem, 1
        while name in names:
            k += 1
            name = f"{stem}-{k}"
        names.append(name)
    return names


def make_cases(
    scenario: str | Path,
    seeds: Sequence[int],
    arenas: Sequence[str | Path] = (),
    deliveries: Sequence[str] = (),
    seconds: float | None = None,
    sweep_dir: str | Path = "",
) -> list[Case]:
    """Scenario × floors × seeds, floor by floor; without ``arenas`` the scenario's own
    floor (then the runs are named ``seed<N>``, else ``<floor>-seed<N>``)."""
    from ddp.scenario import load_scenario

    floors: list[str | Path | None] = list(arenas) or [None]
    names = floor_names(floors)
    if not arenas:
        names = [Path(load_scenario(scenario).arena_file).stem]
    cases = []
    for floor, arena in zip(names, floors, strict=True):
        for seed in seeds:
            cases.append(
                Case(
                    index=len(cases),
                    name=f"{floor}-seed{seed}" if arenas else f"seed{seed}",
                    scenario=str(Path(scenario).resolve()),
                    floor=floor,
                    arena=None if arena is None else str(Path(arena).resolve()),
                    seed=seed,
                    deliveries=tuple(deliveries),
                    seconds=seconds,
                    sweep_dir=str(Path(sweep_dir).resolve()) if sweep_dir else "",
                )
            )
    return cases


def validate(
    scenario: str | Path,
    seed: int,
    arenas: Sequence[str | Path] = (),
    deliveries: Sequence[str] = (),
) -> str:
    """Assemble the closed loop once per floor, in a temporary directory, exactly as each
    run will (the scenario, the arena, the start pose, the errands on that floor, the
    behaviors, the chronicles, the deliberation): the first error is raised, located,
    before any run starts. The scenario's name."""
    from ddp.scenario import load_scenario, prepare

    name = load_scenario(scenario).name
    floors: list[str | Path | None] = list(arenas) or [None]
    with tempfile.TemporaryDirectory(prefix="ddp-sweep-check-") as tmp:
        for k, arena in enumerate(floors):
            try:
                parts = prepare(
                    scenario,
                    seed=seed,
                    out=Path(tmp) / f"check{k}",
                    arena=arena,
                    errands=deliveries,
                    record=False,
                )
            except InputError as exc:
                raise _on_floor(exc, arena, len(floors)) from None
            parts.discard()
    return name


def _on_floor(exc: InputError, arena: str | Path | None, floors: int) -> InputError:
    """With several floors, an error that one floor's run found names that floor's file
    (``--deliver letter1=roomd``: a room one floor has and another has not)."""
    if arena is None or floors < 2 or str(arena) in exc.message or str(arena) == str(exc.path):
        return exc
    return InputError(exc.path, f"{exc.message} (on floor {arena})", exc.line, exc.col, exc.column)


def claim_sweep_dir(out: str | Path | None, scenario_name: str) -> Path:
    """The sweep's own directory: ``out`` if it is new or empty, else (without ``out``) the
    first free ``sweeps/<scenario>-<n>``. Claimed by creating ``sweep.json`` exclusively,
    so an earlier sweep's files are never touched and two sweeps never share one."""
    if out is not None:
        path = Path(out)
        if str(out).strip() == "":
            raise InputError("--out", "empty path; name a directory, or leave out --out")
        if path.exists() and not path.is_dir():
            raise InputError(path, "sweep directory: exists and is not a directory")
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(path, f"sweep directory: cannot create: {exc.strerror}") from None
        if any(path.iterdir()) or not _take(path):
            raise InputError(
                path,
                "sweep directory: not empty (a sweep never replaces another's files); "
                "choose a new --out, or leave it out",
            )
        return path
    base = Path("sweeps")
    try:
        base.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(base, f"cannot create: {exc.strerror}") from None
    for n in range(1, MAX_CASES):
        path = base / f"{scenario_name}-{n}"
        try:
            path.mkdir()
        except FileExistsError:
            continue
        except OSError as exc:
            raise InputError(path, f"sweep directory: cannot create: {exc.strerror}") from None
        if _take(path):
            return path
    raise InputError(base, "no free sweep directory name; pass --out")


def _take(path: Path) -> bool:
    """Create ``path/sweep.json`` exclusively (empty for now): the claim."""
    try:
        fd = os.open(path / "sweep.json", os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:
        return False
    except OSError as exc:
        raise InputError(path, f"sweep directory: cannot write: {exc.strerror}") from None
    os.close(fd)
    return True
