//! The thesis's 10-DOF inverse dynamics studies (§3.1, §4.2, Appendix B; Appendix C
//! `ID_NoAbduct.nb`, `ID_angled_crutch.nb`), on the 12-joint gait skeleton.
//!
//! # Model
//!
//! The skeleton (`urdf/gait_skeleton.urdf`, docs/model.md) is driven by measured normal-gait
//! kinematics: every OpenSim joint-angle column of `data/normal_gait_angles.csv` is fitted with
//! a Fourier series of 5 harmonics over one gait cycle (the thesis's `Fit[…, CurveParams, t]`,
//! [`FourierSeries::fit`]), differentiated exactly, converted to the skeleton's clinical angles
//! (`gait::data`) and to the 12 joint coordinates with exact `q̇`, `q̈` (`gait::clinical`).
//! The joint torques are then the recursive Newton–Euler inverse dynamics of the tree (RBDA
//! table 5.1, [`rnea_ext`]), with the crutch force at the `shoulder` frame:
//!
//! `F = CF · (0, −sin β, cos β)` (world), the code's `Fcrutch`.
//!
//! **Sign of β.** With Y from the stance hip toward the swing hip, `β > 0` tilts the force
//! toward the stance side: the crutch tip stands lateral to the swing-side shoulder (a wide
//! crutch stance, the thesis's "angled" crutch). Both components then lift the swing side of
//! the pelvis about the stance hip: the vertical one with arm ≈ L3, the horizontal one with arm
//! ≈ L6 (`∂τ_add/∂CF = −(L3 cos β + L6 sin β)` at the zero pose), which is the sense of the
//! static model's eq. 4.1 (`+CF sin β · D4`). `β < 0` (tip under the body) is allowed and
//! helps less.
//!
//! # Studies
//!
//! * [`InverseStudy::normal_gait_torques`]: joint torques of normal gait (fig. 4.17, B.1–B.3),
//!   beside the data's own OpenSim moments mapped to the skeleton's joints
//!   ([`OpenSimToSkeleton::moments`], also 5-harmonic fits).
//! * [`InverseStudy::crutch_force_needed`]: with the stance hip abductor paralysed
//!   (`st_hip_add` torque fixed at 0) the crutch force magnitude `CF(t)` is the unknown (C-3).
//!   The torques are affine in `CF`: `τ(CF) = τ₀ − CF·Jᵀd` (`J` the shoulder point's Jacobian,
//!   `d` the unit direction), so `CF = τ₀,add / (Jᵀd)_add`, exact at each instant. A negative
//!   `CF` means the crutch would have to pull, which it cannot: those instants are reported.
//! * [`InverseStudy::abductor_moment_with_crutch`]: the stance abductor moment with a
//!   prescribed crutch load (C-4, the dots of fig. 4.20).
//! * [`work_per_step`]: `Σ_joints ∫ |τ·q̇| dt` over single support (App. B), for the model's
//!   torques and for the data's moments on the same joints.
//!
//! Abductor sign: `st_hip_add` turns the pelvis relative to the stance thigh about +x, positive
//! lifting the swing side, so a positive `st_hip_add` torque is a stance hip **abductor**
//! moment (the thesis's M3x).
//!
//! # Timing ([`Timing`])
//!
//! * [`Timing::DataEvents`] (default): the subject's own cycle (1.2317 s); single support from
//!   left toe-off (0.176) to left heel strike (0.509), 0.410 s; stance leg right, swing leg left,
//!   both legs at the same instant (the data are bilateral).
//! * [`Timing::Thesis`]: the thesis's 1 s normalised cycle; model time `t ∈ [0, 0.4]` s; the
//!   stance side (right leg, pelvis, trunk) at cycle `t + 0.1`, the swing side at `t + 0.6`
//!   taken from the **right** leg's curves (the thesis's symmetry assumption, App. A).
//!   Rates and accelerations are those of a 1 s cycle.
//!
//! # Quirks of the thesis kept as options
//!
//! * [`CrutchMagnitude::CoefficientTimesMass`]: the code's crutch force `1.5 nBW`, a coefficient
//!   times the body mass with no g (107.93 N = 15.29 % BW; quirk Q2).
//! * [`WorkRule::ThesisRectangles`]: the code's work sum `Σₙ₌₀ᴺ |P(tₙ)|·T/N` (both end points).
//!
//! What the tree does differently from the thesis's equations (shared ψ1, pelvis, torso COM,
//! hand-written generalized forces) is in `docs/inverse-dynamics.md`.

use nalgebra::{DVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::algorithms::{frame_point_jacobian, rnea_ext, rnea_into, ExternalForce};
use crate::gait::clinical::{clinical_to_joints_jet, ClinicalAngles, ClinicalError, Jet};
pub use crate::gait::data::Timing;
use crate::gait::data::{
    DataError, GaitEvents, NormalGait, OpenSimAngles, OpenSimMoments, OpenSimToSkeleton,
};
use crate::gait::data::{STANCE_SHIFT, SWING_SHIFT, THESIS_HARMONICS};
use crate::gait::skeleton::{SkeletonError, SkeletonParameters};
use crate::model::{FrameId, Model};
use crate::signal::{FourierSeries, TrajectoryError};

/// The frame the crutch force acts on (eq. 3.28, the code's `rcrutch`).
pub const CRUTCH_FRAME: &str = "shoulder";
/// The joint whose torque is the stance hip abductor moment (the thesis's M3x).
pub const STANCE_ABDUCTOR_JOINT: &str = "st_hip_add";
/// The swing hip's frontal joint (the thesis's M4x).
pub const SWING_ABDUCTOR_JOINT: &str = "sw_hip_add";
/// The thesis's single-support duration on its normalised cycle, s (`{t, 0, 0.4}`).
pub const THESIS_SINGLE_SUPPORT_S: f64 = 0.4;
/// The thesis's ID instants: `t = 0.4 n/40`, `n = 0..40` (C-3, C-4 `Iter = 40`).
pub const THESIS_ID_SAMPLES: usize = 41;
/// The code's "angled" crutch of C-3 and C-4, rad (`beta3 = 0.2`; the text's "12 degree").
pub const THESIS_ANGLED_BETA: f64 = 0.2;
/// The code's fixed crutch coefficient of C-4 (`1.5 nBW`, N per kg of body mass).
pub const THESIS_CRUTCH_COEFFICIENT: f64 = 1.5;
/// The crutch loads of fig. 4.20 and Appendix B, fractions of body weight.
pub const FIGURE_4_20_LOADS: [f64; 2] = [0.125, 0.25];

use super::coordinates::SKELETON_JOINTS as JOINTS;

/// Errors of the inverse-dynamics studies.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InverseError {
    /// The engine failed (model, frame or joint not found, bad vector).
    #[error("engine: {0}")]
    Engine(#[from] crate::error::Error),
    /// The skeleton's URDF could not be loaded.
    #[error("skeleton model: {0}")]
    Load(Box<crate::io::LoadError>),
    /// The normal-gait data could not be loaded or converted.
    #[error("normal-gait data: {0}")]
    Data(#[from] DataError),
    /// The clinical → joint conversion failed.
    #[error("clinical angles: {0}")]
    Clinical(#[from] ClinicalError),
    /// A Fourier fit failed.
    #[error("trajectory fit: {0}")]
    Trajectory(#[from] TrajectoryError),
    /// The skeleton parameters are invalid.
    #[error("skeleton: {0}")]
    Skeleton(#[from] SkeletonError),
    /// An option is out of range.
    #[error("option `{name}` = {value}: {reason}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The model lacks a joint the studies need.
    #[error(
        "the model has no joint `{0}` (the studies need the 12 joints of urdf/gait_skeleton.urdf)"
    )]
    MissingJoint(&'static str),
    /// The crutch cannot act on the stance abductor at this instant (`(Jᵀd)_add` ≈ 0).
    #[error("at t = {t} s the crutch force at β = {beta} rad has no moment about the stance hip's frontal axis ((Jᵀd)_add = {lever} m)")]
    NoCrutchLever {
        /// Model time, s.
        t: f64,
        /// Crutch angle, rad.
        beta: f64,
        /// The lever found, m.
        lever: f64,
    },
}

impl From<crate::io::LoadError> for InverseError {
    fn from(e: crate::io::LoadError) -> Self {
        InverseError::Load(Box::new(e))
    }
}

/// How the work integral is evaluated on the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WorkRule {
    /// Trapezoidal rule.
    #[default]
    Trapezoid,
    /// The code's sum `Σₙ₌₀ᴺ |P(tₙ)|·T/N` over all N + 1 samples (C-4 `ModelWork`).
    ThesisRectangles,
}

/// How a prescribed crutch force's magnitude is given (its direction is the study's β).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CrutchMagnitude {
    /// A fraction of body weight `m·g` (the text's "% BW").
    FractionOfWeight(f64),
    /// The code's `c · BW` with BW a mass: `c × m` newtons, no g (quirk Q2; `1.5` is C-4's).
    CoefficientTimesMass(f64),
    /// A force in newtons.
    Newtons(f64),
}

impl CrutchMagnitude {
    /// The force magnitude, N, for body mass `mass` (kg) and gravity `g` (m/s²).
    pub fn newtons(self, mass: f64, g: f64) -> f64 {
        match self {
            CrutchMagnitude::FractionOfWeight(f) => f * mass * g,
            CrutchMagnitude::CoefficientTimesMass(c) => c * mass,
            CrutchMagnitude::Newtons(n) => n,
        }
    }
}

/// Options of an [`InverseStudy`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InverseOptions {
    /// Gait timing.
    pub timing: Timing,
    /// Number of instants over single support, both ends included (≥ 2; the thesis: 41).
    pub samples: usize,
    /// Fourier harmonics of the input fits (the thesis: 5).
    pub harmonics: usize,
    /// Work integration rule.
    pub work_rule: WorkRule,
}

impl Default for InverseOptions {
    fn default() -> Self {
        Self {
            timing: Timing::DataEvents,
            samples: THESIS_ID_SAMPLES,
            harmonics: THESIS_HARMONICS,
            work_rule: WorkRule::Trapezoid,
        }
    }
}

/// Joint positions, velocities and accelerations at one instant, in the model's joint order.
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Coordinates, rad.
    pub q: Vec<f64>,
    /// Rates, rad/s.
    pub v: Vec<f64>,
    /// Accelerations, rad/s².
    pub a: Vec<f64>,
    /// The measured stance shank's axial twist that the skeleton cannot represent (absorbed by
    /// the stance hip joints, `gait::clinical` rule 4), rad.
    pub stance_shank_twist: f64,
}

/// Joint torques over single support. Every per-joint field is indexed `[joint][instant]`,
/// joints in the order of `joints` (the model's coordinate order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TorqueSeries {
    /// The timing used.
    pub timing: Timing,
    /// Model time from the start of single support, s.
    pub t: Vec<f64>,
    /// The stance side's cycle fraction at each instant.
    pub cycle: Vec<f64>,
    /// Joint names.
    pub joints: Vec<String>,
    /// Model body mass, kg (the normaliser of the per-kg values).
    pub body_mass_kg: f64,
    /// Crutch force magnitude at each instant, N (all 0 without a crutch).
    pub crutch_newton: Vec<f64>,
    /// Crutch angle β, rad.
    pub crutch_beta: f64,
    /// Joint rates `q̇`, rad/s.
    pub velocity: Vec<Vec<f64>>,
    /// Model joint torques, N·m.
    pub torque_nm: Vec<Vec<f64>>,
    /// Model joint torques per kg of body mass, N·m/kg.
    pub torque_nm_per_kg: Vec<Vec<f64>>,
    /// The data's OpenSim moments mapped to the same joints (5-harmonic fits), N·m/kg of the
    /// subject's mass; no crutch.
    pub data_nm_per_kg: Vec<Vec<f64>>,
}

impl TorqueSeries {
    /// The index of a joint by name.
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j == name)
    }

    /// Per-joint comparison of model torques with the data's moments (N·m/kg).
    pub fn comparison(&self) -> Vec<JointComparison> {
        self.joints
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let m = &self.torque_nm_per_kg[j];
                let d = &self.data_nm_per_kg[j];
                let n = m.len().max(1) as f64;
                let peak = |x: &[f64]| x.iter().fold(0.0_f64, |p, v| p.max(v.abs()));
                let (mm, md) = (time_mean(&self.t, m), time_mean(&self.t, d));
                let rms = (m.iter().zip(d).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n).sqrt();
                // Pearson correlation on the samples (sample means).
                let (sm, sd) = (m.iter().sum::<f64>() / n, d.iter().sum::<f64>() / n);
                let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
                for (a, b) in m.iter().zip(d) {
                    sab += (a - sm) * (b - sd);
                    saa += (a - sm).powi(2);
                    sbb += (b - sd).powi(2);
                }
                let corr = if saa > 0.0 && sbb > 0.0 {
                    sab / (saa * sbb).sqrt()
                } else {
                    f64::NAN
                };
                JointComparison {
                    joint: name.clone(),
                    model_mean: mm,
                    data_mean: md,
                    model_peak_abs: peak(m),
                    data_peak_abs: peak(d),
                    rms_difference: rms,
                    correlation: corr,
                }
            })
            .collect()
    }
}

/// One joint's model-versus-data summary over single support (N·m/kg).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointComparison {
    /// Joint name.
    pub joint: String,
    /// Time-mean model torque (trapezoid).
    pub model_mean: f64,
    /// Time-mean data moment (trapezoid).
    pub data_mean: f64,
    /// Largest |model torque|.
    pub model_peak_abs: f64,
    /// Largest |data moment|.
    pub data_peak_abs: f64,
    /// RMS of model − data.
    pub rms_difference: f64,
    /// Pearson correlation of the two curves (NaN if one is constant).
    pub correlation: f64,
}

/// The crutch force needed with the stance abductor paralysed (fig. 4.18).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrutchForceSeries {
    /// Crutch angle β, rad.
    pub beta: f64,
    /// Model time, s.
    pub t: Vec<f64>,
    /// Crutch force magnitude, N (negative: the crutch would have to pull).
    pub cf_newton: Vec<f64>,
    /// The same as % of body weight `m·g`.
    pub cf_percent_bw: Vec<f64>,
    /// `∂τ_add/∂CF = −(Jᵀd)_add`, m: the crutch's moment arm about the stance hip's frontal axis.
    pub d_tau_add_d_cf: Vec<f64>,
    /// Mean of `cf_percent_bw` over single support (trapezoid).
    pub mean_percent_bw: f64,
    /// Mean of `max(CF, 0)` as % BW (what a crutch that cannot pull supplies).
    pub mean_push_only_percent_bw: f64,
    /// Largest `cf_percent_bw`.
    pub peak_percent_bw: f64,
    /// Instants (model time, s) where CF < 0.
    pub pull_instants: Vec<f64>,
    /// Every joint torque with `CF(t)` applied (`st_hip_add` ≡ 0).
    pub torques: TorqueSeries,
}

/// The stance abductor moment with a prescribed crutch load (fig. 4.20 dots, App. B).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AbductorSeries {
    /// The load as given.
    pub load: CrutchMagnitude,
    /// Crutch angle β, rad.
    pub beta: f64,
    /// Crutch force magnitude, N.
    pub crutch_newton: f64,
    /// The same as % BW.
    pub crutch_percent_bw: f64,
    /// Model time, s.
    pub t: Vec<f64>,
    /// Stance hip abductor moment (`st_hip_add` torque), N·m/kg.
    pub stance_abductor_nm_per_kg: Vec<f64>,
    /// Swing hip frontal torque (`sw_hip_add`), N·m/kg.
    pub swing_abductor_nm_per_kg: Vec<f64>,
    /// Mean stance abductor moment (trapezoid), N·m/kg.
    pub mean_nm_per_kg: f64,
    /// Largest stance abductor moment, N·m/kg.
    pub peak_nm_per_kg: f64,
    /// Mean swing hip frontal torque, N·m/kg.
    pub swing_mean_nm_per_kg: f64,
    /// Every joint torque with the crutch applied.
    pub torques: TorqueSeries,
}

/// Work per step (single support), J.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkPerStep {
    /// Joint names.
    pub joints: Vec<String>,
    /// Model work per joint, J: `∫ |τ q̇| dt`.
    pub model_joint_j: Vec<f64>,
    /// Model total, J.
    pub model_total_j: f64,
    /// Model total per kg, J/kg.
    pub model_total_j_per_kg: f64,
    /// The data moments' work per joint on the same joint rates, J/kg.
    pub data_joint_j_per_kg: Vec<f64>,
    /// The data's total, J/kg.
    pub data_total_j_per_kg: f64,
    /// Model / data total (per kg): the thesis's "times the work in the literature".
    pub ratio_to_data: f64,
}

/// The standard set of results for one timing (what the thesis's figures need), for plotting
/// or JSON export: [`InverseStudy::report`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InverseReport {
    /// The options used.
    pub options: InverseOptions,
    /// Normal-gait torques (fig. 4.17, B.1–B.3).
    pub normal: TorqueSeries,
    /// Crutch force needed at β = 0, 0.2 rad (code) and 12° (text) (fig. 4.18).
    pub crutch_needed: Vec<CrutchForceSeries>,
    /// Abductor moment with 12.5 % BW, 25 % BW and the code's 1.5·nBW, each at
    /// [`REPORT_BETAS`] (fig. 4.20 dots).
    pub abductor: Vec<AbductorSeries>,
    /// Work per step: no crutch, 12.5 % BW and 25 % BW vertical (App. B), and the paralysed
    /// cases with CF(t) at 0 and 0.2 rad; labels in `work_cases`.
    pub work: Vec<WorkPerStep>,
    /// Label of each entry of `work`.
    pub work_cases: Vec<String>,
}

/// The crutch angles of [`InverseReport::abductor`], rad (0 to the slip limit atan 0.5).
pub const REPORT_BETAS: [f64; 6] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.463_647_609_000_806_1];

/// A stride fitted with Fourier series per OpenSim column.
#[derive(Debug, Clone)]
struct FittedStride {
    angles: Vec<(&'static str, FourierSeries)>,
    moments: Vec<(&'static str, FourierSeries)>,
}

fn fit_columns(
    cols: &'static [(&'static str, &'static str)],
    x: &[f64],
    get: impl Fn(&str) -> Option<Vec<f64>>,
    period: f64,
    harmonics: usize,
) -> Result<Vec<(&'static str, FourierSeries)>, InverseError> {
    let mut out = Vec::new();
    for (name, _) in cols {
        if *name == "cycle" || *name == "time_s" {
            continue;
        }
        // Every name comes from the struct's own column list, so it is always present.
        if let Some(y) = get(name) {
            out.push((*name, FourierSeries::fit(x, &y, period, harmonics)?));
        }
    }
    Ok(out)
}

/// Value and derivatives of the fitted column `name` at `t`. Every name asked for comes from the
/// data structs' own column lists (or their `_l` → `_r` mirror), all of which are fitted.
fn eval_named(set: &[(&'static str, FourierSeries)], name: &str, t: f64) -> (f64, f64, f64) {
    set.iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| s.eval(t))
        .unwrap_or((0.0, 0.0, 0.0))
}

/// Builds an `OpenSimAngles` from a per-field getter (the struct has no setter by name).
fn angles_from(f: &dyn Fn(&str) -> f64) -> OpenSimAngles {
    OpenSimAngles {
        cycle: 0.0,
        time_s: 0.0,
        pelvis_tilt: f("pelvis_tilt"),
        pelvis_list: f("pelvis_list"),
        pelvis_rotation: f("pelvis_rotation"),
        pelvis_tx: f("pelvis_tx"),
        pelvis_ty: f("pelvis_ty"),
        pelvis_tz: f("pelvis_tz"),
        hip_flexion_r: f("hip_flexion_r"),
        hip_adduction_r: f("hip_adduction_r"),
        hip_rotation_r: f("hip_rotation_r"),
        knee_angle_r: f("knee_angle_r"),
        ankle_angle_r: f("ankle_angle_r"),
        subtalar_angle_r: f("subtalar_angle_r"),
        mtp_angle_r: f("mtp_angle_r"),
        lumbar_extension: f("lumbar_extension"),
        lumbar_bending: f("lumbar_bending"),
        lumbar_rotation: f("lumbar_rotation"),
        hip_flexion_l: f("hip_flexion_l"),
        hip_adduction_l: f("hip_adduction_l"),
        hip_rotation_l: f("hip_rotation_l"),
        knee_angle_l: f("knee_angle_l"),
        ankle_angle_l: f("ankle_angle_l"),
        subtalar_angle_l: f("subtalar_angle_l"),
        mtp_angle_l: f("mtp_angle_l"),
    }
}

/// Builds an `OpenSimMoments` from a per-field getter.
fn moments_from(f: &dyn Fn(&str) -> f64) -> OpenSimMoments {
    OpenSimMoments {
        cycle: 0.0,
        time_s: 0.0,
        hip_flexion_r: f("hip_flexion_r"),
        hip_adduction_r: f("hip_adduction_r"),
        hip_rotation_r: f("hip_rotation_r"),
        knee_angle_r: f("knee_angle_r"),
        ankle_angle_r: f("ankle_angle_r"),
        subtalar_angle_r: f("subtalar_angle_r"),
        mtp_angle_r: f("mtp_angle_r"),
        lumbar_extension: f("lumbar_extension"),
        lumbar_bending: f("lumbar_bending"),
        lumbar_rotation: f("lumbar_rotation"),
        hip_flexion_l: f("hip_flexion_l"),
        hip_adduction_l: f("hip_adduction_l"),
        hip_rotation_l: f("hip_rotation_l"),
        knee_angle_l: f("knee_angle_l"),
        ankle_angle_l: f("ankle_angle_l"),
        subtalar_angle_l: f("subtalar_angle_l"),
        mtp_angle_l: f("mtp_angle_l"),
        pelvis_tilt_residual: f("pelvis_tilt_residual"),
        pelvis_list_residual: f("pelvis_list_residual"),
        pelvis_rotation_residual: f("pelvis_rotation_residual"),
        pelvis_tx_residual: f("pelvis_tx_residual"),
        pelvis_ty_residual: f("pelvis_ty_residual"),
        pelvis_tz_residual: f("pelvis_tz_residual"),
    }
}

/// The thesis's 10-DOF inverse dynamics on the skeleton, driven by the normal-gait data.
#[derive(Debug, Clone)]
pub struct InverseStudy {
    model: Model,
    options: InverseOptions,
    events: GaitEvents,
    stride: FittedStride,
    shoulder: FrameId,
    add_index: usize,
    sw_add_index: usize,
    /// Model joint index → position in `JOINTS` (the `SkeletonJoints` order).
    order: Vec<String>,
}

impl InverseStudy {
    /// The thesis's skeleton (`SkeletonParameters::thesis`, point-mass pelvis), the embedded
    /// normal-gait stride and default options (data events, 41 instants, 5 harmonics).
    ///
    /// # Errors
    /// Those of [`InverseStudy::with_options`].
    pub fn thesis() -> Result<Self, InverseError> {
        Self::with_options(InverseOptions::default())
    }

    /// The thesis's skeleton and the embedded stride with the given options.
    ///
    /// # Errors
    /// [`InverseError`] for invalid options, and (not in practice: tested) for the embedded
    /// skeleton or stride failing to load.
    pub fn with_options(options: InverseOptions) -> Result<Self, InverseError> {
        let params = SkeletonParameters::thesis();
        params.validate()?;
        let model = Model::from_urdf_str(&params.to_urdf())?;
        Self::new(model, NormalGait::embedded()?, options)
    }

    /// A study on any model with the skeleton's 12 joint names and a `shoulder` frame (e.g. the
    /// pelvis-inertia variant), driven by `gait`.
    ///
    /// # Errors
    /// [`InverseError::InvalidOption`] for invalid options, [`InverseError::MissingJoint`] for
    /// a model without one of the skeleton's joints or the `shoulder` frame, and the fitting
    /// errors of the stride.
    pub fn new(
        model: Model,
        gait: NormalGait,
        options: InverseOptions,
    ) -> Result<Self, InverseError> {
        if options.samples < 2 {
            return Err(InverseError::InvalidOption {
                name: "samples",
                value: options.samples as f64,
                reason: "at least 2 instants are needed (both ends of single support)",
            });
        }
        if options.harmonics == 0 {
            return Err(InverseError::InvalidOption {
                name: "harmonics",
                value: 0.0,
                reason: "at least one harmonic is needed",
            });
        }
        for j in JOINTS {
            if model.joint_index(j).is_err() {
                return Err(InverseError::MissingJoint(j));
            }
        }
        let shoulder = model.frame_id(CRUTCH_FRAME)?;
        let add_index = model.joint_index(STANCE_ABDUCTOR_JOINT)?;
        let sw_add_index = model.joint_index(SWING_ABDUCTOR_JOINT)?;
        let period = Self::period_for(options.timing, &gait.events);
        let x: Vec<f64> = gait.cycle().iter().map(|c| c * period).collect();
        let angles = fit_columns(
            OpenSimAngles::COLUMNS,
            &x,
            |n| gait.angle_column(n),
            period,
            options.harmonics,
        )?;
        let moments = fit_columns(
            OpenSimMoments::COLUMNS,
            &x,
            |n| gait.moment_column(n),
            period,
            options.harmonics,
        )?;
        let order = model.joint_names().to_vec();
        Ok(Self {
            model,
            options,
            events: gait.events,
            stride: FittedStride { angles, moments },
            shoulder,
            add_index,
            sw_add_index,
            order,
        })
    }

    fn period_for(timing: Timing, events: &GaitEvents) -> f64 {
        match timing {
            Timing::DataEvents => events.cycle_time_s,
            Timing::Thesis => 1.0,
        }
    }

    /// The model the study runs on.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The options.
    pub fn options(&self) -> &InverseOptions {
        &self.options
    }

    /// The gait cycle period of the fits, s (1.2317 for the data, 1 for the thesis's timing).
    pub fn period(&self) -> f64 {
        Self::period_for(self.options.timing, &self.events)
    }

    /// Duration of single support, s (0.410 for the data, 0.4 for the thesis's timing).
    pub fn single_support_s(&self) -> f64 {
        match self.options.timing {
            Timing::DataEvents => self.events.single_support_s(),
            Timing::Thesis => THESIS_SINGLE_SUPPORT_S,
        }
    }

    /// The model body mass, kg (the per-kg normaliser).
    pub fn body_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// |g|, m/s².
    pub fn gravity(&self) -> f64 {
        self.model.gravity().norm()
    }

    /// Body weight `m·g`, N.
    pub fn body_weight(&self) -> f64 {
        self.body_mass() * self.gravity()
    }

    /// The sample instants (model time, s), both ends of single support included.
    pub fn sample_times(&self) -> Vec<f64> {
        let n = self.options.samples;
        let span = self.single_support_s();
        (0..n).map(|i| span * i as f64 / (n - 1) as f64).collect()
    }

    /// The stance side's cycle fraction at model time `t`.
    pub fn stance_cycle(&self, t: f64) -> f64 {
        match self.options.timing {
            Timing::DataEvents => self.events.left_toe_off + t / self.events.cycle_time_s,
            Timing::Thesis => STANCE_SHIFT + t,
        }
    }

    /// Where field `name` is read from at model time `t`: `(source column, fit time)`.
    fn source(&self, name: &str, t: f64) -> (String, f64) {
        let period = self.period();
        let stance = self.stance_cycle(t) * period;
        match self.options.timing {
            Timing::DataEvents => (name.to_string(), stance),
            Timing::Thesis => match name.strip_suffix("_l") {
                // The swing (left) side is the right leg half a cycle later (App. A symmetry).
                Some(base) => (format!("{base}_r"), (SWING_SHIFT + t) * period),
                None => (name.to_string(), stance),
            },
        }
    }

    fn opensim_at(&self, t: f64, k: usize) -> (OpenSimAngles, OpenSimMoments) {
        let pick = |v: (f64, f64, f64)| match k {
            0 => v.0,
            1 => v.1,
            _ => v.2,
        };
        let fa = |name: &str| {
            let (src, tt) = self.source(name, t);
            pick(eval_named(&self.stride.angles, &src, tt))
        };
        let fm = |name: &str| {
            let (src, tt) = self.source(name, t);
            pick(eval_named(&self.stride.moments, &src, tt))
        };
        (angles_from(&fa), moments_from(&fm))
    }

    /// Joint coordinates, rates and accelerations at model time `t` (exact derivatives of the
    /// Fourier fits through the clinical → joint map).
    ///
    /// # Errors
    /// [`InverseError`] for a non-finite or out-of-range time, or when the fits or the clinical
    /// conversion fail there.
    pub fn kinematics_at(&self, t: f64) -> Result<JointState, InverseError> {
        let conv = OpenSimToSkeleton::default();
        // The OpenSim → clinical map is linear (signs, degrees → radians) with zero offsets, so
        // it applies to rates and accelerations too.
        let c: [ClinicalAngles; 3] = [0, 1, 2].map(|k| conv.clinical(&self.opensim_at(t, k).0));
        let jets = ClinicalAngles::<Jet>::from_derivatives(&c[0], &c[1], &c[2]);
        let sol = clinical_to_joints_jet(&jets)?;
        let j = sol.joints;
        Ok(JointState {
            q: j.values().in_order(&self.order)?,
            v: j.rates().in_order(&self.order)?,
            a: j.accels().in_order(&self.order)?,
            stance_shank_twist: sol.stance_shank_twist.v,
        })
    }

    /// The data's OpenSim moments mapped to the model's joints at model time `t`, N·m/kg.
    ///
    /// # Errors
    /// [`InverseError`] for a non-finite or out-of-range time, or when the moment conversion
    /// fails there.
    pub fn data_moments_at(&self, t: f64) -> Result<Vec<f64>, InverseError> {
        let (a, m) = self.opensim_at(t, 0);
        Ok(OpenSimToSkeleton::default()
            .moments(&a, &m)?
            .in_order(&self.order)?)
    }

    /// The unit direction of the crutch force at angle β: `(0, −sin β, cos β)`.
    pub fn crutch_direction(beta: f64) -> Vector3<f64> {
        Vector3::new(0.0, -beta.sin(), beta.cos())
    }

    /// The external force of a crutch pushing with `cf` newtons at angle β on the shoulder.
    pub fn crutch_force(&self, cf: f64, beta: f64) -> ExternalForce {
        ExternalForce::new(
            self.shoulder,
            Vector3::zeros(),
            Self::crutch_direction(beta) * cf,
        )
    }

    /// Joint torques (N·m, model order) at model time `t` with a crutch force `cf` (N) at β.
    ///
    /// # Errors
    /// Those of [`InverseStudy::kinematics_at`] and of RNEA ([`InverseError::Engine`]).
    pub fn torques_at(&self, t: f64, cf: f64, beta: f64) -> Result<DVector<f64>, InverseError> {
        let s = self.kinematics_at(t)?;
        let mut data = self.model.data();
        let f = [self.crutch_force(cf, beta)];
        let fext: &[ExternalForce] = if cf == 0.0 { &[] } else { &f };
        Ok(DVector::from_column_slice(rnea_ext(
            &self.model,
            &mut data,
            &s.q,
            &s.v,
            &s.a,
            fext,
        )?))
    }

    /// `Jᵀd` at `q`: the joint torques one newton of crutch force at β relieves (N·m/N).
    ///
    /// # Errors
    /// [`InverseError::Engine`] when the Jacobian cannot be computed, and those of
    /// [`InverseStudy::kinematics_at`].
    pub fn crutch_torque_per_newton(
        &self,
        q: &[f64],
        beta: f64,
    ) -> Result<DVector<f64>, InverseError> {
        let mut data = self.model.data();
        let j = frame_point_jacobian(&self.model, &mut data, q, self.shoulder, &Vector3::zeros())?;
        Ok(j.transpose() * Self::crutch_direction(beta))
    }

    /// The crutch force (N) at angle β that zeroes the stance abductor torque at model time `t`
    /// (the instant-wise solution of [`InverseStudy::crutch_force_needed`]).
    ///
    /// # Errors
    /// [`InverseError::NoCrutchLever`] when the crutch has no lever about the joint at that
    /// instant, and those of [`InverseStudy::torques_at`].
    pub fn crutch_force_at(&self, t: f64, beta: f64) -> Result<f64, InverseError> {
        Self::check_beta(beta)?;
        let s = self.kinematics_at(t)?;
        let mut data = self.model.data();
        let tau0 = rnea_ext(&self.model, &mut data, &s.q, &s.v, &s.a, &[])?[self.add_index];
        let lever = self.crutch_torque_per_newton(&s.q, beta)?[self.add_index];
        if lever.abs() < 1e-9 {
            return Err(InverseError::NoCrutchLever { t, beta, lever });
        }
        Ok(tau0 / lever)
    }

    fn check_beta(beta: f64) -> Result<(), InverseError> {
        if !beta.is_finite() || beta.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(InverseError::InvalidOption {
                name: "beta",
                value: beta,
                reason: "the crutch angle must be finite and within (−π/2, π/2) rad",
            });
        }
        Ok(())
    }

    /// Runs the ID at every instant with `cf(t, q, Jᵀd, τ₀)` newtons at β.
    fn series(
        &self,
        beta: f64,
        mut cf_of: impl FnMut(f64, &DVector<f64>, &DVector<f64>) -> Result<f64, InverseError>,
    ) -> Result<(TorqueSeries, Vec<f64>), InverseError> {
        let times = self.sample_times();
        let nj = self.model.nv();
        let mass = self.body_mass();
        let mut data = self.model.data();
        let mut out = TorqueSeries {
            timing: self.options.timing,
            t: times.clone(),
            cycle: times.iter().map(|&t| self.stance_cycle(t)).collect(),
            joints: self.order.clone(),
            body_mass_kg: mass,
            crutch_newton: Vec::with_capacity(times.len()),
            crutch_beta: beta,
            velocity: vec![Vec::with_capacity(times.len()); nj],
            torque_nm: vec![Vec::with_capacity(times.len()); nj],
            torque_nm_per_kg: vec![Vec::with_capacity(times.len()); nj],
            data_nm_per_kg: vec![Vec::with_capacity(times.len()); nj],
        };
        let mut levers = Vec::with_capacity(times.len());
        let mut tau0 = DVector::zeros(nj);
        for &t in &times {
            let s = self.kinematics_at(t)?;
            rnea_into(
                &self.model,
                &mut data,
                &s.q,
                &s.v,
                &s.a,
                &[],
                tau0.as_mut_slice(),
            )?;
            let jtd = {
                let j = frame_point_jacobian(
                    &self.model,
                    &mut data,
                    &s.q,
                    self.shoulder,
                    &Vector3::zeros(),
                )?;
                j.transpose() * Self::crutch_direction(beta)
            };
            let cf = cf_of(t, &tau0, &jtd)?;
            // τ(CF) = τ₀ − CF·Jᵀd (rnea_ext subtracts external forces from the body forces).
            let tau = &tau0 - &jtd * cf;
            let dm = self.data_moments_at(t)?;
            out.crutch_newton.push(cf);
            levers.push(-jtd[self.add_index]);
            for j in 0..nj {
                out.velocity[j].push(s.v[j]);
                out.torque_nm[j].push(tau[j]);
                out.torque_nm_per_kg[j].push(tau[j] / mass);
                out.data_nm_per_kg[j].push(dm[j]);
            }
        }
        Ok((out, levers))
    }

    /// Normal-gait joint torques without a crutch (fig. 4.17, B.1–B.3), beside the data's.
    ///
    /// # Errors
    /// Those of [`InverseStudy::torques_at`] at any instant.
    pub fn normal_gait_torques(&self) -> Result<TorqueSeries, InverseError> {
        Ok(self.series(0.0, |_, _, _| Ok(0.0))?.0)
    }

    /// The crutch force needed at angle β (rad) with the stance abductor paralysed (fig. 4.18,
    /// C-3): `CF(t) = τ₀,add / (Jᵀd)_add`, so that the `st_hip_add` torque is 0.
    ///
    /// # Errors
    /// [`InverseError::NoCrutchLever`] at an instant where the crutch has no lever, and those
    /// of [`InverseStudy::torques_at`].
    pub fn crutch_force_needed(&self, beta: f64) -> Result<CrutchForceSeries, InverseError> {
        Self::check_beta(beta)?;
        let add = self.add_index;
        let (torques, levers) = self.series(beta, |t, tau0, jtd| {
            let lever = jtd[add];
            if lever.abs() < 1e-9 {
                return Err(InverseError::NoCrutchLever { t, beta, lever });
            }
            Ok(tau0[add] / lever)
        })?;
        let bw = self.body_weight();
        let cf = torques.crutch_newton.clone();
        let pct: Vec<f64> = cf.iter().map(|f| 100.0 * f / bw).collect();
        let push: Vec<f64> = pct.iter().map(|p| p.max(0.0)).collect();
        let pull_instants = torques
            .t
            .iter()
            .zip(&cf)
            .filter(|(_, f)| **f < 0.0)
            .map(|(t, _)| *t)
            .collect();
        Ok(CrutchForceSeries {
            beta,
            t: torques.t.clone(),
            mean_percent_bw: time_mean(&torques.t, &pct),
            mean_push_only_percent_bw: time_mean(&torques.t, &push),
            peak_percent_bw: pct.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            cf_newton: cf,
            cf_percent_bw: pct,
            d_tau_add_d_cf: levers,
            pull_instants,
            torques,
        })
    }

    /// The stance abductor moment with a constant crutch load at angle β (fig. 4.20 dots, C-4).
    ///
    /// # Errors
    /// [`InverseError::InvalidOption`] for a non-finite or negative crutch force, and those of
    /// [`InverseStudy::torques_at`].
    pub fn abductor_moment_with_crutch(
        &self,
        load: CrutchMagnitude,
        beta: f64,
    ) -> Result<AbductorSeries, InverseError> {
        Self::check_beta(beta)?;
        let cf = load.newtons(self.body_mass(), self.gravity());
        if !cf.is_finite() || cf < 0.0 {
            return Err(InverseError::InvalidOption {
                name: "crutch load",
                value: cf,
                reason: "the crutch force must be finite and non-negative (a crutch pushes)",
            });
        }
        let (torques, _) = self.series(beta, |_, _, _| Ok(cf))?;
        let st = torques.torque_nm_per_kg[self.add_index].clone();
        let sw = torques.torque_nm_per_kg[self.sw_add_index].clone();
        Ok(AbductorSeries {
            load,
            beta,
            crutch_newton: cf,
            crutch_percent_bw: 100.0 * cf / self.body_weight(),
            t: torques.t.clone(),
            mean_nm_per_kg: time_mean(&torques.t, &st),
            peak_nm_per_kg: st.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            swing_mean_nm_per_kg: time_mean(&torques.t, &sw),
            stance_abductor_nm_per_kg: st,
            swing_abductor_nm_per_kg: sw,
            torques,
        })
    }

    /// The standard results of this timing ([`InverseReport`]).
    ///
    /// # Errors
    /// Those of the three series it gathers.
    pub fn report(&self) -> Result<InverseReport, InverseError> {
        let normal = self.normal_gait_torques()?;
        let crutch_needed = [0.0, THESIS_ANGLED_BETA, 12f64.to_radians()]
            .iter()
            .map(|&b| self.crutch_force_needed(b))
            .collect::<Result<Vec<_>, _>>()?;
        let mut abductor = Vec::new();
        let loads = [
            CrutchMagnitude::FractionOfWeight(FIGURE_4_20_LOADS[0]),
            CrutchMagnitude::FractionOfWeight(FIGURE_4_20_LOADS[1]),
            CrutchMagnitude::CoefficientTimesMass(THESIS_CRUTCH_COEFFICIENT),
        ];
        for load in loads {
            for beta in REPORT_BETAS {
                abductor.push(self.abductor_moment_with_crutch(load, beta)?);
            }
        }
        let mut work = vec![self.work_per_step(&normal)];
        let mut work_cases = vec!["no crutch".to_string()];
        for f in FIGURE_4_20_LOADS {
            let a = self.abductor_moment_with_crutch(CrutchMagnitude::FractionOfWeight(f), 0.0)?;
            work.push(self.work_per_step(&a.torques));
            work_cases.push(format!("{:.1} % BW vertical", 100.0 * f));
        }
        for (c, label) in crutch_needed.iter().take(2).zip(["vertical", "0.2 rad"]) {
            work.push(self.work_per_step(&c.torques));
            work_cases.push(format!("paralysed, CF(t) {label}"));
        }
        Ok(InverseReport {
            options: self.options,
            normal,
            crutch_needed,
            abductor,
            work,
            work_cases,
        })
    }

    /// Work per step of a torque series with this study's work rule; see [`work_per_step`].
    pub fn work_per_step(&self, torques: &TorqueSeries) -> WorkPerStep {
        work_per_step(torques, self.options.work_rule)
    }
}

/// Integral of `y(t)` on the samples with a rule.
fn integrate(t: &[f64], y: &[f64], rule: WorkRule) -> f64 {
    match rule {
        WorkRule::Trapezoid => t
            .windows(2)
            .zip(y.windows(2))
            .map(|(tt, yy)| 0.5 * (tt[1] - tt[0]) * (yy[0] + yy[1]))
            .sum(),
        WorkRule::ThesisRectangles => {
            if t.len() < 2 {
                return 0.0;
            }
            let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
            y.iter().sum::<f64>() * dt
        }
    }
}

/// Trapezoidal time mean of `y(t)`.
fn time_mean(t: &[f64], y: &[f64]) -> f64 {
    let span = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    if span > 0.0 {
        integrate(t, y, WorkRule::Trapezoid) / span
    } else {
        y.first().copied().unwrap_or(f64::NAN)
    }
}

/// Work per step `Σ_joints ∫ |τ·q̇| dt` over single support (App. B; positive and negative work
/// both count), for the model's torques and for the data's moments on the same joint rates.
pub fn work_per_step(torques: &TorqueSeries, rule: WorkRule) -> WorkPerStep {
    let t = &torques.t;
    let work = |tau: &[f64], v: &[f64]| {
        let p: Vec<f64> = tau.iter().zip(v).map(|(a, b)| (a * b).abs()).collect();
        integrate(t, &p, rule)
    };
    let model_joint_j: Vec<f64> = torques
        .torque_nm
        .iter()
        .zip(&torques.velocity)
        .map(|(tau, v)| work(tau, v))
        .collect();
    let data_joint_j_per_kg: Vec<f64> = torques
        .data_nm_per_kg
        .iter()
        .zip(&torques.velocity)
        .map(|(tau, v)| work(tau, v))
        .collect();
    let model_total_j: f64 = model_joint_j.iter().sum();
    let data_total_j_per_kg: f64 = data_joint_j_per_kg.iter().sum();
    let model_total_j_per_kg = model_total_j / torques.body_mass_kg;
    WorkPerStep {
        joints: torques.joints.clone(),
        model_joint_j,
        model_total_j,
        model_total_j_per_kg,
        data_joint_j_per_kg,
        data_total_j_per_kg,
        ratio_to_data: model_total_j_per_kg / data_total_j_per_kg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::STANDARD_GRAVITY;

    #[test]
    fn integrate_rules() {
        let t = [0.0, 0.5, 1.0];
        let y = [1.0, 1.0, 1.0];
        assert!((integrate(&t, &y, WorkRule::Trapezoid) - 1.0).abs() < 1e-15);
        // The code's rule counts N + 1 rectangles of width T/N: 3 × 0.5.
        assert!((integrate(&t, &y, WorkRule::ThesisRectangles) - 1.5).abs() < 1e-15);
    }

    #[test]
    fn crutch_load_conventions() {
        let m = 71.953;
        let q2 = CrutchMagnitude::CoefficientTimesMass(THESIS_CRUTCH_COEFFICIENT)
            .newtons(m, STANDARD_GRAVITY);
        assert!((q2 - 107.9295).abs() < 1e-9);
        let w = CrutchMagnitude::FractionOfWeight(0.125).newtons(m, STANDARD_GRAVITY);
        assert!((w - 0.125 * m * STANDARD_GRAVITY).abs() < 1e-12);
    }

    #[test]
    fn thesis_timing_mirrors_the_swing_side() -> Result<(), InverseError> {
        let s = InverseStudy::with_options(InverseOptions {
            timing: Timing::Thesis,
            ..Default::default()
        })?;
        let (src, tt) = s.source("hip_flexion_l", 0.1);
        assert_eq!(src, "hip_flexion_r");
        assert!((tt - 0.7).abs() < 1e-12);
        let (src, tt) = s.source("pelvis_list", 0.1);
        assert_eq!(src, "pelvis_list");
        assert!((tt - 0.2).abs() < 1e-12);
        Ok(())
    }
}
