//! Study 2 of issue 4: the thesis's 6-DOF forward dynamics (§4.1, Appendix C
//! `FD_work_angled_crutch*.nb`) — hip abductor strength, torso tilt, hip hiking, vertical
//! crutch load and crutch angle — in both torque modes side by side.
//!
//! ```text
//! cargo run --release --example forward_studies [-- --thesis-timing] [--thesis-code] [--json out.json]
//! ```
//!
//! `--thesis-timing`: the thesis's 1 s cycle (+0.1 s stance, +0.6 s swing, 0.4 s single
//! support) instead of the subject's events. `--thesis-code`: reproduce every quirk of the
//! thesis's code (`CodeQuirks::thesis_code()`). Progress goes to stderr, the tables to stdout.

use gait_dyn::gait::coordinates::COORDINATE_NAMES;
use std::io::Write;

use gait_dyn::gait::forward::{
    compare_baselines, run_all, CodeQuirks, ForwardError, ForwardRun, ForwardStudy, Perturbation,
    StopReason, Timing, TorqueMode,
};
use gait_dyn::gait::skeleton::SkeletonParameters;

struct Case {
    study: &'static str,
    figure: &'static str,
    label: String,
    perturbation: Perturbation,
}

fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    let paralysed = || Perturbation::none().with_hip_abductor_strength(0.0);
    let mut push = |study, figure, label: String, p| {
        v.push(Case {
            study,
            figure,
            label,
            perturbation: p,
        })
    };
    for s in [1.0, 0.5, 0.0] {
        push(
            "abductor strength",
            "4.2, 4.5",
            format!("{:.0} %", 100.0 * s),
            Perturbation::none().with_hip_abductor_strength(s),
        );
    }
    for k in 0..=10 {
        let s = k as f64 / 10.0;
        push(
            "abductor sweep",
            "4.3",
            format!("{:.0} %", 100.0 * s),
            Perturbation::none().with_hip_abductor_strength(s),
        );
    }
    for d in [0.0, 12.0, 24.0] {
        push(
            "torso tilt (paralysed)",
            "4.6, 4.9",
            format!("{d:.0}°"),
            paralysed().with_torso_tilt(f64::to_radians(d)),
        );
    }
    for k in 0..=10 {
        let d = 3.0 * k as f64;
        push(
            "tilt sweep (paralysed)",
            "4.7",
            format!("{d:.0}°"),
            paralysed().with_torso_tilt(f64::to_radians(d)),
        );
    }
    for d in [0.0, 12.0, 24.0] {
        push(
            "hip hiking (paralysed)",
            "4.10, 4.11",
            format!("+{d:.0}° ψ3(0)"),
            paralysed().with_initial_obliquity(f64::to_radians(d)),
        );
    }
    for f in [0.0, 0.125, 0.25] {
        push(
            "vertical crutch (paralysed)",
            "4.12, 4.13",
            format!("{:.1} % BW", 100.0 * f),
            if f > 0.0 {
                paralysed().with_crutch(f, 0.0)
            } else {
                paralysed()
            },
        );
    }
    for k in 0..=9 {
        let b = 0.1 * k as f64;
        push(
            "crutch angle, 15 % BW",
            "4.14, 4.15",
            format!("{b:.1} rad ({:.0}°)", b.to_degrees()),
            paralysed().with_crutch(0.15, b),
        );
    }
    for d in [12.0, 24.0] {
        push(
            "crutch angle, 15 % BW",
            "4.14",
            format!("{d:.0}°"),
            paralysed().with_crutch(0.15, f64::to_radians(d)),
        );
    }
    v
}

fn stop_text(r: &ForwardRun) -> String {
    let what = match &r.stop {
        StopReason::EndOfSingleSupport => "end",
        StopReason::ToeStrike => "toe",
        StopReason::PelvisBelow { .. } => "pelvis",
        StopReason::Diverged { .. } => "DIVERGED",
    };
    format!("{what}@{:.3}", r.t_end)
}

fn cells(r: &Result<ForwardRun, ForwardError>) -> String {
    match r {
        Err(e) => format!("{:<95}", format!("error: {e}")),
        Ok(r) => {
            let e = &r.early;
            let m = &r.metrics;
            format!(
                "{:>11} {:>6.3} {:>6.3} {:>6.1} | {:>6.3} {:>6.3} {:>5.3} {:>6.1} {:>6} {:>5} {:>6.3} {:>6.3}",
                stop_text(r),
                e.obliquity_range_rad,
                e.rotation_range_rad,
                e.work_j,
                m.obliquity_range_rad,
                m.rotation_range_rad,
                m.step_length_m,
                m.work_j,
                m.energy_cost_j_per_kg_m
                    .map_or("-".to_string(), |c| format!("{c:.2}")),
                m.energy_cost_per_advance_j_per_kg_m
                    .map_or("-".to_string(), |c| format!("{c:.2}")),
                m.min_leg_distance_m,
                m.min_toe_height_m,
            )
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let timing = if args.iter().any(|a| a == "--thesis-timing") {
        Timing::Thesis
    } else {
        Timing::DataEvents
    };
    let quirks = if args.iter().any(|a| a == "--thesis-code") {
        CodeQuirks::thesis_code()
    } else {
        CodeQuirks::corrected()
    };
    let json = args
        .iter()
        .position(|a| a == "--json")
        .and_then(|i| args.get(i + 1).cloned());

    let cases = cases();
    let modes = [
        TorqueMode::NormalGaitMoments,
        TorqueMode::InverseDynamicsBaseline,
    ];
    let mut studies = Vec::new();
    for c in &cases {
        for mode in modes {
            let mut s =
                ForwardStudy::new(format!("{}: {}", c.study, c.label), c.perturbation.clone())
                    .with_mode(mode);
            s.timing = timing;
            s.quirks = quirks;
            studies.push(s);
        }
    }
    let d = &studies[0];
    println!("# Thesis §4.1 forward dynamics (6-DOF, Appendix C FD_work_angled_crutch*.nb)");
    println!(
        "timing {timing:?}; quirks {quirks:?}\nintegrator: Dormand–Prince 5(4), rtol {:e}, atol {:e}, max step {} s; samples every {} s",
        d.tolerances.rtol, d.tolerances.atol, d.tolerances.max_step, d.sample_dt
    );
    println!(
        "stop events: toe strike {} , pelvis COM below {:?} m; early window [0, {}] s; capsules thigh {} m, shank {} m",
        d.stop.toe_strike, d.stop.pelvis_min_height_m, d.early_window_s, d.capsules.thigh, d.capsules.shank
    );

    match compare_baselines(&SkeletonParameters::thesis(), timing, 40) {
        Ok(cmp) => {
            let n = cmp.len() as f64;
            println!(
                "\nGeneralized forces along normal kinematics, mean over single support (N·m):"
            );
            println!("{:>8} {:>10} {:>10}", "coord", "measured", "model ID");
            for (k, name) in COORDINATE_NAMES.iter().enumerate() {
                let a: f64 = cmp.iter().map(|c| c.measured[k]).sum::<f64>() / n;
                let b: f64 = cmp.iter().map(|c| c.inverse_dynamics[k]).sum::<f64>() / n;
                println!("{name:>8} {a:>10.1} {b:>10.1}");
            }
        }
        Err(e) => println!("baseline comparison failed: {e}"),
    }

    let total = studies.len();
    let progress = |done: usize, total: usize| {
        eprint!("\r{done}/{total} runs");
        let _ = std::io::stderr().flush();
    };
    let runs = run_all(&studies, &progress);
    eprintln!();
    assert_eq!(runs.len(), total);

    let head = format!(
        "{:>11} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>5} {:>6} {:>6} {:>5} {:>6} {:>6}",
        "stop@t",
        "ψ3 rg",
        "θ3 rg",
        "W",
        "ψ3 rg",
        "θ3 rg",
        "step",
        "W",
        "J/kgm",
        "J/kgm*",
        "legd",
        "toe_z"
    );
    println!("\nPer mode: stop event@time (s) | early window: ranges (rad), work (J) | to the event: ranges, step length (m), work, energy cost per step length, per pelvis advance (*), min leg distance (m), min toe height (m)");
    let mut last_study = "";
    for (i, c) in cases.iter().enumerate() {
        if c.study != last_study {
            println!(
                "\n## {} (thesis fig. {})\n{:<18} {:<95} || INVERSE-DYNAMICS BASELINE",
                c.study, c.figure, "case", "MEASURED MOMENTS (thesis)"
            );
            println!("{:<18} {head} || {head}", "");
            last_study = c.study;
        }
        println!(
            "{:<18} {} || {}",
            c.label,
            cells(&runs[2 * i]),
            cells(&runs[2 * i + 1])
        );
    }
    println!("\n## Unperturbed case in detail");
    for r in runs.iter().take(2) {
        match r {
            Err(e) => println!("error: {e}"),
            Ok(r) => {
                let m = &r.metrics;
                println!(
                    "{:?}: stop {:?} at {:.3} s (single support {:.3} s); toe strike {}; min stance knee flexion {:.3} rad; min pelvis height {:.3} m; min swing-shank clearance {:.3} m; min leg distance {:.3} m (centre lines {:.3} m); step {:.3} m; work {:.1} J; cost {} J/kg/m; max |z − z_ref| {:.2e} rad; {} RHS evaluations",
                    r.torque_mode,
                    r.stop,
                    r.t_end,
                    r.single_support_s,
                    r.toe_strike_t.map_or("none".to_string(), |t| format!("at {t:.4} s")),
                    m.min_stance_knee_flexion_rad,
                    m.min_pelvis_height_m,
                    m.min_swing_ground_clearance_m,
                    m.min_leg_distance_m,
                    m.min_leg_axis_distance_m,
                    m.step_length_m,
                    m.work_j,
                    m.energy_cost_j_per_kg_m.map_or("-".to_string(), |c| format!("{c:.2}")),
                    m.max_reference_deviation_rad,
                    r.integrator.rhs_evals,
                );
            }
        }
    }
    let toe: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.as_ref().ok())
        .filter(|r| r.torque_mode == TorqueMode::NormalGaitMoments)
        .filter_map(|r| r.toe_strike_t)
        .collect();
    if !toe.is_empty() {
        let lo = toe.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = toe.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        println!(
            "\nMeasured-moment runs: toe strikes the floor between t = {lo:.3} and {hi:.3} s ({} of {} runs).",
            toe.len(),
            total / 2
        );
    }
    if let Some(path) = json {
        let ok: Vec<&ForwardRun> = runs.iter().filter_map(|r| r.as_ref().ok()).collect();
        match std::fs::File::create(&path)
            .map_err(|e| e.to_string())
            .and_then(|f| serde_json::to_writer(f, &ok).map_err(|e| e.to_string()))
        {
            Ok(()) => eprintln!("wrote {} runs to {path}", ok.len()),
            Err(e) => eprintln!("cannot write {path}: {e}"),
        }
    }
}
