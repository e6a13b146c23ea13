//! The thesis's 6-DOF forward dynamics of single support (section 3.2, section 4.1, Appendix C
//! `FD_work_angled_crutch*.nb`), as a library: [`ForwardStudy`] → [`ForwardRun`].
//!
//! # Model
//!
//! Coordinates `z = (φ1, φ2, θ3, ψ3, φ4, φ5)` (stance shank and thigh angles, pelvic rotation and
//! obliquity, swing thigh and shank angles;
//! [`COORDINATE_NAMES`](crate::gait::coordinates::COORDINATE_NAMES)) drive the 12-joint gait
//! skeleton through the constant map `q = G·z + q0` (docs/model.md, "The thesis's two dynamic
//! models, in joint terms"): `st_ankle_flex = φ1`, `st_knee = φ2 − φ1`, `st_hip_flex = −φ2` (pelvic tilt held at
//! 0), `st_hip_add = ψ3`, `st_hip_rot = θ3`, `sw_hip_rot = −θ3`, `sw_hip_add = −ψ3`,
//! `sw_hip_flex = φ4`, `sw_knee = φ5 − φ4`, `lumbar_bend = ψ6` (the torso tilt, constant, in
//! `q0`), `st_ankle_add = lumbar_flex = 0`. The pelvis is then exactly `R_x(ψ3)·R_z(θ3)` (the
//! thesis's `C1`, which it linearises: eqs. 3.34–3.35; here the rotations are exact) and the
//! swing thigh is `R_y(φ4)` in the world's sagittal plane (the code's reading, eq. 3.36).
//!
//! Equations of motion, explicit-constraint form (RBDA §8.1, eq. 8.4 with a constant `G`):
//! `Gᵀ M(q) G · z̈ = Gᵀ (τ + Jᵀ F − C(q, q̇) q̇ − g(q))`, with `q̇ = G ż`, solved by Cholesky. `M` is
//! the CRBA mass matrix, `C q̇ + g` the RNEA bias, `Jᵀ F` the crutch force at the shoulder (eq.
//! 3.29: `Q = F · ∂r_crutch/∂z`). `Gᵀ τ` reproduces the thesis's generalized forces (eqs.
//! 3.46–3.60: `Q_φ1 = M1y − M2y`, `Q_φ2 = M2y − M3y`, `Q_θ3 = M3z`, `Q_ψ3 = M3x`,
//! `Q_φ4 = M4y − M5y`, `Q_φ5 = M5y`). `G` and the reduced solve are
//! `gait::coordinates::ThesisCoordinates` / `linear::LinearCoordinates`
//! (`forward_dynamics_ext`, the crutch as an external force at the shoulder).
//!
//! # Torque modes ([`TorqueMode`])
//!
//! * [`TorqueMode::NormalGaitMoments`] — the thesis: the joint torques are the measured
//!   normal-gait moments (N·m/kg × body mass) at the seven joints the thesis drives
//!   (`st_ankle_flex` M1y, `st_knee` M2y, `st_hip_flex` M3y, `st_hip_add` M3x, `st_hip_rot`
//!   M3z, `sw_hip_flex` M4y, `sw_knee` M5y). Open loop, the model falls: a footless 6-DOF model
//!   is not the body that produced the moments.
//! * [`TorqueMode::InverseDynamicsBaseline`] — not in the thesis: the baseline joint torques are
//!   this model's own inverse dynamics (RNEA on the tree) along the normal-gait 6-DOF
//!   trajectory, so the unperturbed run reproduces normal gait (to the integrator's tolerance,
//!   amplified by the model's instability); each case changes only its perturbation.
//!
//! # Perturbations ([`Perturbation`])
//!
//! Weakness is a per-joint strength scale (`strength`: joint name → factor multiplying that
//! joint's baseline torque; hip-abductor weakness is `st_hip_add`, ankle plantarflexor weakness
//! `st_ankle_flex`, …); torso tilt is `lumbar_bend = ψ6` (positive over the stance leg); hip
//! hiking adds to the initial obliquity ψ3(0); a crutch is a constant force at the shoulder
//! `CF·(0, −sin β, cos β)`.
//!
//! # Quirks of the thesis's code ([`CodeQuirks`])
//!
//! Each is a named switch, off by default (corrected physics); [`CodeQuirks::thesis_code`]
//! turns all on. See the field docs and docs/forward-dynamics.md.
//!
//! # Events
//!
//! A run starts at the beginning of single support from the normal-gait state and ends at the
//! end of single support, or earlier at a terminal [`StopEvents`] event: the swing toe (distal
//! end of the swing shank) reaching the floor, or the pelvis centre of mass falling below a
//! stated height. The toe-strike instant is always recorded, terminal or not.

mod case;
mod config;
mod map;
pub mod metrics;
mod record;
mod reference;
mod run;

pub use crate::gait::data::Timing;
pub use case::leg_distance;
pub use config::*;
pub use map::ThesisMap;
pub use metrics::MetricJoints;
pub use record::*;
pub use reference::NormalGaitReference;
pub use run::{compare_baselines, run_all, BaselineComparison};
