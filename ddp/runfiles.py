"""The files of a run directory, and their names for one robot of a team.

A single robot's run writes ``activations.parquet``, ``truth.parquet``, ``facts.jsonl``,
``plan.jsonl``; a team run (``[[robots]]``) writes one of each per robot, named
``activations-<robot>.parquet`` and so on, and lists its robots in run.json
(``"robots": ["r1", "r2"]``). Tools that read a run directory (``ddp replay``, ``ddp
shell``, ``ddp plot``) take ``--robot NAME`` to choose one.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ddp.errors import InputError


def robot_file(name: str, robot: str | None) -> str:
    """A run file's name for one robot of a team (unchanged without a robot).

    >>> robot_file("activations.parquet", "r2"), robot_file("facts.jsonl", None)
    ('activations-r2.parquet', 'facts.jsonl')
    """
    if not robot:
        return name
    stem, dot, ext = name.partition(".")
    return f"{stem}-{robot}{dot}{ext}"


_ROBOT_FILE = re.compile(r"\A(?P<stem>[a-z_]+)-[a-z][a-z0-9]{0,15}(?P<ext>\.[a-z.]+)\Z")


def single_name(name: str) -> str:
    """The single robot's name of a team run's file (``facts-r2.jsonl`` ->
    ``facts.jsonl``); other names unchanged.

    >>> single_name("activations-r2.parquet"), single_name("notes.txt")
    ('activations.parquet', 'notes.txt')
    """
    m = _ROBOT_FILE.match(name)
    return f"{m.group('stem')}{m.group('ext')}" if m else name


def run_robots(run_dir: str | Path) -> list[str]:
    """The robots a run directory's run.json names (none for a single robot's run, or
    when run.json is missing or unreadable: the files then speak for themselves)."""
    meta = Path(run_dir) / "run.json"
    try:
        robots = json.loads(meta.read_text(encoding="utf-8")).get("robots", [])
    except (OSError, ValueError, AttributeError):
        return []
    return [str(r) for r in robots] if isinstance(robots, list) else []


def run_file(run_dir: str | Path, name: str, robot: str | None, option: str = "--robot") -> Path:
    """``name`` (e.g. ``facts.jsonl``) in ``run_dir`` for ``robot``: a team run needs a
    robot it has, a single robot's run takes none (located errors naming ``option``)."""
    d = Path(run_dir)
    robots = run_robots(d)
    if robots and robot is None:
        raise InputError(
            d, f"this run has several robots ({', '.join(robots)}): choose one with {option}"
        )
    if robot is not None and robot not in robots:
        known = f"its robots are {', '.join(robots)}" if robots else "it has one robot"
        raise InputError(option, f"no robot '{robot}' in run {d} ({known})")
    return d / robot_file(name, robot)
