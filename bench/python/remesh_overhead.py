#!/usr/bin/env python3
"""Python's overhead over the C++ call on a remesh (issue 15: at most 2 %).

The job is the whole `globe remesh` pipeline on an already read mesh: validation, hole filling,
parametrization, geometry image, remesh, metrics. Two measurements, both in this one process:

  in-call  globe.remesh(mesh) timed around the Python call, against the library job's own wall
           time inside that same call (GeometryImage.seconds, measured in C++ around the library
           calls with the GIL released). The difference is exactly what Python adds: argument
           conversion, the GIL hand-over, the progress bridge, the float32 image and the result
           object, plus touching positions, mesh() and report. Immune to the machine's load,
           since both clocks run over the same seconds.
  A/B      the same job through globe._core._remesh_seconds_cpp (the C++ call, no Python
           between the library calls), alternated with the Python call, medians compared. On a
           shared machine this one carries the load's noise (tens of % when other builds run).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/remesh_overhead.py \\
        /work/shared/models/bunny.obj --repeat 5
"""

import argparse
import statistics
import sys
import time

import globe
from globe import _core


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mesh")
    ap.add_argument("--domain", default="octa")
    ap.add_argument("-n", type=int, default=128)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-metrics", action="store_true")
    a = ap.parse_args()
    metrics = not a.no_metrics
    mesh = globe.read_mesh(a.mesh)

    def python_call():
        t = time.perf_counter()
        image = globe.remesh(mesh, domain=a.domain, n=a.n, metrics=metrics)
        image.positions, image.mesh(), image.report  # what a user touches first
        wall = time.perf_counter() - t
        return wall, image.seconds

    def cpp_call():
        return _core._remesh_seconds_cpp(mesh, a.domain, a.n, metrics)

    python_call()  # warm-up: page cache, domain maps, allocator
    in_call, py_times, cpp_times = [], [], []
    for k in range(a.repeat):
        # Alternate which goes first, so a drift in machine load biases neither side.
        if k % 2:
            cpp_times.append(cpp_call())
        wall, inner = python_call()
        py_times.append(wall)
        if k % 2 == 0:
            cpp_times.append(cpp_call())
        in_call.append(wall / inner - 1)
        print(f"rep {k}: python {wall:.3f} s (library {inner:.3f} s inside, +{1e3 * (wall - inner):.1f} ms"
              f" = {100 * in_call[-1]:+.3f} %), c++ call {cpp_times[-1]:.3f} s", flush=True)
    mp, mc = statistics.median(py_times), statistics.median(cpp_times)
    print(f"{a.mesh} {a.domain} n={a.n} metrics={metrics}, {a.repeat} repetitions:")
    print(f"  in-call overhead: median {100 * statistics.median(in_call):+.3f} %, "
          f"max {100 * max(in_call):+.3f} %")
    print(f"  A/B: median python {mp:.3f} s, c++ {mc:.3f} s, {100 * (mp / mc - 1):+.2f} %; "
          f"min {min(py_times):.3f} / {min(cpp_times):.3f} s, "
          f"{100 * (min(py_times) / min(cpp_times) - 1):+.2f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
