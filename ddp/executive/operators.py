"""Ground operators of a plan: a PDDL action like ``(go-in-rm roomb doorb)`` as belief-base atoms.

The executor compares an operator's preconditions and effects with the belief base, so
each plan step is turned once into plain sets of :class:`~ddp.beliefbase.atoms.Atom`
(STRIPS: positive and negative literals, add and delete effects; a ``forall`` effect that
deletes, e.g. "no longer close to any other room", is spelled out over the objects).
``project`` runs the
rest of a plan forward from a set of believed atoms, which is how a "serious change"
(a fact the remaining plan relies on turned false) is found.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ddp.beliefbase.atoms import Atom
from ddp.errors import DDPError

if TYPE_CHECKING:
    import unified_planning.model as up_model


class OperatorError(DDPError, ValueError):
    """A plan step the executor cannot turn into belief-base atoms (not STRIPS-like: a
    conditional effect, a disjunctive precondition, ...): the domain is beyond it."""

    exit_code = 2


@dataclass(frozen=True)
class GroundOperator:
    """One plan step with its literals as atoms (``pre_neg``: must not be believed)."""

    text: str  # "(go-in-rm roomb doorb)"
    schema: str  # "go-in-rm"
    args: tuple[str, ...]
    pre_pos: frozenset[Atom]
    pre_neg: frozenset[Atom]
    add: frozenset[Atom]
    delete: frozenset[Atom]

    @property
    def name(self) -> str:
        """``go-in-rm(roomb, doorb)``: how events and the CLI show it."""
        return f"{self.schema}({', '.join(self.args)})" if self.args else self.schema

    def preconditions_hold(self, believed: set[Atom]) -> bool:
        return self.pre_pos <= believed and not (self.pre_neg & believed)

    def effects_hold(self, believed: set[Atom]) -> bool:
        """All add effects believed and no delete effect believed."""
        return self.add <= believed and not (self.delete & believed)

    def missing(self, believed: set[Atom]) -> list[str]:
        """The preconditions that do not hold, as text (for replan reasons)."""
        out = [str(a) for a in sorted(self.pre_pos - believed)]
        return out + [f"not {a}" for a in sorted(self.pre_neg & believed)]

    def apply(self, state: set[Atom]) -> set[Atom]:
        return (state - self.delete) | self.add


def parse_action(text: str) -> tuple[str, tuple[str, ...]]:
    """``(go-in-rm roomb doorb)`` → ``("go-in-rm", ("roomb", "doorb"))``."""
    words = text.strip().strip("()").split()
    if not words:
        raise OperatorError(f"not a PDDL action: {text!r}")
    return words[0].lower(), tuple(words[1:])


def ground(problem: up_model.Problem, text: str) -> GroundOperator:
    """The ground operator of action ``text`` in ``problem`` (a STRIPS-style action)."""
    schema, args = parse_action(text)
    action = problem.action(schema)
    params = [p.name for p in action.parameters]
    if len(params) != len(args):
        raise OperatorError(f"{text}: {schema} takes {len(params)} arguments")
    binding = dict(zip(params, args, strict=True))
    pos: set[Atom] = set()
    neg: set[Atom] = set()
    for condition in action.preconditions:
        _literals(condition, binding, pos, neg)
    add: set[Atom] = set()
    delete: set[Atom] = set()
    for effect in action.effects:
        if effect.is_forall():  # (forall (?o) (when (p ?o) (not (p ?o)))): delete every p
            if effect.value.is_true():
                raise OperatorError(f"{text}: only deleting forall effects are supported")
            for extra in _forall_bindings(problem, effect.forall):
                delete.add(_atom(effect.fluent, {**binding, **extra}))
            continue
        if effect.is_conditional():
            raise OperatorError(f"{text}: conditional effects are not supported")
        atom = _atom(effect.fluent, binding)
        (add if effect.value.is_true() else delete).add(atom)
    delete -= add  # PDDL: an add wins over a delete of the same atom
    return GroundOperator(
        text, schema, args, frozenset(pos), frozenset(neg), frozenset(add), frozenset(delete)
    )


def ground_plan(problem: up_model.Problem, actions: Iterable[str]) -> list[GroundOperator]:
    return [ground(problem, a) for a in actions]


def project(steps: Sequence[GroundOperator], believed: set[Atom]) -> tuple[int, list[str]] | None:
    """Run ``steps`` forward from ``believed``; the first step that cannot run and what it
    misses, or None when every step's preconditions hold in turn."""
    state = set(believed)
    for i, step in enumerate(steps):
        if not step.preconditions_hold(state):
            return i, step.missing(state)
        state = step.apply(state)
    return None


def _forall_bindings(problem: Any, variables: Sequence[Any]) -> list[dict[str, str]]:
    import itertools

    domains = [[str(o) for o in problem.objects(v.type)] for v in variables]
    names = [v.name for v in variables]
    return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*domains)]


def _atom(node: Any, binding: dict[str, str]) -> Atom:
    from ddp.beliefbase.atoms import pddl_to_camel

    args = []
    for arg in node.args:
        if arg.is_parameter_exp():
            args.append(binding[arg.parameter().name])
        elif arg.is_variable_exp():
            args.append(binding[arg.variable().name])
        else:
            args.append(str(arg))
    return Atom(pddl_to_camel(node.fluent().name), tuple(args))


def _literals(node: Any, binding: dict[str, str], pos: set[Atom], neg: set[Atom]) -> None:
    if node.is_and():
        for arg in node.args:
            _literals(arg, binding, pos, neg)
    elif node.is_not() and node.arg(0).is_fluent_exp():
        neg.add(_atom(node.arg(0), binding))
    elif node.is_fluent_exp():
        pos.add(_atom(node, binding))
    elif not node.is_true():
        raise OperatorError(f"unsupported precondition {node} (STRIPS literals only)")
