//! OpenSim's `GCVSpline`: Woltring's GCVSPL smoothing spline, ported from Simbody's `gcvspl.cpp`.
//!
//! OpenSim's ID tool fits every coordinate with `GCVSplineSet(5, …)` (a quintic) and every
//! ground-reaction column with `GCVSpline(3, …)` (a cubic), both at error variance 0. `GCVSpline`
//! calls Simbody's `SplineFitter::fitFromErrorVariance(degree, x, y, 0)`, i.e. GCVSPL (Woltring
//! 1986, *Adv. Eng. Software* 8(2):104–113) with unit weights in its known-variance mode, and
//! evaluates with GCVSPL's `SPLDER`. With variance 0 the search drives the smoothing parameter
//! to its floor (p·el = 1e-15), so the result is the natural spline of degree 2m−1 (derivatives
//! m … 2m−2 zero at both ends) interpolating the data to about 1e-15 relative.
//!
//! The routines below (`basis`, `prep`, `splc`, `bandet`, `bansol`, `trinv`, `splder`, `search`)
//! keep the Fortran's 1-based indices and its order of floating-point operations, so the numbers
//! equal Simbody's bit for bit on the same platform, not just to a tolerance.

use super::error::{check_finite, check_increasing, SignalError};

/// How GCVSPL chooses its smoothing parameter (its argument `MD`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GcvCriterion {
    /// The given smoothing parameter p ≥ 0 (MD = 1).
    SmoothingParameter(f64),
    /// Minimise the generalized cross-validation function (MD = 2).
    Gcv,
    /// Known error variance ≥ 0 of the data (MD = 3). OpenSim's `GCVSpline` default is 0.
    ErrorVariance(f64),
    /// Known number of degrees of freedom of the fit, in [0, n − m] (MD = 4).
    DegreesOfFreedom(f64),
}

/// How an interpolating GCVSPL spline (error variance 0, OpenSim's `GCVSpline`) is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SplineFit {
    /// p = 0 (which GCVSPL raises to 1e-15 / el, as it raises any smaller p): one banded solve,
    /// and one factorization for all columns sharing abscissae
    /// ([`GcvSpline::interpolating_many`]). OpenSim's search stops at p of 1e-26 to 1e-18,
    /// mostly below that floor, so the two give the same spline or differ by rounding (the
    /// difference in the tool's results is measured in `docs/opensim.md`); this is one fit
    /// instead of about a hundred.
    #[default]
    Direct,
    /// As OpenSim 4.6: GCVSPL's search for p at error variance 0 (halving, doubling, golden
    /// section; about a hundred fits). Bit-identical to OpenSim's splines.
    OpenSimSearch,
}

/// A fitted GCVSPL spline of odd degree 2m − 1 (m = 1 … 4, OpenSim's degrees 1, 3, 5, 7).
#[derive(Debug, Clone, PartialEq)]
pub struct GcvSpline {
    m: usize,
    x: Vec<f64>,
    c: Vec<f64>,
    smoothing: f64,
}

/// Largest half-order OpenSim accepts (degree 7).
const MAX_HALF_ORDER: usize = 4;

/// Simbody's first guess for the knot interval of `t` (`search` corrects it: the interval
/// found does not depend on the guess), after checking that `t` lies within the knots, where
/// Simbody asserts it does.
fn first_interval_guess(x: &[f64], t: f64) -> Result<isize, SignalError> {
    let (min, max) = (x[0], x[x.len() - 1]);
    if !(t >= min && t <= max) {
        return Err(SignalError::OutOfRange {
            what: "GCVSpline",
            t,
            min,
            max,
        });
    }
    Ok((x.len() as f64 * (t - min) / (max - min)).ceil() as isize)
}

impl GcvSpline {
    /// OpenSim's `GCVSpline(degree, n, x, y)` (error variance 0): the spline the ID tool uses.
    ///
    /// # Errors
    /// Those of [`GcvSpline::fit`].
    pub fn interpolating(degree: usize, x: &[f64], y: &[f64]) -> Result<Self, SignalError> {
        Self::fit(degree, x, y, GcvCriterion::ErrorVariance(0.0))
    }

    /// The interpolating spline fitted as `how` says: OpenSim's search ([`GcvSpline::interpolating`])
    /// or the direct solve at p = 0.
    ///
    /// # Errors
    /// Those of [`GcvSpline::fit`].
    pub fn interpolating_with(
        degree: usize,
        x: &[f64],
        y: &[f64],
        how: SplineFit,
    ) -> Result<Self, SignalError> {
        match how {
            SplineFit::OpenSimSearch => Self::interpolating(degree, x, y),
            SplineFit::Direct => Self::fit(degree, x, y, GcvCriterion::SmoothingParameter(0.0)),
        }
    }

    /// One interpolating spline per column, all at abscissae `x`, fitted as `how` says. With
    /// [`SplineFit::Direct`] the banded system depends on `x` only, so it is factored once and
    /// solved per column: the same coefficients as [`GcvSpline::interpolating_with`], bit for
    /// bit, for a fraction of the work.
    ///
    /// # Errors
    /// Those of [`GcvSpline::fit`] for the first column that fails, and
    /// [`SignalError::LengthMismatch`] for a column whose length is not `x`'s.
    pub fn interpolating_many<C: AsRef<[f64]>>(
        degree: usize,
        x: &[f64],
        columns: &[C],
        how: SplineFit,
    ) -> Result<Vec<Self>, SignalError> {
        if how == SplineFit::OpenSimSearch || columns.is_empty() {
            return columns
                .iter()
                .map(|c| Self::interpolating(degree, x, c.as_ref()))
                .collect();
        }
        Ok(GcvSplineSet::interpolating(degree, x, columns, how)?.splines())
    }

    /// Fits a spline of odd `degree` (1, 3, 5 or 7) to `(x, y)` with unit weights.
    ///
    /// Needs `x` finite and strictly increasing, `y` finite and as long, and at least
    /// `degree + 1` points (GCVSPL's N ≥ 2M).
    ///
    /// # Errors
    /// [`SignalError::TooFewRows`] for too few points, [`SignalError::LengthMismatch`] for `x`
    /// and `y` of different lengths, [`SignalError::InvalidArgument`] for a bad degree or
    /// cutoff, [`SignalError::NumericalFailure`] when the fit does not converge to finite
    /// coefficients.
    pub fn fit(
        degree: usize,
        x: &[f64],
        y: &[f64],
        criterion: GcvCriterion,
    ) -> Result<Self, SignalError> {
        let m = half_order(degree, x)?;
        let n = x.len();
        if y.len() != n {
            return Err(SignalError::LengthMismatch {
                column: 0,
                len: y.len(),
                expected: n,
            });
        }
        check_finite("y", None, y)?;
        let (md, val) = match criterion {
            GcvCriterion::SmoothingParameter(p) => (1, p),
            GcvCriterion::Gcv => (2, 0.0),
            GcvCriterion::ErrorVariance(v) => (3, v),
            GcvCriterion::DegreesOfFreedom(d) => (4, d),
        };
        let domain_ok = match md {
            1 | 3 => val >= 0.0 && val.is_finite(),
            4 => val >= 0.0 && val <= (n - m) as f64,
            _ => true,
        };
        if !domain_ok {
            return Err(SignalError::InvalidArgument {
                argument: "criterion",
                value: val,
                reason: "smoothing parameter and variance must be finite and >= 0; degrees of freedom in [0, n - m]",
            });
        }
        let mut w = Work::new(m, n);
        let (c, smoothing) = w.gcvspl(x, y, md, val);
        if c.iter().any(|v| !v.is_finite()) {
            return Err(SignalError::NumericalFailure {
                what: "GCVSpline fit",
            });
        }
        Ok(Self {
            m,
            x: x.to_vec(),
            c,
            smoothing,
        })
    }

    /// The spline's degree 2m − 1.
    pub fn degree(&self) -> usize {
        2 * self.m - 1
    }

    /// The knots (the data's abscissae).
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// GCVSPL's B-spline coefficients (Simbody's "control point values").
    pub fn coefficients(&self) -> &[f64] {
        &self.c
    }

    /// The smoothing parameter GCVSPL settled on (its `WK(4)`; 0 when it hit the floor p·el < 1e-15).
    pub fn smoothing_parameter(&self) -> f64 {
        self.smoothing
    }

    /// First and last knot.
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The value at `t` (Simbody's `Spline::calcValue`).
    ///
    /// # Errors
    /// Those of [`GcvSpline::derivative`] (order 0).
    pub fn value(&self, t: f64) -> Result<f64, SignalError> {
        self.derivative(0, t)
    }

    /// The `order`-th derivative at `t` (0 = value); zero for `order ≥ 2m`.
    ///
    /// `t` must lie within the knots, where Simbody asserts it does.
    ///
    /// # Errors
    /// [`SignalError::OutOfRange`] for a derivative order the spline's degree does not have,
    /// [`SignalError::NumericalFailure`] for a non-finite result.
    pub fn derivative(&self, order: usize, t: f64) -> Result<f64, SignalError> {
        let n = self.x.len();
        let mut l = first_interval_guess(&self.x, t)?;
        let mut q = [0.0; 2 * MAX_HALF_ORDER + 1];
        let mut v = [0.0];
        splder(
            order as isize,
            self.m as isize,
            n as isize,
            t,
            &self.x,
            &self.c,
            1,
            &mut l,
            &mut q,
            &mut v,
        );
        let v = v[0];
        if v.is_finite() {
            Ok(v)
        } else {
            Err(SignalError::NumericalFailure {
                what: "GCVSpline evaluation",
            })
        }
    }
}

/// Interpolating GCVSPL splines of one degree on shared knots, one per data column (OpenSim's
/// `GCVSplineSet` over a table's columns), fitted and evaluated together.
///
/// With [`SplineFit::Direct`] the banded system (B + p·WE, which depends on the knots only) is
/// factored once and solved for all columns in one sweep; the evaluation finds the interval
/// once per time for all columns. Per column the arithmetic is GCVSPL's, in its order, so every
/// coefficient and every value is bit for bit the one [`GcvSpline`] gives for that column alone.
#[derive(Debug, Clone, PartialEq)]
pub struct GcvSplineSet {
    m: usize,
    x: Vec<f64>,
    ncols: usize,
    /// `c[i · ncols + j]`: B-spline coefficient `i` of column `j`.
    c: Vec<f64>,
    /// Per column, the smoothing parameter GCVSPL settled on.
    smoothing: Vec<f64>,
}

/// Columns evaluated per pass of [`GcvSplineSet::derivatives_into`]: its scratch is on the stack
/// and zeroed per call, so it is kept small (72 numbers); a pass costs ~300 instructions of
/// bookkeeping.
const SET_CHUNK: usize = 8;

impl GcvSplineSet {
    /// One interpolating spline of odd `degree` per column, all at abscissae `x`, fitted as
    /// `how` says (as [`GcvSpline::interpolating_with`] per column).
    ///
    /// # Errors
    /// Those of [`GcvSpline::fit`] for the first column that fails, and
    /// [`SignalError::LengthMismatch`] for a column whose length is not `x`'s.
    pub fn interpolating<C: AsRef<[f64]>>(
        degree: usize,
        x: &[f64],
        columns: &[C],
        how: SplineFit,
    ) -> Result<Self, SignalError> {
        let m = half_order(degree, x)?;
        let (n, nc) = (x.len(), columns.len());
        for (j, col) in columns.iter().enumerate() {
            let y = col.as_ref();
            if y.len() != n {
                return Err(SignalError::LengthMismatch {
                    column: j,
                    len: y.len(),
                    expected: n,
                });
            }
            check_finite("y", Some(j), y)?;
        }
        let mut c = vec![0.0; n * nc];
        let smoothing = match how {
            SplineFit::OpenSimSearch => {
                let mut smoothing = Vec::with_capacity(nc);
                for (j, col) in columns.iter().enumerate() {
                    let s = GcvSpline::interpolating(degree, x, col.as_ref())?;
                    for (i, v) in s.c.iter().enumerate() {
                        c[i * nc + j] = *v;
                    }
                    smoothing.push(s.smoothing);
                }
                smoothing
            }
            SplineFit::Direct => {
                // GCVSPL with MD = 1, VAL = 0 (`fit`'s path for SmoothingParameter(0)): BASIS,
                // PREP, then SPLC's factorization and solve; its statistics (TRINV) are not
                // needed.
                let mut w = Work::new(m, n);
                let el = w.basis(x);
                let el = w.prep(x) / el;
                w.factor(0.0, 1e-15, el);
                for (j, col) in columns.iter().enumerate() {
                    for (i, v) in col.as_ref().iter().enumerate() {
                        c[i * nc + j] = *v;
                    }
                }
                w.bansol(&mut c, nc);
                if c.iter().any(|v| !v.is_finite()) {
                    return Err(SignalError::NumericalFailure {
                        what: "GCVSpline fit",
                    });
                }
                vec![w.stat[4]; nc]
            }
        };
        Ok(Self {
            m,
            x: x.to_vec(),
            ncols: nc,
            c,
            smoothing,
        })
    }

    /// The number of splines (columns).
    pub fn len(&self) -> usize {
        self.ncols
    }

    /// Whether there is no spline.
    pub fn is_empty(&self) -> bool {
        self.ncols == 0
    }

    /// The splines' degree 2m − 1.
    pub fn degree(&self) -> usize {
        2 * self.m - 1
    }

    /// The knots (the data's abscissae).
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// First and last knot.
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// Spline `j` alone (its evaluation is the set's for that column).
    ///
    /// # Panics
    /// For `j` ≥ [`GcvSplineSet::len`].
    pub fn spline(&self, j: usize) -> GcvSpline {
        assert!(j < self.ncols, "spline {j} of a set of {}", self.ncols);
        GcvSpline {
            m: self.m,
            x: self.x.clone(),
            c: self.c.iter().skip(j).step_by(self.ncols).copied().collect(),
            smoothing: self.smoothing[j],
        }
    }

    /// Every spline alone, in column order.
    pub fn splines(&self) -> Vec<GcvSpline> {
        (0..self.ncols).map(|j| self.spline(j)).collect()
    }

    /// The splines of columns `columns` (indices into this set, any order, repeats allowed) as
    /// a set of their own, sharing this one's fit.
    ///
    /// # Panics
    /// For an index ≥ [`GcvSplineSet::len`].
    pub fn select(&self, columns: &[usize]) -> GcvSplineSet {
        let nc = columns.len();
        let mut c = Vec::with_capacity(self.x.len() * nc);
        for row in self.c.chunks_exact(self.ncols.max(1)) {
            c.extend(columns.iter().map(|&j| row[j]));
        }
        GcvSplineSet {
            m: self.m,
            x: self.x.clone(),
            ncols: nc,
            c,
            smoothing: columns.iter().map(|&j| self.smoothing[j]).collect(),
        }
    }

    /// The `order`-th derivative (0 = value) of every spline at `t`, into `out` (one per
    /// column); zero for `order ≥ 2m`. Allocates nothing.
    ///
    /// # Errors
    /// [`SignalError::OutOfRange`] for `t` outside the knots (where Simbody asserts),
    /// [`SignalError::InvalidArgument`] for an `out` of the wrong length,
    /// [`SignalError::NumericalFailure`] for a non-finite result.
    pub fn derivatives_into(
        &self,
        order: usize,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), SignalError> {
        if out.len() != self.ncols {
            return Err(SignalError::InvalidArgument {
                argument: "out",
                value: out.len() as f64,
                reason: "needs one entry per spline of the set",
            });
        }
        let n = self.x.len();
        let mut l = first_interval_guess(&self.x, t)?;
        let mut q = [0.0; (2 * MAX_HALF_ORDER + 1) * SET_CHUNK];
        for (k, chunk) in out.chunks_mut(SET_CHUNK).enumerate() {
            let nc = chunk.len();
            splder(
                order as isize,
                self.m as isize,
                n as isize,
                t,
                &self.x,
                &self.c[k * SET_CHUNK..],
                self.ncols,
                &mut l,
                &mut q[..(2 * self.m + 1) * nc],
                chunk,
            );
        }
        if out.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(SignalError::NumericalFailure {
                what: "GCVSpline evaluation",
            })
        }
    }
}

/// GCVSPL's half order m for an odd `degree` (1, 3, 5, 7), after checking that `x` is finite,
/// strictly increasing and has at least 2m points.
fn half_order(degree: usize, x: &[f64]) -> Result<usize, SignalError> {
    if degree.is_multiple_of(2) || degree == 0 || degree > 2 * MAX_HALF_ORDER - 1 {
        return Err(SignalError::InvalidArgument {
            argument: "degree",
            value: degree as f64,
            reason: "must be 1, 3, 5 or 7",
        });
    }
    let m = degree.div_ceil(2);
    if x.len() < 2 * m {
        return Err(SignalError::TooFewRows {
            what: "GCVSpline",
            rows: x.len(),
            needed: 2 * m,
        });
    }
    check_increasing("x", x)?;
    Ok(m)
}

/// GCVSPL's work arrays, each in its Fortran layout (column-major bands), 0-based storage.
struct Work {
    m: isize,
    n: isize,
    /// B(1−M:M−1, N): the B-spline basis at the knots.
    b: Vec<f64>,
    /// WE(−M:M, N): the weighted divided-difference matrix.
    we: Vec<f64>,
    /// BWE(−M:M, N): B + p·WE, then its LU factors and inverse bands.
    bwe: Vec<f64>,
    /// Scratch for `basis`, Q(1−M:M).
    q: Vec<f64>,
    /// WK(1..6): the fit's statistics (index 0 unused).
    stat: [f64; 7],
}

impl Work {
    fn new(m: usize, n: usize) -> Self {
        Self {
            m: m as isize,
            n: n as isize,
            b: vec![0.0; (2 * m - 1) * n],
            we: vec![0.0; (2 * m + 1) * n],
            bwe: vec![0.0; (2 * m + 1) * n],
            q: vec![0.0; 2 * m],
            stat: [0.0; 7],
        }
    }

    /// Index of B(l, i).
    fn bi(&self, l: isize, i: isize) -> usize {
        ((l + self.m - 1) + (i - 1) * (2 * self.m - 1)) as usize
    }

    /// Index of WE(l, i) or BWE(l, i).
    fn ei(&self, l: isize, i: isize) -> usize {
        ((l + self.m) + (i - 1) * (2 * self.m + 1)) as usize
    }

    /// GCVSPL's main routine for one data column with unit weights; returns the coefficients
    /// and WK(4), the smoothing parameter used.
    fn gcvspl(&mut self, x: &[f64], y: &[f64], md: i32, val: f64) -> (Vec<f64>, f64) {
        let eps = 1e-15;
        let mut c = vec![0.0; x.len()];
        let r1b = self.basis(x);
        let mut el = self.prep(x);
        el /= r1b;
        let mut r1;
        if md == 1 {
            r1 = val;
        } else {
            r1 = 1.0 / el;
            let mut r2 = r1 * 2.0;
            let mut gf2 = self.splc(y, md, val, r2, eps, &mut c, el);
            // L40: halve p while the criterion does not increase.
            let mut done = false;
            loop {
                let gf1 = self.splc(y, md, val, r1, eps, &mut c, el);
                if gf1 > gf2 {
                    break;
                }
                if self.stat[4] <= 0.0 {
                    done = true;
                    break;
                }
                r2 = r1;
                gf2 = gf1;
                r1 /= 2.0;
            }
            if !done {
                // L50/L60: double p while the criterion does not increase.
                let mut r3 = r2 * 2.0;
                loop {
                    let gf3 = self.splc(y, md, val, r3, eps, &mut c, el);
                    if gf3 > gf2 {
                        break;
                    }
                    // GCVSPL writes 999999999999999.88; it is the same double.
                    if self.stat[4] >= 999_999_999_999_999.9 {
                        done = true;
                        break;
                    }
                    // (GCVSPL also sets R2 = R3 here; L70 overwrites it before any use.)
                    gf2 = gf3;
                    r3 *= 2.0;
                }
                if !done {
                    // L70/L80: golden-section search on [r1, r2].
                    r2 = r3;
                    let golden = 1.618_033_983;
                    let mut alpha = (r2 - r1) / golden;
                    let mut r4 = r1 + alpha;
                    r3 = r2 - alpha;
                    let mut gf3 = self.splc(y, md, val, r3, eps, &mut c, el);
                    let mut gf4 = self.splc(y, md, val, r4, eps, &mut c, el);
                    loop {
                        if gf3 <= gf4 {
                            r2 = r4;
                            let err = (r2 - r1) / (r1 + r2);
                            if err * err + 1.0 == 1.0 || err <= 1e-6 {
                                break;
                            }
                            r4 = r3;
                            gf4 = gf3;
                            alpha /= golden;
                            r3 = r2 - alpha;
                            gf3 = self.splc(y, md, val, r3, eps, &mut c, el);
                        } else {
                            r1 = r3;
                            let err = (r2 - r1) / (r1 + r2);
                            if err * err + 1.0 == 1.0 || err <= 1e-6 {
                                break;
                            }
                            r3 = r4;
                            gf3 = gf4;
                            alpha /= golden;
                            r4 = r1 + alpha;
                            gf4 = self.splc(y, md, val, r4, eps, &mut c, el);
                        }
                    }
                    r1 = (r1 + r2) / 2.0;
                }
            }
        }
        // L100
        self.splc(y, md, val, r1, eps, &mut c, el);
        (c, self.stat[4])
    }

    /// BASIS: the B-spline basis at the knots (into `b`); returns BL, the mean absolute entry.
    fn basis(&mut self, x: &[f64]) -> f64 {
        let (m, n) = (self.m, self.n);
        let xx = |i: isize| x[(i - 1) as usize];
        let qi = |j: isize| (j + m - 1) as usize;
        if m == 1 {
            for i in 1..=n {
                let k = self.bi(0, i);
                self.b[k] = 1.0;
            }
            return 1.0;
        }
        let (mm1, mp1, m2) = (m - 1, m + 1, 2 * m);
        for l in 1..=n {
            for j in -mm1..=m {
                self.q[qi(j)] = 0.0;
            }
            self.q[qi(mm1)] = 1.0;
            if l != 1 && l != n {
                self.q[qi(mm1)] = 1.0 / (xx(l + 1) - xx(l - 1));
            }
            let arg = xx(l);
            for i in 3..=m2 {
                let mut ir = mp1 - i;
                let mut v = self.q[qi(ir)];
                if l < i {
                    for j in (l + 1)..=i {
                        let u = v;
                        v = self.q[qi(ir + 1)];
                        self.q[qi(ir)] = u + (xx(j) - arg) * v;
                        ir += 1;
                    }
                }
                let j1 = (l - i + 1).max(1);
                let j2 = (l - 1).min(n - i);
                if j1 <= j2 {
                    if i < m2 {
                        for j in j1..=j2 {
                            let y = xx(i + j);
                            let u = v;
                            v = self.q[qi(ir + 1)];
                            self.q[qi(ir)] = u + (v - u) * (y - arg) / (y - xx(j));
                            ir += 1;
                        }
                    } else {
                        for j in j1..=j2 {
                            let u = v;
                            v = self.q[qi(ir + 1)];
                            self.q[qi(ir)] = (arg - xx(j)) * u + (xx(i + j) - arg) * v;
                            ir += 1;
                        }
                    }
                }
                let nmip1 = n - i + 1;
                if nmip1 < l {
                    for j in nmip1..=(l - 1) {
                        let u = v;
                        v = self.q[qi(ir + 1)];
                        self.q[qi(ir)] = (arg - xx(j)) * u + v;
                        ir += 1;
                    }
                }
            }
            for j in -mm1..=mm1 {
                let k = self.bi(j, l);
                self.b[k] = self.q[qi(j)];
            }
        }
        for i in 1..=mm1 {
            for k in i..=mm1 {
                let a = self.bi(-k, i);
                self.b[a] = 0.0;
                let z = self.bi(k, n + 1 - i);
                self.b[z] = 0.0;
            }
        }
        let mut bl = 0.0;
        for i in 1..=n {
            for k in -mm1..=mm1 {
                bl += self.b[self.bi(k, i)].abs();
            }
        }
        bl / n as f64
    }

    /// PREP: the weighted divided-difference matrix (into `we`); returns EL, its mean |entry|.
    fn prep(&mut self, x: &[f64]) -> f64 {
        let (m, n) = (self.m, self.n);
        let xx = |i: isize| x[(i - 1) as usize];
        // WE addressed as the Fortran's flat 1-based WE(JJ).
        let we = &mut self.we;
        let wi = |jj: isize| (jj - 1) as usize;
        let (m2, mp1) = (2 * m, m + 1);
        let (m2m1, m2p1, nm) = (m2 - 1, m2 + 1, n - m);
        let mut f1: f64 = -1.0;
        if m != 1 {
            for i in 2..=m {
                f1 = -f1 * i as f64;
            }
            for i in mp1..=m2m1 {
                f1 *= i as f64;
            }
        }
        let (mut i1, mut i2, mut jm) = (1, m, mp1);
        for j in 1..=n {
            let mut inc = m2p1;
            let f;
            if j > nm {
                f1 = -f1;
                f = f1;
            } else if j < mp1 {
                inc = 1;
                f = f1;
            } else {
                f = f1 * (xx(j + m) - xx(j - m));
            }
            if j > mp1 {
                i1 += 1;
            }
            if i2 < n {
                i2 += 1;
            }
            let mut jj = jm;
            let mut ff = f;
            let y = xx(i1);
            let i1p1 = i1 + 1;
            for i in i1p1..=i2 {
                ff /= y - xx(i);
            }
            we[wi(jj)] = ff;
            jj += m2;
            let i2m1 = i2 - 1;
            if i1p1 <= i2m1 {
                for l in i1p1..=i2m1 {
                    ff = f;
                    let y = xx(l);
                    for i in i1..=(l - 1) {
                        ff /= y - xx(i);
                    }
                    for i in (l + 1)..=i2 {
                        ff /= y - xx(i);
                    }
                    we[wi(jj)] = ff;
                    jj += m2;
                }
            }
            ff = f;
            let y = xx(i2);
            for i in i1..=i2m1 {
                ff /= y - xx(i);
            }
            we[wi(jj)] = ff;
            jm += inc;
        }
        let mut kl = 1;
        let n2m = m2p1 * n + 1;
        for i in 1..=m {
            let ku = kl + m - i;
            for k in kl..=ku {
                we[wi(k)] = 0.0;
                we[wi(n2m - k)] = 0.0;
            }
            kl += m2p1;
        }
        let mut el = 0.0;
        // Unit weights: WE(JJ) / 1 is exact, so only the sum remains.
        for v in we.iter() {
            el += v.abs();
        }
        el / n as f64
    }

    /// SPLC: the fit for smoothing parameter `p` (coefficients into `c`), its statistics into
    /// `stat`; returns the criterion the search minimises.
    #[allow(clippy::too_many_arguments)]
    fn splc(
        &mut self,
        y: &[f64],
        mode: i32,
        val: f64,
        p: f64,
        eps: f64,
        c: &mut [f64],
        el: f64,
    ) -> f64 {
        let dp = self.factor(p, eps, el);
        let n = self.n;
        let m = self.m;
        c.copy_from_slice(y);
        self.bansol(c, 1);
        self.stat[3] = self.trinv() * dp;
        let trn = self.stat[3] / n as f64;
        let mut esn = 0.0;
        for i in 1..=n {
            let mut dt = -y[(i - 1) as usize];
            let km = -((m - 1).min(i - 1));
            let kp = (m - 1).min(n - i);
            for l in km..=kp {
                dt += self.b[self.bi(l, i)] * c[(i + l - 1) as usize];
            }
            // × WX(I) × WY(J), both 1: exact.
            esn += dt * dt;
        }
        esn /= n as f64;
        self.stat[6] = esn / trn;
        self.stat[1] = self.stat[6] / trn;
        self.stat[2] = esn;
        if mode != 3 {
            self.stat[5] = self.stat[6] - esn;
            match mode {
                2 => self.stat[1],
                4 => (self.stat[3] - val).abs(),
                _ => 0.0,
            }
        } else {
            self.stat[5] = esn - val * (trn * 2.0 - 1.0);
            self.stat[5]
        }
    }

    /// SPLC's first half: B + p·WE (p clamped as GCVSPL clamps it; `stat[4]` set) into BWE and
    /// its LU factors; returns the p used.
    fn factor(&mut self, p: f64, eps: f64, el: f64) -> f64 {
        let (m, n) = (self.m, self.n);
        let mut dp = p;
        self.stat[4] = p;
        let pel = p * el;
        if pel < eps {
            dp = eps / el;
            self.stat[4] = 0.0;
        }
        if pel * eps > 1.0 {
            dp = 1.0 / (el * eps);
            self.stat[4] = dp;
        }
        for i in 1..=n {
            let km = -(m.min(i - 1));
            let kp = m.min(n - i);
            for l in km..=kp {
                let e = self.ei(l, i);
                self.bwe[e] = if l.abs() == m {
                    dp * self.we[e]
                } else {
                    self.b[self.bi(l, i)] + dp * self.we[e]
                };
            }
        }
        self.bandet();
        dp
    }

    /// BANDET: LU decomposition of the band matrix BWE in place, without pivoting.
    fn bandet(&mut self) {
        let (m, n) = (self.m, self.n);
        for i in 1..=n {
            let mut di = self.bwe[self.ei(0, i)];
            let mi = m.min(i - 1);
            if mi >= 1 {
                for k in 1..=mi {
                    di -= self.bwe[self.ei(-k, i)] * self.bwe[self.ei(k, i - k)];
                }
                let e = self.ei(0, i);
                self.bwe[e] = di;
            }
            let lm = m.min(n - i);
            if lm >= 1 {
                for l in 1..=lm {
                    let mut dl = self.bwe[self.ei(-l, i + l)];
                    let km = (m - l).min(i - 1);
                    if km >= 1 {
                        let mut du = self.bwe[self.ei(l, i)];
                        for k in 1..=km {
                            du -= self.bwe[self.ei(-k, i)] * self.bwe[self.ei(l + k, i - k)];
                            dl -= self.bwe[self.ei(-l - k, l + i)] * self.bwe[self.ei(k, i - k)];
                        }
                        let e = self.ei(l, i);
                        self.bwe[e] = du;
                    }
                    let e = self.ei(-l, i + l);
                    self.bwe[e] = dl / di;
                }
            }
        }
    }

    /// BANSOL: solves BWE·c = y with BANDET's factors for `nc` right-hand sides at once, in
    /// place: `c` holds y on entry and the solution on return, row by row (`c[i·nc + j]`: row
    /// `i` of column `j`). Each column sees GCVSPL's operations in GCVSPL's order (its
    /// M = 1 branch is the general one with one band).
    fn bansol(&self, c: &mut [f64], nc: usize) {
        let (m, n) = (self.m as usize, self.n as usize);
        let w = 2 * m + 1;
        // BWE(l, i) for 1-based row i.
        let e = |l: usize, sign: isize, i: usize| -> f64 {
            self.bwe[(m as isize + sign * l as isize) as usize + (i - 1) * w]
        };
        // Row i (1-based) of c, and the rows before (or after) it.
        for i in 2..=n {
            let (done, rest) = c.split_at_mut((i - 1) * nc);
            let row = &mut rest[..nc];
            for l in 1..=m.min(i - 1) {
                let f = e(l, -1, i);
                let other = &done[(i - 1 - l) * nc..(i - l) * nc];
                for (d, o) in row.iter_mut().zip(other) {
                    *d -= f * o;
                }
            }
        }
        let last = e(0, 1, n);
        c[(n - 1) * nc..].iter_mut().for_each(|v| *v /= last);
        for i in (1..n).rev() {
            let (head, done) = c.split_at_mut(i * nc);
            let row = &mut head[(i - 1) * nc..];
            for l in 1..=m.min(n - i) {
                let f = e(l, 1, i);
                let other = &done[(l - 1) * nc..l * nc];
                for (d, o) in row.iter_mut().zip(other) {
                    *d -= f * o;
                }
            }
            let pivot = e(0, 1, i);
            row.iter_mut().for_each(|v| *v /= pivot);
        }
    }

    /// TRINV: the central bands of BWE⁻¹ (in place) and trace(WE·BWE⁻¹).
    fn trinv(&mut self) -> f64 {
        let (m, n) = (self.m, self.n);
        let en = self.ei(0, n);
        self.bwe[en] = 1.0 / self.bwe[en];
        for i in (1..n).rev() {
            let mi = m.min(n - i);
            let mut dd = 1.0 / self.bwe[self.ei(0, i)];
            for k in 1..=mi {
                let a = self.ei(k, n);
                self.bwe[a] = self.bwe[self.ei(k, i)] * dd;
                let b = self.ei(-k, 1);
                self.bwe[b] = self.bwe[self.ei(-k, k + i)];
            }
            dd += dd;
            for j in (1..=mi).rev() {
                let mut du = 0.0;
                let mut dl = 0.0;
                for k in 1..=mi {
                    du -= self.bwe[self.ei(k, n)] * self.bwe[self.ei(j - k, i + k)];
                    dl -= self.bwe[self.ei(-k, 1)] * self.bwe[self.ei(k - j, i + j)];
                }
                let a = self.ei(j, i);
                self.bwe[a] = du;
                let b = self.ei(-j, j + i);
                self.bwe[b] = dl;
                dd -= self.bwe[self.ei(j, n)] * dl + self.bwe[self.ei(-j, 1)] * du;
            }
            let e = self.ei(0, i);
            self.bwe[e] = dd / 2.0;
        }
        let mut dd = 0.0;
        for i in 1..=n {
            let mn = -(m.min(i - 1));
            let mp = m.min(n - i);
            for k in mn..=mp {
                dd += self.we[self.ei(k, i)] * self.bwe[self.ei(-k, k + i)];
            }
        }
        for k in 1..=m {
            let a = self.ei(k, n);
            self.bwe[a] = 0.0;
            let b = self.ei(-k, 1);
            self.bwe[b] = 0.0;
        }
        dd
    }
}

/// Row `r` of the scratch `q` (one entry per column) and row `r − 1` before it.
fn rows(q: &mut [f64], nc: usize, r: usize) -> (&[f64], &mut [f64]) {
    let (before, from) = q.split_at_mut(r * nc);
    (&before[(r - 1) * nc..], &mut from[..nc])
}

/// SPLDER: the `ider`-th derivative at `t` of `nc = out.len()` splines on the knots `x`, into
/// `out`. `c` holds their coefficients row by row, `stride` apart (`c[i·stride + j]`:
/// coefficient `i` of spline `j`; for one spline, its coefficients with stride 1); `l` is the
/// interval guess, updated by `search`; `q` is scratch of `(2m + 1)·nc` (row 0 unused, as the
/// Fortran's Q(1..2M)).
///
/// GCVSPL's control flow and arithmetic, run once per call with each operation on Q applied to
/// every spline in turn: per spline the operations, their operands and their order are the
/// Fortran's, so each result is bit for bit what a call for that spline alone gives, and the
/// interval search and index bookkeeping are shared by all.
#[allow(clippy::too_many_arguments)]
fn splder(
    ider: isize,
    m: isize,
    n: isize,
    t: f64,
    x: &[f64],
    c: &[f64],
    stride: usize,
    l: &mut isize,
    q: &mut [f64],
    out: &mut [f64],
) {
    let nc = out.len();
    let m2 = 2 * m;
    let k = m2 - ider;
    if k < 1 {
        out.fill(0.0);
        return;
    }
    search(n, x, t, l);
    let l = *l;
    let xx = |i: isize| x[(i - 1) as usize];
    let row = |r: isize| r as usize * nc..(r as usize + 1) * nc;
    let tt = t;
    let (mp1, npm, m2m1, k1, nk) = (m + 1, n + m, m2 - 1, k - 1, n - k);
    let lk1 = l - k + 1;
    let mut jl = l + 1;
    let ju = l + m2;
    let mut ii = n - m2;
    let mut ml = -l;
    for j in jl..=ju {
        let r = row(j + ml);
        if j >= mp1 && j <= npm {
            let i = (j - m - 1) as usize;
            q[r].copy_from_slice(&c[i * stride..i * stride + nc]);
        } else {
            q[r].fill(0.0);
        }
    }
    if ider > 0 {
        jl -= m2;
        ml += m2;
        for i in 1..=ider {
            jl += 1;
            ii += 1;
            let j1 = jl.max(1);
            let j2 = l.min(ii);
            let mi = m2 - i;
            let mut j = j2 + 1;
            if j1 <= j2 {
                for _ in j1..=j2 {
                    j -= 1;
                    let d = xx(j + mi) - xx(j);
                    let (prev, cur) = rows(q, nc, (ml + j) as usize);
                    for (v, p) in cur.iter_mut().zip(prev) {
                        *v = (*v - p) / d;
                    }
                }
            }
            if jl >= 1 {
                continue;
            }
            let i1 = i + 1;
            let mut j = ml + 1;
            if i1 <= ml {
                for _ in i1..=ml {
                    j -= 1;
                    let (prev, cur) = rows(q, nc, j as usize);
                    for (v, p) in cur.iter_mut().zip(prev) {
                        *v = -p;
                    }
                }
            }
        }
        let shift = ider as usize * nc;
        q.copy_within(nc + shift..(k as usize + 1) * nc + shift, nc);
    }
    if k1 >= 1 {
        for i in 1..=k1 {
            let nki = nk + i;
            let mut ir = k;
            let mut jj = l;
            let ki = k - i;
            let nki1 = nki + 1;
            if l >= nki1 {
                for _ in nki1..=l {
                    let w = tt - xx(jj);
                    let (prev, cur) = rows(q, nc, ir as usize);
                    for (v, p) in cur.iter_mut().zip(prev) {
                        *v = p + w * *v;
                    }
                    jj -= 1;
                    ir -= 1;
                }
            }
            let lk1i = lk1 + i;
            let j1 = lk1i.max(1);
            let j2 = l.min(nki);
            if j1 <= j2 {
                for _ in j1..=j2 {
                    let xjki = xx(jj + ki);
                    let (u, d) = (xjki - tt, xjki - xx(jj));
                    let (prev, cur) = rows(q, nc, ir as usize);
                    for (v, p) in cur.iter_mut().zip(prev) {
                        let z = *v;
                        *v = z + u * (p - z) / d;
                    }
                    ir -= 1;
                    jj -= 1;
                }
            }
            if lk1i <= 0 {
                let mut jj = ki;
                for _ in 1..=(1 - lk1i) {
                    let w = xx(jj) - tt;
                    let (prev, cur) = rows(q, nc, ir as usize);
                    for (v, p) in cur.iter_mut().zip(prev) {
                        *v += w * p;
                    }
                    jj -= 1;
                    ir -= 1;
                }
            }
        }
    }
    out.copy_from_slice(&q[row(k)]);
    if ider > 0 {
        for j in k..=m2m1 {
            let f = j as f64;
            out.iter_mut().for_each(|z| *z *= f);
        }
    }
}

/// SEARCH: the interval `l` with x(l) ≤ t < x(l+1) (0 below the first knot, n at or above the last).
fn search(n: isize, x: &[f64], t: f64, l: &mut isize) {
    let xx = |i: isize| x[(i - 1) as usize];
    if t < xx(1) {
        *l = 0;
        return;
    }
    if t >= xx(n) {
        *l = n;
        return;
    }
    *l = (*l).max(1);
    if *l >= n {
        *l = n - 1;
    }
    let (mut il, mut iu);
    if t >= xx(*l) {
        // L5
        if t < xx(*l + 1) {
            return;
        }
        *l += 1;
        if t < xx(*l + 1) {
            return;
        }
        il = *l + 1;
        iu = n;
    } else {
        *l -= 1;
        if t >= xx(*l) {
            return;
        }
        il = 1;
        iu = *l;
    }
    // L4 with the L3 branch folded in.
    loop {
        *l = (il + iu) / 2;
        if iu - il <= 1 {
            return;
        }
        if t < xx(*l) {
            iu = *l;
        } else {
            il = *l;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A set's fit and evaluation are each column's alone, bit for bit: every degree, both
    /// fits, at knots, between knots and at the ends, every derivative order, more columns
    /// than one pass of the scratch holds; and `select` keeps the columns' splines.
    #[test]
    fn a_set_is_its_columns_bit_for_bit() {
        let n = 23;
        let x: Vec<f64> = (0..n)
            .map(|i| 0.1 * i as f64 + 0.003 * ((i * 7) % 5) as f64)
            .collect();
        let columns: Vec<Vec<f64>> = (0..SET_CHUNK + 5)
            .map(|j| {
                x.iter()
                    .map(|&t| (3.0 * t + j as f64).sin() * (1.0 + j as f64))
                    .collect()
            })
            .collect();
        let mut ts: Vec<f64> = x.clone();
        ts.extend(x.windows(2).map(|w| 0.3 * w[0] + 0.7 * w[1]));
        for degree in [1, 3, 5, 7] {
            for how in [SplineFit::Direct, SplineFit::OpenSimSearch] {
                let set = GcvSplineSet::interpolating(degree, &x, &columns, how).unwrap();
                let alone: Vec<GcvSpline> = columns
                    .iter()
                    .map(|c| GcvSpline::interpolating_with(degree, &x, c, how).unwrap())
                    .collect();
                assert_eq!(
                    set.splines(),
                    alone,
                    "degree {degree}, {how:?}: coefficients"
                );
                let picked = set.select(&[4, 0, SET_CHUNK + 2]);
                let mut out = vec![0.0; set.len()];
                let mut three = [0.0; 3];
                for order in 0..=degree + 1 {
                    for &t in &ts {
                        set.derivatives_into(order, t, &mut out).unwrap();
                        picked.derivatives_into(order, t, &mut three).unwrap();
                        for (j, s) in alone.iter().enumerate() {
                            let v = s.derivative(order, t).unwrap();
                            assert_eq!(out[j].to_bits(), v.to_bits(), "{degree} {order} {t} {j}");
                        }
                        assert_eq!(three, [out[4], out[0], out[SET_CHUNK + 2]]);
                    }
                }
                assert!(set.derivatives_into(0, x[n - 1] + 1e-9, &mut out).is_err());
                assert!(set.derivatives_into(0, 0.5, &mut three).is_err());
            }
        }
    }
}
