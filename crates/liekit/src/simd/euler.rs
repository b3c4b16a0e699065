//! Euler angles over many elements, four float64 lanes at a time (AVX2 +
//! FMA), both directions:
//!
//! - `from_euler` ([`to_quat_many`]): float64 by [`crate::euler::to_quat`]'s
//!   double-word sums of two triple products per component, with this
//!   crate's `sin`/`cos` ([`super::math::sincos`], ≤ 0.73 ulp; libm's are
//!   nearly correctly rounded), so the bits can differ from `to_quat`'s in
//!   the last place; float32 in float64 lanes at float32 grade
//!   ([`super::math::sincos_coarse`], plain products) and rounded once.
//! - `as_euler` ([`from_quat_many`]): float64 with `from_quat`'s bits (its
//!   double-word algorithm on lanes); float32 by closed forms in float64
//!   lanes ([`super::math::atan2_coarse`]), rounded once, elements near a
//!   lock by `from_quat`.
//!
//! Both are tested against mpmath. Lanes are independent and the last block
//! is padded, so every element gets the same bits wherever it sits in a
//! batch; an element a lane cannot take (half angles beyond the reduction's
//! range, non-finite input, …) is computed by the element-wise function.

use crate::euler::EulerSeq;
use crate::real::Real;

#[cfg(target_arch = "x86_64")]
use super::lanes::{F64x4, Lanes};
#[cfg(target_arch = "x86_64")]
use crate::euler::code_term;

/// [`crate::euler::to_quat`] of `n` angle triples (`3n` values, in sequence
/// order) into `n` quaternions (`4n`). Returns whether every angle was
/// finite (the non-finite ones give NaN quaternions).
pub fn to_quat_many<T: Real>(seq: &EulerSeq, angles: &[T], out: &mut [T]) -> bool {
    assert_eq!(angles.len() / 3, out.len() / 4);
    #[cfg(target_arch = "x86_64")]
    {
        if super::has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            return unsafe { to_quat_avx2(seq, angles, out) };
        }
    }
    to_quat_each(seq, angles, out)
}

/// The element-wise loop of [`to_quat_many`].
fn to_quat_each<T: Real>(seq: &EulerSeq, angles: &[T], out: &mut [T]) -> bool {
    let mut finite = true;
    for (a, o) in angles.chunks_exact(3).zip(out.chunks_exact_mut(4)) {
        let a: &[T; 3] = a.try_into().unwrap();
        finite &= a.iter().all(|x| x.is_finite());
        o.copy_from_slice(&crate::euler::to_quat(seq, a));
    }
    finite
}

/// [`to_quat_terms`] for the sequence's terms as a constant: one
/// instance for each of the twelve product orders' terms, so the kernel
/// picks its products and signs at compile time (10% off float32
/// `from_euler`, `bench/NOTES.md` §25). Terms that are none of them (an
/// `EulerSeq` whose public fields were changed after parsing) go element
/// by element, as `to_quat` reads them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn to_quat_avx2<T: Real>(seq: &EulerSeq, angles: &[T], out: &mut [T]) -> bool {
    use crate::euler::{product_terms, terms_code};
    macro_rules! by_order {
        ($($p:expr),*) => {
            match terms_code(&seq.terms) {
                $(c if c == const { terms_code(&product_terms($p)) } => {
                    to_quat_terms::<T, { terms_code(&product_terms($p)) }>(seq, angles, out)
                })*
                _ => to_quat_each(seq, angles, out),
            }
        };
    }
    by_order!(
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
        [0, 1, 0],
        [0, 2, 0],
        [1, 0, 1],
        [1, 2, 1],
        [2, 0, 2],
        [2, 1, 2]
    )
}

/// Blocks of four elements ([`quats`]); float32 converted to float64 lanes
/// and back. `CODE` is the sequence's terms ([`crate::euler::terms_code`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn to_quat_terms<T: Real, const CODE: u32>(
    seq: &EulerSeq,
    angles: &[T],
    out: &mut [T],
) -> bool {
    use core::arch::x86_64::*;
    let mut finite = true;
    // the elements a lane cannot take, by `to_quat`
    let mut fix = |ok: F64x4, p: *const T, o: *mut T| {
        let bad = !ok.bits() & 0xF;
        for l in (0..4).filter(|l| bad & (1 << l) != 0) {
            let e: &[T; 3] = core::slice::from_raw_parts(p.add(3 * l), 3)
                .try_into()
                .unwrap();
            finite &= e.iter().all(|x| x.is_finite());
            let r = crate::euler::to_quat(seq, e);
            core::ptr::copy_nonoverlapping(r.as_ptr(), o.add(4 * l), 4);
        }
    };
    if let Some((a, q)) = super::same_type::<T, f64>(angles, out) {
        super::blocks(4, a, 3, q, 4, 0.0, |p, o| {
            let (r, ok) = quats::<CODE>(seq, F64x4::load3(p));
            F64x4::store4(r, o);
            fix(ok, p as *const T, o as *mut T);
        });
    } else if let Some((a, q)) = super::same_type::<T, f32>(angles, out) {
        super::blocks(4, a, 3, q, 4, 0.0, |p, o| {
            let v = super::lanes::load3_ps(p);
            let wide = |x: __m128| F64x4(_mm256_cvtps_pd(x));
            let (r, ok) = quats_plain::<CODE>(seq, [wide(v[0]), wide(v[1]), wide(v[2])]);
            let narrow = |x: F64x4| _mm256_cvtpd_ps(x.0);
            let r = [narrow(r[0]), narrow(r[1]), narrow(r[2]), narrow(r[3])];
            let r = super::lanes::transpose4_ps(r);
            for (i, row) in r.iter().enumerate() {
                _mm_storeu_ps(o.add(4 * i), *row);
            }
            fix(ok, p as *const T, o as *mut T);
        });
    } else {
        unreachable!("liekit's float types are f32 and f64");
    }
    finite
}

/// `x y z = p + lo` exactly (to the last bit of the low part) for the
/// factors `choice` picks (bit `f`: factor `f`'s sine), negated when
/// `negative`: `to_quat`'s triple product.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn triple(part: &[[F64x4; 2]; 3], choice: u8, negative: bool) -> (F64x4, F64x4) {
    let neg = |v: F64x4| v.xor(F64x4::splat(-0.0));
    let x = part[0][(choice & 1) as usize];
    let y = part[1][((choice >> 1) & 1) as usize];
    let z = part[2][((choice >> 2) & 1) as usize];
    let p1 = x.mul(y);
    let e1 = x.fma(y, neg(p1));
    let p2 = p1.mul(z);
    let e2 = p1.fma(z, neg(p2));
    let lo = e2.add(e1.mul(z));
    if negative {
        (neg(p2), neg(lo))
    } else {
        (p2, lo)
    }
}

/// `([cos, sin]` of each factor's half angle in product order, the lanes in
/// range`) by `$sc` (a macro, not a function: a closure would be compiled
/// without AVX2 and its intrinsics not inlined, as with `array::map`).
#[cfg(target_arch = "x86_64")]
macro_rules! half_angle_parts {
    ($seq:expr, $a:expr, $sc:path) => {{
        let order = if $seq.extrinsic { [2, 1, 0] } else { [0, 1, 2] };
        let half = F64x4::splat(0.5);
        let mut ok = F64x4::splat(f64::from_bits(u64::MAX));
        let mut factor = |k: usize| {
            let (s, c, good) = $sc($a[k].mul(half));
            ok = ok.and(good);
            [c, s]
        };
        let part = [factor(order[0]), factor(order[1]), factor(order[2])];
        (part, ok)
    }};
}

/// Four elements' quaternions (`x, y, z, w` lanes) from their angles, and
/// which lanes are exact (`sincos` in range).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn quats<const CODE: u32>(seq: &EulerSeq, a: [F64x4; 3]) -> ([F64x4; 4], F64x4) {
    let (part, ok) = half_angle_parts!(seq, a, super::math::sincos);
    let component = |k: usize| {
        let [(c1, n1), (c2, n2)] = [code_term(CODE, k, 0), code_term(CODE, k, 1)];
        let (x, lx) = triple(&part, c1, n1);
        let (y, ly) = triple(&part, c2, n2);
        // two_sum(x, y), then the low parts
        let s = x.add(y);
        let bb = s.sub(x);
        let e = x.sub(s.sub(bb)).add(y.sub(bb));
        s.add(e.add(lx.add(ly)))
    };
    let q = [component(0), component(1), component(2), component(3)];
    (q, ok)
}

/// [`quats`] for float32 output, in float64 lanes: the half-angle sines and
/// cosines to float32 grade ([`super::math::sincos_coarse`], absolute error
/// < 3e-14), and plain float64 triple products and sums instead of
/// double-word ones (whose job is the products' rounding, ~2 float64 ulp,
/// which float32 output cannot see). Each component's error before the one
/// rounding to float32 stays below ~1e-13 (in units of the quaternion's
/// norm; a float32 ulp of 1 is 1.2e-7), so the rounded result differs from
/// `to_quat`'s only where the exact value is that close to a float32
/// rounding boundary (both are tested against mpmath).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn quats_plain<const CODE: u32>(seq: &EulerSeq, a: [F64x4; 3]) -> ([F64x4; 4], F64x4) {
    let (part, ok) = half_angle_parts!(seq, a, super::math::sincos_coarse);
    let triple = |choice: u8, negative: bool| {
        let x = part[0][(choice & 1) as usize];
        let y = part[1][((choice >> 1) & 1) as usize];
        let z = part[2][((choice >> 2) & 1) as usize];
        let p = x.mul(y).mul(z);
        if negative {
            p.xor(F64x4::splat(-0.0))
        } else {
            p
        }
    };
    // (+ 0: a zero component is +0, as `to_quat`'s double-word sum gives it)
    let component = |k: usize| {
        let [(c1, n1), (c2, n2)] = [code_term(CODE, k, 0), code_term(CODE, k, 1)];
        triple(c1, n1).add(triple(c2, n2)).add(F64x4::splat(0.0))
    };
    let q = [component(0), component(1), component(2), component(3)];
    (q, ok)
}

/// A double-word number per lane: `euler`'s `Dd` on four lanes, with the
/// same operations in the same order (FMA products, as `euler` uses where
/// the CPU has FMA).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct Dd4 {
    hi: F64x4,
    lo: F64x4,
}

#[cfg(target_arch = "x86_64")]
impl Dd4 {
    #[inline(always)]
    fn new(x: F64x4) -> Self {
        Dd4 {
            hi: x,
            lo: F64x4::splat(0.0),
        }
    }
    #[inline(always)]
    fn two_sum(a: F64x4, b: F64x4) -> Self {
        let s = a.add(b);
        let bb = s.sub(a);
        Dd4 {
            hi: s,
            lo: a.sub(s.sub(bb)).add(b.sub(bb)),
        }
    }
    #[inline(always)]
    fn norm(hi: F64x4, lo: F64x4) -> Self {
        let s = hi.add(lo);
        Dd4 {
            hi: s,
            lo: lo.sub(s.sub(hi)),
        }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let s = Self::two_sum(self.hi, o.hi);
        Self::norm(s.hi, s.lo.add(self.lo.add(o.lo)))
    }
    #[inline(always)]
    fn neg(self) -> Self {
        let m = F64x4::splat(-0.0);
        Dd4 {
            hi: self.hi.xor(m),
            lo: self.lo.xor(m),
        }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let p = self.hi.mul(o.hi);
        let e = self.hi.fma(o.hi, p.xor(F64x4::splat(-0.0)));
        Self::norm(p, e.add(self.hi.mul(o.lo).add(self.lo.mul(o.hi))))
    }
    /// `max(|self.hi|, |o.hi|)` within `(1e-140, 1e140)`: where `euler`'s
    /// `hypot_dd` and `atan2_dd_from` take their unscaled paths.
    #[inline(always)]
    fn normal_pair(self, o: Self) -> F64x4 {
        let m = self.hi.abs().max(o.hi.abs());
        F64x4::splat(1e-140).lt(m).and(m.lt(F64x4::splat(1e140)))
    }
}

/// `euler`'s `hypot_dd` on its unscaled path (the caller checks `normal_pair`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn hypot4(a: Dd4, b: Dd4) -> Dd4 {
    let q = a.mul(a).add(b.mul(b));
    let r = q.hi.sqrt();
    let p = r.mul(r);
    let e = r.fma(r, p.xor(F64x4::splat(-0.0)));
    let corr = q.hi.sub(p).sub(e).add(q.lo).div(F64x4::splat(2.0).mul(r));
    Dd4::norm(r, corr)
}

/// `euler`'s `atan2_dd_from` of `atan2` of the high parts, on its unscaled path.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn atan2_dd4(y: Dd4, x: Dd4) -> F64x4 {
    let t0 = super::math::atan2(y.hi, x.hi);
    let num = x.hi.mul(y.lo).sub(y.hi.mul(x.lo));
    t0.add(num.div(x.hi.mul(x.hi).add(y.hi.mul(y.hi))))
}

/// [`crate::euler::from_quat`] of `n` quaternions (`4n` values) into their
/// angles (`3n`) and lock flags (`n`). float64 with its bits: four lanes on
/// the common path (the same double-word operations in the same order, and
/// the same vectorized `atan2` the element-wise function uses on this CPU),
/// the rest (exact locks, magnitudes that need rescaling, non-finite
/// entries) by `from_quat` itself. float32 by [`angles4_plain`] in float64
/// lanes (the same angles but where one is within ~1e-12 of a float32
/// rounding boundary), the elements near a lock by `from_quat`. The last
/// block is padded (with identity quaternions), so an element's result does
/// not depend on its position in the batch.
pub fn from_quat_many<T: Real>(seq: &EulerSeq, q: &[T], out: &mut [T], locked: &mut [bool]) {
    assert_eq!(q.len() / 4, out.len() / 3);
    assert_eq!(q.len() / 4, locked.len());
    #[cfg(target_arch = "x86_64")]
    {
        if super::has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            return unsafe { from_quat_avx2(seq, q, out, locked) };
        }
    }
    from_quat_each(seq, q, out, locked);
}

fn from_quat_each<T: Real>(seq: &EulerSeq, q: &[T], out: &mut [T], locked: &mut [bool]) {
    for ((x, o), l) in q.chunks_exact(4).zip(out.chunks_exact_mut(3)).zip(locked) {
        let (a, f) = crate::euler::from_quat(seq, x.try_into().unwrap());
        o.copy_from_slice(&a);
        *l = f;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn from_quat_avx2<T: Real>(seq: &EulerSeq, q: &[T], out: &mut [T], locked: &mut [bool]) {
    let tol = crate::euler::lock_tolerance::<T>().to_f64();
    let full = q.len() / 16;
    for b in 0..full {
        from_quat_block(
            seq,
            &q[16 * b..16 * b + 16],
            &mut out[12 * b..12 * b + 12],
            &mut locked[4 * b..4 * b + 4],
            tol,
        );
    }
    // the rest through a block padded with identity quaternions
    let d = 4 * full;
    let rest = q.len() / 4 - d;
    if rest > 0 {
        let mut qb = [T::ZERO; 16];
        for k in 0..4 {
            qb[4 * k + 3] = T::ONE;
        }
        qb[..4 * rest].copy_from_slice(&q[4 * d..]);
        let (mut ob, mut lb) = ([T::ZERO; 12], [false; 4]);
        from_quat_block(seq, &qb, &mut ob, &mut lb, tol);
        out[3 * d..].copy_from_slice(&ob[..3 * rest]);
        locked[d..].copy_from_slice(&lb[..rest]);
    }
}

/// Four elements (`q`: 16 values, `out`: 12, `locked`: 4) of
/// [`from_quat_avx2`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn from_quat_block<T: Real>(
    seq: &EulerSeq,
    q: &[T],
    out: &mut [T],
    locked: &mut [bool],
    tol: f64,
) {
    use core::arch::x86_64::*;
    let p = q.as_ptr();
    let o = out.as_mut_ptr();
    let f64s = super::same_type::<T, f64>(&[], &mut []).is_some();
    let v = if f64s {
        F64x4::load4(p as *const f64)
    } else {
        let r = super::lanes::transpose4_ps([
            _mm_loadu_ps(p as *const f32),
            _mm_loadu_ps((p as *const f32).add(4)),
            _mm_loadu_ps((p as *const f32).add(8)),
            _mm_loadu_ps((p as *const f32).add(12)),
        ]);
        let w = |x: __m128| F64x4(_mm256_cvtps_pd(x));
        [w(r[0]), w(r[1]), w(r[2]), w(r[3])]
    };
    let (ang, lk, ok) = if f64s {
        angles4(seq, v, tol)
    } else {
        angles4_plain(seq, v, tol)
    };
    if f64s {
        F64x4::store3(ang, o as *mut f64);
    } else {
        let n = |x: F64x4| _mm256_cvtpd_ps(x.0);
        super::lanes::store3_ps([n(ang[0]), n(ang[1]), n(ang[2])], o as *mut f32);
    }
    let (lk, bad) = (lk.bits(), !ok.bits());
    for l in 0..4 {
        locked[l] = lk & (1 << l) != 0;
        if bad & (1 << l) != 0 {
            from_quat_each(
                seq,
                &q[4 * l..4 * l + 4],
                &mut out[3 * l..3 * l + 3],
                &mut locked[l..l + 1],
            );
        }
    }
}

/// The angles (sequence order), lock flags and which lanes took the common
/// path, of four quaternions `[x, y, z, w]`: `euler`'s `from_quat_dd` step
/// by step.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn angles4(seq: &EulerSeq, q: [F64x4; 4], tol: f64) -> ([F64x4; 3], F64x4, F64x4) {
    use core::f64::consts::{FRAC_PI_2, PI};
    let c = F64x4::splat;
    let (i, j, k, proper, sign) = crate::euler::outer_axes(seq);
    let sign = c(sign);
    let qk = q[k].mul(sign);
    let neg = |x: F64x4| x.xor(c(-0.0));
    let (a, b, cc, d) = if proper {
        (Dd4::new(q[3]), Dd4::new(q[i]), Dd4::new(q[j]), Dd4::new(qk))
    } else {
        (
            Dd4::two_sum(q[3], neg(q[j])),
            Dd4::two_sum(q[i], qk),
            Dd4::two_sum(q[j], q[3]),
            Dd4::two_sum(qk, neg(q[i])),
        )
    };
    let mut ok = cc.normal_pair(d).and(a.normal_pair(b));
    let hcd = hypot4(cc, d);
    let hab = hypot4(a, b);
    // no lift needed (`from_quat_dd` lifts pairs below SQRT_MIN_POSITIVE)
    let lim = c(f64::SQRT_MIN_POSITIVE);
    ok = ok.and(lim.le(hab.hi)).and(lim.le(hcd.hi));
    let (mid_y, mid_x) = if proper {
        (hcd, hab)
    } else {
        (hcd.sub(hab), hcd.add(hab))
    };
    let (bc, ad, ac, bd) = (b.mul(cc), a.mul(d), a.mul(cc), b.mul(d));
    let (o1, o2) = ((bc.sub(ad), ac.add(bd)), (bc.add(ad), ac.sub(bd)));
    ok = ok
        .and(mid_y.normal_pair(mid_x))
        .and(o1.0.normal_pair(o1.1))
        .and(o2.0.normal_pair(o2.1));
    let mid = c(2.0).mul(atan2_dd4(mid_y, mid_x));
    let first = atan2_dd4(o1.0, o1.1);
    let mut third = atan2_dd4(o2.0, o2.1);
    if !proper {
        third = third.mul(sign);
    }
    // `f64::clamp`: ties (and a NaN) keep `x`, signed zeros included
    let clamp = |x: F64x4, lo: f64, hi: f64| c(lo).max(c(hi).min(x));
    let (first, third) = (clamp(first, -PI, PI), clamp(third, -PI, PI));
    let (mid, locked) = if proper {
        let m = clamp(mid, 0.0, PI);
        (m, m.le(c(tol)).or(c(PI).sub(m).le(c(tol))))
    } else {
        let m = clamp(mid, -FRAC_PI_2, FRAC_PI_2);
        (m, c(FRAC_PI_2).sub(m.abs()).le(c(tol)))
    };
    let ang = if seq.extrinsic {
        [first, mid, third]
    } else {
        [third, mid, first]
    };
    (ang, locked, ok)
}

/// [`angles4`] for float32 quaternions, in plain float64 lanes: the
/// classic closed forms, whose arguments are exact for float32 input up to
/// one float64 rounding each — a product of two float32 values is exact in
/// float64, so `fma(w, qi, s qj qk)` rounds once however much it cancels:
///
/// - Tait–Bryan (`s` the permutation's sign): middle `atan2(2(w qj −
///   s qi qk), hab hcd)`, first `atan2(2(w qi + s qj qk), w² − qi² − qj² +
///   qk²)`, third `s atan2(2(qi qj + s w qk), w² + qi² − qj² − qk²)`, with
///   `hab`, `hcd` as in `from_quat` (`hcd² − hab² = 4(w qj − s qi qk)`,
///   `hab² + hcd² = 2‖q‖²`);
/// - proper: middle `2 atan2(hcd, hab)`, first `atan2(qi qj − s w qk, w qj +
///   s qi qk)`, third `atan2(qi qj + s w qk, w qj − s qi qk)`.
///
/// Only lanes more than twice the lock tolerance from a lock take this path
/// (the rest, and non-finite input, are `from_quat`'s): there the outer
/// arguments are at least ~1e-3 ‖q‖², so the sums of squares' rounding
/// (≤ 3 float64 ulp of ‖q‖²) moves an angle by < 1e-12 of itself, and the
/// angles round to float32 as the double-word path's do, but where the exact
/// angle is within ~1e-12 relative of a float32 rounding boundary. The three
/// `atan2` are float32 grade ([`super::math::atan2_coarse`], relative error
/// < 3e-13). Returned lock flags are all false (locked lanes are not on this
/// path).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn angles4_plain(seq: &EulerSeq, q: [F64x4; 4], tol: f64) -> ([F64x4; 3], F64x4, F64x4) {
    use core::f64::consts::{FRAC_PI_2, PI};
    let c = F64x4::splat;
    let (i, j, k, proper, sign) = crate::euler::outer_axes(seq);
    let s = c(sign);
    let [qi, qj, w] = [q[i], q[j], q[3]];
    let qk = q[k].mul(s);
    let hyp = |x: F64x4, y: F64x4| x.mul(x).add(y.mul(y)).sqrt();
    // `atan2` of arguments whose zeros are +0, as `from_quat`'s double-word
    // sums give them (a −0 would turn a +π into −π, or +0 into −0)
    let at = |y: F64x4, x: F64x4| super::math::atan2_coarse(y.add(c(0.0)), x.add(c(0.0)));
    let all = c(f64::from_bits(u64::MAX));
    let (mid, first, third, nonzero) = if proper {
        let (hab, hcd) = (hyp(w, qi), hyp(qj, qk));
        let mid = c(2.0).mul(at(hcd, hab));
        let (qiqj, qiqk) = (qi.mul(qj), qi.mul(qk));
        let first = at(w.fma(qk.xor(c(-0.0)), qiqj), w.fma(qj, qiqk));
        let third = at(w.fma(qk, qiqj), w.fma(qj, qiqk.xor(c(-0.0))));
        // a zero quaternion has a zero middle angle (a lock): left below
        (mid, first, third, all)
    } else {
        let (a, b) = (w.sub(qj), qi.add(qk));
        let (cc, d) = (qj.add(w), qk.sub(qi));
        let (hab, hcd) = (hyp(a, b), hyp(cc, d));
        let two = c(2.0);
        let mid_y = two.mul(w.fma(qj, qi.mul(qk).xor(c(-0.0))));
        let mid = at(mid_y, hab.mul(hcd));
        let (ww, ii, jj, kk) = (w.mul(w), qi.mul(qi), qj.mul(qj), qk.mul(qk));
        let first = at(two.mul(w.fma(qi, qj.mul(qk))), ww.sub(ii).add(kk.sub(jj)));
        let third = at(two.mul(w.fma(qk, qi.mul(qj))), ww.add(ii).sub(jj.add(kk)));
        // a zero quaternion (middle angle atan2(0, 0) = 0) is left to `from_quat`
        (mid, first, third.mul(s), c(0.0).lt(hab.mul(hcd)))
    };
    let clamp = |x: F64x4, lo: f64, hi: f64| c(lo).max(c(hi).min(x));
    let (first, third) = (clamp(first, -PI, PI), clamp(third, -PI, PI));
    // the lanes near a lock (and non-finite ones, whose comparisons fail)
    // are left to `from_quat`
    let far = c(2.0 * tol);
    let (mid, ok) = if proper {
        let m = clamp(mid, 0.0, PI);
        (m, far.lt(m).and(far.lt(c(PI).sub(m))))
    } else {
        let m = clamp(mid, -FRAC_PI_2, FRAC_PI_2);
        (m, far.lt(c(FRAC_PI_2).sub(m.abs())))
    };
    let finite = |v: F64x4| v.sub(v).eq(c(0.0));
    let ok = ok.and(nonzero).and(finite(first)).and(finite(third));
    let ang = if seq.extrinsic {
        [first, mid, third]
    } else {
        [third, mid, first]
    };
    (ang, c(0.0), ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::simd::tests::lcg;

    /// `to_quat_many` (one kernel instance per product order) against
    /// `to_quat` for all 24 sequences and every remainder: within 2 float64
    /// ulp of 1 (their `sin`/`cos` differ in the last place), within one
    /// float32 ulp; a sequence whose terms were changed after parsing goes
    /// element by element (`to_quat`'s bits).
    #[test]
    fn to_quat_many_near_elementwise_for_every_sequence() {
        let mut s = 7u64;
        for name in [
            "xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
        ] {
            for seq in [name.to_string(), name.to_uppercase()] {
                let seq = EulerSeq::parse(&seq).unwrap();
                for n in [1usize, 3, 4, 5, 9, 17] {
                    let a: Vec<f64> = (0..3 * n).map(|_| 6.0 * lcg(&mut s)).collect();
                    let mut got = vec![0.0; 4 * n];
                    let mut want = vec![0.0; 4 * n];
                    to_quat_many(&seq, &a, &mut got);
                    to_quat_each(&seq, &a, &mut want);
                    for (x, y) in got.iter().zip(&want) {
                        assert!((x - y).abs() <= 2.0 * f64::EPSILON, "{seq:?} {n}: {x} {y}");
                    }
                    let a32: Vec<f32> = a.iter().map(|&x| x as f32).collect();
                    let mut got = vec![0.0f32; 4 * n];
                    let mut want = vec![0.0f32; 4 * n];
                    to_quat_many(&seq, &a32, &mut got);
                    to_quat_each(&seq, &a32, &mut want);
                    for (x, y) in got.iter().zip(&want) {
                        assert!((x - y).abs() <= f32::EPSILON, "{seq:?} {n} f32: {x} {y}");
                    }
                }
                // terms that match no product order: element by element
                let mut odd = seq;
                odd.terms.swap(0, 1);
                let a: Vec<f64> = (0..15).map(|_| 6.0 * lcg(&mut s)).collect();
                let (mut got, mut want) = (vec![0.0; 20], vec![0.0; 20]);
                to_quat_many(&odd, &a, &mut got);
                to_quat_each(&odd, &a, &mut want);
                assert_eq!(got, want, "{odd:?}");
            }
        }
    }

    /// `from_quat_many` gives `from_quat`'s bits and flags for every
    /// remainder and sequence, at exact locks, near them, and for magnitudes
    /// that take the rescaled paths (those lanes by `from_quat` itself).
    #[test]
    fn from_quat_many_matches_elementwise_bits() {
        let mut s = 5u64;
        for name in ["xyz", "ZYX", "zxz", "XYX", "yzx", "YXY", "zyx", "XZX"] {
            let seq = EulerSeq::parse(name).unwrap();
            for n in [0usize, 1, 3, 4, 5, 8, 9, 17, 203] {
                let mut q: Vec<f64> = (0..4 * n).map(|_| lcg(&mut s)).collect();
                for e in q.chunks_exact_mut(4) {
                    let r = (e.iter().map(|x| x * x).sum::<f64>()).sqrt();
                    e.iter_mut().for_each(|x| *x /= r);
                }
                if n > 9 {
                    q[4..8].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]); // exact lock
                    q[8..12].copy_from_slice(&[1e-200, 0.0, 0.0, 1.0]);
                    q[12..16].copy_from_slice(&[0.5, 0.5, 0.5, 0.5]);
                    q[16..20].copy_from_slice(&[
                        1e-9,
                        core::f64::consts::FRAC_1_SQRT_2,
                        1e-9,
                        core::f64::consts::FRAC_1_SQRT_2,
                    ]);
                    q[20..24].copy_from_slice(&[f64::NAN, 0.0, 0.0, 1.0]);
                }
                let (mut a, mut fa) = (vec![0.0; 3 * n], vec![false; n]);
                let (mut b, mut fb) = (vec![0.0; 3 * n], vec![false; n]);
                from_quat_many(&seq, &q, &mut a, &mut fa);
                from_quat_each(&seq, &q, &mut b, &mut fb);
                assert_eq!(fa, fb, "{name} {n}");
                for (k, (x, y)) in a.iter().zip(&b).enumerate() {
                    assert!(
                        x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                        "{name} {n} {k}: {x} {y}"
                    );
                }
                // float32: the closed forms in float64 lanes, within an ulp
                // of `from_quat` (the same but near a rounding boundary),
                // with its zeros' signs and its ±π; 180° turns, the negated
                // identity and signed zeros where they are decided
                let mut q32: Vec<f32> = q.iter().map(|&x| x as f32).collect();
                if n > 9 {
                    let special: [[f32; 4]; 6] = [
                        [0.0, 0.0, -1.0, 0.0],
                        [0.0, 0.0, 0.0, -1.0],
                        [-0.0, 1.0, -0.0, 0.0],
                        [1.0, -0.0, 0.0, -0.0],
                        [-0.0, -0.0, 0.6, -0.8],
                        [0.6, 0.0, -0.0, 0.8],
                    ];
                    for (k, e) in special.iter().enumerate() {
                        q32[24 + 4 * k..28 + 4 * k].copy_from_slice(e);
                    }
                }
                let (mut a, mut fa) = (vec![0.0f32; 3 * n], vec![false; n]);
                let (mut b, mut fb) = (vec![0.0f32; 3 * n], vec![false; n]);
                from_quat_many(&seq, &q32, &mut a, &mut fa);
                from_quat_each(&seq, &q32, &mut b, &mut fb);
                assert_eq!(fa, fb, "{name} {n} f32");
                for (k, (x, y)) in a.iter().zip(&b).enumerate() {
                    let near = x.is_finite()
                        && *x != 0.0
                        && (x - y).abs() <= f32::EPSILON * y.abs().max(f32::MIN_POSITIVE);
                    assert!(
                        x.to_bits() == y.to_bits() || near || (x.is_nan() && y.is_nan()),
                        "{name} {n} f32 {k}: {x} {y}"
                    );
                }
            }
        }
    }
}
