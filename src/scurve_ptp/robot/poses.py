"""Poses: :func:`pose` (position + quaternion or roll-pitch-yaw) and :func:`as_se3`."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin

from .._validate import finite_vector
from ..errors import InvalidInputError

__all__ = ["as_se3", "pose"]

QUAT_NORM_TOL = 1e-3  # | |q| - 1 | allowed for a quaternion given to pose()
_TWO_PI = 2.0 * math.pi


def pose(xyz: Any, quat: Any = None, rpy: Any = None) -> pin.SE3:
    """A placement from a position and an orientation.

    Args:
        xyz: Position (x, y, z) [m].
        quat: Orientation quaternion ``(x, y, z, w)``, of unit norm within 1e-3 (then
            normalised exactly).
        rpy: Orientation as roll, pitch, yaw [rad], each within [-2π, 2π]
            (``R = Rz(yaw) Ry(pitch) Rx(roll)``).
            Give at most one of ``quat`` and ``rpy``; neither means the identity rotation.

    Returns:
        The ``pin.SE3`` placement.

    Raises:
        InvalidInputError: Wrong sizes, non-finite values, a quaternion whose norm is not
            1 within 1e-3 (zero included), an rpy angle beyond ±2π (degrees given as
            radians, most likely), or both ``quat`` and ``rpy``.
    """
    p = finite_vector("xyz", xyz, 3)
    if quat is not None and rpy is not None:
        raise InvalidInputError("quat", quat, "give either quat or rpy, not both")
    if quat is not None:
        qv = finite_vector("quat", quat, 4)
        nrm = float(np.linalg.norm(qv))
        if not abs(nrm - 1.0) <= QUAT_NORM_TOL:
            raise InvalidInputError(
                "quat", [float(x) for x in qv], "a unit quaternion (x, y, z, w), "
                f"| |q| - 1 | <= {QUAT_NORM_TOL:g}", detail=f"got |q| = {nrm:.6g}")
        qv = qv / nrm
        rot = pin.Quaternion(qv[3], qv[0], qv[1], qv[2]).toRotationMatrix()
    elif rpy is not None:
        r = finite_vector("rpy", rpy, 3)
        for i, x in enumerate(r.tolist()):
            if abs(x) > _TWO_PI:
                raise InvalidInputError(
                    "rpy", x, "an angle in [-2π, 2π] [rad]",
                    detail=f"rpy[{i}]; angles are in radians, not degrees: "
                    f"{x:g} deg would be {math.radians(x):.6g} rad")
        rot = pin.rpy.rpyToMatrix(float(r[0]), float(r[1]), float(r[2]))
    else:
        rot = np.eye(3)
    return pin.SE3(np.asarray(rot, dtype=float), p)


def as_se3(name: str, value: Any) -> pin.SE3:
    """Validate a placement given as ``pin.SE3`` or a 4x4 homogeneous matrix.

    Raises:
        InvalidInputError: Not 4x4, non-finite, last row not (0, 0, 0, 1), or a rotation
            that is not orthonormal with determinant +1 (tolerance 1e-6).
    """
    if isinstance(value, pin.SE3):
        rot = value.rotation
        trans = value.translation
    else:
        try:
            mat = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(name, value, "a pin.SE3 or a 4x4 matrix") from None
        if mat.shape != (4, 4):
            raise InvalidInputError(name, value, "a pin.SE3 or a 4x4 matrix",
                                    detail=f"got shape {mat.shape}")
        if not np.all(np.isfinite(mat)):
            raise InvalidInputError(name, "matrix", "finite entries", detail="got NaN or inf")
        if float(np.max(np.abs(mat[3] - (0.0, 0.0, 0.0, 1.0)))) > 1e-9:
            raise InvalidInputError(name, mat[3].tolist(), "last row (0, 0, 0, 1)")
        rot = mat[:3, :3]
        trans = mat[:3, 3]
    if not (np.all(np.isfinite(rot)) and np.all(np.isfinite(trans))):
        raise InvalidInputError(name, "placement", "finite entries", detail="got NaN or inf")
    ortho = float(np.max(np.abs(rot.T @ rot - _EYE3)))
    det = float(np.linalg.det(rot))  # finite: the entries are
    if ortho > 1e-6 or abs(det - 1.0) > 1e-6:
        rows = [[float(x) for x in row] for row in np.asarray(rot, dtype=float)]
        raise InvalidInputError(
            name, rows, "a rotation with R^T R = I and det R = +1 (tolerance 1e-6)",
            detail=f"the value shown is R, the rotation block; max |R^T R - I| = "
            f"{ortho:.3g}, det R = {det:.6g}",
        )
    return pin.SE3(np.array(rot), np.array(trans))


_EYE3 = np.eye(3)
