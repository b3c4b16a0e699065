//! # liekit
//!
//! Rotations and rigid motions as Lie groups, exact at every singular point,
//! generic over `f32` and `f64`, with kernels over flat batches.
//!
//! Conventions: active rotations (`R v` rotates the vector `v`), right-handed,
//! Hamilton quaternions stored scalar-last `[x, y, z, w]`; `log` returns the
//! principal value (angle in `[0, π]`).
//!
//! Where a formula lives:
//!
//! | module | contents |
//! |---|---|
//! | [`lie`] | the [`LieGroup`] trait: the minimum a group supplies, the operations derived from it once (plus, minus, between, left Jacobians) and every operation with its Jacobians (`inverse_jac`, `exp_jac`, `log_jac`, `compose_jac`, `between_jac`, `plus_right_jac`, `plus_left_jac`, `minus_right_jac`, `minus_left_jac`, `act_jac`), each with its formula |
//! | [`so2`] | SO(2): [`So2`] |
//! | [`so3`] | SO(3): exp, log, hat, vee, its Jacobians, elemental rotations, [`So3`] |
//! | [`se`] | SE(n) written once over its rotation group: [`se::Se`] (exp, log, compose, between, minus, adjoint, Jacobians) and the blocks a rotation group supplies, [`se::SeRotation`] |
//! | [`se2`] | SE(2) = `Se<So2>`: the blocks SO(2) supplies (V, V⁻¹, Jacobian blocks) |
//! | [`se3`] | SE(3) = `Se<So3>`: the blocks SO(3) supplies (V, V⁻¹, Barfoot's Q and its inverse block) |
//! | [`quat`] | quaternion product, rotation of points, quaternion ↔ matrix |
//! | [`euler`] | Euler angles, all 24 conventions |
//! | [`series`] | small-angle series and their thresholds per float type |
//! | [`batch`] | broadcasting kernels over flat buffers, with one output (`map_arrays`, `zip_arrays`) or several (`map_multi`, `zip_multi`: an operation with its Jacobians, fused) |
//! | [`real`] | the [`Real`] scalar trait and an overflow-safe norm |
//! | [`mat`] | 3×3 matrix helpers |
//! | [`bspline`] | cumulative B-splines on every group |
//! | [`rotation_spline`] | scipy's cubic `RotationSpline` on SO(3) |
//! | [`mean`] | chordal and geodesic means |
//! | [`align`] | Wahba/Kabsch and Umeyama alignment |
//! | [`text`] | numeric text tables (trajectory files) parsed into `f64` rows, naming the first bad line |
//! | [`simd`] | hand-vectorized batch kernels (AVX2, run-time choice) with the scalar code's bits |
//! | [`g2o`] | g2o pose-graph files scanned in one pass: lines grouped by tag, ids and numbers parsed, bad lines named |
//!
//! The Python bindings (`crates/liekit-py`) bind each operation once for
//! every group; `docs/extending.md` is the recipe for adding an operation or
//! a group.
//!
//! ```
//! use liekit::{LieGroup, So3};
//! let r = So3::<f64>::exp(&[0.0, 0.0, std::f64::consts::FRAC_PI_2]);
//! let p = r.act(&[1.0, 0.0, 0.0]);
//! assert!((p[1] - 1.0).abs() < 1e-15);
//! let w = r.log();
//! assert!((w[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
//! ```

#![warn(missing_docs)]

pub mod align;
pub mod batch;
pub mod bspline;
pub mod euler;
pub mod g2o;
pub mod lie;
pub mod mat;
pub mod mean;
pub mod quat;
pub mod real;
pub mod rotation_spline;
pub mod se;
pub mod se2;
pub mod se3;
pub mod series;
pub mod simd;
pub mod so2;
pub mod so3;
pub mod text;

pub use lie::LieGroup;
pub use real::Real;
pub use se2::Se2;
pub use se3::Se3;
pub use so2::So2;
pub use so3::So3;
