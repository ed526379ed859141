"""The ``scurve-ptp`` command line: every sub-command, outputs, bad input (exit 2, one line).

Expected durations come from closed forms (all four limits active: T = d/v + v/a + a/j + j/s,
docs/errata.md) and the paper's Table 4 (1.3461 s with s = 400 rad/s⁴); reached goals are checked
with Pinocchio's FK, independent of the IK that produced the configuration.
"""

from __future__ import annotations

import csv
import json
import math
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

from scurve_ptp.cli import main

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCRIPT = pathlib.Path(sys.executable).parent / "scurve-ptp"

# Table 3 of the paper: the bundled paper5dof robot has exactly these limits; the URDF route
# passes them on the command line
Q_GOAL = [math.pi / 6, math.pi / 4, math.pi / 3, math.pi / 2, math.pi / 3]
LIMITS = ["--velocity", "1", "1.4", "1.4", "2", "3", "--acceleration", "3", "5", "5", "7", "8",
          "--jerk", "25", "35", "40", "40", "40", "--snap", "400"]
# joint 4 is the slowest and reaches all four limits (d = pi/2, v 2, a 7, j 40, s 400)
T4 = (math.pi / 2) / 2 + 2 / 7 + 7 / 40 + 40 / 400  # 1.346112 s
T3 = (math.pi / 2) / 2 + 2 / 7 + 7 / 40  # 1.246112 s, 7-segment


def _args(*a: object) -> list[str]:
    return [str(x) for x in a]


def _paper_urdf() -> pathlib.Path:
    from scurve_ptp.robot import robots_dir

    return robots_dir() / "paper5dof.urdf"


def _duration(out: str) -> float:
    m = re.search(r"^duration\s+([0-9.]+) s", out, re.M)
    assert m, out
    return float(m.group(1))


def run(capsys, *argv: object) -> tuple[int, str, str]:
    code = main(_args(*argv))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


# -- axis ------------------------------------------------------------------------------------
def test_axis_fourth_order(capsys):
    code, out, err = run(capsys, "axis", 0, math.pi / 2, "--vmax", 2, "--amax", 7, "--jmax", 40,
                         "--smax", 400)
    assert code == 0 and err == ""
    assert abs(_duration(out) - T4) < 1e-6
    assert "case      jerk+acceleration+velocity" in out
    # Ts = j/s = 0.1, Tj = a/j - j/s = 0.075, Ta = v/a - a/j = 0.010714, Tv = d/v - v/a
    assert "Ts 0.100000  Tj 0.075000  Ta 0.010714" in out
    assert "|v| 2 [u/s]  |a| 7 [u/s²]  |j| 40 [u/s³]  |s| 400 [u/s⁴]" in out
    assert "15 segments" in out


def test_axis_third_order_and_negative_move(capsys):
    code, out, _ = run(capsys, "axis", 0, -math.pi / 2, "--vmax", 2, "--amax", 7, "--jmax", 40)
    assert code == 0
    assert abs(_duration(out) - T3) < 1e-6  # symmetric in the sign of the move
    assert "7 segments" in out and "Dirac" in out


def test_axis_does_not_import_pinocchio():
    code = ("import sys; from scurve_ptp.cli import main;"
            "rc = main(['axis', '0', '1', '--vmax', '1', '--amax', '1', '--jmax', '1']);"
            "assert rc == 0;"
            "bad = [m for m in ('pinocchio', 'meshcat', 'matplotlib') if m in sys.modules];"
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60,
                   capture_output=True)


# -- bad input -------------------------------------------------------------------------------
BAD = [
    ["axis", "0", "1", "--vmax", "-2", "--amax", "7", "--jmax", "40"],
    ["axis", "0", "1", "--vmax", "0", "--amax", "7", "--jmax", "40"],
    ["axis", "0", "1", "--vmax", "2", "--amax", "7", "--jmax", "40", "--smax", "inf"],
    ["axis", "0", "nan", "--vmax", "2", "--amax", "7", "--jmax", "40"],
    ["axis", "0", "x", "--vmax", "2", "--amax", "7", "--jmax", "40"],
    ["axis", "0", "1", "--amax", "7", "--jmax", "40"],
    [],
    ["nosuchcommand"],
    ["plan", "--robot", "nosuchrobot", "--goal-joints", "0"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "0"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "99"],
    ["plan", "--robot", "ur5", "--goal", "5", "5", "5"],
    ["plan", "--robot", "ur5", "--goal", "0.4", "0", "0.4", "--quat", "0", "0", "0", "0"],
    ["plan", "--robot", "ur5", "--goal", "0.4", "0", "0.4", "--rpy", "0", "0"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--rpy", "0", "0", "0"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--velocity-scaling", "2"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--dt", "0"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--start-joints", "0", "0", "0"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--sync", "fast"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--jerk", "-1"],
    ["plan", "--robot", "ur5", "--goal-joints", "0", "-1.5", "1.5", "-1.5", "-1.5", "0",
     "--tcp-speed-limit", "0"],
]


@pytest.mark.parametrize("argv", BAD, ids=lambda a: " ".join(a)[:60] or "no-args")
def test_bad_input_one_line_exit_2(argv, capsys):
    code, out, err = run(capsys, *argv)
    assert code == 2, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("scurve-ptp") and ": error: " in lines[0]
    assert "Traceback" not in err + out


def test_bad_input_names_the_argument(capsys):
    _, _, err = run(capsys, "axis", 0, 1, "--vmax", -2, "--amax", 7, "--jmax", 40)
    assert "vmax" in err and "-2" in err
    _, _, err = run(capsys, "plan", "--robot", _paper_urdf(), "--goal-joints", *Q_GOAL)
    assert "ee_frame" in err  # a bare URDF needs its end-effector frame
    _, _, err = run(capsys, "plan", "--robot", _paper_urdf(), "--ee-frame", "nosuchframe",
                    "--goal-joints", *Q_GOAL, *LIMITS)
    assert "nosuchframe" in err and "tool0" in err  # lists the valid frames
    _, _, err = run(capsys, "plan", "--robot", _paper_urdf(), "--ee-frame", "tool0",
                    "--goal-joints", *Q_GOAL)
    assert "acceleration" in err  # URDFs carry no acceleration limits


def test_bad_input_in_a_real_process():
    res = subprocess.run([str(SCRIPT), "plan", "--robot", "ur5", "--goal", "5", "5", "5"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr


def test_demo_out_is_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    code, _, err = run(capsys, "demo", "--out", f)
    assert code == 2 and "--out" in err


# -- plan ------------------------------------------------------------------------------------
def test_plan_urdf_reproduces_the_paper(tmp_path, capsys):
    csv_p, json_p, npz_p = tmp_path / "s.csv", tmp_path / "s.json", tmp_path / "s.npz"
    code, out, err = run(capsys, "plan", "--robot", _paper_urdf(), "--ee-frame", "tool0",
                         *LIMITS, "--start-joints", 0, 0, 0, 0, 0, "--goal-joints", *Q_GOAL,
                         "--dt", 0.01, "--csv", csv_p, "--json", json_p, "--npz", npz_p)
    assert code == 0, err
    assert abs(_duration(out) - T4) < 1e-6
    assert abs(_duration(out) - 1.3461) < 5e-5  # the paper's Table 4
    assert "Check of the paper5dof plan: OK" in out
    names = ["joint1_base_yaw", "joint2_shoulder_pitch", "joint3_elbow_pitch",
             "joint4_wrist_pitch", "joint5_wrist_roll"]

    with csv_p.open() as fh:
        rows = list(csv.reader(fh))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header == ["t"] + [f"{p}_{n}" for p in "qvajs" for n in names]
    assert data.shape[1] == 1 + 5 * 5
    np.testing.assert_allclose(data[-1, 0], T4, atol=1e-6)
    np.testing.assert_allclose(data[-1, 1:6], Q_GOAL, atol=1e-12)  # last sample = goal
    np.testing.assert_allclose(data[-1, 6:], 0.0, atol=1e-9)  # at rest
    np.testing.assert_allclose(data[0, 1:], 0.0, atol=1e-15)  # starts at rest at 0
    np.testing.assert_allclose(np.diff(data[:-1, 0]), 0.01, atol=1e-12)

    doc = json.loads(json_p.read_text())
    assert doc["q_names"] == names and doc["v_names"] == names
    assert abs(doc["duration"] - T4) < 1e-9
    q = np.array(doc["q"])
    assert q.shape == (len(doc["t"]), 5)
    np.testing.assert_allclose(q[-1], Q_GOAL, atol=1e-12)
    # time sync stretches joint k's own optimal profile (duration T_k, peak speed vm_k) by
    # λ_k = T_sync / T_k (AxisProfile.time_scaled), so its peak speed becomes vm_k T_k / T_sync;
    # each joint planned alone with plan_axis gives T_k and vm_k. Sampling at dt = 0.01 s
    # misses the peak by at most ½ j (dt/2)² ≤ ½·40·0.005² = 5e-4 rad/s (a = 0 there, |j| ≤ 40)
    from scurve_ptp.core.axis import plan_axis

    v_lim, a_lim, j_lim = (
        [float(x) for x in LIMITS[LIMITS.index(flag) + 1:LIMITS.index(flag) + 6]]
        for flag in ("--velocity", "--acceleration", "--jerk"))
    alone = [plan_axis(0.0, Q_GOAL[k], v_lim[k], a_lim[k], j_lim[k], 400.0) for k in range(5)]
    t_sync = max(ax.duration for ax in alone)
    assert abs(t_sync - T4) < 1e-9
    expected_peaks = [ax.peaks.v * ax.duration / t_sync for ax in alone]
    v_max = np.abs(np.array(doc["v"])).max(axis=0)
    np.testing.assert_allclose(v_max, expected_peaks, rtol=0, atol=1e-3)
    assert np.all(v_max <= np.array(expected_peaks) + 1e-9)  # samples never exceed the peak

    with np.load(npz_p) as z:
        assert list(z["q_names"]) == names
        np.testing.assert_allclose(z["q"][-1], Q_GOAL, atol=1e-12)
        np.testing.assert_allclose(z["t"], doc["t"], atol=0)
        for key in "vajs":
            assert z[key].shape == (len(doc["t"]), 5)


def test_plan_order_sync_and_scaling(capsys):
    base = ["plan", "--robot", "paper5dof", "--start-joints", 0, 0, 0, 0, 0,
            "--goal-joints", *Q_GOAL]
    code, out, _ = run(capsys, *base, "--order", 3)
    assert code == 0 and abs(_duration(out) - T3) < 1e-6
    _, out_none, _ = run(capsys, *base, "--sync", "none")
    _, out_phase, _ = run(capsys, *base, "--sync", "phase")
    assert abs(_duration(out_none) - T4) < 1e-6  # the slowest joint still sets the end
    assert _duration(out_phase) >= T4 - 1e-6  # one shared profile is never faster
    assert "sync phase" in out_phase
    # velocity scaling f = 1/λ is exactly the plan stretched by λ = 2 (plan_ptp docstring)
    _, out, _ = run(capsys, *base, "--velocity-scaling", 0.5)
    assert abs(_duration(out) - 2 * T4) < 2e-6


def test_plan_pose_goal_reaches_the_pose(tmp_path, capsys):
    from scurve_ptp.robot import load_robot, pose

    npz_p = tmp_path / "s.npz"
    xyz, rpy = (0.35, 0.30, 0.30), (math.pi, 0.0, 0.0)
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--goal", *xyz, "--rpy", *rpy,
                         "--npz", npz_p)
    assert code == 0, err
    assert "IK " in out and "chosen the fastest" in out
    robot = load_robot("ur5")
    with np.load(npz_p) as z:
        q_last = z["q"][-1]
        np.testing.assert_allclose(z["q"][0], robot.home, atol=1e-12)  # default start
    oM = robot.fk(q_last)  # Pinocchio FK, independent of our IK
    oMdes = pose(xyz, rpy=rpy)
    assert np.linalg.norm(oM.translation - oMdes.translation) < 1e-6
    assert np.linalg.norm(oMdes.rotation.T @ oM.rotation - np.eye(3)) < 1e-6


def test_plan_goal_position_keeps_the_start_orientation(tmp_path, capsys):
    from scurve_ptp.robot import load_robot

    npz_p = tmp_path / "s.npz"
    code, out, _ = run(capsys, "plan", "--robot", "ur5", "--goal", 0.35, 0.3, 0.3,
                       "--npz", npz_p)
    assert code == 0 and "the start orientation" in out
    robot = load_robot("ur5")
    with np.load(npz_p) as z:
        oM0, oM1 = robot.fk(z["q"][0]), robot.fk(z["q"][-1])
    assert np.linalg.norm(oM1.translation - [0.35, 0.3, 0.3]) < 1e-6
    assert np.linalg.norm(oM0.rotation.T @ oM1.rotation - np.eye(3)) < 1e-6


def test_plan_tcp_speed_limit(tmp_path, capsys):
    from scurve_ptp.robot import load_robot

    npz_p = tmp_path / "s.npz"
    base = ["plan", "--robot", "ur5", "--goal", 0.35, 0.3, 0.3, "--rpy", math.pi, 0, 0]
    _, out_free, _ = run(capsys, *base)
    code, out, _ = run(capsys, *base, "--tcp-speed-limit", 0.25, "--dt", 0.001,
                       "--npz", npz_p)
    assert code == 0 and "stretched" in out
    assert _duration(out) > _duration(out_free)
    robot = load_robot("ur5")
    with np.load(npz_p) as z:
        p = np.array([robot.fk(q).translation for q in z["q"]])
        t = z["t"]
    # the secant speed never exceeds the peak speed (mean value theorem), and the stretch
    # makes the peak meet the limit, so the secant maximum is just below 0.25 m/s
    secant = np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(t)
    assert secant.max() <= 0.25 * (1 + 1e-6)
    assert secant.max() > 0.25 * 0.98


def test_plan_plot_html_and_show(tmp_path, capsys, monkeypatch):
    import scurve_ptp.viz.server as viz

    calls = []
    monkeypatch.setattr(viz, "show", lambda plan, **kw: calls.append((plan, kw)))
    png, html = tmp_path / "p.png", tmp_path / "p.html"
    code, out, err = run(capsys, "plan", "--robot", "panda", "--goal", 0.5, 0.1, 0.4, "--rpy",
                         math.pi, 0, 0, "--plot", png, "--html", html, "--show")
    assert code == 130, err  # --show ends only by Ctrl-C / SIGTERM: "interrupted"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "<html" in html.read_text(encoding="utf-8")[:2000].lower()
    assert f"wrote     {png}" in out and f"wrote     {html}" in out
    assert len(calls) == 1 and calls[0][1].get("wait") is True
    assert abs(calls[0][0].duration - _duration(out)) < 1e-6


# -- robots, demo, entry points -------------------------------------------------------------------
def test_robots(capsys):
    code, out, _ = run(capsys, "robots")
    assert code == 0
    for name, dof, frame in (("ur5", 6, "tool0"), ("panda", 7, "panda_hand_tcp"),
                             ("paper5dof", 5, "tool0")):
        assert re.search(rf"^{name}: .*\n  dof {dof} .*frame {frame}$", out, re.M), out
    assert "shoulder_pan_joint" in out


def test_demo_in_process(tmp_path, capsys):
    out_dir = tmp_path / "demo"
    code, out, err = run(capsys, "demo", "--out", out_dir)
    assert code == 0, err
    assert "Check of the ur5 plan: OK" in out
    png, html = out_dir / "profiles.png", out_dir / "ur5_ptp.html"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = html.read_text(encoding="utf-8")
    assert "<html" in text[:2000].lower() and len(text) > 100_000
    assert str(png) in out and str(html) in out


def test_console_script_demo(tmp_path):
    res = subprocess.run([str(SCRIPT), "demo", "--out", str(tmp_path / "d")],
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "d" / "profiles.png").is_file()
    assert (tmp_path / "d" / "ur5_ptp.html").is_file()


def test_python_dash_m(tmp_path):
    res = subprocess.run([sys.executable, "-m", "scurve_ptp", "axis", "0", "1", "--vmax", "1",
                          "--amax", "1", "--jmax", "1"], capture_output=True, text=True,
                         timeout=60, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    # d = v = a = j = 1, 3rd order: reaching v = 1 takes the distance v·a/j = 1 to speed up
    # and as much to stop, more than d, and a = 1 needs t = a/j = 1 of jerk — so the profile
    # is jerk-limited only: d = 2 j Tj³, T = 4 Tj = 4 (1/2)^(1/3) = 3.174802 s (peak a 0.79)
    m = re.search(r"^duration\s+([0-9.]+) s$", res.stdout, re.M)
    assert m and abs(float(m.group(1)) - 4 * 0.5 ** (1 / 3)) < 1e-6, res.stdout


@pytest.mark.parametrize("argv", [["--help"], ["axis", "--help"], ["plan", "--help"],
                                  ["--version"]])
def test_help_and_version(argv, capsys):
    code, out, _ = run(capsys, *argv)
    assert code == 0 and out


def test_plan_continuous_joints_urdf(tmp_path, capsys):
    # Kinova Gen2 (example-robot-data): joints 1, 4, 6 are continuous, stored as (cos, sin)
    from scurve_ptp.robot import erd_share_dir, load_robot

    share = erd_share_dir()
    if share is None:
        pytest.skip("example-robot-data is not installed")
    urdf = pathlib.Path(share) / "example-robot-data/robots/kinova_description/robots/kinova.urdf"
    limits = ["--acceleration", 3, "--jerk", 30, "--snap", 600]
    csv_p = tmp_path / "k.csv"
    code, out, err = run(capsys, "plan", "--robot", urdf, "--ee-frame", "j2s6s200_end_effector",
                         *limits, "--goal", 0.3, 0.2, 0.3, "--position-only", "--csv", csv_p)
    assert code == 0, err
    assert "nq 9, nv 6" in out
    with csv_p.open() as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[1:3] == ["q_j2s6s200_joint_1_cos", "q_j2s6s200_joint_1_sin"]
    assert len(header) == 1 + 9 + 4 * 6
    q_last = np.array(rows[-1][1:10], dtype=float)
    robot = load_robot(urdf, ee_frame="j2s6s200_end_effector", acceleration=3, jerk=30,
                       snap=600)
    assert np.linalg.norm(robot.fk(q_last).translation - [0.3, 0.2, 0.3]) < 1e-6


# -- exit codes, orientation options, output paths ----------------------------------------------
UR5_JOINTS = ["--robot", "ur5", "--goal-joints", 0, -1.5, 1.5, -1.5, -1.5, 0]


def _one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("scurve-ptp: error: ") and "Traceback" not in err
    return lines[0]


def test_help_documents_the_exit_codes(capsys):
    for argv in (["--help"], ["plan", "--help"]):
        code, out, _ = run(capsys, *argv)
        assert code == 0
        text = " ".join(out.split())
        for line in ("0 success", "1 the plan's check failed", "2 bad input",
                     "no IK solution", "3 internal error"):
            assert line in text, (argv, out)
    _, out, _ = run(capsys, "plan", "--help")
    assert "--position-only" in out and "--package-dir" in out


def test_internal_error_is_not_reported_as_bad_input(capsys, monkeypatch):
    import scurve_ptp.motion.ptp as ptp

    def broken(*args, **kwargs):
        raise ValueError("solve1: Input operand 1 does not have enough dimensions")

    monkeypatch.setattr(ptp, "plan_ptp", broken)
    code, out, err = run(capsys, "plan", *UR5_JOINTS)
    assert code == 3, err
    assert "Traceback" in err  # the traceback, for the bug report
    last = err.strip().splitlines()[-1]
    assert last.startswith("scurve-ptp: internal error: ValueError: solve1")
    assert "scurve-ptp: error:" not in err and out == ""


def test_ik_error_is_exit_2(capsys, monkeypatch):
    import scurve_ptp.motion.ptp as ptp
    from scurve_ptp.errors import IKError

    def no_solution(*args, **kwargs):
        raise IKError("IK did not reach the pose", np.zeros(6), 0.1, 0.2)

    monkeypatch.setattr(ptp, "plan_ptp", no_solution)
    code, _, err = run(capsys, "plan", "--robot", "ur5", "--goal", 0.4, 0, 0.4)
    assert code == 2
    assert "IK did not reach the pose" in _one_error_line(err)


@pytest.mark.parametrize("orientation", [["--rpy", 3.14, 0, 0], ["--quat", 1, 0, 0, 0]])
def test_position_only_with_an_orientation_is_an_error(orientation, capsys):
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--goal", 0.4, 0, 0.4,
                         *orientation, "--position-only")
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert "--position-only" in line and "--rpy/--quat" in line


@pytest.mark.parametrize("extra", [["--rpy", 0, 0, 0], ["--quat", 0, 0, 0, 1],
                                   ["--position-only"]])
def test_goal_joints_with_orientation_options(extra, capsys):
    code, _, err = run(capsys, "plan", *UR5_JOINTS, *extra)
    assert code == 2
    assert "--rpy/--quat/--position-only cannot be combined with --goal-joints" in \
        _one_error_line(err)


def test_limit_vector_error_prints_a_plain_list(capsys):
    code, _, err = run(capsys, "plan", *UR5_JOINTS, "--jerk", 1, 2)
    assert code == 2
    line = _one_error_line(err)
    assert "--jerk" in line and "array(" not in line


def test_fewer_than_6_joints_default_to_position_only(tmp_path, capsys):
    from scurve_ptp.robot import load_robot

    npz_p = tmp_path / "s.npz"
    xyz = (0.4, 0.1, 0.3)
    code, out, err = run(capsys, "plan", "--robot", "paper5dof", "--goal", *xyz,
                         "--npz", npz_p)
    assert code == 0, err
    assert "position only" in out and "5 joints" in out
    robot = load_robot("paper5dof")
    with np.load(npz_p) as z:
        q_last = z["q"][-1]
    assert np.linalg.norm(robot.fk(q_last).translation - xyz) < 1e-6  # Pinocchio FK


def test_fewer_than_6_joints_with_orientation_suggests_position_only(capsys):
    # tool0 of paper5dof pointing along world x with zero roll/pitch/yaw is not reachable at
    # this position by the 5-joint arm (the IK's best residual is tens of mm)
    code, _, err = run(capsys, "plan", "--robot", "paper5dof", "--goal", 0.4, 0.1, 0.3,
                       "--rpy", 0, 0, 0)
    assert code == 2
    assert "--position-only" in _one_error_line(err)


def test_malformed_urdf_gives_one_line(tmp_path):
    # urdfdom prints its own parse errors on fd 2; only our line may reach the user
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="x"><link name="a"></robot>')
    res = subprocess.run([str(SCRIPT), "plan", "--robot", str(bad), "--ee-frame", "a",
                          "--goal-joints", "0"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2
    line = _one_error_line(res.stderr)
    assert str(bad) in line


def _no_planning(monkeypatch):
    import scurve_ptp.cli as cli
    import scurve_ptp.motion.ptp as ptp

    def fail(*args, **kwargs):
        raise AssertionError("planned before the output paths were checked")

    monkeypatch.setattr(ptp, "plan_ptp", fail)
    monkeypatch.setattr(cli, "demo_plan", fail)


@pytest.mark.parametrize("flag", ["--csv", "--json", "--npz", "--plot", "--html"])
def test_output_path_is_a_folder_fails_before_planning(flag, tmp_path, capsys, monkeypatch):
    _no_planning(monkeypatch)
    code, out, err = run(capsys, "plan", *UR5_JOINTS, flag, tmp_path)
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert flag in line and "folder" in line


@pytest.mark.parametrize("flag,name", [("--csv", "s.csv"), ("--json", "s.json"),
                                       ("--npz", "s.npz"), ("--plot", "p.png"),
                                       ("--html", "p.html")])
def test_output_under_a_file_fails_before_planning(flag, name, tmp_path, capsys, monkeypatch):
    _no_planning(monkeypatch)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    good = tmp_path / "first.csv"
    argv = ["plan", *UR5_JOINTS, flag, blocker / "sub" / name]
    if flag != "--csv":
        argv += ["--csv", good]  # an earlier output is not written either
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert flag in line and str(blocker) in line
    assert not good.exists()
    assert blocker.read_text() == "x"


def test_plot_extension_checked_before_planning(tmp_path, capsys, monkeypatch):
    _no_planning(monkeypatch)
    code, out, err = run(capsys, "plan", *UR5_JOINTS, "--plot", tmp_path / "p.jpgg")
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert "--plot" in line and ".png" in line and ".pdf" in line
    assert not (tmp_path / "p.jpgg").exists()


def test_missing_parent_folders_are_created(tmp_path, capsys):
    paths = {"--csv": tmp_path / "a" / "s.csv", "--json": tmp_path / "b" / "c" / "s.json",
             "--npz": tmp_path / "d" / "s.npz", "--plot": tmp_path / "e" / "p.pdf",
             "--html": tmp_path / "f" / "p.html"}
    argv: list[object] = ["plan", "--robot", "paper5dof", "--start-joints", 0, 0, 0, 0, 0,
                          "--goal-joints", *Q_GOAL, "--dt", 0.05]
    for flag, path in paths.items():
        argv += [flag, path]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    for path in paths.values():
        assert path.is_file() and f"wrote     {path}" in out
    assert paths["--plot"].read_bytes().startswith(b"%PDF-")  # the format of the extension


def test_demo_out_not_writable_fails_before_planning(tmp_path, capsys, monkeypatch):
    _no_planning(monkeypatch)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, out, err = run(capsys, "demo", "--out", blocker / "demo")
    assert code == 2 and out == ""
    assert "--out" in _one_error_line(err)
    if pathlib.Path("/proc/self").is_dir():  # Linux: /proc takes no new folders, even as root
        code, out, err = run(capsys, "demo", "--out", "/proc/scurve-ptp-forbidden")
        assert code == 2 and out == ""
        assert "--out" in _one_error_line(err)


@pytest.mark.parametrize("first,second,name", [
    ("--csv", "--json", "same"), ("--json", "--npz", "o.out"), ("--csv", "--plot", "p.png"),
    ("--npz", "--html", "p.html"), ("--plot", "--html", "x.svg")])
def test_duplicate_output_paths_fail_before_planning(first, second, name, tmp_path, capsys,
                                                     monkeypatch):
    """--csv o/same --json o/same silently wrote one file over the other."""
    _no_planning(monkeypatch)
    target = tmp_path / "o" / name
    # the same file spelled differently: through '..' of a folder that does not exist yet
    alias = tmp_path / "o" / "sub" / ".." / name
    code, out, err = run(capsys, "plan", *UR5_JOINTS, first, target, second, alias)
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert first in line and second in line and name in line
    assert not (tmp_path / "o").exists()  # rejected before any folder is created


def test_duplicate_output_through_a_symlink_or_hard_link(tmp_path, capsys, monkeypatch):
    _no_planning(monkeypatch)
    real = tmp_path / "real.csv"
    real.write_text("keep")
    (tmp_path / "link.json").symlink_to(real)
    code, _, err = run(capsys, "plan", *UR5_JOINTS, "--csv", real, "--json",
                       tmp_path / "link.json")
    assert code == 2 and "--json" in _one_error_line(err)
    (tmp_path / "hard.npz").hardlink_to(real)
    code, _, err = run(capsys, "plan", *UR5_JOINTS, "--csv", real, "--npz",
                       tmp_path / "hard.npz")
    assert code == 2 and "--npz" in _one_error_line(err)
    assert real.read_text() == "keep"


def test_distinct_outputs_in_one_folder_are_all_written(tmp_path, capsys):
    argv: list[object] = ["plan", "--robot", "paper5dof", "--start-joints", 0, 0, 0, 0, 0,
                          "--goal-joints", *Q_GOAL, "--dt", 0.05,
                          "--csv", tmp_path / "s", "--json", tmp_path / "s.json",
                          "--npz", tmp_path / "s.npz"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    for n in ("s", "s.json", "s.npz"):
        assert (tmp_path / n).is_file()


def test_help_says_what_goal_joints_takes(capsys):
    """the help said only 'nq values'; a Kinova user (continuous joints, nq 9 for
    6 joints) could not tell that one angle per joint is the other accepted form."""
    _, out, _ = run(capsys, "plan", "--help")
    text = " ".join(out.split())
    m = re.search(r"--goal-joints Q \[Q \.\.\.\] (.*?) --rpy", text)
    assert m, out
    goal_help = m.group(1)
    for needle in ("nq", "Pinocchio", "cos, sin", "continuous", "one angle", "nv"):
        assert needle in goal_help, goal_help
    m = re.search(r"--start-joints Q \[Q \.\.\.\] (.*?) --position-only", text)
    assert m and "nq" in m.group(1) and "home" in m.group(1), out


def test_goal_joints_error_names_the_option_given(capsys):
    """A wrong --goal-joints count is reported under --goal-joints (not '--goal/--goal-joints')
    and says how many values the robot takes (UR5: nq = nv = 6)."""
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--goal-joints", 0, 1)
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert line.startswith("scurve-ptp: error: --goal-joints: ") and "6 values" in line, line


def test_output_symlink_loop_is_bad_input_not_a_crash(tmp_path, capsys, monkeypatch):
    _no_planning(monkeypatch)
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    code, out, err = run(capsys, "plan", *UR5_JOINTS, "--csv", tmp_path / "a", "--json",
                         tmp_path / "x.json")
    assert code == 2 and out == ""
    assert "--csv" in _one_error_line(err)
