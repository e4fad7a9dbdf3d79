from pathlib import Path

import pytest

from ddp.beliefbase import BeliefBase, Source

ROOT = Path(__file__).resolve().parents[2]
OFFICE_RULES = ROOT / "domains" / "pddl" / "office" / "beliefs.lp"
RUN_DIR = Path(__file__).parent / "data" / "run"


@pytest.fixture
def office() -> BeliefBase:
    """Two rooms on a corridor, the robot in the corridor at time 0."""
    base = BeliefBase([OFFICE_RULES])
    base.seed(["DoorOf(doora, rooma)", "DoorOf(doorb, roomb)", "InCorridor"], 0.0, Source("domain"))
    return base


def chronicle(**points: float) -> Source:
    return Source.chronicle("inroom", points or {"t4": 1.0})
