"""Several robots in one world: they see each other on every sensor, touch as pymunk
bodies, and a robot out of the others' reach senses exactly what it would alone."""

import math

import numpy as np
import pytest

from ddp.command import Command
from ddp.errors import InputError
from ddp.sim.arena import parse_arena
from ddp.sim.robot import Noise, RobotSpec
from ddp.sim.world import World

HALL = """
[[walls]]
from = [0.0, 0.0]
to = [12.0, 0.0]
[[walls]]
from = [12.0, 0.0]
to = [12.0, 4.0]
[[walls]]
from = [12.0, 4.0]
to = [0.0, 4.0]
[[walls]]
from = [0.0, 4.0]
to = [0.0, 0.0]
[[starts]]
name = "west"
at = [1.0, 2.0]
heading_deg = 0
[[starts]]
name = "facing"
at = [4.0, 2.0]
heading_deg = 180
[[starts]]
name = "beside"
at = [1.0, 2.6]
heading_deg = 0
[[starts]]
name = "far"
at = [11.0, 3.5]
heading_deg = 90
[[starts]]
name = "overlap"
at = [1.2, 2.0]
heading_deg = 0
"""

SPEC = RobotSpec()


def world(*starts: str, noise: Noise | None = None, seed: int = 0) -> World:
    arena = parse_arena(HALL)
    w = World(arena, seed=seed, noise=noise or Noise.ideal(), start=starts[0], name="r1")
    for k, start in enumerate(starts[1:], start=2):
        w.add_robot(f"r{k}", start=start)
    return w


def test_the_laser_sees_the_other_robot_at_its_distance():
    w = world("west", "facing")
    ahead = len(SPEC.laser_angles()) // 2  # the beam along the heading
    # r1's laser at x = 1 + 0.18 looks along +x; r2's back... its front faces r1: its
    # nearest face is at 4 - length/2
    expected = (4.0 - SPEC.length_m / 2) - (1.0 + SPEC.laser_x_m)
    assert w.robots[0].sense().laser_m[ahead] == pytest.approx(expected, abs=1e-9)
    assert w.robots[1].sense().laser_m[ahead] == pytest.approx(expected, abs=1e-9)


def test_infrared_sees_a_robot_alongside():
    w = world("west", "beside")
    lf, lr, rf, rr = w.robots[0].sense().ir_m
    gap = 0.6 - SPEC.width_m  # centres 0.6 m apart, each half a width wide
    assert lf == pytest.approx(gap, abs=1e-6) and lr == pytest.approx(gap, abs=1e-6)
    assert rf == pytest.approx(SPEC.ir_range_m) or rf > gap  # the wall at y=0 is 2 m away
    _, _, rf2, rr2 = w.robots[1].sense().ir_m
    assert rf2 == pytest.approx(gap, abs=1e-6) and rr2 == pytest.approx(gap, abs=1e-6)


def test_robots_driving_into_each_other_touch_and_press_their_front_bumpers():
    w = world("west", "facing")
    for _ in range(400):
        w.step_all([Command(0.3, 0.0), Command(0.3, 0.0)])
    r1, r2 = w.robots
    assert w.robot_contacts > 0
    assert any(r1.sense().bumpers[:2]) and any(r2.sense().bumpers[:2])
    # they stopped at their bodies' length apart, not through each other
    gap = r2.pose_world().x - r1.pose_world().x
    assert gap == pytest.approx(SPEC.length_m, abs=0.02)


def test_robots_that_never_meet_have_no_contact():
    w = world("west", "far")
    for _ in range(200):
        w.step_all([Command(0.0, 0.5), Command(0.0, -0.5)])
    assert w.robot_contacts == 0


def test_a_robot_out_of_reach_senses_what_it_senses_alone():
    noise = Noise()
    alone = World(parse_arena(HALL), seed=4, noise=noise, start="west", name="r1")
    team = world("west", "far", noise=noise, seed=4)
    for t in range(120):
        cmd = Command(0.2, 0.3 * math.sin(t / 20))
        a, b = alone.sense(), team.robots[0].sense()
        np.testing.assert_array_equal(a.laser_m, b.laser_m)
        np.testing.assert_array_equal(a.ir_m, b.ir_m)
        assert a.odometry == b.odometry
        alone.step(cmd)
        team.step_all([cmd, None])
    assert alone.truth() == team.robots[0].truth()


def test_a_team_world_is_deterministic():
    runs = []
    for _ in range(2):
        w = world("west", "facing", noise=Noise(), seed=9)
        for t in range(150):
            w.step_all([Command(0.25, 0.2 * math.cos(t / 15)), Command(0.2, -0.3)])
        runs.append([(r.truth(), r.odometry(), r.sense().laser_m.tolist()) for r in w.robots])
    assert runs[0] == runs[1]


def test_a_start_on_another_robot_is_an_error_naming_it():
    with pytest.raises(InputError, match="inside robot 'r1'"):
        world("west", "overlap")


def test_a_world_with_several_robots_steps_them_together_only():
    w = world("west", "far")
    with pytest.raises(RuntimeError, match="step_all"):
        w.step(Command(0.1, 0.0))
    with pytest.raises(ValueError, match="two robots named"):
        w.add_robot("r2", start="facing")
