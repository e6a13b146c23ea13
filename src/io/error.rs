//! [`LoadError`]: everything that can go wrong while reading a model file (URDF or `.osim`),
//! with the file, line and column of the element at fault and the link, joint or component.

use crate::error::NameKind;
use crate::model::function::FunctionError;
use thiserror::Error;

/// 1-based line and column of an element's start (columns in characters).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Position {
    /// Line.
    pub line: usize,
    /// Column (characters).
    pub column: usize,
}

/// Which end of a URDF joint names a link, in [`LoadError::UnknownLink`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LinkRole {
    /// `<parent link="…"/>`.
    Parent,
    /// `<child link="…"/>`.
    Child,
}

impl std::fmt::Display for LinkRole {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LinkRole::Parent => "parent",
            LinkRole::Child => "child",
        })
    }
}

/// What is wrong with a joint axis, in [`LoadError::BadAxis`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum AxisProblem {
    /// An entry is NaN or infinite.
    NotFinite,
    /// The axis has (nearly) zero length.
    ZeroLength,
    /// A planar joint's normal from which no plane can be made.
    NoPlane,
}

impl std::fmt::Display for AxisProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            AxisProblem::NotFinite => "not finite",
            AxisProblem::ZeroLength => "zero length",
            AxisProblem::NoPlane => "cannot make a plane",
        })
    }
}

/// Errors of reading a model file, URDF ([`Model::from_urdf`](crate::model::Model::from_urdf))
/// or OpenSim `.osim` ([`Model::from_osim`](crate::model::Model::from_osim)).
///
/// Every variant but [`LoadError::Io`] carries `file` (the path as given, or `<string>` for
/// text), and the 1-based `line` and `column` (in characters) of the element at fault; the
/// message starts with `file:line:column:`, as compilers write it. Failures of the engine's
/// model building (a kinematic loop, a non-physical inertia…) are [`LoadError::Build`], which
/// wraps the engine's [`crate::error::Error`] with the place of the element it names.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File.
        file: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The input exceeds a bound (bytes, nesting depth, element count, tree depth, degrees of
    /// freedom).
    #[error("{file}:{line}:{column}: too large: {what}")]
    TooLarge {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// Which bound.
        what: String,
    },
    /// Malformed XML.
    #[error("{file}:{line}:{column}: malformed XML: {message}")]
    Xml {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// What the XML reader said.
        message: String,
    },
    /// A URDF's root element is not `<robot>`.
    #[error("{file}:{line}:{column}: the root element is <{found}>, a URDF needs <robot>")]
    UnknownRoot {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The root element found.
        found: String,
    },
    /// An `.osim` root element is not `<OpenSimDocument>` or holds no `<Model>`.
    #[error("{file}:{line}:{column}: {message}")]
    NotAModel {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// What was found instead.
        message: String,
    },
    /// An `.osim` document's version is missing, not a number, or older than the OpenSim 4
    /// layout.
    #[error("{file}:{line}:{column}: OpenSimDocument Version {version}: {reason}")]
    Version {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The version as written.
        version: String,
        /// Why it is refused.
        reason: String,
    },
    /// A required child element is absent.
    #[error("{file}:{line}:{column}: {element} has no <{missing}> element")]
    MissingElement {
        /// File.
        file: String,
        /// Line of the element lacking it.
        line: usize,
        /// Column.
        column: usize,
        /// The element lacking it (e.g. `joint 'knee'`, `Body 'femur_r'`).
        element: String,
        /// The missing child.
        missing: String,
    },
    /// A required attribute is absent or empty.
    #[error("{file}:{line}:{column}: {element} has no {attribute} attribute")]
    MissingAttribute {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The element (e.g. `<parent> of joint 'knee'`).
        element: String,
        /// The attribute.
        attribute: String,
    },
    /// A child element that may appear once appears again.
    #[error("{file}:{line}:{column}: {element} has a second <{child}> element")]
    DuplicateElement {
        /// File.
        file: String,
        /// Line of the repetition.
        line: usize,
        /// Column.
        column: usize,
        /// The parent element (e.g. `joint 'knee'`).
        element: String,
        /// The repeated child.
        child: String,
    },
    /// An element or attribute spelled in a way the loader does not read: a namespace prefix
    /// (`<x:joint>`, `x:xyz="…"`), an attribute written as a child element
    /// (`<origin><xyz>…</xyz></origin>`), or text where URDF has none.
    #[error("{file}:{line}:{column}: {element}: {what}: {fix}")]
    Spelling {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The element it appears in (e.g. `<origin> of joint 'knee'`).
        element: String,
        /// What was written (e.g. `the child element <xyz>`).
        what: String,
        /// How to write it instead.
        fix: String,
    },
    /// An attribute that must hold numbers does not (wrong count, not a number, not finite,
    /// too large).
    #[error("{file}:{line}:{column}: {element}: {attribute}=\"{text}\" {reason}")]
    BadNumber {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The element, with the link or joint it belongs to (e.g. `<origin> of joint 'knee'`).
        element: String,
        /// The attribute.
        attribute: String,
        /// The attribute's text as written (shortened, line breaks shown as `\n`).
        text: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An element's text is not what it must hold (numbers, a boolean, a name).
    #[error("{file}:{line}:{column}: {component}: <{field}> {reason}")]
    BadValue {
        /// File.
        file: String,
        /// Line of the element.
        line: usize,
        /// Column.
        column: usize,
        /// The component.
        component: String,
        /// The element.
        field: String,
        /// What is wrong, with the element's text (shortened).
        reason: String,
    },
    /// Two links, joints, bodies, coordinates or frames share a name.
    #[error("{file}:{line}:{column}: duplicate {kind} name '{name}'")]
    DuplicateName {
        /// File.
        file: String,
        /// Line of the second one.
        line: usize,
        /// Column.
        column: usize,
        /// What kind of name.
        kind: NameKind,
        /// The name.
        name: String,
    },
    /// A URDF joint names a link that the file does not define.
    #[error(
        "{file}:{line}:{column}: joint '{joint}' names {role} link '{link}', which is not defined"
    )]
    UnknownLink {
        /// File.
        file: String,
        /// Line of the joint.
        line: usize,
        /// Column.
        column: usize,
        /// The joint.
        joint: String,
        /// Parent or child.
        role: LinkRole,
        /// The missing link.
        link: String,
    },
    /// A URDF joint type the engine does not handle.
    #[error("{file}:{line}:{column}: joint '{joint}' has unsupported type '{kind}'")]
    UnsupportedJoint {
        /// File.
        file: String,
        /// Line of the joint.
        line: usize,
        /// Column.
        column: usize,
        /// The joint.
        joint: String,
        /// Its type as written.
        kind: String,
    },
    /// A URDF joint carries a `<mimic>` element, which plain models do not support.
    #[error("{file}:{line}:{column}: joint '{joint}' mimics '{mimicked}': <mimic> needs linear coordinates (gait_dyn::linear::LinearCoordinates), not a plain Model")]
    Mimic {
        /// File.
        file: String,
        /// Line of the joint.
        line: usize,
        /// Column.
        column: usize,
        /// The mimicking joint.
        joint: String,
        /// The joint it follows.
        mimicked: String,
    },
    /// A moving URDF joint has no `<axis>` element (other parsers would silently use x).
    #[error("{file}:{line}:{column}: joint '{joint}' of type {kind} has no <axis> element")]
    MissingAxis {
        /// File.
        file: String,
        /// Line of the joint.
        line: usize,
        /// Column.
        column: usize,
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A moving URDF joint has a zero or non-finite axis.
    #[error("{file}:{line}:{column}: joint '{joint}' has an invalid axis {axis:?}: {reason}")]
    BadAxis {
        /// File.
        file: String,
        /// Line of the `<axis>`.
        line: usize,
        /// Column.
        column: usize,
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
        /// Why it is refused.
        reason: AxisProblem,
    },
    /// URDF joint limits with lower > upper.
    #[error("{file}:{line}:{column}: joint '{joint}' has lower limit {} above upper limit {}", short(*.lower), short(*.upper))]
    BadLimits {
        /// File.
        file: String,
        /// Line of the `<limit>`.
        line: usize,
        /// Column.
        column: usize,
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// An `.osim` socket path that names no frame, or frames that refer to each other in a
    /// circle.
    #[error("{file}:{line}:{column}: {component}: {reason}")]
    BadFrame {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The component whose socket it is.
        component: String,
        /// What is wrong.
        reason: String,
    },
    /// An `.osim` function that cannot be built.
    #[error("{file}:{line}:{column}: {component}: {source}")]
    Function {
        /// File.
        file: String,
        /// Line of the function element.
        line: usize,
        /// Column.
        column: usize,
        /// The component owning it (e.g. `CustomJoint 'knee_r' translation1`).
        component: String,
        /// Why.
        #[source]
        source: FunctionError,
    },
    /// Something in an `.osim` file the engine cannot represent exactly: refused, never
    /// approximated.
    #[error("{file}:{line}:{column}: {component}: not supported: {reason}")]
    Unsupported {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The component (type and name).
        component: String,
        /// Why.
        reason: String,
    },
    /// The engine refused to build the model the file describes (two parents, a kinematic
    /// loop, no or several roots, a non-physical inertia, a massless moving leaf, no degree of
    /// freedom…); the place is that of the element the engine error names.
    #[error("{file}:{line}:{column}: {source}")]
    Build {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The engine's error.
        #[source]
        source: crate::error::Error,
    },
}

impl LoadError {
    /// The file named by the error (the path as given, or `<string>` for text).
    pub fn file(&self) -> &str {
        use LoadError::*;
        match self {
            Io { file, .. }
            | TooLarge { file, .. }
            | Xml { file, .. }
            | UnknownRoot { file, .. }
            | NotAModel { file, .. }
            | Version { file, .. }
            | MissingElement { file, .. }
            | MissingAttribute { file, .. }
            | DuplicateElement { file, .. }
            | Spelling { file, .. }
            | BadNumber { file, .. }
            | BadValue { file, .. }
            | DuplicateName { file, .. }
            | UnknownLink { file, .. }
            | UnsupportedJoint { file, .. }
            | Mimic { file, .. }
            | MissingAxis { file, .. }
            | BadAxis { file, .. }
            | BadLimits { file, .. }
            | BadFrame { file, .. }
            | Function { file, .. }
            | Unsupported { file, .. }
            | Build { file, .. } => file,
        }
    }

    /// The 1-based line and column of the element at fault; `None` only for
    /// [`LoadError::Io`].
    pub fn location(&self) -> Option<(usize, usize)> {
        use LoadError::*;
        match self {
            Io { .. } => None,
            TooLarge { line, column, .. }
            | Xml { line, column, .. }
            | UnknownRoot { line, column, .. }
            | NotAModel { line, column, .. }
            | Version { line, column, .. }
            | MissingElement { line, column, .. }
            | MissingAttribute { line, column, .. }
            | DuplicateElement { line, column, .. }
            | Spelling { line, column, .. }
            | BadNumber { line, column, .. }
            | BadValue { line, column, .. }
            | DuplicateName { line, column, .. }
            | UnknownLink { line, column, .. }
            | UnsupportedJoint { line, column, .. }
            | Mimic { line, column, .. }
            | MissingAxis { line, column, .. }
            | BadAxis { line, column, .. }
            | BadLimits { line, column, .. }
            | BadFrame { line, column, .. }
            | Function { line, column, .. }
            | Unsupported { line, column, .. }
            | Build { line, column, .. } => Some((*line, *column)),
        }
    }

    /// The engine error behind a [`LoadError::Build`].
    pub fn engine(&self) -> Option<&crate::error::Error> {
        match self {
            LoadError::Build { source, .. } => Some(source),
            _ => None,
        }
    }

    /// An engine error raised while building the model of `file`, placed at `at`.
    pub(crate) fn build(file: &str, at: Position, source: crate::error::Error) -> LoadError {
        LoadError::Build {
            file: file.to_string(),
            line: at.line,
            column: at.column,
            source,
        }
    }
}

/// A number as a message prints it: as written when short, else in scientific notation (no
/// 300-digit expansions of 1e300).
pub(crate) fn short(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() <= 16 {
        plain
    } else {
        format!("{x:e}")
    }
}

/// A piece of the user's text as a one-line message shows it: line breaks and tabs escaped,
/// at most 40 characters (longer text ends in `…`).
pub(crate) fn excerpt(text: &str) -> String {
    const MAX: usize = 40;
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == MAX {
            out.push('…');
            break;
        }
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push('?'),
            c => out.push(c),
        }
    }
    out
}
