"""Named planning cases with their expected outcome, shared by the planning tests."""

from __future__ import annotations

from pathlib import Path

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "domains" / "pddl" / "office"
OFFICE_DOMAIN = OFFICE / "domain.pddl"


def office_problem_file(rooms: int) -> Path:
    return OFFICE / "problems" / f"office-{rooms}.pddl"


# name -> (domain, problem); all solvable with Fast Downward
IPC = {
    "blocks": (DATA / "blocks" / "domain.pddl", DATA / "blocks" / "problem.pddl"),
    "gripper": (DATA / "gripper" / "domain.pddl", DATA / "gripper" / "problem.pddl"),
    "depot": (DATA / "depot" / "domain.pddl", DATA / "depot" / "problem.pddl"),
    "miconic-adl": (DATA / "miconic" / "domain.pddl", DATA / "miconic" / "problem.pddl"),
}
# STRIPS ones pyperplan handles too
PYPERPLAN_IPC = ("blocks", "gripper", "depot")
UNSOLVABLE = (DATA / "blocks" / "domain.pddl", DATA / "blocks" / "unsolvable.pddl")
