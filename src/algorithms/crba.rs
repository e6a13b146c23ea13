//! Composite-rigid-body mass matrix, RBDA table 6.2 (with multi-DOF joints, §6.2), evaluated
//! in world coordinates: composite inertias add without transforms and every entry
//! `M_ij = S_iᵀ I^c_j S_j` is a 6-term dot product (no force carried up the tree).

use super::kinematics::{update_segment_transforms, x_inertia_to_parent, Rot};
use crate::error::{Error, Result};
use crate::model::{Data, JointKind, Model};
use crate::spatial::Motion;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The joint-space mass matrix `M(q)` (nv × nv, symmetric, both triangles filled), left in
/// [`Data::mass_matrix`].
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    update_segment_transforms(model, data, q);
    let ns = model.segs.len();
    let nv = model.nv();
    let Data {
        mass_matrix,
        seg_x,
        seg_s,
        seg_ic,
        seg_orot,
        seg_opos,
        coord_os,
        custom,
        ..
    } = data;
    // World placement, world subspace columns and world inertia of every segment.
    for k in 0..ns {
        let seg = &model.segs[k];
        let x = &seg_x[k];
        let (orot, opos) = match seg.parent {
            Some(p) => (
                seg_orot[p] * x.rot.transpose(),
                seg_opos[p] + seg_orot[p] * x.trans,
            ),
            None => (x.rot.transpose(), x.trans),
        };
        if let Some(c) = seg.custom {
            // A general column (ω; v) at the segment origin p, seen at the world origin.
            for j in 0..seg.n {
                let s = &custom[c].s[j];
                let w = orot * s.ang;
                coord_os[seg.coords[j]] = Motion::new(w, orot * s.lin + opos.cross(&w));
            }
        } else {
            for j in 0..seg.n {
                let w = orot * seg_s[k][j];
                coord_os[seg.coords[j]] = match seg.kind {
                    // An axis through the segment origin p, seen at the world origin: (ω; p × ω).
                    JointKind::Prismatic => Motion::new(Vector3::zeros(), w),
                    _ => Motion::new(w, opos.cross(&w)),
                };
            }
        }
        let et: Matrix3<f64> = orot.transpose();
        seg_ic[k] = x_inertia_to_parent(&Rot::dense(&et), &opos, &seg.inertia);
        seg_orot[k] = orot;
        seg_opos[k] = opos;
    }
    for k in (0..ns).rev() {
        if let Some(p) = model.segs[k].parent {
            let ic = seg_ic[k];
            seg_ic[p] += ic;
        }
    }
    let m = mass_matrix.as_mut_slice();
    if m.len() != nv * nv || coord_os.len() != nv {
        // A workspace made for another model: refuse rather than write out of bounds.
        return Err(Error::Dimension {
            what: "data.mass_matrix (workspace of another model?)",
            expected: nv * nv,
            got: m.len(),
        });
    }
    // Column c: F = I^c S_c with the composite inertia of c's segment; then M_ac = S_aᵀ F for
    // c and every coordinate a before it on the way to the base (its own segment's earlier
    // joints included; the later ones take their turn as c). Ancestors have smaller indices
    // (λ(i) < i), so these writes fill the upper triangle down column c, contiguously; the
    // lower triangle is mirrored afterwards in cache-sized tiles (a strided write per entry
    // costs more than the entry's arithmetic once M outgrows the L1 cache).
    for c in 0..nv {
        let os = &coord_os[c];
        let f = seg_ic[model.seg_of[c]].mul_motion(os);
        let col = c * nv;
        let anc = &model.coord_anc[model.coord_anc_start[c]..model.coord_anc_start[c + 1]];
        // SAFETY: c < nv and the ancestors are coordinates < c (λ(i) < i), coord_os has nv
        // entries and m nv·nv (checked above).
        unsafe {
            *m.get_unchecked_mut(c + col) = os.dot(&f);
            for &a in anc {
                let a = a as usize;
                *m.get_unchecked_mut(a + col) = coord_os.get_unchecked(a).dot(&f);
            }
        }
    }
    // Entries for two coordinates on different branches are never written: they keep the
    // zeros of `Data::new` (as before this rewrite).
    mirror_upper(m, nv);
    Ok(&data.mass_matrix)
}

/// Copies the strict upper triangle of a column-major nv × nv matrix onto the lower one, in
/// 8 × 8 tiles so that both the reads and the writes stay within a few cache lines.
fn mirror_upper(m: &mut [f64], nv: usize) {
    debug_assert_eq!(m.len(), nv * nv);
    const T: usize = 8;
    if nv <= 2 * T {
        // Small: the whole matrix sits in a few cache lines anyway.
        for j in 0..nv {
            for i in j + 1..nv {
                // SAFETY: i, j < nv and m has nv·nv entries (checked by the caller).
                unsafe { *m.get_unchecked_mut(i + j * nv) = *m.get_unchecked(j + i * nv) };
            }
        }
        return;
    }
    for jb in (0..nv).step_by(T) {
        for ib in (jb..nv).step_by(T) {
            // Tile rows ib.., columns jb..: lower-triangle entries (i > j) take M[j, i].
            for j in jb..(jb + T).min(nv) {
                for i in ib.max(j + 1)..(ib + T).min(nv) {
                    // SAFETY: i, j < nv and m has nv·nv entries (checked by the caller).
                    unsafe { *m.get_unchecked_mut(i + j * nv) = *m.get_unchecked(j + i * nv) };
                }
            }
        }
    }
}
