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
//! | [`lie`] | the [`LieGroup`] trait; derived operations (plus, minus, between) and the operations with their Jacobians (`compose_jac`, …) |
//! | [`so2`] | SO(2): [`So2`] |
//! | [`se`] | SE(n) written once over its rotation group: [`se::Se`], [`se::SeRotation`] |
//! | [`se2`] | SE(2) = `Se<So2>`: the blocks SO(2) supplies (V, V⁻¹, Jacobian blocks) |
//! | [`so3`] | SO(3): exp, log, hat, vee, elemental rotations, [`So3`] |
//! | [`se3`] | SE(3) = `Se<So3>`: the blocks SO(3) supplies (V, V⁻¹, Barfoot's Q) |
//! | [`quat`] | quaternion product, rotation of points, quaternion ↔ matrix |
//! | [`euler`] | Euler angles, all 24 conventions |
//! | [`series`] | small-angle series and their thresholds per float type |
//! | [`batch`] | broadcasting kernels over flat buffers |
//! | [`real`] | the [`Real`] scalar trait and an overflow-safe norm |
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

pub mod batch;
pub mod euler;
pub mod lie;
pub mod mat;
pub mod quat;
pub mod real;
pub mod se;
pub mod se2;
pub mod se3;
pub mod series;
pub mod so2;
pub mod so3;

pub use lie::LieGroup;
pub use real::Real;
pub use se2::Se2;
pub use se3::Se3;
pub use so2::So2;
pub use so3::So3;
