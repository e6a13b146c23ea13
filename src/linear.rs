//! Explicit linear coordinates `q = G·z + q0` (Featherstone, RBDA §8.1–8.3).
//!
//! A [`LinearCoordinates`] is a [`Model`] plus a constant `nq × nz` matrix `G` and offset `q0`:
//! the joints move only as `q = G·z + q0`, so `v = G·ż` and `a = G·z̈` (`G` is constant, so
//! there is no `Ġ·ż` term). The reduced equations of motion are (RBDA eqs. 8.8–8.10)
//!
//! ```text
//! τ_z = Gᵀ·τ(q, G·ż, G·z̈)          reduced inverse dynamics (RNEA, then project)
//! M_z = Gᵀ·M(q)·G                   reduced mass matrix (CRBA, then project)
//! b_z = Gᵀ·(C(q, v)·v + g(q))       reduced bias
//! z̈  = M_z⁻¹·(τ_z − b_z)            forward dynamics (Cholesky of M_z)
//! ```
//!
//! `Gᵀ` maps joint torques to the generalised forces of `z` (virtual work: `δW = τᵀδq =
//! (Gᵀτ)ᵀδz`). Three ways to get one: [`LinearCoordinates::new`] (any `G`),
//! [`LinearCoordinates::locking`] (`G` selects the free joints, the locked ones sit in `q0`) and
//! [`LinearCoordinates::from_urdf_str`] (URDF `<mimic>` joints become rows of `G`).
//! Every evaluation works in a [`LinearData`] workspace and allocates nothing.

use crate::algorithms::{
    crba, forward_kinematics, frame_point_jacobian, gravity_torques_into, kinetic_energy,
    nonlinear_effects_into, potential_energy, rnea_into, ExternalForce,
};
use crate::error::{Error, NameKind, Result};
use crate::model::{check_out, check_shape, check_vector, Data, FrameId, Model};
use nalgebra::{
    DMatrix, DMatrixView, DMatrixViewMut, DVector, Dyn, Matrix3xX, MatrixView, MatrixViewMut, U1,
    U3,
};

/// Default relative size, against the largest diagonal entry of `GᵀMG`, below which a
/// Cholesky pivot counts as singular (the same bound the articulated-body algorithm uses);
/// settable per workspace with [`LinearData::set_pivot_tolerance`].
pub const SINGULAR_REDUCED_TOLERANCE: f64 = 1e-11;

/// A model whose joints move as `q = G·z + q0` with constant `G` and `q0`.
#[derive(Clone, Debug)]
pub struct LinearCoordinates {
    model: Model,
    g: DMatrix<f64>,
    q0: DVector<f64>,
    names: Vec<String>,
    /// The non-zero entries of `G` as (row, column, value): most rows hold one or two, so the
    /// projections cost O(nnz) instead of O(nq·nz).
    entries: Vec<(usize, usize, f64)>,
}

/// Workspace for one [`LinearCoordinates`]: the engine's [`Data`] plus the joint-space vectors
/// and the reduced results, allocated once so that evaluations allocate nothing.
#[derive(Clone, Debug)]
pub struct LinearData {
    /// Fingerprint of the coordinates that made it: the model's layout and `G`'s shape.
    layout: u64,
    /// Their description, for the error message of a mismatch.
    made_for: String,
    /// Relative pivot tolerance of the Cholesky factorisation.
    pivot_tolerance: f64,
    data: Data,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    /// `M·G` (nq × nz).
    mg: DMatrix<f64>,
    tau_z: DVector<f64>,
    mass_z: DMatrix<f64>,
    bias_z: DVector<f64>,
    ddz: DVector<f64>,
    chol: DMatrix<f64>,
    jac_z: Matrix3xX<f64>,
}

impl LinearData {
    /// The engine workspace: after [`LinearCoordinates::forward_kinematics`] (or any evaluation
    /// that runs it) its frame placements are those of `q = G·z + q0`.
    pub fn data(&self) -> &Data {
        &self.data
    }
    /// Joint positions `q = G·z + q0` of the last evaluation.
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    /// Joint velocities `v = G·ż` of the last evaluation.
    pub fn v(&self) -> &[f64] {
        &self.v
    }
    /// Joint torques of the last inverse-dynamics evaluation (before projection).
    pub fn joint_torques(&self) -> &[f64] {
        &self.tau
    }
    /// Reduced generalised forces `τ_z` of the last inverse dynamics.
    pub fn tau_z(&self) -> &[f64] {
        self.tau_z.as_slice()
    }
    /// Reduced mass matrix `GᵀMG` of the last evaluation that formed it.
    pub fn mass_z(&self) -> DMatrixView<'_, f64> {
        self.mass_z.as_view()
    }
    /// Reduced bias `Gᵀ·(C·v + g)` (minus projected external forces) of the last evaluation.
    pub fn bias_z(&self) -> &[f64] {
        self.bias_z.as_slice()
    }
    /// Reduced accelerations `z̈` of the last forward dynamics.
    pub fn ddz(&self) -> &[f64] {
        self.ddz.as_slice()
    }
    /// The Cholesky factor `L` (lower triangle; `GᵀMG = L·Lᵀ`) of the last forward dynamics.
    pub fn cholesky_factor(&self) -> DMatrixView<'_, f64> {
        self.chol.as_view()
    }
    /// The 3 × nz point Jacobian of the last [`LinearCoordinates::point_jacobian`].
    pub fn point_jacobian(&self) -> MatrixView<'_, f64, U3, Dyn> {
        self.jac_z.as_view()
    }
    /// The relative pivot tolerance of [`LinearCoordinates::forward_dynamics`] on this
    /// workspace ([`SINGULAR_REDUCED_TOLERANCE`] unless set).
    pub fn pivot_tolerance(&self) -> f64 {
        self.pivot_tolerance
    }
    /// Sets the relative pivot tolerance of the Cholesky factorisation of `GᵀMG`: a pivot
    /// counts as singular when it is not above `tolerance` times the largest diagonal entry.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a negative or non-finite tolerance or one of 1 or more.
    pub fn set_pivot_tolerance(&mut self, tolerance: f64) -> Result<()> {
        if !(0.0..1.0).contains(&tolerance) {
            return Err(Error::Invalid {
                what: format!("pivot tolerance {tolerance:e}"),
                reason: "it must be finite, at least 0 and below 1 (relative to the largest \
                         diagonal entry of GᵀMG)"
                    .into(),
            });
        }
        self.pivot_tolerance = tolerance;
        Ok(())
    }
}

impl LinearCoordinates {
    /// Linear coordinates from an explicit `G` (nq × nz), offset `q0` (length nq) and one name
    /// per coordinate. Every entry must be finite, names unique, and `nz ≥ 1`.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a `G`, `q0` or name list of the wrong size, [`Error::NoDof`]
    /// for `nz = 0`, [`Error::NonFiniteInput`] for a non-finite entry, [`Error::OutOfBounds`]
    /// for one larger in magnitude than [`crate::model::MAX_MAGNITUDE`],
    /// [`Error::DuplicateName`] for a repeated name.
    pub fn new(
        model: Model,
        g: DMatrix<f64>,
        q0: DVector<f64>,
        names: Vec<String>,
    ) -> Result<Self> {
        let nq = model.nq();
        if g.nrows() != nq {
            return Err(Error::Dimension {
                what: "G rows (one per joint coordinate)",
                expected: nq,
                got: g.nrows(),
            });
        }
        if q0.len() != nq {
            return Err(Error::Dimension {
                what: "q0",
                expected: nq,
                got: q0.len(),
            });
        }
        if g.ncols() == 0 {
            return Err(Error::NoDof);
        }
        if names.len() != g.ncols() {
            return Err(Error::Dimension {
                what: "coordinate names (one per column of G)",
                expected: g.ncols(),
                got: names.len(),
            });
        }
        // Row-major index so the error names the entry as a reader of G would.
        for r in 0..g.nrows() {
            for c in 0..g.ncols() {
                let value = g[(r, c)];
                if !value.is_finite() {
                    return Err(Error::NonFiniteInput {
                        what: "G (row-major index)",
                        index: r * g.ncols() + c,
                        value,
                    });
                }
                crate::model::check_bound(|| format!("G[({r}, {c})]"), value)?;
            }
        }
        check_vector("q0", q0.as_slice(), nq)?;
        for (i, &x) in q0.iter().enumerate() {
            crate::model::check_bound(|| format!("q0[{i}]"), x)?;
        }
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(Error::DuplicateName {
                    kind: NameKind::Coordinate,
                    name: n.clone(),
                });
            }
        }
        let mut entries = Vec::new();
        for r in 0..g.nrows() {
            for c in 0..g.ncols() {
                if g[(r, c)] != 0.0 {
                    entries.push((r, c, g[(r, c)]));
                }
            }
        }
        Ok(LinearCoordinates {
            model,
            g,
            q0,
            names,
            entries,
        })
    }

    /// Locks the listed joints at the given values and keeps the others free: `G` is the
    /// selection of the free joints' columns of the identity, `q0` holds the lock values. The
    /// coordinates are the free joints, named and ordered as in the model.
    ///
    /// This is the explicit-constraint form of [`Model::lock_joints`]: both give the same
    /// dynamics (ABA on the reduced tree is the O(n) path, this one works for any `G`).
    ///
    /// # Errors
    /// [`Error::UnknownName`] for an unknown joint, [`Error::NotMoving`] for one listed twice,
    /// [`Error::NonFiniteInput`] for a non-finite value; locking every joint is
    /// [`Error::NoDof`].
    pub fn locking(model: &Model, locks: &[(&str, f64)]) -> Result<Self> {
        let nq = model.nq();
        let mut q0 = DVector::zeros(nq);
        let mut locked = vec![false; nq];
        for &(name, value) in locks {
            if !value.is_finite() {
                return Err(Error::NonFiniteInput {
                    what: "lock value",
                    index: 0,
                    value,
                });
            }
            let i = model.joint_index(name)?;
            if locked[i] {
                return Err(Error::NotMoving {
                    joint: name.to_string(),
                });
            }
            locked[i] = true;
            q0[i] = value;
        }
        let free: Vec<usize> = (0..nq).filter(|&i| !locked[i]).collect();
        let mut g = DMatrix::zeros(nq, free.len());
        for (c, &i) in free.iter().enumerate() {
            g[(i, c)] = 1.0;
        }
        let names = free.iter().map(|&i| model.joint_names[i].clone()).collect();
        LinearCoordinates::new(model.clone(), g, q0, names)
    }

    /// The coordinates of a model whose `<mimic>` joints follow other joints (the URDF
    /// loaders, `LinearCoordinates::from_urdf_str`, in `io/urdf.rs`): see there. On failure,
    /// the mimic joint at fault (empty when none is) and the engine's error.
    pub(crate) fn with_mimics(
        model: Model,
        mimics: &[crate::io::urdf::MimicDesc],
    ) -> std::result::Result<Self, (String, Error)> {
        let nq = model.nq();
        // Per joint: Some((mimicked joint index, multiplier, offset)).
        let mut follows: Vec<Option<(usize, f64, f64)>> = vec![None; nq];
        for m in mimics {
            let j = model
                .joint_names
                .iter()
                .position(|n| *n == m.joint)
                .ok_or_else(|| {
                    let e = Error::Invalid {
                        what: format!("mimic joint '{}'", m.joint),
                        reason: "it is not a moving joint (a fixed joint cannot mimic)".into(),
                    };
                    (m.joint.clone(), e)
                })?;
            let i = model
                .joint_names
                .iter()
                .position(|n| *n == m.mimicked)
                .ok_or_else(|| {
                    let e = Error::Invalid {
                        what: format!("mimic joint '{}'", m.joint),
                        reason: format!(
                            "the joint it mimics, '{}', is not a moving joint of the model",
                            m.mimicked
                        ),
                    };
                    (m.joint.clone(), e)
                })?;
            if i == j {
                let e = Error::Invalid {
                    what: format!("mimic joint '{}'", m.joint),
                    reason: "it mimics itself".into(),
                };
                return Err((m.joint.clone(), e));
            }
            follows[j] = Some((i, m.multiplier, m.offset));
        }
        // Resolve chains: q_j = m1·(m2·q_k + o2) + o1 = (m1·m2)·q_k + (m1·o2 + o1).
        let mut resolved: Vec<Option<(usize, f64, f64)>> = vec![None; nq];
        for j in 0..nq {
            let Some((mut i, mut mult, mut off)) = follows[j] else {
                continue;
            };
            let mut steps = 0;
            while let Some((k, m2, o2)) = follows[i] {
                steps += 1;
                if steps > nq {
                    let e = Error::Invalid {
                        what: format!("mimic joint '{}'", model.joint_names[j]),
                        reason: "its chain of mimicked joints is a cycle".into(),
                    };
                    return Err((model.joint_names[j].clone(), e));
                }
                off += mult * o2;
                mult *= m2;
                i = k;
            }
            resolved[j] = Some((i, mult, off));
        }
        let free: Vec<usize> = (0..nq).filter(|&i| resolved[i].is_none()).collect();
        let mut column = vec![usize::MAX; nq];
        for (c, &i) in free.iter().enumerate() {
            column[i] = c;
        }
        let mut g = DMatrix::zeros(nq, free.len());
        let mut q0 = DVector::zeros(nq);
        for j in 0..nq {
            match resolved[j] {
                None => g[(j, column[j])] = 1.0,
                Some((i, mult, off)) => {
                    g[(j, column[i])] = mult;
                    q0[j] = off;
                }
            }
        }
        let names = free.iter().map(|&i| model.joint_names[i].clone()).collect();
        LinearCoordinates::new(model, g, q0, names).map_err(|e| (String::new(), e))
    }

    /// The underlying joint-space model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// `G` (nq × nz).
    pub fn g(&self) -> &DMatrix<f64> {
        &self.g
    }
    /// `q0` (length nq).
    pub fn q0(&self) -> &DVector<f64> {
        &self.q0
    }
    /// Number of coordinates `z`.
    pub fn nz(&self) -> usize {
        self.g.ncols()
    }
    /// The coordinate names, in `z` order.
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// Index of a named coordinate.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for a name that is not a coordinate.
    pub fn coordinate_index(&self, name: &str) -> Result<usize> {
        self.names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| Error::UnknownName {
                kind: NameKind::Coordinate,
                name: name.to_string(),
            })
    }
    /// A fresh workspace sized for these coordinates.
    pub fn data(&self) -> LinearData {
        let (nq, nz) = (self.model.nq(), self.nz());
        LinearData {
            layout: self.layout(),
            made_for: self.layout_summary(),
            pivot_tolerance: SINGULAR_REDUCED_TOLERANCE,
            data: self.model.data(),
            q: vec![0.0; nq],
            v: vec![0.0; nq],
            a: vec![0.0; nq],
            tau: vec![0.0; nq],
            mg: DMatrix::zeros(nq, nz),
            tau_z: DVector::zeros(nz),
            mass_z: DMatrix::zeros(nz, nz),
            bias_z: DVector::zeros(nz),
            ddz: DVector::zeros(nz),
            chol: DMatrix::zeros(nz, nz),
            jac_z: Matrix3xX::zeros(nz),
        }
    }

    /// The workspace fingerprint: the model's layout mixed with `G`'s shape.
    fn layout(&self) -> u64 {
        let mut h = self.model.layout_fingerprint();
        for x in [self.model.nq() as u64, self.nz() as u64] {
            h = (h ^ x).wrapping_mul(0x0000_0100_0000_01b3);
        }
        h
    }

    fn layout_summary(&self) -> String {
        format!(
            "linear coordinates of {} coordinates on model '{}' ({} joint coordinates, layout {:016x})",
            self.nz(),
            self.model.name(),
            self.model.nq(),
            self.layout()
        )
    }

    /// Checks that `ld` was made for coordinates of this shape (O(1)).
    ///
    /// # Errors
    /// [`Error::DataMismatch`] when it was made by other coordinates (another model's tree or
    /// another number of coordinates).
    #[inline]
    pub fn check(&self, ld: &LinearData) -> Result<()> {
        if ld.layout == self.layout() {
            Ok(())
        } else {
            Err(self.mismatch(ld))
        }
    }

    #[cold]
    #[inline(never)]
    fn mismatch(&self, ld: &LinearData) -> Error {
        Error::DataMismatch {
            workspace: "LinearData",
            made_for: ld.made_for.clone(),
            used_with: self.layout_summary(),
            fix: "coordinates.data()",
        }
    }

    /// `out = G·x (+ q0 if offset)`, sparse.
    fn map(&self, x: &[f64], out: &mut [f64], offset: bool) {
        if offset {
            out.copy_from_slice(self.q0.as_slice());
        } else {
            out.fill(0.0);
        }
        for &(r, c, g) in &self.entries {
            out[r] += g * x[c];
        }
    }

    /// `out = Gᵀ·x`, sparse.
    fn map_t(&self, x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for &(r, c, g) in &self.entries {
            out[c] += g * x[r];
        }
    }

    /// Joint positions `q = G·z + q0` (left in the workspace).
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`.
    pub fn configuration<'a>(&self, ld: &'a mut LinearData, z: &[f64]) -> Result<&'a [f64]> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        self.map(z, &mut ld.q, true);
        Ok(&ld.q)
    }

    /// The coordinates that best explain a joint configuration: `z` minimising
    /// `|G·z + q0 − q|` (normal equations, Cholesky of `GᵀG`), with that residual norm, which is
    /// 0 (to rounding) exactly when `q` is reachable. For initial conditions from measured
    /// joint angles; allocates (not for inner loops). For velocities use
    /// [`LinearCoordinates::z_from_v`].
    ///
    /// # Errors
    /// [`Error::Dimension`] or [`Error::NonFiniteInput`] for a bad `q`; [`Error::Invalid`] when
    /// `G`'s columns are linearly dependent.
    pub fn z_from_q(&self, q: &[f64]) -> Result<(DVector<f64>, f64)> {
        check_vector("q", q, self.model.nq())?;
        let rhs = DVector::from_column_slice(q) - &self.q0;
        self.least_squares(rhs)
    }

    /// The `ż` minimising `|G·ż − v|`, with the residual norm (see [`LinearCoordinates::z_from_q`]).
    ///
    /// # Errors
    /// As [`LinearCoordinates::z_from_q`], for `v`.
    pub fn z_from_v(&self, v: &[f64]) -> Result<(DVector<f64>, f64)> {
        check_vector("v", v, self.model.nv())?;
        self.least_squares(DVector::from_column_slice(v))
    }

    fn least_squares(&self, rhs: DVector<f64>) -> Result<(DVector<f64>, f64)> {
        let gtg = self.g.transpose() * &self.g;
        let chol = nalgebra::Cholesky::new(gtg).ok_or_else(|| Error::Invalid {
            what: "linear coordinates' G".into(),
            reason: "its columns are linearly dependent, so q does not determine z".into(),
        })?;
        let z = chol.solve(&(self.g.transpose() * &rhs));
        let residual = (&self.g * &z - rhs).norm();
        Ok((z, residual))
    }

    /// Joint velocities `v = G·ż` (left in the workspace).
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `zd`.
    pub fn velocity<'a>(&self, ld: &'a mut LinearData, zd: &[f64]) -> Result<&'a [f64]> {
        self.check(ld)?;
        check_vector("zd", zd, self.nz())?;
        self.map(zd, &mut ld.v, false);
        Ok(&ld.v)
    }

    /// Generalised forces of `z` from joint torques/forces: `Gᵀ·τ` (virtual work), into `out`.
    ///
    /// # Errors
    /// [`Error::Dimension`] or [`Error::NonFiniteInput`] for a bad `tau`, [`Error::Dimension`]
    /// for an `out` not of length nz.
    pub fn project_joint_forces(&self, tau: &[f64], out: &mut [f64]) -> Result<()> {
        check_vector("tau", tau, self.model.nv())?;
        check_out("output of Gᵀ·τ", out, self.nz())?;
        self.map_t(tau, out);
        Ok(())
    }

    /// Forward kinematics at `q = G·z + q0`; read placements from [`LinearData::data`].
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`.
    pub fn forward_kinematics(&self, ld: &mut LinearData, z: &[f64]) -> Result<()> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        self.map(z, &mut ld.q, true);
        forward_kinematics(&self.model, &mut ld.data, &ld.q)
    }

    /// Reduced inverse dynamics `τ_z = Gᵀ·RNEA(q, G·ż, G·z̈)` (RBDA eq. 8.10), borrowed from the
    /// workspace.
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`, `zd` or `zdd`.
    pub fn inverse_dynamics<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
        zd: &[f64],
        zdd: &[f64],
    ) -> Result<&'a [f64]> {
        self.inverse_dynamics_ext(ld, z, zd, zdd, &[])
    }

    /// Reduced inverse dynamics with external forces: the generalised forces of `z` that the
    /// joints must supply while `fext` pushes (`τ_z = Gᵀ·(M·a + C·v + g − Σ Jᵀ·f)`), borrowed
    /// from the workspace.
    ///
    /// # Errors
    /// As [`LinearCoordinates::inverse_dynamics`], plus the external-force errors of
    /// [`crate::algorithms::rnea_ext`].
    pub fn inverse_dynamics_ext<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
        zd: &[f64],
        zdd: &[f64],
        fext: &[ExternalForce],
    ) -> Result<&'a [f64]> {
        self.check(ld)?;
        let nz = self.nz();
        check_vector("z", z, nz)?;
        check_vector("zd", zd, nz)?;
        check_vector("zdd", zdd, nz)?;
        self.map(z, &mut ld.q, true);
        self.map(zd, &mut ld.v, false);
        self.map(zdd, &mut ld.a, false);
        rnea_into(
            &self.model,
            &mut ld.data,
            &ld.q,
            &ld.v,
            &ld.a,
            fext,
            &mut ld.tau,
        )?;
        self.map_t(&ld.tau, ld.tau_z.as_mut_slice());
        Ok(ld.tau_z.as_slice())
    }

    /// [`LinearCoordinates::inverse_dynamics_ext`] writing `τ_z` into `out` (length nz).
    ///
    /// # Errors
    /// As [`LinearCoordinates::inverse_dynamics_ext`], plus [`Error::Dimension`] naming `out`.
    pub fn inverse_dynamics_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        zd: &[f64],
        zdd: &[f64],
        fext: &[ExternalForce],
        out: &mut [f64],
    ) -> Result<()> {
        self.check(ld)?;
        check_out("out", out, self.nz())?;
        out.copy_from_slice(self.inverse_dynamics_ext(ld, z, zd, zdd, fext)?);
        Ok(())
    }

    /// Reduced mass matrix `M_z = Gᵀ·M(q)·G` (RBDA eq. 8.8), symmetric positive
    /// semi-definite, borrowed from the workspace.
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`.
    pub fn mass_matrix<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
    ) -> Result<DMatrixView<'a, f64>> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        self.map(z, &mut ld.q, true);
        self.form_mass(ld)?;
        Ok(ld.mass_z.as_view())
    }

    /// [`LinearCoordinates::mass_matrix`] writing into `out` (nz × nz).
    ///
    /// # Errors
    /// As [`LinearCoordinates::mass_matrix`], plus [`Error::Shape`] naming `out`.
    pub fn mass_matrix_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        mut out: DMatrixViewMut<'_, f64>,
    ) -> Result<()> {
        self.check(ld)?;
        check_shape("out", out.shape(), (self.nz(), self.nz()))?;
        out.copy_from(&self.mass_matrix(ld, z)?);
        Ok(())
    }

    /// Forms `GᵀMG` at `ld.q`, sparse in `G`.
    fn form_mass(&self, ld: &mut LinearData) -> Result<()> {
        let m = crba(&self.model, &mut ld.data, &ld.q)?;
        let nq = self.model.nq();
        // MG[r, c] = Σ_i M[r, i]·G[i, c].
        ld.mg.fill(0.0);
        for &(i, c, g) in &self.entries {
            for r in 0..nq {
                ld.mg[(r, c)] += m[(r, i)] * g;
            }
        }
        // (GᵀMG)[c1, c2] = Σ_i G[i, c1]·MG[i, c2].
        ld.mass_z.fill(0.0);
        let nz = self.nz();
        for &(i, c1, g) in &self.entries {
            for c2 in 0..nz {
                ld.mass_z[(c1, c2)] += g * ld.mg[(i, c2)];
            }
        }
        // Symmetrise exactly (the two triangles differ by rounding only).
        for c1 in 0..nz {
            for c2 in (c1 + 1)..nz {
                let s = 0.5 * (ld.mass_z[(c1, c2)] + ld.mass_z[(c2, c1)]);
                ld.mass_z[(c1, c2)] = s;
                ld.mass_z[(c2, c1)] = s;
            }
        }
        Ok(())
    }

    /// Reduced bias `b_z = Gᵀ·(C(q, v)·v + g(q))` at `q = G·z + q0`, `v = G·ż`, borrowed from
    /// the workspace.
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z` or `zd`.
    pub fn bias<'a>(&self, ld: &'a mut LinearData, z: &[f64], zd: &[f64]) -> Result<&'a [f64]> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        check_vector("zd", zd, self.nz())?;
        self.map(z, &mut ld.q, true);
        self.map(zd, &mut ld.v, false);
        nonlinear_effects_into(&self.model, &mut ld.data, &ld.q, &ld.v, &mut ld.tau)?;
        self.map_t(&ld.tau, ld.bias_z.as_mut_slice());
        Ok(ld.bias_z.as_slice())
    }

    /// [`LinearCoordinates::bias`] writing into `out` (length nz).
    ///
    /// # Errors
    /// As [`LinearCoordinates::bias`], plus [`Error::Dimension`] naming `out`.
    pub fn bias_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        zd: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.check(ld)?;
        check_out("out", out, self.nz())?;
        out.copy_from_slice(self.bias(ld, z, zd)?);
        Ok(())
    }

    /// Reduced gravity forces `Gᵀ·g(q)` (left in the workspace's bias), borrowed.
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`.
    pub fn gravity_forces<'a>(&self, ld: &'a mut LinearData, z: &[f64]) -> Result<&'a [f64]> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        self.map(z, &mut ld.q, true);
        gravity_torques_into(&self.model, &mut ld.data, &ld.q, &mut ld.tau)?;
        self.map_t(&ld.tau, ld.bias_z.as_mut_slice());
        Ok(ld.bias_z.as_slice())
    }

    /// [`LinearCoordinates::gravity_forces`] writing into `out` (length nz).
    ///
    /// # Errors
    /// As [`LinearCoordinates::gravity_forces`], plus [`Error::Dimension`] naming `out`.
    pub fn gravity_forces_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.check(ld)?;
        check_out("out", out, self.nz())?;
        out.copy_from_slice(self.gravity_forces(ld, z)?);
        Ok(())
    }

    /// Reduced forward dynamics `z̈ = (GᵀMG)⁻¹·(τ_z − b_z)` by Cholesky (RBDA §8.3), borrowed
    /// from the workspace.
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`, `zd` or `tau_z`; a singular `GᵀMG` (a
    /// combination of coordinates that moves no mass, or dependent columns of `G`) is
    /// [`Error::SingularReduced`] naming the coordinate whose pivot vanished (relative
    /// tolerance [`LinearData::set_pivot_tolerance`]), never a noisy result.
    pub fn forward_dynamics<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
        zd: &[f64],
        tau_z: &[f64],
    ) -> Result<&'a [f64]> {
        self.forward_dynamics_ext(ld, z, zd, tau_z, &[])
    }

    /// Reduced forward dynamics with external forces acting on the bodies, borrowed from the
    /// workspace.
    ///
    /// # Errors
    /// As [`LinearCoordinates::forward_dynamics`], plus the external-force errors of
    /// [`crate::algorithms::rnea_ext`].
    pub fn forward_dynamics_ext<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
        zd: &[f64],
        tau_z: &[f64],
        fext: &[ExternalForce],
    ) -> Result<&'a [f64]> {
        self.check(ld)?;
        let nz = self.nz();
        check_vector("z", z, nz)?;
        check_vector("zd", zd, nz)?;
        check_vector("tau_z", tau_z, nz)?;
        self.map(z, &mut ld.q, true);
        self.map(zd, &mut ld.v, false);
        ld.a.fill(0.0);
        // Bias with external forces: RNEA at zero acceleration = C·v + g − Σ Jᵀ·f.
        rnea_into(
            &self.model,
            &mut ld.data,
            &ld.q,
            &ld.v,
            &ld.a,
            fext,
            &mut ld.tau,
        )?;
        self.map_t(&ld.tau, ld.bias_z.as_mut_slice());
        self.form_mass(ld)?;
        self.factor(ld)?;
        // Solve L·Lᵀ·z̈ = τ_z − b_z in place.
        for ((d, t), b) in ld.ddz.iter_mut().zip(tau_z).zip(ld.bias_z.iter()) {
            *d = t - b;
        }
        for i in 0..nz {
            let mut s = ld.ddz[i];
            for k in 0..i {
                s -= ld.chol[(i, k)] * ld.ddz[k];
            }
            ld.ddz[i] = s / ld.chol[(i, i)];
        }
        for i in (0..nz).rev() {
            let mut s = ld.ddz[i];
            for k in (i + 1)..nz {
                s -= ld.chol[(k, i)] * ld.ddz[k];
            }
            ld.ddz[i] = s / ld.chol[(i, i)];
        }
        Ok(ld.ddz.as_slice())
    }

    /// [`LinearCoordinates::forward_dynamics_ext`] writing `z̈` into `out` (length nz).
    ///
    /// # Errors
    /// As [`LinearCoordinates::forward_dynamics_ext`], plus [`Error::Dimension`] naming `out`.
    pub fn forward_dynamics_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        zd: &[f64],
        tau_z: &[f64],
        fext: &[ExternalForce],
        out: &mut [f64],
    ) -> Result<()> {
        self.check(ld)?;
        check_out("out", out, self.nz())?;
        out.copy_from_slice(self.forward_dynamics_ext(ld, z, zd, tau_z, fext)?);
        Ok(())
    }

    /// In-place Cholesky `GᵀMG = L·Lᵀ` into `ld.chol` (lower triangle), with a pivot test.
    fn factor(&self, ld: &mut LinearData) -> Result<()> {
        let nz = self.nz();
        let scale = (0..nz)
            .map(|i| ld.mass_z[(i, i)].abs())
            .fold(0.0f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let tol = ld.pivot_tolerance * scale;
        ld.chol.fill(0.0);
        for j in 0..nz {
            let mut d = ld.mass_z[(j, j)];
            for k in 0..j {
                d -= ld.chol[(j, k)] * ld.chol[(j, k)];
            }
            if d.is_nan() || d <= tol {
                return Err(Error::SingularReduced {
                    coordinate: self.names[j].clone(),
                    pivot: d,
                });
            }
            let l = d.sqrt();
            ld.chol[(j, j)] = l;
            for i in (j + 1)..nz {
                let mut s = ld.mass_z[(i, j)];
                for k in 0..j {
                    s -= ld.chol[(i, k)] * ld.chol[(j, k)];
                }
                ld.chol[(i, j)] = s / l;
            }
        }
        Ok(())
    }

    /// The 3 × nz Jacobian of a point fixed on `frame` (point in the frame's coordinates):
    /// `ṗ = J_z·ż` with `J_z = J(q)·G`, borrowed from the workspace. A force `F` (world) at the
    /// point gives the generalised forces `J_zᵀ·F` (thesis eq. 3.29: `Q = F·∂r/∂z`).
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z` or `point`; [`Error::UnknownName`] for a frame
    /// id the model does not have.
    pub fn point_jacobian<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
        frame: FrameId,
        point: &nalgebra::Vector3<f64>,
    ) -> Result<MatrixView<'a, f64, U3, Dyn>> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        self.map(z, &mut ld.q, true);
        let j = frame_point_jacobian(&self.model, &mut ld.data, &ld.q, frame, point)?;
        ld.jac_z.fill(0.0);
        for &(i, c, g) in &self.entries {
            for r in 0..3 {
                ld.jac_z[(r, c)] += j[(r, i)] * g;
            }
        }
        Ok(ld.jac_z.as_view())
    }

    /// [`LinearCoordinates::point_jacobian`] writing into `out` (3 × nz).
    ///
    /// # Errors
    /// As [`LinearCoordinates::point_jacobian`], plus [`Error::Shape`] naming `out`.
    pub fn point_jacobian_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        frame: FrameId,
        point: &nalgebra::Vector3<f64>,
        mut out: MatrixViewMut<'_, f64, U3, Dyn, U1, Dyn>,
    ) -> Result<()> {
        self.check(ld)?;
        check_shape("out", out.shape(), (3, self.nz()))?;
        out.copy_from(&self.point_jacobian(ld, z, frame, point)?);
        Ok(())
    }

    /// Kinetic energy at `(z, ż)` (J): that of the model at `(G·z + q0, G·ż)`.
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z` or `zd`.
    pub fn kinetic_energy(&self, ld: &mut LinearData, z: &[f64], zd: &[f64]) -> Result<f64> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        check_vector("zd", zd, self.nz())?;
        self.map(z, &mut ld.q, true);
        self.map(zd, &mut ld.v, false);
        kinetic_energy(&self.model, &mut ld.data, &ld.q, &ld.v)
    }

    /// Potential energy of gravity at `z` (J).
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`.
    pub fn potential_energy(&self, ld: &mut LinearData, z: &[f64]) -> Result<f64> {
        self.check(ld)?;
        check_vector("z", z, self.nz())?;
        self.map(z, &mut ld.q, true);
        potential_energy(&self.model, &mut ld.data, &ld.q)
    }

    /// Joint torques `τ = RNEA(q, v, a)` of the full model at `q = G·z + q0`, `v = G·ż`,
    /// `a = G·z̈` (the reaction torques of the constraint included), borrowed from the
    /// workspace ([`LinearData::joint_torques`]).
    ///
    /// # Errors
    /// [`Error::DataMismatch`] for a workspace of other coordinates; [`Error::Dimension`] or
    /// [`Error::NonFiniteInput`] for a bad `z`, `zd` or `zdd`.
    pub fn joint_torques<'a>(
        &self,
        ld: &'a mut LinearData,
        z: &[f64],
        zd: &[f64],
        zdd: &[f64],
    ) -> Result<&'a [f64]> {
        self.check(ld)?;
        let nz = self.nz();
        check_vector("z", z, nz)?;
        check_vector("zd", zd, nz)?;
        check_vector("zdd", zdd, nz)?;
        self.map(z, &mut ld.q, true);
        self.map(zd, &mut ld.v, false);
        self.map(zdd, &mut ld.a, false);
        rnea_into(
            &self.model,
            &mut ld.data,
            &ld.q,
            &ld.v,
            &ld.a,
            &[],
            &mut ld.tau,
        )?;
        Ok(&ld.tau)
    }

    /// [`LinearCoordinates::joint_torques`] writing into `out` (length nq).
    ///
    /// # Errors
    /// As [`LinearCoordinates::joint_torques`], plus [`Error::Dimension`] naming `out`.
    pub fn joint_torques_into(
        &self,
        ld: &mut LinearData,
        z: &[f64],
        zd: &[f64],
        zdd: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.check(ld)?;
        check_out("out", out, self.model.nq())?;
        out.copy_from_slice(self.joint_torques(ld, z, zd, zdd)?);
        Ok(())
    }
}
