"""Program files (motion/program.py): TOML steps read into plan_sequence's arguments."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
from robots_fixtures import bundled

from scurve_ptp import InvalidInputError, Scene, lin, plan_sequence, pose, ptp
from scurve_ptp.motion.program import load_program, program_from_dict

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "pick_and_place.toml"
DOWN = [math.pi, 0.0, 0.0]


def test_example_program_reads_as_written():
    prog = load_program(EXAMPLE)
    assert prog.robot == "panda"
    assert [s.kind for s in prog.steps] == ["ptp", "lin", "lin", "ptp", "lin", "lin", "ptp"]
    assert [s.blend for s in prog.steps] == [0.06, 0.0, 0.08, 0.08, 0.0, 0.08, 0.0]
    assert prog.options["order"] == 4 and prog.options["collisions"] == "avoid"
    assert isinstance(prog.options["scene"], Scene)
    assert set(prog.options["scene"].names) == {"table", "divider"}
    lin_opts = prog.steps[1].options
    assert lin_opts == {"tcp_velocity": 0.6, "tcp_acceleration": 4.0, "tcp_jerk": 40.0}
    goal = prog.steps[0].goal
    np.testing.assert_allclose(goal.translation, [0.45, -0.25, 0.32])
    np.testing.assert_allclose(goal.rotation, pose((0, 0, 0), rpy=DOWN).rotation, atol=1e-15)
    np.testing.assert_allclose(prog.steps[-1].goal, bundled("panda").home, atol=1e-15)


def test_file_program_plans_as_the_python_program():
    doc = {"order": 3, "collisions": "ignore",
           "defaults": {"lin": {"tcp_velocity": 0.5, "tcp_acceleration": 2.0,
                                "tcp_jerk": 20.0}},
           "step": [{"kind": "lin", "xyz": [0.4, 0.1, 0.3], "rpy": DOWN, "blend": 0.03},
                    {"kind": "ptp", "xyz": [0.4, -0.1, 0.3], "quat": [1.0, 0.0, 0.0, 0.0]}]}
    prog = program_from_dict(doc)
    robot = bundled("ur5")
    start = pose((0.4, 0.1, 0.45), rpy=DOWN)
    from_file = plan_sequence(robot, prog.steps, start, **prog.options)
    tcp = doc["defaults"]["lin"]
    by_hand = plan_sequence(robot, [lin(pose((0.4, 0.1, 0.3), rpy=DOWN), blend=0.03, **tcp),
                                    ptp(pose((0.4, -0.1, 0.3), rpy=DOWN))], start, order=3,
                            collisions="ignore")
    assert from_file.duration == pytest.approx(by_hand.duration, rel=1e-12)
    assert from_file.steps[0].blend_used == 0.03


@pytest.mark.parametrize("doc,argument", [
    ({"step": []}, "step"),
    ({"robots": "ur5", "step": [{"kind": "ptp", "joints": [0.0] * 6}]}, "program"),
    ({"step": [{"kind": "move", "joints": [0.0] * 6}]}, "step[0].kind"),
    ({"step": [{"kind": "ptp"}]}, "step[0] (ptp)"),
    ({"step": [{"kind": "ptp", "joints": [0.0] * 6, "xyz": [0, 0, 0]}]}, "step[0] (ptp)"),
    ({"step": [{"kind": "ptp", "xyz": [0.1, 0.2], "rpy": DOWN}]}, "step[0] (ptp).xyz"),
    ({"step": [{"kind": "lin", "joints": [0.0] * 6, "blend": -1.0}]}, "step[0] (lin).blend"),
    ({"step": [{"kind": "lin", "joints": [0.0] * 6, "order": 3}]}, "step[0] (lin).order"),
    ({"step": [{"kind": "lin", "joints": [0.0] * 6}]}, "step[0] (lin).tcp_velocity"),
    ({"step": [{"kind": "ptp", "joints": [0.0] * 6, "speed": 1}]}, "step[0] (ptp).speed"),
    ({"defaults": {"move": {}}, "step": [{"kind": "ptp", "joints": [0.0] * 6}]}, "defaults"),
    ({"scene": 3, "step": [{"kind": "ptp", "joints": [0.0] * 6}]}, "scene"),
    ({"start": [0.0] * 6, "step": [{"kind": "ptp", "joints": [0.0] * 6}]}, "start"),
    # review item 3: crashes (ValueError, TypeError) and silent misreads of program entries
    ({"start": {"joints": [0.0] * 6, "v": [0.0] * 6}, "step": [{"kind": "ptp",
                                                              "joints": [0.0] * 6}]}, "start.v"),
    ({"step": [{"kind": "ptp", "xyz": ["0.4", 0.1, 0.3], "rpy": DOWN}]}, "step[0] (ptp).xyz"),
    ({"step": [{"kind": "ptp", "xyz": [0.4, 0.1, 0.3], "rpy": [True, 0, 0]}]},
     "step[0] (ptp).rpy"),
    ({"step": [{"kind": "ptp", "joints": [0.0] * 5 + ["0"]}]}, "step[0] (ptp).joints"),
    ({"defaults": {"lin": {"bogus": 1}}, "step": [{"kind": "lin", "joints": [0.0] * 6,
                                                    "tcp_velocity": 1, "tcp_acceleration": 1,
                                                    "tcp_jerk": 1}]}, "defaults.lin.bogus"),
    ({"defaults": {"circ": {"via": ["0.5", "0", "0.3"]}},
      "step": [{"kind": "circ", "joints": [0.0] * 6}]}, "defaults.circ.via"),
] + [({"step": [{"kind": "ptp", "joints": [0.0] * 6},
                {"kind": "circ", "joints": [0.0] * 6, "tcp_velocity": 1, "tcp_acceleration": 1,
                 "tcp_jerk": 1, key: value}]}, f"step[1] (circ).{key}")
     for key, value in [("via", ["a", 0, 0.3]), ("via", [[0.5], [0, 0.3]]),
                        ("center", [{"a": 1}, 0, 0.3]), ("via", ["0.5", "0", "0.3"]),
                        ("via", [True, False, 0.3]), ("via", "x"), ("center", [0.4, 0.0])]])
def test_bad_programs_name_the_entry(doc, argument):
    with pytest.raises(InvalidInputError) as exc:
        program_from_dict(doc)
    assert exc.value.argument == argument, str(exc.value)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(InvalidInputError, match="an existing TOML file"):
        load_program(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[[step]\nkind = 'ptp'\n")
    with pytest.raises(InvalidInputError, match="a valid TOML file"):
        load_program(bad)
    latin = tmp_path / "latin.toml"
    latin.write_bytes(b'robot = "\xe9"\n')
    with pytest.raises(InvalidInputError, match="UTF-8") as exc:
        load_program(latin)
    assert exc.value.argument == "program"
    for path in (b"ok.toml", 5, None):
        with pytest.raises(InvalidInputError) as exc:
            load_program(path)
        assert exc.value.argument == "path"


# ------------------------------------------------------------------------------------------
# scurve-ptp run
# ------------------------------------------------------------------------------------------
def test_cli_run_plans_the_program_file(tmp_path, capsys):
    from scurve_ptp.cli import main

    csv = tmp_path / "out" / "cycle.csv"
    code = main(["run", str(EXAMPLE), "--order", "3", "--collisions", "ignore", "--csv",
                 str(csv)])
    out = capsys.readouterr().out
    assert code == 0, out
    prog = load_program(EXAMPLE)
    robot = bundled("panda")
    plan = plan_sequence(robot, prog.steps, prog.start,
                         **{**prog.options, "order": 3, "collisions": "ignore"})
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert rows[-1, 0] == pytest.approx(plan.duration, rel=1e-12)
    assert f"cycle     {plan.duration:.6f} s" in out
    assert "saving" in out and "stop" in out


def test_cli_run_start_and_robot_options(tmp_path, capsys):
    from scurve_ptp.cli import main

    prog = tmp_path / "p.toml"
    prog.write_text('order = 3\ncollisions = "ignore"\n[[step]]\nkind = "ptp"\n'
                    "joints = [0.3, -1.2, 1.4, -1.6, -1.2, 0.5]\n")
    assert main(["run", str(prog)]) == 2
    assert "--robot" in capsys.readouterr().err
    q0 = [0.2, -1.1, 1.3, -1.5, -1.1, 0.4]
    assert main(["run", str(prog), "--robot", "ur5", "--start-joints", *map(str, q0)]) == 0
    out = capsys.readouterr().out
    robot = bundled("ur5")
    plan = plan_sequence(robot, [ptp([0.3, -1.2, 1.4, -1.6, -1.2, 0.5])], np.array(q0),
                         order=3, collisions="ignore")
    assert f"cycle     {plan.duration:.6f} s" in out
    assert main(["run", str(tmp_path / "missing.toml"), "--robot", "ur5"]) == 2
    assert "an existing TOML file" in capsys.readouterr().err
