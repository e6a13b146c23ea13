//! Chapter 1's swing-leg double pendulum (thesis §1.1.5, eqs. 1.3–1.4, figs. 1.13–1.15):
//! forward dynamics under the measured hip and knee torques, inverse dynamics along the
//! measured motion, both set beside the measured curves (the thesis's solid lines).

use crate::plot::{Dash, Figure, Panel, Series, BLACK_C, BLUE_C, GREY_C, RED_C};
use crate::summary::{Mode, Verdict};
use crate::{Ctx, Part};
use gait_dyn::gait::swing::{PendulumSample, SwingPendulum, SwingPhase, ThighAngle};

const STUDY: &str = "Swing-leg double pendulum (§1.1.5, figs. 1.13–1.15)";

/// Sample step of the forward run and the ID curve, s.
const DT: f64 = 0.002;
/// Forward integration tolerances (rtol, atol): tight, the run is 2 DOF and 0.4 s.
const TOL: (f64, f64) = (1e-10, 1e-12);
/// "Falls backwards": the ankle ends more than this behind its forward peak, m.
const FALL_BACK_M: f64 = 0.01;
/// "The knee begins to flex": knee flexion grows by more than this after the peak, rad (1°).
const KNEE_FLEX_RAD: f64 = 0.017_453_292_519_943_295;
/// "Different from what has been measured": RMS difference above this fraction of the
/// measured torque's peak |M| over swing.
const DIFFERENT: f64 = 0.2;

/// Run the study.
pub fn run(ctx: &Ctx) -> Result<Part, String> {
    let e = |x: gait_dyn::gait::swing::SwingError| x.to_string();
    let mut part = Part::default();
    let pend = SwingPendulum::thesis().map_err(e)?;
    let swing = SwingPhase::subject01().map_err(e)?;
    let tsw = swing.duration_s;
    let (th0, thd0, _) = swing.motion(0.0);

    // Forward (figs. 1.13, 1.14): the fitted measured torques, open loop, from the measured
    // state at toe-off.
    let fwd = pend
        .simulate(&|t| swing.torque(t), th0, thd0, tsw, DT, TOL)
        .map_err(e)?;
    // Inverse (fig. 1.15): the torques along the fitted measured motion.
    let times: Vec<f64> = fwd.iter().map(|s| s.t).collect();
    let inv = pend.inverse(&|t| swing.motion(t), &times).map_err(e)?;
    // The measured ankle path (the fitted motion through the same kinematics).
    let measured_path: Vec<[f64; 2]> = inv.iter().map(|s| s.ankle).collect();
    // Check on the run itself: the ID torques fed forward give back the motion.
    let id_torque = |t: f64| {
        let (th, thd, thdd) = swing.motion(t);
        let mut d = pend.model().data();
        pend.torques(&mut d, th, thd, thdd)
            .unwrap_or([f64::NAN, f64::NAN])
    };
    let back = pend
        .simulate(&id_torque, th0, thd0, tsw, DT, TOL)
        .map_err(e)?;
    let drift = back
        .iter()
        .zip(&inv)
        .flat_map(|(b, m)| {
            [
                (b.theta[0] - m.theta[0]).abs(),
                (b.theta[1] - m.theta[1]).abs(),
            ]
        })
        .fold(0.0f64, f64::max);

    // The convention: θ1 as hip flexion alone (no pelvis tilt), run the same way.
    let alt = SwingPhase::subject01_with(ThighAngle::HipFlexion).map_err(e)?;
    let (a0, ad0, _) = alt.motion(0.0);
    let alt_fwd = pend
        .simulate(&|t| alt.torque(t), a0, ad0, alt.duration_s, DT, TOL)
        .map_err(e)?;
    let alt_inv = pend.inverse(&|t| alt.motion(t), &times).map_err(e)?;
    let (m, ma) = (
        outcome(&fwd, &inv, &swing),
        outcome(&alt_fwd, &alt_inv, &alt),
    );
    part.summary.conventions.push(crate::summary::Convention {
        choice: "ch. 1 pendulum: θ1 = the thigh from the vertical (pelvis tilt + hip flexion), as §1.1.5.1 defines it".into(),
        alternative: format!(
            "θ1 = hip flexion alone (the thigh relative to the pelvis; here {:.1}° less on average over swing)",
            inv.iter()
                .zip(&alt_inv)
                .map(|(a, b)| (a.theta[0] - b.theta[0]).to_degrees())
                .sum::<f64>()
                / inv.len() as f64
        ),
        effect: format!(
            "forward: longest step at {:.3} → {:.3} s, falls back {:.3} → {:.3} m; inverse: RMS difference hip / knee {:.0} / {:.0} → {:.0} / {:.0} % of the measured peak",
            m.0, ma.0, m.1, ma.1, m.2, m.3, ma.2, ma.3
        ),
    });

    part.summary.caveats.push(
        "Chapter 1's double pendulum: Neumann's average torques and angles (the thesis's inputs and solid lines) are not available; \
         the stride's left swing stands in (fitted with the thesis's 4 harmonics), so its rows test the thesis's claims about the model, \
         not its curves."
            .into(),
    );
    write_csv(ctx, &mut part, &fwd, &inv)?;
    claims(&mut part, &fwd, &inv, &measured_path, &swing);
    // How well the thesis's 4 harmonics (over the whole cycle) follow the swing's samples.
    let fit_rms = |k: usize, f: &dyn Fn(f64) -> f64| {
        let n = swing.measured.len().max(1) as f64;
        (swing
            .measured
            .iter()
            .map(|r| (f(r[0]) - r[k]).powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    };
    let fits = format!(
        "4-harmonic fit RMS error over the swing samples: θ1 {:.1}°, θ2 {:.1}°, M1 {:.1} N·m, M2 {:.1} N·m",
        fit_rms(1, &|t| swing.motion(t).0[0]).to_degrees(),
        fit_rms(2, &|t| swing.motion(t).0[1]).to_degrees(),
        fit_rms(3, &|t| swing.torque(t)[0]),
        fit_rms(4, &|t| swing.torque(t)[1]),
    );
    figures(&mut part, &fwd, &inv, &swing, tsw, &fits);
    part.summary.notes.push(format!(
        "{STUDY}: eqs. 1.3–1.4 solved by the engine (ABA forward, RNEA inverse) on a two-link URDF (gait_dyn::gait::swing) \
         with the thesis's swing thigh and shank (Appendix C: m = 10.34 / 3.16 kg, L = 0.4222 / 0.4344 m, a = 0.1729 m, \
         b = 0.1937 m, I = 0.199 / 0.0387 kg m²; chapter 1 gives none). Neumann's average torques and angles (the thesis's \
         inputs and solid lines) are not available: the stride's left hip and knee (planar OpenSim model, × 72.6 kg) \
         take their place, fitted with 4 harmonics over the 1.2317 s cycle; swing = left toe-off to heel strike, \
         {tsw:.3} s; θ1 = pelvis tilt + hip flexion, θ2 = θ1 + knee angle; forward from the fitted state at toe-off, \
         Dormand–Prince rtol {:e}, atol {:e}. Check: the ID torques fed forward give back the motion within {drift:.1e} rad.",
        TOL.0, TOL.1
    ));
    Ok(part)
}

fn write_csv(
    ctx: &Ctx,
    part: &mut Part,
    fwd: &[PendulumSample],
    inv: &[PendulumSample],
) -> Result<(), String> {
    let col = |v: &[PendulumSample], f: &dyn Fn(&PendulumSample) -> f64| -> Vec<f64> {
        v.iter().map(f).collect()
    };
    for (file, v) in [
        ("swing_pendulum_forward.csv", fwd),
        ("swing_pendulum_inverse.csv", inv),
    ] {
        part.csv(
            ctx,
            file,
            &[
                ("time_from_toe_off".into(), "s", col(v, &|s| s.t)),
                ("theta1".into(), "rad", col(v, &|s| s.theta[0])),
                ("theta2".into(), "rad", col(v, &|s| s.theta[1])),
                ("theta1_dot".into(), "rad/s", col(v, &|s| s.theta_dot[0])),
                ("theta2_dot".into(), "rad/s", col(v, &|s| s.theta_dot[1])),
                ("hip_torque_M1".into(), "N·m", col(v, &|s| s.torque[0])),
                ("knee_torque_M2".into(), "N·m", col(v, &|s| s.torque[1])),
                ("ankle_x".into(), "m", col(v, &|s| s.ankle[0])),
                ("ankle_z".into(), "m", col(v, &|s| s.ankle[1])),
            ],
        )?;
    }
    Ok(())
}

/// (time of the forward run's longest step s, how far it falls back m, ID RMS difference at
/// hip and knee in % of the measured peak).
fn outcome(
    fwd: &[PendulumSample],
    inv: &[PendulumSample],
    swing: &SwingPhase,
) -> (f64, f64, f64, f64) {
    let x: Vec<f64> = fwd.iter().map(|p| p.ankle[0]).collect();
    let k = argmax(&x);
    let rms = |j: usize| {
        let d: Vec<(f64, f64)> = inv
            .iter()
            .map(|p| (p.torque[j], swing.torque(p.t)[j]))
            .collect();
        let r = (d.iter().map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / d.len() as f64).sqrt();
        let peak = d.iter().fold(0.0f64, |m, v| m.max(v.1.abs()));
        100.0 * r / peak
    };
    (fwd[k].t, x[k] - x[x.len() - 1], rms(0), rms(1))
}

fn argmax(v: &[f64]) -> usize {
    v.iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &x)| {
            if x > bv {
                (i, x)
            } else {
                (bi, bv)
            }
        })
        .0
}

fn claims(
    part: &mut Part,
    fwd: &[PendulumSample],
    inv: &[PendulumSample],
    measured_path: &[[f64; 2]],
    swing: &SwingPhase,
) {
    let s = &mut part.summary;
    // Fig. 1.14: maximum step length too early, then the leg falls back as the knee flexes.
    let x: Vec<f64> = fwd.iter().map(|p| p.ankle[0]).collect();
    let xm: Vec<f64> = measured_path.iter().map(|p| p[0]).collect();
    let (k, km) = (argmax(&x), argmax(&xm));
    let last = x.len() - 1;
    let fall = x[k] - x[last];
    let early = k < km && fall > FALL_BACK_M;
    s.trend(
        "swing pendulum, measured torques: the foot reaches its longest step too early, then falls back (fig. 1.14)",
        "§1.1.5.1: the swing leg reaches a maximum step length prematurely and then falls backwards",
        Verdict::of(early),
        format!("ankle's forward position peaks before the measured ankle's does and ends > {FALL_BACK_M} m behind its peak"),
        format!(
            "peak {:.3} m at {:.3} s (measured: {:.3} m at {:.3} s); end {:.3} m, {:.3} m back (swing {:.3} s)",
            x[k], fwd[k].t, xm[km], inv[km].t, x[last], fall, swing.duration_s
        ),
        Mode::Thesis,
        STUDY,
    );
    let flex = |p: &PendulumSample| p.theta[0] - p.theta[1];
    let dflex = flex(&fwd[last]) - flex(&fwd[k]);
    s.trend(
        "swing pendulum, measured torques: the knee flexes after the longest step (fig. 1.14)",
        "§1.1.5.1: … falling backwards because the knee begins to flex",
        if k == last {
            Verdict::NotTestable
        } else {
            Verdict::of(dflex > KNEE_FLEX_RAD)
        },
        "knee flexion θ1 − θ2 grows by > 1° from the ankle's forward peak to heel strike",
        format!(
            "knee flexion {:.1}° at the peak → {:.1}° at heel strike ({:+.1}°; measured at heel strike {:.1}°)",
            flex(&fwd[k]).to_degrees(),
            flex(&fwd[last]).to_degrees(),
            dflex.to_degrees(),
            flex(&inv[last]).to_degrees()
        ),
        Mode::Thesis,
        STUDY,
    );
    // Fig. 1.15: ID torques of the isolated leg against the measured joint moments.
    let mut rows = Vec::new();
    let mut ok = true;
    for (j, name) in [(0, "hip"), (1, "knee")] {
        let meas: Vec<f64> = inv.iter().map(|p| swing.torque(p.t)[j]).collect();
        let ours: Vec<f64> = inv.iter().map(|p| p.torque[j]).collect();
        let rms = (ours
            .iter()
            .zip(&meas)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            / ours.len() as f64)
            .sqrt();
        let peak = meas.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        ok &= rms > DIFFERENT * peak;
        rows.push(format!(
            "{name}: RMS difference {rms:.1} N·m = {:.0} % of the measured peak {peak:.1} N·m",
            100.0 * rms / peak
        ));
    }
    s.trend(
        "swing pendulum, inverse dynamics: the predicted torques differ from the measured ones (fig. 1.15)",
        "§1.1.5.2: the predicted kinetics are different from what has been measured in experiments",
        Verdict::of(ok),
        format!(
            "at hip and knee, RMS(ID − measured) over swing > {:.0} % of the measured peak |M|",
            100.0 * DIFFERENT
        ),
        rows.join("; "),
        Mode::Thesis,
        STUDY,
    );
}

fn figures(
    part: &mut Part,
    fwd: &[PendulumSample],
    inv: &[PendulumSample],
    swing: &SwingPhase,
    tsw: f64,
    fits: &str,
) {
    let t: Vec<f64> = fwd.iter().map(|s| s.t).collect();
    let deg = |v: f64| v.to_degrees();
    let tm: Vec<f64> = swing.measured.iter().map(|r| r[0]).collect();
    let measured = "measured, 4-harmonic fit (thesis: Neumann's average, solid)";
    let samples = "measured samples (60 Hz)";
    let predicted = |what: &str| format!("double pendulum, {what} (dashed, as the thesis)");
    let x_label = "time from toe-off (s)";

    // Fig. 1.13: hip (thigh from the vertical) and knee flexion.
    let hip = Panel::new(
        "(a) hip: thigh angle from the vertical θ1",
        x_label,
        "θ1 (deg)",
    )
    .with(Series::new(
        measured,
        &t,
        &inv.iter().map(|s| deg(s.theta[0])).collect::<Vec<_>>(),
        BLACK_C,
        Dash::Solid,
    ))
    .with(Series::new(
        samples,
        &tm,
        &swing.measured.iter().map(|r| deg(r[1])).collect::<Vec<_>>(),
        GREY_C,
        Dash::Points,
    ))
    .with(Series::new(
        predicted("forward dynamics under the measured torques"),
        &t,
        &fwd.iter().map(|s| deg(s.theta[0])).collect::<Vec<_>>(),
        BLUE_C,
        Dash::Dashed,
    ))
    .x_range(0.0, tsw);
    let knee = Panel::new("(b) knee flexion θ1 − θ2", x_label, "knee flexion (deg)")
        .with(Series::new(
            measured,
            &t,
            &inv.iter()
                .map(|s| deg(s.theta[0] - s.theta[1]))
                .collect::<Vec<_>>(),
            BLACK_C,
            Dash::Solid,
        ))
        .with(Series::new(
            samples,
            &tm,
            &swing
                .measured
                .iter()
                .map(|r| deg(r[1] - r[2]))
                .collect::<Vec<_>>(),
            GREY_C,
            Dash::Points,
        ))
        .with(Series::new(
            predicted("forward dynamics under the measured torques"),
            &t,
            &fwd.iter()
                .map(|s| deg(s.theta[0] - s.theta[1]))
                .collect::<Vec<_>>(),
            BLUE_C,
            Dash::Dashed,
        ))
        .x_range(0.0, tsw);
    part.figures.push((
        Figure::new(
            "fig1_13_swing_pendulum_angles",
            "Fig. 1.13: swing-leg double pendulum, forward dynamics under the measured hip and knee torques",
            vec![hip, knee],
        )
        .note(format!(
            "The thesis's solid lines are Neumann's average curves, not available: the solid line is this stride's left leg \
             (planar OpenSim model), fitted with 4 harmonics as the thesis fits its inputs. The thesis's figure has no numbers \
             to compare. Knee flexion is positive (θ1 − θ2). {fits}."
        )),
        "1.13".into(),
    ));

    // Fig. 1.14: the ankle's position.
    let fx: Vec<f64> = fwd.iter().map(|s| s.ankle[0]).collect();
    let k = argmax(&fx);
    let x_panel = Panel::new(
        "(a) forward position of the ankle relative to the hip",
        x_label,
        "x (m)",
    )
    .with(Series::new(
        measured,
        &t,
        &inv.iter().map(|s| s.ankle[0]).collect::<Vec<_>>(),
        BLACK_C,
        Dash::Solid,
    ))
    .with(Series::new(
        predicted("forward dynamics"),
        &t,
        &fx,
        BLUE_C,
        Dash::Dashed,
    ))
    .vline(
        format!("longest step of the forward run, t = {:.3} s", fwd[k].t),
        fwd[k].t,
        RED_C,
    )
    .x_range(0.0, tsw);
    let z_panel = Panel::new(
        "(b) height of the ankle relative to the hip",
        x_label,
        "z (m)",
    )
    .with(Series::new(
        measured,
        &t,
        &inv.iter().map(|s| s.ankle[1]).collect::<Vec<_>>(),
        BLACK_C,
        Dash::Solid,
    ))
    .with(Series::new(
        predicted("forward dynamics"),
        &t,
        &fwd.iter().map(|s| s.ankle[1]).collect::<Vec<_>>(),
        BLUE_C,
        Dash::Dashed,
    ))
    .x_range(0.0, tsw);
    part.figures.push((
        Figure::new(
            "fig1_14_swing_pendulum_foot",
            "Fig. 1.14: position of the foot (ankle) of the swing-leg double pendulum",
            vec![x_panel, z_panel],
        )
        .note(
            "The pendulum has no foot: the ankle is the end of the shank. The thesis plots the foot's position only for the \
             forward run; the measured path is the fitted measured angles through the same kinematics.",
        ),
        "1.14".into(),
    ));

    // Fig. 1.15: inverse-dynamics torques against the measured joint moments.
    let torque_panel = |j: usize, title: &str| {
        Panel::new(title, x_label, "torque (N·m)")
            .with(Series::new(
                "measured joint moment, 4-harmonic fit (thesis: Neumann's average, solid)",
                &t,
                &inv.iter().map(|s| swing.torque(s.t)[j]).collect::<Vec<_>>(),
                BLACK_C,
                Dash::Solid,
            ))
            .with(Series::new(
                samples,
                &tm,
                &swing.measured.iter().map(|r| r[3 + j]).collect::<Vec<_>>(),
                GREY_C,
                Dash::Points,
            ))
            .with(Series::new(
                predicted("inverse dynamics of the measured motion"),
                &t,
                &inv.iter().map(|s| s.torque[j]).collect::<Vec<_>>(),
                RED_C,
                Dash::Dashed,
            ))
            .hline("zero", 0.0, GREY_C)
            .x_range(0.0, tsw)
    };
    part.figures.push((
        Figure::new(
            "fig1_15_swing_pendulum_torques",
            "Fig. 1.15: swing-leg double pendulum, inverse dynamics: hip and knee torques",
            vec![
                torque_panel(0, "(a) hip torque M1 (+ flexor)"),
                torque_panel(1, "(b) knee torque M2 (+ extensor)"),
            ],
        )
        .note(format!(
            "Measured = the whole-body OpenSim inverse dynamics of the stride (planar model), the role of Neumann's curves in \
             the thesis. The pendulum's torques come from the same motion with the hip fixed: the pelvis's acceleration and \
             the rest of the body are not in the model, which is the thesis's explanation of the difference. {fits}."
        )),
        "1.15".into(),
    ));
}
