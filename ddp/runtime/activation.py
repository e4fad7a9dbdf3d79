"""Activation dynamics (paper eq. 2) with a bistable ground form, and the OCT term (eq. 12).

For every behavior b, with on-force ``on``, off-force ``off`` (1/s), timescale factor
``s`` (1 for LLBs, < 1 for the slower HLBs) and operator influence ``I`` (1/s):

    dα/dt = s · [ on·(1 − α) − off·α + k_bi·α(1 − α)(α − β) / (1 + on + off) ] + OCT
    OCT   = |I| · (sign⁺(I) − α)

The first two terms drive α toward on/(on + off) at rate on + off: a first-order low-pass
of the forces. The bistable term has stable points 0 and 1 and an unstable one at β;
it pushes α softly to the nearer bound and is damped when the forces are strong, so the
forces decide and the ground form only adds hysteresis. With the off-force 0 the rate
is (1 − α)·[on + k_bi·α(α − β)/(1 + on)], whose bracket is smallest at α = β/2: a
constant on-force lifts α from 0 to 1 only when on·(1 + on) > k_bi·β²/4, that is
on > 0.161 with the defaults (k_bi = 3, β = 0.5); a weaker one leaves α at the lower
root of on·(1 + on) + k_bi·α(α − β) = 0 (0.179 for on = 0.15).

>>> def settle(on, off=0.0, alpha=0.0, influence=None, seconds=20.0):
...     a = np.array([alpha])
...     for _ in range(round(seconds * 40)):
...         rate = activation_rate(a, np.array([on]), np.array([off]), np.ones(1), Dynamics(),
...                                influence)
...         a = euler_step(a, rate, 1 / 40)
...     return round(float(a[0]), 3)
>>> settle(0.2), settle(0.15)              # either side of the ground form's threshold
(1.0, 0.179)
>>> settle(0.0, alpha=0.4), settle(0.0, alpha=0.6)   # no forces: to the nearer bound
(0.0, 1.0)
>>> settle(2.0, off=2.0)                   # balanced forces: the low-pass settles at 1/2
0.5

Integration is explicit Euler at ``dt_s`` with α clipped to [0, 1]; stable while
dt·(on + off + |I|) <= 2 (at 40 Hz: rates up to 80/s). ``integrate`` does both steps on
plain floats for the engine: the same operations in the same order, so the same bits,
without numpy's overhead on arrays of a handful of behaviors.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Dynamics:
    """Parameters of the ground form shared by all behaviors."""

    beta: float = 0.5
    k_bistable: float = 3.0
    hlb_timescale: float = 0.5


def activation_rate(
    alpha: np.ndarray,
    on: np.ndarray,
    off: np.ndarray,
    timescale: np.ndarray,
    dynamics: Dynamics,
    influence: np.ndarray | None = None,
) -> np.ndarray:
    """dα/dt for all behaviors at once."""
    total = on + off
    bist = (dynamics.k_bistable * alpha * (1.0 - alpha)) * (alpha - dynamics.beta) / (1.0 + total)
    rate = timescale * (on - total * alpha + bist)  # on (1 - α) - off α = on - (on + off) α
    if influence is not None:
        rate = rate + oct_term(alpha, influence)
    return rate


def oct_term(alpha: np.ndarray, influence: np.ndarray) -> np.ndarray:
    """Operator coupling term, eq. 12: |I| (sign⁺(I) − α).

    It pulls α toward 1 for a stimulating operator (I > 0), toward 0 for a muting one
    (I < 0), at rate |I|, and is nothing for I = 0:

    >>> a = np.array([0.25, 0.25, 0.25])
    >>> oct_term(a, np.array([4.0, -4.0, 0.0])) + 0.0  # (+ 0.0: no negative zero)
    array([ 3., -1.,  0.])
    """
    return np.abs(influence) * ((influence > 0).astype(float) - alpha)


def euler_step(alpha: np.ndarray, rate: np.ndarray, dt_s: float) -> np.ndarray:
    """One explicit Euler step, clipped to [0, 1]."""
    out = alpha + dt_s * rate
    np.minimum(out, 1.0, out=out)
    return np.maximum(out, 0.0, out=out)


def oct_pairs(influence: np.ndarray | None) -> list[tuple[float, float]] | None:
    """The influence column as (|I|, sign⁺(I)) per behavior, for :func:`integrate`."""
    if influence is None:
        return None
    return [(abs(i), 1.0 if i > 0 else 0.0) for i in np.asarray(influence, dtype=float).tolist()]


def integrate(
    alpha: Sequence[float],
    on: Sequence[float],
    off: Sequence[float],
    timescale: Sequence[float],
    dynamics: Dynamics,
    dt_s: float,
    oct: Sequence[tuple[float, float]] | None = None,
) -> list[float]:
    """:func:`activation_rate` then :func:`euler_step`, on plain floats, bit for bit.

    ``oct`` is :func:`oct_pairs` of the influence column (None: no operator). Each
    expression is the array code's, term by term, so rounding is the same:

    >>> args = ([0.2, 0.7], [1.5, 0.0], [0.5, 2.0], [1.0, 0.5], Dynamics())
    >>> infl = np.array([3.0, -2.0])
    >>> ref = euler_step(np.array(args[0]), activation_rate(*map(np.array, args[:4]),
    ...     args[4], infl), 1 / 40)
    >>> integrate(*args, 1 / 40, oct_pairs(infl)) == ref.tolist()
    True
    """
    k, beta = dynamics.k_bistable, dynamics.beta
    out = []
    for b, a in enumerate(alpha):
        n = on[b]
        total = n + off[b]
        rate = timescale[b] * (n - total * a + (k * a * (1.0 - a)) * (a - beta) / (1.0 + total))
        if oct is not None:
            size, sign = oct[b]
            rate = rate + size * (sign - a)
        x = a + dt_s * rate
        out.append(0.0 if x <= 0.0 else (1.0 if x > 1.0 else x))  # NaN stays, as in numpy
    return out
