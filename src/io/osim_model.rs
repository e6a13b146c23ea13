//! An [`OsimModel`] (the `.osim` file as read) → the engine's model description → [`Model`].
//!
//! - Links: ground, then the bodies (mass, centre of mass, inertia about it in body axes).
//! - Joints: WeldJoint → fixed; every other joint → a [`CustomJoint`] of its spatial transform
//!   (OpenSim's CustomJoint as written; Pin, Slider, Universal, Gimbal and Planar joints as the
//!   Simbody mobilizers they are), from its parent frame F (`socket_parent_frame`, offsets
//!   composed) to its child frame M (`socket_child_frame`), M's placement on the child body
//!   carried as the joint's `child_offset`. Ball and Free joints are custom joints with
//!   [`JointSpeeds::AngularVelocity`]: their generalized speeds are `ω_FM` (and `v_FM`) in F, as
//!   Simbody's Ball and Free mobilizers have them.
//! - Coordinates: one model coordinate (joint name) per OpenSim coordinate, same name, rad and
//!   m, in OpenSim's multibody-tree order — the order of Simbody's q and u, of the ID tool's
//!   columns: mobilizers level by level from ground, joints in file order within a level
//!   (Simbody's `MultibodyGraphMaker::growTree`).
//! - `locked`, `clamped` and `prescribed` are read and not applied: OpenSim's ID tool computes
//!   with them ignored too (`InverseDynamicsSolver` calls Simbody's
//!   `calcResidualForceIgnoringConstraints`, and locks are constraints), so a locked coordinate
//!   is a free coordinate here, moving as the coordinates file says, with its generalized force
//!   reported.
//! - Gravity: the model's `<gravity>`. Constraints, forces, markers, geometry: not part of the
//!   model (listed by `gait-dyn inspect`).

// `LoadError` carries the file, line, column and the names at fault (about 140 bytes): a model
// file is read once, so returning it by value costs nothing that matters.
#![allow(clippy::result_large_err)]

use super::osim::{BodyRef, JointType, MotionType, OsimModel, Position, Speeds};
use super::LoadError;
use crate::error::Error;
use crate::model::build::{self, DescKind, Description, JointDesc, LinkDesc};
use crate::model::{
    CoordinateMotion, CustomAxis, CustomCoordinate, CustomJoint, JointSpeeds, Model,
};
use crate::spatial::{Inertia, Transform};
use nalgebra::Vector3;
use std::path::Path;

impl Model {
    /// Loads an OpenSim 4 model file (`.osim`); see `docs/opensim.md` for what is read,
    /// converted and refused.
    ///
    /// ```
    /// use gait_dyn::model::Model;
    /// let model = Model::from_osim("data/opensim_gait2354/subject01_simbody.osim")?;
    /// assert_eq!(model.nv(), 23);
    /// assert_eq!(model.joint_names()[0], "pelvis_tilt");
    /// # Ok::<(), gait_dyn::io::LoadError>(())
    /// ```
    ///
    /// # Errors
    /// [`LoadError::Io`] when the file cannot be read, and those of [`Model::from_osim_str`].
    pub fn from_osim(path: impl AsRef<Path>) -> Result<Model, LoadError> {
        let path = path.as_ref();
        let osim = OsimModel::from_file(path)?;
        from_osim_model(&osim, &path.display().to_string())
    }

    /// Loads an OpenSim model from the text of an `.osim` file (named `<string>` in errors).
    ///
    /// # Errors
    /// A [`LoadError`] naming the line, column and component: malformed XML, input above the
    /// bounds ([`super::osim::MAX_OSIM_BYTES`] …), missing or malformed elements, duplicate
    /// names, and everything the engine cannot represent exactly ([`LoadError::Unsupported`]:
    /// Ball and Free joints, loops, unknown joint or function types…); failures of building
    /// the model ([`LoadError::Build`]: a non-physical inertia, a massless moving leaf…).
    pub fn from_osim_str(xml: &str) -> Result<Model, LoadError> {
        let osim = super::osim::parse_osim(xml, "<string>")?;
        from_osim_model(&osim, "<string>")
    }

    /// Builds the model from an already read [`OsimModel`] (`file` names it in errors).
    ///
    /// # Errors
    /// The conversion's refusals of [`Model::from_osim_str`] ([`LoadError::Unsupported`],
    /// [`LoadError::Build`]).
    pub fn from_osim_model(osim: &OsimModel, file: &str) -> Result<Model, LoadError> {
        from_osim_model(osim, file)
    }
}

fn unsupported(file: &str, at: Position, component: String, reason: String) -> LoadError {
    LoadError::Unsupported {
        file: file.to_string(),
        line: at.line,
        column: at.column,
        component,
        reason,
    }
}

/// The place of the component an engine error of building names: the body or joint, else the
/// `<Model>`.
fn place_of(osim: &OsimModel, e: &Error) -> Position {
    let body = |name: &str| osim.bodies.iter().find(|b| b.name == name).map(|b| b.at);
    let joint = |name: &str| osim.joints.iter().find(|j| j.name == name).map(|j| j.at);
    let at = match e {
        Error::TwoParents { second, .. } => joint(second),
        Error::MasslessLeaf { link, joint: j } => joint(j).or_else(|| body(link)),
        Error::KinematicLoop { link } | Error::NonPhysicalInertia { link, .. } => body(link),
        Error::DuplicateName { name, .. } => joint(name).or_else(|| body(name)),
        _ => None,
    };
    at.unwrap_or(osim.at)
}

fn link_of(r: BodyRef) -> usize {
    match r {
        BodyRef::Ground => 0,
        BodyRef::Body(i) => i + 1,
    }
}

/// The joints in Simbody's mobilizer order: level by level from ground, within a level in
/// file order (`MultibodyGraphMaker::growTree`). Joints whose child is already placed (loops,
/// reversed joints) and bodies not reached are refused.
fn tree_order(osim: &OsimModel, file: &str) -> Result<Vec<usize>, LoadError> {
    let nl = osim.bodies.len() + 1;
    // The joints leaving each link, in file order.
    let mut out_of: Vec<Vec<usize>> = vec![Vec::new(); nl];
    for (j, joint) in osim.joints.iter().enumerate() {
        out_of[link_of(joint.parent.body)].push(j);
    }
    let mut placed = vec![false; nl];
    placed[0] = true;
    let mut order = Vec::with_capacity(osim.joints.len());
    let mut used = vec![false; osim.joints.len()];
    // Level by level: the joints leaving the previous level, in file order, each placing its
    // child unless an earlier one did (linear in the joints, not levels × joints).
    let mut frontier = vec![0usize];
    while !frontier.is_empty() {
        let mut candidates: Vec<usize> = frontier
            .iter()
            .flat_map(|&l| out_of[l].iter().copied())
            .collect();
        candidates.sort_unstable();
        let mut next = Vec::new();
        for j in candidates {
            let c = link_of(osim.joints[j].child.body);
            if !placed[c] {
                placed[c] = true;
                used[j] = true;
                order.push(j);
                next.push(c);
            }
        }
        frontier = next;
    }
    if let Some(j) = used.iter().position(|u| !u) {
        let joint = &osim.joints[j];
        return Err(unsupported(
            file,
            joint.at,
            format!("{} '{}'", joint.kind.name(), joint.name),
            "it closes a kinematic loop or its child is nearer ground than its parent \
             (OpenSim would reverse or cut it; not supported)"
                .into(),
        ));
    }
    if let Some(b) = (1..nl).find(|&l| !placed[l]) {
        let body = &osim.bodies[b - 1];
        return Err(unsupported(
            file,
            body.at,
            format!("Body '{}'", body.name),
            "no joint connects it to ground (OpenSim would add a free joint)".into(),
        ));
    }
    Ok(order)
}

fn motion(m: MotionType) -> CoordinateMotion {
    match m {
        MotionType::Rotational => CoordinateMotion::Rotational,
        MotionType::Translational => CoordinateMotion::Translational,
        MotionType::Coupled => CoordinateMotion::Coupled,
    }
}

fn from_osim_model(osim: &OsimModel, file: &str) -> Result<Model, LoadError> {
    let mut links = Vec::with_capacity(osim.bodies.len() + 1);
    links.push(LinkDesc {
        name: osim.ground.clone(),
        inertia: Inertia::zero(),
    });
    for b in &osim.bodies {
        let i_com = b.inertia_matrix();
        build::validate_inertial(&b.name, b.mass, &b.mass_center, &i_com)
            .map_err(|e| LoadError::build(file, b.at, e))?;
        links.push(LinkDesc {
            name: b.name.clone(),
            inertia: Inertia::from_com(b.mass, b.mass_center, i_com),
        });
    }
    let mut joints = Vec::with_capacity(osim.joints.len());
    let mut customs = Vec::new();
    for j in tree_order(osim, file)? {
        let oj = &osim.joints[j];
        // F in the parent body: F_X_P; M in the child body: B_X_M.
        let f_x_p = Transform::from_placement(&oj.parent.rotation, &oj.parent.translation);
        let b_x_m = Transform::from_placement(&oj.child.rotation, &oj.child.translation).inverse();
        let (kind, origin) = if oj.kind == JointType::Weld || oj.coordinates.is_empty() {
            // X_FM = the transform at no coordinates (identity for a WeldJoint).
            let (r, p) = oj.transform.transform(&[]);
            let x_mf = Transform::from_placement(&r, &p);
            (DescKind::Fixed, b_x_m.compose(&x_mf).compose(&f_x_p))
        } else {
            let axes = oj.transform.axes.clone().map(|a| CustomAxis {
                axis: a.axis,
                coordinate: a.coordinate,
                function: a.function,
            });
            let coordinates = oj
                .coordinates
                .iter()
                .map(|c| CustomCoordinate {
                    name: c.name.clone(),
                    lower: c.range[0].min(c.range[1]),
                    upper: c.range[0].max(c.range[1]),
                    motion: motion(c.motion_type),
                })
                .collect();
            let cj = CustomJoint {
                coordinates,
                axes,
                child_offset: b_x_m,
                speeds: match oj.speeds {
                    Speeds::CoordinateRates => JointSpeeds::CoordinateRates,
                    Speeds::AngularVelocity => JointSpeeds::AngularVelocity,
                },
            };
            let cj = cj.clone().validated().map_err(|p| {
                unsupported(
                    file,
                    oj.at,
                    format!("{} '{}'", oj.kind.name(), oj.name),
                    p.reason(&cj),
                )
            })?;
            customs.push(cj);
            (DescKind::Custom(customs.len() - 1), f_x_p)
        };
        joints.push(JointDesc {
            name: oj.name.clone(),
            kind,
            parent: link_of(oj.parent.body),
            child: link_of(oj.child.body),
            origin,
            axis: Vector3::zeros(),
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
        });
    }
    let desc = Description {
        name: osim.name.clone(),
        links,
        joints,
        customs,
        joint_order: true,
    };
    let model = build::build(desc).map_err(|e| LoadError::build(file, place_of(osim, &e), e))?;
    model
        .with_gravity(osim.gravity)
        .map_err(|e| LoadError::build(file, osim.at, e))
}
