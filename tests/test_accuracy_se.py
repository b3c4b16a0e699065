"""SE(3) and SE(2) exp/log against the independent mpmath reference
(``liekit_ref``, float64).

The reference computes the exact map of the exact float64 input to 50+ digits:
exp by Rodrigues and the closed-form V (its coefficients at raised precision,
so their cancellation is harmless); log by the quaternion's atan2 and by
*solving* V ρ = t with mpmath's LU, so the closed-form inverse-V coefficient
liekit uses is never assumed. Errors are norm-wise relative, in units of eps,
for the rotation and the translation parts separately; the bound is 4 eps.

Angles: 0, 1e-300 … 1e-1, π − 10^-k (k = 1 … 15) and exactly π, on random
axes; translations of scales 1e-8, 1 and 1e8.
"""

import numpy as np
import pytest
from liekit_ref import metrics as M
from liekit_ref import reference as R

from liekit import SE2, SE3

EPS = M.EPS64
BOUND = 4.0
G3, G2 = R.GROUPS["SE3"], R.GROUPS["SE2"]

ANGLES = (
    [0.0]
    + [10.0**-k for k in range(300, 0, -1) if k % 20 == 0 or k <= 20]
    + [np.pi - 10.0**-k for k in range(1, 16)]
    + [np.pi]
)
TSCALES = [1e-8, 1.0, 1e8]


def se3_cases(rng):
    rows = []
    for a in ANGLES:
        for s in TSCALES:
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            rows.append(np.concatenate([s * rng.normal(size=3), a * axis]))
    return np.array(rows)


def test_se3_exp_against_mpmath():
    tau = se3_cases(np.random.default_rng(1))
    out = SE3.exp(tau).params
    worst_r, worst_t = 0.0, 0.0
    for t_in, p in zip(tau, out, strict=True):
        e = G3.exp(t_in)  # t = V(φ) ρ
        er, et = M.err_quat(p[:4], e.rot, EPS), M.rel_err(p[4:], e.t, EPS)
        worst_r, worst_t = max(worst_r, er), max(worst_t, et)
        assert er <= BOUND and et <= BOUND, (t_in, er, et)
    print(f"SE3.exp worst: rotation {worst_r:.2f} eps, translation {worst_t:.2f} eps")


def test_se3_log_against_mpmath():
    rng = np.random.default_rng(2)
    tau = se3_cases(rng)
    # elements: exact-looking quaternions of the listed angles, random translations
    x = SE3.exp(tau)
    p = x.params.copy()
    p[:, 4:] = rng.normal(size=(len(p), 3)) * np.repeat(TSCALES, 1)[np.arange(len(p)) % 3, None]
    x = SE3.from_params(p)
    out = x.log()
    worst_r, worst_t = 0.0, 0.0
    for params, t_out in zip(x.params, out, strict=True):
        # ρ solves V(φ) ρ = t (no inverse-V formula assumed); within 1e-30 of π
        # (|w| ≤ 5e-31) ±φ are both valid: compare with the one nearer liekit's
        ref = G3.log(G3.element(params), near=R.mpv(t_out), either_tol=5e-31)
        er, et = M.rel_err(t_out[3:], ref[3:], EPS), M.rel_err(t_out[:3], ref[:3], EPS)
        worst_r, worst_t = max(worst_r, er), max(worst_t, et)
        assert er <= BOUND and et <= BOUND, (params, er, et)
    print(f"SE3.log worst: rotation {worst_r:.2f} eps, translation {worst_t:.2f} eps")


def se2_cases(rng):
    rows = []
    for a in ANGLES:
        for s in TSCALES:
            for sign in (1, -1):
                rows.append([*(s * rng.normal(size=2)), sign * a])
    return np.array(rows)


def test_se2_exp_against_mpmath():
    tau = se2_cases(np.random.default_rng(3))
    out = SE2.exp(tau).params
    for t_in, p in zip(tau, out, strict=True):
        e = G2.exp(t_in)  # [cos θ, sin θ], V(θ) ρ
        er, et = M.rel_err(p[:2], e.rot, EPS), M.rel_err(p[2:], e.t, EPS)
        assert er <= BOUND and et <= BOUND, (t_in, er, et)


def test_se2_log_against_mpmath():
    rng = np.random.default_rng(4)
    tau = se2_cases(rng)
    x = SE2.exp(tau)
    out = x.log()
    for params, t_out in zip(x.params, out, strict=True):
        ref = G2.log(G2.element(params))  # principal θ ∈ (−π, π]; ρ solves V ρ = t
        er, et = M.rel_err(t_out[2:], ref[2:], EPS), M.rel_err(t_out[:2], ref[:2], EPS)
        assert er <= BOUND and et <= BOUND, (params, er, et)


@pytest.mark.parametrize("theta", [1e-8, 1e-4, 1e-2, 0.5])
def test_v_matrix_keeps_precision_where_closed_forms_cancel(theta):
    """The regime where popular libraries lose up to 1e7 eps (B by 1 − cos θ)."""
    tau = np.array([1.0, -2.0, 0.5, 0.0, 0.0, theta])
    t = SE3.exp(tau).translation()
    assert M.rel_err(t, G3.exp(tau).t, EPS) <= BOUND
    back = SE3.exp(tau).log()
    assert M.rel_err(back, R.mpv(tau), EPS) <= BOUND
