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
at_door_m = [0.6, 0.9]                 # the office domain's keys: door radii, corridor margin
corridor_margin_m = 0.3                # (parsed by the domain, see Domain.parse_localization)
[deliberation.timeouts]                # per operator schema, simulated seconds
go-in-rm = 40.0
[deliberation.on_failure]              # believed when an operator fails (time-out, ...)
go-in-rm = ["Blocked(?d)"]
# failure_tries = 2                    # tries on one failure belief before it is final
```

Each tick, after the recognition hook (registered first) has pushed the tick's
activations: recognized occurrences have become hypotheses, accepted or rejected by the
belief base's rules; then the domain's localization turns the pose estimate into beliefs
(the office: ``At(door)``, asserted in the belief base *and* in the online recognizer, so
that ``holds At(?d) at t4`` can bind); any belief change wakes the executor, which may
change the operator and so the engine's influence. Belief events go to ``facts.jsonl``,
the executor's decisions to ``plan.jsonl``, each line as it happens.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ddp.beliefbase.atoms import Atom, AtomError
from ddp.beliefbase.base import BeliefBase
from ddp.beliefbase.records import (
    ACCEPTED,
    ASSERTED,
    ENDED,
    RECOGNIZED,
    RETRACTED,
    Event,
    Source,
)
from ddp.executive.executor import (
    FINAL_GOAL_STATUSES,
    Executor,
    ExecutorConfig,
    GoalStatus,
    Planned,
)
from ddp.executive.localization import ChangeKind, Localization
from ddp.executive.operators import ground
from ddp.planning import goal_atoms, initial_atoms, plan_problem, read_problem, with_initial_state
from ddp.planning.result import PlanStatus
from ddp.planning.state import fluent_expression, problem_vocabulary
from ddp.runtime.events import EventLog
from ddp.runtime.influence import InfluenceMatrix
from ddp.tomlfile import Table, load_dataclass


@dataclass
class _Section:
    """The ``[deliberation]`` keys as written (types checked by ``load_dataclass``)."""

    domain: str
    problem: str
    influence: str
    goal: list[str] | str | None = None
    rules: list[str] = field(default_factory=list)
    planner: str = "fast-downward"
    plan_timeout_s: float | bool = 20.0
    stop: bool = True
    timeouts: dict[str, Any] = field(default_factory=dict)
    on_failure: dict[str, list[str] | str] = field(default_factory=dict)
    default_timeout_s: float = ExecutorConfig().default_timeout_s
    max_replans: int = ExecutorConfig().max_replans
    failure_tries: int = ExecutorConfig().failure_tries


@dataclass
class DeliberationConfig:
    """The ``[deliberation]`` section, paths resolved against the scenario folder.

    ``localization`` holds the domain's own keys of the section (the office: door radii
    and the corridor margin), parsed by the domain.
    """

    domain: Path
    problem: Path
    influence: Path
    goal: list[str] | None = None
    rules: list[Path] = field(default_factory=list)
    planner: str = "fast-downward"
    plan_timeout_s: float | None = 20.0
    stop: bool = True
    executor: ExecutorConfig = field(default_factory=ExecutorConfig)
    localization: Any = None

    @classmethod
    def from_table(
        cls,
        table: Table,
        folder: Path,
        default_timeouts_s: Mapping[str, float] | None = None,
        localization_keys: frozenset[str] = frozenset(),
        localization: Callable[[Table], Any] | None = None,
    ) -> DeliberationConfig:
        """Read and check the section; the domain's keys go to ``localization(table)``."""
        raw = load_dataclass(_Section, table, skip=localization_keys)

        def path(key: str, value: str) -> Path:
            p = folder / value
            if not p.exists():
                raise table.error(key, f"{key} file '{value}' not found")
            return p

        rules = []
        for r in raw.rules:
            p = folder / r
            if not p.exists():
                raise table.error("rules", f"rules file '{r}' not found")
            rules.append(p)
        goal = [raw.goal] if isinstance(raw.goal, str) else raw.goal
        for g in goal or ():
            try:
                Atom.parse(g)
            except ValueError as exc:
                raise table.error("goal", f"bad goal {g!r}: {exc}") from None
        domain = path("domain", raw.domain)
        _check_planner(table, raw.planner)
        parameters = _operator_parameters(domain)
        timeouts = table.sub("timeouts")
        for k, v in raw.timeouts.items():
            _check_operator(timeouts, k, parameters)
            if not _is_time(v):
                raise timeouts.error(k, f"time-out of {k} {_NOT_A_TIME}, not {v!r}")
        on_failure = table.sub("on_failure")
        failure_beliefs: dict[str, list[str]] = {}
        for k, v in raw.on_failure.items():
            _check_operator(on_failure, k, parameters)
            templates = [str(a) for a in (v if isinstance(v, list) else [v])]
            for template in templates:
                _check_failure_belief(on_failure, k, template, parameters[k])
            failure_beliefs[str(k)] = templates
        if not _is_time(raw.default_timeout_s):
            raise table.error(
                "default_timeout_s",
                f"'default_timeout_s' {_NOT_A_TIME}, not {raw.default_timeout_s!r}",
            )
        if raw.max_replans < 0:
            raise table.error("max_replans", "'max_replans' must be 0 or more")
        if raw.failure_tries < 1:
            raise table.error("failure_tries", "'failure_tries' must be at least 1")
        limit = raw.plan_timeout_s
        if limit is True or (limit is not False and not _is_time(limit)):
            raise table.error(
                "plan_timeout_s",
                f"'plan_timeout_s' {_NOT_A_TIME} (or false: no limit), not {limit!r}",
            )
        executor = ExecutorConfig(
            timeouts_s={
                **(default_timeouts_s or {}),
                **{str(k): float(v) for k, v in raw.timeouts.items()},
            },
            default_timeout_s=raw.default_timeout_s,
            failure_beliefs=failure_beliefs,
            max_replans=raw.max_replans,
            failure_tries=raw.failure_tries,
        )
        return cls(
            domain=domain,
            problem=path("problem", raw.problem),
            influence=path("influence", raw.influence),
            goal=goal,
            rules=rules,
            planner=raw.planner,
            plan_timeout_s=None if limit is False else float(limit),
            stop=raw.stop,
            executor=executor,
            localization=localization(table) if localization is not None else None,
        )


_NOT_A_TIME = "must be a positive number of seconds (finite, above 0)"


def _is_time(value: Any) -> bool:
    """A duration in seconds: a finite number above 0 (not a bool, not NaN)."""
    return (
        not isinstance(value, bool)
        and isinstance(value, int | float)
        and math.isfinite(value)
        and value > 0
    )


def _suggest(name: str, known: list[str]) -> str:
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _check_planner(table: Table, planner: str) -> None:
    """The planner is one the registry knows (``ddp plan --planner list``)."""
    from ddp.planning import list_planners

    names = list_planners()
    if planner not in names:
        raise table.error(
            "planner",
            f"unknown planner '{planner}'{_suggest(planner, names)}; available: {', '.join(names)}",
        )


def _operator_parameters(domain: Path) -> dict[str, list[str]]:
    """The domain's operator schemas and their parameter names (without ``?``)."""
    from ddp.planning import read_domain

    return {a.name: [p.name for p in a.parameters] for a in read_domain(domain).actions}


def _check_operator(table: Table, key: str, parameters: Mapping[str, list[str]]) -> None:
    if key not in parameters:
        known = list(parameters)
        raise table.error(
            key,
            f"'{key}' is not an operator of the domain{_suggest(key, known)}; "
            f"its operators: {', '.join(known)}",
        )


_VARIABLE = re.compile(r"\?[A-Za-z0-9_-]*")


def _check_failure_belief(table: Table, key: str, template: str, names: list[str]) -> None:
    """A failure belief of operator ``key``: an atom whose ``?name``s are its parameters."""
    params = ", ".join(f"?{n}" for n in names) or "none"
    for variable in _VARIABLE.findall(template):
        if variable[1:] not in names:
            raise table.error(
                key,
                f"failure belief {template!r} of {key}: '{variable}' is not a parameter "
                f"of {key} (its parameters: {params})",
            )
    try:
        Atom.parse(_VARIABLE.sub("x", template))
    except AtomError as exc:
        raise table.error(key, f"bad failure belief {template!r} of {key}: {exc}") from None


class ProblemPlanner:
    """Plans from believed atoms: the problem's objects and statics, the beliefs as the
    initial state, the executor's goals; every call timed (wall clock, logged)."""

    def __init__(self, domain: Path, problem: Path, planner: str, timeout_s: float | None) -> None:
        self.problem = read_problem(domain, problem)
        self.planner = planner
        self.timeout_s = timeout_s

    def goal_atoms(self) -> list[Atom]:
        return [Atom.from_pddl(g) for g in goal_atoms(self.problem)]

    def parameters(self, schema: str) -> list[str]:
        return [p.name for p in self.problem.action(schema).parameters]

    def __call__(self, believed: set[Atom], goals: list[Atom]) -> Planned:
        start = time.perf_counter()
        problem = with_initial_state(self.problem, believed)
        problem.clear_goals()
        for g in goals:
            expression = fluent_expression(problem, g)
            if expression is None:
                return Planned(
                    PlanStatus.ERROR,
                    [],
                    self.planner,
                    time.perf_counter() - start,
                    f"goal {g} names something the problem does not know",
                )
            problem.add_goal(expression)
        result = plan_problem(problem, self.planner, self.timeout_s)
        if result.status == PlanStatus.ERROR:  # a planner process failing once is not the answer
            result = plan_problem(problem, self.planner, self.timeout_s)
        steps = [ground(self.problem, a) for a in result.actions] if result.solved else []
        return Planned(
            PlanStatus(result.status),
            steps,
            result.planner,
            time.perf_counter() - start,
            result.message,
        )


class Deliberation:
    """The hook: localization → belief base ← recognition; belief changes → executor.

    ``localization`` is the domain's belief source from the pose estimate;
    ``recognition`` the online recognition hook, if the scenario has chronicles.
    """

    def __init__(
        self,
        config: DeliberationConfig,
        localization: Localization,
        behavior_names: list[str],
        recognition: Any = None,
        plan_log: EventLog | None = None,
    ) -> None:
        self.config = config
        self.planner = ProblemPlanner(
            config.domain, config.problem, config.planner, config.plan_timeout_s
        )
        problem = self.planner.problem
        self.localization = localization
        static = localization.static_facts()
        self.belief_base = BeliefBase(config.rules, [*problem_vocabulary(problem), *static])
        self._static = static
        self._initial = [*initial_atoms(problem), *static]
        self.matrix = InfluenceMatrix.load(
            config.influence, behaviors=behavior_names, operators=[a.name for a in problem.actions]
        )
        self.behavior_names = list(behavior_names)
        self.recognition = recognition
        if recognition is not None:
            recognition.listeners.append(self.on_occurrence)
        self.plan_log = plan_log
        self.plan_events: list[dict] = []  # every plan.jsonl object, in order
        self.state: Any = None
        self.hold_stop_until_s = -1.0  # e.g. a goal still to come from outside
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

    def assert_external(
        self, atom: Atom | str, time_s: float, source: Source | None = None
    ) -> list[Event]:
        return self._changed(self.belief_base.assert_external(atom, time_s, source))

    def retract(self, atom: Atom | str, time_s: float, reason: str = "retracted") -> list[Event]:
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
        """Belief changes of the localization's mirrored predicates (the office: At) go to
        the recognizer too, so that a chronicle can say ``holds At(?d) at t4``."""
        rec = getattr(self.recognition, "recognizer", None)
        if rec is None or self.state is None:
            return
        atom = Atom.parse(event.fact)
        if atom.predicate not in self.localization.mirrored:
            return
        tick = self.state.tick
        if event.event in (ASSERTED, ACCEPTED):
            rec.assert_fact(atom.predicate, atom.args, tick)
        elif event.event in (RETRACTED, ENDED):
            rec.retract_fact(atom.predicate, atom.args, max(tick - 1, 0))

    # -- the executor's outputs ----------------------------------------------------------
    def _column(self, schema: str) -> np.ndarray | None:
        if not self.matrix.has(schema):
            return None
        return self.matrix.column(schema, self.behavior_names)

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
        events = self.belief_base.seed(
            self._initial, 0.0, Source("domain", {"problem": self.planner.problem.name})
        )
        self._changed(events)
        rec = getattr(self.recognition, "recognizer", None)
        if rec is not None:
            for atom in self._static:
                rec.assert_fact(atom.predicate, atom.args, 0)
        self._localize(0.0, state)
        self.executor.step(0.0)
        self._check_stop(0.0, state)

    def on_tick(self, tick: int, time_s: float, state: Any) -> None:
        self._localize(time_s, state)
        self.executor.step(time_s)
        self._check_stop(time_s, state)

    def on_occurrence(self, occurrence: Any, state: Any) -> None:
        """A recognized chronicle: first the durative facts it ends (``ends F at P``:
        ``ended`` events, the executor sees them gone), then its fact as a hypothesis for
        the belief base (its atom was checked when the chronicle was loaded, so a parse
        error here is a bug)."""
        chronicles = getattr(self.recognition, "chronicles", None)
        source = Source.from_occurrence(occurrence, chronicles=chronicles)
        atom = Atom.parse(occurrence.fact_atom())
        dt_s = state.world.dt_s
        time_s = float(occurrence.reported_tick or occurrence.tick) * dt_s
        events: list[Event] = []
        ends = getattr(self.recognition, "ends", None)
        for end in ends(occurrence) if ends is not None else ():
            # a durative fact's span ends (``ends F(args) at P``), before the own fact starts
            fact = Atom(end.fact, end.args or ())
            events += self.belief_base.end(
                fact, time_s, source, round(end.tick * dt_s, 9), end.args is None
            )
        events += self.belief_base.add_hypothesis(
            atom, time_s, source, valid_from=occurrence.fact_time
        )
        self._changed(events)

    def on_finish(self, state: Any) -> None:
        if self.plan_log is not None:
            self.plan_log.close()

    def summary(self, state: Any) -> dict[str, Any]:
        """The goal's outcome for run.json's summary."""
        ex = self.executor
        status, reason = ex.status, ex.reason
        if status not in FINAL_GOAL_STATUSES:
            doing = f"; current operator {ex.operator.name}" if ex.operator is not None else ""
            status = GoalStatus.NOT_REACHED
            reason = f"the run ended at {state.time_s:.1f} s before the goal held{doing}"
        return {
            "goal": [str(g) for g in ex.goals],
            "goal_status": status,
            "goal_reason": reason,
            "replans": ex.replans,
            "plan_seconds": [round(s, 4) for s in ex.plan_seconds],
        }

    def run_meta(self, state: Any) -> dict[str, Any]:
        """run.json lists the belief rules, so that `ddp shell RUN_DIR` decides as the run did."""
        base = Path(state.run_dir).resolve() if state.run_dir is not None else Path.cwd()
        return {"rules": [os.path.relpath(p.resolve(), base) for p in self.config.rules]}

    def _localize(self, time_s: float, state: Any) -> None:
        changes = self.localization.update(state.odometry_pose, state.readings)
        state.pose_estimate = self.localization.pose_estimate
        for change in changes:
            if change.kind == ChangeKind.ASSERT:
                self.assert_external(change.atom, time_s, change.source)
            else:
                self.retract(change.atom, time_s, change.reason)

    def _check_stop(self, time_s: float, state: Any) -> None:
        status = self.executor.status
        if time_s <= self.hold_stop_until_s:
            return
        if self.config.stop and status in FINAL_GOAL_STATUSES:
            state.request_stop(f"goal {status}: {self.executor.reason}")

    # -- for the shell -------------------------------------------------------------------
    def goals(self) -> list[str]:
        return [str(g) for g in self.executor.goals]

    def plan(self) -> list[str]:
        return self.executor.plan_names()
