"""globe batch: inputs, resumability and results over real meshes on a 2-worker local cluster.

The expected outcome of every shared model (outputs for the genus-0 ones, closed or with holes,
a one-line reason for the others) comes from /work/shared/models/manifest.json, computed by an
independent checker, not from globe. Meshes run at n=16, effort 0 and few metric samples so that
the suite stays cheap; the fault tests (test_batch_faults.py) compare their outputs with the
clean run made here.
"""

from __future__ import annotations

import csv
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

globe = pytest.importorskip("globe", reason="the globe module is not built (build/python)")
from globe import batch_manifest, batch_store  # noqa: E402

# The runs need the compiled module (the pure-Python inputs/store tests do not), and start Dask
# clusters: they are CTest's `python_batch` (label batch), which sets GLOBE_BATCH_TESTS=1, not
# part of the `python` suite that collects this folder too.
needs_module = pytest.mark.skipif(
    not hasattr(globe, "remesh") or os.environ.get("GLOBE_BATCH_TESTS") != "1",
    reason="Dask runs: set GLOBE_BATCH_TESTS=1 (ctest -L batch) with the globe extension built")

ROOT = pathlib.Path(os.environ.get("GLOBE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED_MODELS = ROOT.parent.parent / "shared" / "models"
if not SHARED_MODELS.is_dir():
    SHARED_MODELS = pathlib.Path("/work/shared/models")

# Small meshes of every category: closed genus 0, with a hole (the knight without the faces
# around one vertex, made here: the shared open meshes have 17k faces or more), not genus 0.
SUBSET = ["knight.obj", "cow.obj", "spot.obj", "dinosaur-4k.obj", "with-holes/knight-holed.obj",
          "not-genus0/eight.obj", "not-genus0/cow-pinched.obj"]
FAST = ["-n", "16", "--effort", "0", "--samples", "20000"]
# Fields that differ between two runs of the same mesh (timings, also every "seconds_*" key;
# who ran it, where: "file" is a worker's copy with --ship).
VOLATILE = {"seconds", "finished", "ended", "worker", "cached", "input_mtime_ns", "traceback", "outputs",
            "threads", "row", "file"}


def shared_manifest():
    path = SHARED_MODELS / "manifest.json"
    if not path.is_file():
        pytest.skip(f"{SHARED_MODELS} is absent (the shared test models)")
    return {m["file"]: m for m in json.loads(path.read_text())["models"]}


def expected_status(model: dict) -> str:
    """Genus 0, closed or with boundary loops (closed by hole filling) -> ok; else rejected."""
    return "ok" if model["genus"] == 0 and model["components"] == 1 and \
        model["nonmanifold_vertices"] == 0 and model["nonmanifold_edges"] == 0 else "rejected"


def batch_cmd(*args) -> list[str]:
    return [sys.executable, "-m", "globe", "batch", *map(str, args)]


def run_batch(*args, check=True, timeout=600) -> tuple[subprocess.CompletedProcess, dict]:
    """Runs `python -m globe batch ARGS --json --quiet`; returns the process and its JSON."""
    p = subprocess.run(batch_cmd(*args, "--json", "--quiet"), capture_output=True, text=True,
                       timeout=timeout)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"globe batch exited {p.returncode}: {p.stderr}")
    try:
        out = json.loads(p.stdout)
    except json.JSONDecodeError:
        raise AssertionError(f"no JSON on stdout ({p.returncode}): {p.stdout[-2000:]}\n"
                             f"{p.stderr[-4000:]}") from None
    return p, out


def results_lines(out: pathlib.Path) -> list[dict]:
    return [json.loads(l) for l in (out / "results.jsonl").read_text().splitlines() if l.strip()]


def holed_knight(dest: pathlib.Path, models: dict) -> dict:
    """knight.obj without the faces around its vertex 1: one boundary loop, still genus 0.
    Returns its facts in the shared manifest's terms (counted here, not by globe)."""
    lines = (SHARED_MODELS / "knight.obj").read_text().splitlines()
    keep = [l for l in lines if not (l.startswith("f ") and "1" in
                                     [t.split("/")[0] for t in l.split()[1:]])]
    dest.parent.mkdir(parents=True, exist_ok=True)
    dest.write_text("\n".join(keep) + "\n")
    k = models["knight.obj"]
    removed = len(lines) - len(keep)
    assert 3 <= removed <= 12
    return {**k, "file": "with-holes/knight-holed.obj", "F": k["F"] - removed,
            "boundary_loops": 1, "sha256": batch_store.file_sha256(dest)}


def link_models(dest: pathlib.Path, files, models=None) -> pathlib.Path:
    """A folder mirroring part of the shared models (symlinks, same sub-folders); the holed
    knight is written (and added to `models`)."""
    for f in files:
        if f == "with-holes/knight-holed.obj":
            models[f] = holed_knight(dest / f, models)
            continue
        (dest / f).parent.mkdir(parents=True, exist_ok=True)
        (dest / f).symlink_to(SHARED_MODELS / f)
    return dest


def _strip(x):
    if isinstance(x, dict):
        return {k: _strip(v) for k, v in x.items() if k not in VOLATILE and not k.startswith("seconds_")}
    if isinstance(x, list):
        return [_strip(v) for v in x]
    return x


def output_files(out: pathlib.Path) -> dict[str, pathlib.Path]:
    """Every file of every mesh folder (not the runner's own .tmp/.lock/results.jsonl)."""
    files = {}
    for p in sorted(out.rglob("*")):
        rel = p.relative_to(out)
        if p.is_file() and not rel.parts[0].startswith(".") and rel.parts[0] != "results.jsonl":
            files[rel.as_posix()] = p
    return files


def assert_same_outputs(a: pathlib.Path, b: pathlib.Path, input_root_a=None, input_root_b=None):
    """The two output folders hold the same files with the same bytes (JSON files: the same
    content but for timings and who ran them)."""
    fa, fb = output_files(a), output_files(b)
    assert sorted(fa) == sorted(fb)
    for rel in fa:
        if rel.endswith(".json"):
            ja, jb = (json.loads(fa[rel].read_text()), json.loads(fb[rel].read_text()))
            if input_root_a:
                ja = json.loads(json.dumps(ja).replace(str(input_root_a), "ROOT"))
                jb = json.loads(json.dumps(jb).replace(str(input_root_b), "ROOT"))
            assert _strip(ja) == _strip(jb), rel
        else:
            assert fa[rel].read_bytes() == fb[rel].read_bytes(), rel


def check_results(out: pathlib.Path, inputs: pathlib.Path, files, models, n=16):
    """Every file has exactly one results line with the status the independent manifest
    predicts, outputs for the ok ones (geometry inside the input's bounding box), one-line
    reasons for the rejected ones."""
    lines = results_lines(out)
    by_name = {r["name"]: r for r in lines}
    assert len(lines) == len(by_name) == len(files)
    for f in files:
        name = f.rsplit(".", 1)[0]
        rec, model = by_name[name], models[f]
        assert rec["status"] == expected_status(model), (f, rec.get("error"))
        assert rec["path"] == str((inputs / f).absolute())
        if rec["status"] == "ok":
            assert rec["error"] is None
            assert rec["input_sha256"] == model["sha256"]
            (v,) = rec["variants"]
            assert (v["domain"], v["n"]) == ("octa", n)
            assert v["report"]["input_faces"] >= model["F"]  # holes add faces
            G = np.load(out / name / v["dir"] / "geometry.npy")
            assert G.shape[-1] == 3 and np.isfinite(G).all()
            lo, hi = np.array(model["bbox_min"]), np.array(model["bbox_max"])
            eps = 1e-4 * model["bbox_diagonal"]
            pts = G.reshape(-1, 3)
            assert (pts >= lo - eps).all() and (pts <= hi + eps).all(), name
            # the samples reach the extremes of the surface within a few cells
            assert (pts.max(0) - pts.min(0) > 0.5 * (hi - lo)).all(), name
            assert json.loads((out / name / "batch.json").read_text())["input_sha256"] == \
                model["sha256"]
        else:
            err = rec["error"]
            assert "\n" not in err and err.startswith(str((inputs / f).absolute()) + ": ")
            assert (f"genus {model['genus']}" in err) if model["genus"] else \
                ("non-manifold" in err), err
            assert not (out / name).exists()
    assert not (out / ".tmp").exists() and not (out / ".trash").exists()


_CLEAN: dict = {}


@pytest.fixture(scope="session")
def subset_run(tmp_path_factory):
    """The clean run of SUBSET (a folder input) that the other tests compare with (made once
    per session, also when test_batch_faults.py asks for it)."""
    if not _CLEAN:
        models = dict(shared_manifest())
        root = tmp_path_factory.mktemp("batch-clean")
        inputs = link_models(root / "models", SUBSET, models)
        out = root / "out"
        p, j = run_batch(inputs, "-o", out, *FAST, "--workers", "2")
        _CLEAN.update(inputs=inputs, out=out, proc=p, json=j, models=models)
    return _CLEAN


# -- inputs (no cluster) -----------------------------------------------------------------------

def test_manifest_csv_rows_options_and_errors(tmp_path):
    mesh = tmp_path / "a.obj"
    mesh.write_text("v 0 0 0\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "a.obj").write_text("v 0 0 0\n")
    m = tmp_path / "list.csv"
    m.write_text("path,name,domain,n,effort\n"
                 "a.obj,,\"octa,cube\",\"16;32\",0\n"      # 2: relative path, list options
                 "sub/a.obj,,tetra,,\n"                    # 3: name from the relative path
                 "\"broken,cell\n"                          # 4: corrupt CSV line
                 "a.obj,again,octa,16,9\n"                 # 5: effort out of range
                 "missing.obj,,,,\n"                       # 6: no such file
                 "a.obj,,,,\n"                             # 7: same name as line 2
                 "a.obj,x,,,,extra\n"                      # 8: more cells than columns
                 "# a comment\n"
                 "a.obj,b/../c,,,\n")                      # 10: name escaping the folder
    rows = batch_manifest.read_inputs(m, tmp_path / "out", {"effort": 1})
    assert [r.where for r in rows] == [f"list.csv:{i}" for i in (2, 3, 4, 5, 6, 7, 8, 10)]
    r = rows[0]
    assert r.error is None and r.name == "a" and r.path == str(mesh)
    assert r.options["domain"] == ["octa", "cube"] and r.options["n"] == [16, 32]
    assert r.options["effort"] == 0  # the row wins over the command line
    assert rows[1].name == "sub/a" and rows[1].options["effort"] == 1
    assert rows[1].options["domain"] == ["tetra"] and rows[1].options["n"] == [0]
    assert rows[2].status == "invalid" and "not CSV" in rows[2].error
    assert rows[3].status == "invalid" and rows[3].error == "list.csv:5: effort 9 is outside 0..5"
    assert rows[4].status == "missing" and rows[4].error.endswith("missing.obj: no such file")
    assert rows[5].status == "invalid" and "clashes with list.csv:2" in rows[5].error
    assert rows[6].status == "invalid" and "6 cells but the header names 5" in rows[6].error
    assert rows[7].status == "invalid" and "not a relative folder name" in rows[7].error


def test_manifest_jsonl_and_header_errors(tmp_path):
    (tmp_path / "a.obj").write_text("v 0 0 0\n")
    m = tmp_path / "list.jsonl"
    m.write_text('{"path": "a.obj", "domain": ["tetra"], "n": [8, 16], "save-param": true}\n'
                 '"a.obj"\n'
                 '{"path": "a.obj", "name": "c", "efort": 1}\n'
                 '{"path": "a.obj", "name": "d"\n'
                 '[1, 2]\n'
                 '{"name": "e"}\n'
                 '\n')
    rows = batch_manifest.read_inputs(m, tmp_path / "out", {})
    assert rows[0].error is None and rows[0].options["n"] == [8, 16]
    assert rows[0].options["save_param"] is True
    assert rows[1].status == "invalid" and "clashes" in rows[1].error  # also named "a"
    assert rows[2].error.startswith("list.jsonl:3: unknown option 'efort'")
    assert rows[3].error.startswith("list.jsonl:4: not JSON")
    assert rows[4].error.startswith("list.jsonl:5: not a JSON object")
    assert rows[5].error == "list.jsonl:6: no path"
    bad = tmp_path / "bad.csv"
    bad.write_text("file,domain\na.obj,octa\n")
    with pytest.raises(ValueError, match=r"bad.csv:1: the header names no 'path' column"):
        batch_manifest.read_inputs(bad, tmp_path / "out", {})
    bad.write_text("path,domian\na.obj,octa\n")
    with pytest.raises(ValueError, match=r"unknown column 'domian'"):
        batch_manifest.read_inputs(bad, tmp_path / "out", {})


def test_directory_scan_skips_the_output(tmp_path):
    for f in ["b.obj", "a/x.OFF", "a/notes.txt", "out/old.obj", ".hidden/y.obj"]:
        (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / f).write_text("")
    rows = batch_manifest.read_inputs(tmp_path, tmp_path / "out", {})
    assert [r.name for r in rows] == ["a/x", "b"]


def test_store_commit_replaces_and_journal_survives_a_torn_line(tmp_path):
    s = batch_store.OutputStore(tmp_path / "out")
    s.open()
    with pytest.raises(OSError, match="in use by another globe batch run"):
        batch_store.OutputStore(tmp_path / "out").open()
    for version in ("old", "new"):
        t = s.new_temp_dir("x/y")
        (t / "file").write_text(version)
        s.commit("x/y", t, {"name": "x/y", "status": "ok", "variants": []})
        s.append({"name": "x/y", "status": "ok", "v": version})
    assert (tmp_path / "out/x/y/file").read_text() == "new"
    assert s.read_output_record("x/y")["name"] == "x/y"
    s.close()
    with open(tmp_path / "out/results.jsonl", "ab") as f:
        f.write(b'{"name": "x/y", "status": "fai')  # a driver killed mid-write
    s2 = batch_store.OutputStore(tmp_path / "out")
    s2.open()
    assert s2.read_journal()["x/y"]["v"] == "new"
    s2.close()
    assert not (tmp_path / "out/.tmp").exists()


def test_options_key_depends_on_every_option():
    base = batch_manifest.effective_options({}, {})
    keys = {batch_store.options_key(base)}
    for k, v in [("effort", 3), ("n", [64]), ("domain", ["cube"]), ("seed", 2),
                 ("metrics", False), ("hole_weight", 0.5), ("compress", "x")]:
        keys.add(batch_store.options_key({**base, k: v}))
    assert len(keys) == 8


# -- real meshes on a 2-worker local cluster ---------------------------------------------------

@needs_module
def test_subset_outputs_reasons_and_second_run_does_no_work(subset_run):
    r = subset_run
    p, j = r["proc"], r["json"]
    assert p.returncode == 0, p.stderr
    check_results(r["out"], r["inputs"], SUBSET, r["models"])
    assert j["summary"]["computed"] == len(SUBSET) and j["summary"]["workers"] == 2
    assert [x["name"] for x in j["results"]] == sorted(f.rsplit(".", 1)[0] for f in SUBSET)
    before = {f: p.stat().st_mtime_ns for f, p in output_files(r["out"]).items()}
    p2, j2 = run_batch(r["inputs"], "-o", r["out"], *FAST, "--workers", "2")
    assert p2.returncode == 0, p2.stderr
    s = j2["summary"]
    assert (s["computed"], s["cached"], s["workers"]) == (0, len(SUBSET), 0)
    assert {f: p.stat().st_mtime_ns for f, p in output_files(r["out"]).items()} == before
    check_results(r["out"], r["inputs"], SUBSET, r["models"])


@needs_module
def test_manifest_errors_are_reported_per_row_and_changes_are_redone(tmp_path):
    models = shared_manifest()
    for f in ("knight.obj", "cow.obj"):
        (tmp_path / f).write_bytes((SHARED_MODELS / f).read_bytes())
    man = tmp_path / "list.csv"
    rows = [["path", "name", "domain", "n"],
            ["knight.obj", "k-octa", "octa", "16"],
            ["knight.obj", "k-two", "tetra;cube", "8"],
            ["cow.obj", "", "", ""],
            ["gone.obj", "", "", ""],
            ["knight.obj", "k-bad", "dodeca", ""]]
    with open(man, "w", newline="") as f:
        csv.writer(f).writerows(rows)
    with open(man, "a") as f:
        f.write('"knight.obj,broken\n')
    out = tmp_path / "out"
    p, j = run_batch(man, "-o", out, *FAST, "--workers", "1")
    assert p.returncode == 1 and "3 of 6 meshes did not run" in p.stderr.splitlines()[-1]
    st = {(x["name"] or x["row"]): x for x in results_lines(out)}
    assert {k: v["status"] for k, v in st.items()} == {
        "k-octa": "ok", "k-two": "ok", "cow": "ok", "gone": "missing", "k-bad": "invalid",
        "list.csv:7": "invalid"}
    assert "'dodeca' is not one of" in st["k-bad"]["error"]
    assert [v["dir"] for v in st["k-two"]["variants"]] == ["tetra-8", "cube-8"]
    for d in ("tetra-8", "cube-8"):
        assert (out / "k-two" / d / "geometry.npy").is_file()
    grid = st["k-octa"]["variants"][0]["report"]["grid"]
    assert np.load(out / "k-octa/octa-16/geometry.npy").shape[:2] == (grid["height"],
                                                                       grid["width"])

    # Changes: an output made incomplete, a row's options, an input's content; a stale temp.
    (out / "k-octa" / "batch.json").unlink()
    rows[2][3] = "12"
    with open(man, "w", newline="") as f:
        csv.writer(f).writerows(rows)
        f.write('"knight.obj,broken\n')
    with open(tmp_path / "cow.obj", "a") as f:
        f.write("# same geometry, other bytes\n")
    (out / ".tmp" / "left-by-a-killed-run").mkdir(parents=True)
    p2, j2 = run_batch(man, "-o", out, *FAST, "--workers", "1")
    redone = {x["name"] for x in j2["results"] if x["status"] == "ok" and not x["cached"]}
    assert redone == {"k-octa", "k-two", "cow"}
    assert j2["summary"]["computed"] == 3
    st2 = {(x["name"] or x["row"]): x for x in results_lines(out)}
    assert len(st2) == 6
    assert [v["dir"] for v in st2["k-two"]["variants"]] == ["tetra-12", "cube-12"]
    assert sorted(x.name for x in (out / "k-two").iterdir()) == ["batch.json", "cube-12",
                                                                 "tetra-12"]
    assert st2["cow"]["input_sha256"] != models["cow.obj"]["sha256"]
    assert not (out / ".tmp").exists()


@needs_module
@pytest.mark.skipif(os.environ.get("GLOBE_LONG_TESTS") != "1",
                    reason="every shared model: set GLOBE_LONG_TESTS=1 (CTest label long)")
def test_every_shared_model(tmp_path):
    """The issue's run: every file of the shared models (closed, with holes, not genus 0) on a
    2-worker local cluster, then a second run that does no work."""
    models = shared_manifest()
    files = sorted(models)
    out = tmp_path / "out"
    p, j = run_batch(SHARED_MODELS, "-o", out, *FAST, "--workers", "2", timeout=3600)
    assert p.returncode == 0, p.stderr
    check_results(out, SHARED_MODELS, files, models)
    p2, j2 = run_batch(SHARED_MODELS, "-o", out, *FAST, "--workers", "2")
    assert (j2["summary"]["computed"], j2["summary"]["cached"]) == (0, len(files))


@needs_module
def test_batch_output_equals_a_direct_remesh(subset_run):
    """What a worker wrote for knight is what globe.remesh computes in this process."""
    image = globe.remesh(str(subset_run["inputs"] / "knight.obj"), domain="octa", n=16,
                         effort=0, samples=20000)
    G = np.load(subset_run["out"] / "knight" / "octa-16" / "geometry.npy")
    assert G.dtype == image.positions.dtype and np.array_equal(G, image.positions)
    rec = json.loads((subset_run["out"] / "knight" / "batch.json").read_text())
    assert rec["variants"][0]["report"]["psnr_db"] == pytest.approx(image.psnr_db, abs=0)


def test_cli_hands_batch_over_to_the_package_next_to_it(tmp_path):
    """`globe batch` (C++) runs this package's runner, found from the executable's location
    (PYTHONPATH cleared), and its errors are one line with exit status 1."""
    exe = os.environ.get("GLOBE_CLI")
    if not exe or not pathlib.Path(exe).exists():
        pytest.skip("the globe CLI is not built (set GLOBE_CLI)")
    if not (pathlib.Path(exe).resolve().parent.parent / "python" / "globe" / "batch.py").exists():
        pytest.skip("GLOBE_CLI is not in a build tree with the package in ../python")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    h = subprocess.run([exe, "batch", "--help"], capture_output=True, text=True, env=env)
    assert h.returncode == 0 and h.stdout.startswith("usage: globe batch "), h.stderr
    assert "--scheduler" in h.stdout and "--threads-per-worker" in h.stdout
    e = subprocess.run([exe, "batch", str(tmp_path / "nothing"), "-o", str(tmp_path / "o")],
                       capture_output=True, text=True, env=env)
    assert e.returncode == 1
    assert e.stderr == f"globe: error: {tmp_path / 'nothing'}: no such file or folder; pass a " \
                       f"folder of meshes or a manifest (.csv, .jsonl)\n"
    u = subprocess.run([exe, "batch", str(tmp_path)], capture_output=True, text=True, env=env)
    assert u.returncode == 1 and u.stderr.count("\n") == 1 and "-o/--output" in u.stderr
