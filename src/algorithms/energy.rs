//! Kinetic and potential energy.

use super::kinematics::{forward_kinematics, update_link_transforms};
use crate::error::Result;
use crate::model::custom_joint::CustomKinematics;
use crate::model::{check_vector, Data, Model};

/// Kinetic energy `T = ½ Σ vᵢ · Iᵢ vᵢ` (J) at `(q, v)`; leaves the body velocities in the
/// workspace ([`Data::body_velocities`]).
///
/// # Errors
/// [`Error::DataMismatch`](crate::error::Error::DataMismatch) for a workspace of another model;
/// [`Error::Dimension`](crate::error::Error::Dimension) or
/// [`Error::NonFiniteInput`](crate::error::Error::NonFiniteInput) for a bad `q` or `v`;
/// [`Error::Overflow`](crate::error::Error::Overflow) when the energy overflows, naming the
/// largest input.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    data.check(model)?;
    model.check_q("q", q)?;
    check_vector("v", v, model.nv())?;
    update_link_transforms(model, data, q);
    let mut t = 0.0;
    for i in 0..model.nbodies() {
        let mut vj = model.joints[i].motion_subspace() * v[i];
        if let Some(c) = model.custom_of[i] {
            let mc = &model.customs[c];
            let n = mc.joint.ncoords();
            if i == mc.first + n - 1 {
                let mut kin = CustomKinematics::default();
                mc.joint.kinematics(&q[mc.first..=i], &mut kin);
                vj = mc.joint.velocity(&kin, &v[mc.first..=i]).0;
            }
        }
        let vi = match model.parent[i] {
            Some(p) => data.x_up[i].apply_motion(&data.v[p]) + vj,
            None => vj,
        };
        data.v[i] = vi;
        t += 0.5 * vi.dot(&model.inertia[i].mul_motion(&vi));
    }
    super::check_output(
        "kinetic_energy",
        "T",
        &[t],
        model,
        &[("q", q), ("v", v)],
        &[],
    )?;
    Ok(t)
}

/// Potential energy of gravity `V = −Σ mᵢ g·cᵢ` (J), zero with every centre of mass at the
/// world origin's height. Runs forward kinematics.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    forward_kinematics(model, data, q)?;
    let mut v = 0.0;
    for i in 0..model.nbodies() {
        let inr = &model.inertia[i];
        let h_world = data.o_rot[i] * inr.h + data.o_pos[i] * inr.mass;
        v -= model.gravity.dot(&h_world);
    }
    super::check_output("potential_energy", "V", &[v], model, &[("q", q)], &[])?;
    Ok(v)
}
