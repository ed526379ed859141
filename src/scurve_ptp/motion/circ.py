"""Circular (CIRC) motion, the TCP on an arc: :func:`plan_circ`, the frozen :class:`CircPlan`.

The arc (:class:`~.path.arc.ArcPath`) passes through a ``via`` point or turns about a
``center``; the orientation is slerped from the start's to the goal's (``"interpolate"``),
kept constant relative to the path's moving frame (``"tangent"``) or kept (``"fixed"``).
The pipeline is the one of every Cartesian path (:mod:`.path.plan`): one S-curve ``u(t)``
under the TCP limits along the arc — and a speed cap so that the centripetal acceleration
``v² / r`` stays within ``tcp_acceleration`` — the joint path by the IK walk along the
turning twist, its Chebyshev series, and the joint limits by the smallest exact time stretch,
as LIN.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from .. import _validate as val
from ..errors import InvalidInputError
from ..robot.model import Robot
from ..scene import Scene
from .path.arc import ArcPath, arc_about, arc_through, centripetal_cap, orientation_mode
from .path.plan import PathPlan, plan_path

__all__ = ["FIT_RTOL", "MIN_NODES_REDUNDANT", "SUBSTEPS_REDUNDANT", "CircPlan", "plan_circ"]

FIT_RTOL = 1e-11
"""The accuracy of the series of q'(u) at its validation nodes, relative to max |q'| (LIN's
is 1e-10): an arc turns the TCP by up to 2π and more, and the TCP speeds through the fit
(``J q'``) are to hold their limits to 1e-9."""
MIN_NODES_REDUNDANT = 128
SUBSTEPS_REDUNDANT = 2
"""The first degree of the fit (256 walk intervals) and the RK4 steps per interval for an arm
of more than 6 joints (LIN's: 16 and 1): the walk's self-motion follows the minimum-norm flow
to the RK4 error (∝ (M · substeps)⁻⁴), and the configurations evaluated from the series'
integral sit that far off the walked ones, which moves J and so the TCP speeds ``J q'`` and
accelerations. Panda: at (16, 1) 60 random arcs had the angular speed up to 3e-9 above its
limit, at (64, 1) the centripetal acceleration 1.5e-9, at (128, 1) one of 200 the speed
2.3e-9; the tests hold 1e-9."""


@dataclass(frozen=True, eq=False)
class CircPlan(PathPlan):
    """A planned circular (CIRC) motion: the TCP on the arc.

    The fields are :class:`~.path.plan.PathPlan`'s; :attr:`path` is the
    :class:`~.path.arc.ArcPath` (its ``center``, ``normal``, ``radius``, ``arc_angle`` and
    ``orientation``, also properties here).
    """

    @property
    def center(self) -> np.ndarray:
        """The arc's centre [m], (3,)."""
        return self._arc.center.copy()

    @property
    def normal(self) -> np.ndarray:
        """The arc's unit normal (the arc turns positively about it), (3,)."""
        return self._arc.normal.copy()

    @property
    def radius(self) -> float:
        """The start radius [m]."""
        return self._arc.radius

    @property
    def arc_angle(self) -> float:
        """The angle the arc turns [rad]."""
        return self._arc.arc_angle

    @property
    def orientation(self) -> str:
        """``"interpolate"``, ``"tangent"`` or ``"fixed"``."""
        return self._arc.orientation

    @property
    def _arc(self) -> ArcPath:
        assert isinstance(self.path, ArcPath)
        return self.path


def plan_circ(
    robot: Robot,
    goal: Any,
    start: Any = None,
    *,
    via: Any = None,
    center: Any = None,
    normal: Any = None,
    tcp_velocity: float,
    tcp_acceleration: float,
    tcp_jerk: float,
    tcp_snap: float | None = None,
    rot_velocity: float | None = None,
    rot_acceleration: float | None = None,
    rot_jerk: float | None = None,
    rot_snap: float | None = None,
    orientation: str = "interpolate",
    turns: int = 0,
    radius_tolerance: float = 1e-4,
    order: int = 4,
    velocity_scaling: float = 1.0,
    max_stretch: float = 100.0,
    ik_tol: float = 1e-9,
    ik_max_time: float | None = None,
    check_dt: float = 1e-3,
    seed: int = 0,
    scene: Scene | None = None,
    clearance: float = 0.0,
    collisions: str = "avoid",
) -> CircPlan:
    """Plan a circular motion: the TCP on an arc from start to goal through ``via`` or about
    ``center``, one S-curve on the path parameter, the joint limits held by an exact time
    stretch.

    The TCP limits apply along the arc (the derivatives of the arc length: ``|ṡ| ≤
    tcp_velocity`` …), and the speed is also capped so that the centripetal acceleration
    ``ṡ² / r ≤ tcp_acceleration`` (a tight arc is slow, not a violation); the angular limits
    apply to the orientation path's angle. The joint limits (``robot.limits`` scaled by
    ``velocity_scaling``) hold by the smallest stretch λ ≥ 1 (:attr:`CircPlan.time_scale`; 1
    when no joint limit binds, and then the duration is the Cartesian one,
    :attr:`CircPlan.cartesian_duration`).

    Args:
        robot: The robot (6 joints or more).
        goal: Goal: a pose (``pin.SE3`` or 4x4 matrix of ``robot.ee_frame``) or a
            configuration (the arc ends at its FK), as :func:`~scurve_ptp.plan_lin`.
        start: Start, a pose or a configuration; default ``robot.home``.
        via: A point (x, y, z) [m] the arc passes through between start and goal (any arc
            short of a full circle). Exactly one of ``via`` and ``center``.
        center: The arc's centre (x, y, z) [m]: without ``normal`` the shorter arc in the
            plane of centre, start and goal; with ``normal``, the arc turning positively
            about it (a half circle or a longer arc).
        normal: The plane's normal (x, y, z) and the turning direction (centre mode only).
        tcp_velocity, tcp_acceleration, tcp_jerk, tcp_snap: TCP limits along the arc
            [m/s … m/s⁴], as :func:`~scurve_ptp.plan_lin` (the snap's default
            ``tcp_jerk² / tcp_acceleration``).
        rot_velocity, rot_acceleration, rot_jerk, rot_snap: TCP angular limits [rad/s …];
            default 5 × the TCP ones, as :func:`~scurve_ptp.plan_lin`.
        orientation: ``"interpolate"`` (slerp start → goal, default), ``"tangent"``
            (constant relative to the path's moving frame: the start's turned with the arc;
            the goal's must be that) or ``"fixed"`` (the start's; the goal's must equal it).
        turns: Full turns added to the arc (centre mode with ``normal``): ``turns=1`` with
            the goal at the start is a full circle; at most 1303 (one series of at most
            4096 nodes follows the joints; a longer arc: several plan_circ).
        radius_tolerance: Largest difference of the start and goal radii (and, with
            ``normal``, of their heights off the plane) [m]; the arc blends them linearly.
        order, velocity_scaling, max_stretch, ik_tol, ik_max_time, check_dt, seed, scene,
            clearance, collisions: As :func:`~scurve_ptp.plan_lin`.

    Returns:
        The :class:`CircPlan`.

    Raises:
        InvalidInputError: An invalid argument (named, with its valid range): neither or
            both of ``via`` and ``center``; ``normal`` or ``turns`` with ``via``; collinear
            start, via and goal; a goal at the start through ``via``; a zero radius; radii
            differing by more than ``radius_tolerance``; a half circle without ``normal``; a
            goal orientation not the one of ``"tangent"`` / ``"fixed"``; a robot of fewer
            than 6 joints; a start or goal in collision.
        CollisionError: ``collisions="avoid"`` and the arc is not proven free.
        IKError: No IK solution for a start pose.
        PathError: The arc cannot be followed from the start's branch (out of reach, a
            singularity, the joint position limits, another IK branch than a goal
            configuration); it names ``u``, the path position, the joint and the λ needed.
    """
    mode = orientation_mode(orientation)
    tol = val.positive_float("radius_tolerance", radius_tolerance)
    if (via is None) == (center is None):
        raise InvalidInputError("via", via, "exactly one of via (a point on the arc) and "
                                "center (the arc's centre)",
                                detail="both given" if via is not None else "neither given")
    if via is not None and normal is not None:
        raise InvalidInputError("normal", normal, "None with via (the via point fixes the "
                                "plane and the direction)")
    if via is not None and turns != 0:
        raise InvalidInputError("turns", turns, "0 with via (full turns: center, normal, turns)")

    def build(oM0: pin.SE3, oM1: pin.SE3) -> ArcPath:
        if via is not None:
            return arc_through(oM0, oM1, via, mode)
        return arc_about(oM0, oM1, center, normal, turns, mode, tol)

    return plan_path(  # type: ignore[no-any-return]
        CircPlan, robot, goal, start, build,
        tcp=(tcp_velocity, tcp_acceleration, tcp_jerk, tcp_snap),
        rot=(rot_velocity, rot_acceleration, rot_jerk, rot_snap), order=order,
        velocity_scaling=velocity_scaling, max_stretch=max_stretch, ik_tol=ik_tol,
        ik_max_time=ik_max_time, check_dt=check_dt, seed=seed, scene=scene,
        clearance=clearance, collisions=collisions, speed_cap=centripetal_cap,
        fit_rtol=FIT_RTOL, min_nodes_redundant=MIN_NODES_REDUNDANT,
        substeps_redundant=SUBSTEPS_REDUNDANT)
