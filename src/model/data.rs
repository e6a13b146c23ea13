//! The [`Data`] workspace: every temporary of every algorithm, allocated once per model.

use super::Model;
use crate::spatial::{Force, Inertia, Motion, Transform};
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Matrix3xX, Matrix6, Matrix6xX, Rotation3, Translation3,
    UnitQuaternion, Vector3, Vector6,
};

/// Workspace for one [`Model`]: the algorithms write their intermediate and final results here,
/// so that a call allocates nothing. Results stay readable after the call (e.g. [`Data::tau`]).
#[derive(Clone, Debug)]
pub struct Data {
    /// Link transforms `i_X_λ(i)` (parent to body) of the uncollapsed tree (kinematics).
    pub(crate) x_up: Vec<Transform>,
    /// World orientation of each body (`0_R_i`).
    pub(crate) o_rot: Vec<Matrix3<f64>>,
    /// World position of each body's origin.
    pub(crate) o_pos: Vec<Vector3<f64>>,
    /// Body spatial velocities (body coordinates), one per URDF body.
    pub(crate) v: Vec<Motion>,
    /// `(sin q, cos q)` of each coordinate, from the last segment-transform update.
    pub(crate) sincos: Vec<(f64, f64)>,
    /// Segment link transforms `s_X_λ(s)` of the dynamics passes.
    pub(crate) seg_x: Vec<Transform>,
    /// Motion-subspace columns of each segment in its own coordinates: the joint axes
    /// (angular for revolute, linear for prismatic), first to last coordinate.
    pub(crate) seg_s: Vec<[Vector3<f64>; 3]>,
    /// Segment spatial velocities.
    pub(crate) seg_v: Vec<Motion>,
    /// Segment spatial accelerations.
    pub(crate) seg_a: Vec<Motion>,
    /// Segment forces (RNEA) / bias forces (ABA).
    pub(crate) seg_f: Vec<Force>,
    /// External forces per segment, segment coordinates.
    pub(crate) seg_fext: Vec<Force>,
    /// Generalised forces of external forces on massless links inside collapsed joints that the
    /// later joints of the segment must not feel (see `algorithms::external`).
    pub(crate) seg_fdelta: Vec<Vector3<f64>>,
    /// Velocity-product accelerations `c` (ABA).
    pub(crate) seg_c: Vec<Motion>,
    /// Articulated-body inertias (ABA).
    pub(crate) seg_ia: Vec<Matrix6<f64>>,
    /// `U = I^A S`, one 6-column per coordinate (ABA).
    pub(crate) seg_u: Vec<[Vector6<f64>; 3]>,
    /// `D⁻¹ = (Sᵀ U)⁻¹` (upper-left n×n block used, ABA).
    pub(crate) seg_dinv: Vec<Matrix3<f64>>,
    /// `u = τ − Sᵀ p^A` (ABA).
    pub(crate) seg_bias: Vec<Vector3<f64>>,
    /// World orientation of each segment (CRBA).
    pub(crate) seg_orot: Vec<Matrix3<f64>>,
    /// World position of each segment's origin (CRBA).
    pub(crate) seg_opos: Vec<Vector3<f64>>,
    /// Motion-subspace column of each coordinate in world coordinates about the world origin
    /// (CRBA).
    pub(crate) coord_os: Vec<Motion>,
    /// Composite inertias, world coordinates about the world origin (CRBA).
    pub(crate) seg_ic: Vec<Inertia>,
    /// World placement of each frame after forward kinematics.
    pub(crate) frame_rot: Vec<Matrix3<f64>>,
    pub(crate) frame_pos: Vec<Vector3<f64>>,
    /// Custom joints' kinematics at the last segment-transform update (one per custom joint).
    pub(crate) custom: Vec<super::custom_joint::CustomKinematics>,
    /// Custom joints' ABA factors.
    pub(crate) custom_aba: Vec<super::custom_joint::CustomAba>,
    /// A length-nv vector of zeros (never written).
    pub(crate) zeros: Vec<f64>,
    /// Joint torques/forces from RNEA (length nv).
    pub tau: DVector<f64>,
    /// Joint accelerations from ABA (length nv).
    pub ddq: DVector<f64>,
    /// Joint-space mass matrix from CRBA (nv × nv, both triangles filled).
    pub mass_matrix: DMatrix<f64>,
    /// Frame Jacobian (6 × nv): rows 0–2 angular velocity, rows 3–5 the point's linear velocity,
    /// world coordinates.
    pub jacobian: Matrix6xX<f64>,
    /// Point Jacobian (3 × nv), world coordinates.
    pub point_jacobian: Matrix3xX<f64>,
}

impl Data {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let ns = model.segs.len();
        let nv = model.nv();
        let nf = model.frames.len();
        Data {
            x_up: vec![Transform::identity(); nb],
            o_rot: vec![Matrix3::identity(); nb],
            o_pos: vec![Vector3::zeros(); nb],
            v: vec![Motion::ZERO; nb],
            sincos: vec![(0.0, 1.0); nv],
            seg_x: vec![Transform::identity(); ns],
            seg_s: vec![[Vector3::zeros(); 3]; ns],
            seg_v: vec![Motion::ZERO; ns],
            seg_a: vec![Motion::ZERO; ns],
            seg_f: vec![Force::ZERO; ns],
            seg_fext: vec![Force::ZERO; ns],
            seg_fdelta: vec![Vector3::zeros(); ns],
            seg_c: vec![Motion::ZERO; ns],
            seg_ia: vec![Matrix6::zeros(); ns],
            seg_u: vec![[Vector6::zeros(); 3]; ns],
            seg_dinv: vec![Matrix3::zeros(); ns],
            seg_bias: vec![Vector3::zeros(); ns],
            seg_orot: vec![Matrix3::identity(); ns],
            seg_opos: vec![Vector3::zeros(); ns],
            coord_os: vec![Motion::ZERO; nv],
            seg_ic: vec![Inertia::zero(); ns],
            frame_rot: vec![Matrix3::identity(); nf],
            frame_pos: vec![Vector3::zeros(); nf],
            custom: vec![Default::default(); model.customs.len()],
            custom_aba: vec![Default::default(); model.customs.len()],
            zeros: vec![0.0; nv],
            tau: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            jacobian: Matrix6xX::zeros(nv),
            point_jacobian: Matrix3xX::zeros(nv),
        }
    }

    /// World placement of a frame as of the last [`crate::algorithms::forward_kinematics`]
    /// (or any algorithm that runs it). Out-of-range ids give the identity.
    pub fn frame_placement(&self, frame: super::FrameId) -> Isometry3<f64> {
        match (self.frame_rot.get(frame.0), self.frame_pos.get(frame.0)) {
            (Some(r), Some(p)) => Isometry3::from_parts(
                Translation3::from(*p),
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)),
            ),
            _ => Isometry3::identity(),
        }
    }

    /// World rotation matrix of a frame (exact; [`Data::frame_placement`] goes through a
    /// quaternion).
    pub fn frame_rotation(&self, frame: super::FrameId) -> Matrix3<f64> {
        self.frame_rot
            .get(frame.0)
            .copied()
            .unwrap_or_else(Matrix3::identity)
    }

    /// World position of a frame's origin.
    pub fn frame_position(&self, frame: super::FrameId) -> Vector3<f64> {
        self.frame_pos
            .get(frame.0)
            .copied()
            .unwrap_or_else(Vector3::zeros)
    }

    /// World rotation of each moving body after forward kinematics.
    pub fn body_rotations(&self) -> &[Matrix3<f64>] {
        &self.o_rot
    }

    /// World position of each moving body's origin after forward kinematics.
    pub fn body_positions(&self) -> &[Vector3<f64>] {
        &self.o_pos
    }

    /// Body spatial velocities (body coordinates) of the last RNEA/ABA pass (or
    /// [`crate::algorithms::kinetic_energy`]), one per URDF body as [`Model::body_names`]; the
    /// massless links inside collapsed joints are filled too.
    pub fn body_velocities(&self) -> &[Motion] {
        &self.v
    }
}
