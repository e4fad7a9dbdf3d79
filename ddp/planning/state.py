"""A planning problem whose initial state is what the belief base currently holds.

Dynamic fluents (those some action changes, e.g. ``in-room``) are set entirely from the
beliefs: believed means true, anything else false. Static fluents (``door-of``,
``destination``) keep the problem's values, plus whatever the beliefs add. Atoms whose
predicate or objects the problem does not know (e.g. an unparameterized ``InRoom``) are
left out.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from ddp.beliefbase.atoms import Atom, camel_to_pddl
from ddp.beliefbase.base import BeliefBase
from ddp.beliefbase.records import Source

if TYPE_CHECKING:
    import unified_planning.model as up_model


def dynamic_fluents(problem: up_model.Problem) -> set[str]:
    """Names of the fluents some action's effect changes."""
    names: set[str] = set()
    for action in problem.actions:
        for effect in getattr(action, "effects", ()):
            names.add(effect.fluent.fluent().name)
    return names


def with_initial_state(problem: up_model.Problem, atoms: Iterable[Atom | str]) -> up_model.Problem:
    """A copy of ``problem`` whose initial state is given by the believed ``atoms``."""
    new = problem.clone()
    dynamic = dynamic_fluents(problem)
    manager = new.environment.expression_manager
    for fluent_exp, value in problem.explicit_initial_values.items():
        if fluent_exp.fluent().name in dynamic and value.is_true():
            new.set_initial_value(fluent_exp, manager.FALSE())
    for item in atoms:
        expression = fluent_expression(new, Atom.parse(item))
        if expression is not None:
            new.set_initial_value(expression, manager.TRUE())
    return new


def fluent_expression(problem: up_model.Problem, atom: Atom):
    """The problem's ground fluent for ``atom``, or None if it names unknown things."""
    name = camel_to_pddl(atom.predicate)
    if not problem.has_fluent(name):
        return None
    fluent = problem.fluent(name)
    if fluent.arity != len(atom.args) or not all(problem.has_object(a) for a in atom.args):
        return None
    return fluent(*(problem.object(a) for a in atom.args))


def initial_atoms(problem: up_model.Problem) -> list[Atom]:
    """The problem's explicitly true initial facts as atoms (e.g. to seed a belief base)."""
    atoms = []
    for fluent_exp, value in problem.explicit_initial_values.items():
        if value.is_true():
            name = fluent_exp.fluent().name
            atoms.append(Atom.from_pddl(f"({name} {' '.join(str(a) for a in fluent_exp.args)})"))
    return atoms


def goal_atoms(problem: up_model.Problem) -> list[str]:
    """The goals in PDDL syntax, a conjunction split into its parts."""
    out = []
    for goal in problem.goals:
        parts = goal.args if goal.is_and() else [goal]
        for part in parts:
            out.append(_pddl(part))
    return out


def _pddl(node) -> str:
    if node.is_fluent_exp():
        words = [node.fluent().name, *(str(a) for a in node.args)]
        return "(" + " ".join(words) + ")"
    if node.is_not():
        return f"(not {_pddl(node.arg(0))})"
    return str(node)


def problem_vocabulary(problem: up_model.Problem) -> list[Atom]:
    """Every atom the problem can talk about: all groundings of the dynamic fluents, the
    true ones of the static fluents (a belief base declared with these never grounds again).
    """
    import itertools

    dynamic = dynamic_fluents(problem)
    atoms = set(initial_atoms(problem))
    for fluent in problem.fluents:
        if fluent.name not in dynamic or not fluent.type.is_bool_type():
            continue
        domains = [[str(o) for o in problem.objects(p.type)] for p in fluent.signature]
        for args in itertools.product(*domains):
            atoms.add(Atom.from_pddl("(" + " ".join([fluent.name, *args]) + ")"))
    return sorted(atoms)


def belief_base_for(
    problem: up_model.Problem, rules: Iterable[str | Path] = (), time_s: float = 0.0
) -> BeliefBase:
    """A belief base over a planning problem's atoms, seeded with its initial state."""
    base = BeliefBase(rules, problem_vocabulary(problem))
    base.seed(initial_atoms(problem), time_s, Source("domain", {"problem": problem.name}))
    return base


def problem_from_beliefs(belief_base: BeliefBase, problem: up_model.Problem) -> up_model.Problem:
    """A copy of ``problem`` whose initial state is the belief base's current beliefs."""
    return with_initial_state(problem, belief_base.atoms())
