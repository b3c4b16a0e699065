//! Unit quaternions `[x, y, z, w]` (Hamilton convention, scalar last) and their
//! conversions to and from rotation matrices.
//!
//! All functions take and return plain arrays so they can serve as kernels over
//! flat parameter buffers (see [`crate::batch`]).

use crate::real::{norm, Real};

/// A quaternion `[x, y, z, w]`, scalar last.
pub type Quat<T> = [T; 4];
/// A row-major 3×3 matrix.
pub type Mat3<T> = [[T; 3]; 3];

/// The identity rotation `[0, 0, 0, 1]`.
#[inline(always)]
pub fn identity<T: Real>() -> Quat<T> {
    [T::ZERO, T::ZERO, T::ZERO, T::ONE]
}

/// Hamilton product `a ⊗ b` (rotate by `b` first, then by `a`).
///
/// `(a ⊗ b).w = a.w b.w − a.v·b.v`, `(a ⊗ b).v = a.w b.v + b.w a.v + a.v × b.v`.
#[inline(always)]
pub fn mul<T: Real>(a: &Quat<T>, b: &Quat<T>) -> Quat<T> {
    let [ax, ay, az, aw] = *a;
    let [bx, by, bz, bw] = *b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

/// One Newton step towards unit norm: `q · (3 − ‖q‖²)/2`.
///
/// For `‖q‖ = 1 + δ` the result has norm `1 − 1.5 δ² + O(δ³)`, so a product of
/// unit quaternions (δ of a few eps) comes back to unit norm to rounding, without
/// a square root or a division. Used after every composition, which keeps long
/// chains of products on the group.
#[inline(always)]
pub fn renormalize_near_unit<T: Real>(q: &Quat<T>) -> Quat<T> {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let f = (T::from_f64(3.0) - n2) * T::HALF;
    [q[0] * f, q[1] * f, q[2] * f, q[3] * f]
}

/// Product of two unit quaternions, renormalized (see [`renormalize_near_unit`]).
#[inline(always)]
pub fn compose<T: Real>(a: &Quat<T>, b: &Quat<T>) -> Quat<T> {
    renormalize_near_unit(&mul(a, b))
}

/// Conjugate `[−x, −y, −z, w]`: the inverse of a unit quaternion.
#[inline(always)]
pub fn conj<T: Real>(q: &Quat<T>) -> Quat<T> {
    [-q[0], -q[1], -q[2], q[3]]
}

/// Rotates `p` by the unit quaternion `q`: `q ⊗ [p, 0] ⊗ q*`.
///
/// Computed as `R p` with `R` the homogeneous form of [`to_matrix`], each row a
/// three-term dot product; the division by `‖q‖²` is replaced by the factor
/// `2 − ‖q‖²`, which equals `1/‖q‖²` to `O(δ²)` for a stored unit quaternion
/// (`‖q‖² = 1 + δ`, δ a few eps), so the matrix is still blind to its norm
/// error. Measured against an extended-precision reference over 2·10⁶ random
/// rotations and points, its worst norm-wise relative error is 2.5 eps
/// (float32: 2.3), against 6.0 eps (5.2) for the shorter
/// `t = 2 v × p`, `p' = p + w t + v × t`, whose nested cross products cancel
/// and which sees the norm error as an error `δ (R − I) p`.
/// Several points rotated by one quaternion can share the matrix:
/// [`rotation_matrix_for_act`] once, then [`mat_vec`] per point (the same
/// results). A non-finite result of finite components near the float limit
/// (whose dot products can overflow before the result does) is recomputed at
/// a power-of-two scale, so it is `±∞` only where the exact result overflows.
#[inline(always)]
pub fn rotate<T: Real>(q: &Quat<T>, p: &[T; 3]) -> [T; 3] {
    rotate_with(q, &rotation_matrix_for_act(q), p)
}

/// [`rotate`] with `m = rotation_matrix_for_act(q)` given (formed once for
/// many points; the same bits).
#[inline(always)]
pub fn rotate_with<T: Real>(q: &Quat<T>, m: &Mat3<T>, p: &[T; 3]) -> [T; 3] {
    let y = mat_vec(m, p);
    if y[0].is_finite() && y[1].is_finite() && y[2].is_finite() {
        return y;
    }
    rotate_rescaled(q, p)
}

#[cold]
fn rotate_rescaled<T: Real>(q: &Quat<T>, p: &[T; 3]) -> [T; 3] {
    let m = p[0].abs().max(p[1].abs()).max(p[2].abs());
    let r = rotation_matrix_for_act(q);
    if p.iter().any(|x| x.is_nan()) || m == T::ZERO {
        return mat_vec(&r, p);
    }
    if !m.is_finite() {
        // an infinite component (an overflowed translation): zero entries of
        // the matrix contribute exactly zero, not ∞ · 0 = NaN
        return core::array::from_fn(|i| {
            (0..3).fold(T::ZERO, |acc, j| acc + crate::real::mul0(r[i][j], p[j]))
        });
    }
    let s = m.pow2_floor();
    let y = mat_vec(&r, &[p[0] / s, p[1] / s, p[2] / s]);
    [y[0] * s, y[1] * s, y[2] * s]
}

/// The rotation matrix [`rotate`] uses: [`to_matrix`]'s homogeneous form with
/// `1/‖q‖²` replaced by `2 − ‖q‖²` (equal to `O(δ²)` for a stored unit
/// quaternion, `‖q‖² = 1 + δ`), folded into the doubled components.
#[inline(always)]
pub fn rotation_matrix_for_act<T: Real>(q: &Quat<T>) -> Mat3<T> {
    let [x, y, z, w] = *q;
    let (xx, yy, zz, ww) = (x * x, y * y, z * z, w * w);
    let inv = T::TWO - ((xx + yy) + (zz + ww));
    let (xi, yi, zi) = ((x + x) * inv, (y + y) * inv, (z + z) * inv);
    let (xy, xz, yz) = (x * yi, x * zi, y * zi);
    let (wx, wy, wz) = (w * xi, w * yi, w * zi);
    [
        [((ww + xx) - (yy + zz)) * inv, xy - wz, xz + wy],
        [xy + wz, ((ww + yy) - (xx + zz)) * inv, yz - wx],
        [xz - wy, yz + wx, ((ww + zz) - (xx + yy)) * inv],
    ]
}

/// `m p` for a 3×3 matrix, each entry a left-to-right three-term dot product.
#[inline(always)]
pub fn mat_vec<T: Real>(m: &Mat3<T>, p: &[T; 3]) -> [T; 3] {
    [
        m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2],
        m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2],
        m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2],
    ]
}

/// Scales `q` to unit norm. Returns `None` for a zero or non-finite quaternion.
///
/// The norm is computed with rescaling ([`crate::real::norm`]), so quaternions of
/// norm `1e200` or `1e-200` normalize to full precision.
#[inline]
pub fn normalize<T: Real>(q: &[T; 4]) -> Option<Quat<T>> {
    if !q.iter().all(|x| x.is_finite()) {
        return None;
    }
    let n = norm(q);
    if n.is_nan() || n <= T::ZERO {
        return None;
    }
    // an infinite norm of finite entries (beyond the float maximum) is rescaled too
    if !n.is_finite() || n > T::SQRT_MAX || n < T::SQRT_MIN_POSITIVE {
        // Rescale by the largest magnitude first: the scaled quaternion has a
        // norm in [1, 2], so neither a reciprocal nor a subnormal norm loses bits.
        let m = q.iter().fold(T::ZERO, |m, x| m.max(x.abs()));
        let y = [q[0] / m, q[1] / m, q[2] / m, q[3] / m];
        let inv = T::ONE / norm(&y);
        return Some([y[0] * inv, y[1] * inv, y[2] * inv, y[3] * inv]);
    }
    let inv = T::ONE / n;
    Some([q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv])
}

/// Modified Rodrigues parameters `p = u tan(θ/4)` of a unit quaternion:
/// `p = s v / (1 + s w)` with `s = sign(w)` (`+1` at `w = 0`), so `‖p‖ ≤ 1`
/// (the angle taken in `[0, π]`; at exactly π, `‖p‖ = 1` and the stored sign
/// kept). Shuster, "A survey of attitude representations", J. Astronaut. Sci.
/// 41(4), 1993, eqs. (250)–(251); scipy's `as_mrp`. The denominator is in
/// `[1, 2]`: no cancellation, each component within 2 rounding errors.
#[inline(always)]
pub fn to_mrp<T: Real>(q: &Quat<T>) -> [T; 3] {
    let s = if q[3] < T::ZERO { -T::ONE } else { T::ONE };
    let d = T::ONE + s * q[3];
    [s * q[0] / d, s * q[1] / d, s * q[2] / d]
}

/// The unit quaternion of modified Rodrigues parameters `p`:
/// `q = [2p, 1 − ‖p‖²] / (1 + ‖p‖²)` (Shuster 1993, eq. (253)), normalized.
/// `‖p‖ > 1` (the shadow set, angles beyond π) gives `w < 0`, as the formula
/// does; it is evaluated as `−q(pˢ)` of the shadow `pˢ = −p/‖p‖²` (an exact
/// identity of the formula), so no square overflows however large `p` is (the
/// limit `‖p‖ → ∞` is the identity, `[0, 0, 0, −1]`). Finite input assumed.
#[inline(always)]
pub fn from_mrp<T: Real>(p: &[T; 3]) -> Quat<T> {
    let two = T::ONE + T::ONE;
    let direct = |p: &[T; 3]| {
        let n2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        let d = T::ONE + n2;
        [
            two * p[0] / d,
            two * p[1] / d,
            two * p[2] / d,
            (T::ONE - n2) / d,
        ]
    };
    let m = p[0].abs().max(p[1].abs()).max(p[2].abs());
    let q = if m <= T::ONE {
        direct(p)
    } else {
        // pˢ = −p/‖p‖² = −u/(m ‖u‖²) with u = p/m, ‖u‖² ∈ [1, 3]
        let u = [p[0] / m, p[1] / m, p[2] / m];
        let k = m * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        let qs = direct(&[-u[0] / k, -u[1] / k, -u[2] / k]);
        [-qs[0], -qs[1], -qs[2], -qs[3]]
    };
    normalize(&q).unwrap_or(q)
}

/// The canonical one of `±q`: `w > 0`, or for `w = 0` the first non-zero of
/// `x, y, z` positive (scipy's `canonical=True`).
#[inline(always)]
pub fn canonical<T: Real>(q: &Quat<T>) -> Quat<T> {
    let flip = if q[3] != T::ZERO {
        q[3] < T::ZERO
    } else if q[0] != T::ZERO {
        q[0] < T::ZERO
    } else if q[1] != T::ZERO {
        q[1] < T::ZERO
    } else {
        q[2] < T::ZERO
    };
    if flip {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        *q
    }
}

/// Rotation matrix of a unit quaternion.
///
/// `R = ((w² − ‖v‖²) I + 2 v vᵀ + 2w [v]×) / ‖q‖²`, which for a unit `q` is
/// `I + 2w[v]× + 2[v]×²`, written out entry by entry: diagonal
/// `(w² + x² − y² − z²)/‖q‖²`, …, off-diagonal `2(xy − wz)/‖q‖²`, ….
///
/// The homogeneous form divided by the computed `‖q‖²` does not see the norm
/// error of a stored quaternion (a unit quaternion is unit only to an eps or
/// two): `I + 2w[v]× + 2[v]×²` turns a norm error `δ` into a matrix error
/// `2δ (R − I)`, up to 5 eps in norm-wise relative error, while this form stays
/// below 2 eps (measured against an extended-precision reference).
#[inline(always)]
pub fn to_matrix<T: Real>(q: &Quat<T>) -> Mat3<T> {
    let [x, y, z, w] = *q;
    let (xx, yy, zz, ww) = (x * x, y * y, z * z, w * w);
    let inv = T::ONE / ((xx + yy) + (zz + ww));
    let (x2, y2, z2) = (x + x, y + y, z + z);
    let (xy, xz, yz) = (x * y2, x * z2, y * z2);
    let (wx, wy, wz) = (w * x2, w * y2, w * z2);
    [
        [
            ((ww + xx) - (yy + zz)) * inv,
            (xy - wz) * inv,
            (xz + wy) * inv,
        ],
        [
            (xy + wz) * inv,
            ((ww + yy) - (xx + zz)) * inv,
            (yz - wx) * inv,
        ],
        [
            (xz - wy) * inv,
            (yz + wx) * inv,
            ((ww + zz) - (xx + yy)) * inv,
        ],
    ]
}

/// The symmetric 4×4 matrix `P` with `P = 4 q qᵀ` when `m` is the rotation matrix
/// of `q` (rows and columns ordered `x, y, z, w`).
///
/// For any matrix, `P = 3K + I` where `K` is Bar-Itzhack's matrix, whose dominant
/// eigenvector is the quaternion of the rotation nearest to `m` in the Frobenius
/// norm (I. Y. Bar-Itzhack, "New method for extracting the quaternion from a
/// rotation matrix", J. Guidance 23(6), 2000). Its trace is always 4.
#[inline(always)]
fn pivot_matrix<T: Real>(m: &Mat3<T>) -> [[T; 4]; 4] {
    let one = T::ONE;
    let xx = one + m[0][0] - m[1][1] - m[2][2];
    let yy = one - m[0][0] + m[1][1] - m[2][2];
    let zz = one - m[0][0] - m[1][1] + m[2][2];
    let ww = one + m[0][0] + m[1][1] + m[2][2];
    let xy = m[0][1] + m[1][0];
    let xz = m[0][2] + m[2][0];
    let yz = m[1][2] + m[2][1];
    let xw = m[2][1] - m[1][2];
    let yw = m[0][2] - m[2][0];
    let zw = m[1][0] - m[0][1];
    [
        [xx, xy, xz, xw],
        [xy, yy, yz, yw],
        [xz, yz, zz, zw],
        [xw, yw, zw, ww],
    ]
}

/// Quaternion of a rotation matrix by the largest-pivot (Shepperd) method.
///
/// The column of [`pivot_matrix`] with the largest diagonal entry is `4 q_k q`,
/// normalized; every entry is a sum or difference of matrix entries, so a
/// near-identity rotation keeps the full relative precision of its small skew
/// part (an arccos of the trace would not). Assumes `m` is a rotation.
#[inline]
pub fn from_matrix<T: Real>(m: &Mat3<T>) -> Quat<T> {
    let p = pivot_matrix(m);
    let col = shepperd_column(&p);
    normalize(&col).unwrap_or_else(identity)
}

#[inline(always)]
fn shepperd_column<T: Real>(p: &[[T; 4]; 4]) -> Quat<T> {
    let mut k = 3;
    for i in 0..3 {
        if p[i][i] > p[k][k] {
            k = i;
        }
    }
    p[k]
}

/// Quaternion of the rotation nearest (Frobenius norm) to a near-orthogonal `m`.
///
/// Starts from the Shepperd column and runs power iterations `q ← P q / ‖P q‖`
/// on the pivot matrix until `q` stops changing (at most 32 steps). For an exact
/// rotation `P = 4 q qᵀ` and the first step is already exact; for a matrix at
/// distance δ from orthogonal each step shrinks the error by about δ/4. Every
/// step is a sum of products of matrix entries with quaternion entries, so small
/// rotations keep full relative accuracy (unlike `U Vᵀ` from an SVD).
#[inline]
pub fn from_matrix_nearest<T: Real>(m: &Mat3<T>) -> Quat<T> {
    let p = pivot_matrix(m);
    let mut q = match normalize(&shepperd_column(&p)) {
        Some(q) => q,
        None => return identity(),
    };
    let tol = T::EPSILON * T::HALF;
    for _ in 0..32 {
        let mut next = [T::ZERO; 4];
        for (i, row) in p.iter().enumerate() {
            next[i] = row[0] * q[0] + row[1] * q[1] + row[2] * q[2] + row[3] * q[3];
        }
        let next = match normalize(&next) {
            Some(n) => n,
            None => break,
        };
        let mut change = T::ZERO;
        for i in 0..4 {
            change = change.max((next[i] - q[i]).abs());
        }
        q = next;
        if change <= tol {
            break;
        }
    }
    q
}

/// [`from_matrix_nearest`] for a matrix whose orthogonality error
/// `max |mᵀm − I|` is already known: when it is at most `16 EPSILON` (every
/// rotation matrix rounded to the float type), a single power step from the
/// Shepperd column is exact to rounding (the error after one step is of order
/// δ²), so the loop and its convergence test are skipped.
#[inline]
pub fn from_matrix_nearest_known<T: Real>(m: &Mat3<T>, ortho_err: T) -> Quat<T> {
    if ortho_err > T::from_f64(16.0) * T::EPSILON {
        return from_matrix_nearest(m);
    }
    let p = pivot_matrix(m);
    let c = shepperd_column(&p);
    let mut next = [T::ZERO; 4];
    for (i, row) in p.iter().enumerate() {
        next[i] = row[0] * c[0] + row[1] * c[1] + row[2] * c[2] + row[3] * c[3];
    }
    normalize(&next).unwrap_or_else(identity)
}

/// Determinant of a 3×3 matrix.
#[inline(always)]
pub fn det3<T: Real>(m: &Mat3<T>) -> T {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Largest entry of `|mᵀ m − I|`: how far `m` is from orthogonal.
#[inline(always)]
pub fn orthogonality_error<T: Real>(m: &Mat3<T>) -> T {
    let mut e = T::ZERO;
    for i in 0..3 {
        for j in i..3 {
            let mut s = m[0][i] * m[0][j] + m[1][i] * m[1][j] + m[2][i] * m[2][j];
            if i == j {
                s -= T::ONE;
            }
            e = e.max(s.abs());
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_matches_matrix_product() {
        let a = normalize(&[0.1f64, -0.7, 0.3, 0.5]).unwrap();
        let b = normalize(&[-0.4f64, 0.2, 0.9, -0.1]).unwrap();
        let ab = to_matrix(&mul(&a, &b));
        let (ma, mb) = (to_matrix(&a), to_matrix(&b));
        for i in 0..3 {
            for j in 0..3 {
                let s: f64 = (0..3).map(|k| ma[i][k] * mb[k][j]).sum();
                assert!((s - ab[i][j]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn matrix_round_trip_all_pivots() {
        for q in [
            [0.0f64, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.5, 0.5, -0.5, 0.5],
        ] {
            let back = canonical(&from_matrix(&to_matrix(&q)));
            let q = canonical(&q);
            for i in 0..4 {
                assert!((back[i] - q[i]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn matrix_does_not_see_the_norm() {
        // homogeneous form over ‖q‖²: scaling q by 2 is exact, so bit-identical
        let q = normalize(&[0.3f64, -0.5, 0.7, 0.4]).unwrap();
        let q2 = [2.0 * q[0], 2.0 * q[1], 2.0 * q[2], 2.0 * q[3]];
        assert_eq!(to_matrix(&q), to_matrix(&q2));
        // a norm error of a few eps (as in a stored quaternion) stays invisible
        let k = 1.0 + 4.0 * f64::EPSILON;
        let qk = [k * q[0], k * q[1], k * q[2], k * q[3]];
        let (a, b) = (to_matrix(&q), to_matrix(&qk));
        for i in 0..3 {
            for j in 0..3 {
                assert!((a[i][j] - b[i][j]).abs() <= 2.0 * f64::EPSILON, "{i} {j}");
            }
        }
    }

    #[test]
    fn huge_and_tiny_norms() {
        for s in [1e200f64, 1e-200, 1e-310] {
            let q = normalize(&[s, 0.0, -s, 0.0]).unwrap();
            assert!((q[0] - core::f64::consts::FRAC_1_SQRT_2).abs() < 2e-16);
        }
        assert!(normalize(&[0.0f64; 4]).is_none());
        assert!(normalize(&[f64::NAN, 0.0, 0.0, 1.0]).is_none());
    }
}
