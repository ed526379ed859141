"""The simplest use: one joint, rest to rest, snap-limited S-curve vs the 7-segment one.

Run: python examples/00_single_axis.py   (writes single_axis.png to $SCURVE_PTP_OUT or
./scurve-ptp-out)
"""

import math
import os
import pathlib

from scurve_ptp import plan_axis, plan_joints
from scurve_ptp.plot import plot_profiles

# joint 4 of the paper's Table 3: 0 -> pi/2 rad, v 2 rad/s, a 7 rad/s², j 40 rad/s³,
# s 400 rad/s⁴ (the snap limit the paper does not print, see docs/errata.md)
q0, q1, v, a, j, s = 0.0, math.pi / 2, 2.0, 7.0, 40.0, 400.0

p4 = plan_axis(q0, q1, v, a, j, s)
p3 = plan_axis(q0, q1, v, a, j)
for name, p in (("4th order (15 segments)", p4), ("3rd order (7 segments)", p3)):
    print(f"{name}: T = {p.duration:.4f} s, case {p.case}, phases {p.phases}")

# all four limits are reached, so T = d/v + v/a + a/j + j/s (and without j/s for 3rd order)
assert abs(p4.duration - (q1 / v + v / a + a / j + j / s)) < 1e-12
assert abs(p3.duration - (q1 / v + v / a + a / j)) < 1e-12

# evaluate at any times [s]: start, half way, end
q, vel, acc, jerk, snap = p4.evaluate([0.0, 0.5 * p4.duration, p4.duration])
print(f"q(T/2) = {q[1]:.6f} rad (half way: {q1 / 2:.6f}), v(T/2) = {vel[1]:.3f} rad/s")

out = pathlib.Path(os.environ.get("SCURVE_PTP_OUT", "scurve-ptp-out"))
out.mkdir(parents=True, exist_ok=True)
png = out / "single_axis.png"
plot_profiles(plan_joints([q0], [q1], v, a, j, s), png,
              overlay=plan_joints([q0], [q1], v, a, j), limits=(v, a, j, s), unit="rad",
              labels=("4th order", "3rd order"))
print(f"wrote {png}")
