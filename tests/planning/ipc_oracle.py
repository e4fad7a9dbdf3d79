"""The oracle for plans on the IPC corpus: unified-planning's PDDL reader and validator.

It shares nothing with what ``ddp plan`` runs on files (DD&P's reader, Fast Downward,
DD&P's simulator). Where unified-planning cannot read a file as it is, it reads a copy
adapted in ways that change neither which plans are valid nor what they cost: a space
before ``?``, distinct names for things PDDL keeps apart (a predicate and an action, a
type and an object), a supertype for an ``(either ...)`` that only constrains a
predicate's declaration, one declaration of a type declared twice; and cost functions
the problem leaves undefined get 0 (a plan that used one would be invalid for Fast
Downward anyway)."""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data" / "ipc"

# folder -> [(pattern, replacement)], applied to the domain and the problem file
ADAPTATIONS: dict[str, list[tuple[str, str]]] = {
    "zenotravel": [(r"(?<=[^\s(])\?", " ?")],
    "logistics00": [(r"\(in \?obj \?obj\)", "(in ?obj ?obj2)")],
    "storage": [
        (r"\(either storearea crate\)", "surface"),
        (r"place area - object", "place - object"),  # area is declared again, as a surface
    ],
    "tidybot": [(r"(?<=- )cart\b", "cart-type"), (r"(?<=\(:types robot )cart\b", "cart-type")],
    "floortile": [(r"\((up|down|right|left) (?=[?\w])", r"(\1-of ")],
}


@dataclass(frozen=True)
class Case:
    """One problem of the corpus."""

    name: str
    domain: Path
    problem: Path


def corpus() -> list[Case]:
    """Every folder of ``tests/data/ipc`` with its domain and (each) problem."""
    cases = []
    for folder in sorted(p for p in DATA.iterdir() if p.is_dir()):
        for problem in sorted(folder.glob("*.pddl")):
            if problem.name != "domain.pddl":
                cases.append(Case(folder.name, folder / "domain.pddl", problem))
    return cases


@dataclass(frozen=True)
class Verdict:
    valid: bool
    cost: int | None
    reason: str


def validate(case: Case, actions: list[str], tmp_path: Path) -> Verdict:
    """unified-planning's verdict on ``actions`` (PDDL syntax), and the plan's cost: the
    metric's value if the problem minimizes total cost, else the plan's length."""
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator, get_environment

    get_environment().credits_stream = None
    domain, problem = case.domain, case.problem
    if case.name in ADAPTATIONS:
        domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
        for source, target in ((case.domain, domain), (case.problem, problem)):
            text = source.read_text()
            for pattern, replacement in ADAPTATIONS[case.name]:
                text = re.sub(pattern, replacement, text)
            target.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        task = PDDLReader().parse_problem(str(domain), str(problem))
    _define_missing_numbers(task)
    steps = []
    for text in actions:
        name, *args = text.strip("() ").split()
        steps.append(ActionInstance(task.action(name), [task.object(a) for a in args]))
    plan = SequentialPlan(steps)
    with PlanValidator(problem_kind=task.kind, plan_kind=plan.kind) as validator:
        result = validator.validate(task, plan)
    if result.status != ValidationResultStatus.VALID:
        return Verdict(False, None, str(getattr(result, "reason", result.status)))
    if task.quality_metrics:
        (value,) = result.metric_evaluations.values()
        return Verdict(True, int(str(value)), "")
    return Verdict(True, len(actions), "")


def _define_missing_numbers(task) -> None:
    """Numeric fluents without an initial value get 0 (unified-planning's validator has
    no engine for undefined ones)."""
    if not task.kind.has_undefined_initial_numeric():
        return
    import itertools

    for fluent in task.fluents:
        if not fluent.type.is_int_type() and not fluent.type.is_real_type():
            continue
        domains = [list(task.objects(p.type)) for p in fluent.signature]
        for args in itertools.product(*domains):
            expression = fluent(*args)
            if expression not in task.explicit_initial_values:
                task.set_initial_value(expression, 0)
