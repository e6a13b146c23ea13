//! Resampling and low-pass filtering of a table of columns, as OpenSim's `Storage` does them.

use super::butterworth::lowpass_iir_into;
use super::error::{check_columns, check_increasing, SignalError};
use super::gcv_spline::{GcvSplineSet, SplineFit};

/// `SimTK::Eps`, the tolerance `Storage::lowpassIIR` compares time steps with.
const SIMTK_EPS: f64 = f64::EPSILON;
/// `Storage::MAX_RESAMPLE_SIZE`: the most rows `Storage::resample` produces.
const MAX_RESAMPLE_SIZE: f64 = 100_000.0;

/// The smallest step between consecutive times (`Storage::getMinTimeStep`).
///
/// # Errors
/// [`SignalError::TooFewRows`] for fewer than 2 times.
pub fn min_time_step(time: &[f64]) -> Result<f64, SignalError> {
    if time.len() < 2 {
        return Err(SignalError::TooFewRows {
            what: "time step",
            rows: time.len(),
            needed: 2,
        });
    }
    Ok(time
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min))
}

/// A resampled table: the new times, the columns on them, and the step actually used.
#[derive(Debug, Clone, PartialEq)]
pub struct Resampled {
    /// The uniform grid `t₀, t₀ + dt, t₀ + dt + dt, …` (accumulated by repeated addition).
    pub time: Vec<f64>,
    /// Each column evaluated on the grid.
    pub columns: Vec<Vec<f64>>,
    /// The step used (raised when `dt` would give more than 100000 rows).
    pub dt: f64,
}

/// `Storage::resample(dt, degree)`: fits each column with [`super::GcvSpline::interpolating`] of
/// `degree` and evaluates it from the first time in steps of `dt`, accumulated by repeated
/// addition, while the time is ≤ the last time (so the grid may stop short of the last time by
/// up to one step, and its points differ from `t₀ + i·dt` by rounding).
///
/// # Errors
/// [`SignalError::TooFewRows`] for too short a table, [`SignalError::InvalidArgument`] for a
/// non-positive or non-finite step, or one that would make too many rows.
pub fn resample(
    time: &[f64],
    columns: &[Vec<f64>],
    dt: f64,
    degree: usize,
) -> Result<Resampled, SignalError> {
    resample_with(time, columns, dt, degree, SplineFit::OpenSimSearch)
}

/// [`resample`] with the splines fitted as `how` says.
///
/// # Errors
/// As [`resample`].
pub fn resample_with(
    time: &[f64],
    columns: &[Vec<f64>],
    dt: f64,
    degree: usize,
    how: SplineFit,
) -> Result<Resampled, SignalError> {
    check_increasing("time", time)?;
    check_columns(time, columns)?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(SignalError::InvalidArgument {
            argument: "dt",
            value: dt,
            reason: "must be finite and > 0",
        });
    }
    let (first, last) = match (time.first(), time.last()) {
        (Some(&f), Some(&l)) if time.len() > 1 => (f, l),
        _ => {
            return Err(SignalError::TooFewRows {
                what: "resample",
                rows: time.len(),
                needed: 2,
            })
        }
    };
    let mut dt = dt;
    if (last - first) / dt > MAX_RESAMPLE_SIZE {
        dt = (last - first) / MAX_RESAMPLE_SIZE;
    }
    let splines = GcvSplineSet::interpolating(degree, time, columns, how)?;
    let mut grid = Vec::new();
    let mut x = first;
    while x <= last {
        grid.push(x);
        x += dt;
    }
    // All columns at each grid time (one interval search per time), then stored by column.
    let mut columns = vec![vec![0.0; grid.len()]; splines.len()];
    let mut row = vec![0.0; splines.len()];
    for (i, &t) in grid.iter().enumerate() {
        splines.derivatives_into(0, t, &mut row)?;
        for (c, v) in columns.iter_mut().zip(&row) {
            c[i] = *v;
        }
    }
    Ok(Resampled {
        time: grid,
        columns,
        dt,
    })
}

/// `Storage::lowpassIIR(cutoff)`: resamples with quintic splines at the smallest step when the
/// mean step exceeds it by more than `SimTK::Eps` (else keeps the rows), then filters every
/// column with [`lowpass_iir`](super::butterworth::lowpass_iir) at that step.
///
/// Where OpenSim logs an error and returns the data unfiltered (smallest step < `SimTK::Eps`,
/// fewer than 4 rows), this returns the error.
///
/// # Errors
/// [`SignalError::InvalidArgument`] for a bad cutoff, and the errors of resampling and
/// filtering each column.
pub fn lowpass_table(
    time: &[f64],
    columns: &[Vec<f64>],
    cutoff: f64,
) -> Result<Resampled, SignalError> {
    lowpass_table_with(time, columns, cutoff, SplineFit::OpenSimSearch)
}

/// [`lowpass_table`] with the resampling splines fitted as `how` says.
///
/// # Errors
/// As [`lowpass_table`].
pub fn lowpass_table_with(
    time: &[f64],
    columns: &[Vec<f64>],
    cutoff: f64,
    how: SplineFit,
) -> Result<Resampled, SignalError> {
    check_increasing("time", time)?;
    check_columns(time, columns)?;
    let n = time.len();
    let dtmin = min_time_step(time)?;
    let avg = (time[n - 1] - time[0]) / (n - 1) as f64;
    if dtmin < SIMTK_EPS {
        return Err(SignalError::InvalidArgument {
            argument: "time",
            value: dtmin,
            reason: "smallest time step below SimTK::Eps: cannot be resampled",
        });
    }
    let mut table = if avg - dtmin > SIMTK_EPS {
        resample_with(time, columns, dtmin, 5, how)?
    } else {
        Resampled {
            time: time.to_vec(),
            columns: columns.to_vec(),
            dt: dtmin,
        }
    };
    let rows = table.time.len();
    let mut scratch = vec![0.0; rows];
    let mut out = vec![0.0; rows];
    for column in &mut table.columns {
        lowpass_iir_into(table.dt, cutoff, column, &mut out, &mut scratch)?;
        column.copy_from_slice(&out);
    }
    Ok(table)
}
