"""Reading a run directory's ``facts.jsonl`` and ``plan.jsonl`` into a belief base.

Belief decisions (accepted, rejected, retracted, asserted) are replayed as they were
decided. Recognitions that no decision follows (a run without a belief base in its loop)
are decided now, by the rules, at their logged times.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ddp.beliefbase.atoms import Atom
from ddp.beliefbase.base import BeliefBase
from ddp.beliefbase.records import ACCEPTED, EVENTS, RECOGNIZED, REJECTED, Event, Source
from ddp.errors import InputError


def read_jsonl(path: str | Path) -> list[dict[str, Any]]:
    """One JSON object a line; blank lines skipped; ``InputError`` at the bad line."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise InputError(path, f"cannot read: {exc.strerror or exc}") from None
    rows = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputError(path, f"not JSON: {exc.msg}", number, exc.colno) from None
        if not isinstance(row, dict):
            raise InputError(path, "each line must be a JSON object", number, 1)
        rows.append(row)
    return rows


def fact_events(path: str | Path) -> list[Event]:
    """The belief events of a ``facts.jsonl`` (lines of other kinds are skipped)."""
    events = []
    for number, row in enumerate(read_jsonl(path), start=1):
        if row.get("event") not in EVENTS or "fact" not in row:
            continue
        try:
            time_s = float(row["time"])
            Atom.parse(str(row["fact"]))
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(path, f"bad event: {exc}", number, 1) from None
        events.append(Event.from_json({**row, "time": time_s}))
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


def replay(events: Iterable[Event], rules: Iterable[str | Path] = ()) -> BeliefBase:
    """A belief base from logged events.

    Decisions are applied as logged; a ``recognized`` hypothesis that no decision about
    the same fact at the same time follows (a run whose loop had no belief base, or only
    localization in it) is decided now by the rules, at its logged time.
    """
    events = list(events)
    decided = {(e.fact, e.time) for e in events if e.event in (ACCEPTED, REJECTED)}
    base = BeliefBase(rules, {Atom.parse(e.fact) for e in events})
    for event in events:
        if event.event == RECOGNIZED and (event.fact, event.time) not in decided:
            source = event.source or Source("chronicle")
            base.add_hypothesis(event.fact, event.time, source, source.detail.get("fact_time"))
        else:
            base.apply_event(event)
    return base


def load_run(run_dir: str | Path, rules: Iterable[str | Path] = ()) -> Run:
    """The belief base and plan log of a run directory (``facts.jsonl`` required).

    Rules files are ``rules`` plus those ``run.json`` lists under ``"rules"`` (relative
    to the run directory).
    """
    directory = Path(run_dir)
    facts = directory / "facts.jsonl"
    if not facts.is_file():
        raise InputError(directory, "not a run directory (no facts.jsonl)")
    meta: dict[str, Any] = {}
    if (directory / "run.json").is_file():
        try:
            meta = json.loads((directory / "run.json").read_text(encoding="utf-8"))
        except json.JSONDecodeError as exc:
            raise InputError(directory / "run.json", exc.msg, exc.lineno, exc.colno) from None
    listed = [directory / p for p in meta.get("rules", [])] if isinstance(meta, dict) else []
    base = replay(fact_events(facts), [*rules, *listed])
    plans = directory / "plan.jsonl"
    plan_log = PlanLog(read_jsonl(plans)) if plans.is_file() else None
    return Run(base, plan_log, meta)
