"""The progress callable, cancellation, exceptions raised inside it, and the GIL released while
the library works."""

import threading
import time

import numpy as np
import pytest

import globe
from conftest import icosphere


@pytest.fixture(scope="module")
def sphere():
    return icosphere(4)  # 2562 vertices: long enough to report progress several times


def test_progress_reports_stages_and_fractions(sphere):
    calls = []
    globe.parametrize(sphere, progress=lambda stage, f: calls.append((stage, f)))
    assert calls, "progress was never called"
    assert all(isinstance(s, str) and 0.0 <= f <= 1.0 for s, f in calls)
    stages = [s for s, _ in calls]
    assert "param" in stages
    assert (stages[-1], calls[-1][1]) == ("param", 1.0)


def test_returning_false_cancels(sphere):
    seen = []

    def stop(stage, fraction):
        seen.append(stage)
        return False

    with pytest.raises(globe.Cancelled, match="cancelled"):
        globe.parametrize(sphere, progress=stop)
    assert len(seen) == 1
    assert issubclass(globe.Cancelled, RuntimeError)


def test_returning_none_continues(sphere):
    p = globe.parametrize(sphere, progress=lambda s, f: None, effort=0)
    assert p.flipped_triangles == 0


def test_exception_in_the_callable_propagates(sphere):
    class Stop(Exception):
        pass

    def boom(stage, fraction):
        raise Stop("from the callback")

    with pytest.raises(Stop, match="from the callback"):
        globe.remesh(sphere, n=8, progress=boom)


def test_the_gil_is_released_during_work(sphere):
    ticks = 0
    done = threading.Event()

    def ticker():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    start = time.perf_counter()
    try:
        globe.parametrize(sphere)
    finally:
        done.set()
        t.join()
    elapsed = time.perf_counter() - start
    # A held GIL would leave the ticker at a handful of ticks (the interpreter's switch interval
    # is 5 ms only between bytecodes); released, it ticks about once per millisecond.
    assert ticks > 0.2 * elapsed / 0.001


def test_concurrent_jobs_in_threads_give_identical_results(sphere):
    results = [None, None]

    def job(k):
        results[k] = globe.parametrize(sphere, effort=0, threads=1).sphere_points

    threads = [threading.Thread(target=job, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_array_equal(results[0], results[1])
