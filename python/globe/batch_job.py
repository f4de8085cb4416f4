"""One mesh of ``globe batch``: the task a Dask worker runs.

run_mesh() reads one input, parametrizes it once, remeshes it at every requested domain and
size (and compresses each geometry image when asked), and writes the files into the folder it
is given. It never raises: the outcome is a record with a status --
  ok        every variant was written
  rejected  the library refused the input (ValueError: not genus 0, unreadable format, ...);
            rerunning the same input with the same options would fail the same way
  failed    anything else (I/O, out of memory, an unexpected exception); a rerun retries it
The driver commits the folder (batch_store.OutputStore.commit) and journals the record.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import socket
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any


def variant_dir(domain: str, n: int) -> str:
    return f"{domain}-{n}" if n else domain


def variants(options: dict[str, Any]) -> list[tuple[str, int]]:
    """Every (domain, n) pair requested for a mesh, in the given order."""
    return [(d, n) for d in options["domain"] for n in options["n"]]


def one_line(e: BaseException) -> str:
    """The exception's message on one line (the library's messages already are)."""
    msg = " ".join(str(e).split())
    if isinstance(e, (ValueError, OSError)) and msg:
        return msg
    return f"{type(e).__name__}: {msg}" if msg else type(e).__name__


def _hash_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _threads(threads: int) -> int:
    """0 = this worker's cores shared by the meshes it runs at once."""
    if threads > 0:
        return threads
    try:
        from distributed import get_worker

        slots = max(1, int(get_worker().state.nthreads))
    except (ImportError, ValueError, AttributeError):
        slots = 1
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, cores // slots)


def _pipeline(path: str, options: dict[str, Any], out: Path, threads: int) -> dict[str, Any]:
    """Runs the chosen pipeline on `path`, writing into `out`; returns the report numbers.
    Raises what the library raises. This is the one place that calls the globe module."""
    from . import batch_pipeline

    return batch_pipeline.run(path, options, out, threads)


def _named(msg: str, local: Path | None, path: str) -> str:
    """A shipped input was read from a worker's temporary copy: messages name the original."""
    return msg.replace(str(local / Path(path).name), path) if local is not None else msg


def run_mesh(task: dict[str, Any]) -> dict[str, Any]:
    """The task: `task` has name, path, options, threads and either `temp_root` (a folder on
    storage shared with the driver, in which the outputs are written to a new folder, returned
    as `temp_dir`) or `data` (the input's bytes, shipped
    with the task: the outputs come back as `files`, relative path -> bytes)."""
    start = time.perf_counter()
    rec: dict[str, Any] = {"name": task["name"], "worker": f"{socket.gethostname()}:{os.getpid()}"}
    shipped = task.get("data") is not None
    local = None
    try:
        if shipped:
            data = task["data"]
            local = Path(tempfile.mkdtemp(prefix="globe-batch-"))
            src = local / Path(task["path"]).name
            src.write_bytes(data)
            out = local / "out"
            out.mkdir()
            path = str(src)
        else:
            path = task["path"]
            # A folder per attempt: a rerun after a killed worker never sees a partial one.
            out = Path(tempfile.mkdtemp(prefix=task["name"].replace("/", "__") + ".",
                                        dir=task["temp_root"]))
            rec["temp_dir"] = str(out)
            with open(path, "rb") as f:
                data = f.read()
        # The hash of the bytes actually processed (a file replaced meanwhile is redone next run).
        rec["input_sha256"] = _hash_bytes(data)
        rec["input_bytes"] = len(data)
        del data
        report = _pipeline(path, task["options"], out, _threads(task.get("threads", 0)))
        if not shipped:
            # The driver's rename commits the folder; its files must be on disk before that.
            for p in out.rglob("*"):
                if p.is_file():
                    fd = os.open(p, os.O_RDONLY)
                    try:
                        os.fsync(fd)
                    finally:
                        os.close(fd)
        rec.update(status="ok", error=None, **report)
        if shipped:
            rec["files"] = {p.relative_to(out).as_posix(): p.read_bytes()
                            for p in sorted(out.rglob("*")) if p.is_file()}
    except ValueError as e:
        rec.update(status="rejected", error=_named(one_line(e), local, task["path"]))
    except MemoryError:
        rec.update(status="failed", error="out of memory (give the workers more memory, "
                                          "--memory-limit, or fewer threads per worker)")
    except Exception as e:  # noqa: BLE001 - every failure is recorded, none stops the batch
        rec.update(status="failed", error=_named(one_line(e), local, task["path"]))
        if not isinstance(e, OSError):
            rec["traceback"] = traceback.format_exc(limit=8)
    finally:
        if local is not None:
            shutil.rmtree(local, ignore_errors=True)
    rec["seconds"] = time.perf_counter() - start
    rec["ended"] = time.time()  # on the worker's clock (Unix seconds)
    return rec
