"""Shared data of the belief-base tests: the office rules, a recorded run, sources."""

from pathlib import Path

from ddp.beliefbase import Source

ROOT = Path(__file__).resolve().parents[2]
OFFICE_RULES = ROOT / "domains" / "pddl" / "office" / "beliefs.lp"
RUN_DIR = Path(__file__).parent / "data" / "run"


def chronicle(**points: float) -> Source:
    return Source.chronicle("inroom", points or {"t4": 1.0})
