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
//!   integrator with event location; [`io`] reads model files (URDF, OpenSim `.osim`) and
//!   motion files (CSV, OpenSim `.mot`/`.sto`); [`signal`] fits and filters signals (Fourier
//!   series, splines, OpenSim's pipeline).
//! - [`gait`] is the source thesis's world (the gait skeleton, its coordinates, normal-gait data
//!   and the static, forward and inverse studies), built on the engine's public API only.
//! - [`tools`] runs whole trials as biomechanics programs do (OpenSim's inverse dynamics tool),
//!   on [`io`], [`signal`] and [`algorithms`].
//!
//! **Reach.** Models come from URDF or from OpenSim 4 `.osim` files
//! ([`model::Model::from_osim`], read by [`io::osim`]); [`tools::inverse_dynamics`] is
//! OpenSim's Inverse Dynamics tool (setup XML or arguments, ExternalLoads, `.sto`/`.csv`), equal
//! to OpenSim 4.6's on its gait2354 trial to the last printed digit. The thesis's gait skeleton
//! has a fixed base at the stance ankle: single support only, no foot, no ground contact.
//!
//! **Guides** (the repository's `docs/`, rendered in [`guide`]): the skeleton's frames, joints,
//! signs and parameters ([`guide::model`]), data conventions ([`guide::conventions`]), reduced
//! and thesis coordinates ([`guide::coordinates`]), the engine ([`guide::engine`]), the inverse
//! and forward studies ([`guide::inverse_dynamics`], [`guide::forward_dynamics`]), supported
//! versions and features ([`guide::dependencies`]), OpenSim files and OpenSim's signal
//! pipeline ([`guide::opensim`]).
//!
//! **Where to start.** A patient's segment: [`model::Model::with_link_inertial`] or
//! [`gait::skeleton::SkeletonParameters::de_leva`]. The thesis's studies:
//! [`gait::statics::StaticPlanarModel`] (static), [`gait::inverse::InverseStudy`] (inverse),
//! [`gait::forward::ForwardStudy`] and [`gait::forward::run_all`] (forward).
//!
//! **Command-line tool.** `cargo install --path .` in the repository installs `gait-dyn`
//! (`inspect`, `id`, `fd` on URDF models and CSV or OpenSim motion files); see [`guide::cli`].
//!
//! **Versions.** The API's vectors and matrices are nalgebra 0.34, re-exported as
//! [`nalgebra`] (use it rather than a separate `nalgebra` dependency). The
//! default feature `parallel` runs [`gait::forward::run_all`] on all cores (rayon).
//!
//! ```
//! use gait_dyn::algorithms::{crba, rnea};
//! use gait_dyn::gait::skeleton::thesis_model;
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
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
// Rendered by rustdoc only: the guides' snippets are call summaries, not doctests.
#[cfg(not(doctest))]
pub mod guide;
pub mod integrate;
pub mod io;
pub mod linear;
pub mod model;
pub mod signal;
pub mod spatial;
pub mod tools;

/// The nalgebra this crate is built on (0.34): its vectors and matrices are in every signature,
/// so use this re-export (`use gait_dyn::nalgebra::Vector3;`) instead of a separate
/// dependency on another nalgebra version.
pub use nalgebra;

/// The README's code, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
