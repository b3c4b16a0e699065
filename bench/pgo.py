#!/usr/bin/env python3
"""Pose-graph optimization: liekit beside GTSAM and g2o on the g2o benchmarks.

For each data set (``intel`` SE(2), ``parking-garage`` and ``sphere2500``
SE(3:QUAT) from ``../shared/data/g2o/``, plus any file given on the command
line) every solver runs **in a fresh Python process**, so a time (from the
launch of the process to the end of the solve, measured by the wall clock)
includes the interpreter's start-up, NumPy and the solver's package, reading
the file and optimizing to convergence; what the process does afterwards
(converting its poses for scoring) is not timed. The import and load times are measured inside
the process and reported beside the total.

Every final estimate is scored with ONE cost function written here, the
issue's (issue 14):

.. math::

    C(X) = \\sum_{(i, j)} e_{ij}^T \\Omega_{ij} e_{ij}, \\qquad
    e_{ij} = \\operatorname{Log}(Z_{ij}^{-1} X_i^{-1} X_j) \\in \\mathbb{R}^{dof},

with liekit's SE(n) logarithm (tangent ``[ρ, φ]``, translation first) and
``Ω`` the file's information matrix used as given (its translation block
first, then its rotation block). The file's edges are parsed here with
NumPy (:func:`read_graph`), independently of every solver's reader. GTSAM's
own ``graph.error`` (half a sum of squares, tangent ``[ω, v]`` for Pose3,
information permuted by ``readG2o``) is reported beside it, and
:func:`check_gtsam_cost` verifies that ``2 × error`` equals ``C`` on the
initial guess and on GTSAM's optimum.

Stopping rules (each solver's own, set once here):

- GTSAM: default ``LevenbergMarquardtParams`` / ``GaussNewtonParams`` /
  ``DoglegParams`` (``maxIterations = 100``, ``relativeErrorTol = 1e-5``,
  ``absoluteErrorTol = 1e-5``; LM: multifrontal Cholesky, COLAMD, λ₀ = 1e-5,
  ×10 per rejected step, λ ≤ 1e5, no diagonal damping); ``lm-qr`` the same
  with multifrontal QR; ``CeresDefaults()`` for the Ceres-like LM
  (relative decrease 1e-6, no absolute threshold, diagonal damping, λ₀ = 1e-4,
  ×2, λ in [1e-16, 1e32], 50 iterations; ``lm-ceres-long``: the same with up
  to 10000 iterations, because on intel 50 are far from enough: it stops by
  its relative threshold after ~2600).

  Why GTSAM's default LM gives up on intel at once: intel's information
  matrices reach 2.7e12 with per-edge condition numbers up to 2.4e11, the
  multifrontal Cholesky throws ``IndeterminateLinearSystemException`` on the
  damped system for every λ it tries (1e-5 … 1e4, a damping ``λ I`` that is
  negligible beside diagonal entries of 1e12), and LM stops when λ passes
  its bound of 1e5 with 0 iterations; Gauss–Newton and dogleg throw on the
  first factorization. Diagonal damping (``λ diag(H)``, CeresDefaults) does
  survive.

  The gauge is fixed by a prior on the first pose with variances
  ``1e-6`` (translation) / ``1e-8`` (rotation), a prior of the kind GTSAM's g2o examples use
  (``Pose2SLAMExample_g2o.py``, ``Pose3SLAMExample_g2o.py``); the prior is
  left out of every cost reported.
- g2o: ``SparseOptimizer`` with ``LinearSolverEigen`` (Eigen's sparse
  Cholesky with AMD ordering; this g2opy build has no Cholmod or CSparse),
  the block solver of the graph's kind, ``optimize(100)`` with a
  ``SparseOptimizerTerminateAction`` of gain threshold ``1e-5`` (stop when
  the relative decrease of χ² falls below it); the gauge: the file's ``FIX``
  lines, else the first vertex fixed (g2o's command line fixes
  ``find_gauge()``, the last vertex; the cost is the same).
  Note that g2o minimizes its own residual (SE2: ``[x, y, θ]`` of
  ``Z⁻¹ Xi⁻¹ Xj``, not its logarithm; SE3: translation and the quaternion's
  vector part), so its optimum is not the optimum of the cost scored here.
- liekit: ``liekit.solve.read_g2o(path).solve(method=...)`` with its defaults
  (see :func:`run_liekit`).

References: Grisetti et al. 2010, "A tutorial on graph-based SLAM";
Dellaert & Kaess 2017, "Factor graphs for robot perception"; Kümmerle et al.
2011, "g2o: a general framework for graph optimization".

Usage::

    python3 bench/pgo.py                 # the three benchmark files
    python3 bench/pgo.py extra.g2o       # and more files
    python3 bench/pgo.py --quick FILE    # one GTSAM and one g2o run per file
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(os.environ.get("LIEKIT_G2O_DATA", ROOT.parent / "shared" / "data" / "g2o"))
DATASETS = ["intel.g2o", "parking-garage.g2o", "sphere2500.g2o"]
#: small public g2o pose graphs shipped in GTSAM's wheel (``gtsam/Data``), for ``--extra``
EXTRA = [
    "pose2example.txt",
    "noisyToyGraph.txt",
    "pose3example.txt",
    "pose3example-grid.txt",
    "pose3example-offdiagonal.txt",
    "pose3Localizationexample.txt",
    "toyExample.g2o",
    "Klaus3.g2o",
]

#: every solver configuration, in table order
SOLVERS = [
    "liekit-lm",
    "liekit-dogleg",
    "liekit-core-lm",
    "liekit-core-dogleg",
    "gtsam-lm",
    "gtsam-lm-qr",
    "gtsam-lm-ceres",
    "gtsam-lm-ceres-long",
    "gtsam-gn",
    "gtsam-dogleg",
    "g2o-lm",
    "g2o-gn",
]
QUICK_SOLVERS = ["liekit-lm", "gtsam-lm", "g2o-lm"]
#: the reference column: time and cost ratios are taken against it
REFERENCE = "gtsam-lm"

MAX_ITERATIONS = 100
#: the issue's tolerance on the final cost against GTSAM's
COST_RTOL = 1e-4
REL_TOL = 1e-5


# ---------------------------------------------------------------------------
# The independent reader and cost function
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Graph:
    """A g2o pose graph parsed with NumPy.

    Attributes
    ----------
    kind : str
        ``"SE2"`` or ``"SE3"``.
    ids : ndarray of int64, shape (n,)
        Vertex ids in file order.
    x0 : ndarray of float64, shape (n, P)
        Initial poses as liekit parameters (SE2 ``[cos, sin, tx, ty]``, SE3
        ``[qx, qy, qz, qw, tx, ty, tz]``), rows in file order.
    i, j : ndarray of int64, shape (m,)
        Rows of ``x0`` of each edge's two vertices.
    z : ndarray of float64, shape (m, P)
        Edge measurements as liekit parameters.
    info : ndarray of float64, shape (m, D, D)
        Symmetric information matrices, the file's upper triangle mirrored.
    fixed : ndarray of int64
        Vertex ids named by ``FIX`` lines.
    """

    kind: str
    ids: np.ndarray
    x0: np.ndarray
    i: np.ndarray
    j: np.ndarray
    z: np.ndarray
    info: np.ndarray
    fixed: np.ndarray


_TAGS = {
    "SE2": ("VERTEX_SE2", "EDGE_SE2", 3, 3),
    "SE3": ("VERTEX_SE3:QUAT", "EDGE_SE3:QUAT", 7, 6),
}


def _table(lines: np.ndarray, ncols: int, what: str, path: Path) -> np.ndarray:
    """The numeric columns after the tag of ``lines`` as a float64 (k, ncols) array."""
    if lines.size == 0:
        return np.zeros((0, ncols))
    try:
        a = np.loadtxt(io.StringIO("\n".join(lines.tolist())), usecols=range(1, ncols + 1), ndmin=2)
    except ValueError as exc:
        raise ValueError(f"{path}: malformed {what} line: {exc}") from None
    if a.shape[1] != ncols:
        raise ValueError(f"{path}: {what} lines need {ncols} numbers, got {a.shape[1]}")
    return a


def _se2_params(xyt: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(xyt[:, 2]), np.sin(xyt[:, 2]), xyt[:, 0], xyt[:, 1]], axis=1)


def _se3_params(xyzq: np.ndarray) -> np.ndarray:
    q = xyzq[:, 3:7]
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    return np.concatenate([q, xyzq[:, 0:3]], axis=1)


def read_graph(path: str | os.PathLike[str]) -> Graph:
    """Read a g2o file of one kind (SE2 or SE3:QUAT) with NumPy only.

    Parameters
    ----------
    path : path-like
        A g2o file with ``VERTEX_SE2``/``EDGE_SE2`` or
        ``VERTEX_SE3:QUAT``/``EDGE_SE3:QUAT`` lines (and optionally ``FIX``).

    Returns
    -------
    Graph

    Raises
    ------
    ValueError
        Both kinds or neither in one file, a malformed line, an edge naming
        an unknown vertex.
    """
    path = Path(path)
    lines = np.array(path.read_text().splitlines(), dtype=str)
    lines = lines[np.char.str_len(np.char.strip(lines)) > 0]
    tags = np.char.partition(np.char.lstrip(lines), " ")[:, 0]
    kinds = [k for k, (v, e, _, _) in _TAGS.items() if np.any(tags == v) or np.any(tags == e)]
    if len(kinds) != 1:
        raise ValueError(
            f"{path}: expected SE2 or SE3:QUAT vertices and edges, found {kinds or 'none'}"
        )
    kind = kinds[0]
    vtag, etag, pdim, dof = _TAGS[kind]
    ntri = dof * (dof + 1) // 2
    v = _table(lines[tags == vtag], 1 + pdim, vtag, path)
    e = _table(lines[tags == etag], 2 + pdim + ntri, etag, path)
    f = lines[tags == "FIX"]
    fix_text = " ".join(np.char.partition(f, " ")[:, 2].tolist()) if f.size else ""
    fixed = np.array(fix_text.split(), dtype=np.int64)
    ids = v[:, 0].astype(np.int64)
    order = np.argsort(ids, kind="stable")
    rows = np.searchsorted(ids[order], e[:, 0:2].astype(np.int64))
    rows = np.minimum(rows, ids.size - 1)
    if np.any(ids[order][rows] != e[:, 0:2].astype(np.int64)):
        raise ValueError(f"{path}: an edge names a vertex that is not in the file")
    ij = order[rows]
    conv = _se2_params if kind == "SE2" else _se3_params
    iu = np.triu_indices(dof)
    info = np.zeros((e.shape[0], dof, dof))
    info[:, iu[0], iu[1]] = e[:, 2 + pdim :]
    info[:, iu[1], iu[0]] = e[:, 2 + pdim :]
    return Graph(
        kind, ids, conv(v[:, 1:]), ij[:, 0], ij[:, 1], conv(e[:, 2 : 2 + pdim]), info, fixed
    )


def cost(graph: Graph, x: np.ndarray) -> float:
    """The issue's cost ``Σ eᵀΩe``, ``e = Log(Z⁻¹ Xi⁻¹ Xj)``, with liekit's batch kernels.

    Parameters
    ----------
    graph : Graph
    x : ndarray of float64, shape (n, P)
        Poses as liekit parameters, rows as ``graph.ids``.

    Returns
    -------
    float
        The full sum (not half of it).
    """
    import liekit

    group = liekit.SE2 if graph.kind == "SE2" else liekit.SE3
    xi = group.from_params(np.ascontiguousarray(x[graph.i]))
    xj = group.from_params(np.ascontiguousarray(x[graph.j]))
    zz = group.from_params(graph.z)
    e = np.asarray(zz.between(xi.between(xj)).log())
    return float(np.einsum("mi,mij,mj->", e, graph.info, e))


def _align_rows(graph: Graph, keys: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Reorder solver output rows ``x`` (keyed by vertex id ``keys``) as ``graph.ids``."""
    order = np.argsort(keys)
    pos = np.searchsorted(keys[order], graph.ids)
    if np.any(pos >= keys.size) or np.any(keys[order][np.minimum(pos, keys.size - 1)] != graph.ids):
        raise ValueError("solver output misses vertices of the graph")
    return x[order[pos]]


def _from_matrix_rows(graph: Graph, m12: np.ndarray) -> np.ndarray:
    """GTSAM ``extractPose3`` rows (R row-major, then t) as liekit SE3 parameters."""
    import liekit

    rot = liekit.SO3.from_matrix(np.ascontiguousarray(m12[:, :9].reshape(-1, 3, 3)))
    q = np.asarray(rot.params)
    return np.concatenate([q, m12[:, 9:12]], axis=1)


def to_params(graph: Graph, out: dict[str, Any]) -> np.ndarray:
    """A worker's raw output as liekit parameters in ``graph.ids`` order."""
    keys = graph.ids if out["keys"] is None else np.asarray(out["keys"], dtype=np.int64)
    raw = np.asarray(out["x"], dtype=np.float64)
    fmt = out["format"]
    if fmt == "liekit":
        x = raw
    elif fmt == "xyt":
        x = _se2_params(raw)
    elif fmt == "xyzq":
        x = _se3_params(raw)
    elif fmt == "m12":
        x = _from_matrix_rows(graph, raw)
    else:
        raise ValueError(f"unknown output format {fmt!r}")
    return _align_rows(graph, keys, x)


# ---------------------------------------------------------------------------
# The solvers, each run in a worker process
# ---------------------------------------------------------------------------


def run_liekit(
    path: str, method: str = "lm", details: dict[str, Any] | None = None
) -> tuple[Any, float, int] | None:
    """THE LIEKIT SLOT: solve ``path`` with ``liekit.solve``; ``None`` when it is not there yet.

    ``liekit.solve.read_g2o(path)``, the first vertex fixed when the file has
    no ``FIX`` line (the gauge, as for GTSAM and g2o here), then
    ``graph.solve(method=method)`` with liekit's default stopping rules.

    Parameters
    ----------
    path : str
    method : {"lm", "gn", "dogleg"}
    details : dict, optional
        Filled with the time of reading the file and the sums of the
        solver's ``linearize_time`` and ``factorize_time`` over its
        iterations, where its history has them.

    Returns
    -------
    (x, seconds, iterations) or None
        ``x`` the optimized group batch (rows in the file's vertex order),
        ``seconds`` the time of reading plus solving, ``iterations`` the
        solver's iteration count.
    """
    try:
        from liekit import _core
        from liekit.solve import read_g2o  # type: ignore[attr-defined]
    except ImportError:
        return None
    if not hasattr(_core, "pgo_solve"):
        return None
    t0 = time.perf_counter()
    graph = read_g2o(path)
    t_read = time.perf_counter() - t0
    if not np.any(graph.fixed):
        graph.fix([0])
    result = graph.solve(method=method)
    seconds = time.perf_counter() - t0
    if details is not None:
        details["load"] = t_read
        for key in ("linearize_time", "factorize_time"):
            if key in result.history:
                details[key] = float(np.sum(result.history[key]))
        details["status"] = "ok" if result.converged else "not converged"
    return result.x, seconds, int(result.iterations)


def _worker_liekit(path: str, method: str) -> dict[str, Any]:
    t0 = time.perf_counter()
    import liekit  # noqa: F401

    t_import = time.perf_counter() - t0
    details: dict[str, Any] = {}
    run = run_liekit(path, method, details)
    t_done = time.time()
    if run is None:
        return {"status": "liekit.solve not available yet"}
    x, seconds, iterations = run
    g = read_graph(path)  # the file order of the vertices, outside the timed part
    return {
        "status": details.get("status", "ok"),
        "import": t_import,
        "load": details.get("load", float("nan")),
        "solve": seconds - details.get("load", 0.0),
        "iterations": iterations,
        "keys": g.ids.tolist(),
        "x": np.asarray(x.params).tolist(),
        "format": "liekit",
        "linearize": details.get("linearize_time", float("nan")),
        "t_done": t_done,
        "factorize": details.get("factorize_time", float("nan")),
    }


def _worker_gtsam(path: str, variant: str, is3d: bool) -> dict[str, Any]:
    t0 = time.perf_counter()
    import gtsam

    t_import = time.perf_counter() - t0
    t1 = time.perf_counter()
    graph, initial = gtsam.readG2o(path, is3d)
    t_load = time.perf_counter() - t1
    t2 = time.perf_counter()
    with_prior = gtsam.NonlinearFactorGraph(graph)
    first = int(min(initial.keys()))
    if is3d:
        model = gtsam.noiseModel.Diagonal.Variances(np.array([1e-8] * 3 + [1e-6] * 3))
        with_prior.add(gtsam.PriorFactorPose3(first, initial.atPose3(first), model))
    else:
        model = gtsam.noiseModel.Diagonal.Variances(np.array([1e-6, 1e-6, 1e-8]))
        with_prior.add(gtsam.PriorFactorPose2(first, initial.atPose2(first), model))
    if variant in ("lm", "lm-qr", "lm-ceres", "lm-ceres-long"):
        params = (
            gtsam.LevenbergMarquardtParams.CeresDefaults()
            if variant.startswith("lm-ceres")
            else gtsam.LevenbergMarquardtParams()
        )
        if variant == "lm-ceres-long":
            params.setMaxIterations(10000)
        if variant == "lm-qr":
            params.setLinearSolverType("MULTIFRONTAL_QR")
        opt = gtsam.LevenbergMarquardtOptimizer(with_prior, initial, params)
    elif variant == "gn":
        opt = gtsam.GaussNewtonOptimizer(with_prior, initial, gtsam.GaussNewtonParams())
    elif variant == "dogleg":
        opt = gtsam.DoglegOptimizer(with_prior, initial, gtsam.DoglegParams())
    else:
        raise ValueError(f"unknown GTSAM variant {variant!r}")
    status = "ok"
    try:
        result = opt.optimize()
    except RuntimeError as exc:
        status = "error: " + " ".join(str(exc).split())[:90]
        result = opt.values()
    t_solve = time.perf_counter() - t2
    t_done = time.time()
    keys = np.array(list(result.keys()), dtype=np.int64)
    if is3d:
        x, fmt = gtsam.utilities.extractPose3(result), "m12"
    else:
        x, fmt = gtsam.utilities.extractPose2(result), "xyt"
    return {
        "status": status,
        "import": t_import,
        "load": t_load,
        "solve": t_solve,
        "iterations": int(opt.iterations()),
        "keys": keys.tolist(),
        "x": np.asarray(x).tolist(),
        "format": fmt,
        "gtsam_error_initial": float(graph.error(initial)),
        "gtsam_error": float(graph.error(result)),
        "t_done": t_done,
    }


def _worker_g2o(path: str, variant: str, is3d: bool) -> dict[str, Any]:
    t0 = time.perf_counter()
    import g2opy as g2o

    t_import = time.perf_counter() - t0
    t1 = time.perf_counter()
    opt = g2o.SparseOptimizer()
    if is3d:
        block = g2o.BlockSolverSE3(g2o.LinearSolverEigenSE3())
    else:
        block = g2o.BlockSolverSE2(g2o.LinearSolverEigenSE2())
    if variant == "lm":
        algorithm = g2o.OptimizationAlgorithmLevenberg(block)
    elif variant == "gn":
        algorithm = g2o.OptimizationAlgorithmGaussNewton(block)
    else:
        raise ValueError(f"unknown g2o variant {variant!r}")
    opt.set_algorithm(algorithm)
    if not opt.load(path):
        return {"status": "g2o could not load the file"}
    t_load = time.perf_counter() - t1
    t2 = time.perf_counter()
    if opt.gauge_freedom():
        # the first pose, as for GTSAM's prior (g2o's find_gauge() picks the last one;
        # the cost does not depend on the choice)
        opt.vertex(min(opt.vertices())).set_fixed(True)
    stop = g2o.SparseOptimizerTerminateAction()
    stop.set_gain_threshold(REL_TOL)
    stop.set_max_iterations(MAX_ITERATIONS)
    opt.add_post_iteration_action(stop)
    opt.initialize_optimization()
    iterations = int(opt.optimize(MAX_ITERATIONS))
    t_solve = time.perf_counter() - t2
    t_done = time.time()
    # outside the timed part: one call per vertex (g2opy has no batch accessor)
    verts = opt.vertices()
    keys = np.array(sorted(verts), dtype=np.int64)
    x = np.array([verts[int(k)].get_estimate_data() for k in keys])
    return {
        "status": "ok",
        "import": t_import,
        "load": t_load,
        "solve": t_solve,
        "iterations": iterations,
        "keys": keys.tolist(),
        "x": x.tolist(),
        "format": "xyzq" if is3d else "xyt",
        "g2o_chi2": float(opt.chi2()),
        "t_done": t_done,
    }


def worker(solver: str, path: str, is3d: bool) -> dict[str, Any]:
    """Run one solver configuration on one file (inside the worker process)."""
    lib, _, variant = solver.partition("-")
    if lib == "liekit":
        return _worker_liekit(path, variant)
    if lib == "gtsam":
        return _worker_gtsam(path, variant, is3d)
    if lib == "g2o":
        return _worker_g2o(path, variant, is3d)
    raise ValueError(f"unknown solver {solver!r}")


#: the Rust core's example binary (``cargo build --release -p liekit-solve --example pgo_g2o``),
#: an interim column until the Python binding exists: no Python start-up in its time
CORE_EXAMPLE = ROOT / "target" / "release" / "examples" / "pgo_g2o"


def run_core_example(solver: str, path: Path, timeout: float) -> dict[str, Any]:
    """Run the Rust core's ``pgo_g2o`` example (``liekit-core-<method>``) on ``path``.

    Its own reader fixes vertex 0 (or the ``FIX`` ones) and uses the core's
    default tolerances (``rel_tol = 1e-10``, ``abs_tol = 1e-12``, 100
    iterations); the poses it writes (liekit parameters, file order) are
    scored here like every other solver's.
    """
    if not CORE_EXAMPLE.exists():
        return {"status": "the pgo_g2o example is not built"}
    method = solver.rsplit("-", 1)[1]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "x.txt"
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(
                [str(CORE_EXAMPLE), str(path), method, str(out)],
                capture_output=True,
                text=True,
                timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            return {"status": f"timeout after {timeout:.0f} s"}
        wall = time.perf_counter() - t0
        if proc.returncode != 0 or not out.exists():
            last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
            return {"status": f"crashed: {last[:90]}"}
        x = np.loadtxt(out, ndmin=2)
    text = proc.stdout

    def field(pattern: str) -> float:
        m = re.search(pattern, text)
        return float(m.group(1)) if m else math.nan

    return {
        "status": "ok" if "converged true" in text else "not converged",
        "wall": wall,
        "import": 0.0,
        "load": field(r"load ([0-9.eE+-]+)s"),
        "solve": field(r"solve ([0-9.eE+-]+)s"),
        "iterations": int(field(r"iterations (\d+)")),
        "linearize": field(r"linearize ([0-9.eE+-]+)s"),
        "factorize": field(r"factorize\+solve ([0-9.eE+-]+)s"),
        "x": x.tolist(),
        "format": "liekit",
        "keys": None,
    }


def run_solver(solver: str, path: Path, is3d: bool, timeout: float) -> dict[str, Any]:
    """Run ``solver`` on ``path`` in a fresh interpreter; the wall time includes its start-up."""
    if solver.startswith("liekit-core-"):
        return run_core_example(solver, path, timeout)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.json"
        cmd = [
            sys.executable,
            str(Path(__file__).resolve()),
            "--worker",
            solver,
            str(path),
            str(out),
        ]
        if is3d:
            cmd.append("--is3d")
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            [str(ROOT / "python")] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else [])
        )
        t_launch = time.time()
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        except subprocess.TimeoutExpired:
            return {"status": f"timeout after {timeout:.0f} s"}
        if proc.returncode != 0 or not out.exists():
            last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
            return {"status": f"crashed: {last[:90]}"}
        res: dict[str, Any] = json.loads(out.read_text())
        # from the launch to the end of the solve: the worker's reporting afterwards
        # (conversion of its poses, JSON) is not timed
        if "t_done" in res:
            res["wall"] = res["t_done"] - t_launch
        return res


# ---------------------------------------------------------------------------
# Checks and tables
# ---------------------------------------------------------------------------


def check_gtsam_cost(graph: Graph, res: dict[str, Any], x: np.ndarray) -> str:
    """Compare ``2 × GTSAM's error`` with :func:`cost` at the initial guess and GTSAM's result."""
    c0, c1 = cost(graph, graph.x0), cost(graph, x)
    g0, g1 = 2 * res["gtsam_error_initial"], 2 * res["gtsam_error"]
    r0, r1 = abs(g0 - c0) / max(abs(c0), 1e-300), abs(g1 - c1) / max(abs(c1), 1e-300)
    return (
        f"2 × GTSAM error vs this cost: initial {g0:.10g} vs {c0:.10g} (rel. diff {r0:.1e}), "
        f"final {g1:.10g} vs {c1:.10g} (rel. diff {r1:.1e})"
    )


def reference(results: dict[str, dict[str, Any]]) -> str:
    """GTSAM's default LM, or, where it gives up (no iteration or an error), the GTSAM run
    of least final cost."""
    r = results.get(REFERENCE, {})
    if r.get("status") == "ok" and r.get("iterations", 0) > 0:
        return REFERENCE
    runs = [(v["cost"], k) for k, v in results.items() if k.startswith("gtsam") and "cost" in v]
    return min(runs)[1] if runs else REFERENCE


def _fmt_time(t: float) -> str:
    return "–" if not math.isfinite(t) else f"{t:.3f}"


def bench_file(
    path: Path, solvers: list[str], timeout: float
) -> tuple[list[str], dict[str, dict[str, Any]]]:
    """Benchmark every solver on one file; the markdown lines and the per-solver results."""
    graph = read_graph(path)
    is3d = graph.kind == "SE3"
    c_init = cost(graph, graph.x0)
    results: dict[str, dict[str, Any]] = {}
    for s in solvers:
        res = run_solver(s, path, is3d, timeout)
        if "x" in res:
            x = to_params(graph, res)
            res["cost"] = cost(graph, x)
            if "gtsam_error" in res:
                res["check"] = check_gtsam_cost(graph, res, x)
        results[s] = res
    ref_name = reference(results)
    ref = results.get(ref_name, {})
    ref_cost, ref_wall = ref.get("cost", math.nan), ref.get("wall", math.nan)
    lines = [
        f"### {path.name} ({graph.kind}, {graph.ids.size} poses, {graph.i.size} edges; "
        f"initial cost {c_init:.10g}); ratios against {ref_name}",
        "",
        "| solver | iterations | seconds (total) | import | load | solve | final cost Σ eᵀΩe "
        "| cost / GTSAM's | time / GTSAM's | GTSAM error (½Σ, own convention) | status |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for s, r in results.items():
        if "cost" not in r:
            lines.append(f"| {s} | – | – | – | – | – | – | – | – | – | {r['status']} |")
            continue
        gerr = f"{r['gtsam_error']:.10g}" if "gtsam_error" in r else "–"
        lines.append(
            f"| {s} | {r['iterations']} | {r['wall']:.3f} | {_fmt_time(r['import'])} "
            f"| {_fmt_time(r['load'])} | {_fmt_time(r['solve'])} | {r['cost']:.10g} "
            f"| {r['cost'] / ref_cost:.6f} | {r['wall'] / ref_wall:.2f} | {gerr} | {r['status']} |"
        )
    lines.append("")
    for s, r in results.items():
        if "check" in r:
            lines.append(f"- {s}: {r['check']}")
        if "linearize" in r:
            other = r["solve"] - r["linearize"] - r["factorize"]
            startup = r["wall"] - r["load"] - r["solve"]
            lines.append(
                f"- {s}: where the time goes: start-up + import {startup:.3f} s"
                f", reading {r['load']:.3f} s, linearization {r['linearize']:.3f} s, ordering + "
                f"factorization {r['factorize']:.3f} s, the rest {other:.3f} s"
            )
    lines.append("")
    return lines, results


def load_average() -> str:
    try:
        one, five, fifteen = os.getloadavg()
    except OSError:
        return "load average: unavailable"
    cores = os.cpu_count()
    return f"load average {one:.2f} / {five:.2f} / {fifteen:.2f} (1/5/15 min) on {cores} cores"


def extra_files() -> list[Path]:
    """The :data:`EXTRA` files of the installed GTSAM wheel (found without importing it)."""
    import importlib.util

    spec = importlib.util.find_spec("gtsam")
    if spec is None or spec.origin is None:
        return []
    data = Path(spec.origin).parent / "Data"
    return [data / n for n in EXTRA if (data / n).exists()]


def main(argv: list[str] | None = None) -> list[str]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", type=Path, help="more g2o files (SE2 or SE3:QUAT)")
    ap.add_argument(
        "--quick",
        action="store_true",
        help="only the given files (or the data sets), one run per library",
    )
    ap.add_argument(
        "--extra", action="store_true", help="also GTSAM's bundled small g2o pose graphs"
    )
    ap.add_argument("--solvers", help="comma-separated subset of " + ",".join(SOLVERS))
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per solver run")
    ap.add_argument("--worker", nargs=3, metavar=("SOLVER", "FILE", "OUT"), help=argparse.SUPPRESS)
    ap.add_argument("--is3d", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        solver, path, out = args.worker
        Path(out).write_text(json.dumps(worker(solver, path, args.is3d)))
        return []
    solvers = QUICK_SOLVERS if args.quick else SOLVERS
    if args.solvers:
        solvers = args.solvers.split(",")
    files = (
        list(args.files)
        if (args.quick and args.files)
        else [DATA / n for n in DATASETS] + list(args.files)
    )
    if args.extra:
        files += extra_files()
    out = ["## Pose-graph optimization: liekit, GTSAM, g2o", "", f"Before: {load_average()}", ""]
    print("\n".join(out), flush=True)
    ratios: dict[str, list[float]] = {}
    # against GTSAM's default LM on every file, also where it gives up (intel):
    # its time to give up, the most demanding reading of "time over GTSAM's"
    default_ratios: dict[str, list[tuple[str, float]]] = {}
    for f in files:
        lines, results = bench_file(f, solvers, args.timeout)
        print("\n".join(lines), flush=True)
        out += lines
        ref = results.get(reference(results), {})
        ref_wall, ref_cost = ref.get("wall", math.nan), ref.get("cost", math.nan)
        lm_wall = results.get(REFERENCE, {}).get("wall", math.nan)
        for s, r in results.items():
            if s.startswith("liekit") and "cost" in r and math.isfinite(ref_wall):
                at_cost = r["cost"] <= ref_cost * (1 + COST_RTOL)
                ratios.setdefault(s, []).append((f.name, r["wall"] / ref_wall, at_cost))
            if s.startswith("liekit") and "wall" in r and math.isfinite(lm_wall):
                default_ratios.setdefault(s, []).append((f.name, r["wall"] / lm_wall))
    tail = ["### liekit's time over GTSAM's (reference as in each table)", ""]
    for s in [s for s in solvers if s.startswith("liekit")]:
        rs = ratios.get(s, [])
        if not rs:
            tail.append(f"- {s}: no timings (liekit.solve not available or failed)")
            continue
        for label, sel in (
            ("the benchmarks", [(r, ok) for n, r, ok in rs if n in DATASETS]),
            ("all files", [(r, ok) for _, r, ok in rs]),
        ):
            if sel:
                gm = math.exp(sum(math.log(r) for r, _ in sel) / len(sel))
                bad = sum(not ok for _, ok in sel)
                note = f"; {bad} of them above GTSAM's cost × (1 + {COST_RTOL:g})" if bad else ""
                tail.append(
                    f"- {s}, {label}: geometric mean {gm:.3f} over {len(sel)} files, "
                    f"max {max(r for r, _ in sel):.2f}{note}"
                )
        tail.append(
            f"- {s}: ratios "
            + ", ".join(f"{n} {r:.2f}{'' if ok else ' (cost above GTSAM)'}" for n, r, ok in rs)
        )
        dr = [(n, r) for n, r in default_ratios.get(s, []) if n in DATASETS]
        if dr:
            gm = math.exp(sum(math.log(r) for _, r in dr) / len(dr))
            tail.append(
                f"- {s}, the benchmarks against {REFERENCE} on every file (intel: its time to "
                f"give up): geometric mean {gm:.3f}, max {max(r for _, r in dr):.2f} ("
                + ", ".join(f"{n} {r:.2f}" for n, r in dr)
                + ")"
            )
    tail += ["", f"After: {load_average()}"]
    print("\n".join(tail), flush=True)
    return out + tail


if __name__ == "__main__":
    main()
