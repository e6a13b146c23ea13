//! The thesis's 6-DOF forward dynamics of single support (section 3.2, section 4.1, Appendix C
//! `FD_work_angled_crutch*.nb`), as a library: [`ForwardStudy`] → [`ForwardRun`].
//!
//! # Model
//!
//! Coordinates `z = (φ1, φ2, θ3, ψ3, φ4, φ5)` (stance shank and thigh angles, pelvic rotation and
//! obliquity, swing thigh and shank angles; [`COORDINATE_NAMES`]) drive the 12-joint gait
//! skeleton through the constant map `q = G·z + q0` (gait-model.md, "The thesis's two dynamic
//! models"): `st_ankle_flex = φ1`, `st_knee = φ2 − φ1`, `st_hip_flex = −φ2` (pelvic tilt held at
//! 0), `st_hip_add = ψ3`, `st_hip_rot = θ3`, `sw_hip_rot = −θ3`, `sw_hip_add = −ψ3`,
//! `sw_hip_flex = φ4`, `sw_knee = φ5 − φ4`, `lumbar_bend = ψ6` (the torso tilt, constant, in
//! `q0`), `st_ankle_add = lumbar_flex = 0`. The pelvis is then exactly `R_x(ψ3)·R_z(θ3)` (the
//! thesis's `C1`, which it linearises: eqs. 3.34–3.35; here the rotations are exact) and the
//! swing thigh is `R_y(φ4)` in the world's sagittal plane (the code's reading, eq. 3.36).
//!
//! Equations of motion, explicit-constraint form (RBDA §8.1, eq. 8.4 with a constant `G`):
//! `Gᵀ M(q) G · z̈ = Gᵀ (τ + Jᵀ F − C(q, q̇) q̇ − g(q))`, with `q̇ = G ż`, solved by Cholesky. `M` is
//! the CRBA mass matrix, `C q̇ + g` the RNEA bias, `Jᵀ F` the crutch force at the shoulder (eq.
//! 3.29: `Q = F · ∂r_crutch/∂z`). `Gᵀ τ` reproduces the thesis's generalized forces (eqs.
//! 3.46–3.60: `Q_φ1 = M1y − M2y`, `Q_φ2 = M2y − M3y`, `Q_θ3 = M3z`, `Q_ψ3 = M3x`,
//! `Q_φ4 = M4y − M5y`, `Q_φ5 = M5y`). `G` and the reduced solve are
//! `gait::coordinates::ThesisCoordinates` / `linear::LinearCoordinates`
//! (`forward_dynamics_ext`, the crutch as an external force at the shoulder).
//!
//! # Torque modes ([`TorqueMode`])
//!
//! * [`TorqueMode::NormalGaitMoments`] — the thesis: the joint torques are the measured
//!   normal-gait moments (N·m/kg × body mass) at the seven joints the thesis drives
//!   (`st_ankle_flex` M1y, `st_knee` M2y, `st_hip_flex` M3y, `st_hip_add` M3x, `st_hip_rot`
//!   M3z, `sw_hip_flex` M4y, `sw_knee` M5y). Open loop, the model falls: a footless 6-DOF model
//!   is not the body that produced the moments.
//! * [`TorqueMode::InverseDynamicsBaseline`] — not in the thesis: the baseline joint torques are
//!   this model's own inverse dynamics (RNEA on the tree) along the normal-gait 6-DOF
//!   trajectory, so the unperturbed run reproduces normal gait (to the integrator's tolerance,
//!   amplified by the model's instability); each case changes only its perturbation.
//!
//! # Perturbations ([`Perturbation`])
//!
//! Weakness is a per-joint strength scale (`strength`: joint name → factor multiplying that
//! joint's baseline torque; hip-abductor weakness is `st_hip_add`, ankle plantarflexor weakness
//! `st_ankle_flex`, …); torso tilt is `lumbar_bend = ψ6` (positive over the stance leg); hip
//! hiking adds to the initial obliquity ψ3(0); a crutch is a constant force at the shoulder
//! `CF·(0, −sin β, cos β)`.
//!
//! # Quirks of the thesis's code ([`CodeQuirks`])
//!
//! Each is a named switch, off by default (corrected physics); [`CodeQuirks::thesis_code`]
//! turns all on. See the field docs and docs/forward-dynamics.md.
//!
//! # Events
//!
//! A run starts at the beginning of single support from the normal-gait state and ends at the
//! end of single support, or earlier at a terminal [`StopEvents`] event: the swing toe (distal
//! end of the swing shank) reaching the floor, or the pelvis centre of mass falling below a
//! stated height. The toe-strike instant is always recorded, terminal or not.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::algorithms::{forward_kinematics, frame_point_jacobian, rnea};
use crate::gait::clinical::{segments_from_clinical, ClinicalAngles, Jet, SkeletonJoints};
use crate::gait::coordinates::{SwingLegReading, ThesisCoordinates};
use crate::gait::data::{DataError, NormalGait};
use crate::gait::metrics::{run_metrics, RunMetrics};
use crate::gait::skeleton::{SkeletonError, SkeletonParameters};
use crate::gait::trajectory::{FourierSeries, TrajectoryError, THESIS_HARMONICS};
use crate::integrate::{self, Direction, Event, IntegrateError, Status};
use crate::linear::LinearData;
use crate::model::{Data, FrameId, Model};

/// Names of the six coordinates `z`, in order (the thesis's `{phi1, phi2, theta3, psi3, phi4,
/// phi5}` of `NDSolve`).
pub const COORDINATE_NAMES: [&str; 6] = ["phi1", "phi2", "theta3", "psi3", "phi4", "phi5"];

/// The seven joints whose measured moments drive the thesis's model (M1y, M2y, M3y, M3x, M3z,
/// M4y, M5y of Appendix C's `Forces`).
pub const THESIS_DRIVEN_JOINTS: [&str; 7] = [
    "st_ankle_flex",
    "st_knee",
    "st_hip_flex",
    "st_hip_add",
    "st_hip_rot",
    "sw_hip_flex",
    "sw_knee",
];

/// Standard gravity used for the crutch load fraction of body weight, m/s².
pub const G_ACCEL: f64 = 9.81;

/// Errors of the forward-dynamics studies.
#[derive(Debug, thiserror::Error)]
pub enum ForwardError {
    /// The normal-gait data could not be loaded or converted.
    #[error("normal-gait data: {0}")]
    Data(#[from] DataError),
    /// A Fourier fit of a reference curve failed.
    #[error("Fourier fit of {what}: {source}")]
    Fit {
        /// The curve.
        what: String,
        /// The fit's error.
        source: TrajectoryError,
    },
    /// The engine failed (model building or an algorithm).
    #[error("engine: {0}")]
    Engine(#[from] crate::error::Error),
    /// The skeleton parameters are not physical.
    #[error("skeleton parameters: {0}")]
    Skeleton(#[from] SkeletonError),
    /// A study parameter is out of its domain.
    #[error("invalid study parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// The strength map names a joint the model does not have.
    #[error("strength map names unknown joint `{name}` (joints: {known})")]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The model's joints.
        known: String,
    },
    /// The integrator rejected its input (nothing was integrated).
    #[error("integrator input: {0}")]
    Integrator(String),
    /// A distance query failed.
    #[error("distance query between {what}: unsupported shapes")]
    Distance {
        /// The pair of shapes.
        what: &'static str,
    },
}

/// Where the baseline joint torques come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TorqueMode {
    /// The measured normal-gait moments at the thesis's seven joints (the thesis).
    NormalGaitMoments,
    /// This model's own inverse dynamics along the normal-gait 6-DOF trajectory.
    InverseDynamicsBaseline,
}

/// The time base of single support.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Timing {
    /// The subject's events: the 1.2317 s cycle; single support from opposite toe-off (0.176)
    /// to opposite heel strike (0.509), ≈ 0.41 s; both legs' curves from their own data.
    SubjectEvents,
    /// The thesis's timing (Appendix C): a 1 s cycle, stance curves at `t + 0.1`, swing curves
    /// at `t + 0.6`, single support `0 ≤ t ≤ 0.4`; the swing leg is the stance (right) leg's
    /// curve half a cycle later, as the thesis had one leg's curves.
    Thesis,
}

/// A contralateral crutch: a constant force at the swing-side shoulder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Crutch {
    /// Load as a fraction of body weight (0.15 = 15 % BW).
    pub load_fraction_bw: f64,
    /// Angle β of the force from vertical in the frontal plane, rad: force
    /// `CF·(0, −sin β, cos β)` (pushes up and toward the stance side).
    pub angle_rad: f64,
}

/// What a case changes relative to the baseline.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Perturbation {
    /// Per-joint strength scale: joint name → factor on that joint's baseline torque (missing
    /// joints: 1). Hip abductors: `st_hip_add`; ankle plantar/dorsiflexors: `st_ankle_flex`;
    /// stance knee: `st_knee`.
    pub strength: BTreeMap<String, f64>,
    /// Torso tilt ψ6 over the stance leg (lumbar_bend), rad.
    pub torso_tilt_rad: f64,
    /// Added to the initial pelvic obliquity ψ3(0) (hip hiking), rad.
    pub initial_obliquity_rad: f64,
    /// Optional contralateral crutch.
    pub crutch: Option<Crutch>,
}

impl Perturbation {
    /// No perturbation.
    pub fn none() -> Self {
        Self::default()
    }

    /// This perturbation with joint `joint`'s strength set to `scale`.
    pub fn with_strength(mut self, joint: &str, scale: f64) -> Self {
        self.strength.insert(joint.to_string(), scale);
        self
    }

    /// This perturbation with the stance hip abductors (`st_hip_add`) at `scale`.
    pub fn with_hip_abductor_strength(self, scale: f64) -> Self {
        self.with_strength("st_hip_add", scale)
    }

    /// This perturbation with torso tilt `rad`.
    pub fn with_torso_tilt(mut self, rad: f64) -> Self {
        self.torso_tilt_rad = rad;
        self
    }

    /// This perturbation with initial obliquity offset `rad`.
    pub fn with_initial_obliquity(mut self, rad: f64) -> Self {
        self.initial_obliquity_rad = rad;
        self
    }

    /// This perturbation with a crutch.
    pub fn with_crutch(mut self, load_fraction_bw: f64, angle_rad: f64) -> Self {
        self.crutch = Some(Crutch {
            load_fraction_bw,
            angle_rad,
        });
        self
    }
}

/// The quirks of the thesis's Appendix C code, each reproducible on purpose. `Default` (all
/// `false`) is corrected physics; [`CodeQuirks::thesis_code`] reproduces the code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct CodeQuirks {
    /// The code sets `M2y → −BW·TorqueKFST` and `M5y → −BW·TorqueKFSW`: the same sign for both
    /// knees, though knee flexion is `φ1 − φ2` on the stance side and `φ5 − φ4` on the swing
    /// side, so the signs must be opposite. The code's own power terms
    /// (`TorqueKFST (φ1′ − φ2′)`) take the moment as flexor-positive, which makes the stance
    /// knee right and the swing knee wrong: this switch flips the swing knee torque
    /// (NormalGaitMoments mode only; ID torques have no sign convention to get wrong).
    pub same_sign_knees: bool,
    /// The code writes the crutch force as `Coeff·BW` with BW a mass (`Coeff = 1.5` for "15 %",
    /// 1.5 × 71.953 N ≈ 15.3 % of body weight): `g` taken as 10 m/s². With this switch the force
    /// magnitude is `10·f·m` N for a load fraction `f`, instead of `f·m·g`.
    pub crutch_force_mass_not_weight: bool,
    /// The code's work sum uses `φ4′` (swing thigh) where `φ2′` (stance thigh) is meant in the
    /// stance hip power `−TorqueHFST·φ2′`.
    pub work_phi4_for_stance_hip: bool,
    /// The code's work sum applies the full normal abductor torque `TorqueHAST·ψ3′` even when the
    /// abductors are weakened or paralysed.
    pub work_full_abductor_torque: bool,
    /// The code's work sum is a 101-point rectangle sum over 0.3 s (`steps = 100; time = 0.3`:
    /// `Σ_{n=0..100} |P(0.003 n)|·0.003`, i.e. 0.303 s) of the 0.4 s, times 72 kg instead of
    /// the body mass. When this is on, [`RunMetrics::work_j`] is that sum (truncated at the run's
    /// end if it stops before 0.3 s).
    pub work_riemann_0_3s: bool,
}

impl CodeQuirks {
    /// Corrected physics (all quirks off).
    pub fn corrected() -> Self {
        Self::default()
    }

    /// Every quirk of the thesis's code on.
    pub fn thesis_code() -> Self {
        Self {
            same_sign_knees: true,
            crutch_force_mass_not_weight: true,
            work_phi4_for_stance_hip: true,
            work_full_abductor_torque: true,
            work_riemann_0_3s: true,
        }
    }
}

/// Terminal events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StopEvents {
    /// Stop when the swing toe reaches the floor (z = 0, falling). Recorded in any case.
    pub toe_strike: bool,
    /// Stop when the pelvis COM falls below this height, m (`None`: never).
    pub pelvis_min_height_m: Option<f64>,
}

impl Default for StopEvents {
    /// Toe strike, and the pelvis below 0.6 m (the stance hip is ≈ 0.85 m high standing).
    fn default() -> Self {
        Self {
            toe_strike: true,
            pelvis_min_height_m: Some(0.6),
        }
    }
}

/// Integrator settings (Dormand–Prince 5(4), `crate::integrate`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (rad, rad/s).
    pub atol: f64,
    /// Largest step, s (bounds the step so events are not stepped over).
    pub max_step: f64,
}

impl Default for Tolerances {
    /// `rtol = 1e-9`, `atol = 1e-10`, `max_step = 2 ms`.
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-10,
            max_step: 2e-3,
        }
    }
}

/// Capsule radii of the leg segments for the clearance queries, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CapsuleRadii {
    /// Thigh capsule radius.
    pub thigh: f64,
    /// Shank capsule radius.
    pub shank: f64,
}

impl Default for CapsuleRadii {
    /// Thigh 0.06 m, shank 0.04 m (a lean adult).
    fn default() -> Self {
        Self {
            thigh: 0.06,
            shank: 0.04,
        }
    }
}

/// One forward-dynamics case.
#[derive(Debug, Clone, PartialEq)]
pub struct ForwardStudy {
    /// A label for tables and plots.
    pub label: String,
    /// Segment parameters (the thesis's by default).
    pub params: SkeletonParameters,
    /// Baseline torques.
    pub torque_mode: TorqueMode,
    /// Time base.
    pub timing: Timing,
    /// The case's perturbation.
    pub perturbation: Perturbation,
    /// The thesis code's quirks to reproduce.
    pub quirks: CodeQuirks,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
    /// Terminal events.
    pub stop: StopEvents,
    /// Length of the fixed early window over which cases are also compared, s.
    pub early_window_s: f64,
    /// Spacing of the output samples, s (dense output).
    pub sample_dt: f64,
    /// Capsule radii for the clearances.
    pub capsules: CapsuleRadii,
    /// Optional horizon shorter than single support, s (`None`: the whole single support).
    pub horizon_s: Option<f64>,
    /// Swing-leg reading of the 6-DOF map (default: the code's, swing leg in the sagittal
    /// plane). With `PerpendicularToPelvis` the reference φ4, φ5 (absolute angles) are used as
    /// pelvis-relative angles, an approximation of the order of the pelvic angles.
    pub swing_leg: SwingLegReading,
}

impl Default for ForwardStudy {
    fn default() -> Self {
        Self {
            label: String::from("normal"),
            params: SkeletonParameters::thesis(),
            torque_mode: TorqueMode::NormalGaitMoments,
            timing: Timing::SubjectEvents,
            perturbation: Perturbation::none(),
            quirks: CodeQuirks::corrected(),
            tolerances: Tolerances::default(),
            stop: StopEvents::default(),
            early_window_s: 0.15,
            sample_dt: 1e-3,
            capsules: CapsuleRadii::default(),
            horizon_s: None,
            swing_leg: SwingLegReading::SagittalSwingLeg,
        }
    }
}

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
    /// Coordinates `z` ([`COORDINATE_NAMES`]), rad.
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
    /// capsules, m (0 when they touch), from parry3d.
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

// ---------------------------------------------------------------------------------------------
// Normal-gait reference curves
// ---------------------------------------------------------------------------------------------

/// The normal-gait reference on the 6-DOF coordinates and the measured joint moments, as 5-harmonic
/// Fourier series of the cycle fraction (the thesis's `Fit[…, CurveParams, t]`), evaluated on a
/// [`Timing`]'s run time.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalGaitReference {
    timing: Timing,
    cycle_s: f64,
    stance_c0: f64,
    swing_c0: f64,
    single_support_s: f64,
    /// φ1, φ2, θ3, ψ3 (stance phase) then φ4, φ5 (swing phase).
    z: [FourierSeries; 6],
    /// Torques, N·m/kg, per skeleton joint (SkeletonJoints order); `None` = not driven.
    torque: Vec<Option<(FourierSeries, bool)>>,
}

fn sagittal_angle(r: &nalgebra::Matrix3<f64>) -> f64 {
    // Angle from vertical of the segment's +z axis (distal → proximal joint), positive forward:
    // φ = atan2(u_x, u_z) (eqs. 3.2, 3.4; the swing side's eqs. 3.8, 3.9 have the same sense).
    r[(0, 2)].atan2(r[(2, 2)])
}

impl NormalGaitReference {
    /// Fits the reference from the stride for a timing.
    pub fn new(gait: &NormalGait, timing: Timing) -> Result<Self, ForwardError> {
        let mut cyc = Vec::new();
        // Per sample: right shank, right thigh, pelvis rotation, obliquity, left thigh, left shank.
        let mut cols: [Vec<f64>; 6] = Default::default();
        let mut tq: Vec<Vec<f64>> = vec![Vec::new(); 12];
        for i in 0..gait.len() {
            let c = gait.angles[i].cycle;
            if !(0.0..1.0).contains(&c) {
                continue;
            }
            let clin: ClinicalAngles = gait.clinical(i)?;
            let seg = segments_from_clinical(&ClinicalAngles::<Jet>::constant(&clin));
            cyc.push(c);
            cols[0].push(sagittal_angle(&seg.stance_shank.value()));
            cols[1].push(sagittal_angle(&seg.stance_thigh.value()));
            cols[2].push(clin.pelvis_rotation);
            cols[3].push(clin.pelvis_obliquity);
            cols[4].push(sagittal_angle(&seg.swing_thigh.value()));
            cols[5].push(sagittal_angle(&seg.swing_shank.value()));
            let m = gait.skeleton_moments(i)?.to_array();
            for (j, v) in m.iter().enumerate() {
                tq[j].push(*v);
            }
        }
        let fit = |what: &str, v: &[f64]| {
            FourierSeries::fit(&cyc, v, 1.0, THESIS_HARMONICS).map_err(|source| ForwardError::Fit {
                what: what.to_string(),
                source,
            })
        };
        let names = SkeletonJoints::<f64>::NAMES;
        let idx = |n: &str| names.iter().position(|x| *x == n).unwrap_or(0);
        let (phi1, phi2) = (fit("phi1", &cols[0])?, fit("phi2", &cols[1])?);
        let (th3, ps3) = (fit("theta3", &cols[2])?, fit("psi3", &cols[3])?);
        let mut torque: Vec<Option<(FourierSeries, bool)>> = vec![None; 12];
        let (z, cycle_s, stance_c0, swing_c0, single_support_s) = match timing {
            Timing::SubjectEvents => {
                let ev = gait.events;
                let z = [
                    phi1,
                    phi2,
                    th3,
                    ps3,
                    fit("phi4", &cols[4])?,
                    fit("phi5", &cols[5])?,
                ];
                for n in THESIS_DRIVEN_JOINTS {
                    let swing = n.starts_with("sw_");
                    torque[idx(n)] = Some((fit(n, &tq[idx(n)])?, swing));
                }
                (
                    z,
                    ev.cycle_time_s,
                    ev.left_toe_off,
                    ev.left_toe_off,
                    ev.single_support_s(),
                )
            }
            Timing::Thesis => {
                // One leg's curves for both (Appendix C): the swing leg is the right leg half a
                // cycle later, φ4 ≡ right thigh angle, φ5 ≡ right shank angle; its hip and knee
                // torques are the right leg's with the child body swapped (τ_sw = −τ_st).
                let z = [
                    phi1.clone(),
                    phi2.clone(),
                    th3,
                    ps3,
                    fit("phi4 (right thigh)", &cols[1])?,
                    fit("phi5 (right shank)", &cols[0])?,
                ];
                for n in THESIS_DRIVEN_JOINTS {
                    let s = if let Some(st) = n.strip_prefix("sw_") {
                        let src = if st == "knee" {
                            "st_knee"
                        } else {
                            "st_hip_flex"
                        };
                        Some((fit(n, &tq[idx(src)])?.scaled(-1.0), true))
                    } else {
                        Some((fit(n, &tq[idx(n)])?, false))
                    };
                    torque[idx(n)] = s;
                }
                (z, 1.0, 0.1, 0.6, 0.4)
            }
        };
        Ok(Self {
            timing,
            cycle_s,
            stance_c0,
            swing_c0,
            single_support_s,
            z,
            torque,
        })
    }

    /// The timing.
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// Duration of single support, s.
    pub fn single_support_s(&self) -> f64 {
        self.single_support_s
    }

    /// Cycle duration of the time base, s.
    pub fn cycle_s(&self) -> f64 {
        self.cycle_s
    }

    fn cycle(&self, t: f64, swing: bool) -> f64 {
        (if swing { self.swing_c0 } else { self.stance_c0 }) + t / self.cycle_s
    }

    /// Reference `(z, ż, z̈)` at run time `t`.
    pub fn state(&self, t: f64) -> ([f64; 6], [f64; 6], [f64; 6]) {
        let mut z = [0.0; 6];
        let mut zd = [0.0; 6];
        let mut zdd = [0.0; 6];
        for k in 0..6 {
            let (v, d, dd) = self.z[k].eval(self.cycle(t, k >= 4));
            z[k] = v;
            zd[k] = d / self.cycle_s;
            zdd[k] = dd / (self.cycle_s * self.cycle_s);
        }
        (z, zd, zdd)
    }

    /// Measured joint moments at run time `t`, N·m/kg, in [`SkeletonJoints`] order (0 for the
    /// joints the thesis does not drive).
    pub fn moments_per_kg(&self, t: f64) -> [f64; 12] {
        let mut m = [0.0; 12];
        for (j, s) in self.torque.iter().enumerate() {
            if let Some((f, swing)) = s {
                m[j] = f.value(self.cycle(t, *swing));
            }
        }
        m
    }
}

// ---------------------------------------------------------------------------------------------
// The reduced model
// ---------------------------------------------------------------------------------------------

/// Joint indices of the skeleton in the model.
#[derive(Debug, Clone, Copy)]
struct Ix {
    st_hip_flex: usize,
    st_hip_add: usize,
    sw_knee: usize,
    lumbar_bend: usize,
}

/// The 6-DOF map `q = G z + q0` on a skeleton model, with the frames it needs.
#[derive(Debug, Clone)]
pub struct ThesisMap {
    model: Model,
    reading: SwingLegReading,
    g: DMatrix<f64>,
    ix: Ix,
    /// Model joint index of each [`SkeletonJoints`] field.
    skel_to_model: [usize; 12],
    shoulder: FrameId,
    toe: FrameId,
    f_shank: FrameId,
    f_thigh: FrameId,
    f_pelvis: FrameId,
    f_sw_thigh: FrameId,
    f_sw_shank: FrameId,
    pelvis_com: Vector3<f64>,
}

impl ThesisMap {
    /// Builds the skeleton model from the parameters and the map for a swing-leg reading
    /// (`G` is `gait::coordinates::ThesisCoordinates`'s).
    pub fn new(
        params: &SkeletonParameters,
        reading: SwingLegReading,
    ) -> Result<Self, ForwardError> {
        params.validate()?;
        let model = Model::from_urdf_str(&params.to_urdf())?;
        let j = |n: &str| model.joint_index(n);
        let ix = Ix {
            st_hip_flex: j("st_hip_flex")?,
            st_hip_add: j("st_hip_add")?,
            sw_knee: j("sw_knee")?,
            lumbar_bend: j("lumbar_bend")?,
        };
        let mut skel_to_model = [0usize; 12];
        for (k, n) in SkeletonJoints::<f64>::NAMES.iter().enumerate() {
            skel_to_model[k] = j(n)?;
        }
        let g = ThesisCoordinates::new(&model, reading, 0.0)?
            .linear()
            .g()
            .clone();
        let f = |n: &str| model.frame_id(n);
        Ok(Self {
            reading,
            shoulder: f("shoulder")?,
            toe: f("swing_toe")?,
            f_shank: f("stance_shank")?,
            f_thigh: f("stance_thigh")?,
            f_pelvis: f("pelvis")?,
            f_sw_thigh: f("swing_thigh")?,
            f_sw_shank: f("swing_shank")?,
            pelvis_com: Vector3::new(0.0, params.pelvis.com_offset(), 0.0),
            g,
            ix,
            skel_to_model,
            model,
        })
    }

    /// The skeleton model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The swing-leg reading.
    pub fn reading(&self) -> SwingLegReading {
        self.reading
    }

    /// The linear coordinates (reduced dynamics of `gait_dyn::linear`) for a torso tilt.
    pub fn coordinates(&self, torso_tilt: f64) -> Result<ThesisCoordinates, ForwardError> {
        Ok(ThesisCoordinates::new(
            &self.model,
            self.reading,
            torso_tilt,
        )?)
    }

    /// `G` (nv × 6).
    pub fn g(&self) -> &DMatrix<f64> {
        &self.g
    }

    /// `q0` for a torso tilt ψ6.
    pub fn q0(&self, torso_tilt: f64) -> DVector<f64> {
        let mut q0 = DVector::zeros(self.model.nv());
        q0[self.ix.lumbar_bend] = torso_tilt;
        q0
    }

    /// `q = G z + q0`.
    pub fn q(&self, z: &[f64], q0: &DVector<f64>) -> DVector<f64> {
        &self.g * DVector::from_column_slice(z) + q0
    }

    /// `q̇ = G ż`.
    pub fn qd(&self, zd: &[f64]) -> DVector<f64> {
        &self.g * DVector::from_column_slice(zd)
    }

    /// Shoulder frame (crutch force point).
    pub fn shoulder(&self) -> FrameId {
        self.shoulder
    }

    /// Swing toe frame.
    pub fn toe(&self) -> FrameId {
        self.toe
    }

    /// Generalized force of a world force `f` at the shoulder: `Gᵀ Jᵀ f` (eq. 3.29).
    pub fn crutch_generalized_force(
        &self,
        data: &mut Data,
        q: &DVector<f64>,
        f: &Vector3<f64>,
    ) -> Result<DVector<f64>, ForwardError> {
        let j = frame_point_jacobian(
            &self.model,
            data,
            q.as_slice(),
            self.shoulder,
            &Vector3::zeros(),
        )?;
        Ok(self.g.transpose() * (j.transpose() * f))
    }
}

// ---------------------------------------------------------------------------------------------
// Running a study
// ---------------------------------------------------------------------------------------------

struct Case<'a> {
    map: &'a ThesisMap,
    coords: ThesisCoordinates,
    reference: &'a NormalGaitReference,
    mode: TorqueMode,
    strength: DVector<f64>,
    q0: DVector<f64>,
    q0_base: DVector<f64>,
    crutch: Option<Vector3<f64>>,
    mass: f64,
    flip_swing_knee: bool,
}

impl Case<'_> {
    /// Baseline joint torques at `t` (model joint order), N·m.
    fn baseline(&self, data: &mut Data, t: f64) -> Result<DVector<f64>, ForwardError> {
        let n = self.map.model.nv();
        match self.mode {
            TorqueMode::NormalGaitMoments => {
                let m = self.reference.moments_per_kg(t);
                let mut tau = DVector::zeros(n);
                for (k, &v) in m.iter().enumerate() {
                    tau[self.map.skel_to_model[k]] = v * self.mass;
                }
                if self.flip_swing_knee {
                    tau[self.map.ix.sw_knee] = -tau[self.map.ix.sw_knee];
                }
                Ok(tau)
            }
            TorqueMode::InverseDynamicsBaseline => {
                let (z, zd, zdd) = self.reference.state(t);
                let q = self.map.q(&z, &self.q0_base);
                let v = self.map.qd(&zd);
                let a = self.map.qd(&zdd);
                Ok(DVector::from_column_slice(rnea(
                    &self.map.model,
                    data,
                    q.as_slice(),
                    v.as_slice(),
                    a.as_slice(),
                )?))
            }
        }
    }

    /// `Gᵀ M G z̈ = Gᵀ(τ − C q̇ − g + Jᵀ F)` by `LinearCoordinates::forward_dynamics_ext`
    /// (Cholesky; RBDA §8.1).
    fn rhs(
        &self,
        data: &mut Data,
        ld: &mut LinearData,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> Result<(), ForwardError> {
        let (z, zd) = y.split_at(6);
        let base = self.baseline(data, t)?;
        let tau = base.component_mul(&self.strength);
        let tau_z = self.coords.generalized_forces(tau.as_slice())?;
        let fext: Vec<_> = self
            .crutch
            .iter()
            .map(|f| self.coords.crutch_force(*f))
            .collect();
        self.coords
            .linear()
            .forward_dynamics_into(ld, z, zd, &tau_z, &fext, &mut dy[6..])?;
        dy[..6].copy_from_slice(zd);
        Ok(())
    }

    fn sample(
        &self,
        data: &mut Data,
        t: f64,
        y: &[f64],
        radii: &CapsuleRadii,
    ) -> Result<Sample, ForwardError> {
        let (z, zd) = y.split_at(6);
        let q = self.map.q(z, &self.q0);
        let qd = self.map.qd(zd);
        let base = self.baseline(data, t)?;
        let tau = base.component_mul(&self.strength);
        forward_kinematics(&self.map.model, data, q.as_slice())?;
        let p = |f: FrameId| data.frame_position(f);
        let ankle = p(self.map.f_shank);
        let knee = p(self.map.f_thigh);
        let hip = p(self.map.f_pelvis);
        let sw_hip = p(self.map.f_sw_thigh);
        let sw_knee = p(self.map.f_sw_shank);
        let toe = p(self.map.toe);
        let pelvis = data.frame_placement(self.map.f_pelvis) * Point3::from(self.map.pelvis_com);
        let (d, d_axis) = leg_distance(
            [ankle, knee, hip],
            [sw_hip, sw_knee, toe],
            radii.thigh,
            radii.shank,
        )?;
        let (z_ref, _, _) = self.reference.state(t);
        let arr = |s: &[f64]| {
            let mut a = [0.0; 6];
            a.copy_from_slice(s);
            a
        };
        Ok(Sample {
            t,
            z: arr(z),
            zd: arr(zd),
            z_ref,
            q: q.as_slice().to_vec(),
            qd: qd.as_slice().to_vec(),
            tau: tau.as_slice().to_vec(),
            tau_base: base.as_slice().to_vec(),
            pelvis_height: pelvis.z,
            pelvis: [pelvis.x, pelvis.y, pelvis.z],
            toe: [toe.x, toe.y, toe.z],
            toe_height: toe.z,
            swing_ground_clearance: sw_knee.z.min(toe.z) - radii.shank,
            leg_distance: d,
            leg_axis_distance: d_axis,
            stance_knee_flexion: z[0] - z[1],
        })
    }
}

/// Smallest distance between the swing leg (thigh `sw[0]→sw[1]`, shank `sw[1]→sw[2]`) and the
/// stance leg (shank `st[0]→st[1]`, thigh `st[1]→st[2]`) as capsules, and between their centre
/// lines, with parry3d's distance query.
pub fn leg_distance(
    st: [Vector3<f64>; 3],
    sw: [Vector3<f64>; 3],
    thigh_radius: f64,
    shank_radius: f64,
) -> Result<(f64, f64), ForwardError> {
    use parry3d_f64::query::distance;
    use parry3d_f64::shape::Capsule;
    let id = Isometry3::identity();
    let cap = |a: Vector3<f64>, b: Vector3<f64>, r: f64| Capsule::new(a.into(), b.into(), r);
    let stance = [(st[0], st[1], shank_radius), (st[1], st[2], thigh_radius)];
    let swing = [(sw[0], sw[1], thigh_radius), (sw[1], sw[2], shank_radius)];
    let mut best = f64::INFINITY;
    let mut best_axis = f64::INFINITY;
    for &(a, b, r) in &stance {
        for &(c, d, s) in &swing {
            let x = distance(&id, &cap(a, b, r), &id, &cap(c, d, s)).map_err(|_| {
                ForwardError::Distance {
                    what: "leg capsules",
                }
            })?;
            let y = distance(&id, &cap(a, b, 0.0), &id, &cap(c, d, 0.0)).map_err(|_| {
                ForwardError::Distance {
                    what: "leg centre lines",
                }
            })?;
            best = best.min(x);
            best_axis = best_axis.min(y);
        }
    }
    Ok((best, best_axis))
}

fn check(name: &str, value: f64, ok: bool, reason: &str) -> Result<(), ForwardError> {
    if ok {
        Ok(())
    } else {
        Err(ForwardError::InvalidParameter {
            name: name.to_string(),
            value,
            reason: reason.to_string(),
        })
    }
}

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
    pub fn run(&self) -> Result<ForwardRun, ForwardError> {
        let gait = NormalGait::embedded()?;
        let reference = NormalGaitReference::new(&gait, self.timing)?;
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
                "crutch.load_fraction_bw",
                c.load_fraction_bw,
                c.load_fraction_bw.is_finite() && (0.0..=2.0).contains(&c.load_fraction_bw),
                "must be in [0, 2]",
            )?;
            check(
                "crutch.angle_rad",
                c.angle_rad,
                c.angle_rad.is_finite() && c.angle_rad.abs() < 1.5,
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
    pub fn run_with(&self, reference: &NormalGaitReference) -> Result<ForwardRun, ForwardError> {
        self.validate()?;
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
                10.0 * c.load_fraction_bw * mass
            } else {
                c.load_fraction_bw * mass * G_ACCEL
            };
            magnitude * Vector3::new(0.0, -c.angle_rad.sin(), c.angle_rad.cos())
        });
        let case = Case {
            map: &map,
            coords: map.coordinates(self.perturbation.torso_tilt_rad)?,
            reference,
            mode: self.torque_mode,
            strength,
            q0: map.q0(self.perturbation.torso_tilt_rad),
            q0_base: map.q0(0.0),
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
            let q = map.q(&y[..6], &case.q0);
            let mut d = ev_data.borrow_mut();
            match forward_kinematics(model, &mut d, q.as_slice()) {
                Ok(()) => d.frame_position(map.toe).z,
                Err(_) => f64::NAN,
            }
        };
        let pelvis_h = |_t: f64, y: &[f64]| -> f64 {
            let q = map.q(&y[..6], &case.q0);
            let mut d = ev_data.borrow_mut();
            match forward_kinematics(model, &mut d, q.as_slice()) {
                Ok(()) => (d.frame_placement(map.f_pelvis) * Point3::from(map.pelvis_com)).z,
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
        for (i, &t) in sol.output_times().iter().enumerate() {
            samples.push(case.sample(&mut data, t, sol.output_state(i), &self.capsules)?);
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

/// Joint indices the metrics need (model joint order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricJoints {
    /// `st_hip_flex`.
    pub st_hip_flex: usize,
    /// `st_hip_add`.
    pub st_hip_add: usize,
}

fn map_indices(map: &ThesisMap) -> MetricJoints {
    MetricJoints {
        st_hip_flex: map.ix.st_hip_flex,
        st_hip_add: map.ix.st_hip_add,
    }
}

/// Runs many studies in parallel (rayon), calling `progress(done, total)` after each; the
/// reference fits are made once per timing. Results are in the order of `studies`.
pub fn run_all(
    studies: &[ForwardStudy],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Result<ForwardRun, ForwardError>> {
    let refs = NormalGait::embedded().map(|gait| {
        (
            NormalGaitReference::new(&gait, Timing::SubjectEvents),
            NormalGaitReference::new(&gait, Timing::Thesis),
        )
    });
    let done = AtomicUsize::new(0);
    let total = studies.len();
    studies
        .par_iter()
        .map(|s| {
            let r = match &refs {
                Err(e) => Err(ForwardError::Integrator(format!(
                    "normal-gait data could not be loaded: {e}"
                ))),
                Ok((a, b)) => {
                    let reference = match s.timing {
                        Timing::SubjectEvents => a,
                        Timing::Thesis => b,
                    };
                    match reference {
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
pub fn compare_baselines(
    params: &SkeletonParameters,
    timing: Timing,
    n: usize,
) -> Result<Vec<BaselineComparison>, ForwardError> {
    let gait = NormalGait::embedded()?;
    let reference = NormalGaitReference::new(&gait, timing)?;
    let map = ThesisMap::new(params, SwingLegReading::SagittalSwingLeg)?;
    let nv = map.model.nv();
    let mut case = Case {
        map: &map,
        coords: map.coordinates(0.0)?,
        reference: &reference,
        mode: TorqueMode::NormalGaitMoments,
        strength: DVector::from_element(nv, 1.0),
        q0: map.q0(0.0),
        q0_base: map.q0(0.0),
        crutch: None,
        mass: params.total_mass(),
        flip_swing_knee: false,
    };
    let mut data = map.model.data();
    let gt = map.g.transpose();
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
