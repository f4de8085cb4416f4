"""The output folder of ``globe batch`` and what makes a batch resumable.

Layout of OUT/:
  <name>/            one folder per mesh, present only when complete: it appears by one
                     rename of a finished temporary folder, and holds batch.json (the mesh's
                     record, the same as its results.jsonl line) and one folder per
                     domain and size (<domain>-<n>/ with the remesh's files)
  results.jsonl      one JSON line per mesh: the journal, appended (and fsynced) as meshes
                     finish, rewritten with one line per mesh when the run ends
  .tmp/              meshes in flight (emptied when a run starts and ends)
  .trash/            outputs being replaced (a changed input or options)
  .lock              held (flock) by the running driver, so that two drivers never share OUT

A mesh is up to date when its record (in <name>/batch.json for an output, in the journal for a
rejection) has the same input content hash and the same options key as now.
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import shutil
import uuid
from pathlib import Path
from typing import Any, Iterable

RECORD_FILE = "batch.json"
RESULTS_FILE = "results.jsonl"
# Bump when the layout of OUT/<name>/ or the meaning of an option changes, so that old outputs
# are redone rather than trusted.
FORMAT = 1


def file_sha256(path: str | os.PathLike, chunk: int = 1 << 20) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while block := f.read(chunk):
            h.update(block)
    return h.hexdigest()


def options_key(options: dict[str, Any]) -> str:
    """A stable digest of a mesh's effective options (and the output format)."""
    canon = json.dumps({"format": FORMAT, "options": options}, sort_keys=True,
                       separators=(",", ":"))
    return hashlib.sha256(canon.encode()).hexdigest()[:32]


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_file_durably(path: Path, data: bytes) -> None:
    """Writes under a temporary name, fsyncs and renames (the file is old or new, never torn)."""
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    _fsync_dir(path.parent)


class OutputStore:
    """OUT/ as seen by the driver, the only process that renames into it or appends to the
    journal (workers write only inside the temporary folder they are given)."""

    def __init__(self, out: Path):
        self.out = Path(out).absolute()
        self.tmp = self.out / ".tmp"
        self.trash = self.out / ".trash"
        self.results = self.out / RESULTS_FILE
        self._lock_fd: int | None = None
        self._journal = None

    # -- lifetime ---------------------------------------------------------------------------
    def open(self) -> None:
        """Creates OUT/, takes the lock (OSError if another driver holds it) and removes what a
        killed run left in .tmp/ and .trash/."""
        self.out.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.out / ".lock", os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as e:
            os.close(fd)
            if e.errno in (errno.EWOULDBLOCK, errno.EACCES):
                raise OSError(f"{self.out}: in use by another globe batch run (it holds "
                              f"{self.out / '.lock'}); wait for it or use another -o") from None
            raise
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._lock_fd = fd
        for d in (self.tmp, self.trash):
            shutil.rmtree(d, ignore_errors=True)
        self.tmp.mkdir()
        self._journal = open(self.results, "ab")

    def close(self) -> None:
        if self._journal:
            self._journal.close()
            self._journal = None
        for d in (self.tmp, self.trash):
            shutil.rmtree(d, ignore_errors=True)
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    # -- reading the previous runs ----------------------------------------------------------
    def read_journal(self) -> dict[str, dict]:
        """The latest record per name; a torn last line (a killed driver) is ignored."""
        records: dict[str, dict] = {}
        try:
            with open(self.results, "rb") as f:
                for line in f:
                    try:
                        rec = json.loads(line)
                    except (json.JSONDecodeError, UnicodeDecodeError):
                        continue
                    if isinstance(rec, dict) and isinstance(rec.get("name"), str):
                        records[rec["name"]] = rec
        except FileNotFoundError:
            pass
        return records

    def read_output_record(self, name: str) -> dict | None:
        """The record of OUT/<name>/ if that folder is a complete output of this runner."""
        try:
            rec = json.loads((self.out / name / RECORD_FILE).read_text())
        except (OSError, json.JSONDecodeError, UnicodeDecodeError):
            return None
        if not isinstance(rec, dict) or rec.get("status") != "ok" or rec.get("name") != name:
            return None
        for v in rec.get("variants", []):
            if not (self.out / name / v.get("dir", "\0")).is_dir():
                return None
        return rec

    # -- writing ----------------------------------------------------------------------------
    def new_temp_dir(self, name: str) -> Path:
        """An empty folder for one attempt at a mesh (on the same file system as OUT/<name>,
        so that committing it is a rename)."""
        d = self.tmp / f"{name.replace('/', '__')}.{uuid.uuid4().hex[:12]}"
        d.mkdir()
        return d

    def commit(self, name: str, temp: Path, record: dict) -> None:
        """Writes the record into `temp` and renames `temp` to OUT/<name> (replacing an older
        output, which is first moved aside: a reader sees the old or the new folder, or for a
        moment none, never a mix)."""
        write_file_durably(temp / RECORD_FILE,
                           (json.dumps(record, indent=1, sort_keys=True) + "\n").encode())
        for sub in [temp, *[p for p in temp.rglob("*") if p.is_dir()]]:
            _fsync_dir(sub)
        final = self.out / name
        final.parent.mkdir(parents=True, exist_ok=True)
        if final.exists() or final.is_symlink():
            self.trash.mkdir(exist_ok=True)
            aside = self.trash / uuid.uuid4().hex
            os.rename(final, aside)
            os.rename(temp, final)
            shutil.rmtree(aside, ignore_errors=True)
        else:
            os.rename(temp, final)
        _fsync_dir(final.parent)

    def remove_output(self, name: str) -> None:
        """Removes OUT/<name> (a mesh that is now rejected or failed has no stale output)."""
        final = self.out / name
        if final.exists():
            self.trash.mkdir(exist_ok=True)
            aside = self.trash / uuid.uuid4().hex
            os.rename(final, aside)
            shutil.rmtree(aside, ignore_errors=True)

    def append(self, record: dict) -> None:
        """Appends one journal line and forces it to disk: a killed driver loses no finished
        mesh's record."""
        self._journal.write((json.dumps(record, sort_keys=True) + "\n").encode())
        self._journal.flush()
        os.fsync(self._journal.fileno())

    def rewrite_results(self, records: Iterable[dict]) -> None:
        """Replaces results.jsonl by exactly the given records, one line each."""
        data = b"".join((json.dumps(r, sort_keys=True) + "\n").encode() for r in records)
        if self._journal:
            self._journal.close()
        write_file_durably(self.results, data)
        self._journal = open(self.results, "ab")
