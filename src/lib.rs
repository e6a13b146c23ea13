//! # gait_dyn
//!
//! Rigid-body dynamics on Featherstone's algorithms (RBDA), made for human gait biomechanics.
//!
//! - [`model::Model`] is an immutable tree loaded from URDF ([`model::Model::from_urdf`]);
//!   [`model::Data`] is its workspace. The algorithms in [`algorithms`] take
//!   `(&Model, &mut Data, …)` and allocate nothing per call.
//! - [`spatial`] is Featherstone's 6D algebra; [`integrate`] an adaptive Dormand–Prince 5(4)
//!   integrator with event location; [`io`] reads motion files (CSV, OpenSim `.mot`/`.sto`).
//! - [`gait`] is the source thesis's world (the gait skeleton, its coordinates, normal-gait data
//!   and the static, forward and inverse studies), built on the engine's public API only.
//!
//! ```
//! use gait_dyn::algorithms::{crba, rnea};
//! use gait_dyn::model::Model;
//!
//! let model = Model::from_urdf("urdf/gait_skeleton.urdf")?;
//! let mut data = model.data();
//! let q = model.neutral();
//! let zeros = vec![0.0; model.nv()];
//! // Standing upright: the torques that hold the skeleton against gravity.
//! let tau = rnea(&model, &mut data, &q, &zeros, &zeros)?;
//! assert!(tau[model.joint_index("st_ankle_flex")?].abs() < 1e-9);
//! let m = crba(&model, &mut data, &q)?;
//! assert_eq!(m.nrows(), 12);
//! # Ok::<(), gait_dyn::error::Error>(())
//! ```
#![warn(missing_docs)]

pub mod algorithms;
pub mod error;
pub mod gait;
pub mod integrate;
pub mod io;
pub mod linear;
pub mod model;
pub mod signal;
pub mod spatial;

/// The nalgebra this crate is built on (0.34): its vectors and matrices are in every signature,
/// so use this re-export (`use gait_dyn::nalgebra::Vector3;`) instead of a separate
/// dependency on another nalgebra version.
pub use nalgebra;

/// The README's code, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
