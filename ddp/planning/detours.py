"""Dropping detours from a plan: a move that the very next move makes pointless.

Greedy planners (Fast Downward's lama-first) sometimes emit ``(go-to-door roomb)
(go-to-door roomd)``: the first move is undone by the second before anything used it.
An action is dropped when the next action is an instance of the same *self-overwriting*
schema: one whose every effect is covered by an unconditional universal effect on the
same fluent (``forall (?o) (not (close-to ?o))``), and whose precondition does not read
those fluents. The shortened plan is validated like any other; if it fails, the
planner's plan is kept.
"""

from __future__ import annotations

from typing import Any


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
