"""What a run leaves: ``run.json`` (written here) and the run directory read back as a
:class:`ScenarioRun` (polars frames and helpers for assertions)."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ddp.beliefbase.records import BeliefEvent
from ddp.errors import InputError
from ddp.executive.executor import GoalStatus
from ddp.runtime.loop import LoopResult, RunStatus

if TYPE_CHECKING:
    from ddp.scenario.assembly import Parts
    from ddp.scenario.config import Scenario


def default_run_dir(scenario: Scenario, seed: int) -> Path:
    """``runs/<scenario>-seed<N>`` under the current directory."""
    return Path("runs") / f"{scenario.name}-seed{seed}"


@dataclass
class ScenarioRun:
    """The outcome of a run, read back from its run directory (polars frames)."""

    run_dir: Path
    scenario: str
    seed: int
    seconds: float
    status: RunStatus
    activations: Any
    truth: Any
    facts: Any
    plan_events: list[dict]
    summary: dict[str, Any]
    events: list[dict] = field(default_factory=list)  # facts.jsonl, every key
    warnings: list[str] = field(default_factory=list)  # what loading dropped, and why

    @classmethod
    def load(cls, run_dir: str | Path, robot: str | None = None) -> ScenarioRun:
        """A run directory read back; of a team run, one ``robot``'s files and summary."""
        import polars as pl

        from ddp.beliefbase.runlog import read_jsonl
        from ddp.runfiles import robot_file, run_file
        from ddp.tomlfile import read_text

        d = Path(run_dir)
        if not (d / "run.json").exists():
            raise InputError(d / "run.json", "no run.json: the run did not finish")
        try:
            meta = json.loads(read_text(d / "run.json"))
        except json.JSONDecodeError as exc:
            raise InputError(d / "run.json", exc.msg, exc.lineno, exc.colno) from None
        if not isinstance(meta, dict) or meta.get("status") not in set(RunStatus):
            raise InputError(d / "run.json", "not a run's run.json (no known 'status')")
        run_file(d, "run.json", robot, option="robot")  # a team run needs a robot it has
        summary = meta.get("summary", {})
        if robot is not None:
            summary = summary.get("robots", {}).get(robot, {})
        facts_file = d / robot_file("facts.jsonl", robot)
        plan_file = d / robot_file("plan.jsonl", robot)
        warnings: list[str] = []  # a crash-cut last line of an event log, dropped
        events = read_jsonl(facts_file, warnings) if facts_file.exists() else []
        facts = pl.DataFrame(
            {
                "time": [float(e.get("time", math.nan)) for e in events],
                "event": [str(e.get("event", "")) for e in events],
                "fact": [str(e.get("fact", "")) for e in events],
                "chronicle": [str(e.get("chronicle", "")) for e in events],
            },
            schema={
                "time": pl.Float64,
                "event": pl.String,
                "fact": pl.String,
                "chronicle": pl.String,
            },
        )
        plan = read_jsonl(plan_file, warnings) if plan_file.exists() else []
        return cls(
            run_dir=d,
            scenario=meta.get("scenario", ""),
            seed=int(meta.get("seed", 0)),
            seconds=float(meta.get("seconds", 0.0)),
            status=RunStatus(meta["status"]),
            activations=_table(d, robot_file("activations", robot)),
            truth=_table(d, robot_file("truth", robot)),
            facts=facts,
            plan_events=plan,
            summary=summary,
            events=events,
            warnings=warnings,
        )

    @property
    def finished(self) -> bool:
        """The run ended and wrote its outcome (not ``running`` or ``failed``)."""
        return self.status not in (RunStatus.RUNNING, RunStatus.FAILED)

    # -- helpers for assertions ------------------------------------------------------
    def first_time(self, signal: str, above: float = 0.8, after: float = 0.0) -> float | None:
        """First time ``signal`` is >= ``above`` (at or after ``after``), or None."""
        import polars as pl

        hit = self.activations.filter((pl.col("time") >= after) & (pl.col(signal) >= above))
        return None if hit.is_empty() else float(hit["time"][0])

    def last_time(self, signal: str, above: float = 0.8) -> float | None:
        import polars as pl

        hit = self.activations.filter(pl.col(signal) >= above)
        return None if hit.is_empty() else float(hit["time"][-1])

    def fraction_high(
        self, signal: str, above: float = 0.8, start: float = 0.0, end: float | None = None
    ) -> float:
        """Share of ticks in [start, end] with ``signal`` >= ``above``."""
        import polars as pl

        end = math.inf if end is None else end
        window = self.activations.filter((pl.col("time") >= start) & (pl.col("time") <= end))
        if window.is_empty():
            return 0.0
        return float((window[signal] >= above).mean())

    def region_at(self, t: float) -> str:
        import polars as pl

        row = self.truth.filter(pl.col("time") <= t + 1e-9).tail(1)
        return str(row["region"][0]) if not row.is_empty() else str(self.truth["region"][0])

    def first_time_in(self, region: str) -> float | None:
        import polars as pl

        hit = self.truth.filter(pl.col("region") == region)
        return None if hit.is_empty() else float(hit["time"][0])

    def time_in_region(self, name: str) -> float:
        """Seconds spent in region ``name``."""
        import polars as pl

        n = self.truth.filter(pl.col("region") == name).height
        dt = float(self.truth["time"][1] - self.truth["time"][0]) if self.truth.height > 1 else 0.0
        return n * dt

    def longest_contact_s(self) -> float:
        """Longest stretch of consecutive ticks in contact with a wall or obstacle."""
        c = self.truth["contact"].to_list()
        best = run = 0
        for x in c:
            run = run + 1 if x else 0
            best = max(best, run)
        dt = float(self.truth["time"][1] - self.truth["time"][0]) if self.truth.height > 1 else 0.0
        return best * dt

    def recognized(self, fact: str | None = None) -> list[dict]:
        rows = self.facts.filter(self.facts["event"] == BeliefEvent.RECOGNIZED).to_dicts()
        return [
            r for r in rows if fact is None or r["fact"] == fact or r["fact"].startswith(fact + "(")
        ]

    def at(self, t: float) -> dict[str, Any]:
        """Activations and truth of the tick nearest to ``t``."""
        i = min(max(round(t / float(self.activations["time"][1])), 0), self.activations.height - 1)
        return {**self.activations.row(i, named=True), **self.truth.row(i, named=True)}


@dataclass
class TeamRun:
    """A team run read back: its outcome and each robot's :class:`ScenarioRun`."""

    run_dir: Path
    status: RunStatus
    summary: dict[str, Any]  # run.json's: the team's, each robot's under "robots"
    robots: dict[str, ScenarioRun]

    @property
    def robot_contacts(self) -> int:
        """Ticks on which two robots touched, by ground truth."""
        return int(self.summary.get("robot_contacts", 0))

    @classmethod
    def load(cls, run_dir: str | Path) -> TeamRun:
        from ddp.runfiles import run_robots

        d = Path(run_dir)
        robots = {name: ScenarioRun.load(d, robot=name) for name in run_robots(d)}
        if not robots:
            raise InputError(d / "run.json", "not a run with several robots (no 'robots')")
        first = next(iter(robots.values()))
        meta = json.loads((d / "run.json").read_text(encoding="utf-8"))
        return cls(d, first.status, meta.get("summary", {}), robots)


def _table(run_dir: Path, name: str) -> Any:
    """``NAME.parquet``, else the recorder's stream ``NAME.arrows`` of a run cut short
    (every batch flushed before the end)."""
    import polars as pl

    from ddp.logio import read_stream

    parquet = run_dir / f"{name}.parquet"
    if parquet.is_file() or not (run_dir / f"{name}.arrows").is_file():
        return pl.read_parquet(parquet)
    return pl.from_arrow(read_stream(run_dir / f"{name}.arrows"))


def succeeded(summary: dict[str, Any]) -> bool:
    """A run's outcome by its run.json summary: the goal (if any) reached, and nothing
    claimed that ground truth says did not happen (a hook's ``false_claims``); with
    several robots, every robot's and no contact between them."""
    if "robots" in summary:
        return summary.get("robot_contacts", 0) == 0 and all(
            succeeded(s) for s in summary["robots"].values()
        )
    if summary.get("false_claims"):
        return False
    return summary.get("goal_status") in (None, GoalStatus.REACHED)


def write_run_json(parts: Parts, result: LoopResult) -> dict:
    """Write ``run.json``: the loop's outcome, recognitions, final region, and what each
    hook reports (``summary(state)``, ``run_meta(state)``: e.g. the goal's status)."""
    meta = run_meta(parts, result)
    write_json_atomic(parts.run_dir / "run.json", meta)
    return meta


def run_meta(parts: Parts, result: LoopResult) -> dict:
    """What ``run.json`` says of one robot's loop (see :func:`write_run_json`)."""
    state = parts.loop.state
    facts = state.events.events
    summary: dict[str, Any] = {
        "ticks": result.ticks,
        "time_s": result.time_s,
        "stop_reason": result.stop_reason,
        "recognized": [e.get("fact") for e in facts if e.get("event") == BeliefEvent.RECOGNIZED],
        "final_region": parts.world.truth().region,
        "warnings": parts.warnings,
    }
    meta: dict[str, Any] = {
        "scenario": parts.scenario.name,
        "seed": parts.seed,
        "seconds": result.time_s,
        "status": result.status,
        "summary": summary,
    }
    for hook in parts.loop.hooks:
        if hasattr(hook, "summary"):
            summary.update(hook.summary(state))
        if hasattr(hook, "run_meta"):
            meta.update(hook.run_meta(state))
    return meta


def write_run_started(parts: Parts) -> dict:
    """``run.json`` before the first tick, status ``running``: a run that is killed (or
    whose final run.json cannot be written) still says what it was."""
    meta: dict[str, Any] = {
        "scenario": parts.scenario.name,
        "seed": parts.seed,
        "seconds": 0.0,
        "status": RunStatus.RUNNING,
        "summary": {"warnings": parts.warnings},
    }
    write_json_atomic(parts.run_dir / "run.json", meta)
    return meta


def write_json_atomic(path: Path, data: Any) -> None:
    """Write JSON to a temporary file beside ``path``, then rename it over ``path``: a
    reader sees the old content or the new, never a part."""
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
