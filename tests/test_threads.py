"""Concurrent calls on one Robot (issue 8): fk and plan_ptp from several threads give what
they give one after the other.

The interpreter's switch interval is lowered to 10 µs during each test so that threads
interleave inside every call (restored afterwards).
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest
from robots_fixtures import bundled

from scurve_ptp import plan_ptp


@pytest.fixture
def fast_switching() -> Iterator[None]:
    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    try:
        yield
    finally:
        sys.setswitchinterval(old)


def _run_threads(n: int, work: Callable[[int], Any]) -> list[Any]:
    """``work(k)`` for k < n, each in its own thread, started together; the results."""
    out: list[Any] = [None] * n
    errors: list[BaseException] = []
    barrier = threading.Barrier(n)

    def run(k: int) -> None:
        try:
            barrier.wait()
            out[k] = work(k)
        except BaseException as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    return out


def test_fk_from_two_threads_equals_sequential(fast_switching):
    robot = bundled("ur5")
    rng = np.random.default_rng(0)
    qs = [robot.random_configuration(rng) for _ in range(2)]
    expected = [robot.fk(q).homogeneous for q in qs]
    n_calls = 10_000  # per thread: 20 000 in all

    def work(k: int) -> list[Any]:
        fk, q = robot.fk, qs[k]
        return [fk(q) for _ in range(n_calls)]  # a tight loop: threads switch inside fk

    results = _run_threads(2, work)
    for k in range(2):
        bad = sum(not np.array_equal(M.homogeneous, expected[k]) for M in results[k])
        assert bad == 0, f"thread {k}: {bad} of {n_calls} poses are the other thread's"


def test_public_calls_leave_robot_data_alone():
    """fk, IK and plan_ptp compute in a per-thread pin.Data, never in ``robot.data`` (which
    every thread would share); each thread has its own."""
    robot = bundled("ur5")
    snapshot = [M.homogeneous.copy() for M in robot.data.oMi]
    rng = np.random.default_rng(2)
    robot.fk(robot.random_configuration(rng))
    plan_ptp(robot, robot.fk(robot.random_configuration(rng)), collisions="report")
    assert all(np.array_equal(M.homogeneous, s) for M, s in zip(robot.data.oMi, snapshot,
                                                                 strict=True))
    mine = robot.thread_data()
    assert robot.thread_data() is mine and mine is not robot.data
    other = _run_threads(1, lambda _: robot.thread_data())[0]
    assert other is not mine


def test_plan_ptp_from_eight_threads_equals_sequential(fast_switching):
    """Pose starts and pose goals, the default IK budget (a count of restarts, not a time):
    8 threads on a shared machine run each solve several times slower than alone, and the
    plans are still the sequential ones (with the former 50 ms budget, 1 of 240 such calls
    raised an IKError under load)."""
    robot = bundled("ur5")
    rng = np.random.default_rng(1)
    poses = [robot.fk(robot.random_configuration(rng)) for _ in range(96)]
    moves = list(zip(poses[0::2], poses[1::2], strict=True))
    # collisions="ignore": a random pose may self-collide; the plans are compared, not refused
    kw = dict(collisions="ignore")
    sequential = [plan_ptp(robot, g, start=s, **kw) for s, g in moves]
    n = 8

    def work(k: int) -> list[Any]:
        return [plan_ptp(robot, g, start=s, **kw) for s, g in moves[k::n]]

    per_thread = _run_threads(n, work)
    for k in range(n):
        for plan, ref in zip(per_thread[k], sequential[k::n], strict=True):
            assert plan.duration == ref.duration
            np.testing.assert_array_equal(plan.q_start, ref.q_start)
            np.testing.assert_array_equal(plan.q_goal, ref.q_goal)
            assert [c.duration for c in plan.candidates] == \
                [c.duration for c in ref.candidates]


def test_plans_do_not_depend_on_the_clock(monkeypatch):
    """The load the threads test may or may not produce, made certain: a clock that runs
    1 s per reading (every IK iteration "takes" a second). Default plans from pose starts to
    pose goals are unchanged; with a time budget the same call fails, as it would on a
    machine that slow."""
    import scurve_ptp.robot.ik as ik_mod
    from scurve_ptp import IKError

    class SlowClock:
        now = 0.0

        def perf_counter(self) -> float:
            self.now += 1.0
            return self.now

    robot = bundled("ur5")
    rng = np.random.default_rng(4)
    moves = [(robot.fk(robot.random_configuration(rng)), robot.fk(robot.random_configuration(rng)))
             for _ in range(6)]
    ref = [plan_ptp(robot, g, start=s, collisions="ignore", candidates=4) for s, g in moves]
    monkeypatch.setattr(ik_mod, "time", SlowClock())
    for (s, g), r in zip(moves, ref, strict=True):
        p = plan_ptp(robot, g, start=s, collisions="ignore", candidates=4)
        np.testing.assert_array_equal(p.q_start, r.q_start)
        np.testing.assert_array_equal(p.q_goal, r.q_goal)
        assert [c.duration for c in p.candidates] == [c.duration for c in r.candidates]
    s, g = moves[0]
    with pytest.raises(IKError, match="start pose: .*budget max_time"):
        plan_ptp(robot, g, start=s, ik_max_time=0.05)
