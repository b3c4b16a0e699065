"""The worked examples in docs/ run and do what their docs say."""

import importlib.util
from pathlib import Path

import numpy as np

from liekit import SO3

DOCS = Path(__file__).resolve().parent.parent / "docs" / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, DOCS / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def kabsch(a, b):
    """The least-squares rotation b ≈ R a in closed form (SVD), independent of liekit."""
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1.0, 1.0, d]) @ vt


def test_gauss_newton_rotation_matches_the_closed_form_least_squares(capsys):
    gn = load("gauss_newton_rotation")
    for seed in range(5):
        r_true, r_est, history = gn.main(seed=seed)
        rng = np.random.default_rng(seed)
        SO3.random(rng=rng)  # replay the example's draws
        a = rng.normal(size=(200, 3))
        b = r_true.act(a) + 1e-3 * rng.normal(size=(200, 3))
        # the estimate is the least-squares optimum (Kabsch), not just near the truth
        best = SO3.from_matrix(kabsch(a, b))
        assert (best.inverse() @ r_est).magnitude() < 1e-9
        assert (r_true.inverse() @ r_est).magnitude() < 1e-3
        assert history[-1] < 1e-3 * history[0]
    assert "angle between estimate and truth" in capsys.readouterr().out


def test_typed_usage_runs(capsys):
    """The typical typed code (type-checked by tests/test_typing.py) also runs."""
    load("typed_usage").main()
    assert "rotation vector" in capsys.readouterr().out
