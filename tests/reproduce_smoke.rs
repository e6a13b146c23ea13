//! Cheap checks of the `reproduce` example that do not run it: every thesis id the example's
//! sources ask `data/thesis_reference.json` for exists there (a misspelt id would otherwise
//! fail only at the end of a full run), and the studies the summary reads are listed.

use std::collections::BTreeSet;

const SOURCES: [(&str, &str); 5] = [
    ("main.rs", include_str!("../examples/reproduce/main.rs")),
    (
        "statics_study.rs",
        include_str!("../examples/reproduce/statics_study.rs"),
    ),
    ("inputs.rs", include_str!("../examples/reproduce/inputs.rs")),
    (
        "forward_study.rs",
        include_str!("../examples/reproduce/forward_study.rs"),
    ),
    (
        "inverse_study.rs",
        include_str!("../examples/reproduce/inverse_study.rs"),
    ),
];

/// The first argument of `value("…")` and the second of `compare(r, "…", …)` (any layout).
fn ids_in(src: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let literal = |rest: &str| -> Option<String> {
        let rest = rest.trim_start().strip_prefix('"')?;
        let id = &rest[..rest.find('"')?];
        // Ids built with format! (e.g. code_c2_beta{k}) are checked by expansion below.
        (!id.contains('{')).then(|| id.to_string())
    };
    let mut rest = src;
    while let Some(i) = rest.find("value(") {
        rest = &rest[i + "value(".len()..];
        out.extend(literal(rest));
    }
    let mut rest = src;
    while let Some(i) = rest.find("compare(") {
        rest = &rest[i + "compare(".len()..];
        let after_ident = rest
            .trim_start()
            .trim_start_matches(|c: char| c.is_alphanumeric() || c == '_');
        if let Some(arg2) = after_ident.trim_start().strip_prefix(',') {
            out.extend(literal(arg2));
        }
    }
    out
}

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
fn every_thesis_id_used_by_the_example_exists() {
    let known = reference_ids();
    assert_eq!(
        known.len(),
        116,
        "thesis_reference.json should hold 116 entries"
    );
    let mut used = BTreeSet::new();
    for (file, src) in SOURCES {
        for id in ids_in(src) {
            assert!(
                known.contains(&id),
                "examples/reproduce/{file} asks for thesis id '{id}', which data/thesis_reference.json lacks"
            );
            used.insert(id);
        }
    }
    // The C-2 sweep angles are read as code_c2_beta1..10.
    for k in 1..=10 {
        assert!(known.contains(&format!("code_c2_beta{k}")));
    }
    // The example compares a substantial part of the thesis's results (the rest are listed as
    // not computed by main.rs's fill_uncomputed).
    assert!(used.len() >= 40, "only {} ids used", used.len());
}

// The example's summary writer and animation writer, compiled here so that their output
// structure is checked without a full run.
#[allow(dead_code)]
#[path = "../examples/reproduce/summary.rs"]
mod summary;

#[allow(dead_code)]
#[path = "../examples/reproduce/animate.rs"]
mod animate;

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
}
