import pytest
from support import OFFICE_RULES

from ddp.beliefbase import BeliefBase, Source


@pytest.fixture
def office() -> BeliefBase:
    """Two rooms on a corridor, the robot in the corridor at time 0."""
    base = BeliefBase([OFFICE_RULES])
    base.seed(["DoorOf(doora, rooma)", "DoorOf(doorb, roomb)", "InCorridor"], 0.0, Source("domain"))
    return base
