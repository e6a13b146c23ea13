//! The reduced model: the skeleton driven through the thesis's 6-DOF coordinates.

use nalgebra::{DMatrix, DVector, Vector3};

use super::config::*;
use crate::algorithms::frame_point_jacobian;
use crate::gait::clinical::SkeletonJoints;
use crate::gait::coordinates::{SwingLegReading, ThesisCoordinates};
use crate::gait::skeleton::SkeletonParameters;
use crate::model::{Data, FrameId, Model};

/// Joint indices of the skeleton in the model.
#[derive(Debug, Clone, Copy)]
pub(super) struct Ix {
    pub(super) st_hip_flex: usize,
    pub(super) st_hip_add: usize,
    pub(super) sw_knee: usize,
}

/// The 6-DOF map `q = G z + q0` on a skeleton model, with the frames it needs.
#[derive(Debug, Clone)]
pub struct ThesisMap {
    pub(super) model: Model,
    pub(super) reading: SwingLegReading,
    /// The thesis's coordinates at ψ6 = 0 (`G`, `q0`, the reduced dynamics).
    pub(super) coords: ThesisCoordinates,
    pub(super) ix: Ix,
    /// Model joint index of each [`SkeletonJoints`] field.
    pub(super) skel_to_model: [usize; 12],
    pub(super) shoulder: FrameId,
    pub(super) toe: FrameId,
    pub(super) f_shank: FrameId,
    pub(super) f_thigh: FrameId,
    pub(super) f_pelvis: FrameId,
    pub(super) f_sw_thigh: FrameId,
    pub(super) f_sw_shank: FrameId,
    pub(super) pelvis_com: Vector3<f64>,
}

impl ThesisMap {
    /// Builds the skeleton model from the parameters and the map for a swing-leg reading
    /// (`G` is `gait::coordinates::ThesisCoordinates`'s).
    ///
    /// # Errors
    ///
    /// [`ForwardError`] for invalid skeleton parameters, or a model that lacks the joints and
    /// frames the thesis's coordinates need.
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
        };
        let mut skel_to_model = [0usize; 12];
        for (k, n) in SkeletonJoints::<f64>::NAMES.iter().enumerate() {
            skel_to_model[k] = j(n)?;
        }
        let coords = ThesisCoordinates::new(&model, reading, 0.0)?;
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
            coords,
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

    /// The thesis's coordinates (`G`, `q0`, reduced dynamics of `gait_dyn::linear`) for a
    /// torso tilt ψ6.
    ///
    /// # Errors
    ///
    /// A non-finite tilt.
    pub fn coordinates(&self, torso_tilt: f64) -> Result<ThesisCoordinates, ForwardError> {
        if torso_tilt == 0.0 {
            return Ok(self.coords.clone());
        }
        Ok(ThesisCoordinates::new(
            &self.model,
            self.reading,
            torso_tilt,
        )?)
    }

    /// `G` (nv × 6), the same for every torso tilt.
    pub fn g(&self) -> &DMatrix<f64> {
        self.coords.linear().g()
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
    ///
    /// # Errors
    ///
    /// [`ForwardError`] when `q` has the wrong length or is not finite.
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
        Ok(self.g().transpose() * (j.transpose() * f))
    }
}
