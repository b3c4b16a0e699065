"""The geometry rows of ``bench/run.py``: interpolation, splines, means and
alignment, beside scipy's ``Slerp``, ``RotationSpline``, ``Rotation.mean`` and
``Rotation.align_vectors``.

:func:`cases` returns ``{row name: {implementation: zero-argument callable}}``
for a batch size ``n`` (``liekit`` and ``liekit.scipy`` always; ``scipy`` when
it is installed), in
the shape of ``run.make_cases``; ``n`` is the number of query times, elements
or vectors of one call (``n = 1``: one of each).
"""

from __future__ import annotations

import numpy as np

import liekit.scipy as lks

try:
    import scipy.spatial.transform as sst
except ImportError:  # optional peer
    sst = None


def _apis() -> list:
    """``[(column, module)]`` of the scipy API's implementations timed: scipy's
    own (when installed) and ``liekit.scipy`` (the drop-in), the same calls on
    both."""
    return ([("scipy", sst)] if sst is not None else []) + [("liekit.scipy", lks)]


def _interp_cases(n: int, dt, rng) -> dict:
    """``G.interpolate`` and ``Interpolator`` beside scipy's ``Slerp``.

    scipy has no batch slerp of n pairs: its row is ``Slerp`` of 2 key frames
    built and evaluated at n query times (what one pair costs it). The
    ``Interpolator`` rows have max(n, 2) key frames and n queries, timed as a
    call of a built interpolator and as construction + call."""
    import liekit
    from liekit import SO3

    shape = () if n == 1 else (n,)
    a = SO3.random(shape, rng=rng, dtype=dt)
    b = SO3.random(shape, rng=rng, dtype=dt)
    t = rng.uniform(0.0, 1.0, shape).astype(dt)
    k = max(n, 2)
    keys = SO3.random(k, rng=rng, dtype=dt)
    times = np.cumsum(rng.uniform(0.5, 1.5, k))
    q = rng.uniform(times[0], times[-1], shape)
    f = liekit.Interpolator(times, keys)
    rows = {
        "SO3 interpolate n pairs (scipy: Slerp 2 keys + n queries)": {
            "liekit": lambda: SO3.interpolate(a, b, t)
        },
        "Interpolator n keys, n queries: call": {"liekit": lambda: f(q)},
        "Interpolator n keys, n queries: build + call": {
            "liekit": lambda: liekit.Interpolator(times, keys)(q)
        },
    }
    if np.dtype(dt) == np.float64:
        for peer, mod in _apis():
            two = mod.Rotation.from_quat(
                np.stack([a.params.reshape(-1, 4)[0], b.params.reshape(-1, 4)[0]])
            )
            rk = mod.Rotation.from_quat(keys.params)
            s = mod.Slerp(times, rk)
            rows["SO3 interpolate n pairs (scipy: Slerp 2 keys + n queries)"][peer] = (
                lambda mod=mod, two=two: mod.Slerp([0.0, 1.0], two)(t)
            )
            rows["Interpolator n keys, n queries: call"][peer] = lambda s=s: s(q)
            rows["Interpolator n keys, n queries: build + call"][peer] = lambda mod=mod, rk=rk: (
                mod.Slerp(times, rk)(q)
            )
    return rows


def _spline_cases(n: int, dt, rng) -> dict:
    """``RotationSpline`` and ``LieBSpline`` evaluation beside scipy's ``RotationSpline``."""
    out: dict = {}

    # ---- RotationSpline rows: evaluation of a 10-key spline at n query times
    # (one scalar time at n = 1) for orders 0, 1, 2, and construction from
    # n keys (2 at n = 1); keys a random walk (steps ~0.5 rad) at irregular
    # times. Its own generator, so the other rows' draws do not depend on it.
    from liekit import SO3, RotationSpline

    g = np.random.default_rng(11)

    def walk(k: int):
        t = np.cumsum(g.uniform(0.5, 1.5, k))
        return t, SO3.from_rotvec(np.cumsum(0.3 * g.normal(size=(k, 3)), axis=0)).as_quat()

    apis = _apis() if dt == np.float64 else []
    kt, kq = walk(10)
    spline = RotationSpline(kt, SO3.from_quat(kq).astype(dt))
    tq = kt[0] + (kt[-1] - kt[0]) * g.random(n)
    tq = float(tq[0]) if n == 1 else tq.astype(dt)
    refs = {peer: mod.RotationSpline(kt, mod.Rotation.from_quat(kq)) for peer, mod in apis}
    for order in (0, 1, 2):
        row = {"liekit": lambda o=order: spline(tq, o)}
        for peer, ref in refs.items():
            row[peer] = lambda o=order, ref=ref: ref(tq, o)
        out[f"RotationSpline eval order {order} (10 keys, n queries)"] = row

    bt, bq = walk(max(n, 2))
    keys = SO3.from_quat(bq).astype(dt)
    bt_dt = bt.astype(dt)
    row = {"liekit": lambda: RotationSpline(bt_dt, keys)}
    for peer, mod in apis:
        rots = mod.Rotation.from_quat(bq)
        row[peer] = lambda mod=mod, rots=rots: mod.RotationSpline(bt, rots)
    out["RotationSpline build (n keys)"] = row

    # LieBSpline: a cubic SE3 spline over 100 control points at n query times
    # (liekit only: scipy has no Lie-group B-spline)
    from liekit import SE3, LieBSpline

    bs = LieBSpline(SE3.random(100, rng=rng, dtype=dt), knot_spacing=0.1)
    tb = rng.uniform(*bs.valid_time_range, size=() if n == 1 else (n,))
    out["LieBSpline SE3 evaluate (k=4)"] = {"liekit": lambda: bs(tb)}
    out["LieBSpline SE3 evaluate (k=4) with derivatives"] = {
        "liekit": lambda: bs.evaluate(tb, derivatives=2)
    }
    return out


def _mean_cases(n: int, dt, rng) -> dict:
    """``SO3.mean`` beside scipy's ``Rotation.mean``: the chordal mean of
    ``n`` rotations (clustered, 0.3 rad around a random one), without and
    with weights, and the geodesic mean (liekit only)."""
    from liekit import SO3

    shape = () if n == 1 else (n,)
    r = SO3.random_near(SO3.random(rng=rng), 0.3, shape, rng=rng).astype(dt)
    w = rng.uniform(0.1, 1.0, shape)
    cases = {
        "SO3 mean (chordal)": {"liekit": lambda: SO3.mean(r)},
        "SO3 mean (chordal, weighted)": {"liekit": lambda: SO3.mean(r, w)},
        "SO3 mean (geodesic)": {"liekit": lambda: SO3.mean(r, method="geodesic")},
    }
    if dt != np.float64:
        return cases
    for peer, mod in _apis():
        s = mod.Rotation.from_quat(r.params)
        # scipy takes weights for a batch only: one rotation as a batch of one
        s1, w1 = (mod.Rotation.from_quat(r.params[None]), np.atleast_1d(w)) if n == 1 else (s, w)
        cases["SO3 mean (chordal)"][peer] = s.mean
        cases["SO3 mean (chordal, weighted)"][peer] = lambda s1=s1, w1=w1: s1.mean(w1)
    return cases


def _align_cases(n: int, dt, rng) -> dict:
    """``SO3.align_vectors`` of ``n`` noisy vector pairs beside scipy's
    ``Rotation.align_vectors`` (``n = 1``: one pair, shape ``(3,)``, scipy's
    and liekit's smallest-rotation path); ``SE3.align_points`` of ``n`` points
    (at least 3, its minimum), liekit only."""
    from liekit import SE3, SO3

    b = rng.normal(size=(n, 3))
    a = SO3.random(rng=rng).act(b) + 0.01 * rng.normal(size=(n, 3))
    if n == 1:
        a, b = a[0], b[0]
    a, b = a.astype(dt), b.astype(dt)
    m = max(n, 3)
    src = rng.normal(size=(m, 3))
    dst = (SE3.random(rng=rng).act(src) + 0.01 * rng.normal(size=(m, 3))).astype(dt)
    src = src.astype(dt)
    out = {
        "SO3 align_vectors": {"liekit": lambda: SO3.align_vectors(a, b)},
        "SE3 align_points": {"liekit": lambda: SE3.align_points(src, dst)},
    }
    if dt == np.float64:
        for peer, mod in _apis():
            out["SO3 align_vectors"][peer] = lambda mod=mod: mod.Rotation.align_vectors(a, b)
    return out


def cases(n: int, dt) -> dict:
    """Every geometry row for batch size ``n`` and dtype ``dt``."""
    out: dict = {}
    for make in (_interp_cases, _spline_cases, _mean_cases, _align_cases):
        out.update(make(n, dt, np.random.default_rng(7)))
    return out
