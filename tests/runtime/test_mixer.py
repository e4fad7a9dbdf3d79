"""The mixer (eq. 5): normalized blend, stop when nothing is active."""

import numpy as np
import pytest

from ddp.runtime.mixer import STOP_EPSILON, MotorController, mix


def test_mixer_normalizes_by_the_sum_of_activations():
    alpha = np.array([0.9, 0.3])
    targets = np.array([[0.5, 0.4], [-0.2, 0.1]])
    r = mix(alpha, targets)
    expected = (0.9 * targets[0] + 0.3 * targets[1]) / 1.2
    assert r == pytest.approx(expected, rel=1e-3)


def test_scaling_all_activations_does_not_change_the_reference():
    targets = np.array([[0.5, 0.4], [-0.2, 0.1], [1.0, 0.0]])
    a = np.array([0.8, 0.4, 0.2])
    assert mix(a, targets) == pytest.approx(mix(0.5 * a, targets), rel=1e-2)


def test_single_active_behavior_gets_full_control():
    targets = np.array([[0.3, 0.35], [1.0, 0.9]])
    assert mix(np.array([0.9, 0.0]), targets) == pytest.approx([0.3, 0.35], rel=1e-2)


def test_all_activations_near_zero_means_stop():
    targets = np.array([[1.0, 0.9], [-1.0, 0.9]])
    r = mix(np.zeros(2), targets)
    assert list(r) == [0.0, 0.0]
    tiny = mix(np.array([STOP_EPSILON / 100, 0.0]), targets)
    assert abs(tiny[1]) < 0.01 * 0.9  # a trace of activation barely moves the robot


def test_motor_controller_turns_toward_direction_with_limits():
    m = MotorController(turn_gain_per_s=2.0, max_turn_rad_s=1.2)
    assert m.command(0.3, 0.2).omega_rad_s == pytest.approx(0.6)
    assert m.command(-2.0, 0.2).omega_rad_s == pytest.approx(-1.2)
    assert m.command(0.0, 0.25).v_m_s == 0.25
