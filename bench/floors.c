/* Floors of bench/percore.py: one plain fused loop per kernel, the same
 * formula as liekit (crates/liekit/src/so3.rs, quat.rs, euler.rs, se3.rs,
 * series.rs), with only the branch the formula needs (a Taylor series for
 * small angles), no input checks, no rescaling, no non-finite handling.
 *
 * Compiled by bench/percore.py with  cc -O3 -march=native -ffast-math -fPIC
 * -shared  (-lm); the double-word helpers of the accuracy-matched Euler
 * floors (end of the file) turn reassociation off for themselves. Loops that
 * call sin / cos / atan2 are blocked (BLK
 * elements): the angles of a block go to a small local array, the library
 * calls run in a loop of their own (which gcc maps to glibc's libmvec
 * vector variants, _ZGVdN4v_sin etc., under -ffast-math), and a third loop
 * combines them.
 *
 * Every plain kernel is written once in terms of T (double or float) and
 * included twice by this same file: names end in _f64 and _f32. The
 * accuracy-matched Euler floors (_dw_) are written out per type. Quaternions are
 * [x, y, z, w]; matrices row-major; SE3 params [qx, qy, qz, qw, tx, ty, tz],
 * SE3 tangents [rho, phi]. Every kernel writes into `out` (the caller
 * allocates it, inside the timed call).
 */
#ifndef FLOOR_T

#include <math.h>

#define BLK 32

/* (x - sin x)/x^3 = sum (-1)^k x^{2k} / (2k+3)!  (series.rs X_MINUS_SIN) */
static const double X_MINUS_SIN[14] = {
    0.16666666666666666,     -0.008333333333333333,    0.0001984126984126984,
    -2.7557319223985893e-06, 2.505210838544172e-08,    -1.6059043836821613e-10,
    7.647163731819816e-13,   -2.8114572543455206e-15,  8.22063524662433e-18,
    -1.9572941063391263e-20, 3.868170170630684e-23,    -6.446950284384474e-26,
    9.183689863795546e-29,   -1.1309962886447716e-31,
};

#define FLOOR_T double
#define SFX(name) name##_f64
#define SIN sin
#define COS cos
#define SQRT sqrt
#define ATAN2 atan2
#define FABS fabs
#define EPS4 1.220703125e-4
#include "floors.c" /* this file again, for T */
#undef FLOOR_T
#undef SFX
#undef SIN
#undef COS
#undef SQRT
#undef ATAN2
#undef FABS
#undef EPS4

#define FLOOR_T float
#define SFX(name) name##_f32
#define SIN sinf
#define COS cosf
#define SQRT sqrtf
#define ATAN2 atan2f
#define FABS fabsf
#define EPS4 1.8581364e-2
#include "floors.c" /* this file again, for T */

/* ------------------------------------------ accuracy-matched Euler floors
 *
 * The plain floors above skip what keeps liekit's Euler angles within
 * 3.5 eps: these add exactly that and nothing else, so that liekit / floor
 * measures the code around the formula, not the formula's accuracy
 * (bench/percore.py measures both floors' errors against mpmath).
 *
 * - as_euler_xyz_dw_f64: the plain floor with liekit's double-word
 *   arguments (euler.rs from_quat_dd: a, b, c, d by two_sum, the hypots as
 *   double-word square roots, the products bc ∓ ad, ac ± bd double-word,
 *   each atan2 corrected by its arguments' low parts). The double-word part
 *   is compiled without -ffast-math (which would cancel two_sum's error
 *   terms); the atan2 loops keep libmvec.
 * - as_euler_xyz_dw_f32: liekit's float32 closed forms in double (each
 *   argument one double rounding of exact float32 products), double atan2.
 * - from_euler_xyz_dw_f32: double sin / cos of the float32 half angles,
 *   double products, one rounding to float (liekit's float32 path).
 */

#define DW_BLK 32
#define MIN_DW(a, b) ((a) < (b) ? (a) : (b))

/* exact error terms: no reassociation (which cancels two_sum's), no
 * contraction or reciprocals (so the low parts are liekit's Dd4 bits); the
 * rest of -ffast-math stays (the loop vectorizes, sqrt included) */
#if defined(__clang__)
#pragma float_control(precise, on, push)
#else
#pragma GCC push_options
#pragma GCC optimize("no-associative-math", "no-reciprocal-math", "fp-contract=off")
#endif
typedef struct {
    double hi, lo;
} dd;
static inline dd dd_two_sum(double a, double b) {
    double s = a + b, bb = s - a;
    return (dd){s, (a - (s - bb)) + (b - bb)};
}
static inline dd dd_norm(double hi, double lo) {
    double s = hi + lo;
    return (dd){s, lo - (s - hi)};
}
static inline dd dd_add(dd x, dd y) {
    dd s = dd_two_sum(x.hi, y.hi);
    return dd_norm(s.hi, s.lo + (x.lo + y.lo));
}
static inline dd dd_neg(dd x) { return (dd){-x.hi, -x.lo}; }
static inline dd dd_mul(dd x, dd y) {
    double p = x.hi * y.hi, e = fma(x.hi, y.hi, -p);
    return dd_norm(p, e + (x.hi * y.lo + x.lo * y.hi));
}
static inline dd dd_hypot(dd a, dd b) {
    dd q = dd_add(dd_mul(a, a), dd_mul(b, b));
    double r = sqrt(q.hi), p = r * r, e = fma(r, r, -p);
    return dd_norm(r, (((q.hi - p) - e) + q.lo) / (2.0 * r));
}
/* the three atan2's double-word arguments of m quaternions: yh, yl, xh, xl
 * (each 3 * DW_BLK, angle k of element j at 3 j + k) */
__attribute__((noinline)) static void dw_args(const double *p, long m, double *yh, double *yl,
                                              double *xh, double *xl) {
    for (long j = 0; j < m; j++) {
        double x = p[4 * j], y = p[4 * j + 1], z = p[4 * j + 2], w = p[4 * j + 3];
        dd a = dd_two_sum(w, -y), b = dd_two_sum(x, z);
        dd c = dd_two_sum(y, w), d = dd_two_sum(z, -x);
        dd hab = dd_hypot(a, b), hcd = dd_hypot(c, d);
        dd bc = dd_mul(b, c), ad = dd_mul(a, d), ac = dd_mul(a, c), bd = dd_mul(b, d);
        dd ys[3] = {dd_add(bc, dd_neg(ad)), dd_add(hcd, dd_neg(hab)), dd_add(bc, ad)};
        dd xs[3] = {dd_add(ac, bd), dd_add(hcd, hab), dd_add(ac, dd_neg(bd))};
        for (int k = 0; k < 3; k++) {
            yh[3 * j + k] = ys[k].hi, yl[3 * j + k] = ys[k].lo;
            xh[3 * j + k] = xs[k].hi, xl[3 * j + k] = xs[k].lo;
        }
    }
}
#if defined(__clang__)
#pragma float_control(pop)
#else
#pragma GCC pop_options
#endif

void as_euler_xyz_dw_f64(const double *restrict q, double *restrict e, long n) {
    for (long i0 = 0; i0 < n; i0 += DW_BLK) {
        long m = MIN_DW(DW_BLK, n - i0);
        double yh[3 * DW_BLK], yl[3 * DW_BLK], xh[3 * DW_BLK], xl[3 * DW_BLK], r[3 * DW_BLK];
        dw_args(q + 4 * i0, m, yh, yl, xh, xl);
        for (long j = 0; j < 3 * m; j++) r[j] = atan2(yh[j], xh[j]);
        double *o = e + 3 * i0;
        for (long j = 0; j < 3 * m; j++) {
            double t = r[j] + (xh[j] * yl[j] - yh[j] * xl[j]) / (xh[j] * xh[j] + yh[j] * yh[j]);
            o[j] = j % 3 == 1 ? 2.0 * t : t;
        }
    }
}

void as_euler_xyz_dw_f32(const float *restrict q, float *restrict e, long n) {
    for (long i0 = 0; i0 < n; i0 += DW_BLK) {
        long m = MIN_DW(DW_BLK, n - i0);
        const float *p = q + 4 * i0;
        double ys[3 * DW_BLK], xs[3 * DW_BLK], r[3 * DW_BLK];
        for (long j = 0; j < m; j++) {
            double x = p[4 * j], y = p[4 * j + 1], z = p[4 * j + 2], w = p[4 * j + 3];
            double a = w - y, b = x + z, c = y + w, d = z - x;
            double hab = sqrt(a * a + b * b), hcd = sqrt(c * c + d * d);
            ys[3 * j] = 2.0 * fma(w, x, y * z);
            xs[3 * j] = (w * w - x * x) + (z * z - y * y);
            ys[3 * j + 1] = 2.0 * fma(w, y, -(x * z));
            xs[3 * j + 1] = hab * hcd;
            ys[3 * j + 2] = 2.0 * fma(w, z, x * y);
            xs[3 * j + 2] = (w * w + x * x) - (y * y + z * z);
        }
        for (long j = 0; j < 3 * m; j++) r[j] = atan2(ys[j], xs[j]);
        for (long j = 0; j < 3 * m; j++) e[3 * i0 + j] = (float)r[j];
    }
}

void from_euler_xyz_dw_f32(const float *restrict e, float *restrict q, long n) {
    for (long i0 = 0; i0 < n; i0 += DW_BLK) {
        long m = MIN_DW(DW_BLK, n - i0);
        const float *a = e + 3 * i0;
        float *o = q + 4 * i0;
        double s[3 * DW_BLK], c[3 * DW_BLK];
        for (long j = 0; j < 3 * m; j++) s[j] = sin(0.5 * (double)a[j]);
        for (long j = 0; j < 3 * m; j++) c[j] = cos(0.5 * (double)a[j]);
        for (long j = 0; j < m; j++) {
            double sx = s[3 * j], sy = s[3 * j + 1], sz = s[3 * j + 2];
            double cx = c[3 * j], cy = c[3 * j + 1], cz = c[3 * j + 2];
            o[4 * j] = (float)(cz * cy * sx - sz * sy * cx);
            o[4 * j + 1] = (float)(cz * sy * cx + sz * cy * sx);
            o[4 * j + 2] = (float)(sz * cy * cx - cz * sy * sx);
            o[4 * j + 3] = (float)(cz * cy * cx + sz * sy * sx);
        }
    }
}

#else /* ---------------------------------------------- the kernels, for T */

#define T FLOOR_T
#define K(x) ((T)(x))
#define MIN(a, b) ((a) < (b) ? (a) : (b))

/* 14-term Horner of X_MINUS_SIN in t2 = theta^2 */
static inline T SFX(x_minus_sin_series)(T t2) {
    T acc = K(0);
    for (int k = 13; k >= 0; k--) acc = acc * t2 + (T)X_MINUS_SIN[k];
    return acc;
}

/* SO3 exp: q = [sin(θ/2)/θ ω, cos(θ/2)]; Taylor below EPS^(1/4) */
void SFX(so3_exp)(const T *restrict v, T *restrict q, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *a = v + 3 * i0;
        T *o = q + 4 * i0;
        T th[BLK], s[BLK], c[BLK];
        for (long j = 0; j < m; j++) {
            T x = a[3 * j], y = a[3 * j + 1], z = a[3 * j + 2];
            th[j] = SQRT(x * x + y * y + z * z);
        }
        for (long j = 0; j < m; j++) s[j] = SIN(K(0.5) * th[j]);
        for (long j = 0; j < m; j++) c[j] = COS(K(0.5) * th[j]);
        for (long j = 0; j < m; j++) {
            T t = th[j], t2 = t * t;
            int small = t < K(EPS4);
            T k = small ? K(0.5) - t2 * K(1.0 / 48.0) : s[j] / t;
            T w = small ? K(1) - t2 * K(1.0 / 8.0) + t2 * t2 * K(1.0 / 384.0) : c[j];
            o[4 * j] = k * a[3 * j];
            o[4 * j + 1] = k * a[3 * j + 1];
            o[4 * j + 2] = k * a[3 * j + 2];
            o[4 * j + 3] = w;
        }
    }
}

/* SO3 log: ω = sign(w) 2 atan2(|v|, |w|)/|v| v; series below EPS^(1/4)/2 */
void SFX(so3_log)(const T *restrict q, T *restrict v, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *a = q + 4 * i0;
        T *o = v + 3 * i0;
        T nv[BLK], aw[BLK], at[BLK];
        for (long j = 0; j < m; j++) {
            T x = a[4 * j], y = a[4 * j + 1], z = a[4 * j + 2];
            nv[j] = SQRT(x * x + y * y + z * z);
            aw[j] = FABS(a[4 * j + 3]);
        }
        for (long j = 0; j < m; j++) at[j] = ATAN2(nv[j], aw[j]);
        for (long j = 0; j < m; j++) {
            T nn = nv[j], w = aw[j];
            T iw = K(1) / w, x = nn * iw;
            T f = nn < K(EPS4) * K(0.5) ? K(2) * iw * (K(1) - x * x * K(1.0 / 3.0))
                                        : K(2) * at[j] / nn;
            f = a[4 * j + 3] < K(0) ? -f : f;
            o[3 * j] = f * a[4 * j];
            o[3 * j + 1] = f * a[4 * j + 1];
            o[3 * j + 2] = f * a[4 * j + 2];
        }
    }
}

/* from_quat + as_matrix, fused: q / |q|, then the homogeneous matrix
 * ((w² − |v|²) I + 2 v vᵀ + 2w [v]×) / |q|² of quat.rs to_matrix */
void SFX(quat_matrix)(const T *restrict q, T *restrict r, long n) {
    for (long i = 0; i < n; i++) {
        T x = q[4 * i], y = q[4 * i + 1], z = q[4 * i + 2], w = q[4 * i + 3];
        T in = K(1) / SQRT(x * x + y * y + z * z + w * w);
        x *= in, y *= in, z *= in, w *= in;
        T xx = x * x, yy = y * y, zz = z * z, ww = w * w;
        T inv = K(1) / ((xx + yy) + (zz + ww));
        T x2 = x + x, y2 = y + y, z2 = z + z;
        T xy = x * y2, xz = x * z2, yz = y * z2, wx = w * x2, wy = w * y2, wz = w * z2;
        T *o = r + 9 * i;
        o[0] = ((ww + xx) - (yy + zz)) * inv;
        o[1] = (xy - wz) * inv;
        o[2] = (xz + wy) * inv;
        o[3] = (xy + wz) * inv;
        o[4] = ((ww + yy) - (xx + zz)) * inv;
        o[5] = (yz - wx) * inv;
        o[6] = (xz - wy) * inv;
        o[7] = (yz + wx) * inv;
        o[8] = ((ww + zz) - (xx + yy)) * inv;
    }
}

/* SO3 from_matrix: Shepperd's largest-pivot column of P = 4 q qᵀ, normalized */
void SFX(from_matrix)(const T *restrict r, T *restrict q, long n) {
    for (long i = 0; i < n; i++) {
        const T *m = r + 9 * i;
        T xx = K(1) + m[0] - m[4] - m[8];
        T yy = K(1) - m[0] + m[4] - m[8];
        T zz = K(1) - m[0] - m[4] + m[8];
        T ww = K(1) + m[0] + m[4] + m[8];
        T xy = m[1] + m[3], xz = m[2] + m[6], yz = m[5] + m[7];
        T xw = m[7] - m[5], yw = m[2] - m[6], zw = m[3] - m[1];
        /* column k of P, k = argmax of the diagonal (ties: the later of w, then x, y, z) */
        T c0 = xw, c1 = yw, c2 = zw, c3 = ww, best = ww;
        if (xx > best) c0 = xx, c1 = xy, c2 = xz, c3 = xw, best = xx;
        if (yy > best) c0 = xy, c1 = yy, c2 = yz, c3 = yw, best = yy;
        if (zz > best) c0 = xz, c1 = yz, c2 = zz, c3 = zw;
        T in = K(1) / SQRT(c0 * c0 + c1 * c1 + c2 * c2 + c3 * c3);
        q[4 * i] = c0 * in;
        q[4 * i + 1] = c1 * in;
        q[4 * i + 2] = c2 * in;
        q[4 * i + 3] = c3 * in;
    }
}

/* from_euler "xyz" (lowercase: extrinsic, R = Rz(γ) Ry(β) Rx(α)):
 * q = qz ⊗ qy ⊗ qx of the half angles, the products written out */
void SFX(from_euler_xyz)(const T *restrict e, T *restrict q, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *a = e + 3 * i0;
        T *o = q + 4 * i0;
        T s[3 * BLK], c[3 * BLK];
        for (long j = 0; j < 3 * m; j++) s[j] = SIN(K(0.5) * a[j]);
        for (long j = 0; j < 3 * m; j++) c[j] = COS(K(0.5) * a[j]);
        for (long j = 0; j < m; j++) {
            T sx = s[3 * j], sy = s[3 * j + 1], sz = s[3 * j + 2];
            T cx = c[3 * j], cy = c[3 * j + 1], cz = c[3 * j + 2];
            o[4 * j] = cz * cy * sx - sz * sy * cx;
            o[4 * j + 1] = cz * sy * cx + sz * cy * sx;
            o[4 * j + 2] = sz * cy * cx - cz * sy * sx;
            o[4 * j + 3] = cz * cy * cx + sz * sy * sx;
        }
    }
}

/* as_euler "xyz" (extrinsic), Bernardes & Viollet as liekit evaluates it:
 * a = w − y, b = x + z, c = y + w, d = z − x; middle angle
 * 2 atan2(|c,d| − |a,b|, |c,d| + |a,b|), outer angles the arguments of
 * (a + ib)(c ∓ id); plain arithmetic (liekit: double-word) */
void SFX(as_euler_xyz)(const T *restrict q, T *restrict e, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *p = q + 4 * i0;
        T *o = e + 3 * i0;
        T y1[BLK], x1[BLK], y2[BLK], x2[BLK], y3[BLK], x3[BLK];
        T r1[BLK], r2[BLK], r3[BLK];
        for (long j = 0; j < m; j++) {
            T x = p[4 * j], y = p[4 * j + 1], z = p[4 * j + 2], w = p[4 * j + 3];
            T a = w - y, b = x + z, c = y + w, d = z - x;
            T hab = SQRT(a * a + b * b), hcd = SQRT(c * c + d * d);
            y2[j] = hcd - hab, x2[j] = hcd + hab;
            y1[j] = b * c - a * d, x1[j] = a * c + b * d;
            y3[j] = b * c + a * d, x3[j] = a * c - b * d;
        }
        for (long j = 0; j < m; j++) r1[j] = ATAN2(y1[j], x1[j]);
        for (long j = 0; j < m; j++) r2[j] = ATAN2(y2[j], x2[j]);
        for (long j = 0; j < m; j++) r3[j] = ATAN2(y3[j], x3[j]);
        for (long j = 0; j < m; j++) {
            o[3 * j] = r1[j];
            o[3 * j + 1] = K(2) * r2[j];
            o[3 * j + 2] = r3[j];
        }
    }
}

/* SE3 exp of [ρ, φ]: q = SO3 exp(φ), t = ρ + B φ×ρ + C φ×(φ×ρ),
 * B = ½ sinc²(θ/2) (series below EPS^(1/4)), C = (θ − sin θ)/θ³ (14-term
 * series below 2.5) */
void SFX(se3_exp)(const T *restrict tau, T *restrict g, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *a = tau + 6 * i0;
        T *o = g + 7 * i0;
        T th[BLK], s[BLK], c[BLK];
        for (long j = 0; j < m; j++) {
            T x = a[6 * j + 3], y = a[6 * j + 4], z = a[6 * j + 5];
            th[j] = SQRT(x * x + y * y + z * z);
        }
        for (long j = 0; j < m; j++) s[j] = SIN(K(0.5) * th[j]);
        for (long j = 0; j < m; j++) c[j] = COS(K(0.5) * th[j]);
        for (long j = 0; j < m; j++) {
            T t = th[j], t2 = t * t, h = K(0.5) * t, h2 = h * h;
            int small = t < K(EPS4);
            T k = small ? K(0.5) - t2 * K(1.0 / 48.0) : s[j] / t;
            T w = small ? K(1) - t2 * K(1.0 / 8.0) + t2 * t2 * K(1.0 / 384.0) : c[j];
            T sc = h < K(EPS4) ? K(1) - h2 * K(1.0 / 6.0) + h2 * h2 * K(1.0 / 120.0) : s[j] / h;
            T B = K(0.5) * sc * sc;
            T C = t < K(2.5) ? SFX(x_minus_sin_series)(t2)
                             : (t - K(2) * s[j] * c[j]) / (t2 * t);
            T r0 = a[6 * j], r1 = a[6 * j + 1], r2 = a[6 * j + 2];
            T p0 = a[6 * j + 3], p1 = a[6 * j + 4], p2 = a[6 * j + 5];
            T u0 = p1 * r2 - p2 * r1, u1 = p2 * r0 - p0 * r2, u2 = p0 * r1 - p1 * r0;
            T v0 = p1 * u2 - p2 * u1, v1 = p2 * u0 - p0 * u2, v2 = p0 * u1 - p1 * u0;
            o[7 * j] = k * p0;
            o[7 * j + 1] = k * p1;
            o[7 * j + 2] = k * p2;
            o[7 * j + 3] = w;
            o[7 * j + 4] = r0 + B * u0 + C * v0;
            o[7 * j + 5] = r1 + B * u1 + C * v1;
            o[7 * j + 6] = r2 + B * u2 + C * v2;
        }
    }
}

/* SE3 log: φ = SO3 log(q), ρ = t − ½ φ×t + D φ×(φ×t), D = (1 − x cot x)/θ²
 * (x = θ/2) from the quaternion as so3.rs log_with_inv_coeff:
 * s = |v|/|q|, c = |w|/|q|, sin(x/2) = s/√(2(1 + c)),
 * D = (2x sin²(x/2) − x³ (x − sin x)/x³) / (s θ²); series below EPS^(1/4) */
void SFX(se3_log)(const T *restrict g, T *restrict tau, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *a = g + 7 * i0;
        T *o = tau + 6 * i0;
        T nv[BLK], aw[BLK], at[BLK];
        for (long j = 0; j < m; j++) {
            T x = a[7 * j], y = a[7 * j + 1], z = a[7 * j + 2];
            nv[j] = SQRT(x * x + y * y + z * z);
            aw[j] = FABS(a[7 * j + 3]);
        }
        for (long j = 0; j < m; j++) at[j] = ATAN2(nv[j], aw[j]);
        for (long j = 0; j < m; j++) {
            T nn = nv[j], w = aw[j];
            T iw = K(1) / w, xr = nn * iw;
            T f = nn < K(EPS4) * K(0.5) ? K(2) * iw * (K(1) - xr * xr * K(1.0 / 3.0))
                                        : K(2) * at[j] / nn;
            f = a[7 * j + 3] < K(0) ? -f : f;
            T p0 = f * a[7 * j], p1 = f * a[7 * j + 1], p2 = f * a[7 * j + 2];
            T t2 = p0 * p0 + p1 * p1 + p2 * p2, t = SQRT(t2);
            T D;
            if (t < K(EPS4)) {
                D = K(1.0 / 12.0) + t2 * K(1.0 / 720.0) + t2 * t2 * K(1.0 / 30240.0);
            } else {
                T ir = K(1) / SQRT(nn * nn + w * w);
                T s = nn * ir, c = w * ir;
                T sh = s / SQRT(K(2) * (K(1) + c));
                T x = K(0.5) * t;
                T num = K(2) * x * sh * sh - x * x * x * SFX(x_minus_sin_series)(x * x);
                D = num / (s * t2);
            }
            T q0 = a[7 * j + 4], q1 = a[7 * j + 5], q2 = a[7 * j + 6];
            T u0 = p1 * q2 - p2 * q1, u1 = p2 * q0 - p0 * q2, u2 = p0 * q1 - p1 * q0;
            T v0 = p1 * u2 - p2 * u1, v1 = p2 * u0 - p0 * u2, v2 = p0 * u1 - p1 * u0;
            o[6 * j] = q0 - K(0.5) * u0 + D * v0;
            o[6 * j + 1] = q1 - K(0.5) * u1 + D * v1;
            o[6 * j + 2] = q2 - K(0.5) * u2 + D * v2;
            o[6 * j + 3] = p0;
            o[6 * j + 4] = p1;
            o[6 * j + 5] = p2;
        }
    }
}

/* SO3 right Jacobian: I − B [ω]× + C [ω]×², B and C as in se3_exp */
void SFX(right_jacobian)(const T *restrict v, T *restrict J, long n) {
    for (long i0 = 0; i0 < n; i0 += BLK) {
        long m = MIN(BLK, n - i0);
        const T *a = v + 3 * i0;
        T *o = J + 9 * i0;
        T th[BLK], s[BLK], c[BLK];
        for (long j = 0; j < m; j++) {
            T x = a[3 * j], y = a[3 * j + 1], z = a[3 * j + 2];
            th[j] = SQRT(x * x + y * y + z * z);
        }
        for (long j = 0; j < m; j++) s[j] = SIN(K(0.5) * th[j]);
        for (long j = 0; j < m; j++) c[j] = COS(K(0.5) * th[j]);
        for (long j = 0; j < m; j++) {
            T t = th[j], t2 = t * t, h = K(0.5) * t, h2 = h * h;
            T sc = h < K(EPS4) ? K(1) - h2 * K(1.0 / 6.0) + h2 * h2 * K(1.0 / 120.0) : s[j] / h;
            T B = K(0.5) * sc * sc;
            T C = t < K(2.5) ? SFX(x_minus_sin_series)(t2)
                             : (t - K(2) * s[j] * c[j]) / (t2 * t);
            T x = a[3 * j], y = a[3 * j + 1], z = a[3 * j + 2];
            T *r = o + 9 * j;
            r[0] = K(1) - C * (y * y + z * z);
            r[1] = B * z + C * (x * y);
            r[2] = -B * y + C * (x * z);
            r[3] = -B * z + C * (x * y);
            r[4] = K(1) - C * (x * x + z * z);
            r[5] = B * x + C * (y * z);
            r[6] = B * y + C * (x * z);
            r[7] = -B * x + C * (y * z);
            r[8] = K(1) - C * (x * x + y * y);
        }
    }
}

/* the matrix of quat.rs rotation_matrix_for_act (1/|q|² as 2 − |q|²) */
static inline void SFX(act_matrix)(const T *q, T *r) {
    T x = q[0], y = q[1], z = q[2], w = q[3];
    T xx = x * x, yy = y * y, zz = z * z, ww = w * w;
    T inv = K(2) - ((xx + yy) + (zz + ww));
    T xi = (x + x) * inv, yi = (y + y) * inv, zi = (z + z) * inv;
    T xy = x * yi, xz = x * zi, yz = y * zi, wx = w * xi, wy = w * yi, wz = w * zi;
    r[0] = ((ww + xx) - (yy + zz)) * inv, r[1] = xy - wz, r[2] = xz + wy;
    r[3] = xy + wz, r[4] = ((ww + yy) - (xx + zz)) * inv, r[5] = yz - wx;
    r[6] = xz - wy, r[7] = yz + wx, r[8] = ((ww + zz) - (xx + yy)) * inv;
}

/* SO3 act 1×N: one rotation's matrix applied to n points */
void SFX(act1n)(const T *restrict q, const T *restrict p, T *restrict out, long n) {
    T r[9];
    SFX(act_matrix)(q, r);
    T r0 = r[0], r1 = r[1], r2 = r[2], r3 = r[3], r4 = r[4], r5 = r[5], r6 = r[6], r7 = r[7],
      r8 = r[8];
    for (long i = 0; i < n; i++) {
        T x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        out[3 * i] = r0 * x + r1 * y + r2 * z;
        out[3 * i + 1] = r3 * x + r4 * y + r5 * z;
        out[3 * i + 2] = r6 * x + r7 * y + r8 * z;
    }
}

/* SO3 act N×N: the matrix per element, then R p */
void SFX(actnn)(const T *restrict q, const T *restrict p, T *restrict out, long n) {
    for (long i = 0; i < n; i++) {
        T r[9];
        SFX(act_matrix)(q + 4 * i, r);
        T x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        out[3 * i] = r[0] * x + r[1] * y + r[2] * z;
        out[3 * i + 1] = r[3] * x + r[4] * y + r[5] * z;
        out[3 * i + 2] = r[6] * x + r[7] * y + r[8] * z;
    }
}

/* Hamilton product, then one Newton step to unit norm (quat.rs compose) */
static inline void SFX(qcompose)(const T *a, const T *b, T *o) {
    T ax = a[0], ay = a[1], az = a[2], aw = a[3], bx = b[0], by = b[1], bz = b[2], bw = b[3];
    T x = aw * bx + ax * bw + ay * bz - az * by;
    T y = aw * by - ax * bz + ay * bw + az * bx;
    T z = aw * bz + ax * by - ay * bx + az * bw;
    T w = aw * bw - ax * bx - ay * by - az * bz;
    T f = (K(3) - (x * x + y * y + z * z + w * w)) * K(0.5);
    o[0] = x * f, o[1] = y * f, o[2] = z * f, o[3] = w * f;
}

void SFX(compose)(const T *restrict a, const T *restrict b, T *restrict out, long n) {
    for (long i = 0; i < n; i++) SFX(qcompose)(a + 4 * i, b + 4 * i, out + 4 * i);
}

void SFX(inverse)(const T *restrict q, T *restrict out, long n) {
    for (long i = 0; i < n; i++) {
        out[4 * i] = -q[4 * i];
        out[4 * i + 1] = -q[4 * i + 1];
        out[4 * i + 2] = -q[4 * i + 2];
        out[4 * i + 3] = q[4 * i + 3];
    }
}

/* SE3 compose: q = qa ⊗ qb (renormalized), t = ta + R(qa) tb */
void SFX(se3_compose)(const T *restrict a, const T *restrict b, T *restrict out, long n) {
    for (long i = 0; i < n; i++) {
        const T *pa = a + 7 * i, *pb = b + 7 * i;
        T *o = out + 7 * i;
        T r[9];
        SFX(qcompose)(pa, pb, o);
        SFX(act_matrix)(pa, r);
        T x = pb[4], y = pb[5], z = pb[6];
        o[4] = pa[4] + (r[0] * x + r[1] * y + r[2] * z);
        o[5] = pa[5] + (r[3] * x + r[4] * y + r[5] * z);
        o[6] = pa[6] + (r[6] * x + r[7] * y + r[8] * z);
    }
}

/* SE3 act: R(q) p + t */
void SFX(se3_act)(const T *restrict a, const T *restrict p, T *restrict out, long n) {
    for (long i = 0; i < n; i++) {
        const T *pa = a + 7 * i;
        T r[9];
        SFX(act_matrix)(pa, r);
        T x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        out[3 * i] = (r[0] * x + r[1] * y + r[2] * z) + pa[4];
        out[3 * i + 1] = (r[3] * x + r[4] * y + r[5] * z) + pa[5];
        out[3 * i + 2] = (r[6] * x + r[7] * y + r[8] * z) + pa[6];
    }
}

#undef K
#undef MIN
#undef T
#endif
