"""Planning for PDDL files and for unified-planning problems, validating every plan.

``plan(domain, problem)`` on files reads them with DD&P's own reader (``pddl_reader``:
located errors, no unified-planning import). Fast Downward (``fast-downward``, the
default; ``fast-downward-opt``) then gets the files directly (``fd_direct``), as its own
driver would. Any other engine (``pyperplan``, ...) goes through unified-planning as
before; where unified-planning cannot read the files, the result's ``note`` says so and
Fast Downward gets them directly. Every plan for files is validated by simulating it
on the task (``simulator``), which also gives its cost.

``plan_problem(problem)`` plans for a unified-planning problem (the belief base's state
when replanning), with any one-shot planner unified-planning finds; ``fast-downward``
runs there as ``fast-downward-inprocess`` (same planner and configuration, translator in
this process: the fastest path). Planners that cannot handle universal effects or
negative preconditions get the problem compiled by unified-planning first and the plan
mapped back. Planners without a timeout of their own (pyperplan runs in-process) are run
in a forked child that is killed at the deadline. Detours (a move the next move makes
pointless) are dropped. Every plan is checked by unified-planning's ``PlanValidator``.

Failures of the planner are results (``PlanResult`` with status ``error``, ``unsupported``,
...), never exceptions: ``_solve`` is the one place that turns whatever an engine raises
into an ``error`` result. Everything else lets unexpected exceptions through, since they
are bugs.
"""

from __future__ import annotations

import contextlib
import io
import multiprocessing
import os
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ddp.errors import DDPError, InputError
from ddp.planning.detours import drop_detours, without_detours
from ddp.planning.pddl_files import quiet_environment, read_problem
from ddp.planning.result import PlanResult, PlanStatus, Timings

if TYPE_CHECKING:
    from ddp.planning.pddl_task import Task

if TYPE_CHECKING:
    import unified_planning.model as up_model
    import unified_planning.plans as up_plans

DEFAULT_PLANNER = "fast-downward"
_RUN_AS = {"fast-downward": "fast-downward-inprocess"}
"""Engines ``plan_problem`` runs under another name: the same planner, a faster way."""

_engines: dict[str, Any] = {}
_validators: dict[Any, Any] = {}


class UnknownPlanner(DDPError, ValueError):
    """The planner name is not one unified-planning knows; ``names`` lists those it does."""

    def __init__(self, name: str, names: list[str]) -> None:
        self.name, self.names = name, names
        super().__init__(f"unknown planner {name!r}; available: {', '.join(names)}")


def list_planners() -> list[str]:
    """Names of the installed one-shot planners (meta-engines like ``replanner[..]`` left out).

    unified-planning's factory holds only the engines whose modules imported (it skips the
    others itself); ``factory.engine(name)`` is the class, and ``is_oneshot_planner`` a
    static method of it, so nothing here is expected to fail.
    """
    from unified_planning.shortcuts import get_environment

    quiet_environment()
    factory = get_environment().factory
    return [
        name
        for name in factory.engines
        if "[" not in name and factory.engine(name).is_oneshot_planner()
    ]


def plan(
    domain: str | Path,
    problem: str | Path | up_model.Problem,
    planner: str = DEFAULT_PLANNER,
    timeout_s: float | None = None,
) -> PlanResult:
    """Plan for a PDDL domain and problem file (or an already built problem).

    Raises ``InputError`` for malformed PDDL and ``UnknownPlanner`` for a bad name;
    "no plan" is a result (``status`` unsolvable / timeout / ...), never an exception.
    """
    if not isinstance(problem, (str, Path)):
        return plan_problem(problem, planner, timeout_s)
    from ddp.planning.fd_direct import SEARCHES
    from ddp.planning.pddl_reader import read_task

    start = time.perf_counter()
    task = read_task(domain, problem)
    read_s = time.perf_counter() - start
    if planner in SEARCHES:
        return _plan_directly(task, domain, problem, planner, timeout_s, start, read_s)
    _engine(planner)  # an unknown name is an error before anything else is read
    try:
        up_problem = read_problem(domain, problem)
    except InputError as exc:
        why = str(exc).replace("\n", " ")
        note = (
            f"unified-planning cannot read this task ({why}); Fast Downward gets the files directly"
        )
        read_s = time.perf_counter() - start  # both readers
        return _plan_directly(
            task, domain, problem, DEFAULT_PLANNER, timeout_s, start, read_s, note
        )
    read_s = time.perf_counter() - start
    result = plan_problem(up_problem, planner, timeout_s)
    search_s = time.perf_counter() - start - read_s
    return _checked(task, result, start, Timings(read_s=read_s, search_s=search_s))


def _plan_directly(
    task: Task,
    domain: str | Path,
    problem: str | Path,
    planner: str,
    timeout_s: float | None,
    start: float,
    read_s: float,
    note: str = "",
) -> PlanResult:
    from ddp.planning.fd_direct import run_fast_downward

    run = run_fast_downward(domain, problem, planner, timeout_s)
    timings = Timings(read_s=read_s, translate_s=run.translate_s, search_s=run.search_s)
    result = PlanResult(run.status, planner, run.actions, 0.0, run.message, note=note)
    return _checked(task, result, start, timings)


def _checked(task: Task, result: PlanResult, start: float, timings: Timings) -> PlanResult:
    """The result with its plan validated by simulation on ``task`` (detours dropped if the
    shorter plan is valid too), its cost and its timings."""
    from dataclasses import replace

    from ddp.planning.simulator import check_plan

    began = time.perf_counter()
    actions, cost, status, message = result.actions, None, result.status, result.message
    if result.solved:
        verdict = check_plan(task, actions)
        shorter = drop_detours(task, actions)
        if verdict.valid and shorter != actions:
            again = check_plan(task, shorter)
            if again.valid:
                actions, verdict = shorter, again
        if verdict.valid:
            cost = verdict.cost
        else:
            actions, status = [], PlanStatus.ERROR
            message = f"plan failed validation: {verdict.reason}"
    done = time.perf_counter()
    timings = replace(timings, validate_s=done - began)
    return replace(
        result,
        status=status,
        actions=actions,
        message=message,
        cost=cost,
        seconds=done - start,
        timings=timings,
    )


_KINDS: dict[int, Any] = {}  # id(problem) -> its kind, while a plan call runs for it


def _remember_kinds() -> None:
    """Make ``Problem.kind`` answer from ``_KINDS`` for the problems registered there (and
    compute it as before for every other problem); done once per process."""
    from unified_planning.model import Problem

    compute = Problem.kind.fget
    if getattr(compute, "remembers", False):
        return

    def kind(self: Any) -> Any:
        known = _KINDS.get(id(self))
        return known if known is not None else compute(self)

    kind.remembers = True  # type: ignore[attr-defined]
    kind.__doc__ = compute.__doc__
    Problem.kind = property(kind)  # type: ignore[method-assign,assignment]


@contextlib.contextmanager
def _kind_computed_once(problem: up_model.Problem) -> Iterator[None]:
    """Within the block, ``problem.kind`` is computed once. unified-planning computes a
    problem's kind anew at every ``kind`` (its docs: "a lot of computation"); its engines,
    PDDL writer and validator ask for it about ten times per plan, a millisecond each,
    while the problem does not change. The kind is registered by the problem's id for the
    block (the problem stays alive meanwhile, so the id is its own); a nested block, or a
    second thread planning for the same problem, uses the registration there is (and
    computes the kind as before once that has ended): only the block that registered it
    removes it. The problem itself is not touched (it pickles and copies as before)."""
    _remember_kinds()
    key = id(problem)
    if key in _KINDS:
        yield
        return
    _KINDS[key] = problem.kind
    try:
        yield
    finally:
        _KINDS.pop(key, None)


def plan_problem(
    problem: up_model.Problem, planner: str = DEFAULT_PLANNER, timeout_s: float | None = None
) -> PlanResult:
    """Plan for a unified-planning problem (e.g. the belief base's current state)."""
    with _kind_computed_once(problem):
        return _plan_problem(problem, planner, timeout_s)


def _plan_problem(problem: up_model.Problem, planner: str, timeout_s: float | None) -> PlanResult:
    start = time.perf_counter()
    engine = _engine(planner)
    try:
        solved_for, back = _compiled_for(engine, problem)
    except _Unsupported as exc:
        return PlanResult(
            PlanStatus.UNSUPPORTED, planner, [], time.perf_counter() - start, str(exc)
        )
    if timeout_s is not None and not _has_own_timeout(engine):
        status, found, message = _solve_in_child(planner, solved_for, timeout_s)
    else:
        status, found, message = _solve(engine, solved_for, timeout_s)
    if status != PlanStatus.SOLVED or found is None:
        return PlanResult(status, planner, [], time.perf_counter() - start, message)
    if back is not None:
        found = found.replace_action_instances(back)
    shorter = without_detours(found)
    if shorter is not found and _validate(problem, shorter)[0]:
        found = shorter
    valid, why = (True, "") if found is shorter else _validate(problem, found)
    if not valid:
        return PlanResult(
            PlanStatus.ERROR,
            planner,
            [],
            time.perf_counter() - start,
            f"plan failed validation: {why}",
        )
    actions = [action_to_pddl(a) for a in found.actions]
    return PlanResult(PlanStatus.SOLVED, planner, actions, time.perf_counter() - start, message)


def action_to_pddl(action: Any) -> str:
    """``(go-in-rm roomb doorb)`` for a unified-planning action instance."""
    words = [action.action.name, *(str(p) for p in action.actual_parameters)]
    return "(" + " ".join(words) + ")"


class PlanTextError(DDPError, ValueError):
    """An action in PDDL syntax that is not one of the problem's: not ``(name arg ...)``,
    an unknown action or object, the wrong number or types of arguments."""


def plan_from_pddl(problem: up_model.Problem, actions: list[str]) -> up_plans.SequentialPlan:
    """The unified-planning plan for actions written ``(go-in-rm roomb doorb)``.

    ``PlanTextError`` for an action that does not fit the problem.
    """
    from unified_planning.exceptions import UPTypeError
    from unified_planning.plans import ActionInstance, SequentialPlan

    steps = []
    for text in actions:
        words = text.strip().removeprefix("(").removesuffix(")").split()
        if not words:
            raise PlanTextError(f"not an action: {text!r}")
        name, *args = words
        if not problem.has_action(name):
            raise PlanTextError(f"{text}: no action {name!r} in the problem")
        action = problem.action(name)
        if len(args) != len(action.parameters):
            raise PlanTextError(
                f"{text}: {name} takes {len(action.parameters)} arguments, not {len(args)}"
            )
        unknown = [a for a in args if not problem.has_object(a)]
        if unknown:
            raise PlanTextError(f"{text}: no object {unknown[0]!r} in the problem")
        try:
            steps.append(ActionInstance(action, [problem.object(a) for a in args]))
        except UPTypeError as exc:  # an argument of the wrong type
            raise PlanTextError(f"{text}: {exc}") from None
    return SequentialPlan(steps)


def validate(problem: up_model.Problem, actions: list[str]) -> tuple[bool, str]:
    """Check actions in PDDL syntax against a problem; (valid, reason)."""
    try:
        found = plan_from_pddl(problem, actions)
    except PlanTextError as exc:
        return False, str(exc)
    return _validate(problem, found)


class _Unsupported(Exception):
    pass


def _engine(name: str) -> Any:
    if name in _engines:
        return _engines[name]
    names = list_planners()
    if name not in names:
        raise UnknownPlanner(name, names)
    from unified_planning.shortcuts import OneshotPlanner

    engine = OneshotPlanner(name=_RUN_AS.get(name, name))
    engine.skip_checks = True  # plan_problem checks support itself (no warnings on stderr)
    _private_sas_file(engine)
    _engines[name] = engine
    return engine


def _private_sas_file(engine: Any) -> None:
    """Make Fast Downward write its intermediate ``output.sas`` next to the plan file.

    By default the driver writes it into the current directory, so two planner calls in
    the same directory (two processes, two test runs) overwrite each other's task and
    report nonsense (unsolvable, crashes). The plan file lives in a fresh temporary
    directory per call.
    """
    base_cmd = getattr(engine, "_base_cmd", None)
    if base_cmd is None:
        return

    def with_sas_file(plan_filename: str) -> list[str]:
        sas = os.path.join(os.path.dirname(plan_filename), "output.sas")
        return [*base_cmd(plan_filename), "--sas-file", sas]

    engine._base_cmd = with_sas_file


def _has_own_timeout(engine: Any) -> bool:
    from unified_planning.engines.pddl_planner import PDDLPlanner

    return isinstance(engine, PDDLPlanner)


def _compiled_for(engine: Any, problem: up_model.Problem) -> tuple[up_model.Problem, Any]:
    """The problem in a form the engine supports, with the plan map-back (or None).

    Universal effects and negative preconditions are compiled away by unified-planning
    when the engine cannot handle them (e.g. pyperplan); anything else is unsupported.
    """
    if engine.supports(problem.kind):
        return problem, None
    from unified_planning.engines import CompilationKind
    from unified_planning.shortcuts import Compiler

    needed = []
    if (
        problem.kind.has_forall_effects()
        or problem.kind.has_existential_conditions()
        or (problem.kind.has_universal_conditions())
    ):
        needed.append(CompilationKind.QUANTIFIERS_REMOVING)
    if problem.kind.has_negative_conditions():
        needed.append(CompilationKind.NEGATIVE_CONDITIONS_REMOVING)
    current, backs = problem, []
    for kind in needed:
        with Compiler(problem_kind=current.kind, compilation_kind=kind) as compiler:
            compiled = compiler.compile(current, kind)
        current = compiled.problem
        backs.append(compiled.map_back_action_instance)
    if needed and engine.supports(current.kind):
        return current, _compose(backs)
    features = ", ".join(sorted(str(f).lower() for f in problem.kind.features))
    raise _Unsupported(f"{engine.name} cannot handle this problem ({features})")


def _compose(backs: list[Any]) -> Any:
    """Map an action of the last compiled problem back through every compilation."""

    def back(action: Any) -> Any:
        for step in reversed(backs):
            action = step(action)
        return action

    return back


def _status(result: Any) -> tuple[PlanStatus, str]:
    from unified_planning.engines import PlanGenerationResultStatus as S

    status = result.status
    if status in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY) and result.plan is not None:
        return PlanStatus.SOLVED, ""
    if status in (S.UNSOLVABLE_PROVEN, S.UNSOLVABLE_INCOMPLETELY):
        return PlanStatus.UNSOLVABLE, "the planner found no plan (unsolvable)"
    if status == S.TIMEOUT:
        return PlanStatus.TIMEOUT, "the planner timed out"
    if status == S.UNSUPPORTED_PROBLEM:
        return PlanStatus.UNSUPPORTED, "the planner does not support this problem"
    log = " ".join(str(m.message) for m in (result.log_messages or []))[-300:]
    return PlanStatus.ERROR, f"planner failed ({status.name}){': ' + log if log else ''}"


def _solve(engine: Any, problem: up_model.Problem, timeout_s: float | None) -> tuple:
    from unified_planning.exceptions import UPException

    try:
        with contextlib.redirect_stdout(io.StringIO()):  # no planner chatter on stdout
            result = engine.solve(problem, timeout=timeout_s)
    except (UPException, OSError, subprocess.SubprocessError) as exc:
        # what an engine raises when it fails (its own errors, a planner process that
        # cannot run): a result, not a crash; anything else is a bug and propagates
        return PlanStatus.ERROR, None, f"planner failed: {type(exc).__name__}: {exc}"
    status, message = _status(result)
    return status, result.plan, message


def _child_solve(conn: Any, planner: str, problem: up_model.Problem) -> None:
    status, found, message = _solve(_engine(planner), problem, None)
    actions = [action_to_pddl(a) for a in found.actions] if found is not None else None
    conn.send((status, actions, message))
    conn.close()


def _solve_in_child(planner: str, problem: up_model.Problem, timeout_s: float) -> tuple:
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child_solve, args=(sender, planner, problem), daemon=True)
    child.start()
    sender.close()
    try:
        if not receiver.poll(max(timeout_s, 0.0)):
            return PlanStatus.TIMEOUT, None, f"the planner timed out after {timeout_s:g} s"
        status, actions, message = receiver.recv()
    except EOFError:
        return PlanStatus.ERROR, None, "the planner process died"
    finally:
        if child.is_alive():
            child.kill()
        child.join()
        receiver.close()
    found = plan_from_pddl(problem, actions) if actions is not None else None
    return status, found, message


def _validate(problem: up_model.Problem, found: Any) -> tuple[bool, str]:
    """(valid, reason). A plan the validator rejects is invalid, and so is one it cannot
    check: unified-planning reports that (no validator for the problem's kind, a feature it
    does not simulate) as a ``UPException``. Any other exception is a bug and propagates."""
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.exceptions import UPException
    from unified_planning.shortcuts import PlanValidator

    key = (problem.kind, found.kind)
    try:
        if key not in _validators:
            validator = PlanValidator(problem_kind=problem.kind, plan_kind=found.kind)
            validator.skip_checks = True
            _validators[key] = validator
        result = _validators[key].validate(problem, found)
    except UPException as exc:
        return False, f"{type(exc).__name__}: {exc}"
    if result.status == ValidationResultStatus.VALID:
        return True, ""
    reason = getattr(result, "reason", None) or getattr(result, "inapplicable_action", None)
    return False, str(reason or result.status.name)
