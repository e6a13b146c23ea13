//! The rigid-body algorithms, one per file, each a free function on `(&Model, &mut Data, …)`
//! that allocates nothing and leaves its result in the [`Data`](crate::model::Data).
//!
//! | function | what | RBDA |
//! |---|---|---|
//! | [`forward_kinematics`] | world placement of every body and frame | §4.1 |
//! | [`rnea`], [`rnea_ext`] | inverse dynamics τ(q, v, a) | table 5.1 |
//! | [`aba`], [`aba_ext`] | forward dynamics a(q, v, τ) | table 7.1 |
//! | [`crba`] | joint-space mass matrix M(q) | table 6.2 |
//! | [`nonlinear_effects`], [`gravity_torques`] | bias forces C(q,v)v + g(q), and g(q) | §5.3 |
//! | [`frame_jacobian`], [`frame_point_jacobian`] | world Jacobians of a point on a frame | §8.1 |
//! | [`kinetic_energy`], [`potential_energy`], [`center_of_mass`] | energies, centre of mass | §2.13 |

// The passes index several per-body and per-coordinate arrays with one index; iterator chains
// over all of them would read worse and optimise no better.
#![allow(clippy::needless_range_loop)]

mod aba;
mod com;
mod crba;
mod custom;
mod energy;
mod external;
mod jacobian;
mod kinematics;
mod rnea;

pub use aba::{aba, aba_ext};
pub use com::center_of_mass;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use external::ExternalForce;
pub use jacobian::{frame_jacobian, frame_point_jacobian};
pub use kinematics::forward_kinematics;
pub use rnea::{gravity_torques, nonlinear_effects, rnea, rnea_ext};
