//! Joint locking: a reduced [`Model`] in which chosen joints are fixed at given values.

use super::build::{self, DescKind};
use super::Model;
use crate::error::{Error, NameKind, Result};

impl Model {
    /// Returns a reduced model in which each listed joint is fixed at the given value (radians
    /// or metres). The bodies on either side of a locked joint are merged exactly as for a URDF
    /// `fixed` joint, so the reduced tree keeps the total mass, every frame (all link names stay
    /// addressable) and the remaining joints' names; ABA on it runs in O(n) of the free joints.
    ///
    /// A coordinate of a custom joint is locked alone: the joint keeps its other coordinates,
    /// with the axes the locked one drove fixed at their values; locking all of them fixes the
    /// joint. An empty list gives back an equivalent model. Locking an unknown joint, a fixed
    /// joint, or the same joint twice is an error; so is a non-finite value.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for a joint the model does not have, [`Error::NotMoving`] for one
    /// already fixed or listed twice, [`Error::NonFiniteInput`] for a non-finite value, and the
    /// build errors of the reduced tree (e.g. [`Error::NoDof`] when every joint is locked).
    pub fn lock_joints(&self, locks: &[(&str, f64)]) -> Result<Model> {
        let mut desc = self.desc.clone();
        for &(name, value) in locks {
            if !value.is_finite() {
                return Err(Error::NonFiniteInput {
                    what: "lock value",
                    index: 0,
                    value,
                });
            }
            super::check_bound(|| format!("lock value of joint '{name}'"), value)?;
            // A custom joint's coordinate: its axes driven by it become constants; the last
            // coordinate locked makes the joint fixed at its transform.
            if let Some((j, ci, c)) =
                desc.joints
                    .iter()
                    .enumerate()
                    .find_map(|(j, jd)| match jd.kind {
                        DescKind::Custom(ci) => desc.customs[ci]
                            .coordinates
                            .iter()
                            .position(|co| co.name == name)
                            .map(|c| (j, ci, c)),
                        _ => None,
                    })
            {
                let cj = &desc.customs[ci];
                match cj.locked(c, value) {
                    Some(l) => desc.customs[ci] = l,
                    None => {
                        let x = cj.transform(&[value]);
                        let jd = &mut desc.joints[j];
                        jd.origin = x.compose(&jd.origin);
                        jd.kind = DescKind::Fixed;
                    }
                }
                continue;
            }
            let jd = desc
                .joints
                .iter_mut()
                .find(|j| j.name == name)
                .ok_or_else(|| Error::UnknownName {
                    kind: NameKind::Joint,
                    name: name.to_string(),
                })?;
            let kind = match jd.kind {
                DescKind::Moving(k) => k,
                DescKind::Fixed | DescKind::Custom(_) => {
                    return Err(Error::NotMoving {
                        joint: name.to_string(),
                    })
                }
            };
            let joint = super::Joint {
                name: jd.name.clone(),
                kind,
                axis: jd.axis,
                axis_kind: super::AxisKind::General,
                lower: jd.lower,
                upper: jd.upper,
            };
            // child_X_parent = X_J(value) · X_T.
            jd.origin = joint.transform(value).compose(&jd.origin);
            jd.kind = DescKind::Fixed;
        }
        let mut m = build::build_with(desc, self.collapse)?;
        m.gravity = self.gravity;
        Ok(m)
    }
}
