"""``PlanResult`` and ``PlanStatus``: typed statuses that still read and print as strings."""

from __future__ import annotations

import ast
import inspect
import json

import pytest

from ddp.planning import PlanResult
from ddp.planning import result as result_module
from ddp.planning.result import SOLVED_OUTCOMES, PlanStatus


def test_statuses_are_their_strings():
    assert [s.value for s in PlanStatus] == [
        "solved",
        "unsolvable",
        "timeout",
        "unsupported",
        "error",
    ]
    assert PlanStatus.SOLVED == "solved" and f"{PlanStatus.TIMEOUT}" == "timeout"
    assert PlanStatus("unsolvable") is PlanStatus.UNSOLVABLE


def test_old_module_constants_are_the_members():
    for status in PlanStatus:
        assert getattr(result_module, status.name) is status


def test_every_member_has_a_docstring():
    source = ast.parse(inspect.getsource(PlanStatus))
    body = source.body[0].body
    documented = {
        node.targets[0].id
        for node, after in zip(body, body[1:], strict=False)
        if isinstance(node, ast.Assign)
        and isinstance(after, ast.Expr)
        and isinstance(after.value, ast.Constant)
        and isinstance(after.value.value, str)
    }
    assert documented == {s.name for s in PlanStatus}


def test_solved_is_the_solved_outcomes():
    assert {PlanStatus.SOLVED} == SOLVED_OUTCOMES
    for status in PlanStatus:
        assert PlanResult(status, "p").solved == (status in SOLVED_OUTCOMES)


def test_a_string_status_is_converted_and_a_wrong_one_refused():
    result = PlanResult("timeout", "fast-downward")
    assert result.status is PlanStatus.TIMEOUT and not result.solved
    with pytest.raises(ValueError):
        PlanResult("solve", "fast-downward")


def test_json_is_the_plain_strings():
    solved = PlanResult(PlanStatus.SOLVED, "fast-downward", ["(a x)"], 0.1234567)
    assert json.dumps(solved.to_json()) == (
        '{"status": "solved", "planner": "fast-downward", "plan": ["(a x)"], "seconds": 0.123457}'
    )
    assert type(solved.to_json()["status"]) is str
    failed = PlanResult(PlanStatus.TIMEOUT, "pyperplan", seconds=0.5, message="timed out")
    assert json.dumps(failed.to_json()) == (
        '{"status": "timeout", "planner": "pyperplan", "plan": [], "seconds": 0.5,'
        ' "message": "timed out"}'
    )
