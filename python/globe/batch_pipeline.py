"""The pipeline of one batch mesh (param -> remesh at each domain and size).

Interim implementation over the `globe` CLI (GLOBE_CLI), until the Python module is merged.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

from .batch_job import variant_dir, variants


def _cli() -> str:
    return os.environ.get("GLOBE_CLI", "globe")


def _flags(o: dict[str, Any]) -> list[str]:
    f = ["--effort", str(o["effort"]), "--seed", str(o["seed"]), "--map", o["map"]]
    if o["reproducible"]:
        f.append("--reproducible")
    if o["modulate_metric"]:
        f.append("--modulate-metric")
    if not o["metrics"]:
        f.append("--no-metrics")
    if o["samples"] is not None:
        f += ["--samples", str(o["samples"])]
    if o["keep_orientation"]:
        f.append("--keep-orientation")
    if o["orient_starts"] is not None:
        f += ["--orient-starts", str(o["orient_starts"])]
    if o["split"] is not None:
        f += ["--split", o["split"]]
    if o["largest_component"]:
        f.append("--largest-component")
    if o["repair_degenerate"]:
        f.append("--repair-degenerate")
    if o["hole_weight"] is not None:
        f += ["--hole-weight", repr(o["hole_weight"])]
    return f


def run(path: str, options: dict[str, Any], out: Path, threads: int) -> dict[str, Any]:
    if options.get("compress"):
        raise ValueError("compress: this globe has no compression stage yet")
    out = Path(out)
    result: dict[str, Any] = {"variants": []}
    param = out / "param"
    for i, (domain, n) in enumerate(variants(options)):
        d = out / variant_dir(domain, n)
        cmd = [_cli(), "remesh", path, "--domain", domain, "-o", str(d), "--quiet", "--json",
               *_flags(options)]
        if n:
            cmd += ["-n", str(n)]
        cmd += ["--save-param", str(param)] if i == 0 else ["--param", str(param) + ".ply"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            line = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "no message"
            raise ValueError(line.removeprefix("globe: error: "))
        report = json.loads(p.stdout)
        result["variants"].append({"domain": domain, "n": report["n"],
                                   "dir": variant_dir(domain, n), "report": report})
    if options["save_param"]:
        os.replace(str(param) + ".ply", out / "param.ply")
    else:
        os.remove(str(param) + ".ply")
    return result
