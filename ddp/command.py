"""What the behavior system and the simulator (or a real robot) agree on: the control
period and the velocity command, so that neither has to import the other.

>>> round(TICK_HZ * DT_S, 12)
1.0
"""

from __future__ import annotations

from dataclasses import dataclass

TICK_HZ = 40  # the control loop's rate (paper: the DD engine runs at 40 Hz)
DT_S = 1.0 / TICK_HZ


@dataclass(frozen=True)
class Command:
    """Velocity command: forward speed (m/s) and turn rate (rad/s, counter-clockwise)."""

    v_m_s: float
    omega_rad_s: float
