#!/usr/bin/env python3
"""Python's overhead over the C++ call on a remesh (issue 15: at most 2 %).

Times the same job — read the mesh, validate, close holes, parametrize, remesh with metrics —
through the Python API (globe.read_mesh + globe.remesh, including the numpy views and the report
dict) and through the library call timed inside C++ (globe._core._remesh_seconds_cpp, the same
sequence with no Python in between), alternating the two in one process so that both see the
same caches, CPU frequency and neighbours. Prints every repetition and the ratio of the medians.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/remesh_overhead.py \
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

    def python_call():
        t = time.perf_counter()
        image = globe.remesh(globe.read_mesh(a.mesh), domain=a.domain, n=a.n, metrics=metrics)
        image.positions, image.mesh(), image.report  # what a user touches first
        return time.perf_counter() - t

    def cpp_call():
        t = time.perf_counter()
        inner = _core._remesh_seconds_cpp(a.mesh, a.domain, a.n, metrics)
        return time.perf_counter() - t, inner

    python_call()  # warm-up: page cache, domain maps, allocator
    py_times, cpp_times = [], []
    for k in range(a.repeat):
        # Alternate which goes first, so a drift in machine load biases neither side.
        if k % 2 == 0:
            py_times.append(python_call())
            cpp_times.append(cpp_call()[1])
        else:
            cpp_times.append(cpp_call()[1])
            py_times.append(python_call())
        print(f"rep {k}: python {py_times[-1]:.3f} s  c++ {cpp_times[-1]:.3f} s", flush=True)
    mp, mc = statistics.median(py_times), statistics.median(cpp_times)
    print(f"{a.mesh} {a.domain} n={a.n} metrics={metrics}: median python {mp:.3f} s, "
          f"c++ {mc:.3f} s, overhead {100 * (mp / mc - 1):+.2f} % "
          f"(min {min(py_times):.3f} / {min(cpp_times):.3f} s: {100 * (min(py_times) / min(cpp_times) - 1):+.2f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
