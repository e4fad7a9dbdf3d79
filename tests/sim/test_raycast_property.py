"""Property: the vectorized ray cast equals the plain loop on random walls, pillars, rays."""

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ddp.sim.arena import Obstacle, Wall
from ddp.sim.raycast import RayCaster, cast_reference

coord = st.floats(-5, 5, allow_nan=False)
wall = st.builds(
    lambda x1, y1, length, angle, t: Wall(
        (x1, y1), (x1 + length * math.cos(angle), y1 + length * math.sin(angle)), t
    ),
    coord,
    coord,
    st.floats(0.05, 5),
    st.floats(-math.pi, math.pi),
    st.floats(0.02, 0.3),
)
pillar = st.builds(lambda x, y, r: Obstacle((x, y), r), coord, coord, st.floats(0.05, 1.0))


def _inside(w: Wall, x: float, y: float) -> bool:
    (x1, y1), (x2, y2) = w.start, w.end
    length = math.hypot(x2 - x1, y2 - y1)
    ux, uy = (x2 - x1) / length, (y2 - y1) / length
    along = (x - x1) * ux + (y - y1) * uy
    across = -(x - x1) * uy + (y - y1) * ux
    return -1e-9 <= along <= length + 1e-9 and abs(across) <= w.thickness_m / 2 + 1e-9


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    walls=st.lists(wall, min_size=1, max_size=6),
    pillars=st.lists(pillar, max_size=3),
    x=coord,
    y=coord,
    heading=st.floats(-math.pi, math.pi),
    n=st.integers(1, 40),
)
def test_vectorized_cast_matches_reference(walls, pillars, x, y, heading, n):
    """Rays start outside every wall and pillar (sensors sit on the robot, never in a wall)."""
    caster = RayCaster.for_obstacles(walls, pillars)
    assume(not any(_inside(w, x, y) for w in walls))
    assume(all(math.hypot(x - p.center[0], y - p.center[1]) > p.radius_m for p in pillars))
    ang = heading + np.linspace(-math.pi / 2, math.pi / 2, n)
    d = np.vstack([np.cos(ang), np.sin(ang)])
    o = np.vstack([np.full(n, x), np.full(n, y)])
    fast = caster.cast(o, d, 4.0)
    slow = cast_reference(caster, o, d, 4.0)
    assert np.allclose(fast, slow, atol=1e-7)
