//! The thesis's static planar model: hip abductor demand in one-legged stance, with and
//! without a contralateral cane or crutch (thesis eqs. 1.1, 1.2 and 4.1; figs. 1.5, 4.19,
//! 4.20; section 4.2.1).
//!
//! # The model, for a biomechanist
//!
//! The subject stands on one leg. The free body is everything above the stance hip: the
//! pelvis and upper body, carrying 5/6 of body weight (the stance leg, 1/6 BW, is left
//! out). Moments are taken in the frontal plane about O, the centre of the stance hip joint,
//! so the joint reaction force (JRF) drops out. Three forces remain (fig. 4.19):
//!
//! * the hip abductor force HAF, pulling the pelvis down on the stance side at a moment arm
//!   D1 = 4.39 cm from O;
//! * 5/6 BW acting at the centre of gravity (COG), D2 = 8.64 cm from O towards the swing
//!   side: this is what drops the pelvis on the swing side (Trendelenburg);
//! * the contralateral crutch (or cane) force CF, applied at the swing-side shoulder and
//!   inclined at β from the vertical in the frontal plane. Its point of application lies
//!   D2 + D3 = 8.64 + 26.36 = 35.0 cm lateral to O and D4 = 53.9 cm above it.
//!
//! Equilibrium of moments about O (eq. 4.1):
//!
//! ```text
//! HAF·D1 − (5/6)·BW·D2 + CF·cos β·(D2 + D3) + CF·sin β·D4 = 0
//! ```
//!
//! so the hip abductor moment the muscles must supply is
//!
//! ```text
//! M_abd = HAF·D1 = (5/6)·BW·D2 − CF·[cos β·(D2 + D3) + sin β·D4].
//! ```
//!
//! With no crutch (CF = 0) this is Neumann's eq. 1.1: M_abd = (5/6)·BW·D2, which for the
//! thesis's distances is (5/6)·9.81·0.0864 = 0.706 N·m per kg of body mass (the thesis's
//! "0.71 Nm/kg-BW"). With a vertical cane (β = 0) it is eq. 1.2, `HAF·D1 − 5/6·BW·D2 +
//! CF·D3' = 0`, where eq. 1.2's D3' is the cane's lever arm measured from O, i.e. the
//! D2 + D3 of fig. 4.19. A cane carrying 10 % of BW then removes
//! 0.1·0.350/(5/6·0.0864) = 48.6 % of the abductor demand: the "almost a 50 % reduction"
//! of chapter 1.
//!
//! Sign of β: β > 0 is the wide crutch stance, the crutch tip placed lateral to the
//! shoulder, so the ground pushes the shoulder up *and towards the stance side*. Both
//! components then help the abductors (the horizontal component acts through the lever
//! arm D4), which is why a wider stance lowers the demand (fig. 4.20). β < 0 (tip medial
//! to the shoulder) is accepted and works against the abductors. The crutch force here is
//! the force along the crutch (its magnitude); `load_fraction` is CF / BW with BW = m·g.
//!
//! A negative M_abd means the crutch over-compensates: equilibrium would need a hip
//! *adductor* moment (or the subject leans away from the crutch). The functions return the
//! signed value and leave the interpretation to the caller; the thesis's fig. 4.20 plots
//! the same signed quantity.
//!
//! # Slip limit
//!
//! The crutch tip is a contact with Coulomb friction coefficient μ. The force through a
//! straight crutch (a two-force member) is along its shaft, so the tip does not slip while
//! the tangential/normal ratio tan β ≤ μ, i.e. β ≤ β_max = atan μ. With μ = 0.5 (rubber
//! footpad on linoleum) β_max = 0.4636 rad = 26.57°; the thesis quotes "0.46 radians
//! (26.5°)" (section 4.2.1).
//!
//! # Departures from, and notes on, the thesis
//!
//! * The thesis writes "the vertical distance from the pelvis to the point of application
//!   of the CF, D2 + D3, is 53.9 cm". D2 + D3 = 35.0 cm from its own numbers, and 53.9 cm is
//!   the only vertical distance given, so it is read as D4 (the only reading that is
//!   consistent with eq. 4.1). This module uses D4 = 0.539 m.
//! * The thesis says "Assume that the crutch force is equal to 10 % of the total BW, and a
//!   BW of 77 kg", while its figure 4.20 uses 12.5 % and 25 % BW, and its dynamic models use
//!   71.953 kg. Per-kilogram results do not depend on the mass; [`StaticPlanarModel::thesis`]
//!   uses 77 kg for the absolute values.
//! * With D4 = 0.539 m a 25 % BW crutch over-compensates at every angle (−0.15 N·m/kg
//!   vertical, −0.41 N·m/kg at 12°); 12.5 % BW leaves 0.28 N·m/kg vertical. The thesis gives no
//!   value for these two lines. Its remark that 12.5 % and 25 % BW are "not enough of a load
//!   to fully compensate" is said of its 10-DOF model, whose crutch acts above the swing hip
//!   (0.171 m lateral to the stance hip, not 0.350 m), so the two models are not expected to
//!   agree closely.
//! * g = 9.81 m/s² (the value in the thesis's code; the static section does not state g).
//! * The x-axis range of fig. 4.20 is not stated in the text; [`StaticPlanarModel::figure_4_20`]
//!   takes the angles from the caller.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::STANDARD_GRAVITY;

/// The crutch loads drawn in fig. 4.20, as fractions of body weight: no crutch, 12.5 % and
/// 25 % BW.
pub const FIGURE_4_20_LOAD_FRACTIONS: [f64; 3] = [0.0, 0.125, 0.25];

/// Errors of the static planar model: non-physical or non-finite input, named.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StaticsError {
    /// An input is NaN or infinite.
    #[error("{name} must be a finite number, got {value}")]
    NotFinite {
        /// Which input.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// An input that cannot be negative is negative (a load, a friction coefficient, a
    /// distance).
    #[error("{name} must not be negative, got {value}")]
    Negative {
        /// Which input.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// An input that must be strictly positive is zero or negative (mass, gravity, the
    /// abductor moment arm D1).
    #[error("{name} must be positive, got {value}")]
    NotPositive {
        /// Which input.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A fraction of body weight above 1.
    #[error("{name} is a fraction of body weight and must be at most 1, got {value}")]
    FractionAboveOne {
        /// Which input.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A crutch angle outside the open interval (−π/2, π/2) from the vertical.
    #[error("crutch angle β must lie strictly between −π/2 and π/2 rad from the vertical, got {beta} rad")]
    AngleOutOfRange {
        /// The angle given, rad.
        beta: f64,
    },
    /// A relative quantity was asked for, but the no-crutch abductor moment it is relative
    /// to is zero (the COG is over the hip: D2 = 0 or 5/6 BW set to 0).
    #[error("the no-crutch hip abductor moment is zero (D2 = {d2} m), so a reduction relative to it is undefined")]
    ZeroReference {
        /// The COG offset D2 of the model, m.
        d2: f64,
    },
    /// A sampled series was asked for with fewer than two points.
    #[error("an angle grid needs at least 2 points, got {n}")]
    TooFewPoints {
        /// The number of points asked for.
        n: usize,
    },
    /// No crutch load at angle β can balance the pelvis: the crutch's lever arm
    /// cos β·(D2 + D3) + sin β·D4 is zero or negative.
    #[error("at β = {beta} rad the crutch has no positive lever arm about the hip ({arm} m), so no load compensates the abductors")]
    NoLeverArm {
        /// The angle given, rad.
        beta: f64,
        /// The lever arm cos β·(D2 + D3) + sin β·D4, m.
        arm: f64,
    },
}

fn finite(name: &'static str, value: f64) -> Result<f64, StaticsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(StaticsError::NotFinite { name, value })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<f64, StaticsError> {
    finite(name, value)?;
    if value < 0.0 {
        Err(StaticsError::Negative { name, value })
    } else {
        Ok(value)
    }
}

fn positive(name: &'static str, value: f64) -> Result<f64, StaticsError> {
    finite(name, value)?;
    if value <= 0.0 {
        Err(StaticsError::NotPositive { name, value })
    } else {
        Ok(value)
    }
}

fn fraction(name: &'static str, value: f64) -> Result<f64, StaticsError> {
    non_negative(name, value)?;
    if value > 1.0 {
        Err(StaticsError::FractionAboveOne { name, value })
    } else {
        Ok(value)
    }
}

fn crutch_angle(beta: f64) -> Result<f64, StaticsError> {
    finite("crutch angle β", beta)?;
    if beta.abs() >= std::f64::consts::FRAC_PI_2 {
        Err(StaticsError::AngleOutOfRange { beta })
    } else {
        Ok(beta)
    }
}

/// The load on a contralateral crutch or cane: a fraction of body weight, directed at an
/// angle β from the vertical in the frontal plane (β > 0: wide stance, tip lateral to the
/// shoulder).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrutchLoad {
    /// Crutch force magnitude CF as a fraction of body weight BW = m·g (0.1 = 10 % BW).
    pub load_fraction: f64,
    /// Angle β of the crutch force from the vertical in the frontal plane, rad.
    pub angle: f64,
}

impl CrutchLoad {
    /// No crutch: zero load (eq. 1.1).
    pub fn none() -> Self {
        Self {
            load_fraction: 0.0,
            angle: 0.0,
        }
    }

    /// A vertical crutch or cane carrying `load_fraction` of BW (eq. 1.2).
    pub fn vertical(load_fraction: f64) -> Self {
        Self {
            load_fraction,
            angle: 0.0,
        }
    }

    /// A crutch carrying `load_fraction` of BW at `angle` rad from the vertical (eq. 4.1).
    pub fn angled(load_fraction: f64, angle: f64) -> Self {
        Self {
            load_fraction,
            angle,
        }
    }

    /// Checks the load: finite, 0 ≤ load_fraction ≤ 1, |β| < π/2.
    ///
    /// # Errors
    /// [`StaticsError`] naming the first non-finite, negative or out-of-range parameter.
    pub fn validate(&self) -> Result<(), StaticsError> {
        fraction("crutch load fraction", self.load_fraction)?;
        crutch_angle(self.angle)?;
        Ok(())
    }
}

impl Default for CrutchLoad {
    fn default() -> Self {
        Self::none()
    }
}

/// Parameters of the static planar model (fig. 4.19). Distances in metres, measured in the
/// frontal plane from O, the centre of the stance hip joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticPlanarModel {
    /// Body mass m, kg (BW = m·g).
    pub body_mass: f64,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// Fraction of BW carried above the stance hip (5/6: the stance leg, 1/6 BW, excluded).
    pub supported_weight_fraction: f64,
    /// D1: moment arm of the hip abductor force about O, m (> 0).
    pub d1: f64,
    /// D2: horizontal distance from O to the line of action of the supported weight
    /// (the COG), towards the swing side, m. Torso tilt and hip hiking reduce it; it may be
    /// zero or negative when the COG is over or past the stance hip.
    pub d2: f64,
    /// D3: horizontal distance from the COG to the crutch force's point of application
    /// (the swing-side shoulder), m (≥ 0).
    pub d3: f64,
    /// D4: vertical distance from O to the crutch force's point of application, m (≥ 0).
    pub d4: f64,
}

impl StaticPlanarModel {
    /// The thesis's values (section 4.2.1, from Neumann): D1 = 4.39 cm, D2 = 8.64 cm,
    /// D3 = 26.36 cm, D4 = 53.9 cm (see the module docs for why 53.9 cm is D4), 5/6 BW
    /// supported, body mass 77 kg, g = 9.81 m/s².
    pub fn thesis() -> Self {
        Self {
            body_mass: 77.0,
            gravity: STANDARD_GRAVITY,
            supported_weight_fraction: 5.0 / 6.0,
            d1: 0.0439,
            d2: 0.0864,
            d3: 0.2636,
            d4: 0.539,
        }
    }

    /// Checks every parameter: finite; mass, gravity and D1 positive; D3, D4 non-negative;
    /// the supported weight fraction in [0, 1]; D2 any finite value.
    ///
    /// # Errors
    /// [`StaticsError`] naming the first non-finite, negative or out-of-range parameter.
    pub fn validate(&self) -> Result<(), StaticsError> {
        positive("body mass", self.body_mass)?;
        positive("gravity", self.gravity)?;
        fraction("supported weight fraction", self.supported_weight_fraction)?;
        positive("D1 (abductor moment arm)", self.d1)?;
        finite("D2 (hip to COG)", self.d2)?;
        non_negative("D3 (COG to crutch point)", self.d3)?;
        non_negative("D4 (height of crutch point)", self.d4)?;
        Ok(())
    }

    /// Body weight BW = m·g, N.
    ///
    /// # Errors
    /// The parameters' [`StaticsError`] (see `validate`).
    pub fn body_weight(&self) -> Result<f64, StaticsError> {
        self.validate()?;
        Ok(self.body_mass * self.gravity)
    }

    /// Lever arm of a unit crutch force at angle β about O, m:
    /// cos β·(D2 + D3) + sin β·D4 (the bracket of eq. 4.1).
    ///
    /// # Errors
    /// [`StaticsError`] for non-physical parameters or a crutch angle out of range.
    pub fn crutch_lever_arm(&self, beta: f64) -> Result<f64, StaticsError> {
        self.validate()?;
        let beta = crutch_angle(beta)?;
        Ok(beta.cos() * (self.d2 + self.d3) + beta.sin() * self.d4)
    }

    /// Hip abductor moment M_abd = HAF·D1 needed for static equilibrium, per kg of body
    /// mass, N·m/kg (eq. 4.1 divided by m; eqs. 1.1 and 1.2 as its special cases).
    /// Negative: the crutch over-compensates.
    ///
    /// # Errors
    /// [`StaticsError`] for non-physical parameters, load or angle.
    pub fn abductor_moment_per_kg(&self, crutch: CrutchLoad) -> Result<f64, StaticsError> {
        self.validate()?;
        crutch.validate()?;
        let arm = self.crutch_lever_arm(crutch.angle)?;
        Ok(self.gravity * (self.supported_weight_fraction * self.d2 - crutch.load_fraction * arm))
    }

    /// Hip abductor moment M_abd = HAF·D1 needed for static equilibrium, N·m (eq. 4.1).
    ///
    /// # Errors
    /// [`StaticsError`] for non-physical parameters, load or angle.
    pub fn abductor_moment(&self, crutch: CrutchLoad) -> Result<f64, StaticsError> {
        Ok(self.abductor_moment_per_kg(crutch)? * self.body_mass)
    }

    /// Hip abductor muscle force HAF = M_abd / D1, N (eq. 4.1 solved for HAF).
    ///
    /// # Errors
    /// [`StaticsError`] for non-physical parameters, load or angle.
    pub fn abductor_force(&self, crutch: CrutchLoad) -> Result<f64, StaticsError> {
        Ok(self.abductor_moment(crutch)? / self.d1)
    }

    /// Fractional reduction of the abductor moment by the crutch, relative to no crutch:
    /// 1 − M_abd(crutch)/M_abd(none). 0.486 for a vertical 10 % BW cane with the thesis's
    /// values (the "almost a 50 % reduction" of section 1.1.2); above 1 when the crutch
    /// over-compensates.
    ///
    /// # Errors
    /// [`StaticsError::ZeroReference`] when the moment without crutch is zero, and those of the
    /// moments.
    pub fn moment_reduction(&self, crutch: CrutchLoad) -> Result<f64, StaticsError> {
        let reference = self.abductor_moment_per_kg(CrutchLoad::none())?;
        if reference == 0.0 {
            return Err(StaticsError::ZeroReference { d2: self.d2 });
        }
        Ok(1.0 - self.abductor_moment_per_kg(crutch)? / reference)
    }

    /// Crutch load (fraction of BW) at angle β that makes the abductor moment exactly zero:
    /// (5/6)·D2 / (cos β·(D2 + D3) + sin β·D4). Not a number the thesis quotes for the static
    /// model (its 10-DOF inverse model gives ≈ 40 % BW vertical and 30 % at 12°, chapter 5).
    /// The result may exceed 1 (no feasible crutch load) and is returned as computed.
    ///
    /// # Errors
    /// [`StaticsError::NoLeverArm`] when the crutch has no lever arm at that angle, and the
    /// parameters' errors.
    pub fn full_compensation_load_fraction(&self, beta: f64) -> Result<f64, StaticsError> {
        let arm = self.crutch_lever_arm(beta)?;
        if arm <= 0.0 {
            return Err(StaticsError::NoLeverArm { beta, arm });
        }
        Ok(self.supported_weight_fraction * self.d2 / arm)
    }

    /// One line of fig. 4.20: the abductor moment (N·m/kg) against crutch angle for a fixed
    /// load fraction, at the given angles (rad).
    ///
    /// # Errors
    /// [`StaticsError`] for non-physical parameters, load or angles.
    pub fn moment_curve(
        &self,
        load_fraction: f64,
        angles: &[f64],
    ) -> Result<MomentSeries, StaticsError> {
        let moments = angles
            .iter()
            .map(|&beta| self.abductor_moment_per_kg(CrutchLoad::angled(load_fraction, beta)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(MomentSeries {
            load_fraction,
            angles: angles.to_vec(),
            moment_per_kg: moments,
        })
    }

    /// The three static-model lines of fig. 4.20 (no crutch, 12.5 % BW, 25 % BW; see
    /// [`FIGURE_4_20_LOAD_FRACTIONS`]) at the given crutch angles (rad). The thesis does not
    /// state the plotted angle range; [`figure_4_20_angles`] gives an even grid.
    ///
    /// # Errors
    /// [`StaticsError`] for non-physical parameters.
    pub fn figure_4_20(&self, angles: &[f64]) -> Result<Vec<MomentSeries>, StaticsError> {
        FIGURE_4_20_LOAD_FRACTIONS
            .iter()
            .map(|&f| self.moment_curve(f, angles))
            .collect()
    }
}

impl Default for StaticPlanarModel {
    fn default() -> Self {
        Self::thesis()
    }
}

/// A curve of hip abductor moment against crutch angle at one crutch load (a line of
/// fig. 4.20).
#[derive(Debug, Clone, PartialEq)]
pub struct MomentSeries {
    /// Crutch load, fraction of BW.
    pub load_fraction: f64,
    /// Crutch angles β, rad.
    pub angles: Vec<f64>,
    /// Hip abductor moment at each angle, N·m/kg.
    pub moment_per_kg: Vec<f64>,
}

/// `n` evenly spaced crutch angles from 0 to `beta_max` inclusive, rad (an x-axis for
/// fig. 4.20). `n` must be at least 2.
///
/// # Errors
/// [`StaticsError::TooFewPoints`] for fewer than 2 points, [`StaticsError::NotPositive`] for a
/// non-positive range.
pub fn figure_4_20_angles(beta_max: f64, n: usize) -> Result<Vec<f64>, StaticsError> {
    let beta_max = crutch_angle(beta_max)?;
    if beta_max <= 0.0 {
        return Err(StaticsError::NotPositive {
            name: "maximum crutch angle",
            value: beta_max,
        });
    }
    if n < 2 {
        return Err(StaticsError::TooFewPoints { n });
    }
    Ok((0..n)
        .map(|i| beta_max * i as f64 / (n - 1) as f64)
        .collect())
}

/// Largest crutch angle from the vertical before the tip slips, β_max = atan μ, rad, for a
/// Coulomb friction coefficient μ ≥ 0 between footpad and floor (section 4.2.1: μ = 0.5
/// gives 0.46 rad, 26.5°).
///
/// # Errors
/// [`StaticsError`] for a non-finite or negative friction coefficient.
pub fn slip_limit(mu: f64) -> Result<f64, StaticsError> {
    Ok(non_negative("friction coefficient μ", mu)?.atan())
}

/// Whether a crutch at angle β slips on a floor with friction coefficient μ: |tan β| > μ.
///
/// # Errors
/// [`StaticsError`] for a non-finite or out-of-range angle or friction coefficient.
pub fn crutch_slips(beta: f64, mu: f64) -> Result<bool, StaticsError> {
    let beta = crutch_angle(beta)?;
    let mu = non_negative("friction coefficient μ", mu)?;
    Ok(beta.tan().abs() > mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_crutch_is_eq_1_1() -> Result<(), StaticsError> {
        let m = StaticPlanarModel::thesis();
        let got = m.abductor_moment(CrutchLoad::none())?;
        let eq_1_1 = 5.0 / 6.0 * m.body_weight()? * m.d2;
        assert!((got - eq_1_1).abs() < 1e-12);
        Ok(())
    }

    #[test]
    fn vertical_crutch_is_eq_1_2_with_arm_from_hip() -> Result<(), StaticsError> {
        let m = StaticPlanarModel::thesis();
        let cf = 0.1 * m.body_weight()?;
        let haf = m.abductor_force(CrutchLoad::vertical(0.1))?;
        // eq. 1.2 residual with D3' = D2 + D3 measured from O.
        let residual = haf * m.d1 - 5.0 / 6.0 * m.body_weight()? * m.d2 + cf * (m.d2 + m.d3);
        assert!(residual.abs() < 1e-9);
        Ok(())
    }

    #[test]
    fn rejects_bad_parameters() {
        let mut m = StaticPlanarModel::thesis();
        m.d1 = 0.0;
        assert!(matches!(
            m.validate(),
            Err(StaticsError::NotPositive { .. })
        ));
        let mut m = StaticPlanarModel::thesis();
        m.d2 = f64::INFINITY;
        assert!(matches!(m.validate(), Err(StaticsError::NotFinite { .. })));
    }
}
