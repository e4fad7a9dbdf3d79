"""Plan-as-advice execution (paper Sec. 5): the current operator biases behaviors, nothing more.

The executor holds a plan (ground operators) and picks the operator to execute now from
the belief base. Its influence column ``I_{b,op}`` goes to the engine
(``engine.set_influence``), which adds ``OCT_b = |I_b,op| (sign⁺(I_b,op) − α_b)`` to every
behavior's activation dynamics; the executor never touches an actuator. The rules:

- **done**: an operator is finished when its effects hold in the belief base;
- **current**: after the plan step last finished (or skipped), the latest step from which
  the rest of the plan runs from the current beliefs and reaches the goal (a triangle-table
  reading: steps before it are **skipped**, they are not needed any more — opportunism);
  once current, an operator stays current while it runs, even when its own preconditions
  stop holding (going through a door ends being at it) — unless all the preconditions it
  consumes are gone and its effects did not come (it "went elsewhere");
- **symbolic** operators (a zero influence column, e.g. ``deliver``) are carried out by
  asserting their effects once their preconditions hold (source ``executor``);
- **replan** on a time-out of the current operator (per schema, simulated seconds), when
  the plan is done but the goal is not, when a goal is added, and on a serious change:
  the rest of the plan, run forward from the beliefs, no longer reaches the goal.

Nothing here runs every tick except a time comparison: the choice is recomputed only
when the belief base changed (``notify``) or a time-out fires. Planning is synchronous
(simulation time stands still); its wall time is logged. Every decision is an event
(``plan.jsonl``: time, event, reason, ...), handed to ``log`` as it happens.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Protocol

import numpy as np

from ddp.beliefbase.atoms import Atom
from ddp.beliefbase.records import Source
from ddp.executive.operators import GroundOperator, project
from ddp.planning.result import PlanStatus


class PlanEvent(StrEnum):
    """The kinds of ``plan.jsonl`` events, one per executor decision."""

    PLAN = "plan"
    """A planner call and its result (status, plan, wall seconds)."""
    OPERATOR = "operator"
    """An operator became current; its influence column goes to the engine."""
    SKIP = "skip"
    """A plan step was not needed any more (its effects hold, or a later step runs)."""
    DONE = "done"
    """The current operator finished: its effects hold in the belief base."""
    REPLAN = "replan"
    """The plan was dropped (time-out, serious change, new goal); a plan event follows."""
    GOAL_REACHED = "goal_reached"
    """Every goal atom is believed."""
    GOAL_UNREACHABLE = "goal_unreachable"
    """No plan reaches the goal from the beliefs, or the replanning budget ran out."""


class GoalStatus(StrEnum):
    """Where the executor stands with its goals (``run.json``'s ``goal_status``)."""

    IDLE = "idle"
    """Not started yet."""
    RUNNING = "running"
    """A plan is being executed."""
    REACHED = "reached"
    """The goals are believed to hold."""
    UNREACHABLE = "unreachable"
    """The executor gave up: no plan, or too many replans."""
    NOT_REACHED = "not reached"
    """The run ended while the executor was still working on the goals."""


FINAL_GOAL_STATUSES = frozenset({GoalStatus.REACHED, GoalStatus.UNREACHABLE})


DEFAULT_TIMEOUT_S = 30.0


@dataclass(frozen=True)
class Planned:
    """What a planner call returned: ``actions`` as ground operators when solved."""

    status: PlanStatus
    steps: list[GroundOperator]
    planner: str
    seconds: float
    message: str = ""

    @property
    def solved(self) -> bool:
        return self.status == PlanStatus.SOLVED


class Beliefs(Protocol):
    """The part of the belief base the executor uses."""

    def atoms(self) -> list[Atom]: ...

    def assert_external(self, atom: Atom, time_s: float, source: Source | None = None) -> list: ...

    def retract(self, atom: Atom, time_s: float, reason: str = "retracted") -> list: ...


PlanFn = Callable[[set[Atom], list[Atom]], Planned]


@dataclass
class Failure:
    """A belief that came from a failed operator (e.g. ``Blocked(doore)`` after
    ``go-in-rm(roome, doore)`` timed out): a hypothesis with its evidence.

    It is retracted (``disproved``) when the failed operator's effects come about after
    all, and retried (retracted, the operator tried again) up to ``failure_tries`` times.
    """

    atom: Atom
    operator: str
    disproved_by: frozenset[Atom]
    since_s: float
    tries: int = 1


@dataclass
class ExecutorConfig:
    # per operator schema; the domain supplies defaults (see ddp.executive.domain.Domain)
    timeouts_s: Mapping[str, float] = field(default_factory=dict)
    default_timeout_s: float = DEFAULT_TIMEOUT_S
    # when an operator of a schema fails (time-out, went elsewhere), believe these atoms
    # (``?name`` = the operator's parameter of that name), e.g. ``Blocked(?d)``
    failure_beliefs: Mapping[str, Sequence[str]] = field(default_factory=dict)
    max_replans: int = 12
    # how often an operator may fail on the same failure belief before it is final: a
    # failure belief is a hypothesis, retracted to try again after the other goals
    failure_tries: int = 2

    def timeout_for(self, schema: str) -> float:
        return float(self.timeouts_s.get(schema, self.default_timeout_s))


class Executor:
    """Chooses the current operator of a plan from the beliefs; see the module docstring.

    ``plan_fn(believed, goals)`` plans (synchronously); ``influence(schema)`` is the
    operator's column aligned with the engine's behaviors; ``set_influence`` passes it on
    (None when no operator runs); ``log(event)`` receives each plan.jsonl object.
    """

    def __init__(
        self,
        beliefs: Beliefs,
        plan_fn: PlanFn,
        goals: Iterable[Atom | str],
        influence: Callable[[str], np.ndarray | None],
        set_influence: Callable[[np.ndarray | None], None],
        log: Callable[[dict], None],
        config: ExecutorConfig | None = None,
        parameters: Callable[[str], Sequence[str]] | None = None,
    ) -> None:
        self.beliefs = beliefs
        self.plan_fn = plan_fn
        self.goals: list[Atom] = [Atom.parse(g) for g in goals]
        self.influence = influence
        self.set_influence = set_influence
        self.log = log
        self.config = config or ExecutorConfig()
        self.parameters = parameters
        self.steps: list[GroundOperator] = []
        self.index = 0  # first step not yet finished or skipped
        self.current: int | None = None
        self.since_s = 0.0
        self.status = GoalStatus.IDLE
        self.reason = ""
        self.replans = 0
        self.plan_seconds: list[float] = []
        self.failed: dict[Atom, Failure] = {}  # atoms believed because an operator failed
        self.tries: dict[Atom, int] = {}  # how often each failure belief came about
        self.deferred: list[Atom] = []  # goals set aside while failure beliefs hold
        self._dirty = True
        self._pending: list[str] = []  # replan reasons waiting for the next step
        self._asserting = False

    # -- inputs --------------------------------------------------------------------------
    def notify(self) -> None:
        """The belief base changed: recompute the current operator at the next step."""
        if not self._asserting:
            self._dirty = True

    def add_goal(self, goal: Atom | str, time_s: float) -> None:
        """A new goal (e.g. from outside): replan at the next step."""
        atom = Atom.parse(goal)
        if atom not in self.goals:
            self.goals.append(atom)
        self._pending.append(f"new goal {atom}")
        if self.status in FINAL_GOAL_STATUSES:
            self.status = GoalStatus.RUNNING
        self._dirty = True

    # -- the step ------------------------------------------------------------------------
    def step(self, time_s: float) -> None:
        """Called every tick: cheap unless the beliefs changed or a time-out fired."""
        if self.status == GoalStatus.UNREACHABLE and self._dirty and self.failed:
            # unreachable because of a failure belief: disproved, the goals are back
            self._dirty = False
            if self._disprove(time_s, set(self.beliefs.atoms())):
                self.status = GoalStatus.RUNNING
                self._pending.append("a failure belief was disproved")
        if self.status in FINAL_GOAL_STATUSES:
            return
        if self.current is not None and not self._dirty and not self._pending:
            op = self.steps[self.current]
            if time_s - self.since_s <= self.config.timeout_for(op.schema):
                return
            self._timeout(op, time_s)
        elif not self._dirty and not self._pending:
            return
        self._dirty = False
        for _ in range(len(self.steps) + self.config.max_replans + 4):
            if not self._decide(time_s):
                break

    @property
    def failures(self) -> list[Atom]:
        """The failure beliefs held now, oldest first."""
        return list(self.failed)

    def _decide(self, time_s: float) -> bool:
        """One decision; True when something changed that needs another look."""
        believed = set(self.beliefs.atoms())
        if self.failed and self._disprove(time_s, believed):
            return True
        if self.deferred and self._active_goals_hold(believed):
            return self._retry(time_s, "the other goals hold")
        if self._pending:
            reason = "; ".join(self._pending)
            self._pending.clear()
            return self._replan(time_s, reason, believed, first=not self.plan_seconds)
        if self._goal_holds(believed):
            if self.current is not None:
                op = self.steps[self.current]
                self._stop_operator(time_s, believed, finished=op.add <= believed)
            for k in range(self.index, len(self.steps)):  # opportunism: the rest is not needed
                self._skip(time_s, self.steps[k], believed, None)
            self.index = len(self.steps)
            self.status = GoalStatus.REACHED
            self.reason = "goal holds: " + ", ".join(map(str, self.goals))
            self.log({"time": time_s, "event": PlanEvent.GOAL_REACHED, "reason": self.reason})
            return False
        if not self.steps:
            return self._replan(time_s, "initial plan", believed, first=True)
        # the current operator done?
        if self.current is not None:
            op = self.steps[self.current]
            if op.effects_hold(believed):
                self._stop_operator(time_s, believed, finished=True)
                return True
        # opportunism: a later step from which the rest runs
        start = self.index if self.current is None else self.current + 1
        jump = self._latest_runnable(start, believed)
        if jump is not None:
            if self.current is not None:  # its main effects came about: done, not skipped
                achieved = self.steps[self.current].add <= believed
                self._stop_operator(time_s, believed, finished=achieved)
            for k in range(self.index, jump):
                self._skip(time_s, self.steps[k], believed, jump)
            self.index = jump
            return self._start(time_s, jump, believed)
        if self.current is not None:
            op = self.steps[self.current]
            gone = self._went_elsewhere(op, believed)
            if gone is not None:
                self._stop_operator(time_s, believed, finished=False)
                self._believe_failure(op, time_s)
                return self._replan(time_s, f"serious change: {gone}", set(self.beliefs.atoms()))
            rest = self._reaches_goal(self.steps[self.current + 1 :], op.apply(believed))
            if rest is not None:
                return self._replan(time_s, f"serious change: {rest}", believed)
            return False
        if self.index >= len(self.steps):
            missing = [str(g) for g in self._active_goals() if g not in believed]
            return self._replan(
                time_s, f"plan done but goal not reached: {', '.join(missing)}", believed
            )
        step = self.steps[self.index]
        why = self._reaches_goal(self.steps[self.index :], believed)
        return self._replan(time_s, f"serious change: {why or step.name + ' cannot run'}", believed)

    # -- helpers -------------------------------------------------------------------------
    def _goal_holds(self, believed: set[Atom]) -> bool:
        return all(g in believed for g in self.goals)

    def _active_goals(self) -> list[Atom]:
        return [g for g in self.goals if g not in self.deferred]

    def _active_goals_hold(self, believed: set[Atom]) -> bool:
        return all(g in believed for g in self._active_goals())

    # -- failure beliefs as hypotheses ---------------------------------------------------
    def _disprove(self, time_s: float, believed: set[Atom]) -> bool:
        """Retract failure beliefs whose failed operator's effects hold after all (the
        robot got into the room whose door was believed blocked)."""
        gone = [f for f in self.failed.values() if f.disproved_by and f.disproved_by <= believed]
        for f in gone:
            del self.failed[f.atom]
            held = ", ".join(map(str, sorted(f.disproved_by)))
            self._retract_failure(f, time_s, f"disproved: {held} holds")
        if gone and self.deferred:  # what was set aside may be reachable again
            self.deferred.clear()
            self._pending.append("a failure belief was disproved")
        return bool(gone)

    def _retract_failure(self, f: Failure, time_s: float, reason: str) -> None:
        self._asserting = True
        try:
            self.beliefs.retract(f.atom, time_s, reason)
        finally:
            self._asserting = False

    def _final_failures(self) -> str:
        return "; ".join(
            f"{f.operator} failed {f.tries} time{'s' if f.tries > 1 else ''} ({f.atom})"
            for f in self.failed.values()
        )

    def _retryable(self) -> list[Failure]:
        return [f for f in self.failed.values() if f.tries < self.config.failure_tries]

    def _retry(self, time_s: float, why: str) -> bool:
        """Retract the failure beliefs that have tries left and plan for every goal again;
        without any, the deferred goals are unreachable."""
        retry = self._retryable()
        if not retry and self.failed:
            goals = ", ".join(map(str, self.deferred)) or ", ".join(map(str, self.goals))
            return self._unreachable(
                time_s, f"{goals} unreachable: {self._final_failures() or why}"
            )
        for f in retry:
            del self.failed[f.atom]
            self._retract_failure(
                f, time_s, f"retry {f.tries + 1} of {self.config.failure_tries}: {why}"
            )
        names = ", ".join(str(f.atom) for f in retry)
        self.deferred.clear()
        self._pending.append(f"{why}: retrying without {names}" if retry else why)
        return True

    def _defer(self, time_s: float, reason: str, believed: set[Atom]) -> bool:
        """No plan for every goal while failure beliefs hold: plan for all but one goal (the
        others' errands first); True if such a plan was found and taken."""
        active = [g for g in self._active_goals() if g not in believed]
        if len(active) < 2:
            return False
        for g in reversed(active):
            trial = [x for x in self._active_goals() if x != g]
            result = self.plan_fn(believed, trial)
            self.plan_seconds.append(result.seconds)
            if result.solved:
                self.deferred.append(g)
                failing = ", ".join(map(str, self.failed))
                self._log_plan(
                    time_s, f"{reason}; deferred {g} while believing {failing}", result, trial
                )
                self.steps, self.index, self.current = list(result.steps), 0, None
                self.status = GoalStatus.RUNNING
                return True
        return False

    def _reaches_goal(self, steps: Sequence[GroundOperator], state: set[Atom]) -> str | None:
        """None if ``steps`` run from ``state`` and reach the goal, else why not."""
        broken = project(steps, state)
        if broken is not None:
            i, missing = broken
            return f"{steps[i].name} needs {', '.join(missing)}"
        for s in steps:
            state = s.apply(state)
        missing = [str(g) for g in self._active_goals() if g not in state]
        return f"the plan no longer reaches {', '.join(missing)}" if missing else None

    @staticmethod
    def _went_elsewhere(op: GroundOperator, believed: set[Atom]) -> str | None:
        """The operator's own consumed preconditions are all gone but its effects are not
        there: the world moved on as if some other operator had run (e.g. the robot went
        into another room than the one go-in-rm was for)."""
        consumed = op.pre_pos & op.delete
        if not consumed or consumed & believed or op.add <= believed:
            return None
        missing = ", ".join(str(a) for a in sorted(op.add - believed))
        return (
            f"{op.name} went elsewhere: {', '.join(map(str, sorted(consumed)))} no longer "
            f"hold but {missing} does not"
        )

    def _latest_runnable(self, start: int, believed: set[Atom]) -> int | None:
        for j in range(len(self.steps) - 1, start - 1, -1):
            if self._reaches_goal(self.steps[j:], believed) is None:
                return j
        return None

    def _start(self, time_s: float, k: int, believed: set[Atom]) -> bool:
        op = self.steps[k]
        self.current, self.since_s = k, time_s
        column = self.influence(op.schema)
        symbolic = column is None or not np.any(column)
        self.set_influence(None if symbolic else column)
        holds = ", ".join(sorted(map(str, op.pre_pos))) or "no preconditions"
        self.log(
            {
                "time": time_s,
                "event": PlanEvent.OPERATOR,
                "operator": op.name,
                "action": op.text,
                "reason": f"preconditions hold: {holds}",
                "symbolic": symbolic,
                "timeout_s": self.config.timeout_for(op.schema),
            }
        )
        if symbolic:
            self._carry_out(op, time_s)
            return True
        return False

    def _carry_out(self, op: GroundOperator, time_s: float) -> None:
        """A symbolic operator: believe its effects (the executor is their source)."""
        source = Source("executor", {"operator": op.name})
        self._asserting = True
        try:
            for atom in sorted(op.add):
                self.beliefs.assert_external(atom, time_s, source)
            for atom in sorted(op.delete):
                self.beliefs.retract(atom, time_s, f"effect of {op.name}")
        finally:
            self._asserting = False

    def _stop_operator(self, time_s: float, believed: set[Atom], finished: bool) -> None:
        if self.current is None:
            return
        op = self.steps[self.current]
        if finished:
            effects = [str(a) for a in sorted(op.add)]
            effects += [f"not {a}" for a in sorted(op.delete) if a not in believed]
            self.log(
                {
                    "time": time_s,
                    "event": PlanEvent.DONE,
                    "operator": op.name,
                    "reason": "effects hold: " + (", ".join(effects) or "none"),
                    "seconds": round(time_s - self.since_s, 6),
                }
            )
            self.index = self.current + 1
        self.current = None
        self.set_influence(None)

    def _skip(
        self, time_s: float, op: GroundOperator, believed: set[Atom], jump: int | None
    ) -> None:
        held = [str(a) for a in sorted(op.add) if a in believed]
        why = f"effects already hold: {', '.join(held)}" if held else "not needed"
        then = (
            f"the plan runs on from {self.steps[jump].name}"
            if jump is not None
            else ("the goal holds")
        )
        self.log(
            {
                "time": time_s,
                "event": PlanEvent.SKIP,
                "operator": op.name,
                "reason": f"{why}; {then}",
            }
        )

    def _timeout(self, op: GroundOperator, time_s: float) -> None:
        limit = self.config.timeout_for(op.schema)
        reason = f"time-out: {op.name} ran {time_s - self.since_s:.1f} s (limit {limit:g} s)"
        self._stop_operator(time_s, set(), finished=False)
        self._believe_failure(op, time_s)
        self._pending.append(reason)

    def _believe_failure(self, op: GroundOperator, time_s: float) -> None:
        """A failed operator (timed out, went elsewhere): believe what its failure says."""
        templates = self.config.failure_beliefs.get(op.schema, ())
        if not templates:
            return
        names = list(self.parameters(op.schema)) if self.parameters else []
        binding = {f"?{n}": a for n, a in zip(names, op.args, strict=False)}
        source = Source("executor", {"operator": op.name, "why": "the operator failed"})
        for template in templates:
            text = template
            for key in sorted(binding, key=len, reverse=True):
                text = text.replace(key, binding[key])
            atom = Atom.parse(text)
            self.tries[atom] = self.tries.get(atom, 0) + 1
            self.failed[atom] = Failure(atom, op.name, op.add, time_s, self.tries[atom])
            self.beliefs.assert_external(atom, time_s, source)

    def _replan(self, time_s: float, reason: str, believed: set[Atom], first: bool = False) -> bool:
        self._stop_operator(time_s, believed, finished=False)
        if not first:
            self.replans += 1
            self.log({"time": time_s, "event": PlanEvent.REPLAN, "reason": reason})
            if self.replans > self.config.max_replans:
                return self._unreachable(
                    time_s, f"gave up after {self.config.max_replans} replans ({reason})"
                )
        goals = self._active_goals()
        result = self.plan_fn(believed, goals)
        self.plan_seconds.append(result.seconds)
        self._log_plan(
            time_s, "initial plan" if first and reason == "initial plan" else reason, result, goals
        )
        if not result.solved:
            if self.failed and self._defer(time_s, reason, believed):
                return True
            why = f"{result.planner}: {result.status}: {result.message or 'no plan'}"
            if self.failed:
                why += " (believing " + ", ".join(map(str, self.failures)) + ")"
                if self._retryable():
                    return self._retry(time_s, why)
                why += "; " + self._final_failures()
            return self._unreachable(time_s, why)
        self.steps, self.index, self.current = list(result.steps), 0, None
        self.status = GoalStatus.RUNNING
        return True

    def _log_plan(self, time_s: float, reason: str, result: Planned, goals: list[Atom]) -> None:
        event = {
            "time": time_s,
            "event": PlanEvent.PLAN,
            "reason": reason,
            "status": result.status,
            "plan": [s.name for s in result.steps],
            "goals": [str(g) for g in goals],
            "planner": result.planner,
            "seconds": round(result.seconds, 6),
        }
        if result.message:
            event["message"] = result.message
        self.log(event)

    def _unreachable(self, time_s: float, reason: str) -> bool:
        self.steps, self.index, self.current = [], 0, None
        self.set_influence(None)
        self.status = GoalStatus.UNREACHABLE
        self.reason = reason
        self.log({"time": time_s, "event": PlanEvent.GOAL_UNREACHABLE, "reason": reason})
        return False

    # -- for the shell and reports ---------------------------------------------------------
    def plan_names(self) -> list[str]:
        marks = []
        for k, s in enumerate(self.steps):
            tag = "  <- current" if k == self.current else ""
            done = "done " if k < self.index else ""
            marks.append(f"{done}{s.name}{tag}")
        return marks

    @property
    def operator(self) -> GroundOperator | None:
        return self.steps[self.current] if self.current is not None else None
