"""The simulated robot: a KURT2-like differential-drive base and its sensors' geometry."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RobotSpec:
    """Body, drive limits and sensor layout, in the body frame (x forward, y left)."""

    length_m: float = 0.45
    width_m: float = 0.35
    mass_kg: float = 22.0
    max_speed_m_s: float = 0.9
    max_turn_rad_s: float = 2.0
    max_accel_m_s2: float = 1.5
    max_turn_accel_rad_s2: float = 6.0
    # laser: on the front centre, fan over [-fov/2, +fov/2] around the heading
    laser_beams: int = 91
    laser_fov_deg: float = 180.0
    laser_range_m: float = 4.0
    laser_x_m: float = 0.18
    laser_hz: float = 10.0
    # infrared side sensors: left front, left rear, right front, right rear
    ir_range_m: float = 0.8
    ir_hz: float = 20.0  # like Sharp GP2D-class triangulation sensors (about 25 Hz)
    ir_x_m: float = 0.17

    def laser_angles(self) -> np.ndarray:
        half = math.radians(self.laser_fov_deg) / 2
        return np.linspace(-half, half, self.laser_beams)

    def ir_mounts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mount x, y and direction (body frame) of LF, LR, RF, RR."""
        x = self.ir_x_m
        y = self.width_m / 2
        mx = np.array([x, -x, x, -x])
        my = np.array([y, y, -y, -y])
        ang = np.array([math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2])
        return mx, my, ang


@dataclass(frozen=True)
class Noise:
    """Sensor noise and odometry drift (standard deviations); all zero = ideal sensors."""

    laser_m: float = 0.01
    ir_m: float = 0.01
    odom_dist_frac: float = 0.02  # relative error of travelled distance
    odom_turn_rad_per_m: float = 0.02  # heading drift per metre travelled
    odom_turn_frac: float = 0.01  # relative error of turned angle

    @classmethod
    def ideal(cls) -> Noise:
        return cls(0.0, 0.0, 0.0, 0.0, 0.0)
