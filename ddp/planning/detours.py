"""Dropping detours from a plan: a move that the very next move makes pointless.

Greedy planners (Fast Downward's lama-first) sometimes emit ``(go-to-door roomb)
(go-to-door roomd)``: the first move is undone by the second before anything used it.
An action is dropped when the next action is an instance of the same *self-overwriting*
schema: one whose every effect is covered by an unconditional universal effect on the
same fluent (``forall (?o) (not (close-to ?o))``), and whose precondition does not read
those fluents. The shortened plan is validated like any other; if it fails, the
planner's plan is kept.

``without_detours`` works on unified-planning plans, ``drop_detours`` on plans in PDDL
syntax for a task of DD&P's own reader (``ddp plan``'s direct path).
"""

from __future__ import annotations

from typing import Any

from ddp.planning import pddl_task as pt


def _fluent_names(node: Any) -> set[str]:
    names: set[str] = set()
    stack = [node]
    while stack:
        current = stack.pop()
        if current.is_fluent_exp():
            names.add(current.fluent().name)
        stack.extend(current.args)
    return names


def self_overwriting(action: Any) -> bool:
    """Every fluent the action changes is reset by one of its universal effects, and its
    precondition reads none of them."""
    effects = list(getattr(action, "effects", ()))
    if not effects or any(e.is_conditional() for e in effects):
        return False
    covered = set()
    for effect in effects:
        args = effect.fluent.args
        if effect.is_forall() and all(
            a.is_variable_exp() and a.variable() in effect.forall for a in args
        ):
            covered.add(effect.fluent.fluent().name)
    touched = {e.fluent.fluent().name for e in effects}
    if not touched or touched - covered:
        return False
    read = set().union(*(_fluent_names(p) for p in action.preconditions))
    return not (read & touched)


def without_detours(plan: Any) -> Any:
    """The plan minus each action the next one (same self-overwriting schema) makes pointless."""
    steps = list(plan.actions)
    keep = []
    cache: dict[str, bool] = {}
    for index, step in enumerate(steps):
        following = steps[index + 1] if index + 1 < len(steps) else None
        name = step.action.name
        if name not in cache:
            cache[name] = self_overwriting(step.action)
        if following is not None and following.action.name == name and cache[name]:
            continue
        keep.append(step)
    if len(keep) == len(steps):
        return plan
    from unified_planning.plans import SequentialPlan

    return SequentialPlan(keep)


def _task_self_overwriting(action: pt.Action) -> bool:
    """``self_overwriting`` for an action of DD&P's own reader."""
    effects: list[pt.Effect] = []
    stack: list[pt.Effect] = [action.effect]
    while stack:
        node = stack.pop()
        if isinstance(node, pt.AndEffect):
            stack.extend(node.args)
        else:
            effects.append(node)
    covered, touched = set(), set()
    for effect in effects:
        if isinstance(effect, pt.ForallEffect) and isinstance(effect.body, pt.Literal):
            names = {p.name for p in effect.params}
            atom = effect.body.atom
            touched.add(atom.pred)
            if all(a in names for a in atom.args):
                covered.add(atom.pred)
        elif isinstance(effect, pt.Literal):
            touched.add(effect.atom.pred)
        else:  # conditional, nested or cost effects: not this pattern
            return False
    return bool(touched) and touched <= covered and not (_reads(action.precondition) & touched)


def _reads(cond: pt.Condition) -> set[str]:
    if isinstance(cond, pt.Atom):
        return {cond.pred}
    if isinstance(cond, pt.Not):
        return _reads(cond.arg)
    if isinstance(cond, pt.And | pt.Or):
        return set().union(*(_reads(a) for a in cond.args))
    if isinstance(cond, pt.Imply):
        return _reads(cond.premise) | _reads(cond.conclusion)
    if isinstance(cond, pt.Quantified):
        return _reads(cond.body)
    return set()


def drop_detours(task: pt.Task, actions: list[str]) -> list[str]:
    """``actions`` (PDDL syntax) minus each one the next (same self-overwriting schema) makes
    pointless."""
    names = [a.strip("() ").split()[0].lower() if a.strip("() ") else "" for a in actions]
    keep = []
    for index, text in enumerate(actions):
        name = names[index]
        following = names[index + 1] if index + 1 < len(names) else None
        action = task.actions.get(name)
        if following == name and action is not None and _task_self_overwriting(action):
            continue
        keep.append(text)
    return keep
