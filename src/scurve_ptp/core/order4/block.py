"""The blocked durations of one 4th-order axis and the earliest duration a set of axes
reaches (the candidate search of the time sync).
"""

from __future__ import annotations

import math

from ...errors import BlockedDurationError, InvalidInputError


class BlockSteps:
    """The blocked durations of an :class:`~.axis.Axis4` (the planner's gaps)."""

    def gap(self, T):
        """An interval of durations around ``T`` (one :meth:`at` found no profile for) in which
        the planner has none: between the nearest durations verified on the constructions'
        grids and the exact blocked intervals of the moving averages' 3rd-order parts.
        ``(T, T)`` when one of those should reach ``T``."""
        self.solve()
        if T < self.t_min:
            return (0.0, self.t_min)
        self._complete()
        if self._sub is not None:
            tb = self._brake_piece.duration
            lo, hi = self._sub.gap(T - tb)
            if lo == hi:
                return (T, T)
            return self._lifted_gap(T, tb + lo, tb + hi)
        lo, hi = self.t_min, math.inf
        for _, _, grid in self._curves:  # durations verified on the constructions' grids
            for _, t in grid:
                if t is not None and t < T:
                    lo = max(lo, t)
                elif t is not None and t > T:
                    hi = min(hi, t)
        for _, off, blk in self._ma_members():
            iv = blk.interval_of(T - off)
            if iv is None:
                return (T, T)
            if iv[0] > 0.0:
                lo = max(lo, off + iv[0])
            hi = min(hi, off + iv[1])
        alt = self._still_braking()
        if alt is not None:
            lo2, hi2 = alt.gap(T)
            if lo2 == hi2:
                return (T, T)
            lo, hi = max(lo, lo2), min(hi, hi2)
        return self._lifted_gap(T, lo, hi)

    def _lifted_gap(self, T, lo, hi):
        for piece, sub in self._lifted_alts():
            tb = piece.duration
            lo2, hi2 = sub.gap(T - tb) if T - tb >= sub.t_min else (-tb, sub.t_min)
            if lo2 == hi2:
                return (T, T)
            lo, hi = max(lo, tb + lo2), min(hi, tb + hi2)
        return (lo, hi)

    def blocked_error(self, T, index=None):
        self.solve()
        if T < self.t_min:
            return BlockedDurationError(T, self.t_min, [], (0.0, self.t_min), index)
        lo, hi = self.gap(T)
        if not (lo < T < hi) or hi == math.inf:
            return InvalidInputError(
                "duration", T, f"a duration >= {self.t_min!r} s the planner reaches",
                index, detail="reachable, but no 4th-order profile of this duration was "
                "found; please report the input")
        return BlockedDurationError(T, self.t_min, [(lo, hi)], (lo, hi), index)
