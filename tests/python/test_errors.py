"""Rejections: Python raises ValueError / OSError with exactly the one-line message the CLI
prints after 'globe: error: ', and never crashes."""

import numpy as np
import pytest

import globe
from conftest import cli_error, icosphere, octahedron, torus, write_obj


def two_octahedra():
    V, F = octahedron()
    return np.vstack([V, V + 3]), np.vstack([F, F + 6])


def non_manifold_edge():
    V, F = octahedron()
    return np.vstack([V, [[0.5, 0.5, 2.0]]]), np.vstack([F, [[0, 2, 6]]])


def duplicate_face():
    V, F = octahedron()
    return V, np.vstack([F, F[:1]])


BAD_MESHES = {
    "torus": (torus, "genus 1"),
    "two-components": (two_octahedra, "2 components"),
    "non-manifold": (non_manifold_edge, "non-manifold edge"),
    "duplicate-face": (duplicate_face, "duplicate face"),
}


@pytest.mark.parametrize("name", sorted(BAD_MESHES))
def test_parametrize_rejects_like_the_cli(tmp_path, name):
    make, expected = BAD_MESHES[name]
    path = str(write_obj(tmp_path / f"{name}.obj", *make()))
    with pytest.raises(ValueError) as e:
        globe.parametrize(path)
    assert expected in str(e.value)
    assert str(e.value) == cli_error("param", path, "-o", tmp_path / "out", "-q")


@pytest.mark.parametrize("name", sorted(BAD_MESHES))
def test_remesh_rejects_arrays_with_the_library_message(name):
    make, expected = BAD_MESHES[name]
    with pytest.raises(ValueError) as e:
        globe.remesh(*make(), n=4)
    assert str(e.value).startswith("mesh: ") and expected in str(e.value)


BAD_FILES = {
    "nan.obj": "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n",
    "index.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    "truncated.off": "OFF\n4 4 0\n0 0 0\n1 0 0\n",
    "empty.obj": "",
    "binary.off": "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 \x07\x1b[31m\n",
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_unreadable_files_raise_oserror_like_the_cli(tmp_path, name):
    path = tmp_path / name
    path.write_text(BAD_FILES[name])
    with pytest.raises(OSError) as e:
        globe.read_mesh(str(path))
    message = str(e.value)
    assert "\n" not in message and message.startswith(str(path))
    assert message == cli_error("info", str(path))


def test_missing_file_is_oserror_like_the_cli(tmp_path):
    path = str(tmp_path / "missing.obj")
    with pytest.raises(OSError) as e:
        globe.remesh(path)
    assert str(e.value) == cli_error("remesh", path, "-o", tmp_path / "out", "-q")


@pytest.mark.parametrize(
    "option, cli",
    [({"domain": "dodeca"}, ["--domain", "dodeca"]), ({"map": "mercator"}, ["--map", "mercator"]),
     ({"split": "random"}, ["--split", "random"])],
)
def test_bad_option_names_raise_the_cli_message(tmp_path, spot_path, option, cli):
    with pytest.raises(ValueError) as e:
        globe.remesh(spot_path, **option)
    assert str(e.value) == cli_error("remesh", spot_path, "-o", tmp_path, "-q", *cli)


@pytest.mark.parametrize(
    "kwargs, message",
    [({"n": 5000}, "n: must be in 1..4096"), ({"effort": 9}, "effort: must be in 0..5"),
     ({"samples": 0}, "samples: must be >= 1"), ({"orient_starts": 0}, "orient_starts: must be >= 1")],
)
def test_bad_option_values(kwargs, message):
    with pytest.raises(ValueError, match="^" + message):
        globe.remesh(octahedron(), **kwargs)


def test_sphere_points_are_checked():
    V, F = icosphere(1)
    with pytest.raises(ValueError, match=r"^sphere_points: has 3 rows, expected 42"):
        globe.remesh(V, F, sphere_points=V[:3])
    bad = V.copy()
    bad[5] *= 10
    with pytest.raises(ValueError, match="^sphere_points: row 5 is not a unit vector"):
        globe.remesh(V, F, sphere_points=bad)
    with pytest.raises(ValueError, match="^sphere_points: need the closed genus-0 mesh|^mesh: sphere_points need"):
        globe.remesh(*torus(), sphere_points=np.tile([0.0, 0.0, 1.0], (96, 1)))


def test_parametrize_rejects_bad_method():
    with pytest.raises(ValueError, match="^method: must be 'newton' or 'paper', not 'lbfgs'$"):
        globe.parametrize(octahedron(), method="lbfgs")
