"""plot_profiles: what is drawn matches the trajectory and its limits; PNG output; bad input."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread

from scurve_ptp import InvalidInputError, plan_joints
from scurve_ptp.plot import plot_profiles

# Table 3 of the paper (s = 400 rad/s^4 for every joint, see docs/errata.md)
Q1 = [math.pi / 6, math.pi / 4, math.pi / 3, math.pi / 2, math.pi / 3]
V = [1.0, 1.4, 1.4, 2.0, 3.0]
A = [3.0, 5.0, 5.0, 7.0, 8.0]
J = [25.0, 35.0, 40.0, 40.0, 40.0]
S = 400.0


@pytest.fixture(scope="module")
def case_study():
    t4 = plan_joints([0.0] * 5, Q1, V, A, J, S)
    t3 = plan_joints([0.0] * 5, Q1, V, A, J)
    return t4, t3


def _curves(ax):
    """Lines of an axes that are not horizontal limit/zero lines."""
    return [ln for ln in ax.get_lines() if np.ptp(np.asarray(ln.get_xdata(), float)) > 0
            and len(ln.get_xdata()) > 2]


def _hlines(ax):
    """y values of the horizontal lines (axhline) of an axes."""
    out = []
    for ln in ax.get_lines():
        x = np.asarray(ln.get_xdata(), float)
        y = np.asarray(ln.get_ydata(), float)
        if len(x) == 2 and y[0] == y[1] and x[0] == 0.0 and x[1] == 1.0:
            out.append(float(y[0]))
    return out


def test_five_rows_and_curves_match_the_trajectory(case_study):
    t4, _ = case_study
    fig = plot_profiles(t4, limits=(V, A, J, S))
    assert isinstance(fig, Figure)
    axs = fig.axes
    assert len(axs) == 5
    for r, ax in enumerate(axs):
        lines = _curves(ax)
        assert len(lines) == 5  # one per joint
        for k, ln in enumerate(lines):
            t = np.asarray(ln.get_xdata(), float)
            y = np.asarray(ln.get_ydata(), float)
            np.testing.assert_allclose(y, t4.evaluate(t)[r][:, k], rtol=0, atol=1e-12)
    # joint 4 reaches its velocity limit 2 rad/s and the snap limit 400 (all four limits
    # active: T = d/v + v/a + a/j + j/s, docs/errata.md); nothing exceeds its limit
    v4 = np.asarray(_curves(axs[1])[3].get_ydata(), float)
    assert abs(v4.max() - 2.0) < 1e-9
    for r, lim in ((1, V), (2, A), (3, J), (4, [S] * 5)):
        for k, ln in enumerate(_curves(axs[r])):
            assert np.abs(np.asarray(ln.get_ydata(), float)).max() <= lim[k] * (1 + 1e-9)


def _limit_lines(ax):
    """The labelled (upper) limit line of each pair drawn in an axes."""
    return [ln for ln in ax.get_lines() if not str(ln.get_label()).startswith("_")
            and ln.get_linestyle() != "-" and len(ln.get_xdata()) == 2]


def _legend_entries(ax):
    """(text, colour, line style) of an axes' legend entries."""
    legend = ax.get_legend()
    if legend is None:
        return []
    return [(t.get_text(), h.get_color(), h.get_linestyle())
            for t, h in zip(legend.get_texts(), legend.legend_handles, strict=True)]


def test_limits_one_pair_of_lines_per_distinct_value(case_study):
    t4, _ = case_study
    fig = plot_profiles(t4, limits=(V, A, J, S))
    for r, lim in ((1, V), (2, A), (3, J), (4, [S] * 5)):
        distinct = sorted(set(lim))
        ys = sorted(_hlines(fig.axes[r]))
        expected = sorted([0.0] + [x for x in distinct for x in (x, -x)])
        # the lines sit at the given values themselves (only a sign change): exact
        np.testing.assert_allclose(ys, expected, rtol=0, atol=0)
        lines = _limit_lines(fig.axes[r])
        assert len(lines) == len(distinct)  # one labelled pair per distinct value
        # the row's legend lists exactly the drawn limit lines, with their colour and style
        entries = _legend_entries(fig.axes[r])
        assert entries == [(ln.get_label(), ln.get_color(), ln.get_linestyle())
                           for ln in lines]
    texts = [e[0] for e in _legend_entries(fig.axes[1])]
    # V = 1.0, 1.4, 1.4, 2.0, 3.0 rad/s: joints 2 and 3 share 1.4
    assert texts == ["±3 u/s (joint 5)", "±2 u/s (joint 4)", "±1.4 u/s (joints 2–3)",
                     "±1 u/s (joint 1)"]
    # a value of one joint is drawn in that joint's colour, a shared one in grey
    colours = [e[1] for e in _legend_entries(fig.axes[1])]
    assert colours == ["C4", "C3", "0.35", "C0"]
    # no grey "±limit" legend entry that matches no line
    q_texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "±limit" not in q_texts
    # no limits given for a bare trajectory: only the zero line, no limit legend
    fig = plot_profiles(t4)
    assert _hlines(fig.axes[1]) == [0.0]
    assert _legend_entries(fig.axes[1]) == []


def test_position_limits_in_the_q_row():
    """Bounds within the row's data range widened by half its span are drawn; the others
    (UR5's ±2π here) are listed in the legend as off scale and do not stretch the axis."""
    from scurve_ptp import load_robot, plan_ptp

    robot = load_robot("ur5")
    plan = plan_ptp(robot, robot.home + 0.2, robot.home)
    fig = plot_profiles(plan)
    pairs = sorted({(float(lo), float(hi)) for lo, hi in zip(robot.lower, robot.upper,
                                                             strict=True)})
    q = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in _curves(fig.axes[0])])
    view = (q.min() - 0.5 * np.ptp(q), q.max() + 0.5 * np.ptp(q))
    bounds = {y for p in pairs for y in p}
    seen = {y for y in bounds if view[0] <= y <= view[1]}
    assert 6.283 > max(abs(y) for y in seen) and min(abs(y) for y in bounds - seen) > 6.28
    assert sorted(_hlines(fig.axes[0])) == sorted([0.0, *seen])
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    for lo, hi in pairs:
        off = lo not in seen and hi not in seen
        assert any(t.startswith(f"q ∈ [{lo:.4g}, {hi:.4g}] rad (joint") and
                   t.endswith("off scale") == off for t in texts), texts
    y0, y1 = fig.axes[0].get_ylim()
    top, bottom = max([q.max(), *seen]), min([q.min(), *seen])
    assert bottom - 0.1 * (top - bottom) <= y0 < bottom and top < y1 <= top + 0.1 * (top - bottom)
    # Panda's joint 4 moved to 0.05 rad below its upper bound: that bound is drawn
    panda = load_robot("panda")
    goal = panda.home.copy()
    goal[3] = panda.upper[3] - 0.05
    fig = plot_profiles(plan_ptp(panda, goal, panda.home))
    ys = _hlines(fig.axes[0])
    assert float(panda.upper[3]) in ys
    lines = _limit_lines(fig.axes[0])
    q_legend = _legend_entries(fig.axes[0])
    for ln in lines:
        assert (ln.get_label(), ln.get_color(), ln.get_linestyle()) in q_legend


def test_lin_rows_are_scaled_to_the_data():
    """A LIN move's joint jerk and snap stay far below the joint limits: the rows are
    scaled to the curves (which fill most of the axis, not a flat line), the limits beyond
    1.5 x the peak are not drawn, and every limit value is in the row's legend."""
    from scurve_ptp import load_robot, plan_lin, pose

    robot = load_robot("ur5")
    down = (np.pi, 0.0, 0.0)
    plan = plan_lin(robot, goal=pose((0.40, 0.20, 0.30), rpy=down),
                    start=pose((0.40, -0.10, 0.30), rpy=down),
                    tcp_velocity=0.25, tcp_acceleration=1.0, tcp_jerk=10.0)
    fig = plot_profiles(plan)
    for r, lim in ((1, plan.limits.v), (2, plan.limits.a), (3, plan.limits.j),
                   (4, plan.limits.s)):
        ax = fig.axes[r]
        peak = max(np.abs(np.asarray(ln.get_ydata(), float)).max() for ln in _curves(ax))
        y0, y1 = ax.get_ylim()
        drawn = [abs(y) for y in _hlines(ax) if y != 0.0]
        assert all(y <= 1.5 * peak * (1 + 1e-12) for y in drawn), (r, drawn, peak)
        top = max([peak, *drawn])
        assert y1 == pytest.approx(-y0) and top < y1 <= 1.15 * top, (r, y0, y1, top)
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        for x in sorted(set(np.round(lim, 9))):
            off = x > 1.5 * peak
            assert any(t.startswith(f"±{x:.4g} ") and t.endswith("off scale") == off
                       for t in texts), (r, x, texts)
    # the snap row: every limit off scale, the curves fill the axis
    s_peak = np.abs(plan.peaks[:, 3]).max()
    assert fig.axes[4].get_ylim()[1] < 1.15 * s_peak
    assert s_peak < 0.5 * np.min(plan.limits.s)


def test_no_position_limits_for_a_displacement_q_row():
    from robots_fixtures import kinova

    from scurve_ptp import plan_ptp

    robot = kinova()  # continuous joints: the q row is Δq, positions have no bounds there
    plan = plan_ptp(robot, robot.random_configuration(np.random.default_rng(0)), robot.home)
    fig = plot_profiles(plan)
    assert _hlines(fig.axes[0]) == [0.0]
    assert _limit_lines(fig.axes[0]) == []


def test_overlay_is_drawn_dashed_and_thinner(case_study):
    t4, t3 = case_study
    fig = plot_profiles(t4, overlay=t3, labels=("4th", "3rd"))
    lines = _curves(fig.axes[1])
    assert len(lines) == 10
    main, over = lines[0::2], lines[1::2]
    for m, o in zip(main, over, strict=True):
        assert m.get_linestyle() == "-"
        assert o.get_linestyle() != "-"
        assert o.get_linewidth() < m.get_linewidth()
        t = np.asarray(o.get_xdata(), float)
        np.testing.assert_allclose(o.get_ydata(), t3.evaluate(t)[1][:, main.index(m)],
                                   rtol=0, atol=1e-12)
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "4th" in texts and "3rd" in texts


def test_third_order_snap_row_marks_diracs_instead_of_values():
    # 0 -> 1 with v 2, a 7, j 40: Tj = a/j = 0.175 s, Ta = v/a - a/j = 0.1107 s,
    # Tv = d/v - v/a = 0.0393 s, all > 0, so the jerk steps at all 8 knots of the
    # 7 segments: 0 -> +j, +j -> 0, 0 -> -j, -j -> 0 (twice, mirrored): 4 up, 4 down.
    tr = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0)
    fig = plot_profiles(tr)
    snap_ax = fig.axes[4]
    markers = [ln for ln in snap_ax.get_lines() if ln.get_marker() in ("^", "v")]
    assert sorted(m.get_marker() for m in markers) == ["^"] * 4 + ["v"] * 4
    expected_t = np.cumsum([0.0, 0.175, 0.1107142857, 0.175, 0.0392857143, 0.175,
                            0.1107142857, 0.175])
    got_t = sorted(float(m.get_xdata()[0]) for m in markers)
    np.testing.assert_allclose(got_t, expected_t, atol=1e-8)
    assert "Dirac" in snap_ax.get_title(loc="left")
    # no snap curve with made-up values
    assert _curves(snap_ax) == []


def test_png_written(tmp_path, case_study):
    t4, t3 = case_study
    path = tmp_path / "fig.png"
    fig = plot_profiles(t4, path, overlay=t3, title="Figure 8")
    assert isinstance(fig, Figure)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = imread(path)
    assert img.shape[:2] == (1100, 900)  # 9 x 11 in at 100 dpi
    assert fig._suptitle.get_text() == "Figure 8"


# magic bytes of each format (PNG spec, PDF 1.x header, JPEG SOI marker, SVG as XML)
MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF-", ".jpg": b"\xff\xd8\xff",
         ".JPEG": b"\xff\xd8\xff"}


@pytest.mark.parametrize("ext", [".png", ".pdf", ".jpg", ".JPEG", ".svg"])
def test_format_follows_the_extension(tmp_path, ext):
    tr = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0, 400.0)
    path = tmp_path / "new" / "sub" / f"fig{ext}"  # missing parent folders are created
    plot_profiles(tr, path)
    data = path.read_bytes()
    if ext == ".svg":
        assert b"<svg" in data[:2000]
    else:
        assert data.startswith(MAGIC[ext])


def test_path_is_a_folder(tmp_path):
    tr = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0)
    with pytest.raises(InvalidInputError, match="folder"):
        plot_profiles(tr, tmp_path)


@pytest.mark.parametrize("bad", [5, b"fig.png", ["fig.png"]])
def test_path_of_another_type_is_typed(bad):
    tr = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0)
    with pytest.raises(InvalidInputError, match="file path") as exc:
        plot_profiles(tr, bad)
    assert exc.value.argument == "path" and type(bad).__name__ in str(exc.value)


@pytest.mark.parametrize("name", ["fig.jpgg", "fig", "fig.txt"])
def test_unknown_extension_lists_the_supported_ones(tmp_path, name):
    tr = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0)
    with pytest.raises(InvalidInputError) as exc:
        plot_profiles(tr, tmp_path / name)
    for ext in (".png", ".pdf", ".svg", ".jpg"):
        assert ext in str(exc.value)
    assert not (tmp_path / name).exists()


def test_does_not_import_pyplot():
    code = ("import sys, scurve_ptp as s; from scurve_ptp.plot import plot_profiles;"
            "plot_profiles(s.plan_joints([0], [1], 1, 1, 1, 10));"
            "assert 'matplotlib.pyplot' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_zero_move_plots():
    fig = plot_profiles(plan_joints([0.5, 0.0], [0.5, 0.0], 1.0, 1.0, 1.0, 10.0))
    assert len(fig.axes) == 5


@pytest.mark.parametrize(
    "kwargs",
    [
        {"overlay": plan_joints([0.0], [1.0], 1.0, 1.0, 1.0)},
        {"limits": (1.0, 2.0)},
        {"limits": ([1.0, 2.0, 3.0], 1.0, 1.0)},
        {"labels": ("only one",)},
        {"joint_names": ("a",)},
    ],
)
def test_bad_input(kwargs, case_study):
    t4, _ = case_study
    with pytest.raises(InvalidInputError):
        plot_profiles(t4, **kwargs)


def test_not_a_trajectory():
    with pytest.raises(InvalidInputError, match="traj_or_plan"):
        plot_profiles("not a trajectory")


def test_third_order_draws_no_snap_limit():
    tr = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0)
    fig = plot_profiles(tr, limits=(2.0, 7.0, 40.0, 400.0))
    assert _hlines(fig.axes[4]) == [0.0]
    assert sorted(_hlines(fig.axes[3])) == [-40.0, 0.0, 40.0]


def test_plan_uses_its_limits_joint_names_and_positions():
    from scurve_ptp import load_robot, plan_ptp

    robot = load_robot("paper5dof")  # Table 3 limits, s = 400
    plan = plan_ptp(robot, Q1, [0.0] * 5)
    fig = plot_profiles(plan)
    for r, lim in ((1, V), (2, A), (3, J), (4, [S] * 5)):
        expected = sorted([0.0] + [x for x in set(lim) for x in (x, -x)])
        # plan.limits are Table 3's values times the scaling 1.0: equal to rounding
        np.testing.assert_allclose(sorted(_hlines(fig.axes[r])), expected, rtol=1e-12, atol=0)
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert texts[:5] == list(robot.joint_names)
    for k, ln in enumerate(_curves(fig.axes[0])):
        t = np.asarray(ln.get_xdata(), float)
        np.testing.assert_allclose(ln.get_ydata(), plan.evaluate(t)[0][:, k], atol=1e-12)
    assert abs(plan.duration - 1.3461) < 5e-5  # the paper's Table 4


# --------------------------------------------------------------------------------------
# nothing half-written: a temporary file renamed at the end, typed errors
# --------------------------------------------------------------------------------------

ONE_AXIS = plan_joints([0.0], [1.0], 2.0, 7.0, 40.0, 400.0)


def test_parent_that_is_a_file_is_invalid_input(tmp_path):
    (tmp_path / "f").write_text("x")
    target = tmp_path / "f" / "sub" / "fig.png"
    with pytest.raises(InvalidInputError, match=r"^path = .*f/sub/fig\.png.* is a file"):
        plot_profiles(ONE_AXIS, target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]
    with pytest.raises(InvalidInputError, match="^path"):
        plot_profiles(ONE_AXIS, tmp_path / "f" / "fig.png")  # parent itself a file


def test_failed_write_leaves_no_file_nor_folder(tmp_path, monkeypatch):
    import errno
    import os
    import re

    def no_space(*args):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", no_space)
    target = tmp_path / "new" / "deeper" / "fig.png"
    with pytest.raises(OSError, match=re.escape(str(target))) as exc:
        plot_profiles(ONE_AXIS, target)
    assert exc.value.errno == errno.ENOSPC and not isinstance(exc.value, InvalidInputError)
    assert list(tmp_path.iterdir()) == []  # no temporary file, no folder made
    # an existing file is left as it was
    old = tmp_path / "old.png"
    old.write_bytes(b"old")
    with pytest.raises(OSError, match=re.escape(str(old))):
        plot_profiles(ONE_AXIS, old)
    assert old.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.png"]


def test_file_size_limit_leaves_nothing(tmp_path):
    """A real failing write: RLIMIT_FSIZE in a child process (EFBIG past 20 kB)."""
    target = tmp_path / "sub" / "fig.png"
    code = f"""
import errno, resource, signal, sys
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))
from scurve_ptp import plan_joints
from scurve_ptp.plot import plot_profiles
try:
    plot_profiles(plan_joints([0.0], [1.0], 2.0, 7.0, 40.0, 400.0), {str(target)!r})
except OSError as exc:
    print(type(exc).__name__, exc.errno == errno.EFBIG, {str(target)!r} in str(exc))
    sys.exit(0)
sys.exit("no error")
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["OSError", "True", "True"]
    assert list(tmp_path.iterdir()) == []
