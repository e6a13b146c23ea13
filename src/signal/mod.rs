//! Signal fits with exact derivatives, independent of any model: least-squares Fourier series and
//! cubic (interpolating or smoothing) splines.

mod fourier;

pub use fourier::*;
