"""The office sensor filters on real sensor data: doors, gaps, walls, corridor."""

import math
from pathlib import Path

import pytest

from ddp.domains.office.percepts import OfficePerception
from ddp.sim.arena import Start, load_arena
from ddp.sim.robot import Noise
from ddp.sim.world import Command, World

ARENA = load_arena(Path(__file__).resolve().parents[3] / "examples" / "example1" / "arena.toml")


def perceive_at(x, y, heading_deg=90.0, ticks=20):
    world = World(ARENA, noise=Noise.ideal(), start=Start("probe", x, y, math.radians(heading_deg)))
    perception = OfficePerception(spec=world.spec)
    p = None
    for _ in range(ticks):
        p = perception.update(world.sense())
        world.step(Command(0.0, 0.0))
    return perception, p


def test_the_wide_door_is_detected_and_tracked_in_the_world_frame():
    perception, p = perceive_at(0.63, 4.6)
    assert p.door_known
    door = perception.door
    assert door.width_m == pytest.approx(0.9, abs=0.12)
    assert (door.cx, door.cy) == pytest.approx((0.0, 6.05), abs=0.1)
    assert (door.nx, door.ny) == pytest.approx((-1.0, 0.0), abs=0.05)  # into the room
    assert p.door_near > 0.9 and not p.door_passed and p.door_progress < 0


def test_the_narrow_gap_is_not_a_door():
    perception, p = perceive_at(0.63, 2.4)
    assert not p.door_known and perception.door is None


def test_left_wall_seen_by_both_side_sensors():
    _, p = perceive_at(0.63, 4.0, ticks=60)  # smoothed over 0.35 s
    assert p.left_wall and not p.right_wall and p.left_seen > 0.9
    assert p.lf == pytest.approx(0.63 - 0.05 - 0.175, abs=1e-6)


def test_corridor_evidence_in_the_corridor_not_in_the_room():
    _, in_corridor = perceive_at(1.1, 1.0, ticks=80)
    _, in_room = perceive_at(-2.0, 7.0, heading_deg=180.0, ticks=80)
    assert in_corridor.corridor > 0.9
    assert in_room.corridor < 0.1


def test_obstacle_ahead_is_a_danger_with_an_avoiding_direction():
    _, p = perceive_at(0.62, 1.45, ticks=4)  # the pillar at (0.45, 2.0), r 0.15, ahead-left
    assert p.danger and p.front_m < 0.45
    assert p.avoid_dir < 0  # steer right, away from the pillar and the wall


def drive(commands, seconds):
    """Real physics from the corridor's start: ``commands(t)`` -> Command; percepts per tick."""
    world = World(ARENA, noise=Noise.ideal(), start=Start("probe", 1.1, 0.8, math.pi / 2))
    perception = OfficePerception(spec=world.spec)
    out = []
    for k in range(round(seconds / world.dt_s)):
        out.append(perception.update(world.sense()).stuck)
        world.step(commands(k * world.dt_s))
    return out


def test_standing_still_is_no_progress_after_the_window():
    stuck = drive(lambda t: Command(0.0, 0.0), 10.0)
    assert not any(stuck[: 7 * 40])  # the 8 s window is not full yet
    assert all(stuck[round(8.6 * 40) :])


def test_turning_on_the_spot_is_no_progress_either():
    stuck = drive(lambda t: Command(0.0, 1.0), 10.0)
    assert all(stuck[round(8.6 * 40) :])


def test_driving_along_the_corridor_is_progress():
    stuck = drive(lambda t: Command(0.3, 0.0), 10.0)
    assert not any(stuck)


def test_circling_is_caught_by_the_long_window():
    # a circle of radius 0.5 m at 0.3 m/s: 0.6 rad/s, about 10 s a lap; it gets nowhere
    stuck = drive(lambda t: Command(0.3, 0.6), 45.0)
    assert not any(stuck[: 39 * 40])  # each 8 s stretch moves more than 0.25 m
    assert all(stuck[round(41 * 40) :])


def test_the_escape_direction_is_not_a_gap_narrower_than_the_robot():
    # facing the 0.25 m gap in the corridor's west wall (y 3.0-3.25) from 0.5 m: the laser
    # sees far through it, but the robot (0.35 m wide) does not fit; along the corridor
    # (north or south) a swath as wide as the robot is free for more than 2 m
    _, p = perceive_at(0.5, 3.125, heading_deg=180.0, ticks=400)  # 10 s: stuck
    assert p.stuck
    assert abs(p.open_dir) >= math.radians(60)
    assert p.open_free_m >= 1.5


def test_the_escape_direction_is_straight_ahead_when_the_corridor_is_open():
    _, p = perceive_at(1.1, 1.0, heading_deg=90.0, ticks=400)
    assert p.stuck
    assert abs(p.open_dir) <= math.radians(10) and p.open_free_m >= 1.9


def drive_from(x, y, heading_deg, commands, seconds):
    world = World(ARENA, noise=Noise.ideal(), start=Start("probe", x, y, math.radians(heading_deg)))
    perception = OfficePerception(spec=world.spec)
    out = []
    for k in range(round(seconds / world.dt_s)):
        out.append(perception.update(world.sense()).stuck)
        world.step(commands(k * world.dt_s))
    return out


def test_pushing_against_a_wall_is_pressed_within_the_short_window():
    # 0.35 m from the east wall, facing it, driving into it: blocked ahead, no progress
    stuck = drive_from(1.85, 1.5, 0.0, lambda t: Command(0.15, 0.0), 4.0)
    assert any(stuck[: round(3.5 * 40)])


def test_turning_on_the_spot_by_a_wall_is_not_pressed():
    # the same place, turning on the spot: blocked ahead at times, but turning is progress
    # for the pressed test; only the 8 s window (no net displacement) calls it stuck
    stuck = drive_from(1.85, 1.5, 0.0, lambda t: Command(0.0, 1.0), 10.0)
    assert not any(stuck[: 7 * 40])
    assert all(stuck[round(8.6 * 40) :])
