//! SO(3) over many elements, a SIMD block at a time: `Exp` and `Log`, the
//! right Jacobian, compose, act, and the conversions (`from_params`:
//! normalized quaternions; `to_matrix`, `from_matrix`).
//!
//! The same formulas as [`crate::so3::exp`] and [`crate::so3::log`] (and the
//! others'), with
//! the same branches taken per element by blends, written once over
//! [`Lanes`] and compiled for AVX2 + FMA (four float64 or eight float32
//! lanes). The elementary functions are this crate's ([`super::math`]):
//! `sin`/`cos` within 0.75 ulp, `atan2` within 0.61 ulp, where libm's are
//! correctly rounded or nearly, so **the results can differ from the
//! element-wise functions in the last bits** (both are tested against
//! mpmath). On one machine every element gets the same bits wherever it
//! sits in a batch: lanes are independent, the last partial block is
//! padded, and the elements a block cannot take exactly (non-finite input,
//! a norm that needs rescaling, an angle beyond the reduction's range) are
//! computed by the element-wise function, which depends on the element
//! alone.

use crate::real::Real;

#[cfg(target_arch = "x86_64")]
use super::lanes::Lanes;

/// `Exp` of `n` rotation vectors `w` (`3n` values) into `n` quaternions
/// `out` (`4n`): [`crate::so3::exp`] of each, vectorized where the CPU has
/// AVX2 and FMA (four float64 or eight float32 lanes), else that function's
/// loop. Returns whether every entry of `w` was finite.
pub fn exp_many<T: Real>(w: &[T], out: &mut [T]) -> bool {
    assert_eq!(w.len() / 3, out.len() / 4);
    super::on_lanes!(T, exp_avx2(w; out));
    for (x, o) in w.chunks_exact(3).zip(out.chunks_exact_mut(4)) {
        o.copy_from_slice(&crate::so3::exp(x.try_into().unwrap()));
    }
    crate::batch::first_non_finite(w, 3).is_none()
}

/// `Log` of `n` unit quaternions `q` (`4n` values) into `n` rotation
/// vectors `out` (`3n`): [`crate::so3::log`] of each, vectorized like
/// [`exp_many`].
pub fn log_many<T: Real>(q: &[T], out: &mut [T]) {
    assert_eq!(q.len() / 4, out.len() / 3);
    super::on_lanes!(T, log_avx2(q; out));
    for (x, o) in q.chunks_exact(4).zip(out.chunks_exact_mut(3)) {
        o.copy_from_slice(&crate::so3::log(x.try_into().unwrap()));
    }
}

/// `x² + y² + z² (+ …)` summed left to right, as [`crate::real::norm`]
/// does, and whether `norm` would return its square root as is (the sum
/// neither overflowed nor lost bits to underflow, or every component is zero).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn sum_sq<V: Lanes, const K: usize>(v: [V; K]) -> (V, V) {
    let mut s = v[0].mul(v[0]);
    for x in &v[1..] {
        s = s.add(x.mul(*x));
    }
    let t = |v: V::S| V::splat(v.to_f64());
    let small = V::S::SQRT_MIN_POSITIVE * V::S::SQRT_MIN_POSITIVE * V::S::from_f64(256.0);
    let big = V::S::SQRT_MAX * V::S::SQRT_MAX * V::S::HALF;
    let zero = V::splat(0.0);
    // zero only when every component is (squares that underflow to zero
    // are rescaled by `norm`)
    let mut all_zero = v[0].eq(zero);
    for x in &v[1..] {
        all_zero = all_zero.and(x.eq(zero));
    }
    let fast = t(small).lt(s).and(s.lt(t(big))).or(all_zero);
    (s, fast)
}

/// [`crate::so3::exp`] of the rotation vectors `v` lane by lane, with what
/// SE(3)'s `Exp` shares: the quaternion, the lanes it holds exactly
/// (`good`: the others are left to the element-wise function), `θ` and
/// `sin(θ/2)` (valid in the `good` lanes at or above the series threshold).
#[cfg(target_arch = "x86_64")]
pub(crate) struct ExpLanes<V> {
    pub q: [V; 4],
    pub good: V,
    pub theta: V,
    pub sin_half: V,
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn exp_lanes<V: Lanes>(v: [V; 3]) -> ExpLanes<V> {
    let c = |v: V::S| V::splat(v.to_f64());
    let (s, fast) = sum_sq(v);
    let theta = s.sqrt();
    let (sn, cs, ok) = super::math::sincos(theta.mul(c(V::S::HALF)));
    // the series below EPSILON^(1/4), as `series::half_angle_coeffs`
    let ser = theta.lt(c(V::S::EPS_POW_QUARTER));
    let t2 = theta.mul(theta);
    let c_ser = c(V::S::ONE)
        .sub(t2.mul(c(V::S::from_f64(1.0 / 8.0))))
        .add(t2.mul(t2).mul(c(V::S::from_f64(1.0 / 384.0))));
    let k_ser = c(V::S::HALF).sub(t2.mul(c(V::S::from_f64(1.0 / 48.0))));
    let k = sn.div(theta).blend(k_ser, ser);
    let cw = cs.blend(c_ser, ser);
    ExpLanes {
        q: [k.mul(v[0]), k.mul(v[1]), k.mul(v[2]), cw],
        good: fast.and(ok.or(ser)),
        theta,
        sin_half: sn,
    }
}

/// [`crate::so3::log`] of the quaternions `[x, y, z, w]` lane by lane: the
/// rotation vector, the lanes it holds exactly (`fast`) and `‖(x, y, z)‖`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn log_lanes<V: Lanes>([x, y, z, w]: [V; 4]) -> ([V; 3], V, V) {
    let c = |v: V::S| V::splat(v.to_f64());
    let one = V::S::ONE;
    let (s, fast) = sum_sq([x, y, z]);
    // `atan2` takes finite arguments: an infinite or NaN `w` element-wise
    let fast = fast.and(w.sub(w).eq(c(V::S::ZERO)));
    let n = s.sqrt();
    let aw = w.abs();
    // `series::atan_ratio(n, |w|)`, both branches
    let ser = n.lt(c(V::S::EPS_POW_QUARTER * V::S::HALF));
    let inv_w = c(one).div(aw);
    let xx = n.mul(inv_w);
    let third = c(V::S::from_f64(1.0 / 3.0));
    let f_ser = c(V::S::TWO)
        .mul(inv_w)
        .mul(c(one).sub(xx.mul(xx).mul(third)));
    let at = super::math::atan2(n, aw);
    let f = c(V::S::TWO).mul(at).div(n).blend(f_ser, ser);
    let f = f.blend(f.xor(V::splat(-0.0)), w.lt(c(V::S::ZERO)));
    ([f.mul(x), f.mul(y), f.mul(z)], fast, n)
}

/// [`exp_many`] in blocks; lanes outside the block's range by [`crate::so3::exp`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn exp_avx2<V: Lanes>(w: &[V::S], out: &mut [V::S]) -> bool {
    let mut finite = true;
    super::blocks(V::N, w, 3, out, 4, V::S::ZERO, |pi, po| {
        let e = exp_lanes(V::load3(pi));
        V::store4(e.q, po);
        super::redo_lanes(e.good, pi, po, |x: &[V::S; 3]| {
            finite &= x.iter().all(|v| v.is_finite());
            crate::so3::exp(x)
        });
    });
    finite
}

/// [`log_many`] in blocks; lanes outside the block's range by [`crate::so3::log`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn log_avx2<V: Lanes>(q: &[V::S], out: &mut [V::S]) {
    super::blocks(V::N, q, 4, out, 3, V::S::ZERO, |pi, po| {
        let (r, fast, _) = log_lanes(V::load4(pi));
        V::store3(r, po);
        super::redo_lanes(fast, pi, po, crate::so3::log);
    });
}

/// [`crate::quat::normalize`] of the quaternions `[x, y, z, w]` lane by lane
/// where [`crate::real::norm`] takes its fast path (the sum of squares in
/// `(2⁸ SQRT_MIN², SQRT_MAX²/2)`, so every entry is finite and no rescaling
/// is needed), with its bits (the same plain operations in the same order),
/// and those lanes.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn normalize_lanes<V: Lanes>(q: [V; 4]) -> ([V; 4], V) {
    let s = sum_sq(q).0;
    let small = V::S::SQRT_MIN_POSITIVE * V::S::SQRT_MIN_POSITIVE * V::S::from_f64(256.0);
    let big = V::S::SQRT_MAX * V::S::SQRT_MAX * V::S::HALF;
    let fast = V::splat(small.to_f64())
        .lt(s)
        .and(s.lt(V::splat(big.to_f64())));
    let inv = V::splat(1.0).div(s.sqrt());
    (
        [q[0].mul(inv), q[1].mul(inv), q[2].mul(inv), q[3].mul(inv)],
        fast,
    )
}

/// [`crate::so3::So3::from_params`] (`quat::normalize`, failing on a NaN or
/// infinite entry or a zero norm) of `n` quaternions (`4n` values) into
/// `out`, stopping at the first invalid one (its index, and why).
/// Vectorized with the bits of the element-wise function
/// ([`normalize_lanes`]); a lane off `norm`'s fast path (an invalid
/// quaternion, or one whose norm needs rescaling) is left to that function.
pub fn from_params_many<T: Real>(q: &[T], out: &mut [T]) -> Result<(), (usize, &'static str)> {
    assert_eq!(q.len() / 4, out.len() / 4);
    super::on_lanes!(T, from_params_avx2(q; out));
    from_params_each(q, out, 0)
}

/// The element-wise loop of [`from_params_many`]; error indices offset by `base`.
fn from_params_each<T: Real>(
    q: &[T],
    out: &mut [T],
    base: usize,
) -> Result<(), (usize, &'static str)> {
    use crate::lie::LieGroup;
    crate::lie::try_each::<crate::so3::So3<T>, [T; 4]>(q, out, crate::so3::So3::from_params)
        .map_err(|(k, e)| (base + k, e))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn from_params_avx2<V: Lanes>(
    q: &[V::S],
    out: &mut [V::S],
) -> Result<(), (usize, &'static str)> {
    let n = V::N;
    let full = q.len() / 4 / n;
    for b in 0..full {
        let (r, ok) = normalize_lanes(V::load4(q.as_ptr().add(4 * n * b)));
        V::store4(r, out.as_mut_ptr().add(4 * n * b));
        super::try_redo_lanes(ok, n * b, |e| {
            from_params_each(&q[4 * e..4 * e + 4], &mut out[4 * e..4 * e + 4], e)
        })?;
    }
    let done = full * n;
    from_params_each(&q[4 * done..], &mut out[4 * done..], done)
}

/// [`crate::quat::to_matrix`] of `n` quaternions (`4n` values) into `n`
/// row-major 3×3 matrices (`9n`), lane by lane with its bits (the same plain
/// operations in the same order; it has no special case).
pub fn to_matrix_many<T: Real>(q: &[T], out: &mut [T]) {
    assert_eq!(q.len() / 4, out.len() / 9);
    super::on_lanes!(T, to_matrix_avx2(q; out));
    crate::lie::to_matrix_many_each::<crate::so3::So3<T>>(q, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn to_matrix_avx2<V: Lanes>(q: &[V::S], out: &mut [V::S]) {
    // (the padded lanes of the last block divide by zero; they are dropped)
    super::blocks(V::N, q, 4, out, 9, V::S::ZERO, |pi, po| {
        let [x, y, z, w] = V::load4(pi);
        let (xx, yy, zz, ww) = (x.mul(x), y.mul(y), z.mul(z), w.mul(w));
        let inv = V::splat(1.0).div(xx.add(yy).add(zz.add(ww)));
        let (x2, y2, z2) = (x.add(x), y.add(y), z.add(z));
        let (xy, xz, yz) = (x.mul(y2), x.mul(z2), y.mul(z2));
        let (wx, wy, wz) = (w.mul(x2), w.mul(y2), w.mul(z2));
        let m = [
            ww.add(xx).sub(yy.add(zz)).mul(inv),
            xy.sub(wz).mul(inv),
            xz.add(wy).mul(inv),
            xy.add(wz).mul(inv),
            ww.add(yy).sub(xx.add(zz)).mul(inv),
            yz.sub(wx).mul(inv),
            xz.sub(wy).mul(inv),
            yz.add(wx).mul(inv),
            ww.add(zz).sub(xx.add(yy)).mul(inv),
        ];
        V::store9(m, po);
    });
}

/// [`crate::so3::So3::from_matrix_checked`] of `n` row-major 3×3 matrices
/// (`9n` values) into `n` quaternions (`4n`), stopping at the first invalid
/// matrix (its index, and why). Vectorized like [`exp_many`], with the bits
/// of the element-wise function: the same operations in the same order (the
/// checks, the Shepperd column, one power step, the normalization; all
/// plain IEEE operations), the branches by blends; a matrix that is invalid
/// or not orthogonal to rounding (which the element-wise function iterates
/// on) is left to that function.
pub fn from_matrix_many<T: Real>(m: &[T], out: &mut [T]) -> Result<(), (usize, &'static str)> {
    assert_eq!(m.len() / 9, out.len() / 4);
    super::on_lanes!(T, from_matrix_avx2(m; out));
    from_matrix_each(m, out, 0)
}

/// The element-wise loop of [`from_matrix_many`]; error indices offset by `base`.
fn from_matrix_each<T: Real>(
    m: &[T],
    out: &mut [T],
    base: usize,
) -> Result<(), (usize, &'static str)> {
    use crate::lie::LieGroup;
    crate::lie::try_each::<crate::so3::So3<T>, [T; 9]>(m, out, crate::so3::So3::from_matrix)
        .map_err(|(k, e)| (base + k, e))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn from_matrix_avx2<V: Lanes>(
    m: &[V::S],
    out: &mut [V::S],
) -> Result<(), (usize, &'static str)> {
    let c = |v: V::S| V::splat(v.to_f64());
    let one = c(V::S::ONE);
    let tol = c(V::S::from_f64(16.0) * V::S::EPSILON);
    let n = V::N;
    let full = m.len() / 9 / n;
    for b in 0..full {
        let p = m.as_ptr().add(9 * n * b);
        let mut a = [c(V::S::ZERO); 9];
        for (k, v) in a.iter_mut().enumerate() {
            *v = V::load_strided(p.add(k), 9);
        }
        let e = |r: usize, col: usize| a[3 * r + col];
        let zero = c(V::S::ZERO);
        // finite ⇔ v − v = 0
        let mut ok = a[0].sub(a[0]).eq(zero);
        for v in &a[1..] {
            ok = ok.and(v.sub(*v).eq(zero));
        }
        // `quat::orthogonality_error` ≤ 16 EPSILON, entry by entry
        for i in 0..3 {
            for j in i..3 {
                let mut s = e(0, i)
                    .mul(e(0, j))
                    .add(e(1, i).mul(e(1, j)))
                    .add(e(2, i).mul(e(2, j)));
                if i == j {
                    s = s.sub(one);
                }
                ok = ok.and(s.abs().le(tol));
            }
        }
        // `quat::det3` > 0
        let det = e(0, 0)
            .mul(e(1, 1).mul(e(2, 2)).sub(e(1, 2).mul(e(2, 1))))
            .sub(e(0, 1).mul(e(1, 0).mul(e(2, 2)).sub(e(1, 2).mul(e(2, 0)))))
            .add(e(0, 2).mul(e(1, 0).mul(e(2, 1)).sub(e(1, 1).mul(e(2, 0)))));
        ok = ok.and(zero.lt(det));
        // `quat::pivot_matrix`
        let (m00, m11, m22) = (e(0, 0), e(1, 1), e(2, 2));
        let xx = one.add(m00).sub(m11).sub(m22);
        let yy = one.sub(m00).add(m11).sub(m22);
        let zz = one.sub(m00).sub(m11).add(m22);
        let ww = one.add(m00).add(m11).add(m22);
        let xy = e(0, 1).add(e(1, 0));
        let xz = e(0, 2).add(e(2, 0));
        let yz = e(1, 2).add(e(2, 1));
        let xw = e(2, 1).sub(e(1, 2));
        let yw = e(0, 2).sub(e(2, 0));
        let zw = e(1, 0).sub(e(0, 1));
        let pm = [
            [xx, xy, xz, xw],
            [xy, yy, yz, yw],
            [xz, yz, zz, zw],
            [xw, yw, zw, ww],
        ];
        // the Shepperd column: the first largest diagonal entry, from w
        let mut best = ww;
        let mut col = pm[3];
        for (i, row) in pm.iter().enumerate().take(3) {
            let gt = best.lt(row[i]);
            best = best.blend(row[i], gt);
            for k in 0..4 {
                col[k] = col[k].blend(row[k], gt);
            }
        }
        // one power step, then `quat::normalize`
        let mut next = [zero; 4];
        for (x, row) in next.iter_mut().zip(&pm) {
            *x = row[0]
                .mul(col[0])
                .add(row[1].mul(col[1]))
                .add(row[2].mul(col[2]))
                .add(row[3].mul(col[3]));
        }
        let (q, fast) = normalize_lanes(next);
        V::store4(q, out.as_mut_ptr().add(4 * n * b));
        let ok = ok.and(fast);
        super::try_redo_lanes(ok, n * b, |e| {
            from_matrix_each(&m[9 * e..9 * e + 9], &mut out[4 * e..4 * e + 4], e)
        })?;
    }
    let done = full * n;
    from_matrix_each(&m[9 * done..], &mut out[4 * done..], done)
}

/// [`crate::quat::rotate`] of `n` quaternions (`4n` values) each on its
/// point (`3n`) into `out` (`3n`), with its bits: the rotation matrix
/// `quat::rotation_matrix_for_act` and the product in the same order, lane
/// by lane; a product that is not finite is left to `rotate` (its rescaled
/// path).
pub fn act_many<T: Real>(q: &[T], p: &[T], out: &mut [T]) {
    assert_eq!(q.len() / 4, p.len() / 3);
    assert_eq!(p.len(), out.len());
    super::on_lanes!(T, act_avx2(q, p; out));
    act_each(q, p, out);
}

/// The element-wise loop (`quat::rotate` of each, through `So3::act`).
fn act_each<T: Real>(q: &[T], p: &[T], out: &mut [T]) {
    crate::lie::act_many_each::<crate::so3::So3<T>>(q, p, out)
}

/// `quat::rotate` of the quaternion lanes `[x, y, z, w]` on the point lanes,
/// with its operations in its order: `quat::rotation_matrix_for_act`, then
/// `quat::mat_vec`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn rotate_lanes<V: Lanes>([x, y, z, w]: [V; 4], pt: [V; 3]) -> [V; 3] {
    let two = V::splat(2.0);
    // `quat::rotation_matrix_for_act`
    let (xx, yy, zz, ww) = (x.mul(x), y.mul(y), z.mul(z), w.mul(w));
    let inv = two.sub(xx.add(yy).add(zz.add(ww)));
    let (xi, yi, zi) = (x.add(x).mul(inv), y.add(y).mul(inv), z.add(z).mul(inv));
    let (xy, xz, yz) = (x.mul(yi), x.mul(zi), y.mul(zi));
    let (wx, wy, wz) = (w.mul(xi), w.mul(yi), w.mul(zi));
    let m = [
        [ww.add(xx).sub(yy.add(zz)).mul(inv), xy.sub(wz), xz.add(wy)],
        [xy.add(wz), ww.add(yy).sub(xx.add(zz)).mul(inv), yz.sub(wx)],
        [xz.sub(wy), yz.add(wx), ww.add(zz).sub(xx.add(yy)).mul(inv)],
    ];
    // `quat::mat_vec`
    let row = |r: usize| {
        m[r][0]
            .mul(pt[0])
            .add(m[r][1].mul(pt[1]))
            .add(m[r][2].mul(pt[2]))
    };
    [row(0), row(1), row(2)]
}

/// The element-wise pairs kernel shared by SO(3) and SE(3) `act`: `K`
/// parameters per element (the quaternion first, then, for `K = 7`, the
/// translation added to the rotated point), three values per point. A lane
/// whose result is not finite is computed by `each` (the element-wise
/// function's rescaled path) from its own parameters and point.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn act_pairs<V: Lanes, const K: usize>(
    x: &[V::S],
    p: &[V::S],
    out: &mut [V::S],
    each: impl Fn(&[V::S], &[V::S], &mut [V::S]),
) {
    let n = V::N;
    let full = p.len() / 3 / n;
    let zero = V::splat(0.0);
    for b in 0..full {
        let px = x.as_ptr().add(K * n * b);
        let (q, t) = if K == 4 {
            (V::load4(px), None)
        } else {
            let v = super::se3::load_k::<V, 7>(px);
            ([v[0], v[1], v[2], v[3]], Some([v[4], v[5], v[6]]))
        };
        let mut o = rotate_lanes(q, V::load3(p.as_ptr().add(3 * n * b)));
        if let Some(t) = t {
            // `Se::act`: the rotated point plus the translation
            o = [o[0].add(t[0]), o[1].add(t[1]), o[2].add(t[2])];
        }
        let fin = |v: V| v.sub(v).eq(zero);
        let ok = fin(o[0]).and(fin(o[1])).and(fin(o[2]));
        if ok.all() {
            V::store3(o, out.as_mut_ptr().add(3 * n * b));
            continue;
        }
        // the element-wise results first: `out` may be `p` itself (`out=`)
        let bad = !ok.bits();
        let mut fix = [[V::S::ZERO; 3]; 8];
        for l in (0..n).filter(|l| bad & (1 << l) != 0) {
            let e = n * b + l;
            each(&x[K * e..K * e + K], &p[3 * e..3 * e + 3], &mut fix[l]);
        }
        V::store3(o, out.as_mut_ptr().add(3 * n * b));
        for l in (0..n).filter(|l| bad & (1 << l) != 0) {
            let e = n * b + l;
            out[3 * e..3 * e + 3].copy_from_slice(&fix[l]);
        }
    }
    let d = n * full;
    each(&x[K * d..], &p[3 * d..], &mut out[3 * d..]);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn act_avx2<V: Lanes>(q: &[V::S], p: &[V::S], out: &mut [V::S]) {
    act_pairs::<V, 4>(q, p, out, act_each);
}

/// [`crate::quat::compose`] of `n` pairs of quaternions (`4n` values each)
/// into `out` (`4n`), with its bits: the Hamilton product and the Newton
/// step towards unit norm, the same operations in the same order (no fused
/// multiply-add), lane by lane. No input is special: a non-finite one gives
/// the element-wise function's non-finite result.
pub fn compose_many<T: Real>(a: &[T], b: &[T], out: &mut [T]) {
    assert_eq!(a.len(), b.len());
    assert_eq!(a.len(), out.len());
    super::on_lanes!(T, compose_avx2(a, b; out));
    compose_each(a, b, out);
}

/// The element-wise loop (`quat::compose` of each pair, through `So3::compose`).
fn compose_each<T: Real>(a: &[T], b: &[T], out: &mut [T]) {
    crate::lie::compose_many_each::<crate::so3::So3<T>>(a, b, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn compose_avx2<V: Lanes>(a: &[V::S], b: &[V::S], out: &mut [V::S]) {
    let n = V::N;
    let full = a.len() / 4 / n;
    let (three, half) = (V::splat(3.0), V::splat(0.5));
    for k in 0..full {
        let [ax, ay, az, aw] = V::load4(a.as_ptr().add(4 * n * k));
        let [bx, by, bz, bw] = V::load4(b.as_ptr().add(4 * n * k));
        // `quat::mul`
        let x = aw.mul(bx).add(ax.mul(bw)).add(ay.mul(bz)).sub(az.mul(by));
        let y = aw.mul(by).sub(ax.mul(bz)).add(ay.mul(bw)).add(az.mul(bx));
        let z = aw.mul(bz).add(ax.mul(by)).sub(ay.mul(bx)).add(az.mul(bw));
        let w = aw.mul(bw).sub(ax.mul(bx)).sub(ay.mul(by)).sub(az.mul(bz));
        // `quat::renormalize_near_unit`
        let n2 = x.mul(x).add(y.mul(y)).add(z.mul(z)).add(w.mul(w));
        let f = three.sub(n2).mul(half);
        V::store4(
            [x.mul(f), y.mul(f), z.mul(f), w.mul(f)],
            out.as_mut_ptr().add(4 * n * k),
        );
    }
    let d = 4 * n * full;
    compose_each(&a[d..], &b[d..], &mut out[d..]);
}

/// [`crate::so3::right_jacobian`] of `n` rotation vectors (`3n` values)
/// into `n` row-major 3×3 matrices (`9n`): `I − B [ω]× + C [ω]×²` with the
/// element-wise operations in their order (`hat`, `mul3`, `lincomb3`), the
/// coefficients `(B, C)` of `so3::v_coeffs` by blends of their series and
/// closed forms, `sin` by [`super::math::sincos`] (so the bits can differ
/// from the element-wise function's in the last place); lanes it cannot
/// take (non-finite, rescaled norms, θ > `large_angle`) element-wise.
/// Returns whether every entry of `w` was finite.
pub fn right_jacobian_many<T: Real>(w: &[T], out: &mut [T]) -> bool {
    assert_eq!(w.len() / 3, out.len() / 9);
    super::on_lanes!(T, right_jacobian_avx2(w; out));
    let mut finite = true;
    for (x, o) in w.chunks_exact(3).zip(out.chunks_exact_mut(9)) {
        let x: &[T; 3] = x.try_into().unwrap();
        finite &= x.iter().all(|v| v.is_finite());
        o.copy_from_slice(&crate::mat::flat3(&crate::so3::right_jacobian(x)));
    }
    finite
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn right_jacobian_avx2<V: Lanes>(w: &[V::S], out: &mut [V::S]) -> bool {
    let mut finite = true;
    let (zero, one) = (V::splat(0.0), V::splat(1.0));
    super::blocks(V::N, w, 3, out, 9, V::S::ZERO, |pi, po| {
        let v = V::load3(pi);
        let e = exp_lanes(v);
        let (b, c, ok) = super::se3::v_coeffs_lanes(e.theta, e.sin_half);
        let neg = |x: V| x.xor(V::splat(-0.0));
        // `hat(ω)` and `mul3(K, K)`, zeros included (their signs matter)
        let k = [
            [zero, neg(v[2]), v[1]],
            [v[2], zero, neg(v[0])],
            [neg(v[1]), v[0], zero],
        ];
        let nb = neg(b);
        let mut m = [zero; 9];
        for i in 0..3 {
            for j in 0..3 {
                let k2 = k[i][0]
                    .mul(k[0][j])
                    .add(k[i][1].mul(k[1][j]))
                    .add(k[i][2].mul(k[2][j]));
                let eye = if i == j { one } else { zero };
                // `lincomb3`: ((0 + 1·I) + (−B)·K) + C·K²
                m[3 * i + j] = zero.add(one.mul(eye)).add(nb.mul(k[i][j])).add(c.mul(k2));
            }
        }
        super::se3::store_k(&m, po);
        super::redo_lanes(e.good.and(ok), pi, po, |x: &[V::S; 3]| {
            finite &= x.iter().all(|v| v.is_finite());
            crate::mat::flat3(&crate::so3::right_jacobian(x))
        });
    });
    finite
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lie::LieGroup;

    use crate::simd::tests::lcg;

    /// The vectorized `from_matrix` gives the element-wise function's bits
    /// (and its errors, at the same index), for every remainder.
    #[test]
    fn from_matrix_many_matches_elementwise_bits() {
        let mut s = 11u64;
        for n in [0usize, 1, 3, 4, 5, 8, 9, 17, 203] {
            let mut m = Vec::new();
            for _ in 0..n {
                let w = [lcg(&mut s) * 3.0, lcg(&mut s) * 3.0, lcg(&mut s) * 3.0];
                m.extend_from_slice(&crate::so3::So3::<f64>::exp(&w).to_matrix());
            }
            if n > 9 {
                m[9 * 6 + 1] += 1e-9; // not orthogonal to rounding: iterated
            }
            let mut fast = vec![0.0; 4 * n];
            let mut want = vec![0.0; 4 * n];
            from_matrix_many(&m, &mut fast).unwrap();
            from_matrix_each(&m, &mut want, 0).unwrap();
            for (k, (a, b)) in fast.iter().zip(&want).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "{n} {k}: {a} {b}");
            }
            if n > 9 {
                m[9 * 7 + 4] = f64::NAN;
                m[9 * 8] *= -1.0;
                assert_eq!(from_matrix_many(&m, &mut fast).unwrap_err().0, 7);
            }
        }
    }

    /// The vectorized act of element-wise pairs gives `quat::rotate`'s bits
    /// (SO(3)) and `Se::act`'s (SE(3), through [`super::super::se3::act_many`]),
    /// for every remainder, with overflowing and non-finite points and
    /// translations.
    #[test]
    fn act_many_matches_elementwise_bits() {
        use crate::lie::LieGroup;
        fn same<T: Real>(a: &[T], b: &[T], what: &str) {
            for (x, y) in a.iter().zip(b) {
                assert!(
                    x.to_f64().to_bits() == y.to_f64().to_bits() || (x.is_nan() && y.is_nan()),
                    "{what}: {x:?} {y:?}"
                );
            }
        }
        fn check<T: Real>(q: &[T], x: &[T], p: &[T], n: usize) {
            let (mut a, mut b) = (vec![T::ZERO; 3 * n], vec![T::ZERO; 3 * n]);
            act_many(q, p, &mut a);
            act_each(q, p, &mut b);
            same(&a, &b, &format!("SO3 {n}"));
            super::super::se3::act_many(x, p, &mut a);
            for ((e, v), o) in x
                .chunks_exact(7)
                .zip(p.chunks_exact(3))
                .zip(b.chunks_exact_mut(3))
            {
                let g = crate::se3::Se3::<T>::from_params_unchecked(e.try_into().unwrap());
                o.copy_from_slice(&g.act(v.try_into().unwrap()));
            }
            same(&a, &b, &format!("SE3 {n}"));
        }
        let mut s = 21u64;
        for n in [0usize, 1, 3, 4, 5, 7, 8, 9, 17, 203] {
            let (mut q, mut x) = (Vec::new(), Vec::new());
            for k in 0..n {
                let w = [lcg(&mut s) * 3.0, lcg(&mut s) * 3.0, lcg(&mut s) * 3.0];
                let e = crate::so3::exp(&w);
                q.extend_from_slice(&e);
                x.extend_from_slice(&e);
                let t = match k {
                    13 => [1e308, 0.0, 0.0],
                    14 => [f64::INFINITY, 0.0, 0.0],
                    _ => [10.0 * lcg(&mut s), 10.0 * lcg(&mut s), 10.0 * lcg(&mut s)],
                };
                x.extend_from_slice(&t);
            }
            let mut p: Vec<f64> = (0..3 * n).map(|_| 1e3 * lcg(&mut s)).collect();
            if n > 9 {
                p[3..6].copy_from_slice(&[1e308, 1e308, -1e308]);
                p[7] = f64::INFINITY;
                p[11] = f64::NAN;
            }
            check(&q, &x, &p, n);
            let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
            check(&f32s(&q), &f32s(&x), &f32s(&p), n);
        }
    }

    /// The vectorized compose gives `quat::compose`'s bits for every
    /// remainder, with non-unit, huge and non-finite quaternions.
    #[test]
    fn compose_many_matches_elementwise_bits() {
        fn check<T: Real>(a: &[T], b: &[T]) {
            let (mut x, mut y) = (vec![T::ZERO; a.len()], vec![T::ZERO; a.len()]);
            compose_many(a, b, &mut x);
            compose_each(a, b, &mut y);
            for (u, v) in x.iter().zip(&y) {
                let same = u.to_f64().to_bits() == v.to_f64().to_bits();
                assert!(same || (u.is_nan() && v.is_nan()), "{u:?} {v:?}");
            }
        }
        let mut s = 23u64;
        for n in [0usize, 1, 3, 4, 5, 7, 8, 9, 17, 203] {
            let mut a: Vec<f64> = (0..4 * n).map(|_| lcg(&mut s)).collect();
            let b: Vec<f64> = (0..4 * n).map(|_| lcg(&mut s)).collect();
            if n > 9 {
                a[0] = 1e200;
                a[5] = f64::INFINITY;
                a[10] = f64::NAN;
            }
            check(&a, &b);
            let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
            check(&f32s(&a), &f32s(&b));
        }
    }

    /// `from_params_many` and `to_matrix_many` give the element-wise bits
    /// and the first invalid quaternion's index and reason, for every
    /// remainder, with quaternions off `norm`'s fast path (scaled by 1e±200,
    /// subnormal, beyond the float maximum's square root) and invalid ones
    /// (zero, NaN, infinite) at different positions.
    #[test]
    fn from_params_and_to_matrix_many_match_elementwise_bits() {
        fn same<T: Real>(a: &[T], b: &[T], what: &str) {
            for (k, (u, v)) in a.iter().zip(b).enumerate() {
                let ok = u.to_f64().to_bits() == v.to_f64().to_bits() || (u.is_nan() && v.is_nan());
                assert!(ok, "{what} {k}: {u:?} {v:?}");
            }
        }
        fn check<T: Real>(q: &[T], what: &str) {
            let each = |q: &[T]| {
                let mut o = vec![T::ZERO; q.len()];
                let r = crate::lie::try_each::<crate::so3::So3<T>, [T; 4]>(
                    q,
                    &mut o,
                    crate::so3::So3::from_params,
                );
                (r, o)
            };
            let mut o = vec![T::ZERO; q.len()];
            let r = from_params_many(q, &mut o);
            let (want, wo) = each(q);
            assert_eq!(r, want, "{what}");
            if let Err((k, _)) = r {
                // the elements before the bad one were written
                same(&o[..4 * k], &wo[..4 * k], what);
            } else {
                same(&o, &wo, what);
            }
            let (mut m, mut wm) = (
                vec![T::ZERO; q.len() / 4 * 9],
                vec![T::ZERO; q.len() / 4 * 9],
            );
            to_matrix_many(q, &mut m);
            crate::lie::to_matrix_many_each::<crate::so3::So3<T>>(q, &mut wm);
            same(&m, &wm, what);
        }
        // per type: beyond SQRT_MAX, below SQRT_MIN, subnormal, near both ends
        fn scaled<T: Real>(q: &[f64], scales: [f64; 5]) -> Vec<T> {
            let mut v: Vec<T> = q.iter().map(|&x| T::from_f64(x)).collect();
            if q.len() > 36 {
                for (k, f) in scales.iter().enumerate() {
                    let f = T::from_f64(*f);
                    v[4 * k..4 * k + 4].iter_mut().for_each(|x| *x *= f);
                }
            }
            v
        }
        fn with_bad<T: Real>(q: &[T], n: usize, what: &str) {
            check(q, what);
            for (bad, at) in [
                (0.0, 9usize),
                (f64::NAN, 4),
                (f64::INFINITY, 16),
                (0.0, n.max(1) - 1),
            ] {
                if at >= n {
                    continue;
                }
                let mut b = q.to_vec();
                if bad == 0.0 {
                    b[4 * at..4 * at + 4].fill(T::ZERO);
                } else {
                    b[4 * at + 2] = T::from_f64(bad);
                }
                check(&b, &format!("{what} bad at {at}"));
            }
        }
        let mut s = 41u64;
        for n in [0usize, 1, 3, 4, 5, 7, 8, 9, 17, 203] {
            let q: Vec<f64> = (0..4 * n).map(|_| lcg(&mut s)).collect();
            let q64 = scaled::<f64>(&q, [1e200, 1e-200, 1e-310, 1e152, 1e-152]);
            with_bad(&q64, n, &format!("f64 {n}"));
            let q32 = scaled::<f32>(&q, [1e30, 1e-30, 1e-40, 1e19, 1e-19]);
            with_bad(&q32, n, &format!("f32 {n}"));
        }
    }

    /// The vectorized right Jacobian is within 4 eps of the element-wise one
    /// (their `sin` differ), for every remainder and angle range (the series
    /// below 1.2e-4 and 2.5, the closed forms above, the large-angle
    /// fallback), NaN input flagged; each element's bits do not depend on
    /// its position in the batch.
    #[test]
    fn right_jacobian_many_near_elementwise() {
        let mut s = 31u64;
        for n in [0usize, 1, 3, 4, 5, 8, 9, 17, 203] {
            let mut w: Vec<f64> = (0..3 * n).map(|_| 2.0 * lcg(&mut s)).collect();
            for (k, x) in w.iter_mut().enumerate() {
                *x *= [1.0, 1e-5, 1e-9, 3.0, 1e8][k / 3 % 5];
            }
            let mut a = vec![0.0; 9 * n];
            assert!(right_jacobian_many(&w, &mut a));
            for (x, o) in w.chunks_exact(3).zip(a.chunks_exact(9)) {
                let want = crate::mat::flat3(&crate::so3::right_jacobian(x.try_into().unwrap()));
                for (g, e) in o.iter().zip(&want) {
                    assert!(
                        (g - e).abs() <= 4.0 * f64::EPSILON * e.abs().max(1.0),
                        "{n}: {g} {e}"
                    );
                }
            }
            if n > 1 {
                let mut b = vec![0.0; 9 * (n - 1)];
                right_jacobian_many(&w[3..], &mut b);
                assert!(a[9..]
                    .iter()
                    .zip(&b)
                    .all(|(x, y)| x.to_bits() == y.to_bits()));
            }
            if n > 4 {
                w[4] = f64::NAN;
                assert!(!right_jacobian_many(&w, &mut a));
            }
            // float32: eight lanes of nine outputs (the padded block's largest)
            let w32: Vec<f32> = w.iter().map(|&x| x as f32).collect();
            let mut a32 = vec![0.0f32; 9 * n];
            right_jacobian_many(&w32, &mut a32);
            for (x, o) in w32.chunks_exact(3).zip(a32.chunks_exact(9)) {
                let want = crate::mat::flat3(&crate::so3::right_jacobian(x.try_into().unwrap()));
                for (g, e) in o.iter().zip(&want) {
                    let tol = 4.0 * f32::EPSILON * e.abs().max(1.0);
                    assert!(
                        (g - e).abs() <= tol || (g.is_nan() && e.is_nan()),
                        "{n} f32: {g} {e}"
                    );
                }
            }
        }
    }

    /// Inputs `log` must leave to the element-wise function: an infinite or
    /// NaN scalar part, and a vector part whose squares underflow to zero.
    #[test]
    fn log_many_edge_lanes_match_elementwise() {
        let q: Vec<f64> = [
            [0.6, 0.0, 0.0, f64::INFINITY],
            [1e-170, 0.0, 0.0, 1e-300],
            [0.0, 0.0, 0.0, 1.0],
            [0.5, -0.5, 0.5, f64::NAN],
            [0.0, 0.0, 0.0, -1.0],
        ]
        .concat();
        let mut a = vec![0.0; 15];
        log_many(&q, &mut a);
        for (e, o) in q.chunks_exact(4).zip(a.chunks_exact(3)) {
            let want = crate::so3::log(e.try_into().unwrap());
            for (g, w) in o.iter().zip(&want) {
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "{e:?}: {g} {w}"
                );
            }
        }
    }
}
