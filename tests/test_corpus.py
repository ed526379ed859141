"""The core's behaviour corpus (``tools/core_corpus.py``, ``tests/data/core_corpus.json.gz``).

Every recorded case — rest to rest of both orders, state to state with brakes, given
durations, blocked intervals, time and phase synchronisation — is planned again and compared
with what was recorded: durations, phases, peaks and knots to 1e-15 relative (of each array's
largest magnitude), names and error messages exactly. It holds a re-cut of the core to the
behaviour it had; a change on purpose is re-recorded (and named in its commit).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
import core_corpus  # noqa: E402

_REF = core_corpus.load()


def test_corpus_covers_what_it_claims():
    kinds = {r["type"] for r in _REF["results"]}
    assert {"AxisProfile", "StateProfile", "JointTrajectory", "StateTrajectory", "Block",
            "BatchPlan", "error"} <= kinds
    res = _REF["results"]
    assert any(r["type"] == "StateProfile" and r["n_brake"] > 0 and r["order"] == o
               for r in res for o in (3, 4))
    assert sum(1 for r in res if r["type"] == "Block" and r["blocked"]) >= 10
    assert {"time", "phase", "none"} <= {r["sync"] for r in res if "sync" in r}
    assert any("duration" in c["kw"] for c in _REF["cases"])


def test_differences_sees_a_change():
    r = next(r for r in _REF["results"] if r["type"] == "StateProfile")
    moved = {**r, "t": [*r["t"][:-1], r["t"][-1] * (1 + 4e-15)]}
    assert core_corpus.differences(r, moved)
    assert not core_corpus.differences(r, dict(r))


@pytest.mark.parametrize("i", range(0, len(_REF["cases"]), 16))
def test_corpus_is_equal(i):
    for k in range(i, min(i + 16, len(_REF["cases"]))):
        case = _REF["cases"][k]
        diff = core_corpus.differences(_REF["results"][k], core_corpus.run(case))
        assert not diff, f"case {k} {case}: {diff[:3]}"
