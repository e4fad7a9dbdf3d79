"""One case of a sweep, run and judged: :func:`run_case` returns a :class:`RunRecord`.

This is the one function the engines map (a process pool or Ray): it runs in a worker
that imported DD&P once, writes the case's run directory, judges the run by its ground
truth (:mod:`ddp.sweep.judge`) and returns plain data. A run's record depends only on
its scenario, floor and seed (and the simulated seconds), never on the worker or the
engine, except ``wall_s``, ``setup_s`` and ``attempt``.
"""

from __future__ import annotations

import json
import os
import time
import traceback
from dataclasses import asdict, dataclass, field, fields
from enum import StrEnum
from pathlib import Path
from typing import Any

import numpy as np

from ddp.runfiles import run_robots
from ddp.sweep.cases import Case
from ddp.sweep.judge import FactScore, Source, pose_errors_m, score_facts

ATTEMPTS_DIR = ".attempts"  # in the sweep directory: one line per attempt of a case


class Outcome(StrEnum):
    """Whether a case's run could be completed (whatever its goal's outcome)."""

    COMPLETED = "completed"
    """The run ended (its time was up, or a hook stopped it) and was judged."""
    FAILED = "failed"
    """The run could not complete: an error, an output that could not be written, or its
    worker died on every attempt (``error`` says which)."""
    INTERRUPTED = "interrupted"
    """Ctrl-C or SIGTERM ended it early (its records are kept)."""


@dataclass(frozen=True)
class RunRecord:
    """A case's run: how it ended, its goal, its facts against ground truth, its cost."""

    index: int
    run: str  # the run directory's name in the sweep directory
    floor: str
    seed: int
    outcome: Outcome
    status: str = ""  # run.json's status ("completed", "stopped", …; "" if none)
    goal: str | None = None  # the goal's status (None: no deliberation)
    why_not: str = ""  # why the goal was not reached (empty when it was, or no goal)
    succeeded: bool = False  # goal reached (if any) and no claim false by ground truth
    sim_s: float = 0.0
    ticks: int = 0
    delivered: int | None = None  # letters delivered (the office's errands), of ``letters``
    letters: int | None = None
    false_claims: int = 0
    recognized: tuple[str, ...] = ()
    facts: tuple[FactScore, ...] = ()
    pose_err_p50_m: float | None = None
    pose_err_p95_m: float | None = None
    pose_err_max_m: float | None = None
    robot_contacts: int | None = None  # several robots: ticks they touched (ground truth)
    wall_s: float = 0.0  # in the worker, from the start of the case to its record
    setup_s: float = 0.0  # of which: the assembly of the closed loop
    attempt: int = 1  # 2: its worker died on the first attempt and it was retried
    error: str = ""  # why it could not complete
    detail: str = field(default="", compare=False)  # a traceback, for a bug

    def to_json(self) -> dict[str, Any]:
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d["outcome"] = str(self.outcome)
        d["recognized"] = list(self.recognized)
        d["facts"] = [f.to_json() for f in self.facts]
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> RunRecord:
        d = dict(d)
        d["outcome"] = Outcome(d["outcome"])
        d["recognized"] = tuple(d["recognized"])
        d["facts"] = tuple(FactScore.from_json(f) for f in d["facts"])
        return cls(**d)

    def without_costs(self) -> dict[str, Any]:
        """Everything that depends only on the case (for comparing engines)."""
        d = asdict(self)
        for key in ("wall_s", "setup_s", "attempt", "detail"):
            d.pop(key)
        return d


def failed_record(case: Case, error: str, attempt: int = 1, detail: str = "") -> RunRecord:
    """The record of a case whose run could not complete."""
    return RunRecord(
        case.index,
        case.name,
        case.floor,
        case.seed,
        Outcome.FAILED,
        attempt=attempt,
        error=error,
        detail=detail,
    )


def note_attempt(case: Case) -> int:
    """Count this attempt at ``case`` (a line in the sweep's ``.attempts/<case>``): 1 the
    first time, 2 when an engine retries it after its worker died."""
    if not case.sweep_dir:
        return 1
    marks = Path(case.sweep_dir) / ATTEMPTS_DIR
    marks.mkdir(exist_ok=True)
    fd = os.open(marks / case.name, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    try:
        os.write(fd, f"{os.getpid()}\n".encode())
    finally:
        os.close(fd)
    return len((marks / case.name).read_text().splitlines())


def run_case(case: Case) -> RunRecord:
    """Run ``case`` into its run directory (no pictures) and judge it. Never raises for a
    run that fails: the record says why (``Outcome.FAILED``)."""
    from ddp.errors import DDPError
    from ddp.scenario import prepare, succeeded
    from ddp.scenario.results import ScenarioRun

    t0 = time.perf_counter()
    attempt = note_attempt(case)
    try:
        # the sweep directory is this sweep's own: a directory already there is this
        # case's earlier attempt (its worker died), replaced
        parts = prepare(
            case.scenario,
            seed=case.seed,
            out=case.run_dir,
            arena=case.arena,
            errands=case.deliveries,
            overwrite=True,
        )
        setup_s = time.perf_counter() - t0
        team_loop = getattr(parts, "team_loop", None)
        if team_loop is not None:  # a sweep's workers have the cores already: one each
            team_loop.processes = 1
        try:
            deliberating = any(
                p.deliberation is not None for p in getattr(parts, "robots", [parts])
            )
            chronicles = list(parts.scenario.chronicles)
            parts.run(case.seconds)
        finally:
            parts.release()
        robots = run_robots(parts.run_dir)
        runs = [ScenarioRun.load(parts.run_dir, robot=r) for r in robots or [None]]
        meta_summary = json.loads((parts.run_dir / "run.json").read_text())["summary"]
    except DDPError as exc:
        return failed_record(case, str(exc), attempt)
    except Exception as exc:  # a bug: the sweep goes on, the record names it
        return failed_record(
            case, f"internal error: {type(exc).__name__}: {exc}", attempt, traceback.format_exc()
        )
    run = runs[0]
    per_robot = [r.summary for r in runs]
    letters = [r.get("letters") for r in per_robot]
    counted = [x for x in letters if x is not None]
    err = np.concatenate([pose_errors_m(r.truth) for r in runs if r.truth.height] or [[]])
    status = str(run.status)
    outcome = (
        Outcome.COMPLETED
        if status in ("completed", "stopped")
        else Outcome.INTERRUPTED
        if status == "interrupted"
        else Outcome.FAILED
    )
    goals = [s.get("goal_status") for s in per_robot]
    goal = None if all(g is None for g in goals) else _worst(goals)
    why = [
        (f"{r}: " if robots else "") + str(s.get("goal_reason", ""))
        for r, s in zip(robots or [""], per_robot, strict=True)
        if s.get("goal_status") not in (None, "reached")
    ]
    sources = (Source.CHRONICLE, Source.BELIEF) if deliberating else (Source.CHRONICLE,)
    facts = _merge(
        [score_facts(r.truth, r.events, _chronicle_facts(chronicles), sources) for r in runs]
    )
    return RunRecord(
        case.index,
        case.name,
        case.floor,
        case.seed,
        outcome,
        status=status,
        goal=None if goal is None else str(goal),
        why_not="; ".join(why),
        succeeded=succeeded(meta_summary),
        sim_s=float(meta_summary.get("time_s", run.seconds)),
        ticks=int(meta_summary.get("ticks", 0)),
        delivered=sum(len(s.get("delivered", [])) for s in per_robot) if counted else None,
        letters=sum(len(x) for x in counted) if counted else None,
        false_claims=sum(len(s.get("false_claims", [])) for s in per_robot),
        recognized=tuple(str(f) for s in per_robot for f in s.get("recognized", [])),
        facts=facts,
        pose_err_p50_m=_round(np.percentile(err, 50)) if len(err) else None,
        pose_err_p95_m=_round(np.percentile(err, 95)) if len(err) else None,
        pose_err_max_m=_round(err.max()) if len(err) else None,
        robot_contacts=meta_summary.get("robot_contacts"),
        wall_s=time.perf_counter() - t0,
        setup_s=setup_s,
        attempt=attempt,
        error=""
        if outcome is Outcome.COMPLETED
        else str(meta_summary.get("stop_reason") or status),
    )


def _worst(goals: list[Any]) -> str:
    """A team's goal status: reached only if every robot's was, else the first other."""
    others = [str(g) for g in goals if g not in (None, "reached")]
    return others[0] if others else "reached"


def _merge(scores: list[tuple[FactScore, ...]]) -> tuple[FactScore, ...]:
    """Several robots' scores of the same fact and source, added up."""
    if len(scores) == 1:
        return scores[0]
    merged: dict[tuple[str, Source], FactScore] = {}
    for score in (f for one in scores for f in one):
        key = (score.fact, score.source)
        if key not in merged:
            merged[key] = score
            continue
        m = merged[key]
        merged[key] = FactScore(
            m.fact,
            m.source,
            m.judged,
            m.visits + score.visits,
            m.found + score.found,
            m.recs + score.recs,
            m.correct + score.correct,
            m.latencies_s + score.latencies_s,
        )
    return tuple(merged.values())


def _round(x: float) -> float:
    return round(float(x), 6)


def _chronicle_facts(files: list[Path]) -> list[str]:
    """The predicates the scenario's chronicles conclude (scored even when never seen)."""
    from ddp.recognizer import load_chronicles

    return sorted({c.fact for c in load_chronicles(files) if c.fact}) if files else []


# imported once by each worker before its first run (else the first run of each worker
# pays for them: unified-planning's alone takes seconds on a loaded machine)
WARM_MODULES = (
    "polars",
    "clingo",
    "pymunk",
    "ddp.scenario",
    "ddp.scenario.results",
    "ddp.domains.office",
    "unified_planning.shortcuts",
    "unified_planning.io",
)


def warm_up() -> None:
    """Import what every run needs (a Ray worker's setup hook)."""
    import importlib

    for name in WARM_MODULES:
        importlib.import_module(name)


def init_worker() -> None:
    """A pool worker's start: :func:`warm_up`; Ctrl-C is left to the driver (a run in
    progress still ends cleanly, as ``interrupted``)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    warm_up()
