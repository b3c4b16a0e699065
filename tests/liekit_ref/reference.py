"""The high-precision reference of every operation of SO2, SE2, SO3 and SE3
(mpmath, test-only; nothing here calls liekit).

Inputs are float64/float32 arrays, converted *exactly* to ``mpf`` (a binary
float is a rational number; mpmath holds it without rounding); a rotation part
is normalized exactly (``q / ‖q‖``), so the reference describes the exact
element the floating-point parameters denote and any error measured against it
is the error of the code under test alone. Every function here, the small
matrix helpers (:func:`mm`, :func:`inv`, …) included, works at :data:`DPS`
digits at least (the precision policy of the package docstring), more where a
formula cancels, as said at that function.

Conventions (those of liekit): Hamilton quaternions ``[x, y, z, w]``, active
rotations, principal-value logarithm with angle in ``[0, π]``; SO(2) elements
``[cos θ, sin θ]``; tangents ``[ρ, φ]`` (translation first).

Two layers:

* SO(3) conversions as plain functions of float input (``*_mp``: exp as a
  quaternion and by Rodrigues' matrix formula, log, angle, axis-angle,
  quaternion normalization, quaternion → matrix, the polar factor of a
  matrix and matrix → quaternion/rotation vector, Euler angles in all 24
  conventions);
* the groups (:data:`GROUPS`, one :class:`Ref` each): elements are held as a
  rotation (a unit quaternion for the 3D groups, ``[cos θ, sin θ]`` for the 2D
  ones) and a translation, with exp, log, compose, inverse, act, the matrix
  and its projection, hat/vee, the adjoints ``Ad`` and ``ad``, the four
  Jacobians ``J_r``, ``J_l``, ``J_r⁻¹``, ``J_l⁻¹`` and the Jacobians of the
  action; plus :func:`numeric_jacobian` to check any Jacobian against its
  definition.

How each quantity is computed (chosen to be independent of liekit's formulas):

* ``exp`` by the closed forms (Rodrigues, ``V = I + B[φ]× + C[φ]×²``) with the
  precision raised by four digits per decade of a small angle, so their
  cancellation is harmless; ``log`` by ``θ = 2 atan2(‖v‖, w)`` and by *solving*
  ``V ρ = t`` (no closed-form inverse assumed); the quaternion → matrix map by
  ``(w² − v·v) I + 2 v vᵀ + 2 w [v]×`` (a different arrangement from liekit's
  entry formulas), the rotation-vector → matrix map by Rodrigues' formula with
  ``1 − cos θ = 2 sin²(θ/2)`` (independent of the quaternion route);
* ``Ad(X)`` by its block form (:meth:`Ref.adjoint`) and from its definition
  ``(Ad(X) τ)^ = X τ^ X⁻¹`` (:meth:`Ref.adjoint_definition`), ``ad(τ)`` from
  the commutator ``(ad(a) b)^ = [a^, b^]``;
* ``J_r``, ``J_l`` by their closed forms with every coefficient evaluated at a
  precision raised by four digits per decade of a small angle (fast; used by
  the report), and by the definition ``J_r(τ) = Σ_k (−ad τ)^k / (k+1)!``,
  ``J_l(τ) = Σ_k (ad τ)^k / (k+1)!``, the derivative of the exponential map
  (B. Hall, "Lie Groups, Lie Algebras, and Representations", 2nd ed.,
  Thm. 5.4), summed until the terms fall below the working precision
  (:meth:`Ref.dexp_series`; slow, used by the tests to check the closed
  forms); the inverse Jacobians are the inverses of those matrices
  (Gauss-Jordan in mpmath), so no closed form of liekit's inverse
  coefficients (D, γ, the inverse block) is assumed;
* the Jacobian of the action from ``∂(X Exp(δ) p)/∂δ_i = X e_i^ p̃``;
* the projection of a matrix onto the rotations by the polar factor
  ``M (MᵀM)^(-1/2)`` (Newton's iteration, :func:`polar_mp`), at a precision
  raised by the number of digits the skew part of ``M`` lies below 1 (its
  skew part carries the rotation vector and is a difference of nearly equal
  numbers near the identity: ``θ = 1e-300`` needs about 350 digits);
* Euler angles as products of exact elemental rotations (:func:`euler_quat`).
"""

from __future__ import annotations

import functools

import mpmath
import numpy as np
from mpmath import mp, mpf

DPS = 50
"""The working precision (decimal digits) of every function here: the
package's one precision policy (see ``liekit_ref.__doc__``)."""

__all__ = [
    "DPS",
    "GROUPS",
    "Elem",
    "Ref",
    "angle_mp",
    "axis_angle_mp",
    "euler_quat",
    "exp_matrix_mp",
    "exp_quat_mp",
    "eye",
    "inv",
    "log_mp",
    "madd",
    "matrix_to_quat_mp",
    "matrix_to_rotvec_mp",
    "mm",
    "mpv",
    "mscale",
    "mv",
    "norm",
    "normalize_mp",
    "numeric_jacobian",
    "polar_mp",
    "quat_log",
    "quat_mul",
    "quat_to_matrix_mp",
    "rot_angle",
    "to_float",
    "tr",
    "zeros",
]


def _prec(fn):
    """Runs ``fn`` at ``DPS`` digits at least (more if the caller raised the
    precision, as :func:`numeric_jacobian` does)."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with mp.workdps(max(DPS, mp.dps)):
            return fn(*args, **kwargs)

    return wrapper


def mpv(x) -> list:
    """An exact list of ``mpf`` of a float array (any shape, flattened), or of
    an mp list (copied)."""
    if isinstance(x, list) and all(isinstance(v, mpf) for v in x):
        return list(x)
    # float32 -> float is exact, float -> mpf is exact
    return [mpf(float(v)) for v in np.asarray(x).ravel()]


def _mat(m) -> list:
    """An exact nested list of ``mpf`` of a square float matrix (or mp rows)."""
    if isinstance(m, list) and all(isinstance(r, list) for r in m):
        return [mpv(r) for r in m]
    a = np.asarray(m)
    return [mpv(a[i]) for i in range(a.shape[0])]


def to_float(ref, dtype=np.float64) -> np.ndarray:
    """Rounds an mp vector or matrix (nested lists) to a NumPy array, for use as
    a plain expected *input* (never for error measurement: for float32 the value
    is rounded to float64 then to float32, a double rounding that can be off by
    one float32 ulp in rare ties)."""
    return np.array(ref, dtype=np.float64).astype(dtype)


# ------------------------------------------------------------ small matrices


def zeros(n: int, m: int | None = None) -> list:
    return [[mpf(0)] * (n if m is None else m) for _ in range(n)]


def eye(n: int) -> list:
    return [[mpf(int(i == j)) for j in range(n)] for i in range(n)]


@_prec
def mm(a, b) -> list:
    """Matrix product (nested lists)."""
    bt = list(zip(*b, strict=True))
    if len(bt[0]) == 3:  # plain sums are faster than fdot for short rows
        return [[r[0] * c[0] + r[1] * c[1] + r[2] * c[2] for c in bt] for r in a]
    return [[mpmath.fdot(row, col) for col in bt] for row in a]


@_prec
def mv(a, v) -> list:
    if len(v) == 3:
        return [r[0] * v[0] + r[1] * v[1] + r[2] * v[2] for r in a]
    return [mpmath.fdot(row, v) for row in a]


def tr(a) -> list:
    return [list(r) for r in zip(*a, strict=True)]


@_prec
def madd(a, b, k=1) -> list:
    """``a + k b``."""
    return [[x + k * y for x, y in zip(ra, rb, strict=True)] for ra, rb in zip(a, b, strict=True)]


@_prec
def mscale(k, a) -> list:
    return [[k * x for x in r] for r in a]


@_prec
def inv(a) -> list:
    """Inverse of a square mp matrix by Gauss-Jordan with partial pivoting."""
    n = len(a)
    m = [list(r) + [mpf(int(i == j)) for j in range(n)] for i, r in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        if m[p][c] == 0:
            raise ZeroDivisionError("singular matrix")
        m[c], m[p] = m[p], m[c]
        piv = m[c][c]
        m[c] = [x / piv for x in m[c]]
        for r in range(n):
            if r != c and m[r][c] != 0:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c], strict=True)]
    return [r[n:] for r in m]


@_prec
def norm(v) -> mpf:
    """The 2-norm of an mp vector (``fsum`` of squares: no cancellation)."""
    return mpmath.sqrt(mpmath.fsum(x * x for x in v))


def _skew3(w) -> list:
    z = mpf(0)
    return [[z, -w[2], w[1]], [w[2], z, -w[0]], [-w[1], w[0], z]]


def _extra_digits(theta) -> int:
    """Four decimal digits per decade of a small angle: what the closed forms
    ``(θ − sin θ)/θ³`` and friends lose to cancellation."""
    if theta == 0:
        return 0
    return 10 + 4 * max(0, int(-mpmath.floor(mpmath.log10(abs(theta)))))


# --------------------------------------------------------------- quaternions


@_prec
def quat_mul(a, b) -> list:
    """Hamilton product ``a ⊗ b`` of ``[x, y, z, w]`` quaternions."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]


@_prec
def normalize_mp(q) -> list:
    """``q / ‖q‖`` (exact input, so norms 1e200 or 1e-200 are no problem)."""
    q = mpv(q)
    n = norm(q)
    if n == 0:
        raise ValueError("zero quaternion")
    return [x / n for x in q]


@_prec
def quat_log(q, near=None, either_tol=0.0) -> list:
    """Principal rotation vector of a *unit* mp quaternion: with ``q`` flipped
    to ``w ≥ 0``, ``θ = 2 atan2(‖v‖, w)``, ``ω = θ v / ‖v‖``. When
    ``|w| ≤ either_tol`` (a rotation within rounding of π, where both ``±``
    answers are valid) the one of ``ω``, ``ω − 2π ω̂`` nearer to ``near`` is
    returned (for ``w = 0`` exactly the angle is π and ``−ω`` is equally
    correct)."""
    if q[3] < 0:
        q = [-x for x in q]
    n = norm(q[:3])
    if n == 0:
        return [mpf(0)] * 3
    theta = 2 * mpmath.atan2(n, q[3])
    w = [theta / n * x for x in q[:3]]
    if near is not None and abs(q[3]) <= either_tol:
        alt = [x - 2 * mp.pi * x / theta for x in w]
        if norm([a - b for a, b in zip(alt, near, strict=True)]) < norm(
            [a - b for a, b in zip(w, near, strict=True)]
        ):
            return alt
    return w


@_prec
def log_mp(q) -> list:
    """``Log(q / ‖q‖)``: the principal rotation vector of a float quaternion of
    any norm, angle ``θ ∈ [0, π]`` (:func:`quat_log`)."""
    return quat_log(normalize_mp(q))


@_prec
def exp_quat_mp(w) -> list:
    """``Exp(ω)`` as the quaternion ``[sin(θ/2) ω/θ, cos(θ/2)]``, ``θ = ‖ω‖``."""
    w = mpv(w)
    theta = norm(w)
    if theta == 0:
        return [mpf(0), mpf(0), mpf(0), mpf(1)]
    s = mpmath.sin(theta / 2) / theta
    return [s * w[0], s * w[1], s * w[2], mpmath.cos(theta / 2)]


@_prec
def exp_matrix_mp(w) -> list:
    """``Exp(ω)`` as a matrix by Rodrigues' formula (seed eq. 10, corrected):
    ``I + sin θ [r]× + (1 − cos θ) [r]×²`` with ``1 − cos θ = 2 sin²(θ/2)``
    (no cancellation at tiny θ). Independent of the quaternion route."""
    w = mpv(w)
    theta = norm(w)
    if theta == 0:
        return eye(3)
    k = _skew3([x / theta for x in w])
    k2 = mm(k, k)
    s = mpmath.sin(theta)
    c1 = 2 * mpmath.sin(theta / 2) ** 2
    e = eye(3)
    return [[e[i][j] + s * k[i][j] + c1 * k2[i][j] for j in range(3)] for i in range(3)]


def _quat_matrix(q) -> list:
    """Rotation matrix of a *unit* mp quaternion: ``(w² − v·v) I + 2 v vᵀ + 2 w [v]×``."""
    x, y, z, w = q
    v = [x, y, z]
    a = w * w - (x * x + y * y + z * z)
    k = _skew3(v)
    return [
        [(a if i == j else 0) + 2 * v[i] * v[j] + 2 * w * k[i][j] for j in range(3)]
        for i in range(3)
    ]


@_prec
def quat_to_matrix_mp(q) -> list:
    """Rotation matrix of ``q / ‖q‖`` for a float quaternion of any norm."""
    return _quat_matrix(normalize_mp(q))


@_prec
def angle_mp(q) -> mpf:
    """Rotation angle ``θ ∈ [0, π]`` of ``q / ‖q‖``: ``2 atan2(‖v‖, |w|)``."""
    q = mpv(q)
    return 2 * mpmath.atan2(norm(q[:3]), abs(q[3]))


@_prec
def axis_angle_mp(q) -> tuple[list, mpf]:
    """Unit axis ``sign(w) v/‖v‖`` and angle ``θ ∈ [0, π]`` of ``q`` (``v ≠ 0``)."""
    q = mpv(q)
    n = norm(q[:3])
    s = -1 if q[3] < 0 else 1
    return [s * x / n for x in q[:3]], angle_mp(q)


@_prec
def rot_angle(q1, q2) -> mpf:
    """Angle of the rotation ``q1⁻¹ q2`` between two quaternions (any norm, any
    sign): ``2 atan2(‖v‖, |w|)`` of ``q1* ⊗ q2`` normalized."""
    a = normalize_mp(q1)
    b = normalize_mp(q2)
    d = quat_mul([-a[0], -a[1], -a[2], a[3]], b)
    return 2 * mpmath.atan2(norm(d[:3]), abs(d[3]))


@_prec
def euler_quat(seq: str, angles) -> list:
    """The exact unit quaternion of Euler angles (scipy's conventions):
    extrinsic ``"abc"``: ``q_c(γ) ⊗ q_b(β) ⊗ q_a(α)``; intrinsic ``"ABC"``:
    ``q_A(α) ⊗ q_B(β) ⊗ q_C(γ)``, with ``q_i(t) = [sin(t/2) e_i, cos(t/2)]``."""
    a = mpv(angles)
    qs = []
    for ch, t in zip(seq.lower(), a, strict=True):
        q = [mpf(0)] * 3 + [mpmath.cos(t / 2)]
        q["xyz".index(ch)] = mpmath.sin(t / 2)
        qs.append(q)
    if seq.islower():
        return quat_mul(quat_mul(qs[2], qs[1]), qs[0])
    return quat_mul(quat_mul(qs[0], qs[1]), qs[2])


# -------------------------------------------------------- the polar factor


def _polar_dps(m) -> int:
    """The working precision (at least ``DPS``) plus the number of decimal
    digits the skew part of ``m`` lies below 1 (at most 400 more)."""
    base = max(DPS, mp.dps)
    n = len(m)
    skew = max(abs(m[i][j] - m[j][i]) for i in range(n) for j in range(n))
    if skew == 0:
        return base
    return base + min(400, max(0, int(-mpmath.floor(mpmath.log10(skew)))))


def polar_mp(m) -> list:
    """The orthogonal polar factor ``M (MᵀM)^(-1/2)`` of a square matrix.

    It is the orthogonal matrix nearest to ``M`` in the Frobenius norm (a
    rotation when ``det M > 0``). Computed by Newton's iteration
    ``X ← (X + X^{-T})/2`` from ``X = M``, which converges quadratically to the
    polar factor of any non-singular matrix (Higham, "Functions of Matrices",
    §8.3), at ``DPS`` plus as many digits as the skew part of ``M`` lies below 1
    (see the module docstring), plus 10 guard digits. An exactly symmetric
    ``M`` has a symmetric polar factor; the result is symmetrized then, so the
    identity gives exactly zero skew part and a zero rotation vector.
    """
    m = _mat(m)
    n = len(m)
    dps = _polar_dps(m)
    with mp.workdps(dps + 10):
        x = [[+v for v in row] for row in m]
        tol = mpf(10) ** (-dps)
        for _ in range(200):
            xit = tr(inv(x))
            nxt = [[(x[i][j] + xit[i][j]) / 2 for j in range(n)] for i in range(n)]
            change = max(abs(nxt[i][j] - x[i][j]) for i in range(n) for j in range(n))
            x = nxt
            if change < tol:
                break
        else:  # pragma: no cover - Newton's polar iteration always converges here
            raise RuntimeError("polar iteration did not converge")
        if all(m[i][j] == m[j][i] for i in range(n) for j in range(n)):
            x = [[(x[i][j] + x[j][i]) / 2 for j in range(n)] for i in range(n)]
        return x


def matrix_to_quat_mp(m) -> list:
    """Unit quaternion (``w ≥ 0``) of the rotation nearest to the 3x3 ``M``.

    The polar factor ``R`` of :func:`polar_mp`, then the largest of the four
    pivots ``4q_k² = 1 ± R₀₀ ± R₁₁ ± R₂₂``: its quaternion component is a square
    root, the other three are sums or differences of off-diagonal entries of
    ``R`` divided by ``4 q_k``; at the precision of the polar factor this has
    no cancellation in the quantities that matter. Raises for ``det M ≤ 0``.
    """
    m = _mat(m)
    r = polar_mp(m)
    with mp.workdps(_polar_dps(m)):  # the polar factor's precision
        det = mpmath.fsum(
            r[0][j]
            * (r[1][(j + 1) % 3] * r[2][(j + 2) % 3] - r[1][(j + 2) % 3] * r[2][(j + 1) % 3])
            for j in range(3)
        )
        if det <= 0:
            raise ValueError("det <= 0: not a rotation")
        d0, d1, d2 = r[0][0], r[1][1], r[2][2]
        piv = [1 + d0 - d1 - d2, 1 - d0 + d1 - d2, 1 - d0 - d1 + d2, 1 + d0 + d1 + d2]
        k = max(range(4), key=lambda i: piv[i])
        s = 2 * mpmath.sqrt(piv[k])  # = 4 |q_k|
        xy, xz, yz = r[0][1] + r[1][0], r[0][2] + r[2][0], r[1][2] + r[2][1]
        xw, yw, zw = r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]
        if k == 0:
            q = [s / 4, xy / s, xz / s, xw / s]
        elif k == 1:
            q = [xy / s, s / 4, yz / s, yw / s]
        elif k == 2:
            q = [xz / s, yz / s, s / 4, zw / s]
        else:
            q = [xw / s, yw / s, zw / s, s / 4]
        n = norm(q)
        q = [v / n for v in q]
        if q[3] < 0:
            q = [-v for v in q]
        return q


def matrix_to_rotvec_mp(m) -> list:
    """Principal rotation vector of the rotation nearest to ``M``."""
    return log_mp(matrix_to_quat_mp(m))


# ------------------------------------------------------------------ groups


class Elem:
    """An exact group element: ``rot`` (unit quaternion or ``[c, s]``) and
    ``t`` (translation, or ``None`` for SO(n))."""

    __slots__ = ("rot", "t")

    def __init__(self, rot, t=None):
        self.rot = rot
        self.t = t


class Ref:
    """The reference of one group. Subclasses supply the rotation algebra;
    everything else is generic."""

    name: str
    dof: int
    param_dim: int
    point_dim: int
    n: int  # matrix size
    has_t: bool
    rot_dof: int  # number of rotation coordinates in the tangent

    # ------------------------------------------------ rotation primitives
    def _rot_norm(self, r):
        raise NotImplementedError

    def _rot_mul(self, a, b):
        raise NotImplementedError

    def _rot_inv(self, a):
        raise NotImplementedError

    def _rot_exp(self, phi):
        raise NotImplementedError

    def _rot_log(self, r, near=None, either_tol=0.0):
        raise NotImplementedError

    def rot_matrix(self, r):
        raise NotImplementedError

    def _v(self, phi):
        """SE(n)'s ``V`` matrix (the SO(n) left Jacobian)."""
        raise NotImplementedError

    def hat(self, tau):
        raise NotImplementedError

    def vee(self, m):
        raise NotImplementedError

    # ------------------------------------------------ layout
    def _split(self, tau):
        """``(ρ, φ)`` of a tangent (``ρ`` is ``None`` for SO(n))."""
        k = self.dof - self.rot_dof
        return (tau[:k] if k else None), tau[k:]

    # ------------------------------------------------ elements
    def element(self, params) -> Elem:
        """The exact element of float parameters (rotation part normalized);
        cached (elements are never modified)."""
        a = np.ascontiguousarray(params)
        return _element_cached(self.name, a.tobytes(), a.dtype.str)

    @_prec
    def _element(self, params) -> Elem:
        p = mpv(params)
        k = self.param_dim - (self.point_dim if self.has_t else 0)
        rot = self._rot_norm(p[:k])
        return Elem(rot, p[k:] if self.has_t else None)

    def params(self, x: Elem) -> list:
        return list(x.rot) + (list(x.t) if self.has_t else [])

    @_prec
    def identity(self) -> Elem:
        return self.exp([mpf(0)] * self.dof)

    @_prec
    def exp(self, tau) -> Elem:
        tau = mpv(tau)
        rho, phi = self._split(tau)
        rot = self._rot_exp(phi)
        return Elem(rot, mv(self._v(phi), rho) if self.has_t else None)

    @_prec
    def log(self, x: Elem, near=None, either_tol=0.0) -> list:
        """Principal logarithm; ``near``/``either_tol`` pick between the two
        valid answers of a rotation within ``either_tol`` of π (quaternion
        ``|w|``; for SO(2) the angle's distance from π)."""
        near_phi = None if near is None else self._split(mpv(near))[1]
        phi = self._rot_log(x.rot, near_phi, either_tol)
        if not self.has_t:
            return phi
        rho = mpmath.lu_solve(mpmath.matrix(self._v(phi)), mpmath.matrix(x.t))
        return [rho[i] for i in range(self.point_dim)] + phi

    @_prec
    def compose(self, a: Elem, b: Elem) -> Elem:
        rot = self._rot_mul(a.rot, b.rot)
        if not self.has_t:
            return Elem(rot)
        rt = mv(self.rot_matrix(a.rot), b.t)
        return Elem(rot, [x + y for x, y in zip(a.t, rt, strict=True)])

    @_prec
    def inverse(self, a: Elem) -> Elem:
        rot = self._rot_inv(a.rot)
        if not self.has_t:
            return Elem(rot)
        return Elem(rot, [-x for x in mv(self.rot_matrix(rot), a.t)])

    @_prec
    def act(self, x: Elem, p) -> list:
        y = mv(self.rot_matrix(x.rot), mpv(p))
        return [a + b for a, b in zip(y, x.t, strict=True)] if self.has_t else y

    @_prec
    def matrix(self, x: Elem) -> list:
        r = self.rot_matrix(x.rot)
        if not self.has_t:
            return r
        d = self.point_dim
        return [r[i] + [x.t[i]] for i in range(d)] + [[mpf(0)] * d + [mpf(1)]]

    @_prec
    def from_matrix(self, m) -> Elem:
        """The element of the rotation nearest (Frobenius) to the rotation block
        of ``m`` (:func:`polar_mp`); the translation column as given."""
        a = np.asarray(m, dtype=np.float64)
        d = self.point_dim
        blk = a[:d, :d]
        if d == 3:
            rot = matrix_to_quat_mp(blk)
        else:
            p = polar_mp(blk)
            rot = self._rot_norm([p[0][0], p[1][0]])
        return Elem(rot, mpv(a[:d, d]) if self.has_t else None)

    def between(self, a: Elem, b: Elem) -> Elem:
        return self.compose(self.inverse(a), b)

    def plus(self, x: Elem, tau, side="right") -> Elem:
        e = self.exp(tau)
        return self.compose(x, e) if side == "right" else self.compose(e, x)

    def minus(self, x: Elem, y: Elem, side="right", near=None, either_tol=0.0) -> list:
        d = self.between(y, x) if side == "right" else self.compose(x, self.inverse(y))
        return self.log(d, near, either_tol)

    # ------------------------------------------------ adjoints, Jacobians
    def _hom(self, x: Elem) -> list:
        return self.matrix(x)

    def _hom_inv(self, x: Elem) -> list:
        return self.matrix(self.inverse(x))

    def _basis(self, i: int) -> list:
        return [mpf(int(j == i)) for j in range(self.dof)]

    @_prec
    def adjoint_definition(self, x: Elem) -> list:
        """``Ad(X)`` from its definition ``(Ad(X) e_i)^ = X e_i^ X⁻¹``."""
        m, mi = self._hom(x), self._hom_inv(x)
        cols = [self.vee(mm(mm(m, self.hat(self._basis(i))), mi)) for i in range(self.dof)]
        return tr(cols)

    @_prec
    def adjoint(self, x: Elem) -> list:
        """``Ad(X)`` by its block form (SO3: ``R``; SE3: ``[[R, [t]×R], [0, R]]``;
        SO2: ``1``; SE2: ``[[R, [t_y, −t_x]ᵀ], [0, 1]]``), which the tests check
        against :meth:`adjoint_definition`."""
        if self.name == "SO2":
            return [[mpf(1)]]
        r = self.rot_matrix(x.rot)
        if self.name == "SO3":
            return r
        z, o = mpf(0), mpf(1)
        if self.name == "SE2":
            t = x.t
            return [r[0] + [t[1]], r[1] + [-t[0]], [z, z, o]]
        tr_ = mm(_skew3(x.t), r)
        return [r[i] + tr_[i] for i in range(3)] + [[z] * 3 + r[i] for i in range(3)]

    @_prec
    def ad(self, tau) -> list:
        """``ad(τ)`` from the commutator ``(ad(τ) e_i)^ = [τ^, e_i^]``."""
        h = self.hat(mpv(tau))
        cols = []
        for i in range(self.dof):
            e = self.hat(self._basis(i))
            cols.append(self.vee(madd(mm(h, e), mm(e, h), -1)))
        return tr(cols)

    @_prec
    def dexp_series(self, tau) -> tuple[list, list]:
        """``(J_r, J_l)`` by the series ``Σ (∓ad τ)^k/(k+1)!`` (the definition;
        slow: the tests check the closed forms against it)."""
        with mp.workdps(mp.dps + 2):
            jr, jl = _dexp_series(self, mpv(tau))
        return jr, jl

    @_prec
    def jr(self, tau) -> list:
        """``J_r(τ) = J_l(−τ)`` (closed form at raised precision)."""
        return _jl_cached(self.name, tuple(-x for x in mpv(tau)))

    @_prec
    def jl(self, tau) -> list:
        """``J_l(τ)`` (closed form at raised precision)."""
        return _jl_cached(self.name, tuple(mpv(tau)))

    @_prec
    def jr_inv(self, tau) -> list:
        """``J_r⁻¹(τ)``: the inverse of the matrix ``J_r(τ)``."""
        return _jl_inv_cached(self.name, tuple(-x for x in mpv(tau)))

    @_prec
    def jl_inv(self, tau) -> list:
        """``J_l⁻¹(τ)``: the inverse of the matrix ``J_l(τ)``."""
        return _jl_inv_cached(self.name, tuple(mpv(tau)))

    @_prec
    def act_jacobians(self, x: Elem, p) -> tuple[list, list]:
        """``∂(X Exp(δ) p)/∂δ = [X e_i^ p̃]_i`` (right perturbation) and ``∂/∂p = R``."""
        p = mpv(p)
        pt = p + [mpf(1)] if self.has_t else p
        m = self._hom(x)
        cols = [mv(mm(m, self.hat(self._basis(i))), pt)[: self.point_dim] for i in range(self.dof)]
        return tr(cols), self.rot_matrix(x.rot)


def _dexp_series(g: Ref, tau) -> tuple[list, list]:
    """``(J_r, J_l) = (Σ_k (−A)^k/(k+1)!, Σ_k A^k/(k+1)!)`` with ``A = ad(τ)``.

    The terms grow like ``θ^k/(k+1)!`` (θ the rotation angle; a translation
    enters linearly), so past ``k ≈ θ`` they fall monotonically: the sum stops
    there once a term is below the working precision relative to the sum.
    For the 3D groups the rotation block ``K = [φ]×`` has the powers
    ``K^(2m+1) = (−θ²)^m K``, ``K^(2m+2) = (−θ²)^m K²`` (exact, from
    ``K³ = −θ² K``), which saves the matrix products of the rotation block;
    SE(3)'s ``A = [[K, P], [0, K]]`` has ``A^k = [[K^k, M_k], [0, K^k]]`` with
    ``M_1 = P``, ``M_(k+1) = K M_k + P K^k``.
    """
    tau = list(tau)
    rho, phi = g._split(tau)
    theta = norm(phi)
    tol = mpf(10) ** (-(mp.dps + 2))
    if g.name in ("SO3", "SE3"):
        return _dexp_series_3d(phi, rho, theta, tol)
    a = g.ad(tau)
    n = g.dof
    jr, jl, term = eye(n), eye(n), eye(n)
    k = 0
    while True:
        k += 1
        term = mscale(mpf(1) / (k + 1), mm(term, a))
        jl = madd(jl, term)
        jr = madd(jr, term, -1 if k % 2 else 1)
        size = max(abs(v) for r in term for v in r)
        big = max(abs(v) for r in jl for v in r)
        if k > 2 * theta + 2 and size <= tol * big:
            break
        if k > 1000:  # pragma: no cover
            raise RuntimeError("dexp series did not converge")
    return jr, jl


def _dexp_series_3d(phi, rho, theta, tol) -> tuple[list, list]:
    k1 = _skew3(phi)
    k2 = mm(k1, k1)
    t2 = theta * theta
    # Σ_k s^k K^k/(k+1)! = I + a_s K + b K² (odd k in a, even k ≥ 2 in b)
    a, b = mpf(0), mpf(0)
    if rho is not None:
        p = _skew3(rho)
        pk1, pk2 = mm(p, k1), mm(p, k2)
        n = mscale(mpf(1) / 2, p)  # N_k = M_k/(k+1)!, k = 1
        even, odd = zeros(3), zeros(3)  # Σ N_k over even and odd k
    fact = mpf(1)
    k = 0
    while True:
        k += 1
        fact *= k + 1
        c = (-t2) ** ((k - 1) // 2)  # K^k = c K (k odd) or c K² (k even)
        coef = c / fact
        if k % 2:
            a += coef
        else:
            b += coef
        size = abs(coef) * max(mpf(1), t2)
        if rho is not None:
            acc = odd if k % 2 else even
            for i in range(3):
                acc[i] = [x + y for x, y in zip(acc[i], n[i], strict=True)]
            # N_(k+1) = (K N_k + P K^k/(k+1)!)/(k+2)
            pkk = pk1 if k % 2 else pk2
            kn = mm(k1, n)
            f = 1 / mpf(k + 2)
            n = [[(x + coef * y) * f for x, y in zip(kn[i], pkk[i], strict=True)] for i in range(3)]
            big = max(mpf(10) ** -(4 * mp.dps), max(abs(v) for r in odd for v in r))
            size = max(size, max(abs(v) for r in n for v in r) / big)
        if k > 2 * theta + 2 and size <= tol:
            break
        if k > 1000:  # pragma: no cover
            raise RuntimeError("dexp series did not converge")
    out = []
    for s in (-1, 1):  # J_r: (−ad)^k, J_l: ad^k
        d = madd(madd(eye(3), k1, s * a), k2, b)
        if rho is None:
            out.append(d)
        else:
            o = madd(even, odd, s)
            out.append([d[i] + o[i] for i in range(3)] + [[mpf(0)] * 3 + d[i] for i in range(3)])
    return out[0], out[1]


def _inv_jac(j) -> list:
    """Inverse of a Jacobian; SE(3)'s ``[[D, O], [0, D]]`` blockwise as
    ``[[D⁻¹, −D⁻¹ O D⁻¹], [0, D⁻¹]]`` (exact algebra), others by Gauss-Jordan."""
    if len(j) != 6:
        return inv(j)
    d = inv([r[:3] for r in j[:3]])
    o = mscale(-1, mm(mm(d, [r[3:] for r in j[:3]]), d))
    return [d[i] + o[i] for i in range(3)] + [[mpf(0)] * 3 + d[i] for i in range(3)]


@functools.lru_cache(maxsize=65536)
def _element_cached(name: str, data: bytes, dtype: str) -> Elem:
    return GROUPS[name]._element(np.frombuffer(data, dtype=dtype))


@functools.lru_cache(maxsize=8192)
def _jl_inv_cached(name: str, tau: tuple) -> list:
    with mp.workdps(DPS + 2):
        return _inv_jac(_jl_cached(name, tau))


@functools.lru_cache(maxsize=8192)
def _jl_cached(name: str, tau: tuple) -> list:
    with mp.workdps(DPS + 2):
        return _jl_closed(GROUPS[name], list(tau))


def _jl_closed(g: Ref, tau) -> list:
    """The left Jacobian ``J_l(τ)`` by its closed form (``J_r(τ) = J_l(−τ)``),
    the coefficients evaluated with the precision raised by four digits per
    decade of a small angle, so their cancellation is harmless:

    * SO(3): ``I + B K + C K²``, ``K = [φ]×``, ``B = (1 − cos θ)/θ²``,
      ``C = (θ − sin θ)/θ³`` (Solà et al. 2018, eq. 145);
    * SE(3): ``[[J_l(φ), Q(ρ, φ)], [0, J_l(φ)]]`` with Barfoot's
      ``Q = ½P + C(KP + PK + KPK) + E(K²P + PK² − 3KPK) + H(KPK² + K²PK)``,
      ``P = [ρ]×``, ``E = (θ²/2 + cos θ − 1)/θ⁴``,
      ``H = (2θ − 3 sin θ + θ cos θ)/(2θ⁵)`` (Barfoot 2017, eq. 7.86);
    * SE(2): ``J_l(τ) = J_r(−τ)`` with Solà et al.'s App. C
      ``J_r = [[A, b], [0, 1]]``, ``A = [[sin θ/θ, (1 − cos θ)/θ],
      [−(1 − cos θ)/θ, sin θ/θ]]``, ``b = [ρ₁ s − ρ₂ c, ρ₁ c + ρ₂ s]`` with
      ``s = (θ − sin θ)/θ²``, ``c = (1 − cos θ)/θ²``;
    * SO(2): ``1``.

    These are the textbook formulas; :meth:`Ref.dexp_series` (the definition)
    and :func:`numeric_jacobian` check them in the tests.
    """
    rho, phi = g._split(tau)
    if g.name == "SO2":
        return [[mpf(1)]]
    if g.name == "SE2":
        th = -phi[0]  # J_l(τ) = J_r(−τ): Solà's J_r at −τ
        r1, r2 = -rho[0], -rho[1]
        if th == 0:
            a, c, s2, c2 = mpf(1), mpf(0), mpf(0), mpf(1) / 2
        else:
            with mp.workdps(mp.dps + _extra_digits(th)):
                a = mpmath.sin(th) / th
                c = (1 - mpmath.cos(th)) / th
                s2 = (th - mpmath.sin(th)) / th**2
                c2 = (1 - mpmath.cos(th)) / th**2
        b = [r1 * s2 - r2 * c2, r1 * c2 + r2 * s2]
        z, o = mpf(0), mpf(1)
        return [[+a, +c, b[0]], [-c, +a, b[1]], [z, z, o]]
    theta = norm(phi)
    k = _skew3(phi)
    k2 = mm(k, k)
    if theta == 0:
        cb, cc, ce, ch = mpf(1) / 2, mpf(1) / 6, mpf(1) / 24, mpf(1) / 120
    else:
        with mp.workdps(mp.dps + _extra_digits(theta)):
            t = theta
            sn, cs = mpmath.sin(t), mpmath.cos(t)
            cb = (1 - cs) / t**2
            cc = (t - sn) / t**3
            ce = (t**2 / 2 + cs - 1) / t**4
            ch = (2 * t - 3 * sn + t * cs) / (2 * t**5)
    d = madd(madd(eye(3), k, cb), k2, cc)
    if rho is None:
        return d
    p = _skew3(rho)
    kp, pk = mm(k, p), mm(p, k)
    kpk = mm(kp, k)
    q = mscale(mpf(1) / 2, p)
    q = madd(q, madd(madd(kp, pk), kpk), cc)
    q = madd(q, madd(madd(mm(k, kp), mm(pk, k)), kpk, -3), ce)
    q = madd(q, madd(mm(kpk, k), mm(k, kpk)), ch)
    return [d[i] + q[i] for i in range(3)] + [[mpf(0)] * 3 + d[i] for i in range(3)]


class _SO3Rot:
    def _rot_norm(self, r):
        n = norm(r)
        if n == 0:
            raise ValueError("zero quaternion")
        return [x / n for x in r]

    def _rot_mul(self, a, b):
        return quat_mul(a, b)

    def _rot_inv(self, a):
        return [-a[0], -a[1], -a[2], a[3]]

    def _rot_exp(self, phi):
        return exp_quat_mp(phi)

    def _rot_log(self, r, near=None, either_tol=0.0):
        return quat_log(r, near, either_tol)

    @_prec
    def rot_matrix(self, r):
        return _quat_matrix(r)

    def _v(self, phi):
        theta = norm(phi)
        if theta == 0:
            return eye(3)
        with mp.workdps(mp.dps + _extra_digits(theta)):
            b = (1 - mpmath.cos(theta)) / theta**2
            c = (theta - mpmath.sin(theta)) / theta**3
            k = _skew3(phi)
            v = madd(madd(eye(3), k, b), mm(k, k), c)
        return [[+x for x in r] for r in v]


class _SO2Rot:
    def _rot_norm(self, r):
        n = norm(r)
        if n == 0:
            raise ValueError("zero rotation")
        return [r[0] / n, r[1] / n]

    def _rot_mul(self, a, b):
        return [a[0] * b[0] - a[1] * b[1], a[1] * b[0] + a[0] * b[1]]

    def _rot_inv(self, a):
        return [a[0], -a[1]]

    def _rot_exp(self, phi):
        return [mpmath.cos(phi[0]), mpmath.sin(phi[0])]

    def _rot_log(self, r, near=None, either_tol=0.0):
        c, s = r
        th = mpmath.atan2(s, c)
        if s == 0 and c < 0:
            th = +mp.pi
        if near is not None and mp.pi - abs(th) <= either_tol:
            alt = th - 2 * mp.pi if th > 0 else th + 2 * mp.pi
            if abs(alt - near[0]) < abs(th - near[0]):
                th = alt
        return [th]

    @_prec
    def rot_matrix(self, r):
        c, s = r
        return [[c, -s], [s, c]]

    def _v(self, phi):
        th = phi[0]
        if th == 0:
            return eye(2)
        with mp.workdps(mp.dps + _extra_digits(th)):
            a = mpmath.sin(th) / th
            b = (1 - mpmath.cos(th)) / th
        return [[+a, -b], [+b, +a]]


class RefSO3(_SO3Rot, Ref):
    name, dof, param_dim, point_dim, n, has_t, rot_dof = "SO3", 3, 4, 3, 3, False, 3

    @_prec
    def hat(self, tau):
        return _skew3(tau)

    @_prec
    def vee(self, m):
        return [(m[2][1] - m[1][2]) / 2, (m[0][2] - m[2][0]) / 2, (m[1][0] - m[0][1]) / 2]


class RefSE3(_SO3Rot, Ref):
    name, dof, param_dim, point_dim, n, has_t, rot_dof = "SE3", 6, 7, 3, 4, True, 3

    @_prec
    def hat(self, tau):
        k = _skew3(tau[3:])
        return [k[i] + [tau[i]] for i in range(3)] + [[mpf(0)] * 4]

    @_prec
    def vee(self, m):
        return [m[0][3], m[1][3], m[2][3]] + [
            (m[2][1] - m[1][2]) / 2,
            (m[0][2] - m[2][0]) / 2,
            (m[1][0] - m[0][1]) / 2,
        ]


class RefSO2(_SO2Rot, Ref):
    name, dof, param_dim, point_dim, n, has_t, rot_dof = "SO2", 1, 2, 2, 2, False, 1

    @_prec
    def hat(self, tau):
        z = mpf(0)
        return [[z, -tau[0]], [tau[0], z]]

    @_prec
    def vee(self, m):
        return [(m[1][0] - m[0][1]) / 2]


class RefSE2(_SO2Rot, Ref):
    name, dof, param_dim, point_dim, n, has_t, rot_dof = "SE2", 3, 4, 2, 3, True, 1

    @_prec
    def hat(self, tau):
        z = mpf(0)
        return [[z, -tau[2], tau[0]], [tau[2], z, tau[1]], [z, z, z]]

    @_prec
    def vee(self, m):
        return [m[0][2], m[1][2], (m[1][0] - m[0][1]) / 2]


GROUPS: dict[str, Ref] = {g.name: g for g in (RefSO2(), RefSE2(), RefSO3(), RefSE3())}
"""The reference of each group by name."""


# --------------------------------------------- numerical differentiation


def numeric_jacobian(g_in: Ref | None, g_out: Ref | None, f, x, dim_in: int, h_digits=30) -> list:
    """The Jacobian of ``f`` at ``x`` by central differences at high precision.

    ``g_in`` is the group of the input (``None``: a vector, perturbed by ``+``),
    ``g_out`` that of the output (``None``: a vector, compared by ``−``); on a
    group the perturbation is ``X ⊕ δ = X Exp(δ)`` and the difference
    ``Y ⊖ Y₀ = Log(Y₀⁻¹ Y)`` (right perturbations, Solà et al. 2018). With
    ``2·h_digits`` extra digits and step ``10^-h_digits`` the truncation error
    ``O(h²)`` and the rounding error are both ~``10^-(DPS+…)``.
    """
    with mp.workdps(DPS + 2 * h_digits + 10):
        h = mpf(10) ** -h_digits
        y0 = f(x)
        cols = []
        for i in range(dim_in):
            e = [mpf(int(j == i)) * h for j in range(dim_in)]
            if g_in is None:
                xp = [a + b for a, b in zip(x, e, strict=True)]
                xm = [a - b for a, b in zip(x, e, strict=True)]
            else:
                xp = g_in.compose(x, g_in.exp(e))
                xm = g_in.compose(x, g_in.exp([-v for v in e]))
            yp, ym = f(xp), f(xm)
            if g_out is None:
                d = [(a - b) / (2 * h) for a, b in zip(yp, ym, strict=True)]
            else:
                lp = g_out.log(g_out.compose(g_out.inverse(y0), yp))
                lm = g_out.log(g_out.compose(g_out.inverse(y0), ym))
                d = [(a - b) / (2 * h) for a, b in zip(lp, lm, strict=True)]
            cols.append(d)
        return tr(cols)
