"""``ddp plan`` on the IPC corpus (tests/data/ipc): every problem solved, every plan valid
for an independent validator (unified-planning's, ``ipc_oracle``), costs as it counts them.

The corpus holds the kinds that unified-planning cannot read or plan for (logistics00,
zenotravel, storage, tidybot, floortile; the action costs of elevators, transport,
woodworking) and the problem that took it half a minute (nomystery). No IPC domain with
derived predicates: unified-planning's reader has none, so there would be no independent
oracle; ``test_pddl_reader_and_simulator`` covers them on a domain small enough to
check by hand.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from ipc_oracle import corpus, validate

from ddp.planning import plan
from ddp.planning.pddl_reader import read_task
from ddp.planning.result import PlanStatus
from ddp.planning.simulator import check_plan

CASES = {case.name: case for case in corpus()}


def test_the_corpus_has_the_domains_that_failed():
    failed_before = {
        "logistics00",
        "zenotravel",
        "storage",
        "tidybot",
        "floortile",
        "elevators",
        "transport",
        "woodworking",
        "nomystery",
    }
    assert failed_before <= set(CASES)
    assert len(CASES) >= 30


@pytest.mark.parametrize("name", sorted(CASES))
def test_solved_and_valid_with_the_cost_the_oracle_counts(name, tmp_path):
    case = CASES[name]
    result = plan(case.domain, case.problem)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.planner == "fast-downward" and result.note == ""
    verdict = validate(case, result.actions, tmp_path)
    assert verdict.valid, verdict.reason
    assert result.cost == verdict.cost
    # the simulator and the oracle agree on a plan that stops one step short
    short = result.actions[:-1]
    assert check_plan(read_task(case.domain, case.problem), short).valid == (
        validate(case, short, tmp_path).valid
    )


@pytest.mark.parametrize("name", ["zenotravel", "elevators", "nomystery"])
def test_the_command_prints_the_plan_and_its_cost(name):
    case = CASES[name]
    proc = subprocess.run(
        [sys.executable, "-m", "ddp.cli", "plan", str(case.domain), str(case.problem), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    data = json.loads(proc.stdout)
    assert data["status"] == "solved" and data["plan"]
    assert isinstance(data["cost"], int) and data["cost"] >= len(data["plan"]) > 0
    stages = {"startup_s", "read_s", "translate_s", "search_s", "validate_s"}
    assert stages <= set(data["timings"])


def test_another_planner_on_files_unified_planning_cannot_read_gets_fast_downward(tmp_path):
    case = CASES["zenotravel"]
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "ddp.cli",
            "plan",
            str(case.domain),
            str(case.problem),
            "--planner",
            "pyperplan",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    note = proc.stderr.splitlines()
    assert len(note) == 1 and "unified-planning cannot read" in note[0]
    assert f"{case.domain}:35:" in note[0] and "Fast Downward gets the files directly" in note[0]
    actions = proc.stdout.splitlines()
    assert validate(case, actions, tmp_path).valid
