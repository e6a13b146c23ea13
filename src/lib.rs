//! # gait_dyn
//!
//! Rigid-body dynamics on Featherstone's algorithms (RBDA), made for human gait biomechanics.
//!
//! - [`model::Model`] is an immutable tree loaded from URDF ([`model::Model::from_urdf`]);
//!   [`model::Data`] is its workspace, bound to it. The algorithms in [`algorithms`] take
//!   `(&Model, &mut Data, …)`, allocate nothing per call, and either return their result
//!   borrowed from the workspace (`rnea`) or write it into the caller's buffer (`rnea_into`).
//! - [`linear`] runs a model in explicit linear coordinates `q = G·z + q0` (locking, `<mimic>`).
//! - [`spatial`] is Featherstone's 6D algebra; [`integrate`] an adaptive Dormand–Prince 5(4)
//!   integrator with event location; [`io`] reads motion files (CSV, OpenSim `.mot`/`.sto`).
//! - [`gait`] is the source thesis's world (the gait skeleton, its coordinates, normal-gait data
//!   and the static, forward and inverse studies), built on the engine's public API only.
//!
//! ```
//! use gait_dyn::algorithms::{crba, rnea};
//! use gait_dyn::gait::skeleton::thesis_model;
//!
//! fn main() -> Result<(), gait_dyn::error::Error> {
//!     let model = thesis_model()?; // the thesis's 12-joint skeleton, built in
//!     let mut data = model.data();
//!     let q = model.neutral();
//!     let zeros = vec![0.0; model.nv()];
//!     // Standing upright: the torques that hold the skeleton against gravity.
//!     let tau = rnea(&model, &mut data, &q, &zeros, &zeros)?;
//!     assert!(tau[model.joint_index("st_ankle_flex")?].abs() < 1e-9);
//!     let m = crba(&model, &mut data, &q)?;
//!     assert_eq!(m.nrows(), 12);
//!     Ok(())
//! }
//! ```
#![warn(missing_docs)]

pub mod algorithms;
pub mod error;
pub mod gait;
pub mod integrate;
pub mod io;
pub mod linear;
pub mod model;
pub mod spatial;

/// The README's code, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
