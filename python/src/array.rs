//! numpy inputs: float64 C-contiguous arrays are read in place; anything else array-like is
//! converted once (`numpy.ascontiguousarray(x, dtype=float64)`).

use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use crate::errors::Failure;

static ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// `obj` as a C-contiguous float64 array, without a copy when it already is one.
pub fn as_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> Result<PyReadonlyArrayDyn<'py, f64>, Failure> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        if a.is_c_contiguous() {
            if let Ok(r) = a.try_readonly() {
                return Ok(r);
            }
        }
    }
    let py = obj.py();
    let conv = ASCONTIGUOUS
        .get_or_try_init(py, || -> PyResult<Py<PyAny>> {
            Ok(py.import("numpy")?.getattr("ascontiguousarray")?.unbind())
        })
        .map_err(|e| Failure::input(format!("{what}: numpy is not importable: {e}")))?;
    let converted = conv
        .bind(py)
        .call1((obj, "float64"))
        .map_err(|e| Failure::input(format!("{what} must be an array of numbers: {e}")))?;
    let arr = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| Failure::input(format!("{what} must be an array of numbers: {e}")))?;
    arr.try_readonly()
        .map_err(|e| Failure::input(format!("{what}: {e}")))
}

/// `obj` flattened into a vector (small arguments: points, inertias, gravity).
pub fn read_f64(obj: &Bound<'_, PyAny>, what: &str) -> Result<Vec<f64>, Failure> {
    let a = as_array(obj, what)?;
    Ok(a.as_slice()
        .map_err(|e| Failure::input(format!("{what}: {e}")))?
        .to_vec())
}

/// A vector of exactly `N` finite entries.
pub fn fixed<const N: usize>(v: &[f64], what: &str) -> Result<[f64; N], Failure> {
    if v.len() != N {
        return Err(Failure::input(format!(
            "{what} has {} entries, expected {N}",
            v.len()
        )));
    }
    let mut out = [0.0; N];
    for (i, (o, x)) in out.iter_mut().zip(v).enumerate() {
        if !x.is_finite() {
            return Err(Failure::input(format!("{what}[{i}] is not finite ({x})")));
        }
        *o = *x;
    }
    Ok(out)
}

/// One state argument of a dynamics call: `(width,)` for one state, `(N, width)` for N.
pub struct Arg<'py> {
    pub arr: PyReadonlyArrayDyn<'py, f64>,
    /// `Some(N)` for a 2-D argument.
    pub rows: Option<usize>,
}

impl<'py> Arg<'py> {
    pub fn new(obj: &Bound<'py, PyAny>, what: &str, width: usize) -> Result<Self, Failure> {
        let arr = as_array(obj, what)?;
        let shape = arr.shape();
        let rows = match shape.len() {
            1 => {
                if shape[0] != width {
                    return Err(Failure::input(format!(
                        "{what} has length {}, expected {width}",
                        shape[0]
                    )));
                }
                None
            }
            2 => {
                if shape[1] != width {
                    return Err(Failure::input(format!(
                        "{what} has shape ({}, {}), expected (N, {width})",
                        shape[0], shape[1]
                    )));
                }
                Some(shape[0])
            }
            d => {
                return Err(Failure::input(format!(
                    "{what} must be 1-D (one state, length {width}) or 2-D (N states, shape (N, {width})), got {d}-D"
                )))
            }
        };
        Ok(Arg { arr, rows })
    }
    pub fn slice(&self) -> &[f64] {
        // C-contiguous by construction.
        self.arr.as_slice().unwrap_or(&[])
    }
}

/// The common number of rows of 2-D arguments (`None`: all are single states).
pub fn common_rows(args: &[(&str, Option<usize>)]) -> Result<Option<usize>, Failure> {
    let mut n: Option<(usize, &str)> = None;
    for &(what, rows) in args {
        if let Some(r) = rows {
            match n {
                None => n = Some((r, what)),
                Some((m, first)) if m != r => {
                    return Err(Failure::input(format!(
                        "{what} has {r} rows but {first} has {m}: 2-D arguments must have the same number of rows (1-D ones apply to every row)"
                    )))
                }
                _ => {}
            }
        }
    }
    Ok(n.map(|(r, _)| r))
}
