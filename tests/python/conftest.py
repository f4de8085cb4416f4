"""Fixtures of the Python suite: procedural meshes built here with numpy (independent of the
library), the shipped spot, and the CLI binary (GLOBE_CLI, set by CTest) to compare against."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(os.environ.get("GLOBE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SPOT = ROOT / "data" / "spot.obj"
SHARED_MODELS = ROOT.parent.parent / "shared" / "models"
if not SHARED_MODELS.is_dir():
    SHARED_MODELS = pathlib.Path("/work/shared/models")


def cli_path():
    path = os.environ.get("GLOBE_CLI")
    if path and pathlib.Path(path).exists():
        return path
    candidate = ROOT / "build" / "bin" / "globe"
    return str(candidate) if candidate.exists() else None


def run_cli(*args, check=True):
    """Runs `globe ARGS...`; returns the CompletedProcess (text mode)."""
    exe = cli_path()
    if exe is None:
        pytest.skip("the globe CLI is not built (set GLOBE_CLI)")
    proc = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"globe {' '.join(map(str, args))} failed: {proc.stderr}")
    return proc


def cli_error(*args):
    """The one-line message `globe ARGS...` prints after 'globe: error: '."""
    proc = run_cli(*args, check=False)
    assert proc.returncode == 1, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert lines[-1].startswith("globe: error: "), proc.stderr
    return lines[-1][len("globe: error: "):]


def octahedron():
    V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                  [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]], np.int64)
    return V, F


def icosphere(k=1):
    """Unit icosphere with k midpoint subdivisions (outward CCW faces)."""
    t = (1 + 5 ** 0.5) / 2
    V = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    V = [np.array(v, float) / np.linalg.norm(v) for v in V]
    for _ in range(k):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                m = V[a] + V[b]
                V.append(m / np.linalg.norm(m))
                mid[key] = len(V) - 1
            return mid[key]

        G = []
        for a, b, c in F:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            G += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = G
    return np.array(V), np.array(F, np.int32)


def torus(n=12, m=8, R=1.0, r=0.35):
    """Genus-1 torus, n × m quads split into triangles."""
    u, v = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = 2 * np.pi * u / n, 2 * np.pi * v / m
    V = np.stack([(R + r * np.cos(b)) * np.cos(a), (R + r * np.cos(b)) * np.sin(a),
                  r * np.sin(b)], -1).reshape(-1, 3)
    idx = lambda i, j: (i % n) * m + (j % m)  # noqa: E731
    F = []
    for i in range(n):
        for j in range(m):
            F += [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)],
                  [idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]]
    return V, np.array(F, np.int32)


def write_obj(path, V, F):
    with open(path, "w") as f:
        for v in V:
            f.write("v %r %r %r\n" % tuple(float(x) for x in v))
        for t in F:
            f.write("f %d %d %d\n" % tuple(int(i) + 1 for i in t))
    return path


def spherical_area(S, F):
    """Σ signed spherical triangle areas (Van Oosterom–Strackee), 4π for an embedding."""
    a, b, c = S[F[:, 0]], S[F[:, 1]], S[F[:, 2]]
    num = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = 1 + np.einsum("ij,ij->i", a, b) + np.einsum("ij,ij->i", b, c) + np.einsum("ij,ij->i", c, a)
    return float(np.sum(2 * np.arctan2(num, den)))


@pytest.fixture(scope="session")
def spot_path():
    if not SPOT.exists():
        pytest.skip(f"{SPOT} not found")
    return SPOT
