"""parametrize, remesh, lod, compare, info and domain against independent computations and
against the CLI's files (byte for byte)."""

import json

import numpy as np
import pytest

import globe
from conftest import cli_error, icosphere, run_cli, spherical_area, torus, write_obj

N = 32  # small images keep the suite fast; the equalities do not depend on n
SAMPLES = 20000


@pytest.fixture(scope="module")
def spot_param(spot_path):
    return globe.parametrize(spot_path)


@pytest.fixture(scope="module")
def spot_octa(spot_path):
    return globe.remesh(spot_path, domain="octa", n=N, samples=SAMPLES)


@pytest.fixture(scope="module")
def cli_octa(spot_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_octa")
    run_cli("remesh", spot_path, "--domain", "octa", "-n", N, "-o", out, "--samples", SAMPLES, "-q")
    return out


def test_parametrization_is_an_embedding(spot_param):
    S = spot_param.sphere_points
    V, F = spot_param.mesh
    assert S.shape == V.shape and S.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(S, axis=1), 1.0, atol=1e-12)
    det = np.einsum("ij,ij->i", S[F[:, 0]], np.cross(S[F[:, 1]], S[F[:, 2]]))
    assert (det > 0).all()
    assert spherical_area(S, F) == pytest.approx(4 * np.pi, rel=1e-9)
    assert spot_param.flipped_triangles == 0 and spot_param.converged
    assert 0.5 < spot_param.stretch_efficiency <= 1.0
    assert spot_param.sphere_points.base is spot_param


def test_parametrization_matches_the_cli(spot_param, spot_path, tmp_path):
    run_cli("param", spot_path, "-o", tmp_path / "spot", "-q")
    ply = globe.read_mesh(tmp_path / "spot.ply")
    p = ply.vertex_properties
    S = np.stack([p["sx"], p["sy"], p["sz"]], 1)
    # PREFIX.ply stores float32 properties.
    np.testing.assert_allclose(S, spot_param.sphere_points, atol=1e-7, rtol=0)


def test_remesh_positions_equal_the_cli_geometry_npy(spot_octa, cli_octa):
    npy = np.load(cli_octa / "geometry.npy")
    assert spot_octa.positions.dtype == npy.dtype == np.float32
    assert spot_octa.positions.shape == npy.shape == (2 * N + 1, 2 * N + 1, 3)
    assert spot_octa.positions.tobytes() == npy.tobytes()


def test_remesh_mesh_equals_the_cli_remesh(spot_octa, cli_octa):
    cli = globe.read_mesh(cli_octa / "remesh.ply")
    V, F = spot_octa.mesh()
    np.testing.assert_array_equal(F, cli.F)
    np.testing.assert_allclose(V, cli.V, atol=1e-6, rtol=0)  # PLY stores float32


def test_remesh_statistics_match_the_cli_report(spot_octa, cli_octa):
    report = json.loads((cli_octa / "report.json").read_text())
    assert spot_octa.stretch_efficiency_dm == report["stretch_efficiency_dm"]
    assert spot_octa.psnr_db == report["psnr_db"]
    assert spot_octa.invalid_samples == report["invalid_samples"] == 0


def test_remesh_is_closed_genus0_with_the_octahedron_counts(spot_octa):
    V, F = spot_octa.mesh()
    assert V.dtype == np.float64 and F.dtype == np.int32
    info = globe.info(V, F)
    assert info.closed_genus0
    assert info.vertices == 4 * N * N + 2 and info.faces == 8 * N * N


def test_image_arrays_are_views_of_the_image(spot_octa):
    a, b = spot_octa.positions, spot_octa.positions
    assert np.shares_memory(a, b) and a.base is spot_octa and not a.flags.writeable
    V1, _ = spot_octa.mesh()
    V2, _ = spot_octa.mesh()
    assert np.shares_memory(V1, V2) and V1.base is spot_octa
    assert spot_octa.mask.dtype == np.bool_ and spot_octa.mask.shape == (2 * N + 1, 2 * N + 1)
    assert spot_octa.mask.all()
    assert spot_octa.normals.shape == (2 * N + 1, 2 * N + 1, 3) and spot_octa.normals.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(spot_octa.normals, axis=-1), 1, atol=1e-5)


def test_image_samples_are_the_remesh_vertices(spot_octa):
    # The remesh welds the grid's duplicate samples: every sample is one of its vertices.
    V, _ = spot_octa.mesh()
    P = spot_octa.positions.reshape(-1, 3).astype(np.float64)
    d2 = ((P[:, None, :] - V[None, :, :]) ** 2).sum(-1).min(1)
    assert np.sqrt(d2.max()) < 1e-6 * np.linalg.norm(V.max(0) - V.min(0))
    assert len(V) <= len(P)


@pytest.mark.parametrize(
    "domain, shape, vertices",
    [("tetra", (9, 16, 3), 2 * 64 + 2), ("cube", (6, 9, 9, 3), 6 * 64 + 2),
     ("flat-octa", (17, 17, 3), 4 * 64 + 2)],
)
def test_domains_shapes_and_counts(spot_param, domain, shape, vertices):
    img = globe.remesh(spot_param.mesh, sphere_points=spot_param.sphere_points, domain=domain,
                       n=8, metrics=False)
    assert img.positions.shape == shape and img.domain == domain and img.n == 8
    V, F = img.mesh()
    info = globe.info(V, F)
    assert info.closed_genus0 and info.vertices == vertices
    assert img.psnr_db is None  # metrics=False


def test_cube_positions_equal_the_cli(spot_path, tmp_path):
    run_cli("remesh", spot_path, "--domain", "cube", "-n", 8, "-o", tmp_path, "--no-metrics", "-q")
    img = globe.remesh(spot_path, domain="cube", n=8, metrics=False)
    npy = np.load(tmp_path / "geometry.npy")
    assert npy.shape == (6, 9, 9, 3) and img.positions.tobytes() == npy.tobytes()


def test_remesh_of_a_parametrization_equals_the_full_job(spot_param, spot_octa):
    img = globe.remesh(spot_param.mesh, sphere_points=spot_param.sphere_points, n=N, metrics=False)
    assert img.positions.tobytes() == spot_octa.positions.tobytes()


def test_default_n_is_the_papers_size(spot_param):
    img = globe.remesh(spot_param.mesh, sphere_points=spot_param.sphere_points, domain="cube",
                       metrics=False, split="domain", optimize_orientation=False)
    assert img.n == 104 and img.positions.shape == (6, 105, 105, 3)


def test_lod_levels_equal_the_cli_lod(spot_octa, cli_octa, tmp_path):
    levels = globe.lod(spot_octa)
    assert [l.n for l in levels] == [32, 16, 8, 4, 2, 1]
    coarsest = levels[-1].mesh()
    assert coarsest[0].shape == (6, 3) and coarsest[1].shape == (8, 3)
    run_cli("lod", cli_octa, "-o", tmp_path, "-q")
    for level in levels:
        npy = np.load(tmp_path / f"n{level.n}" / "geometry.npy")
        assert level.positions.tobytes() == npy.tobytes()
        assert globe.info(*level.mesh()).closed_genus0
    # Level n/2 is the image subsampled by 2.
    np.testing.assert_array_equal(levels[1].positions, spot_octa.positions[::2, ::2])


def test_lod_needs_a_power_of_two(spot_param):
    img = globe.remesh(spot_param.mesh, sphere_points=spot_param.sphere_points, n=6, metrics=False)
    with pytest.raises(ValueError, match="power of two"):
        globe.lod(img)


def test_save_writes_the_cli_files(spot_octa, cli_octa, tmp_path):
    spot_octa.save(tmp_path)
    for name in ("geometry.npy", "diagonals.npy"):
        assert (tmp_path / name).read_bytes() == (cli_octa / name).read_bytes(), name
    assert (tmp_path / "remesh.obj").read_bytes() == (cli_octa / "remesh.obj").read_bytes()
    assert json.loads((tmp_path / "report.json").read_text())["n"] == N


def test_read_geometry_image_of_the_cli_folder(spot_octa, cli_octa):
    img = globe.read_geometry_image(cli_octa)
    assert (img.domain, img.n, img.split) == ("octa", N, spot_octa.split)
    assert img.positions.tobytes() == np.load(cli_octa / "geometry.npy").tobytes()
    np.testing.assert_array_equal(img.mask, spot_octa.mask)
    np.testing.assert_array_equal(img.mesh()[1], spot_octa.mesh()[1])  # same diagonals
    assert img.report == json.loads((cli_octa / "report.json").read_text())
    assert img.stretch_efficiency_dm is None and img.positions.base is img


def test_saved_image_reads_back_identically(spot_octa, tmp_path):
    spot_octa.save(tmp_path)
    img = globe.read_geometry_image(tmp_path)
    assert img.positions.tobytes() == spot_octa.positions.tobytes()
    assert img.normals.tobytes() == spot_octa.normals.tobytes()
    assert [l.positions.tobytes() for l in globe.lod(img)] == \
        [l.positions.tobytes() for l in globe.lod(spot_octa)]


def test_read_geometry_image_errors(tmp_path):
    with pytest.raises(OSError, match="report.json"):
        globe.read_geometry_image(tmp_path)


def test_info_counts_independently():
    V, F = icosphere(2)
    i = globe.info(V, F)
    edges = {tuple(sorted(e)) for t in F for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
    assert (i.vertices, i.faces, i.edges) == (len(V), len(F), len(edges))
    assert i.euler_characteristic == 2 and i.genus == 0 and i.closed_genus0
    t = globe.info(*torus())
    assert t.genus == 1 and not t.closed_genus0 and t.euler_characteristic == 0


def test_compare_of_concentric_spheres():
    V, F = icosphere(3)
    r = globe.compare((V, F), (1.1 * V, F), samples=20000)
    # Flat triangles sit slightly inside their sphere: the distance is 0.1 up to the chord sag.
    assert r.rms_a_to_b == pytest.approx(0.1, rel=0.02)
    assert r.hausdorff == pytest.approx(0.1, rel=0.1)
    assert r.bbox_diagonal == pytest.approx(np.linalg.norm(V.max(0) - V.min(0)))
    same = globe.compare((V, F), (V, F), samples=1000)
    assert same.rms_symmetric < 1e-12 and same.psnr_db > 250


def test_compare_matches_the_cli(spot_octa, cli_octa, spot_path):
    r = globe.compare(spot_path, cli_octa / "remesh.obj", samples=SAMPLES, seed=3)
    cli = json.loads(run_cli("compare", spot_path, cli_octa / "remesh.obj", "--samples", SAMPLES,
                             "--seed", 3, "--json", "-q").stdout)
    assert r.psnr_db == cli["psnr_db"] and r.hausdorff == cli["hausdorff"]


def test_domain_tessellation_and_efficiency(tmp_path):
    d = globe.domain("octa", n=8)
    S, T = d.mesh()
    assert T.shape == (8 * 64, 3) and S.shape == (4 * 64 + 2, 3)
    np.testing.assert_allclose(np.linalg.norm(S, axis=1), 1, atol=1e-12)
    assert spherical_area(S, T) == pytest.approx(4 * np.pi, rel=1e-9)
    g = globe.domain("octa", n=8, map="gnomonic")
    assert 0 < g.efficiency < d.efficiency <= 1
    cli = json.loads(run_cli("domains", "--domain", "octa", "-n", 8, "-o", tmp_path / "d.obj",
                             "--json").stdout)
    assert cli["efficiency"] == d.efficiency


def test_open_input_is_closed_like_the_cli(tmp_path):
    V, F = icosphere(2)
    path = str(write_obj(tmp_path / "open.obj", V, F[1:]))  # one face removed: a 3-edge hole
    p = globe.parametrize(path, effort=0)
    assert p.mesh.n_faces > len(F) - 1 and p.mesh.hole_faces.sum() == p.mesh.n_faces - (len(F) - 1)
    assert globe.info(p.mesh).closed_genus0
    run_cli("remesh", path, "-n", 8, "-o", tmp_path / "cli", "--no-metrics", "-q")
    img = globe.remesh(path, n=8, metrics=False)
    assert img.positions.tobytes() == np.load(tmp_path / "cli" / "geometry.npy").tobytes()


def without_timings(report):
    return {k: v for k, v in report.items() if k not in ("seconds", "outputs", "input")}


def test_remesh_report_is_the_cli_report(spot_octa, cli_octa):
    cli = json.loads((cli_octa / "report.json").read_text())
    assert spot_octa.report.keys() == cli.keys()
    assert without_timings(spot_octa.report) == without_timings(cli)
    assert spot_octa.report["seconds"].keys() == cli["seconds"].keys()


def test_parametrize_report_is_the_cli_report(spot_param, spot_path, tmp_path):
    cli = json.loads(run_cli("param", spot_path, "-o", tmp_path / "p", "--json", "-q").stdout)
    mine = spot_param.report
    assert mine.keys() == cli.keys()
    for key in ("stretch_efficiency", "vertices", "faces", "flipped_triangles", "effort"):
        assert mine[key] == cli[key], key


def test_info_report_is_the_cli_report(spot_path):
    cli = json.loads(run_cli("info", spot_path, "--json", "-q").stdout)
    mine = globe.info(spot_path).report
    assert mine.keys() == cli.keys()
    drop = ("read_seconds", "analysis_seconds")
    assert {k: v for k, v in mine.items() if k not in drop} == \
        {k: v for k, v in cli.items() if k not in drop}


def test_compare_report_is_the_cli_report(spot_path, tmp_path):
    run_cli("remesh", spot_path, "-n", 8, "-o", tmp_path / "r", "--no-metrics", "-q")
    remesh = tmp_path / "r" / "remesh.ply"
    cli = json.loads(run_cli("compare", spot_path, remesh, "--samples", 5000, "--json",
                             "-q").stdout)
    mine = globe.compare(str(spot_path), str(remesh), samples=5000).report
    assert mine.keys() == cli.keys()
    assert {k: v for k, v in mine.items() if k != "seconds"} == \
        {k: v for k, v in cli.items() if k != "seconds"}


def test_pins_land_exactly_and_match_the_cli(spot_param, spot_path, tmp_path):
    # Targets: the free map's points of three vertices turned by 0.3 rad about z, which a rigid
    # turn of the whole map meets, so the constraint is feasible whatever the optimizer does.
    c, s = np.cos(0.3), np.sin(0.3)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    pinned = [0, 700, 2000]
    targets = spot_param.sphere_points[pinned] @ R.T
    pins = tmp_path / "pins.txt"
    pins.write_text("".join(f"v {v} {t[0]!r} {t[1]!r} {t[2]!r}\n" for v, t in zip(pinned, targets)))
    param = globe.parametrize(spot_path, pin=pins)
    S = param.sphere_points
    V, F = param.mesh
    np.testing.assert_allclose(S[pinned], targets / np.linalg.norm(targets, axis=1)[:, None],
                               atol=1e-9, rtol=0)
    det = np.einsum("ij,ij->i", S[F[:, 0]], np.cross(S[F[:, 1]], S[F[:, 2]]))
    assert (det > 0).all()
    cli = json.loads(run_cli("param", spot_path, "-o", tmp_path / "p", "--pin", pins, "--json",
                             "-q").stdout)
    assert param.report["pin"].keys() == cli["pin"].keys()
    assert param.report["pin"]["pins"] == cli["pin"]["pins"]
    assert [p["vertex"] for p in cli["pin"]["pins"]] == pinned
    assert param.report["stretch_efficiency"] == cli["stretch_efficiency"]


def test_bad_pin_file_raises_the_cli_message(spot_path, tmp_path):
    pins = tmp_path / "pins.txt"
    pins.write_text("v 1000000 0 0 1\n")
    with pytest.raises(ValueError) as e:
        globe.parametrize(spot_path, pin=pins)
    assert str(e.value) == cli_error("param", spot_path, "-o", tmp_path / "p", "--pin", pins, "-q")
    assert "out of range" in str(e.value)
