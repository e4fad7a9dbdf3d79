"""The mail-delivery mission end to end: Fast Downward, clingo (belief base and recognizer)
and pymunk, the executor biasing behaviors. Each case states what must happen and why."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import polars as pl
import pytest

MISSION = Path(__file__).resolve().parents[2] / "examples" / "mail_delivery"
DOOR_Y = {"doora": 3.95, "doorb": 8.45, "doorc": 12.95}  # door centres in arena.toml

pytestmark = pytest.mark.scenario


def events(run, kind: str) -> list[dict]:
    return [e for e in run.plan_events if e["event"] == kind]


def fact_events(run, kind: str, fact: str | None = None) -> list[dict]:
    """The facts.jsonl objects of one kind (and fact), with source and reason."""
    lines = (run.run_dir / "facts.jsonl").read_text().splitlines()
    rows = [json.loads(line) for line in lines if line]
    return [r for r in rows if r["event"] == kind and (fact is None or r["fact"] == fact)]


def believed_at_end(run) -> set[str]:
    """Facts asserted/accepted and not retracted afterwards (from facts.jsonl)."""
    held: set[str] = set()
    for row in run.facts.iter_rows(named=True):
        if row["event"] in ("asserted", "accepted"):
            held.add(row["fact"])
        elif row["event"] == "retracted":
            held.discard(row["fact"])
    return held


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mission_succeeds(ddp_run, seed):
    run = ddp_run(MISSION, seed=seed)
    assert run.summary["goal_status"] == "reached", run.summary
    # the plan, and the operators in their order, each finished by its effects
    first = events(run, "plan")[0]
    assert first["plan"] == [
        "go-to-door(roomb)",
        "go-in-rm(roomb, doorb)",
        "deliver(letter1, roomb)",
    ]
    assert first["planner"] == "fast-downward" and first["seconds"] > 0
    ops = [e["operator"] for e in events(run, "operator")]
    assert ops == first["plan"]
    assert [e["operator"] for e in events(run, "done")] == first["plan"]
    assert events(run, "replan") == []
    # InRoom(roomb) recognized from the chronicle and accepted; the robot is there
    accepted = fact_events(run, "accepted", "InRoom(roomb)")
    assert fact_events(run, "recognized", "InRoom(roomb)") and accepted
    t_in = accepted[0]["time"]
    assert run.region_at(t_in) == "roomb"
    assert run.region_at(float(run.truth["time"][-1])) == "roomb"
    end = believed_at_end(run)
    assert "Delivered(letter1)" in end and "Carrying(letter1)" not in end
    assert {f for f in end if f.startswith("InRoom(")} == {"InRoom(roomb)"}
    assert "InCorridor" not in end
    # it got there through behaviors only: it passed doora without turning in
    assert run.first_time_in("rooma") is None
    go_in = events(run, "operator")[1]["time"]
    before = run.activations.filter(pl.col("time") < go_in)
    assert before["TurnToDoor"].max() < 0.5, "go-to-door keeps the robot from turning in"
    passed = run.truth.filter((pl.col("time") < go_in) & (pl.col("y") > DOOR_Y["doora"] + 0.5))
    assert passed.height > 0
    assert run.longest_contact_s() < 1.0


def test_goal_reached_on_the_way_skips_the_rest(ddp_run):
    """The addressee meets the robot in the corridor and takes the letter (an external
    fact at 12 s, the paper's opportunistic delivery): the remaining operators are skipped."""
    run = ddp_run(MISSION, seed=0, faults={"assert_fact": "Delivered(letter1)@12"})
    skipped = [e["operator"] for e in events(run, "skip")]
    assert skipped == ["go-to-door(roomb)", "go-in-rm(roomb, doorb)", "deliver(letter1, roomb)"]
    (reached,) = events(run, "goal_reached")
    assert 12.0 <= reached["time"] < 12.1
    assert run.summary["goal_status"] == "reached"
    assert run.first_time_in("roomb") is None  # it never had to go there


@pytest.mark.parametrize("fault", ["door_closed", "door_blocked"])
def test_impassable_door_makes_the_goal_unreachable(ddp_run, fault):
    """Blocked(doorb) is a hypothesis: retracted once to try again, final the second time."""
    run = ddp_run(MISSION, seed=0, seconds=300, faults={fault: "doorb"})
    assert run.first_time_in("roomb") is None
    assert len(fact_events(run, "asserted", "Blocked(doorb)")) == 2, "believed, retried, again"
    (retry,) = fact_events(run, "retracted", "Blocked(doorb)")
    assert retry["reason"].startswith("retry 2 of 2")
    assert events(run, "replan"), "the failed operator leads to replanning"
    (unreachable,) = events(run, "goal_unreachable")
    assert "unsolvable" in unreachable["reason"] and "Blocked(doorb)" in unreachable["reason"]
    assert "go-in-rm(roomb, doorb) failed 2 times" in unreachable["reason"]
    assert run.summary["goal_status"] == "unreachable"
    assert run.status == "stopped"
    assert run.longest_contact_s() < 2.0


def test_time_out_at_a_closed_door_makes_the_goal_unreachable(ddp_run):
    """doorc closed too, so the robot cannot go elsewhere: go-in-rm(roomb, doorb) runs into
    its time-out, the failure is believed and the replan finds no plan."""
    run = ddp_run(MISSION, seed=1, seconds=300, faults={"door_closed": ["doorb", "doorc"]})
    timeouts = [e for e in events(run, "replan") if e["reason"].startswith("time-out")]
    assert timeouts and timeouts[0]["reason"].startswith(
        "time-out: go-in-rm(roomb, doorb) ran 40.0 s"
    )
    blocked = fact_events(run, "asserted", "Blocked(doorb)")
    assert len(blocked) == 2  # once, and once more after the retry
    assert all(
        b["source"]
        == {"kind": "executor", "operator": "go-in-rm(roomb, doorb)", "why": "the operator failed"}
        for b in blocked
    )
    assert run.summary["goal_status"] == "unreachable"
    assert all(run.first_time_in(r) is None for r in ("roomb", "roomc"))
    assert run.longest_contact_s() < 2.0


def test_moderate_odometry_drift_stays_within_localization_tolerance(ddp_run):
    run = ddp_run(MISSION, seed=1, faults={"odometry_drift": 3.0})
    assert run.summary["goal_status"] == "reached"
    assert run.region_at(float(run.truth["time"][-1])) == "roomb"
    drift = (run.truth["x"] - run.truth["odom_x"]).abs().max()
    assert drift > 0.05  # the drift is real


@pytest.mark.parametrize("seed", [3, 4])
def test_large_odometry_drift_is_corrected_by_localization_on_the_laser(ddp_run, seed):
    """Odometry 8x noisier: dead reckoning is soon off by more than the door radius, but
    the pose estimate (Monte Carlo localization against the floor plan) is not."""
    run = ddp_run(MISSION, seed=seed, seconds=110, faults={"odometry_drift": 8.0})
    assert run.summary["goal_status"] == "reached"
    assert run.region_at(float(run.truth["time"][-1])) == "roomb"
    t = run.truth
    odom = ((t["x"] - t["odom_x"]) ** 2 + (t["y"] - t["odom_y"]) ** 2).sqrt().max()
    est = ((t["x"] - t["est_x"]) ** 2 + (t["y"] - t["est_y"]) ** 2).sqrt().max()
    assert odom > 1.0 and est < 0.6, (odom, est)


@pytest.mark.parametrize("seed", [3, 4])
def test_large_odometry_drift_with_dead_reckoning_alone_ends_in_a_clear_failure(
    ddp_run, tmp_path, seed
):
    """``pose = "odometry"``: At(doorb) comes too early (go-in-rm finds no door and times
    out) or never (go-to-door times out); either way a time-out and a clear reason."""
    folder = tmp_path / "mission"
    shutil.copytree(MISSION, folder)
    scenario = folder / "scenario.toml"
    text = scenario.read_text().replace('"../../', f'"{MISSION.parents[1]}/')
    scenario.write_text(
        text.replace("at_door_m = [1.3, 1.6]", 'at_door_m = [1.3, 1.6]\npose = "odometry"')
    )
    run = ddp_run(folder, seed=seed, seconds=110, faults={"odometry_drift": 8.0})
    replans = events(run, "replan")
    assert replans and replans[0]["reason"].startswith("time-out: go-")
    status = run.summary["goal_status"]
    assert status in ("unreachable", "not reached")
    if status == "unreachable":
        assert "Blocked(doorb)" in events(run, "goal_unreachable")[0]["reason"]
    else:
        assert "before the goal held" in run.summary["goal_reason"]
    assert fact_events(run, "accepted", "InRoom(roomb)") == []
    assert run.longest_contact_s() < 2.0


@pytest.mark.parametrize("at", [10.0, 40.0])  # on the way, and after the first goal held
def test_new_goal_mid_run_replans_and_is_reached(ddp_run, at):
    run = ddp_run(MISSION, seed=0, faults={"new_goal": f"Delivered(letter2)@{at:g}"})
    (replan,) = events(run, "replan")
    assert replan["reason"] == "new goal Delivered(letter2)" and at <= replan["time"] < at + 0.1
    plans = events(run, "plan")
    assert len(plans) == 2 and "deliver(letter2, roomb)" in plans[1]["plan"]
    assert plans[1]["goals"] == ["Delivered(letter1)", "Delivered(letter2)"]
    assert run.summary["goal_status"] == "reached"
    assert {"Delivered(letter1)", "Delivered(letter2)"} <= believed_at_end(run)


def test_unplugged_deliberation_still_runs_safely(ddp_run):
    run = ddp_run(MISSION, seed=0, seconds=60, skip_sections=("deliberation", "faults"))
    assert run.plan_events == []
    assert "goal_status" not in run.summary
    assert run.longest_contact_s() < 1.0
    assert run.status == "completed"
    # without advice the behaviors take the first wide door, as in Example 1
    assert run.first_time_in("rooma") is not None


MAILROOM = MISSION / "mailroom.toml"


@pytest.mark.parametrize("seed", [0, 1])
def test_mission_from_the_mail_room(ddp_run, seed):
    """pick-up is symbolic; leave-rm takes the robot out of the mail room (CloseToDoor
    stimulated finds the door), the pose estimate back in the corridor gives InCorridor,
    which retracts InRoom(mailroom); then the corridor mission as before."""
    run = ddp_run(MAILROOM, seed=seed)
    plan = [
        "pick-up(letter1, mailroom)",
        "leave-rm(mailroom)",
        "go-to-door(roomb)",
        "go-in-rm(roomb, doorb)",
        "deliver(letter1, roomb)",
    ]
    assert events(run, "plan")[0]["plan"] == plan
    assert [e["operator"] for e in events(run, "done")] == plan
    assert run.summary["goal_status"] == "reached"
    (gone,) = fact_events(run, "retracted", "InRoom(mailroom)")
    assert gone["reason"] == "superseded by InCorridor"
    assert run.region_at(0.0) == "mailroom" and run.region_at(gone["time"]) == "corridor"
    (inside,) = fact_events(run, "accepted", "InRoom(roomb)")
    assert run.region_at(inside["time"]) == "roomb"
    end = believed_at_end(run)
    assert {f for f in end if f.startswith("InRoom(")} == {"InRoom(roomb)"}
    assert run.longest_contact_s() < 1.0
