"""Activation dynamics (paper eq. 2) with a bistable ground form, and the OCT term (eq. 12).

For every behavior b, with on-force ``on``, off-force ``off`` (1/s), timescale factor
``s`` (1 for LLBs, < 1 for the slower HLBs) and operator influence ``I`` (1/s):

    dα/dt = s · [ on·(1 − α) − off·α + k_bi·α(1 − α)(α − β) / (1 + on + off) ] + OCT
    OCT   = |I| · (sign⁺(I) − α)

The first two terms drive α toward on/(on + off) at rate on + off: a first-order low-pass
of the forces. The bistable term has stable points 0 and 1 and an unstable one at β;
it pushes α softly to the nearer bound and is damped when the forces are strong, so the
forces decide and the ground form only adds hysteresis: a weak on-force (below about
k_bi·β) cannot lift α from 0. Integration is explicit Euler at ``dt_s`` with α clipped
to [0, 1]; stable while dt·(on + off + |I|) <= 2 (at 40 Hz: rates up to 80/s).
"""

from __future__ import annotations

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
    """Operator coupling term, eq. 12: |I| (sign⁺(I) − α)."""
    return np.abs(influence) * ((influence > 0).astype(float) - alpha)


def euler_step(alpha: np.ndarray, rate: np.ndarray, dt_s: float) -> np.ndarray:
    """One explicit Euler step, clipped to [0, 1]."""
    out = alpha + dt_s * rate
    np.minimum(out, 1.0, out=out)
    return np.maximum(out, 0.0, out=out)
