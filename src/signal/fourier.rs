//! Fourier series fitted by least squares, with exact derivatives (thesis Appendix C).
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

use super::{check_samples, TrajectoryError};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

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
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidParameter`] for a non-positive or non-finite period, unequal
    /// coefficient counts, a non-finite coefficient, or values or derivatives that would
    /// overflow.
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
        let series = Self {
            period,
            a0,
            cos,
            sin,
        };
        series.check_derivatives()?;
        Ok(series)
    }

    /// Least-squares fit of `harmonics` harmonics of period `period` to samples `(times, values)`
    /// (the thesis's `Fit[data, CurveParams, t]` with `harmonics = 5`, `period = 1`).
    ///
    /// Needs at least `2·harmonics + 1` samples, strictly increasing finite times, finite values,
    /// and sample phases that determine every coefficient. The cost grows as
    /// `samples × (2·harmonics + 1)²`; fits above [`FourierSeries::MAX_FIT_WORK`] (or storing more
    /// than [`FourierSeries::MAX_FIT_ENTRIES`] design-matrix entries) are refused, naming the
    /// largest number of harmonics these samples allow ([`FourierSeries::max_harmonics`]).
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidParameter`] for a non-positive or non-finite period, a period so
    /// short that the derivatives overflow, or too many harmonics for the cost bound;
    /// [`TrajectoryError::TooFewSamples`] for fewer samples than coefficients;
    /// [`TrajectoryError::RankDeficient`] when the sample phases do not determine them; the
    /// sample errors of the splines (lengths, non-finite values, non-increasing times).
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
        let m = times.len();
        // 2K + 1 coefficients: checked, so a huge K is an error and not an overflow.
        let Some(p) = harmonics.checked_mul(2).and_then(|x| x.checked_add(1)) else {
            return Err(TrajectoryError::InvalidParameter(format!(
                "{harmonics} harmonics: more coefficients than can be counted"
            )));
        };
        if m < p {
            return Err(TrajectoryError::TooFewSamples {
                fit: "Fourier fit (2·harmonics + 1 coefficients)",
                needed: p,
                got: m,
            });
        }
        let work = m as f64 * (p as f64) * (p as f64);
        if work > Self::MAX_FIT_WORK || (m as f64) * (p as f64) > Self::MAX_FIT_ENTRIES {
            return Err(TrajectoryError::InvalidParameter(format!(
                "{harmonics} harmonics on {m} samples: a least-squares fit of {p} coefficients \
                 costs about samples × coefficients² = {work:.1e} operations (limit {:.0e}); \
                 these samples allow at most {} harmonics",
                Self::MAX_FIT_WORK,
                Self::max_harmonics(m)
            )));
        }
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
        // A = QR first (2mp² operations), then the SVD of the p × p factor R: the same singular
        // values and least-squares solution as the SVD of A, without its m × p factor U.
        let qr = a.qr();
        let r = qr.r();
        let mut b = DVector::from_column_slice(values);
        qr.q_tr_mul(&mut b);
        let svd = r.svd(true, true);
        let smax = svd.singular_values.max();
        // A fit this ill-conditioned (σ_min/σ_max < 1e-10) would turn rounding into
        // coefficients: call it rank deficient.
        let tol = 1e-10 * smax;
        let rank = svd.singular_values.iter().filter(|&&x| x > tol).count();
        if rank < p {
            return Err(TrajectoryError::RankDeficient { rank, needed: p });
        }
        let x = svd
            .solve(&b.rows(0, p), tol)
            .map_err(|e| TrajectoryError::InvalidParameter(format!("SVD solve failed: {e}")))?;
        let series = Self {
            period,
            a0: x[0],
            cos: x.rows(1, harmonics).iter().copied().collect(),
            sin: x.rows(1 + harmonics, harmonics).iter().copied().collect(),
        };
        series.check_derivatives()?;
        Ok(series)
    }

    /// Bound of [`FourierSeries::fit`]'s work, `samples × (2·harmonics + 1)²` (about a second).
    pub const MAX_FIT_WORK: f64 = 1e9;

    /// Bound of [`FourierSeries::fit`]'s design matrix, `samples × (2·harmonics + 1)` entries
    /// (160 MB).
    pub const MAX_FIT_ENTRIES: f64 = 2e7;

    /// The largest number of harmonics [`FourierSeries::fit`] accepts for `samples` samples: at
    /// most `(samples − 1)/2` (one sample per coefficient) and within the cost bounds.
    pub fn max_harmonics(samples: usize) -> usize {
        let m = samples as f64;
        let p = m
            .min((Self::MAX_FIT_WORK / m.max(1.0)).sqrt())
            .min(Self::MAX_FIT_ENTRIES / m.max(1.0))
            .floor();
        if p < 1.0 {
            0
        } else {
            ((p as usize) - 1) / 2
        }
    }

    /// Every value and derivative [`FourierSeries::eval`] can return is finite: the bound
    /// `|a₀| + Σ (1 + kω + (kω)²)(|aₖ| + |bₖ|)` is.
    fn check_derivatives(&self) -> Result<(), TrajectoryError> {
        let omega = 2.0 * PI / self.period;
        let mut bound = self.a0.abs();
        for (k, (a, b)) in self.cos.iter().zip(&self.sin).enumerate() {
            let w = omega * (k + 1) as f64;
            bound += (1.0 + w + w * w) * (a.abs() + b.abs());
        }
        if bound.is_finite() {
            Ok(())
        } else {
            let largest = self
                .cos
                .iter()
                .chain(&self.sin)
                .fold(self.a0.abs(), |m, x| m.max(x.abs()));
            Err(TrajectoryError::InvalidParameter(format!(
                "period {:e} with {} harmonics and coefficients up to {largest:e}: the second \
                 derivative (of order (2πK/period)² × the coefficients) overflows double \
                 precision; use a period of the order of the data's duration, or rescale the \
                 values",
                self.period,
                self.harmonics()
            )))
        }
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
    ///
    /// # Errors
    ///
    /// [`TrajectoryError::InvalidParameter`] when `c` is not finite, or a scaled coefficient or
    /// the scaled series' derivatives overflow.
    pub fn scaled(&self, c: f64) -> Result<Self, TrajectoryError> {
        Self {
            period: self.period,
            a0: c * self.a0,
            cos: self.cos.iter().map(|x| c * x).collect(),
            sin: self.sin.iter().map(|x| c * x).collect(),
        }
        .finite_or(|| format!("scaling a series by {c:e}"))
    }

    /// The series `a·self + b·other` (e.g. the thesis's `KF − HF`). Both must have the same
    /// period; the result has the larger number of harmonics.
    ///
    /// # Errors
    ///
    /// [`TrajectoryError::InvalidParameter`] when the periods differ, or when a coefficient of
    /// the result or its derivatives are not finite (`a` or `b` not finite, or an overflow).
    pub fn combine(&self, a: f64, other: &Self, b: f64) -> Result<Self, TrajectoryError> {
        if (self.period - other.period).abs() > 1e-12 * self.period {
            return Err(TrajectoryError::InvalidParameter(format!(
                "cannot combine series of periods {} and {}",
                self.period, other.period
            )));
        }
        let k = self.harmonics().max(other.harmonics());
        let get = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        Self {
            period: self.period,
            a0: a * self.a0 + b * other.a0,
            cos: (0..k)
                .map(|i| a * get(&self.cos, i) + b * get(&other.cos, i))
                .collect(),
            sin: (0..k)
                .map(|i| a * get(&self.sin, i) + b * get(&other.sin, i))
                .collect(),
        }
        .finite_or(|| format!("combining two series with weights {a:e} and {b:e}"))
    }

    /// `self` when its coefficients are finite and its value and derivatives stay within double
    /// precision (as [`FourierSeries::new`] checks), else the error, prefixed by `what`.
    fn finite_or(self, what: impl Fn() -> String) -> Result<Self, TrajectoryError> {
        let bad = std::iter::once(&self.a0)
            .chain(&self.cos)
            .chain(&self.sin)
            .find(|x| !x.is_finite())
            .copied();
        let checked = match bad {
            Some(x) => Err(TrajectoryError::InvalidParameter(format!(
                "a coefficient is {x:e}, outside double precision"
            ))),
            None => self.check_derivatives(),
        };
        match checked {
            Ok(()) => Ok(self),
            Err(TrajectoryError::InvalidParameter(m)) => Err(TrajectoryError::InvalidParameter(
                format!("{}: {m}", what()),
            )),
            Err(e) => Err(e),
        }
    }

    /// Root-mean-square of `value(tᵢ) − yᵢ` over the samples (lengths must match).
    ///
    /// # Errors
    ///
    /// [`TrajectoryError`] for mismatched lengths or non-finite samples.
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
    ///
    /// # Errors
    ///
    /// [`TrajectoryError::InvalidParameter`] for an empty list or series of different periods.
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
    ///
    /// # Errors
    ///
    /// [`TrajectoryError`] for mismatched lengths, non-finite samples, times that do not increase,
    /// fewer samples than coefficients, samples that do not determine every coefficient, or a
    /// non-positive period.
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
    ///
    /// # Errors
    ///
    /// [`TrajectoryError::InvalidParameter`] when an output's length is not [`FourierSet::len`].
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
    fn fourier_set_matches_single_series() {
        let f = known();
        let g = f.shifted(0.1).scaled(-2.0).unwrap();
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
}
