"""Several robots on one floor (``[[robots]]``): one world, one closed loop per robot.

Each robot gets what a single robot gets (its engine, recorder, online recognizer,
belief base, plan and the domain's hooks), built from the scenario with the robot's own
start pose and sections (e.g. its errand); their files carry its name
(``activations-<robot>.parquet``, ``truth-<robot>.parquet``, ``facts-<robot>.jsonl``,
``plan-<robot>.jsonl``, ``problem-<robot>.pddl``). The domain's :class:`TeamSystem` gives
the inventory that reads team variables, and each robot's side of the link; run.json
holds the team's outcome, robot-robot contacts by ground truth, and each robot's
summary under ``summary.robots``.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ddp.errors import OUTPUT_ERRNOS, InputError, OutputError
from ddp.executive.localization import Setting
from ddp.runfiles import robot_file
from ddp.runtime.lockstep import load_sample
from ddp.runtime.loop import ClosedLoop, RunStatus, graceful_interrupts
from ddp.runtime.team import LinkSettings, TeamLink
from ddp.runtime.team_loop import Member, TeamLoop, TeamResult
from ddp.scenario.assembly import (
    DELIBERATION,
    Parts,
    _generate_problem,
    _reason,
    assemble_robot,
    behaviors_of,
)
from ddp.scenario.config import RobotEntry, Scenario
from ddp.scenario.rundir import RunDirectory
from ddp.sim.arena import load_arena
from ddp.sim.robot import Noise
from ddp.sim.world import SimRobot, World


def robot_scenario(scenario: Scenario, entry: RobotEntry) -> Scenario:
    """The scenario as one robot sees it: its start pose and its own sections' keys
    (errors in them point at the robot's entry)."""
    sc = scenario.copy(warnings=[], start=entry.start)
    for section, values in entry.sections.items():
        for key, value in values.items():
            sc.override(section, key, value, source=entry.source(section))
    return sc


@dataclass
class TeamParts:
    """The assembled team run, before it runs (the counterpart of :class:`Parts`)."""

    scenario: Scenario
    world: World
    robots: list[Parts]  # one per robot, in the scenario's order
    team_loop: TeamLoop
    run_dir: Path
    seed: int
    warnings: list[str] = field(default_factory=list)
    directory: RunDirectory | None = None

    @property
    def names(self) -> list[str]:
        return [m.name for m in self.team_loop.members]

    @property
    def loop(self) -> ClosedLoop:
        """The first robot's loop (where a caller adds a hook that watches the run)."""
        return self.robots[0].loop

    def ticks(self, seconds: float | None = None) -> int:
        secs = float(seconds if seconds is not None else self.scenario.seconds)
        return round(secs / self.world.dt_s)

    def run(
        self, seconds: float | None = None, progress: Callable[[int, int], None] | None = None
    ) -> tuple[TeamResult, dict]:
        """Run the team and write run.json (``running`` first, the outcome at the end;
        ``failed`` with the reason on an error, which propagates)."""
        secs = float(seconds if seconds is not None else self.scenario.seconds)
        state = self.loop.state
        with graceful_interrupts(state):
            try:
                self._write(self._started())
                result = self.team_loop.run(secs, progress=progress)
                self._take_on(result)
                meta = self.meta(result)
                self._write(meta)
                return result, meta
            except OSError as exc:
                self._write_failed(_reason(exc))
                if exc.errno not in OUTPUT_ERRNOS:
                    raise
                raise OutputError.from_os_error(
                    exc, self.run_dir, f"the records before it are kept in {self.run_dir}"
                ) from exc
            except Exception as exc:
                self._write_failed(_reason(exc))
                raise

    def _started(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario.name,
            "seed": self.seed,
            "seconds": 0.0,
            "status": RunStatus.RUNNING,
            "robots": self.names,
            "summary": {"warnings": self.warnings},
        }

    def meta(self, result: TeamResult) -> dict[str, Any]:
        """run.json's content: the team's outcome and each robot's."""
        from ddp.scenario.results import run_meta

        robots: dict[str, Any] = {}
        for parts in self.robots:
            name = parts.world.name  # type: ignore[attr-defined]
            if name in result.remote:  # run by another process: as it described the robot
                report = result.remote[name]
                one = report["meta"] if report else self._unreported(parts, result.robots[name])
            else:
                one = run_meta(parts, result.robots[name])
            robots[name] = {
                **one["summary"],
                **{k: v for k, v in one.items() if k not in ("summary", "scenario", "seed")},
            }
        link = self.team_loop.link
        return {
            "scenario": self.scenario.name,
            "seed": self.seed,
            "seconds": result.time_s,
            "status": result.status,
            "robots": self.names,
            "summary": {
                "ticks": result.ticks,
                "time_s": result.time_s,
                "stop_reason": result.stop_reason,
                "robot_contacts": result.robot_contacts,
                "processes": result.processes,
                "team_messages": {"sent": link.sent, "lost": link.lost} if link else None,
                "warnings": self.warnings,
                "robots": robots,
            },
        }

    def describe(self, member: Member) -> dict[str, Any]:
        """What run.json says of one robot (its loop's summary, from its hooks), and what
        its pictures show (the recognizer's occurrences, the plan's events): called by
        the process that ran the robot (``TeamLoop.describe``), taken on by this one's
        copy of the robot (:meth:`_take_on`)."""
        from ddp.scenario.results import run_meta

        parts = self._parts_of(member.name)
        rec, deliberation = parts.recognition, parts.deliberation
        return {
            "meta": run_meta(parts, member.result),  # type: ignore[arg-type]
            "occurrences": list(rec.occurrences) if rec is not None else [],
            "plan_events": list(deliberation.plan_events) if deliberation is not None else [],
        }

    def _parts_of(self, name: str) -> Parts:
        return next(p for p in self.robots if p.world.name == name)  # type: ignore[attr-defined]

    def _take_on(self, result: TeamResult) -> None:
        """The robots another process ran: their occurrences and plan events, as it
        described them (for the pictures)."""
        for name, report in result.remote.items():
            parts = self._parts_of(name)
            if report is None:
                continue
            if parts.recognition is not None:
                parts.recognition.occurrences = report["occurrences"]
            if parts.deliberation is not None:
                parts.deliberation.plan_events = report["plan_events"]

    def _unreported(self, parts: Parts, result: Any) -> dict[str, Any]:
        """run.json's lines of a robot whose process ended before it reported (a run cut
        by a second Ctrl-C): what the team loop knows, the final region by the world
        (the same in every process) and what its facts file says it recognized."""
        from ddp.beliefbase.records import BeliefEvent

        facts = self.run_dir / robot_file("facts.jsonl", parts.world.name)  # type: ignore[attr-defined]
        recognized: list[str] = []
        with contextlib.suppress(OSError):
            for line in facts.read_text().splitlines():
                with contextlib.suppress(ValueError):
                    event = json.loads(line)
                    if isinstance(event, dict) and event.get("event") == BeliefEvent.RECOGNIZED:
                        recognized.append(str(event.get("fact")))
        return {
            "status": result.status,
            "seconds": result.time_s,
            "summary": {
                "ticks": result.ticks,
                "time_s": result.time_s,
                "stop_reason": result.stop_reason,
                "recognized": recognized,
                "final_region": parts.world.truth().region,
                "warnings": [
                    *parts.warnings,
                    "run by another process, which ended before it reported",
                ],
            },
        }

    def _write(self, meta: dict[str, Any]) -> None:
        from ddp.scenario.results import write_json_atomic

        write_json_atomic(self.run_dir / "run.json", meta)

    def _write_failed(self, reason: str) -> None:
        state = self.loop.state
        meta = self._started() | {
            "seconds": state.time_s,
            "status": RunStatus.FAILED,
            "summary": {
                "ticks": state.tick,
                "time_s": state.time_s,
                "stop_reason": f"error: {reason}",
                "warnings": self.warnings,
            },
        }
        with contextlib.suppress(Exception):  # the disk is full: run.json stays "running"
            self._write(meta)

    def release(self) -> None:
        if self.directory is not None:
            self.directory.release()

    def discard(self) -> None:
        """Take apart a team that will not run (a trial build)."""
        try:
            for parts in self.robots:
                parts.close_logs()
        finally:
            self.world.close()
            self.release()


def build_team(
    scenario: Scenario,
    seed: int,
    run_dir: Path,
    noise: Noise | None = None,
    start: str | None = None,
    hooks: Iterable[Any] = (),
    recognize: bool = True,
    record: bool = True,
    on_event: Callable[[dict], None] | None = None,
    skip_sections: Iterable[str] = (),
) -> TeamParts:
    """Assemble a team run: the world with every robot, then each robot's loop."""
    if start is not None:
        raise InputError("--start", "with several robots, each [[robots]] entry names its start")
    load = load_sample()  # the machine's other work while the team is built
    skip = set(skip_sections)
    domain = scenario.domain
    sections = {
        name: section
        for name, section in domain.sections.items()
        if (scenario.section(name) is not None or any(name in r.sections for r in scenario.robots))
        and name not in skip
    }
    floor_plan = arena = load_arena(scenario.arena_file)
    entries = scenario.robots
    names = [r.name for r in entries]
    known = [s.name for s in floor_plan.starts]
    for r in entries:
        if r.start not in known:
            raise r.table.error(
                "start" if "start" in r.table.data else "name",
                f"no start pose named '{r.start}' in {scenario.arena_file} "
                f"(known: {', '.join(known) or 'none'})",
            )
    robot_scenarios = [robot_scenario(scenario, r) for r in entries]
    if domain.team is not None and domain.team.check is not None:
        domain.team.check(list(zip(names, robot_scenarios, strict=True)))
    if DELIBERATION not in skip:
        for sc, r in zip(robot_scenarios, entries, strict=True):
            try:
                _generate_problem(
                    sc, floor_plan, r.start, run_dir, robot_file("problem.pddl", r.name)
                )
            except InputError as exc:
                if exc.path != scenario.path or exc.line != 1:
                    raise  # located already (in the robot's entry, or another file)
                raise r.table.error(None, f"robot '{r.name}': {exc.message}") from None
    if noise is None:
        noise = replace(Noise(), **scenario.noise)
    for section in sections.values():
        if section.edit_world is not None:
            arena, noise = section.edit_world(scenario, arena, noise)
    world = World(arena, seed=seed, noise=noise, start=entries[0].start, name=entries[0].name)
    try:
        for r in entries[1:]:
            try:
                world.add_robot(r.name, start=r.start)
            except InputError as exc:
                raise r.table.error("start", exc.message) from None
        team = domain.team
        link = (
            TeamLink(
                {n: team.exports for n in names},
                LinkSettings(scenario.team.delay_s, scenario.team.loss),
                world.dt_s,
                seed,
            )
            if team is not None
            else None
        )
        members = []
        robots: list[Parts] = []
        for k, (sc, sim) in enumerate(zip(robot_scenarios, world.robots, strict=True)):
            parts, member = _robot(
                sc, sim, world, seed, k, run_dir, names, link, sections, skip, recognize, record
            )
            if on_event is not None:  # the robot's name on each of its events
                parts.loop.state.on_event = lambda e, n=sim.name: on_event({"robot": n, **e})
            robots.append(parts)
            members.append(member)
        for hook in hooks:
            robots[0].loop.add_hook(hook)
        team_loop = TeamLoop(world, members, link, processes=scenario.team.processes, load=load)
    except BaseException:
        world.close()
        raise
    warnings = list(scenario.warnings)
    if team is None:
        warnings.append(f"domain '{domain.name}' has no team variables: the robots do not talk")
    parts = TeamParts(scenario, world, robots, team_loop, run_dir, seed, warnings)
    team_loop.describe = parts.describe
    return parts


def _robot(
    sc: Scenario,
    sim: SimRobot,
    world: World,
    seed: int,
    k: int,
    run_dir: Path,
    names: list[str],
    link: TeamLink | None,
    sections: dict[str, Any],
    skip: set[str],
    recognize: bool,
    record: bool,
) -> tuple[Parts, Member]:
    """One robot's loop, as for a single robot (:func:`assemble_robot`), with the domain's
    team inventory and sensor filters, its own seed and files, and its side of the link."""
    team = sc.domain.team
    factory, perception_cls = behaviors_of(sc)
    if team is not None and sc.behaviors.module is None:
        factory = team.behaviors
    if team is not None and sc.behaviors.perception is None:
        perception_cls = team.perception
    name = sim.name
    extra = [*link.exports[name], *link.received_names(name)] if link is not None else []
    robot_seed = (seed + 1_000_003 * k) % 2**32
    floor_plan = load_arena(sc.arena_file)
    parts, perception = assemble_robot(
        sc,
        sim,
        floor_plan,
        run_dir,
        sections,
        skip,
        recognize,
        record,
        factory,
        perception_cls,
        robot_seed,
        sc.start,
        robot=name,
        extra_signals=extra,
    )
    parts.seed = seed
    member = None
    if team is not None:
        p = floor_plan.start(sc.start)
        setting = Setting(floor_plan, sim.spec, (p.x, p.y, p.heading_rad), robot_seed)
        member = team.member(setting, perception, name, names)
    return parts, Member(name, parts.loop, member)
