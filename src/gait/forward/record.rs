//! What a run records: why it stopped, its samples, the integrator's counters, the run.

use crate::gait::data::Timing;
use serde::{Deserialize, Serialize};

use super::config::*;
use super::metrics::RunMetrics;

/// Why a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum StopReason {
    /// The end of single support (or of the study's horizon) was reached.
    EndOfSingleSupport,
    /// The swing toe reached the floor.
    ToeStrike,
    /// The pelvis fell below the stated height.
    PelvisBelow {
        /// The threshold, m.
        height_m: f64,
    },
    /// The integration diverged (the trajectory up to that point is kept).
    Diverged {
        /// The integrator's message.
        message: String,
    },
}

/// One output instant of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Run time from the start of single support, s.
    pub t: f64,
    /// Coordinates `z` ([`COORDINATE_NAMES`](crate::gait::coordinates::COORDINATE_NAMES)), rad.
    pub z: [f64; 6],
    /// Rates `ż`, rad/s.
    pub zd: [f64; 6],
    /// The normal-gait reference `z` at the same time, rad.
    pub z_ref: [f64; 6],
    /// Joint coordinates `q = G z + q0` (model joint order), rad.
    pub q: Vec<f64>,
    /// Joint rates `q̇ = G ż`, rad/s.
    pub qd: Vec<f64>,
    /// Applied joint torques (after the strength scale), N·m.
    pub tau: Vec<f64>,
    /// Baseline joint torques (before the strength scale), N·m.
    pub tau_base: Vec<f64>,
    /// Pelvis COM height, m (the thesis's `Part[r3, 3]`).
    pub pelvis_height: f64,
    /// Pelvis COM position (world), m (the thesis's `r3`).
    pub pelvis: [f64; 3],
    /// Swing toe position (world), m (the thesis's `rtoe`).
    pub toe: [f64; 3],
    /// Swing toe height above the floor, m (the thesis's `FootFall`).
    pub toe_height: f64,
    /// Swing shank capsule's distance to the floor, m (negative: through the floor).
    pub swing_ground_clearance: f64,
    /// Smallest distance between the swing-leg capsules (thigh, shank) and the stance-leg
    /// capsules, m (0 when they touch), in closed form.
    pub leg_distance: f64,
    /// The same between the segments' centre lines (radius 0), m.
    pub leg_axis_distance: f64,
    /// Stance knee flexion `φ1 − φ2`, rad (negative = hyperextension).
    pub stance_knee_flexion: f64,
}

/// Integrator work counters and settings of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IntegratorReport {
    /// Tolerances used.
    pub tolerances: Tolerances,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
}

/// The result of [`ForwardStudy::run`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForwardRun {
    /// The study's label.
    pub label: String,
    /// Torque mode.
    pub torque_mode: TorqueMode,
    /// Timing.
    pub timing: Timing,
    /// Perturbation.
    pub perturbation: Perturbation,
    /// Quirks.
    pub quirks: CodeQuirks,
    /// Swing-leg reading (`SwingLegReading::name`).
    pub swing_leg: String,
    /// Joint names (order of `q`, `tau`).
    pub joint_names: Vec<String>,
    /// Duration of single support in this timing, s.
    pub single_support_s: f64,
    /// Why the run ended.
    pub stop: StopReason,
    /// Time the run ended, s.
    pub t_end: f64,
    /// The instant the swing toe reached the floor, if it did within the run.
    pub toe_strike_t: Option<f64>,
    /// Output samples (every `sample_dt`, plus the final instant).
    pub samples: Vec<Sample>,
    /// Metrics from 0 to `t_end`.
    pub metrics: RunMetrics,
    /// Metrics over the fixed early window `[0, early_window_s]` (truncated if the run ends
    /// earlier; see [`RunMetrics::t_end`]).
    pub early: RunMetrics,
    /// The fixed early window, s.
    pub early_window_s: f64,
    /// Body mass used, kg.
    pub body_mass_kg: f64,
    /// The crutch force applied at the shoulder (world), N, if any.
    pub crutch_force_n: Option<[f64; 3]>,
    /// Integrator report.
    pub integrator: IntegratorReport,
}
