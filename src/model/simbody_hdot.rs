//! Where OpenSim's dynamics of a custom joint is not the physics (docs/opensim.md, "Custom
//! joints whose dynamics OpenSim gets wrong").
//!
//! Simbody's `MobilizedBody::FunctionBased` (the mobilizer behind every OpenSim `CustomJoint`;
//! `FunctionBasedImpl::CacheInfo::buildHdot` in Simbody's `MobilizedBodyImpl.h`) forms the
//! time derivative of the rotation-axis matrix `W = [a₁, R₁a₂, R₁R₂a₃]` as
//! `Ẇ = [0, V₁ × W₂, V₂ × W₃]`, where `V₁` is the angular velocity of the joint's first
//! *mobility* (coordinate) alone and `V₂` that of all its mobilities but the third. The
//! derivative needs instead the angular velocity of the first *rotation* (`w₀ = W₁θ̇₁`) and of
//! the first two (`w₀ + w₁`). With `wᵢ` the angular velocity about rotation axis `i` (0-based),
//! Simbody's velocity-product term therefore carries, beyond the physics,
//!
//! `Δ = c₀₁ w₀ × w₁ + c₀₂ w₀ × w₂ + c₁₂ w₁ × w₂`,
//!
//! with `S₁` the rotation axes driven by coordinate 0, `S₂` those not driven by coordinate 2
//! (all of them for a joint of fewer than three coordinates), `[·]` 1 if true else 0:
//!
//! `c₀₁ = [0 ∈ S₁] − 1`, `c₀₂ = [0 ∈ S₂] − 1`, `c₁₂ = [1 ∈ S₂] − 1 − [2 ∈ S₁]`,
//!
//! each counted only when both of its axes are driven by a coordinate (a constant axis has
//! `wᵢ = 0`). All three vanish when rotation i is driven by coordinate i, or is constant (hips,
//! pelvis, gait2392's knee); Rajagopal's `walker_knee`, one coordinate driving all three
//! rotations, has `c₁₂ = −1`. `tests/reference/opensim/custom_hdot.py` checks the formula
//! against OpenSim 4.6 (its generalized forces, and Simbody's own Jacobian bias).
//!
//! A second defect is in `buildH` itself: it evaluates the angles only of axes that have
//! coordinates, so a *constant* rotation enters `W` as 0. Its motion map H (hence its
//! velocities, mass matrix, and the projection of every force, gravity included) is wrong when
//! rotation 1 or 2 is a nonzero constant and a later rotation is driven
//! ([`CustomJoint::simbody_h_drops_constant_rotation`]); `calcMobilizerTransformFromQ` uses
//! the constant, so the poses stay right. No public model has such a joint.
//!
//! gait_dyn computes the physics (`CustomJoint::subspace_and_bias`); this file only says where
//! OpenSim's results are expected to differ.

use super::{CustomJoint, Model};

impl CustomJoint {
    /// The coefficients `(c₀₁, c₀₂, c₁₂)` of `w₀ × w₁`, `w₀ × w₂`, `w₁ × w₂` that Simbody's
    /// function-based mobilizer adds to this joint's velocity-product term (see the module
    /// docs); all zero when OpenSim computes this joint's velocity terms correctly.
    pub fn simbody_hdot_defect(&self) -> [i8; 3] {
        let coord = |i: usize| self.axes[i].coordinate;
        let driven = |i: usize| coord(i).is_some();
        let in_s1 = |i: usize| coord(i) == Some(0);
        let in_s2 = |i: usize| self.coordinates.len() <= 2 || coord(i) != Some(2);
        let b = |x: bool| i8::from(x);
        let mut c = [
            b(in_s1(0)) - 1,
            b(in_s2(0)) - 1,
            b(in_s2(1)) - 1 - b(in_s1(2)),
        ];
        for (k, (i, j)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
            if !(driven(i) && driven(j)) {
                c[k] = 0;
            }
        }
        c
    }

    /// Whether Simbody's `buildH` builds this joint's motion map with a wrong rotation axis:
    /// rotation 1 or 2 is a nonzero constant (which it takes as 0) and a later rotation is
    /// driven by a coordinate (see the module docs).
    pub fn simbody_h_drops_constant_rotation(&self) -> bool {
        (0..2).any(|i| {
            let a = &self.axes[i];
            a.coordinate.is_none()
                && a.function.value(0.0) != 0.0
                && self.axes[i + 1..3].iter().any(|b| b.coordinate.is_some())
        })
    }

    /// Whether OpenSim 4.6 (Simbody) computes this joint's dynamics differently from the
    /// physics: [`CustomJoint::simbody_hdot_defect`] is not all zero, or
    /// [`CustomJoint::simbody_h_drops_constant_rotation`].
    pub fn differs_from_opensim(&self) -> bool {
        self.simbody_hdot_defect() != [0; 3] || self.simbody_h_drops_constant_rotation()
    }
}

impl Model {
    /// The custom joints (by name) whose dynamics OpenSim 4.6 computes differently from the
    /// physics ([`CustomJoint::differs_from_opensim`]): on a model with any, OpenSim's inverse
    /// dynamics differs from gait_dyn's wherever those joints move.
    pub fn joints_opensim_gets_wrong(&self) -> Vec<&str> {
        self.customs
            .iter()
            .filter(|c| c.joint.differs_from_opensim())
            .map(|c| c.name.as_str())
            .collect()
    }
}
