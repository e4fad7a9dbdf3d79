"""Activation dynamics: bistability, hysteresis, low-pass filtering, the OCT term."""

import numpy as np
import pytest

from ddp.runtime.activation import (
    Dynamics,
    activation_rate,
    euler_step,
    integrate,
    oct_pairs,
    oct_term,
)

DT = 1 / 40
DYN = Dynamics()


def simulate(alpha0, on, off, seconds, influence=None, timescale=1.0, dynamics=DYN):
    """Integrate one behavior with constant (or per-tick) forces; return the trajectory."""
    n = round(seconds / DT)
    on = np.broadcast_to(np.asarray(on, dtype=float), (n,))
    off = np.broadcast_to(np.asarray(off, dtype=float), (n,))
    a = np.array([alpha0])
    out = np.empty(n)
    infl = None if influence is None else np.array([influence])
    for k in range(n):
        rate = activation_rate(
            a, on[k : k + 1], off[k : k + 1], np.array([timescale]), dynamics, infl
        )
        a = euler_step(a, rate, DT)
        out[k] = a[0]
    return out


@pytest.mark.parametrize("start,end", [(0.4, 0.0), (0.6, 1.0), (0.1, 0.0), (0.9, 1.0)])
def test_without_forces_activation_moves_to_the_nearer_bound(start, end):
    traj = simulate(start, 0.0, 0.0, 20.0)
    assert traj[-1] == pytest.approx(end, abs=0.02)
    assert np.all(np.diff(traj) * (1 if end > start else -1) >= -1e-12)  # monotone


def test_weak_on_force_cannot_lift_an_inactive_behavior_but_keeps_an_active_one_on():
    weak = 0.1  # below the bistable barrier (about k_bistable / 16 / (1 + on))
    from_low = simulate(0.0, weak, 0.0, 10.0)
    from_high = simulate(1.0, weak, 0.0, 10.0)
    assert from_low[-1] < 0.2  # hysteresis: stays low...
    assert from_high[-1] > 0.95  # ...or high, depending on history


def test_weak_balanced_forces_keep_the_side_the_activation_came_from():
    low = simulate(0.35, 0.1, 0.1, 20.0)
    high = simulate(0.65, 0.1, 0.1, 20.0)
    assert low[-1] < 0.2 and high[-1] > 0.8


def test_strong_balanced_forces_win_over_the_ground_form():
    """The ground form is damped by 1 / (1 + on + off): strong forces decide."""
    assert simulate(0.1, 2.0, 2.0, 10.0)[-1] == pytest.approx(0.5, abs=0.02)


def test_strong_forces_dominate_the_ground_form():
    assert simulate(0.0, 5.0, 0.0, 3.0)[-1] > 0.95
    assert simulate(1.0, 0.0, 5.0, 3.0)[-1] < 0.05


def test_step_on_force_is_low_pass_filtered():
    """A first-order response: 63% of the way after about 1/on seconds."""
    no_bist = Dynamics(k_bistable=0.0)
    traj = simulate(0.0, 2.0, 0.0, 3.0, dynamics=no_bist)
    t63 = (np.argmax(traj >= 1 - np.exp(-1)) + 1) * DT
    assert t63 == pytest.approx(0.5, abs=0.05)


def test_noisy_forces_are_smoothed():
    rng = np.random.default_rng(1)
    on = np.clip(3.0 + rng.normal(0, 3.0, 1600), 0, None)
    traj = simulate(0.0, on, 1.0, 40.0)
    tail = traj[400:]
    assert tail.std() < 0.1 * (on / on.mean()).std()
    assert tail.mean() > 0.6


def test_oct_pulls_toward_sign_plus_at_rate_abs_i():
    no_bist = Dynamics(k_bistable=0.0)
    up = simulate(0.0, 0.0, 0.0, 1.0, influence=5.0, dynamics=no_bist)
    down = simulate(1.0, 0.0, 0.0, 1.0, influence=-2.0, dynamics=no_bist)
    t = 0.2
    k = round(t / DT) - 1
    # explicit Euler of a' = |I| (s - a): a_k = s + (a0 - s)(1 - |I| dt)^k
    assert up[k] == pytest.approx(1 - (1 - 5 * DT) ** (k + 1), rel=1e-9)
    assert down[k] == pytest.approx((1 - 2 * DT) ** (k + 1), rel=1e-9)
    assert up[-1] > 0.99 and down[-1] == pytest.approx(np.exp(-2.0), abs=0.01)


def test_oct_term_is_zero_without_influence_and_matches_eq_12():
    a = np.array([0.2, 0.7, 0.5])
    i = np.array([4.0, -3.0, 0.0])
    assert oct_term(a, i) == pytest.approx([4 * 0.8, -3 * 0.7, 0.0])


def test_hlb_timescale_slows_the_dynamics():
    fast = simulate(0.0, 3.0, 0.0, 1.0, timescale=1.0)
    slow = simulate(0.0, 3.0, 0.0, 3.0, timescale=0.5)
    t_fast = np.argmax(fast > 0.8)
    t_slow = np.argmax(slow > 0.8)
    assert t_slow == pytest.approx(2 * t_fast, rel=0.15)


def test_euler_step_clips_to_unit_interval():
    a = euler_step(np.array([0.99, 0.01]), np.array([10.0, -10.0]), DT)
    assert a.tolist() == [1.0, 0.0]


@pytest.mark.parametrize("with_influence", [False, True])
def test_integrate_on_floats_is_the_array_code_bit_for_bit(with_influence):
    """The engine's float loop: activation_rate then euler_step, the same bits."""
    rng = np.random.default_rng(int(with_influence))
    for _ in range(2000):
        n = 9
        a = rng.random(n)
        a[rng.random(n) < 0.2], a[rng.random(n) < 0.1] = 0.0, 1.0
        on = rng.random(n) * rng.choice([0.1, 5.0, 40.0], n) * (rng.random(n) > 0.3)
        off = rng.random(n) * rng.choice([0.1, 5.0, 40.0], n)
        ts = rng.choice([1.0, 0.5], n)
        infl = rng.choice([0.0, 3.0, -5.0, 2.0, -2.0], n) if with_influence else None
        want = euler_step(a, activation_rate(a, on, off, ts, DYN, infl), DT)
        got = integrate(
            a.tolist(), on.tolist(), off.tolist(), ts.tolist(), DYN, DT, oct_pairs(infl)
        )
        assert np.array_equal(np.array(got), want)
