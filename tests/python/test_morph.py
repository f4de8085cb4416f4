"""globe.morph and globe.align: the morph of `globe morph` (its --json report key for key, its
one-line errors as ValueError), numpy views of the blend, and an alignment that recovers a
rotation made here with numpy."""

import json

import numpy as np
import pytest

import globe
from conftest import cli_error, icosphere, run_cli, write_obj


def bumpy(variant):
    V, F = icosphere(2)
    x, y, z = V[:, 0], V[:, 1], V[:, 2]
    r = 1 + 0.25 * x + 0.15 * y * z + 0.08 * np.sin(3 * y + variant) + 0.05 * variant * z
    return V * r[:, None], F


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    d = tmp_path_factory.mktemp("morph")
    a = write_obj(d / "a.obj", *bumpy(0))
    b = write_obj(d / "b.obj", *bumpy(1))
    return d, a, b


FAST = dict(n=8, effort=0, frames=3, threads=1)
FAST_CLI = ["-n", "8", "--effort", "0", "--frames", "3", "--threads", "1"]


def without_seconds(x):
    if isinstance(x, dict):
        return {k: without_seconds(v) for k, v in x.items() if not k.startswith("seconds")}
    if isinstance(x, list):
        return [without_seconds(v) for v in x]
    return x


def assert_close(a, b, path=""):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            assert_close(a[k], b[k], path + "/" + k)
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12), path
    else:
        assert a == b, path


def test_report_equals_the_cli_json(pair):
    d, a, b = pair
    cli = json.loads(run_cli("morph", a, b, *FAST_CLI, "-o", d / "cli", "--json", "-q").stdout)
    m = globe.morph([a, b], output=d / "py", **FAST)
    assert_close(without_seconds(m.report), without_seconds(cli))
    assert (d / "py" / "strip.png").exists() and m.files[-1] == "report.json"
    on_disk = json.loads((d / "py" / "report.json").read_text())
    assert_close(without_seconds(on_disk), without_seconds(m.report))


def test_positions_are_views_and_blends_are_the_weighted_sums(pair):
    d, a, b = pair
    m = globe.morph([a, globe.Mesh(*bumpy(1))], **FAST)
    k, nv, _ = m.positions.shape
    assert k == 2 and m.n_models == 2 and nv == m.report["remesh_vertices"]
    assert not m.positions.flags.writeable
    assert m.F.min() == 0 and m.F.max() == nv - 1
    mid = m.mesh(0.5)
    assert np.allclose(mid.V, 0.5 * (m.positions[0] + m.positions[1]), atol=1e-12)
    w = m.mesh([0.25, 0.75])
    assert np.allclose(w.V, 0.25 * m.positions[0] + 0.75 * m.positions[1], atol=1e-12)
    # Model 1 placed at model 0's centroid and RMS radius (measured here over the remesh).
    def centroid(P):
        t = P[m.F]
        area = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
        return (area[:, None] * t.mean(1)).sum(0) / area.sum()
    assert np.allclose(centroid(m.positions[1]), centroid(m.positions[0]), atol=2e-2)
    assert [s.shape for s in m.sphere_points] == [(len(bumpy(0)[0]), 3)] * 2
    with pytest.raises(ValueError, match="1 weights for 2 models"):
        m.mesh([1.0])


def test_errors_carry_the_cli_message(pair, tmp_path):
    d, a, b = pair
    (tmp_path / "a.txt").write_text("v 0\nv 1\n")
    (tmp_path / "b.txt").write_text("v 0\n")
    args = [a, b, *FAST_CLI, "-o", tmp_path / "out", "--features", tmp_path / "a.txt",
            tmp_path / "b.txt"]
    message = cli_error("morph", *args)
    assert "lists 1 features but" in message
    with pytest.raises(ValueError) as e:
        globe.morph([a, b], features=[tmp_path / "a.txt", tmp_path / "b.txt"], **FAST)
    assert str(e.value) == message
    with pytest.raises(ValueError, match="features 0 and 1 are both vertex 3"):
        globe.morph([a, b], features=[[3, 3], [1, 2]], **FAST)
    with pytest.raises(OSError):
        globe.morph([a, tmp_path / "missing.obj"], **FAST)
    with pytest.raises(ValueError, match="align: 'auto', 'none'"):
        globe.morph([a, b], align="sideways", **FAST)


def test_geometry_image_folders_of_different_n_are_refused_like_the_cli(pair):
    d, a, b = pair
    run_cli("remesh", a, "-n", "8", "--effort", "0", "-o", d / "ga", "-q")
    run_cli("remesh", b, "-n", "16", "--effort", "0", "-o", d / "gb", "-q")
    message = cli_error("morph", d / "ga", d / "gb", "-o", d / "gout")
    assert message == (f"morph: {d / 'gb'} is a geometry image over octa n=16 but {d / 'ga'} is "
                       f"over octa n=8; remesh both over one domain and n (globe remesh MODEL "
                       f"--domain octa -n 8 -o DIR)")
    with pytest.raises(ValueError) as e:
        globe.morph([d / "ga", d / "gb"])
    assert str(e.value) == message
    run_cli("remesh", b, "-n", "8", "--effort", "0", "-o", d / "gb8", "-q")
    m = globe.morph([d / "ga", d / "gb8"], frames=2)
    assert m.n == 8 and m.report["models"][1]["input"] == "geometry-image folder (input.ply)"
    m = globe.morph([d / "ga", d / "gb8"], frames=2, align="none")
    assert m.report["models"][1]["input"] == "geometry image"
    assert m.report["align"] == "none (geometry images)" and m.report["frames"] == 2


def test_progress_names_each_model_and_can_cancel(pair):
    d, a, b = pair
    stages = []
    globe.morph([a, b], progress=lambda s, f: stages.append(s), **FAST)
    assert "param 1/2" in stages and "param 2/2" in stages and "align 1/1" in stages
    assert stages[-1] == "sample"  # no output folder: nothing written
    with pytest.raises(globe.Cancelled):
        globe.morph([a, b], progress=lambda s, f: False, **FAST)


def test_parametrizations_are_reused():
    pa = globe.parametrize(globe.Mesh(*bumpy(0)), effort=0)
    pb = globe.parametrize(globe.Mesh(*bumpy(1)), effort=0)
    m = globe.morph([pa, pb], n=8, frames=2)
    # Model 0's map is the given one, untouched; model 1's is turned by the alignment only.
    assert np.array_equal(m.sphere_points[0], pa.sphere_points)
    assert m.report["models"][0]["stretch_efficiency_free"] == pytest.approx(pa.stretch_efficiency,
                                                                            rel=1e-9)
    assert np.allclose(np.linalg.norm(m.sphere_points[1], axis=1), 1.0)
    assert m.report["models"][1]["alignment_residual"] <= \
        m.report["models"][1]["alignment_residual_identity"]


def test_align_recovers_a_rotation_made_here():
    p = globe.parametrize(globe.Mesh(*bumpy(0)), effort=0)
    S = np.asarray(p.sphere_points)
    # b's map is a's turned by Q^T (rows: S @ Q), so the alignment must return R = Q^T.
    angle, axis = 0.9, np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    Q = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    r = globe.align(p, (p.mesh, S @ Q))
    w, x, y, z = r.rotation
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert np.abs(R - Q.T).max() < 1e-6
    assert r.residual < 1e-12 < r.residual_identity
    assert np.abs(np.asarray(r.sphere_points) - S).max() < 1e-6
    with pytest.raises(TypeError, match="Parametrization"):
        globe.align(p, 3)
