//! File formats, read and written in one place: each format in a file of its own.
//!
//! | file | what |
//! |---|---|
//! | [`urdf`](crate::model::Model::from_urdf) | URDF → the model description that `model::build` turns into a [`Model`](crate::model::Model) |
//! | `motion` (re-exported here) | motion tables: CSV, OpenSim `.mot`/`.sto` (read and write) |
//! | [`osim`] | OpenSim model files (`.osim`) → [`osim::OsimModel`] |
//! | [`osim_model`](crate::model::Model::from_osim) | [`osim::OsimModel`] → the model description → [`Model`](crate::model::Model) |

mod error;
mod motion;
pub mod osim;
mod osim_model;
pub(crate) mod urdf;
mod urdf_scan;

pub use error::{AxisProblem, LinkRole, LoadError, Position};
pub use motion::*;
