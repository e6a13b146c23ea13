//! World-frame Jacobians of a point fixed on a frame (RBDA §8.1 applied to a point).

use super::kinematics::forward_kinematics;
use crate::error::Result;
use crate::model::custom_joint::CustomKinematics;
use crate::model::{check_shape, Data, FrameId, JointKind, Model};
use nalgebra::{Dyn, MatrixView, MatrixViewMut, Vector3, U1, U3, U6};

/// The 6 × nv Jacobian of a point fixed on `frame` (given in the frame's coordinates):
/// `(ω; ṗ) = J(q)·v`, with rows 0–2 the frame's angular velocity and rows 3–5 the point's
/// linear velocity, both in world coordinates. Borrowed from the workspace (also
/// [`Data::jacobian`]); runs forward kinematics. [`frame_jacobian_into`] writes into a matrix
/// of the caller's instead.
///
/// # Errors
/// [`Error::DataMismatch`](crate::error::Error::DataMismatch) for a workspace of another model;
/// [`Error::UnknownName`](crate::error::Error::UnknownName) for a frame id the model does not
/// have; [`Error::Dimension`](crate::error::Error::Dimension) or
/// [`Error::NonFiniteInput`](crate::error::Error::NonFiniteInput) for a bad `q` or `point`;
/// [`Error::Overflow`](crate::error::Error::Overflow) when an entry overflows (a point near
/// `f64::MAX`), naming the largest input.
pub fn frame_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
) -> Result<MatrixView<'a, f64, U6, Dyn>> {
    let mut j = std::mem::take(&mut data.jacobian);
    let nv = data.nv();
    let r = frame_jacobian_into(
        model,
        data,
        q,
        frame,
        point,
        MatrixViewMut::from_slice_with_strides_generic(&mut j, U6, Dyn(nv), U1, Dyn(6)),
    );
    data.jacobian = j;
    r.map(|()| data.jacobian())
}

/// [`frame_jacobian`] writing into `out` (6 × nv: `Matrix6xX::as_view_mut()`, or a block of a
/// larger matrix, `view_mut`), every entry. Allocates nothing.
///
/// # Errors
/// As [`frame_jacobian`], plus [`Error::Shape`](crate::error::Error::Shape) naming `out` when
/// it is not 6 × nv.
pub fn frame_jacobian_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
    mut out: MatrixViewMut<'_, f64, U6, Dyn, U1, Dyn>,
) -> Result<()> {
    data.check(model)?;
    check_shape("out", out.shape(), (6, model.nv()))?;
    out.fill(0.0);
    walk(model, data, q, frame, point, |b, w, v| {
        for r in 0..3 {
            out[(r, b)] = w[r];
            out[(r + 3, b)] = v[r];
        }
    })?;
    let p = point.as_slice();
    super::check_matrix(
        "frame_jacobian",
        "J",
        6,
        out.iter().copied(),
        model,
        &[("q", q), ("point", p)],
    )
}

/// The 3 × nv Jacobian of the world position of a point fixed on `frame` (point given in the
/// frame's coordinates): `ṗ = J(q)·v`. A force `F` (world) at that point produces the joint
/// torques `Jᵀ·F`. Borrowed from the workspace (also [`Data::point_jacobian`]); runs forward
/// kinematics. [`frame_point_jacobian_into`] writes into a matrix of the caller's instead.
///
/// # Errors
/// As [`frame_jacobian`].
pub fn frame_point_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
) -> Result<MatrixView<'a, f64, U3, Dyn>> {
    let mut j = std::mem::take(&mut data.point_jacobian);
    let nv = data.nv();
    let r = frame_point_jacobian_into(
        model,
        data,
        q,
        frame,
        point,
        MatrixViewMut::from_slice_with_strides_generic(&mut j, U3, Dyn(nv), U1, Dyn(3)),
    );
    data.point_jacobian = j;
    r.map(|()| data.point_jacobian())
}

/// [`frame_point_jacobian`] writing into `out` (3 × nv: `Matrix3xX::as_view_mut()`, or a block
/// of a larger matrix), every entry. Allocates nothing.
///
/// # Errors
/// As [`frame_jacobian`], plus [`Error::Shape`](crate::error::Error::Shape) naming `out` when
/// it is not 3 × nv.
pub fn frame_point_jacobian_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
    mut out: MatrixViewMut<'_, f64, U3, Dyn, U1, Dyn>,
) -> Result<()> {
    data.check(model)?;
    check_shape("out", out.shape(), (3, model.nv()))?;
    out.fill(0.0);
    walk(model, data, q, frame, point, |b, _, v| {
        for r in 0..3 {
            out[(r, b)] = v[r];
        }
    })?;
    let p = point.as_slice();
    super::check_matrix(
        "frame_point_jacobian",
        "J",
        3,
        out.iter().copied(),
        model,
        &[("q", q), ("point", p)],
    )
}

/// Runs forward kinematics and hands `column(body, ω-column, ṗ-column)` the non-zero columns:
/// the joints on the frame's path to the base.
fn walk(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    point: &Vector3<f64>,
    mut column: impl FnMut(usize, &Vector3<f64>, &Vector3<f64>),
) -> Result<()> {
    let f = model.frame(frame)?;
    crate::model::check_vector("point", point.as_slice(), 3)?;
    forward_kinematics(model, data, q)?;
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
                column(mc.first + j, &w, &v);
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
        column(b, &w, &v);
        body = model.parent[b];
    }
    Ok(())
}
