//! The normal-gait reference curves on the 6-DOF coordinates and the measured moments.

use super::config::*;
use crate::gait::clinical::{segments_from_clinical, ClinicalAngles, Jet, SkeletonJoints};
use crate::gait::data::NormalGait;
use crate::gait::data::Timing;
use crate::gait::data::THESIS_HARMONICS;
use crate::signal::FourierSeries;

/// The normal-gait reference on the 6-DOF coordinates and the measured joint moments, as 5-harmonic
/// Fourier series of the cycle fraction (the thesis's `Fit[…, CurveParams, t]`), evaluated on a
/// [`Timing`]'s run time.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalGaitReference {
    timing: Timing,
    reading: DataReading,
    cycle_s: f64,
    stance_c0: f64,
    swing_c0: f64,
    single_support_s: f64,
    /// φ1, φ2, θ3, ψ3 (stance phase) then φ4, φ5 (swing phase).
    z: [FourierSeries; 6],
    /// Torques, N·m/kg, per skeleton joint (SkeletonJoints order); `None` = not driven.
    torque: Vec<Option<(FourierSeries, bool)>>,
}

pub(super) fn sagittal_angle(r: &nalgebra::Matrix3<f64>) -> f64 {
    // Angle from vertical of the segment's +z axis (distal → proximal joint), positive forward:
    // φ = atan2(u_x, u_z) (eqs. 3.2, 3.4; the swing side's eqs. 3.8, 3.9 have the same sense).
    r[(0, 2)].atan2(r[(2, 2)])
}

impl NormalGaitReference {
    /// Fits the reference from the stride for a timing, with the library's default reading.
    ///
    /// # Errors
    ///
    /// [`ForwardError`] when the stride cannot be converted or fitted.
    pub fn new(gait: &NormalGait, timing: Timing) -> Result<Self, ForwardError> {
        Self::with_reading(gait, timing, DataReading::default())
    }

    /// Fits the reference from the stride for a timing and a [`DataReading`].
    ///
    /// # Errors
    /// [`ForwardError::Fit`] when a curve cannot be fitted, and the conversion errors of the
    /// stride.
    pub fn with_reading(
        gait: &NormalGait,
        timing: Timing,
        reading: DataReading,
    ) -> Result<Self, ForwardError> {
        let idx_rot = SkeletonJoints::<f64>::NAMES
            .iter()
            .position(|n| *n == "st_hip_rot")
            .unwrap_or(0);
        let mut cyc = Vec::new();
        // Per sample: right shank, right thigh, pelvis rotation, obliquity, left thigh, left shank.
        let mut cols: [Vec<f64>; 6] = Default::default();
        let mut tq: Vec<Vec<f64>> = vec![Vec::new(); 12];
        for i in 0..gait.len() {
            let c = gait.angles[i].cycle;
            if !(0.0..1.0).contains(&c) {
                continue;
            }
            let clin: ClinicalAngles = gait.clinical(i)?;
            let seg = segments_from_clinical(&ClinicalAngles::<Jet>::constant(&clin));
            cyc.push(c);
            cols[0].push(sagittal_angle(&seg.stance_shank.value()));
            cols[1].push(sagittal_angle(&seg.stance_thigh.value()));
            cols[2].push(match reading.theta3 {
                Theta3Reading::PelvisRotation => clin.pelvis_rotation,
                Theta3Reading::MinusHipRotation => -clin.st_hip_rotation,
            });
            cols[3].push(clin.pelvis_obliquity);
            cols[4].push(sagittal_angle(&seg.swing_thigh.value()));
            cols[5].push(sagittal_angle(&seg.swing_shank.value()));
            let mut m = gait.skeleton_moments(i)?.to_array();
            if reading.hip_rotation_torque == HipRotationTorque::HipRotationMoment {
                // The stance hip's child is the pelvis: the thigh acts on it with −M.
                m[idx_rot] = -gait.moments[i].hip_rotation_r;
            }
            for (j, v) in m.iter().enumerate() {
                tq[j].push(*v);
            }
        }
        let fit = |what: &str, v: &[f64]| {
            FourierSeries::fit(&cyc, v, 1.0, THESIS_HARMONICS).map_err(|source| ForwardError::Fit {
                what: what.to_string(),
                source,
            })
        };
        let names = SkeletonJoints::<f64>::NAMES;
        let idx = |n: &str| names.iter().position(|x| *x == n).unwrap_or(0);
        let (phi1, phi2) = (fit("phi1", &cols[0])?, fit("phi2", &cols[1])?);
        let (th3, ps3) = (fit("theta3", &cols[2])?, fit("psi3", &cols[3])?);
        let mut torque: Vec<Option<(FourierSeries, bool)>> = vec![None; 12];
        let (z, cycle_s, stance_c0, swing_c0, single_support_s) = match timing {
            Timing::DataEvents => {
                let ev = gait.events;
                let z = [
                    phi1,
                    phi2,
                    th3,
                    ps3,
                    fit("phi4", &cols[4])?,
                    fit("phi5", &cols[5])?,
                ];
                for n in THESIS_DRIVEN_JOINTS {
                    let swing = n.starts_with("sw_");
                    torque[idx(n)] = Some((fit(n, &tq[idx(n)])?, swing));
                }
                (
                    z,
                    ev.cycle_time_s,
                    ev.left_toe_off,
                    ev.left_toe_off,
                    ev.single_support_s(),
                )
            }
            Timing::Thesis => {
                // One leg's curves for both (Appendix C): the swing leg is the right leg half a
                // cycle later, φ4 ≡ right thigh angle, φ5 ≡ right shank angle; its hip and knee
                // torques are the right leg's with the child body swapped (τ_sw = −τ_st).
                let z = [
                    phi1.clone(),
                    phi2.clone(),
                    th3,
                    ps3,
                    fit("phi4 (right thigh)", &cols[1])?,
                    fit("phi5 (right shank)", &cols[0])?,
                ];
                for n in THESIS_DRIVEN_JOINTS {
                    let s = if let Some(st) = n.strip_prefix("sw_") {
                        let src = if st == "knee" {
                            "st_knee"
                        } else {
                            "st_hip_flex"
                        };
                        let negated = fit(n, &tq[idx(src)])?.scaled(-1.0).map_err(|source| {
                            ForwardError::Fit {
                                what: n.to_string(),
                                source,
                            }
                        })?;
                        Some((negated, true))
                    } else {
                        Some((fit(n, &tq[idx(n)])?, false))
                    };
                    torque[idx(n)] = s;
                }
                (z, 1.0, 0.1, 0.6, 0.4)
            }
        };
        Ok(Self {
            timing,
            reading,
            cycle_s,
            stance_c0,
            swing_c0,
            single_support_s,
            z,
            torque,
        })
    }

    /// The timing.
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// The reading of the stride.
    pub fn reading(&self) -> DataReading {
        self.reading
    }

    /// Duration of single support, s.
    pub fn single_support_s(&self) -> f64 {
        self.single_support_s
    }

    /// Cycle duration of the time base, s.
    pub fn cycle_s(&self) -> f64 {
        self.cycle_s
    }

    pub(super) fn cycle(&self, t: f64, swing: bool) -> f64 {
        (if swing { self.swing_c0 } else { self.stance_c0 }) + t / self.cycle_s
    }

    /// Reference `(z, ż, z̈)` at run time `t`.
    pub fn state(&self, t: f64) -> ([f64; 6], [f64; 6], [f64; 6]) {
        let mut z = [0.0; 6];
        let mut zd = [0.0; 6];
        let mut zdd = [0.0; 6];
        for k in 0..6 {
            let (v, d, dd) = self.z[k].eval(self.cycle(t, k >= 4));
            z[k] = v;
            zd[k] = d / self.cycle_s;
            zdd[k] = dd / (self.cycle_s * self.cycle_s);
        }
        (z, zd, zdd)
    }

    /// Measured joint moments at run time `t`, N·m/kg, in [`SkeletonJoints`] order (0 for the
    /// joints the thesis does not drive).
    pub fn moments_per_kg(&self, t: f64) -> [f64; 12] {
        let mut m = [0.0; 12];
        for (j, s) in self.torque.iter().enumerate() {
            if let Some((f, swing)) = s {
                m[j] = f.value(self.cycle(t, *swing));
            }
        }
        m
    }
}
