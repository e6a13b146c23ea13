//! Rotation kernels: elementary rotations about a coordinate axis (two components mix, four
//! multiplications instead of nine) and dense ones, as the joint transforms and the hot passes
//! of the algorithms apply them.

use nalgebra::{Matrix3, Vector3};

/// Which coordinate axis a joint's axis is, for the specialised kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxisKind {
    /// +X.
    X,
    /// +Y.
    Y,
    /// +Z.
    Z,
    /// Any other unit vector.
    General,
}

/// The rotation `E` of a segment transform as the hot kernels apply it: elementary (a single
/// revolute joint about a coordinate axis with an unrotated origin: two components mix, four
/// multiplications instead of nine) or dense.
#[derive(Clone, Copy)]
pub(crate) struct Rot<'a> {
    kind: AxisKind,
    s: f64,
    c: f64,
    m: &'a Matrix3<f64>,
}

impl<'a> Rot<'a> {
    /// The rotation of kind `kind` (an elementary rotation `Rot(axis, q)ᵀ` given
    /// `(sin q, cos q)` for `X`/`Y`/`Z`), or the dense `m` for `General`. For an elementary
    /// kind `m` must be that same matrix (the dense fallback of callers that need it).
    #[inline(always)]
    pub fn new(kind: AxisKind, (s, c): (f64, f64), m: &'a Matrix3<f64>) -> Self {
        Rot { kind, s, c, m }
    }
    /// A dense rotation `E = m`.
    #[inline(always)]
    pub fn dense(m: &'a Matrix3<f64>) -> Self {
        Rot {
            kind: AxisKind::General,
            s: 0.0,
            c: 1.0,
            m,
        }
    }
    /// `E v`.
    #[inline(always)]
    pub fn e(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = (self.s, self.c);
        match self.kind {
            AxisKind::X => Vector3::new(v.x, c * v.y + s * v.z, c * v.z - s * v.y),
            AxisKind::Y => Vector3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z),
            AxisKind::Z => Vector3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z),
            AxisKind::General => self.m * v,
        }
    }
    /// `Eᵀ v`.
    #[inline(always)]
    pub fn et(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = (self.s, self.c);
        match self.kind {
            AxisKind::X => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            AxisKind::Y => Vector3::new(c * v.x + s * v.z, v.y, c * v.z - s * v.x),
            AxisKind::Z => Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
            AxisKind::General => self.m.tr_mul(v),
        }
    }
    /// [`Rot::congruence_t`] for a symmetric 3×3 block: only the upper triangle is computed (six
    /// dot products after `A E` instead of nine), then mirrored. Internal to `spatial`: CRBA's
    /// composite-inertia pass reaches it through `inertia_to_parent`.
    #[inline(always)]
    pub(super) fn congruence_sym_t(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        match self.kind {
            AxisKind::General => {
                let b = a * self.m;
                let m = self.m;
                let d = |i: usize, j: usize| m.column(i).dot(&b.column(j));
                let (o00, o01, o02) = (d(0, 0), d(0, 1), d(0, 2));
                let (o11, o12, o22) = (d(1, 1), d(1, 2), d(2, 2));
                Matrix3::new(o00, o01, o02, o01, o11, o12, o02, o12, o22)
            }
            _ => self.congruence_t(a),
        }
    }
    /// `Eᵀ A E` for a symmetric or general 3×3 block: the crate's one rotation congruence
    /// (inertia re-expression `Ī_A = Eᵀ Ī_B E`, RBDA eq. 2.66; URDF's `R Ī Rᵀ` is it with
    /// `E = Rᵀ`).
    #[inline(always)]
    pub fn congruence_t(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        match self.kind {
            AxisKind::General => self.m.tr_mul(a) * self.m,
            _ => {
                // Eᵀ A, column by column, then (Eᵀ (Eᵀ A)ᵀ)ᵀ.
                let b = Matrix3::from_columns(&[
                    self.et(&a.column(0).into_owned()),
                    self.et(&a.column(1).into_owned()),
                    self.et(&a.column(2).into_owned()),
                ]);
                Matrix3::from_rows(&[
                    self.et(&b.row(0).transpose()).transpose(),
                    self.et(&b.row(1).transpose()).transpose(),
                    self.et(&b.row(2).transpose()).transpose(),
                ])
            }
        }
    }
}

/// `E_J v` with `E_J = Rot(a, q)ᵀ` (coordinates in the rotated child frame), given
/// `(sin q, cos q)`: two components mix for a coordinate axis, Rodrigues otherwise.
#[inline(always)]
pub(crate) fn rot_t(
    kind: AxisKind,
    a: &Vector3<f64>,
    (s, c): (f64, f64),
    v: &Vector3<f64>,
) -> Vector3<f64> {
    match kind {
        AxisKind::X => Vector3::new(v.x, c * v.y + s * v.z, c * v.z - s * v.y),
        AxisKind::Y => Vector3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z),
        AxisKind::Z => Vector3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z),
        AxisKind::General => v * c + a * (a.dot(v) * (1.0 - c)) - a.cross(v) * s,
    }
}

/// `E_Jᵀ v = Rot(a, q) v` (the inverse of [`rot_t`]).
#[inline(always)]
pub(crate) fn rot(
    kind: AxisKind,
    a: &Vector3<f64>,
    (s, c): (f64, f64),
    v: &Vector3<f64>,
) -> Vector3<f64> {
    rot_t(kind, a, (-s, c), v)
}

/// `E_J M`, column by column.
#[inline(always)]
pub(crate) fn rot_t_mat(
    kind: AxisKind,
    a: &Vector3<f64>,
    sc: (f64, f64),
    m: &Matrix3<f64>,
) -> Matrix3<f64> {
    Matrix3::from_columns(&[
        rot_t(kind, a, sc, &m.column(0).into_owned()),
        rot_t(kind, a, sc, &m.column(1).into_owned()),
        rot_t(kind, a, sc, &m.column(2).into_owned()),
    ])
}

/// `E_J` itself.
#[inline(always)]
pub(crate) fn rot_t_matrix(kind: AxisKind, a: &Vector3<f64>, (s, c): (f64, f64)) -> Matrix3<f64> {
    match kind {
        AxisKind::X => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c),
        AxisKind::Y => Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c),
        AxisKind::Z => Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0),
        AxisKind::General => rot_t_mat(kind, a, (s, c), &Matrix3::identity()),
    }
}
