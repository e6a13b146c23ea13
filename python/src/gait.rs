//! The gait floor: the static crutch model, the inverse study and the forward study, returning
//! dicts of numpy arrays (which pickle as they are).

use std::collections::BTreeMap;

use gait_dyn::gait::data::NormalGait;
use gait_dyn::gait::forward::metrics::RunMetrics;
use gait_dyn::gait::forward::{
    self as fwd, CodeQuirks, ForwardRun, ForwardStudy, Perturbation, StopReason, TorqueMode,
};
use gait_dyn::gait::inverse::{
    self as inv, AbductorSeries, CrutchForceSeries, CrutchMagnitude, InverseOptions, InverseStudy,
    TorqueSeries, WorkPerStep, WorkRule,
};
use gait_dyn::gait::statics::{self, StaticPlanarModel};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{guard, Failure};
use crate::model::PyModel;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_static_crutch, m)?)?;
    m.add_function(wrap_pyfunction!(_static_full_compensation, m)?)?;
    m.add_function(wrap_pyfunction!(_slip_limit, m)?)?;
    m.add_function(wrap_pyfunction!(_forward_runs, m)?)?;
    m.add_class::<PyInverseStudy>()?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Static planar model.

fn static_model(p: [f64; 7]) -> Result<StaticPlanarModel, Failure> {
    let m = StaticPlanarModel {
        body_mass: p[0],
        gravity: p[1],
        supported_weight_fraction: p[2],
        d1: p[3],
        d2: p[4],
        d3: p[5],
        d4: p[6],
    };
    m.validate()?;
    Ok(m)
}

/// Static model over flat arrays of loads and angles: (moment N·m/kg, moment N·m, abductor
/// force N, moment reduction) per entry.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn _static_crutch<'py>(
    py: Python<'py>,
    load_fraction: Vec<f64>,
    angle: Vec<f64>,
    params: [f64; 7],
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
)> {
    guard(|| {
        let m = static_model(params)?;
        let n = load_fraction.len();
        let (mut a, mut b, mut c, mut d) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for (i, (&f, &beta)) in load_fraction.iter().zip(&angle).enumerate() {
            let load = statics::CrutchLoad::angled(f, beta);
            let e = |e: statics::StaticsError| Failure::from(e).context(&format!("entry {i}"));
            a.push(m.abductor_moment_per_kg(load).map_err(e)?);
            b.push(m.abductor_moment(load).map_err(e)?);
            c.push(m.abductor_force(load).map_err(e)?);
            d.push(m.moment_reduction(load).map_err(e)?);
        }
        Ok((
            PyArray1::from_vec(py, a),
            PyArray1::from_vec(py, b),
            PyArray1::from_vec(py, c),
            PyArray1::from_vec(py, d),
        ))
    })
}

/// The load fraction at which the abductor moment is zero, per crutch angle.
#[pyfunction]
fn _static_full_compensation(angle: Vec<f64>, params: [f64; 7]) -> PyResult<Vec<f64>> {
    guard(|| {
        let m = static_model(params)?;
        Ok(angle
            .iter()
            .map(|&b| m.full_compensation_load_fraction(b))
            .collect::<Result<Vec<_>, _>>()
            .map_err(Failure::from)?)
    })
}

/// The largest crutch angle before the tip slips, rad (`atan μ`).
#[pyfunction]
fn _slip_limit(mu: f64) -> PyResult<f64> {
    guard(|| Ok(statics::slip_limit(mu).map_err(Failure::from)?))
}

// ---------------------------------------------------------------------------------------------
// Helpers: Rust series to numpy.

fn arr1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// `[joint][instant]` to a (n_instants, n_joints) array.
fn by_instant<'py>(py: Python<'py>, cols: &[Vec<f64>]) -> Bound<'py, PyArray2<f64>> {
    let nj = cols.len();
    let n = cols.first().map_or(0, |c| c.len());
    let mut flat = vec![0.0; n * nj];
    for (j, c) in cols.iter().enumerate() {
        for (i, x) in c.iter().enumerate() {
            flat[i * nj + j] = *x;
        }
    }
    rows2(py, flat, n, nj)
}

fn rows2<'py>(py: Python<'py>, flat: Vec<f64>, n: usize, w: usize) -> Bound<'py, PyArray2<f64>> {
    let a = PyArray1::from_vec(py, flat);
    // Reshaping a fresh contiguous array of n·w entries cannot fail.
    a.reshape([n, w])
        .unwrap_or_else(|_| PyArray2::zeros(py, [n, w], false))
}

fn work_dict<'py>(py: Python<'py>, w: &WorkPerStep) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("joints", w.joints.clone())?;
    d.set_item("model_joint_j", arr1(py, &w.model_joint_j))?;
    d.set_item("model_total_j", w.model_total_j)?;
    d.set_item("model_total_j_per_kg", w.model_total_j_per_kg)?;
    d.set_item("data_joint_j_per_kg", arr1(py, &w.data_joint_j_per_kg))?;
    d.set_item("data_total_j_per_kg", w.data_total_j_per_kg)?;
    d.set_item("ratio_to_data", w.ratio_to_data)?;
    Ok(d)
}

fn torques_dict<'py>(
    py: Python<'py>,
    s: &TorqueSeries,
    rule: WorkRule,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("timing", timing_name(s.timing))?;
    d.set_item("t", arr1(py, &s.t))?;
    d.set_item("cycle", arr1(py, &s.cycle))?;
    d.set_item("joints", s.joints.clone())?;
    d.set_item("body_mass_kg", s.body_mass_kg)?;
    d.set_item("crutch_newton", arr1(py, &s.crutch_newton))?;
    d.set_item("crutch_beta", s.crutch_beta)?;
    d.set_item("velocity", by_instant(py, &s.velocity))?;
    d.set_item("torque_nm", by_instant(py, &s.torque_nm))?;
    d.set_item("torque_nm_per_kg", by_instant(py, &s.torque_nm_per_kg))?;
    d.set_item("data_nm_per_kg", by_instant(py, &s.data_nm_per_kg))?;
    d.set_item("work", work_dict(py, &inv::work_per_step(s, rule))?)?;
    Ok(d)
}

fn crutch_dict<'py>(
    py: Python<'py>,
    c: &CrutchForceSeries,
    rule: WorkRule,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("beta", c.beta)?;
    d.set_item("t", arr1(py, &c.t))?;
    d.set_item("cf_newton", arr1(py, &c.cf_newton))?;
    d.set_item("cf_percent_bw", arr1(py, &c.cf_percent_bw))?;
    d.set_item("d_tau_add_d_cf", arr1(py, &c.d_tau_add_d_cf))?;
    d.set_item("mean_percent_bw", c.mean_percent_bw)?;
    d.set_item("mean_push_only_percent_bw", c.mean_push_only_percent_bw)?;
    d.set_item("peak_percent_bw", c.peak_percent_bw)?;
    d.set_item("pull_instants", arr1(py, &c.pull_instants))?;
    d.set_item("torques", torques_dict(py, &c.torques, rule)?)?;
    Ok(d)
}

fn abductor_dict<'py>(
    py: Python<'py>,
    a: &AbductorSeries,
    rule: WorkRule,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("beta", a.beta)?;
    d.set_item("crutch_newton", a.crutch_newton)?;
    d.set_item("crutch_percent_bw", a.crutch_percent_bw)?;
    d.set_item("t", arr1(py, &a.t))?;
    d.set_item(
        "stance_abductor_nm_per_kg",
        arr1(py, &a.stance_abductor_nm_per_kg),
    )?;
    d.set_item(
        "swing_abductor_nm_per_kg",
        arr1(py, &a.swing_abductor_nm_per_kg),
    )?;
    d.set_item("mean_nm_per_kg", a.mean_nm_per_kg)?;
    d.set_item("peak_nm_per_kg", a.peak_nm_per_kg)?;
    d.set_item("swing_mean_nm_per_kg", a.swing_mean_nm_per_kg)?;
    d.set_item("torques", torques_dict(py, &a.torques, rule)?)?;
    Ok(d)
}

// ---------------------------------------------------------------------------------------------
// Inverse study.

fn timing_name(t: gait_dyn::gait::data::Timing) -> &'static str {
    match t {
        gait_dyn::gait::data::Timing::DataEvents => "data",
        gait_dyn::gait::data::Timing::Thesis => "thesis",
    }
}

fn work_rule_name(r: WorkRule) -> &'static str {
    match r {
        WorkRule::Trapezoid => "trapezoid",
        WorkRule::ThesisRectangles => "thesis_rectangles",
    }
}

/// The thesis's 10-DOF inverse dynamics on the gait skeleton, driven by the embedded
/// normal-gait stride (OpenSim's example subject), over single support.
///
/// InverseStudy(model=None, timing="data", samples=41, harmonics=5, work_rule="trapezoid")
///
/// - model: a Model with the skeleton's 12 joint names and a `shoulder` frame (default: the
///   built-in thesis skeleton).
/// - timing: "data" (the subject's events, 1.2317 s cycle) or "thesis" (1 s cycle, 0.4 s single
///   support).
/// - samples: instants over single support, both ends included (>= 2).
/// - harmonics: Fourier harmonics of the input fits (>= 1).
/// - work_rule: "trapezoid" or "thesis_rectangles" (the thesis code's sum).
///
/// Series are arrays over instants; per-joint series are (n_instants, n_joints) with the
/// joints in `joints` (the model's coordinate order).
#[pyclass(name = "InverseStudy", module = "gait_dyn.gait", frozen)]
pub struct PyInverseStudy {
    study: InverseStudy,
    model: Py<PyModel>,
}

#[pymethods]
impl PyInverseStudy {
    #[new]
    #[pyo3(signature = (model=None, timing="data", samples=41, harmonics=5, work_rule="trapezoid"))]
    fn new(
        py: Python<'_>,
        model: Option<Py<PyModel>>,
        timing: &str,
        samples: usize,
        harmonics: usize,
        work_rule: &str,
    ) -> PyResult<Self> {
        guard(|| {
            let timing = match timing {
                "data" => gait_dyn::gait::data::Timing::DataEvents,
                "thesis" => gait_dyn::gait::data::Timing::Thesis,
                o => {
                    return Err(Failure::input(format!(
                        "timing must be \"data\" or \"thesis\", not {o:?}"
                    ))
                    .into())
                }
            };
            let work_rule = match work_rule {
                "trapezoid" => WorkRule::Trapezoid,
                "thesis_rectangles" => WorkRule::ThesisRectangles,
                o => {
                    return Err(Failure::input(format!(
                        "work_rule must be \"trapezoid\" or \"thesis_rectangles\", not {o:?}"
                    ))
                    .into())
                }
            };
            let model = match model {
                Some(m) => m,
                None => Py::new(
                    py,
                    PyModel::from_recipe(crate::model::Recipe {
                        source: crate::model::Source::Urdf(crate::model::thesis_urdf_text()),
                        edits: vec![],
                    })?,
                )?,
            };
            let options = InverseOptions {
                timing,
                samples,
                harmonics,
                work_rule,
            };
            let m = model.get().model.clone();
            let gait = NormalGait::embedded()
                .map_err(|e| Failure::from(gait_dyn::gait::GaitError::from(e)))?;
            let study = InverseStudy::new(m, gait, options).map_err(Failure::from)?;
            Ok(PyInverseStudy { study, model })
        })
    }

    /// The model the study runs on.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<PyModel> {
        self.model.clone_ref(py)
    }
    /// Body mass, kg.
    #[getter]
    fn body_mass(&self) -> f64 {
        self.study.body_mass()
    }
    /// Body weight m·g, N.
    #[getter]
    fn body_weight(&self) -> f64 {
        self.study.body_weight()
    }
    /// Duration of single support, s.
    #[getter]
    fn single_support_s(&self) -> f64 {
        self.study.single_support_s()
    }
    /// The instants of the series, model time from the start of single support, s.
    fn sample_times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.study.sample_times())
    }
    /// Joint positions (rad), rates (rad/s) and accelerations (rad/s²) of normal gait at time
    /// `t` (s): dict with q, v, a of shape (nv,) and stance_shank_twist (rad).
    fn kinematics_at<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let s = self.study.kinematics_at(t).map_err(Failure::from)?;
            let d = PyDict::new(py);
            d.set_item("q", arr1(py, &s.q))?;
            d.set_item("v", arr1(py, &s.v))?;
            d.set_item("a", arr1(py, &s.a))?;
            d.set_item("stance_shank_twist", s.stance_shank_twist)?;
            Ok(d)
        })
    }
    /// Normal-gait joint torques without a crutch (fig. 4.17), beside the data's moments:
    /// dict with t (n,), torque_nm (n, nv), torque_nm_per_kg, data_nm_per_kg, velocity,
    /// work (work per step, J), ...
    fn normal_gait_torques<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let s = py
                .detach(|| self.study.normal_gait_torques())
                .map_err(Failure::from)?;
            torques_dict(py, &s, self.study.options().work_rule)
        })
    }
    /// The crutch force needed with the stance hip abductor paralysed (fig. 4.18), crutch at
    /// angle `beta` rad from vertical: dict with t (n,), cf_newton (n,), cf_percent_bw (n,),
    /// mean_percent_bw, peak_percent_bw, pull_instants, torques (dict as normal_gait_torques).
    #[pyo3(signature = (beta=0.0))]
    fn crutch_force_needed<'py>(&self, py: Python<'py>, beta: f64) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let c = py
                .detach(|| self.study.crutch_force_needed(beta))
                .map_err(Failure::from)?;
            crutch_dict(py, &c, self.study.options().work_rule)
        })
    }
    /// The stance abductor moment with a constant crutch load (fig. 4.20 dots) at angle `beta`
    /// rad. Give exactly one of `fraction_bw` (of body weight m·g), `newtons`, or
    /// `coefficient` (the thesis code's c·m newtons). Returns a dict with t,
    /// stance_abductor_nm_per_kg (n,), swing_abductor_nm_per_kg, mean_nm_per_kg, torques, ...
    #[pyo3(signature = (fraction_bw=None, *, newtons=None, coefficient=None, beta=0.0))]
    fn abductor_moment_with_crutch<'py>(
        &self,
        py: Python<'py>,
        fraction_bw: Option<f64>,
        newtons: Option<f64>,
        coefficient: Option<f64>,
        beta: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let load = match (fraction_bw, newtons, coefficient) {
                (Some(f), None, None) => CrutchMagnitude::FractionOfWeight(f),
                (None, Some(n), None) => CrutchMagnitude::Newtons(n),
                (None, None, Some(c)) => CrutchMagnitude::CoefficientTimesMass(c),
                _ => {
                    return Err(Failure::input(
                        "give exactly one of fraction_bw, newtons, coefficient",
                    )
                    .into())
                }
            };
            let a = py
                .detach(|| self.study.abductor_moment_with_crutch(load, beta))
                .map_err(Failure::from)?;
            abductor_dict(py, &a, self.study.options().work_rule)
        })
    }
    /// Joint torques (N·m, shape (nv,)) at time `t` s with a crutch force `cf` N at `beta` rad.
    #[pyo3(signature = (t, cf=0.0, beta=0.0))]
    fn torques_at<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        cf: f64,
        beta: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let tau = self.study.torques_at(t, cf, beta).map_err(Failure::from)?;
            Ok(arr1(py, tau.as_slice()))
        })
    }
    /// The standard results of this timing (what the thesis's figures need): dict with
    /// normal, crutch_needed (list), abductor (list), work (list), work_cases (list of str).
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let r = py.detach(|| self.study.report()).map_err(Failure::from)?;
            let rule = self.study.options().work_rule;
            let d = PyDict::new(py);
            d.set_item("normal", torques_dict(py, &r.normal, rule)?)?;
            let l = PyList::empty(py);
            for c in &r.crutch_needed {
                l.append(crutch_dict(py, c, rule)?)?;
            }
            d.set_item("crutch_needed", l)?;
            let l = PyList::empty(py);
            for a in &r.abductor {
                l.append(abductor_dict(py, a, rule)?)?;
            }
            d.set_item("abductor", l)?;
            let l = PyList::empty(py);
            for w in &r.work {
                l.append(work_dict(py, w)?)?;
            }
            d.set_item("work", l)?;
            d.set_item("work_cases", r.work_cases.clone())?;
            Ok(d)
        })
    }
    fn __repr__(&self) -> String {
        let o = self.study.options();
        format!(
            "gait_dyn.gait.InverseStudy(timing={:?}, samples={}, harmonics={}, work_rule={:?})",
            timing_name(o.timing),
            o.samples,
            o.harmonics,
            work_rule_name(o.work_rule)
        )
    }
    /// Pickle support: the model (itself pickled by recipe) and the options.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let cls = py.import("gait_dyn._native")?.getattr("InverseStudy")?;
        let o = self.study.options();
        let args = (
            self.model.clone_ref(py),
            timing_name(o.timing),
            o.samples,
            o.harmonics,
            work_rule_name(o.work_rule),
        )
            .into_pyobject(py)?
            .into_any();
        Ok((cls, args))
    }
}

// ---------------------------------------------------------------------------------------------
// Forward study.

fn get_f64(k: &str, v: &Bound<'_, PyAny>) -> Result<f64, Failure> {
    v.extract::<f64>()
        .map_err(|_| Failure::input(format!("forward case `{k}` must be a number")))
}

fn get_str(k: &str, v: &Bound<'_, PyAny>) -> Result<String, Failure> {
    v.extract::<String>()
        .map_err(|_| Failure::input(format!("forward case `{k}` must be a string")))
}

/// A forward study from a case dict (keys documented in `gait_dyn.gait.forward_run`).
fn study_of(case: &Bound<'_, PyDict>) -> Result<ForwardStudy, Failure> {
    let mut s = ForwardStudy::default();
    let mut p = Perturbation::none();
    let (mut crutch_load, mut crutch_angle) = (None, 0.0);
    for (k, v) in case.iter() {
        let key: String = k
            .extract()
            .map_err(|_| Failure::input("forward case keys must be strings"))?;
        match key.as_str() {
            "label" => s.label = get_str(&key, &v)?,
            "abductor_strength" => p = p.with_hip_abductor_strength(get_f64(&key, &v)?),
            "strength" => {
                let d = v.cast::<PyDict>().map_err(|_| {
                    Failure::input("forward case `strength` must be a dict {joint: factor}")
                })?;
                for (j, f) in d.iter() {
                    let j: String = j
                        .extract()
                        .map_err(|_| Failure::input("strength keys must be joint names"))?;
                    p = p.with_strength(&j, get_f64(&j, &f)?);
                }
            }
            "torso_tilt" => p = p.with_torso_tilt(get_f64(&key, &v)?),
            "initial_obliquity" => p = p.with_initial_obliquity(get_f64(&key, &v)?),
            "crutch_load" => {
                if !v.is_none() {
                    crutch_load = Some(get_f64(&key, &v)?)
                }
            }
            "crutch_angle" => crutch_angle = get_f64(&key, &v)?,
            "torque_mode" => {
                s.torque_mode = match get_str(&key, &v)?.as_str() {
                    "normal_gait_moments" => TorqueMode::NormalGaitMoments,
                    "inverse_dynamics" => TorqueMode::InverseDynamicsBaseline,
                    o => {
                        return Err(Failure::input(format!(
                        "torque_mode must be \"normal_gait_moments\" or \"inverse_dynamics\", not {o:?}"
                    )))
                    }
                }
            }
            "timing" => {
                s.timing = match get_str(&key, &v)?.as_str() {
                    "subject" => fwd::Timing::DataEvents,
                    "thesis" => fwd::Timing::Thesis,
                    o => {
                        return Err(Failure::input(format!(
                            "timing must be \"subject\" or \"thesis\", not {o:?}"
                        )))
                    }
                }
            }
            "quirks" => {
                s.quirks = match get_str(&key, &v)?.as_str() {
                    "corrected" => CodeQuirks::corrected(),
                    "thesis_code" => CodeQuirks::thesis_code(),
                    o => {
                        return Err(Failure::input(format!(
                            "quirks must be \"corrected\" or \"thesis_code\", not {o:?}"
                        )))
                    }
                }
            }
            "rtol" => s.tolerances.rtol = get_f64(&key, &v)?,
            "atol" => s.tolerances.atol = get_f64(&key, &v)?,
            "max_step" => s.tolerances.max_step = get_f64(&key, &v)?,
            "stop_at_toe_strike" => {
                s.stop.toe_strike = v
                    .extract()
                    .map_err(|_| Failure::input("stop_at_toe_strike must be a bool"))?
            }
            "pelvis_min_height" => {
                s.stop.pelvis_min_height_m = if v.is_none() {
                    None
                } else {
                    Some(get_f64(&key, &v)?)
                }
            }
            "early_window" => s.early_window_s = get_f64(&key, &v)?,
            "sample_dt" => s.sample_dt = get_f64(&key, &v)?,
            "horizon" => {
                s.horizon_s = if v.is_none() {
                    None
                } else {
                    Some(get_f64(&key, &v)?)
                }
            }
            other => {
                return Err(Failure::input(format!(
                    "unknown forward case key `{other}` (known: label, abductor_strength, strength, torso_tilt, initial_obliquity, crutch_load, crutch_angle, torque_mode, timing, quirks, rtol, atol, max_step, stop_at_toe_strike, pelvis_min_height, early_window, sample_dt, horizon)"
                )))
            }
        }
    }
    if let Some(f) = crutch_load {
        p = p.with_crutch(f, crutch_angle);
    } else if crutch_angle != 0.0 {
        return Err(Failure::input(
            "crutch_angle is set but crutch_load is not: give crutch_load (fraction of body weight)",
        ));
    }
    s.perturbation = p;
    Ok(s)
}

fn metrics_dict<'py>(py: Python<'py>, m: &RunMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t_end", m.t_end)?;
    d.set_item("obliquity_min_max_rad", m.obliquity_min_max_rad)?;
    d.set_item("obliquity_range_rad", m.obliquity_range_rad)?;
    d.set_item("rotation_min_max_rad", m.rotation_min_max_rad)?;
    d.set_item("rotation_range_rad", m.rotation_range_rad)?;
    d.set_item("step_length_m", m.step_length_m)?;
    d.set_item("work_j", m.work_j)?;
    d.set_item("work_by_joint_j", arr1(py, &m.work_by_joint_j))?;
    d.set_item("energy_cost_j_per_kg_m", m.energy_cost_j_per_kg_m)?;
    d.set_item("pelvis_advance_m", m.pelvis_advance_m)?;
    d.set_item(
        "energy_cost_per_advance_j_per_kg_m",
        m.energy_cost_per_advance_j_per_kg_m,
    )?;
    d.set_item("min_toe_height_m", m.min_toe_height_m)?;
    d.set_item(
        "min_swing_ground_clearance_m",
        m.min_swing_ground_clearance_m,
    )?;
    d.set_item("min_leg_distance_m", m.min_leg_distance_m)?;
    d.set_item("min_leg_axis_distance_m", m.min_leg_axis_distance_m)?;
    d.set_item("min_pelvis_height_m", m.min_pelvis_height_m)?;
    d.set_item("pelvis_height_end_m", m.pelvis_height_end_m)?;
    d.set_item("min_stance_knee_flexion_rad", m.min_stance_knee_flexion_rad)?;
    d.set_item("max_reference_deviation_rad", m.max_reference_deviation_rad)?;
    Ok(d)
}

fn run_dict<'py>(py: Python<'py>, r: &ForwardRun) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = r.samples.len();
    let nv = r.joint_names.len();
    d.set_item("label", r.label.clone())?;
    let (stop, msg) = match &r.stop {
        StopReason::EndOfSingleSupport => ("end_of_single_support", None),
        StopReason::ToeStrike => ("toe_strike", None),
        StopReason::PelvisBelow { .. } => ("pelvis_below", None),
        StopReason::Diverged { message } => ("diverged", Some(message.clone())),
    };
    d.set_item("stop", stop)?;
    d.set_item("stop_message", msg)?;
    d.set_item("t_end", r.t_end)?;
    d.set_item("toe_strike_t", r.toe_strike_t)?;
    d.set_item("single_support_s", r.single_support_s)?;
    d.set_item("joint_names", r.joint_names.clone())?;
    d.set_item(
        "coordinate_names",
        gait_dyn::gait::coordinates::COORDINATE_NAMES.to_vec(),
    )?;
    d.set_item("body_mass_kg", r.body_mass_kg)?;
    d.set_item("crutch_force_n", r.crutch_force_n.map(|f| f.to_vec()))?;
    let col = |f: &dyn Fn(&fwd::Sample) -> f64| -> Vec<f64> { r.samples.iter().map(f).collect() };
    let mat = |w: usize, f: &dyn Fn(&fwd::Sample) -> &[f64]| -> Vec<f64> {
        let mut v = Vec::with_capacity(n * w);
        for s in &r.samples {
            v.extend_from_slice(f(s));
        }
        v
    };
    d.set_item("t", PyArray1::from_vec(py, col(&|s| s.t)))?;
    d.set_item("z", rows2(py, mat(6, &|s| &s.z), n, 6))?;
    d.set_item("zd", rows2(py, mat(6, &|s| &s.zd), n, 6))?;
    d.set_item("z_ref", rows2(py, mat(6, &|s| &s.z_ref), n, 6))?;
    d.set_item("q", rows2(py, mat(nv, &|s| &s.q), n, nv))?;
    d.set_item("qd", rows2(py, mat(nv, &|s| &s.qd), n, nv))?;
    d.set_item("tau", rows2(py, mat(nv, &|s| &s.tau), n, nv))?;
    d.set_item("tau_base", rows2(py, mat(nv, &|s| &s.tau_base), n, nv))?;
    d.set_item("pelvis", rows2(py, mat(3, &|s| &s.pelvis), n, 3))?;
    d.set_item("toe", rows2(py, mat(3, &|s| &s.toe), n, 3))?;
    d.set_item(
        "pelvis_height",
        PyArray1::from_vec(py, col(&|s| s.pelvis_height)),
    )?;
    d.set_item("toe_height", PyArray1::from_vec(py, col(&|s| s.toe_height)))?;
    d.set_item(
        "swing_ground_clearance",
        PyArray1::from_vec(py, col(&|s| s.swing_ground_clearance)),
    )?;
    d.set_item(
        "leg_distance",
        PyArray1::from_vec(py, col(&|s| s.leg_distance)),
    )?;
    d.set_item(
        "leg_axis_distance",
        PyArray1::from_vec(py, col(&|s| s.leg_axis_distance)),
    )?;
    d.set_item(
        "stance_knee_flexion",
        PyArray1::from_vec(py, col(&|s| s.stance_knee_flexion)),
    )?;
    d.set_item("metrics", metrics_dict(py, &r.metrics)?)?;
    d.set_item("early", metrics_dict(py, &r.early)?)?;
    d.set_item("early_window_s", r.early_window_s)?;
    let i = PyDict::new(py);
    i.set_item("rhs_evals", r.integrator.rhs_evals)?;
    i.set_item("accepted", r.integrator.accepted)?;
    i.set_item("rejected", r.integrator.rejected)?;
    i.set_item("rtol", r.integrator.tolerances.rtol)?;
    i.set_item("atol", r.integrator.tolerances.atol)?;
    i.set_item("max_step", r.integrator.tolerances.max_step)?;
    d.set_item("integrator", i)?;
    let strength: BTreeMap<String, f64> = r.perturbation.strength.clone();
    d.set_item("strength", strength)?;
    d.set_item("torso_tilt", r.perturbation.torso_tilt_rad)?;
    d.set_item("initial_obliquity", r.perturbation.initial_obliquity_rad)?;
    d.set_item(
        "crutch",
        r.perturbation.crutch.map(|c| (c.load_fraction, c.angle)),
    )?;
    Ok(d)
}

/// Runs forward cases (dicts) in parallel, the GIL released; one result dict per case.
#[pyfunction]
fn _forward_runs<'py>(
    py: Python<'py>,
    cases: Vec<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyList>> {
    guard(|| {
        let studies = cases
            .iter()
            .enumerate()
            .map(|(i, c)| study_of(c).map_err(|e| e.context(&format!("case {i}"))))
            .collect::<Result<Vec<_>, _>>()?;
        let runs = py.detach(|| fwd::run_all(&studies, &|_, _| {}));
        let out = PyList::empty(py);
        for (i, r) in runs.into_iter().enumerate() {
            let r = r.map_err(|e| Failure::from(e).context(&format!("case {i}")))?;
            out.append(run_dict(py, &r)?)?;
        }
        Ok(out)
    })
}
