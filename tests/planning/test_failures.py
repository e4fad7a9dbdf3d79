"""What is reported and what propagates: input errors and planner failures are reported
(``InputError``, an ``error`` result, an invalid plan); an exception shaped like a bug
(``AttributeError``, ``RuntimeError``, ...) is not relabelled as any of those."""

from __future__ import annotations

import re
import tempfile

import fast_downward.translate.main as fd_translator
import pytest
from cases import IPC, OFFICE_DOMAIN, ROOT, UNSOLVABLE, office_problem_file
from fast_downward.translate.pddl_parser import ParseError
from unified_planning.engines.pddl_planner import PDDLPlanner
from unified_planning.engines.plan_validator import SequentialPlanValidator
from unified_planning.exceptions import UPProblemDefinitionError
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import get_environment

from ddp.cli import main
from ddp.errors import InputError
from ddp.planning import fd_direct, list_planners, plan, plan_problem, read_problem, validate
from ddp.planning import planners as planners_module
from ddp.planning.fd_inprocess import TRANSLATE_CRITICAL_ERROR, _exit_code
from ddp.planning.planners import PlanTextError, plan_from_pddl
from ddp.planning.result import PlanStatus

BUGS = [
    AttributeError("'NoneType' object has no attribute 'x'"),
    RuntimeError("bug"),
    KeyError("k"),
]
SYNTAX_ERROR = (
    "(define (problem x) (:domain office)\n (:objects a - room)\n (:init (in-corridor))\n"
    " (:goal (in-room a))"
)


def fresh_office(tmp_path):
    """Copies of the office domain and a problem: paths the reader's cache has not seen."""
    domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain.write_text(OFFICE_DOMAIN.read_text())
    problem.write_text(office_problem_file(2).read_text())
    return domain, problem


def raising(exc):
    def fail(*args, **kwargs):
        raise exc

    return fail


# reading PDDL


@pytest.mark.parametrize("bug", BUGS, ids=lambda e: type(e).__name__)
def test_a_bug_in_the_reader_is_not_malformed_pddl(tmp_path, monkeypatch, bug):
    domain, problem = fresh_office(tmp_path)
    monkeypatch.setattr(PDDLReader, "parse_problem", raising(bug))
    with pytest.raises(type(bug)) as info:
        read_problem(domain, problem)
    assert not isinstance(info.value, InputError)
    assert info.value is bug


def test_a_bug_in_the_reader_is_a_bug_not_exit_2(tmp_path, monkeypatch, capsys):
    # pyperplan: a planner that plans through unified-planning's reader
    domain, problem = fresh_office(tmp_path)
    monkeypatch.setattr(PDDLReader, "parse_problem", raising(AttributeError("bug")))
    reports = tmp_path / "reports"  # the bug report goes here, not into the system's /tmp
    reports.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(reports))
    assert main(["plan", str(domain), str(problem), "--planner", "pyperplan"]) == 3
    err = capsys.readouterr().err
    assert "internal error" in err and "AttributeError: bug" in err
    (report,) = reports.glob("ddp-bug-*.txt")
    assert "AttributeError: bug" in report.read_text()


def test_a_real_syntax_error_is_file_line_col_and_exit_2(tmp_path, capsys):
    domain, _ = fresh_office(tmp_path)
    bad = tmp_path / "bad.pddl"
    bad.write_text(SYNTAX_ERROR)
    assert main(["plan", str(domain), str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{bad}:4:21: missing ')' at the end of the file: the '(' at 1:1"), err
    assert "Traceback" not in err


def test_an_undeclared_type_is_located_in_the_file(tmp_path):
    domain, _ = fresh_office(tmp_path)
    bad = tmp_path / "bad.pddl"
    bad.write_text(SYNTAX_ERROR.replace("- room", "- rom") + ")")
    with pytest.raises(InputError) as info:
        read_problem(domain, bad)
    assert (info.value.line, info.value.col) == (2, 16)
    assert "'rom'" in info.value.message


def test_a_name_defined_twice_is_input_error(tmp_path):
    domain, _ = fresh_office(tmp_path)
    bad = tmp_path / "bad.pddl"
    bad.write_text(SYNTAX_ERROR.replace("a - room", "a a - room") + ")")
    with pytest.raises(InputError, match="already defined") as info:
        read_problem(domain, bad)
    assert info.value.path == bad


def test_unreadable_and_undecodable_files_are_input_errors(tmp_path):
    domain, _ = fresh_office(tmp_path)
    folder = tmp_path / "folder.pddl"
    folder.mkdir()
    with pytest.raises(InputError, match="cannot read") as info:
        read_problem(domain, folder)
    assert info.value.path == folder
    binary = tmp_path / "binary.pddl"
    binary.write_bytes(b"(define (problem \xff\xfe)")
    with pytest.raises(InputError, match="not UTF-8") as info:
        read_problem(domain, binary)
    assert info.value.path == binary


# reading and validating plans


@pytest.mark.parametrize(
    ("actions", "reason"),
    [
        (["()"], "not an action"),
        (["(fly rooma)"], "no action 'fly'"),
        (["(go-to-door nowhere)"], "no object 'nowhere'"),
        (["(go-to-door rooma roomb)"], "takes 1 arguments, not 2"),
        (["(go-to-door letter1)"], "letter1 can't be assigned"),
    ],
)
def test_plan_text_that_does_not_fit_the_problem_is_invalid(actions, reason):
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    with pytest.raises(PlanTextError, match=re.escape(reason)):
        plan_from_pddl(problem, actions)
    valid, why = validate(problem, actions)
    assert not valid and reason in why


def test_a_plan_that_does_not_reach_the_goal_is_invalid():
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    assert validate(problem, ["(go-to-door rooma)"]) == (
        False,
        "FailedValidationReason.UNSATISFIED_GOALS",
    )
    good = plan(OFFICE_DOMAIN, office_problem_file(2))
    assert validate(problem, good.actions) == (True, "")


@pytest.mark.parametrize("bug", BUGS, ids=lambda e: type(e).__name__)
def test_a_bug_while_reading_a_plan_is_not_an_invalid_plan(monkeypatch, bug):
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    monkeypatch.setattr(planners_module, "plan_from_pddl", raising(bug))
    with pytest.raises(type(bug)):
        validate(problem, ["(go-to-door rooma)"])


def test_a_bug_in_the_validator_propagates_its_complaint_does_not(monkeypatch):
    problem = read_problem(OFFICE_DOMAIN, office_problem_file(2))
    monkeypatch.setattr(SequentialPlanValidator, "_validate", raising(RuntimeError("bug")))
    with pytest.raises(RuntimeError, match="bug"):
        validate(problem, ["(go-to-door rooma)"])
    complaint = UPProblemDefinitionError("more than one quality metric")
    monkeypatch.setattr(SequentialPlanValidator, "_validate", raising(complaint))
    valid, why = validate(problem, ["(go-to-door rooma)"])
    assert not valid and why == "UPProblemDefinitionError: more than one quality metric"


# engines


def test_an_engine_that_breaks_while_listed_is_not_silently_dropped(monkeypatch):
    class Broken:
        @staticmethod
        def is_oneshot_planner():
            raise RuntimeError("bug")

    factory = get_environment().factory
    list_planners()  # the environment set up (our engine registered) before patching
    monkeypatch.setitem(factory._engines, "broken", Broken)
    with pytest.raises(RuntimeError, match="bug"):
        list_planners()


def test_docs_list_the_installed_planners():
    docs = (ROOT / "docs" / "planning.md").read_text()
    block = docs.split("$ ddp plan --planner list\n", 1)[1].split("```", 1)[0]
    assert block.split() == list_planners()


def test_a_planner_that_raises_is_an_error_result(monkeypatch):
    problem = read_problem(*IPC["blocks"])
    monkeypatch.setattr(PDDLPlanner, "_solve", raising(OSError("no such binary")))
    result = plan_problem(problem, "fast-downward")
    assert result.status is PlanStatus.ERROR and not result.actions
    assert result.message == "planner failed: OSError: no such binary"


def test_a_search_binary_that_cannot_run_is_an_error_result(monkeypatch, tmp_path):
    monkeypatch.setattr(fd_direct, "SEARCH_BINARY", tmp_path / "no-such-binary")
    result = plan(*IPC["blocks"])
    assert result.status is PlanStatus.ERROR and not result.actions
    assert "cannot run the search" in result.message and "no-such-binary" in result.message


# the in-process translator


def test_translator_exit_codes():
    assert _exit_code(SystemExit()) == (0, "")
    assert _exit_code(SystemExit(0)) == (0, "")
    assert _exit_code(SystemExit(1)) == (TRANSLATE_CRITICAL_ERROR, "exit code 1")
    assert _exit_code(SystemExit(21)) == (21, "exit code 21")
    assert _exit_code(SystemExit("Error: no")) == (TRANSLATE_CRITICAL_ERROR, "Error: no")


@pytest.mark.parametrize(
    "failure",
    [SystemExit("Error: object fluents not supported"), ParseError("Missing ')'")],
    ids=["SystemExit", "ParseError"],
)
def test_a_translator_that_rejects_the_task_is_an_error_not_unsolvable(monkeypatch, failure):
    problem = read_problem(*IPC["blocks"])
    monkeypatch.setattr(fd_translator, "main", raising(failure))
    result = plan_problem(problem, planner="fast-downward-inprocess")
    assert result.status is PlanStatus.ERROR, result
    assert "INTERNAL_ERROR" in result.message and f"translator failed: {failure}" in result.message
    # the same on the direct path (translator in a forked child of this process)
    direct = plan(*IPC["blocks"])
    assert direct.status is PlanStatus.ERROR, direct
    assert f"translator: {failure}" in direct.message


def test_a_translator_crash_is_an_error_naming_it(monkeypatch):
    problem = read_problem(*UNSOLVABLE)
    monkeypatch.setattr(fd_translator, "main", raising(RuntimeError("bug in translator")))
    for result in (plan_problem(problem, "fast-downward-inprocess"), plan(*UNSOLVABLE)):
        assert result.status is PlanStatus.ERROR
        assert "RuntimeError: bug in translator" in result.message
