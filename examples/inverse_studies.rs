//! The thesis's 10-DOF inverse dynamics studies (§4.2, Appendix B) on the gait skeleton, as
//! tables: normal-gait joint torques against the data's OpenSim moments (fig. 4.17, B.1–B.3),
//! the crutch force needed with paralysed stance abductors (fig. 4.18), the abductor moment with
//! a fixed crutch load (fig. 4.20 dots, next to the static model), and the work per step against
//! the data ("the literature"), for the data's timing and for the thesis's.
//!
//! `cargo run --example inverse_studies` (add `-- --json DIR` to also write
//! `DIR/inverse_data_events.json` and `DIR/inverse_thesis_timing.json`, the [`InverseReport`]
//! of each timing, for plotting).
//!
//! [`InverseReport`]: gait_dyn::gait::inverse::InverseReport

use gait_dyn::gait::inverse::{
    CrutchMagnitude, InverseOptions, InverseStudy, Timing, WorkRule, FIGURE_4_20_LOADS,
    THESIS_ANGLED_BETA, THESIS_CRUTCH_COEFFICIENT,
};
use gait_dyn::gait::statics::{self, StaticPlanarModel};
use gait_dyn::model::STANDARD_GRAVITY;

type R<T> = Result<T, Box<dyn std::error::Error>>;

/// The thesis's numbers, from data/thesis_reference.json (by id).
struct Reference(serde_json::Value);

impl Reference {
    fn load() -> R<Self> {
        let text = include_str!("../data/thesis_reference.json");
        Ok(Self(serde_json::from_str(text)?))
    }
    fn value(&self, id: &str) -> String {
        self.0["entries"]
            .as_array()
            .and_then(|a| a.iter().find(|e| e["id"] == id))
            .map(|e| format!("{} {}", e["value"], e["unit"].as_str().unwrap_or("")))
            .unwrap_or_else(|| format!("({id}: not found)"))
    }
}

fn study(timing: Timing) -> R<InverseStudy> {
    Ok(InverseStudy::with_options(InverseOptions {
        timing,
        ..Default::default()
    })?)
}

fn normal_torques(s: &InverseStudy) -> R<()> {
    let n = s.normal_gait_torques()?;
    println!(
        "\n  Normal-gait joint torques over single support, N·m/kg (model: RNEA on the skeleton, \
         {:.3} kg; data: OpenSim ID of subject01_walk1 mapped to the same joints)",
        n.body_mass_kg
    );
    println!(
        "  {:14} {:>10} {:>10} {:>10} {:>10} {:>9} {:>7}",
        "joint", "model mean", "data mean", "model |pk|", "data |pk|", "rms diff", "corr"
    );
    for c in n.comparison() {
        println!(
            "  {:14} {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>9.3} {:>7.2}",
            c.joint,
            c.model_mean,
            c.data_mean,
            c.model_peak_abs,
            c.data_peak_abs,
            c.rms_difference,
            c.correlation
        );
    }
    Ok(())
}

fn crutch_needed(s: &InverseStudy, reference: &Reference) -> R<()> {
    println!(
        "\n  Crutch force needed with the stance abductor paralysed (fig. 4.18): CF(t) with \
         st_hip_add torque = 0"
    );
    println!(
        "  {:>20} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12}",
        "beta", "mean %BW", "push %BW", "peak %BW", "min N", "mean N", "pull instants"
    );
    for (label, beta) in [
        ("0 (vertical)", 0.0),
        ("0.2 rad (code)", THESIS_ANGLED_BETA),
        ("12° (text)", 12f64.to_radians()),
        ("0.4 rad", 0.4),
    ] {
        let c = s.crutch_force_needed(beta)?;
        let min = c.cf_newton.iter().cloned().fold(f64::INFINITY, f64::min);
        let mean_n = c.mean_percent_bw / 100.0 * s.body_weight();
        println!(
            "  {:>20} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>6} / {}",
            label,
            c.mean_percent_bw,
            c.mean_push_only_percent_bw,
            c.peak_percent_bw,
            min,
            mean_n,
            c.pull_instants.len(),
            c.t.len()
        );
    }
    println!(
        "  thesis: ch. 5 mean {} vertical, {} at 12°; §4.2 '{}' vertical / '{}' at 12° \
         (units as written)",
        reference.value("ch5_crutch_load_vertical"),
        reference.value("ch5_crutch_load_12deg"),
        reference.value("fig4_18_crutch_load_vertical"),
        reference.value("fig4_18_crutch_load_12deg"),
    );
    Ok(())
}

fn abductor_with_crutch(s: &InverseStudy) -> R<()> {
    println!(
        "\n  Stance hip abductor moment with a constant crutch load (fig. 4.20 dots), mean over \
         single support, N·m/kg [swing hip frontal torque in brackets]; SP = static planar \
         model (eq. 4.1)"
    );
    let betas = [0.0, 0.1, THESIS_ANGLED_BETA, 0.3, 0.4, 0.4636];
    print!("  {:>26}", "load \\ beta (rad)");
    for b in betas {
        print!(" {:>17.4}", b);
    }
    println!();
    let sp = StaticPlanarModel::thesis();
    let mut loads: Vec<(String, CrutchMagnitude, Option<f64>)> =
        vec![("no crutch".into(), CrutchMagnitude::Newtons(0.0), Some(0.0))];
    for f in FIGURE_4_20_LOADS {
        loads.push((
            format!("{:.1} % BW", 100.0 * f),
            CrutchMagnitude::FractionOfWeight(f),
            Some(f),
        ));
    }
    loads.push((
        format!(
            "code 1.5·nBW ({:.2} % BW)",
            100.0 * THESIS_CRUTCH_COEFFICIENT / STANDARD_GRAVITY
        ),
        CrutchMagnitude::CoefficientTimesMass(THESIS_CRUTCH_COEFFICIENT),
        Some(THESIS_CRUTCH_COEFFICIENT / STANDARD_GRAVITY),
    ));
    for (label, load, frac) in &loads {
        print!("  {:>26}", label);
        for b in betas {
            let a = s.abductor_moment_with_crutch(*load, b)?;
            print!(
                " {:>7.3} [{:>6.3}]",
                a.mean_nm_per_kg, a.swing_mean_nm_per_kg
            );
        }
        println!();
        if let Some(f) = frac {
            print!("  {:>26}", "  SP");
            for b in betas {
                let m = sp.abductor_moment_per_kg(statics::CrutchLoad::angled(*f, b))?;
                print!(" {:>7.3}         ", m);
            }
            println!();
        }
    }
    Ok(())
}

fn work(s: &InverseStudy, reference: &Reference) -> R<()> {
    println!(
        "\n  Work per step, Σ_joints ∫|τ·q̇| dt over single support (App. B), J/kg; data = the \
         OpenSim moments on the same joint rates"
    );
    let normal = s.normal_gait_torques()?;
    let cases = [
        ("no crutch", normal.clone()),
        (
            "12.5 % BW vertical",
            s.abductor_moment_with_crutch(CrutchMagnitude::FractionOfWeight(0.125), 0.0)?
                .torques,
        ),
        (
            "25 % BW vertical",
            s.abductor_moment_with_crutch(CrutchMagnitude::FractionOfWeight(0.25), 0.0)?
                .torques,
        ),
        ("paralysed, CF(t) at 0", s.crutch_force_needed(0.0)?.torques),
        (
            "paralysed, CF(t) at 0.2",
            s.crutch_force_needed(THESIS_ANGLED_BETA)?.torques,
        ),
    ];
    let w0 = s.work_per_step(&normal);
    print!("  {:24}", "joint");
    for (label, _) in &cases {
        print!(" {:>23}", label);
    }
    println!(" {:>10}", "data");
    let ws: Vec<_> = cases.iter().map(|(_, t)| s.work_per_step(t)).collect();
    for (j, name) in w0.joints.iter().enumerate() {
        print!("  {:24}", name);
        for w in &ws {
            print!(" {:>23.4}", w.model_joint_j[j] / normal.body_mass_kg);
        }
        println!(" {:>10.4}", w0.data_joint_j_per_kg[j]);
    }
    print!("  {:24}", "total");
    for w in &ws {
        print!(" {:>23.4}", w.model_total_j_per_kg);
    }
    println!(" {:>10.4}", w0.data_total_j_per_kg);
    print!("  {:24}", "ratio to data");
    for w in &ws {
        print!(" {:>23.3}", w.ratio_to_data);
    }
    println!();
    let rect = gait_dyn::gait::inverse::work_per_step(&normal, WorkRule::ThesisRectangles);
    println!(
        "  the code's rectangle sum (41 × T/40): no crutch {:.4} J/kg, ratio {:.3}",
        rect.model_total_j_per_kg, rect.ratio_to_data
    );
    println!(
        "  thesis: ratio to the literature {} (no crutch), {} (12.5 % BW), {} (25 % BW); \
         ankle work ratio {}",
        reference.value("appB_work_ratio_no_crutch"),
        reference.value("appB_work_ratio_12_5pct"),
        reference.value("appB_work_ratio_25pct"),
        reference.value("appB_ankle_work_ratio"),
    );
    let ankle: f64 = ["st_ankle_flex", "st_ankle_add"]
        .iter()
        .filter_map(|n| w0.joints.iter().position(|j| j == n))
        .map(|j| {
            (
                w0.model_joint_j[j] / normal.body_mass_kg,
                w0.data_joint_j_per_kg[j],
            )
        })
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y))
        .pipe(|(a, b)| a / b);
    println!("  ours: stance ankle (both axes) work ratio to data {ankle:.2}");
    Ok(())
}

trait Pipe: Sized {
    fn pipe<T>(self, f: impl FnOnce(Self) -> T) -> T {
        f(self)
    }
}
impl<T> Pipe for T {}

fn harmonics_sensitivity(timing: Timing) -> R<()> {
    println!(
        "\n  Sensitivity to the number of Fourier harmonics of the input fits (the thesis: 5)"
    );
    println!(
        "  {:>9} {:>14} {:>12} {:>12} {:>12} {:>12}",
        "harmonics", "abductor mean", "data mean", "CF(0) %BW", "CF(0.2) %BW", "work ratio"
    );
    for h in [3, 4, 5, 6, 8, 10] {
        let s = InverseStudy::with_options(InverseOptions {
            timing,
            harmonics: h,
            ..Default::default()
        })?;
        let n = s.normal_gait_torques()?;
        let add = n.joint("st_hip_add").ok_or("no st_hip_add joint")?;
        let c = &n.comparison()[add];
        println!(
            "  {:>9} {:>14.3} {:>12.3} {:>12.1} {:>12.1} {:>12.2}",
            h,
            c.model_mean,
            c.data_mean,
            s.crutch_force_needed(0.0)?.mean_percent_bw,
            s.crutch_force_needed(THESIS_ANGLED_BETA)?.mean_percent_bw,
            s.work_per_step(&n).ratio_to_data
        );
    }
    Ok(())
}

fn main() -> R<()> {
    let reference = Reference::load()?;
    let args: Vec<String> = std::env::args().collect();
    let json_dir = args
        .iter()
        .position(|a| a == "--json")
        .map(|i| args.get(i + 1).cloned().ok_or("--json needs a directory"))
        .transpose()?;
    for timing in [Timing::DataEvents, Timing::Thesis] {
        let s = study(timing)?;
        if let Some(dir) = &json_dir {
            let name = match timing {
                Timing::DataEvents => "inverse_data_events.json",
                Timing::Thesis => "inverse_thesis_timing.json",
            };
            let path = std::path::Path::new(dir).join(name);
            std::fs::write(&path, serde_json::to_string(&s.report()?)?)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
        println!(
            "\n=== {} : single support {:.4} s, cycle period {:.4} s, stance cycle {:.3}–{:.3}, \
             {} instants, body mass {:.3} kg, BW {:.2} N ===",
            timing.label(),
            s.single_support_s(),
            s.period(),
            s.stance_cycle(0.0),
            s.stance_cycle(s.single_support_s()),
            s.options().samples,
            s.body_mass(),
            s.body_weight()
        );
        normal_torques(&s)?;
        crutch_needed(&s, &reference)?;
        abductor_with_crutch(&s)?;
        work(&s, &reference)?;
        harmonics_sensitivity(timing)?;
    }
    Ok(())
}
