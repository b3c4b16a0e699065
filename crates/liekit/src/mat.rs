//! Small fixed-size matrix helpers (3×3 nested arrays, flat row-major blocks)
//! used to assemble adjoints and Jacobians.

use crate::quat::Mat3;
use crate::real::Real;

/// `a b`.
#[inline(always)]
pub fn mul3<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut c = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// `Σ kᵢ mᵢ` over a list of (coefficient, matrix) pairs.
#[inline(always)]
pub fn lincomb3<T: Real>(terms: &[(T, &Mat3<T>)]) -> Mat3<T> {
    let mut c = [[T::ZERO; 3]; 3];
    for (k, m) in terms {
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] += *k * m[i][j];
            }
        }
    }
    c
}

/// The 3×3 identity.
#[inline(always)]
pub fn eye3<T: Real>() -> Mat3<T> {
    let (o, z) = (T::ONE, T::ZERO);
    [[o, z, z], [z, o, z], [z, z, o]]
}

/// `mᵀ`.
#[inline(always)]
pub fn transpose3<T: Real>(m: &Mat3<T>) -> Mat3<T> {
    [
        [m[0][0], m[1][0], m[2][0]],
        [m[0][1], m[1][1], m[2][1]],
        [m[0][2], m[1][2], m[2][2]],
    ]
}

/// `−m`.
#[inline(always)]
pub fn neg3<T: Real>(m: &Mat3<T>) -> Mat3<T> {
    let mut c = *m;
    for row in c.iter_mut() {
        for x in row.iter_mut() {
            *x = -*x;
        }
    }
    c
}

/// Writes the 3×3 block `m` into the flat row-major `n × n` matrix `out` at
/// block position (`bi`, `bj`) (in units of 3).
#[inline(always)]
pub fn put3<T: Real>(out: &mut [T], n: usize, bi: usize, bj: usize, m: &Mat3<T>) {
    for i in 0..3 {
        for j in 0..3 {
            out[(3 * bi + i) * n + 3 * bj + j] = m[i][j];
        }
    }
}

/// Flattens a 3×3 matrix row-major.
#[inline(always)]
pub fn flat3<T: Real>(m: &Mat3<T>) -> [T; 9] {
    [
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    ]
}
