"""The ``scurve-ptp`` command line: every sub-command, outputs, bad input (exit 2, one line).

Expected durations come from closed forms (all four limits active: T = d/v + v/a + a/j + j/s,
ERRATA.md) and the paper's Table 4 (1.3461 s with s = 400 rad/s⁴); reached goals are checked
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
     "--csv", "/nonexistent-dir/x/samples.csv"],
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
    np.testing.assert_allclose(np.array(doc["v"]).max(axis=0), [0.7722, 1.1142, 1.3032, 2.0,
                                                                1.5559], atol=5e-3)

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
    import scurve_ptp.viz as viz

    calls = []
    monkeypatch.setattr(viz, "show", lambda plan, **kw: calls.append((plan, kw)))
    png, html = tmp_path / "p.png", tmp_path / "p.html"
    code, out, err = run(capsys, "plan", "--robot", "panda", "--goal", 0.5, 0.1, 0.4, "--rpy",
                         math.pi, 0, 0, "--plot", png, "--html", html, "--show")
    assert code == 0, err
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
