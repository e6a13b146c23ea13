//! URDF → [`Model`]: the reader ([`super::urdf_scan`]) checks and records every element the
//! model is built from, this file turns the records into the model description that
//! [`crate::model::build`] orders into a tree, merging fixed joints.

// `LoadError` carries the file, line, column and the names at fault (about 140 bytes): a model
// file is read once, so returning it by value costs nothing that matters.
#![allow(clippy::result_large_err)]

use super::error::{AxisProblem, LoadError, Position};
use super::urdf_scan::{self as scan, to_position, JointRec, PoseRec, Scan};
use crate::linear::LinearCoordinates;
use crate::model::build::{self, DescKind, Description, JointDesc, LinkDesc};
use crate::model::{CustomCoordinate, CustomJoint, LoadOptions};
use crate::model::{JointKind, Model};
use crate::spatial::rotation::Rot;
use crate::spatial::{Inertia, Transform};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use std::path::Path;

pub use super::urdf_scan::{MAX_URDF_BYTES, MAX_XML_DEPTH, MAX_XML_ELEMENTS};

type Result<T> = std::result::Result<T, LoadError>;

/// The name of URDF text in errors.
const STRING: &str = "<string>";

impl Model {
    /// Largest URDF accepted, in bytes ([`LoadError::TooLarge`] above).
    pub const MAX_URDF_BYTES: usize = MAX_URDF_BYTES;
    /// Deepest XML element nesting accepted ([`LoadError::TooLarge`] deeper).
    pub const MAX_XML_DEPTH: usize = MAX_XML_DEPTH;
    /// Most XML elements accepted ([`LoadError::TooLarge`] above).
    pub const MAX_XML_ELEMENTS: usize = MAX_XML_ELEMENTS;

    /// Loads a model from a URDF file.
    ///
    /// Joint types revolute, continuous, prismatic and fixed are supported, and floating and
    /// planar joints as [`CustomJoint`]s of 6 (3) coordinates named `<joint>_tx`, `_ty`, `_tz`,
    /// `_rx`, `_ry`, `_rz` (planar: `_tx`, `_ty`, `_rz`), translations first, then body-fixed
    /// rotations (OpenSim's FreeJoint/PlanarJoint motion, with `u = q̇`); spherical joints give
    /// [`LoadError::UnsupportedJoint`], `<mimic>` gives [`LoadError::Mimic`].
    ///
    /// # Errors
    /// [`LoadError::Io`] when the file cannot be read, [`LoadError::TooLarge`] above
    /// [`Model::MAX_URDF_BYTES`] (counted while reading, so `/dev/zero` is refused too), and
    /// those of [`Model::from_urdf_str`], naming this file.
    pub fn from_urdf(path: impl AsRef<Path>) -> Result<Model> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let xml = super::read_bounded(path, &file, MAX_URDF_BYTES)?;
        from_text(&xml, &file)
    }

    /// Loads a model from URDF text (named `<string>` in errors).
    ///
    /// # Errors
    /// A [`LoadError`] with line and column: malformed XML ([`LoadError::Xml`]), bounds
    /// ([`LoadError::TooLarge`]), a root other than `<robot>`, missing or repeated elements and
    /// attributes, numbers that do not parse exactly or exceed 10⁹
    /// ([`LoadError::BadNumber`]), spellings URDF readers disagree on
    /// ([`LoadError::Spelling`]), duplicate names, undefined links, unsupported joint types,
    /// missing or invalid axes, inverted limits, `<mimic>`; and the engine's refusals to build
    /// the model ([`LoadError::Build`]: a non-physical inertia, two parents, a loop, several
    /// roots, a massless moving leaf, more than [`Model::MAX_DOF`] coordinates).
    pub fn from_urdf_str(xml: &str) -> Result<Model> {
        from_text(xml, STRING)
    }

    /// Loads a model from a URDF file with options (e.g. `collapse: false`).
    ///
    /// # Errors
    /// Those of [`Model::from_urdf`].
    pub fn from_urdf_with(path: impl AsRef<Path>, options: LoadOptions) -> Result<Model> {
        let m = Model::from_urdf(path)?;
        Ok(if options.collapse { m } else { m.uncollapsed() })
    }

    /// Loads a model from URDF text with options.
    ///
    /// # Errors
    /// Those of [`Model::from_urdf_str`].
    pub fn from_urdf_str_with(xml: &str, options: LoadOptions) -> Result<Model> {
        let m = Model::from_urdf_str(xml)?;
        Ok(if options.collapse { m } else { m.uncollapsed() })
    }
}

impl LinearCoordinates {
    /// Loads a URDF whose `<mimic>` joints follow other joints: a mimic joint `j` of joint `i`
    /// with multiplier `m` and offset `o` (URDF defaults 1 and 0) moves as `q_j = m·q_i + o`,
    /// a row of `G` with `m` in `i`'s column and `o` in `q0`. Mimics of mimics are resolved to
    /// the joint at the end of the chain. The coordinates are the non-mimic moving joints, in
    /// model order, named after them. A file without mimic joints gives `G = I`.
    ///
    /// # Errors
    /// Everything [`Model::from_urdf_str`] rejects except `<mimic>`, plus
    /// ([`LoadError::Build`] of [`crate::error::Error::Invalid`], at the mimic joint) a mimic
    /// of an unknown or fixed joint, a fixed mimic joint, and a cycle of mimics.
    pub fn from_urdf_str(xml: &str) -> Result<Self> {
        linear_from_text(xml, STRING)
    }

    /// [`LinearCoordinates::from_urdf_str`] on a file.
    ///
    /// # Errors
    /// [`LoadError::Io`] when the file cannot be read, [`LoadError::TooLarge`] above
    /// [`Model::MAX_URDF_BYTES`], and those of [`LinearCoordinates::from_urdf_str`].
    pub fn from_urdf(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let xml = super::read_bounded(path, &file, MAX_URDF_BYTES)?;
        linear_from_text(&xml, &file)
    }
}

fn from_text(xml: &str, file: &str) -> Result<Model> {
    let scan = scan::scan(xml, file)?;
    let desc = describe(&scan, file, None)?;
    build::build(desc).map_err(|e| LoadError::build(file, place_of(&scan, &e), e))
}

fn linear_from_text(xml: &str, file: &str) -> Result<LinearCoordinates> {
    let scan = scan::scan(xml, file)?;
    let mut mimics = Vec::new();
    let desc = describe(&scan, file, Some(&mut mimics))?;
    let model = build::build(desc).map_err(|e| LoadError::build(file, place_of(&scan, &e), e))?;
    LinearCoordinates::with_mimics(model, &mimics).map_err(|(joint, e)| {
        let at = if joint.is_empty() {
            to_position(scan.at)
        } else {
            scan.joint_at(&joint)
        };
        LoadError::build(file, at, e)
    })
}

/// The element an engine error of building names: the joint or link, else `<robot>`.
fn place_of(scan: &Scan, e: &crate::error::Error) -> Position {
    use crate::error::Error;
    match e {
        Error::TwoParents { second, .. } => scan.joint_at(second),
        Error::MasslessLeaf { joint, .. } => scan.joint_at(joint),
        Error::KinematicLoop { link } => scan.link_at(link, false),
        Error::NonPhysicalInertia { link, .. } => scan.link_at(link, true),
        Error::DuplicateName { name, .. } => scan.joint_at(name),
        _ => to_position(scan.at),
    }
}

/// A URDF `<mimic>` relation: `q[joint] = multiplier · q[mimicked] + offset`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MimicDesc {
    pub joint: String,
    pub mimicked: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// A pose's rotation: URDF `rpy` is fixed-axis roll, pitch, yaw, `R = Rz(y) Ry(p) Rx(r)`;
/// `quat_xyzw` a quaternion (normalised; the reader refused a zero one).
fn pose_rotation(p: &PoseRec) -> Matrix3<f64> {
    match p.quat {
        Some([x, y, z, w]) => *UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
            .to_rotation_matrix()
            .matrix(),
        None => *Rotation3::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]).matrix(),
    }
}

/// The records of the reader → the model description, with the semantic checks (inertias,
/// axes, links of joints) located at the element they concern. With `mimics`, `<mimic>` joints
/// stay moving joints and their relations are returned there; without, they are refused.
fn describe(
    scan: &Scan,
    file: &str,
    mut mimics: Option<&mut Vec<MimicDesc>>,
) -> Result<Description> {
    let at = |p: (usize, usize)| to_position(p);
    let mut links = Vec::with_capacity(scan.links.len());
    for l in &scan.links {
        let inertia = match &l.inertial {
            None => Inertia::zero(),
            Some(inr) => {
                let [ixx, ixy, ixz, iyy, iyz, izz] = inr.inertia;
                let i_frame = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
                // The inertia is given in the inertial frame, rotated by its origin: Ī = R Ī' Rᵀ.
                let r = pose_rotation(&inr.origin);
                let com = Vector3::from(inr.origin.xyz);
                let i_com = Rot::dense(&r.transpose()).congruence_t(&i_frame);
                build::validate_inertial(&l.name, inr.mass, &com, &i_frame)
                    .map_err(|e| LoadError::build(file, at(inr.at), e))?;
                let inertia = Inertia::from_com(inr.mass, com, i_com);
                if inertia.to_matrix().iter().any(|x| !x.is_finite()) {
                    let e = crate::error::Error::NonPhysicalInertia {
                        link: l.name.clone(),
                        reason: "the spatial inertia overflows".into(),
                    };
                    return Err(LoadError::build(file, at(inr.at), e));
                }
                inertia
            }
        };
        links.push(LinkDesc {
            name: l.name.clone(),
            inertia,
        });
    }
    let mut joints = Vec::with_capacity(scan.joints.len());
    let mut customs = Vec::new();
    for j in &scan.joints {
        joints.push(joint(scan, file, j, &mut customs, mimics.as_deref_mut())?);
    }
    if links.is_empty() {
        let e = crate::error::Error::Roots { roots: vec![] };
        return Err(LoadError::build(file, at(scan.at), e));
    }
    Ok(Description {
        name: scan.name.clone(),
        links,
        joints,
        customs,
        joint_order: false,
    })
}

fn joint(
    scan: &Scan,
    file: &str,
    j: &JointRec,
    customs: &mut Vec<CustomJoint>,
    mimics: Option<&mut Vec<MimicDesc>>,
) -> Result<JointDesc> {
    let (line, column) = j.at;
    // The reader checked that both links exist.
    let parent = scan.link_index.get(&j.parent).copied().unwrap_or(0);
    let child = scan.link_index.get(&j.child).copied().unwrap_or(0);
    if parent == child {
        let e = crate::error::Error::KinematicLoop {
            link: j.child.clone(),
        };
        return Err(LoadError::build(file, to_position(j.at), e));
    }
    if let Some(m) = &j.mimic {
        let Some(list) = mimics else {
            return Err(LoadError::Mimic {
                file: file.to_string(),
                line,
                column,
                joint: j.name.clone(),
                mimicked: m.joint.clone(),
            });
        };
        list.push(MimicDesc {
            joint: j.name.clone(),
            mimicked: m.joint.clone(),
            multiplier: m.multiplier.unwrap_or(1.0),
            offset: m.offset.unwrap_or(0.0),
        });
    }
    let kind = match j.kind.as_str() {
        "revolute" | "continuous" => DescKind::Moving(JointKind::Revolute),
        "prismatic" => DescKind::Moving(JointKind::Prismatic),
        "fixed" => DescKind::Fixed,
        // Placeholders: replaced by the custom joint once the axis is checked.
        "floating" | "planar" => DescKind::Custom(usize::MAX),
        other => {
            return Err(LoadError::UnsupportedJoint {
                file: file.to_string(),
                line,
                column,
                joint: j.name.clone(),
                kind: other.to_string(),
            })
        }
    };
    let origin = Transform::from_placement(&pose_rotation(&j.origin), &Vector3::from(j.origin.xyz));
    // URDF's default axis is x (used by floating joints, which need none).
    let (raw, axis_at) = j.axis.unwrap_or(([1.0, 0.0, 0.0], j.at));
    let bad_axis = |reason| LoadError::BadAxis {
        file: file.to_string(),
        line: axis_at.0,
        column: axis_at.1,
        joint: j.name.clone(),
        axis: raw,
        reason,
    };
    let mut axis = Vector3::from(raw);
    let (mut lower, mut upper) = (f64::NEG_INFINITY, f64::INFINITY);
    if let DescKind::Moving(_) | DescKind::Custom(_) = kind {
        if raw.iter().any(|x| !x.is_finite()) {
            return Err(bad_axis(AxisProblem::NotFinite));
        }
        let n = axis.norm();
        if n < 1e-9 {
            return Err(bad_axis(AxisProblem::ZeroLength));
        }
        axis /= n;
        // Snap exact unit axes so the specialised kernels apply.
        for k in 0..3 {
            if (axis[k].abs() - 1.0).abs() < 1e-15 {
                axis = Vector3::zeros();
                axis[k] = raw[k].signum();
            }
        }
        if j.kind != "continuous" {
            if let Some(l) = &j.limit {
                lower = l.lower;
                upper = l.upper;
            }
            // An absent <limit> (and URDF's 0..0 default): a revolute joint locked at zero is
            // never what such a file means, so treat 0..0 as unlimited.
            if lower == 0.0 && upper == 0.0 {
                lower = f64::NEG_INFINITY;
                upper = f64::INFINITY;
            }
        }
    }
    let kind = match kind {
        DescKind::Custom(_) => {
            let cj = free_or_planar(&j.name, j.kind == "floating", &axis);
            let cj = cj.clone().validated().map_err(|p| {
                bad_axis(
                    if p == crate::model::custom_joint::CustomJointProblem::Axis(0) {
                        AxisProblem::ZeroLength
                    } else {
                        AxisProblem::NoPlane
                    },
                )
            })?;
            customs.push(cj);
            DescKind::Custom(customs.len() - 1)
        }
        k => k,
    };
    Ok(JointDesc {
        name: j.name.clone(),
        kind,
        parent,
        child,
        origin,
        axis,
        lower,
        upper,
    })
}

/// URDF `floating` and `planar` joints as custom joints of `Linear(1, 0)` axes, coordinates
/// translations first, then rotations (OpenSim's FreeJoint/PlanarJoint motion):
/// `floating`: `<joint>_tx, _ty, _tz` along the joint frame's axes (in the parent), then
/// `<joint>_rx, _ry, _rz`, body-fixed X-Y-Z rotations; `planar` (normal `n` = the axis):
/// `<joint>_tx, _ty` along two in-plane axes `e₁, e₂` with `e₁ × e₂ = n` (x and y for n = z),
/// then `<joint>_rz` about `n`.
fn free_or_planar(name: &str, floating: bool, axis: &Vector3<f64>) -> CustomJoint {
    use crate::model::CoordinateMotion::{Rotational, Translational};
    let coord = |suffix: &str, motion| CustomCoordinate {
        name: format!("{name}_{suffix}"),
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        motion,
    };
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    if floating {
        let coords = ["tx", "ty", "tz"]
            .map(|s| coord(s, Translational))
            .into_iter()
            .chain(["rx", "ry", "rz"].map(|s| coord(s, Rotational)))
            .collect();
        return CustomJoint::linear(
            coords,
            [x, y, z],
            [Some(3), Some(4), Some(5)],
            [x, y, z],
            [Some(0), Some(1), Some(2)],
        );
    }
    let n = *axis;
    let e1 = if n == z {
        x
    } else {
        // Any unit vector perpendicular to n: the coordinate axis least aligned with it.
        let k = n.iamin();
        let mut a = Vector3::zeros();
        a[k] = 1.0;
        (a - n * n.dot(&a)).normalize()
    };
    let e2 = n.cross(&e1);
    CustomJoint::linear(
        vec![
            coord("tx", Translational),
            coord("ty", Translational),
            coord("rz", Rotational),
        ],
        [n, e1, e2],
        [Some(2), None, None],
        [e1, e2, n],
        [Some(0), Some(1), None],
    )
}
