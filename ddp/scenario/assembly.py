"""Assembly: a scenario's world, engine, recorder, recognizer, deliberation and the
domain's hooks, put together into one closed loop (:class:`Parts`), then run.

The order is the data flow: the domain's world edits (e.g. a closed door) → the world →
the behaviors and their sensor filters → the engine → the recorder → the online
recognizer → the deliberation (belief base, planner, executor) → the domain's hooks.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ddp.errors import OUTPUT_ERRNOS, DDPError, InputError, OutputError
from ddp.executive.deliberation import Deliberation, DeliberationConfig
from ddp.executive.localization import Setting
from ddp.runfiles import robot_file
from ddp.runtime.behavior import BehaviorDefinitionError
from ddp.runtime.engine import Engine
from ddp.runtime.events import EventLog
from ddp.runtime.loop import ClosedLoop, LoopResult, RunStatus, graceful_interrupts
from ddp.runtime.recognition_hook import RecognitionHook
from ddp.runtime.recorder import Recorder
from ddp.scenario.config import Scenario, import_named
from ddp.scenario.rundir import RunDirectory
from ddp.sim.arena import load_arena
from ddp.sim.robot import Noise
from ddp.sim.world import World

DELIBERATION = "deliberation"


def _import(scenario: Scenario, spec: str, key: str, attr_key: str | None = None) -> Any:
    """``module:attr`` or a ``file.py:attr`` relative to the scenario folder; errors point
    at ``key`` (the module) or ``attr_key`` (the attribute, if it has a key of its own)."""
    table = scenario.table("behaviors")
    module_name, _, attr = spec.partition(":")
    if module_name.endswith(".py"):
        file = scenario.folder / module_name
        mod_spec = importlib.util.spec_from_file_location(f"_ddp_scenario_{file.stem}", file)
        if mod_spec is None or mod_spec.loader is None or not file.exists():
            raise table.error(key, f"cannot load behaviors file '{module_name}'")
        module = importlib.util.module_from_spec(mod_spec)
        mod_spec.loader.exec_module(module)
    else:
        module = import_named(module_name, table, key)
    if not attr:
        return module
    if not hasattr(module, attr):
        raise table.error(attr_key or key, f"'{module_name}' has no '{attr}'")
    return getattr(module, attr)


def behaviors_of(scenario: Scenario) -> tuple[Callable[..., list], Callable[..., Any] | None]:
    """The behavior factory and the perception class: the scenario's, else the domain's."""
    b = scenario.behaviors
    factory = scenario.domain.behaviors
    if b.module is not None or b.factory is not None:
        if b.module is None or b.factory is None:
            key = "factory" if b.factory is None else "module"
            raise scenario.table("behaviors").error(
                None,
                f"[behaviors] names a {'module' if key == 'factory' else 'factory'}: "
                f"give '{key}' too",
            )
        factory = _import(scenario, f"{b.module}:{b.factory}", "module", "factory")
    perception = scenario.domain.perception
    if b.perception is not None:
        perception = _import(scenario, b.perception, "perception") if b.perception else None
    return factory, perception


@dataclass
class Parts:
    """The assembled closed loop of a scenario, before it runs."""

    scenario: Scenario
    world: World
    engine: Engine
    loop: ClosedLoop
    run_dir: Path
    seed: int
    recognition: RecognitionHook | None = None
    deliberation: Deliberation | None = None
    warnings: list[str] = field(default_factory=list)

    directory: RunDirectory | None = None  # the claimed, locked run directory

    def run(
        self, seconds: float | None = None, progress: Callable[[int, int], None] | None = None
    ) -> tuple[LoopResult, dict]:
        """Run the loop for ``seconds`` of simulated time (default: the scenario's) and
        write run.json: first with status ``running``, at the end with the outcome (each
        time atomically). Ctrl-C, however often, ends the run with run.json written. An
        output that cannot be written (a full disk) is an :class:`OutputError` naming
        what was kept; any other error that ends the run (a :class:`DDPError` found
        mid-run, a bug) writes run.json with status ``failed`` and the error as its
        ``stop_reason``, then propagates (the logs so far stay). The loop result and
        run.json's content."""
        from ddp.scenario.results import write_run_json, write_run_started

        secs = float(seconds if seconds is not None else self.scenario.seconds)
        state = self.loop.state
        with graceful_interrupts(state):
            try:
                write_run_started(self)
                result = self.loop.run(secs, progress=progress)
                state.finishing = True
                return result, write_run_json(self, result)
            except OSError as exc:
                if exc.errno not in OUTPUT_ERRNOS:
                    self._write_failed(_reason(exc))
                    raise
                raise OutputError.from_os_error(exc, self.run_dir, self._failed(exc)) from exc
            except Exception as exc:  # a DDPError mid-run (bad input found late), a bug
                self._write_failed(_reason(exc))
                raise

    def _write_failed(self, reason: str) -> None:
        """run.json with status ``failed`` and ``reason`` (its stop reason), if it can be
        written; the hooks' summaries too when they can still be taken."""
        from ddp.scenario.results import write_json_atomic, write_run_json

        state = self.loop.state
        result = LoopResult(state.tick, state.time_s, RunStatus.FAILED, f"error: {reason}", {})
        try:
            write_run_json(self, result)
        except Exception:  # a hook's summary failed too: the outcome alone
            meta = {
                "scenario": self.scenario.name,
                "seed": self.seed,
                "seconds": state.time_s,
                "status": RunStatus.FAILED,
                "summary": {
                    "ticks": state.tick,
                    "time_s": state.time_s,
                    "stop_reason": result.stop_reason,
                    "warnings": self.warnings,
                },
            }
            with contextlib.suppress(Exception):  # the disk is full: run.json stays "running"
                write_json_atomic(self.run_dir / "run.json", meta)

    def _failed(self, exc: OSError) -> str:
        """After an output error: run.json says ``failed`` if it still can be written;
        what the run directory keeps, for the message."""
        self._write_failed(exc.strerror or str(exc))
        kept = [
            name
            for name in (
                "activations.parquet",
                "activations.arrows",
                "truth.parquet",
                "truth.arrows",
                "facts.jsonl",
                "plan.jsonl",
                "run.json",
            )
            if (self.run_dir / name).is_file()
        ]
        return f"the records before it are kept in {self.run_dir} ({', '.join(kept)})"

    def release(self) -> None:
        """Unlock the run directory (after the run and its pictures)."""
        if self.directory is not None:
            self.directory.release()

    def discard(self) -> None:
        """Take apart a loop that will not run (a trial build): close the world and the
        event logs, release the directory."""
        try:
            self.close_logs()
        finally:
            self.world.close()
            self.release()

    def close_logs(self) -> None:
        """Close the event log and the plan log (a loop that will not run)."""
        self.loop.state.events.close()
        if self.deliberation is not None and self.deliberation.plan_log is not None:
            self.deliberation.plan_log.close()

    def ticks(self, seconds: float | None = None) -> int:
        secs = float(seconds if seconds is not None else self.scenario.seconds)
        return round(secs / self.world.dt_s)


def _reason(exc: BaseException) -> str:
    """An error that ended a run, for run.json: a DD&P error as the CLI reports it."""
    if isinstance(exc, DDPError):
        return str(exc)
    if isinstance(exc, OSError):
        return exc.strerror or str(exc)
    return f"{type(exc).__name__}: {exc}"


def build(
    scenario: Scenario,
    seed: int,
    run_dir: Path,
    noise: Noise | None = None,
    start: str | None = None,
    hooks: Iterable[Any] = (),
    recognize: bool = True,
    record: bool = True,
    clock: Callable[[], float] | None = None,
    on_event: Callable[[dict], None] | None = None,
    skip_sections: Iterable[str] = (),
) -> Parts:
    """Assemble world, engine, recorder, recognizer, deliberation and the domain's hooks.

    ``skip_sections`` leaves sections out, e.g. ``("deliberation", "faults")`` runs the
    behaviors with the deliberative part unplugged.
    """
    if scenario.robots:
        from ddp.scenario.team import build_team

        return build_team(  # type: ignore[return-value]
            scenario, seed, run_dir, noise, start, hooks, recognize, record, on_event, skip_sections
        )
    skip = set(skip_sections)
    domain = scenario.domain
    sections = {
        name: section
        for name, section in domain.sections.items()
        if scenario.section(name) is not None and name not in skip
    }
    arena = floor_plan = load_arena(scenario.arena_file)  # the plan the robot is given
    _check_start(scenario, floor_plan, start)
    start = start or scenario.start
    if DELIBERATION not in skip:
        _generate_problem(scenario, arena, start, run_dir)
    if noise is None:
        noise = replace(Noise(), **scenario.noise)
    for section in sections.values():
        if section.edit_world is not None:
            arena, noise = section.edit_world(scenario, arena, noise)
    factory, perception_cls = behaviors_of(scenario)
    world = World(arena, seed=seed, noise=noise, start=start)
    try:
        parts, _ = assemble_robot(
            scenario,
            world,
            floor_plan,
            run_dir,
            sections,
            skip,
            recognize,
            record,
            factory,
            perception_cls,
            seed,
            start,
            clock=clock,
        )
        parts.loop.state.on_event = on_event
        for hook in hooks:
            parts.loop.add_hook(hook)
    except BaseException:
        world.close()
        raise
    return parts


def assemble_robot(
    scenario: Scenario,
    sim: Any,
    floor_plan: Any,
    run_dir: Path,
    sections: dict[str, Any],
    skip: set[str],
    recognize: bool,
    record: bool,
    factory: Callable[..., list],
    perception_cls: Callable[..., Any] | None,
    seed: int,
    start: str,
    robot: str | None = None,
    extra_signals: Iterable[str] = (),
    clock: Callable[[], float] | None = None,
) -> tuple[Parts, Any]:
    """One robot's closed loop on ``sim`` (the world of a single robot, or one
    :class:`~ddp.sim.world.SimRobot` of a team): its behaviors and sensor filters (seeded
    by ``seed``), engine, recorder (``extra_signals`` after the activations), event log,
    recognizer, deliberation (from the pose ``start``) and the domain's hooks; ``robot``
    names its files. The parts and the perception."""
    dt_s = sim.dt_s
    perception = (
        perception_cls(spec=sim.spec, seed=seed, dt_s=dt_s) if perception_cls is not None else None
    )
    try:
        engine = Engine(factory(**scenario.behaviors.params), perception, dt_s=dt_s)
    except BehaviorDefinitionError as exc:
        raise _behaviors_error(scenario, exc) from None
    run_dir.mkdir(parents=True, exist_ok=True)
    recorder = (
        Recorder(
            run_dir,
            [*engine.behavior_names, *extra_signals],
            [r.name for r in sim.arena.rooms],
            robot=robot,
        )
        if record
        else None
    )
    loop = ClosedLoop(
        sim,
        engine,
        recorder,
        events=EventLog(run_dir / robot_file("facts.jsonl", robot)),
        run_dir=run_dir,
        scenario=scenario,
        clock=clock,
    )
    parts = Parts(scenario, sim, engine, loop, run_dir, seed, warnings=list(scenario.warnings))
    if recognize and scenario.chronicles:
        parts.recognition = RecognitionHook(scenario.chronicles, engine.behavior_names, dt_s)
        loop.add_hook(parts.recognition)
    if scenario.section(DELIBERATION) is not None and DELIBERATION not in skip:
        p = floor_plan.start(start)
        setting = Setting(floor_plan, sim.spec, (p.x, p.y, p.heading_rad), seed)
        parts.deliberation = _deliberation(
            scenario, loop, parts.recognition, setting, robot_file("plan.jsonl", robot)
        )
        loop.add_hook(parts.deliberation)
    for name, section in sections.items():
        if section.hooks is not None and scenario.section(name) is not None:
            for hook in section.hooks(scenario, loop):
                loop.add_hook(hook)
    return parts, perception


def _behaviors_error(scenario: Scenario, exc: BehaviorDefinitionError) -> InputError:
    """At the parameter's line for an unknown ``[behaviors.params.NAME]`` key, else at
    ``[behaviors]``."""
    for behavior, params in scenario.behaviors.params.items():
        for key in params:
            if str(exc) == f"{behavior}: unknown parameter '{key}'":
                return scenario.table(f"behaviors.params.{behavior}").error(
                    key, f"behaviors: {exc}"
                )
    return scenario.table("behaviors").error(None, f"behaviors: {exc}")


def _check_start(scenario: Scenario, arena: Any, start: str | None) -> None:
    """The start pose exists: an error at scenario.toml's ``start`` (or ``--start``)."""
    name = start or scenario.start
    names = [s.name for s in arena.starts]
    if name in names or (name == "default" and names):
        return
    message = f"no start pose named '{name}' in {scenario.arena_file} (known: {', '.join(names) or 'none'})"
    if start is not None:
        raise InputError("--start", message)
    raise scenario.table("arena").error("start", message)


def _generate_problem(
    scenario: Scenario, arena: Any, start: str, run_dir: Path, file_name: str = "problem.pddl"
) -> None:
    """A [deliberation] without a problem: the domain makes one from the floor plan
    (written to the run directory as ``file_name``, so the run shows what it planned on)."""
    table = scenario.table(DELIBERATION)
    if not table.present or "problem" in table.data:
        return
    make = scenario.domain.generate_problem
    if make is None:
        raise table.error(None, "[deliberation] needs 'problem' (this domain makes none)")
    text = make(scenario, arena, start)  # bad input fails here, before anything is written
    run_dir.mkdir(parents=True, exist_ok=True)
    path = (run_dir / file_name).resolve()
    path.write_text(text, encoding="utf-8")
    scenario.override(DELIBERATION, "problem", str(path))


def deliberation_config(scenario: Scenario) -> DeliberationConfig:
    """The ``[deliberation]`` section read with the scenario's domain's defaults and keys."""
    domain = scenario.domain
    return DeliberationConfig.from_table(
        scenario.table(DELIBERATION),
        scenario.folder,
        default_timeouts_s=domain.operator_timeouts_s,
        localization_keys=domain.localization_keys,
        localization=domain.parse_localization,
    )


def _deliberation(
    scenario: Scenario,
    loop: ClosedLoop,
    recognition: RecognitionHook | None,
    setting: Setting,
    plan_file: str = "plan.jsonl",
) -> Deliberation:
    config = deliberation_config(scenario)
    make_localization = scenario.domain.localization
    if make_localization is None:
        raise scenario.table(DELIBERATION).error(
            None, f"domain '{scenario.domain.name}' has no localization to deliberate with"
        )
    run_dir = loop.state.run_dir
    plan_log = EventLog(Path(run_dir) / plan_file if run_dir is not None else None)
    return Deliberation(
        config,
        make_localization(setting, config.localization),
        loop.engine.behavior_names,
        recognition,
        plan_log,
    )


def trial_build(scenario: Scenario, seed: int | None = None, **overrides: Any) -> list[str]:
    """Assemble the closed loop once in a temporary directory and take it apart again:
    every error :func:`build` raises is raised here, and nothing is written where the run
    will be (``ddp check``, and a run that replaces an earlier one). The warnings."""
    trial = scenario.copy()
    overrides["record"] = False
    with tempfile.TemporaryDirectory(prefix="ddp-trial-") as tmp:
        parts = build(trial, scenario.seed if seed is None else seed, Path(tmp), **overrides)
        parts.discard()
    return parts.warnings


def check_scenario(path: str | Path) -> str:
    """``ddp check scenario.toml``: exactly what ``ddp run`` validates before its first
    tick (the file, the domain's sections, the arena, the start pose, the behaviors and
    their parameters, the chronicles, the deliberation), by assembling the loop once."""
    from ddp.scenario.config import load_scenario

    scenario = load_scenario(path)
    trial_build(scenario)
    arena = load_arena(scenario.arena_file)
    return f"scenario '{scenario.name}', arena '{arena.name}'"
