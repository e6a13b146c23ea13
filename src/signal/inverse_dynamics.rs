//! The coordinate side of OpenSim's Inverse Dynamics tool (`InverseDynamicsTool::run`, steps
//! 1–7 of `docs/opensim.md`): from a coordinates table to q, q̇, q̈ at the tool's frames.

use super::error::{check_columns, check_increasing, SignalError};
use super::gcv_spline::{GcvSpline, GcvSplineSet, SplineFit};
use super::pad::pad_table;
use super::resample::lowpass_table_with;

/// What the ID tool's setup says about the coordinates file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdSignalOptions {
    /// `time_range`: frames from the last grid row at or before the start to the last at or
    /// before the end; `(-∞, ∞)` (OpenSim's default) takes every row of the processed grid,
    /// padding included.
    pub time_range: (f64, f64),
    /// `lowpass_cutoff_frequency_for_coordinates` in Hz; `None` for a negative value (no
    /// padding, no resampling, no filtering).
    pub lowpass_cutoff: Option<f64>,
    /// The file's `inDegrees=yes`: rotational columns are converted to radians after filtering.
    pub in_degrees: bool,
    /// How the resampling and coordinate splines are fitted.
    pub splines: SplineFit,
}

/// q, q̇, q̈ as the ID tool computes them, per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct IdCoordinates {
    /// The frame times: rows of the (padded, resampled) grid, not the file's times.
    pub times: Vec<f64>,
    /// `q[frame][column]` (rad for rotational columns, else the file's unit).
    pub q: Vec<Vec<f64>>,
    /// First derivatives, same layout.
    pub qdot: Vec<Vec<f64>>,
    /// Second derivatives, same layout.
    pub qddot: Vec<Vec<f64>>,
    /// The processed table the splines interpolate: its time column…
    pub grid: Vec<f64>,
    /// …and one quintic `GCVSplineSet` spline per column (radians where rotational).
    pub splines: Vec<GcvSpline>,
}

/// `v` degrees in radians as OpenSim 4.6's `SimbodyEngine::convertDegreesToRadians` gives
/// them: `v · (π/180)` in double precision. (The constant is declared `long double` in Simbody,
/// but the released OpenSim 4.6 build multiplies in double: on the gait2354 trial this
/// reproduces its q, q̇, q̈ bit for bit, where a correctly rounded long-double product does not.)
pub fn degrees_to_radians(v: f64) -> f64 {
    v * (std::f64::consts::PI / 180.0)
}

/// Runs the ID tool's coordinate pipeline on `time` and `columns` (one per coordinate, each as
/// long as `time`); `rotational[j]` says whether column `j` is a rotational coordinate.
///
/// Steps (as `InverseDynamicsTool::run` in OpenSim 4.6): with a cutoff, pad ⌊N/2⌋ rows at each
/// end by odd reflection ([`pad_table`]), resample at the smallest step and low-pass filter
/// ([`lowpass_table`](super::lowpass_table)); convert rotational columns to radians when `in_degrees`; fit each
/// column with a quintic [`GcvSpline`]; take the grid rows in the time range as frames and
/// evaluate value, first and second derivative there.
///
/// # Errors
/// [`SignalError::InvalidArgument`] for a bad cutoff or table, [`SignalError::EmptyTimeRange`]
/// when the time range holds no row, and the errors of resampling, filtering and spline
/// fitting.
pub fn id_coordinates(
    time: &[f64],
    columns: &[Vec<f64>],
    rotational: &[bool],
    options: &IdSignalOptions,
) -> Result<IdCoordinates, SignalError> {
    check_increasing("time", time)?;
    check_columns(time, columns)?;
    if rotational.len() != columns.len() {
        return Err(SignalError::InvalidArgument {
            argument: "rotational",
            value: rotational.len() as f64,
            reason: "needs one flag per column",
        });
    }
    let (start, end) = options.time_range;
    // ±∞ is OpenSim's default range (all of the processed grid); NaN is refused by `<=`.
    if !(start <= end && start < f64::INFINITY && end > f64::NEG_INFINITY) {
        return Err(SignalError::InvalidArgument {
            argument: "time_range",
            value: end - start,
            reason: "must have start <= end, not NaN, start < +inf, end > -inf",
        });
    }
    let (grid, mut data) = match options.lowpass_cutoff {
        Some(cutoff) => {
            let (t, c) = pad_table(time, columns, time.len() / 2);
            let filtered = lowpass_table_with(&t, &c, cutoff, options.splines)?;
            (filtered.time, filtered.columns)
        }
        None => (time.to_vec(), columns.to_vec()),
    };
    if options.in_degrees {
        for (column, &rot) in data.iter_mut().zip(rotational) {
            if rot {
                column.iter_mut().for_each(|v| *v = degrees_to_radians(*v));
            }
        }
    }
    let splines = GcvSplineSet::interpolating(5, &grid, &data, options.splines)?;

    let (first, last) = (grid[0], grid[grid.len() - 1]);
    if end < first || start > last {
        return Err(SignalError::EmptyTimeRange {
            start,
            end,
            first,
            last,
        });
    }
    let start_index = find_index(&grid, first.max(start));
    let final_index = find_index(&grid, last.min(end));
    let times = grid[start_index..=final_index].to_vec();
    let eval = |order: usize| -> Result<Vec<Vec<f64>>, SignalError> {
        times
            .iter()
            .map(|&t| {
                let mut row = vec![0.0; splines.len()];
                splines.derivatives_into(order, t, &mut row).map(|()| row)
            })
            .collect()
    };
    Ok(IdCoordinates {
        q: eval(0)?,
        qdot: eval(1)?,
        qddot: eval(2)?,
        times,
        grid,
        splines: splines.splines(),
    })
}

/// `Storage::findIndex(t)`: the last row with time ≤ `t` (0 when `t` precedes every row).
pub fn find_index(time: &[f64], t: f64) -> usize {
    time.iter()
        .position(|&x| t < x)
        .unwrap_or(time.len())
        .saturating_sub(1)
}
