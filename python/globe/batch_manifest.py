"""Inputs of ``globe batch``: a directory of meshes or a manifest (CSV or JSON lines).

Each input becomes a Row: the mesh's path, the name of its output folder OUT/<name>/ and its
options (the command line's, overridden by the row's own columns). A row that cannot be run (a
corrupt manifest line, an unknown option, a bad value, a duplicate name) keeps its ``error`` so
that the batch reports it in results.jsonl and runs the other rows.
"""

from __future__ import annotations

import csv
import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any, Callable

# What read_mesh reads (the library's readers).
MESH_SUFFIXES = (".obj", ".off", ".ply", ".stl")
MANIFEST_SUFFIXES = {".csv": "csv", ".jsonl": "jsonl", ".ndjson": "jsonl", ".json": "jsonl"}
DOMAINS = ("tetra", "octa", "cube", "flat-octa")
MAPS = ("optimized", "gnomonic", "2-slerp", "arvo-turk", "buss-fillmore", "area", "subdivision")
SPLITS = ("domain", "shorter", "center")
# Names under OUT/ that belong to the runner itself.
RESERVED_NAMES = {"results.jsonl", ".tmp", ".trash", ".lock"}


def _bool(v: Any) -> bool:
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)) and v in (0, 1):
        return bool(v)
    s = str(v).strip().lower()
    if s in ("1", "true", "yes", "on"):
        return True
    if s in ("0", "false", "no", "off"):
        return False
    raise ValueError(f"{v!r} is not a boolean (true/false/1/0)")


def _int_in(lo: int, hi: int) -> Callable[[Any], int]:
    def conv(v: Any) -> int:
        if isinstance(v, bool):
            raise ValueError(f"{v!r} is not an integer")
        if isinstance(v, float) and v.is_integer():
            v = int(v)
        try:
            i = int(str(v).strip()) if not isinstance(v, int) else v
        except ValueError:
            raise ValueError(f"{v!r} is not an integer") from None
        if not lo <= i <= hi:
            raise ValueError(f"{i} is outside {lo}..{hi}")
        return i

    return conv


def _float_in(lo: float, hi: float) -> Callable[[Any], float]:
    def conv(v: Any) -> float:
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{v!r} is not a number") from None
        if not lo <= x <= hi:
            raise ValueError(f"{x} is outside {lo}..{hi}")
        return x

    return conv


def _choice(choices: tuple[str, ...]) -> Callable[[Any], str]:
    def conv(v: Any) -> str:
        s = str(v).strip()
        if s not in choices:
            raise ValueError(f"{s!r} is not one of {', '.join(choices)}")
        return s

    return conv


def _list_of(item: Callable[[Any], Any]) -> Callable[[Any], list]:
    """A list given as a JSON list, or a string separated by commas, semicolons or spaces."""

    def conv(v: Any) -> list:
        items = v if isinstance(v, (list, tuple)) else re.split(r"[,;\s]+", str(v).strip())
        out = [item(x) for x in items if str(x).strip() != ""]
        if not out:
            raise ValueError("is empty")
        return list(dict.fromkeys(out))  # unique, in the given order

    return conv


def _optional(conv: Callable[[Any], Any]) -> Callable[[Any], Any]:
    return lambda v: None if v is None or str(v).strip() == "" else conv(v)


@dataclass(frozen=True)
class OptionSpec:
    name: str
    convert: Callable[[Any], Any]
    default: Any
    help: str


# The per-mesh options: the flags of `globe remesh` (same names and defaults) plus the batch's
# own (several domains and sizes per mesh, save_param, compress). None means "the library's
# default", so that a changed library default is not hidden by a copy here.
OPTIONS: dict[str, OptionSpec] = {
    s.name: s
    for s in [
        OptionSpec("domain", _list_of(_choice(DOMAINS)), ["octa"],
                   "domains to remesh over (list): tetra, octa, cube, flat-octa"),
        OptionSpec("n", _list_of(_int_in(0, 4096)), [0],
                   "tessellations (list); 0 = the paper's size for the domain "
                   "(tetra 181, octa 128, cube 104, flat-octa 128)"),
        OptionSpec("map", _choice(MAPS), "optimized", "D->S map"),
        OptionSpec("effort", _int_in(0, 5), 2, "parametrization effort 0..5"),
        OptionSpec("reproducible", _bool, False, "parametrize in reproducible mode"),
        OptionSpec("seed", _int_in(0, 2**63 - 1), 1, "random seed"),
        OptionSpec("modulate_metric", _bool, False,
                   "parametrize minimizing the D->M stretch (beyond the paper)"),
        OptionSpec("metrics", _bool, True, "measure PSNR/rms/Hausdorff"),
        OptionSpec("samples", _optional(_int_in(1, 2**34)), None,
                   "samples per side for PSNR (default: the library's, 500000)"),
        OptionSpec("keep_orientation", _bool, False, "do not optimize the orientation"),
        OptionSpec("orient_starts", _optional(_int_in(1, 1000)), None,
                   "starts of the orientation search (default: the library's)"),
        OptionSpec("split", _optional(_choice(SPLITS)), None,
                   "cell split: domain, shorter, center (default: the library's)"),
        OptionSpec("largest_component", _bool, False, "keep only the largest component"),
        OptionSpec("repair_degenerate", _bool, False, "repair degenerate faces"),
        OptionSpec("hole_weight", _optional(_float_in(0.0, 1.0)), None,
                   "stretch-energy factor of hole faces (default: the library's)"),
        OptionSpec("save_param", _bool, False, "also write OUT/<name>/param.ply"),
        OptionSpec("compress", _optional(str), None,
                   "compress each geometry image (settings string of the compress stage)"),
    ]
}


def option_key(name: str) -> str:
    """Manifest columns and JSON keys may be spelled with dashes (as the CLI flags)."""
    return name.strip().replace("-", "_")


def check_options(raw: dict[str, Any], where: str) -> dict[str, Any]:
    """Converts and checks option values; raises ValueError naming `where` and the option."""
    out = {}
    for k, v in raw.items():
        key = option_key(k)
        spec = OPTIONS.get(key)
        if spec is None:
            raise ValueError(f"{where}: unknown option {k!r}; known: {', '.join(OPTIONS)}")
        try:
            out[key] = spec.convert(v)
        except ValueError as e:
            raise ValueError(f"{where}: {k} {e}") from None
    return out


def effective_options(base: dict[str, Any], row: dict[str, Any]) -> dict[str, Any]:
    """Every option with its value for one mesh: defaults < command line < row."""
    opts = {k: s.default for k, s in OPTIONS.items()}
    opts.update(base)
    opts.update(row)
    return opts


@dataclass
class Row:
    index: int  # position in the input (0-based), the order of results.jsonl and the table
    where: str  # "DIR/file.obj" or "manifest.csv:7", for messages
    path: str | None  # the mesh file (absolute), None when the row could not be parsed
    name: str | None  # output folder OUT/<name>/
    options: dict[str, Any] = field(default_factory=dict)
    error: str | None = None  # why the row cannot run
    status: str | None = None  # status that goes with the error: invalid or missing


def _name_for(path: Path, base: Path) -> str:
    try:
        rel = path.relative_to(base)
    except ValueError:
        rel = Path(path.name)
    return PurePosixPath(*rel.parts).with_suffix("").as_posix()


def check_name(name: str) -> str:
    s = str(name).strip()
    p = PurePosixPath(s)
    if (not s or p.is_absolute() or any(c in ("", ".", "..") for c in p.parts)
            or any(c.startswith(".") for c in p.parts) or "\\" in s
            or any(ord(ch) < 32 for ch in s) or p.parts[0] in RESERVED_NAMES):
        raise ValueError(f"name {s!r} is not a relative folder name (no '..', no leading '.', "
                         f"not {', '.join(sorted(RESERVED_NAMES))})")
    return p.as_posix()


def scan_directory(root: Path, exclude: Path | None) -> list[Row]:
    """Every mesh file under `root` (recursively, sorted), skipping `exclude` (the output)."""
    rows = []
    files = []
    for dirpath, dirnames, filenames in os.walk(root, followlinks=True):
        d = Path(dirpath)
        dirnames[:] = sorted(x for x in dirnames
                             if not x.startswith(".")
                             and not (exclude and _same(d / x, exclude)))
        files += [d / f for f in filenames if Path(f).suffix.lower() in MESH_SUFFIXES]
    for i, f in enumerate(sorted(files, key=lambda p: p.relative_to(root).as_posix())):
        rows.append(Row(i, str(f.relative_to(root)), str(f.absolute()), _name_for(f, root)))
    return rows


def _same(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve()
    except OSError:
        return False


def _row_from_fields(i: int, where: str, fields: dict[str, Any], base: Path) -> Row:
    row = Row(i, where, None, None)
    fields = {option_key(k): v for k, v in fields.items() if k is not None}
    path = fields.pop("path", None)
    name = fields.pop("name", None)
    if path is None or str(path).strip() == "":
        row.error, row.status = f"{where}: no path", "invalid"
        return row
    p = Path(str(path).strip()).expanduser()
    p = p if p.is_absolute() else base / p
    row.path = str(p.absolute())
    try:
        row.name = check_name(name) if name not in (None, "") else _name_for(p, base)
        row.options = check_options({k: v for k, v in fields.items() if v not in (None, "")},
                                    where)
    except ValueError as e:
        msg = str(e)
        row.error = msg if msg.startswith(where) else f"{where}: {msg}"
        row.status = "invalid"
    return row


def read_manifest(manifest: Path) -> list[Row]:
    """Rows of a CSV (header row naming `path` and options) or JSON-lines manifest (objects
    with `path`, or bare path strings). Relative paths are relative to the manifest's folder.
    Blank lines and lines starting with '#' are ignored. Raises ValueError for a manifest that
    cannot be read at all (no `path` column, an unknown column)."""
    kind = MANIFEST_SUFFIXES[manifest.suffix.lower()]
    base = manifest.parent.absolute()
    text = manifest.read_text(encoding="utf-8-sig")
    rows: list[Row] = []
    if kind == "jsonl":
        for lineno, line in enumerate(text.splitlines(), 1):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            where = f"{manifest.name}:{lineno}"
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as e:
                rows.append(Row(len(rows), where, None, None,
                                error=f"{where}: not JSON ({e.msg} at column {e.colno})",
                                status="invalid"))
                continue
            if isinstance(obj, str):
                obj = {"path": obj}
            if not isinstance(obj, dict):
                rows.append(Row(len(rows), where, None, None,
                                error=f"{where}: not a JSON object with a \"path\" or a path "
                                      f"string", status="invalid"))
                continue
            rows.append(_row_from_fields(len(rows), where, obj, base))
        return rows
    lines = [(n, l) for n, l in enumerate(text.splitlines(), 1)
             if l.strip() and not l.lstrip().startswith("#")]
    if not lines:
        return rows
    header_no, header_line = lines[0]
    header = [option_key(h) for h in next(csv.reader([header_line]))]
    if "path" not in header:
        raise ValueError(f"{manifest}:{header_no}: the header names no 'path' column "
                         f"(got {', '.join(header) or 'nothing'}); the first line must name the "
                         f"columns, e.g. path,domain,n")
    unknown = [h for h in header if h not in OPTIONS and h not in ("path", "name")]
    if unknown:
        raise ValueError(f"{manifest}:{header_no}: unknown column {unknown[0]!r}; known: path, "
                         f"name, {', '.join(OPTIONS)}")
    for lineno, line in lines[1:]:
        where = f"{manifest.name}:{lineno}"
        try:
            cells = next(csv.reader([line], strict=True))
        except csv.Error as e:
            rows.append(Row(len(rows), where, None, None, error=f"{where}: not CSV ({e})",
                            status="invalid"))
            continue
        if len(cells) > len(header):
            rows.append(Row(len(rows), where, None, None,
                            error=f"{where}: {len(cells)} cells but the header names "
                                  f"{len(header)} columns", status="invalid"))
            continue
        rows.append(_row_from_fields(len(rows), where, dict(zip(header, cells)), base))
    return rows


def read_inputs(source: Path, out: Path, cli_options: dict[str, Any]) -> list[Row]:
    """The rows of a batch: `source` is a directory or a manifest. Merges options (defaults <
    command line < row), marks duplicate names and missing files."""
    if source.is_dir():
        rows = scan_directory(source, out)
        if not rows:
            raise ValueError(f"{source}: no mesh files ({', '.join(MESH_SUFFIXES)}) in this "
                             f"folder or below")
    elif source.suffix.lower() in MANIFEST_SUFFIXES and source.is_file():
        rows = read_manifest(source)
    elif not source.exists():
        raise OSError(f"{source}: no such file or folder; pass a folder of meshes or a "
                      f"manifest (.csv, .jsonl)")
    else:
        raise ValueError(f"{source}: not a folder or a manifest; a manifest ends in .csv or "
                         f".jsonl (one mesh path per row)")
    seen: dict[str, str] = {}
    for r in rows:
        if r.error:
            continue
        r.options = effective_options(cli_options, r.options)
        clash = seen.get(r.name) or next(
            (w for n, w in seen.items()
             if n.startswith(r.name + "/") or r.name.startswith(n + "/")), None)
        if clash:
            r.error = (f"{r.where}: output name {r.name!r} clashes with {clash}'s; give the "
                       f"rows distinct names (a 'name' column)")
            r.status = "invalid"
            continue
        seen[r.name] = r.where
        if not os.path.isfile(r.path):
            what = "is a folder, not a mesh file" if os.path.isdir(r.path) else "no such file"
            r.error, r.status = f"{r.path}: {what}", "missing"
    return rows
