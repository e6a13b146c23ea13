//! Motion files (.mot/.sto/.csv) to and from (names, times, values) numpy triples.

use gait_dyn::io::{self, MotionTable, ReadOptions};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::array::as_array;
use crate::errors::{guard, Failure};

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_motion, m)?)?;
    m.add_function(wrap_pyfunction!(write_motion, m)?)?;
    Ok(())
}

/// Reads a motion file: OpenSim storage (`.mot`, `.sto`; degrees converted to radians when the
/// header says `inDegrees=yes`) or CSV (anything else).
///
/// Returns `(names, times, values)`: the column names (list of str, unit suffixes removed),
/// times (N,) in s, values (N, len(names)) with angles in rad. `time_column` names the time
/// column (default `time`, or the first column of a CSV). Raises FileError, FormatError.
#[pyfunction]
#[pyo3(signature = (path, time_column=None))]
#[allow(clippy::type_complexity)]
fn read_motion<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    time_column: Option<String>,
) -> PyResult<(
    Vec<String>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
)> {
    guard(|| {
        let t = io::read_motion(&path, &ReadOptions { time_column }).map_err(Failure::from)?;
        let n = t.time.len();
        let w = t.names.len();
        let mut flat = vec![0.0; n * w];
        for (j, c) in t.columns.iter().enumerate() {
            for (i, x) in c.iter().enumerate() {
                flat[i * w + j] = *x;
            }
        }
        let values = PyArray1::from_vec(py, flat).reshape([n, w])?;
        Ok((t.names, PyArray1::from_vec(py, t.time), values))
    })
}

/// Writes a motion file: `.mot`/`.sto` as OpenSim storage (tab-separated, `inDegrees` as
/// asked: angles given in rad are written in degrees when `in_degrees=True`, translations
/// `*_tx/_ty/_tz` never), anything else as CSV (`time [s]`, columns `[rad]`).
///
/// `names`: list of N_col str; `times`: (N,) s, strictly increasing; `values`: (N, N_col).
/// Raises InputError (shapes, names), FileError.
#[pyfunction]
#[pyo3(signature = (path, names, times, values, in_degrees=false))]
fn write_motion(
    path: std::path::PathBuf,
    names: Vec<String>,
    times: &Bound<'_, PyAny>,
    values: &Bound<'_, PyAny>,
    in_degrees: bool,
) -> PyResult<()> {
    guard(|| {
        let t = as_array(times, "times")?;
        let v = as_array(values, "values")?;
        if t.ndim() != 1 {
            return Err(Failure::input(format!("times must be 1-D, got {}-D", t.ndim())).into());
        }
        let n = t.len();
        let w = names.len();
        let shape = v.shape();
        let ok = (shape.len() == 2 && shape[0] == n && shape[1] == w)
            || (w == 1 && shape.len() == 1 && shape[0] == n);
        if !ok {
            return Err(Failure::input(format!(
                "values has shape {shape:?}, expected ({n}, {w}) (len(times), len(names))"
            ))
            .into());
        }
        let time = t
            .as_slice()
            .map_err(|e| Failure::input(e.to_string()))?
            .to_vec();
        for (i, w2) in time.windows(2).enumerate() {
            // NaN fails this comparison too.
            if w2[1].partial_cmp(&w2[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(Failure::input(format!(
                    "times must be strictly increasing: times[{}] = {} after {}",
                    i + 1,
                    w2[1],
                    w2[0]
                ))
                .into());
            }
        }
        let flat = v.as_slice().map_err(|e| Failure::input(e.to_string()))?;
        let columns = (0..w)
            .map(|j| (0..n).map(|i| flat[i * w + j]).collect())
            .collect();
        let table = MotionTable {
            names,
            time,
            columns,
        };
        io::write_motion(&path, &table, in_degrees).map_err(Failure::from)?;
        Ok(())
    })
}
