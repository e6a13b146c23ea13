//! URDF → [`Model`]: urdf-rs parses, we validate everything it lets through, then
//! [`crate::model::build`] orders the tree and merges fixed joints.

use super::urdf_scan as scan;
use crate::error::{Error, NameKind, Result};
use crate::model::build::{self, DescKind, Description, JointDesc, LinkDesc};
use crate::model::{CustomCoordinate, CustomJoint};
use crate::model::{JointKind, Model};
use crate::spatial::rotation::Rot;
use crate::spatial::{Inertia, Transform};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Largest URDF accepted, in bytes (a human or robot model is far below: the gait skeleton is
/// 7 kB, large robot descriptions a few MB).
pub const MAX_URDF_BYTES: usize = 16 * 1024 * 1024;
/// Deepest XML element nesting accepted. urdf-rs parses recursively, so this bound (checked by
/// a non-recursive pre-pass first) is what keeps hostile input from overflowing the stack; a
/// URDF needs 5 levels (robot/link/visual/geometry/box).
pub const MAX_XML_DEPTH: usize = 64;
/// Most XML elements accepted (bounds urdf-rs's in-memory tree).
pub const MAX_XML_ELEMENTS: usize = 200_000;
/// Largest magnitude accepted for a finite number in the file (SI units: no body part is
/// 10⁹ m away or heavy), so that no product the algorithms form can overflow.
pub const MAX_MAGNITUDE: f64 = 1e9;

impl Model {
    /// Largest URDF accepted, in bytes ([`Error::TooLarge`] above).
    pub const MAX_URDF_BYTES: usize = MAX_URDF_BYTES;
    /// Deepest XML element nesting accepted ([`Error::TooLarge`] deeper).
    pub const MAX_XML_DEPTH: usize = MAX_XML_DEPTH;
    /// Most XML elements accepted ([`Error::TooLarge`] above).
    pub const MAX_XML_ELEMENTS: usize = MAX_XML_ELEMENTS;

    /// Loads a model from a URDF file.
    ///
    /// Joint types revolute, continuous, prismatic and fixed are supported, and floating and
    /// planar joints as [`CustomJoint`]s of 6 (3) coordinates named `<joint>_tx`, `_ty`, `_tz`,
    /// `_rx`, `_ry`, `_rz` (planar: `_tx`, `_ty`, `_rz`), translations first, then body-fixed
    /// rotations (OpenSim's FreeJoint/PlanarJoint motion, with `u = q̇`); spherical joints give
    /// [`Error::Unsupported`], `<mimic>` gives [`Error::Mimic`].
    pub fn from_urdf(path: impl AsRef<Path>) -> Result<Model> {
        let path = path.as_ref();
        let meta = std::fs::metadata(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        if meta.len() as usize > MAX_URDF_BYTES {
            return Err(Error::TooLarge {
                what: format!(
                    "{} is {} bytes, above the {} byte bound",
                    path.display(),
                    meta.len(),
                    MAX_URDF_BYTES
                ),
            });
        }
        let xml = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Model::from_urdf_str(&xml)
    }

    /// Loads a model from URDF text.
    pub fn from_urdf_str(xml: &str) -> Result<Model> {
        build::build(parse_description(xml)?)
    }
}

fn finite3(element: &'static str, name: &str, field: &'static str, v: &[f64; 3]) -> Result<()> {
    for &value in v {
        if !value.is_finite() {
            return Err(Error::NonFinite {
                at: None,
                element,
                name: name.to_string(),
                field,
                value,
            });
        }
    }
    Ok(())
}

/// URDF `rpy` is fixed-axis roll, pitch, yaw: `R = Rz(y) Ry(p) Rx(r)`.
fn pose_rotation(rpy: &[f64; 3]) -> Matrix3<f64> {
    *Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix()
}

/// Parses and validates URDF text into a description (no tree building yet). With
/// [`parse_description_with_mimic`] the only entries of URDF parsing; both go through
/// [`parse_description_inner`].
pub(crate) fn parse_description(xml: &str) -> Result<Description> {
    parse_description_inner(xml, None)
}

/// A URDF `<mimic>` relation: `q[joint] = multiplier · q[mimicked] + offset`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MimicDesc {
    pub joint: String,
    pub mimicked: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// Like [`parse_description`], but keeps mimic joints as moving joints and returns their
/// relations (for `LinearCoordinates::from_urdf_str`).
pub(crate) fn parse_description_with_mimic(xml: &str) -> Result<(Description, Vec<MimicDesc>)> {
    let mut mimics = Vec::new();
    let desc = parse_description_inner(xml, Some(&mut mimics))?;
    Ok((desc, mimics))
}

/// The [`scan`] pre-pass first; then urdf-rs and per-element validation, whose errors that
/// name a link or joint are given the place where it starts.
fn parse_description_inner(xml: &str, mimics: Option<&mut Vec<MimicDesc>>) -> Result<Description> {
    let scan = scan::scan(xml)?;
    describe(xml, mimics).map_err(|e| scan.locate(e))
}

/// urdf-rs parsing and per-element validation of text the pre-pass accepted.
fn describe(xml: &str, mut mimics: Option<&mut Vec<MimicDesc>>) -> Result<Description> {
    let robot = urdf_rs::read_from_string(xml).map_err(|e| Error::Xml {
        message: e.to_string(),
        line: None,
        column: None,
    })?;
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    let mut links = Vec::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(Error::DuplicateName {
                at: None,
                kind: NameKind::Link,
                name: l.name.clone(),
            });
        }
        let inr = &l.inertial;
        finite3("link", &l.name, "inertial origin xyz", &inr.origin.xyz.0)?;
        finite3("link", &l.name, "inertial origin rpy", &inr.origin.rpy.0)?;
        let mass = inr.mass.value;
        let t = &inr.inertia;
        let i_frame = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        // The inertia is given in the inertial frame, rotated by its rpy: Ī_link = R Ī Rᵀ.
        let r = pose_rotation(&inr.origin.rpy.0);
        let com = Vector3::from(inr.origin.xyz.0);
        let rt = r.transpose();
        let i_com = Rot::dense(&rt).congruence_t(&i_frame);
        build::validate_inertial(&l.name, mass, &com, &i_frame)?;
        let inertia = Inertia::from_com(mass, com, i_com);
        if inertia.to_matrix().iter().any(|x| !x.is_finite()) {
            return Err(Error::NonPhysicalInertia {
                at: None,
                link: l.name.clone(),
                reason: "the spatial inertia overflows".into(),
            });
        }
        links.push(LinkDesc {
            name: l.name.clone(),
            inertia,
        });
    }
    let mut joint_names: HashMap<&str, ()> = HashMap::new();
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut customs = Vec::new();
    for j in &robot.joints {
        if joint_names.insert(j.name.as_str(), ()).is_some() {
            return Err(Error::DuplicateName {
                at: None,
                kind: NameKind::Joint,
                name: j.name.clone(),
            });
        }
        let parent = *link_index
            .get(j.parent.link.as_str())
            .ok_or_else(|| Error::UnknownLink {
                at: None,
                joint: j.name.clone(),
                role: "parent",
                link: j.parent.link.clone(),
            })?;
        let child = *link_index
            .get(j.child.link.as_str())
            .ok_or_else(|| Error::UnknownLink {
                at: None,
                joint: j.name.clone(),
                role: "child",
                link: j.child.link.clone(),
            })?;
        if parent == child {
            return Err(Error::KinematicLoop {
                link: j.child.link.clone(),
            });
        }
        if let Some(m) = &j.mimic {
            let Some(list) = mimics.as_deref_mut() else {
                return Err(Error::Mimic {
                    joint: j.name.clone(),
                    mimicked: m.joint.clone(),
                });
            };
            let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
            for (field, value) in [("mimic multiplier", multiplier), ("mimic offset", offset)] {
                if !value.is_finite() {
                    return Err(Error::NonFinite {
                        at: None,
                        element: "joint",
                        name: j.name.clone(),
                        field,
                        value,
                    });
                }
            }
            list.push(MimicDesc {
                joint: j.name.clone(),
                mimicked: m.joint.clone(),
                multiplier,
                offset,
            });
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                DescKind::Moving(JointKind::Revolute)
            }
            urdf_rs::JointType::Prismatic => DescKind::Moving(JointKind::Prismatic),
            urdf_rs::JointType::Fixed => DescKind::Fixed,
            // Placeholders: replaced by the custom joint once the axis is checked.
            urdf_rs::JointType::Floating | urdf_rs::JointType::Planar => {
                DescKind::Custom(usize::MAX)
            }
            ref other => {
                return Err(Error::Unsupported {
                    at: None,
                    joint: j.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                })
            }
        };
        finite3("joint", &j.name, "origin xyz", &j.origin.xyz.0)?;
        finite3("joint", &j.name, "origin rpy", &j.origin.rpy.0)?;
        let origin = Transform::from_placement(
            &pose_rotation(&j.origin.rpy.0),
            &Vector3::from(j.origin.xyz.0),
        );
        let mut axis = Vector3::from(j.axis.xyz.0);
        let (mut lower, mut upper) = (f64::NEG_INFINITY, f64::INFINITY);
        if let DescKind::Moving(_) | DescKind::Custom(_) = kind {
            let raw = j.axis.xyz.0;
            if raw.iter().any(|x| !x.is_finite()) {
                return Err(Error::BadAxis {
                    at: None,
                    joint: j.name.clone(),
                    axis: raw,
                    reason: "not finite",
                });
            }
            let n = axis.norm();
            if n < 1e-9 {
                return Err(Error::BadAxis {
                    at: None,
                    joint: j.name.clone(),
                    axis: raw,
                    reason: "zero length",
                });
            }
            axis /= n;
            // Snap exact unit axes so the specialised kernels apply.
            for k in 0..3 {
                if (axis[k].abs() - 1.0).abs() < 1e-15 {
                    axis = Vector3::zeros();
                    axis[k] = raw[k].signum();
                }
            }
            if j.joint_type != urdf_rs::JointType::Continuous {
                lower = j.limit.lower;
                upper = j.limit.upper;
                if lower.is_nan() || upper.is_nan() {
                    return Err(Error::NonFinite {
                        at: None,
                        element: "joint",
                        name: j.name.clone(),
                        field: "limit",
                        value: f64::NAN,
                    });
                }
                if lower > upper {
                    return Err(Error::BadLimits {
                        at: None,
                        joint: j.name.clone(),
                        lower,
                        upper,
                    });
                }
                // urdf-rs reads an absent <limit> as 0..0; a revolute joint locked at zero is
                // never what such a file means, so treat 0..0 as unlimited.
                if lower == 0.0 && upper == 0.0 {
                    lower = f64::NEG_INFINITY;
                    upper = f64::INFINITY;
                }
            }
        }
        let kind = match kind {
            DescKind::Custom(_) => {
                let cj = free_or_planar(&j.name, &j.joint_type, &axis);
                let cj = cj.clone().validated().map_err(|p| Error::BadAxis {
                    at: None,
                    joint: j.name.clone(),
                    axis: j.axis.xyz.0,
                    reason: if p == crate::model::custom_joint::CustomJointProblem::Axis(0) {
                        "zero length"
                    } else {
                        "cannot make a plane"
                    },
                })?;
                customs.push(cj);
                DescKind::Custom(customs.len() - 1)
            }
            k => k,
        };
        joints.push(JointDesc {
            name: j.name.clone(),
            kind,
            parent,
            child,
            origin,
            axis,
            lower,
            upper,
        });
    }
    if links.is_empty() {
        return Err(Error::Roots { roots: vec![] });
    }
    Ok(Description {
        name: robot.name.clone(),
        links,
        joints,
        customs,
        joint_order: false,
    })
}

/// URDF `floating` and `planar` joints as custom joints of `Linear(1, 0)` axes, coordinates
/// translations first, then rotations (OpenSim's FreeJoint/PlanarJoint motion):
/// `floating`: `<joint>_tx, _ty, _tz` along the joint frame's axes (in the parent), then
/// `<joint>_rx, _ry, _rz`, body-fixed X-Y-Z rotations; `planar` (normal `n` = the axis):
/// `<joint>_tx, _ty` along two in-plane axes `e₁, e₂` with `e₁ × e₂ = n` (x and y for n = z),
/// then `<joint>_rz` about `n`.
fn free_or_planar(name: &str, kind: &urdf_rs::JointType, axis: &Vector3<f64>) -> CustomJoint {
    use crate::model::CoordinateMotion::{Rotational, Translational};
    let coord = |suffix: &str, motion| CustomCoordinate {
        name: format!("{name}_{suffix}"),
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        motion,
    };
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    if *kind == urdf_rs::JointType::Floating {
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
