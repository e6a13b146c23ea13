//! The signal layer's error type.

/// Errors of [`crate::signal`]: each names the argument, column or row at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// Fewer samples than the operation needs.
    #[error("{what}: {rows} rows, at least {needed} needed")]
    TooFewRows {
        /// The operation or argument.
        what: &'static str,
        /// Rows given.
        rows: usize,
        /// Rows needed.
        needed: usize,
    },
    /// The independent variable does not strictly increase.
    #[error("{what}: not strictly increasing at row {row} ({previous} then {value})")]
    NotIncreasing {
        /// The argument (e.g. "time").
        what: &'static str,
        /// 0-based row of the offending value.
        row: usize,
        /// The value before it.
        previous: f64,
        /// The offending value.
        value: f64,
    },
    /// A NaN or infinity in the input.
    #[error("{what}: non-finite value {value} at row {row}{}", column_suffix(.column))]
    NonFinite {
        /// The argument (e.g. "time", "columns").
        what: &'static str,
        /// Column index into the argument, when it has columns.
        column: Option<usize>,
        /// 0-based row.
        row: usize,
        /// The value.
        value: f64,
    },
    /// A column's length differs from the time column's.
    #[error("column {column} has {len} rows, the time column {expected}")]
    LengthMismatch {
        /// Column index.
        column: usize,
        /// Its length.
        len: usize,
        /// The time column's length.
        expected: usize,
    },
    /// A scalar argument outside its domain.
    #[error("{argument} = {value}: {reason}")]
    InvalidArgument {
        /// The argument.
        argument: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The low-pass cutoff is not below half the sampling rate.
    #[error("low-pass cutoff {cutoff} Hz is not below the Nyquist frequency {nyquist} Hz (sampling step {dt} s)")]
    CutoffAboveNyquist {
        /// The cutoff asked for.
        cutoff: f64,
        /// Half the sampling rate.
        nyquist: f64,
        /// The sampling step.
        dt: f64,
    },
    /// A function evaluated outside the interval its data cover.
    #[error("{what}: t = {t} is outside the data's range [{min}, {max}]")]
    OutOfRange {
        /// The function.
        what: &'static str,
        /// The argument.
        t: f64,
        /// First abscissa.
        min: f64,
        /// Last abscissa.
        max: f64,
    },
    /// The requested time range holds no frame of the data.
    #[error("time range [{start}, {end}] holds no frame of data spanning [{first}, {last}]")]
    EmptyTimeRange {
        /// Start asked for.
        start: f64,
        /// End asked for.
        end: f64,
        /// First time of the data.
        first: f64,
        /// Last time of the data.
        last: f64,
    },
    /// The computation produced a non-finite number (ill-conditioned data).
    #[error("{what} produced a non-finite result")]
    NumericalFailure {
        /// The computation.
        what: &'static str,
    },
}

fn column_suffix(column: &Option<usize>) -> String {
    column.map(|c| format!(", column {c}")).unwrap_or_default()
}

/// Checks that `x` is finite and strictly increasing.
pub(crate) fn check_increasing(what: &'static str, x: &[f64]) -> Result<(), SignalError> {
    check_finite(what, None, x)?;
    for (row, w) in x.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(SignalError::NotIncreasing {
                what,
                row: row + 1,
                previous: w[0],
                value: w[1],
            });
        }
    }
    Ok(())
}

/// Checks that every value is finite.
pub(crate) fn check_finite(
    what: &'static str,
    column: Option<usize>,
    v: &[f64],
) -> Result<(), SignalError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(row) => Err(SignalError::NonFinite {
            what,
            column,
            row,
            value: v[row],
        }),
        None => Ok(()),
    }
}

/// Checks that each column is as long as `time` and finite.
pub(crate) fn check_columns<C: AsRef<[f64]>>(
    time: &[f64],
    columns: &[C],
) -> Result<(), SignalError> {
    for (column, c) in columns.iter().enumerate() {
        let c = c.as_ref();
        if c.len() != time.len() {
            return Err(SignalError::LengthMismatch {
                column,
                len: c.len(),
                expected: time.len(),
            });
        }
        check_finite("columns", Some(column), c)?;
    }
    Ok(())
}
