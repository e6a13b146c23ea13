//! The engine's error type: every variant names the file, link, joint, frame or vector at fault.

use std::path::PathBuf;

/// What a name names, in [`Error::UnknownName`] and [`Error::DuplicateName`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum NameKind {
    /// A URDF link (a body, moving or merged).
    Link,
    /// A joint.
    Joint,
    /// A frame (a link's frame, merged links included).
    Frame,
    /// A coordinate of linear coordinates.
    Coordinate,
}

impl std::fmt::Display for NameKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            NameKind::Link => "link",
            NameKind::Joint => "joint",
            NameKind::Frame => "frame",
            NameKind::Coordinate => "coordinate",
        })
    }
}

/// A place in a model file: 1-based line and column (columns in characters), where the
/// offending element starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Position {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
}

/// Errors of the engine layer (URDF loading, model building, algorithms).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The URDF file could not be read.
    #[error("cannot read URDF file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The XML could not be parsed as URDF.
    #[error("malformed URDF{}: {message}", location(.line, .column))]
    Xml {
        /// What the parser said.
        message: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based column, when known.
        column: Option<usize>,
    },
    /// The input is larger or deeper than the loader accepts.
    #[error("URDF input too large: {what}")]
    TooLarge {
        /// Which bound was exceeded.
        what: String,
    },
    /// A joint names a link that the file does not define.
    #[error("{}joint '{joint}' names {role} link '{link}', which is not defined", place(.at))]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
    },
    /// Two elements share a name.
    #[error("{}duplicate {kind} name '{name}'", place(.at))]
    DuplicateName {
        /// What kind of name.
        kind: NameKind,
        /// The name.
        name: String,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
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
    #[error("the URDF must have exactly one root link; found {}", roots_text(.roots))]
    Roots {
        /// The links without a parent joint.
        roots: Vec<String>,
    },
    /// A joint type the engine does not handle.
    #[error("{}joint '{joint}' has unsupported type '{kind}'", place(.at))]
    Unsupported {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
    },
    /// A joint carries a `<mimic>` element, which plain models do not support.
    #[error("joint '{joint}' mimics '{mimicked}': <mimic> needs linear coordinates (gait_dyn::linear::LinearCoordinates), not a plain Model")]
    Mimic {
        /// The mimicking joint.
        joint: String,
        /// The joint it follows.
        mimicked: String,
    },
    /// A moving joint has a zero or non-finite axis.
    #[error("{}joint '{joint}' has an invalid axis {axis:?}: {reason}", place(.at))]
    BadAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
        /// Why it is rejected.
        reason: &'static str,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
    },
    /// A moving joint has no `<axis>` element (urdf-rs would silently use x).
    #[error("{}joint '{joint}' of type {kind} has no <axis> element", place(.at))]
    MissingAxis {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
    },
    /// Joint limits with lower > upper.
    #[error("{}joint '{joint}' has lower limit {lower} above upper limit {upper}", place(.at))]
    BadLimits {
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
    },
    /// An inertial that no rigid body can have.
    #[error("{}link '{link}' has a non-physical inertia: {reason}", place(.at))]
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
    },
    /// A number in the file is not finite.
    #[error("{}{element} '{name}': {field} is not finite ({value})", place(.at))]
    NonFinite {
        /// "link" or "joint".
        element: &'static str,
        /// Its name.
        name: String,
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
        /// Where in the URDF text the offending element starts, when the error came from a file.
        at: Option<Position>,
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
    /// The document's root element is not `<robot>`.
    #[error("line {line}, column {column}: the root element is <{found}>, a URDF needs <robot>")]
    UnknownRoot {
        /// The root element found.
        found: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// An attribute that must hold numbers does not (wrong count, not a number, not finite).
    #[error("line {line}, column {column}: {element}: {attribute}=\"{text}\" {reason}")]
    BadNumber {
        /// The element, with the link or joint it belongs to (e.g. `<origin> of joint 'knee'`).
        element: String,
        /// The attribute.
        attribute: String,
        /// The attribute's text as written.
        text: String,
        /// What is wrong with it.
        reason: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// A required child element is absent.
    #[error("line {line}, column {column}: {element} has no <{missing}> element")]
    MissingElement {
        /// The element lacking it (e.g. `joint 'knee'`).
        element: String,
        /// The missing child.
        missing: &'static str,
        /// 1-based line of the parent element.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// A required attribute is absent or empty.
    #[error("line {line}, column {column}: {element} has no {attribute} attribute")]
    MissingAttribute {
        /// The element (e.g. `<parent> of joint 'knee'`).
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// A child element that may appear once appears again.
    #[error("line {line}, column {column}: {element} has a second <{child}> element")]
    DuplicateElement {
        /// The parent element (e.g. `joint 'knee'`).
        element: String,
        /// The repeated child.
        child: String,
        /// 1-based line of the repetition.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// An OpenSim model file that cannot be read, or holds something the engine cannot
    /// represent exactly (the component is named, with file, line and column).
    #[error(transparent)]
    Osim(Box<crate::io::osim::OsimError>),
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
}

impl From<crate::io::osim::OsimError> for Error {
    fn from(e: crate::io::osim::OsimError) -> Self {
        Error::Osim(Box::new(e))
    }
}

impl Error {
    /// Line and column (1-based) in the URDF text, when the error has them.
    pub fn location(&self) -> Option<(usize, usize)> {
        match self {
            Error::UnknownLink { at: Some(p), .. }
            | Error::DuplicateName { at: Some(p), .. }
            | Error::Unsupported { at: Some(p), .. }
            | Error::BadAxis { at: Some(p), .. }
            | Error::MissingAxis { at: Some(p), .. }
            | Error::BadLimits { at: Some(p), .. }
            | Error::NonPhysicalInertia { at: Some(p), .. }
            | Error::NonFinite { at: Some(p), .. } => Some((p.line, p.column)),
            Error::UnknownRoot { line, column, .. }
            | Error::BadNumber { line, column, .. }
            | Error::MissingElement { line, column, .. }
            | Error::MissingAttribute { line, column, .. }
            | Error::DuplicateElement { line, column, .. } => Some((*line, *column)),
            Error::Xml {
                line: Some(l),
                column,
                ..
            } => Some((*l, column.unwrap_or(1))),
            _ => None,
        }
    }
}

fn location(line: &Option<usize>, column: &Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(" at line {l}, column {c}"),
        (Some(l), None) => format!(" at line {l}"),
        _ => String::new(),
    }
}

/// `line L, column C: ` in front of a message whose place is known.
fn place(at: &Option<Position>) -> String {
    match at {
        Some(p) => format!("line {}, column {}: ", p.line, p.column),
        None => String::new(),
    }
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
