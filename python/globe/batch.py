"""``globe batch (DIR | MANIFEST) -o OUT``: remesh many meshes on a Dask cluster.

The driver (this module) reads the inputs (batch_manifest), decides what is up to date
(batch_store), and hands one task per mesh (batch_job.run_mesh) to a Dask distributed cluster:
a LocalCluster of worker processes by default, or an existing scheduler with --scheduler; both
go through the same Client code. Finished meshes are committed by the driver alone (one rename
each) and journaled in OUT/results.jsonl, so a killed worker only costs its task's rerun (Dask
reschedules it) and a killed driver only the meshes in flight. See docs/batch.md.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import logging
import os
import shutil
import sys
import tempfile
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from . import batch_job, batch_manifest, batch_store
from .batch_manifest import OPTIONS, Row

STATUSES = ("ok", "rejected", "failed", "missing", "invalid")


def machine_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


# -- command line ------------------------------------------------------------------------------

class _Parser(argparse.ArgumentParser):
    """Usage errors as the other globe commands print them: one line, exit status 1."""

    def error(self, message: str):
        self.exit(1, f"globe: error: batch: {message} (see globe batch --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="globe batch",
        description="Remesh every mesh of a folder or a manifest (CSV or JSON lines, one mesh "
                    "per row, optionally with per-row options) on a Dask cluster. Each mesh is "
                    "parametrized once and remeshed at every --domain and -n; OUT/<name>/ "
                    "appears complete or not at all, OUT/results.jsonl has one line per mesh, "
                    "and a rerun skips meshes whose input and options are unchanged.")
    p.add_argument("input", help="folder of meshes (.obj .off .ply .stl, searched recursively) "
                                 "or manifest (.csv with a header row naming 'path' and option "
                                 "columns, or .jsonl with one object per line)")
    p.add_argument("-o", "--output", required=True, help="output folder OUT")
    g = p.add_argument_group("pipeline (per-row manifest columns override these)")
    g.add_argument("--domain", action="append", metavar="D[,D...]",
                   help="tetra, octa (default), cube, flat-octa; a list or repeated")
    g.add_argument("-n", action="append", metavar="N[,N...]",
                   help="tessellation(s); default the paper's size per domain")
    g.add_argument("--map", help="D->S map (default optimized)")
    g.add_argument("--effort", help="parametrization effort 0..5 (default 2)")
    g.add_argument("--reproducible", action="store_const", const=True,
                   help="parametrize in reproducible mode")
    g.add_argument("--seed", help="random seed (default 1)")
    g.add_argument("--modulate-metric", action="store_const", const=True,
                   help="parametrize minimizing the D->M stretch (beyond the paper)")
    g.add_argument("--no-metrics", dest="metrics", action="store_const", const=False,
                   help="skip PSNR/rms/Hausdorff")
    g.add_argument("--samples", help="samples per side for PSNR (default 500000)")
    g.add_argument("--keep-orientation", action="store_const", const=True,
                   help="do not rotate the parametrization to the best orientation")
    g.add_argument("--orient-starts", help="starts of the orientation search")
    g.add_argument("--split", help="cell split: domain, shorter, center")
    g.add_argument("--largest-component", action="store_const", const=True,
                   help="keep only the largest component instead of rejecting the mesh")
    g.add_argument("--repair-degenerate", action="store_const", const=True,
                   help="repair degenerate faces instead of rejecting the mesh")
    g.add_argument("--hole-weight", help="stretch-energy factor of the faces closing holes")
    g.add_argument("--save-param", action="store_const", const=True,
                   help="also write OUT/<name>/param.ply (the mesh with sphere points)")
    g.add_argument("--compress", metavar="SETTINGS",
                   help="compress each geometry image (see docs/compression.md)")
    c = p.add_argument_group("cluster")
    c.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="use this running Dask scheduler instead of starting a local cluster")
    c.add_argument("--workers", type=int, metavar="N",
                   help="local cluster: worker processes (default: one per core)")
    c.add_argument("--threads-per-worker", type=int, metavar="T",
                   help="local cluster: meshes run at once per worker (default 1)")
    c.add_argument("--memory-limit", metavar="BYTES",
                   help="local cluster: memory per worker, e.g. 4GB (default: the machine's "
                        "memory divided among the workers); a worker above it is restarted and "
                        "its mesh retried elsewhere")
    c.add_argument("--ship", action="store_true",
                   help="send each input's bytes with its task and the outputs back (workers "
                        "without the driver's file system)")
    r = p.add_argument_group("run")
    r.add_argument("--force", action="store_true", help="redo every mesh, even up-to-date ones")
    r.add_argument("--trust-mtime", action="store_true",
                   help="take an input whose size and modification time are unchanged as "
                        "unchanged without hashing its content again")
    r.add_argument("--json", action="store_true",
                   help="print the summary and every mesh's record as JSON instead of a table")
    r.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    return p


def options_from_args(ns: argparse.Namespace) -> dict[str, Any]:
    """The per-mesh options given on the command line (checked like manifest cells)."""
    given: dict[str, Any] = {}
    for key in OPTIONS:
        v = getattr(ns, key, None)
        if v is None:
            continue
        if key in ("domain", "n"):
            v = ",".join(v)
        given[key] = v
    return batch_manifest.check_options(given, "command line")


# -- the run -----------------------------------------------------------------------------------

@dataclass
class BatchConfig:
    source: Path
    out: Path
    options: dict[str, Any] = field(default_factory=dict)  # command-line options
    scheduler: str | None = None
    workers: int | None = None
    threads_per_worker: int | None = None
    memory_limit: str | None = None
    ship: bool = False
    force: bool = False
    trust_mtime: bool = False
    quiet: bool = False
    scratch: str | None = None  # local cluster's worker scratch folder (set by run_batch)


@dataclass
class BatchResult:
    records: list[dict]  # one per row, in input order (rows not reached when interrupted: none)
    counts: dict[str, int]
    cached: int  # records taken from a previous run
    ran: int  # meshes computed in this run
    seconds: float
    workers: int
    threads: int
    interrupted: bool = False
    seconds_cluster: float = 0.0  # starting (or connecting to) the cluster
    seconds_tasks: float = 0.0  # first task submitted -> last result committed
    rows: int = 0  # rows of the input (more than records when interrupted)

    def job_seconds(self) -> float:
        """The meshes' own time in the workers (computed ones only)."""
        return sum(r.get("seconds") or 0.0 for r in self.records if not r.get("cached"))

    def summary(self) -> dict[str, Any]:
        mins = self.seconds / 60.0
        return {"meshes": len(self.records), "rows": self.rows, **self.counts, "cached": self.cached,
                "computed": self.ran, "seconds": self.seconds,
                "meshes_per_minute": self.ran / mins if self.ran and mins > 0 else None,
                "workers": self.workers, "threads": self.threads,
                "seconds_cluster": self.seconds_cluster, "seconds_tasks": self.seconds_tasks,
                "job_seconds": self.job_seconds(), "interrupted": self.interrupted}


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def _globe_version() -> str | None:
    try:
        from . import __version__  # type: ignore[attr-defined]
        return str(__version__)
    except ImportError:
        return None


def _row_record(row: Row) -> dict:
    """The record of a row that cannot run (invalid manifest line, missing file)."""
    return {"name": row.name, "row": row.where, "path": row.path, "status": row.status,
            "error": row.error, "cached": False, "finished": _now()}


class _Inputs:
    """Content hashes of inputs, computed on the driver only where a previous result exists."""

    def __init__(self, trust_mtime: bool):
        self.trust_mtime = trust_mtime

    def unchanged(self, row: Row, rec: dict) -> bool:
        try:
            st = os.stat(row.path)
        except OSError:
            return False
        if st.st_size != rec.get("input_bytes"):
            return False
        if self.trust_mtime and rec.get("input_mtime_ns") == st.st_mtime_ns:
            return True
        return batch_store.file_sha256(row.path) == rec.get("input_sha256")


def _up_to_date(rows: list[Row], store: batch_store.OutputStore, cfg: BatchConfig
                ) -> dict[int, dict]:
    """Records of rows that need no work, by row index."""
    if cfg.force:
        return {}
    journal = store.read_journal()
    inputs = _Inputs(cfg.trust_mtime)

    def check(row: Row) -> tuple[int, dict | None]:
        key = batch_store.options_key(row.options)
        rec = store.read_output_record(row.name)
        if rec is None:
            j = journal.get(row.name)
            rec = j if j and j.get("status") == "rejected" else None
        if rec is None or rec.get("options_key") != key or not inputs.unchanged(row, rec):
            return row.index, None
        return row.index, rec

    todo = [r for r in rows if r.error is None]
    with ThreadPoolExecutor(max_workers=8) as pool:
        found = dict(pool.map(check, todo))
    return {i: rec for i, rec in found.items() if rec is not None}


def _start_client(cfg: BatchConfig):
    """A Client of the given scheduler, or of a new LocalCluster (worker processes, so that a
    crash or a kill takes one worker, not the driver)."""
    from distributed import Client, LocalCluster

    if cfg.scheduler:
        return Client(cfg.scheduler, timeout="30s"), None
    cores = machine_cores()
    workers = cfg.workers or cores
    tpw = cfg.threads_per_worker or 1
    # Dask's INFO/WARNING lines (worker restarts, stale scratch folders) would break the progress
    # bar; the worker processes read the level from the environment when they import distributed.
    os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "error")
    cluster = LocalCluster(n_workers=workers, threads_per_worker=tpw, processes=True,
                           memory_limit=cfg.memory_limit or "auto", dashboard_address=None,
                           silence_logs=logging.ERROR, local_directory=cfg.scratch)
    return Client(cluster), cluster


def _mesh_threads(client, cfg: BatchConfig) -> int:
    """C++ threads per mesh: the cores of a local machine shared by the meshes that run at once;
    0 (decided on each worker) for an existing cluster."""
    if cfg.scheduler:
        return 0
    slots = sum(client.nthreads().values()) or 1
    return max(1, machine_cores() // slots)


def run_batch(cfg: BatchConfig, job: Callable[[dict], dict] = batch_job.run_mesh,
              on_record: Callable[[dict], None] | None = None) -> BatchResult:
    """Runs a batch; `job` is the per-mesh task (batch_job.run_mesh; tests pass others).
    Raises ValueError/OSError (one line) when the batch cannot start."""
    t0 = time.perf_counter()
    out = Path(cfg.out).absolute()
    rows = batch_manifest.read_inputs(Path(cfg.source), out, cfg.options)
    store = batch_store.OutputStore(out)
    store.open()
    records: dict[int, dict] = {}
    cached_n = ran = 0
    interrupted = False
    client = cluster = None
    workers = threads = 0
    seconds_cluster = seconds_tasks = 0.0
    try:
        for row in rows:
            if row.error:
                records[row.index] = _row_record(row)
                store.append(records[row.index])
        for i, rec in _up_to_date(rows, store, cfg).items():
            records[i] = {**rec, "cached": True, "row": rows[i].where, "path": rows[i].path}
            cached_n += 1
        todo = [r for r in rows if r.index not in records]
        if todo:
            if not cfg.scheduler:
                cfg.scratch = tempfile.mkdtemp(prefix="globe-batch-dask-")
            t_cluster = time.perf_counter()
            client, cluster = _start_client(cfg)
            workers = len(client.scheduler_info()["workers"])
            threads = sum(client.nthreads().values())
            t_tasks = time.perf_counter()
            seconds_cluster = t_tasks - t_cluster
            ran, interrupted = _run_tasks(client, cfg, store, todo, records, job,
                                          _mesh_threads(client, cfg), on_record)
            seconds_tasks = time.perf_counter() - t_tasks
    except KeyboardInterrupt:
        interrupted = True
    finally:
        try:
            if client is not None:
                client.close(timeout=10)
            if cluster is not None:
                cluster.close(timeout=10)
        except Exception:  # noqa: BLE001 - shutting down a broken cluster must not hide results
            pass
        if cfg.scratch:
            shutil.rmtree(cfg.scratch, ignore_errors=True)
        finished = [records[r.index] for r in rows if r.index in records]
        names = {r.name for r in rows}
        others = [rec for n, rec in store.read_journal().items() if n not in names]
        store.rewrite_results(finished + others)
        store.close()
    counts = {s: 0 for s in STATUSES}
    for rec in finished:
        counts[rec["status"]] = counts.get(rec["status"], 0) + 1
    return BatchResult(finished, counts, cached_n, ran, time.perf_counter() - t0, workers,
                       threads, interrupted, seconds_cluster, seconds_tasks, len(rows))


def _run_tasks(client, cfg: BatchConfig, store: batch_store.OutputStore, todo: list[Row],
               records: dict[int, dict], job, mesh_threads: int, on_record) -> tuple[int, bool]:
    """Submits the tasks (a bounded window of them in flight, so that a million rows cost the
    scheduler and the driver only what runs), commits and journals each result as it comes."""
    from distributed import as_completed
    from tqdm import tqdm

    run_id = uuid.uuid4().hex[:8]
    window = max(4, 2 * sum(client.nthreads().values()))
    pending = iter(todo)
    in_flight: dict[str, Row] = {}
    ac = as_completed()
    bar = tqdm(total=len(todo), unit="mesh", file=sys.stderr, disable=cfg.quiet,
               dynamic_ncols=True, smoothing=0.1)
    tally = {s: 0 for s in ("ok", "rejected", "failed")}
    done = 0

    def submit_next() -> None:
        row = next(pending, None)
        if row is None:
            return
        task = {"name": row.name, "path": row.path, "options": row.options,
                "threads": mesh_threads}
        if cfg.ship:
            with open(row.path, "rb") as f:
                task["data"] = f.read()
        else:
            task["temp_root"] = str(store.tmp)
        st = os.stat(row.path)
        row.submitted = (st.st_size, st.st_mtime_ns)  # type: ignore[attr-defined]
        key = f"globe-batch-{run_id}-{row.index}"
        in_flight[key] = row
        ac.add(client.submit(job, task, key=key, pure=False))

    try:
        for _ in range(window):
            submit_next()
        for fut in ac:
            row = in_flight.pop(fut.key)
            try:
                rec = fut.result()
            except Exception as e:  # noqa: BLE001 - a lost task is a failed mesh, not a stop
                rec = {"name": row.name, "status": "failed", "error": _task_error(e)}
            fut.release()
            rec = _finish(store, row, rec)
            records[row.index] = rec
            done += 1
            tally[rec["status"]] = tally.get(rec["status"], 0) + 1
            bar.set_postfix(tally, refresh=False)
            bar.update(1)
            if on_record:
                on_record(rec)
            submit_next()
    except KeyboardInterrupt:
        for key in in_flight:
            client.cancel([key], force=True)
        bar.close()
        return done, True
    bar.close()
    return done, False


def _task_error(e: BaseException) -> str:
    name = type(e).__name__
    if name == "KilledWorker":
        return ("the worker died every time it ran this mesh (killed, crashed or above its "
                "memory limit; try --memory-limit or fewer threads per worker)")
    return batch_job.one_line(e)


def _finish(store: batch_store.OutputStore, row: Row, rec: dict) -> dict:
    """Completes a task's record, commits an ok mesh's folder, journals the record."""
    files = rec.pop("files", None)
    temp = rec.pop("temp_dir", None)
    size, mtime = getattr(row, "submitted", (None, None))
    rec.update(name=row.name, row=row.where, path=row.path, options=row.options,
               options_key=batch_store.options_key(row.options), input_mtime_ns=mtime,
               cached=False, finished=_now(), globe_version=_globe_version())
    rec.setdefault("error", None)
    try:
        if rec["status"] == "ok":
            if files is not None:
                temp = store.new_temp_dir(row.name)
                for rel, data in files.items():
                    dest = temp / rel
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    dest.write_bytes(data)
            elif temp is None or Path(temp).parent != store.tmp:
                raise OSError(f"the task returned no output folder under {store.tmp}")
            store.commit(row.name, Path(temp), rec)
        else:
            store.remove_output(row.name)
            if temp:
                shutil.rmtree(temp, ignore_errors=True)
    except OSError as e:
        rec.update(status="failed", error=f"{store.out / row.name}: {batch_job.one_line(e)}")
    store.append(rec)
    return rec


# -- output ------------------------------------------------------------------------------------

def _fmt(v: Any, spec: str) -> str:
    return format(v, spec) if isinstance(v, (int, float)) and v is not None else "-"


def summary_table(result: BatchResult, out: Path, max_rows: int = 200) -> str:
    """The table printed on stdout: one line per mesh and variant, then the totals."""
    head = f"{'mesh':<28} {'status':<8} {'faces':>7} {'variant':<13} {'D->M':>6} " \
           f"{'PSNR':>6} {'sec':>7}  note"
    lines = [head, "-" * len(head)]
    shown = 0
    for rec in result.records:
        if shown >= max_rows:
            lines.append(f"... {len(result.records) - shown} more in {out / 'results.jsonl'}")
            break
        shown += 1
        name = (rec.get("name") or rec.get("row") or "?")[:28]
        note = "cached" if rec.get("cached") else ""
        if rec["status"] != "ok":
            lines.append(f"{name:<28} {rec['status']:<8} {'':>7} {'':<13} {'':>6} {'':>6} "
                         f"{_fmt(rec.get('seconds'), '7.2f') if 'seconds' in rec else '':>7}"
                         f"  {rec.get('error') or ''}")
            continue
        for k, v in enumerate(rec.get("variants", [])):
            r = v.get("report", {})
            lines.append(
                f"{name if k == 0 else '':<28} {'ok' if k == 0 else '':<8} "
                f"{_fmt(r.get('input_faces'), 'd'):>7} {v['dir']:<13} "
                f"{_fmt(r.get('stretch_efficiency_dm'), '6.3f'):>6} "
                f"{_fmt(r.get('psnr_db'), '6.2f'):>6} "
                f"{_fmt(rec.get('seconds'), '7.2f') if k == 0 else '':>7}  {note if k == 0 else ''}")
    s = result.summary()
    c = result.counts
    rate = f", {s['meshes_per_minute']:.1f} meshes/min" if s["meshes_per_minute"] else ""
    lines.append("")
    of = f" of {result.rows}" if result.rows != s["meshes"] else ""
    lines.append(f"{s['meshes']}{of} meshes: {c['ok']} ok, {c['rejected']} rejected, "
                 f"{c['failed']} failed, {c['missing']} missing, {c['invalid']} invalid rows; "
                 f"{result.cached} up to date, {result.ran} computed in {result.seconds:.1f} s"
                 f"{rate} on {result.workers} workers ({result.threads} threads)")
    if result.interrupted:
        lines.append("interrupted: rerun the same command to finish the remaining meshes")
    lines.append(f"results: {out / 'results.jsonl'}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ns = build_parser().parse_args(argv)
    try:
        if ns.workers is not None and ns.workers < 1:
            raise ValueError(f"--workers {ns.workers}: must be at least 1")
        if ns.threads_per_worker is not None and ns.threads_per_worker < 1:
            raise ValueError(f"--threads-per-worker {ns.threads_per_worker}: must be at least 1")
        if ns.scheduler and (ns.workers or ns.threads_per_worker or ns.memory_limit):
            raise ValueError("--workers/--threads-per-worker/--memory-limit configure a local "
                             "cluster; with --scheduler the cluster's own workers are used")
        cfg = BatchConfig(source=Path(ns.input), out=Path(ns.output),
                          options=options_from_args(ns), scheduler=ns.scheduler,
                          workers=ns.workers, threads_per_worker=ns.threads_per_worker,
                          memory_limit=ns.memory_limit, ship=ns.ship, force=ns.force,
                          trust_mtime=ns.trust_mtime, quiet=ns.quiet)
        result = run_batch(cfg)
    except (ValueError, OSError) as e:
        print(f"globe: error: {batch_job.one_line(e)}", file=sys.stderr)
        return 1
    if ns.json:
        print(json.dumps({"summary": result.summary(), "results": result.records}, indent=1))
    else:
        print(summary_table(result, cfg.out.absolute()))
    if result.interrupted:
        return 130
    bad = result.counts["failed"] + result.counts["missing"] + result.counts["invalid"]
    if bad:
        print(f"globe: error: {bad} of {len(result.records)} meshes did not run "
              f"({result.counts['failed']} failed, {result.counts['missing']} missing, "
              f"{result.counts['invalid']} invalid rows); see {cfg.out / 'results.jsonl'}",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
