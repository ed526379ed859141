"""The minimum duration and the blocked intervals of one axis (:class:`Block`)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Interval:
    """Open interval (left, right) of durations that cannot be reached."""

    left: float
    right: float


@dataclass
class Block:
    """Reachable durations of one axis: [t_min, inf) minus up to two open intervals."""

    t_min: float
    blocked: list = field(default_factory=list)  # list of Interval
    _profiles: dict = field(default_factory=dict, repr=False)  # duration -> Candidate

    def is_blocked(self, T: float) -> bool:
        if T < self.t_min:
            return True
        return any(b.left < T < b.right for b in self.blocked)

    def interval_of(self, T: float):
        if T < self.t_min:
            return (0.0, self.t_min)
        for b in self.blocked:
            if b.left < T < b.right:
                return (b.left, b.right)
        return None


def block_from_cands(cands, tb):
    """Ruckig's rule: 1 profile -> [tmin, inf); 3 -> min + one interval between the other
    two; 5 -> two intervals; 2 -> an interval between them; duplicates removed."""
    if len(cands) == 1:  # (the common case: what the general rule below gives)
        blk = Block(t_min=cands[0].dur + tb)
        blk._profiles[blk.t_min] = cands[0]
        return blk
    cs = sorted(cands, key=lambda c: c.dur)
    # remove numerical duplicates (same duration within a few ulp, or same structure)
    uniq = []
    for c in cs:
        if uniq and abs(c.dur - uniq[-1].dur) <= 1e-12 * max(1.0, c.dur):
            continue
        uniq.append(c)
    cs = uniq
    n = len(cs)
    if n == 0:
        return None
    blk = Block(t_min=cs[0].dur + tb)
    blk._profiles[blk.t_min] = cs[0]
    if n == 1:
        return blk
    if n == 2:
        blk.blocked.append(Interval(cs[0].dur + tb, cs[1].dur + tb))
        blk._profiles[cs[1].dur + tb] = cs[1]
        return blk
    rest = cs[1:]
    if len(rest) % 2 == 1:
        # an even number of candidates beyond the minimum is expected; drop the largest
        rest = rest[:-1]
    for k in range(0, min(len(rest), 4), 2):
        lo, hi = rest[k], rest[k + 1]
        blk.blocked.append(Interval(lo.dur + tb, hi.dur + tb))
        blk._profiles[hi.dur + tb] = hi
    return blk
