"""Plan-as-advice on Example 1: the OCT term (eq. 12) biases behaviors, the loop stays safe."""

from pathlib import Path

import numpy as np
import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1"

pytestmark = pytest.mark.scenario


class Influence:
    """A hook that applies a constant influence column (like an executor's operator)."""

    def __init__(self, values: dict[str, float]) -> None:
        self.values = values

    def on_start(self, state) -> None:
        col = np.zeros(len(state.behavior_names))
        for name, v in self.values.items():
            col[state.behavior_names.index(name)] = v
        state.engine.set_influence(col)

    def on_tick(self, tick, time_s, state) -> None:
        pass


@pytest.mark.parametrize("seed", [0, 1])
def test_muting_close_to_door_makes_the_robot_pass_the_door(ddp_run, seed):
    run = ddp_run(EXAMPLE, seed=seed, seconds=30.0, hooks=[Influence({"CloseToDoor": -10.0})])
    assert run.activations["CloseToDoor"].max() < 0.5
    assert run.activations["TurnToDoor"].max() < 0.2
    assert run.first_time_in("rooma") is None
    assert run.truth["y"].max() > 8.0  # went on along the corridor, past the door
    assert run.recognized("InRoom") == []
    assert run.longest_contact_s() < 0.5
