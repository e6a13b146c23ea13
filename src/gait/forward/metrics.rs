//! Per-run metrics of the forward-dynamics studies (thesis §4.1): ranges of pelvic obliquity and
//! rotation, step length, work per step and energy cost, and the clearances the thesis only
//! describes in words.
//!
//! Work per step is `W = Σ_joints ∫ |τ_j · q̇_j| dt` (the thesis's `ModelWork`, every joint's
//! power counted positive, no storage or transfer between joints), by the trapezoidal rule on the
//! run's samples. Energy cost is `W / (m · step length)` in J/kg/m (the thesis's J/kgBW-m), with the
//! step length the swing toe's forward distance from the stance ankle at the window's end (the
//! thesis's `StepDist = Part[rtoe, 1]`). With [`CodeQuirks::work_riemann_0_3s`] the work is the
//! code's sum instead (see that field).

use serde::{Deserialize, Serialize};

use super::config::CodeQuirks;
use super::record::Sample;

/// Joint indices the metrics need (model joint order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricJoints {
    /// `st_hip_flex`.
    pub st_hip_flex: usize,
    /// `st_hip_add`.
    pub st_hip_add: usize,
}

/// The code's work window, s (`time = 0.3`).
pub const THESIS_WORK_WINDOW_S: f64 = 0.3;
/// The code's number of rectangles (`steps = 100`; 101 points are summed).
pub const THESIS_WORK_STEPS: usize = 100;
/// The code's mass factor in the work sum, kg (`72 (Sum[…])`).
pub const THESIS_WORK_MASS_KG: f64 = 72.0;

/// Metrics of a run over a window `[0, t_end]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// End of the window, s.
    pub t_end: f64,
    /// Smallest and largest pelvic obliquity ψ3, rad.
    pub obliquity_min_max_rad: (f64, f64),
    /// Range (max − min) of pelvic obliquity ψ3, rad.
    pub obliquity_range_rad: f64,
    /// Smallest and largest pelvic (hip) rotation θ3, rad.
    pub rotation_min_max_rad: (f64, f64),
    /// Range of pelvic (hip) rotation θ3, rad.
    pub rotation_range_rad: f64,
    /// Swing toe's forward distance from the stance ankle at `t_end`, m.
    pub step_length_m: f64,
    /// Work per step `Σ_j ∫|τ_j q̇_j| dt`, J.
    pub work_j: f64,
    /// Work per joint (model joint order), J (the corrected integral even when the quirk sum is
    /// reported in `work_j`).
    pub work_by_joint_j: Vec<f64>,
    /// `work / (mass · step length)`, J/kg/m (the thesis's measure; `None` when the step
    /// length is not positive, e.g. a window ending before the swing toe passes the stance
    /// ankle).
    pub energy_cost_j_per_kg_m: Option<f64>,
    /// Forward travel of the pelvis COM over the window, m.
    pub pelvis_advance_m: f64,
    /// `work / (mass · pelvis advance)`, J/kg/m (defined for any window in which the pelvis
    /// moves forward; `None` otherwise).
    pub energy_cost_per_advance_j_per_kg_m: Option<f64>,
    /// Lowest swing toe height, m.
    pub min_toe_height_m: f64,
    /// Lowest swing-shank capsule clearance above the floor, m.
    pub min_swing_ground_clearance_m: f64,
    /// Smallest swing-leg to stance-leg capsule distance, m.
    pub min_leg_distance_m: f64,
    /// Smallest centre-line distance between the legs, m.
    pub min_leg_axis_distance_m: f64,
    /// Lowest pelvis COM height, m.
    pub min_pelvis_height_m: f64,
    /// Pelvis COM height at `t_end`, m.
    pub pelvis_height_end_m: f64,
    /// Smallest stance knee flexion `φ1 − φ2`, rad (negative = hyperextension).
    pub min_stance_knee_flexion_rad: f64,
    /// Largest `|z − z_ref|` over the six coordinates, rad.
    pub max_reference_deviation_rad: f64,
}

/// `max − min` of a series (0 for an empty one).
pub fn range(values: &[f64]) -> f64 {
    let (lo, hi) = min_max(values);
    if values.is_empty() {
        0.0
    } else {
        hi - lo
    }
}

fn min_max(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// Trapezoidal `∫ |P| dt` of a sampled power (times increasing).
pub fn abs_work(times: &[f64], power: &[f64]) -> f64 {
    times
        .windows(2)
        .zip(power.windows(2))
        .map(|(t, p)| 0.5 * (t[1] - t[0]) * (p[0].abs() + p[1].abs()))
        .sum()
}

/// Joint powers `τ_j q̇_j` of a sample as the thesis's work sum writes them (with `quirks`).
pub fn quirk_powers(s: &Sample, joints: &MetricJoints, quirks: &CodeQuirks) -> Vec<f64> {
    (0..s.tau.len())
        .map(|j| {
            let tau = if quirks.work_full_abductor_torque && j == joints.st_hip_add {
                s.tau_base[j]
            } else {
                s.tau[j]
            };
            let rate = if quirks.work_phi4_for_stance_hip && j == joints.st_hip_flex {
                // q̇_st_hip_flex = −φ2′; the code writes −φ4′.
                -s.zd[4]
            } else {
                s.qd[j]
            };
            tau * rate
        })
        .collect()
}

/// The code's work sum: `72 kg/m · Σ_{n=0..100} Σ_j |P_j(0.003 n)| · 0.003` (powers linearly
/// interpolated between samples; points after `t_end` are dropped), J.
pub fn thesis_work_sum(
    samples: &[Sample],
    t_end: f64,
    body_mass_kg: f64,
    joints: &MetricJoints,
    quirks: &CodeQuirks,
) -> f64 {
    let dt = THESIS_WORK_WINDOW_S / THESIS_WORK_STEPS as f64;
    let total = |s: &Sample| -> f64 {
        quirk_powers(s, joints, quirks)
            .iter()
            .map(|p| p.abs())
            .sum()
    };
    let mut sum = 0.0;
    for n in 0..=THESIS_WORK_STEPS {
        let t = n as f64 * dt;
        if t > t_end + 1e-12 {
            break;
        }
        let k = samples.partition_point(|s| s.t < t - 1e-12);
        let p = match (
            k.checked_sub(1).and_then(|i| samples.get(i)),
            samples.get(k),
        ) {
            (_, Some(b)) if (b.t - t).abs() <= 1e-12 => total(b),
            (Some(a), Some(b)) => {
                let w = (t - a.t) / (b.t - a.t);
                (1.0 - w) * total(a) + w * total(b)
            }
            (Some(a), None) => total(a),
            (None, Some(b)) => total(b),
            (None, None) => 0.0,
        };
        sum += p * dt;
    }
    sum * THESIS_WORK_MASS_KG / body_mass_kg
}

/// Metrics of the samples with `t ≤ t_end`.
pub fn run_metrics(
    samples: &[Sample],
    t_end: f64,
    body_mass_kg: f64,
    joints: &MetricJoints,
    quirks: &CodeQuirks,
) -> RunMetrics {
    let w: Vec<&Sample> = samples.iter().filter(|s| s.t <= t_end + 1e-12).collect();
    let col = |f: &dyn Fn(&Sample) -> f64| -> Vec<f64> { w.iter().map(|s| f(s)).collect() };
    let times = col(&|s| s.t);
    let obl = col(&|s| s.z[3]);
    let rot = col(&|s| s.z[2]);
    let nj = w.first().map_or(0, |s| s.tau.len());
    let work_by_joint: Vec<f64> = (0..nj)
        .map(|j| abs_work(&times, &col(&|s| s.tau[j] * s.qd[j])))
        .collect();
    let work = if quirks.work_riemann_0_3s {
        thesis_work_sum(samples, t_end, body_mass_kg, joints, quirks)
    } else if quirks.work_phi4_for_stance_hip || quirks.work_full_abductor_torque {
        let p: Vec<f64> = w
            .iter()
            .map(|s| {
                quirk_powers(s, joints, quirks)
                    .iter()
                    .map(|p| p.abs())
                    .sum()
            })
            .collect();
        abs_work(&times, &p)
    } else {
        work_by_joint.iter().sum()
    };
    let last = w.last();
    let step = last.map_or(0.0, |s| s.toe[0]);
    let advance = match (w.first(), last) {
        (Some(a), Some(b)) => b.pelvis[0] - a.pelvis[0],
        _ => 0.0,
    };
    let min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
    RunMetrics {
        t_end: last.map_or(0.0, |s| s.t),
        obliquity_min_max_rad: min_max(&obl),
        obliquity_range_rad: range(&obl),
        rotation_min_max_rad: min_max(&rot),
        rotation_range_rad: range(&rot),
        step_length_m: step,
        work_j: work,
        work_by_joint_j: work_by_joint,
        energy_cost_j_per_kg_m: (step > 0.0).then(|| work / (body_mass_kg * step)),
        pelvis_advance_m: advance,
        energy_cost_per_advance_j_per_kg_m: (advance > 0.0)
            .then(|| work / (body_mass_kg * advance)),
        min_toe_height_m: min(col(&|s| s.toe_height)),
        min_swing_ground_clearance_m: min(col(&|s| s.swing_ground_clearance)),
        min_leg_distance_m: min(col(&|s| s.leg_distance)),
        min_leg_axis_distance_m: min(col(&|s| s.leg_axis_distance)),
        min_pelvis_height_m: min(col(&|s| s.pelvis_height)),
        pelvis_height_end_m: last.map_or(f64::NAN, |s| s.pelvis_height),
        min_stance_knee_flexion_rad: min(col(&|s| s.stance_knee_flexion)),
        max_reference_deviation_rad: w
            .iter()
            .flat_map(|s| s.z.iter().zip(&s.z_ref).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max),
    }
}
