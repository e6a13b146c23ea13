//! Signal processing for motion data, with OpenSim's Inverse Dynamics pipeline reproduced
//! exactly.
//!
//! OpenSim's ID tool does not differentiate the coordinates file directly: it pads the rows by
//! odd reflection, resamples them at the smallest time step, low-pass filters them with its own
//! third-order Butterworth, converts degrees to radians, and differentiates quintic GCVSPL
//! splines at frames on the resampled grid; ground reaction forces are cubic GCVSPL splines of
//! the unfiltered columns. Each step is a port of OpenSim 4.6's (and Simbody's) code, in the
//! same order of floating-point operations, so the results match OpenSim to rounding:
//!
//! | step | OpenSim | here |
//! |---|---|---|
//! | pad | `Signal::Pad`, `Storage::pad` | [`pad_odd`], [`pad_table`] |
//! | resample | `Storage::resample` | [`resample`], [`min_time_step`] |
//! | filter | `Signal::LowpassIIR`, `Storage::lowpassIIR` | [`lowpass_iir`], [`Butterworth3`], [`lowpass_table`] |
//! | splines | `GCVSpline` (Simbody `SplineFitter`, GCVSPL) | [`GcvSpline`] |
//! | whole coordinate pipeline | `InverseDynamicsTool::run` | [`id_coordinates`] |
//! | external-load columns | `ExternalForce` | [`ColumnFunction`], [`evaluate_columns`] |
//! | `NaturalCubicSpline` in .osim | `SimmSpline` | [`SimmSpline`] |
//!
//! Everything works on plain arrays; reading files is `crate::io`'s job. `docs/opensim.md`
//! lists the steps with what each costs when done differently.

mod butterworth;
mod error;
mod forces;
mod gcv_spline;
mod inverse_dynamics;
mod pad;
mod resample;
mod simm_spline;

pub use butterworth::{lowpass_iir, lowpass_iir_into, Butterworth3};
pub use error::SignalError;
pub use forces::{evaluate_columns, ColumnFunction};
pub use gcv_spline::{GcvCriterion, GcvSpline};
pub use inverse_dynamics::{
    degrees_to_radians, find_index, id_coordinates, IdCoordinates, IdSignalOptions,
};
pub use pad::{pad_odd, pad_table};
pub use resample::{lowpass_table, min_time_step, resample, Resampled};
pub use simm_spline::SimmSpline;
