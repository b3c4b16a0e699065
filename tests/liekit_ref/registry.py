"""The registry of accuracy rows: one list that ``tools/accuracy_report.py``
iterates to write ``docs/accuracy.md`` and that ``tests/test_accuracy_report.py``
parametrizes over, so a row added here is both reported and tested.

A row (:class:`Row`) is an operation of a group on an input family: ``make``
builds the inputs of a dtype (full or quick set, :mod:`liekit_ref.inputs`) and
liekit's outputs for them, ``err`` measures one output against the mpmath
reference (:mod:`liekit_ref.reference`) in eps (:mod:`liekit_ref.metrics`),
and ``bound`` is the largest error allowed, for float64 and float32 alike (the
report marks a row above it, the test fails on it). The Euler conversions are
one :class:`EulerRow` per convention, measuring three operations at once
(``from_euler``, ``as_euler``, the round trip), each with its bound.

:func:`rows` lists them all in report order, :data:`DTYPES` the dtypes each is
run for; :func:`run` measures any selection, in worker processes.
"""

from __future__ import annotations

import concurrent.futures as cf
import functools
import multiprocessing
import os
import time
import warnings
from dataclasses import dataclass, field

import mpmath
import numpy as np
from mpmath import mp, mpf

from liekit import SO3

from . import geometry_rows
from .inputs import (
    CLASSES,
    EULER_SEQS,
    algebra_matrices,
    axis_angle_inputs,
    elements,
    euler_angles,
    euler_quats,
    matrices,
    pairs,
    points,
    scaled_params,
    tangents,
)
from .metrics import (
    abs_product_block,
    either_tol,
    eps_of,
    err_jac,
    err_params,
    err_quat,
    err_tangent,
    rel_err,
    tscale,
)
from .reference import (
    DPS,
    GROUPS,
    angle_mp,
    axis_angle_mp,
    euler_quat,
    exp_matrix_mp,
    eye,
    matrix_to_quat_mp,
    mm,
    mpv,
    mscale,
    norm,
    quat_log,
    rot_angle,
)

BOUND = 4.0
"""The target and the default bound of every row: its maximum error, in eps."""

DTYPES = (np.float64, np.float32)
"""Each row is measured for both."""

EULER_OPS = ("from_euler", "as_euler", "round trip")


@dataclass(eq=False)
class Row:
    """One operation of one group on one input family (see the module docstring)."""

    group: str
    op: str
    inputs: str
    # (dtype, quick) -> (list of per-element input tuples, liekit outputs per element)
    make: object = field(repr=False)
    # (outputs_i, inputs_i, eps) -> error in eps
    err: object = field(repr=False)
    bound: float = BOUND

    @property
    def key(self) -> str:
        """The row's unique name, e.g. ``"SE3 minus (right)"``."""
        return f"{self.group} {self.op}"

    def run(self, dtype, quick: bool) -> tuple[float, str, int]:
        """``(max error in eps, the worst input, number of inputs)``."""
        eps = eps_of(dtype)
        inputs, outputs = self.make(dtype, quick)
        worst, where = 0.0, ""
        for i, o in zip(inputs, outputs, strict=True):
            with mp.workdps(DPS):  # the reference expressions built in ``err`` too
                e = self.err(o, i, eps)
            if not np.isfinite(e) or e > worst:
                worst, where = e, "; ".join(repr(np.asarray(v).tolist()) for v in i)
                if not np.isfinite(e):
                    break
        return worst, where, len(inputs)

    def failures(self, result, dtname: str) -> list[str]:
        """What of ``result`` (of :meth:`run`) is above the bound, as report lines."""
        err, where, n = result
        out = [] if n > 0 else [f"{self.key} ({dtname}): no inputs"]
        if not err <= self.bound:
            out.append(f"{self.key} ({dtname}): {err:.3g} eps at {where}")
        return out


@dataclass(eq=False)
class EulerRow:
    """The Euler conversions of one convention: ``from_euler`` (quaternion,
    norm-wise), ``as_euler`` (angle of the rotation between the input and the
    exact rotation of the returned angles: its backward error) and the float
    round trip ``from_euler(as_euler(q))`` (the same angle), in eps."""

    seq: str
    bounds: dict = field(default_factory=lambda: dict.fromkeys(EULER_OPS, BOUND))
    group: str = "SO3"

    @property
    def key(self) -> str:
        return f"SO3 Euler {self.seq}"

    def run(self, dtype, quick: bool) -> dict[str, tuple[float, str]]:
        """``{op: (max error in eps, the worst input)}`` for the three operations."""
        seq = self.seq
        eps = eps_of(dtype)
        out = {}
        a = euler_angles(seq, dtype, quick)
        q = SO3.from_euler(seq, a).as_quat()
        worst = (0.0, "")
        for ai, qi in zip(a, q, strict=True):
            with mp.workdps(DPS):
                e = err_quat(qi, euler_quat(seq, ai), eps)
            if e > worst[0]:
                worst = (e, f"angles {ai.tolist()}")
        out["from_euler"] = worst
        qs = euler_quats(seq, dtype, quick)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ang = SO3.from_quat(qs).as_euler(seq)
        back = SO3.from_euler(seq, ang).as_quat()
        w1, w2 = (0.0, ""), (0.0, "")
        for qi, ai, bi in zip(qs, ang, back, strict=True):
            with mp.workdps(DPS):
                e1 = float(rot_angle(qi, euler_quat(seq, ai)) / mpf(eps))
                e2 = float(rot_angle(qi, bi) / mpf(eps))
            if e1 > w1[0]:
                w1 = (e1, f"quaternion {qi.tolist()}")
            if e2 > w2[0]:
                w2 = (e2, f"quaternion {qi.tolist()}")
        out["as_euler"] = w1
        out["round trip"] = w2
        return out

    def failures(self, result, dtname: str) -> list[str]:
        out = []
        for op in EULER_OPS:
            err, where = result[op]
            if not err <= self.bounds[op]:
                out.append(f"SO3 Euler {op} {self.seq} ({dtname}): {err:.3g} eps at {where}")
        return out


# ---------------------------------------------------------------- the rows


def _err_binary(g, o, i, eps, op) -> float:
    """compose / between: the translation relative to the size of its terms."""
    x, y = g.element(i[0]), g.element(i[1])
    return err_params(g, o, op(x, y), eps, tscale(x.t, y.t))


def _err_act(g, o, i, eps) -> float:
    """act: ``R p + t`` relative to the size of its terms (``R p`` alone for SO(n))."""
    x = g.element(i[0])
    floor = tscale(mpv(i[1]), x.t) if g.has_t else None
    return rel_err(o, g.act(x, i[1]), eps, floor)


def _err_plus(g, o, i, eps, side) -> float:
    x = g.element(i[0])
    return err_params(g, o, g.plus(x, i[1], side), eps, tscale(x.t, g.exp(i[1]).t))


def _err_minus(g, o, i, eps, side) -> float:
    """minus: a difference of two elements. ``φ`` relative to ``max(‖φ‖, 1)``
    (its inputs are unit quaternions or unit complex numbers, whose difference
    is only known to an absolute eps), ``ρ`` relative to the size of the
    inputs' translations."""
    x, y = g.element(i[0]), g.element(i[1])
    ref = g.minus(x, y, side, near=mpv(o), either_tol=either_tol(eps))
    return err_tangent(g, o, ref, eps, phi_floor=1, rho_floor=tscale(x.t, y.t))


def _rows_of(g, gname: str) -> list[Row]:
    cls = CLASSES[gname]
    G = g

    def eval_batch(fn, *arrays):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return fn(*arrays)

    rows: list[Row] = []

    def add(op, inputs, make, err):
        rows.append(Row(gname, op, inputs, make, err))

    T, E, P = "tangents", "elements", "pairs"

    # --- exp, log, parameters, matrices
    def mk_exp(dt, q):
        t = tangents(gname, dt, q)
        return [(v,) for v in t], eval_batch(lambda a: cls.exp(a).params, t)

    add("exp", T, mk_exp, lambda o, i, eps: err_params(G, o, G.exp(i[0]), eps))

    def mk_log(dt, q):
        p = elements(gname, dt, q)
        return [(v,) for v in p], eval_batch(lambda a: cls.from_params(a).log(), p)

    add(
        "log",
        E,
        mk_log,
        lambda o, i, eps: err_tangent(G, o, G.log(G.element(i[0]), near=mpv(o)), eps),
    )

    def mk_from_params(dt, q):
        p = scaled_params(gname, dt, q)
        return [(v,) for v in p], eval_batch(lambda a: cls.from_params(a).params, p)

    add(
        "from_params" if gname != "SO3" else "from_quat",
        "elements, rotation part scaled by 1e±200, 1e±300 (f32: 1e±30, 1e±36)",
        mk_from_params,
        lambda o, i, eps: err_params(G, o, G.element(i[0]), eps),
    )

    def mk_as_matrix(dt, q):
        p = elements(gname, dt, q)
        return [(v,) for v in p], eval_batch(lambda a: cls.from_params(a).as_matrix(), p)

    add(
        "as_matrix",
        E,
        mk_as_matrix,
        lambda o, i, eps: err_jac(G, o, G.matrix(G.element(i[0])), eps, "mat"),
    )

    def mk_from_matrix(dt, q):
        m = matrices(gname, dt, q)
        return [(v,) for v in m], eval_batch(lambda a: cls.from_matrix(a).params, m)

    add(
        "from_matrix",
        "rounded and near-orthogonal matrices (δ = 1e-2 … 1e-15)",
        mk_from_matrix,
        lambda o, i, eps: err_params(G, o, G.from_matrix(i[0]), eps),
    )

    # --- group operations
    def mk_compose(dt, q):
        a, b = pairs(gname, dt, q)
        return list(zip(a, b, strict=True)), eval_batch(
            lambda x, y: (cls.from_params(x) @ cls.from_params(y)).params, a, b
        )

    add(
        "compose",
        P,
        mk_compose,
        lambda o, i, eps: _err_binary(G, o, i, eps, G.compose),
    )

    def mk_inverse(dt, q):
        p = elements(gname, dt, q)
        return [(v,) for v in p], eval_batch(lambda a: cls.from_params(a).inverse().params, p)

    add(
        "inverse",
        E,
        mk_inverse,
        lambda o, i, eps: err_params(G, o, G.inverse(G.element(i[0])), eps),
    )

    def mk_between(dt, q):
        a, b = pairs(gname, dt, q)
        return list(zip(a, b, strict=True)), eval_batch(
            lambda x, y: cls.from_params(x).between(cls.from_params(y)).params, a, b
        )

    add(
        "between",
        P,
        mk_between,
        lambda o, i, eps: _err_binary(G, o, i, eps, G.between),
    )

    def mk_act(dt, q):
        p = elements(gname, dt, q)
        pts = points(gname, dt, q, len(p))
        return list(zip(p, pts, strict=True)), eval_batch(
            lambda a, b: cls.from_params(a).act(b), p, pts
        )

    add(
        "act",
        "elements × points (scales 1e-8 … 1e8)",
        mk_act,
        lambda o, i, eps: _err_act(G, o, i, eps),
    )

    def mk_act_one(dt, q):
        # one element on a batch of 4 points per call: the kernels' path for a
        # single element (its matrix once, then R p + t per point)
        p = elements(gname, dt, q)
        pts = points(gname, dt, q, len(p))
        m = len(p) // 4
        groups = pts[: 4 * m].reshape(m, 4, -1)
        out = eval_batch(
            lambda: np.concatenate([cls.from_params(p[4 * j]).act(g) for j, g in enumerate(groups)])
        )
        ins = [(p[4 * j], v) for j, g in enumerate(groups) for v in g]
        return ins, out

    add(
        "act, one element × 4 points",
        "elements × points (scales 1e-8 … 1e8)",
        mk_act_one,
        lambda o, i, eps: _err_act(G, o, i, eps),
    )

    for side in ("right", "left"):

        def mk_plus(dt, q, side=side):
            p = elements(gname, dt, q)
            t = tangents(gname, dt, q)
            n = min(len(p), len(t))
            p, t = p[:n], t[::-1][:n].copy()
            return list(zip(p, t, strict=True)), eval_batch(
                lambda a, b: cls.from_params(a).plus(b, side=side).params, p, t
            )

        add(
            f"plus ({side})",
            "elements × tangents",
            mk_plus,
            lambda o, i, eps, side=side: _err_plus(G, o, i, eps, side),
        )

        def mk_minus(dt, q, side=side):
            a, b = pairs(gname, dt, q)
            return list(zip(a, b, strict=True)), eval_batch(
                lambda x, y: cls.from_params(x).minus(cls.from_params(y), side=side), a, b
            )

        add(
            f"minus ({side})",
            P,
            mk_minus,
            lambda o, i, eps, side=side: _err_minus(G, o, i, eps, side),
        )

    # --- algebra
    def mk_hat(dt, q):
        t = tangents(gname, dt, q)
        return [(v,) for v in t], eval_batch(cls.hat, t)

    add("hat", T, mk_hat, lambda o, i, eps: err_jac(G, o, G.hat(mpv(i[0])), eps, "mat"))

    def mk_vee(dt, q):
        m = algebra_matrices(gname, dt, q)
        return [(v,) for v in m], eval_batch(cls.vee, m)

    add(
        "vee",
        "general matrices (scales 1e-8 … 1e8)",
        mk_vee,
        lambda o, i, eps: err_tangent(G, o, G.vee([[mpf(float(v)) for v in r] for r in i[0]]), eps),
    )

    def mk_adjoint(dt, q):
        p = elements(gname, dt, q)
        return [(v,) for v in p], eval_batch(lambda a: cls.from_params(a).adjoint(), p)

    add("adjoint", E, mk_adjoint, lambda o, i, eps: err_jac(G, o, G.adjoint(G.element(i[0])), eps))

    def mk_ad(dt, q):
        t = tangents(gname, dt, q)
        return [(v,) for v in t], eval_batch(cls.ad, t)

    add("ad", T, mk_ad, lambda o, i, eps: err_jac(G, o, G.ad(i[0]), eps))

    # --- the four Jacobians
    for name, refname in (
        ("right_jacobian", "jr"),
        ("left_jacobian", "jl"),
        ("right_jacobian_inv", "jr_inv"),
        ("left_jacobian_inv", "jl_inv"),
    ):

        def mk_j(dt, q, name=name):
            t = tangents(gname, dt, q)
            return [(v,) for v in t], eval_batch(getattr(cls, name), t)

        add(
            name,
            T,
            mk_j,
            lambda o, i, eps, refname=refname: err_jac(G, o, getattr(G, refname)(i[0]), eps),
        )

    # --- Jacobians of operations
    def mk_act_jac(dt, q):
        p = elements(gname, dt, q)
        pts = points(gname, dt, q, len(p))
        out = eval_batch(lambda a, b: cls.from_params(a).act(b, jacobians=True), p, pts)
        return list(zip(p, pts, strict=True)), list(zip(out[1], out[2], strict=True))

    def err_act_jac(o, i, eps):
        jx, jp = G.act_jacobians(G.element(i[0]), i[1])
        return max(err_jac(G, o[0], jx, eps, "actx"), err_jac(G, o[1], jp, eps, "actp"))

    add("act Jacobians (J_X, J_p)", "elements × points", mk_act_jac, err_act_jac)

    def mk_exp_jac(dt, q):
        t = tangents(gname, dt, q)
        return [(v,) for v in t], eval_batch(lambda a: cls.exp(a, jacobians=True)[1], t)

    add("exp Jacobian", T, mk_exp_jac, lambda o, i, eps: err_jac(G, o, G.jr(i[0]), eps))

    def mk_log_jac(dt, q):
        p = elements(gname, dt, q)
        out = eval_batch(lambda a: cls.from_params(a).log(jacobians=True), p)
        return [(v,) for v in p], list(zip(out[0], out[1], strict=True))

    def err_log_jac(o, i, eps):
        tau = G.log(G.element(i[0]), near=mpv(o[0]))
        return err_jac(G, o[1], G.jr_inv(tau), eps)

    add("log Jacobian", E, mk_log_jac, err_log_jac)

    def mk_compose_jac(dt, q):
        a, b = pairs(gname, dt, q)
        out = eval_batch(
            lambda x, y: cls.from_params(x).compose(cls.from_params(y), jacobians=True), a, b
        )
        return list(zip(a, b, strict=True)), list(zip(out[1], out[2], strict=True))

    def err_compose_jac(o, i, eps):
        y = G.element(i[1])
        return max(
            err_jac(G, o[0], G.adjoint(G.inverse(y)), eps), err_jac(G, o[1], eye(G.dof), eps)
        )

    add("compose Jacobians (J_X, J_Y)", P, mk_compose_jac, err_compose_jac)

    def mk_inverse_jac(dt, q):
        p = elements(gname, dt, q)
        out = eval_batch(lambda a: cls.from_params(a).inverse(jacobians=True)[1], p)
        return [(v,) for v in p], out

    add(
        "inverse Jacobian",
        E,
        mk_inverse_jac,
        lambda o, i, eps: err_jac(G, o, mscale(-1, G.adjoint(G.element(i[0]))), eps),
    )

    def mk_between_jac(dt, q):
        a, b = pairs(gname, dt, q)
        out = eval_batch(
            lambda x, y: cls.from_params(x).between(cls.from_params(y), jacobians=True), a, b
        )
        return list(zip(a, b, strict=True)), list(zip(out[1], out[2], strict=True))

    def err_between_jac(o, i, eps):
        z = G.between(G.element(i[0]), G.element(i[1]))
        jx = mscale(-1, G.adjoint(G.inverse(z)))
        tf = tscale(G.element(i[0]).t, G.element(i[1]).t)
        return max(err_jac(G, o[0], jx, eps, tfloor=tf), err_jac(G, o[1], eye(G.dof), eps))

    add("between Jacobians (J_X, J_Y)", P, mk_between_jac, err_between_jac)

    for side in ("right", "left"):

        def mk_plus_jac(dt, q, side=side):
            p = elements(gname, dt, q)
            t = tangents(gname, dt, q)
            n = min(len(p), len(t))
            p, t = p[:n], t[::-1][:n].copy()
            out = eval_batch(
                lambda a, b: cls.from_params(a).plus(b, side=side, jacobians=True), p, t
            )
            return list(zip(p, t, strict=True)), list(zip(out[1], out[2], strict=True))

        def err_plus_jac(o, i, eps, side=side):
            x = G.element(i[0])
            if side == "right":
                jx = G.adjoint(G.inverse(G.exp(i[1])))
                jt = G.jr(i[1])
            else:
                y = G.plus(x, i[1], "left")
                jx = eye(G.dof)
                a, b = G.adjoint(G.inverse(y)), G.jl(i[1])
                jt = mm(a, b)
            tf = tscale(x.t, G.exp(i[1]).t)
            if side == "left":
                tf = max(tf, abs_product_block(G, a, b))
            return max(err_jac(G, o[0], jx, eps), err_jac(G, o[1], jt, eps, tfloor=tf))

        add(f"plus ({side}) Jacobians (J_X, J_τ)", "elements × tangents", mk_plus_jac, err_plus_jac)

        def mk_minus_jac(dt, q, side=side):
            a, b = pairs(gname, dt, q)
            out = eval_batch(
                lambda x, y: cls.from_params(x).minus(
                    cls.from_params(y), side=side, jacobians=True
                ),
                a,
                b,
            )
            return list(zip(a, b, strict=True)), list(zip(*out, strict=True))

        def err_minus_jac(o, i, eps, side=side):
            x, y = G.element(i[0]), G.element(i[1])
            tau = G.minus(x, y, side, near=mpv(o[0]), either_tol=either_tol(eps))
            tf = tscale(x.t, y.t)
            if side == "right":
                jx, jy = G.jr_inv(tau), mscale(-1, G.jl_inv(tau))
            else:
                a, b = G.jr_inv(tau), G.adjoint(y)
                jx = mm(a, b)
                jy = mscale(-1, jx)
                tf = max(tf, abs_product_block(G, a, b))
            return max(err_jac(G, o[1], jx, eps, tfloor=tf), err_jac(G, o[2], jy, eps, tfloor=tf))

        add(f"minus ({side}) Jacobians (J_X, J_Y)", P, mk_minus_jac, err_minus_jac)

    return rows


def _so3_extra_rows() -> list[Row]:
    rows: list[Row] = []

    def add(op, inputs, make, err):
        rows.append(Row("SO3", op, inputs, make, err))

    def mk_exp_matrix(dt, q):
        t = tangents("SO3", dt, q)
        return [(v,) for v in t], SO3.exp(t).as_matrix()

    add(
        "exp → matrix",
        "tangents",
        mk_exp_matrix,
        lambda o, i, eps: rel_err(o, exp_matrix_mp(i[0]), eps),
    )

    def mk_fm_rotvec(dt, q):
        m = matrices("SO3", dt, q)
        return [(v,) for v in m], SO3.from_matrix(m).as_rotvec()

    def err_fm_rotvec(o, i, eps):
        rq = matrix_to_quat_mp(i[0])
        with mp.workdps(DPS):
            w = quat_log(rq, near=mpv(o), either_tol=either_tol(eps))
        return rel_err(o, w, eps)

    add(
        "from_matrix → rotvec",
        "rounded and near-orthogonal matrices",
        mk_fm_rotvec,
        err_fm_rotvec,
    )

    def mk_from_axis_angle(dt, q):
        ax, an = axis_angle_inputs(dt, q)
        return list(zip(ax, an, strict=True)), SO3.from_axis_angle(ax, an).as_quat()

    def err_from_axis_angle(o, i, eps):
        with mp.workdps(DPS):
            u = mpv(i[0])
            n = norm(u)
            a = mpf(float(i[1]))
            s = mpmath.sin(a / 2)
            qr = [s * x / n for x in u] + [mpmath.cos(a / 2)]
        return err_quat(o, qr, eps)

    add(
        "from_axis_angle",
        "axes of norm 1e-3 … 1e3 × adversarial angles",
        mk_from_axis_angle,
        err_from_axis_angle,
    )

    def mk_as_axis_angle(dt, q):
        p = elements("SO3", dt, q)
        p = p[np.any(p[:, :3] != 0, axis=1)]  # the identity has no axis
        ax, an = SO3.from_quat(p).as_axis_angle()
        return [(v,) for v in p], list(zip(ax, an, strict=True))

    def err_as_axis_angle(o, i, eps):
        axis, angle = axis_angle_mp(i[0])
        ea = rel_err(o[0], axis, eps)
        if float(i[0][3]) == 0:  # exactly π: either axis
            ea = min(ea, rel_err(o[0], [-v for v in axis], eps))
        return max(ea, rel_err([o[1]], [angle], eps))

    add("as_axis_angle", "elements (not the identity)", mk_as_axis_angle, err_as_axis_angle)

    def mk_magnitude(dt, q):
        p = elements("SO3", dt, q)
        return [(v,) for v in p], np.asarray(SO3.from_quat(p).magnitude())

    add(
        "magnitude",
        "elements",
        mk_magnitude,
        lambda o, i, eps: rel_err([o], [angle_mp(i[0])], eps),
    )

    return rows


# ---------------------------------------------------------------- the registry


@functools.cache
def _all() -> tuple:
    rows: list = []
    for gname in ("SO2", "SE2", "SO3", "SE3"):
        rows += _rows_of(GROUPS[gname], gname)
        if gname == "SO3":
            rows += _so3_extra_rows()
    rows += [EulerRow(s) for s in EULER_SEQS]
    rows += geometry_rows.all_rows(Row)
    keys = [r.key for r in rows]
    assert len(set(keys)) == len(keys), "duplicate row keys"
    return tuple(rows)


def rows(kind=None) -> list:
    """Every row in report order (``kind``: ``Row`` or ``EulerRow`` to select)."""
    return [r for r in _all() if kind is None or isinstance(r, kind)]


def row(key: str):
    """The row named ``key`` (its :attr:`Row.key`)."""
    return _by_key()[key]


@functools.cache
def _by_key() -> dict:
    return {r.key: r for r in _all()}


def cases() -> list[tuple[str, str]]:
    """Every ``(row key, dtype name)`` the report and the tests measure."""
    return [(r.key, np.dtype(d).name) for r in _all() for d in DTYPES]


# ---------------------------------------------------------------- running


def _job(args):
    """One ``(row key, dtype name, quick)`` job, run in a worker process."""
    key, dtname, quick = args
    t0 = time.perf_counter()
    res = row(key).run(np.dtype(dtname).type, quick)
    return key, dtname, res, time.perf_counter() - t0


def run(selected=None, quick: bool = False, jobs: int | None = None, progress=None) -> dict:
    """Measures ``selected`` (``(row key, dtype name)`` pairs; default: all
    :func:`cases`) in ``jobs`` worker processes (default: one per CPU; 1: in
    this process). Returns ``{(key, dtype name): result}`` with the result of
    :meth:`Row.run` or :meth:`EulerRow.run`.

    Workers are spawned: each imports this package afresh, so the caller's
    ``liekit_ref`` must be importable by name in a new interpreter (pytest puts
    ``tests/`` on ``sys.path``; the report tool loads the package in its
    ``__main__``, which a spawned worker re-runs)."""
    work = [(k, d, quick) for k, d in (cases() if selected is None else selected)]
    jobs = min(jobs or os.cpu_count() or 1, max(1, len(work)))
    out = {}
    if jobs == 1:
        results = map(_job, work)
        pool = None
    else:
        ctx = multiprocessing.get_context("spawn")
        pool = cf.ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)
        results = pool.map(_job, work, chunksize=1)
    try:
        for n, (key, dtname, res, dt) in enumerate(results):
            out[(key, dtname)] = res
            if progress:
                progress(n + 1, len(work), key, dtname, dt)
    finally:
        if pool is not None:
            pool.shutdown()
    return out
