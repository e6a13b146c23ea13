//! Running studies: one, many in parallel, and baseline comparisons.

use crate::gait::data::Timing;
use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DVector, Point3, Vector3};
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::case::*;
use super::config::*;
use super::map::*;
use super::metrics::run_metrics;
use super::metrics::MetricJoints;
use super::record::*;
use super::reference::*;
use crate::algorithms::forward_kinematics;
use crate::gait::coordinates::SwingLegReading;
use crate::gait::data::NormalGait;
use crate::gait::skeleton::SkeletonParameters;
use crate::integrate::{self, Direction, Event, IntegrateError, Status};
use crate::model::STANDARD_GRAVITY;

impl ForwardStudy {
    /// The default study (thesis parameters, measured moments, subject timing) with a label and
    /// a perturbation.
    pub fn new(label: impl Into<String>, perturbation: Perturbation) -> Self {
        Self {
            label: label.into(),
            perturbation,
            ..Self::default()
        }
    }

    /// This study in another torque mode.
    pub fn with_mode(mut self, mode: TorqueMode) -> Self {
        self.torque_mode = mode;
        self
    }

    /// Runs the study (loads the embedded stride and fits the reference).
    ///
    /// # Errors
    ///
    /// [`ForwardError`] for an invalid study (each field checked and named), a stride that
    /// cannot be loaded, or an integration that fails (singular dynamics, non-finite state); a run
    /// that diverges late still returns its samples with [`StopReason`].
    pub fn run(&self) -> Result<ForwardRun, ForwardError> {
        let gait = NormalGait::embedded()?;
        let reference = NormalGaitReference::with_reading(&gait, self.timing, self.reading)?;
        self.run_with(&reference)
    }

    fn validate(&self) -> Result<(), ForwardError> {
        let p = &self.perturbation;
        let tol = &self.tolerances;
        check(
            "torso_tilt_rad",
            p.torso_tilt_rad,
            p.torso_tilt_rad.is_finite() && p.torso_tilt_rad.abs() < 1.5,
            "must be finite and below 1.5 rad in magnitude",
        )?;
        check(
            "initial_obliquity_rad",
            p.initial_obliquity_rad,
            p.initial_obliquity_rad.is_finite() && p.initial_obliquity_rad.abs() < 1.5,
            "must be finite and below 1.5 rad in magnitude",
        )?;
        if let Some(c) = p.crutch {
            check(
                "crutch.load_fraction",
                c.load_fraction,
                c.load_fraction.is_finite() && (0.0..=2.0).contains(&c.load_fraction),
                "must be in [0, 2]",
            )?;
            check(
                "crutch.angle",
                c.angle,
                c.angle.is_finite() && c.angle.abs() < 1.5,
                "must be finite and below 1.5 rad in magnitude",
            )?;
        }
        for (k, &s) in &p.strength {
            check(
                &format!("strength[{k}]"),
                s,
                s.is_finite(),
                "must be finite",
            )?;
        }
        check(
            "tolerances.rtol",
            tol.rtol,
            tol.rtol > 0.0 && tol.rtol.is_finite(),
            "must be positive",
        )?;
        check(
            "tolerances.atol",
            tol.atol,
            tol.atol > 0.0 && tol.atol.is_finite(),
            "must be positive",
        )?;
        check(
            "tolerances.max_step",
            tol.max_step,
            tol.max_step > 0.0,
            "must be positive",
        )?;
        check(
            "sample_dt",
            self.sample_dt,
            self.sample_dt > 0.0 && self.sample_dt.is_finite(),
            "must be positive",
        )?;
        check(
            "early_window_s",
            self.early_window_s,
            self.early_window_s > 0.0 && self.early_window_s.is_finite(),
            "must be positive",
        )?;
        if let Some(h) = self.horizon_s {
            check("horizon_s", h, h > 0.0 && h.is_finite(), "must be positive")?;
        }
        check(
            "capsules.thigh",
            self.capsules.thigh,
            self.capsules.thigh >= 0.0 && self.capsules.thigh.is_finite(),
            "must be ≥ 0",
        )?;
        check(
            "capsules.shank",
            self.capsules.shank,
            self.capsules.shank >= 0.0 && self.capsules.shank.is_finite(),
            "must be ≥ 0",
        )?;
        Ok(())
    }

    /// Runs the study on a prepared reference (its timing must be the study's; a sweep shares
    /// one reference between runs).
    ///
    /// # Errors
    ///
    /// As [`ForwardStudy::run`], and when the reference's timing is not the study's.
    pub fn run_with(&self, reference: &NormalGaitReference) -> Result<ForwardRun, ForwardError> {
        self.validate()?;
        if reference.reading() != self.reading {
            return Err(ForwardError::InvalidParameter {
                name: "reading".into(),
                value: f64::NAN,
                reason: format!(
                    "the reference was fitted with {:?}, the study asks {:?}",
                    reference.reading(),
                    self.reading
                ),
            });
        }
        if reference.timing() != self.timing {
            return Err(ForwardError::InvalidParameter {
                name: "timing".into(),
                value: f64::NAN,
                reason: format!(
                    "the reference was fitted for {:?}, the study asks {:?}",
                    reference.timing(),
                    self.timing
                ),
            });
        }
        let map = ThesisMap::new(&self.params, self.swing_leg)?;
        let model = map.model();
        let nv = model.nv();
        let mass = self.params.total_mass();
        let mut strength = DVector::from_element(nv, 1.0);
        for (name, &s) in &self.perturbation.strength {
            let j = model
                .joint_index(name)
                .map_err(|_| ForwardError::UnknownJoint {
                    name: name.clone(),
                    known: model.joint_names().join(", "),
                })?;
            strength[j] = s;
        }
        let crutch = self.perturbation.crutch.map(|c| {
            let magnitude = if self.quirks.crutch_force_mass_not_weight {
                10.0 * c.load_fraction * mass
            } else {
                c.load_fraction * mass * STANDARD_GRAVITY
            };
            magnitude * Vector3::new(0.0, -c.angle.sin(), c.angle.cos())
        });
        let coords = map.coordinates(self.perturbation.torso_tilt_rad)?;
        let case = Case {
            map: &map,
            base_ld: RefCell::new(map.coords.data()),
            ld: RefCell::new(coords.data()),
            coords,
            reference,
            mode: self.torque_mode,
            strength,
            crutch,
            mass,
            flip_swing_knee: self.quirks.same_sign_knees,
        };
        let t_end = match self.horizon_s {
            Some(h) => h.min(reference.single_support_s()),
            None => reference.single_support_s(),
        };
        let (z0, zd0, _) = reference.state(0.0);
        let mut y0 = [0.0; 12];
        y0[..6].copy_from_slice(&z0);
        y0[6..].copy_from_slice(&zd0);
        y0[3] += self.perturbation.initial_obliquity_rad;

        let n_out = (t_end / self.sample_dt).floor() as usize;
        let opts = integrate::Options {
            rtol: self.tolerances.rtol,
            atol: self.tolerances.atol,
            max_step: self.tolerances.max_step,
            output_times: (0..=n_out)
                .map(|k| k as f64 * self.sample_dt)
                .filter(|&t| t <= t_end)
                .collect(),
            ..integrate::Options::default()
        };
        // Event functions need kinematics: their own Data (they take `&self`).
        let ev_data = std::cell::RefCell::new(model.data());
        let toe_height = |_t: f64, y: &[f64]| -> f64 {
            let Ok(q) = case.q(&y[..6]) else {
                return f64::NAN;
            };
            let mut d = ev_data.borrow_mut();
            match forward_kinematics(model, &mut d, &q) {
                Ok(()) => d.frame_position(map.toe).map_or(f64::NAN, |p| p.z),
                Err(_) => f64::NAN,
            }
        };
        let pelvis_h = |_t: f64, y: &[f64]| -> f64 {
            let Ok(q) = case.q(&y[..6]) else {
                return f64::NAN;
            };
            let mut d = ev_data.borrow_mut();
            match forward_kinematics(model, &mut d, &q) {
                Ok(()) => d
                    .frame_placement(map.f_pelvis)
                    .map_or(f64::NAN, |x| (x * Point3::from(map.pelvis_com)).z),
                Err(_) => f64::NAN,
            }
        };
        let h_min = self.stop.pelvis_min_height_m;
        let mut events = vec![Event::new("toe strike", toe_height)
            .direction(Direction::Falling)
            .terminal(self.stop.toe_strike)];
        if let Some(h) = h_min {
            events.push(
                Event::new("pelvis below", move |t, y| pelvis_h(t, y) - h)
                    .direction(Direction::Falling)
                    .terminal(true),
            );
        }
        let mut data = model.data();
        let mut ld = case.coords.data();
        let result = integrate::solve(
            |t, y, dy| case.rhs(&mut data, &mut ld, t, y, dy),
            0.0,
            &y0,
            t_end,
            &opts,
            &events,
        );
        let (sol, diverged) = match result {
            Ok(s) => (s, None),
            Err(IntegrateError::InvalidInput(m)) => return Err(ForwardError::Integrator(m)),
            Err(e) => {
                let msg = match &e {
                    IntegrateError::Rhs { source, t, .. } => format!("at t = {t} s: {source}"),
                    other => other.to_string(),
                };
                match e.partial() {
                    Some(p) => (p.clone(), Some(msg)),
                    None => return Err(ForwardError::Integrator(msg)),
                }
            }
        };
        let toe_strike_t = sol.events().iter().find(|e| e.index == 0).map(|e| e.t);
        let stop = match (&diverged, sol.status()) {
            (Some(m), _) => StopReason::Diverged { message: m.clone() },
            (None, Status::Completed) => StopReason::EndOfSingleSupport,
            (None, Status::Terminated { event: 0 }) => StopReason::ToeStrike,
            (None, Status::Terminated { .. }) => StopReason::PelvisBelow {
                height_m: h_min.unwrap_or(f64::NAN),
            },
        };
        let mut data = model.data();
        let mut samples = Vec::with_capacity(sol.output_times().len() + 1);
        for (&t, y) in sol.output_times().iter().zip(sol.output_states()) {
            samples.push(case.sample(&mut data, t, y, &self.capsules)?);
        }
        let t_last = sol.final_time().unwrap_or(0.0);
        if let Some(y) = sol.final_state() {
            if samples.last().is_none_or(|s| t_last > s.t + 1e-12) {
                samples.push(case.sample(&mut data, t_last, y, &self.capsules)?);
            }
        }
        let metrics = run_metrics(&samples, t_last, mass, &map_indices(&map), &self.quirks);
        let early = run_metrics(
            &samples,
            self.early_window_s.min(t_last),
            mass,
            &map_indices(&map),
            &self.quirks,
        );
        let stats = sol.stats();
        Ok(ForwardRun {
            label: self.label.clone(),
            torque_mode: self.torque_mode,
            timing: self.timing,
            perturbation: self.perturbation.clone(),
            quirks: self.quirks,
            swing_leg: self.swing_leg.name().to_string(),
            joint_names: model.joint_names().to_vec(),
            single_support_s: reference.single_support_s(),
            stop,
            t_end: t_last,
            toe_strike_t,
            samples,
            metrics,
            early,
            early_window_s: self.early_window_s,
            body_mass_kg: mass,
            crutch_force_n: case.crutch.map(|f| [f.x, f.y, f.z]),
            integrator: IntegratorReport {
                tolerances: self.tolerances,
                rhs_evals: stats.rhs_evals,
                accepted: stats.accepted,
                rejected: stats.rejected,
            },
        })
    }
}

pub(super) fn map_indices(map: &ThesisMap) -> MetricJoints {
    MetricJoints {
        st_hip_flex: map.ix.st_hip_flex,
        st_hip_add: map.ix.st_hip_add,
    }
}

/// Runs many studies, in parallel with the `parallel` feature (rayon, on by default) and one
/// after another without it, calling `progress(done, total)` after each; the reference fits
/// are made once per timing and reading. Results are in the order of `studies`.
///
/// # Errors
///
/// The first study's [`ForwardError`] (see [`ForwardStudy::run`]).
pub fn run_all(
    studies: &[ForwardStudy],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Result<ForwardRun, ForwardError>> {
    // One fit per (timing, reading) the studies use.
    let mut keys: Vec<(Timing, DataReading)> = Vec::new();
    for s in studies {
        if !keys.contains(&(s.timing, s.reading)) {
            keys.push((s.timing, s.reading));
        }
    }
    let refs = NormalGait::embedded().map(|gait| {
        keys.iter()
            .map(|&(t, r)| NormalGaitReference::with_reading(&gait, t, r))
            .collect::<Vec<_>>()
    });
    let done = AtomicUsize::new(0);
    let total = studies.len();
    #[cfg(feature = "parallel")]
    let studies = studies.par_iter();
    #[cfg(not(feature = "parallel"))]
    let studies = studies.iter();
    studies
        .map(|s| {
            let r = match &refs {
                Err(e) => Err(ForwardError::Integrator(format!(
                    "normal-gait data could not be loaded: {e}"
                ))),
                Ok(fits) => {
                    let k = keys
                        .iter()
                        .position(|&key| key == (s.timing, s.reading))
                        .unwrap_or(0);
                    match &fits[k] {
                        Ok(r) => s.run_with(r),
                        Err(e) => Err(ForwardError::Integrator(format!(
                            "reference fit failed: {e}"
                        ))),
                    }
                }
            };
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            progress(n, total);
            r
        })
        .collect()
}

/// The generalized forces `Gᵀτ` of both torque modes along the normal-gait reference at one
/// instant: what the measured moments supply and what this model needs to follow normal gait.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BaselineComparison {
    /// Run time, s.
    pub t: f64,
    /// `Gᵀτ` of the measured moments (thesis's seven joints), per coordinate, N·m.
    pub measured: [f64; 6],
    /// `Gᵀτ_ID`, the model's inverse dynamics along the reference, per coordinate, N·m.
    pub inverse_dynamics: [f64; 6],
}

/// [`BaselineComparison`] at `n + 1` evenly spaced instants of single support (no perturbation,
/// corrected signs).
///
/// # Errors
///
/// [`ForwardError`] when the stride cannot be loaded or the skeleton built.
pub fn compare_baselines(
    params: &SkeletonParameters,
    timing: Timing,
    n: usize,
) -> Result<Vec<BaselineComparison>, ForwardError> {
    let gait = NormalGait::embedded()?;
    let reference = NormalGaitReference::new(&gait, timing)?;
    let map = ThesisMap::new(params, SwingLegReading::SagittalSwingLeg)?;
    let nv = map.model.nv();
    let coords = map.coordinates(0.0)?;
    let mut case = Case {
        map: &map,
        base_ld: RefCell::new(map.coords.data()),
        ld: RefCell::new(coords.data()),
        coords,
        reference: &reference,
        mode: TorqueMode::NormalGaitMoments,
        strength: DVector::from_element(nv, 1.0),
        crutch: None,
        mass: params.total_mass(),
        flip_swing_knee: false,
    };
    let mut data = map.model.data();
    let gt = map.g().transpose();
    let n = n.max(1);
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = reference.single_support_s() * k as f64 / n as f64;
        case.mode = TorqueMode::NormalGaitMoments;
        let a = &gt * case.baseline(&mut data, t)?;
        case.mode = TorqueMode::InverseDynamicsBaseline;
        let b = &gt * case.baseline(&mut data, t)?;
        let mut measured = [0.0; 6];
        let mut inverse_dynamics = [0.0; 6];
        measured.copy_from_slice(a.as_slice());
        inverse_dynamics.copy_from_slice(b.as_slice());
        out.push(BaselineComparison {
            t,
            measured,
            inverse_dynamics,
        });
    }
    Ok(out)
}
