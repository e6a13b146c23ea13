//! The thesis's 6-DOF forward-dynamics coordinates (section 3.2) as linear coordinates on the
//! 12-joint gait skeleton.
//!
//! `z = (φ1, φ2, θ3, ψ3, φ4, φ5)`: stance shank and thigh angles from the vertical in the
//! sagittal plane, pelvic rotation and obliquity, swing thigh and shank angles. The thesis
//! holds the leg-plane tilts ψ1 = ψ4 = 0 and pelvic tilt φ3 = 0, and fixes the torso tilt ψ6
//! (0 in its runs; a parameter here). In joint terms `q = G·z + q0` with a constant `G`
//! (see `docs/coordinates.md`):
//!
//! | joint | code reading (default) | text reading |
//! |---|---|---|
//! | st_ankle_flex | φ1 | φ1 |
//! | st_ankle_add | 0 (ψ1) | 0 |
//! | st_knee | φ2 − φ1 | φ2 − φ1 |
//! | st_hip_flex | −φ2 (tilt φ3 = 0) | −φ2 |
//! | st_hip_add | ψ3 | ψ3 |
//! | st_hip_rot | θ3 | θ3 |
//! | sw_hip_rot | −θ3 | 0 |
//! | sw_hip_add | −ψ3 | 0 |
//! | sw_hip_flex | φ4 | φ4 |
//! | sw_knee | φ5 − φ4 | φ5 − φ4 |
//! | lumbar_flex | 0 | 0 |
//! | lumbar_bend | ψ6 (in q0) | ψ6 |
//!
//! The code reading (Appendix C, `r4 = rHSW + a4 (−sin φ4, 0, −cos φ4)`) keeps the swing leg
//! in the world's sagittal plane; the text reading (§4.1.1, "the swing leg and torso are
//! perpendicular to the pelvis at all times") turns it with the pelvis, so φ4 and φ5 are then
//! measured in the pelvis frame.
//!
//! `Gᵀ·τ` is the thesis's generalised force vector (eqs. 3.46–3.60):
//! `Q_φ1 = M1y − M2y`, `Q_φ2 = M2y − M3y`, `Q_θ3 = M3z`, `Q_ψ3 = M3x`, `Q_φ4 = M4y − M5y`,
//! `Q_φ5 = M5y` (at ψ1 = ψ4 = 0), where M1y is the `st_ankle_flex` torque, M2y `st_knee`,
//! M3x/M3y/M3z `st_hip_add/flex/rot`, M4y `sw_hip_flex`, M5y `sw_knee`. In the code reading the
//! swing hip's abduction and rotation torques (which the thesis's 6-DOF model does not have)
//! would enter as `−M4x` on ψ3 and `−M4z` on θ3; in the text reading they do no work.
//!
//! Exact rotations are used throughout; the thesis linearises the pelvis (eqs. 3.34–3.35).

use crate::algorithms::ExternalForce;
use crate::error::{Error, Result};
use crate::linear::{LinearCoordinates, LinearData};
use crate::model::{FrameId, Model};
use nalgebra::{DMatrix, DVector, Vector3};

/// The world position of a frame after forward kinematics, an error for an id the model does
/// not have.
fn frame_position(ld: &LinearData, frame: FrameId) -> Result<Vector3<f64>> {
    ld.data()
        .frame_position(frame)
        .ok_or_else(|| Error::UnknownName {
            kind: crate::error::NameKind::Frame,
            name: format!("#{}", frame.0),
        })
}

/// Number of thesis coordinates.
pub const NZ: usize = 6;

/// The coordinate names, in `z` order: φ1, φ2, θ3, ψ3, φ4, φ5.
pub const COORDINATE_NAMES: [&str; NZ] = ["phi1", "phi2", "theta3", "psi3", "phi4", "phi5"];

/// Index of φ1 (stance shank angle) in `z`.
pub const PHI1: usize = 0;
/// Index of φ2 (stance thigh angle) in `z`.
pub const PHI2: usize = 1;
/// Index of θ3 (pelvic rotation) in `z`.
pub const THETA3: usize = 2;
/// Index of ψ3 (pelvic obliquity) in `z`.
pub const PSI3: usize = 3;
/// Index of φ4 (swing thigh angle) in `z`.
pub const PHI4: usize = 4;
/// Index of φ5 (swing shank angle) in `z`.
pub const PHI5: usize = 5;

/// The 12 joints of the skeleton, as docs/model.md ("Joints, axes and signs") names them.
pub const SKELETON_JOINTS: [&str; 12] = [
    "st_ankle_flex",
    "st_ankle_add",
    "st_knee",
    "st_hip_flex",
    "st_hip_add",
    "st_hip_rot",
    "sw_hip_rot",
    "sw_hip_add",
    "sw_hip_flex",
    "sw_knee",
    "lumbar_flex",
    "lumbar_bend",
];

/// Which of the thesis's two descriptions of the swing leg to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SwingLegReading {
    /// The thesis's code (Appendix C): the swing thigh and shank stay in the world's sagittal
    /// plane (absolute φ4, φ5; ψ4 = 0), so the swing hip counter-rotates the pelvis:
    /// `sw_hip_rot = −θ3`, `sw_hip_add = −ψ3`. The default: it reproduces the thesis's numbers.
    #[default]
    SagittalSwingLeg,
    /// The thesis's text (§4.1.1, fig. 4.4): "the swing leg and torso are perpendicular to the
    /// pelvis at all times": `sw_hip_rot = sw_hip_add = 0`, φ4 and φ5 measured in the pelvis.
    PerpendicularToPelvis,
}

impl SwingLegReading {
    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            SwingLegReading::SagittalSwingLeg => "code reading (swing leg in the sagittal plane)",
            SwingLegReading::PerpendicularToPelvis => {
                "text reading (swing leg perpendicular to the pelvis)"
            }
        }
    }
}

/// A named point of the skeleton whose position is a function of `z`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThesisPoint {
    /// Stance knee K_ST (eq. 3.2): origin of `stance_thigh`.
    StanceKnee,
    /// Stance hip H_ST (eq. 3.4): origin of `pelvis`.
    StanceHip,
    /// Pelvis centre of mass r3 (eq. 3.5): origin of `torso`.
    PelvisCom,
    /// Swing hip H_SW (eq. 3.6): origin of `swing_thigh`.
    SwingHip,
    /// Swing knee K_SW (eq. 3.8): origin of `swing_shank`.
    SwingKnee,
    /// Swing toe (the code's `rtoe`): frame `swing_toe`.
    SwingToe,
    /// Shoulder, where the crutch pushes (eq. 3.28, the code's `rcrutch`): frame `shoulder`.
    Shoulder,
}

impl ThesisPoint {
    /// All points.
    pub const ALL: [ThesisPoint; 7] = [
        ThesisPoint::StanceKnee,
        ThesisPoint::StanceHip,
        ThesisPoint::PelvisCom,
        ThesisPoint::SwingHip,
        ThesisPoint::SwingKnee,
        ThesisPoint::SwingToe,
        ThesisPoint::Shoulder,
    ];
    /// The URDF frame (link) whose origin is the point.
    pub fn frame_name(self) -> &'static str {
        match self {
            ThesisPoint::StanceKnee => "stance_thigh",
            ThesisPoint::StanceHip => "pelvis",
            ThesisPoint::PelvisCom => "torso",
            ThesisPoint::SwingHip => "swing_thigh",
            ThesisPoint::SwingKnee => "swing_shank",
            ThesisPoint::SwingToe => "swing_toe",
            ThesisPoint::Shoulder => "shoulder",
        }
    }
}

/// World positions of the named points at one `z` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThesisPoints {
    /// Stance knee (eq. 3.2).
    pub stance_knee: Vector3<f64>,
    /// Stance hip (eq. 3.4).
    pub stance_hip: Vector3<f64>,
    /// Pelvis centre of mass (eq. 3.5).
    pub pelvis_com: Vector3<f64>,
    /// Swing hip (eq. 3.6).
    pub swing_hip: Vector3<f64>,
    /// Swing knee (eq. 3.8).
    pub swing_knee: Vector3<f64>,
    /// Swing toe (`rtoe`).
    pub swing_toe: Vector3<f64>,
    /// Shoulder (eq. 3.28, `rcrutch`).
    pub shoulder: Vector3<f64>,
}

/// The thesis's 6-DOF coordinates on a gait skeleton model.
#[derive(Clone, Debug)]
pub struct ThesisCoordinates {
    linear: LinearCoordinates,
    reading: SwingLegReading,
    torso_tilt: f64,
    frames: [FrameId; 7],
    shoulder: FrameId,
}

impl ThesisCoordinates {
    /// The thesis's coordinates on `model` (the 12-joint skeleton of docs/model.md; joints and
    /// frames are found by name) with the given swing-leg reading and torso tilt ψ6 (rad;
    /// positive tilts the torso toward −Y, over the stance leg).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a parameter the map cannot use, [`Error::NonFiniteInput`] for a
    /// non-finite one, and those of [`LinearCoordinates::new`].
    pub fn new(model: &Model, reading: SwingLegReading, torso_tilt: f64) -> Result<Self> {
        if !torso_tilt.is_finite() {
            return Err(Error::NonFiniteInput {
                what: "torso tilt ψ6",
                index: 0,
                value: torso_tilt,
            });
        }
        let nq = model.nq();
        let mut g = DMatrix::zeros(nq, NZ);
        let mut q0 = DVector::zeros(nq);
        let j = |name: &str| model.joint_index(name);
        let mut set = |joint: &str, col: usize, value: f64| -> Result<()> {
            g[(j(joint)?, col)] = value;
            Ok(())
        };
        set("st_ankle_flex", PHI1, 1.0)?;
        set("st_knee", PHI1, -1.0)?;
        set("st_knee", PHI2, 1.0)?;
        // Pelvic tilt φ3 = st_ankle_flex + st_knee + st_hip_flex held at 0.
        set("st_hip_flex", PHI2, -1.0)?;
        set("st_hip_add", PSI3, 1.0)?;
        set("st_hip_rot", THETA3, 1.0)?;
        if reading == SwingLegReading::SagittalSwingLeg {
            // Undo the pelvis rotation R_x(ψ3)·R_z(θ3) so the thigh is R_y(φ4) in the world.
            set("sw_hip_rot", THETA3, -1.0)?;
            set("sw_hip_add", PSI3, -1.0)?;
        }
        set("sw_hip_flex", PHI4, 1.0)?;
        set("sw_knee", PHI4, -1.0)?;
        set("sw_knee", PHI5, 1.0)?;
        // Rows that stay zero (locked at q0): st_ankle_add (ψ1 = 0), lumbar_flex, lumbar_bend,
        // and sw_hip_rot/add in the text reading. Check they exist, so a model with other
        // joints (which would silently stay at 0) is rejected.
        for name in ["st_ankle_add", "sw_hip_rot", "sw_hip_add", "lumbar_flex"] {
            j(name)?;
        }
        q0[j("lumbar_bend")?] = torso_tilt;
        if nq != SKELETON_JOINTS.len() {
            return Err(Error::Invalid {
                what: format!("model '{}' for the thesis's coordinates", model.name()),
                reason: format!(
                    "it has {nq} joints; the gait skeleton has {} ({})",
                    SKELETON_JOINTS.len(),
                    SKELETON_JOINTS.join(", ")
                ),
            });
        }
        let mut frames = [FrameId(0); 7];
        for (f, p) in frames.iter_mut().zip(ThesisPoint::ALL) {
            *f = model.frame_id(p.frame_name())?;
        }
        let shoulder = model.frame_id("shoulder")?;
        let names = COORDINATE_NAMES.iter().map(|s| s.to_string()).collect();
        let linear = LinearCoordinates::new(model.clone(), g, q0, names)?;
        Ok(ThesisCoordinates {
            linear,
            reading,
            torso_tilt,
            frames,
            shoulder,
        })
    }

    /// The thesis's own setting: code reading, ψ6 = 0.
    ///
    /// # Errors
    /// Those of [`ThesisCoordinates::new`] (none for the thesis's model and parameters:
    /// tested).
    pub fn thesis(model: &Model) -> Result<Self> {
        ThesisCoordinates::new(model, SwingLegReading::SagittalSwingLeg, 0.0)
    }

    /// The linear coordinates (`G`, `q0`, reduced dynamics).
    pub fn linear(&self) -> &LinearCoordinates {
        &self.linear
    }
    /// The swing-leg reading.
    pub fn reading(&self) -> SwingLegReading {
        self.reading
    }
    /// The torso tilt ψ6 (rad).
    pub fn torso_tilt(&self) -> f64 {
        self.torso_tilt
    }
    /// A fresh workspace.
    pub fn data(&self) -> LinearData {
        self.linear.data()
    }
    /// The frame id of a named point.
    pub fn frame(&self, point: ThesisPoint) -> FrameId {
        let k = ThesisPoint::ALL
            .iter()
            .position(|p| *p == point)
            .unwrap_or(0);
        self.frames[k]
    }

    /// World position of one named point at `z` (runs forward kinematics).
    ///
    /// # Errors
    /// Those of the engine's frame kinematics ([`Error::Dimension`], [`Error::NonFiniteInput`]
    /// for a bad `z`).
    pub fn point(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        point: ThesisPoint,
    ) -> Result<Vector3<f64>> {
        self.linear.forward_kinematics(ld, z)?;
        frame_position(ld, self.frame(point))
    }

    /// World positions of all named points at `z` (one forward-kinematics pass).
    ///
    /// # Errors
    /// Those of the engine's frame kinematics ([`Error::Dimension`], [`Error::NonFiniteInput`]
    /// for a bad `z`).
    pub fn points(&self, ld: &mut LinearData, z: &[f64]) -> Result<ThesisPoints> {
        self.linear.forward_kinematics(ld, z)?;
        let p = |k: usize| frame_position(ld, self.frames[k]);
        Ok(ThesisPoints {
            stance_knee: p(0)?,
            stance_hip: p(1)?,
            pelvis_com: p(2)?,
            swing_hip: p(3)?,
            swing_knee: p(4)?,
            swing_toe: p(5)?,
            shoulder: p(6)?,
        })
    }

    /// The thesis's generalised forces `Q = Gᵀ·τ` (eqs. 3.46–3.60) from the 12 joint torques.
    ///
    /// # Errors
    /// Those of the engine's Jacobians ([`Error::Dimension`], [`Error::NonFiniteInput`] for a
    /// bad `z` or force).
    pub fn generalized_forces(&self, tau: &[f64]) -> Result<[f64; NZ]> {
        let mut q = [0.0; NZ];
        self.linear.project_joint_forces(tau, &mut q)?;
        Ok(q)
    }

    /// A crutch force `force` (N, world) at the shoulder point (eq. 3.28), for the `_ext`
    /// dynamics. The thesis's crutch is `CF·(0, −sin β, cos β)`.
    pub fn crutch_force(&self, force: Vector3<f64>) -> ExternalForce {
        ExternalForce::new(self.shoulder, Vector3::zeros(), force)
    }

    /// The generalised forces of a crutch force at the shoulder, `Q = (∂r_crutch/∂z)ᵀ·F`
    /// (eq. 3.29).
    ///
    /// # Errors
    /// Those of the engine's Jacobians ([`Error::Dimension`], [`Error::NonFiniteInput`] for a
    /// bad `z` or force).
    pub fn crutch_generalized_forces(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        force: &Vector3<f64>,
    ) -> Result<[f64; NZ]> {
        let j = self
            .linear
            .point_jacobian(ld, z, self.shoulder, &Vector3::zeros())?;
        let mut q = [0.0; NZ];
        for (c, qc) in q.iter_mut().enumerate() {
            *qc = j.column(c).dot(force);
        }
        Ok(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SKELETON: &str = include_str!("../../urdf/gait_skeleton.urdf");

    fn tau_named(model: &Model, pairs: &[(&str, f64)]) -> Vec<f64> {
        let mut tau = vec![0.0; model.nv()];
        for &(n, v) in pairs {
            tau[model.joint_index(n).unwrap()] = v;
        }
        tau
    }

    /// Gᵀ·τ is the thesis's Q (eqs. 3.46–3.60 at ψ1 = ψ4 = 0) for the thesis's torques, in
    /// both readings; the locked joints' torques (ψ1, lumbar) do no work.
    #[test]
    fn generalized_forces_are_the_thesis_ones() {
        let model = Model::from_urdf_str(SKELETON).unwrap();
        let (m1y, m2y, m3x, m3y, m3z, m4y, m5y) = (11.3, -7.1, 23.0, 5.3, -2.9, 13.7, -3.3);
        let (m1x, m6x, m6y) = (4.1, -8.8, 17.2);
        for reading in [
            SwingLegReading::SagittalSwingLeg,
            SwingLegReading::PerpendicularToPelvis,
        ] {
            let tc = ThesisCoordinates::new(&model, reading, 0.07).unwrap();
            let tau = tau_named(
                &model,
                &[
                    ("st_ankle_flex", m1y),
                    ("st_ankle_add", m1x),
                    ("st_knee", m2y),
                    ("st_hip_flex", m3y),
                    ("st_hip_add", m3x),
                    ("st_hip_rot", m3z),
                    ("sw_hip_flex", m4y),
                    ("sw_knee", m5y),
                    ("lumbar_flex", m6y),
                    ("lumbar_bend", m6x),
                ],
            );
            let q = tc.generalized_forces(&tau).unwrap();
            let thesis = [m1y - m2y, m2y - m3y, m3z, m3x, m4y - m5y, m5y];
            for k in 0..NZ {
                assert_eq!(
                    q[k],
                    thesis[k],
                    "{} Q[{}]",
                    reading.name(),
                    COORDINATE_NAMES[k]
                );
            }
            // Swing hip abduction/rotation torques: −M4x on ψ3, −M4z on θ3 in the code
            // reading (the swing hip joint turns by −ψ3, −θ3), no work in the text reading.
            let tau = tau_named(&model, &[("sw_hip_add", 3.0), ("sw_hip_rot", 5.0)]);
            let q = tc.generalized_forces(&tau).unwrap();
            let expect = match reading {
                SwingLegReading::SagittalSwingLeg => [0.0, 0.0, -5.0, -3.0, 0.0, 0.0],
                SwingLegReading::PerpendicularToPelvis => [0.0; NZ],
            };
            assert_eq!(q, expect, "{}", reading.name());
        }
    }

    /// The model must be the 12-joint skeleton: a missing joint or frame is named.
    #[test]
    fn wrong_model_is_rejected_by_name() {
        let locked = Model::from_urdf_str(SKELETON)
            .unwrap()
            .lock_joints(&[("sw_hip_rot", 0.0)])
            .unwrap();
        let err = ThesisCoordinates::thesis(&locked).unwrap_err();
        assert!(err.to_string().contains("sw_hip_rot"), "{err}");
        let model = Model::from_urdf_str(SKELETON).unwrap();
        assert!(ThesisCoordinates::new(&model, SwingLegReading::default(), f64::NAN).is_err());
    }

    /// At z = 0 the skeleton stands straight: the pelvis level, the swing toe directly
    /// under the swing hip, the shoulder above it (checks the G signs at the simplest point).
    #[test]
    fn upright_pose() {
        let model = Model::from_urdf_str(SKELETON).unwrap();
        let tc = ThesisCoordinates::thesis(&model).unwrap();
        let mut ld = tc.data();
        let p = tc.points(&mut ld, &[0.0; NZ]).unwrap();
        let (l1, l2, l3, l4, l5, l6) = (0.4344, 0.4222, 0.171, 0.4222, 0.4344, 0.5319);
        let tol = 1e-12;
        assert!((p.stance_hip - Vector3::new(0.0, 0.0, l1 + l2)).norm() < tol);
        assert!((p.swing_hip - Vector3::new(0.0, l3, l1 + l2)).norm() < tol);
        assert!((p.swing_toe - Vector3::new(0.0, l3, l1 + l2 - l4 - l5)).norm() < tol);
        assert!((p.shoulder - Vector3::new(0.0, l3, l1 + l2 + l6)).norm() < tol);
    }
}
