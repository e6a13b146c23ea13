//! OpenSim's low-pass filter: `Signal::LowpassIIR`, a third-order Butterworth run forward and
//! backward with its own start.

use super::error::{check_finite, SignalError};

/// The recursion coefficients of OpenSim's third-order Butterworth low-pass filter.
///
/// Bilinear transform with prewarping: ω = tan(π·f_c·Δt), then (as `Signal::LowpassIIR`, in the
/// same order of operations) `a = ω³/D·[1, 3, 3, 1]`, `b = [1, (3ω³ + 2ω² − 2ω − 3)/D,
/// (3ω³ − 2ω² − 2ω + 3)/D, (ω − 1)(ω² − ω + 1)/D]` with `D = (ω + 1)(ω² + ω + 1)`. These equal
/// scipy's `butter(3, 2·f_c·Δt)`; each pass has gain 1/√2 (−3 dB) at f_c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth3 {
    /// Feed-forward coefficients a₀ … a₃.
    pub a: [f64; 4],
    /// Feedback coefficients b₀ = 1, b₁ … b₃.
    pub b: [f64; 4],
}

impl Butterworth3 {
    /// The filter for sampling step `dt` (s) and cutoff `cutoff` (Hz).
    ///
    /// Refuses a cutoff that is not positive and below the Nyquist frequency 1/(2·dt)
    /// (OpenSim instead lowers such a cutoff to 0.49/dt with a warning).
    ///
    /// # Errors
    /// [`SignalError::InvalidArgument`] for a non-positive or non-finite cutoff or sampling
    /// rate, [`SignalError::CutoffAboveNyquist`] for a cutoff at or above half the sampling
    /// rate.
    pub fn new(dt: f64, cutoff: f64) -> Result<Self, SignalError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SignalError::InvalidArgument {
                argument: "dt",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        if !(cutoff > 0.0 && cutoff.is_finite()) {
            return Err(SignalError::InvalidArgument {
                argument: "cutoff",
                value: cutoff,
                reason: "must be finite and > 0",
            });
        }
        let fs = 1.0 / dt;
        if cutoff >= 0.5 * fs {
            return Err(SignalError::CutoffAboveNyquist {
                cutoff,
                nyquist: 0.5 * fs,
                dt,
            });
        }
        let wc = 2.0 * std::f64::consts::PI * cutoff;
        let wa = (wc * dt / 2.0).tan();
        let wa2 = wa * wa;
        let wa3 = wa * wa * wa;
        let denom = (wa + 1.0) * (wa * wa + wa + 1.0);
        Ok(Self {
            a: [
                wa3 / denom,
                3.0 * wa3 / denom,
                3.0 * wa3 / denom,
                wa3 / denom,
            ],
            b: [
                1.0,
                (3.0 * wa3 + 2.0 * wa2 - 2.0 * wa - 3.0) / denom,
                (3.0 * wa3 - 2.0 * wa2 - 2.0 * wa + 3.0) / denom,
                (wa - 1.0) * (wa2 - wa + 1.0) / denom,
            ],
        })
    }

    /// |H(e^{iωΔt})| of one pass at frequency `f` (Hz) for sampling step `dt`.
    pub fn gain(&self, dt: f64, f: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f * dt;
        let (mut nr, mut ni, mut dr, mut di) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..4 {
            let (s, c) = (-(k as f64) * w).sin_cos();
            nr += self.a[k] * c;
            ni += self.a[k] * s;
            dr += self.b[k] * c;
            di += self.b[k] * s;
        }
        ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt()
    }

    /// One forward pass as OpenSim runs it: the first three outputs are the inputs, then the
    /// recursion. `out` must be as long as `input` (≥ 4).
    fn pass(&self, input: &[f64], out: &mut [f64]) {
        let (a, b) = (&self.a, &self.b);
        out[..3].copy_from_slice(&input[..3]);
        for i in 3..input.len() {
            out[i] =
                a[0] * input[i] + a[1] * input[i - 1] + a[2] * input[i - 2] + a[3] * input[i - 3]
                    - b[1] * out[i - 1]
                    - b[2] * out[i - 2]
                    - b[3] * out[i - 3];
        }
    }
}

/// `Signal::LowpassIIR(dt, cutoff, …)`: filters `signal` (uniformly sampled at `dt`) forward,
/// reverses, filters again, reverses back. Each pass starts by copying its first three input
/// samples (no steady-state initialisation), so the result is −6 dB at `cutoff`.
///
/// # Errors
/// Those of [`lowpass_iir_into`].
pub fn lowpass_iir(dt: f64, cutoff: f64, signal: &[f64]) -> Result<Vec<f64>, SignalError> {
    let mut out = vec![0.0; signal.len()];
    let mut scratch = vec![0.0; signal.len()];
    lowpass_iir_into(dt, cutoff, signal, &mut out, &mut scratch)?;
    Ok(out)
}

/// [`lowpass_iir`] into the caller's buffers (`out` and `scratch` as long as `signal`).
///
/// # Errors
/// [`SignalError::TooFewRows`] for too short a signal, [`SignalError::InvalidArgument`] for a
/// bad cutoff, step or output length, [`SignalError::NumericalFailure`] when the filtered
/// signal is not finite.
pub fn lowpass_iir_into(
    dt: f64,
    cutoff: f64,
    signal: &[f64],
    out: &mut [f64],
    scratch: &mut [f64],
) -> Result<(), SignalError> {
    let filter = Butterworth3::new(dt, cutoff)?;
    let n = signal.len();
    if n < 4 {
        return Err(SignalError::TooFewRows {
            what: "low-pass filter",
            rows: n,
            needed: 4,
        });
    }
    for (what, len) in [("out", out.len()), ("scratch", scratch.len())] {
        if len != n {
            return Err(SignalError::InvalidArgument {
                argument: what,
                value: len as f64,
                reason: "buffer must be as long as the signal",
            });
        }
    }
    check_finite("signal", None, signal)?;
    filter.pass(signal, out);
    out.reverse();
    filter.pass(out, scratch);
    scratch.reverse();
    out.copy_from_slice(scratch);
    if out.iter().any(|v| !v.is_finite()) {
        return Err(SignalError::NumericalFailure {
            what: "low-pass filter",
        });
    }
    Ok(())
}
