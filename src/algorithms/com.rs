//! Centre of mass of the moving bodies.

use super::kinematics::forward_kinematics;
use crate::error::Result;
use crate::model::{Data, Model};
use nalgebra::Vector3;

/// World position of the centre of mass of all moving bodies (m); runs forward kinematics.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>> {
    forward_kinematics(model, data, q)?;
    let mut h = Vector3::zeros();
    let mut m = 0.0;
    for i in 0..model.nbodies() {
        let inr = &model.inertia[i];
        h += data.o_rot[i] * inr.h + data.o_pos[i] * inr.mass;
        m += inr.mass;
    }
    let c = if m > 0.0 { h / m } else { Vector3::zeros() };
    super::check_output("center_of_mass", "c", c.as_slice(), model, &[("q", q)], &[])?;
    Ok(c)
}
