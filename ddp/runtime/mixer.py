"""The mixer (paper eq. 5) and the motor controller that turns references into (v, ω).

``r = (Σ_b α_b t_b + ε t_stop) / (Σ_b α_b + ε)`` over the LLBs. The ε-weighted stop
target (direction 0, velocity 0) makes the mixer safe when every activation is near zero:
the robot then stops instead of dividing by zero; with any LLB clearly active, ε is
negligible (ε = 1e-3 against activations of order 1).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ddp.command import Command

STOP_EPSILON = 1e-3


def mix(
    alpha: Sequence[float], targets: Sequence[Sequence[float]], epsilon: float = STOP_EPSILON
) -> tuple[float, float]:
    """Blend LLB targets (direction, velocity) by activation; plain floats (a handful of LLBs).

    Every activation near zero: the stop target wins; one LLB fully active: its target,
    up to ε; two equally active: the mean of their targets.

    >>> mix([0.0, 0.0], [(1.0, 0.5), (-1.0, 0.3)])
    (0.0, 0.0)
    >>> [round(x, 3) for x in mix([1.0, 0.0], [(0.4, 0.5), (-1.0, 0.3)])]
    [0.4, 0.5]
    >>> [round(x, 3) for x in mix([0.5, 0.5], [(0.4, 0.5), (-1.0, 0.3)])]
    [-0.3, 0.4]
    """
    # one plain left-to-right loop (as ``sum`` adds floats up to Python 3.11): fewer calls
    total = direction = velocity = 0
    for a, t in zip(alpha, targets, strict=True):
        total += a
        direction += a * t[0]
        velocity += a * t[1]
    total = float(total) + epsilon
    return (float(direction / total), float(velocity / total))


@dataclass(frozen=True)
class MotorController:
    """RobotDirection (rad, relative to heading) and RobotVelocity (m/s) to a (v, ω) command."""

    turn_gain_per_s: float = 2.0
    max_turn_rad_s: float = 1.2

    def command(self, direction_rad: float, velocity_m_s: float) -> Command:
        w = self.turn_gain_per_s * direction_rad
        top = self.max_turn_rad_s
        # min(max(w, -top), top), without the two calls (it runs every tick)
        return Command(velocity_m_s, -top if w < -top else (top if w > top else w))
