"""The deliberative part as one closed-loop hook: belief base, localization, recognition
bridge, planner and executor (paper Fig. 4), set up from a scenario's ``[deliberation]``.

```toml
[deliberation]
domain = "../../domains/pddl/office/domain.pddl"   # PDDL domain (relative to the folder)
problem = "problem.pddl"               # objects, initial state and (default) goal
goal = ["Delivered(letter1)"]          # optional: replaces the problem's goal
influence = "../../domains/pddl/office/influence.txt"
rules = ["../../domains/pddl/office/beliefs.lp"]   # belief-base rules
planner = "fast-downward"
plan_timeout_s = 20.0                  # wall-clock limit of one planner call
stop = true                            # stop the run when the goal is reached/unreachable
at_door_m = [0.6, 0.9]                 # localization: enter / leave radius around a door
corridor_margin_m = 0.3                # InCorridor when the pose re-enters the corridor (false: off)
[deliberation.timeouts]                # per operator schema, simulated seconds
go-in-rm = 40.0
[deliberation.on_failure]              # believed when an operator fails (time-out, ...)
go-in-rm = ["Blocked(?d)"]
```

Each tick, in this order: the dead-reckoning pose gives ``At(door)`` (asserted in the
belief base *and* in the online recognizer, so that ``holds At(?d) at t4`` can bind);
recognized occurrences (pushed by the recognition hook) become hypotheses, accepted or
rejected by the belief base's rules; any belief change wakes the executor, which may
change the operator and so the engine's influence. Belief events go to ``facts.jsonl``,
the executor's decisions to ``plan.jsonl``, each line as it happens.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ddp.beliefbase.atoms import Atom
from ddp.beliefbase.records import RECOGNIZED, Event, Source
from ddp.errors import InputError
from ddp.runtime.executor import Executor, ExecutorConfig, Planned
from ddp.runtime.operators import ground

_KEYS = {
    "domain",
    "problem",
    "goal",
    "influence",
    "rules",
    "planner",
    "plan_timeout_s",
    "stop",
    "at_door_m",
    "corridor_margin_m",
    "timeouts",
    "on_failure",
    "default_timeout_s",
    "max_replans",
}


@dataclass
class DeliberationConfig:
    """The ``[deliberation]`` section, paths resolved against the scenario folder."""

    domain: Path
    problem: Path
    influence: Path
    goal: list[str] | None = None
    rules: list[Path] = field(default_factory=list)
    planner: str = "fast-downward"
    plan_timeout_s: float | None = 20.0
    stop: bool = True
    at_door_m: tuple[float, float] = (0.6, 0.9)
    corridor_margin_m: float | None = 0.3  # InCorridor on re-entering; None: off
    executor: ExecutorConfig = field(default_factory=ExecutorConfig)

    @classmethod
    def from_scenario(cls, scenario: Any) -> DeliberationConfig:
        data = scenario.section("deliberation") or {}
        folder = scenario.folder

        def fail(key: str | None, message: str, table: str = "deliberation") -> InputError:
            line, col = scenario.key_location(table, key)
            return InputError(scenario.path, message, line, col)

        for key in data:
            if key not in _KEYS:
                raise fail(
                    key,
                    f"unknown key '{key}' in [deliberation] (known: {', '.join(sorted(_KEYS))})",
                )

        def path(key: str, required: bool = True) -> Path | None:
            if key not in data:
                if required:
                    raise fail(None, f"[deliberation] needs '{key}'")
                return None
            p = folder / str(data[key])
            if not p.exists():
                raise fail(key, f"{key} file '{data[key]}' not found")
            return p

        rules = []
        for r in data.get("rules", []):
            p = folder / str(r)
            if not p.exists():
                raise fail("rules", f"rules file '{r}' not found")
            rules.append(p)
        goal = data.get("goal")
        if isinstance(goal, str):
            goal = [goal]
        if goal is not None:
            for g in goal:
                try:
                    Atom.parse(str(g))
                except ValueError as exc:
                    raise fail("goal", f"bad goal {g!r}: {exc}") from None
        timeouts = data.get("timeouts", {})
        for k, v in timeouts.items():
            if not isinstance(v, int | float) or v <= 0:
                raise fail(
                    k,
                    f"time-out of {k} must be a positive number of seconds",
                    "deliberation.timeouts",
                )
        radius = data.get("at_door_m", [0.6, 0.9])
        if not (isinstance(radius, list) and len(radius) == 2 and 0 < radius[0] <= radius[1]):
            raise fail("at_door_m", "'at_door_m' must be [enter, leave] radii, 0 < enter <= leave")
        base = ExecutorConfig()
        executor = ExecutorConfig(
            timeouts_s={**base.timeouts_s, **{str(k): float(v) for k, v in timeouts.items()}},
            default_timeout_s=float(data.get("default_timeout_s", base.default_timeout_s)),
            failure_beliefs={
                str(k): [str(a) for a in (v if isinstance(v, list) else [v])]
                for k, v in data.get("on_failure", {}).items()
            },
            max_replans=int(data.get("max_replans", base.max_replans)),
        )
        limit = data.get("plan_timeout_s", 20.0)
        margin = data.get("corridor_margin_m", 0.3)
        if margin is not False and (not isinstance(margin, int | float) or margin < 0):
            raise fail("corridor_margin_m", "'corridor_margin_m' must be >= 0 (m) or false")
        return cls(
            domain=path("domain"),  # type: ignore[arg-type]
            problem=path("problem"),  # type: ignore[arg-type]
            influence=path("influence"),  # type: ignore[arg-type]
            goal=[str(g) for g in goal] if goal is not None else None,
            rules=rules,
            planner=str(data.get("planner", "fast-downward")),
            plan_timeout_s=float(limit) if limit else None,
            stop=bool(data.get("stop", True)),
            at_door_m=(float(radius[0]), float(radius[1])),
            corridor_margin_m=None if margin is False else float(margin),
            executor=executor,
        )


class ProblemPlanner:
    """Plans from believed atoms: the problem's objects and statics, the beliefs as the
    initial state, the executor's goals; every call timed (wall clock, logged)."""

    def __init__(self, domain: Path, problem: Path, planner: str, timeout_s: float | None) -> None:
        from ddp.planning import read_problem

        self.problem = read_problem(domain, problem)
        self.planner = planner
        self.timeout_s = timeout_s

    def goal_atoms(self) -> list[Atom]:
        from ddp.planning import goal_atoms

        return [Atom.from_pddl(g) for g in goal_atoms(self.problem)]

    def parameters(self, schema: str) -> list[str]:
        return [p.name for p in self.problem.action(schema).parameters]

    def __call__(self, believed: set[Atom], goals: list[Atom]) -> Planned:
        from ddp.planning import plan_problem, with_initial_state
        from ddp.planning.state import fluent_expression

        start = time.perf_counter()
        problem = with_initial_state(self.problem, believed)
        problem.clear_goals()
        for g in goals:
            expression = fluent_expression(problem, g)
            if expression is None:
                return Planned(
                    "error",
                    [],
                    self.planner,
                    time.perf_counter() - start,
                    f"goal {g} names something the problem does not know",
                )
            problem.add_goal(expression)
        result = plan_problem(problem, self.planner, self.timeout_s)
        if result.status == "error":  # a planner process failing once is not the answer
            result = plan_problem(problem, self.planner, self.timeout_s)
        steps = [ground(self.problem, a) for a in result.actions] if result.solved else []
        return Planned(
            result.status, steps, result.planner, time.perf_counter() - start, result.message
        )


class Deliberation:
    """The hook: localization → belief base ← recognition; belief changes → executor."""

    def __init__(
        self,
        config: DeliberationConfig,
        arena: Any,
        behavior_names: list[str],
        recognition: Any = None,
        plan_log: Any = None,
    ) -> None:
        from ddp.beliefbase.base import BeliefBase
        from ddp.beliefbase.localization import Door, DoorLocalizer
        from ddp.planning.state import initial_atoms, problem_vocabulary
        from ddp.runtime.influence import InfluenceMatrix

        self.config = config
        self.planner = ProblemPlanner(
            config.domain, config.problem, config.planner, config.plan_timeout_s
        )
        problem = self.planner.problem
        self.doors = [Door.from_arena(d) for d in arena.doors]
        door_facts = [Atom("DoorOf", (d.name, d.room)) for d in self.doors]
        self.belief_base = BeliefBase(config.rules, [*problem_vocabulary(problem), *door_facts])
        self._initial = [*initial_atoms(problem), *door_facts]
        self.localizer = DoorLocalizer(self.doors, *config.at_door_m)
        self.corridor = None
        if config.corridor_margin_m is not None and arena.corridor is not None:
            from ddp.runtime.region_localization import CorridorLocalizer

            self.corridor = CorridorLocalizer(arena.corridor, config.corridor_margin_m)
        self.matrix = InfluenceMatrix.load(
            config.influence, behaviors=behavior_names, operators=[a.name for a in problem.actions]
        )
        self.behavior_names = list(behavior_names)
        self.recognition = recognition
        if recognition is not None and hasattr(recognition, "listeners"):
            recognition.listeners.append(self.on_occurrence)
        self.plan_log = plan_log
        self.plan_events: list[dict] = []  # every plan.jsonl object, in order
        self.state: Any = None
        goals = config.goal if config.goal is not None else self.planner.goal_atoms()
        self.executor = Executor(
            beliefs=self,
            plan_fn=self.planner,
            goals=goals,
            influence=self._column,
            set_influence=self._set_influence,
            log=self._log_plan,
            config=config.executor,
            parameters=self.planner.parameters,
        )

    # -- what the executor sees of the beliefs (every change logged) ----------------------
    def atoms(self) -> list[Atom]:
        return self.belief_base.atoms()

    def assert_external(self, atom: Atom, time_s: float, source: Any = None) -> list[Event]:
        return self._changed(self.belief_base.assert_external(atom, time_s, source))

    def retract(self, atom: Atom, time_s: float, reason: str = "retracted") -> list[Event]:
        return self._changed(self.belief_base.retract(atom, time_s, reason))

    def beliefs_changed(self, events: list[Event]) -> list[Event]:
        """Changes made outside the loop (the live shell): logged, mirrored, executor told."""
        return self._changed(events)

    def _changed(self, events: list[Event]) -> list[Event]:
        for event in events:
            if event.event == RECOGNIZED:  # the recognition hook already logged it
                continue
            if self.state is not None:
                self.state.emit(event.to_json())
            self._mirror(event)
        if events:
            self.executor.notify()
        return events

    def _mirror(self, event: Event) -> None:
        """Belief changes of At(door) go to the recognizer too (``holds At(?d) at t4``)."""
        rec = getattr(self.recognition, "recognizer", None)
        if rec is None or self.state is None:
            return
        atom = Atom.parse(event.fact)
        if atom.predicate != "At":
            return
        tick = self.state.tick
        if event.event in ("asserted", "accepted"):
            rec.assert_fact(atom.predicate, atom.args, tick)
        elif event.event == "retracted":
            rec.retract_fact(atom.predicate, atom.args, max(tick - 1, 0))

    # -- the executor's outputs ----------------------------------------------------------
    def _column(self, schema: str) -> np.ndarray | None:
        try:
            return self.matrix.column(schema, self.behavior_names)
        except KeyError:
            return None

    def _set_influence(self, column: np.ndarray | None) -> None:
        if self.state is not None:
            self.state.engine.set_influence(column)

    def _log_plan(self, event: dict) -> None:
        event = {
            "time": round(float(event["time"]), 6),
            **{k: v for k, v in event.items() if k != "time"},
        }
        self.plan_events.append(event)
        if self.plan_log is not None:
            self.plan_log.write(event)
        if self.state is not None and self.state.on_event is not None:
            self.state.on_event(event)

    # -- hook ------------------------------------------------------------------------------
    def on_start(self, state: Any) -> None:
        self.state = state
        state.extras["deliberation"] = self
        # run.json lists the belief rules, so that `ddp shell RUN_DIR` decides as the run did
        base = Path(state.run_dir).resolve() if state.run_dir is not None else Path.cwd()
        rules = [os.path.relpath(p.resolve(), base) for p in self.config.rules]
        state.extras["run_meta"] = {"rules": rules}
        events = self.belief_base.seed(
            self._initial, 0.0, Source("domain", {"problem": self.planner.problem.name})
        )
        self._changed(events)
        rec = getattr(self.recognition, "recognizer", None)
        if rec is not None:
            for d in self.doors:
                rec.assert_fact("DoorOf", (d.name, d.room), 0)
        self._localize(0.0, state)
        self.executor.step(0.0)
        self._check_stop(0.0, state)

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        self._localize(time_s, state)
        self.executor.step(time_s)
        self._check_stop(time_s, state)

    def on_occurrence(self, occurrence: Any, state: Any) -> None:
        """A recognized chronicle: a hypothesis for the belief base."""
        chronicles = getattr(self.recognition, "chronicles", None)
        source = Source.from_occurrence(occurrence, chronicles=chronicles)
        try:
            atom = Atom.parse(occurrence.fact_atom())
        except ValueError:
            return
        time_s = float(occurrence.reported_tick or occurrence.tick) * state.world.dt_s
        events = self.belief_base.add_hypothesis(
            atom, time_s, source, valid_from=occurrence.fact_time
        )
        self._changed(events)

    def on_finish(self, state: Any) -> None:
        ex = self.executor
        status, reason = ex.status, ex.reason
        if status not in ("reached", "unreachable"):
            doing = f"; current operator {ex.operator.name}" if ex.operator is not None else ""
            status = "not reached"
            reason = f"the run ended at {state.time_s:.1f} s before the goal held{doing}"
        state.extras["summary"] = {
            "goal": [str(g) for g in ex.goals],
            "goal_status": status,
            "goal_reason": reason,
            "replans": ex.replans,
            "plan_seconds": [round(s, 4) for s in ex.plan_seconds],
        }
        if self.plan_log is not None:
            self.plan_log.close()

    def _localize(self, time_s: float, state: Any) -> None:
        pose = state.odometry_pose
        for change in self.localizer.update(pose):
            if change.kind == "assert":
                source = Source.localization(change.door, change.distance_m, tuple(pose))
                self.assert_external(change.atom, time_s, source)
            else:
                reason = f"localization: {change.distance_m:.2f} m from door {change.door}"
                self.retract(change.atom, time_s, reason)
        if self.corridor is not None and self.corridor.update(pose):
            where = {"region": "corridor", "pose": [round(float(v), 4) for v in pose]}
            self.assert_external(Atom("InCorridor"), time_s, Source("localization", where))

    def _check_stop(self, time_s: float, state: Any) -> None:
        status = self.executor.status
        if time_s <= state.extras.get("hold_until_s", -1.0):  # e.g. a new goal still to come
            return
        if self.config.stop and status in ("reached", "unreachable"):
            state.request_stop(f"goal {status}: {self.executor.reason}")

    # -- for the shell -------------------------------------------------------------------
    def goals(self) -> list[str]:
        return [str(g) for g in self.executor.goals]

    def plan(self) -> list[str]:
        return self.executor.plan_names()


def find_recognition(hooks: Iterable[Any]) -> Any:
    for hook in hooks:
        if hasattr(hook, "recognizer") and hasattr(hook, "listeners"):
            return hook
    return None


def hooks_from_scenario(scenario: Any, loop: Any) -> list[Any]:
    """The ``[deliberation]`` hook factory (registered in ``ddp.scenario.SECTION_HOOKS``)."""
    from ddp.runtime.loop import EventLog

    config = DeliberationConfig.from_scenario(scenario)
    run_dir = loop.state.run_dir
    plan_log = EventLog(Path(run_dir) / "plan.jsonl" if run_dir is not None else None)
    hook = Deliberation(
        config, loop.world.arena, loop.engine.behavior_names, find_recognition(loop.hooks), plan_log
    )
    return [hook]
