//! Composite-rigid-body mass matrix, RBDA table 6.2 (with multi-DOF joints, §6.2), evaluated
//! in world coordinates: composite inertias add without transforms and every entry
//! `M_ij = S_iᵀ I^c_j S_j` is a 6-term dot product (no force carried up the tree).

use super::kinematics::update_segment_transforms;
use crate::error::Result;
use crate::model::{check_shape, Data, JointKind, Model};
use crate::spatial::rotation::Rot;
use crate::spatial::{inertia_to_parent, Inertia, Motion};
use nalgebra::{DMatrixView, DMatrixViewMut, Matrix3, Vector3};

/// The joint-space mass matrix `M(q)` (nv × nv, symmetric, both triangles filled), borrowed
/// from the workspace (also [`Data::mass_matrix`]). Every entry is written on every call
/// (entries of coordinates on different branches are zero). [`crba_into`] writes into a
/// matrix of the caller's instead.
///
/// # Errors
/// [`Error::DataMismatch`](crate::error::Error::DataMismatch) for a workspace of another model; [`Error::Dimension`](crate::error::Error::Dimension) or
/// [`Error::NonFiniteInput`](crate::error::Error::NonFiniteInput) for a `q` of the wrong length or with a non-finite entry;
/// [`Error::Overflow`](crate::error::Error::Overflow) when an entry of `M` overflows (a
/// prismatic coordinate of 1e200), naming the largest input.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<DMatrixView<'a, f64>> {
    crba_prepare(model, data, q)?;
    fill_mass_matrix(
        model,
        &data.coord_os,
        &data.seg_ic,
        &mut data.mass_matrix,
        model.nv(),
    );
    let nv = model.nv();
    super::check_matrix_slice("crba", "M", nv, &data.mass_matrix, model, &[("q", q)])?;
    Ok(data.mass_matrix())
}

/// [`crba`] writing `M(q)` into `out` (nv × nv, any column stride: e.g. a block of a larger
/// matrix), every entry. Allocates nothing.
///
/// # Errors
/// As [`crba`], plus [`Error::Shape`](crate::error::Error::Shape) naming `out` when it is not nv × nv.
pub fn crba_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    mut out: DMatrixViewMut<'_, f64>,
) -> Result<()> {
    let nv = model.nv();
    data.check(model)?;
    check_shape("out", out.shape(), (nv, nv))?;
    crba_prepare(model, data, q)?;
    let (_, cs) = out.strides();
    if cs == nv || nv <= 1 {
        // SAFETY: row stride 1 (the view type's) and column stride nv: the view's nv·nv
        // entries are exactly the contiguous run from its first, borrowed mutably here.
        let m = unsafe { std::slice::from_raw_parts_mut(out.as_mut_ptr(), nv * nv) };
        fill_mass_matrix(model, &data.coord_os, &data.seg_ic, m, nv);
        super::check_matrix_slice("crba", "M", nv, m, model, &[("q", q)])
    } else {
        // A view with gaps between its columns: fill the workspace's matrix and copy.
        let m = &mut data.mass_matrix;
        fill_mass_matrix(model, &data.coord_os, &data.seg_ic, m, nv);
        out.copy_from(&DMatrixView::from_slice(m, nv, nv));
        super::check_matrix_slice("crba", "M", nv, m, model, &[("q", q)])
    }
}

/// The checks, segment transforms, world placements, world subspace columns and composite
/// inertias of CRBA.
fn crba_prepare(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    data.check(model)?;
    model.check_q("q", q)?;
    update_segment_transforms(model, data, q);
    let ns = model.segs.len();
    let Data {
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
        seg_ic[k] = inertia_to_parent(&Rot::dense(&et), &opos, &seg.inertia);
        seg_orot[k] = orot;
        seg_opos[k] = opos;
    }
    for k in (0..ns).rev() {
        if let Some(p) = model.segs[k].parent {
            let ic = seg_ic[k];
            seg_ic[p] += ic;
        }
    }
    Ok(())
}

/// Fills the column-major nv × nv `m` (every entry) from the composite inertias of
/// [`crba_prepare`].
fn fill_mass_matrix(
    model: &Model,
    coord_os: &[Motion],
    seg_ic: &[Inertia],
    m: &mut [f64],
    nv: usize,
) {
    assert!(m.len() == nv * nv && coord_os.len() == nv && model.coord_anc_start.len() == nv + 1);
    // Column c: F = I^c S_c with the composite inertia of c's segment; then M_ac = S_aᵀ F for
    // c and every coordinate a before it on the way to the base (its own segment's earlier
    // joints included; the later ones take their turn as c). Ancestors have smaller indices
    // (λ(i) < i), so these writes fill the upper triangle down column c, contiguously; the
    // other entries above the diagonal (coordinates on other branches, M_ac = 0) are zeroed
    // from a list made at build time (one flat loop: none for a chain), so every entry is
    // written on every call. The lower triangle is mirrored afterwards in cache-sized tiles
    // (a strided write per entry costs more than the entry's arithmetic once M outgrows the
    // L1 cache).
    for c in 0..nv {
        let os = &coord_os[c];
        let f = seg_ic[model.seg_of[c]].mul_motion(os);
        let col = c * nv;
        let anc = &model.coord_anc[model.coord_anc_start[c]..model.coord_anc_start[c + 1]];
        // SAFETY: c < nv and the ancestors are coordinates < c (λ(i) < i), coord_os has nv
        // entries and m nv·nv (asserted above).
        unsafe {
            *m.get_unchecked_mut(c + col) = os.dot(&f);
            for &a in anc {
                let a = a as usize;
                *m.get_unchecked_mut(a + col) = coord_os.get_unchecked(a).dot(&f);
            }
        }
    }
    // The upper-triangle entries of coordinates on different branches (M_ac = 0), listed at
    // build time: written here so that every entry is written on every call.
    for &i in &model.mass_zero {
        // SAFETY: every listed offset is a + c·nv with a < c < nv (build::mass_zero_entries).
        unsafe { *m.get_unchecked_mut(i as usize) = 0.0 };
    }
    mirror_upper(m, nv);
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
                // SAFETY: i, j < nv and m has nv·nv entries (asserted by the caller).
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
                    // SAFETY: i, j < nv and m has nv·nv entries (asserted by the caller).
                    unsafe { *m.get_unchecked_mut(i + j * nv) = *m.get_unchecked(j + i * nv) };
                }
            }
        }
    }
}
