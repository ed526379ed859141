"""The braking pre-phase: a start state outside the limits brought back (Ruckig's
BrakeProfile decisions).
"""

from __future__ import annotations

import math

_BRAKE_EPS = 2.2e-14  # small overshoot of the brake pre-phase (Ruckig uses the same)


def _v_at_t(v0, a0, j, t):
    return v0 + t * (a0 + j * t / 2)


def v_at_a_zero(v0, a0, j):
    return v0 + (a0 * a0) / (2 * j)


def _velocity_brake(v0, a0, vMax, vMin, aMax, aMin, jMax):
    t_to_a_min = (a0 - aMin) / jMax
    t_to_v_max = a0 / jMax + math.sqrt(max(a0 * a0 + 2 * jMax * (v0 - vMax), 0.0)) / abs(jMax)
    t_to_v_min = a0 / jMax + math.sqrt(max(a0 * a0 / 2 + jMax * (v0 - vMin), 0.0)) / abs(jMax)
    t_min_to_v_max = min(t_to_v_max, t_to_v_min)
    if t_to_a_min < t_min_to_v_max:
        v_at_a_min = _v_at_t(v0, a0, -jMax, t_to_a_min)
        t_to_v_max_with_constant = -(v_at_a_min - vMax) / aMin
        t_to_v_min_with_constant = aMin / (2 * jMax) - (v_at_a_min - vMin) / aMin
        return (
            max(t_to_a_min - _BRAKE_EPS, 0.0),
            max(min(t_to_v_max_with_constant, t_to_v_min_with_constant), 0.0),
        ), -jMax
    return (max(t_min_to_v_max - _BRAKE_EPS, 0.0), 0.0), -jMax


def _acceleration_brake(v0, a0, vMax, vMin, aMax, aMin, jMax):
    t_to_a_max = (a0 - aMax) / jMax
    t_to_a_zero = a0 / jMax
    v_at_a_max = _v_at_t(v0, a0, -jMax, t_to_a_max)
    v_at_a_zero = _v_at_t(v0, a0, -jMax, t_to_a_zero)
    if (v_at_a_zero > vMax and jMax > 0) or (v_at_a_zero < vMax and jMax < 0):
        return _velocity_brake(v0, a0, vMax, vMin, aMax, aMin, jMax)
    if (v_at_a_max < vMin and jMax > 0) or (v_at_a_max > vMin and jMax < 0):
        t_to_v_min = -(v_at_a_max - vMin) / aMax
        t_to_v_max = -aMax / (2 * jMax) - (v_at_a_max - vMax) / aMax
        return (t_to_a_max + _BRAKE_EPS, max(min(t_to_v_min, t_to_v_max - _BRAKE_EPS), 0.0)), -jMax
    return (t_to_a_max + _BRAKE_EPS, 0.0), -jMax


def brake_phases(v0, a0, vmax, amax, jmax):
    """Brake pre-phase: ((t0, t1), jerk of segment 0); segment 1 has zero jerk."""
    vMax, vMin, aMax, aMin = vmax, -vmax, amax, -amax
    if a0 > aMax:
        return _acceleration_brake(v0, a0, vMax, vMin, aMax, aMin, jmax)
    if a0 < aMin:
        return _acceleration_brake(v0, a0, vMin, vMax, aMin, aMax, -jmax)
    if (v0 > vMax and v_at_a_zero(v0, a0, -jmax) > vMin) or (
        a0 > 0 and v_at_a_zero(v0, a0, jmax) > vMax
    ):
        return _velocity_brake(v0, a0, vMax, vMin, aMax, aMin, jmax)
    if (v0 < vMin and v_at_a_zero(v0, a0, jmax) < vMax) or (
        a0 < 0 and v_at_a_zero(v0, a0, -jmax) < vMin
    ):
        return _velocity_brake(v0, a0, vMin, vMax, aMin, aMax, -jmax)
    return (0.0, 0.0), 0.0
