"""The command line under real use: negative numbers, typos, pipes, failing disks (issue 8).

Outputs are all or nothing: a failure while writing any of them leaves no new file or folder.
"""

from __future__ import annotations

import os
import pathlib
import resource
import subprocess
import sys

import pytest

from scurve_ptp.cli import main

SCRIPT = pathlib.Path(sys.executable).parent / "scurve-ptp"
UR5_POSE = ["--robot", "ur5", "--goal", 0.4, 0.2, 0.4, "--rpy", 3.14159, 0, 0]


def run(capsys, *argv: object) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("scurve-ptp: error: ") and "Traceback" not in err
    return lines[0]


def test_negative_numbers_in_scientific_notation_are_values(capsys):
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--goal", "-1e-1", 0.4, 0.4,
                         "--rpy", 3.14159, 0, 0)
    assert code == 0, err
    code, out, err = run(capsys, "axis", "-1e3", 1, "--vmax", 2, "--amax", 7, "--jmax", 40)
    assert code == 0, err
    assert "1001" in out or "1.001e+03" in out or "duration" in out


def test_no_prefix_matching_of_options(capsys):
    """--start-j is not --start-joints (a prefix used to be taken as the option, silently)."""
    code, _, err = run(capsys, "plan", *UR5_POSE, "--start-j", 0, -1.57, 1.57, -1.57, -1.57, 0)
    assert code == 2
    assert "unknown option --start-j" in one_error_line(err)


def test_a_typo_is_an_unknown_option_not_a_missing_one(capsys):
    code, _, err = run(capsys, "plan", "--robot", "ur5", "--gaol", 0.4, 0.2, 0.4)
    assert code == 2
    line = one_error_line(err)
    assert "unknown option --gaol" in line and "--goal" in line and "required" not in line


def test_argparse_errors_use_the_one_prefix(capsys):
    code, _, err = run(capsys, "plan", "--robot", "ur5")
    assert code == 2
    assert one_error_line(err).startswith("scurve-ptp: error: ")


def test_broken_pipe_exits_141():
    proc = subprocess.Popen([str(SCRIPT), "robots"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    assert proc.stdout is not None
    proc.stdout.close()  # the reader is gone before the first line
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 141, err.decode()
    assert b"Traceback" not in err


def test_ik_failure_leaves_no_output_folder(tmp_path, capsys):
    out = tmp_path / "new" / "sub" / "a.csv"
    code, _, err = run(capsys, "plan", "--robot", "ur5", "--goal", 5, 5, 5, "--csv", out)
    assert code == 2, err
    assert not (tmp_path / "new").exists()


def test_one_failing_output_leaves_none(tmp_path, capsys):
    """--csv a.csv --json /dev/full: the JSON cannot be written, so a.csv is not left."""
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    a = tmp_path / "d" / "a.csv"
    code, _, err = run(capsys, "plan", *UR5_POSE, "--csv", a, "--json", "/dev/full")
    assert code == 2
    line = one_error_line(err)
    assert "--json" in line and "/dev/full" in line
    assert not a.exists() and not (tmp_path / "d").exists()
    assert not any(p.name.endswith(".tmp.json") for p in pathlib.Path("/dev").iterdir()
                   if p.name.startswith(".full"))


def _limit_file_size(blocks: int) -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (blocks * 512, blocks * 512))


def test_file_size_limit_leaves_no_truncated_file(tmp_path):
    """(ulimit -f 200; scurve-ptp plan ... --csv big.csv --dt 0.0005) used to leave a
    truncated big.csv."""
    big = tmp_path / "big.csv"
    argv = [str(SCRIPT), "plan", *map(str, UR5_POSE), "--csv", str(big), "--dt", "0.0005"]
    res = subprocess.run(argv, capture_output=True, text=True, timeout=300,
                         preexec_fn=lambda: _limit_file_size(200))
    assert res.returncode == 2, res.stderr
    line = one_error_line(res.stderr)
    assert "--csv" in line and str(big) in line
    assert list(tmp_path.iterdir()) == []  # neither big.csv nor a temporary file


def test_all_outputs_written_when_nothing_fails(tmp_path, capsys):
    paths = {f: tmp_path / "x" / f"o.{f[2:]}" for f in ("--csv", "--json", "--npz")}
    args = [a for f, p in paths.items() for a in (f, p)]
    code, out, err = run(capsys, "plan", *UR5_POSE, *args)
    assert code == 0, err
    assert all(p.is_file() and p.stat().st_size > 0 for p in paths.values())
    assert sorted(p.name for p in (tmp_path / "x").iterdir()) == ["o.csv", "o.json", "o.npz"]


def test_ros2_outputs(tmp_path, capsys):
    y, j = tmp_path / "t.yaml", tmp_path / "t.ros2.json"
    code, out, err = run(capsys, "plan", *UR5_POSE, "--ros-yaml", y, "--ros-json", j,
                         "--dt", 0.01)
    assert code == 0, err
    assert y.read_text().startswith("header:") and "time_from_start" in y.read_text()
    import json

    doc = json.loads(j.read_text())
    assert len(doc["joint_names"]) == 6 and doc["points"][0]["time_from_start"] == {
        "sec": 0, "nanosec": 0}


def test_profile_type_is_said_in_words(capsys):
    """The summary's per-joint profile type says which limits are reached, in words: a
    4th-order joint whose only saturated limit is the snap reads "snap only", not "none"."""
    code, out, err = run(capsys, "plan", "--robot", "paper5dof", "--start-joints", 0, 0, 0, 0,
                         0, "--goal-joints", 0.001, 0, 0, 0, 1.5)
    assert code == 0, err
    assert "snap only" in out and " none" not in out
    assert "snap, jerk, acceleration and velocity" in out or "snap, jerk and" in out
    code, out, _ = run(capsys, "axis", 0, 1.5708, "--vmax", 2, "--amax", 7, "--jmax", 40,
                       "--smax", 400)
    assert "snap, jerk, acceleration and velocity" in out


def test_scene_options(tmp_path, capsys):
    """--scene/--clearance/--collisions: the check table has its collision line; under
    'report' a colliding plan exits 1, under 'avoid' a free candidate is planned."""
    scene = tmp_path / "cell.toml"
    scene.write_text('[[object]]\nname = "wall"\ntype = "box"\nsize = [0.05, 1.2, 1.2]\n'
                     'xyz = [1.5, 0.0, 0.6]\n')
    goal = ["--robot", "ur5", "--goal-joints", 1.5, -1.2, 1.4, -1.7, -1.5, 0.2]
    code, out, err = run(capsys, "plan", *goal, "--scene", scene, "--collisions", "report")
    line = out.split("collisions:")[1].splitlines()[0]
    assert code == 0 and "proven free" in line, (line, err)
    # the wall moved onto the arm at home: the start is in collision, named, exit 2
    scene.write_text(scene.read_text().replace("1.5, 0.0, 0.6", "0.42, 0.0, 0.6"))
    code, out, err = run(capsys, "plan", *goal, "--scene", scene)
    assert code == 2 and "wall" in one_error_line(err) and "start" in err
    code, out, err = run(capsys, "plan", *goal, "--collisions", "ignore")
    assert code == 0 and "not checked" in out
    code, _, err = run(capsys, "plan", *goal, "--scene", tmp_path / "missing.toml")
    assert code == 2 and "--scene" in one_error_line(err)
    code, _, err = run(capsys, "plan", *goal, "--clearance", -1)
    assert code == 2 and "--clearance" in one_error_line(err)


def test_motion_lin(tmp_path, capsys):
    """--motion lin plans the TCP on the line; the check table gives its distance from it
    (Pinocchio FK in the check, not the LIN path code); PTP-only options are refused."""
    out_csv = tmp_path / "lin.csv"
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--motion", "lin", "--goal", 0.4,
                         0.2, 0.3, "--rpy", 3.14159, 0, 0, "--tcp-velocity", 0.2, "--csv",
                         out_csv)
    assert code == 0, err
    assert "LIN, 4th order" in out and out_csv.is_file()
    dev_mm = float(out.split("max distance from the programmed path")[1].split("mm")[0])
    assert dev_mm < 1e-3  # 1e-6 m
    assert "peak speed" in out and "(limit 0.2)" in out
    code, _, err = run(capsys, "plan", "--robot", "ur5", "--motion", "lin", "--goal", 0.4, 0.2,
                       0.3, "--sync", "phase")
    assert code == 2 and "--sync" in one_error_line(err)
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--motion", "lin", "--goal", 0.4,
                         0.2, 0.3, "--rpy", 3.14159, 0, 0, "--collisions", "report")
    assert code == 0 and "self-collision proven free" in out, err
    code, _, err = run(capsys, "plan", "--robot", "ur5", "--goal", 0.4, 0.2, 0.3,
                       "--tcp-jerk", 5)
    assert code == 2 and "--tcp-jerk" in one_error_line(err)


def test_report_mode_exits_1_when_the_plan_collides(tmp_path, capsys):
    scene = tmp_path / "post.toml"
    scene.write_text('[[object]]\nname = "table"\ntype = "plane"\nnormal = [0.0, 0.0, 1.0]\n'
                     'offset = 0.0\n\n[[object]]\nname = "post"\ntype = "box"\n'
                     'size = [0.1, 0.1, 0.3]\nxyz = [0.45, 0.05, 0.15]\n')
    argv = ["plan", "--robot", "ur5", "--goal", 0.30, 0.35, 0.25, "--rpy", 3.141592653589793,
            0, 0, "--scene", scene, "--clearance", 0.01]
    start = ["--start-joints", *[f"{x:.12g}" for x in _ur5_start()]]
    code, out, err = run(capsys, *argv, *start, "--collisions", "report")
    assert code == 1, err
    assert "contact" in out.split("collisions:")[1].splitlines()[0]
    code, out, err = run(capsys, *argv, *start)  # avoid: a later candidate, proven free
    assert code == 0 and "proven free" in out.split("collisions:")[1].splitlines()[0], err


def _ur5_start():
    from scurve_ptp import load_robot, plan_ptp, pose

    r = load_robot("ur5")
    return plan_ptp(r, pose((0.40, -0.30, 0.40), rpy=(3.141592653589793, 0, 0)),
                    collisions="ignore").q_goal


# -- issue 22: the CLI's start pose, robot files, printed precision, numbers, snap ------------
def _json_q(path: pathlib.Path):
    import json

    import numpy as np

    doc = json.loads(path.read_text())
    return np.array(doc["q"], dtype=float)


def test_start_pose_with_rpy_is_solved_and_used(tmp_path, capsys):
    """--start X Y Z --start-rpy R P Y: the motion starts at that pose (Pinocchio FK of the
    first sample, on a fresh Data)."""
    import numpy as np
    import pinocchio as pin

    from scurve_ptp import load_robot

    out_json = tmp_path / "s.json"
    code, out, err = run(capsys, "plan", "--robot", "ur5", "--start", 0.4, -0.2, 0.3,
                         "--start-rpy", 3.14159, 0, 0, "--goal", 0.4, 0.2, 0.3,
                         "--collisions", "ignore", "--json", out_json)
    assert code == 0, err
    assert "start     pose xyz [0.4000, -0.2000, 0.3000] m, rpy" in out
    robot = load_robot("ur5")
    model = robot.model
    data = model.createData()
    q = _json_q(out_json)
    for qi, xyz in ((q[0], (0.4, -0.2, 0.3)), (q[-1], (0.4, 0.2, 0.3))):
        pin.framesForwardKinematics(model, data, qi)
        oM = data.oMf[model.getFrameId("tool0")]
        np.testing.assert_allclose(oM.translation, xyz, atol=1e-6)
        R = pin.rpy.rpyToMatrix(3.14159, 0.0, 0.0)  # the goal keeps the start orientation
        assert np.linalg.norm(pin.log3(R.T @ oM.rotation)) <= 1e-6


def test_start_rpy_needs_start(capsys):
    code, _, err = run(capsys, "plan", *UR5_POSE, "--start-rpy", 0, 0, 0)
    assert code == 2 and "--start-rpy/--start-quat need --start" in one_error_line(err)


def test_joint_limits_and_srdf_files_for_a_urdf_robot(tmp_path, capsys):
    """--joint-limits FILE (MoveIt YAML) gives a URDF its acceleration and jerk limits (no
    --acceleration/--jerk needed), --srdf FILE is read (its collision pairs, its home)."""
    from robots_fixtures import ERD_ROBOTS, UR5_URDF

    names = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
             "wrist_2_joint", "wrist_3_joint"]
    yaml_text = "joint_limits:\n" + "".join(
        f"  {n}:\n    has_acceleration_limits: true\n    max_acceleration: 2.5\n"
        f"    has_jerk_limits: true\n    max_jerk: 25.0\n" for n in names)
    limits = tmp_path / "joint_limits.yaml"
    limits.write_text(yaml_text)
    srdf = ERD_ROBOTS / "ur_description" / "srdf" / "ur5.srdf"
    out_csv = tmp_path / "p.csv"
    code, out, err = run(capsys, "plan", "--robot", UR5_URDF, "--ee-frame", "tool0",
                         "--joint-limits", limits, "--srdf", srdf, "--order", "3",
                         "--goal-joints", 0.5, -1.2, 1.0, -1.0, 0.5, 0.3,
                         "--collisions", "ignore", "--csv", out_csv, "--dt", "0.0005")
    assert code == 0, err
    import numpy as np

    head = out_csv.read_text().splitlines()[0].split(",")
    rows = np.loadtxt(out_csv, delimiter=",", skiprows=1)
    acc = rows[:, [k for k, h in enumerate(head) if h.startswith("a_")]]
    # the file's 2.5 rad/s^2 is the acceleration limit: held, and reached (time-optimal)
    assert np.max(np.abs(acc)) <= 2.5 * (1 + 1e-9)
    assert np.max(np.abs(acc)) >= 2.5 * 0.99
    # a bad file is named by its option
    code, _, err = run(capsys, "plan", "--robot", UR5_URDF, "--ee-frame", "tool0",
                       "--joint-limits", tmp_path / "missing.yaml", "--order", "3",
                       "--goal-joints", 0, -1, 1, 0, 0, 0)
    assert code == 2 and one_error_line(err).startswith("scurve-ptp: error: --joint-limits")


def test_printed_q_goal_has_six_decimals_and_says_the_files_are_exact(tmp_path, capsys):
    import numpy as np

    out_json = tmp_path / "g.json"
    code, out, err = run(capsys, "plan", *UR5_POSE, "--collisions", "ignore", "--json", out_json)
    assert code == 0, err
    line = next(x for x in out.splitlines() if "q_goal" in x)
    assert "the sample files are exact" in line
    printed = np.array([float(x) for x in line.split("[")[1].split("]")[0].split(",")])
    np.testing.assert_allclose(printed, _json_q(out_json)[-1], atol=5.01e-7)


@pytest.mark.parametrize("text", ["0.1_0", "1_000", "0x10", "1,5"])
def test_python_only_number_syntax_is_refused(text, capsys):
    code, _, err = run(capsys, "plan", "--robot", "ur5", "--goal-joints", text, -1, 1, 0, 0, 0)
    assert code == 2
    line = one_error_line(err)
    assert "invalid number" in line and repr(text) in line


@pytest.mark.parametrize("flag, text", [("--order", "0_3"), ("--order", "4.0"),
                                        ("--turns", "1_0")])
def test_python_only_integer_syntax_is_refused(flag, text, capsys):
    code, _, err = run(capsys, "plan", *UR5_POSE, flag, text)
    assert code == 2
    line = one_error_line(err)
    assert "invalid whole number" in line and repr(text) in line


def test_order_3_needs_no_snap_and_order_4_says_how_to_give_it(capsys):
    from robots_fixtures import UR5_URDF

    base = ["plan", "--robot", UR5_URDF, "--ee-frame", "tool0", "--acceleration", 3,
            "--jerk", 30, "--goal-joints", 0, -1, 1, 0, 0, 0, "--collisions", "ignore"]
    code, _, err = run(capsys, *base, "--order", "3")
    assert code == 0, err
    code, _, err = run(capsys, *base)
    line = one_error_line(err)
    assert code == 2 and line.startswith("scurve-ptp: error: --snap:") and "--order 3" in line


def test_huge_tcp_jerk_names_the_users_argument(capsys):
    code, _, err = run(capsys, "plan", *UR5_POSE, "--motion", "lin", "--tcp-jerk", "1e300",
                       "--collisions", "ignore")
    line = one_error_line(err)
    assert code == 2 and line.startswith("scurve-ptp: error: --tcp-jerk:"), line
    assert "smax" not in line


def test_motion_circ_via_and_center(tmp_path, capsys):
    """--motion circ: the arc through --via (and about --center with --normal) from a start
    pose; the summary names the arc, the check measures the distance from it."""
    for extra in (["--via", 0.5, 0.0, 0.3], ["--center", 0.4, 0.0, 0.3, "--normal", 0, 0, 1]):
        code, out, err = run(capsys, "plan", "--robot", "ur5", "--start", 0.4, -0.1, 0.3,
                             "--start-rpy", 3.14159, 0, 0, "--goal", 0.4, 0.1, 0.3,
                             "--motion", "circ", *extra, "--orientation", "fixed",
                             "--collisions", "ignore")
        assert code == 0, err
        assert "arc       centre [0.4000, 0.0000, 0.3000] m, radius 0.1 m" in out
        dev = float(out.split("max distance from the programmed path")[1].split("mm")[0])
        assert dev <= 1e-6
    code, _, err = run(capsys, "plan", *UR5_POSE, "--motion", "circ", "--collisions", "ignore")
    assert code == 2 and "--via" in one_error_line(err)
    code, _, err = run(capsys, "plan", *UR5_POSE, "--motion", "lin", "--via", 0.5, 0, 0.3)
    line = one_error_line(err)
    assert code == 2 and "--via does not apply to --motion lin" in line and "circ" in line


def test_html_named_as_another_format_is_refused_before_planning(capsys, tmp_path):
    """``--html x.png`` would write a page into a .png: refused up front (exit 2, naming
    --html), not after planning with the name of the temporary file the CLI writes through."""
    out = tmp_path / "x.png"
    code, stdout, err = run(capsys, "plan", *UR5_POSE, "--html", out)
    assert code == 2 and "--html" in one_error_line(err) and ".png" in err
    assert ".tmp" not in err and stdout == "" and list(tmp_path.iterdir()) == []
