//! A study's configuration: coordinates, torque modes, perturbations, code quirks, stop events,
//! tolerances.

use crate::gait::data::Timing;
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::gait::statics::CrutchLoad;

use crate::gait::coordinates::SwingLegReading;
use crate::gait::data::DataError;
use crate::gait::skeleton::{SkeletonError, SkeletonParameters};
use crate::signal::TrajectoryError;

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

/// Errors of the forward-dynamics studies.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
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
    /// The skeleton's URDF could not be loaded.
    #[error("skeleton model: {0}")]
    Load(Box<crate::io::LoadError>),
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
}

impl From<crate::io::LoadError> for ForwardError {
    fn from(e: crate::io::LoadError) -> Self {
        ForwardError::Load(Box::new(e))
    }
}

/// Where the baseline joint torques come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TorqueMode {
    /// The measured normal-gait moments at the thesis's seven joints (the thesis).
    NormalGaitMoments,
    /// This model's own inverse dynamics along the normal-gait 6-DOF trajectory.
    InverseDynamicsBaseline,
}

/// How the measured stance-hip moment becomes the `st_hip_rot` torque (conjugate to θ3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum HipRotationTorque {
    /// OpenSim's whole hip moment vector (flexion, adduction and rotation moments together)
    /// projected on the skeleton's `st_hip_rot` axis at the measured pose (power-conserving;
    /// `gait::data::OpenSimToSkeleton::moments`). The library's default.
    #[default]
    ProjectedHipMoment,
    /// The hip-rotation moment alone (`−hip_rotation_r_moment`, the sign that makes both readings
    /// agree at the neutral pose), as the thesis's code does (`M3z = BW·TorqueHRST`).
    HipRotationMoment,
}

/// Which measured angle is the reference θ3 (initial condition and plotted normal curve).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Theta3Reading {
    /// The pelvis's rotation in the world (OpenSim `pelvis_rotation`, after its ≈ 4° tilt in the
    /// tilt–list–rotation sequence). The library's default.
    #[default]
    PelvisRotation,
    /// Minus the stance hip's rotation (pelvis relative to the femur), as the thesis's code does
    /// (`HRST = −HR`).
    MinusHipRotation,
}

/// How the OpenSim stride is read into the 6-DOF reference: the conventions that change the
/// numbers of the hip-rotation coordinate θ3 (docs/forward-dynamics.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct DataReading {
    /// The torque on θ3.
    pub hip_rotation_torque: HipRotationTorque,
    /// The reference θ3.
    pub theta3: Theta3Reading,
}

impl DataReading {
    /// The thesis code's reading: the hip-rotation moment on θ3 and θ3 = −hip rotation.
    pub fn thesis_code() -> Self {
        Self {
            hip_rotation_torque: HipRotationTorque::HipRotationMoment,
            theta3: Theta3Reading::MinusHipRotation,
        }
    }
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
    /// Optional contralateral crutch: a constant force at the swing-side shoulder,
    /// `CF·(0, −sin β, cos β)` (pushes up and toward the stance side).
    pub crutch: Option<CrutchLoad>,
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
        self.crutch = Some(CrutchLoad::angled(load_fraction_bw, angle_rad));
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
    /// the body mass. When this is on, [`RunMetrics::work_j`](super::metrics::RunMetrics::work_j) is that sum (truncated at the run's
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
    /// How the stride is read into the reference θ3 and its torque (default: the library's
    /// projected moment and world pelvis rotation).
    pub reading: DataReading,
}

impl Default for ForwardStudy {
    fn default() -> Self {
        Self {
            label: String::from("normal"),
            params: SkeletonParameters::thesis(),
            torque_mode: TorqueMode::NormalGaitMoments,
            timing: Timing::DataEvents,
            perturbation: Perturbation::none(),
            quirks: CodeQuirks::corrected(),
            tolerances: Tolerances::default(),
            stop: StopEvents::default(),
            early_window_s: 0.15,
            sample_dt: 1e-3,
            capsules: CapsuleRadii::default(),
            horizon_s: None,
            swing_leg: SwingLegReading::SagittalSwingLeg,
            reading: DataReading::default(),
        }
    }
}
