//! The engine's error type: every variant names the link, joint, frame, coordinate or argument
//! at fault. Reading a model file has its own error, [`crate::io::LoadError`], which names the
//! file, line and column and wraps this one for failures of model building.

/// What a name names, in [`Error::UnknownName`], [`Error::DuplicateName`] and
/// [`crate::io::LoadError::DuplicateName`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum NameKind {
    /// A URDF link (a body, moving or merged).
    Link,
    /// A joint.
    Joint,
    /// A frame (a link's frame, merged links included).
    Frame,
    /// A coordinate (of linear coordinates, or of an OpenSim joint).
    Coordinate,
    /// An OpenSim body.
    Body,
}

impl std::fmt::Display for NameKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            NameKind::Link => "link",
            NameKind::Joint => "joint",
            NameKind::Frame => "frame",
            NameKind::Coordinate => "coordinate",
            NameKind::Body => "body",
        })
    }
}

/// Errors of the engine layer (model building and editing, algorithms, linear coordinates).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Two things of one kind share a name.
    #[error("duplicate {kind} name '{name}'")]
    DuplicateName {
        /// What kind of name.
        kind: NameKind,
        /// The name.
        name: String,
    },
    /// A link is the child of two joints.
    #[error("link '{link}' has two parent joints, '{first}' and '{second}'")]
    TwoParents {
        /// The link.
        link: String,
        /// First joint.
        first: String,
        /// Second joint.
        second: String,
    },
    /// The joints form a closed loop.
    #[error("kinematic loop through link '{link}'")]
    KinematicLoop {
        /// A link on the loop.
        link: String,
    },
    /// No root or several roots.
    #[error("the model must have exactly one root link; found {}", roots_text(.roots))]
    Roots {
        /// The links without a parent joint.
        roots: Vec<String>,
    },
    /// An inertial that no rigid body can have.
    #[error("link '{link}' has a non-physical inertia: {reason}")]
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// A moving body carries no mass and no moving child carries any either.
    #[error(
        "link '{link}' moves (joint '{joint}') but neither it nor anything it carries has mass"
    )]
    MasslessLeaf {
        /// The link.
        link: String,
        /// Its joint.
        joint: String,
    },
    /// The model has more coordinates than [`crate::model::Model::MAX_DOF`].
    #[error("the model has {coordinates} coordinates (degrees of freedom), more than the {max} the engine accepts (Model::MAX_DOF: a workspace holds nv × nv matrices)")]
    TooManyCoordinates {
        /// How many it has.
        coordinates: usize,
        /// The bound.
        max: usize,
    },
    /// The model has no degree of freedom.
    #[error("the model has no moving joint")]
    NoDof,
    /// A name that the model does not know.
    #[error("unknown {kind} '{name}'")]
    UnknownName {
        /// What kind of name.
        kind: NameKind,
        /// The name.
        name: String,
    },
    /// A joint asked to be locked is already fixed (or locked twice).
    #[error("joint '{joint}' is not a moving joint of this model (already fixed or listed twice)")]
    NotMoving {
        /// The joint.
        joint: String,
    },
    /// A vector or matrix argument has the wrong size.
    #[error("{what} has length {got}, expected {expected}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// An input contains NaN or infinity.
    #[error("{what}[{index}] is not finite ({value})")]
    NonFiniteInput {
        /// Which argument.
        what: &'static str,
        /// The index of the first bad entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// An algorithm's result overflowed to a non-finite value although its inputs were finite
    /// and every pivot passed the tolerance: the dynamics are numerically singular there.
    #[error("{algorithm} gave a non-finite {what}[{index}] ({value}) at joint '{joint}': the dynamics are numerically singular at this state (a motion that moves almost no mass); lock a joint, give the body inertia, or raise the pivot tolerance (Data::set_pivot_tolerance)")]
    NonFiniteResult {
        /// The algorithm.
        algorithm: &'static str,
        /// Which output.
        what: &'static str,
        /// The index of the first bad entry.
        index: usize,
        /// The joint of that coordinate.
        joint: String,
        /// Its value.
        value: f64,
    },
    /// The articulated inertia seen by a joint is singular: a motion moves no mass.
    #[error("singular articulated inertia at joint '{joint}' (body '{body}'): its motion moves no mass (pivot {pivot:e}, not above {tolerance:e}, the relative pivot tolerance times a bound of the inertia the joint moves; see Data::set_pivot_tolerance); lock a joint, reduce coordinates, or give the body inertia")]
    SingularInertia {
        /// The joint.
        joint: String,
        /// The body it moves.
        body: String,
        /// The pivot value found.
        pivot: f64,
        /// The absolute bound it was compared with: the relative pivot tolerance times a bound of
        /// the rotational (revolute) or translational (prismatic) inertia of the subtree the
        /// joint moves, about the joint.
        tolerance: f64,
    },
    /// A workspace ([`crate::model::Data`] or [`crate::linear::LinearData`]) used with a model
    /// or coordinates other than those it was made for (another tree shape).
    #[error("this {workspace} was made for {made_for}, not for {used_with}: a workspace serves only the model that made it (or copies of it with other inertias or gravity); make one with `{fix}`")]
    DataMismatch {
        /// "Data" or "LinearData".
        workspace: &'static str,
        /// What the workspace was made for.
        made_for: String,
        /// What it was used with.
        used_with: String,
        /// How to make the right workspace, e.g. `model.data()`.
        fix: &'static str,
    },
    /// An output matrix passed to an `_into` function has the wrong shape.
    #[error("{what} is {} × {}, expected {} × {}", .got.0, .got.1, .expected.0, .expected.1)]
    Shape {
        /// Which argument.
        what: &'static str,
        /// Expected (rows, columns).
        expected: (usize, usize),
        /// Actual (rows, columns).
        got: (usize, usize),
    },
    /// The reduced mass matrix of linear coordinates is singular.
    #[error("singular reduced mass matrix GᵀMG in coordinate '{coordinate}' (pivot {pivot:e})")]
    SingularReduced {
        /// The coordinate.
        coordinate: String,
        /// The pivot.
        pivot: f64,
    },
    /// The computation of one state of a batch ([`crate::algorithms::batch`]) failed: the first
    /// (lowest-numbered) failing state and its error.
    #[error("state {state}: {source}")]
    AtState {
        /// The state's index (row of the inputs), from 0.
        state: usize,
        /// Its error.
        source: Box<Error>,
    },
    /// An argument that is invalid for another reason.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// What.
        what: String,
        /// Why.
        reason: String,
    },
    /// An algorithm's result overflowed double precision although every input was finite: an
    /// input is too large for the dynamics (a velocity of 1e200 has no finite square).
    #[error("{algorithm} overflowed double precision: {result} from finite inputs, the largest of which is {largest}; products of inputs this large do not fit in a double")]
    Overflow {
        /// The algorithm.
        algorithm: &'static str,
        /// The first non-finite result, named (`τ[2] (joint 'knee') = NaN`).
        result: String,
        /// The input of largest magnitude, named (`v[1] = 1e200`).
        largest: String,
    },
    /// A joint with angular-velocity speeds ([`crate::model::JointSpeeds::AngularVelocity`]) is
    /// at the gimbal lock of its X-Y-Z Euler angles (`|cos q₁| <` [`crate::model::GIMBAL_LOCK_COS`]):
    /// no coordinate rates give its angular velocity there.
    #[error("joint '{joint}' is at the gimbal lock of its X-Y-Z angles: coordinate '{coordinate}' = {angle} rad (cos = {cos:e}), where the angles' rates q̇ = N(q)·u do not exist; use another parametrization or keep the second angle away from ±90°")]
    GimbalLock {
        /// The joint.
        joint: String,
        /// Its second coordinate (the Y angle).
        coordinate: String,
        /// Its value.
        angle: f64,
        /// Its cosine.
        cos: f64,
    },
    /// A value given to a model edit is larger in magnitude than the bound the file loaders
    /// apply ([`crate::model::MAX_MAGNITUDE`]).
    #[error("{what} = {value:e} is larger in magnitude than {bound:e}, the bound model files are held to")]
    OutOfBounds {
        /// What (`mass of link 'pole'`).
        what: String,
        /// The value.
        value: f64,
        /// The bound.
        bound: f64,
    },
}

fn roots_text(roots: &[String]) -> String {
    if roots.is_empty() {
        "none".to_string()
    } else {
        roots.join(", ")
    }
}

/// Result alias of the engine.
pub type Result<T> = std::result::Result<T, Error>;
