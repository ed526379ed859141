"""The check of a plan: :func:`check_plan` and :class:`CheckReport`, assembled from sections
(:mod:`.goal`, :mod:`.limits`, :mod:`.tcp`, :mod:`.continuity`)."""

from .report import MAX_CHECK_INTERVALS, MIN_INTERVALS, SECTIONS, CheckReport, check_plan

__all__ = ["MAX_CHECK_INTERVALS", "MIN_INTERVALS", "SECTIONS", "CheckReport", "check_plan"]
