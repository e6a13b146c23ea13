//! Chapter 1's swing-leg double pendulum (thesis §1.1.5, eqs. 1.3 and 1.4, figs. 1.12–1.15),
//! forward and inverse, on the engine's public API.
//!
//! # The model, for a biomechanist
//!
//! The swing leg is a double pendulum hanging from a fixed hip (fig. 1.12): a thigh (mass
//! m₁, length L₁, COM at a from the hip, inertia I₁ about its COM) and a shank (m₂, L₂, COM
//! at b from the knee, I₂); there is no foot. θ₁ and θ₂ are the thigh's and the shank's angles
//! from the downward vertical, positive forward (the ankle moves in the walking direction).
//! M₁ is the hip torque on the thigh, M₂ the knee torque on the shank (and −M₂ on the thigh),
//! positive forward. The thesis's equations of motion are
//!
//! ```text
//! (I₁ + m₁a² + m₂L₁²) θ̈₁ + m₂bL₁ cos(θ₁−θ₂) θ̈₂ + m₂bL₁ sin(θ₁−θ₂) θ̇₂² + (m₂L₁ + m₁a) g sin θ₁ = M₁ − M₂   (1.3)
//! m₂bL₁ cos(θ₁−θ₂) θ̈₁ + (I₂ + m₂b²) θ̈₂ − m₂bL₁ sin(θ₁−θ₂) θ̇₁² + m₂ g b sin θ₂ = M₂                       (1.4)
//! ```
//!
//! Here they are not typed in: [`SwingPendulum`] builds the two-link tree as URDF text and
//! the engine's ABA (forward) and RNEA (inverse) solve it. Its joint coordinates are the
//! hip angle q₁ = θ₁ and the knee angle q₂ = θ₂ − θ₁ (negative = flexion, OpenSim's sign), so
//! its joint torques are exactly (M₁, M₂): the virtual work M₁δq₁ + M₂δq₂ equals
//! (M₁ − M₂)δθ₁ + M₂δθ₂, the right-hand sides above. `tests/swing_pendulum.rs` checks the
//! engine against eqs. 1.3–1.4 written out.
//!
//! # The thesis's set-up, and what this module has to choose
//!
//! * **Motion and torques.** The thesis fits Neumann's average hip and knee torques (forward)
//!   or angles (inverse) with a 4th-order Fourier series. Neumann's curves are not available;
//!   [`SwingPhase::subject01`] uses the library's stride instead: the planar OpenSim model's
//!   left hip and knee (`data/normal_gait_sagittal_2d.csv`, moments × 72.6 kg), fitted with 4
//!   harmonics over the whole 1.2317 s cycle (the cycle is periodic; a fit over the swing
//!   alone is not). θ₁ = pelvis tilt + hip flexion (the thigh from the vertical),
//!   θ₂ = θ₁ + knee angle.
//! * **Swing phase.** Left toe-off (0.176 of the cycle) to left heel strike (0.509), 0.410 s.
//! * **Segments.** The thesis's own swing thigh and shank ([`PendulumParameters::thesis`],
//!   Appendix C): chapter 1 gives no numbers.
//! * **Initial state** (forward): the fitted angles and velocities at toe-off.

use crate::algorithms::{aba, forward_kinematics, rnea};
use crate::gait::data::{DataError, GaitEvents, Sagittal2d, SUBJECT01_MASS_KG};
use crate::gait::skeleton::SkeletonParameters;
use crate::integrate::{solve, Options};
use crate::model::{Data, FrameId, Model};
use crate::signal::{FourierSeries, TrajectoryError};
use thiserror::Error;

/// Errors of the swing-leg pendulum.
#[derive(Debug, Error)]
pub enum SwingError {
    /// From the engine (URDF text, algorithms).
    #[error(transparent)]
    Engine(#[from] crate::error::Error),
    /// From reading the pendulum's URDF.
    #[error(transparent)]
    Load(Box<crate::io::LoadError>),
    /// From a Fourier fit.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    /// From the stride data.
    #[error(transparent)]
    Data(#[from] DataError),
    /// A parameter is not a positive finite number (or a COM lies outside its segment).
    #[error("swing pendulum: parameter {name} = {value} is not valid ({why})")]
    Parameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        why: &'static str,
    },
    /// The integration failed.
    #[error("swing pendulum: forward integration failed at t = {t} s: {message}")]
    Integration {
        /// Time reached, s.
        t: f64,
        /// The integrator's message.
        message: String,
    },
}

impl From<crate::io::LoadError> for SwingError {
    fn from(e: crate::io::LoadError) -> Self {
        SwingError::Load(Box::new(e))
    }
}

/// The double pendulum's parameters (thesis eqs. 1.3–1.4 symbols), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumParameters {
    /// Thigh mass m₁, kg.
    pub m1: f64,
    /// Shank mass m₂, kg.
    pub m2: f64,
    /// Thigh length L₁ (hip to knee), m.
    pub l1: f64,
    /// Shank length L₂ (knee to ankle), m.
    pub l2: f64,
    /// Hip to thigh COM, a, m.
    pub a: f64,
    /// Knee to shank COM, b, m.
    pub b: f64,
    /// Thigh inertia about its COM (flexion axis), I₁, kg m².
    pub i1: f64,
    /// Shank inertia about its COM (flexion axis), I₂, kg m².
    pub i2: f64,
}

impl PendulumParameters {
    /// The thesis's swing thigh and shank (Appendix C, links 4 and 5): m₁ = 10.34 kg,
    /// L₁ = 0.4222 m, a = 0.4095 L₁, I₁ = 0.199 kg m²; m₂ = 3.16 kg, L₂ = 0.4344 m,
    /// b = 0.4459 L₂, I₂ = 0.0387 kg m² (the inertias about the medio-lateral axis).
    pub fn thesis() -> Self {
        Self::from_skeleton(&SkeletonParameters::thesis())
    }

    /// The swing thigh and shank of a skeleton (inertia about the link's y axis, the flexion
    /// axis).
    pub fn from_skeleton(s: &SkeletonParameters) -> Self {
        let (t, k) = (s.swing_thigh, s.swing_shank);
        PendulumParameters {
            m1: t.mass,
            m2: k.mass,
            l1: t.length,
            l2: k.length,
            a: t.com_offset(),
            b: k.com_offset(),
            i1: t.inertia[1],
            i2: k.inertia[1],
        }
    }

    fn validate(&self) -> Result<(), SwingError> {
        let pos = [
            ("m1", self.m1),
            ("m2", self.m2),
            ("l1", self.l1),
            ("l2", self.l2),
            ("i1", self.i1),
            ("i2", self.i2),
        ];
        for (name, value) in pos {
            if !(value.is_finite() && value > 0.0) {
                return Err(SwingError::Parameter {
                    name,
                    value,
                    why: "must be positive and finite",
                });
            }
        }
        for (name, value, len) in [("a", self.a, self.l1), ("b", self.b, self.l2)] {
            if !(value.is_finite() && (0.0..=len).contains(&value)) {
                return Err(SwingError::Parameter {
                    name,
                    value,
                    why: "must lie on its segment (0 ≤ COM distance ≤ length)",
                });
            }
        }
        Ok(())
    }

    /// The two-link URDF: hip at the origin of a fixed base, links hanging along −z, both
    /// joints about −y so that positive angles swing the leg forward (+x).
    pub fn to_urdf(&self) -> String {
        // Only I_yy enters the planar motion; the other two principal moments are set to
        // I_yy so the body is a valid rigid body (they take no part in sagittal dynamics).
        let inertial = |m: f64, c: f64, i: f64| {
            format!(
                "<inertial><origin xyz=\"0 0 {}\"/><mass value=\"{m}\"/>\
                 <inertia ixx=\"{i}\" iyy=\"{i}\" izz=\"{i}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
                -c
            )
        };
        format!(
            r#"<?xml version="1.0"?>
<robot name="swing_leg_double_pendulum">
  <link name="pelvis"/>
  <joint name="hip" type="continuous">
    <parent link="pelvis"/><child link="thigh"/>
    <origin xyz="0 0 0"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="thigh">{}</link>
  <joint name="knee" type="continuous">
    <parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 {}"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="shank">{}</link>
  <joint name="ankle_fixed" type="fixed">
    <parent link="shank"/><child link="ankle"/>
    <origin xyz="0 0 {}"/>
  </joint>
  <link name="ankle"/>
</robot>
"#,
            inertial(self.m1, self.a, self.i1),
            -self.l1,
            inertial(self.m2, self.b, self.i2),
            -self.l2,
        )
    }
}

/// Joint coordinates (hip q₁, knee q₂) of the thesis's absolute angles (θ₁, θ₂).
pub fn joint_coordinates(theta: [f64; 2]) -> [f64; 2] {
    [theta[0], theta[1] - theta[0]]
}

/// The thesis's absolute angles (θ₁, θ₂) of joint coordinates (q₁, q₂).
pub fn thesis_angles(q: [f64; 2]) -> [f64; 2] {
    [q[0], q[0] + q[1]]
}

/// The swing-leg double pendulum on the engine: the model and its ankle frame.
#[derive(Debug, Clone)]
pub struct SwingPendulum {
    params: PendulumParameters,
    model: Model,
    ankle: FrameId,
}

/// One instant of a pendulum motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumSample {
    /// Time from toe-off, s.
    pub t: f64,
    /// θ₁, θ₂ (rad, from the vertical, + forward).
    pub theta: [f64; 2],
    /// θ̇₁, θ̇₂ (rad/s).
    pub theta_dot: [f64; 2],
    /// θ̈₁, θ̈₂ (rad/s²).
    pub theta_ddot: [f64; 2],
    /// Hip and knee torques M₁, M₂ (N·m, + forward on the distal segment).
    pub torque: [f64; 2],
    /// Ankle position relative to the hip: forward x and vertical z, m.
    pub ankle: [f64; 2],
}

impl SwingPendulum {
    /// Builds the pendulum (through its URDF text).
    ///
    /// # Errors
    /// [`SwingError::Parameter`] for a non-physical parameter; [`SwingError::Engine`] if the
    /// engine refuses the model.
    pub fn new(params: PendulumParameters) -> Result<Self, SwingError> {
        params.validate()?;
        let model = Model::from_urdf_str(&params.to_urdf())?;
        let ankle = model.frame_id("ankle")?;
        Ok(Self {
            params,
            model,
            ankle,
        })
    }

    /// The pendulum with the thesis's segments ([`PendulumParameters::thesis`]).
    ///
    /// # Errors
    /// As [`SwingPendulum::new`] (never for these numbers).
    pub fn thesis() -> Result<Self, SwingError> {
        Self::new(PendulumParameters::thesis())
    }

    /// Its parameters.
    pub fn params(&self) -> &PendulumParameters {
        &self.params
    }

    /// The engine model (joints `hip`, `knee`; frame `ankle`).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Forward dynamics (ABA): θ̈ from θ, θ̇ and the torques (M₁, M₂).
    ///
    /// # Errors
    /// [`SwingError::Engine`] for non-finite input or a `data` of another model.
    pub fn accelerations(
        &self,
        data: &mut Data,
        theta: [f64; 2],
        theta_dot: [f64; 2],
        torque: [f64; 2],
    ) -> Result<[f64; 2], SwingError> {
        let q = joint_coordinates(theta);
        let v = joint_coordinates(theta_dot);
        let a = aba(&self.model, data, &q, &v, &torque)?;
        Ok(thesis_angles([a[0], a[1]]))
    }

    /// Inverse dynamics (RNEA): the torques (M₁, M₂) that give θ̈ at θ, θ̇.
    ///
    /// # Errors
    /// As [`SwingPendulum::accelerations`].
    pub fn torques(
        &self,
        data: &mut Data,
        theta: [f64; 2],
        theta_dot: [f64; 2],
        theta_ddot: [f64; 2],
    ) -> Result<[f64; 2], SwingError> {
        let q = joint_coordinates(theta);
        let v = joint_coordinates(theta_dot);
        let a = joint_coordinates(theta_ddot);
        let tau = rnea(&self.model, data, &q, &v, &a)?;
        Ok([tau[0], tau[1]])
    }

    /// The ankle's position relative to the hip, (forward x, vertical z), m (fig. 1.14).
    ///
    /// # Errors
    /// As [`SwingPendulum::accelerations`].
    pub fn ankle_position(&self, data: &mut Data, theta: [f64; 2]) -> Result<[f64; 2], SwingError> {
        forward_kinematics(&self.model, data, &joint_coordinates(theta))?;
        let p =
            data.frame_position(self.ankle)
                .ok_or_else(|| crate::error::Error::UnknownName {
                    kind: crate::error::NameKind::Frame,
                    name: "ankle".into(),
                })?;
        Ok([p.x, p.z])
    }

    /// Forward dynamics over `[0, duration]` from `(θ, θ̇)(0)` under the torques
    /// `torque(t)`, sampled every `dt` (thesis figs. 1.13, 1.14). Dormand–Prince 5(4) with
    /// `rtol`/`atol` as given.
    ///
    /// # Errors
    /// [`SwingError::Integration`] if the integrator fails; [`SwingError::Parameter`] for a
    /// non-positive `duration` or `dt`.
    pub fn simulate(
        &self,
        torque: &dyn Fn(f64) -> [f64; 2],
        theta0: [f64; 2],
        theta_dot0: [f64; 2],
        duration: f64,
        dt: f64,
        tolerances: (f64, f64),
    ) -> Result<Vec<PendulumSample>, SwingError> {
        for (name, value) in [("duration", duration), ("dt", dt)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SwingError::Parameter {
                    name,
                    value,
                    why: "must be positive and finite",
                });
            }
        }
        // Every dt from 0, and the end itself (the last interval may be shorter).
        let n = (duration / dt - 1e-9).ceil().max(1.0) as usize;
        let output_times = (0..n)
            .map(|k| k as f64 * dt)
            .chain(std::iter::once(duration))
            .collect();
        let opts = Options {
            rtol: tolerances.0,
            atol: tolerances.1,
            max_step: dt,
            output_times,
            ..Options::default()
        };
        let mut data = self.model.data();
        let y0 = [theta0[0], theta0[1], theta_dot0[0], theta_dot0[1]];
        let sol = solve(
            |t, y, dy| -> Result<(), crate::error::Error> {
                let m = torque(t);
                let q = joint_coordinates([y[0], y[1]]);
                let v = joint_coordinates([y[2], y[3]]);
                let a = aba(&self.model, &mut data, &q, &v, &m)?;
                let th = thesis_angles([a[0], a[1]]);
                dy[0] = y[2];
                dy[1] = y[3];
                dy[2] = th[0];
                dy[3] = th[1];
                Ok(())
            },
            0.0,
            &y0,
            duration,
            &opts,
            &[],
        )
        .map_err(|e| SwingError::Integration {
            t: e.time().unwrap_or(0.0),
            message: e.to_string(),
        })?;
        let mut data = self.model.data();
        sol.output_times()
            .iter()
            .zip(sol.output_states())
            .map(|(&t, y)| {
                let theta = [y[0], y[1]];
                let theta_dot = [y[2], y[3]];
                let m = torque(t);
                let theta_ddot = self.accelerations(&mut data, theta, theta_dot, m)?;
                let ankle = self.ankle_position(&mut data, theta)?;
                Ok(PendulumSample {
                    t,
                    theta,
                    theta_dot,
                    theta_ddot,
                    torque: m,
                    ankle,
                })
            })
            .collect()
    }

    /// Inverse dynamics along a prescribed motion (fig. 1.15): at each time of `times`, the
    /// torques that make the pendulum follow `motion(t) = (θ, θ̇, θ̈)`.
    ///
    /// # Errors
    /// As [`SwingPendulum::accelerations`].
    pub fn inverse(
        &self,
        motion: &dyn Fn(f64) -> ([f64; 2], [f64; 2], [f64; 2]),
        times: &[f64],
    ) -> Result<Vec<PendulumSample>, SwingError> {
        let mut data = self.model.data();
        times
            .iter()
            .map(|&t| {
                let (theta, theta_dot, theta_ddot) = motion(t);
                let torque = self.torques(&mut data, theta, theta_dot, theta_ddot)?;
                let ankle = self.ankle_position(&mut data, theta)?;
                Ok(PendulumSample {
                    t,
                    theta,
                    theta_dot,
                    theta_ddot,
                    torque,
                    ankle,
                })
            })
            .collect()
    }
}

/// Which measured angle is the thigh's θ₁ (the thesis: "the angle of the thigh relative to the
/// vertical").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ThighAngle {
    /// The thigh's angle from the vertical: pelvis tilt + hip flexion (the default, the
    /// thesis's definition).
    #[default]
    FromVertical,
    /// Hip flexion alone (the thigh relative to the pelvis, as clinical curves give it).
    HipFlexion,
}

/// The measured swing phase: Fourier fits of the swing leg's absolute angles and joint
/// moments over the gait cycle, and the swing window.
#[derive(Debug, Clone)]
pub struct SwingPhase {
    /// θ₁ (thigh from vertical), rad, of trial time.
    pub theta1: FourierSeries,
    /// θ₂ (shank from vertical), rad, of trial time.
    pub theta2: FourierSeries,
    /// Hip moment M₁, N·m, of trial time.
    pub hip_moment: FourierSeries,
    /// Knee moment M₂, N·m, of trial time.
    pub knee_moment: FourierSeries,
    /// Trial time of toe-off, s.
    pub toe_off_s: f64,
    /// Duration of swing (toe-off to heel strike), s.
    pub duration_s: f64,
    /// The measured samples inside the swing: (time from toe-off s, θ₁, θ₂, M₁, M₂).
    pub measured: Vec<[f64; 5]>,
}

impl SwingPhase {
    /// Harmonics of the thesis's fits ("4th order Fourier series", §1.1.5.1).
    pub const HARMONICS: usize = 4;

    /// The left leg's swing of the library's stride (module docs): the planar model's angles
    /// and moments, 4 harmonics over the cycle, left toe-off to left heel strike.
    ///
    /// # Errors
    /// [`SwingError::Data`] if the embedded file cannot be read (never), [`SwingError::Trajectory`]
    /// if a fit fails.
    pub fn subject01() -> Result<Self, SwingError> {
        Self::subject01_with(ThighAngle::FromVertical)
    }

    /// As [`SwingPhase::subject01`] with another reading of θ₁.
    ///
    /// # Errors
    /// As [`SwingPhase::subject01`].
    pub fn subject01_with(thigh: ThighAngle) -> Result<Self, SwingError> {
        let d = Sagittal2d::embedded()?;
        Self::from_sagittal(
            &d,
            &GaitEvents::SUBJECT01_WALK1,
            SUBJECT01_MASS_KG,
            Self::HARMONICS,
            thigh,
        )
    }

    /// The left leg's swing of a planar stride with its events, the subject's mass (kg), the
    /// number of harmonics and the reading of θ₁.
    ///
    /// # Errors
    /// [`SwingError::Trajectory`] if a fit fails (too few samples in the cycle).
    pub fn from_sagittal(
        d: &Sagittal2d,
        events: &GaitEvents,
        body_mass_kg: f64,
        harmonics: usize,
        thigh: ThighAngle,
    ) -> Result<Self, SwingError> {
        let rows: Vec<_> = d
            .samples
            .iter()
            .filter(|s| (0.0..1.0).contains(&s.cycle))
            .collect();
        let t: Vec<f64> = rows.iter().map(|s| s.time_s).collect();
        let tilt = match thigh {
            ThighAngle::FromVertical => 1.0,
            ThighAngle::HipFlexion => 0.0,
        };
        let th1 = |s: &crate::gait::data::Sagittal2dSample| {
            (tilt * s.pelvis_tilt + s.hip_flexion_l).to_radians()
        };
        let th2 = |s: &crate::gait::data::Sagittal2dSample| th1(s) + s.knee_angle_l.to_radians();
        let col = |f: &dyn Fn(&crate::gait::data::Sagittal2dSample) -> f64| -> Vec<f64> {
            rows.iter().map(|s| f(s)).collect()
        };
        let period = events.cycle_time_s;
        let fit = |v: Vec<f64>| FourierSeries::fit(&t, &v, period, harmonics);
        let toe_off_s = events.time_of_cycle(events.left_toe_off);
        let heel_strike_s = events.time_of_cycle(events.left_heel_strike);
        let measured = d
            .samples
            .iter()
            .filter(|s| s.time_s >= toe_off_s && s.time_s <= heel_strike_s)
            .map(|s| {
                [
                    s.time_s - toe_off_s,
                    th1(s),
                    th2(s),
                    s.hip_flexion_l_moment * body_mass_kg,
                    s.knee_angle_l_moment * body_mass_kg,
                ]
            })
            .collect();
        Ok(Self {
            theta1: fit(col(&th1))?,
            theta2: fit(col(&th2))?,
            hip_moment: fit(col(&|s| s.hip_flexion_l_moment * body_mass_kg))?,
            knee_moment: fit(col(&|s| s.knee_angle_l_moment * body_mass_kg))?,
            toe_off_s,
            duration_s: heel_strike_s - toe_off_s,
            measured,
        })
    }

    /// The fitted motion at time `t` from toe-off: (θ, θ̇, θ̈).
    pub fn motion(&self, t: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (a, ad, add) = self.theta1.eval(self.toe_off_s + t);
        let (b, bd, bdd) = self.theta2.eval(self.toe_off_s + t);
        ([a, b], [ad, bd], [add, bdd])
    }

    /// The fitted torques (M₁, M₂) at time `t` from toe-off.
    pub fn torque(&self, t: f64) -> [f64; 2] {
        [
            self.hip_moment.value(self.toe_off_s + t),
            self.knee_moment.value(self.toe_off_s + t),
        ]
    }
}
