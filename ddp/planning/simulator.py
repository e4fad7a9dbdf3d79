"""Validating a plan by simulating it on a ``Task``: the oracle for every plan ``ddp plan`` prints.

Independent of the planner and of unified-planning: the task comes from DD&P's own reader
(``pddl_reader``), the semantics is PDDL's (and Fast Downward's): an action applies when
its parameters have the right types and its precondition holds; all effects are evaluated
in the state before it (conditional effects, ``forall`` over the objects of a type); an
atom both added and deleted stays true (add after delete); derived predicates are the
least fixpoint of their rules, stratum by stratum (negation only on lower strata). A plan
costs the sum of its actions' ``(increase (total-cost) ...)`` under ``(:metric minimize
(total-cost))``, and its length otherwise (as Fast Downward counts it).

>>> from ddp.planning.pddl_task import Action, And, AndEffect, Atom, Literal, Param, Task
>>> move = Action("move", (Param("?to", ("object",)),), And(()),
...               Literal(Atom("at", ("?to",)), True))
>>> task = Task("d", "p", {"object": frozenset({"object"})}, {"b": frozenset({"object"})},
...             {"at": 1}, frozenset(), {"move": move}, [], frozenset(), {},
...             Atom("at", ("b",)), False, {"object": ("b",)})
>>> check_plan(task, ["(move b)"])
PlanCheck(valid=True, cost=1, reason='', step=None)
>>> check_plan(task, []).reason
'the goal does not hold at the end of the plan'
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass

from ddp.planning.pddl_task import (
    Action,
    And,
    AndEffect,
    Atom,
    Condition,
    Effect,
    Equal,
    ForallEffect,
    Imply,
    Increase,
    Literal,
    Not,
    Or,
    Param,
    Quantified,
    Task,
    When,
)

State = frozenset[tuple[str, ...]]


@dataclass(frozen=True)
class PlanCheck:
    """The verdict on a plan: ``valid``, its ``cost``, and if invalid why and at which
    (0-based) ``step`` (None: the goal, or the plan text as a whole)."""

    valid: bool
    cost: int | None
    reason: str = ""
    step: int | None = None


def check_plan(task: Task, actions: list[str]) -> PlanCheck:
    """Simulate ``actions`` (PDDL syntax, ``(move b)``) from the initial state."""
    try:
        return _simulate(task, actions)
    except PlanSimulationError as exc:
        return PlanCheck(False, None, f"cannot simulate the plan: {exc}")


def _simulate(task: Task, actions: list[str]) -> PlanCheck:
    simulator = Simulator(task)
    state = simulator.closed(task.init)
    cost = 0
    for step, text in enumerate(actions):
        words = text.strip().removeprefix("(").removesuffix(")").lower().split()
        if not words:
            return PlanCheck(False, None, f"step {step + 1}: not an action: {text!r}", step)
        action = task.actions.get(words[0])
        if action is None:
            return PlanCheck(False, None, f"step {step + 1}: {text}: no action '{words[0]}'", step)
        why = simulator.bad_arguments(action, words[1:])
        if why:
            return PlanCheck(False, None, f"step {step + 1}: {text}: {why}", step)
        binding = dict(zip((p.name for p in action.params), words[1:], strict=True))
        if not simulator.holds(action.precondition, state, binding):
            return PlanCheck(
                False, None, f"step {step + 1}: {text}: its precondition does not hold", step
            )
        adds, deletes, increase = simulator.effects(action.effect, state, binding)
        state = simulator.closed((simulator.basic(state) - deletes) | adds)
        cost += increase if task.uses_costs else 1
    if not simulator.holds(task.goal, state, {}):
        return PlanCheck(False, None, "the goal does not hold at the end of the plan")
    return PlanCheck(True, cost)


class Simulator:
    """Evaluates conditions and effects of one task (its derived predicates stratified once)."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.strata = _strata(task)
        self.index: dict[str, list[tuple[str, ...]]] = {}
        self._values_memo = {}
        self._guard_memo: dict[int, tuple[Atom | None, ...]] = {}
        """The current state's atoms of non-derived predicates, by predicate (for ``exists``)."""

    def use(self, state: State) -> None:
        """Make ``state`` the one whose atoms narrow ``exists`` (call before evaluating)."""
        index: dict[str, list[tuple[str, ...]]] = {}
        derived = self.task.derived
        for atom in state:
            if atom[0] not in derived:
                index.setdefault(atom[0], []).append(atom[1:])
        self.index = index
        self._values_memo: dict[tuple, list[str]] = {}

    def bad_arguments(self, action: Action, args: list[str]) -> str:
        if len(args) != len(action.params):
            return f"'{action.name}' takes {len(action.params)} arguments, not {len(args)}"
        for param, arg in zip(action.params, args, strict=True):
            types = self.task.object_types.get(arg)
            if types is None:
                return f"no object '{arg}'"
            if types.isdisjoint(param.types):
                return f"'{arg}' is not of type {' or '.join(param.types)} ({param.name})"
        return ""

    def basic(self, state: State) -> State:
        if not self.task.derived:
            return state
        return frozenset(a for a in state if a[0] not in self.task.derived)

    def closed(self, state: State) -> State:
        """The state with its derived atoms (least fixpoint per stratum)."""
        self.use(state)
        if not self.strata:
            return state
        atoms = set(self.basic(state))
        for stratum, recursive in self.strata:
            changed = True
            while changed:
                changed = False
                for axiom in stratum:
                    for args in self.groundings(axiom.params):
                        head = (axiom.pred, *args)
                        if head in atoms:
                            continue
                        binding = dict(zip((p.name for p in axiom.params), args, strict=True))
                        if self.holds(axiom.body, atoms, binding):
                            atoms.add(head)
                            changed = recursive
        return frozenset(atoms)

    def groundings(self, params: tuple[Param, ...]) -> Iterator[tuple[str, ...]]:
        return itertools.product(*(self.task.objects(p.types) for p in params))

    def candidates(self, cond: Quantified, binding: dict[str, str]) -> Iterator[tuple[str, ...]]:
        """The values worth trying for a quantifier's variables. ``exists``: a variable that
        a positive atom (of a non-derived predicate) of its conjunction mentions can only
        take the values the state's atoms have there; the others make it false. ``forall``:
        the same for an atom whose negation is one of its disjuncts (or the premise of an
        implication); the other values make the body true."""
        chosen = self._guard_memo.get(id(cond))
        if chosen is None:
            guards = list(_guards(cond.body, cond.universal, self.task.derived))
            chosen = tuple(next((a for a in guards if p.name in a.args), None) for p in cond.params)
            self._guard_memo[id(cond)] = chosen
        domains = [
            self.task.objects(param.types) if atom is None else self._values(atom, param, binding)
            for param, atom in zip(cond.params, chosen, strict=True)
        ]
        return itertools.product(*domains)

    def _values(self, atom: Atom, param: Param, binding: dict[str, str]) -> list[str]:
        position = atom.args.index(param.name)
        fixed = tuple(
            (i, binding.get(a, a))
            for i, a in enumerate(atom.args)
            if not a.startswith("?") or a in binding
        )
        key = (atom.pred, position, fixed, param.types)
        memo = self._values_memo.get(key)
        if memo is None:
            found = {
                args[position]
                for args in self.index.get(atom.pred, ())
                if all(args[i] == v for i, v in fixed)
            }
            types = self.task.object_types
            memo = [v for v in found if not types[v].isdisjoint(param.types)]
            self._values_memo[key] = memo
        return memo

    def holds(self, cond: Condition, state: State | set, binding: dict[str, str]) -> bool:
        match cond:
            case Atom(pred, args, is_type):
                ground = tuple(binding.get(a, a) for a in args)
                if is_type:
                    return pred in self.task.object_types[ground[0]]
                return (pred, *ground) in state
            case Equal(left, right):
                return binding.get(left, left) == binding.get(right, right)
            case Not(arg):
                return not self.holds(arg, state, binding)
            case And(args):
                return all(self.holds(a, state, binding) for a in args)
            case Or(args):
                return any(self.holds(a, state, binding) for a in args)
            case Imply(premise, conclusion):
                return not self.holds(premise, state, binding) or self.holds(
                    conclusion, state, binding
                )
            case Quantified(universal, params, body):
                names = [p.name for p in params]
                values = self.candidates(cond, binding)
                results = (
                    self.holds(body, state, binding | dict(zip(names, args, strict=True)))
                    for args in values
                )
                return all(results) if universal else any(results)
        raise TypeError(f"not a condition: {cond!r}")

    def effects(
        self, effect: Effect, state: State, binding: dict[str, str]
    ) -> tuple[set[tuple[str, ...]], set[tuple[str, ...]], int]:
        """(added atoms, deleted atoms, cost increase) of an effect in ``state``."""
        adds: set[tuple[str, ...]] = set()
        deletes: set[tuple[str, ...]] = set()
        cost = 0

        def walk(node: Effect, bound: dict[str, str]) -> None:
            nonlocal cost
            match node:
                case Literal(atom, positive):
                    ground = (atom.pred, *(bound.get(a, a) for a in atom.args))
                    (adds if positive else deletes).add(ground)
                case AndEffect(args):
                    for arg in args:
                        walk(arg, bound)
                case ForallEffect(params, body):
                    names = [p.name for p in params]
                    for args in self.groundings(params):
                        walk(body, bound | dict(zip(names, args, strict=True)))
                case When(condition, body):
                    if self.holds(condition, state, bound):
                        walk(body, bound)
                case Increase(amount):
                    cost += self.amount(amount, bound)

        walk(effect, binding)
        return adds, deletes - adds, cost

    def amount(self, amount: int | tuple[str, ...], binding: dict[str, str]) -> int:
        if isinstance(amount, int):
            return amount
        key = (amount[0], *(binding.get(a, a) for a in amount[1:]))
        if key not in self.task.numbers:
            raise PlanSimulationError(f"no initial value for ({' '.join(key)})")
        return self.task.numbers[key]


class PlanSimulationError(ValueError):
    """The task leaves a value the plan needs undefined (an action cost not in ``:init``)."""


def _strata(task: Task) -> list[tuple[list, bool]]:
    """The derived predicates' rules in layers, each with whether it is recursive: a rule
    that reads a derived predicate negatively comes in a later layer than that
    predicate's rules; without recursion every rule comes after those it reads (one pass
    per layer then suffices)."""
    if not task.axioms:
        return []
    uses: dict[str, list[tuple[str, bool]]] = {pred: [] for pred in task.derived}
    for axiom in task.axioms:
        uses[axiom.pred].extend(_reads(axiom.body, True, task.derived))
    level = _levels(uses, strict_positive=True)
    recursive = level is None
    if level is None:
        level = _levels(uses, strict_positive=False)
    if level is None:
        raise PlanSimulationError("derived predicates depend negatively on themselves")
    layers: dict[int, list] = {}
    for axiom in task.axioms:
        layers.setdefault(level[axiom.pred], []).append(axiom)
    return [(layers[k], recursive) for k in sorted(layers)]


def _levels(
    uses: dict[str, list[tuple[str, bool]]], strict_positive: bool
) -> dict[str, int] | None:
    level = dict.fromkeys(uses, 0)
    for _ in range(len(level) + 1):
        changed = False
        for pred, reads in uses.items():
            for other, positive in reads:
                need = level[other] + (0 if positive and not strict_positive else 1)
                if level[pred] < need:
                    level[pred] = need
                    changed = True
        if not changed:
            return level
    return None


def _reads(cond: Condition, positive: bool, derived: frozenset[str]) -> Iterator[tuple[str, bool]]:
    match cond:
        case Atom(pred, _, False) if pred in derived:
            yield pred, positive
        case Not(arg):
            yield from _reads(arg, not positive, derived)
        case And(args) | Or(args):
            for arg in args:
                yield from _reads(arg, positive, derived)
        case Imply(premise, conclusion):
            yield from _reads(premise, not positive, derived)
            yield from _reads(conclusion, positive, derived)
        case Quantified(_, _, body):  # monotone in its body, like and/or
            yield from _reads(body, positive, derived)


def _guards(body: Condition, universal: bool, derived: frozenset[str]) -> Iterator[Atom]:
    """Atoms of non-derived predicates that must be true for the body of an ``exists``
    to hold (``universal`` False), or for the body of a ``forall`` to be able to fail."""
    match body:
        case Atom(pred, _, False) if not universal and pred not in derived:
            yield body
        case And(args) if not universal:
            for arg in args:
                yield from _guards(arg, universal, derived)
        case Or(args) if universal:
            for arg in args:
                yield from _guards(arg, universal, derived)
        case Not(Atom(pred, _, False) as atom) if universal and pred not in derived:
            yield atom
        case Imply(premise, conclusion) if universal:
            yield from _guards(premise, False, derived)
            yield from _guards(conclusion, True, derived)
        case Quantified(inner, _, inner_body) if inner == universal:
            yield from _guards(inner_body, universal, derived)
