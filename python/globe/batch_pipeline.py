"""The pipeline of one batch mesh, on the globe module: read -> parametrize once -> remesh at
every requested domain and size -> (compress) -> files.

The options are batch_manifest.OPTIONS (the flags of `globe remesh`); each variant's folder
holds what `globe remesh -o DIR` writes (image.save) and its report.json, so a batch output and
a `globe remesh` run on the same input with the same options have the same files.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .batch_job import variant_dir, variants

# Report fields that name files of the worker that made them: left out of the shared record.
_LOCAL_FIELDS = ("input", "outputs")


def _module():
    import globe

    if not hasattr(globe, "remesh"):  # the pure-Python files without the compiled extension
        raise ImportError("the globe package has no compiled extension (globe._core); build "
                          "the globe_python target or install the package")
    return globe


def _kwargs(o: dict[str, Any], threads: int):
    """Keyword arguments of globe.parametrize / globe.remesh; None options keep the module's
    defaults."""
    inputs = {"largest_component": o["largest_component"],
              "repair_degenerate": o["repair_degenerate"]}
    if o["hole_weight"] is not None:
        inputs["hole_weight"] = o["hole_weight"]
    param = {"effort": o["effort"], "reproducible": o["reproducible"], "seed": o["seed"],
             "threads": threads}
    remesh = {"map": o["map"], "metrics": o["metrics"], "seed": o["seed"],
              "optimize_orientation": not o["keep_orientation"], "threads": threads}
    for k in ("samples", "split", "orient_starts"):
        if o[k] is not None:
            remesh[k] = o[k]
    return inputs, param, remesh


def compress_image(image, settings: str, dest: Path) -> dict[str, Any]:
    """The hook of the compression stage: compresses `image` into `dest` with `settings` and
    returns its numbers. Raises ValueError while the module has no compression."""
    globe = _module()
    fn = getattr(globe, "compress", None)
    if fn is None:
        raise ValueError(f"compress {settings!r}: this globe module has no compression stage; "
                         f"build one that has it or drop --compress")
    result = fn(image, settings, dest)  # the stage's entry, once it exists
    return dict(getattr(result, "report", {}) or {})


def _clean(report: dict | None) -> dict:
    return {k: v for k, v in (report or {}).items() if k not in _LOCAL_FIELDS}


def _image_report(image, mesh) -> dict:
    """The image's report (the `globe remesh --json` fields), completed with what every record
    carries (the table and the tests read input_faces, grid and the quality numbers)."""
    r = _clean(image.report)
    shape = image.positions.shape
    r.setdefault("domain", image.domain)
    r.setdefault("n", image.n)
    r.setdefault("input_faces", int(len(mesh.F)))
    r.setdefault("grid", {"width": int(shape[-2]), "height": int(shape[-3]),
                          "charts": int(shape[0]) if len(shape) == 4 else 1})
    for k in ("stretch_efficiency_dm", "stretch_efficiency_ds", "psnr_db", "hausdorff",
              "invalid_samples"):
        r.setdefault(k, getattr(image, k, None))
    return r


def run(path: str, options: dict[str, Any], out: Path, threads: int) -> dict[str, Any]:
    """Runs the pipeline; returns {"param": numbers, "variants": [{domain, n, dir, report}]}.
    Raises ValueError (the input or an option is unusable) or OSError (files)."""
    globe = _module()
    o = options
    inputs, param_kw, remesh_kw = _kwargs(o, threads)
    out = Path(out)
    mesh = globe.read_mesh(path)
    result: dict[str, Any] = {"variants": []}
    param = None
    if not o["modulate_metric"]:
        # One parametrization serves every domain and size (it does not depend on them).
        param = globe.parametrize(mesh, **param_kw, **inputs)
        result["param"] = _clean(param.report) or {
            k: getattr(param, k) for k in ("stretch_efficiency", "rms_stretch", "linf_stretch",
                                           "flipped_triangles", "converged", "seconds")}
    for domain, n in variants(o):
        if param is not None:
            image = globe.remesh(param.mesh, sphere_points=param.sphere_points, domain=domain,
                                 n=n, **remesh_kw)
        else:
            # The D -> M-modulated metric depends on the domain: parametrize for each.
            image = globe.remesh(mesh, domain=domain, n=n, modulate_metric=True, **param_kw,
                                 **inputs, **remesh_kw)
        d = out / variant_dir(domain, n)
        image.save(d)
        report = _image_report(image, param.mesh if param is not None else mesh)
        if o["compress"]:
            report["compress"] = compress_image(image, o["compress"], d)
        (d / "report.json").write_text(json.dumps(report, indent=2, sort_keys=True) + "\n")
        result["variants"].append({"domain": domain, "n": image.n, "dir": d.name,
                                   "report": report})
    if o["save_param"] and param is not None:
        s = param.sphere_points
        globe.write_mesh(out / "param.ply", param.mesh, binary=True,
                         vertex_properties={"sx": s[:, 0], "sy": s[:, 1], "sz": s[:, 2]})
    return result
