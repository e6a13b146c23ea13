//! Custom joints: a joint whose motion is a function of up to six coordinates, as OpenSim's
//! `CustomJoint` (its `SpatialTransform`) and Simbody's `MobilizedBody::FunctionBased` define it.
//!
//! # Convention (Simbody `MobilizedBodyImpl.h`, `FunctionBasedImpl::calcMobilizerTransformFromQ`)
//!
//! The joint moves a frame M (fixed on the child body B) relative to a frame F (fixed on the
//! parent). Each of six axes has a unit vector `aᵢ` and a value `θᵢ = fᵢ(q_{c(i)})`, a
//! [`Function`] of one of the joint's coordinates (or a constant):
//!
//! - `R_FM = Rot(a₁, θ₁)·Rot(a₂, θ₂)·Rot(a₃, θ₃)`: rotations about the three rotation axes in
//!   turn, each about the axis as carried by the rotations before it (body-fixed);
//! - `p_FM = θ₄a₄ + θ₅a₅ + θ₆a₆`: translations along the three translation axes **fixed in F**.
//!
//! Axes are normalised, never orthogonalised (Simbody does neither more nor less). The
//! generalized speeds are the coordinates' rates, `u = q̇`, except in a joint with
//! [`JointSpeeds::AngularVelocity`] (below).
//!
//! # Motion subspace and velocity product (RBDA §4.4, eqs. 4.18–4.20)
//!
//! In M coordinates the rotation axes are `u₃ = a₃`, `u₂ = R₃ᵀa₂`, `u₁ = R₃ᵀR₂ᵀa₁` and the
//! translation axes `tⱼ = R_FMᵀaⱼ`, so the joint velocity is
//! `v_J = Σᵢ θ̇ᵢ (uᵢ; 0) + Σⱼ θ̇ⱼ (0; tⱼ)` with `θ̇ᵢ = fᵢ′ q̇_{c(i)}`: column k of `S(q)` collects
//! the axes driven by coordinate k. Differentiating in M (`u̇ᵢ = uᵢ × Σ_{l>i} θ̇ₗuₗ`,
//! `ṫⱼ = −ω × tⱼ`) gives the velocity-product term `c_J = Ṡq̇`:
//!
//! `c_J = (Σᵢ fᵢ″q̇²uᵢ + Σ_{i<l} θ̇ᵢuᵢ × θ̇ₗuₗ ; Σⱼ fⱼ″q̇²tⱼ − ω × Σⱼ θ̇ⱼtⱼ)`.
//!
//! Both are carried from M to the body frame B by the constant `B_X_M`.
//!
//! # Angular-velocity speeds (Simbody's Ball and Free mobilizers: OpenSim's BallJoint, FreeJoint)
//!
//! With [`JointSpeeds::AngularVelocity`] the configuration is the same transform, with the
//! rotations `Rot(x, q₀)·Rot(y, q₁)·Rot(z, q₂)` (body-fixed X-Y-Z angles: Simbody's
//! `setUseEulerAngles(true)`, which OpenSim turns on), but the first three generalized speeds
//! are the angular velocity `ω_FM` of M in F, **expressed in F** (`MobilizedBody_Ball.h`,
//! `MobilizedBody_Free.h`, `BallImpl`/`FreeImpl` in `MobilizedBodyImpl.h`); translations keep
//! `u = q̇` (for a FreeJoint `v_FM` in F). Then the rotational columns of `S(q)` are the fixed F
//! axes seen from M, `S_k = (E eₖ; 0)` with `E = R_FMᵀ`, and since `d/dt(E eₖ) = −ω × E eₖ` in M
//! the angular part of `c_J = Ṡu` is `−ω × ω = 0`: `c_J = (0; −ω × Σⱼ θ̇ⱼtⱼ)` (RBDA §4.4,
//! eq. 4.20 with `S` of this joint). The generalized forces of the three speeds are the
//! moments about F's axes. The coordinates follow `q̇ = N(q)·u` ([`CustomJoint::coordinate_rates`];
//! `ω = W(q)·q̇` with `W = [eₓ, Rₓ(q₀)e_y, Rₓ(q₀)R_y(q₁)e_z]`, `det W = cos q₁`, singular at
//! the Euler angles' gimbal lock `cos q₁ = 0`).

use super::function::Function;
use crate::spatial::{Motion, Transform};
use nalgebra::{Matrix3, Matrix6, Rotation3, Unit, Vector3, Vector6};

/// Most coordinates a custom joint can have.
pub const MAX_CUSTOM_COORDINATES: usize = 6;

/// `|cos q₁|` below which [`JointSpeeds::AngularVelocity`] joints are at gimbal lock (the
/// rates `q̇ = N(q)u` are then refused rather than huge or infinite).
pub const GIMBAL_LOCK_COS: f64 = 1e-12;

/// One of a custom joint's six axes.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomAxis {
    /// Unit axis: a rotation axis in the frame the earlier rotations produced, a translation
    /// axis in the parent frame F.
    pub axis: Vector3<f64>,
    /// The joint coordinate (0-based, within the joint) driving it; `None` for a constant.
    pub coordinate: Option<usize>,
    /// Angle (rad) or displacement (m) as a function of that coordinate.
    pub function: Function,
}

/// A custom joint's coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomCoordinate {
    /// The coordinate's name (it becomes a joint name of the model: one per coordinate).
    pub name: String,
    /// Lower position limit (the dynamics do not enforce it).
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// What it measures (units and the `_moment`/`_force` label of its generalized force).
    pub motion: super::CoordinateMotion,
}

/// What a custom joint's generalized speeds are (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum JointSpeeds {
    /// The coordinates' rates, `u = q̇` (OpenSim's CustomJoint, PinJoint, …, GimbalJoint;
    /// URDF `floating` and `planar`).
    #[default]
    CoordinateRates,
    /// The first three speeds are the angular velocity `ω_FM` expressed in F, the others the
    /// translations' rates (OpenSim's BallJoint and FreeJoint, Simbody's Ball and Free
    /// mobilizers with Euler angles). The joint's rotation axes must be x, y, z driven by
    /// coordinates 0, 1, 2 by `Linear(1, 0)`, each translation constant or `Linear(1, 0)` of a
    /// later coordinate.
    AngularVelocity,
}

/// A joint whose transform is a function of its coordinates (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct CustomJoint {
    /// The coordinates, in mobility order (1 to [`MAX_CUSTOM_COORDINATES`]).
    pub coordinates: Vec<CustomCoordinate>,
    /// Rotation axes 1–3, then translation axes 4–6.
    pub axes: [CustomAxis; 6],
    /// The child frame M's placement on the child body B, as `B_X_M` (identity when the body
    /// frame is the joint frame).
    pub child_offset: Transform,
    /// What the generalized speeds are.
    pub speeds: JointSpeeds,
}

/// A custom joint's kinematics at one configuration, in the child body's frame B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CustomKinematics {
    /// `B_X_F(q) = B_X_M · M_X_F(q)`.
    pub x_j: Transform,
    /// Motion-subspace columns `S(q)` in B coordinates, one per coordinate (first n used).
    pub s: [Motion; 6],
    /// Rotation axes `uᵢ` in M coordinates.
    pub u: [Vector3<f64>; 3],
    /// Translation axes `tⱼ` in M coordinates.
    pub t: [Vector3<f64>; 3],
    /// `fᵢ′` of each axis (0 for a constant).
    pub d1: [f64; 6],
    /// `fᵢ″` of each axis.
    pub d2: [f64; 6],
}

impl Default for CustomKinematics {
    fn default() -> Self {
        CustomKinematics {
            x_j: Transform::identity(),
            s: [Motion::ZERO; 6],
            u: [Vector3::zeros(); 3],
            t: [Vector3::zeros(); 3],
            d1: [0.0; 6],
            d2: [0.0; 6],
        }
    }
}

/// A custom joint's ABA factors: `U = I^A S`, `D⁻¹`, `u = τ − Sᵀp^A` (first n entries).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub(crate) struct CustomAba {
    pub u: [Vector6<f64>; 6],
    pub dinv: Matrix6<f64>,
    pub bias: Vector6<f64>,
}

/// Why a custom joint description is refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum CustomJointProblem {
    Coordinates(usize),
    Axis(usize),
    CoordinateIndex(usize),
    UnusedCoordinate(usize),
    Limits(usize),
    AngularVelocityAxes,
}

impl CustomJointProblem {
    pub(crate) fn reason(&self, j: &CustomJoint) -> String {
        match *self {
            CustomJointProblem::Coordinates(n) => {
                format!("{n} coordinates (a custom joint has 1 to {MAX_CUSTOM_COORDINATES})")
            }
            CustomJointProblem::Axis(i) => format!(
                "axis {} is not a finite nonzero vector ({:?})",
                i + 1,
                j.axes[i].axis.as_slice()
            ),
            CustomJointProblem::CoordinateIndex(i) => {
                format!("axis {} names a coordinate the joint does not have", i + 1)
            }
            CustomJointProblem::UnusedCoordinate(c) => format!(
                "coordinate '{}' drives no axis (its motion would move nothing)",
                j.coordinates[c].name
            ),
            CustomJointProblem::Limits(c) => format!(
                "coordinate '{}' has limits [{}, {}]",
                j.coordinates[c].name, j.coordinates[c].lower, j.coordinates[c].upper
            ),
            CustomJointProblem::AngularVelocityAxes => "angular-velocity speeds need rotations \
                about x, y, z driven by coordinates 1, 2, 3 as Linear(1, 0) and translations \
                constant or Linear(1, 0) of a later coordinate"
                .into(),
        }
    }
}

impl CustomJoint {
    /// Number of coordinates.
    pub fn ncoords(&self) -> usize {
        self.coordinates.len()
    }

    /// Normalises the axes and checks the joint: 1–6 coordinates, every axis finite and
    /// nonzero, every coordinate driving at least one non-constant axis.
    pub(crate) fn validated(mut self) -> Result<CustomJoint, CustomJointProblem> {
        let n = self.coordinates.len();
        if n == 0 || n > MAX_CUSTOM_COORDINATES {
            return Err(CustomJointProblem::Coordinates(n));
        }
        for (i, a) in self.axes.iter_mut().enumerate() {
            let norm = a.axis.norm();
            if !norm.is_finite() || norm < 1e-12 {
                return Err(CustomJointProblem::Axis(i));
            }
            a.axis /= norm;
            if let Some(c) = a.coordinate {
                if c >= n {
                    return Err(CustomJointProblem::CoordinateIndex(i));
                }
            }
        }
        for c in 0..n {
            let co = &self.coordinates[c];
            if co.lower.is_nan() || co.upper.is_nan() || co.lower > co.upper {
                return Err(CustomJointProblem::Limits(c));
            }
            if !self
                .axes
                .iter()
                .any(|a| a.coordinate == Some(c) && !a.function.is_constant())
            {
                return Err(CustomJointProblem::UnusedCoordinate(c));
            }
        }
        if self.speeds == JointSpeeds::AngularVelocity && !self.euler_xyz_axes() {
            return Err(CustomJointProblem::AngularVelocityAxes);
        }
        Ok(self)
    }

    /// Whether the axes are those [`JointSpeeds::AngularVelocity`] needs.
    fn euler_xyz_axes(&self) -> bool {
        let unit = |f: &Function| matches!(f, Function::Linear { slope, intercept } if *slope == 1.0 && *intercept == 0.0);
        let rotations = self.axes[..3].iter().enumerate().all(|(i, a)| {
            a.coordinate == Some(i) && unit(&a.function) && a.axis == Vector3::ith(i, 1.0)
        });
        let translations = self.axes[3..].iter().all(|a| match a.coordinate {
            None => true,
            Some(c) => c >= 3 && unit(&a.function),
        });
        rotations && translations
    }

    /// The coordinates' rates `q̇ = N(q)·u` for speeds `u` (both of the joint's length).
    /// `u = q̇` for [`JointSpeeds::CoordinateRates`]; for [`JointSpeeds::AngularVelocity`]
    /// (`ω = u₀..₂` in F, `W` in the module docs, `c = cos`, `s = sin`):
    ///
    /// `q̇₀ = ω₀ + s₁(s₀ω₁ − c₀ω₂)/c₁`, `q̇₁ = c₀ω₁ + s₀ω₂`, `q̇₂ = (c₀ω₂ − s₀ω₁)/c₁`
    ///
    /// (Simbody's `Rotation::convertAngVelInParentToBodyXYZDot`). `Err(cos q₁)` at gimbal lock,
    /// `|cos q₁| < 1e-12`, where no rates give the angular velocity.
    pub fn coordinate_rates(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) -> Result<(), f64> {
        qdot.copy_from_slice(u);
        if self.speeds == JointSpeeds::AngularVelocity {
            let (s0, c0) = q[0].sin_cos();
            let (s1, c1) = q[1].sin_cos();
            if c1.abs() < GIMBAL_LOCK_COS {
                return Err(c1);
            }
            let z = (c0 * u[2] - s0 * u[1]) / c1;
            qdot[0] = u[0] - s1 * z;
            qdot[1] = c0 * u[1] + s0 * u[2];
            qdot[2] = z;
        }
        Ok(())
    }

    /// The speeds `u = W(q)·q̇` that move the coordinates at rates `qdot` (the inverse of
    /// [`CustomJoint::coordinate_rates`], defined everywhere), and `u̇ = W q̈ + Ẇ q̇` for the
    /// accelerations `qddot`: `ω = (q̇₀ + s₁q̇₂, c₀q̇₁ − s₀c₁q̇₂, s₀q̇₁ + c₀c₁q̇₂)`.
    pub fn speeds_from_rates(
        &self,
        q: &[f64],
        qdot: &[f64],
        qddot: &[f64],
        u: &mut [f64],
        udot: &mut [f64],
    ) {
        u.copy_from_slice(qdot);
        udot.copy_from_slice(qddot);
        if self.speeds == JointSpeeds::AngularVelocity {
            let (s0, c0) = q[0].sin_cos();
            let (s1, c1) = q[1].sin_cos();
            let (d0, d1, d2) = (qdot[0], qdot[1], qdot[2]);
            let (a0, a1, a2) = (qddot[0], qddot[1], qddot[2]);
            u[0] = d0 + s1 * d2;
            u[1] = c0 * d1 - s0 * c1 * d2;
            u[2] = s0 * d1 + c0 * c1 * d2;
            // Ẇ q̇ from d/dt of each entry of W.
            udot[0] = a0 + s1 * a2 + c1 * d1 * d2;
            udot[1] = c0 * a1 - s0 * c1 * a2 - s0 * d0 * d1 - c0 * c1 * d0 * d2 + s0 * s1 * d1 * d2;
            udot[2] = s0 * a1 + c0 * c1 * a2 + c0 * d0 * d1 - s0 * c1 * d0 * d2 - c0 * s1 * d1 * d2;
        }
    }

    /// The joint transform `B_X_F(q)` (joint coordinates `q`, length [`CustomJoint::ncoords`]).
    pub fn transform(&self, q: &[f64]) -> Transform {
        let mut k = CustomKinematics::default();
        self.kinematics(q, &mut k);
        k.x_j
    }

    /// The motion-subspace columns `S(q)` in the child body's frame (first n entries) and the
    /// velocity-product term `c_J = Ṡ q̇` (see the module docs).
    pub fn subspace_and_bias(&self, q: &[f64], qd: &[f64]) -> ([Motion; 6], Motion) {
        let mut k = CustomKinematics::default();
        self.kinematics(q, &mut k);
        let (_, c) = self.velocity(&k, qd);
        (k.s, c)
    }

    #[inline]
    fn value(&self, i: usize, q: &[f64]) -> (f64, f64, f64) {
        let a = &self.axes[i];
        match a.coordinate {
            Some(c) => {
                let d = a.function.eval(q[c]);
                (d.value, d.first, d.second)
            }
            None => (a.function.value(0.0), 0.0, 0.0),
        }
    }

    /// Transform, subspace columns and the axes `c_J` needs, at joint coordinates `q`.
    ///
    /// Written for the common OpenSim joints: a zero angle (a constant axis, or a coordinate at
    /// zero) is skipped rather than multiplied as an identity, a rotation about a coordinate
    /// axis is built from its sine and cosine directly, and an identity child offset is not
    /// applied (callgrind: gait2354 RNEA −20 % instructions).
    pub(crate) fn kinematics(&self, q: &[f64], out: &mut CustomKinematics) {
        let mut theta = [0.0; 6];
        for (i, t) in theta.iter_mut().enumerate() {
            let (v, d1, d2) = self.value(i, q);
            *t = v;
            out.d1[i] = d1;
            out.d2[i] = d2;
        }
        let a = |i: usize| self.axes[i].axis;
        // Rᵢ = Rot(aᵢ, θᵢ), `None` for the identity; E = R_FMᵀ = R₃ᵀR₂ᵀR₁ᵀ.
        let (r1, r2, r3) = (
            rotation(&a(0), theta[0]),
            rotation(&a(1), theta[1]),
            rotation(&a(2), theta[2]),
        );
        let tr = |r: &Option<Matrix3<f64>>, v: Vector3<f64>| match r {
            Some(r) => r.tr_mul(&v),
            None => v,
        };
        out.u[2] = a(2);
        out.u[1] = tr(&r3, a(1));
        out.u[0] = tr(&r3, tr(&r2, a(0)));
        let mul = |a: Option<Matrix3<f64>>, b: Option<Matrix3<f64>>| match (a, b) {
            (Some(a), Some(b)) => Some(a * b),
            (a, None) => a,
            (None, b) => b,
        };
        let r_fm = mul(mul(r1, r2), r3);
        let p = a(3) * theta[3] + a(4) * theta[4] + a(5) * theta[5];
        let e = match r_fm {
            Some(r) => {
                let e = r.transpose();
                for j in 0..3 {
                    out.t[j] = e * a(3 + j);
                }
                e
            }
            None => {
                for j in 0..3 {
                    out.t[j] = a(3 + j);
                }
                Matrix3::identity()
            }
        };
        if self.speeds == JointSpeeds::AngularVelocity {
            angular_velocity_axes(&e, out);
        }
        let x_mf = Transform::new(e, p);
        let offset = !self.offset_is_identity();
        out.x_j = if offset {
            self.child_offset.compose(&x_mf)
        } else {
            x_mf
        };
        let n = self.coordinates.len();
        for col in out.s.iter_mut().take(n) {
            *col = Motion::ZERO;
        }
        for i in 0..3 {
            if let Some(c) = self.axes[i].coordinate {
                out.s[c].ang += out.u[i] * out.d1[i];
            }
            if let Some(c) = self.axes[3 + i].coordinate {
                out.s[c].lin += out.t[i] * out.d1[3 + i];
            }
        }
        if offset {
            for col in out.s.iter_mut().take(n) {
                *col = self.child_offset.apply_motion(col);
            }
        }
    }

    /// Whether M is the body frame B (`B_X_M` the identity): most OpenSim child frames.
    #[inline]
    fn offset_is_identity(&self) -> bool {
        self.child_offset.trans == Vector3::zeros() && self.child_offset.rot == Matrix3::identity()
    }

    /// `(v_J, c_J)` in B coordinates for joint rates `qd`, from [`CustomJoint::kinematics`].
    #[inline]
    pub(crate) fn velocity(&self, k: &CustomKinematics, qd: &[f64]) -> (Motion, Motion) {
        if self.speeds == JointSpeeds::AngularVelocity {
            return self.angular_velocity_velocity(k, qd);
        }
        let mut rate = [0.0; 6];
        let mut curv = [0.0; 6];
        for i in 0..6 {
            if let Some(c) = self.axes[i].coordinate {
                rate[i] = k.d1[i] * qd[c];
                curv[i] = k.d2[i] * qd[c] * qd[c];
            }
        }
        let w = [k.u[0] * rate[0], k.u[1] * rate[1], k.u[2] * rate[2]];
        let omega = w[0] + w[1] + w[2];
        let lin = k.t[0] * rate[3] + k.t[1] * rate[4] + k.t[2] * rate[5];
        let c_ang = k.u[0] * curv[0]
            + k.u[1] * curv[1]
            + k.u[2] * curv[2]
            + w[0].cross(&(w[1] + w[2]))
            + w[1].cross(&w[2]);
        let c_lin = k.t[0] * curv[3] + k.t[1] * curv[4] + k.t[2] * curv[5] - omega.cross(&lin);
        let (vj, cj) = (Motion::new(omega, lin), Motion::new(c_ang, c_lin));
        if self.offset_is_identity() {
            return (vj, cj);
        }
        (
            self.child_offset.apply_motion(&vj),
            self.child_offset.apply_motion(&cj),
        )
    }

    /// [`CustomJoint::velocity`] for [`JointSpeeds::AngularVelocity`]: `ω = Σ uᵢ qdᵢ` with the
    /// rotational columns `uᵢ = E eᵢ`, and `c_J`'s angular part `−ω × ω = 0` (module docs).
    /// Out of line, so that the common joints' path stays as it was.
    #[cold]
    #[inline(never)]
    fn angular_velocity_velocity(&self, k: &CustomKinematics, qd: &[f64]) -> (Motion, Motion) {
        let omega = k.u[0] * qd[0] + k.u[1] * qd[1] + k.u[2] * qd[2];
        let mut lin = Vector3::zeros();
        let mut c_lin = Vector3::zeros();
        for j in 0..3 {
            if let Some(c) = self.axes[3 + j].coordinate {
                lin += k.t[j] * (k.d1[3 + j] * qd[c]);
                c_lin += k.t[j] * (k.d2[3 + j] * qd[c] * qd[c]);
            }
        }
        c_lin -= omega.cross(&lin);
        let (vj, cj) = (
            Motion::new(omega, lin),
            Motion::new(Vector3::zeros(), c_lin),
        );
        if self.offset_is_identity() {
            return (vj, cj);
        }
        (
            self.child_offset.apply_motion(&vj),
            self.child_offset.apply_motion(&cj),
        )
    }

    /// The same joint with coordinate `c` fixed at `value`: its axes become constants
    /// (`fᵢ(value)`), the later coordinates move up one. `None` if it was the only coordinate.
    pub(crate) fn locked(&self, c: usize, value: f64) -> Option<CustomJoint> {
        if self.coordinates.len() <= 1 {
            return None;
        }
        let mut j = self.clone();
        // Without one of its angles the rotation has two degrees of freedom, which no two
        // components of ω describe: the remaining angles' speeds become their rates.
        if c < 3 {
            j.speeds = JointSpeeds::CoordinateRates;
        }
        j.coordinates.remove(c);
        for a in j.axes.iter_mut() {
            match a.coordinate {
                Some(k) if k == c => {
                    a.function = Function::Constant(a.function.value(value));
                    a.coordinate = None;
                }
                Some(k) if k > c => a.coordinate = Some(k - 1),
                _ => {}
            }
        }
        Some(j)
    }

    /// Three rotations then three translations, each `Linear(1, 0)` of one coordinate:
    /// coordinates `rotations` (indices into the joint's coordinates, or `None`) drive the body-
    /// fixed rotations about `rot_axes`, `translations` the translations along `trans_axes`.
    pub(crate) fn linear(
        coordinates: Vec<CustomCoordinate>,
        rot_axes: [Vector3<f64>; 3],
        rotations: [Option<usize>; 3],
        trans_axes: [Vector3<f64>; 3],
        translations: [Option<usize>; 3],
    ) -> CustomJoint {
        let axis = |axis: Vector3<f64>, coordinate: Option<usize>| CustomAxis {
            axis,
            coordinate,
            function: match coordinate {
                Some(_) => Function::Linear {
                    slope: 1.0,
                    intercept: 0.0,
                },
                None => Function::Constant(0.0),
            },
        };
        CustomJoint {
            coordinates,
            axes: [
                axis(rot_axes[0], rotations[0]),
                axis(rot_axes[1], rotations[1]),
                axis(rot_axes[2], rotations[2]),
                axis(trans_axes[0], translations[0]),
                axis(trans_axes[1], translations[1]),
                axis(trans_axes[2], translations[2]),
            ],
            child_offset: Transform::identity(),
            speeds: JointSpeeds::CoordinateRates,
        }
    }
}

/// A custom joint that is exactly a chain of 1–3 revolute joints about fixed axes through
/// one point (see [`CustomJoint::revolute_form`]), in the form of a collapsed revolute segment
/// of the dynamics passes: `E(q) = Rot(b_n, q_n)ᵀ · inner_n ⋯ inner_2 · Rot(b_1, q_1)ᵀ · E_pre`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RevoluteForm {
    /// Number of coordinates (1 to 3), the joint's coordinates in order.
    pub n: usize,
    /// Each revolute's unit axis in its own child frame.
    pub axes: [Vector3<f64>; 3],
    /// The constant rotation `E` before revolutes 2 and 3 (`None` for the identity; entry 0
    /// unused).
    pub inner_rot: [Option<Matrix3<f64>>; 3],
    /// The constant transform from F to the first revolute's frame, `(E_pre, p)`: the constant
    /// rotations before it and the constant translation `p_FM` (to be composed onto `F_X_P`).
    pub pre: Transform,
}

impl CustomJoint {
    /// The joint as revolute joints, when it is exactly one: every translation axis constant,
    /// each coordinate k driving one rotation axis by `θ = ±q_k + b` (a `LinearFunction` of
    /// slope ±1: any other slope scales the coordinate) and nothing else, the driven axes in
    /// coordinate order, constant angles elsewhere, and a child offset `B_X_M` without
    /// translation (else B's origin is off the axes). `None` otherwise.
    ///
    /// With `R_FM = K₀ Rot(b₁, q₁) K₁ ⋯ Rot(b_n, q_n) K_n` (constant `Kⱼ` gathering the constant
    /// angles and intercepts, `Rot(a, ±q + c) = Rot(a, c) Rot(±a, q)`) and `B_X_M = (E_o, 0)`,
    /// `B_X_F = rot(E_o R_FMᵀ) xlt(p)`; the trailing `P = E_o K_nᵀ` moves in front of the last
    /// revolute as `P Rot(b, q)ᵀ = Rot(P b, q)ᵀ P`. OpenSim's pin-like joints (ankle, subtalar,
    /// mtp, a PinJoint) and three-rotation joints (hip, lumbar) are of this kind.
    pub(crate) fn revolute_form(&self) -> Option<RevoluteForm> {
        let n = self.coordinates.len();
        if n > 3
            || self.child_offset.trans != Vector3::zeros()
            || self.speeds != JointSpeeds::CoordinateRates
        {
            return None;
        }
        // Constant angle of an axis, or `(coordinate, sign, intercept)` of a driven one.
        enum Kind {
            Constant(f64),
            Driven(usize, f64, f64),
        }
        let kind = |a: &CustomAxis| match (a.coordinate, &a.function) {
            (None, f) => Some(Kind::Constant(f.value(0.0))),
            (Some(_), Function::Constant(v)) => Some(Kind::Constant(*v)),
            (Some(c), Function::Linear { slope, intercept }) if slope.abs() == 1.0 => {
                Some(Kind::Driven(c, *slope, *intercept))
            }
            _ => None,
        };
        let mut theta = [0.0; 3];
        for (j, a) in self.axes[3..].iter().enumerate() {
            match kind(a)? {
                Kind::Constant(v) => theta[j] = v,
                Kind::Driven(..) => return None,
            }
        }
        let p = self.axes[3].axis * theta[0]
            + self.axes[4].axis * theta[1]
            + self.axes[5].axis * theta[2];
        // k[j] = Kⱼ (None: identity), b[j] = the j-th revolute's axis.
        let mut k: [Option<Matrix3<f64>>; 4] = [None; 4];
        let mut b = [Vector3::zeros(); 3];
        let mut driven = 0;
        let times = |x: Option<Matrix3<f64>>, y: Option<Matrix3<f64>>| match (x, y) {
            (Some(x), Some(y)) => Some(x * y),
            (x, None) => x,
            (None, y) => y,
        };
        for a in &self.axes[..3] {
            match kind(a)? {
                Kind::Constant(v) => k[driven] = times(k[driven], rotation(&a.axis, v)),
                Kind::Driven(c, sign, intercept) => {
                    if c != driven {
                        return None;
                    }
                    k[driven] = times(k[driven], rotation(&a.axis, intercept));
                    b[driven] = a.axis * sign;
                    driven += 1;
                }
            }
        }
        if driven != n {
            return None;
        }
        let t = |m: Option<Matrix3<f64>>| m.map(|m| m.transpose());
        // P = E_o K_nᵀ, moved in front of the last revolute.
        let e_o = self.child_offset.rot;
        let p_rot = times((e_o != Matrix3::identity()).then_some(e_o), t(k[n]));
        let mut inner_rot = [None, t(k[1]), t(k[2])];
        let mut e_pre = t(k[0]);
        if let Some(pm) = p_rot {
            b[n - 1] = (pm * b[n - 1]).normalize();
            if n == 1 {
                e_pre = times(Some(pm), e_pre);
            } else {
                inner_rot[n - 1] = times(Some(pm), inner_rot[n - 1]);
            }
        }
        for r in inner_rot.iter_mut().skip(n) {
            *r = None;
        }
        Some(RevoluteForm {
            n,
            axes: b,
            inner_rot,
            pre: Transform::new(e_pre.unwrap_or_else(Matrix3::identity), p),
        })
    }
}

/// The rotational columns of a [`JointSpeeds::AngularVelocity`] joint: F's axes seen from M,
/// `uᵢ = E eᵢ` (`E = R_FMᵀ`). Out of line (see [`CustomJoint::velocity`]).
#[cold]
#[inline(never)]
fn angular_velocity_axes(e: &Matrix3<f64>, out: &mut CustomKinematics) {
    for i in 0..3 {
        out.u[i] = e.column(i).into_owned();
    }
}

/// `Rot(axis, θ)` (unit axis), `None` for θ = 0; a rotation about x, y or z built from the
/// sine and cosine alone (nalgebra's axis–angle form is Rodrigues' formula in full).
#[inline]
fn rotation(axis: &Vector3<f64>, theta: f64) -> Option<Matrix3<f64>> {
    if theta == 0.0 {
        return None;
    }
    let (s, c) = theta.sin_cos();
    let (x, y, z) = (axis[0], axis[1], axis[2]);
    Some(if y == 0.0 && z == 0.0 && x == 1.0 {
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    } else if x == 0.0 && z == 0.0 && y == 1.0 {
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    } else if x == 0.0 && y == 0.0 && z == 1.0 {
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    } else {
        *Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), theta).matrix()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn knee() -> CustomJoint {
        let spline = Function::simm_spline(
            vec![-2.0, -1.2, -0.5, 0.0, 0.3, 1.0],
            vec![-0.003, 0.0011, 0.0041, 0.0021, -0.001, -0.004],
        )
        .unwrap();
        let spline2 = Function::simm_spline(
            vec![-2.0, -1.0, -0.4, 0.0, 0.5, 1.0],
            vec![-0.42, -0.41, -0.40, -0.396, -0.395, -0.39],
        )
        .unwrap();
        CustomJoint {
            coordinates: vec![
                CustomCoordinate {
                    name: "a".into(),
                    lower: -2.0,
                    upper: 1.0,
                    motion: crate::model::CoordinateMotion::Coupled,
                },
                CustomCoordinate {
                    name: "b".into(),
                    lower: -1.0,
                    upper: 1.0,
                    motion: crate::model::CoordinateMotion::Coupled,
                },
            ],
            axes: [
                CustomAxis {
                    axis: Vector3::new(0.1, 0.2, 1.0).normalize(),
                    coordinate: Some(0),
                    function: Function::linear(1.0, 0.0).unwrap(),
                },
                CustomAxis {
                    axis: Vector3::new(1.0, 0.0, 0.1).normalize(),
                    coordinate: Some(1),
                    function: Function::linear(0.7, 0.1).unwrap(),
                },
                CustomAxis {
                    axis: Vector3::y(),
                    coordinate: None,
                    function: Function::Constant(0.2),
                },
                CustomAxis {
                    axis: Vector3::x(),
                    coordinate: Some(0),
                    function: spline,
                },
                CustomAxis {
                    axis: Vector3::new(0.0, 1.0, 0.3).normalize(),
                    coordinate: Some(0),
                    function: spline2,
                },
                CustomAxis {
                    axis: Vector3::z(),
                    coordinate: Some(1),
                    function: Function::linear(-0.05, 0.0).unwrap(),
                },
            ],
            child_offset: Transform::from_placement(
                Rotation3::from_euler_angles(0.2, -0.1, 0.4).matrix(),
                &Vector3::new(0.01, 0.2, -0.03),
            )
            .inverse(),
            speeds: JointSpeeds::CoordinateRates,
        }
        .validated()
        .unwrap()
    }

    /// `S` is the derivative of the transform: `v_J = S q̇` equals the finite difference of the
    /// body's placement in F; `c_J` equals the finite difference of `S(q(t))` times `q̇`.
    #[test]
    fn subspace_and_bias_are_derivatives() {
        let j = knee();
        let q = [-0.7, 0.4];
        let qd = [1.3, -0.8];
        let h = 1e-6;
        let at = |t: f64| [q[0] + t * qd[0], q[1] + t * qd[1]];
        let (s, c) = j.subspace_and_bias(&q, &qd);
        let vj = s[0] * qd[0] + s[1] * qd[1];
        // Placement of B in F: R_FB = Eᵀ, p = trans. Velocity in B coordinates.
        let x0 = j.transform(&q);
        let (xp, xm) = (j.transform(&at(h)), j.transform(&at(-h)));
        let rdot = (xp.rot.transpose() - xm.rot.transpose()) / (2.0 * h);
        let w = x0.rot * rdot; // R_FBᵀ Ṙ_FB = [ω_B×]
        let w = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let pdot = (xp.trans - xm.trans) / (2.0 * h);
        let v = x0.rot * pdot;
        assert!((w - vj.ang).norm() < 1e-8, "{w} vs {}", vj.ang);
        assert!((v - vj.lin).norm() < 1e-8, "{v} vs {}", vj.lin);
        let (sp, _) = j.subspace_and_bias(&at(h), &qd);
        let (sm, _) = j.subspace_and_bias(&at(-h), &qd);
        let mut fd = Motion::ZERO;
        for k in 0..2 {
            fd += (sp[k] - sm[k]) * (qd[k] / (2.0 * h));
        }
        assert!((fd.ang - c.ang).norm() < 1e-7, "{} vs {}", fd.ang, c.ang);
        assert!((fd.lin - c.lin).norm() < 1e-7, "{} vs {}", fd.lin, c.lin);
    }

    /// The coordinate-axis rotations equal nalgebra's axis–angle form.
    #[test]
    fn elementary_rotations_match_axis_angle() {
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            for theta in [-2.9, -0.3, 1e-9, 0.7, 3.1] {
                let fast = rotation(&axis, theta).unwrap();
                let full = *Rotation3::from_axis_angle(&Unit::new_unchecked(axis), theta).matrix();
                assert!((fast - full).norm() < 1e-15, "{axis} {theta}");
            }
            assert!(rotation(&axis, 0.0).is_none());
        }
    }

    /// gait2354's pin-like and three-rotation joints run on the revolute kernels (the pelvis
    /// and the knees, whose translations follow splines, stay general), and not uncollapsed.
    #[test]
    fn gait2354_revolute_like_joints_become_revolute_segments() {
        use crate::model::{JointKind, Model};
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/opensim_gait2354/subject01_simbody.osim"
        );
        let m = Model::from_osim(path).unwrap();
        let kinds = |m: &Model| {
            let mut names = (Vec::new(), Vec::new());
            for seg in &m.segs {
                let name = m.joint_names[seg.coords[0]].clone();
                match seg.kind {
                    JointKind::Revolute => names.0.push(name),
                    _ => names.1.push(name),
                }
            }
            names
        };
        let (rev, general) = kinds(&m);
        assert_eq!(general, ["pelvis_tilt", "knee_angle_r", "knee_angle_l"]);
        assert_eq!(rev.len(), 9, "{rev:?}");
        assert!(rev.contains(&"hip_flexion_r".to_string()));
        assert!(rev.contains(&"lumbar_extension".to_string()));
        assert!(rev.contains(&"mtp_angle_l".to_string()));
        assert!(kinds(&m.uncollapsed()).0.is_empty());
    }

    /// The revolute form's transform is the joint's: a rotated child frame, an intercept, a
    /// negative slope and constant angles before and after the driven axes.
    #[test]
    fn revolute_form_has_the_joints_transform() {
        use crate::model::CoordinateMotion;
        let co = |name: &str| CustomCoordinate {
            name: name.into(),
            lower: -2.0,
            upper: 2.0,
            motion: CoordinateMotion::Rotational,
        };
        let axis = |v: [f64; 3], coordinate: Option<usize>, function: Function| CustomAxis {
            axis: Vector3::from(v).normalize(),
            coordinate,
            function,
        };
        let c = |v: f64| Function::Constant(v);
        for n in 1..=2 {
            let (d1, d2) = if n == 2 {
                (Some(1), Function::linear(1.0, 0.0).unwrap())
            } else {
                (None, c(0.25))
            };
            let j = CustomJoint {
                coordinates: (0..n).map(|k| co(&format!("q{k}"))).collect(),
                axes: [
                    axis([0.2, 0.1, 1.0], None, c(0.3)),
                    axis(
                        [-0.1, 1.0, 0.2],
                        Some(0),
                        Function::linear(-1.0, 0.4).unwrap(),
                    ),
                    axis([1.0, 0.0, 0.1], d1, d2),
                    axis([1.0, 0.0, 0.0], None, c(0.01)),
                    axis([0.0, 1.0, 0.0], None, c(-0.4)),
                    axis([0.0, 0.0, 1.0], None, c(0.0)),
                ],
                child_offset: Transform::from_placement(
                    Rotation3::from_euler_angles(0.2, -0.1, 0.4).matrix(),
                    &Vector3::zeros(),
                )
                .inverse(),
                speeds: JointSpeeds::CoordinateRates,
            }
            .validated()
            .unwrap();
            let rf = j.revolute_form().unwrap();
            assert_eq!(rf.n, n);
            let q = [0.7, -1.1];
            // E = Rot(b_n, q_n)ᵀ inner_n ⋯ Rot(b_1, q_1)ᵀ E_pre, trans p.
            let mut e = rf.pre.rot;
            for ((inner, axis), qk) in rf.inner_rot.iter().zip(&rf.axes).zip(&q[..n]) {
                if let Some(r) = inner {
                    e = r * e;
                }
                let r = Rotation3::from_axis_angle(&Unit::new_normalize(*axis), *qk);
                e = r.matrix().transpose() * e;
            }
            let x = j.transform(&q[..n]);
            assert!((x.rot - e).norm() < 1e-15, "{n}: {} vs {e}", x.rot);
            assert!((x.trans - rf.pre.trans).norm() < 1e-15);
        }
        // A scaled coordinate or a translated child frame is not revolute.
        let mut j = knee();
        j.axes[3].function = Function::Constant(0.0);
        assert!(j.revolute_form().is_none());
    }

    /// Locking a coordinate keeps the transform.
    #[test]
    fn locking_keeps_the_transform() {
        let j = knee();
        let l = j.locked(0, -0.7).unwrap();
        let a = j.transform(&[-0.7, 0.4]);
        let b = l.transform(&[0.4]);
        assert!((a.rot - b.rot).norm() < 1e-15 && (a.trans - b.trans).norm() < 1e-15);
        assert!(l.locked(0, 0.4).is_none());
    }
}
