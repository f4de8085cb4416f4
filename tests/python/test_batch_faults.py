"""globe batch under faults: a worker process killed mid-run, the driver killed and restarted,
and the same batch through an existing scheduler with the inputs shipped in the tasks. Each run's
final outputs must equal the clean run's (test_batch.subset_run) file for file, with one
results line per mesh: none lost, none duplicated.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import psutil
import pytest

import test_batch as tb

subset_run = tb.subset_run  # the session fixture, shared with test_batch.py
pytestmark = tb.needs_module


def start_driver(inputs, out) -> subprocess.Popen:
    return subprocess.Popen(tb.batch_cmd(inputs, "-o", out, *tb.FAST, "--workers", "2",
                                         "--json", "--quiet"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def worker_processes(driver: subprocess.Popen) -> list[psutil.Process]:
    """The LocalCluster's worker processes (multiprocessing children of the driver)."""
    out = []
    for c in psutil.Process(driver.pid).children(recursive=True):
        try:
            cmd = " ".join(c.cmdline())
        except psutil.Error:
            continue
        if "spawn_main" in cmd:
            out.append(c)
    return out


def journal_names(out) -> list[str]:
    try:
        text = (out / "results.jsonl").read_text()
    except FileNotFoundError:
        return []
    names = []
    for line in text.splitlines():
        try:
            names.append(json.loads(line)["name"])
        except (json.JSONDecodeError, KeyError):
            pass  # a line being written
    return names


def wait_for(cond, timeout, what):
    t = time.monotonic()
    while time.monotonic() - t < timeout:
        v = cond()
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def finish(driver: subprocess.Popen, timeout=600) -> dict:
    stdout, stderr = driver.communicate(timeout=timeout)
    assert driver.returncode == 0, stderr[-4000:]
    return json.loads(stdout)


def check_against_clean(out, clean):
    lines = tb.results_lines(out)
    names = [r["name"] for r in lines]
    assert sorted(names) == sorted(set(names)) and len(names) == len(tb.SUBSET)
    tb.check_results(out, clean["inputs"], tb.SUBSET, clean["models"])
    tb.assert_same_outputs(out, clean["out"])


def test_killed_worker_reruns_its_mesh_elsewhere(subset_run, tmp_path):
    out = tmp_path / "out"
    total = len(tb.SUBSET)
    driver = start_driver(subset_run["inputs"], out)
    try:
        # Once the first mesh is committed, more meshes are queued than workers run, so each
        # worker holds a task: kill one of them.
        wait_for(lambda: len(journal_names(out)) >= 1, 300, "the first finished mesh")
        assert len(journal_names(out)) <= total - 3, "too late to kill a busy worker"
        victims = wait_for(lambda: worker_processes(driver), 30, "the worker processes")
        victim = victims[0]
        victim.send_signal(signal.SIGKILL)
        killed_at = time.time()
        victim.wait(10)
        j = finish(driver)
    finally:
        if driver.poll() is None:
            driver.kill()
    assert j["summary"]["computed"] == total and j["summary"]["failed"] == 0
    # Nothing is credited to the killed worker but what it finished before its death.
    for r in j["results"]:
        if r.get("worker", "").endswith(f":{victim.pid}"):
            assert r["ended"] <= killed_at, r["name"]
    check_against_clean(out, subset_run)


def test_killed_driver_loses_only_meshes_in_flight(subset_run, tmp_path):
    out = tmp_path / "out"
    total = len(tb.SUBSET)
    driver = start_driver(subset_run["inputs"], out)
    try:
        wait_for(lambda: len(journal_names(out)) >= 2, 300, "two finished meshes")
        workers = worker_processes(driver)
        driver.send_signal(signal.SIGKILL)
        driver.wait(10)
    finally:
        if driver.poll() is None:
            driver.kill()
    done_before = set(journal_names(out))
    assert 2 <= len(done_before) < total, "the kill came too late to test anything"
    # The worker processes do not outlive their driver (no orphan keeps computing).
    gone, alive = psutil.wait_procs(workers, timeout=30)
    assert not alive, [p.pid for p in alive]
    again = start_driver(subset_run["inputs"], out)
    try:
        j = finish(again)
    finally:
        if again.poll() is None:
            again.kill()
    cached = {r["name"] for r in j["results"] if r["cached"]}
    assert done_before <= cached
    assert j["summary"]["computed"] + j["summary"]["cached"] == total
    check_against_clean(out, subset_run)


def test_existing_scheduler_with_shipped_inputs(subset_run, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                  dashboard_address=None, silence_logs=50,
                                  local_directory=str(tmp_path / "dask")) as cluster:
        out = tmp_path / "out"
        p, j = tb.run_batch(subset_run["inputs"], "-o", out, *tb.FAST, "--ship",
                            "--scheduler", cluster.scheduler_address)
        assert p.returncode == 0, p.stderr
        assert j["summary"]["workers"] == 1 and j["summary"]["threads"] == 2
        assert j["summary"]["computed"] == len(tb.SUBSET)
        p2 = subprocess.run(tb.batch_cmd(subset_run["inputs"], "-o", out, "--scheduler",
                                         cluster.scheduler_address, "--workers", "3"),
                            capture_output=True, text=True)
        assert p2.returncode == 1 and "configure a local cluster" in p2.stderr
    check_against_clean(out, subset_run)
