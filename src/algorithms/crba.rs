//! Composite-rigid-body mass matrix, RBDA table 6.2 (with multi-DOF joints, §6.2), evaluated
//! in world coordinates: composite inertias add without transforms and every entry
//! `M_ij = S_iᵀ I^c_j S_j` is a 6-term dot product (no force carried up the tree).

use super::kinematics::{sin_cos, update_segment_transforms};
use crate::error::Result;
use crate::model::{check_shape, Data, JointKind, Model};
use crate::spatial::packed::{ElemRot, ElemTransform, PackedInertia, SubspaceCol};
use crate::spatial::rotation::{rot_t_mat, Rot};
use crate::spatial::{inertia_to_parent, AxisKind, Inertia, Motion};
use nalgebra::{DMatrixView, DMatrixViewMut, Matrix3, Vector3};

/// Largest model (coordinates) the body-frame variant runs on; larger ones run in world
/// coordinates (see [`fill_mass_matrix`] and docs/performance.md).
const BODY_FRAME_MAX_NV: usize = 24;

/// Which variant runs: the body-frame one for models without custom joints up to
/// [`BODY_FRAME_MAX_NV`] coordinates, else world coordinates.
#[inline]
fn body_frame(model: &Model) -> bool {
    model.customs.is_empty() && model.nv() <= BODY_FRAME_MAX_NV
}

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
    let nv = model.nv();
    if body_frame(model) {
        body_frame_prepare(model, data, q)?;
        let Data {
            coord_xe,
            coord_col,
            coord_pic,
            mass_matrix,
            ..
        } = data;
        fill_body_frame(model, coord_xe, coord_col, coord_pic, mass_matrix, nv);
    } else {
        crba_prepare(model, data, q)?;
        fill_mass_matrix(model, &data.coord_os, &data.seg_ic, &mut data.mass_matrix, nv);
    }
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
    let local = body_frame(model);
    if local {
        body_frame_prepare(model, data, q)?;
    } else {
        crba_prepare(model, data, q)?;
    }
    let fill = |data: &mut Data, m: &mut [f64]| {
        if local {
            fill_body_frame(model, &data.coord_xe, &data.coord_col, &data.coord_pic, m, nv);
        } else {
            fill_mass_matrix(model, &data.coord_os, &data.seg_ic, m, nv);
        }
    };
    let (_, cs) = out.strides();
    if cs == nv || nv <= 1 {
        // SAFETY: row stride 1 (the view type's) and column stride nv: the view's nv·nv
        // entries are exactly the contiguous run from its first, borrowed mutably here.
        let m = unsafe { std::slice::from_raw_parts_mut(out.as_mut_ptr(), nv * nv) };
        fill(data, m);
        super::check_matrix_slice("crba", "M", nv, m, model, &[("q", q)])
    } else {
        // A view with gaps between its columns: fill the workspace's matrix and copy.
        let mut m = std::mem::take(&mut data.mass_matrix);
        fill(data, &mut m);
        out.copy_from(&DMatrixView::from_slice(&m, nv, nv));
        let checked = super::check_matrix_slice("crba", "M", nv, &m, model, &[("q", q)]);
        data.mass_matrix = m;
        checked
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

/// The checks, and per coordinate (a collapsed joint's massless links included) the transform
/// from the frame before it, its subspace column and its composite inertia, in its own frame
/// (RBDA table 6.2: `I^c_λ(i) += λX_iᵀ I^c_i λX_i`). A coordinate about a coordinate axis with
/// an unrotated origin (the URDF models here) has an elementary transform and a unit column.
fn body_frame_prepare(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    data.check(model)?;
    model.check_q("q", q)?;
    let nv = model.nv();
    let Data {
        coord_xe,
        coord_col,
        coord_pic,
        sincos,
        ..
    } = data;
    assert!(coord_xe.len() == nv && coord_col.len() == nv && coord_pic.len() == nv);
    for seg in &model.segs {
        let n = seg.n;
        for j in 0..n {
            let c = seg.coords[j];
            // X_c = X_J(q_c) X_T(c): X_T the tree transform for the first joint, the inner
            // rotation (no translation) for the later ones of a collapsed joint.
            let (e_t, r) = if j == 0 {
                let e = (!seg.tree_rot_identity).then_some(&seg.tree.rot);
                (e, seg.tree.trans)
            } else {
                (seg.inner_rot[j].as_ref(), Vector3::zeros())
            };
            let (kind, axis) = (seg.axis_kinds[j], &seg.axes[j]);
            let x = &mut coord_xe[c];
            if seg.kind == JointKind::Prismatic {
                // X_J = (1, a q): E = E_T, r = r_T + E_Tᵀ a q.
                let d = axis * q[c];
                match e_t {
                    Some(e) => {
                        x.kind = ElemRot::Dense;
                        x.rot = *e;
                        x.trans = r + e.tr_mul(&d);
                    }
                    None => {
                        x.kind = ElemRot::Identity;
                        x.trans = r + d;
                    }
                }
                coord_col[c] = SubspaceCol::new(kind, axis, true);
            } else {
                let sc = sin_cos(q[c]);
                sincos[c] = sc;
                x.kind = match (kind, e_t) {
                    (AxisKind::X, None) => ElemRot::X,
                    (AxisKind::Y, None) => ElemRot::Y,
                    (AxisKind::Z, None) => ElemRot::Z,
                    (_, e) => {
                        x.rot = rot_t_mat(kind, axis, sc, e.unwrap_or(&Matrix3::identity()));
                        ElemRot::Dense
                    }
                };
                (x.s, x.c) = sc;
                x.trans = r;
                coord_col[c] = SubspaceCol::new(kind, axis, false);
            }
            x.finish();
            coord_pic[c] = if j + 1 == n {
                PackedInertia::from_inertia(&seg.inertia)
            } else {
                PackedInertia::ZERO
            };
        }
    }
    for c in (0..nv).rev() {
        let p = model.coord_parent[c];
        if p != usize::MAX {
            let up = coord_xe[c].inertia_to_parent(&coord_pic[c]);
            coord_pic[p].add_assign(&up);
        }
    }
    Ok(())
}

/// Fills the column-major nv × nv `m` (every entry) from [`body_frame_prepare`]'s transforms,
/// columns and composite inertias: column c starts as `F = I^c_c S_c` and is carried to each
/// coordinate before it on the way to the base (`F ← Xᵀ F`), where `M_ac = S_aᵀ F` (RBDA table
/// 6.2). The upper triangle is written down each column as in [`fill_mass_matrix`], the
/// other-branch zeros from the build-time list, the lower triangle mirrored.
fn fill_body_frame(
    model: &Model,
    xs: &[ElemTransform],
    cols: &[SubspaceCol],
    ics: &[PackedInertia],
    m: &mut [f64],
    nv: usize,
) {
    assert!(
        m.len() == nv * nv
            && xs.len() == nv
            && cols.len() == nv
            && ics.len() == nv
            && model.coord_parent.len() == nv
    );
    // Small matrices (a few cache lines) take both triangles as they go; larger ones the upper
    // triangle down each column and the mirror in tiles afterwards.
    if nv <= 16 {
        walk_columns::<true>(model, xs, cols, ics, m, nv);
        for &i in &model.mass_zero {
            let i = i as usize;
            let (a, c) = (i % nv, i / nv);
            // SAFETY: every listed offset is a + c·nv with a < c < nv
            // (build::mass_zero_entries), so c + a·nv < nv·nv too.
            unsafe {
                *m.get_unchecked_mut(i) = 0.0;
                *m.get_unchecked_mut(c + a * nv) = 0.0;
            }
        }
    } else {
        walk_columns::<false>(model, xs, cols, ics, m, nv);
        for &i in &model.mass_zero {
            // SAFETY: every listed offset is a + c·nv with a < c < nv (build::mass_zero_entries).
            unsafe { *m.get_unchecked_mut(i as usize) = 0.0 };
        }
        mirror_upper(m, nv);
    }
}

/// The walk of [`fill_body_frame`], writing the lower triangle too with `BOTH`.
#[inline(always)]
fn walk_columns<const BOTH: bool>(
    model: &Model,
    xs: &[ElemTransform],
    cols: &[SubspaceCol],
    ics: &[PackedInertia],
    m: &mut [f64],
    nv: usize,
) {
    let parent = &model.coord_parent;
    for c in 0..nv {
        let col = c * nv;
        let mut f = cols[c].of6(&ics[c]);
        // SAFETY: c < nv, every coordinate before c is smaller than c (λ(i) < i), and m has
        // nv·nv entries, the per-coordinate slices nv (asserted by the caller).
        unsafe {
            *m.get_unchecked_mut(c + col) = cols[c].dot6(&f);
            let mut a = c;
            loop {
                let p = *parent.get_unchecked(a);
                if p == usize::MAX {
                    break;
                }
                f = xs.get_unchecked(a).inv_apply_force6(&f);
                let v = cols.get_unchecked(p).dot6(&f);
                *m.get_unchecked_mut(p + col) = v;
                if BOTH {
                    *m.get_unchecked_mut(c + p * nv) = v;
                }
                a = p;
            }
        }
    }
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
