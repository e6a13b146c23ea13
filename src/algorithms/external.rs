//! External forces as users think of them: a force in world coordinates at a point fixed on a
//! frame, plus an optional couple. Converted here to body-coordinate spatial forces.

use crate::error::{Error, NameKind, Result};
use crate::model::{Data, FrameId, Model};
use crate::spatial::Force;
use nalgebra::Vector3;

/// A force applied to the model from outside (e.g. a crutch pushing at the shoulder).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalForce {
    /// The frame the point is fixed on.
    pub frame: FrameId,
    /// Application point in that frame's coordinates (m).
    pub point: Vector3<f64>,
    /// Force in world coordinates (N).
    pub force: Vector3<f64>,
    /// Couple (pure moment) in world coordinates (N·m).
    pub couple: Vector3<f64>,
}

impl ExternalForce {
    /// A force `force` (world coordinates) applied at `point` (in `frame`'s coordinates).
    pub fn new(frame: FrameId, point: Vector3<f64>, force: Vector3<f64>) -> Self {
        ExternalForce {
            frame,
            point,
            force,
            couple: Vector3::zeros(),
        }
    }
    /// The same force with a couple (world coordinates) added.
    pub fn with_couple(mut self, couple: Vector3<f64>) -> Self {
        self.couple = couple;
        self
    }
}

/// Checks external forces and stores them as spatial forces in the coordinates of the bodies of
/// the dynamics passes, `data.seg_fext`. Needs `data.o_rot`, `data.o_pos` to be current (body
/// placements of this configuration). A force on a massless link inside a collapsed joint acts
/// on the collapsed body: same point, same world force.
pub(crate) fn accumulate(model: &Model, data: &mut Data, fext: &[ExternalForce]) -> Result<()> {
    for f in data.seg_fext.iter_mut() {
        *f = Force::ZERO;
    }
    for d in data.seg_fdelta.iter_mut() {
        *d = Vector3::zeros();
    }
    for (k, e) in fext.iter().enumerate() {
        let frame = model
            .frames
            .get(e.frame.0)
            .ok_or_else(|| Error::UnknownName {
                kind: NameKind::Frame,
                name: format!("#{} (external force {k})", e.frame.0),
            })?;
        for (what, v) in [
            ("external force point", &e.point),
            ("external force", &e.force),
            ("external couple", &e.couple),
        ] {
            for (index, &value) in v.iter().enumerate() {
                if !value.is_finite() {
                    return Err(Error::NonFiniteInput { what, index, value });
                }
            }
        }
        // The point is a length on the model, held to the bound of the model's own lengths.
        for (i, &x) in e.point.iter().enumerate() {
            crate::model::check_bound(|| format!("external force {k}'s point[{i}] (m)"), x)?;
        }
        let Some(b) = frame.body else {
            continue; // a force on the fixed base moves nothing
        };
        let s = model.seg_of[b];
        let sb = model.segs[s].body;
        let mut p_body = frame.placement.inv_apply_point(&e.point);
        if sb != b {
            // The point in the segment body's coordinates (via world).
            let p_world = data.o_rot[b] * p_body + data.o_pos[b];
            p_body = data.o_rot[sb].tr_mul(&(p_world - data.o_pos[sb]));
        }
        let rt = data.o_rot[sb].transpose();
        let f_body = rt * e.force;
        let n_body = rt * e.couple + p_body.cross(&f_body);
        let g = Force::new(n_body, f_body);
        data.seg_fext[s] += g;
        if sb != b {
            // A massless link inside a collapsed joint is moved by the joints up to it only:
            // the joints after it must not feel its force (τᵢ gets Sᵢᵀ g back for i > j).
            let seg = &model.segs[s];
            let j = seg.coords[..seg.n]
                .iter()
                .position(|&c| c == b)
                .unwrap_or(seg.n);
            let cols = &data.seg_s[s];
            for i in j + 1..seg.n {
                data.seg_fdelta[s][i] += cols[i].dot(&g.ang);
            }
        }
    }
    Ok(())
}
