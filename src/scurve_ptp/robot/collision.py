"""Former home of the collision geometry and state queries, kept as an import path: see
:mod:`scurve_ptp.collision.geometry` and :mod:`scurve_ptp.collision.state`."""

from ..collision.geometry import *  # noqa: F403
from ..collision.geometry import __all__ as _geometry_all
from ..collision.state import *  # noqa: F403
from ..collision.state import __all__ as _state_all

__all__ = [*_geometry_all, *_state_all]
