"""Reading a run directory's ``facts.jsonl`` and ``plan.jsonl`` into a belief base.

Belief decisions (accepted, rejected, retracted, asserted) are replayed as they were
decided. Recognitions that no decision follows (a run without a belief base in its loop)
are decided now, by the rules, at their logged times. A line the rules refuse (an atom
of the wrong arity, facts believed together that cannot hold together) is an
``InputError`` at that line.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ddp.beliefbase.atoms import Atom, AtomError
from ddp.beliefbase.base import BeliefBase, BeliefConflict
from ddp.beliefbase.records import (
    ACCEPTED,
    ENDED,
    EVENTS,
    RECOGNIZED,
    REJECTED,
    Event,
    Source,
)
from ddp.beliefbase.solver import Limits
from ddp.errors import InputError
from ddp.tomlfile import read_text


def read_jsonl_lines(
    path: str | Path, warnings: list[str] | None = None
) -> list[tuple[int, dict[str, Any]]]:
    """One JSON object a line, each with its 1-based line number; blank lines skipped, a
    byte-order mark accepted; ``InputError`` at a bad line.

    A last line without its newline that is not JSON is what a crash leaves (the writer
    was cut off mid-line): it is dropped, every complete line is kept, and ``warnings``
    (if given) gets a message that says what was dropped.
    """
    path = Path(path)
    text = read_text(path)
    lines = text.split("\n")
    rows = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line, parse_constant=_no_constant)
        except ValueError as exc:
            if number == len(lines) and not text.endswith("\n"):
                if warnings is not None:
                    shown = line if len(line) <= 60 else line[:57] + "..."
                    warnings.append(
                        f"{path}:{number}:1: the last line is cut short (a crash?): "
                        f"dropped {shown!r}; the {len(rows)} complete lines before it are kept"
                    )
                break
            message = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc)
            col = exc.colno if isinstance(exc, json.JSONDecodeError) else 1
            raise InputError(path, f"not JSON: {message}", number, col) from None
        if not isinstance(row, dict):
            raise InputError(path, "each line must be a JSON object", number, 1)
        rows.append((number, row))
    return rows


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def read_jsonl(path: str | Path, warnings: list[str] | None = None) -> list[dict[str, Any]]:
    """The objects of :func:`read_jsonl_lines`, without their line numbers."""
    return [row for _, row in read_jsonl_lines(path, warnings)]


def fact_events(path: str | Path, warnings: list[str] | None = None) -> list[Event]:
    """The belief events of a ``facts.jsonl`` (lines of other kinds are skipped); a time
    that is not a finite number, or earlier than the line before's, is an InputError at
    its line."""
    return [event for _, event in numbered_fact_events(path, warnings)]


def numbered_fact_events(
    path: str | Path, warnings: list[str] | None = None
) -> list[tuple[int, Event]]:
    """:func:`fact_events` with each event's 1-based line number."""
    events = []
    last = -math.inf
    for number, row in read_jsonl_lines(path, warnings):
        if "time" in row:
            time_s = row["time"]
            if isinstance(time_s, bool) or not isinstance(time_s, int | float):
                raise InputError(path, f"'time' must be a number, not {time_s!r}", number, 1)
            if not math.isfinite(time_s):
                raise InputError(path, f"'time' must be finite, not {time_s}", number, 1)
            if time_s < last - 1e-9 * max(1.0, abs(last)):  # not a rounding difference
                raise InputError(
                    path, f"time {time_s} goes back (the line before says {last})", number, 1
                )
            last = time_s
        if row.get("event") not in EVENTS or "fact" not in row:
            continue
        try:
            time_s = float(row["time"])
            Atom.parse(str(row["fact"]))
            event = Event.from_json({**row, "time": time_s})
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(path, f"bad event: {exc}", number, 1) from None
        events.append((number, event))
    return events


@dataclass
class PlanLog:
    """What ``plan.jsonl`` says: the latest plan, goals and current operator."""

    records: list[dict[str, Any]] = field(default_factory=list)

    def _last(self, key: str) -> Any:
        for row in reversed(self.records):
            if row.get(key) is not None:
                return row[key]
        return None

    def goals(self) -> list[str]:
        return [str(g) for g in self._last("goals") or []]

    def plan(self) -> list[str]:
        return [str(a) for a in self._last("plan") or []]

    def current(self) -> str | None:
        value = self._last("operator")
        return str(value) if value is not None else None


@dataclass
class Run:
    belief_base: BeliefBase
    plans: PlanLog | None
    meta: dict[str, Any]
    warnings: list[str] = field(default_factory=list)  # e.g. a crash-cut last line dropped


def replay(
    events: Iterable[Event],
    rules: Iterable[str | Path] = (),
    path: str | Path | None = None,
    lines: list[int] | None = None,
    limits: Limits | None = None,
) -> BeliefBase:
    """A belief base from logged events.

    Decisions are applied as logged; a ``recognized`` hypothesis that no decision about
    the same fact at the same time follows (a run whose loop had no belief base, or only
    localization in it) is decided now by the rules, at its logged time. An event the
    rules refuse is an ``InputError`` at ``path`` and its line (``lines[i]`` for the
    i-th event, else i + 1).
    """
    events = list(events)

    def located(index: int, exc: Exception) -> InputError:
        line = lines[index] if lines is not None else index + 1
        return InputError(path, str(exc), line, 1)

    decided = {(e.fact, e.time) for e in events if e.event in (ACCEPTED, REJECTED)}
    ended = {round(e.time, 6) for e in events if e.event == ENDED}  # as the run decided
    base = BeliefBase(rules, limits=limits)
    vocabulary: dict[Atom, None] = {}
    for index, event in enumerate(events):  # the arities first, each at its line
        atom = Atom.parse(event.fact)
        problem = base.signature.problem(atom)
        if problem is not None:
            if event.event in (RECOGNIZED, REJECTED):  # evidence: rejected, as in a run
                continue
            raise located(index, AtomError(problem))
        base.signature.add(atom)
        vocabulary[atom] = None
    base.declare(vocabulary)  # one grounding for all of them
    for index, event in enumerate(events):
        try:
            if event.event == RECOGNIZED and (event.fact, event.time) not in decided:
                source = event.source or Source("chronicle")
                if round(event.time, 6) not in ended:
                    _apply_ends(base, event.time, source)
                base.add_hypothesis(event.fact, event.time, source, source.detail.get("fact_time"))
            else:
                base.apply_event(event)
        except (AtomError, BeliefConflict) as exc:
            raise located(index, exc) from None
    return base


def _apply_ends(base: BeliefBase, time_s: float, source: Source) -> None:
    """The durative facts a recognized line says its occurrence ends (``"ends"``)."""
    ends = source.detail.get("ends")
    if not isinstance(ends, list):
        return
    for end in ends:
        if not isinstance(end, dict) or not isinstance(end.get("fact"), str):
            continue
        args = end.get("args")
        until = end.get("time")
        fact = Atom(end["fact"], tuple(str(a) for a in args or ()))
        valid_until = float(until) if isinstance(until, int | float) else None
        base.end(fact, time_s, source, valid_until, any_args=args is None)


def load_run(
    run_dir: str | Path,
    rules: Iterable[str | Path] = (),
    limits: Limits | None = None,
    robot: str | None = None,
) -> Run:
    """The belief base and plan log of a run directory (``facts.jsonl`` required); of a
    run with several robots, ``robot``'s (``facts-<robot>.jsonl``, its rules).

    Rules files are ``rules`` plus those ``run.json`` lists under ``"rules"`` (relative
    to the run directory); ``limits`` bound clingo's work on them.
    """
    from ddp.runfiles import run_file

    directory = Path(run_dir)
    facts = run_file(directory, "facts.jsonl", robot)
    if not facts.is_file():
        raise InputError(directory, "not a run directory (no facts.jsonl)")
    meta: dict[str, Any] = {}
    run_json = directory / "run.json"
    if run_json.is_file():
        try:
            meta = json.loads(read_text(run_json))
        except json.JSONDecodeError as exc:
            raise InputError(run_json, exc.msg, exc.lineno, exc.colno) from None
        if not isinstance(meta, dict):
            raise InputError(run_json, "run.json must be a JSON object")
    if robot is not None:  # a team run: the robot's own summary names its rules
        own = meta.get("summary", {}).get("robots", {}).get(robot, {})
        meta = {**meta, "rules": own.get("rules", [])}
    listed = meta.get("rules", [])
    if not isinstance(listed, list) or not all(isinstance(p, str) for p in listed):
        raise InputError(run_json, "'rules' must be a list of file names (strings)")
    warnings: list[str] = []
    numbered = numbered_fact_events(facts, warnings)
    base = replay(
        [e for _, e in numbered],
        [*rules, *(directory / p for p in listed)],
        facts,
        [n for n, _ in numbered],
        limits,
    )
    plans = run_file(directory, "plan.jsonl", robot)
    plan_log = PlanLog(read_jsonl(plans, warnings)) if plans.is_file() else None
    return Run(base, plan_log, meta, warnings)
