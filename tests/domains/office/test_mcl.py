"""Monte Carlo localization: the particle filter's scan and motion updates compute exactly
what the plain array formulas compute (same bits), however they are laid out."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from ddp.domains.office.mcl import LikelihoodField, MonteCarloLocalizer

WALLS = np.array(
    [[0.0, 0.0, 6.0, 0.0], [6.0, 0.0, 6.0, 4.0], [0.0, 4.0, 6.0, 4.0], [0.0, 0.0, 0.0, 4.0]]
)
PILLARS = np.array([[3.0, 2.0, 0.15]])
ANGLES = np.linspace(-np.pi / 2, np.pi / 2, 91)


def localizer(seed: int = 0) -> MonteCarloLocalizer:
    field = LikelihoodField.for_segments(WALLS, PILLARS)
    return MonteCarloLocalizer(field, (1.0, 1.0, 0.3), ANGLES, 0.2, 4.0, seed=seed)


def plain_loglike(m: MonteCarloLocalizer, bx: np.ndarray, by: np.ndarray) -> np.ndarray:
    """The end points particles x beams and the field's own lookup."""
    c, s = np.cos(m.a)[:, None], np.sin(m.a)[:, None]
    wx = m.x[:, None] + c * bx - s * by
    wy = m.y[:, None] + s * bx + c * by
    return m.field.lookup(m._loglike, wx, wy).sum(axis=1)


@pytest.mark.parametrize("spread", [0.5, 5.0, 40.0])  # near the map, around it, far off it
def test_scan_loglike_is_the_fields_lookup(spread):
    rng = np.random.default_rng(int(spread))
    m = localizer()
    for _ in range(20):
        m.x = 3.0 + spread * rng.standard_normal(m.n)
        m.y = 2.0 + spread * rng.standard_normal(m.n)
        m.a = rng.uniform(-7.0, 7.0, m.n)
        k = int(rng.integers(4, len(m.cos_b) + 1))
        r = rng.uniform(0.05, 3.9, k)
        bx, by = m.laser_x_m + r * m.cos_b[:k], r * m.sin_b[:k]
        assert np.array_equal(m._scan_loglike(bx, by), plain_loglike(m, bx, by))


def test_scan_loglike_sends_a_lost_particle_off_the_grid():
    m = localizer()
    m.x[:3] = [np.nan, np.inf, -np.inf]
    bx, by = m.laser_x_m + np.ones(5), np.zeros(5)
    with np.errstate(invalid="ignore"):  # casting NaN to a cell index
        got = m._scan_loglike(bx, by)
        want = plain_loglike(m, bx, by)
    off_grid = float(m._log_likelihood(np.array(m.field.cap_m)))
    assert got[:3].tolist() == [float(np.full(5, off_grid).sum())] * 3
    assert np.array_equal(got, want)


def plain_move(m: MonteCarloLocalizer, fwd: float, side: float, turn: float, dist: float) -> None:
    """The motion update with one draw per noise term."""
    n, rng = m.n, m.rng
    s_trans = 0.03 * dist + 0.0005
    s_rot = 0.03 * abs(turn) + 0.01 * dist + 0.0003
    f = fwd * m.k_dist + s_trans * rng.standard_normal(n)
    lat = side * m.k_dist + s_trans * rng.standard_normal(n)
    c, s = np.cos(m.a), np.sin(m.a)
    m.x += c * f - s * lat
    m.y += s * f + c * lat
    m.a += turn * m.k_turn - m.drift * dist + s_rot * rng.standard_normal(n)


def test_move_is_the_plain_motion_update():
    m = localizer(3)
    ref = copy.deepcopy(m)
    rng = np.random.default_rng(1)
    for _ in range(50):
        fwd, side, turn = rng.normal(0.02, 0.01), rng.normal(0.0, 0.002), rng.normal(0.0, 0.05)
        dist = float(np.hypot(fwd, side))
        m._move(fwd, side, turn, dist)
        plain_move(ref, fwd, side, turn, dist)
        for key in "xya":
            assert np.array_equal(getattr(m, key), getattr(ref, key))


def scan_from(m: MonteCarloLocalizer, x: float, y: float, a: float) -> np.ndarray:
    """The ranges of a scan from (x, y, a) in the box (every beam; plain ray geometry)."""
    ang = a + ANGLES
    ox, oy = x + m.laser_x_m * np.cos(a), y + m.laser_x_m * np.sin(a)
    c, s = np.cos(ang), np.sin(ang)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (6.0 - ox) / c, np.where(c < 0, -ox / c, np.inf))
        ty = np.where(s > 0, (4.0 - oy) / s, np.where(s < 0, -oy / s, np.inf))
    return np.minimum(np.minimum(tx, ty), 3.99)


@pytest.mark.parametrize("step", [(0.011, 0.0), (0.0, 0.011)])  # driving, turning on the spot
def test_the_filter_updates_only_after_enough_motion(step):
    m = localizer()
    m.update((1.0, 1.0, 0.3), None)  # the first odometry pose: the reference
    ds, da = step
    x, y, a, updates = 1.0, 1.0, 0.3, []
    for _ in range(60):
        x, y, a = x + ds * np.cos(a), y + ds * np.sin(a), a + da
        m.update((x, y, a), scan_from(m, x, y, a))
        updates.append(m.updates)
    # an update after each 0.2 m or 0.2 rad since the last one (the 19th step, the 38th)
    threshold = m.update_min_m if ds else m.update_min_rad
    first = int(threshold / max(ds, da)) + 1
    assert first == 19
    assert updates[: first - 1] == [0] * (first - 1)
    assert updates[first - 1] == 1 and updates[2 * first - 1] == 2
    assert max(updates) == 60 // first


def test_between_updates_the_estimate_follows_the_odometry():
    m = localizer()  # started at (1.0, 1.0, 0.3), the odometry's frame
    m.update((1.0, 1.0, 0.3), None)
    est = m.update((1.05, 1.0, 0.3), scan_from(m, 1.05, 1.0, 0.3))  # 5 cm: no update
    assert m.updates == 0
    assert est == pytest.approx((1.05, 1.0, 0.3), abs=1e-12)
