//! Euler angles in all 24 conventions, scipy's semantics.
//!
//! A sequence is three axis letters: lowercase `"xyz"` is *extrinsic* (rotations
//! about the fixed axes, applied first to last: `R = R_z(γ) R_y(β) R_x(α)` for
//! angles `[α, β, γ]`, the seed's eq. 4), uppercase `"XYZ"` is *intrinsic*
//! (about the moving axes: `R = R_X(α) R_Y(β) R_Z(γ)`). Consecutive axes must
//! differ: six proper sequences (`"zxz"`, …) and six Tait–Bryan (`"xyz"`, …),
//! each both ways.
//!
//! Angles from a quaternion follow Bernardes & Viollet, "Quaternion to Euler
//! angles conversion: a direct, general and computationally efficient method",
//! PLoS ONE 17(11), 2022: the middle angle is `2 atan2(hypot(c, d), hypot(a, b))`
//! of a permuted quaternion, the outer ones are the half sum and half
//! difference `θ₊ ∓ θ₋` of `θ₊ = atan2(b, a)`, `θ₋ = atan2(d, c)` (their eqs.
//! for θ₁, θ₃). liekit evaluates them as the arguments of the complex products
//! `(a + ib)(c ∓ id)`, one `atan2` each, which equals the paper's sum and
//! difference in exact arithmetic but lands in `[−π, π]` without a rounded sum
//! or a ±2π wrap; that halves the worst rebuild error (from about 6 to about
//! 3–4 eps in the rotation angle). The `atan2` arguments are formed in
//! double-word arithmetic (and the Tait–Bryan middle angle as
//! `2 atan2(h_cd − h_ab, h_cd + h_ab)`), so each angle is nearly correctly
//! rounded, and [`to_quat`] sums its products without intermediate rounding:
//! `to_quat(from_quat(q))` is within 3.6 eps of `q` (float64, worst of 2·10⁷
//! samples, at and near lock included; float32 2.7). Unlike scipy, the outer angles are not
//! replaced by a "third angle is zero" solution inside a window around gimbal
//! lock: the closed form is exact there (the ill-conditioned `θ₋` is multiplied
//! by the tiny `hypot(c, d)` when the rotation is rebuilt, while `θ₁ + θ₃ = 2θ₊`
//! stays accurate), so the returned angles rebuild the input to machine
//! precision at every point. Only at an exact lock (`hypot(c, d) = 0` or
//! `hypot(a, b) = 0`), where the split is undetermined, is the third angle set
//! to zero. [`lock_tolerance`] decides which elements are *reported* as locked.

use crate::quat::Quat;
use crate::real::Real;
use core::fmt;

/// A parsed Euler sequence.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EulerSeq {
    /// Axis numbers (0 = x, 1 = y, 2 = z) in sequence order.
    pub axes: [usize; 3],
    /// `true` for lowercase (fixed axes), `false` for uppercase (moving axes).
    pub extrinsic: bool,
    /// Which two triple products of half-angle sines and cosines make up each
    /// quaternion component of [`to_quat`], derived once from the sequence.
    pub(crate) terms: Terms,
}

/// For each quaternion component `x, y, z, w`: the two triple products whose
/// signed sum it is. A product is named by three bits, bit `f` set when factor
/// `f` (in product order) contributes its sine (vector part) rather than its
/// cosine; the flag is `true` when the product enters with a minus sign.
type Terms = [[(u8, bool); 2]; 4];

/// The [`Terms`] of a sequence whose factors, in product order (the axes
/// reversed for an extrinsic sequence), turn about the axes `p`: each of the
/// eight products of basis unit quaternions (`1` for a cosine, the factor's
/// axis `i`, `j` or `k` for a sine) is `±` one basis element, which names the
/// component it goes to and its sign. Integer arithmetic, so the kernels can
/// take it as a constant ([`terms_code`]).
pub(crate) const fn product_terms(p: [usize; 3]) -> Terms {
    let mut terms = [[(0u8, false); 2]; 4];
    let mut count = [0usize; 4];
    let mut choice = 0u8;
    while choice < 8 {
        let (e, n1) = basis_mul(factor(p, choice, 0), factor(p, choice, 1));
        let (k, n2) = basis_mul(e, factor(p, choice, 2));
        // each component receives exactly two products (checked in the tests)
        let t = if count[k] == 0 { 0 } else { 1 };
        terms[k][t] = (choice, n1 != n2);
        count[k] += 1;
        choice += 1;
    }
    terms
}

/// Factor `f`'s basis element in product `choice`: its axis for a sine (bit
/// `f` set), `3` (the unit `1`) for a cosine.
const fn factor(p: [usize; 3], choice: u8, f: usize) -> usize {
    if choice >> f & 1 == 1 {
        p[f]
    } else {
        3
    }
}

/// The product of two basis unit quaternions (`0, 1, 2` = `i, j, k`, `3` =
/// `1`) as `(basis element, negative)`: `i j = k`, `j i = −k`, `i i = −1`, ….
const fn basis_mul(a: usize, b: usize) -> (usize, bool) {
    if a == 3 {
        (b, false)
    } else if b == 3 {
        (a, false)
    } else if a == b {
        (3, true)
    } else {
        (3 - a - b, (a + 1) % 3 != b)
    }
}

/// [`Terms`] packed in a `u32` (four bits a product: the choice, then the
/// sign) for a const generic parameter: component `k`'s term `t` at bits
/// `8k + 4t`.
pub(crate) const fn terms_code(t: &Terms) -> u32 {
    let mut code = 0u32;
    let mut k = 0;
    while k < 8 {
        let (choice, neg) = t[k / 2][k % 2];
        code |= (choice as u32 | (neg as u32) << 3) << (4 * k);
        k += 1;
    }
    code
}

/// Component `k`'s term `t` of a [`terms_code`].
#[inline(always)]
pub(crate) const fn code_term(code: u32, k: usize, t: usize) -> (u8, bool) {
    let b = code >> (4 * (2 * k + t));
    ((b & 7) as u8, b & 8 != 0)
}

/// The axes of a sequence's factors in product order (see [`product_terms`]).
pub(crate) fn product_order(seq: &EulerSeq) -> [usize; 3] {
    let a = seq.axes;
    if seq.extrinsic {
        [a[2], a[1], a[0]]
    } else {
        a
    }
}

/// Why a string is not an Euler sequence.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EulerSeqError(pub String);

impl fmt::Display for EulerSeqError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for EulerSeqError {}

impl EulerSeq {
    /// Parses `"xyz"`, `"ZXZ"`, …: three letters, all lowercase (extrinsic) or all
    /// uppercase (intrinsic), no two consecutive axes equal.
    ///
    /// ```
    /// let s = liekit::euler::EulerSeq::parse("ZYX").unwrap();
    /// assert_eq!(s.axes, [2, 1, 0]);
    /// assert!(!s.extrinsic);
    /// assert!(liekit::euler::EulerSeq::parse("xYz").is_err());
    /// ```
    pub fn parse(seq: &str) -> Result<Self, EulerSeqError> {
        let bad = |why: &str| {
            Err(EulerSeqError(format!(
                "invalid Euler sequence {seq:?}: {why}; expected 3 axis letters, \
                 all lowercase (extrinsic, e.g. \"xyz\") or all uppercase (intrinsic, \
                 e.g. \"ZYX\"), with no two consecutive axes equal"
            )))
        };
        let chars: Vec<char> = seq.chars().collect();
        if chars.len() != 3 {
            return bad(&format!("it has {} characters", chars.len()));
        }
        let mut axes = [0usize; 3];
        let lower = chars.iter().all(|c| matches!(c, 'x' | 'y' | 'z'));
        let upper = chars.iter().all(|c| matches!(c, 'X' | 'Y' | 'Z'));
        if !lower && !upper {
            return if chars
                .iter()
                .all(|c| matches!(c, 'x' | 'y' | 'z' | 'X' | 'Y' | 'Z'))
            {
                bad("it mixes lowercase and uppercase")
            } else {
                bad("it has a letter other than x, y, z")
            };
        }
        for (a, c) in axes.iter_mut().zip(&chars) {
            *a = match c.to_ascii_lowercase() {
                'x' => 0,
                'y' => 1,
                _ => 2,
            };
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return bad("two consecutive axes are equal");
        }
        let mut seq = EulerSeq {
            axes,
            extrinsic: lower,
            terms: [[(0, false); 2]; 4],
        };
        seq.terms = product_terms(product_order(&seq));
        Ok(seq)
    }

    /// `true` for proper Euler sequences (first axis = last axis, e.g. `"zxz"`).
    pub fn is_proper(&self) -> bool {
        self.axes[0] == self.axes[2]
    }
}

/// Quaternion of Euler angles (in sequence order).
///
/// Extrinsic `"abc"`: `q = q_c(γ) ⊗ q_b(β) ⊗ q_a(α)`; intrinsic `"ABC"`:
/// `q = q_A(α) ⊗ q_B(β) ⊗ q_C(γ)`, with `q_i` the elemental rotations of eqs. 1–3.
///
/// Each component of the product of three elemental quaternions is the sum of
/// exactly two of the eight triple products of their sines and cosines (one
/// factor's scalar or vector part each; e.g. `w = c₀c₁c₂ ± s₀s₁s₂`). They are
/// summed without intermediate rounding by error-free transformations (Dekker's
/// two-product or an FMA, Knuth's two-sum) in `f64`, for `f32` too (whose
/// result is that `f64` quaternion rounded once: 60 vs 79 ns per element for
/// the plainer `f64` product, measured), so each component is rounded once. That leaves the rounding of the three
/// half-angle sines and cosines: measured over 4·10⁵ random angles, the
/// rotation error drops from 2.3 to 1.25 eps (`f64`) and from 2.6 to 0.8 eps
/// (`f32`), which keeps `from_euler(as_euler(q))` within 4 eps of `q`.
#[inline]
pub fn to_quat<T: Real>(seq: &EulerSeq, angles: &[T; 3]) -> Quat<T> {
    let a = [angles[0].to_f64(), angles[1].to_f64(), angles[2].to_f64()];
    let q = to_quat_f64(seq, &a);
    [
        T::from_f64(q[0]),
        T::from_f64(q[1]),
        T::from_f64(q[2]),
        T::from_f64(q[3]),
    ]
}

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline(always)]
fn two_sum<T: Real>(a: T, b: T) -> (T, T) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a b = p + e` exactly for `|a|, |b| ≤ 1` (Dekker's two-product, with
/// Veltkamp's split by `2^⌈p/2⌉ + 1`).
#[inline(always)]
fn two_prod<T: Real>(a: T, b: T) -> (T, T) {
    let f = if T::EPSILON.to_f64() < 1e-10 {
        T::from_f64(134_217_729.0) // 2^27 + 1
    } else {
        T::from_f64(4097.0) // 2^12 + 1
    };
    let split = |x: T| {
        let c = f * x;
        let hi = c - (c - x);
        (hi, x - hi)
    };
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// [`to_quat`] in `f64`: the double-word sums with fused multiply-adds where
/// the CPU has them (detected at run time on x86-64; always on aarch64),
/// Dekker's products otherwise; the results are identical.
#[inline]
fn to_quat_f64(seq: &EulerSeq, angles: &[f64; 3]) -> Quat<f64> {
    #[cfg(target_arch = "aarch64")]
    {
        to_quat_compensated::<true>(seq, angles)
    }
    #[cfg(not(target_arch = "aarch64"))]
    {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU supports FMA (checked just above).
                return unsafe { to_quat_fma(seq, angles) };
            }
        }
        to_quat_compensated::<false>(seq, angles)
    }
}

/// [`to_quat_compensated`] compiled with FMA enabled.
///
/// # Safety
/// The CPU must support the `fma` feature.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn to_quat_fma(seq: &EulerSeq, angles: &[f64; 3]) -> Quat<f64> {
    to_quat_compensated::<true>(seq, angles)
}

/// [`to_quat`] with every component `±t₁ ± t₂` (two triple products, chosen by
/// the sequence's [`Terms`]) summed in double-word arithmetic and rounded once.
#[inline(always)]
fn to_quat_compensated<const F: bool>(seq: &EulerSeq, angles: &[f64; 3]) -> Quat<f64> {
    // factors in product order: extrinsic q2 ⊗ q1 ⊗ q0, intrinsic q0 ⊗ q1 ⊗ q2
    let order = if seq.extrinsic { [2, 1, 0] } else { [0, 1, 2] };
    let mut part = [[0.0f64; 2]; 3]; // [scalar cos, vector sin] of each factor
    for (p, &k) in part.iter_mut().zip(&order) {
        let (sn, cs) = (angles[k] * 0.5).sin_cos();
        *p = [cs, sn];
    }
    // x y z = p + lo exactly (to the last bit of the low part)
    let triple = |choice: u8, negative: bool| {
        let x = part[0][(choice & 1) as usize];
        let y = part[1][((choice >> 1) & 1) as usize];
        let z = part[2][((choice >> 2) & 1) as usize];
        let (p1, e1) = two_prod_f64::<F>(x, y);
        let (p2, e2) = two_prod_f64::<F>(p1, z);
        let lo = e2 + e1 * z;
        if negative {
            (-p2, -lo)
        } else {
            (p2, lo)
        }
    };
    let mut q = [0.0f64; 4];
    for (qk, &[(c1, n1), (c2, n2)]) in q.iter_mut().zip(&seq.terms) {
        let (a, la) = triple(c1, n1);
        let (b, lb) = triple(c2, n2);
        let (s, e) = two_sum(a, b);
        *qk = s + (e + (la + lb));
    }
    q
}

/// Middle-angle distance from lock (0 or π for proper sequences, ±π/2 for
/// Tait–Bryan) below which an element is *reported* as gimbal-locked: 1e-7 for
/// `f64` (scipy's threshold), `4 sqrt(EPSILON)` ≈ 1.4e-3 for `f32`.
pub fn lock_tolerance<T: Real>() -> T {
    T::from_f64(1e-7).max(T::from_f64(4.0) * T::EPSILON.sqrt())
}

/// Euler angles (in sequence order) of a unit quaternion, and whether the
/// element is within [`lock_tolerance`] of gimbal lock.
///
/// Ranges: first and third angle in `[−π, π]`; middle angle in `[0, π]` for
/// proper sequences, `[−π/2, π/2]` for Tait–Bryan.
///
/// The angles are computed in `f64` (with double-word `atan2` arguments) for
/// every `T` and rounded once at the end: for `f32` that leaves only the final
/// rounding (with [`to_quat`] the angles rebuild the rotation to within 2.7
/// `f32` eps in angle, against up to ~5.5 eps when the three `atan2` and the
/// products are evaluated in `f32`).
#[inline]
pub fn from_quat<T: Real>(seq: &EulerSeq, q: &Quat<T>) -> ([T; 3], bool) {
    let q64 = [q[0].to_f64(), q[1].to_f64(), q[2].to_f64(), q[3].to_f64()];
    let (a, locked) = from_quat_with_tol(seq, &q64, lock_tolerance::<T>().to_f64());
    (
        [T::from_f64(a[0]), T::from_f64(a[1]), T::from_f64(a[2])],
        locked,
    )
}

/// A double-word number `hi + lo` (`|lo| ≤ ulp(hi)/2`): about 106 bits.
#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    fn new(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }
    /// `hi + lo` renormalized (`|hi| ≥ |lo|`), Dekker's fast two-sum.
    fn norm(hi: f64, lo: f64) -> Self {
        let s = hi + lo;
        Dd {
            hi: s,
            lo: lo - (s - hi),
        }
    }
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        Dd::norm(s, e + (self.lo + o.lo))
    }
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
    fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }
    /// The product; `F`: the error term by a fused multiply-add (compiled to
    /// one instruction where the caller enables FMA) instead of Dekker's
    /// splitting. Both give the same exact error term, hence the same result.
    #[inline(always)]
    fn mul<const F: bool>(self, o: Dd) -> Dd {
        let (p, e) = two_prod_f64::<F>(self.hi, o.hi);
        Dd::norm(p, e + (self.hi * o.lo + self.lo * o.hi))
    }
    /// `self / s` for a power of two `s` (exact unless it underflows; a
    /// division, since `1/s` overflows for the smallest subnormal `s`).
    fn div_pow2(self, s: f64) -> Dd {
        Dd {
            hi: self.hi / s,
            lo: self.lo / s,
        }
    }
    /// `self · s` for a power of two `s` (exact unless it over- or underflows).
    fn scale(self, s: f64) -> Dd {
        Dd {
            hi: self.hi * s,
            lo: self.lo * s,
        }
    }
    fn is_zero(self) -> bool {
        self.hi == 0.0
    }
}

/// `√(a² + b²)` of double-word numbers, scaled by a power of two against
/// under- and overflow, with one Newton correction of the square root.
/// `a b = p + e` exactly: by a fused multiply-add (`F`) or Dekker's splitting.
#[inline(always)]
fn two_prod_f64<const F: bool>(a: f64, b: f64) -> (f64, f64) {
    if F {
        let p = a * b;
        (p, a.mul_add(b, -p))
    } else {
        two_prod(a, b)
    }
}

#[inline(always)]
fn hypot_dd<const F: bool>(a: Dd, b: Dd) -> Dd {
    let m = a.hi.abs().max(b.hi.abs());
    if m == 0.0 {
        return Dd::new(0.0);
    }
    // squares (and their error terms) stay normal: no scaling needed
    let normal = m > 1e-140 && m < 1e140;
    let s = if normal { 1.0 } else { m.pow2_floor() };
    let (a, b) = if normal {
        (a, b)
    } else {
        (a.div_pow2(s), b.div_pow2(s))
    };
    let q = a.mul::<F>(a).add(b.mul::<F>(b));
    let r = q.hi.sqrt();
    let (p, e) = two_prod_f64::<F>(r, r);
    let corr = (((q.hi - p) - e) + q.lo) / (2.0 * r);
    let h = Dd::norm(r, corr);
    if normal {
        h
    } else {
        h.scale(s)
    }
}

/// `atan2(y, x)` of double-word arguments: the libm `atan2` of the high parts
/// plus the first-order correction `(x_hi y_lo − y_hi x_lo)/(x_hi² + y_hi²)`
/// for the low parts (computed at a power-of-two scale), rounded once.
///
/// Three at once: with `V` (x86-64 with AVX2 and FMA), the
/// `atan2` of the high parts in one vectorized call ([`crate::simd::atan2x4`],
/// ≤ 0.61 ulp measured against mpmath, where glibc's is correctly rounded);
/// otherwise libm's, one by one.
#[inline(always)]
fn atan2_dd3<const V: bool>(args: [(Dd, Dd); 3]) -> [f64; 3] {
    let t0: [f64; 3] = if V {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: `V` is only set by `from_quat_avx2`, compiled for (and
            // only called on CPUs with) AVX2 and FMA.
            let r = unsafe {
                crate::simd::atan2x4(
                    [args[0].0.hi, args[1].0.hi, args[2].0.hi, 0.0],
                    [args[0].1.hi, args[1].1.hi, args[2].1.hi, 1.0],
                )
            };
            [r[0], r[1], r[2]]
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            args.map(|(y, x)| y.hi.atan2(x.hi))
        }
    } else {
        args.map(|(y, x)| y.hi.atan2(x.hi))
    };
    [
        atan2_dd_from(t0[0], args[0].0, args[0].1),
        atan2_dd_from(t0[1], args[1].0, args[1].1),
        atan2_dd_from(t0[2], args[2].0, args[2].1),
    ]
}

/// The corrected `atan2` of double-word arguments given `t0 = atan2(y.hi, x.hi)`.
#[inline(always)]
fn atan2_dd_from(t0: f64, y: Dd, x: Dd) -> f64 {
    let m = y.hi.abs().max(x.hi.abs());
    if m > 1e-140 && m < 1e140 {
        return t0 + (x.hi * y.lo - y.hi * x.lo) / (x.hi * x.hi + y.hi * y.hi);
    }
    if m == 0.0 || !m.is_finite() {
        return t0;
    }
    let s = m.pow2_floor();
    let (xs, ys) = (x.hi / s, y.hi / s);
    let corr = (xs * (y.lo / s) - ys * (x.lo / s)) / (xs * xs + ys * ys);
    t0 + corr
}

/// [`from_quat`] in `f64`, with the lock tolerance `tol` given: the
/// double-word arithmetic with fused multiply-adds where the CPU has them
/// (detected at run time on x86-64; always on aarch64), Dekker's products
/// otherwise; the results are identical.
#[cfg(target_arch = "aarch64")]
fn from_quat_with_tol(seq: &EulerSeq, q: &Quat<f64>, tol: f64) -> ([f64; 3], bool) {
    from_quat_dd::<true, false>(seq, q, tol)
}

/// See the `aarch64` version.
#[cfg(not(target_arch = "aarch64"))]
fn from_quat_with_tol(seq: &EulerSeq, q: &Quat<f64>, tol: f64) -> ([f64; 3], bool) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("fma") {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2 and FMA (checked just above).
                return unsafe { from_quat_avx2(seq, q, tol) };
            }
            // SAFETY: the CPU supports FMA (checked just above).
            return unsafe { from_quat_fma(seq, q, tol) };
        }
    }
    from_quat_dd::<false, false>(seq, q, tol)
}

/// [`from_quat_dd`] compiled with AVX2 and FMA, the three `atan2` in one
/// vectorized call.
///
/// # Safety
/// The CPU must support the `avx2` and `fma` features.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn from_quat_avx2(seq: &EulerSeq, q: &Quat<f64>, tol: f64) -> ([f64; 3], bool) {
    from_quat_dd::<true, true>(seq, q, tol)
}

/// [`from_quat_dd`] compiled with FMA enabled.
///
/// # Safety
/// The CPU must support the `fma` feature.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn from_quat_fma(seq: &EulerSeq, q: &Quat<f64>, tol: f64) -> ([f64; 3], bool) {
    from_quat_dd::<true, false>(seq, q, tol)
}

/// The angles of [`from_quat`] in `f64`.
///
/// Every quantity the three `atan2` calls see — the permuted components
/// `a, b, c, d` (for Tait–Bryan sequences sums of two quaternion components),
/// `hypot(a, b)`, `hypot(c, d)` and the complex products
/// `(a + ib)(c ∓ id)` — is formed in double-word arithmetic, so each angle is
/// `atan2` of (nearly) exact arguments, corrected for their low parts and
/// rounded once. The Tait–Bryan middle angle is `2 atan2(h_cd − h_ab,
/// h_cd + h_ab)`, equal to `2 atan2(h_cd, h_ab) − π/2` without the rounded
/// subtraction of π/2. That halves the angles' error (worst ~1.7 eps per angle
/// before, ~0.6 after), and with it the rebuild error of the returned angles.
/// The axes `(i, j, k)` of [`from_quat`]'s algorithm, whether the sequence is
/// proper (`i = k`; then `k` is the third axis), and the sign of the
/// permutation `(i, j, k)` of `(0, 1, 2)` (+1 even, −1 odd). The algorithm is
/// written for extrinsic sequences; an intrinsic sequence is the extrinsic
/// one read backwards, with the angles reversed at the end.
pub(crate) fn outer_axes(seq: &EulerSeq) -> (usize, usize, usize, bool, f64) {
    let (i, j, mut k) = if seq.extrinsic {
        (seq.axes[0], seq.axes[1], seq.axes[2])
    } else {
        (seq.axes[2], seq.axes[1], seq.axes[0])
    };
    let proper = i == k;
    if proper {
        k = 3 - i - j;
    }
    let even = (i + 1) % 3 == j;
    (i, j, k, proper, if even { 1.0 } else { -1.0 })
}

#[inline(always)]
fn from_quat_dd<const F: bool, const V: bool>(
    seq: &EulerSeq,
    q: &Quat<f64>,
    tol: f64,
) -> ([f64; 3], bool) {
    let (i, j, k, proper, sign) = outer_axes(seq);
    let dd_sum = |x: f64, y: f64| {
        let (s, e) = two_sum(x, y);
        Dd { hi: s, lo: e }
    };
    let (a, b, c, d) = if proper {
        (
            Dd::new(q[3]),
            Dd::new(q[i]),
            Dd::new(q[j]),
            Dd::new(q[k] * sign),
        )
    } else {
        (
            dd_sum(q[3], -q[j]),
            dd_sum(q[i], q[k] * sign),
            dd_sum(q[j], q[3]),
            dd_sum(q[k] * sign, -q[i]),
        )
    };
    let hcd = hypot_dd::<F>(c, d);
    let hab = hypot_dd::<F>(a, b);
    let mid_args = if proper {
        (hcd, hab)
    } else {
        (hcd.sub(hab), hcd.add(hab))
    };
    // first and third are the algorithm's outer angles θ₁, θ₃ (first and third of
    // the extrinsic sequence). With θ₊ = atan2(b, a), θ₋ = atan2(d, c):
    // θ₁ = θ₊ − θ₋ = arg((a + ib)(c − id)) and θ₃ = θ₊ + θ₋ = arg((a + ib)(c + id)),
    // evaluated as single atan2 calls of the complex products. That gives each
    // angle directly in [−π, π] (no rounded sum and no ±2π wrap) and keeps
    // θ₁ + θ₃ = 2θ₊ accurate however small hypot(c, d) is, because the
    // product's relative error does not depend on its size (Cauchy–Schwarz
    // bounds |bc| + |ad| by hab·hcd). The three atan2 (the middle angle's and
    // the outer two, or the one outer sum at an exact lock) run together.
    let unused = (Dd::new(0.0), Dd::new(1.0));
    let (lock0, lock_pi) = (hcd.is_zero(), hab.is_zero());
    let (o1, o2) = if lock0 {
        // exact lock, middle angle 0: only θ₁ + θ₃ = 2θ₊ = arg((a + ib)²) is
        // determined
        (
            (a.mul::<F>(b).scale(2.0), a.sub(b).mul::<F>(a.add(b))),
            unused,
        )
    } else if lock_pi {
        // exact lock, middle angle π: only θ₃ − θ₁ = 2θ₋ = arg((c + id)²) is
        // determined
        (
            (c.mul::<F>(d).scale(2.0), c.sub(d).mul::<F>(c.add(d))),
            unused,
        )
    } else {
        // The arguments are scale invariant: lift a pair whose products could
        // fall into the subnormal range by an exact power of two.
        let lift = |x: Dd, y: Dd, h: Dd| {
            if h.hi < f64::SQRT_MIN_POSITIVE {
                let s = 1.0 / f64::SQRT_MIN_POSITIVE;
                (x.scale(s), y.scale(s))
            } else {
                (x, y)
            }
        };
        let (a, b) = lift(a, b, hab);
        let (c, d) = lift(c, d, hcd);
        let (bc, ad, ac, bd) = (b.mul::<F>(c), a.mul::<F>(d), a.mul::<F>(c), b.mul::<F>(d));
        ((bc.sub(ad), ac.add(bd)), (bc.add(ad), ac.sub(bd)))
    };
    let [t_mid, t1, t2] = atan2_dd3::<V>([mid_args, o1, o2]);
    let mid = 2.0 * t_mid;
    let (first, mut third);
    if lock0 {
        // the zero goes to the angle that ends up last in sequence order
        // (scipy's convention)
        if seq.extrinsic {
            first = t1;
            third = 0.0;
        } else {
            first = 0.0;
            third = t1;
        }
    } else if lock_pi {
        if seq.extrinsic {
            first = -t1;
            third = 0.0;
        } else {
            first = 0.0;
            third = t1;
        }
    } else {
        first = t1;
        third = t2;
    }
    if !proper {
        third *= sign;
    }
    // The corrected angles round to nearest, which for an angle in
    // (fl(π), π] can be the float above fl(π): keep the documented ranges.
    use core::f64::consts::{FRAC_PI_2, PI};
    let (first, third) = (first.clamp(-PI, PI), third.clamp(-PI, PI));
    let mid = if proper {
        mid.clamp(0.0, PI)
    } else {
        mid.clamp(-FRAC_PI_2, FRAC_PI_2)
    };
    let locked = if proper {
        mid <= tol || (PI - mid) <= tol
    } else {
        (FRAC_PI_2 - mid.abs()) <= tol
    };
    let angles = if seq.extrinsic {
        [first, mid, third]
    } else {
        [third, mid, first]
    };
    (angles, locked)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rotation angle between two quaternions (sign-insensitive), from the part
    /// of `q2 − q1` orthogonal to `q1` (exact subtraction, so the measure is
    /// accurate to a fraction of an eps).
    fn dist(q1: &Quat<f64>, q2: &Quat<f64>) -> f64 {
        let dot: f64 = (0..4).map(|n| q1[n] * q2[n]).sum();
        let s = if dot < 0.0 { -1.0 } else { 1.0 };
        let d: Vec<f64> = (0..4).map(|n| s * q2[n] - q1[n]).collect();
        let n1 = q1.iter().map(|x| x * x).sum::<f64>().sqrt();
        let along: f64 = (0..4).map(|n| d[n] * q1[n]).sum::<f64>() / n1;
        let t2: f64 = (0..4).map(|n| (d[n] - along * q1[n] / n1).powi(2)).sum();
        2.0 * t2.sqrt()
    }

    fn rebuild_err(seq: &str, q: &Quat<f64>) -> (f64, [f64; 3]) {
        let s = EulerSeq::parse(seq).unwrap();
        let (a, _) = from_quat(&s, q);
        (dist(q, &to_quat(&s, &a)) / f64::EPSILON, a)
    }

    #[test]
    fn exact_lock_sets_third_angle_to_zero() {
        // "zxz" (i = z, j = x, k = y): c = q_x, d = q_y; a = w, b = q_z.
        let (c, s) = (0.8f64, 0.6f64);
        for seq in ["zxz", "ZXZ"] {
            // middle angle 0: a rotation about z
            let (e, a) = rebuild_err(seq, &[0.0, 0.0, s, c]);
            assert!(e <= 4.0 && a[1] == 0.0 && a[2] == 0.0, "{seq} {e} {a:?}");
            // middle angle π: no w and no z component
            let (e, a) = rebuild_err(seq, &[s, c, 0.0, 0.0]);
            assert!(
                e <= 4.0 && a[1] == f64::PI && a[2] == 0.0,
                "{seq} {e} {a:?}"
            );
        }
    }

    #[test]
    fn subnormal_distance_from_lock_still_rebuilds() {
        // hypot(c, d) = 5e-324 (middle angle 1e-323 from lock): without the
        // power-of-two lift the products b c, a c would round to the same
        // subnormal and θ₁ + θ₃ would come out as π/2 instead of 2 atan2(0.6, 0.8).
        for q in [[5e-324, 0.0, 0.6, 0.8], [0.6, 0.8, 0.0, 5e-324]] {
            for seq in ["zxz", "ZXZ"] {
                let (e, _) = rebuild_err(seq, &q);
                assert!(e <= 4.0, "{seq} {q:?}: {e} eps");
            }
        }
    }

    /// `product_terms` (integer basis products) against the float product
    /// of the basis unit quaternions it stands for, for every sequence.
    #[test]
    fn product_terms_match_quaternion_products() {
        for seq in [
            "xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
        ] {
            for s in [seq.to_string(), seq.to_uppercase()] {
                let s = EulerSeq::parse(&s).unwrap();
                let p = product_order(&s);
                let unit = |f: usize, sine: bool| {
                    let mut e = [0.0f64; 4];
                    e[if sine { p[f] } else { 3 }] = 1.0;
                    e
                };
                for choice in 0..8u8 {
                    let v = [choice & 1 != 0, choice & 2 != 0, choice & 4 != 0];
                    let e = crate::quat::mul(
                        &crate::quat::mul(&unit(0, v[0]), &unit(1, v[1])),
                        &unit(2, v[2]),
                    );
                    let k = (0..4).find(|&k| e[k] != 0.0).unwrap();
                    let t = s.terms[k].iter().find(|t| t.0 == choice).unwrap();
                    assert_eq!(t.1, e[k] < 0.0, "{s:?} choice {choice}");
                }
            }
        }
    }

    #[test]
    fn every_component_is_the_sum_of_two_triple_products() {
        for seq in [
            "xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
        ] {
            for s in [seq.to_string(), seq.to_uppercase()] {
                let s = EulerSeq::parse(&s).unwrap();
                let mut seen = [0u32; 4];
                for (k, pair) in s.terms.iter().enumerate() {
                    assert_ne!(pair[0].0, pair[1].0, "{s:?} component {k}");
                    for &(c, _) in pair {
                        seen[k] |= 1 << c;
                    }
                }
                // the packed form the kernels take gives the same terms back
                let code = terms_code(&s.terms);
                for (k, pair) in s.terms.iter().enumerate() {
                    assert_eq!([code_term(code, k, 0), code_term(code, k, 1)], *pair);
                }
                // the eight products are split two per component
                assert_eq!(seen.iter().map(|m| m.count_ones()).sum::<u32>(), 8, "{s:?}");
                assert_eq!(seen.iter().fold(0, |a, m| a | m), 0xff, "{s:?}");
            }
        }
    }

    #[test]
    fn fma_and_dekker_sums_give_identical_quaternions() {
        let mut x = 0.987_654_321f64;
        for _ in 0..2000 {
            x = (x * 3.7).fract();
            let a = [6.0 * x - 3.0, (x * 11.0).fract() * 3.0 - 1.5, 1.0 - 2.0 * x];
            for seq in ["xyz", "ZYX", "zxz", "YZY", "xzy", "XYX"] {
                let s = EulerSeq::parse(seq).unwrap();
                let p = to_quat_compensated::<true>(&s, &a);
                let q = to_quat_compensated::<false>(&s, &a);
                assert_eq!(p, q, "{seq} {a:?}");
            }
        }
    }

    #[test]
    fn fma_and_dekker_products_give_identical_angles() {
        // both two-products are exact, so the two builds agree bit for bit
        let mut x = 0.123_456_789f64;
        for n in 0..2000 {
            x = (x * 3.9).fract();
            let q =
                crate::quat::normalize(&[x - 0.5, (x * 7.0).fract() - 0.5, 0.3 - x, 0.2]).unwrap();
            let q = if n % 3 == 0 {
                [q[0], 0.0, q[2], q[3]]
            } else {
                q
            };
            for seq in ["xyz", "ZYX", "zxz", "YZY", "xzy", "XYX"] {
                let s = EulerSeq::parse(seq).unwrap();
                let a = from_quat_dd::<true, false>(&s, &q, 1e-7);
                let b = from_quat_dd::<false, false>(&s, &q, 1e-7);
                assert_eq!(a, b, "{seq} {q:?}");
            }
        }
    }

    #[test]
    fn f32_angles_are_the_rounded_f64_angles() {
        let q32 = [0.1f32, -0.7, 0.3, 0.5];
        let n = q32.iter().map(|x| x * x).sum::<f32>().sqrt();
        let q32 = q32.map(|x| x / n);
        let q64 = q32.map(f64::from);
        for seq in ["xyz", "ZYX", "zxz", "YZY"] {
            let s = EulerSeq::parse(seq).unwrap();
            let (a32, l32) = from_quat(&s, &q32);
            let (a64, l64) = from_quat(&s, &q64);
            assert_eq!(a32, a64.map(|x| x as f32), "{seq}");
            assert!(!l32 && !l64);
        }
    }
}
