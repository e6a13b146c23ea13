//! Padding by odd reflection, as OpenSim's `Signal::Pad` and `Storage::pad`.

/// `signal` with `pad` samples prepended and appended by odd reflection about the end samples:
/// `s[-i] = 2·s[0] − s[i]` and `s[n−1+i] = 2·s[n−1] − s[n−1−i]`, which keeps value and slope
/// continuous at the ends (OpenSim's `Signal::Pad(int, Array<double>&)`).
///
/// When `pad ≥ n` OpenSim pads repeatedly with the largest pad the current signal allows until
/// the requested length is reached; this does the same. An empty signal, or one sample, or
/// `pad == 0`, is returned unchanged (a single sample cannot be reflected; OpenSim would loop).
pub fn pad_odd(signal: &[f64], pad: usize) -> Vec<f64> {
    let mut s = signal.to_vec();
    if pad == 0 || s.len() < 2 {
        return s;
    }
    let target = s.len() + 2 * pad;
    if pad >= s.len() {
        let mut p = s.len() - 1;
        while s.len() < target {
            s = pad_once(&s, p);
            p = ((target - s.len()) / 2).min(s.len() - 1);
            if p == 0 {
                // (target − len) is odd only if OpenSim's own loop would not terminate; it is
                // always even here because every step adds 2·p.
                break;
            }
        }
        return s;
    }
    pad_once(&s, pad)
}

fn pad_once(s: &[f64], pad: usize) -> Vec<f64> {
    let n = s.len();
    let mut out = Vec::with_capacity(n + 2 * pad);
    // Same operations as Signal::Pad: s[i] = 2·x0 − x[pad − i].
    out.extend((0..pad).map(|i| 2.0 * s[0] - s[pad - i]));
    out.extend_from_slice(s);
    out.extend((0..pad).map(|i| 2.0 * s[n - 1] - s[n - 2 - i]));
    out
}

/// Pads the time column and every data column by `pad` rows at each end (`Storage::pad`).
pub fn pad_table(time: &[f64], columns: &[Vec<f64>], pad: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    (
        pad_odd(time, pad),
        columns.iter().map(|c| pad_odd(c, pad)).collect(),
    )
}
