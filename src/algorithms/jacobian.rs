//! World-frame Jacobians of a point fixed on a frame (RBDA §8.1 applied to a point).

use super::kinematics::forward_kinematics;
use crate::error::Result;
use crate::model::custom_joint::CustomKinematics;
use crate::model::{Data, FrameId, JointKind, Model};
use nalgebra::{Matrix3xX, Matrix6xX, Vector3};

/// The 6 × nv Jacobian of a point fixed on `frame` (given in the frame's coordinates):
/// `(ω; ṗ) = J(q)·v`, with rows 0–2 the frame's angular velocity and rows 3–5 the point's
/// linear velocity, both in world coordinates. Left in [`Data::jacobian`]; runs forward
/// kinematics.
pub fn frame_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
) -> Result<&'a Matrix6xX<f64>> {
    fill(model, data, q, frame, point)?;
    Ok(&data.jacobian)
}

/// The 3 × nv Jacobian of the world position of a point fixed on `frame` (point given in the
/// frame's coordinates): `ṗ = J(q)·v`. A force `F` (world) at that point produces the joint
/// torques `Jᵀ·F`. Left in [`Data::point_jacobian`]; runs forward kinematics.
pub fn frame_point_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
) -> Result<&'a Matrix3xX<f64>> {
    fill(model, data, q, frame, point)?;
    for c in 0..model.nv() {
        for r in 0..3 {
            data.point_jacobian[(r, c)] = data.jacobian[(r + 3, c)];
        }
    }
    Ok(&data.point_jacobian)
}

fn fill(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
) -> Result<()> {
    let f = model.frame(frame)?;
    crate::model::check_vector("point", point.as_slice(), 3)?;
    forward_kinematics(model, data, q)?;
    data.jacobian.fill(0.0);
    let p_world = data.frame_rot[frame.0] * point + data.frame_pos[frame.0];
    let mut body = f.body;
    while let Some(b) = body {
        if let Some(c) = model.custom_of[b] {
            // The joint's columns at its last body (the others are massless bodies at F).
            let mc = &model.customs[c];
            let n = mc.joint.ncoords();
            let last = mc.first + n - 1;
            let mut kin = CustomKinematics::default();
            mc.joint.kinematics(&q[mc.first..=last], &mut kin);
            for j in 0..n {
                let w = data.o_rot[last] * kin.s[j].ang;
                let v = data.o_rot[last] * kin.s[j].lin + w.cross(&(p_world - data.o_pos[last]));
                for r in 0..3 {
                    data.jacobian[(r, mc.first + j)] = w[r];
                    data.jacobian[(r + 3, mc.first + j)] = v[r];
                }
            }
            body = model.parent[mc.first];
            continue;
        }
        let joint = &model.joints[b];
        let axis = data.o_rot[b] * joint.axis;
        let (w, v) = match joint.kind {
            JointKind::Revolute => (axis, axis.cross(&(p_world - data.o_pos[b]))),
            JointKind::Prismatic => (Vector3::zeros(), axis),
            JointKind::Custom(_) => (Vector3::zeros(), Vector3::zeros()),
        };
        for r in 0..3 {
            data.jacobian[(r, b)] = w[r];
            data.jacobian[(r + 3, b)] = v[r];
        }
        body = model.parent[b];
    }
    Ok(())
}
