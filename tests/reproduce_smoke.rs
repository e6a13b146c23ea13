//! Cheap checks of the `reproduce` example that do not run it: every thesis id the example
//! compares (`summary::compared_ids`, which `Reference::get` enforces at run time) exists in
//! `data/thesis_reference.json` (a misspelt id would otherwise fail only at the end of a full
//! run), every id there is compared or listed in `NOT_COMPARED`, and the studies the summary
//! reads are listed.
// The example it reads draws its animations in parallel (rayon): it needs `parallel`, as the
// example does (`required-features`).
#![cfg(feature = "parallel")]

use std::collections::BTreeSet;

/// The entries of `data/thesis_reference.json` that no study reads or compares (so not in
/// `summary::compared_ids`), by kind.
const NOT_COMPARED: &[&str] = &[
    // Results no study computes: main.rs's fill_uncomputed lists them with the reason.
    "appB_model_regen_end",
    "appB_model_regen_start",
    "s411_energy_cost_average",
    "s411_step_length_average",
    // Parameters the thesis states (plot windows, phase times, data settings) that the example takes from its own inputs or does not need.
    "appA_double_support_1_start",
    "appA_double_support_2_end",
    "appA_stance_plot_end",
    "appA_stance_plot_start",
    "appA_swing_plot_end",
    "appA_swing_plot_start",
    "appA_three_quarters",
    "appB_hip_absorb_start",
    "appB_id_error",
    "appB_power_window_end",
    "appB_power_window_start",
    "fig4_16_time_bottom",
    "fig4_16_time_top",
    "fig4_17_double_support_1_end",
    "fig4_17_double_support_1_start",
    "fig4_17_double_support_2_end",
    "fig4_17_double_support_2_start",
    "fig4_4_torso_mass_fraction",
    "s1_stance_leg_weight_fraction",
    "s411_energy_cost_window",
    "s411_winter_cutoff",
    // Case definitions the studies set up from their own constants (crutch angles and loads, the abductor step).
    "appA_abductor_step",
    "fig4_15_crutch_load",
    "s4141_crutch_angle_12",
    "s4141_crutch_angle_24",
    "s421_crutch_load",
    // Constants of the thesis's code that the engine or the studies define themselves (integration, work windows, Fourier and crutch-model coefficients).
    "code_aest_amplitude",
    "code_aest_phase",
    "code_c1_beta1",
    "code_c1_beta3",
    "code_c4_beta1",
    "code_c4_beta2",
    "code_c4_beta3",
    "code_crutch_coeff",
    "code_crutch_coeff_20",
    "code_fd_span",
    "code_fd_work_steps",
    "code_fd_work_time",
    "code_fourier_harmonics",
    "code_gravity",
    "code_id_iter",
    "code_id_work_steps",
    "code_id_work_time",
    "code_stance_shift",
    "code_swing_shift",
    "code_work_mass_factor",
];

fn reference_ids() -> BTreeSet<String> {
    let v: serde_json::Value =
        serde_json::from_str(include_str!("../data/thesis_reference.json")).expect("valid JSON");
    v["entries"]
        .as_array()
        .expect("entries array")
        .iter()
        .filter_map(|e| e["id"].as_str().map(str::to_string))
        .collect()
}

#[test]
fn every_thesis_id_is_compared_or_listed_as_not_compared() {
    let known = reference_ids();
    assert_eq!(
        known.len(),
        116,
        "thesis_reference.json should hold 116 entries"
    );
    let compared: BTreeSet<String> = summary::compared_ids().into_iter().collect();
    assert_eq!(
        compared.len(),
        summary::compared_ids().len(),
        "compared_ids has duplicates"
    );
    for id in &compared {
        assert!(
            known.contains(id),
            "examples/reproduce/summary.rs COMPARED_IDS lists '{id}', which data/thesis_reference.json lacks"
        );
    }
    let not_compared: BTreeSet<String> = NOT_COMPARED.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        not_compared.len(),
        NOT_COMPARED.len(),
        "NOT_COMPARED has duplicates"
    );
    for id in &not_compared {
        assert!(
            known.contains(id),
            "NOT_COMPARED lists '{id}', which data/thesis_reference.json lacks"
        );
        assert!(
            !compared.contains(id),
            "'{id}' is both compared and in NOT_COMPARED"
        );
    }
    for id in &known {
        assert!(
            compared.contains(id) || not_compared.contains(id),
            "data/thesis_reference.json has '{id}', which is neither in summary::compared_ids nor in NOT_COMPARED"
        );
    }
    // The example compares a substantial part of the thesis's results.
    assert!(compared.len() >= 40, "only {} ids compared", compared.len());
}

#[test]
fn the_reference_refuses_an_id_not_in_compared_ids() {
    let r = summary::Reference::embedded().expect("reference");
    assert!(r.value("s1_cane_load").is_ok());
    let e = r.value(NOT_COMPARED[0]).unwrap_err();
    assert!(e.contains("COMPARED_IDS"), "{e}");
}

// The example's summary writer and animation writer, compiled here so that their output
// structure is checked without a full run.
#[allow(dead_code)]
#[path = "../examples/reproduce/summary.rs"]
mod summary;

#[allow(dead_code)]
#[path = "../examples/reproduce/animate.rs"]
mod animate;

// The figure module (the animations write their stills with its PNG writer).
#[allow(dead_code)]
#[path = "../examples/reproduce/plot.rs"]
mod plot;

use summary::{monotone, Dir, Mode, Summary, Verdict};

fn tempdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("gait_dyn_smoke_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

#[test]
fn monotone_verdicts_follow_their_criterion() {
    assert_eq!(monotone(&[1.0, 2.0, 3.0], Dir::Up, 0.1).0, Verdict::Holds);
    // Larger overall but not monotonic: does not hold.
    assert_eq!(
        monotone(&[1.0, 3.0, 2.0], Dir::Up, 0.1).0,
        Verdict::DoesNotHold
    );
    // Equal within ε: no difference, in either direction.
    assert_eq!(
        monotone(&[1.0, 1.05, 1.0], Dir::Down, 0.1).0,
        Verdict::NoDifference
    );
    assert_eq!(
        monotone(&[3.0, 2.0, 1.0], Dir::Up, 0.1).0,
        Verdict::DoesNotHold
    );
    assert_eq!(
        monotone(&[1.0, f64::NAN], Dir::Up, 0.1).0,
        Verdict::NotTestable
    );
}

#[test]
fn summary_has_one_row_per_claim_and_counts_per_mode() {
    let mut s = Summary::default();
    s.caveats.push("first caveat".into());
    let claims = 30;
    for c in 0..claims {
        for (k, m) in Mode::ALL.into_iter().enumerate() {
            let v = [Verdict::Holds, Verdict::DoesNotHold, Verdict::NoDifference][(c + k) % 3];
            s.trend(
                format!("claim {c}"),
                "says",
                v,
                "criterion",
                "evidence",
                m,
                "study",
            );
        }
    }
    let dir = tempdir("summary");
    s.write(&dir).expect("write");
    let md = std::fs::read_to_string(dir.join("summary.md")).expect("summary.md");
    assert!(md.lines().count() <= 80, "{} lines", md.lines().count());
    for c in 0..claims {
        let rows = md
            .lines()
            .filter(|l| l.starts_with(&format!("| claim {c} |")))
            .count();
        assert_eq!(rows, 1, "claim {c} appears in {rows} rows");
    }
    // Caveats come before the verdicts.
    assert!(md.find("first caveat").expect("caveat") < md.find("## Verdicts").expect("table"));
    // One count row per mode, each counting only its own verdicts (30 claims each).
    for m in Mode::ALL {
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| {} | ", m.header())) && l.matches('|').count() == 6)
            .unwrap_or_else(|| panic!("no count row for {}", m.header()));
        let n: usize = row
            .split('|')
            .skip(2)
            .filter_map(|x| x.trim().parse::<usize>().ok())
            .sum();
        assert_eq!(n, claims, "{row}");
    }
    assert!(dir.join("details.md").is_file());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(
        json["trends"].as_array().map(Vec::len),
        Some(claims * Mode::ALL.len())
    );
}

#[test]
fn animations_are_written_as_gifs() {
    plotters::style::register_font(
        "sans-serif",
        plotters::style::FontStyle::Normal,
        include_bytes!("../assets/fonts/DejaVuSans.ttf"),
    )
    .map_err(|_| "font")
    .expect("font");
    let nq = gait_dyn::gait::forward::ThesisMap::new(
        &gait_dyn::gait::skeleton::SkeletonParameters::thesis(),
        gait_dyn::gait::coordinates::SwingLegReading::SagittalSwingLeg,
    )
    .expect("map")
    .model()
    .nq();
    let clip = animate::Clip {
        name: "still".into(),
        title: "test".into(),
        frames: (0..3)
            .map(|k| (0.1 * k as f64, vec![0.05 * k as f64; nq], 0.0))
            .collect(),
        crutch: Some([0.0, -20.0, 170.0]),
    };
    let dir = tempdir("gif");
    let files = animate::write(&dir, &[clip]).expect("write");
    assert_eq!(files, vec!["animations/still.gif".to_string()]);
    let bytes = std::fs::read(dir.join("animations/still.gif")).expect("gif");
    assert!(bytes.starts_with(b"GIF89a") && bytes.len() > 1000);
    // Three frames, each decoded to the frame size, with the fixed palette's colours: the
    // drawing's blue stance leg and green crutch arrow come through.
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(bytes.as_slice()).expect("decode");
    let (mut frames, mut blue, mut green) = (0, false, false);
    while let Some(f) = dec.read_next_frame().expect("frame") {
        frames += 1;
        assert_eq!((f.width, f.height), (560, 300));
        for px in f.buffer.chunks_exact(4) {
            blue |= px[..3] == [0, 114, 178];
            green |= px[..3] == [0, 158, 115];
        }
    }
    assert_eq!(frames, 3);
    assert!(blue && green, "blue {blue}, green {green}");
    assert!(dir.join("animations/still.png").is_file());
}
