#!/usr/bin/env python3
"""A parametrization reused for every domain, levels of detail, and accuracy.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/parametrize_and_lod.py [MESH]
"""

import pathlib
import sys

import numpy as np

import globe

root = pathlib.Path(__file__).resolve().parents[2]
mesh = globe.read_mesh(sys.argv[1] if len(sys.argv) > 1 else root / "data" / "spot.obj")

param = globe.parametrize(mesh, effort=2)  # M -> S, once
S = param.sphere_points                    # (#V, 3) unit vectors, an embedding
print(f"S->M stretch efficiency {param.stretch_efficiency:.3f}, |s| - 1 at most "
      f"{np.abs(np.linalg.norm(S, axis=1) - 1).max():.1e}")

for domain in globe.DOMAINS:               # the same parametrization over every domain
    image = globe.remesh(param.mesh, sphere_points=S, domain=domain, n=32, samples=100_000)
    print(f"{domain:>9}: image {image.positions.shape}, D->M {image.stretch_efficiency_dm:.3f}, "
          f"PSNR {image.psnr_db:.2f} dB")

octa = globe.remesh(param.mesh, sphere_points=S, domain="octa", n=64, metrics=False)
for level in globe.lod(octa):              # subsampling by 2 down to the octahedron (§6)
    V, F = level.mesh()
    r = globe.compare(mesh, (V, F), samples=50_000)
    print(f"n={level.n:3d}: {len(V):6d} vertices, PSNR {r.psnr_db:6.2f} dB")
