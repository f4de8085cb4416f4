#!/usr/bin/env python3
"""Quick start: parametrize spot on the sphere, remesh it over the octahedron, look at the
geometry image and its remesh, and write them out.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/remesh_spot.py [MESH] [OUTDIR]
"""

import pathlib
import sys

import numpy as np

import globe

root = pathlib.Path(__file__).resolve().parents[2]
mesh_path = sys.argv[1] if len(sys.argv) > 1 else root / "data" / "spot.obj"
out = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "spot-octa")

mesh = globe.read_mesh(mesh_path)
print(mesh, "genus", globe.info(mesh).genus)

# One call: validation, hole filling, spherical parametrization (§3), geometry image (§4-5).
image = globe.remesh(mesh, domain="octa", n=64,
                     progress=lambda stage, f: print(f"\r{stage:>10} {100 * f:5.1f} %", end=""))
print()
print(image, "positions", image.positions.shape, image.positions.dtype)
print(f"stretch efficiency D->M {image.stretch_efficiency_dm:.3f}, PSNR {image.psnr_db:.2f} dB")

V, F = image.mesh()                      # the watertight remesh, views of the library's arrays
assert globe.info(V, F).closed_genus0
print("remesh", V.shape, F.shape, "bbox", np.ptp(V, axis=0))

image.save(out)                          # geometry.exr/.npy, normals.exr, remesh.obj, ...
globe.write_mesh(out / "remesh-copy.ply", V, F, binary=True)
print("wrote", out)
