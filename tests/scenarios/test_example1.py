"""The paper's Example 1 in the closed loop (real pymunk physics), on several seeds.

The story of Sec. 3 / Fig. 3: Wander briefly, then FollowLeftWall; AvoidColl together
with FollowLeftWall at the round obstacle; the narrow gap ignored; InCorridor falls and
CloseToDoor rises near the door; TurnToDoor, then GoThruDoor; GoThruDoor falls slowly
after the passage; and the online recognizer extracts InRoom once the robot is inside.
"""

import math
from pathlib import Path

import numpy as np
import polars as pl
import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1"
SEEDS = [0, 1, 2]
SECONDS = 32.0
OBSTACLE = (0.45, 2.0)

pytestmark = pytest.mark.scenario


@pytest.fixture(params=SEEDS, ids=lambda s: f"seed{s}")
def run(request, ddp_run):
    return ddp_run(EXAMPLE, seed=request.param, seconds=SECONDS)


def both(run) -> pl.DataFrame:
    return run.activations.join(run.truth, on="time")


def test_enters_the_wide_door_within_bounded_time(run):
    entry = run.first_time_in("rooma")
    assert entry is not None and entry < 25.0
    assert run.region_at(SECONDS) == "rooma"


def test_passes_the_narrow_gap_without_entering(run):
    assert run.time_in_region("closet") == 0.0
    passed = run.truth.filter((pl.col("y") > 3.6) & (pl.col("region") == "corridor"))
    assert passed.height > 0  # the robot did get beyond the gap (y 3.0-3.25) in the corridor


def test_follows_the_left_wall_most_of_the_corridor(run):
    door = run.first_time("CloseToDoor", above=0.5)
    assert door is not None
    assert run.fraction_high("FollowLeftWall", 0.8, start=3.0, end=door) > 0.9
    assert run.fraction_high("FollowRightWall", 0.2) == 0.0


def test_avoids_the_obstacle_while_following_the_wall(run):
    df = both(run).with_columns(
        dist=((pl.col("x") - OBSTACLE[0]) ** 2 + (pl.col("y") - OBSTACLE[1]) ** 2).sqrt()
    )
    together = df.filter((pl.col("AvoidColl") > 0.8) & (pl.col("FollowLeftWall") > 0.8))
    assert together.height >= 10
    assert together["dist"].min() < 0.8


def test_wander_only_briefly_at_the_start(run):
    entry = run.first_time_in("rooma")
    high = run.activations.filter((pl.col("Wander") > 0.5) & (pl.col("time") < entry))
    assert high.height > 0 and high["time"].max() < 2.5
    assert run.fraction_high("Wander", 0.3, start=2.5, end=entry) == 0.0


def test_no_sustained_wall_contact(run):
    assert run.longest_contact_s() < 0.5


def test_fig3_story_at_the_door(run):
    t_ctd = run.first_time("CloseToDoor", above=0.8)
    t_ttd = run.first_time("TurnToDoor", above=0.8)
    t_gtd = run.first_time("GoThruDoor", above=0.8)
    entry = run.first_time_in("rooma")
    assert t_ctd < t_ttd < t_gtd < entry
    # InCorridor was high in the corridor and has fallen by the time TurnToDoor is high
    assert run.fraction_high("InCorridor", 0.8, start=5.0, end=t_ctd - 1.0) > 0.5
    assert run.at(t_ttd)["InCorridor"] < 0.2
    # TurnToDoor hands over to GoThruDoor: low again once GoThruDoor is high
    assert run.at(t_gtd + 1.0)["TurnToDoor"] < 0.2
    assert run.at(t_gtd)["CloseToDoor"] > 0.8
    # GoThruDoor falls after the passage, over more than a few ticks
    t_fall_start = run.last_time("GoThruDoor", above=0.8)
    low = run.activations.filter((pl.col("time") > t_fall_start) & (pl.col("GoThruDoor") < 0.2))
    t_fall_end = float(low["time"][0])
    assert t_fall_start > entry - 0.5
    assert 0.5 < t_fall_end - t_fall_start < 3.0


def test_inroom_recognized_within_2s_after_entering_never_in_the_corridor(run):
    rec = run.recognized("InRoom")
    assert len(rec) == 1
    entry = run.first_time_in("rooma")
    t = rec[0]["time"]
    assert 0.0 <= t - entry <= 2.0
    assert run.region_at(t) == "rooma"


def test_trajectory_is_deterministic_for_a_seed(ddp_run, tmp_path):
    a = ddp_run(EXAMPLE, seed=0, seconds=SECONDS)
    from ddp.scenario import run_scenario

    b = run_scenario(EXAMPLE, seed=0, seconds=8.0, out=tmp_path / "again")
    n = b.truth.height
    assert np.array_equal(a.truth["x"].to_numpy()[:n], b.truth["x"].to_numpy())
    assert math.isclose(a.activations["Wander"][n - 1], b.activations["Wander"][n - 1])
