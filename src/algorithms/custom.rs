//! The custom-joint kernels of the dynamics passes (see [`crate::model::CustomJoint`]): a
//! segment of up to six coordinates with a configuration-dependent motion subspace `S(q)` and
//! velocity-product term `c_J = Ṡq̇` (RBDA §4.4, eqs. 4.18–4.20). The revolute and prismatic
//! kernels do not pass through here.

use super::kinematics::{rot_of, x_inv_apply_force};
use crate::error::{Error, Result};
use crate::model::{Data, Model};
use crate::spatial::inv_transform_inertia_add;
use crate::spatial::{Force, Motion};
use nalgebra::{Matrix3, Matrix6, Vector6};

/// Segment `k`'s transform and subspace for custom joint `c` at `q`.
#[inline]
pub(crate) fn custom_segment_transform(
    model: &Model,
    data: &mut Data,
    k: usize,
    c: usize,
    q: &[f64],
) {
    let seg = &model.segs[k];
    let mc = &model.customs[c];
    let n = seg.n;
    let first = seg.coords[0];
    let kin = &mut data.custom[c];
    mc.joint.kinematics(&q[first..first + n], kin);
    data.seg_x[k] = kin.x_j.compose(&seg.tree);
}

/// `(v_J, c_J)` of custom segment `k` for rates `qd`.
#[inline]
pub(crate) fn custom_velocity(
    model: &Model,
    data: &Data,
    k: usize,
    c: usize,
    qd: &[f64],
) -> (Motion, Motion) {
    let seg = &model.segs[k];
    let first = seg.coords[0];
    model.customs[c]
        .joint
        .velocity(&data.custom[c], &qd[first..first + seg.n])
}

/// `S q̈` of custom segment `k`.
#[inline]
pub(crate) fn custom_subspace_motion(
    model: &Model,
    data: &Data,
    k: usize,
    c: usize,
    qdd: &[f64],
) -> Motion {
    let seg = &model.segs[k];
    let s = &data.custom[c].s;
    let mut m = Motion::ZERO;
    for j in 0..seg.n {
        m += s[j] * qdd[seg.coords[0] + j];
    }
    m
}

/// `τ = Sᵀ f` of custom segment `k`.
#[inline]
pub(crate) fn custom_tau(
    model: &Model,
    data: &Data,
    k: usize,
    c: usize,
    f: &Force,
    tau: &mut [f64],
) {
    let seg = &model.segs[k];
    for j in 0..seg.n {
        tau[seg.coords[0] + j] = data.custom[c].s[j].dot(f);
    }
}

/// ABA's backward step for custom segment `k` (RBDA eqs. 7.23–7.26 with an n × n block):
/// `U = I^A S`, `D = Sᵀ U` (pivots checked last coordinate first, as [`invert_pivots6`]),
/// `u = τ − Sᵀ p^A`, then `I^a`, `p^a` carried to the parent.
pub(crate) fn custom_aba_backward(
    model: &Model,
    data: &mut Data,
    k: usize,
    c: usize,
    tau: &[f64],
    tol: f64,
) -> Result<()> {
    let seg = &model.segs[k];
    let n = seg.n;
    let first = seg.coords[0];
    // Only the first n columns are formed and read (no 6 × 6 padding copied around).
    let w = &mut data.custom_aba[c];
    let kin = &data.custom[c];
    let ia = &data.seg_ia[k];
    let pv = data.seg_f[k].to_vector();
    let mut s = [Vector6::zeros(); 6];
    for j in 0..n {
        s[j] = kin.s[j].to_vector();
        w.u[j] = ia * s[j];
        // Sᵀ p: S is a motion, p a force: the plain dot of the 6-vectors (ang·n + lin·f).
        w.bias[j] = tau[first + j] - s[j].dot(&pv);
    }
    let mut d = Matrix6::zeros();
    for i in 0..n {
        for j in i..n {
            d[(i, j)] = s[i].dot(&w.u[j]);
            d[(j, i)] = d[(i, j)];
        }
    }
    w.dinv = invert_pivots6(model, first, n, &d, tol)?;
    if let Some(p) = seg.parent {
        let mut ia_a = *ia;
        let mut pa_a = pv;
        for j in 0..n {
            let mut ud = Vector6::zeros();
            for l in 0..n {
                ud += w.u[l] * w.dinv[(l, j)];
            }
            ia_a.ger(-1.0, &ud, &w.u[j], 1.0);
            pa_a += ud * w.bias[j];
        }
        pa_a.gemv(1.0, &ia_a, &data.seg_c[k].to_vector(), 1.0);
        let pa_a = Force::from_vector(&pa_a);
        let e = rot_of(seg, &data.sincos, &data.seg_x[k]);
        let r = data.seg_x[k].trans;
        let (lo, _) = data.seg_ia.split_at_mut(k);
        inv_transform_inertia_add(&e, &r, &ia_a, &mut lo[p]);
        let fp = x_inv_apply_force(&e, &r, &pa_a);
        data.seg_f[p] += fp;
    }
    Ok(())
}

/// ABA's forward step for custom segment `k`, given `a' = X a_λ + c`: `q̈ = D⁻¹(u − Uᵀa')`,
/// written to `out`; returns `a' + S q̈`.
pub(crate) fn custom_aba_forward(
    model: &Model,
    data: &Data,
    k: usize,
    c: usize,
    ap: &Motion,
    out: &mut [f64],
) -> Motion {
    let seg = &model.segs[k];
    let n = seg.n;
    let first = seg.coords[0];
    let apv = ap.to_vector();
    let w = &data.custom_aba[c];
    let mut r = Vector6::zeros();
    for j in 0..n {
        r[j] = w.bias[j] - w.u[j].dot(&apv);
    }
    let mut a = *ap;
    for i in 0..n {
        let mut qdd = 0.0;
        for j in 0..n {
            qdd += w.dinv[(i, j)] * r[j];
        }
        out[first + i] = qdd;
        a += data.custom[c].s[i] * qdd;
    }
    a
}

/// As `aba::invert_pivots` for an n × n block, n ≤ 6: checks the pivots eliminated from the
/// last coordinate to the first and returns the inverse (upper-left n × n block).
fn invert_pivots6(
    model: &Model,
    first: usize,
    n: usize,
    d: &Matrix6<f64>,
    tol: f64,
) -> Result<Matrix6<f64>> {
    let mut w = *d;
    for p in (0..n).rev() {
        let piv = w[(p, p)];
        if piv.is_nan() || piv <= tol {
            return Err(Error::SingularInertia {
                joint: model.joints[first + p].name.clone(),
                body: model.body_names[first + p].clone(),
                pivot: piv,
                tolerance: tol,
            });
        }
        for i in 0..p {
            let f = w[(i, p)] / piv;
            for j in 0..p {
                w[(i, j)] -= f * w[(p, j)];
            }
        }
    }
    // Positive pivots make the block positive definite. One to three coordinates (all but a
    // free joint) invert in closed form or as a 3 × 3; more by the Cholesky factor, padded
    // with the identity to a fixed 6 × 6 (no allocation), padding zeroed after.
    if n <= 3 {
        let mut inv = Matrix6::zeros();
        if n == 1 {
            inv[(0, 0)] = 1.0 / d[(0, 0)];
            return Ok(inv);
        }
        let m3: Matrix3<f64> = Matrix3::from_fn(|i, j| {
            if i < n && j < n {
                d[(i, j)]
            } else if i == j {
                1.0
            } else {
                0.0
            }
        });
        let i3 = m3.try_inverse().unwrap_or_else(Matrix3::zeros);
        for i in 0..n {
            for j in 0..n {
                inv[(i, j)] = i3[(i, j)];
            }
        }
        return Ok(inv);
    }
    let mut m = Matrix6::identity();
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = d[(i, j)];
        }
    }
    let mut inv = m
        .cholesky()
        .map(|ch| ch.inverse())
        .unwrap_or_else(Matrix6::zeros);
    for i in n..6 {
        inv[(i, i)] = 0.0;
    }
    Ok(inv)
}
