//! Smooth trajectories with exact derivatives: Fourier series fitted by least squares (the
//! thesis's input curves) and cubic splines (interpolating or smoothing) for non-periodic motions.
//!
//! # Fourier series (thesis Appendix C)
//!
//! The thesis fits every normal-gait joint angle and joint moment over one normalised gait
//! cycle with Mathematica's `Fit[data, CurveParams, t]`, where
//! `CurveParams = {1, Sin[2πt], …, Sin[10πt], Cos[2πt], …, Cos[10πt]}`: a constant plus
//! sines and cosines of `2πkt/T`, `k = 1..5`, `T = 1` (Appendix C). `Fit` is linear least
//! squares; [`FourierSeries::fit`] does the same with nalgebra's SVD, for any period and number
//! of harmonics. The thesis then shifts the curves in time: the stance side is `f(t + 0.1)` and
//! the swing side `f(t + 0.6)` (`HAST = HA /. t -> t + 0.1`, `HASW = HA /. t -> t + 0.6`), and
//! combines them (`KFST = (KF − HF) /. t -> t + 0.1`, `HFST = −HF /. …`); see
//! [`FourierSeries::shifted`], [`FourierSeries::scaled`], [`FourierSeries::combine`]. Shifting is
//! done by rotating each harmonic's coefficient pair, so it is exact (to rounding).
//!
//! # Cubic splines
//!
//! [`CubicSpline::interpolate`] builds the interpolating cubic spline with natural, clamped or
//! not-a-knot ends. [`CubicSpline::smoothing`] builds the cubic smoothing spline of Reinsch
//! (1967), in the formulation of Green & Silverman, *Nonparametric Regression and Generalized
//! Linear Models* (1994), §2.3: it minimises `Σ wᵢ (yᵢ − g(xᵢ))² + λ ∫ g''(x)² dx` over all
//! functions, and the minimiser is a natural cubic spline with knots at the data.

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;
use thiserror::Error;

/// The thesis's time shift of the stance-side curves on the 1 s normalised cycle (Appendix C:
/// `HAST = HA /. t -> t + 0.1`), for [`FourierSeries::shifted`].
pub const STANCE_SHIFT: f64 = 0.1;
/// The thesis's time shift of the swing-side curves (Appendix C: `HASW = HA /. t -> t + 0.6`).
pub const SWING_SHIFT: f64 = 0.6;
/// The thesis's number of harmonics (`CurveParams` has `sin`/`cos` of `2πkt`, `k = 1..5`).
pub const THESIS_HARMONICS: usize = 5;

/// Errors of the trajectory fits.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    /// Fewer samples than the fit needs.
    #[error("{fit} needs at least {needed} samples, got {got}")]
    TooFewSamples {
        /// Which fit.
        fit: &'static str,
        /// Samples needed.
        needed: usize,
        /// Samples given.
        got: usize,
    },
    /// Times and values (or weights) have different lengths.
    #[error("length mismatch: {times} times but {values} {what}")]
    LengthMismatch {
        /// Number of times.
        times: usize,
        /// Number of the other items.
        values: usize,
        /// What the other items are ("values", "weights").
        what: &'static str,
    },
    /// A time, value or weight is NaN or infinite.
    #[error("sample {index} is not finite (t = {t}, value = {value})")]
    NonFinite {
        /// Index of the sample.
        index: usize,
        /// Its time.
        t: f64,
        /// Its value (or weight).
        value: f64,
    },
    /// Times must increase strictly.
    #[error("times must increase strictly: t[{index}] = {t} follows t[{}] = {previous}", index - 1)]
    NonIncreasingTime {
        /// Index of the offending time.
        index: usize,
        /// The offending time.
        t: f64,
        /// The time before it.
        previous: f64,
    },
    /// The sample times do not determine all coefficients (for example, every sample at the
    /// same phase of the period).
    #[error("the samples determine only {rank} of the {needed} Fourier coefficients")]
    RankDeficient {
        /// Numerical rank of the design matrix.
        rank: usize,
        /// Number of coefficients.
        needed: usize,
    },
    /// A parameter is out of range (period, smoothing parameter, weights, lengths).
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
}

fn check_samples(times: &[f64], values: &[f64]) -> Result<(), TrajectoryError> {
    if times.len() != values.len() {
        return Err(TrajectoryError::LengthMismatch {
            times: times.len(),
            values: values.len(),
            what: "values",
        });
    }
    for (index, (&t, &value)) in times.iter().zip(values).enumerate() {
        if !t.is_finite() || !value.is_finite() {
            return Err(TrajectoryError::NonFinite { index, t, value });
        }
        // Both finite here, so `<=` is the negation of `>`.
        if index > 0 && t <= times[index - 1] {
            return Err(TrajectoryError::NonIncreasingTime {
                index,
                t,
                previous: times[index - 1],
            });
        }
    }
    Ok(())
}

/// `cos(kωt)`, `sin(kωt)` for `k = 1..=K` by the angle-addition recurrence, into `c`, `s`.
fn harmonics_at(omega: f64, t: f64, c: &mut [f64], s: &mut [f64]) {
    let (s1, c1) = (omega * t).sin_cos();
    let (mut ck, mut sk) = (1.0, 0.0);
    for (ci, si) in c.iter_mut().zip(s.iter_mut()) {
        let cn = ck * c1 - sk * s1;
        let sn = sk * c1 + ck * s1;
        ck = cn;
        sk = sn;
        *ci = ck;
        *si = sk;
    }
}

/// A truncated Fourier series
/// `f(t) = a₀ + Σ_{k=1..K} [aₖ cos(2πkt/T) + bₖ sin(2πkt/T)]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierSeries {
    period: f64,
    a0: f64,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl FourierSeries {
    /// A series from its coefficients (`cos[k−1] = aₖ`, `sin[k−1] = bₖ`).
    pub fn new(
        period: f64,
        a0: f64,
        cos: Vec<f64>,
        sin: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        if !(period > 0.0 && period.is_finite()) {
            return Err(TrajectoryError::InvalidParameter(format!(
                "period {period} must be positive and finite"
            )));
        }
        if cos.len() != sin.len() {
            return Err(TrajectoryError::InvalidParameter(format!(
                "{} cosine but {} sine coefficients",
                cos.len(),
                sin.len()
            )));
        }
        if !a0.is_finite() || cos.iter().chain(&sin).any(|x| !x.is_finite()) {
            return Err(TrajectoryError::InvalidParameter(
                "Fourier coefficients must be finite".into(),
            ));
        }
        Ok(Self {
            period,
            a0,
            cos,
            sin,
        })
    }

    /// Least-squares fit of `harmonics` harmonics of period `period` to samples `(times, values)`
    /// (the thesis's `Fit[data, CurveParams, t]` with `harmonics = 5`, `period = 1`).
    ///
    /// Needs at least `2·harmonics + 1` samples, strictly increasing finite times, finite values,
    /// and sample phases that determine every coefficient.
    pub fn fit(
        times: &[f64],
        values: &[f64],
        period: f64,
        harmonics: usize,
    ) -> Result<Self, TrajectoryError> {
        if !(period > 0.0 && period.is_finite()) {
            return Err(TrajectoryError::InvalidParameter(format!(
                "period {period} must be positive and finite"
            )));
        }
        check_samples(times, values)?;
        let p = 2 * harmonics + 1;
        if times.len() < p {
            return Err(TrajectoryError::TooFewSamples {
                fit: "Fourier fit",
                needed: p,
                got: times.len(),
            });
        }
        let m = times.len();
        let omega = 2.0 * PI / period;
        let mut a = DMatrix::<f64>::zeros(m, p);
        let mut c = vec![0.0; harmonics];
        let mut s = vec![0.0; harmonics];
        for (i, &t) in times.iter().enumerate() {
            harmonics_at(omega, t, &mut c, &mut s);
            a[(i, 0)] = 1.0;
            for k in 0..harmonics {
                a[(i, 1 + k)] = c[k];
                a[(i, 1 + harmonics + k)] = s[k];
            }
        }
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        // A fit this ill-conditioned (σ_min/σ_max < 1e-10) would turn rounding into
        // coefficients: call it rank deficient.
        let tol = 1e-10 * smax;
        let rank = svd.singular_values.iter().filter(|&&x| x > tol).count();
        if rank < p {
            return Err(TrajectoryError::RankDeficient { rank, needed: p });
        }
        let b = DVector::from_column_slice(values);
        let x = svd
            .solve(&b, tol)
            .map_err(|e| TrajectoryError::InvalidParameter(format!("SVD solve failed: {e}")))?;
        Ok(Self {
            period,
            a0: x[0],
            cos: x.rows(1, harmonics).iter().copied().collect(),
            sin: x.rows(1 + harmonics, harmonics).iter().copied().collect(),
        })
    }

    /// Period `T`.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Number of harmonics `K`.
    pub fn harmonics(&self) -> usize {
        self.cos.len()
    }

    /// Constant term `a₀` (the mean over a period).
    pub fn constant(&self) -> f64 {
        self.a0
    }

    /// Cosine coefficients `a₁..a_K`.
    pub fn cos_coefficients(&self) -> &[f64] {
        &self.cos
    }

    /// Sine coefficients `b₁..b_K`.
    pub fn sin_coefficients(&self) -> &[f64] {
        &self.sin
    }

    /// Value, first and second derivative at `t`, exact (term-by-term derivatives).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let omega = 2.0 * PI / self.period;
        let (s1, c1) = (omega * t).sin_cos();
        let (mut ck, mut sk) = (1.0, 0.0);
        let (mut f, mut df, mut ddf) = (self.a0, 0.0, 0.0);
        for (k, (&a, &b)) in self.cos.iter().zip(&self.sin).enumerate() {
            let cn = ck * c1 - sk * s1;
            sk = sk * c1 + ck * s1;
            ck = cn;
            let w = omega * (k + 1) as f64;
            f += a * ck + b * sk;
            df += w * (b * ck - a * sk);
            ddf -= w * w * (a * ck + b * sk);
        }
        (f, df, ddf)
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// First derivative at `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval(t).1
    }

    /// Second derivative at `t`.
    pub fn second_derivative(&self, t: f64) -> f64 {
        self.eval(t).2
    }

    /// The series `g(t) = f(t + shift)` (the thesis's `f /. t -> t + shift`: `+0.1` for the
    /// stance side, `+0.6` for the swing side of the 1 s cycle). Exact: each harmonic's pair is
    /// rotated by `kω·shift`.
    pub fn shifted(&self, shift: f64) -> Self {
        let omega = 2.0 * PI / self.period;
        let mut cos = self.cos.clone();
        let mut sin = self.sin.clone();
        for k in 0..cos.len() {
            // a cos(w(t+s)) + b sin(w(t+s)) = (a cos ws + b sin ws) cos wt + (b cos ws − a sin ws) sin wt
            let phase = (omega * (k + 1) as f64 * (shift % self.period)).sin_cos();
            let (sp, cp) = phase;
            let (a, b) = (self.cos[k], self.sin[k]);
            cos[k] = a * cp + b * sp;
            sin[k] = b * cp - a * sp;
        }
        Self {
            period: self.period,
            a0: self.a0,
            cos,
            sin,
        }
    }

    /// The series `c·f(t)` (e.g. `c = −1` for the thesis's sign flips, or the body mass for
    /// moments given in N·m/kg).
    pub fn scaled(&self, c: f64) -> Self {
        Self {
            period: self.period,
            a0: c * self.a0,
            cos: self.cos.iter().map(|x| c * x).collect(),
            sin: self.sin.iter().map(|x| c * x).collect(),
        }
    }

    /// The series `a·self + b·other` (e.g. the thesis's `KF − HF`). Both must have the same
    /// period; the result has the larger number of harmonics.
    pub fn combine(&self, a: f64, other: &Self, b: f64) -> Result<Self, TrajectoryError> {
        if (self.period - other.period).abs() > 1e-12 * self.period {
            return Err(TrajectoryError::InvalidParameter(format!(
                "cannot combine series of periods {} and {}",
                self.period, other.period
            )));
        }
        let k = self.harmonics().max(other.harmonics());
        let get = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        Ok(Self {
            period: self.period,
            a0: a * self.a0 + b * other.a0,
            cos: (0..k)
                .map(|i| a * get(&self.cos, i) + b * get(&other.cos, i))
                .collect(),
            sin: (0..k)
                .map(|i| a * get(&self.sin, i) + b * get(&other.sin, i))
                .collect(),
        })
    }

    /// Root-mean-square of `value(tᵢ) − yᵢ` over the samples (lengths must match).
    pub fn rms_error(&self, times: &[f64], values: &[f64]) -> Result<f64, TrajectoryError> {
        check_samples(times, values)?;
        if times.is_empty() {
            return Err(TrajectoryError::TooFewSamples {
                fit: "RMS error",
                needed: 1,
                got: 0,
            });
        }
        let s: f64 = times
            .iter()
            .zip(values)
            .map(|(&t, &y)| (self.value(t) - y).powi(2))
            .sum();
        Ok((s / times.len() as f64).sqrt())
    }
}

/// Many Fourier series of one period, evaluated together (the sines and cosines are computed
/// once per time): the path for a dynamics right-hand side that needs every joint's prescribed
/// `q, q̇, q̈` at each `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierSet {
    period: f64,
    harmonics: usize,
    /// Row `j`: `[a₀, a₁..a_K, b₁..b_K]` of series `j`.
    coeffs: DMatrix<f64>,
    c: Vec<f64>,
    s: Vec<f64>,
}

impl FourierSet {
    /// Collects series of the same period (fewer harmonics are padded with zeros).
    pub fn new(series: &[FourierSeries]) -> Result<Self, TrajectoryError> {
        let first = series.first().ok_or_else(|| {
            TrajectoryError::InvalidParameter("a Fourier set needs at least one series".into())
        })?;
        let period = first.period;
        let k = series.iter().map(|s| s.harmonics()).max().unwrap_or(0);
        let mut coeffs = DMatrix::zeros(series.len(), 2 * k + 1);
        for (j, s) in series.iter().enumerate() {
            if (s.period - period).abs() > 1e-12 * period {
                return Err(TrajectoryError::InvalidParameter(format!(
                    "series {j} has period {} but series 0 has {period}",
                    s.period
                )));
            }
            coeffs[(j, 0)] = s.a0;
            for i in 0..s.harmonics() {
                coeffs[(j, 1 + i)] = s.cos[i];
                coeffs[(j, 1 + k + i)] = s.sin[i];
            }
        }
        Ok(Self {
            period,
            harmonics: k,
            coeffs,
            c: vec![0.0; k],
            s: vec![0.0; k],
        })
    }

    /// Fits one series per column of `columns` (all sampled at `times`).
    pub fn fit(
        times: &[f64],
        columns: &[&[f64]],
        period: f64,
        harmonics: usize,
    ) -> Result<Self, TrajectoryError> {
        let series = columns
            .iter()
            .map(|c| FourierSeries::fit(times, c, period, harmonics))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(&series)
    }

    /// Number of series.
    pub fn len(&self) -> usize {
        self.coeffs.nrows()
    }

    /// Whether the set is empty (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.coeffs.nrows() == 0
    }

    /// Series `j` as a [`FourierSeries`] (`None` if out of range).
    pub fn series(&self, j: usize) -> Option<FourierSeries> {
        if j >= self.len() {
            return None;
        }
        let k = self.harmonics;
        let row = self.coeffs.row(j);
        Some(FourierSeries {
            period: self.period,
            a0: row[0],
            cos: (0..k).map(|i| row[1 + i]).collect(),
            sin: (0..k).map(|i| row[1 + k + i]).collect(),
        })
    }

    /// Values, first and second derivatives of every series at `t`, written into `q`, `qd`,
    /// `qdd` (each of length [`FourierSet::len`]). No allocation.
    pub fn eval_into(
        &mut self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), TrajectoryError> {
        let n = self.len();
        if q.len() != n || qd.len() != n || qdd.len() != n {
            return Err(TrajectoryError::InvalidParameter(format!(
                "output lengths {}, {}, {} must all equal the number of series {n}",
                q.len(),
                qd.len(),
                qdd.len()
            )));
        }
        let omega = 2.0 * PI / self.period;
        let k = self.harmonics;
        harmonics_at(omega, t, &mut self.c, &mut self.s);
        for j in 0..n {
            let (mut f, mut df, mut ddf) = (self.coeffs[(j, 0)], 0.0, 0.0);
            for i in 0..k {
                let (a, b) = (self.coeffs[(j, 1 + i)], self.coeffs[(j, 1 + k + i)]);
                let w = omega * (i + 1) as f64;
                let (ci, si) = (self.c[i], self.s[i]);
                f += a * ci + b * si;
                df += w * (b * ci - a * si);
                ddf -= w * w * (a * ci + b * si);
            }
            q[j] = f;
            qd[j] = df;
            qdd[j] = ddf;
        }
        Ok(())
    }
}

/// End conditions of an interpolating cubic spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplineEnd {
    /// Zero second derivative at both ends (needs ≥ 2 points).
    Natural,
    /// Given first derivatives at the first and last point (needs ≥ 2 points).
    Clamped(f64, f64),
    /// Continuous third derivative at the second and second-to-last knots (needs ≥ 4 points);
    /// reproduces any cubic exactly.
    NotAKnot,
}

/// A piecewise cubic `g(x) = aᵢ + bᵢ dx + cᵢ dx² + dᵢ dx³`, `dx = x − xᵢ` on `[xᵢ, xᵢ₊₁]`, twice
/// continuously differentiable. Outside `[x₀, x_{n−1}]` the end pieces are extended.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    /// Per interval: `[a, b, c, d]`.
    poly: Vec<[f64; 4]>,
}

/// Solves a tridiagonal system (Thomas algorithm; the callers' systems are diagonally
/// dominant). `sub[0]` and `sup[n−1]` are unused.
fn solve_tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut beta = diag[0];
    rhs[0] /= beta;
    for i in 1..n {
        c[i - 1] = sup[i - 1] / beta;
        beta = diag[i] - sub[i] * c[i - 1];
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / beta;
    }
    for i in (0..n.saturating_sub(1)).rev() {
        rhs[i] -= c[i] * rhs[i + 1];
    }
}

impl CubicSpline {
    /// From knot values `g` and knot second derivatives `m`.
    fn from_second_derivatives(x: &[f64], g: &[f64], m: &[f64]) -> Self {
        let poly = (0..x.len() - 1)
            .map(|i| {
                let h = x[i + 1] - x[i];
                [
                    g[i],
                    (g[i + 1] - g[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0,
                    m[i] / 2.0,
                    (m[i + 1] - m[i]) / (6.0 * h),
                ]
            })
            .collect();
        Self {
            x: x.to_vec(),
            poly,
        }
    }

    /// The interpolating cubic spline through `(x, y)` with the given end conditions.
    pub fn interpolate(x: &[f64], y: &[f64], end: SplineEnd) -> Result<Self, TrajectoryError> {
        check_samples(x, y)?;
        let n = x.len();
        let needed = if end == SplineEnd::NotAKnot { 4 } else { 2 };
        if n < needed {
            return Err(TrajectoryError::TooFewSamples {
                fit: "cubic spline interpolation",
                needed,
                got: n,
            });
        }
        if let SplineEnd::Clamped(d0, d1) = end {
            if !d0.is_finite() || !d1.is_finite() {
                return Err(TrajectoryError::InvalidParameter(format!(
                    "clamped end slopes {d0}, {d1} must be finite"
                )));
            }
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let delta: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        // Continuity of g' at interior knots:
        // h_{i−1} m_{i−1} + 2(h_{i−1} + h_i) m_i + h_i m_{i+1} = 6(δ_i − δ_{i−1}).
        let mut sub = vec![0.0; n];
        let mut diag = vec![0.0; n];
        let mut sup = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        for i in 1..n - 1 {
            sub[i] = h[i - 1];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            sup[i] = h[i];
            rhs[i] = 6.0 * (delta[i] - delta[i - 1]);
        }
        let m = match end {
            SplineEnd::Natural => {
                diag[0] = 1.0;
                diag[n - 1] = 1.0;
                solve_tridiagonal(&sub, &diag, &sup, &mut rhs);
                rhs
            }
            SplineEnd::Clamped(d0, d1) => {
                diag[0] = 2.0 * h[0];
                sup[0] = h[0];
                rhs[0] = 6.0 * (delta[0] - d0);
                sub[n - 1] = h[n - 2];
                diag[n - 1] = 2.0 * h[n - 2];
                rhs[n - 1] = 6.0 * (d1 - delta[n - 2]);
                solve_tridiagonal(&sub, &diag, &sup, &mut rhs);
                rhs
            }
            SplineEnd::NotAKnot => {
                // Eliminate m₀ = ((h₀+h₁)m₁ − h₀m₂)/h₁ and the symmetric m_{n−1} from the first
                // and last interior equations: the reduced system on m₁..m_{n−2} stays
                // tridiagonal and diagonally dominant.
                let (h0, h1) = (h[0], h[1]);
                let (ha, hb) = (h[n - 3], h[n - 2]);
                let mut sub_r = sub[1..n - 1].to_vec();
                let mut diag_r = diag[1..n - 1].to_vec();
                let mut sup_r = sup[1..n - 1].to_vec();
                let mut rhs_r = rhs[1..n - 1].to_vec();
                let p = n - 2;
                diag_r[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
                sup_r[0] = (h1 * h1 - h0 * h0) / h1;
                diag_r[p - 1] = (ha + hb) * (2.0 * ha + hb) / ha;
                sub_r[p - 1] = (ha * ha - hb * hb) / ha;
                sub_r[0] = 0.0;
                solve_tridiagonal(&sub_r, &diag_r, &sup_r, &mut rhs_r);
                let mut m = vec![0.0; n];
                m[1..n - 1].copy_from_slice(&rhs_r);
                m[0] = ((h0 + h1) * m[1] - h0 * m[2]) / h1;
                m[n - 1] = ((ha + hb) * m[n - 2] - hb * m[n - 3]) / ha;
                m
            }
        };
        Ok(Self::from_second_derivatives(x, y, &m))
    }

    /// The cubic smoothing spline (Reinsch): minimises `Σ wᵢ (yᵢ − g(xᵢ))² + λ ∫ g''² dx`.
    ///
    /// `lambda ≥ 0` has units of `x³` (for unit weights); `lambda = 0` gives the natural
    /// interpolating spline, `lambda → ∞` the weighted least-squares straight line. For samples
    /// every `Δx`, the spline acts like a low-pass filter with gain `1/(1 + λ·Δx·ω⁴)` far from the
    /// ends (Silverman 1984's equivalent kernel), so [`CubicSpline::lambda_for_cutoff`] picks `λ`
    /// for a half-gain frequency. `weights` (default all 1) must be positive and finite.
    /// Green & Silverman (1994) §2.3.3: `(R + λQᵀW⁻¹Q)γ = Qᵀy`, `g = y − λW⁻¹Qγ`.
    pub fn smoothing(
        x: &[f64],
        y: &[f64],
        lambda: f64,
        weights: Option<&[f64]>,
    ) -> Result<Self, TrajectoryError> {
        check_samples(x, y)?;
        let n = x.len();
        if n < 3 {
            return Err(TrajectoryError::TooFewSamples {
                fit: "smoothing spline",
                needed: 3,
                got: n,
            });
        }
        if !(lambda >= 0.0 && lambda.is_finite()) {
            return Err(TrajectoryError::InvalidParameter(format!(
                "smoothing parameter {lambda} must be finite and non-negative"
            )));
        }
        let ones;
        let w = match weights {
            Some(w) => {
                if w.len() != n {
                    return Err(TrajectoryError::LengthMismatch {
                        times: n,
                        values: w.len(),
                        what: "weights",
                    });
                }
                if let Some(i) = w.iter().position(|&wi| !(wi > 0.0 && wi.is_finite())) {
                    return Err(TrajectoryError::InvalidParameter(format!(
                        "weight {i} = {} must be positive and finite",
                        w[i]
                    )));
                }
                w
            }
            None => {
                ones = vec![1.0; n];
                &ones[..]
            }
        };
        let h: Vec<f64> = x.windows(2).map(|v| v[1] - v[0]).collect();
        let p = n - 2;
        // Column j of Q (interior knot j+1) has entries at rows j, j+1, j+2.
        let q = |j: usize| [1.0 / h[j], -1.0 / h[j] - 1.0 / h[j + 1], 1.0 / h[j + 1]];
        // Symmetric pentadiagonal M = R + λ QᵀW⁻¹Q, stored as band[j] = [M_jj, M_j,j+1, M_j,j+2].
        let mut band = vec![[0.0f64; 3]; p];
        for j in 0..p {
            let qj = q(j);
            band[j][0] = (h[j] + h[j + 1]) / 3.0;
            if j + 1 < p {
                band[j][1] = h[j + 1] / 6.0;
            }
            for d in 0..3 {
                if j + d >= p {
                    break;
                }
                let qk = q(j + d);
                // Rows shared by columns j and j+d: j+d ..= j+2.
                let mut s = 0.0;
                for r in (j + d)..=(j + 2) {
                    s += qj[r - j] * qk[r - j - d] / w[r];
                }
                band[j][d] += lambda * s;
            }
        }
        let mut rhs: Vec<f64> = (0..p)
            .map(|j| (y[j + 2] - y[j + 1]) / h[j + 1] - (y[j + 1] - y[j]) / h[j])
            .collect();
        // Banded LDLᵀ (M is symmetric positive definite: R is, QᵀW⁻¹Q is semidefinite).
        let mut dg = vec![0.0; p];
        let mut l1 = vec![0.0; p]; // L[j][j−1]
        let mut l2 = vec![0.0; p]; // L[j][j−2]
        for j in 0..p {
            let mut dj = band[j][0];
            if j >= 1 {
                dj -= l1[j] * l1[j] * dg[j - 1];
            }
            if j >= 2 {
                dj -= l2[j] * l2[j] * dg[j - 2];
            }
            dg[j] = dj;
            if j + 1 < p {
                let mut v = band[j][1];
                if j >= 1 {
                    v -= l2[j + 1] * l1[j] * dg[j - 1];
                }
                l1[j + 1] = v / dj;
            }
            if j + 2 < p {
                l2[j + 2] = band[j][2] / dj;
            }
        }
        for j in 0..p {
            if j >= 1 {
                rhs[j] -= l1[j] * rhs[j - 1];
            }
            if j >= 2 {
                rhs[j] -= l2[j] * rhs[j - 2];
            }
        }
        for j in 0..p {
            rhs[j] /= dg[j];
        }
        for j in (0..p).rev() {
            if j + 1 < p {
                rhs[j] -= l1[j + 1] * rhs[j + 1];
            }
            if j + 2 < p {
                rhs[j] -= l2[j + 2] * rhs[j + 2];
            }
        }
        let gamma = rhs;
        // g = y − λ W⁻¹ Q γ.
        let mut g = y.to_vec();
        for (j, &gj) in gamma.iter().enumerate() {
            let qj = q(j);
            for r in 0..3 {
                g[j + r] -= lambda * qj[r] * gj / w[j + r];
            }
        }
        let mut m = vec![0.0; n];
        m[1..n - 1].copy_from_slice(&gamma);
        Ok(Self::from_second_derivatives(x, &g, &m))
    }

    /// Smoothing parameter giving half gain at frequency `cutoff_hz` for samples every `dt`
    /// (unit weights, far from the ends, `f_c ≪ 1/dt`): `λ = 1 / (dt·(2π f_c)⁴)`.
    ///
    /// Why: the sum `Σ (yᵢ − gᵢ)²` approximates `(1/dt)∫(y − g)²`, so the Euler–Lagrange
    /// equation is `g − y + λ·dt·g'''' = 0`, whose transfer function is `1/(1 + λ·dt·ω⁴)`.
    pub fn lambda_for_cutoff(dt: f64, cutoff_hz: f64) -> f64 {
        1.0 / (dt * (2.0 * PI * cutoff_hz).powi(4))
    }

    /// Knots (the sample times).
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// Value, first and second derivative at `t` (exact derivatives of the piecewise cubic).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        // Interval i with x[i] ≤ t < x[i+1], clamped to the end pieces.
        let i = self
            .x
            .partition_point(|&xi| xi <= t)
            .saturating_sub(1)
            .min(self.poly.len() - 1);
        let [a, b, c, d] = self.poly[i];
        let dx = t - self.x[i];
        (
            a + dx * (b + dx * (c + dx * d)),
            b + dx * (2.0 * c + 3.0 * d * dx),
            2.0 * c + 6.0 * d * dx,
        )
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// First derivative at `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval(t).1
    }

    /// Second derivative at `t`.
    pub fn second_derivative(&self, t: f64) -> f64 {
        self.eval(t).2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A known trig polynomial of period 1.2 with 3 harmonics.
    fn known() -> FourierSeries {
        FourierSeries::new(1.2, 0.7, vec![1.5, -0.3, 0.05], vec![-0.8, 0.25, 0.1]).unwrap()
    }

    #[test]
    fn fit_reproduces_trig_polynomial() {
        let f = known();
        let t: Vec<f64> = (0..40).map(|i| 0.013 + 0.031 * i as f64).collect();
        let y: Vec<f64> = t.iter().map(|&t| f.value(t)).collect();
        let g = FourierSeries::fit(&t, &y, 1.2, 3).unwrap();
        assert!((g.constant() - 0.7).abs() < 1e-12);
        for k in 0..3 {
            assert!((g.cos_coefficients()[k] - f.cos_coefficients()[k]).abs() < 1e-12);
            assert!((g.sin_coefficients()[k] - f.sin_coefficients()[k]).abs() < 1e-12);
        }
        // Extra harmonics come out zero.
        let g5 = FourierSeries::fit(&t, &y, 1.2, 5).unwrap();
        assert!(g5.cos_coefficients()[3..].iter().all(|c| c.abs() < 1e-12));
        assert!(g5.sin_coefficients()[3..].iter().all(|c| c.abs() < 1e-12));
    }

    #[test]
    fn derivatives_are_exact() {
        let f = FourierSeries::new(2.0, 1.0, vec![0.0, 3.0], vec![2.0, 0.0]).unwrap();
        // f = 1 + 2 sin(πt) + 3 cos(2πt)
        for &t in &[0.0, 0.37, 1.1, -2.4] {
            let (v, d, dd) = f.eval(t);
            let w = PI;
            let ev = 1.0 + 2.0 * (w * t).sin() + 3.0 * (2.0 * w * t).cos();
            let ed = 2.0 * w * (w * t).cos() - 6.0 * w * (2.0 * w * t).sin();
            let edd = -2.0 * w * w * (w * t).sin() - 12.0 * w * w * (2.0 * w * t).cos();
            assert!((v - ev).abs() < 1e-12 && (d - ed).abs() < 1e-11 && (dd - edd).abs() < 1e-10);
        }
    }

    #[test]
    fn shift_is_exact() {
        let f = known();
        let g = f.shifted(0.6);
        for &t in &[0.0, 0.25, 0.9, 3.3] {
            let (a, b, c) = g.eval(t);
            let (x, y, z) = f.eval(t + 0.6);
            assert!((a - x).abs() < 1e-12 && (b - y).abs() < 1e-11 && (c - z).abs() < 1e-10);
        }
    }

    #[test]
    fn too_few_and_degenerate_samples() {
        let t = [0.0, 0.1, 0.2];
        let y = [1.0, 2.0, 3.0];
        assert!(matches!(
            FourierSeries::fit(&t, &y, 1.0, 5),
            Err(TrajectoryError::TooFewSamples {
                needed: 11,
                got: 3,
                ..
            })
        ));
        // Every sample at the same phase (integer multiples of the period).
        let t: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let y = vec![1.0; 20];
        assert!(matches!(
            FourierSeries::fit(&t, &y, 1.0, 2),
            Err(TrajectoryError::RankDeficient { rank: 1, needed: 5 })
        ));
    }
    /// `cycle` of data/normal_gait_angles.csv (OpenSim subject01_walk1, 76 rows).
    const CYCLE: [f64; 76] = [
        -0.012151, 0.001380, 0.014912, 0.028443, 0.041975, 0.055506, 0.069037, 0.082569, 0.096100,
        0.109632, 0.123163, 0.136695, 0.150226, 0.163757, 0.177289, 0.190820, 0.204352, 0.217883,
        0.231415, 0.244946, 0.258477, 0.272009, 0.285540, 0.299072, 0.312603, 0.326135, 0.339666,
        0.353197, 0.366729, 0.380260, 0.393792, 0.407323, 0.420855, 0.434386, 0.447918, 0.461449,
        0.474980, 0.488512, 0.502043, 0.515575, 0.529106, 0.542638, 0.556169, 0.569700, 0.583232,
        0.596763, 0.610295, 0.623826, 0.637358, 0.650889, 0.664420, 0.677952, 0.691483, 0.705015,
        0.718546, 0.732078, 0.745609, 0.759140, 0.772672, 0.786203, 0.799735, 0.813266, 0.826798,
        0.840329, 0.853861, 0.867392, 0.880923, 0.894455, 0.907986, 0.921518, 0.935049, 0.948581,
        0.962112, 0.975643, 0.989175, 1.002706,
    ];
    /// `hip_flexion_r_deg` of data/normal_gait_angles.csv (OpenSim subject01_walk1, 76 rows).
    const HIP_FLEXION_R_DEG: [f64; 76] = [
        17.74747004,
        17.96969242,
        18.58948521,
        19.29520627,
        20.08902022,
        20.78944279,
        21.43975887,
        21.51383253,
        21.11590237,
        20.83316934,
        20.11642303,
        19.44079405,
        18.49959659,
        17.41388001,
        15.85415183,
        14.28008935,
        12.48262321,
        10.65246490,
        8.83128668,
        6.83342569,
        5.01370020,
        3.08602836,
        1.89291174,
        0.51846476,
        -1.40910643,
        -2.81476946,
        -4.29079145,
        -5.78651237,
        -7.41224287,
        -8.65011389,
        -10.03572373,
        -11.47108220,
        -12.77017605,
        -14.03283140,
        -15.61740414,
        -17.13367348,
        -18.52131294,
        -19.71543886,
        -20.66648437,
        -21.43788282,
        -21.87452190,
        -21.97869663,
        -21.51453428,
        -21.20857493,
        -20.57888608,
        -19.52169535,
        -18.18077349,
        -16.08885572,
        -13.31351542,
        -10.28673075,
        -7.48281330,
        -4.43970411,
        -1.59107341,
        0.84044851,
        3.23026459,
        5.72033658,
        7.91202546,
        9.97501834,
        12.34870495,
        13.99996509,
        15.72639641,
        17.10055271,
        18.45871568,
        19.75119904,
        20.64941332,
        20.87989720,
        21.24049224,
        21.29087631,
        20.72440013,
        20.30294165,
        19.72699839,
        19.03147418,
        18.40367475,
        18.10127553,
        18.02201463,
        18.02042164,
    ];
    /// `knee_angle_r_deg` of data/normal_gait_angles.csv (OpenSim subject01_walk1, 76 rows).
    const KNEE_ANGLE_R_DEG: [f64; 76] = [
        1.89459011,
        1.81668827,
        0.12685340,
        -2.57067796,
        -5.74068024,
        -8.91878022,
        -12.51988196,
        -15.83396718,
        -18.23648688,
        -20.40084834,
        -21.74473663,
        -22.75269865,
        -23.07039409,
        -23.24017097,
        -22.62541473,
        -21.99132223,
        -20.92113104,
        -19.97770461,
        -18.59514275,
        -17.27385712,
        -15.92181758,
        -14.37158052,
        -13.61857438,
        -12.61945387,
        -11.33644093,
        -10.66612979,
        -9.88422686,
        -8.96330687,
        -8.10260026,
        -7.41614063,
        -6.65824297,
        -5.80357161,
        -5.24111382,
        -4.92881681,
        -4.54933964,
        -4.10060479,
        -4.17917183,
        -4.16041585,
        -4.92622071,
        -5.94102631,
        -7.35360930,
        -9.22813459,
        -11.94076555,
        -14.57946230,
        -18.23540974,
        -22.73482074,
        -27.97897088,
        -33.92971782,
        -40.22158696,
        -46.25541248,
        -51.55740931,
        -56.56825076,
        -60.85867657,
        -63.98378633,
        -66.64289791,
        -68.47338653,
        -69.41990870,
        -69.56655618,
        -69.20831186,
        -67.72541910,
        -65.69235312,
        -62.85951767,
        -59.45308060,
        -55.34480804,
        -50.60760239,
        -45.00701336,
        -39.16001605,
        -32.69932818,
        -25.95607389,
        -19.23789743,
        -12.78346106,
        -7.07604834,
        -2.52140387,
        0.55193963,
        1.81420696,
        1.67987272,
    ];

    #[test]
    fn bad_samples_are_errors() {
        let t = [0.0, 0.1, 0.1, 0.3];
        let y = [0.0; 4];
        assert!(matches!(
            CubicSpline::interpolate(&t, &y, SplineEnd::Natural),
            Err(TrajectoryError::NonIncreasingTime { index: 2, .. })
        ));
        let t = [0.0, 0.1, 0.2, 0.3];
        let y = [0.0, f64::NAN, 0.0, 0.0];
        assert!(matches!(
            CubicSpline::smoothing(&t, &y, 1e-3, None),
            Err(TrajectoryError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            CubicSpline::interpolate(&t[..3], &[0.0; 3], SplineEnd::NotAKnot),
            Err(TrajectoryError::TooFewSamples {
                needed: 4,
                got: 3,
                ..
            })
        ));
        assert!(matches!(
            CubicSpline::smoothing(&t, &[0.0; 4], -1.0, None),
            Err(TrajectoryError::InvalidParameter(_))
        ));
        assert!(matches!(
            FourierSeries::fit(&t, &[0.0; 3], 1.0, 1),
            Err(TrajectoryError::LengthMismatch { .. })
        ));
    }

    #[test]
    fn fourier_set_matches_single_series() {
        let f = known();
        let g = f.shifted(0.1).scaled(-2.0);
        let h = f.combine(1.0, &g, -1.0).unwrap();
        let mut set = FourierSet::new(&[f.clone(), g.clone(), h.clone()]).unwrap();
        let (mut q, mut qd, mut qdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for &t in &[0.0, 0.4, 1.7] {
            set.eval_into(t, &mut q, &mut qd, &mut qdd).unwrap();
            for (j, s) in [&f, &g, &h].iter().enumerate() {
                let (v, d, dd) = s.eval(t);
                assert!((q[j] - v).abs() < 1e-12 && (qd[j] - d).abs() < 1e-11);
                assert!((qdd[j] - dd).abs() < 1e-10);
            }
            assert!((q[2] - (q[0] - q[1])).abs() < 1e-12);
        }
        assert_eq!(set.series(1).as_ref(), Some(&g));
    }

    /// The thesis's fit (constant + 5 harmonics, T = 1) of the real normal-gait curves.
    #[test]
    fn fit_of_normal_gait_data() {
        for (name, data, bound) in [
            ("hip flexion", &HIP_FLEXION_R_DEG, 0.5),
            ("knee angle", &KNEE_ANGLE_R_DEG, 1.0),
        ] {
            let f = FourierSeries::fit(&CYCLE, data, 1.0, 5).unwrap();
            let rms = f.rms_error(&CYCLE, data).unwrap();
            let max = CYCLE
                .iter()
                .zip(data.iter())
                .map(|(&t, &y)| (f.value(t) - y).abs())
                .fold(0.0, f64::max);
            let range = data.iter().fold(f64::MIN, |a, &b| a.max(b))
                - data.iter().fold(f64::MAX, |a, &b| a.min(b));
            println!("{name}: RMS {rms:.3} deg, max {max:.3} deg, range {range:.1} deg");
            assert!(rms < bound, "{name}: RMS {rms} deg");
            // A periodic fit closes the cycle: value and slope agree at t = 0 and t = 1.
            let (a, b) = (f.eval(0.0), f.eval(1.0));
            assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-8);
        }
    }

    #[test]
    fn not_a_knot_and_clamped_reproduce_a_cubic() {
        let p = |x: f64| 2.0 - x + 0.5 * x * x - 0.3 * x * x * x;
        let dp = |x: f64| -1.0 + x - 0.9 * x * x;
        let ddp = |x: f64| 1.0 - 1.8 * x;
        // Non-uniform knots.
        let x: Vec<f64> = (0..9).map(|i| (i as f64 * 0.37).powf(1.3)).collect();
        let y: Vec<f64> = x.iter().map(|&x| p(x)).collect();
        let (x0, x1) = (x[0], x[8]);
        for end in [SplineEnd::NotAKnot, SplineEnd::Clamped(dp(x0), dp(x1))] {
            let s = CubicSpline::interpolate(&x, &y, end).unwrap();
            for i in 0..=50 {
                let t = x0 + (x1 - x0) * i as f64 / 50.0;
                let (v, d, dd) = s.eval(t);
                assert!((v - p(t)).abs() < 1e-12, "{end:?} value at {t}");
                assert!((d - dp(t)).abs() < 1e-11, "{end:?} slope at {t}");
                assert!((dd - ddp(t)).abs() < 1e-10, "{end:?} curvature at {t}");
            }
        }
        // Natural ends reproduce a straight line, and the smoothing spline (any λ) too: lines
        // are the penalty's null space.
        let yl: Vec<f64> = x.iter().map(|&x| 1.0 + 2.0 * x).collect();
        for s in [
            CubicSpline::interpolate(&x, &yl, SplineEnd::Natural).unwrap(),
            CubicSpline::smoothing(&x, &yl, 10.0, None).unwrap(),
        ] {
            for &t in &[0.1, 1.0, 2.5] {
                let (v, d, dd) = s.eval(t);
                assert!((v - 1.0 - 2.0 * t).abs() < 1e-12 && (d - 2.0).abs() < 1e-12);
                assert!(dd.abs() < 1e-11);
            }
        }
    }

    #[test]
    fn interpolation_converges_at_fourth_order() {
        let err = |n: usize| {
            let x: Vec<f64> = (0..n).map(|i| 3.0 * i as f64 / (n - 1) as f64).collect();
            let y: Vec<f64> = x.iter().map(|x| x.sin()).collect();
            let s = CubicSpline::interpolate(&x, &y, SplineEnd::NotAKnot).unwrap();
            (0..=1000)
                .map(|i| 3.0 * i as f64 / 1000.0)
                .map(|t| (s.value(t) - t.sin()).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2, e3) = (err(11), err(21), err(41));
        let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
        println!("spline errors {e1:e} {e2:e} {e3:e}: orders {o1:.2} {o2:.2}");
        assert!(o1 > 3.7 && o2 > 3.7, "orders {o1} {o2}");
    }

    #[test]
    fn smoothing_spline_limits_and_gain() {
        let x: Vec<f64> = (0..30)
            .map(|i| 0.1 * i as f64 + 0.01 * (i % 3) as f64)
            .collect();
        let y: Vec<f64> = x.iter().map(|x| (2.0 * x).sin() + 0.1 * x * x).collect();
        // λ = 0 is the natural interpolant, and λ → 0 converges to it linearly in λ.
        let nat = CubicSpline::interpolate(&x, &y, SplineEnd::Natural).unwrap();
        let s0 = CubicSpline::smoothing(&x, &y, 0.0, None).unwrap();
        let diff = |s: &CubicSpline| {
            (0..=300)
                .map(|i| 2.9 * i as f64 / 300.0)
                .map(|t| (s.value(t) - nat.value(t)).abs())
                .fold(0.0, f64::max)
        };
        assert!(diff(&s0) < 1e-12);
        let d1 = diff(&CubicSpline::smoothing(&x, &y, 1e-6, None).unwrap());
        let d2 = diff(&CubicSpline::smoothing(&x, &y, 1e-7, None).unwrap());
        assert!((d1 / d2 - 10.0).abs() < 1.0, "ratio {}", d1 / d2);
        // Low-pass gain far from the ends: 1/(1 + λΔω⁴) (continuous limit).
        let dt = 1e-3;
        let fc = 5.0;
        let lambda = CubicSpline::lambda_for_cutoff(dt, fc);
        let x: Vec<f64> = (0..2001).map(|i| i as f64 * dt).collect();
        for f in [2.0, 5.0, 8.0] {
            let y: Vec<f64> = x.iter().map(|t| (2.0 * PI * f * t).sin()).collect();
            let s = CubicSpline::smoothing(&x, &y, lambda, None).unwrap();
            // Project the middle second onto the sine to read the gain.
            let (mut num, mut den) = (0.0, 0.0);
            for (t, yi) in x.iter().zip(&y).filter(|(t, _)| **t >= 0.5 && **t <= 1.5) {
                num += s.value(*t) * yi;
                den += yi * yi;
                let _ = t;
            }
            let gain = num / den;
            let expected = 1.0 / (1.0 + (f / fc).powi(4));
            println!("f = {f} Hz: gain {gain:.4}, expected {expected:.4}");
            assert!((gain - expected).abs() < 0.005, "f = {f}: gain {gain}");
        }
    }
}
