//! One case's right-hand side, events and torques.

use std::cell::RefCell;

use nalgebra::{DVector, Point3, Vector3};

use crate::spatial::distance::segment_distance;

use super::config::*;
use super::map::*;
use super::record::*;
use super::reference::*;
use crate::algorithms::{forward_kinematics, rnea};
use crate::gait::coordinates::ThesisCoordinates;
use crate::linear::LinearData;
use crate::model::{Data, FrameId};

pub(super) struct Case<'a> {
    pub(super) map: &'a ThesisMap,
    pub(super) coords: ThesisCoordinates,
    pub(super) reference: &'a NormalGaitReference,
    pub(super) mode: TorqueMode,
    pub(super) strength: DVector<f64>,
    /// Workspace of `map.coords` (ψ6 = 0), for the inverse-dynamics baseline.
    pub(super) base_ld: RefCell<LinearData>,
    /// Workspace of `coords`, for samples and event functions.
    pub(super) ld: RefCell<LinearData>,
    pub(super) crutch: Option<Vector3<f64>>,
    pub(super) mass: f64,
    pub(super) flip_swing_knee: bool,
}

impl Case<'_> {
    /// Joint positions `q = G·z + q0` of this case's coordinates.
    pub(super) fn q(&self, z: &[f64]) -> Result<Vec<f64>, ForwardError> {
        let mut ld = self.ld.borrow_mut();
        Ok(self.coords.linear().configuration(&mut ld, z)?.to_vec())
    }

    /// Baseline joint torques at `t` (model joint order), N·m.
    pub(super) fn baseline(&self, data: &mut Data, t: f64) -> Result<DVector<f64>, ForwardError> {
        let n = self.map.model.nv();
        match self.mode {
            TorqueMode::NormalGaitMoments => {
                let m = self.reference.moments_per_kg(t);
                let mut tau = DVector::zeros(n);
                for (k, &v) in m.iter().enumerate() {
                    tau[self.map.skel_to_model[k]] = v * self.mass;
                }
                if self.flip_swing_knee {
                    tau[self.map.ix.sw_knee] = -tau[self.map.ix.sw_knee];
                }
                Ok(tau)
            }
            TorqueMode::InverseDynamicsBaseline => {
                let (z, zd, zdd) = self.reference.state(t);
                let lin = self.map.coords.linear();
                let mut ld = self.base_ld.borrow_mut();
                let q = lin.configuration(&mut ld, &z)?.to_vec();
                let v = lin.velocity(&mut ld, &zd)?.to_vec();
                let a = lin.velocity(&mut ld, &zdd)?.to_vec();
                Ok(DVector::from_column_slice(rnea(
                    &self.map.model,
                    data,
                    &q,
                    &v,
                    &a,
                )?))
            }
        }
    }

    /// `Gᵀ M G z̈ = Gᵀ(τ − C q̇ − g + Jᵀ F)` by `LinearCoordinates::forward_dynamics_ext`
    /// (Cholesky; RBDA §8.1).
    pub(super) fn rhs(
        &self,
        data: &mut Data,
        ld: &mut LinearData,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> Result<(), ForwardError> {
        let (z, zd) = y.split_at(6);
        let base = self.baseline(data, t)?;
        let tau = base.component_mul(&self.strength);
        let tau_z = self.coords.generalized_forces(tau.as_slice())?;
        let fext: Vec<_> = self
            .crutch
            .iter()
            .map(|f| self.coords.crutch_force(*f))
            .collect();
        self.coords
            .linear()
            .forward_dynamics_into(ld, z, zd, &tau_z, &fext, &mut dy[6..])?;
        dy[..6].copy_from_slice(zd);
        Ok(())
    }

    pub(super) fn sample(
        &self,
        data: &mut Data,
        t: f64,
        y: &[f64],
        radii: &CapsuleRadii,
    ) -> Result<Sample, ForwardError> {
        let (z, zd) = y.split_at(6);
        let q = self.q(z)?;
        let qd = DVector::from_column_slice(
            self.coords
                .linear()
                .velocity(&mut self.ld.borrow_mut(), zd)?,
        );
        let base = self.baseline(data, t)?;
        let tau = base.component_mul(&self.strength);
        forward_kinematics(&self.map.model, data, q.as_slice())?;
        let unknown = |f: FrameId| crate::error::Error::UnknownName {
            kind: crate::error::NameKind::Frame,
            name: format!("#{}", f.0),
        };
        let p = |f: FrameId| data.frame_position(f).ok_or_else(|| unknown(f));
        let ankle = p(self.map.f_shank)?;
        let knee = p(self.map.f_thigh)?;
        let hip = p(self.map.f_pelvis)?;
        let sw_hip = p(self.map.f_sw_thigh)?;
        let sw_knee = p(self.map.f_sw_shank)?;
        let toe = p(self.map.toe)?;
        let pelvis = data
            .frame_placement(self.map.f_pelvis)
            .ok_or_else(|| unknown(self.map.f_pelvis))?
            * Point3::from(self.map.pelvis_com);
        let (d, d_axis) = leg_distance(
            [ankle, knee, hip],
            [sw_hip, sw_knee, toe],
            radii.thigh,
            radii.shank,
        );
        let (z_ref, _, _) = self.reference.state(t);
        let arr = |s: &[f64]| {
            let mut a = [0.0; 6];
            a.copy_from_slice(s);
            a
        };
        Ok(Sample {
            t,
            z: arr(z),
            zd: arr(zd),
            z_ref,
            q: q.as_slice().to_vec(),
            qd: qd.as_slice().to_vec(),
            tau: tau.as_slice().to_vec(),
            tau_base: base.as_slice().to_vec(),
            pelvis_height: pelvis.z,
            pelvis: [pelvis.x, pelvis.y, pelvis.z],
            toe: [toe.x, toe.y, toe.z],
            toe_height: toe.z,
            swing_ground_clearance: sw_knee.z.min(toe.z) - radii.shank,
            leg_distance: d,
            leg_axis_distance: d_axis,
            stance_knee_flexion: z[0] - z[1],
        })
    }
}

/// Smallest distance between the swing leg (thigh `sw[0]→sw[1]`, shank `sw[1]→sw[2]`) and the
/// stance leg (shank `st[0]→st[1]`, thigh `st[1]→st[2]`) as capsules, and between their centre
/// lines, in closed form ([`crate::spatial::distance`]).
pub fn leg_distance(
    st: [Vector3<f64>; 3],
    sw: [Vector3<f64>; 3],
    thigh_radius: f64,
    shank_radius: f64,
) -> (f64, f64) {
    let stance = [(st[0], st[1], shank_radius), (st[1], st[2], thigh_radius)];
    let swing = [(sw[0], sw[1], thigh_radius), (sw[1], sw[2], shank_radius)];
    let mut best = f64::INFINITY;
    let mut best_axis = f64::INFINITY;
    for (a, b, r) in &stance {
        for (c, d, s) in &swing {
            let axis = segment_distance(a, b, c, d);
            best = best.min((axis - r - s).max(0.0));
            best_axis = best_axis.min(axis);
        }
    }
    (best, best_axis)
}

pub(super) fn check(name: &str, value: f64, ok: bool, reason: &str) -> Result<(), ForwardError> {
    if ok {
        Ok(())
    } else {
        Err(ForwardError::InvalidParameter {
            name: name.to_string(),
            value,
            reason: reason.to_string(),
        })
    }
}
