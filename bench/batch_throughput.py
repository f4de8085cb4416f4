"""Throughput of `globe batch`: the same meshes sequentially in one process (the batch's own job
function, no Dask), then on a local Dask cluster of 1 and of 2 workers. Prints one JSON object
and a Markdown table (meshes per minute, scaling efficiency, Dask's overhead per mesh).

    PYTHONPATH=build/python nice /usr/bin/python3 bench/batch_throughput.py \
        /work/shared/models --scratch /tmp/batch-bench -n 32 --effort 0 --samples 100000

The 1-worker cluster runs one mesh at a time with every core for it, as the sequential run does,
so their difference is what Dask adds: scheduling, pickling the task and its record, the
driver's commit and journal fsync, plus the cluster's start. The 2-worker cluster runs two
meshes at once with one core each.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import time
from pathlib import Path

from globe import batch, batch_job, batch_manifest, batch_store


def sequential(source: Path, out: Path, options: dict, threads: int) -> dict:
    rows = [r for r in batch_manifest.read_inputs(source, out, options) if r.error is None]
    store = batch_store.OutputStore(out)
    store.open()
    t0 = time.perf_counter()
    job_seconds = 0.0
    counts: dict[str, int] = {}
    for r in rows:
        rec = batch_job.run_mesh({"name": r.name, "path": r.path, "options": r.options,
                                  "threads": threads, "temp_root": str(store.tmp)})
        job_seconds += rec["seconds"]
        counts[rec["status"]] = counts.get(rec["status"], 0) + 1
        temp = rec.pop("temp_dir", None)
        if rec["status"] == "ok":
            store.commit(r.name, Path(temp), rec)
        elif temp:
            shutil.rmtree(temp, ignore_errors=True)
    wall = time.perf_counter() - t0
    store.close()
    return {"meshes": len(rows), "seconds": wall, "job_seconds": job_seconds, "counts": counts,
            "meshes_per_minute": 60 * len(rows) / wall}


def dask_run(source: Path, out: Path, options: dict, workers: int) -> dict:
    cfg = batch.BatchConfig(source=source, out=out, options=options, workers=workers,
                            threads_per_worker=1, force=True, quiet=True)
    r = batch.run_batch(cfg)
    s = r.summary()
    s["meshes_per_minute_tasks"] = 60 * r.ran / r.seconds_tasks if r.seconds_tasks else None
    return s


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("models")
    p.add_argument("--scratch", required=True)
    p.add_argument("-n", default="32")
    p.add_argument("--effort", default="0")
    p.add_argument("--samples", default="100000")
    a = p.parse_args()
    source, scratch = Path(a.models), Path(a.scratch)
    shutil.rmtree(scratch, ignore_errors=True)
    options = batch_manifest.check_options({"n": a.n, "effort": a.effort,
                                            "samples": a.samples}, "bench")
    cores = batch.machine_cores()
    res = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "cores": cores,
           "load_before": os.getloadavg(), "options": options}
    res["sequential"] = sequential(source, scratch / "seq", options, threads=cores)
    res["dask_1"] = dask_run(source, scratch / "w1", options, 1)
    res["dask_2"] = dask_run(source, scratch / "w2", options, 2)
    res["load_after"] = os.getloadavg()
    seq, d1, d2 = res["sequential"], res["dask_1"], res["dask_2"]
    n = seq["meshes"]
    res["dask_overhead_per_mesh_s"] = (d1["seconds_tasks"] - seq["seconds"]) / n
    res["cluster_start_s"] = d1["seconds_cluster"]
    res["scaling_efficiency"] = d2["meshes_per_minute_tasks"] / (2 * d1["meshes_per_minute_tasks"])
    print(json.dumps(res, indent=1))
    print()
    print("| run | meshes | wall s | tasks s | Σ job s | meshes/min (tasks) | meshes/min (wall) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| sequential, one process, {cores} threads per mesh | {n} | {seq['seconds']:.1f} | "
          f"{seq['seconds']:.1f} | {seq['job_seconds']:.1f} | {seq['meshes_per_minute']:.1f} | "
          f"{seq['meshes_per_minute']:.1f} |")
    for k, label in (("dask_1", "Dask, 1 worker x 1 thread"), ("dask_2", "Dask, 2 workers x 1")):
        d = res[k]
        print(f"| {label} | {d['computed']} | {d['seconds']:.1f} | {d['seconds_tasks']:.1f} | "
              f"{d['job_seconds']:.1f} | {d['meshes_per_minute_tasks']:.1f} | "
              f"{d['meshes_per_minute']:.1f} |")
    print(f"\nscaling efficiency 1 -> 2 workers: {res['scaling_efficiency']:.2f}; Dask overhead "
          f"per mesh (1 worker tasks - sequential) / meshes: "
          f"{res['dask_overhead_per_mesh_s'] * 1000:.0f} ms; cluster start "
          f"{res['cluster_start_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
