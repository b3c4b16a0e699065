"""``liekit pgo FILE.g2o``: the printed iterations and costs (against an
independent cost of the written file), ``--out`` and ``--plot``, and one-line
errors with exit status 2 (no traceback). The solver is the real binding where it
is built; the tests of the command's plumbing stand a recording fake in for it."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import numpy as np
import pytest

from liekit import SE2, _core
from liekit.cli import main
from liekit.solve import read_g2o

ROOT = pathlib.Path(__file__).resolve().parents[1]

TEXT = """\
VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 1.1 0.05 0.1
VERTEX_SE2 2 2.0 0.2 0.15
VERTEX_SE2 5 2.1 1.1 1.6
EDGE_SE2 0 1 1 0 0.1 100 0 0 100 0 400
EDGE_SE2 1 2 1 0 0.0 100 0 0 100 0 400
EDGE_SE2 2 5 0 1 1.5 100 0 0 100 0 400
EDGE_SE2 0 5 2 1 1.6 10 0 0 10 0 40
"""


class Fake:
    """A stand-in for ``_core.pgo_solve`` returning ``x0`` moved by a fixed tangent."""

    def __init__(self):
        self.calls = []

    def __call__(self, gid, x0, fixed, *rest, progress=None, **kw):
        self.calls.append((gid, x0, fixed, *rest))
        self.kwargs = kw
        step = np.where(fixed[:, None], 0.0, np.full((len(x0), 3), 0.01))
        x = SE2.from_params(x0).plus(step).params
        k = 3
        hist = {
            "iteration": np.arange(k),
            "cost": np.array([30.0, 20.0, 10.0]),
            "step_norm": np.array([0.0, 0.2, 0.1]),
            "damping": np.array([1e-4, 1e-5, 1e-6]),
            "time": np.array([0.0, 0.01, 0.02]),
            "linearize_time": np.zeros(k),
            "factorize_time": np.zeros(k),
            "converged": True,
        }
        if progress is not None:  # as the core does, after every iteration
            for i in range(k):
                progress(i, *(float(hist[c][i]) for c in ("cost", "step_norm", "damping", "time")))
        return np.ascontiguousarray(x), hist, np.zeros(0)


@pytest.fixture
def fake(monkeypatch):
    f = Fake()
    monkeypatch.setattr(_core, "pgo_solve", f, raising=False)
    return f


@pytest.fixture
def g2o(tmp_path):
    p = tmp_path / "small.g2o"
    p.write_text(TEXT)
    return p


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_pgo_prints_iterations_and_costs_and_writes_the_result(capsys, fake, g2o, tmp_path):
    out_path = tmp_path / "opt.g2o"
    status, out, err = run(capsys, "pgo", g2o, "--out", out_path, "--solver", "dogleg")
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert "SE2, 4 vertices, 4 edges, 1 fixed (no FIX line: vertex 0 fixed)" in lines[0]
    assert lines[1].split() == ["iter", "cost", "step", "damping", "time", "(s)"]
    assert [ln.split()[0] for ln in lines[2:5]] == ["0", "1", "2"]
    assert float(lines[3].split()[1]) == 20.0 and float(lines[3].split()[2]) == 0.2
    gid, x0, fixed, *_, method = fake.calls[0][:10]
    assert method == "dogleg" and gid == SE2._gid and fixed.tolist() == [1, 0, 0, 0]
    # the printed costs are Σ eᵀΩe of the input and of the written output
    initial = float(next(ln for ln in lines if ln.startswith("initial cost")).split(":")[1])
    final = float(next(ln for ln in lines if ln.startswith("final cost")).split(":")[1])
    assert initial == read_g2o(g2o).cost()
    written = read_g2o(out_path)
    assert abs(final - written.cost()) <= 1e-12 * final
    assert "dogleg: converged after 2 iterations" in out and f"wrote {out_path}" in out
    np.testing.assert_array_equal(written.ids, [0, 1, 2, 5])
    assert written.fixed.tolist() == [True, False, False, False]


def test_pgo_keeps_the_files_fix_and_passes_options(capsys, fake, tmp_path):
    p = tmp_path / "fixed.g2o"
    p.write_text(TEXT + "FIX 2\n")
    status, out, _ = run(
        capsys, "pgo", p, "--max-iterations", "7", "--robust", "cauchy", "--robust-delta", "3",
        "--quiet",
    )  # fmt: skip
    assert status == 0 and "damping" not in out
    args = fake.calls[0]
    assert args[2].tolist() == [False, False, True, False]
    assert args[10] == 7 and args[13] == "cauchy" and args[14] == 3.0


def test_pgo_plot_draws_a_png(capsys, fake, g2o, tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "traj.png"
    status, out, _ = run(capsys, "pgo", g2o, "--plot", png)
    assert status == 0 and f"drew {png}" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("argv", "msg"),
    [
        (["pgo", "{missing}"], "cannot read"),
        (["pgo", "{bad}"], "line 2: VERTEX_SE2 needs 4 fields after the tag, got 2"),
        (["pgo", "{good}", "--solver", "newton"], "invalid choice: 'newton'"),
        (["pgo", "{good}", "--max-iterations", "-1"], "--max-iterations must be >= 0, got -1"),
        (["pgo", "{good}", "--max-iterations", "x"], "invalid int value: 'x'"),
        (["pgo", "{good}", "--robust-delta", "0"], "--robust-delta must be finite and > 0"),
        (["pgo", "{good}", "--out", "{nodir}"], "cannot write"),
        (["pgo"], "the following arguments are required: FILE.g2o"),
    ],
)
def test_bad_files_and_arguments_exit_2_with_one_line(capsys, fake, g2o, tmp_path, argv, msg):
    bad = tmp_path / "bad.g2o"
    bad.write_text("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0\n")
    names = {
        "missing": tmp_path / "missing.g2o",
        "bad": bad,
        "good": g2o,
        "nodir": tmp_path / "no" / "such" / "dir.g2o",
    }
    status, out, err = run(capsys, *[a.format(**names) for a in argv])
    assert status == 2
    assert err.count("\n") == 1 and err.startswith("liekit: error: ") and msg in err, err


def test_unknown_tags_are_reported_on_stderr(capsys, fake, tmp_path):
    p = tmp_path / "u.g2o"
    p.write_text(TEXT + "VERTEX_XY 9 1 2\n")
    status, _, err = run(capsys, "pgo", p, "--quiet")
    assert status == 0 and "liekit: warning:" in err and "VERTEX_XY (1 line)" in err


def test_a_subprocess_prints_no_traceback(tmp_path):
    p = tmp_path / "bad.g2o"
    p.write_text("EDGE_SE2 0 1 x 0 0 1 0 0 1 0 1\nVERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\n")
    # the liekit this test suite imports (installed, or the checkout on
    # PYTHONPATH): a clean clone's python/ holds no compiled _core
    r = subprocess.run(
        [sys.executable, "-m", "liekit", "pgo", str(p)], capture_output=True, text=True
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip() == f"liekit: error: {p}, line 1: EDGE_SE2: 'x' is not a number"


@pytest.mark.skipif(not hasattr(_core, "pgo_solve"), reason="_core has no pgo_solve")
def test_pgo_end_to_end_with_the_real_solver(capsys, g2o, tmp_path):
    """The small loop above is consistent up to small noise: the optimum's cost is
    far below the initial one, and the printed final cost is the written file's."""
    out_path = tmp_path / "o.g2o"
    status, out, err = run(capsys, "pgo", g2o, "--out", out_path)
    assert status == 0, err
    final = float(next(ln for ln in out.splitlines() if ln.startswith("final cost")).split(":")[1])
    assert abs(final - read_g2o(out_path).cost()) <= 1e-9 * max(final, 1e-12)
    assert final < 0.5 * read_g2o(g2o).cost()
