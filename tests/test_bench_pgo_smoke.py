"""A smoke run of the pose-graph benchmark (bench/pgo.py --quick) on tiny generated graphs,
so the script cannot rot, and a check of its independent cost function against GTSAM's
own error. Timings are printed, never asserted."""

from __future__ import annotations

import importlib.util
import io
import json
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"

needs_gtsam = pytest.mark.skipif(
    importlib.util.find_spec("gtsam") is None, reason="gtsam (a bench extra) not installed"
)
needs_peers = pytest.mark.skipif(
    importlib.util.find_spec("gtsam") is None or importlib.util.find_spec("g2opy") is None,
    reason="gtsam and g2opy (bench extras) not installed",
)


def in_child(script: str, *args: str) -> object:
    """Run ``script`` (which prints one JSON value) in a fresh interpreter and return the value.

    GTSAM stays out of pytest's process: a child process inherits its resident size
    as ``ru_maxrss``, which tests/test_defects.py bounds."""
    p = subprocess.run(
        [sys.executable, "-c", script, *args], capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def load(name: str = "bench_pgo") -> ModuleType:
    """bench/pgo.py imported as the module ``name``."""
    spec = importlib.util.spec_from_file_location(name, BENCH / "pgo.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # dataclasses look their module up while the class is built
    spec.loader.exec_module(mod)
    return mod


def _text(tag: str, cols: np.ndarray, int_cols: int) -> str:
    buf = io.StringIO()
    fmt = [tag + " %d"] + ["%d"] * (int_cols - 1) + ["%.17g"] * (cols.shape[1] - int_cols)
    np.savetxt(buf, cols, fmt=" ".join(fmt))
    return buf.getvalue()


def _quat(axis_angle: np.ndarray) -> np.ndarray:
    """Unit quaternions [x, y, z, w] of rotation vectors (plain NumPy)."""
    a = np.linalg.norm(axis_angle, axis=1, keepdims=True)
    return np.concatenate([np.sinc(a / (2 * np.pi)) / 2 * axis_angle, np.cos(a / 2)], axis=1)


def write_se2(path: Path, n: int = 12, seed: int = 1) -> None:
    """A noisy square-ish SE2 loop: odometry edges and loop closures, diagonal information."""
    rng = np.random.default_rng(seed)
    ids = np.arange(n)
    v = np.column_stack([ids, rng.normal(0, 1, (n, 2)), rng.uniform(-3, 3, n)])
    i = np.concatenate([ids[:-1], [0, 2, 5]])
    j = np.concatenate([ids[1:], [n - 1, 9, 11]])
    z = rng.normal(0, 0.5, (i.size, 3))
    info = np.tile([100.0, 0.5, 0.0, 80.0, 0.0, 400.0], (i.size, 1))
    (path).write_text(
        _text("VERTEX_SE2", v, 1) + _text("EDGE_SE2", np.column_stack([i, j, z, info]), 2)
    )


def write_se3(path: Path, n: int = 10, seed: int = 2) -> None:
    """A random SE3 graph with odometry and loop closures, dense SPD information."""
    rng = np.random.default_rng(seed)
    ids = np.arange(n)
    v = np.column_stack([ids, rng.normal(0, 1, (n, 3)), _quat(rng.normal(0, 1, (n, 3)))])
    i = np.concatenate([ids[:-1], [0, 3]])
    j = np.concatenate([ids[1:], [n - 1, 8]])
    m = i.size
    z = np.column_stack([rng.normal(0, 0.5, (m, 3)), _quat(rng.normal(0, 0.4, (m, 3)))])
    a = rng.normal(0, 1, (m, 6, 6))
    info = a @ a.transpose(0, 2, 1) + 6 * np.eye(6)
    iu = np.triu_indices(6)
    tri = info[:, iu[0], iu[1]]
    edges = np.column_stack([i, j, z, tri])
    (path).write_text(_text("VERTEX_SE3:QUAT", v, 1) + _text("EDGE_SE3:QUAT", edges, 2))


@pytest.fixture
def pgo() -> ModuleType:
    return load()


def test_read_graph_shapes_and_information(tmp_path: Path, pgo: ModuleType) -> None:
    f = tmp_path / "g.g2o"
    write_se3(f)
    g = pgo.read_graph(f)
    assert g.kind == "SE3" and g.x0.shape == (10, 7) and g.z.shape == (11, 7)
    assert g.info.shape == (11, 6, 6)
    np.testing.assert_array_equal(g.info, g.info.transpose(0, 2, 1))
    assert np.all(np.linalg.eigvalsh(g.info) > 0)


def test_read_graph_rejects_a_short_line(tmp_path: Path, pgo: ModuleType) -> None:
    f = tmp_path / "bad.g2o"
    write_se2(f)
    f.write_text(f.read_text() + "EDGE_SE2 0 1 0.5 0.5\n")
    with pytest.raises(ValueError, match="EDGE_SE2"):
        pgo.read_graph(f)


@needs_gtsam
@pytest.mark.parametrize("writer,is3d", [(write_se2, False), (write_se3, True)])
def test_cost_is_twice_gtsam_error(tmp_path: Path, pgo: ModuleType, writer, is3d: bool) -> None:
    """The benchmark's cost Σ eᵀΩe equals 2 × GTSAM's graph.error on GTSAM's own reading
    of the file (Pose3: tangent [ω, v] with readG2o's permuted information)."""
    f = tmp_path / "g.g2o"
    writer(f)
    g = pgo.read_graph(f)
    script = (
        "import sys, json, gtsam\n"
        "graph, initial = gtsam.readG2o(sys.argv[1], sys.argv[2] == '1')\n"
        "print(json.dumps(2 * graph.error(initial)))"
    )
    expected = in_child(script, str(f), "1" if is3d else "0")
    assert pgo.cost(g, g.x0) == pytest.approx(expected, rel=1e-12)
    assert expected > 1.0  # the generated graph is far from its optimum


@needs_peers
@pytest.mark.parametrize("writer", [write_se2, write_se3])
def test_quick_run_prints_a_table(tmp_path: Path, pgo: ModuleType, writer, capsys) -> None:
    f = tmp_path / "tiny.g2o"
    writer(f)
    lines = pgo.main(["--quick", str(f), "--timeout", "120"])
    text = "\n".join(lines)
    assert "### tiny.g2o" in text and "load average" in text
    rows = {ln.split("|")[1].strip(): ln for ln in lines if ln.startswith("| ")}
    assert {"liekit-lm", "gtsam-lm", "g2o-lm"} <= rows.keys()
    cells = [c.strip() for c in rows["gtsam-lm"].split("|")]
    assert cells[-2] == "ok"
    g = pgo.read_graph(f)
    final = float(cells[7])
    # GTSAM's LM lowers the independent cost on a tiny graph
    assert final < pgo.cost(g, g.x0)
    assert "2 × GTSAM error vs this cost" in text


@needs_gtsam
def test_gtsam_pose3_logmap_is_liekit_log_halves_swapped() -> None:
    """GTSAM's Pose3.Logmap is [ω, v]; liekit's SE3 log is [ρ, φ] = [v, ω] (the same full
    SE(3) logarithm), so the benchmark's cost needs no other conversion."""
    import liekit

    rng = np.random.default_rng(5)
    x = liekit.SE3.exp(rng.normal(0, 1.2, (20, 6)))
    mats = x.as_matrix()
    ours = np.asarray(x.log())
    script = (
        "import sys, json, numpy as np, gtsam\n"
        "mats = np.array(json.loads(sys.stdin.read()))\n"
        "print(json.dumps([list(gtsam.Pose3.Logmap(gtsam.Pose3(m))) for m in mats]))"
    )
    p = subprocess.run(
        [sys.executable, "-c", script],
        input=json.dumps(mats.tolist()),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    theirs = np.array(json.loads(p.stdout))
    np.testing.assert_allclose(theirs[:, [3, 4, 5, 0, 1, 2]], ours, rtol=1e-12, atol=1e-12)


@needs_gtsam
def test_gtsam_readg2o_permutes_the_information(tmp_path: Path, pgo: ModuleType) -> None:
    """readG2o turns the file's Ω ([t, q] order) into GTSAM's [ω, v] order: RᵀR = P Ω Pᵀ."""
    f = tmp_path / "g.g2o"
    write_se3(f)
    g = pgo.read_graph(f)
    script = (
        "import sys, json, gtsam\n"
        "graph, _ = gtsam.readG2o(sys.argv[1], True)\n"
        "rs = [graph.at(k).noiseModel().R() for k in (0, 5, 10)]\n"
        "print(json.dumps([(r.T @ r).tolist() for r in rs]))"
    )
    theirs = np.array(in_child(script, str(f)))
    perm = [3, 4, 5, 0, 1, 2]
    for n, k in enumerate((0, 5, 10)):
        np.testing.assert_allclose(theirs[n], g.info[k][np.ix_(perm, perm)], rtol=1e-10)
