//! OpenSim model files (`.osim`) → [`OsimModel`], a format-level description: ground, bodies,
//! joints (each with its parent and child frames resolved to a body, its coordinates and its
//! equivalent [`SpatialTransform`]), constraints listed, everything else listed as skipped.
//! The engine's model description is built from this (a later step); nothing here is dynamics.
//!
//! # What is read
//!
//! `<OpenSimDocument Version="V">` with the OpenSim 4 layout (V ≥ 30517, the version at which
//! OpenSim's own serialization reached the 4.0 form; 4.0 writes 40000, 4.6 writes 40600). Files
//! of OpenSim 3.x (V < 30517: joints inside bodies, `location_in_parent`) are refused with the
//! version named: OpenSim 4 converts them when it opens and saves them.
//!
//! - `<Ground name>`; `<gravity>`.
//! - `<BodySet>`: per `<Body name>`: `mass`, `mass_center` (body frame), `inertia`
//!   (`Ixx Iyy Izz Ixy Ixz Iyz` about the mass centre, body axes); frames in its `<components>`.
//! - `<JointSet>`: CustomJoint, PinJoint, SliderJoint, WeldJoint, UniversalJoint, GimbalJoint,
//!   BallJoint, FreeJoint, PlanarJoint; `socket_parent_frame` / `socket_child_frame` resolved
//!   through `PhysicalOffsetFrame`s (in the joint's `<frames>`, a body's or the model's
//!   `<components>`; chains of offsets composed) to a body or ground. A frame's `orientation`
//!   is a body-fixed X-Y-Z rotation sequence (`Rotation::setRotationToBodyFixedXYZ`).
//! - Coordinates: `default_value`, `default_speed_value`, `range`, `clamped`, `locked`,
//!   `prescribed` (and `prescribed_function`); the motion type is derived as OpenSim derives it.
//! - `<ConstraintSet>`: listed by type and name (OpenSim's inverse dynamics ignores constraints:
//!   `InverseDynamicsSolver` calls Simbody's `calcResidualForceIgnoringConstraints`).
//! - Forces and muscles, markers, contact geometry, controllers, probes, other components,
//!   attached geometry and wrap objects: listed in [`OsimModel::skipped`].
//!
//! # Joints as spatial transforms
//!
//! Every joint is given as OpenSim's `CustomJoint` describes motion (Simbody's
//! `MobilizedBody::FunctionBased`, `MobilizedBodyImpl.h` `calcMobilizerTransformFromQ`):
//! from the parent frame F to the child frame M, `R_FM = Rot(f₁, a₁)·Rot(f₂, a₂)·Rot(f₃, a₃)`
//! — rotations about the three rotation axes in turn, each about the axis as carried by the
//! rotations before it (body-fixed) — and `p_FM = f₄·a₄ + f₅·a₅ + f₆·a₆`, translations along the
//! three translation axes **fixed in F** (not rotated). Axes are normalized; fᵢ is the axis's
//! function of its coordinates. The other joint types are Simbody mobilizers whose motion is
//! exactly such a transform (see [`JointType`] for each, with the source read):
//!
//! | type | rotations | translations | coordinates, in order |
//! |---|---|---|---|
//! | PinJoint | z | — | rz |
//! | SliderJoint | — | x | tx |
//! | WeldJoint | — | — | none |
//! | UniversalJoint | x, then y | — | rx, ry |
//! | GimbalJoint | x, y, z body-fixed | — | rx, ry, rz |
//! | BallJoint | x, y, z body-fixed | — | rx, ry, rz (speeds: ω, see below) |
//! | FreeJoint | x, y, z body-fixed | x, y, z along F | rx, ry, rz, tx, ty, tz (speeds: ω, v) |
//! | PlanarJoint | z | x, y along F | rz, tx, ty |
//!
//! For all but two, the generalized speeds are the coordinates' rates (`u = q̇`). Simbody's Ball
//! and Free mobilizers, which OpenSim's BallJoint and FreeJoint are, keep `u = ω_FM` expressed
//! in F (and `v_FM` in F) even with the Euler-angle option OpenSim turns on
//! (`Model::initializeState` → `setUseEulerAngles(true)`; `MobilizedBody_Ball.h`,
//! `MobilizedBody_Free.h`): the configuration equals the transform above, the speeds and so the
//! generalized forces do not. Those joints carry [`Speeds::AngularVelocity`] and become custom
//! joints with [`crate::model::JointSpeeds::AngularVelocity`] (`Model::from_osim`);
//! [`OsimModel::require_coordinate_rates`] refuses them by name for a caller that needs `u = q̇`.
//!
//! # Refusals
//!
//! Everything that cannot be represented exactly is a [`LoadError`] naming the component:
//! unknown joint or function types, a transform axis driven by several coordinates, collinear
//! rotation or translation axes (OpenSim refuses them too), a coordinate listed by a CustomJoint
//! but used by no axis, a frame path that leads nowhere or in a circle, numbers that are not
//! finite. Every error carries the file name, line and column.

// `LoadError` carries the file, line, column and component at fault (about 140 bytes): the
// reader runs once per file, so returning it by value costs nothing that matters.
#![allow(clippy::result_large_err)]

use super::error::LoadError;
use crate::error::NameKind;
pub use crate::model::function::{Function, FunctionError};
use nalgebra::{Matrix3, Rotation3, Vector3};
use quick_xml::events::Event;
use std::collections::HashMap;
use std::path::Path;

/// Largest `.osim` accepted, in bytes (the largest public full-body models are about 1 MB).
pub const MAX_OSIM_BYTES: usize = 64 * 1024 * 1024;
/// Deepest element nesting accepted (a model needs about 12 levels, each nested
/// `MultiplierFunction` two more).
pub const MAX_OSIM_DEPTH: usize = 64;
/// Most elements accepted: 70 times the largest public full-body models (Rajagopal 2016,
/// about 7,000 elements), and what keeps a file of tiny elements within about 150 MB and a
/// second (the reader holds the element tree: about 300 bytes per element with the
/// components it lists; `benches/load_growth.rs`).
pub const MAX_OSIM_ELEMENTS: usize = 500_000;
/// Largest magnitude accepted for a number the dynamics uses (SI units).
pub const MAX_MAGNITUDE: f64 = 1e9;
/// Oldest document version read: the OpenSim 4 layout.
pub const MIN_VERSION: u32 = 30517;

pub use super::error::Position;

/// A model read from an `.osim` file.
#[derive(Clone, Debug, PartialEq)]
pub struct OsimModel {
    /// The `<Model name>`.
    pub name: String,
    /// The document's `Version`.
    pub version: u32,
    /// The ground frame's name (`ground`).
    pub ground: String,
    /// Gravity in ground, m/s² (`<gravity>`; OpenSim's default `0 -9.80665 0` when absent).
    pub gravity: Vector3<f64>,
    /// The bodies, in file order.
    pub bodies: Vec<OsimBody>,
    /// The joints, in file order.
    pub joints: Vec<OsimJoint>,
    /// The constraints, in file order (listed, not applied).
    pub constraints: Vec<Component>,
    /// Everything else that was read past: forces, markers, geometry, ….
    pub skipped: Vec<Component>,
    /// Where the `<Model>` element starts.
    pub at: Position,
}

/// A component listed by type and name.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// The set or owner it was found in (`ForceSet`, `MarkerSet`, `Body 'pelvis'`, …).
    pub owner: String,
    /// Its type (the element name, e.g. `Thelen2003Muscle`).
    pub kind: String,
    /// Its `name` attribute (empty when it has none).
    pub name: String,
    /// For constraints: whether OpenSim would enforce it (`isEnforced`, default true).
    pub enforced: Option<bool>,
    /// Where it starts.
    pub at: Position,
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq)]
pub struct OsimBody {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub mass_center: Vector3<f64>,
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the centre of mass in body axes, kg·m².
    pub inertia: [f64; 6],
    /// Where it starts.
    pub at: Position,
}

impl OsimBody {
    /// The inertia tensor about the centre of mass, body axes.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.inertia;
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }
}

/// Ground or a body (index into [`OsimModel::bodies`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyRef {
    /// The ground frame.
    Ground,
    /// A body.
    Body(usize),
}

/// One `PhysicalOffsetFrame` as written.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameOffset {
    /// Its name.
    pub name: String,
    /// `translation` in its parent frame, m.
    pub translation: Vector3<f64>,
    /// `orientation`: body-fixed X-Y-Z rotation angles relative to its parent frame, rad.
    pub orientation: Vector3<f64>,
}

impl FrameOffset {
    /// `R = Rx(θ₁)·Ry(θ₂)·Rz(θ₃)`: the offset frame's axes in its parent frame.
    pub fn rotation(&self) -> Matrix3<f64> {
        body_fixed_xyz(&self.orientation)
    }
}

/// `Rx(a)·Ry(b)·Rz(c)` (Simbody `setRotationToBodyFixedXYZ`).
pub fn body_fixed_xyz(angles: &Vector3<f64>) -> Matrix3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), angles.x);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), angles.y);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), angles.z);
    *(rx * ry * rz).matrix()
}

/// A joint's parent or child frame: fixed on a body (or ground) through zero or more offsets.
#[derive(Clone, Debug, PartialEq)]
pub struct JointFrame {
    /// The socket path as written.
    pub path: String,
    /// The body the frame is fixed on.
    pub body: BodyRef,
    /// The offsets from the body outward (empty: the body frame itself).
    pub offsets: Vec<FrameOffset>,
    /// The frame's axes in the body frame (the offsets' rotations composed).
    pub rotation: Matrix3<f64>,
    /// The frame's origin in the body frame, m.
    pub translation: Vector3<f64>,
}

/// OpenSim's joint types read here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// `CustomJoint`: its `SpatialTransform` as written.
    Custom,
    /// `PinJoint` (Simbody `Pin`): rotation about the common z axis (`MobilizedBody_Pin.h`).
    Pin,
    /// `SliderJoint` (Simbody `Slider`): translation along the common x axis.
    Slider,
    /// `WeldJoint` (Simbody `Weld`): no motion.
    Weld,
    /// `UniversalJoint` (Simbody `Universal`): about x, then the new y; `u = q̇`.
    Universal,
    /// `GimbalJoint` (Simbody `Gimbal`): body-fixed x-y-z; `u = q̇` (`MobilizedBody_Gimbal.h`:
    /// "exactly equivalent to a series of three pin joints").
    Gimbal,
    /// `BallJoint` (Simbody `Ball`): body-fixed x-y-z angles (OpenSim's Euler-angle option),
    /// `u = ω_FM` in F.
    Ball,
    /// `FreeJoint` (Simbody `Free`): body-fixed x-y-z angles then translations along F's axes;
    /// `u = (ω_FM, v_FM)` in F.
    Free,
    /// `PlanarJoint` (Simbody `Planar`): rotation about z, translations along F's x and y.
    Planar,
}

impl JointType {
    /// OpenSim's element name.
    pub fn name(self) -> &'static str {
        match self {
            JointType::Custom => "CustomJoint",
            JointType::Pin => "PinJoint",
            JointType::Slider => "SliderJoint",
            JointType::Weld => "WeldJoint",
            JointType::Universal => "UniversalJoint",
            JointType::Gimbal => "GimbalJoint",
            JointType::Ball => "BallJoint",
            JointType::Free => "FreeJoint",
            JointType::Planar => "PlanarJoint",
        }
    }

    fn from_name(name: &str) -> Option<JointType> {
        Some(match name {
            "CustomJoint" => JointType::Custom,
            "PinJoint" => JointType::Pin,
            "SliderJoint" => JointType::Slider,
            "WeldJoint" => JointType::Weld,
            "UniversalJoint" => JointType::Universal,
            "GimbalJoint" => JointType::Gimbal,
            "BallJoint" => JointType::Ball,
            "FreeJoint" => JointType::Free,
            "PlanarJoint" => JointType::Planar,
            _ => return None,
        })
    }

    /// The fixed joints' coordinates (motion type and the spatial axis each drives: 0–2
    /// rotations, 3–5 translations) and the six axes; `None` for `CustomJoint`.
    #[allow(clippy::type_complexity)]
    fn layout(self) -> Option<(&'static [(MotionType, usize)], [[f64; 3]; 6])> {
        use MotionType::{Rotational as R, Translational as T};
        const X: [f64; 3] = [1.0, 0.0, 0.0];
        const Y: [f64; 3] = [0.0, 1.0, 0.0];
        const Z: [f64; 3] = [0.0, 0.0, 1.0];
        const XYZ: [[f64; 3]; 6] = [X, Y, Z, X, Y, Z];
        Some(match self {
            JointType::Custom => return None,
            // Rotation about z first; x and y complete an independent set (they carry no motion).
            JointType::Pin => (&[(R, 0)], [Z, X, Y, X, Y, Z]),
            JointType::Slider => (&[(T, 3)], XYZ),
            JointType::Weld => (&[], XYZ),
            JointType::Universal => (&[(R, 0), (R, 1)], XYZ),
            JointType::Gimbal | JointType::Ball => (&[(R, 0), (R, 1), (R, 2)], XYZ),
            JointType::Free => (&[(R, 0), (R, 1), (R, 2), (T, 3), (T, 4), (T, 5)], XYZ),
            JointType::Planar => (&[(R, 0), (T, 3), (T, 4)], [Z, X, Y, X, Y, Z]),
        })
    }
}

/// How a coordinate moves its joint, derived as OpenSim's `CustomJoint::constructCoordinates`
/// does: rotational (translational) if a rotation (translation) axis moves by a
/// `LinearFunction` of slope ±1 of it (the last such axis decides), else coupled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionType {
    /// An angle, rad.
    Rotational,
    /// A distance, m.
    Translational,
    /// Anything else (e.g. a knee angle that also translates the tibia by a spline).
    Coupled,
}

/// What a joint's generalized speeds are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speeds {
    /// `u = q̇`: the joint is exactly its spatial transform.
    CoordinateRates,
    /// `u` = the angular velocity ω_FM in F (then, for FreeJoint, v_FM in F): BallJoint and
    /// FreeJoint.
    AngularVelocity,
}

/// A generalized coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// Name.
    pub name: String,
    /// Derived motion type.
    pub motion_type: MotionType,
    /// `default_value` (rad or m).
    pub default_value: f64,
    /// `default_speed_value`.
    pub default_speed_value: f64,
    /// `range` `[min, max]`.
    pub range: [f64; 2],
    /// `clamped`.
    pub clamped: bool,
    /// `locked`.
    pub locked: bool,
    /// `prescribed`.
    pub prescribed: bool,
    /// `prescribed_function` of time, when given.
    pub prescribed_function: Option<Function>,
    /// Where it starts (the joint's position for a coordinate the file does not list).
    pub at: Position,
}

/// One of the six axes of a spatial transform.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformAxis {
    /// Unit axis (normalized as Simbody normalizes it): rotations about it in the frame the
    /// earlier rotations produced, translations along it in the parent frame F.
    pub axis: Vector3<f64>,
    /// The coordinate driving it (index into the joint's coordinates), `None` for a constant.
    pub coordinate: Option<usize>,
    /// Angle (rad) or displacement (m) as a function of that coordinate.
    pub function: Function,
}

/// OpenSim's `SpatialTransform`: three rotation axes then three translation axes.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialTransform {
    /// `rotation1..3`, `translation1..3`.
    pub axes: [TransformAxis; 6],
}

impl SpatialTransform {
    /// The motion `X_FM(q)` for the joint's coordinates `q`: `(R_FM, p_FM)`, with R_FM the
    /// child frame's axes in the parent frame and p_FM its origin in the parent frame.
    pub fn transform(&self, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
        let value = |a: &TransformAxis| match a.coordinate {
            Some(i) => a.function.value(q.get(i).copied().unwrap_or(f64::NAN)),
            None => a.function.value(0.0),
        };
        let mut r = Matrix3::identity();
        for a in &self.axes[..3] {
            let axis = nalgebra::Unit::new_unchecked(a.axis);
            r *= Rotation3::from_axis_angle(&axis, value(a)).matrix();
        }
        let mut p = Vector3::zeros();
        for a in &self.axes[3..] {
            p += a.axis * value(a);
        }
        (r, p)
    }
}

/// A joint.
#[derive(Clone, Debug, PartialEq)]
pub struct OsimJoint {
    /// Name.
    pub name: String,
    /// OpenSim type.
    pub kind: JointType,
    /// Parent frame (F).
    pub parent: JointFrame,
    /// Child frame (M).
    pub child: JointFrame,
    /// Coordinates in mobility order (for a CustomJoint, the order of first use by its axes,
    /// as OpenSim reorders them).
    pub coordinates: Vec<Coordinate>,
    /// The joint's motion from F to M.
    pub transform: SpatialTransform,
    /// What its generalized speeds are.
    pub speeds: Speeds,
    /// Where it starts.
    pub at: Position,
}

impl OsimModel {
    /// Reads an `.osim` file.
    ///
    /// # Errors
    /// [`LoadError::Io`] when the file cannot be read, [`LoadError::TooLarge`] above
    /// [`MAX_OSIM_BYTES`] (counted while reading), and those of [`parse_osim`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<OsimModel, LoadError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = super::read_bounded(path, &file, MAX_OSIM_BYTES)?;
        parse_osim(&text, &file)
    }

    /// All coordinates, joint by joint in file order.
    pub fn coordinates(&self) -> impl Iterator<Item = (&OsimJoint, &Coordinate)> {
        self.joints
            .iter()
            .flat_map(|j| j.coordinates.iter().map(move |c| (j, c)))
    }

    /// The body named `name`.
    pub fn body(&self, name: &str) -> Option<&OsimBody> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// The joint named `name`.
    pub fn joint(&self, name: &str) -> Option<&OsimJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// Refuses, by name, a joint whose generalized speeds are not its coordinates' rates
    /// (BallJoint, FreeJoint), for a caller that treats every speed as a coordinate's rate.
    /// `Model::from_osim` does not need it: it builds those joints with angular-velocity speeds.
    /// `file` names the model in the error.
    ///
    /// # Errors
    /// [`LoadError::Unsupported`] naming the first BallJoint or FreeJoint.
    pub fn require_coordinate_rates(&self, file: &str) -> Result<(), LoadError> {
        match self
            .joints
            .iter()
            .find(|j| j.speeds == Speeds::AngularVelocity)
        {
            Some(j) => Err(LoadError::Unsupported {
                file: file.to_string(),
                line: j.at.line,
                column: j.at.column,
                component: format!("{} '{}'", j.kind.name(), j.name),
                reason: "its generalized speeds are the angular velocity in the parent frame \
                         (Simbody's Ball/Free mobilizer, also with OpenSim's Euler angles), not the \
                         rates of its three angles, so its generalized forces differ from those of \
                         the equivalent spatial transform"
                    .into(),
            }),
            None => Ok(()),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The element tree: one pass of quick-xml, bounded, with positions.

pub(crate) struct Node {
    pub(crate) name: String,
    pub(crate) attrs: Vec<(String, String)>,
    pub(crate) text: String,
    pub(crate) children: Vec<usize>,
    pub(crate) at: Position,
}

pub(crate) struct Tree {
    pub(crate) nodes: Vec<Node>,
}

pub(crate) fn read_tree(xml: &str, file: &str) -> Result<Tree, LoadError> {
    if xml.len() > MAX_OSIM_BYTES {
        return Err(LoadError::TooLarge {
            file: file.into(),
            line: 1,
            column: 1,
            what: format!("{} bytes, above the {MAX_OSIM_BYTES} byte bound", xml.len()),
        });
    }
    // Line and column counted forward from the previous event (linear in the file).
    let mut cursor = super::Cursor::new(xml);
    let mut pos = |offset: u64| cursor.pos(usize::try_from(offset).unwrap_or(usize::MAX));
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut nodes: Vec<Node> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let xml_err = |at: Position, message: String| LoadError::Xml {
        file: file.into(),
        line: at.line,
        column: at.column,
        message,
    };
    loop {
        let offset = reader.buffer_position();
        let event = match reader.read_event() {
            Ok(event) => event,
            Err(e) => return Err(xml_err(pos(reader.error_position()), e.to_string())),
        };
        let at = pos(offset);
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                if nodes.len() >= MAX_OSIM_ELEMENTS {
                    return Err(LoadError::TooLarge {
                        file: file.into(),
                        line: at.line,
                        column: at.column,
                        what: format!("more than {MAX_OSIM_ELEMENTS} elements"),
                    });
                }
                if stack.len() >= MAX_OSIM_DEPTH {
                    return Err(LoadError::TooLarge {
                        file: file.into(),
                        line: at.line,
                        column: at.column,
                        what: format!("elements nested deeper than {MAX_OSIM_DEPTH} levels"),
                    });
                }
                if stack.is_empty() && !nodes.is_empty() {
                    return Err(xml_err(at, "a second root element".into()));
                }
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                let attrs = super::read_attributes(e)
                    .map_err(|message| xml_err(at, message))?
                    .into_iter()
                    .map(|(k, v)| (k.into_owned(), v.into_owned()))
                    .collect();
                let index = nodes.len();
                nodes.push(Node {
                    name,
                    attrs,
                    text: String::new(),
                    children: Vec::new(),
                    at,
                });
                if let Some(&parent) = stack.last() {
                    nodes[parent].children.push(index);
                }
                if matches!(event, Event::Start(_)) {
                    stack.push(index);
                }
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Text(t) => {
                let s = t.decode().map_err(|e| xml_err(at, e.to_string()))?;
                match stack.last() {
                    Some(&i) => nodes[i].text.push_str(&s),
                    None if !s.trim().is_empty() => {
                        return Err(xml_err(at, "text outside the root element".into()))
                    }
                    None => {}
                }
            }
            Event::CData(t) => {
                let s = t.decode().map_err(|e| xml_err(at, e.to_string()))?;
                if let Some(&i) = stack.last() {
                    nodes[i].text.push_str(&s);
                }
            }
            Event::GeneralRef(r) => {
                let resolved = match r.resolve_char_ref() {
                    Ok(Some(c)) => c.to_string(),
                    Ok(None) => {
                        let name = r.decode().map_err(|e| xml_err(at, e.to_string()))?;
                        quick_xml::escape::resolve_xml_entity(&name)
                            .ok_or_else(|| xml_err(at, format!("unknown entity &{name};")))?
                            .to_string()
                    }
                    Err(e) => return Err(xml_err(at, e.to_string())),
                };
                if let Some(&i) = stack.last() {
                    nodes[i].text.push_str(&resolved);
                }
            }
            Event::DocType(_) => {
                return Err(xml_err(
                    at,
                    "document type declarations (<!DOCTYPE …>) are not accepted".into(),
                ))
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(&open) = stack.last() {
        return Err(xml_err(
            nodes[open].at,
            format!("element <{}> is never closed", nodes[open].name),
        ));
    }
    if nodes.is_empty() {
        return Err(xml_err(
            Position { line: 1, column: 1 },
            "no root element".into(),
        ));
    }
    Ok(Tree { nodes })
}

// ---------------------------------------------------------------------------------------------
// Interpretation.

pub(crate) struct Ctx<'t> {
    pub(crate) tree: &'t Tree,
    pub(crate) file: &'t str,
}

impl<'t> Ctx<'t> {
    pub(crate) fn node(&self, i: usize) -> &'t Node {
        &self.tree.nodes[i]
    }

    pub(crate) fn children(&self, i: usize) -> impl Iterator<Item = usize> + 't {
        self.tree.nodes[i].children.iter().copied()
    }

    pub(crate) fn child(&self, i: usize, name: &str) -> Option<usize> {
        self.children(i).find(|&c| self.node(c).name == name)
    }

    pub(crate) fn attr(&self, i: usize, key: &str) -> Option<&'t str> {
        self.node(i)
            .attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    pub(crate) fn name_of(&self, i: usize) -> String {
        self.attr(i, "name").unwrap_or("").to_string()
    }

    pub(crate) fn describe(&self, i: usize) -> String {
        format!("{} '{}'", self.node(i).name, self.name_of(i))
    }

    pub(crate) fn missing(&self, i: usize, component: &str, missing: &str) -> LoadError {
        let at = self.node(i).at;
        LoadError::MissingElement {
            file: self.file.into(),
            line: at.line,
            column: at.column,
            element: component.into(),
            missing: missing.into(),
        }
    }

    pub(crate) fn bad(&self, i: usize, component: &str, reason: impl Into<String>) -> LoadError {
        let n = self.node(i);
        let mut text: String = n.text.trim().chars().take(80).collect();
        if n.text.trim().chars().count() > 80 {
            text.push('…');
        }
        LoadError::BadValue {
            file: self.file.into(),
            line: n.at.line,
            column: n.at.column,
            component: component.into(),
            field: n.name.clone(),
            reason: format!("{} (\"{text}\")", reason.into()),
        }
    }

    pub(crate) fn unsupported(
        &self,
        i: usize,
        component: &str,
        reason: impl Into<String>,
    ) -> LoadError {
        let at = self.node(i).at;
        LoadError::Unsupported {
            file: self.file.into(),
            line: at.line,
            column: at.column,
            component: component.into(),
            reason: reason.into(),
        }
    }

    pub(crate) fn bad_frame(
        &self,
        i: usize,
        component: &str,
        reason: impl Into<String>,
    ) -> LoadError {
        let at = self.node(i).at;
        LoadError::BadFrame {
            file: self.file.into(),
            line: at.line,
            column: at.column,
            component: component.into(),
            reason: reason.into(),
        }
    }

    /// Whitespace-separated numbers of element `i`: exactly `n` when `n` is `Some`.
    pub(crate) fn numbers(
        &self,
        i: usize,
        component: &str,
        n: Option<usize>,
    ) -> Result<Vec<f64>, LoadError> {
        let text = &self.node(i).text;
        let mut out = Vec::new();
        // OpenSim writes vectors space-separated; some tools put parentheses or commas around
        // SimTK::Vec3 values ("(0,0,0)" is SimTK's own text form).
        for token in text
            .split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')')
            .filter(|t| !t.is_empty())
        {
            let v: f64 = parse_f64(token)
                .ok_or_else(|| self.bad(i, component, format!("has '{token}', not a number")))?;
            if !v.is_finite() {
                return Err(self.bad(i, component, format!("has '{token}', not finite")));
            }
            out.push(v);
        }
        if let Some(n) = n {
            if out.len() != n {
                return Err(self.bad(
                    i,
                    component,
                    format!("has {} numbers, expected {n}", out.len()),
                ));
            }
        }
        Ok(out)
    }

    /// Like [`Ctx::numbers`], also bounded by [`MAX_MAGNITUDE`] (values the dynamics uses).
    pub(crate) fn bounded(
        &self,
        i: usize,
        component: &str,
        n: Option<usize>,
    ) -> Result<Vec<f64>, LoadError> {
        let v = self.numbers(i, component, n)?;
        if let Some(x) = v.iter().find(|x| x.abs() > MAX_MAGNITUDE) {
            return Err(self.bad(
                i,
                component,
                format!("has {x:e}, larger in magnitude than {MAX_MAGNITUDE:e}"),
            ));
        }
        Ok(v)
    }

    pub(crate) fn vec3(&self, i: usize, component: &str) -> Result<Vector3<f64>, LoadError> {
        let v = self.bounded(i, component, Some(3))?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    }

    pub(crate) fn child_vec3(
        &self,
        i: usize,
        name: &str,
        component: &str,
        default: Vector3<f64>,
    ) -> Result<Vector3<f64>, LoadError> {
        match self.child(i, name) {
            Some(c) => self.vec3(c, component),
            None => Ok(default),
        }
    }

    pub(crate) fn child_f64(
        &self,
        i: usize,
        name: &str,
        component: &str,
        default: f64,
    ) -> Result<f64, LoadError> {
        match self.child(i, name) {
            Some(c) => Ok(self.bounded(c, component, Some(1))?[0]),
            None => Ok(default),
        }
    }

    pub(crate) fn child_bool(
        &self,
        i: usize,
        name: &str,
        component: &str,
        default: bool,
    ) -> Result<bool, LoadError> {
        match self.child(i, name) {
            Some(c) => match self.node(c).text.trim() {
                "true" | "True" | "TRUE" | "1" => Ok(true),
                "false" | "False" | "FALSE" | "0" => Ok(false),
                _ => Err(self.bad(c, component, "is not true or false")),
            },
            None => Ok(default),
        }
    }

    pub(crate) fn child_text(&self, i: usize, name: &str) -> Option<&'t str> {
        self.child(i, name).map(|c| self.node(c).text.trim())
    }

    /// The elements of a set's `<objects>` (the set element itself if it has none).
    pub(crate) fn objects(&self, set: usize) -> Vec<usize> {
        match self.child(set, "objects") {
            Some(o) => self.children(o).collect(),
            None => Vec::new(),
        }
    }
}

/// Rust's float syntax plus the spellings C++ streams write (`inf`, `nan`, `1.#INF`).
fn parse_f64(token: &str) -> Option<f64> {
    if let Ok(v) = token.parse() {
        return Some(v);
    }
    match token {
        "1.#INF" | "Infinity" => Some(f64::INFINITY),
        "-1.#INF" | "-Infinity" => Some(f64::NEG_INFINITY),
        "1.#QNAN" | "-1.#IND" | "NaN" => Some(f64::NAN),
        _ => None,
    }
}

/// Parses one OpenSim function element (`<SimmSpline>`, `<LinearFunction>`, …); `component`
/// names its owner in errors.
fn function(ctx: &Ctx<'_>, i: usize, component: &str) -> Result<Function, LoadError> {
    let n = ctx.node(i);
    let fn_err = |source: FunctionError| LoadError::Function {
        file: ctx.file.into(),
        line: n.at.line,
        column: n.at.column,
        component: component.into(),
        source,
    };
    let needed = |name: &str| {
        ctx.child(i, name)
            .ok_or_else(|| ctx.missing(i, component, name))
    };
    match n.name.as_str() {
        "Constant" => {
            let v = ctx.child_f64(i, "value", component, 0.0)?;
            Function::constant(v).map_err(fn_err)
        }
        "LinearFunction" => {
            let c = match ctx.child(i, "coefficients") {
                Some(c) => ctx.bounded(c, component, None)?,
                None => vec![1.0, 0.0],
            };
            if c.len() != 2 {
                return Err(ctx.unsupported(
                    i,
                    component,
                    format!(
                        "LinearFunction with {} coefficients (only `slope intercept`, a function \
                         of one coordinate, is supported)",
                        c.len()
                    ),
                ));
            }
            Function::linear(c[0], c[1]).map_err(fn_err)
        }
        "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" | "PiecewiseLinearFunction" => {
            let x = ctx.numbers(needed("x")?, component, None)?;
            let y = ctx.numbers(needed("y")?, component, None)?;
            if n.name == "PiecewiseLinearFunction" {
                Function::piecewise_linear(x, y).map_err(fn_err)
            } else {
                Function::simm_spline(x, y).map_err(fn_err)
            }
        }
        "PolynomialFunction" => {
            let c = match ctx.child(i, "coefficients") {
                Some(c) => ctx.numbers(c, component, None)?,
                None => vec![1.0],
            };
            Function::polynomial(c).map_err(fn_err)
        }
        "MultiplierFunction" => {
            let scale = ctx.child_f64(i, "scale", component, 1.0)?;
            let holder = needed("function")?;
            let inner = ctx
                .children(holder)
                .next()
                .ok_or_else(|| ctx.missing(holder, component, "a function"))?;
            let f = function(ctx, inner, component)?;
            Function::multiplier(scale, f).map_err(fn_err)
        }
        other => Err(ctx.unsupported(
            i,
            component,
            format!(
                "function type {other} (supported: Constant, LinearFunction, SimmSpline, \
                 NaturalCubicSpline, PiecewiseLinearFunction, PolynomialFunction, \
                 MultiplierFunction)"
            ),
        )),
    }
}

/// Parses a lone OpenSim function element, e.g.
/// `<SimmSpline><x>0 1 2</x><y>0 1 0</y></SimmSpline>` (also inside an `<OpenSimDocument>`).
///
/// # Errors
/// [`LoadError`] for malformed XML, an unknown function type, or a function that cannot be
/// built ([`LoadError::Function`]).
pub fn parse_function(xml: &str, file: &str) -> Result<Function, LoadError> {
    let tree = read_tree(xml, file)?;
    let ctx = Ctx { tree: &tree, file };
    let mut i = 0;
    if ctx.node(0).name == "OpenSimDocument" {
        i = ctx
            .children(0)
            .next()
            .ok_or_else(|| ctx.missing(0, "OpenSimDocument", "a function"))?;
    }
    let component = ctx.node(i).name.clone();
    function(&ctx, i, &component)
}

/// Reads `.osim` text; `file` names it in errors.
///
/// # Errors
/// A [`LoadError`] with line, column and component: malformed XML, the bounds, a root other
/// than `<OpenSimDocument>` ([`LoadError::NotAModel`]), an old or missing version
/// ([`LoadError::Version`]), missing or malformed elements, duplicate names, bad frames,
/// functions that cannot be built, and anything the engine cannot represent exactly
/// ([`LoadError::Unsupported`]).
pub fn parse_osim(xml: &str, file: &str) -> Result<OsimModel, LoadError> {
    let tree = read_tree(xml, file)?;
    let ctx = Ctx { tree: &tree, file };
    let root = ctx.node(0);
    let not_model = |at: Position, message: String| LoadError::NotAModel {
        file: file.into(),
        line: at.line,
        column: at.column,
        message,
    };
    if root.name != "OpenSimDocument" {
        return Err(not_model(
            root.at,
            format!(
                "the root element is <{}>, an OpenSim model file needs <OpenSimDocument>",
                root.name
            ),
        ));
    }
    let version_text = ctx.attr(0, "Version").unwrap_or("").trim().to_string();
    let version_err = |reason: &str| LoadError::Version {
        file: file.into(),
        line: root.at.line,
        column: root.at.column,
        version: if version_text.is_empty() {
            "(none)".into()
        } else {
            version_text.clone()
        },
        reason: reason.into(),
    };
    let version: u32 = version_text
        .parse()
        .map_err(|_| version_err("not a version number"))?;
    if version < MIN_VERSION {
        return Err(version_err(&format!(
            "older than {MIN_VERSION}, the OpenSim 4 layout read here (OpenSim 3.x files keep \
             joints inside bodies); open and save the model with OpenSim 4, which converts it"
        )));
    }
    let model = ctx
        .child(0, "Model")
        .ok_or_else(|| not_model(root.at, "<OpenSimDocument> holds no <Model>".into()))?;
    Reader::new(&ctx, model, version).read()
}

/// A frame known by path: fixed on a body through a parent frame and an offset.
#[derive(Clone)]
enum FrameDef {
    Ground,
    Body(usize),
    /// An offset frame: its element, its absolute path, and its socket_parent path resolved.
    Offset {
        node: usize,
        path: String,
    },
}

struct Reader<'c, 't> {
    ctx: &'c Ctx<'t>,
    model: usize,
    version: u32,
    ground: String,
    bodies: Vec<OsimBody>,
    body_index: HashMap<String, usize>,
    /// Absolute path → frame.
    frames: HashMap<String, FrameDef>,
    skipped: Vec<Component>,
}

/// Joins `relative` onto the absolute `base` path, resolving `.` and `..`.
fn join_path(base: &str, relative: &str) -> Option<String> {
    let mut parts: Vec<&str> = if relative.starts_with('/') {
        Vec::new()
    } else {
        base.split('/').filter(|s| !s.is_empty()).collect()
    };
    for seg in relative.split('/').filter(|s| !s.is_empty()) {
        match seg {
            "." => {}
            ".." => {
                parts.pop()?;
            }
            s => parts.push(s),
        }
    }
    Some(format!("/{}", parts.join("/")))
}

impl<'c, 't> Reader<'c, 't> {
    fn new(ctx: &'c Ctx<'t>, model: usize, version: u32) -> Self {
        Reader {
            ctx,
            model,
            version,
            ground: "ground".into(),
            bodies: Vec::new(),
            body_index: HashMap::new(),
            frames: HashMap::new(),
            skipped: Vec::new(),
        }
    }

    fn skip(&mut self, owner: &str, i: usize) {
        let ctx = self.ctx;
        self.skipped.push(Component {
            owner: owner.into(),
            kind: ctx.node(i).name.clone(),
            name: ctx.name_of(i),
            enforced: None,
            at: ctx.node(i).at,
        });
    }

    fn add_frame(&mut self, path: String, def: FrameDef, i: usize) -> Result<(), LoadError> {
        if self.frames.insert(path.clone(), def).is_some() {
            let at = self.ctx.node(i).at;
            return Err(LoadError::DuplicateName {
                file: self.ctx.file.into(),
                line: at.line,
                column: at.column,
                kind: NameKind::Frame,
                name: path,
            });
        }
        Ok(())
    }

    /// Registers the `PhysicalOffsetFrame`s among `list`'s children under `base`; lists the
    /// other components as skipped.
    fn offset_frames(&mut self, list: usize, base: &str, owner: &str) -> Result<(), LoadError> {
        let ctx = self.ctx;
        for c in ctx.children(list).collect::<Vec<_>>() {
            if ctx.node(c).name == "PhysicalOffsetFrame" {
                let name = ctx.name_of(c);
                if name.is_empty() {
                    return Err(ctx.bad(c, "PhysicalOffsetFrame", "has no name"));
                }
                let path = format!("{}/{}", base.trim_end_matches('/'), name);
                self.add_frame(path.clone(), FrameDef::Offset { node: c, path }, c)?;
            } else {
                self.skip(owner, c);
            }
        }
        Ok(())
    }

    fn read(mut self) -> Result<OsimModel, LoadError> {
        let ctx = self.ctx;
        let m = self.model;
        let model_name = ctx.name_of(m);
        let gravity = ctx.child_vec3(
            m,
            "gravity",
            &format!("Model '{model_name}'"),
            Vector3::new(0.0, -9.80665, 0.0),
        )?;
        if let Some(g) = ctx.child(m, "Ground") {
            let name = ctx.name_of(g);
            if !name.is_empty() {
                self.ground = name;
            }
            if let Some(list) = ctx.child(g, "components") {
                self.offset_frames(list, "/ground", "Ground")?;
            }
            self.skip_frame_parts(g, "Ground");
        }
        self.frames.insert("/ground".into(), FrameDef::Ground);
        // Bodies first: joints refer to them.
        if let Some(set) = ctx.child(m, "BodySet") {
            for b in ctx.objects(set) {
                self.body(b)?;
            }
        }
        if let Some(list) = ctx.child(m, "components") {
            self.offset_frames(list, "/", "Model components")?;
        }
        // Joint frames are registered before any joint is read: a joint may use another
        // joint's frame.
        let joint_nodes: Vec<usize> = match ctx.child(m, "JointSet") {
            Some(set) => ctx.objects(set),
            None => Vec::new(),
        };
        for &j in &joint_nodes {
            let name = ctx.name_of(j);
            if let Some(list) = ctx.child(j, "frames") {
                self.offset_frames(list, &format!("/jointset/{name}"), &ctx.describe(j))?;
            }
        }
        let mut joints = Vec::with_capacity(joint_nodes.len());
        let mut joint_names: HashMap<String, ()> = HashMap::new();
        let mut coord_names: HashMap<String, ()> = HashMap::new();
        for &j in &joint_nodes {
            let joint = self.joint(j)?;
            if joint_names.insert(joint.name.clone(), ()).is_some() {
                return Err(LoadError::DuplicateName {
                    file: ctx.file.into(),
                    line: joint.at.line,
                    column: joint.at.column,
                    kind: NameKind::Joint,
                    name: joint.name,
                });
            }
            for c in &joint.coordinates {
                if coord_names.insert(c.name.clone(), ()).is_some() {
                    return Err(LoadError::DuplicateName {
                        file: ctx.file.into(),
                        line: c.at.line,
                        column: c.at.column,
                        kind: NameKind::Coordinate,
                        name: c.name.clone(),
                    });
                }
            }
            joints.push(joint);
        }
        let mut constraints = Vec::new();
        if let Some(set) = ctx.child(m, "ConstraintSet") {
            for c in ctx.objects(set) {
                let enforced = ctx.child_bool(c, "isEnforced", &ctx.describe(c), true)?;
                constraints.push(Component {
                    owner: "ConstraintSet".into(),
                    kind: ctx.node(c).name.clone(),
                    name: ctx.name_of(c),
                    enforced: Some(enforced),
                    at: ctx.node(c).at,
                });
            }
        }
        const SETS: [&str; 6] = [
            "ForceSet",
            "MarkerSet",
            "ContactGeometrySet",
            "ControllerSet",
            "ProbeSet",
            "ComponentSet",
        ];
        for set in SETS {
            if let Some(s) = ctx.child(m, set) {
                for c in ctx.objects(s) {
                    self.skip(set, c);
                }
            }
        }
        Ok(OsimModel {
            name: model_name,
            version: self.version,
            ground: self.ground,
            gravity,
            bodies: self.bodies,
            joints,
            constraints,
            skipped: self.skipped,
            at: ctx.node(m).at,
        })
    }

    /// Lists a frame's attached geometry and wrap objects as skipped.
    fn skip_frame_parts(&mut self, i: usize, owner: &str) {
        let ctx = self.ctx;
        if let Some(g) = ctx.child(i, "attached_geometry") {
            for c in ctx.children(g).collect::<Vec<_>>() {
                self.skip(owner, c);
            }
        }
        if let Some(w) = ctx.child(i, "WrapObjectSet") {
            for c in ctx.objects(w) {
                self.skip(owner, c);
            }
        }
    }

    fn body(&mut self, b: usize) -> Result<(), LoadError> {
        let ctx = self.ctx;
        let name = ctx.name_of(b);
        let component = ctx.describe(b);
        if ctx.node(b).name != "Body" {
            return Err(ctx.unsupported(
                b,
                &component,
                "only <Body> is read in a BodySet".to_string(),
            ));
        }
        if name.is_empty() {
            return Err(ctx.bad(b, "Body", "has no name"));
        }
        let mass = ctx.child_f64(b, "mass", &component, 0.0)?;
        let mass_center = ctx.child_vec3(b, "mass_center", &component, Vector3::zeros())?;
        let inertia = match ctx.child(b, "inertia") {
            Some(c) => {
                let v = ctx.bounded(c, &component, Some(6))?;
                [v[0], v[1], v[2], v[3], v[4], v[5]]
            }
            None => [0.0; 6],
        };
        if mass < 0.0 {
            let c = ctx.child(b, "mass").unwrap_or(b);
            return Err(ctx.bad(c, &component, "is negative"));
        }
        let at = ctx.node(b).at;
        if self
            .body_index
            .insert(name.clone(), self.bodies.len())
            .is_some()
        {
            return Err(LoadError::DuplicateName {
                file: ctx.file.into(),
                line: at.line,
                column: at.column,
                kind: NameKind::Body,
                name,
            });
        }
        let path = format!("/bodyset/{name}");
        self.add_frame(path.clone(), FrameDef::Body(self.bodies.len()), b)?;
        if let Some(list) = ctx.child(b, "components") {
            self.offset_frames(list, &path, &component)?;
        }
        self.skip_frame_parts(b, &component);
        self.bodies.push(OsimBody {
            name,
            mass,
            mass_center,
            inertia,
            at,
        });
        Ok(())
    }

    /// Resolves the frame at `path` (relative to `base`) to a body and the offsets from it.
    fn resolve(
        &self,
        base: &str,
        path: &str,
        socket: usize,
        component: &str,
    ) -> Result<JointFrame, LoadError> {
        let ctx = self.ctx;
        let written = path.to_string();
        let mut abs = join_path(base, path).ok_or_else(|| {
            ctx.bad_frame(socket, component, format!("path '{path}' leaves the model"))
        })?;
        let mut offsets = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        loop {
            if seen.contains(&abs) {
                return Err(ctx.bad_frame(
                    socket,
                    component,
                    format!("frame '{written}' is attached to itself through '{abs}'"),
                ));
            }
            seen.push(abs.clone());
            let def = self.frames.get(&abs).cloned().ok_or_else(|| {
                ctx.bad_frame(
                    socket,
                    component,
                    format!("'{written}' (resolved to '{abs}') names no body or frame"),
                )
            })?;
            match def {
                FrameDef::Ground | FrameDef::Body(_) => {
                    let body = match def {
                        FrameDef::Body(b) => BodyRef::Body(b),
                        _ => BodyRef::Ground,
                    };
                    offsets.reverse();
                    let (rotation, translation) = compose(&offsets);
                    return Ok(JointFrame {
                        path: written,
                        body,
                        offsets,
                        rotation,
                        translation,
                    });
                }
                FrameDef::Offset { node, path: own } => {
                    let fc = format!("PhysicalOffsetFrame '{own}'");
                    let translation = ctx.child_vec3(node, "translation", &fc, Vector3::zeros())?;
                    let orientation = ctx.child_vec3(node, "orientation", &fc, Vector3::zeros())?;
                    offsets.push(FrameOffset {
                        name: ctx.name_of(node),
                        translation,
                        orientation,
                    });
                    let parent = ctx
                        .child(node, "socket_parent")
                        .ok_or_else(|| ctx.missing(node, &fc, "socket_parent"))?;
                    let ptext = ctx.node(parent).text.trim();
                    abs = join_path(&own, ptext).ok_or_else(|| {
                        ctx.bad_frame(parent, &fc, format!("path '{ptext}' leaves the model"))
                    })?;
                }
            }
        }
    }

    fn joint(&mut self, j: usize) -> Result<OsimJoint, LoadError> {
        let ctx = self.ctx;
        let tag = ctx.node(j).name.as_str();
        let name = ctx.name_of(j);
        let component = ctx.describe(j);
        let at = ctx.node(j).at;
        let kind = JointType::from_name(tag).ok_or_else(|| {
            ctx.unsupported(
                j,
                &component,
                format!(
                    "joint type {tag} (supported: CustomJoint, PinJoint, SliderJoint, WeldJoint, \
                     UniversalJoint, GimbalJoint, BallJoint, FreeJoint, PlanarJoint)"
                ),
            )
        })?;
        if name.is_empty() {
            return Err(ctx.bad(j, tag, "has no name"));
        }
        if ctx.child(j, "location_in_parent").is_some() || ctx.child(j, "parent_body").is_some() {
            return Err(ctx.unsupported(
                j,
                &component,
                "OpenSim 3.x joint layout (parent_body, location_in_parent) in a version-4 file",
            ));
        }
        let base = format!("/jointset/{name}");
        let socket = |s: &str| -> Result<JointFrame, LoadError> {
            let c = ctx
                .child(j, s)
                .ok_or_else(|| ctx.missing(j, &component, s))?;
            let path = ctx.node(c).text.trim();
            if path.is_empty() {
                return Err(ctx.bad_frame(c, &component, format!("<{s}> is empty")));
            }
            self.resolve(&base, path, c, &component)
        };
        let parent = socket("socket_parent_frame")?;
        let child = socket("socket_child_frame")?;
        if parent.body == child.body {
            return Err(ctx.unsupported(
                j,
                &component,
                "parent and child frames are on the same body",
            ));
        }
        // The coordinates as the file lists them.
        let listed: Vec<usize> = match ctx.child(j, "coordinates") {
            Some(c) => ctx
                .children(c)
                .filter(|&k| ctx.node(k).name == "Coordinate")
                .collect(),
            None => Vec::new(),
        };
        let (coordinates, transform) = match kind.layout() {
            Some((layout, axes)) => {
                if listed.len() != layout.len() {
                    return Err(ctx.unsupported(
                        j,
                        &component,
                        format!(
                            "a {tag} has {} coordinate{}, the file lists {}",
                            layout.len(),
                            if layout.len() == 1 { "" } else { "s" },
                            listed.len()
                        ),
                    ));
                }
                let mut coords = Vec::with_capacity(layout.len());
                for (&k, &(mt, _)) in listed.iter().zip(layout) {
                    coords.push(coordinate(ctx, k, mt)?);
                }
                let mut driver = [None; 6];
                for (ci, &(_, axis)) in layout.iter().enumerate() {
                    driver[axis] = Some(ci);
                }
                let axes = std::array::from_fn(|a| TransformAxis {
                    axis: Vector3::from(axes[a]),
                    coordinate: driver[a],
                    function: match driver[a] {
                        Some(_) => Function::Linear {
                            slope: 1.0,
                            intercept: 0.0,
                        },
                        None => Function::Constant(0.0),
                    },
                });
                (coords, SpatialTransform { axes })
            }
            None => self.custom(j, &component, &listed)?,
        };
        let speeds = match kind {
            JointType::Ball | JointType::Free => Speeds::AngularVelocity,
            _ => Speeds::CoordinateRates,
        };
        Ok(OsimJoint {
            name,
            kind,
            parent,
            child,
            coordinates,
            transform,
            speeds,
            at,
        })
    }

    /// A CustomJoint's SpatialTransform and coordinates (`CustomJoint::constructCoordinates`).
    fn custom(
        &self,
        j: usize,
        component: &str,
        listed: &[usize],
    ) -> Result<(Vec<Coordinate>, SpatialTransform), LoadError> {
        let ctx = self.ctx;
        const AXES: [&str; 6] = [
            "rotation1",
            "rotation2",
            "rotation3",
            "translation1",
            "translation2",
            "translation3",
        ];
        // SpatialTransform::constructProperties: rotations x, y, z; translations x, y, z.
        const DEFAULT_AXES: [[f64; 3]; 6] = [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let st = ctx.child(j, "SpatialTransform");
        let mut order: Vec<String> = Vec::new();
        let mut raw: Vec<(Vector3<f64>, Option<String>, Function, usize)> = Vec::new();
        for (a, axis_name) in AXES.iter().enumerate() {
            let node = st.and_then(|s| {
                ctx.children(s).find(|&c| {
                    ctx.node(c).name == "TransformAxis" && ctx.attr(c, "name") == Some(axis_name)
                })
            });
            let Some(t) = node else {
                raw.push((
                    Vector3::from(DEFAULT_AXES[a]),
                    None,
                    Function::Constant(0.0),
                    j,
                ));
                continue;
            };
            let ac = format!("{component} {axis_name}");
            let axis = ctx.child_vec3(t, "axis", &ac, Vector3::from(DEFAULT_AXES[a]))?;
            let norm = axis.norm();
            if norm == 0.0 || !norm.is_finite() {
                let c = ctx.child(t, "axis").unwrap_or(t);
                return Err(ctx.bad(c, &ac, "is not a direction"));
            }
            let names: Vec<String> = ctx
                .child_text(t, "coordinates")
                .unwrap_or("")
                .split_whitespace()
                .map(str::to_string)
                .collect();
            if names.len() > 1 {
                return Err(ctx.unsupported(
                    t,
                    &ac,
                    format!(
                        "a transform axis driven by {} coordinates ({}); only functions of one \
                         coordinate are supported",
                        names.len(),
                        names.join(", ")
                    ),
                ));
            }
            let fnode = ctx
                .children(t)
                .find(|&c| !matches!(ctx.node(c).name.as_str(), "coordinates" | "axis"));
            // OpenSim's default for an absent function is the property default, Constant(0)
            // (TransformAxis::constructProperties); `<function>` wrapping is the 3.x form.
            let f = match fnode {
                Some(fnode) => {
                    let fnode = if ctx.node(fnode).name == "function" {
                        ctx.children(fnode)
                            .next()
                            .ok_or_else(|| ctx.missing(fnode, &ac, "a function"))?
                    } else {
                        fnode
                    };
                    function(ctx, fnode, &ac)?
                }
                None => Function::Constant(0.0),
            };
            let coordinate = names.into_iter().next();
            if let Some(c) = &coordinate {
                if !order.contains(c) {
                    order.push(c.clone());
                }
            }
            raw.push((axis / norm, coordinate, f, t));
        }
        // CustomJoint::extendFinalizeFromProperties: no two rotation (translation) axes
        // collinear (|a × b| < 1e-5 refused).
        for start in [0, 3] {
            for (p, q) in [(0, 1), (0, 2), (1, 2)] {
                let (a, b) = (&raw[start + p].0, &raw[start + q].0);
                if a.cross(b).norm() < 1e-5 {
                    return Err(ctx.unsupported(
                        j,
                        component,
                        format!(
                            "{} and {} axes are collinear (OpenSim refuses this joint too)",
                            AXES[start + p],
                            AXES[start + q]
                        ),
                    ));
                }
            }
        }
        // Every listed coordinate must drive an axis (else OpenSim's mobility count and the
        // coordinate list disagree).
        let mut listed_by_name: HashMap<String, usize> = HashMap::new();
        for &k in listed {
            let n = ctx.name_of(k);
            if !order.contains(&n) {
                return Err(ctx.unsupported(
                    k,
                    &format!("{component} coordinate '{n}'"),
                    "listed by the joint but used by none of its transform axes",
                ));
            }
            if listed_by_name.insert(n.clone(), k).is_some() {
                let at = ctx.node(k).at;
                return Err(LoadError::DuplicateName {
                    file: ctx.file.into(),
                    line: at.line,
                    column: at.column,
                    kind: NameKind::Coordinate,
                    name: n,
                });
            }
        }
        let axes: [TransformAxis; 6] = std::array::from_fn(|a| {
            let (axis, name, f, _) = &raw[a];
            TransformAxis {
                axis: *axis,
                coordinate: name
                    .as_ref()
                    .and_then(|n| order.iter().position(|o| o == n)),
                function: f.clone(),
            }
        });
        let mut coordinates = Vec::with_capacity(order.len());
        for (ci, n) in order.iter().enumerate() {
            let mut mt: Option<MotionType> = None;
            for (a, ax) in axes.iter().enumerate() {
                if ax.coordinate != Some(ci) {
                    continue;
                }
                match ax.function.as_linear() {
                    Some((slope, _)) if slope == 1.0 || slope == -1.0 => {
                        mt = Some(if a < 3 {
                            MotionType::Rotational
                        } else {
                            MotionType::Translational
                        });
                    }
                    _ => {
                        mt.get_or_insert(MotionType::Coupled);
                    }
                }
            }
            let mt = mt.unwrap_or(MotionType::Coupled);
            coordinates.push(match listed_by_name.get(n) {
                Some(&k) => coordinate(ctx, k, mt)?,
                // Not in the file: Coordinate::constructProperties' defaults.
                None => Coordinate {
                    name: n.clone(),
                    motion_type: mt,
                    default_value: 0.0,
                    default_speed_value: 0.0,
                    range: [-10.0, 10.0],
                    clamped: false,
                    locked: false,
                    prescribed: false,
                    prescribed_function: None,
                    at: ctx.node(j).at,
                },
            });
        }
        Ok((coordinates, SpatialTransform { axes }))
    }
}

/// `X_BF` of a chain of offsets from the body outward: rotation and translation in the body.
fn compose(offsets: &[FrameOffset]) -> (Matrix3<f64>, Vector3<f64>) {
    let mut r = Matrix3::identity();
    let mut p = Vector3::zeros();
    for o in offsets {
        p += r * o.translation;
        r *= o.rotation();
    }
    (r, p)
}

fn coordinate(ctx: &Ctx<'_>, k: usize, motion_type: MotionType) -> Result<Coordinate, LoadError> {
    let name = ctx.name_of(k);
    if name.is_empty() {
        return Err(ctx.bad(k, "Coordinate", "has no name"));
    }
    let component = format!("Coordinate '{name}'");
    let range = match ctx.child(k, "range") {
        Some(r) => {
            let v = ctx.bounded(r, &component, Some(2))?;
            if v[0] > v[1] {
                return Err(ctx.bad(r, &component, "has its minimum above its maximum"));
            }
            [v[0], v[1]]
        }
        None => [-10.0, 10.0],
    };
    let prescribed_function = match ctx.child(k, "prescribed_function") {
        Some(p) => match ctx.children(p).next() {
            Some(f) => Some(function(ctx, f, &component)?),
            None => None,
        },
        None => None,
    };
    Ok(Coordinate {
        motion_type,
        default_value: ctx.child_f64(k, "default_value", &component, 0.0)?,
        default_speed_value: ctx.child_f64(k, "default_speed_value", &component, 0.0)?,
        range,
        clamped: ctx.child_bool(k, "clamped", &component, false)?,
        locked: ctx.child_bool(k, "locked", &component, false)?,
        prescribed: ctx.child_bool(k, "prescribed", &component, false)?,
        prescribed_function,
        at: ctx.node(k).at,
        name,
    })
}
