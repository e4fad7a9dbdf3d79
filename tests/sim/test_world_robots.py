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


def _beam_hits_box(o, d, corners) -> float:
    """Distance along the ray o + t d to the rectangle's edges (inf: none), by
    intersecting each edge as a 2x2 linear system (an oracle apart from the caster)."""
    best = math.inf
    for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1], strict=True):
        ex, ey = bx - ax, by - ay
        m = np.array([[d[0], -ex], [d[1], -ey]])
        if abs(np.linalg.det(m)) < 1e-12:
            continue
        t, u = np.linalg.solve(m, [ax - o[0], ay - o[1]])
        if t > 0 and -1e-9 <= u <= 1 + 1e-9:
            best = min(best, t)
    return best


@pytest.mark.parametrize(
    ("behind_m", "y", "heading_deg"),
    [(0.0, 2.6, 90.0), (0.0, 1.4, -90.0), (0.05, 2.9, 0.0), (0.2, 1.2, 0.0)],
    ids=["abeam-left", "abeam-right", "straddling-left", "straddling-right"],
)
def test_the_laser_sees_a_robot_level_with_it(behind_m, y, heading_deg):
    # r2 level with r1's laser (centre on the laser's 90-degree line) or straddling the
    # line through the laser across the heading (centre behind it, its front ahead):
    # the side beams still find it, at the distance an independent oracle computes
    w = World(parse_arena(HALL), seed=0, noise=Noise.ideal(), start="west", name="r1")
    r2 = w.add_robot("r2", start="far")
    lx = 1.0 + SPEC.laser_x_m
    r2.place(lx - behind_m, y, math.radians(heading_deg))
    hl, hw = SPEC.length_m / 2, SPEC.width_m / 2
    x2, y2, a2 = r2._pose
    c, s = math.cos(a2), math.sin(a2)
    corners = [
        (x2 + c * px - s * py, y2 + s * px + c * py)
        for px, py in [(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)]
    ]
    laser = w.robots[0].sense().laser_m
    seen = 0
    for k, angle in enumerate(SPEC.laser_angles()):
        t = _beam_hits_box((lx, 2.0), (math.cos(angle), math.sin(angle)), corners)
        assert laser[k] <= t + 1e-9, f"beam {k} misses r2 at {t:.3f} m"
        seen += t < SPEC.laser_range_m
    assert seen > 0


def test_a_robot_behind_the_laser_leaves_the_scan_as_it_is_alone():
    noise = Noise()
    alone = World(parse_arena(HALL), seed=5, noise=noise, start="facing", name="r1")
    team = World(parse_arena(HALL), seed=5, noise=noise, start="facing", name="r1")
    r2 = team.add_robot("r2", start="far")
    r2.place(5.0, 2.0, 0.0)  # right behind r1 (which looks toward -x), nearly touching
    np.testing.assert_array_equal(alone.sense().laser_m, team.robots[0].sense().laser_m)
