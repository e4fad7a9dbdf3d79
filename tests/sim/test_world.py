"""The pymunk world: real collisions, sensors, dead reckoning, ground truth, determinism."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from ddp.errors import InputError
from ddp.sim.arena import load_arena, parse_arena
from ddp.sim.raycast import RayCaster, cast_reference
from ddp.sim.robot import Noise
from ddp.sim.world import Command, World

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1" / "arena.toml"

BOX = """
[[walls]]
from = [0.0, 0.0]
to = [6.0, 0.0]
[[walls]]
from = [6.0, 0.0]
to = [6.0, 4.0]
[[walls]]
from = [6.0, 4.0]
to = [0.0, 4.0]
[[walls]]
from = [0.0, 4.0]
to = [0.0, 0.0]
[[obstacles]]
center = [4.0, 3.0]
radius = 0.2
[[starts]]
name = "default"
at = [1.0, 2.0]
heading_deg = 0
[[starts]]
name = "inwall"
at = [0.1, 2.0]
heading_deg = 0
[[starts]]
name = "onpillar"
at = [4.0, 3.1]
heading_deg = 0
"""


def run(world, command, seconds):
    for _ in range(round(seconds * 40)):
        world.step(command)


def test_walls_stop_the_robot():
    w = World(parse_arena(BOX), noise=Noise.ideal())
    run(w, Command(0.9, 0.0), 10.0)  # 9 m of commands toward a wall 4.8 m away
    t = w.truth()
    assert t.x == pytest.approx(6.0 - 0.05 - 0.225, abs=0.03)  # front against the wall face
    assert t.contact
    assert w.sense().bumpers[:2] == (True, True) and not any(w.sense().bumpers[2:])


def test_robot_in_a_wall_or_obstacle_is_an_input_error(tmp_path):
    p = tmp_path / "box.toml"
    p.write_text(BOX)
    arena = load_arena(p)
    for name in ("inwall", "onpillar"):
        with pytest.raises(InputError, match="inside a wall or obstacle") as err:
            World(arena, start=name)
        assert err.value.path == p and err.value.line > 1


def test_laser_and_ir_see_the_walls():
    w = World(parse_arena(BOX.replace("at = [1.0, 2.0]", "at = [3.0, 2.0]")), noise=Noise.ideal())
    r = w.sense()
    assert len(r.laser_m) >= 90
    ahead = r.laser_m[len(r.laser_m) // 2]
    assert ahead == pytest.approx(6.0 - 0.05 - 3.0 - w.spec.laser_x_m, abs=1e-6)
    assert r.laser_m[0] == pytest.approx(1.95) and r.laser_m[-1] == pytest.approx(1.95)
    lf, lr, rf, rr = r.ir_m
    assert lf == lr == rf == rr == w.spec.ir_range_m  # 1.8 m to both side walls: nothing in range
    w2 = World(parse_arena(BOX.replace("at = [1.0, 2.0]", "at = [1.0, 0.6]")), noise=Noise.ideal())
    rf2, rr2 = w2.sense().ir_m[2:]
    assert rf2 == pytest.approx(0.6 - 0.05 - 0.175) and rr2 == pytest.approx(rf2)


def test_vectorized_ray_cast_matches_the_plain_loop():
    arena = load_arena(EXAMPLE)
    caster = RayCaster.for_arena(arena)
    rng = np.random.default_rng(0)
    for _ in range(30):
        x, y, h = rng.uniform(0.3, 2.0), rng.uniform(0.3, 9.5), rng.uniform(-math.pi, math.pi)
        ang = h + np.linspace(-math.pi / 2, math.pi / 2, 91)
        d = np.vstack([np.cos(ang), np.sin(ang)])
        o = np.vstack([np.full(91, x), np.full(91, y)])
        fast = caster.cast(o, d, 4.0, caster.visible(x, y, 4.0, margin_m=0.5))
        assert fast == pytest.approx(cast_reference(caster, o, d, 4.0), abs=1e-9)


def test_same_seed_same_run_different_seed_different_noise():
    arena = load_arena(EXAMPLE)

    def trace(seed):
        w = World(arena, seed=seed)
        out = []
        for k in range(200):
            w.step(Command(0.3, 0.2 * math.sin(k / 20)))
            out.append((*w.odometry(), *w.sense().laser_m[:5]))
        return np.array(out)

    assert np.array_equal(trace(3), trace(3))
    assert not np.array_equal(trace(3), trace(4))


def test_odometry_drift_grows_with_distance():
    arena = parse_arena(BOX.replace("at = [1.0, 2.0]", "at = [0.5, 2.0]"))
    errors = []
    for seed in range(8):
        w = World(
            arena, seed=seed, noise=replace(Noise(), odom_dist_frac=0.03, odom_turn_rad_per_m=0.05)
        )
        e = []
        for _ in range(3):
            run(w, Command(0.4, 0.0), 3.0)
            t, o = w.truth(), w.odometry()
            e.append(math.hypot(t.x - o.x, t.y - o.y))
        errors.append(e)
    mean = np.mean(errors, axis=0)
    assert mean[0] < mean[1] < mean[2] and mean[2] > 0.02
    ideal = World(arena, noise=Noise.ideal())
    run(ideal, Command(0.4, 0.3), 5.0)
    t, o = ideal.truth(), ideal.odometry()
    assert math.hypot(t.x - o.x, t.y - o.y) < 1e-3


def test_region_is_ground_truth_point_in_polygon():
    arena = load_arena(EXAMPLE)
    w = World(arena)
    assert w.truth().region == "corridor"
    w.first.place(-1.0, 6.0)
    assert w.truth().region == "rooma"


def test_closed_door_blocks_the_opening():
    text = EXAMPLE.read_text().replace('room = "rooma"', 'room = "rooma"\nclosed = true')
    arena = parse_arena(text)
    w = World(arena, noise=Noise.ideal())
    w.first.place(0.4, 6.05, math.pi)
    run(w, Command(0.4, 0.0), 4.0)
    assert w.truth().region == "corridor" and w.truth().contact


def test_close_empties_the_space_so_a_late_free_cannot_crash():
    import subprocess
    import sys

    code = (
        "import builtins\n"
        "from ddp.sim.arena import load_arena\n"
        "from ddp.sim.world import World\n"
        f"w = World(load_arena({str(EXAMPLE)!r}))\n"
        "w.close()\n"
        "builtins.kept = [w, w.space]  # alive until interpreter shutdown\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0 and "extern" not in done.stderr, done.stderr
