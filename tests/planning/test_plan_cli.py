"""``ddp plan``: output, exit codes and error positions."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from cases import IPC, OFFICE_DOMAIN, UNSOLVABLE, office_problem_file

from ddp.cli import main


def run(capfd, *args):
    code = main(["plan", *map(str, args)])
    out, err = capfd.readouterr()  # file-descriptor level: a planner's subprocess too
    return code, out, err


def test_plain_output_is_only_the_plan(capfd):
    code, out, err = run(capfd, *IPC["blocks"])
    assert code == 0
    lines = out.splitlines()
    assert lines and all(line.startswith("(") and line.endswith(")") for line in lines)
    assert "(stack d c)" in lines


def test_json_output(capfd):
    code, out, _ = run(capfd, OFFICE_DOMAIN, office_problem_file(2), "--json")
    data = json.loads(out)
    assert code == 0
    assert data["status"] == "solved" and data["planner"] == "fast-downward"
    assert "(deliver letter1 roomb)" in data["plan"]
    assert isinstance(data["seconds"], float) and data["seconds"] > 0


def test_pyperplan_by_name(capfd):
    code, out, _ = run(capfd, OFFICE_DOMAIN, office_problem_file(2), "--planner", "pyperplan")
    assert code == 0 and "(pick-up letter1 rooma)" in out.splitlines()


def test_unsolvable_exits_1_saying_so(capfd):
    code, out, err = run(capfd, *UNSOLVABLE)
    assert code == 1 and out == ""
    assert "unsolvable" in err


def test_unsolvable_json_still_prints_the_object(capfd):
    code, out, _ = run(capfd, *UNSOLVABLE, "--json")
    assert code == 1 and json.loads(out)["status"] == "unsolvable"


def test_timeout_exits_1_saying_so(capfd):
    code, out, err = run(capfd, OFFICE_DOMAIN, office_problem_file(50), "--timeout", "0.01")
    assert code == 1 and out == ""
    assert "timeout" in err


BAD_PROBLEMS = {
    # name: (text, line, col)
    "missing paren": (
        "(define (problem x) (:domain office)\n (:objects a - room)\n (:init (in-corridor))\n"
        " (:goal (in-room a))",
        4,
        21,
    ),
    "undefined predicate": (
        "(define (problem x) (:domain office)\n (:objects a - room)\n"
        " (:init (in-corridor) (foo a))\n (:goal (in-room a)))",
        3,
        24,
    ),
    "undefined object": (
        "(define (problem x) (:domain office)\n (:objects a - room)\n (:init (in-corridor))\n"
        " (:goal (in-room b)))",
        4,
        18,
    ),
    "unknown type": (
        "(define (problem x) (:domain office)\n (:objects a - rom)\n (:init (in-corridor))\n"
        " (:goal (in-room a)))",
        2,
        16,
    ),
}


@pytest.mark.parametrize("name", sorted(BAD_PROBLEMS))
def test_malformed_problem_exits_2_with_file_line_col(capfd, tmp_path, name):
    text, line, col = BAD_PROBLEMS[name]
    bad = tmp_path / "bad.pddl"
    bad.write_text(text)
    code, out, err = run(capfd, OFFICE_DOMAIN, bad)
    assert code == 2 and out == ""
    assert err.startswith(f"{bad}:{line}:{col}: "), err
    assert "Traceback" not in err


def test_malformed_domain_is_blamed_on_the_domain_file(capfd, tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text("(define (domain d)\n  (:predicates (p))\n  (:action a :parameters ()\n")
    code, _, err = run(capfd, domain, office_problem_file(2))
    assert code == 2 and err.startswith(f"{domain}:")


def test_unknown_planner_exits_2_listing_names(capfd):
    code, out, err = run(capfd, *IPC["blocks"], "--planner", "nope")
    assert code == 2 and out == ""
    assert "fast-downward" in err and "pyperplan" in err


def test_planner_list(capfd):
    code, out, _ = run(capfd, "--planner", "list")
    assert code == 0 and {"fast-downward", "pyperplan"} <= set(out.split())


def test_as_a_separate_process_stdout_holds_only_the_plan():
    proc = subprocess.run(
        [sys.executable, "-m", "ddp.cli", "plan", *map(str, IPC["gripper"])],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip()
    assert all(
        line.startswith("(move ") or line.startswith("(pick ") or line.startswith("(drop ")
        for line in proc.stdout.splitlines()
    )
