//! The thesis's world (gait skeleton, coordinates, normal-gait data, studies), built on the
//! engine's public API only.
//!
//! | module | what |
//! |---|---|
//! | [`skeleton`] | the six-segment skeleton: the thesis's parameters, de Leva subjects, URDF writer |
//! | [`data`] | the normal-gait stride (OpenSim example trial) and the one OpenSim → skeleton conversion |
//! | [`clinical`] | clinical joint angles ↔ the skeleton's 12 joint coordinates, with exact derivatives |
//! | [`coordinates`] | the thesis's 6-DOF coordinates as `q = G·z + q0` on the skeleton |
//! | [`statics`] | the static planar crutch model (eqs. 1.1, 1.2, 4.1) and the slip limit |
//! | [`forward`] (and [`forward::metrics`]) | the 6-DOF forward-dynamics studies and their measures |
//! | [`inverse`] | the 10-DOF inverse-dynamics studies (torques, crutch force needed) |
//! | [`swing`] | chapter 1's swing-leg double pendulum (eqs. 1.3, 1.4; figs. 1.13–1.15), forward and inverse |
//!
//! Each module has its own error enum; [`GaitError`] gathers them so that a caller can use `?`
//! across modules.

pub mod clinical;
pub mod coordinates;
pub mod data;
pub mod forward;
pub mod inverse;
pub mod skeleton;
pub mod statics;
pub mod swing;

/// Any error of the gait layer (each variant wraps one module's error, which names what is at
/// fault).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// From the engine (model loading, algorithms).
    #[error(transparent)]
    Engine(#[from] crate::error::Error),
    /// From reading a model file.
    #[error(transparent)]
    Load(Box<crate::io::LoadError>),
    /// From the skeleton parameters.
    #[error(transparent)]
    Skeleton(#[from] skeleton::SkeletonError),
    /// From the normal-gait data.
    #[error(transparent)]
    Data(#[from] data::DataError),
    /// From the clinical-angle conversion.
    #[error(transparent)]
    Clinical(#[from] clinical::ClinicalError),
    /// From a trajectory fit.
    #[error(transparent)]
    Trajectory(#[from] crate::signal::TrajectoryError),
    /// From the static model.
    #[error(transparent)]
    Statics(#[from] statics::StaticsError),
    /// From the 6-DOF forward studies.
    #[error(transparent)]
    Forward(#[from] forward::ForwardError),
    /// From the 10-DOF inverse studies.
    #[error(transparent)]
    Inverse(#[from] inverse::InverseError),
    /// From the swing-leg double pendulum.
    #[error(transparent)]
    Swing(#[from] swing::SwingError),
}

impl From<crate::io::LoadError> for GaitError {
    fn from(e: crate::io::LoadError) -> Self {
        GaitError::Load(Box::new(e))
    }
}
