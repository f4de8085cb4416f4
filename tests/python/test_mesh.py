"""globe.Mesh, read_mesh / write_mesh: dtypes, shapes, zero-copy views, round trips and the
ValueError of every kind of bad array."""

import gc

import numpy as np
import pytest

import globe
from conftest import icosphere, octahedron, write_obj


@pytest.mark.parametrize("fdtype", [np.int32, np.int64, np.uint32])
def test_mesh_accepts_integer_faces(fdtype):
    V, F = octahedron()
    m = globe.Mesh(V, F.astype(fdtype))
    assert m.V.dtype == np.float64 and m.V.shape == (6, 3)
    assert m.F.dtype == np.int32 and m.F.shape == (8, 3)
    np.testing.assert_array_equal(m.F, F)
    np.testing.assert_array_equal(m.V, V)


def test_mesh_float32_vertices_are_widened_exactly():
    V, F = octahedron()
    V32 = (V * 0.1).astype(np.float32)
    m = globe.Mesh(V32, F)
    assert m.V.dtype == np.float64
    np.testing.assert_array_equal(m.V, V32.astype(np.float64))


def test_mesh_accepts_lists_and_non_contiguous_arrays():
    V, F = octahedron()
    big = np.zeros((6, 6))
    big[:, ::2] = V
    m = globe.Mesh(big[:, ::2], F.tolist())
    np.testing.assert_array_equal(m.V, V)
    assert m.n_vertices == 6 and m.n_faces == 8


def test_mesh_views_share_memory_and_are_read_only():
    m = globe.Mesh(*octahedron())
    a, b = m.V, m.V
    assert np.shares_memory(a, b) and a.base is m and not a.flags.owndata
    assert np.shares_memory(m.F, m.F) and m.F.base is m
    assert not a.flags.writeable and not m.F.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 5.0


def test_mesh_copies_its_input():
    V, F = octahedron()
    m = globe.Mesh(V, F)
    assert not np.shares_memory(m.V, V)
    V[0, 0] = 42.0
    assert m.V[0, 0] == 1.0


def test_view_keeps_the_mesh_alive(spot_path):
    V = globe.read_mesh(spot_path).V
    gc.collect()
    assert V.shape == (2930, 3) and np.isfinite(V).all()


def test_mesh_unpacks_to_v_f():
    V, F = globe.Mesh(*octahedron())
    assert V.shape == (6, 3) and F.shape == (8, 3)


def test_mesh_attributes():
    V, F = octahedron()
    m = globe.Mesh(V, F, normals=V, colors=np.full((6, 3), 0.5), texcoords=V[:, :2], name="oct")
    np.testing.assert_array_equal(m.normals, V)
    assert m.colors.dtype == np.float32 and np.all(m.colors == 0.5)
    np.testing.assert_array_equal(m.texcoords, V[:, :2])
    assert m.name == "oct" and "oct" in repr(m)
    bare = globe.Mesh(V, F)
    assert bare.normals is None and bare.colors is None and bare.texcoords is None
    assert bare.hole_faces is None and bare.read_report is None


@pytest.mark.parametrize(
    "V, F, message",
    [
        (np.zeros((4, 3), np.int64), [[0, 1, 2]], "V: expected a float64 array of shape (n, 3), got dtype int64"),
        (np.zeros((4, 3), complex), [[0, 1, 2]], "V: expected a float64 array of shape (n, 3), got dtype complex128"),
        (np.zeros((4, 2)), [[0, 1, 2]], "V: expected shape (n, 3), got (4, 2)"),
        (np.zeros(12), [[0, 1, 2]], "V: expected shape (n, 3), got (12,)"),
        (np.zeros((4, 3)), np.zeros((1, 3)), "F: expected an int32 or int64 array of shape (m, 3), got dtype float64"),
        (np.zeros((4, 3)), np.zeros((1, 4), np.int32), "F: expected shape (m, 3), got (1, 4)"),
        (np.zeros((4, 3)), [[0, 1, 4]], "F: face 0: vertex index 4 out of range (4 vertices)"),
        (np.zeros((4, 3)), [[0, 1, 2], [0, -1, 2]], "F: face 1: vertex index -1 out of range (4 vertices)"),
        (np.array([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]]), [[0, 1, 2]], "V: vertex 1 has a NaN or infinite coordinate"),
        (np.array([[0, 0, 0], [1, 0, 0], [0, np.inf, 0]]), [[0, 1, 2]], "V: vertex 2 has a NaN or infinite coordinate"),
    ],
)
def test_mesh_rejects_bad_arrays(V, F, message):
    with pytest.raises(ValueError) as e:
        globe.Mesh(V, F)
    assert str(e.value) == message


def test_attribute_arrays_must_have_one_row_per_vertex():
    V, F = octahedron()
    with pytest.raises(ValueError, match=r"^normals: has 5 rows, expected 6 \(one per vertex\)$"):
        globe.Mesh(V, F, normals=V[:5])
    with pytest.raises(ValueError, match=r"^texcoords: expected shape \(n, 2\), got \(6, 3\)$"):
        globe.Mesh(V, F, texcoords=V)


def test_functions_reject_what_is_not_a_mesh():
    with pytest.raises(TypeError, match="mesh: expected a globe.Mesh, a \\(V, F\\) pair or a file path, got int"):
        globe.info(3)


@pytest.mark.parametrize("ext", ["obj", "off", "ply", "stl"])
def test_write_read_round_trip(tmp_path, ext):
    V, F = icosphere(1)
    path = tmp_path / f"ico.{ext}"
    globe.write_mesh(path, V, F)
    m = globe.read_mesh(path)
    if ext == "stl":  # float32 triangles, welded in order of first appearance
        assert m.n_vertices == len(V)
        np.testing.assert_allclose(m.V[m.F], V[F], atol=1e-7, rtol=0)
    else:  # 17 significant digits
        np.testing.assert_array_equal(m.F, F)
        np.testing.assert_array_equal(m.V, V)
    assert m.read_report["format"].startswith(ext)
    assert m.name == f"ico.{ext}" or m.name.endswith(f"ico.{ext}")


def test_binary_ply_round_trip_with_vertex_properties(tmp_path):
    V, F = icosphere(1)
    path = tmp_path / "props.ply"
    q = np.linspace(0, 1, len(V))
    globe.write_mesh(path, globe.Mesh(V, F, normals=V), binary=True, vertex_properties={"q": q})
    m = globe.read_mesh(path)
    assert m.read_report["format"] == "ply-binary-le"
    np.testing.assert_allclose(m.normals, V, atol=1e-6)
    np.testing.assert_allclose(m.vertex_properties["q"], q, atol=1e-6)
    assert m.vertex_properties["q"].base is m


def test_read_mesh_missing_file_is_oserror(tmp_path):
    with pytest.raises(OSError):
        globe.read_mesh(tmp_path / "missing.obj")


def test_write_mesh_unknown_extension_is_valueerror(tmp_path):
    with pytest.raises(ValueError, match="unknown mesh format"):
        globe.write_mesh(tmp_path / "x.xyz", *octahedron())


def test_functions_accept_paths_pairs_and_meshes(tmp_path):
    V, F = icosphere(1)
    path = write_obj(tmp_path / "ico.obj", V, F)
    for arg in (path, str(path), (V, F), globe.Mesh(V, F)):
        assert globe.info(arg).faces == 80
    assert globe.info(V, F).faces == 80
