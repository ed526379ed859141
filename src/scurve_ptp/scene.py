"""Former home of :class:`Scene`, kept as an import path: see :mod:`scurve_ptp.collision.world`."""

from .collision.world import READERS, SHAPES, Scene, SceneObject, as_placement, load_scene

__all__ = ["READERS", "SHAPES", "Scene", "SceneObject", "as_placement", "load_scene"]
