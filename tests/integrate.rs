//! Closed-form checks of the Dormand–Prince 5(4) integrator.

use gait_dyn::integrate::{solve, Direction, Event, IntegrateError, Options, Status};
use std::convert::Infallible;
use std::f64::consts::PI;

fn oscillator(_t: f64, y: &[f64], d: &mut [f64]) -> Result<(), Infallible> {
    d[0] = y[1];
    d[1] = -y[0];
    Ok(())
}

fn tight() -> Options {
    Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    }
}

#[test]
fn exponential_decay_rtol_1e10() {
    let lambda = 2.0;
    let f = |_t: f64, y: &[f64], d: &mut [f64]| -> Result<(), Infallible> {
        d[0] = -lambda * y[0];
        Ok(())
    };
    let sol = solve(f, 0.0, &[3.0], 4.0, &tight(), &[]).unwrap();
    let mut max_rel = 0.0f64;
    for (t, y) in sol.times().iter().zip(sol.states()) {
        let exact = 3.0 * (-lambda * t).exp();
        max_rel = max_rel.max(((y[0] - exact) / exact).abs());
    }
    println!("decay: max relative error {max_rel:e}, {} steps", sol.len());
    // Measured about 1e-10 (tolerance proportionality of DOPRI5); allow 10x.
    assert!(max_rel < 1e-9, "max relative error {max_rel:e}");
}

#[test]
fn harmonic_oscillator_rtol_1e10() {
    let t_end = 10.0 * 2.0 * PI;
    let sol = solve(oscillator, 0.0, &[1.0, 0.0], t_end, &tight(), &[]).unwrap();
    let mut max_err = 0.0f64;
    for (t, y) in sol.times().iter().zip(sol.states()) {
        max_err = max_err
            .max((y[0] - t.cos()).abs())
            .max((y[1] + t.sin()).abs());
    }
    println!(
        "oscillator (10 periods): max abs error {max_err:e}, {} steps",
        sol.len()
    );
    assert!(max_err < 1e-8, "max error {max_err:e}");
}

#[test]
fn oscillator_energy_drift_over_100_periods() {
    let t_end = 100.0 * 2.0 * PI;
    let sol = solve(oscillator, 0.0, &[1.0, 0.0], t_end, &tight(), &[]).unwrap();
    let e0 = 0.5;
    let mut drift = 0.0f64;
    for y in sol.states() {
        drift = drift.max(((0.5 * (y[0] * y[0] + y[1] * y[1]) - e0) / e0).abs());
    }
    println!("energy drift over 100 periods: {drift:e}");
    // DOPRI5 is not symplectic, so energy drifts (secularly); measured 1.5e-8 after 100
    // periods at rtol 1e-10 (about 2000 steps per 10 periods).
    assert!(drift < 5e-8, "relative energy drift {drift:e}");
}

#[test]
fn falling_ball_hits_ground_at_exact_time() {
    let g = 9.81;
    let h0 = 2.0;
    let f = |_t: f64, y: &[f64], d: &mut [f64]| -> Result<(), Infallible> {
        d[0] = y[1];
        d[1] = -g;
        Ok(())
    };
    let ground = Event::new("ground", |_t, y: &[f64]| y[0])
        .direction(Direction::Falling)
        .terminal(true);
    // A non-terminal event halfway down, and a rising one that must never fire.
    let half = Event::new("half", |_t, y: &[f64]| y[0] - 1.0).direction(Direction::Falling);
    let up = Event::new("up", |_t, y: &[f64]| y[0] - 1.0).direction(Direction::Rising);
    let evs = [ground, half, up];
    let opts = Options {
        output_times: vec![0.1, 0.5, 0.9],
        ..Options::default()
    };
    let sol = solve(f, 0.0, &[h0, 0.0], 10.0, &opts, &evs).unwrap();
    let t_hit = (2.0 * h0 / g).sqrt();
    let t_half = (2.0 * (h0 - 1.0) / g).sqrt();
    assert_eq!(sol.status(), Status::Terminated { event: 0 });
    assert_eq!(sol.events().len(), 2);
    let half_ev = &sol.events()[0];
    let hit = &sol.events()[1];
    assert_eq!(half_ev.name, "half");
    assert!(!half_ev.terminal && !half_ev.rising);
    assert!((half_ev.t - t_half).abs() < 1e-9, "half at {}", half_ev.t);
    assert_eq!(hit.index, 0);
    println!("ground hit error {:e}", (hit.t - t_hit).abs());
    assert!((hit.t - t_hit).abs() < 1e-9, "hit at {} vs {t_hit}", hit.t);
    assert!(hit.y[0].abs() < 1e-9);
    assert!((hit.y[1] + g * t_hit).abs() < 1e-9);
    assert_eq!(sol.final_time(), Some(hit.t));
    // Output times after the terminal event are not produced; the others are exact (the
    // motion is a quadratic, which the 4th-order dense output reproduces).
    assert_eq!(sol.output_times(), &[0.1, 0.5]);
    for (i, &t) in sol.output_times().iter().enumerate() {
        assert!((sol.output_state(i).unwrap()[0] - (h0 - 0.5 * g * t * t)).abs() < 1e-12);
    }
}

#[test]
fn rising_zero_crossings_of_cosine() {
    // y0 = cos t rises through zero at t = 3π/2 + 2πk.
    let ev = [Event::new("up", |_t, y: &[f64]| y[0]).direction(Direction::Rising)];
    let sol = solve(oscillator, 0.0, &[1.0, 0.0], 20.0 * PI, &tight(), &ev).unwrap();
    assert_eq!(sol.events().len(), 10);
    for (k, e) in sol.events().iter().enumerate() {
        let exact = 1.5 * PI + 2.0 * PI * k as f64;
        assert!(
            e.rising && (e.t - exact).abs() < 1e-9,
            "event {k} at {}",
            e.t
        );
    }
    assert_eq!(sol.status(), Status::Completed);
}

#[test]
fn blow_up_of_y_squared_is_a_divergence_error() {
    // y' = y², y(0) = 1: y = 1/(1 − t) blows up at t = 1.
    let f = |_t: f64, y: &[f64], d: &mut [f64]| -> Result<(), Infallible> {
        d[0] = y[0] * y[0];
        Ok(())
    };
    let err = solve(f, 0.0, &[1.0], 2.0, &Options::default(), &[]).unwrap_err();
    println!("{err}");
    // y stays finite (≈ 1e15) while the step needed falls below rounding of t ≈ 1.
    assert!(
        matches!(err, IntegrateError::StepSizeUnderflow { .. }),
        "{err}"
    );
    let t = err.time().unwrap();
    assert!((t - 1.0).abs() < 1e-6, "stopped at t = {t}");
    assert_eq!(err.index(), Some(0));
    let partial = err.partial().unwrap();
    // Nothing lost: the trajectory up to the blow-up, accurate where it was accepted.
    assert!(partial.len() > 10);
    assert!(partial.times().windows(2).all(|w| w[1] > w[0]));
    // The numerical singularity sits a few 1e-7 from t = 1, so check accuracy away from it.
    for (t, y) in partial
        .times()
        .iter()
        .zip(partial.states())
        .filter(|(t, _)| **t < 0.99)
    {
        let exact = 1.0 / (1.0 - t);
        assert!(((y[0] - exact) / exact).abs() < 1e-4, "t = {t}");
    }
    assert!(partial.final_state().unwrap()[0] > 1e4);
}

#[test]
fn max_steps_error_keeps_trajectory() {
    let opts = Options {
        max_steps: 5,
        max_step: 0.01,
        initial_step: Some(0.01),
        ..Options::default()
    };
    let err = solve(oscillator, 0.0, &[1.0, 0.0], 1.0, &opts, &[]).unwrap_err();
    match &err {
        IntegrateError::MaxSteps {
            t,
            max_steps,
            partial,
            ..
        } => {
            assert_eq!(*max_steps, 5);
            assert_eq!(partial.len(), 6);
            assert!((t - 0.05).abs() < 1e-12);
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn non_finite_derivative_is_reported_with_index() {
    let f = |t: f64, y: &[f64], d: &mut [f64]| -> Result<(), Infallible> {
        d[0] = y[1];
        d[1] = if t > 0.5 { f64::NAN } else { -y[0] };
        Ok(())
    };
    let err = solve(f, 0.0, &[1.0, 0.0], 1.0, &Options::default(), &[]).unwrap_err();
    match &err {
        IntegrateError::NonFiniteDerivative { t, index, partial } => {
            assert_eq!(*index, 1);
            assert!((t - 0.5).abs() < 1e-9, "t = {t}");
            assert!(partial.final_time().unwrap() <= 0.5);
            assert!(partial.final_time().unwrap() > 0.5 - 1e-9);
        }
        other => panic!("unexpected {other}"),
    }
}

#[derive(Debug, thiserror::Error)]
#[error("singular inertia at body {0}")]
struct Singular(usize);

#[test]
fn rhs_error_propagates_with_source() {
    let f = |t: f64, y: &[f64], d: &mut [f64]| -> Result<(), Singular> {
        if t > 0.25 {
            return Err(Singular(7));
        }
        d[0] = -y[0];
        Ok(())
    };
    let err = solve(f, 0.0, &[1.0], 1.0, &Options::default(), &[]).unwrap_err();
    let t = err.time().unwrap();
    assert!(t > 0.25);
    match &err {
        IntegrateError::Rhs {
            source, partial, ..
        } => {
            assert_eq!(source.0, 7);
            assert!(partial.final_time().unwrap() <= 0.25);
            assert!(partial.len() >= 2);
        }
        other => panic!("unexpected {other}"),
    }
    let src = std::error::Error::source(&err).map(|s| s.to_string());
    assert_eq!(src.as_deref(), Some("singular inertia at body 7"));
}

/// Fixed steps h (loose tolerance, `initial_step = max_step = h`): halving h divides the
/// global error by 2⁵ = 32 for a 5th-order method.
#[test]
fn fifth_order_convergence_with_fixed_steps() {
    let err_at = |h: f64| {
        let opts = Options {
            rtol: 1e6,
            atol: 1e6,
            initial_step: Some(h),
            max_step: h,
            ..Options::default()
        };
        let sol = solve(oscillator, 0.0, &[1.0, 0.0], 4.0, &opts, &[]).unwrap();
        let y = sol.final_state().unwrap();
        ((y[0] - 4f64.cos()).powi(2) + (y[1] + 4f64.sin()).powi(2)).sqrt()
    };
    let e1 = err_at(0.2);
    let e2 = err_at(0.1);
    let e3 = err_at(0.05);
    let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
    println!("fixed-step errors {e1:e} {e2:e} {e3:e}: observed orders {o1:.3} {o2:.3}");
    assert!(
        (o1 - 5.0).abs() < 0.3 && (o2 - 5.0).abs() < 0.3,
        "orders {o1} {o2}"
    );
}

/// Adaptive mode: the global error is proportional to the tolerance (HNW §II.4), and the
/// step count grows like tol^(−1/5).
#[test]
fn error_scales_with_tolerance() {
    let run = |tol: f64| {
        let opts = Options {
            rtol: tol,
            atol: tol,
            ..Options::default()
        };
        let sol = solve(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts, &[]).unwrap();
        let y = sol.final_state().unwrap();
        let e = ((y[0] - 20f64.cos()).powi(2) + (y[1] + 20f64.sin()).powi(2)).sqrt();
        (e, sol.stats().accepted as f64)
    };
    let (e1, n1) = run(1e-6);
    let (e2, n2) = run(1e-9);
    let err_slope = (e1 / e2).log10() / 3.0;
    let step_slope = (n2 / n1).log10() / 3.0;
    println!("tol 1e-6 -> 1e-9: error {e1:e} -> {e2:e} (slope {err_slope:.3}), steps {n1} -> {n2} (slope {step_slope:.3})");
    assert!((0.8..1.3).contains(&err_slope), "error slope {err_slope}");
    assert!(
        (0.15..0.25).contains(&step_slope),
        "step slope {step_slope}"
    );
}

// ---- With the engine: forward dynamics (ABA) as the right-hand side. ----

use gait_dyn::algorithms::{aba, kinetic_energy, potential_energy};
use gait_dyn::error::Error as EngineError;
use gait_dyn::model::Model;

/// A swinging leg; `foot_i` are the foot's principal moments (all zero: a point mass on the
/// twist axis).
fn pendulum_urdf(foot_i: [f64; 3]) -> String {
    let [fx, fy, fz] = foot_i;
    format!(
        r#"<robot name="p"><link name="base"/>
        <joint name="hip" type="continuous"><parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/></joint>
        <link name="thigh"><inertial><origin xyz="0 0 -0.17"/><mass value="10.3"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.199" iyz="0" izz="0.05"/></inertial></link>
        <joint name="knee" type="continuous"><parent link="thigh"/><child link="shank"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/></joint>
        <link name="shank"><inertial><origin xyz="0 0 -0.19"/><mass value="3.2"/><inertia ixx="0.04" ixy="0" ixz="0" iyy="0.039" iyz="0" izz="0.01"/></inertial></link>
        <joint name="twist" type="continuous"><parent link="shank"/><child link="foot"/><origin xyz="0 0 -0.43"/><axis xyz="0 0 1"/></joint>
        <link name="foot"><inertial><origin xyz="0 0 0"/><mass value="1.0"/><inertia ixx="{fx}" ixy="0" ixz="0" iyy="{fy}" iyz="0" izz="{fz}"/></inertial></link>
        </robot>"#
    )
}

/// State `[q; v]`, `y' = [v; aba(q, v, 0)]`.
fn forward_rhs(
    model: &Model,
) -> impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), EngineError> + '_ {
    let mut data = model.data();
    let n = model.nv();
    let tau = vec![0.0; n];
    move |_t, y, d| {
        let (q, v) = y.split_at(n);
        let a = aba(model, &mut data, q, v, &tau)?;
        d[..n].copy_from_slice(v);
        d[n..].copy_from_slice(a);
        Ok(())
    }
}

/// An unactuated 3-DOF swinging leg conserves kinetic + potential energy.
#[test]
fn engine_pendulum_conserves_energy() {
    let model = Model::from_urdf_str(&pendulum_urdf([0.002, 0.002, 0.001])).unwrap();
    let y0 = [1.2, -0.8, 0.3, 0.0, 2.0, 5.0];
    let sol = solve(forward_rhs(&model), 0.0, &y0, 3.0, &tight(), &[]).unwrap();
    let mut data = model.data();
    let mut energy = |y: &[f64]| {
        kinetic_energy(&model, &mut data, &y[..3], &y[3..]).unwrap()
            + potential_energy(&model, &mut data, &y[..3]).unwrap()
    };
    let e0 = energy(&y0);
    let drift = sol
        .states()
        .map(|y| (energy(y) - e0).abs())
        .fold(0.0, f64::max);
    let scale = kinetic_energy(&model, &mut model.data(), &y0[..3], &y0[3..]).unwrap();
    println!(
        "3-DOF leg: energy drift {drift:e} J (kinetic energy scale {scale:.3} J), {} steps",
        sol.len()
    );
    assert!(drift < 1e-7 * scale, "drift {drift:e} J");
}

/// A foot that is a point mass on its twist axis (zero inertia about it) has a singular
/// articulated inertia: the engine's error comes back as `Rhs`, with the trajectory so far.
#[test]
fn engine_singular_inertia_propagates() {
    let model = Model::from_urdf_str(&pendulum_urdf([0.0; 3])).unwrap();
    let y0 = [0.2, 0.1, 0.0, 0.0, 0.0, 0.0];
    let err = solve(forward_rhs(&model), 0.0, &y0, 1.0, &Options::default(), &[]).unwrap_err();
    println!(
        "{err}: {}",
        std::error::Error::source(&err)
            .map(|s| s.to_string())
            .unwrap_or_default()
    );
    match &err {
        IntegrateError::Rhs { t, source, partial } => {
            assert_eq!(*t, 0.0);
            assert!(
                matches!(source, EngineError::SingularInertia { joint, .. } if joint == "twist"),
                "{source}"
            );
            assert_eq!(partial.len(), 1);
            assert_eq!(partial.state(0), Some(&y0[..]));
        }
        other => panic!("unexpected {other}"),
    }
}
