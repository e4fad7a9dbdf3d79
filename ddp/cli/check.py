"""``ddp check FILE...``: validate input files; the checker is chosen by the file's suffix."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import click

from ddp.errors import InputError


def check_chronicles(path: Path, together: list[Path] | None = None) -> str:
    """A chronicle file: syntax, points, intervals, keys, durations, variables; a note line
    for each chronicle whose online recognition keeps all of some evidence. ``together``:
    the chronicle files checked with it (``occurs`` may name a chronicle of another one)."""
    from ddp.recognizer.language import load_chronicles
    from ddp.recognizer.retention import unanchored_notes

    loaded = load_chronicles(together or [path])
    mine = [c for c in loaded if Path(str(c.path)) == path] if together else list(loaded)
    names = ", ".join(c.name for c in mine)
    summary = f"{len(mine)} chronicle{'s' if len(mine) != 1 else ''}: {names}"
    return "\n".join([summary, *unanchored_notes(mine)])


def is_scenario_file(path: Path) -> bool:
    """A TOML file is a scenario (of any name) if it has ``[scenario]`` or an
    ``[arena] file = ...`` key; else it is an arena."""
    from ddp.tomlfile import TomlDoc

    if path.name == "scenario.toml":
        return True
    data = TomlDoc.read(path).data
    arena = data.get("arena")
    return "scenario" in data or (isinstance(arena, dict) and "file" in arena)


def check_arena(path: Path) -> str:
    """An arena file, or a scenario file (any name: one with [scenario] or an [arena]
    file): for a scenario exactly what ``ddp run`` validates before its first tick."""
    if is_scenario_file(path):
        from ddp.scenario import check_scenario

        return check_scenario(path)
    from ddp.sim.arena import check_file

    return check_file(path)


def check_rules(path: Path) -> str:
    """A belief-rules file (.lp): grounded by clingo together with the generic rules, as
    a run's belief base does."""
    from ddp.beliefbase import BeliefBase

    BeliefBase([path])
    return "belief rules, grounded with the generic rules"


def check_influence(path: Path) -> str:
    """An influence matrix: cells, range [-40, 40], the default domain's behaviors (and
    the actions of a domain.pddl next to it)."""
    from ddp.runtime.influence import check_file
    from ddp.scenario.config import default_domain

    domain = default_domain()
    return check_file(path, behaviors=domain.behavior_names())


def check_pddl(path: Path) -> str:
    """A PDDL domain, or a problem checked against the domain.pddl next to it or above."""
    from ddp.planning import check_pddl

    return check_pddl(path).removeprefix("ok (").removesuffix(")")


# suffix -> checker(path) returning a one-line summary (then note lines, if any) or raising
# InputError. Other file kinds (arenas, PDDL, influence matrices) register here.
CHECKERS: dict[str, Callable[[Path], str]] = {
    ".chr": check_chronicles,
    ".toml": check_arena,
    ".txt": check_influence,
    ".pddl": check_pddl,
    ".lp": check_rules,
}


@click.command(name="check")
@click.argument("files", nargs=-1, required=True, type=click.Path())
@click.option("--json", "as_json", is_flag=True, help="Print a JSON object per file.")
def check(files: tuple[str, ...], as_json: bool) -> int:
    """Validate FILES; exit 0 if all are well formed, 2 if any is not (each bad file's
    error on stderr as FILE:LINE:COL: message; with --json also as a JSON object).

    The kind of a file is its suffix: .chr chronicles (the files together, too: no name
    twice), .toml arenas and scenario files, .txt influence matrices, .pddl PDDL, .lp
    belief rules. A scenario folder stands for its scenario.toml (as for ddp run).
    """
    # a scenario folder (as ddp run takes it): its scenario.toml
    names: list[Path] = [
        Path(f) / "scenario.toml"
        if Path(f).is_dir() and (Path(f) / "scenario.toml").is_file()
        else Path(f)
        for f in files
    ]
    failed = False

    def report(path: Path, exc: InputError) -> None:
        nonlocal failed
        failed = True
        click.echo(str(exc), err=True)
        if as_json:
            record = {"file": str(path), "ok": False, "error": exc.message}
            record |= {"at": str(exc.path), "line": exc.line, "col": exc.col}
            click.echo(json.dumps(record))

    chronicle_files = [p for p in names if p.suffix.lower() == ".chr"]
    together = None
    if len(chronicle_files) > 1:  # the files together: names unique, occurs across files
        from ddp.recognizer.language import load_chronicles

        try:
            load_chronicles(chronicle_files)
            together = chronicle_files
        except InputError:
            pass  # each file alone below says what is wrong with it, then the set
    for path in names:
        try:
            if together is not None and path in together:
                summary, *notes = check_chronicles(path, together).split("\n")
            else:
                summary, *notes = _check_one(path).split("\n")
        except InputError as exc:
            report(path, exc)
            continue
        if as_json:
            record = {"file": str(path), "ok": True, "summary": summary}
            click.echo(json.dumps(record | ({"notes": notes} if notes else {})))
        else:
            click.echo(f"{path}: ok ({summary})")
            for note in notes:
                click.echo(f"{path}: note: {note}")
    if len(chronicle_files) > 1 and together is None and not failed:
        from ddp.recognizer.language import load_chronicles

        try:
            load_chronicles(chronicle_files)
        except InputError as exc:
            report(Path(str(exc.path)), exc)
    return 2 if failed else 0


def _check_one(path: Path) -> str:
    if path.is_dir():
        raise InputError(path, "a folder without scenario.toml (ddp check takes files)")
    checker = CHECKERS.get(path.suffix.lower())
    if checker is None:
        known = ", ".join(sorted(CHECKERS))
        raise InputError(
            path, f"unknown file kind '{path.suffix or path.name}'; ddp check knows {known}"
        )
    if not path.exists():
        raise InputError(path, "no such file")
    if not path.is_file():
        raise InputError(path, "not a regular file")
    return checker(path)
