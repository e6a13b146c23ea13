//! Clinical joint angles → the skeleton's 12 joint coordinates, with exact first and second time
//! derivatives.
//!
//! # Frames and sign conventions (the skeleton's, `docs/conventions.md` has the full table)
//!
//! World: X forward, Y lateral from the stance hip toward the swing hip, Z up (docs/model.md, "Units and world frame").
//! Every segment frame coincides with the world frame in the zero pose (all segments vertical).
//! `R_x, R_y, R_z` are right-hand rotations about the named axis; a segment's orientation `R`
//! maps segment coordinates to world coordinates.
//!
//! Clinical angles ([`ClinicalAngles`], radians) are Cardan angles, in the same sequences as the
//! OpenSim gait2354 model (flexion, then ad/abduction, then axial rotation), written in the
//! skeleton's axes:
//!
//! | segment (relative to) | rotation | positive means |
//! |---|---|---|
//! | pelvis (world) | `R_y(tilt) R_x(obliquity) R_z(rotation)` | anterior tilt; swing side up; stance side forward |
//! | stance thigh (pelvis) | `R_y(−flex) R_x(add) R_z(rot)` | flexion; adduction; internal rotation |
//! | swing thigh (pelvis) | `R_y(−flex) R_x(−add) R_z(−rot)` | flexion; adduction; internal rotation |
//! | each shank (its thigh) | `R_y(knee)` | knee flexion |
//! | torso (pelvis) | `R_y(flex) R_x(bend) R_z(rot)` | forward flexion; bend toward the stance side (−Y); front turns toward the swing side |
//!
//! The stance leg is the right leg and the swing leg the left one (the hip sequences above are
//! the right and the mirrored left leg of the same anatomical convention, so a hip angle has the
//! same anatomical meaning on both sides).
//!
//! # The conversion rule (what is exact, what is not)
//!
//! The stance chain runs ground → `st_ankle_flex (y)`, `st_ankle_add (x)` → shank →
//! `st_knee (y)` → thigh → `st_hip_flex (y)`, `st_hip_add (x)`, `st_hip_rot (z)` → pelvis, so the
//! pelvis's world orientation is the product of the stance-leg joints. Seven clinical values
//! (pelvis 3, hip 3, knee 1) drive six joints: the stance shank has no axial (z) joint. The rule
//! ([`clinical_to_joints`]):
//!
//! 1. the pelvis's world orientation is exact;
//! 2. the stance knee angle is exact (`st_knee = −knee flexion`);
//! 3. the stance shank's long axis (ankle → knee direction, i.e. the knee position) is exact;
//! 4. the shank's axial twist τ that a measured pose has but a skeleton cannot, is absorbed by the
//!    three stance hip joints (mostly `st_hip_rot`); [`JointSolution::stance_shank_twist`] reports
//!    it. The stance thigh is then turned by τ about the shank axis relative to the measured
//!    thigh, so the stance hip angles in the skeleton differ from the clinical ones and the
//!    thigh's direction differs by at most `2 sin(τ/2) sin(knee)` rad.
//! 5. The stance ankle flexion is not used: the skeleton has no foot, its "ankle" angles are the
//!    shank's orientation in the world.
//!
//! Swing side: the thigh's orientation relative to the pelvis is exact, decomposed into the joint
//! order `R_z(sw_hip_rot) R_x(sw_hip_add) R_y(sw_hip_flex)`; `sw_knee = knee flexion`; the swing
//! ankle has no joint (the swing shank ends at the "toe").
//!
//! Torso: `lumbar_flex = trunk flexion`, `lumbar_bend = trunk lateral bend`. The trunk's axial
//! rotation has no joint and is dropped; since it is the last rotation of the sequence, the
//! torso's long axis (pelvis COM → shoulders) stays exact and only the twist about it is lost.
//!
//! # Derivatives
//!
//! Every rotation is built and decomposed over [`Jet`], a second-order forward-mode number
//! (value, d/dt, d²/dt²), so the joint rates and accelerations are the exact derivatives of the
//! composition (no finite differences). It is a composition of rotations: the map is not linear
//! once the pelvis turns.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::{Matrix3, Vector3};

/// Errors of the clinical-angle conversion.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ClinicalError {
    /// A Cardan decomposition is singular: its middle angle is at ±90°.
    #[error(
        "{what}: the Cardan sequence {sequence} is singular (middle angle {middle_deg:.4}°, at ±90°)"
    )]
    GimbalLock {
        /// Which decomposition (segment or joint group).
        what: &'static str,
        /// The axis sequence, e.g. "y-x-z".
        sequence: &'static str,
        /// The middle angle reached, in degrees.
        middle_deg: f64,
    },
    /// An input angle, rate or acceleration is NaN or infinite.
    #[error(
        "clinical input `{name}` is not finite (value {value}, rate {rate}, acceleration {accel})"
    )]
    NotFinite {
        /// The field's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Its first derivative.
        rate: f64,
        /// Its second derivative.
        accel: f64,
    },
    /// A joint name is not one of the skeleton's 12 joints.
    #[error("joint `{0}` is not one of the skeleton's 12 joints ({names})", names = SkeletonJoints::<f64>::NAMES.join(", "))]
    UnknownJoint(String),
}

// ---------------------------------------------------------------------------------------------
// Jet: value and first two time derivatives
// ---------------------------------------------------------------------------------------------

/// A second-order forward-mode number: a quantity `v(t)` with its exact first (`d1`) and second
/// (`d2`) time derivatives. Arithmetic and the functions below apply the chain rule to second
/// order, so a composition of rotations evaluated on jets yields exact rates and accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet {
    /// Value.
    pub v: f64,
    /// First time derivative.
    pub d1: f64,
    /// Second time derivative.
    pub d2: f64,
}

impl Jet {
    /// A jet from its value and derivatives.
    pub const fn new(v: f64, d1: f64, d2: f64) -> Self {
        Self { v, d1, d2 }
    }

    /// A constant (both derivatives zero).
    pub const fn constant(v: f64) -> Self {
        Self {
            v,
            d1: 0.0,
            d2: 0.0,
        }
    }

    /// Whether value and derivatives are all finite.
    pub fn is_finite(self) -> bool {
        self.v.is_finite() && self.d1.is_finite() && self.d2.is_finite()
    }

    /// `sin`, with `(sin u)' = cos u · u'`, `(sin u)'' = cos u · u'' − sin u · u'²`.
    pub fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Self::new(s, c * self.d1, c * self.d2 - s * self.d1 * self.d1)
    }

    /// `cos`, with `(cos u)' = −sin u · u'`, `(cos u)'' = −sin u · u'' − cos u · u'²`.
    pub fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Self::new(c, -s * self.d1, -s * self.d2 - c * self.d1 * self.d1)
    }

    /// `asin` for |v| < 1: `(asin u)' = u'/√(1−u²)`, `(asin u)'' = u''/√(1−u²) + u u'²/(1−u²)^{3/2}`.
    /// At |v| ≥ 1 the derivatives are infinite; callers check [`Jet::is_finite`].
    pub fn asin(self) -> Self {
        let s2 = 1.0 - self.v * self.v;
        let s = s2.sqrt();
        Self::new(
            self.v.clamp(-1.0, 1.0).asin(),
            self.d1 / s,
            self.d2 / s + self.v * self.d1 * self.d1 / (s2 * s),
        )
    }

    /// `atan2(self, x)` (self is the ordinate): with `r² = x² + y²` and `n = x y' − y x'`,
    /// the rate is `n / r²` and the acceleration `(x y'' − y x'')/r² − n (2 x x' + 2 y y')/r⁴`.
    pub fn atan2(self, x: Jet) -> Self {
        let y = self;
        let r2 = x.v * x.v + y.v * y.v;
        let n = x.v * y.d1 - y.v * x.d1;
        let dn = x.v * y.d2 - y.v * x.d2;
        let dr2 = 2.0 * (x.v * x.d1 + y.v * y.d1);
        Self::new(y.v.atan2(x.v), n / r2, dn / r2 - n * dr2 / (r2 * r2))
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet::new(self.v + o.v, self.d1 + o.d1, self.d2 + o.d2)
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet::new(self.v - o.v, self.d1 - o.d1, self.d2 - o.d2)
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d1, -self.d2)
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// Leibniz rule: `(ab)' = a'b + ab'`, `(ab)'' = a''b + 2a'b' + ab''`.
    fn mul(self, o: Jet) -> Jet {
        Jet::new(
            self.v * o.v,
            self.d1 * o.v + self.v * o.d1,
            self.d2 * o.v + 2.0 * self.d1 * o.d1 + self.v * o.d2,
        )
    }
}

impl Mul<f64> for Jet {
    type Output = Jet;
    fn mul(self, k: f64) -> Jet {
        Jet::new(self.v * k, self.d1 * k, self.d2 * k)
    }
}

// ---------------------------------------------------------------------------------------------
// Rotations over jets
// ---------------------------------------------------------------------------------------------

/// A coordinate axis of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// x (forward in the zero pose).
    X,
    /// y (lateral, toward the swing hip, in the zero pose).
    Y,
    /// z (up in the zero pose).
    Z,
}

impl Axis {
    fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// The unit vector of the axis.
    pub fn unit(self) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        v[self.index()] = 1.0;
        v
    }
}

/// A 3×3 rotation matrix whose entries are [`Jet`]s: a rotation `R(t)` with its exact `Ṙ` and
/// `R̈`. `m[i][j]` is row `i`, column `j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JetRot {
    /// The entries, row-major.
    pub m: [[Jet; 3]; 3],
}

impl JetRot {
    /// The identity.
    pub fn identity() -> Self {
        let mut m = [[Jet::constant(0.0); 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = Jet::constant(1.0);
        }
        Self { m }
    }

    /// Right-hand rotation by `angle` about `axis`.
    pub fn about(axis: Axis, angle: Jet) -> Self {
        let (s, c) = (angle.sin(), angle.cos());
        let (o, l) = (Jet::constant(0.0), Jet::constant(1.0));
        let m = match axis {
            Axis::X => [[l, o, o], [o, c, -s], [o, s, c]],
            Axis::Y => [[c, o, s], [o, l, o], [-s, o, c]],
            Axis::Z => [[c, -s, o], [s, c, o], [o, o, l]],
        };
        Self { m }
    }

    /// The transpose (the inverse rotation).
    pub fn transpose(&self) -> Self {
        let mut m = self.m;
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = self.m[j][i];
            }
        }
        Self { m }
    }

    fn part(&self, f: impl Fn(Jet) -> f64) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| f(self.m[i][j]))
    }

    /// `R`.
    pub fn value(&self) -> Matrix3<f64> {
        self.part(|e| e.v)
    }

    /// `Ṙ`.
    pub fn rate(&self) -> Matrix3<f64> {
        self.part(|e| e.d1)
    }

    /// `R̈`.
    pub fn accel(&self) -> Matrix3<f64> {
        self.part(|e| e.d2)
    }

    /// Column `j` (the image of frame axis `j`), as jets.
    pub fn column(&self, j: usize) -> [Jet; 3] {
        [self.m[0][j], self.m[1][j], self.m[2][j]]
    }

    /// Angular velocity in the world (outer) frame: `ω̂ = Ṙ Rᵀ`.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        vee(&(self.rate() * self.value().transpose()))
    }

    /// Angular acceleration in the world (outer) frame, `ω̇`: the skew part of `R̈ Rᵀ`
    /// (`d/dt(Ṙ Rᵀ) = R̈ Rᵀ + Ṙ Ṙᵀ`, and `Ṙ Ṙᵀ = −ω̂²` is symmetric).
    pub fn angular_acceleration(&self) -> Vector3<f64> {
        vee(&(self.accel() * self.value().transpose()))
    }
}

impl Mul for JetRot {
    type Output = JetRot;
    fn mul(self, o: JetRot) -> JetRot {
        let mut m = [[Jet::constant(0.0); 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = self.m[i][0] * o.m[0][j] + self.m[i][1] * o.m[1][j] + self.m[i][2] * o.m[2][j];
            }
        }
        JetRot { m }
    }
}

/// The vector of the skew-symmetric part of `w`: `(w₂₁ − w₁₂, w₀₂ − w₂₀, w₁₀ − w₀₁)/2`.
fn vee(w: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (w[(2, 1)] - w[(1, 2)]),
        0.5 * (w[(0, 2)] - w[(2, 0)]),
        0.5 * (w[(1, 0)] - w[(0, 1)]),
    )
}

/// A sequence of three signed axes: the rotation `R_{a1}(s1·θ1) R_{a2}(s2·θ2) R_{a3}(s3·θ3)`.
#[derive(Debug, Clone, Copy)]
struct SignedSeq {
    axes: [Axis; 3],
    signs: [f64; 3],
    name: &'static str,
}

const PELVIS_SEQ: SignedSeq = SignedSeq {
    axes: [Axis::Y, Axis::X, Axis::Z],
    signs: [1.0, 1.0, 1.0],
    name: "y-x-z",
};
const STANCE_HIP_SEQ: SignedSeq = SignedSeq {
    axes: [Axis::Y, Axis::X, Axis::Z],
    signs: [-1.0, 1.0, 1.0],
    name: "y-x-z",
};
const SWING_HIP_SEQ: SignedSeq = SignedSeq {
    axes: [Axis::Y, Axis::X, Axis::Z],
    signs: [-1.0, -1.0, -1.0],
    name: "y-x-z",
};
const TORSO_SEQ: SignedSeq = PELVIS_SEQ;

impl SignedSeq {
    fn rotation(&self, a: [Jet; 3]) -> JetRot {
        JetRot::about(self.axes[0], a[0] * self.signs[0])
            * JetRot::about(self.axes[1], a[1] * self.signs[1])
            * JetRot::about(self.axes[2], a[2] * self.signs[2])
    }

    /// Inverse of [`SignedSeq::rotation`].
    fn angles(&self, r: &JetRot, what: &'static str) -> Result<[Jet; 3], ClinicalError> {
        let raw = cardan(r, self.axes, self.name, what)?;
        Ok([
            raw[0] * self.signs[0],
            raw[1] * self.signs[1],
            raw[2] * self.signs[2],
        ])
    }

    /// World axes `e_k` of the three angles, such that the child's angular velocity relative to
    /// the parent is `Σ e_k θ̇_k`; `parent` maps parent coordinates to world coordinates.
    fn axes_world(&self, parent: &Matrix3<f64>, a: [f64; 3]) -> [Vector3<f64>; 3] {
        let mut r = *parent;
        let mut out = [Vector3::zeros(); 3];
        for k in 0..3 {
            out[k] = r * self.axes[k].unit() * self.signs[k];
            r *= JetRot::about(self.axes[k], Jet::constant(a[k] * self.signs[k])).value();
        }
        out
    }
}

/// Cardan angles `(a, b, c)` with `R = R_i(a) R_j(b) R_k(c)` for distinct axes `i, j, k`.
/// With `ε = +1` for a cyclic order (x-y-z, y-z-x, z-x-y) and `−1` otherwise:
/// `b = asin(ε R_ik)`, `a = atan2(−ε R_jk, R_kk)`, `c = atan2(−ε R_ij, R_ii)`.
fn cardan(
    r: &JetRot,
    axes: [Axis; 3],
    sequence: &'static str,
    what: &'static str,
) -> Result<[Jet; 3], ClinicalError> {
    let (i, j, k) = (axes[0].index(), axes[1].index(), axes[2].index());
    let eps = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let sb = r.m[i][k] * eps;
    // cos b below 1e-9 (b within 6e-8° of ±90°): the other two angles are undefined.
    if !sb.v.is_finite() || (1.0 - sb.v * sb.v).max(0.0).sqrt() < 1e-9 {
        return Err(ClinicalError::GimbalLock {
            what,
            sequence,
            middle_deg: sb.v.clamp(-1.0, 1.0).asin().to_degrees(),
        });
    }
    let b = sb.asin();
    let a = (-(r.m[j][k] * eps)).atan2(r.m[k][k]);
    let c = (-(r.m[i][j] * eps)).atan2(r.m[i][i]);
    Ok([a, b, c])
}

// ---------------------------------------------------------------------------------------------
// Named groups of values
// ---------------------------------------------------------------------------------------------

macro_rules! named_struct {
    (
        $(#[$m:meta])*
        $name:ident, $n:expr,
        { $( $(#[$fm:meta])* $f:ident ),* $(,)? }
    ) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct $name<T = f64> {
            $( $(#[$fm])* pub $f: T, )*
        }

        impl<T: Copy> $name<T> {
            /// The field names, in declaration order (the order of [`Self::to_array`]).
            pub const NAMES: [&'static str; $n] = [$(stringify!($f)),*];

            /// The fields in declaration order.
            pub fn to_array(&self) -> [T; $n] {
                [$(self.$f),*]
            }

            /// Build from the fields in declaration order.
            pub fn from_array(a: [T; $n]) -> Self {
                let [$($f),*] = a;
                Self { $($f),* }
            }

            /// Apply `f` to every field.
            pub fn map<U: Copy>(&self, mut f: impl FnMut(T) -> U) -> $name<U> {
                $name { $($f: f(self.$f)),* }
            }

            /// The field called `name`, if there is one.
            pub fn get(&self, name: &str) -> Option<T> {
                Self::NAMES.iter().position(|n| *n == name).map(|i| self.to_array()[i])
            }
        }

        impl $name<Jet> {
            /// Jets from values, first and second time derivatives.
            pub fn from_derivatives(value: &$name<f64>, rate: &$name<f64>, accel: &$name<f64>) -> Self {
                $name { $($f: Jet::new(value.$f, rate.$f, accel.$f)),* }
            }

            /// Constant jets (zero rates) from values.
            pub fn constant(value: &$name<f64>) -> Self {
                value.map(Jet::constant)
            }

            /// The values.
            pub fn values(&self) -> $name<f64> {
                self.map(|j| j.v)
            }

            /// The first time derivatives.
            pub fn rates(&self) -> $name<f64> {
                self.map(|j| j.d1)
            }

            /// The second time derivatives.
            pub fn accels(&self) -> $name<f64> {
                self.map(|j| j.d2)
            }
        }
    };
}

named_struct! {
    /// Clinical joint angles (radians) in the skeleton's conventions (module docs): pelvis in the
    /// world, each thigh relative to the pelvis, knees, ankles, trunk relative to the pelvis.
    /// `ClinicalAngles<f64>` holds angles (or their rates, or accelerations);
    /// `ClinicalAngles<Jet>` holds all three at once.
    ///
    /// The stance side is the right leg, the swing side the left leg (thesis's single support).
    ClinicalAngles, 16,
    {
        /// Pelvic tilt, first rotation about world y: positive = anterior tilt (front down).
        pelvis_tilt,
        /// Pelvic obliquity, second rotation about x: positive = swing-side (left) hip up.
        pelvis_obliquity,
        /// Pelvic rotation, third rotation about z: positive = stance-side (right) hip forward
        /// (the pelvis turns toward the swing side).
        pelvis_rotation,
        /// Stance (right) hip flexion; positive = flexion (knee forward).
        st_hip_flexion,
        /// Stance hip adduction; positive = adduction (knee toward +Y, medial).
        st_hip_adduction,
        /// Stance hip rotation; positive = internal rotation.
        st_hip_rotation,
        /// Stance knee flexion; positive = flexion, 0 = straight.
        st_knee_flexion,
        /// Stance ankle dorsiflexion (relative to the foot). Not used: the skeleton has no foot.
        st_ankle_flexion,
        /// Swing (left) hip flexion; positive = flexion (knee forward).
        sw_hip_flexion,
        /// Swing hip adduction; positive = adduction (knee toward −Y, medial for the left leg).
        sw_hip_adduction,
        /// Swing hip rotation; positive = internal rotation.
        sw_hip_rotation,
        /// Swing knee flexion; positive = flexion, 0 = straight.
        sw_knee_flexion,
        /// Swing ankle dorsiflexion. Not used: the swing shank ends at the "toe".
        sw_ankle_flexion,
        /// Trunk flexion relative to the pelvis, rotation about y: positive = forward.
        trunk_flexion,
        /// Trunk lateral bend relative to the pelvis, about x: positive = toward the stance
        /// side (−Y), the thesis's torso tilt ψ6.
        trunk_lateral_bend,
        /// Trunk axial rotation relative to the pelvis, about z: positive = the torso's front
        /// turns toward the swing side. No skeleton joint: dropped by [`clinical_to_joints`].
        trunk_rotation,
    }
}

named_struct! {
    /// One value per skeleton joint (a coordinate, rate, acceleration or torque), named as the
    /// URDF joints of docs/model.md. `SkeletonJoints<Jet>` holds coordinates with rates and
    /// accelerations.
    SkeletonJoints, 12,
    {
        /// Stance shank about world y (thesis φ1): positive tilts the shank forward.
        st_ankle_flex,
        /// Stance shank about x (thesis ψ1): positive tilts the shank toward −Y (outward).
        st_ankle_add,
        /// Stance thigh relative to the shank about y: `−knee flexion`.
        st_knee,
        /// Pelvis relative to the stance thigh, about y.
        st_hip_flex,
        /// Pelvis relative to the stance thigh, about x: positive lifts the swing side.
        st_hip_add,
        /// Pelvis relative to the stance thigh, about z.
        st_hip_rot,
        /// Swing thigh relative to the pelvis, about z (first).
        sw_hip_rot,
        /// Swing thigh relative to the pelvis, about x (second).
        sw_hip_add,
        /// Swing thigh relative to the pelvis, about y (third): positive = hip extension.
        sw_hip_flex,
        /// Swing shank relative to the thigh, about y: `+knee flexion`.
        sw_knee,
        /// Torso relative to the pelvis, about y: positive = forward flexion.
        lumbar_flex,
        /// Torso relative to the pelvis, about x: positive bends toward −Y (stance side).
        lumbar_bend,
    }
}

impl<T: Copy> SkeletonJoints<T> {
    /// The values in the order of `names` (e.g. `model.joint_names()`); an unknown name is an
    /// error naming it.
    ///
    /// # Errors
    /// [`ClinicalError::UnknownJoint`] for a name that is not one of the skeleton's joints.
    pub fn in_order<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<T>, ClinicalError> {
        names
            .iter()
            .map(|n| {
                self.get(n.as_ref())
                    .ok_or_else(|| ClinicalError::UnknownJoint(n.as_ref().to_string()))
            })
            .collect()
    }
}

/// World orientations of the six segments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentOrientations {
    /// Stance shank (link 1).
    pub stance_shank: JetRot,
    /// Stance thigh (link 2).
    pub stance_thigh: JetRot,
    /// Pelvis (link 3).
    pub pelvis: JetRot,
    /// Swing thigh (link 4).
    pub swing_thigh: JetRot,
    /// Swing shank (link 5).
    pub swing_shank: JetRot,
    /// Torso (link 6).
    pub torso: JetRot,
}

impl SegmentOrientations {
    /// `(URDF link name, orientation)` for the six segments.
    pub fn named(&self) -> [(&'static str, &JetRot); 6] {
        [
            ("stance_shank", &self.stance_shank),
            ("stance_thigh", &self.stance_thigh),
            ("pelvis", &self.pelvis),
            ("swing_thigh", &self.swing_thigh),
            ("swing_shank", &self.swing_shank),
            ("torso", &self.torso),
        ]
    }
}

/// The result of [`clinical_to_joints_jet`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSolution {
    /// The 12 joint coordinates with exact rates and accelerations.
    pub joints: SkeletonJoints<Jet>,
    /// The stance shank's axial twist τ (about its own long axis) that the measured pose has and
    /// the skeleton cannot represent; absorbed by the stance hip joints (module docs, rule 4).
    pub stance_shank_twist: Jet,
}

fn check_finite(c: &ClinicalAngles<Jet>) -> Result<(), ClinicalError> {
    for (name, j) in ClinicalAngles::<Jet>::NAMES.iter().zip(c.to_array()) {
        if !j.is_finite() {
            return Err(ClinicalError::NotFinite {
                name,
                value: j.v,
                rate: j.d1,
                accel: j.d2,
            });
        }
    }
    Ok(())
}

/// The measured world orientation of every segment, by composing the clinical rotations (module
/// docs). The stance shank keeps its measured axial twist and the torso its axial rotation, which
/// the skeleton cannot represent; compare with [`segments_from_joints`].
pub fn segments_from_clinical(c: &ClinicalAngles<Jet>) -> SegmentOrientations {
    let pelvis = PELVIS_SEQ.rotation([c.pelvis_tilt, c.pelvis_obliquity, c.pelvis_rotation]);
    let stance_thigh =
        pelvis * STANCE_HIP_SEQ.rotation([c.st_hip_flexion, c.st_hip_adduction, c.st_hip_rotation]);
    let stance_shank = stance_thigh * JetRot::about(Axis::Y, c.st_knee_flexion);
    let swing_thigh =
        pelvis * SWING_HIP_SEQ.rotation([c.sw_hip_flexion, c.sw_hip_adduction, c.sw_hip_rotation]);
    let swing_shank = swing_thigh * JetRot::about(Axis::Y, c.sw_knee_flexion);
    let torso =
        pelvis * TORSO_SEQ.rotation([c.trunk_flexion, c.trunk_lateral_bend, c.trunk_rotation]);
    SegmentOrientations {
        stance_shank,
        stance_thigh,
        pelvis,
        swing_thigh,
        swing_shank,
        torso,
    }
}

/// The world orientation of every segment from the 12 joint coordinates (the tree of
/// docs/model.md, "Joint tree", by rotation composition; the engine's forward kinematics must agree).
pub fn segments_from_joints(q: &SkeletonJoints<Jet>) -> SegmentOrientations {
    let ry = |a| JetRot::about(Axis::Y, a);
    let rx = |a| JetRot::about(Axis::X, a);
    let rz = |a| JetRot::about(Axis::Z, a);
    let stance_shank = ry(q.st_ankle_flex) * rx(q.st_ankle_add);
    let stance_thigh = stance_shank * ry(q.st_knee);
    let pelvis = stance_thigh * ry(q.st_hip_flex) * rx(q.st_hip_add) * rz(q.st_hip_rot);
    let swing_thigh = pelvis * rz(q.sw_hip_rot) * rx(q.sw_hip_add) * ry(q.sw_hip_flex);
    let swing_shank = swing_thigh * ry(q.sw_knee);
    let torso = pelvis * ry(q.lumbar_flex) * rx(q.lumbar_bend);
    SegmentOrientations {
        stance_shank,
        stance_thigh,
        pelvis,
        swing_thigh,
        swing_shank,
        torso,
    }
}

/// Clinical angles with rates and accelerations → the 12 joint coordinates with exact rates and
/// accelerations, by the rule of the module docs.
///
/// Errors: a non-finite input; a singular decomposition (the stance shank lying along ±Y, a
/// stance-hip middle angle at ±90°, or the swing hip adduction at ±90°).
///
/// # Errors
/// [`ClinicalError::GimbalLock`] when the angles put a joint at a gimbal lock,
/// [`ClinicalError`] for non-finite input.
pub fn clinical_to_joints_jet(c: &ClinicalAngles<Jet>) -> Result<JointSolution, ClinicalError> {
    check_finite(c)?;
    let seg = segments_from_clinical(c);
    // Rule 3: the shank's long axis u = R_S ẑ = (cos b sin a, −sin b, cos b cos a) for
    // R_y(a) R_x(b), the thesis's eq. 3.2 direction with a = φ1, b = ψ1.
    let u = seg.stance_shank.column(2);
    let sin_add = -u[1];
    if 1.0 - sin_add.v.abs() < 1e-12 {
        return Err(ClinicalError::GimbalLock {
            what: "stance shank long axis (st_ankle_flex, st_ankle_add)",
            sequence: "y-x",
            middle_deg: sin_add.v.clamp(-1.0, 1.0).asin().to_degrees(),
        });
    }
    let st_ankle_add = sin_add.asin();
    let st_ankle_flex = u[0].atan2(u[2]);
    let shank = JetRot::about(Axis::Y, st_ankle_flex) * JetRot::about(Axis::X, st_ankle_add);
    // Rule 4: the residual R_Sᵀ R_S,measured is a rotation about the shared z axis.
    let resid = shank.transpose() * seg.stance_shank;
    let twist = resid.m[1][0].atan2(resid.m[0][0]);
    // Rule 2.
    let st_knee = -c.st_knee_flexion;
    let thigh = shank * JetRot::about(Axis::Y, st_knee);
    // Rule 1: the hip joints carry the rest of the pelvis orientation.
    let hip = cardan(
        &(thigh.transpose() * seg.pelvis),
        [Axis::Y, Axis::X, Axis::Z],
        "y-x-z",
        "stance hip (st_hip_flex, st_hip_add, st_hip_rot)",
    )?;
    let sw = cardan(
        &SWING_HIP_SEQ.rotation([c.sw_hip_flexion, c.sw_hip_adduction, c.sw_hip_rotation]),
        [Axis::Z, Axis::X, Axis::Y],
        "z-x-y",
        "swing hip (sw_hip_rot, sw_hip_add, sw_hip_flex)",
    )?;
    let joints = SkeletonJoints {
        st_ankle_flex,
        st_ankle_add,
        st_knee,
        st_hip_flex: hip[0],
        st_hip_add: hip[1],
        st_hip_rot: hip[2],
        sw_hip_rot: sw[0],
        sw_hip_add: sw[1],
        sw_hip_flex: sw[2],
        sw_knee: c.sw_knee_flexion,
        lumbar_flex: c.trunk_flexion,
        lumbar_bend: c.trunk_lateral_bend,
    };
    Ok(JointSolution {
        joints,
        stance_shank_twist: twist,
    })
}

/// Clinical angles → the 12 joint coordinates (values only); see [`clinical_to_joints_jet`].
///
/// # Errors
/// Those of [`clinical_to_joints_jet`].
pub fn clinical_to_joints(c: &ClinicalAngles<f64>) -> Result<SkeletonJoints<f64>, ClinicalError> {
    Ok(clinical_to_joints_jet(&ClinicalAngles::<Jet>::constant(c))?
        .joints
        .values())
}

/// The 12 joint coordinates (with rates and accelerations) → clinical angles, exactly (every
/// skeleton pose is a clinical pose with zero stance-shank twist). The ankle flexions and the
/// trunk rotation, which the skeleton does not have, come out as 0.
///
/// # Errors
/// [`ClinicalError::NotFinite`] for non-finite input, [`ClinicalError::GimbalLock`] at a gimbal
/// lock.
pub fn joints_to_clinical_jet(
    q: &SkeletonJoints<Jet>,
) -> Result<ClinicalAngles<Jet>, ClinicalError> {
    for (name, j) in SkeletonJoints::<Jet>::NAMES.iter().zip(q.to_array()) {
        if !j.is_finite() {
            return Err(ClinicalError::NotFinite {
                name,
                value: j.v,
                rate: j.d1,
                accel: j.d2,
            });
        }
    }
    let seg = segments_from_joints(q);
    let p = PELVIS_SEQ.angles(&seg.pelvis, "pelvis in the world")?;
    let st = STANCE_HIP_SEQ.angles(
        &(seg.pelvis.transpose() * seg.stance_thigh),
        "stance thigh relative to the pelvis",
    )?;
    let sw = SWING_HIP_SEQ.angles(
        &(seg.pelvis.transpose() * seg.swing_thigh),
        "swing thigh relative to the pelvis",
    )?;
    let zero = Jet::constant(0.0);
    Ok(ClinicalAngles {
        pelvis_tilt: p[0],
        pelvis_obliquity: p[1],
        pelvis_rotation: p[2],
        st_hip_flexion: st[0],
        st_hip_adduction: st[1],
        st_hip_rotation: st[2],
        st_knee_flexion: -q.st_knee,
        st_ankle_flexion: zero,
        sw_hip_flexion: sw[0],
        sw_hip_adduction: sw[1],
        sw_hip_rotation: sw[2],
        sw_knee_flexion: q.sw_knee,
        sw_ankle_flexion: zero,
        trunk_flexion: q.lumbar_flex,
        trunk_lateral_bend: q.lumbar_bend,
        trunk_rotation: zero,
    })
}

/// The 12 joint coordinates → clinical angles (values only); see [`joints_to_clinical_jet`].
///
/// # Errors
/// Those of [`joints_to_clinical_jet`].
pub fn joints_to_clinical(q: &SkeletonJoints<f64>) -> Result<ClinicalAngles<f64>, ClinicalError> {
    Ok(joints_to_clinical_jet(&SkeletonJoints::<Jet>::constant(q))?.values())
}

/// World axis of every skeleton joint at `q`: the angular velocity of each joint's child relative
/// to its parent is `axis · q̇` (so a segment's world angular velocity is the sum over the joints
/// between it and the ground), and a joint torque τ does power `τ q̇ = axis · M q̇` for the moment
/// `M` (world) that the parent applies to the child.
pub fn joint_axes_world(q: &SkeletonJoints<f64>) -> SkeletonJoints<Vector3<f64>> {
    let r = |ax: Axis, a: f64| JetRot::about(ax, Jet::constant(a)).value();
    let (x, y, z) = (Axis::X.unit(), Axis::Y.unit(), Axis::Z.unit());
    let r0 = r(Axis::Y, q.st_ankle_flex);
    let shank = r0 * r(Axis::X, q.st_ankle_add);
    let thigh = shank * r(Axis::Y, q.st_knee);
    let h1 = thigh * r(Axis::Y, q.st_hip_flex);
    let h2 = h1 * r(Axis::X, q.st_hip_add);
    let pelvis = h2 * r(Axis::Z, q.st_hip_rot);
    let s1 = pelvis * r(Axis::Z, q.sw_hip_rot);
    let s2 = s1 * r(Axis::X, q.sw_hip_add);
    let swing_thigh = s2 * r(Axis::Y, q.sw_hip_flex);
    let l1 = pelvis * r(Axis::Y, q.lumbar_flex);
    SkeletonJoints {
        st_ankle_flex: y,
        st_ankle_add: r0 * x,
        st_knee: shank * y,
        st_hip_flex: thigh * y,
        st_hip_add: h1 * x,
        st_hip_rot: h2 * z,
        sw_hip_rot: pelvis * z,
        sw_hip_add: s1 * x,
        sw_hip_flex: s2 * y,
        sw_knee: swing_thigh * y,
        lumbar_flex: pelvis * y,
        lumbar_bend: l1 * x,
    }
}

/// World axis of every clinical angle at `c`: within each group the angular velocity of the
/// child segment relative to its parent (world for the pelvis, the pelvis for thighs and torso,
/// the measured thigh for each shank) is `Σ axis · rate`. The ankle angles get zero vectors (no
/// foot segment).
pub fn clinical_axes_world(c: &ClinicalAngles<f64>) -> ClinicalAngles<Vector3<f64>> {
    let seg = segments_from_clinical(&ClinicalAngles::<Jet>::constant(c));
    let pelvis = seg.pelvis.value();
    let p = PELVIS_SEQ.axes_world(
        &Matrix3::identity(),
        [c.pelvis_tilt, c.pelvis_obliquity, c.pelvis_rotation],
    );
    let st = STANCE_HIP_SEQ.axes_world(
        &pelvis,
        [c.st_hip_flexion, c.st_hip_adduction, c.st_hip_rotation],
    );
    let sw = SWING_HIP_SEQ.axes_world(
        &pelvis,
        [c.sw_hip_flexion, c.sw_hip_adduction, c.sw_hip_rotation],
    );
    let tr = TORSO_SEQ.axes_world(
        &pelvis,
        [c.trunk_flexion, c.trunk_lateral_bend, c.trunk_rotation],
    );
    let y = Axis::Y.unit();
    ClinicalAngles {
        pelvis_tilt: p[0],
        pelvis_obliquity: p[1],
        pelvis_rotation: p[2],
        st_hip_flexion: st[0],
        st_hip_adduction: st[1],
        st_hip_rotation: st[2],
        st_knee_flexion: seg.stance_thigh.value() * y,
        st_ankle_flexion: Vector3::zeros(),
        sw_hip_flexion: sw[0],
        sw_hip_adduction: sw[1],
        sw_hip_rotation: sw[2],
        sw_knee_flexion: seg.swing_thigh.value() * y,
        sw_ankle_flexion: Vector3::zeros(),
        trunk_flexion: tr[0],
        trunk_lateral_bend: tr[1],
        trunk_rotation: tr[2],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jet_fd(f: impl Fn(f64) -> f64, t: f64) -> (f64, f64) {
        let h = 1e-3;
        let d1 = (f(t - 2.0 * h) - 8.0 * f(t - h) + 8.0 * f(t + h) - f(t + 2.0 * h)) / (12.0 * h);
        let d2 = (-f(t - 2.0 * h) + 16.0 * f(t - h) - 30.0 * f(t) + 16.0 * f(t + h)
            - f(t + 2.0 * h))
            / (12.0 * h * h);
        (d1, d2)
    }

    /// Jet rules against 5-point finite differences (truncation ~h⁴ ≈ 1e-12 relative).
    #[test]
    fn jet_functions_match_finite_differences() {
        let u = |t: f64| Jet::new(0.3 + 0.5 * t.sin(), 0.5 * t.cos(), -0.5 * t.sin());
        let w = |t: f64| Jet::new(1.2 + 0.2 * t * t, 0.4 * t, 0.4);
        let t0 = 0.7;
        type F = fn(Jet, Jet) -> Jet;
        let cases: [(&str, F); 5] = [
            ("sin", |a, _| a.sin()),
            ("cos", |a, _| a.cos()),
            ("asin", |a, _| a.asin()),
            ("atan2", |a, b| a.atan2(b)),
            ("mul", |a, b| a * b - b.sin() * a),
        ];
        for (name, f) in cases {
            let j = f(u(t0), w(t0));
            let (d1, d2) = jet_fd(|t| f(u(t), w(t)).v, t0);
            assert!((j.d1 - d1).abs() < 1e-8, "{name}: d1 {} vs {}", j.d1, d1);
            assert!((j.d2 - d2).abs() < 1e-6, "{name}: d2 {} vs {}", j.d2, d2);
        }
    }

    /// Every Cardan sequence used here inverts its own rotation.
    #[test]
    fn cardan_inverts_every_sequence() {
        use Axis::*;
        let seqs = [
            [X, Y, Z],
            [Y, Z, X],
            [Z, X, Y],
            [Y, X, Z],
            [Z, Y, X],
            [X, Z, Y],
        ];
        let a = [
            Jet::new(0.4, 0.3, -1.0),
            Jet::new(-0.7, 1.1, 0.5),
            Jet::new(1.9, -0.2, 2.0),
        ];
        for s in seqs {
            let r =
                JetRot::about(s[0], a[0]) * JetRot::about(s[1], a[1]) * JetRot::about(s[2], a[2]);
            let b = cardan(&r, s, "test", "test").unwrap();
            for k in 0..3 {
                assert!((a[k].v - b[k].v).abs() < 1e-13, "{s:?} angle {k}");
                assert!((a[k].d1 - b[k].d1).abs() < 1e-12, "{s:?} rate {k}");
                assert!((a[k].d2 - b[k].d2).abs() < 1e-11, "{s:?} accel {k}");
            }
        }
    }

    #[test]
    fn gimbal_lock_is_an_error() {
        let r = JetRot::about(Axis::X, Jet::constant(std::f64::consts::FRAC_PI_2));
        let e = cardan(&r, [Axis::Y, Axis::X, Axis::Z], "y-x-z", "pelvis").unwrap_err();
        assert!(
            matches!(e, ClinicalError::GimbalLock { what: "pelvis", .. }),
            "{e}"
        );
    }
}
