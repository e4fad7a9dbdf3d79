"""DD&P's own PDDL reader (located errors that name the construct) and its plan simulator
(the validator of every plan ``ddp plan`` prints for files), on cases small enough that
the expected outcome is worked out by hand."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from cases import OFFICE_DOMAIN, office_problem_file

from ddp.cli import main
from ddp.errors import InputError
from ddp.planning import check_pddl, plan
from ddp.planning.pddl_reader import read_task
from ddp.planning.simulator import check_plan

DOMAIN = """(define (domain d)
  (:requirements :typing)
  (:types room box - object)
  (:predicates (at ?r - room) (in ?b - box ?r - room) (carrying ?b - box))
  (:action go :parameters (?from ?to - room)
    :precondition (at ?from) :effect (and (not (at ?from)) (at ?to))))
"""
PROBLEM = """(define (problem p) (:domain d)
  (:objects r1 r2 - room b1 - box)
  (:init (at r1) (in b1 r2))
  (:goal (at r2)))
"""

# name: (file with the error, old text, new text, line, col, message)
BAD = {
    "unknown predicate": (
        "domain",
        ":precondition (at ?from)",
        ":precondition (carying ?from)",
        6,
        20,
        "unknown predicate 'carying' (did you mean 'carrying'?)",
    ),
    "unknown predicate in init": (
        "problem",
        "(in b1 r2)",
        "(inn b1 r2)",
        3,
        19,
        "unknown predicate 'inn' (did you mean 'in'?)",
    ),
    "wrong arity": (
        "problem",
        "(at r2)))",
        "(at r2 r1)))",
        4,
        10,
        "predicate 'at' takes 1 arguments, not 2",
    ),
    "unknown object": (
        "problem",
        "(at r2)))",
        "(at rr2)))",
        4,
        14,
        "unknown object 'rr2' (did you mean 'r2'?)",
    ),
    "unknown variable": (
        "domain",
        "(at ?to))))",
        "(at ?too))))",
        6,
        64,
        "unknown variable '?too' (did you mean '?to'?)",
    ),
    "unknown type": (
        "problem",
        "b1 - box",
        "b1 - bx",
        2,
        31,
        "unknown type 'bx' (did you mean 'box'?)",
    ),
    "type cycle": (
        "domain",
        "(:types room box - object)",
        "(:types room - box box - room)",
        3,
        11,
        "type cycle: room - box - room",
    ),
    "object twice": (
        "problem",
        "r1 r2 - room",
        "r1 r2 r1 - room",
        2,
        19,
        "object 'r1' declared twice (first at 2:13)",
    ),
    "predicate twice": (
        "domain",
        "(carrying ?b - box))",
        "(carrying ?b - box) (at ?b - box))",
        4,
        76,
        "predicate 'at' declared twice (first at 4:17)",
    ),
    "parameter twice": (
        "domain",
        "(?from ?to - room)",
        "(?from ?from - room)",
        5,
        34,
        "parameter '?from' declared twice",
    ),
    "other domain": (
        "problem",
        "(:domain d)",
        "(:domain e)",
        1,
        30,
        "the problem is for domain 'e', the domain file defines 'd'",
    ),
    "unclosed": (
        "problem",
        "(:goal (at r2)))",
        "(:goal (at r2))",
        4,
        18,
        "missing ')' at the end of the file: the '(' at 1:1 is not closed",
    ),
    "extra close": (
        "domain",
        "(at ?to))))",
        "(at ?to)))))",
        6,
        71,
        "unexpected ')': nothing is open here",
    ),
    "numeric condition": (
        "domain",
        ":precondition (at ?from)",
        ":precondition (< 1 2)",
        6,
        19,
        "numeric conditions are not supported",
    ),
    "non-ASCII": (
        "problem",
        "(:objects r1",
        "(:objects r\u00e9",
        2,
        14,
        "non-ASCII character '\u00e9' outside a comment",
    ),
}


def write(tmp_path, domain=DOMAIN, problem=PROBLEM):
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    return d, p


def test_the_good_files_read_and_plan(tmp_path):
    result = plan(*write(tmp_path))
    assert result.solved and result.actions == ["(go r1 r2)"] and result.cost == 1


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_names_the_construct_at_file_line_col(tmp_path, name, capfd):
    blamed, old, new, line, col, message = BAD[name]
    texts = {"domain": DOMAIN, "problem": PROBLEM}
    assert old in texts[blamed]
    texts[blamed] = texts[blamed].replace(old, new, 1)
    domain, problem = write(tmp_path, texts["domain"], texts["problem"])
    path = domain if blamed == "domain" else problem
    with pytest.raises(InputError) as info:
        read_task(domain, problem)
    assert (info.value.path, info.value.line, info.value.col) == (path, line, col)
    assert message in info.value.message
    assert main(["plan", str(domain), str(problem)]) == 2
    out, err = capfd.readouterr()
    assert out == "" and err == f"{path}:{line}:{col}: {info.value.message}\n"


def test_an_empty_file_is_located(tmp_path):
    domain, problem = write(tmp_path, problem="  ; nothing but a comment\n")
    with pytest.raises(InputError, match="empty file") as info:
        read_task(domain, problem)
    assert info.value.path == problem


def test_the_office_typo_of_the_issue_is_named_as_a_process(tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text(OFFICE_DOMAIN.read_text().replace("(carrying ?l) (not", "(carying ?l) (not"))
    proc = subprocess.run(
        [sys.executable, "-m", "ddp.cli", "plan", str(domain), str(office_problem_file(2))],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith(f"{domain}:")
    assert proc.stderr.rstrip().endswith("unknown predicate 'carying' (did you mean 'carrying'?)")
    assert "Traceback" not in proc.stderr and "Not able to handle" not in proc.stderr


def test_check_pddl_uses_the_same_reader(tmp_path):
    domain, problem = write(tmp_path, DOMAIN.replace("(at ?from)", "(carying ?from)", 1))
    with pytest.raises(InputError, match="did you mean 'carrying'"):
        check_pddl(domain)
    assert check_pddl(OFFICE_DOMAIN) == "ok (PDDL domain office: 5 actions, 10 predicates)"


# the simulator's semantics

SEMANTICS_DOMAIN = """(define (domain s)
  (:requirements :adl :derived-predicates :action-costs)
  (:types node)
  (:constants n0 - node)
  (:predicates (edge ?a ?b - node) (open ?a - node) (lit ?a - node)
               (reachable ?a - node) (dark))
  (:functions (total-cost) - number (price ?a - node) - number)
  (:derived (reachable ?a - node)
     (or (= ?a n0) (exists (?b - node) (and (reachable ?b) (edge ?b ?a) (open ?a)))))
  (:derived (dark) (not (exists (?a - node) (lit ?a))))
  (:action open :parameters (?a - node)
     :precondition (not (open ?a))
     :effect (and (open ?a) (increase (total-cost) (price ?a))))
  (:action light :parameters (?a - node)
     :precondition (and (reachable ?a) (dark))
     :effect (and (lit ?a) (forall (?b - node) (when (edge ?a ?b) (lit ?b)))
                  (not (open ?a)) (open ?a) (increase (total-cost) 1))))
"""
SEMANTICS_PROBLEM = """(define (problem s1) (:domain s)
  (:objects n1 n2 n3 - node)
  (:init (edge n0 n1) (edge n1 n2) (edge n2 n3)
         (= (price n0) 5) (= (price n1) 2) (= (price n2) 3) (= (price n3) 9)
         (= (total-cost) 0))
  (:goal (and (lit n3) (open n2)))
  (:metric minimize (total-cost)))
"""


@pytest.mark.parametrize(
    ("actions", "valid", "cost", "reason"),
    [
        # n2 is reachable once n1 and n2 are open (recursion through reachable); lighting
        # n2 lights n3 by the conditional effect; (open n2) is deleted and added: it stays
        (["(open n1)", "(open n2)", "(light n2)"], True, 2 + 3 + 1, ""),
        # n2 is not reachable while n1 is closed
        (["(open n2)", "(light n2)"], False, None, "step 2: (light n2): its precondition"),
        # after lighting something it is no longer dark (the derived negation)
        (["(open n1)", "(light n1)", "(open n2)", "(light n2)"], False, None, "step 4"),
        (["(open n1)", "(open n2)"], False, None, "the goal does not hold"),
        (["(open n9)"], False, None, "no object 'n9'"),
        (["(fly n1)"], False, None, "no action 'fly'"),
        (["(open n1 n2)"], False, None, "takes 1 arguments, not 2"),
    ],
)
def test_simulated_semantics(tmp_path, actions, valid, cost, reason):
    task = read_task(*write(tmp_path, SEMANTICS_DOMAIN, SEMANTICS_PROBLEM))
    verdict = check_plan(task, actions)
    assert (verdict.valid, verdict.cost) == (valid, cost)
    assert reason in verdict.reason


def test_fast_downward_plans_with_derived_predicates_and_costs(tmp_path, capfd):
    domain, problem = write(tmp_path, SEMANTICS_DOMAIN, SEMANTICS_PROBLEM)
    assert main(["plan", str(domain), str(problem), "--json"]) == 0
    data = json.loads(capfd.readouterr().out)
    # the only plans: open n1 and n2 (either order), then light n2 (or n1, which does
    # not reach n3); the cheapest is the one above, any valid one costs 6
    assert sorted(data["plan"][:2]) == ["(open n1)", "(open n2)"]
    assert data["plan"][2:] == ["(light n2)"] and data["cost"] == 6


def test_a_cost_the_problem_leaves_undefined_makes_the_plan_invalid(tmp_path):
    problem = SEMANTICS_PROBLEM.replace("(= (price n3) 9)", "")
    task = read_task(*write(tmp_path, SEMANTICS_DOMAIN, problem))
    verdict = check_plan(task, ["(open n1)", "(open n2)", "(open n3)", "(light n2)"])
    assert not verdict.valid and "no initial value for (price n3)" in verdict.reason


def test_without_a_metric_a_plan_costs_its_length(tmp_path):
    problem = SEMANTICS_PROBLEM.replace("(:metric minimize (total-cost))", "")
    task = read_task(*write(tmp_path, SEMANTICS_DOMAIN, problem))
    assert check_plan(task, ["(open n1)", "(open n2)", "(light n2)"]).cost == 3


def test_the_timings_flag_prints_the_split(tmp_path, capfd):
    domain, problem = write(tmp_path)
    assert main(["plan", str(domain), str(problem), "--timings"]) == 0
    out, err = capfd.readouterr()
    assert out == "(go r1 r2)\n"
    (line,) = err.splitlines()
    for stage in ("read", "translate", "search", "validate", "planning"):
        assert f"{stage} " in line
