"""export.py: the format registry, atomic writes, the ROS 2 JointTrajectory formats and the
JSON export's limits and check result.

The ROS 2 message layout (joint_names; points with positions, velocities, accelerations,
effort, time_from_start {sec, nanosec}) is trajectory_msgs/msg/JointTrajectory's; the values
are compared with the plan's own samples, and the YAML is read back with a YAML parser when
one is installed (else with a small reader of the flow lists written here).
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pytest

from scurve_ptp import InvalidInputError, plan_ptp
from scurve_ptp.export import FORMATS, format_of, write


def test_registry_picks_the_longest_ending():
    assert format_of(pathlib.Path("a/traj.ros2.json")) == ".ros2.json"
    assert format_of(pathlib.Path("traj.JSON")) == ".json"
    assert format_of(pathlib.Path("traj.yaml")) == ".yaml"
    assert format_of(pathlib.Path("traj.txt")) is None
    assert set(FORMATS) >= {".csv", ".json", ".npz", ".yaml", ".ros2.json"}


def test_unknown_suffix_is_typed(plan, tmp_path):
    with pytest.raises(InvalidInputError, match="ending in"):
        write(plan, tmp_path / "x.txt", dt=0.01)
    assert list(tmp_path.iterdir()) == []


def test_ros2_json_is_the_dense_plan(plan, tmp_path):
    path = write(plan, tmp_path / "t.ros2.json", dt=0.01)
    doc = json.loads(path.read_text())
    t, q, v, a = plan.sample(0.01)[:4]
    assert doc["joint_names"] == list(plan.robot.joint_names)
    pts = doc["points"]
    assert len(pts) == t.size
    tfs = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"]
                    for p in pts])
    np.testing.assert_allclose(tfs, t, atol=1e-9)
    assert all(0 <= p["time_from_start"]["nanosec"] < 10**9 for p in pts)
    np.testing.assert_allclose([p["positions"] for p in pts], q, rtol=0, atol=1e-15)
    np.testing.assert_allclose([p["velocities"] for p in pts], v, rtol=0, atol=1e-15)
    np.testing.assert_allclose([p["accelerations"] for p in pts], a, rtol=0, atol=1e-15)
    assert pts[-1]["positions"] == pytest.approx(list(plan.q_goal), abs=1e-12)


def _read_flow_yaml(text: str) -> dict:
    try:
        import yaml
    except ImportError:
        yaml = None
    if yaml is not None:
        return yaml.safe_load(text)
    doc: dict = {"points": []}
    for line in text.splitlines():
        key, _, value = line.strip().lstrip("- ").partition(": ")
        if key in ("positions", "velocities", "accelerations"):
            if key == "positions":
                doc["points"].append({})
            doc["points"][-1][key] = json.loads(value)
        elif key == "joint_names":
            doc[key] = json.loads(value)
    return doc


def test_ros2_yaml_reads_back(plan, tmp_path):
    path = write(plan, tmp_path / "t.yaml", dt=0.05)
    doc = _read_flow_yaml(path.read_text())
    t, q = plan.sample(0.05)[:2]
    assert doc["joint_names"] == list(plan.robot.joint_names)
    assert len(doc["points"]) == t.size
    np.testing.assert_allclose([p["positions"] for p in doc["points"]], q, atol=1e-15)


def test_ros2_positions_of_a_continuous_joint_are_angles(tmp_path):
    """A continuous joint (nq 2, nv 1) is one angle per point, unwrapped from the start."""
    from robots_fixtures import kinova  # example-robot-data's Jaco: nq 9, nv 6

    robot = kinova()
    step = np.array([0.5, 0.3, -0.4, 2.5, -2.0, 1.0])
    q_goal = robot.integrate(robot.home, step)[0]
    p = plan_ptp(robot, robot.clip(q_goal))
    doc = json.loads(write(p, tmp_path / "c.ros2.json", dt=0.01).read_text())
    pos = np.array([pt["positions"] for pt in doc["points"]])
    assert pos.shape == (len(doc["points"]), robot.nv)
    np.testing.assert_allclose(pos[-1] - pos[0], p.delta, atol=1e-9)
    assert np.max(np.abs(np.diff(pos, axis=0))) < 0.1  # unwrapped: no 2π jumps


def test_json_export_carries_limits_and_check(plan, tmp_path):
    doc = json.loads(write(plan, tmp_path / "t.json", dt=0.01).read_text())
    assert doc["limits"]["v"] == pytest.approx(list(plan.limits.v))
    assert doc["check"]["ok"] is plan.check.ok and doc["check"]["problems"] == []
    assert doc["check"]["final_position_error"] == pytest.approx(
        plan.check.final_position_error)


def test_write_is_atomic(plan, tmp_path, monkeypatch):
    """A writer that fails half-way leaves neither the file nor a temporary one."""
    import scurve_ptp.export as export

    def broken(plan, samples, fh):
        fh.write(b"partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setitem(export.FORMATS, ".csv", broken)
    with pytest.raises(OSError):
        write(plan, tmp_path / "x.csv", dt=0.01)
    assert list(tmp_path.iterdir()) == []


def test_write_to_a_device_is_direct(plan):
    """/dev/null is written, not replaced by a rename."""
    out = write(plan, "/dev/null", dt=0.1, fmt=".csv")
    assert pathlib.Path(out).is_char_device()
    assert math.isfinite(plan.duration)


def test_written_files_get_the_usual_permissions(plan, tmp_path):
    """Not the temporary file's 0o600: 0o666 less the umask, like any file a tool writes."""
    import os

    old = os.umask(0o022)
    try:
        path = write(plan, tmp_path / "p.csv", dt=0.1)
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644


def test_write_creates_missing_folders(plan, tmp_path, monkeypatch):
    """Like plot_profiles and save_html: missing folders are made (was a bare
    FileNotFoundError naming the temporary file)."""
    monkeypatch.chdir(tmp_path)
    out = write(plan, "nodir/x.yaml", dt=0.1)
    assert out == pathlib.Path("nodir/x.yaml") and out.is_file()
    assert out.read_text().startswith("header:")
    deep = write(plan, tmp_path / "a" / "b" / "t.csv", dt=0.1)
    assert deep.is_file()


def test_failed_write_removes_the_folders_it_made(plan, tmp_path, monkeypatch):
    import scurve_ptp.export as export

    def broken(plan, samples, fh):
        raise OSError(28, "No space left on device")

    monkeypatch.setitem(export.FORMATS, ".csv", broken)
    with pytest.raises(OSError, match=r"new[/\\]x\.csv"):
        write(plan, tmp_path / "new" / "x.csv", dt=0.1)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("path, match", [
    (5, "a file path"), (None, "a file path"), (b"x.csv", "a file path"),
    ("", "empty"), (".", "folder"),
])
def test_a_bad_path_is_a_typed_error_naming_path(plan, tmp_path, monkeypatch, path, match):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidInputError, match=match) as exc:
        write(plan, path, dt=0.1, fmt=".csv")
    assert exc.value.argument == "path"
    (tmp_path / "f").write_text("")
    with pytest.raises(InvalidInputError, match="is a file") as exc:
        write(plan, tmp_path / "f" / "x.csv", dt=0.1)
    assert exc.value.argument == "path"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]


@pytest.mark.parametrize("fmt", [".txt", "txt", "", 5, ["csv"], True])
def test_a_bad_fmt_is_named_as_fmt(plan, tmp_path, fmt):
    with pytest.raises(InvalidInputError, match="ros2.json") as exc:
        write(plan, tmp_path / "x.csv", dt=0.1, fmt=fmt)
    assert exc.value.argument == "fmt"
    assert list(tmp_path.iterdir()) == []


def test_fmt_is_case_insensitive_and_wins_over_the_suffix(plan, tmp_path):
    out = write(plan, tmp_path / "x.data", dt=0.1, fmt=".JSON")
    assert json.loads(out.read_text())["robot"] == "ur5"
    out = write(plan, tmp_path / "y.data", dt=0.1, fmt="ros2.json")  # the dot is optional
    assert "points" in json.loads(out.read_text())


def test_write_is_importable_from_the_package():
    import scurve_ptp

    assert scurve_ptp.write is write and "write" in scurve_ptp.__all__


def test_json_of_a_plan_without_a_snap_limit(tmp_path):
    """A URDF robot loaded without a snap limit has ``snap = inf``: a 3rd-order plan's JSON
    writes that limit and the (nv, 4) peak fractions' snap column as null, at every depth
    (was: an internal error from ``allow_nan=False`` on the nested arrays)."""
    from robots_fixtures import UR5_URDF

    from scurve_ptp import load_robot

    robot = load_robot(UR5_URDF, ee_frame="tool0", acceleration=5.0, jerk=50.0)
    assert np.all(np.isinf(robot.snap))
    plan = plan_ptp(robot, robot.home + 0.3, robot.home, order=3)
    doc = json.loads(write(plan, tmp_path / "t.json", dt=0.01).read_text())
    assert doc["limits"]["s"] == [None] * robot.nv
    frac = doc["check"]["peak_fraction"]
    assert len(frac) == robot.nv and all(row[3] is None for row in frac)
    assert frac[0][0] == pytest.approx(plan.check.peak_fraction[0][0])
