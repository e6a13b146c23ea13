//! Rotations about a coordinate axis with the axis a const generic (`I` = 0, 1, 2 for x, y, z),
//! so that a kernel dispatched once per joint runs straight-line code: two components mix,
//! four multiplications, and cross products with the axis are component swaps. The const-axis
//! counterparts of [`super::rotation::rot_t`] and [`super::rotation::rot`] for the RNEA kernel.

use super::{Force, Motion};
use nalgebra::Vector3;

/// The two other axes after `I`, in cyclic order: `(I + 1, I + 2) mod 3`.
#[inline(always)]
const fn others(i: usize) -> (usize, usize) {
    ((i + 1) % 3, (i + 2) % 3)
}

/// `E_J v` with `E_J = Rot(e_I, q)ᵀ` (into the rotated child frame), given `(sin q, cos q)`.
#[inline(always)]
pub(crate) fn rot_t_axis<const I: usize>(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (j, k) = others(I);
    let mut o = *v;
    o[j] = c * v[j] + s * v[k];
    o[k] = c * v[k] - s * v[j];
    o
}

/// `E_Jᵀ v = Rot(e_I, q) v` (back into the parent frame; the inverse of [`rot_t_axis`]).
#[inline(always)]
pub(crate) fn rot_axis<const I: usize>(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (j, k) = others(I);
    let mut o = *v;
    o[j] = c * v[j] - s * v[k];
    o[k] = c * v[k] + s * v[j];
    o
}

/// `X_J m` for a revolute joint about `e_I`: both parts rotated by [`rot_t_axis`].
#[inline(always)]
pub(crate) fn motion_rot_t_axis<const I: usize>(s: f64, c: f64, m: &Motion) -> Motion {
    Motion {
        ang: rot_t_axis::<I>(s, c, &m.ang),
        lin: rot_t_axis::<I>(s, c, &m.lin),
    }
}

/// `X_Jᵀ f` for a revolute joint about `e_I`: both parts rotated by [`rot_axis`].
#[inline(always)]
pub(crate) fn force_rot_axis<const I: usize>(s: f64, c: f64, f: &Force) -> Force {
    Force {
        ang: rot_axis::<I>(s, c, &f.ang),
        lin: rot_axis::<I>(s, c, &f.lin),
    }
}

/// `m += v ×ₘ (w e_I)` for a motion `v` and a rotation rate `w` about `e_I` (RBDA eq. 2.31
/// with a pure rotation about a coordinate axis: `x × e_I` has components `x_k` at `j` and
/// `−x_j` at `k`).
#[inline(always)]
pub(crate) fn add_cross_axis<const I: usize>(m: &mut Motion, v: &Motion, w: f64) {
    let (j, k) = others(I);
    m.ang[j] += w * v.ang[k];
    m.ang[k] -= w * v.ang[j];
    m.lin[j] += w * v.lin[k];
    m.lin[k] -= w * v.lin[j];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::rotation::{rot, rot_t, AxisKind};

    #[test]
    fn const_axis_kernels_match_the_general_ones() {
        let v = Vector3::new(0.3, -1.2, 2.5);
        let sc = 0.7f64.sin_cos();
        let kinds = [AxisKind::X, AxisKind::Y, AxisKind::Z];
        let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
        let t = [
            rot_t_axis::<0>(sc.0, sc.1, &v),
            rot_t_axis::<1>(sc.0, sc.1, &v),
            rot_t_axis::<2>(sc.0, sc.1, &v),
        ];
        let r = [
            rot_axis::<0>(sc.0, sc.1, &v),
            rot_axis::<1>(sc.0, sc.1, &v),
            rot_axis::<2>(sc.0, sc.1, &v),
        ];
        for i in 0..3 {
            assert_eq!(t[i], rot_t(kinds[i], &axes[i], sc, &v));
            assert_eq!(r[i], rot(kinds[i], &axes[i], sc, &v));
        }
        let m = Motion::new(v, Vector3::new(-0.4, 0.9, 0.1));
        for (i, a) in axes.iter().enumerate() {
            let mut acc = Motion::ZERO;
            match i {
                0 => add_cross_axis::<0>(&mut acc, &m, 1.5),
                1 => add_cross_axis::<1>(&mut acc, &m, 1.5),
                _ => add_cross_axis::<2>(&mut acc, &m, 1.5),
            }
            let expect = m.cross_motion(&Motion::new(a * 1.5, Vector3::zeros()));
            assert!((acc.ang - expect.ang).norm() < 1e-15);
            assert!((acc.lin - expect.lin).norm() < 1e-15);
        }
    }
}
