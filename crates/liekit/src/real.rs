//! The scalar trait: everything liekit computes is generic over [`Real`], which is
//! implemented for `f32` and `f64`.
//!
//! The trait is deliberately small (no `num-traits` dependency): the arithmetic
//! operators, the handful of elementary functions the formulas need, and the
//! per-type constants that choose series thresholds ([`Real::EPSILON`]).

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A floating-point scalar: `f32` or `f64`.
pub trait Real:
    Copy
    + Send
    + Sync
    + PartialOrd
    + Debug
    + Display
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// π.
    const PI: Self;
    /// π/2.
    const FRAC_PI_2: Self;
    /// Machine epsilon (the gap between 1 and the next representable number).
    const EPSILON: Self;
    /// Below this magnitude a squared component may underflow; norms rescale.
    const SQRT_MIN_POSITIVE: Self;
    /// Above this magnitude a squared component may overflow; norms rescale.
    const SQRT_MAX: Self;
    /// `EPSILON^(1/4)`: below this argument the small-angle series used by liekit
    /// (truncated after the θ² or θ⁴ term) are exact to rounding.
    const EPS_POW_QUARTER: Self;

    /// Converts an `f64` constant (rounding to nearest for `f32`).
    fn from_f64(x: f64) -> Self;
    /// Widens to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine together.
    fn sin_cos(self) -> (Self, Self);
    /// Four-quadrant arctangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `sqrt(self² + y²)` without undue overflow or underflow.
    fn hypot(self, y: Self) -> Self;
    /// `true` unless NaN or ±∞.
    fn is_finite(self) -> bool;
    /// `true` for NaN.
    fn is_nan(self) -> bool;
    /// Magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// `true` if the sign bit is set (so `-0.0` counts as negative).
    fn is_sign_negative(self) -> bool;
    /// Larger of two numbers (NaN-ignoring as in `f64::max`).
    fn max(self, other: Self) -> Self;
    /// Smaller of two numbers.
    fn min(self, other: Self) -> Self;
    /// The largest power of two not above `|self|`, for a finite non-zero
    /// `self` (subnormals included; `|self|` itself for 0, ±∞ and NaN):
    /// dividing by it, or multiplying by it, is exact unless the result over-
    /// or underflows. Used to rescale inputs whose intermediate products could
    /// overflow.
    fn pow2_floor(self) -> Self;
}

macro_rules! impl_real {
    ($t:ident, $mask:expr) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const PI: Self = core::$t::consts::PI;
            const FRAC_PI_2: Self = core::$t::consts::FRAC_PI_2;
            const EPSILON: Self = $t::EPSILON;
            // 2^(-e/2) for the smallest normal exponent, and the square root of MAX,
            // both rounded down to powers of two so scaling by them is exact.
            const SQRT_MIN_POSITIVE: Self = if $t::MANTISSA_DIGITS == 53 {
                1.4916681462400413e-154_f64 as $t
            } else {
                1.0842022e-19_f64 as $t
            };
            const SQRT_MAX: Self = if $t::MANTISSA_DIGITS == 53 {
                6.703903964971299e153_f64 as $t
            } else {
                1.8446744e19_f64 as $t
            };

            const EPS_POW_QUARTER: Self = if $t::MANTISSA_DIGITS == 53 {
                1.220703125e-4_f64 as $t
            } else {
                1.858_136_4e-2_f64 as $t
            };

            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                $t::sqrt(self)
            }
            #[inline(always)]
            fn sin(self) -> Self {
                $t::sin(self)
            }
            #[inline(always)]
            fn cos(self) -> Self {
                $t::cos(self)
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $t::sin_cos(self)
            }
            /// In `f64` for both types: glibc's `atan2f` (through `atanf`)
            /// is slower than its `atan2`, and rounding the `f64` result to
            /// `f32` is at least as accurate.
            #[inline(always)]
            fn atan2(self, x: Self) -> Self {
                f64::atan2(self as f64, x as f64) as $t
            }
            #[inline(always)]
            fn abs(self) -> Self {
                $t::abs(self)
            }
            #[inline(always)]
            fn hypot(self, y: Self) -> Self {
                $t::hypot(self, y)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
            #[inline(always)]
            fn is_nan(self) -> bool {
                $t::is_nan(self)
            }
            #[inline(always)]
            fn copysign(self, sign: Self) -> Self {
                $t::copysign(self, sign)
            }
            #[inline(always)]
            fn is_sign_negative(self) -> bool {
                $t::is_sign_negative(self)
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                $t::max(self, other)
            }
            #[inline(always)]
            fn min(self, other: Self) -> Self {
                $t::min(self, other)
            }
            #[inline]
            fn pow2_floor(self) -> Self {
                let a = $t::abs(self);
                if a == 0.0 || !a.is_finite() {
                    return a;
                }
                if a < $t::MIN_POSITIVE {
                    // subnormal: lift into the normal range by 2^(mantissa bits)
                    let lift = (1u64 << ($t::MANTISSA_DIGITS - 1)) as $t;
                    return (a * lift).pow2_floor() / lift;
                }
                $t::from_bits(a.to_bits() & $mask)
            }
        }
    };
}

impl_real!(f32, 0x7f80_0000);
impl_real!(f64, 0x7ff0_0000_0000_0000);

/// `a b`, but exactly `0` when either factor is zero, also against an
/// infinite other factor (where `0 · ∞` is NaN). For the cold paths that carry
/// an overflowed, infinite value through a linear map: its exact zero entries
/// contribute nothing, so the result is `±∞` where the exact one overflows and
/// never NaN.
#[inline(always)]
pub fn mul0<T: Real>(a: T, b: T) -> T {
    if a == T::ZERO || b == T::ZERO {
        T::ZERO
    } else {
        a * b
    }
}

/// Euclidean norm of a slice of length 3 or 4, safe from overflow and underflow.
///
/// Squares are summed directly when every component lies in
/// `[SQRT_MIN_POSITIVE, SQRT_MAX]`-safe range; otherwise the components are first
/// divided by the largest magnitude, so `1e200` and `1e-200` inputs keep full
/// relative precision.
#[inline]
pub fn norm<T: Real>(v: &[T]) -> T {
    let mut s = T::ZERO;
    for &x in v {
        s += x * x;
    }
    // Fast path: the sum of squares neither overflowed nor lost precision to
    // underflow (then the largest square alone is a normal number far above the
    // subnormal range, and the smaller ones only matter to rounding).
    let small = T::SQRT_MIN_POSITIVE * T::SQRT_MIN_POSITIVE * T::from_f64(256.0);
    if s > small && s < T::SQRT_MAX * T::SQRT_MAX * T::HALF {
        return s.sqrt();
    }
    let mut m = T::ZERO;
    for &x in v {
        m = m.max(x.abs());
    }
    if m == T::ZERO || !m.is_finite() || s.is_nan() {
        // zero, infinite, or NaN somewhere (`max` ignores NaN, the sum does not)
        return if s.is_nan() { s } else { m };
    }
    // divide (not multiply by 1/m, which overflows for subnormal m)
    let mut s = T::ZERO;
    for &x in v {
        let y = x / m;
        s += y * y;
    }
    m * s.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow2_floor_is_the_power_of_two_below() {
        for x in [
            1.0f64,
            1.5,
            3.0,
            1e300,
            -7.0,
            f64::MAX,
            1e-300,
            5e-324,
            3e-310,
        ] {
            let p = x.pow2_floor();
            assert!(p <= x.abs() && x.abs() < 2.0 * p, "{x} {p}");
            let b = p.to_bits();
            let pow2 = if p < f64::MIN_POSITIVE {
                b.is_power_of_two()
            } else {
                b & ((1u64 << 52) - 1) == 0
            };
            assert!(pow2, "{x}: {p} is not a power of two");
        }
        assert_eq!(5e-324f64.pow2_floor(), 5e-324);
        for x in [1.0f32, 3.0, f32::MAX, 1e-40, 1e-45] {
            let p = x.pow2_floor();
            assert!(p <= x.abs() && x.abs() < 2.0 * p, "{x} {p}");
        }
        assert_eq!(0.0f64.pow2_floor(), 0.0);
        assert!(f64::INFINITY.pow2_floor().is_infinite());
    }

    #[test]
    fn norm_of_extreme_components() {
        assert_eq!(norm(&[3e300f64, 4e300, 0.0]), 5e300);
        assert_eq!(norm(&[3e-320f64, 4e-320, 0.0]), 5e-320);
        assert!((norm(&[f64::MAX, f64::MAX, 0.0])).is_infinite());
    }
}
