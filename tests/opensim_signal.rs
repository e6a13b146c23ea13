//! OpenSim's inverse-dynamics signal pipeline (`gait_dyn::signal`) against OpenSim 4.6 itself.
//!
//! The references in `tests/data/opensim/gait2354_*.csv` were computed by OpenSim's own classes
//! (`tests/reference/opensim/signal_pipeline.py`) on `data/opensim_gait2354/`; the property
//! tests check the splines and the filter against closed forms.

use gait_dyn::signal::{
    evaluate_columns, id_coordinates, lowpass_iir, lowpass_table, min_time_step, pad_odd,
    pad_table, resample, Butterworth3, ColumnFunction, GcvSpline, IdSignalOptions, SignalError,
    SimmSpline, SplineFit,
};
use proptest::prelude::*;
use std::path::Path;

const DATA: &str = "data/opensim_gait2354";
const REF: &str = "tests/data/opensim";

/// A table: column labels (first is time) and rows.
struct Table {
    labels: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn column(&self, label: &str) -> Vec<f64> {
        let j = self
            .labels
            .iter()
            .position(|l| l == label)
            .unwrap_or_else(|| panic!("no column {label}"));
        self.rows.iter().map(|r| r[j]).collect()
    }
    fn time(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }
    fn data_columns(&self) -> Vec<Vec<f64>> {
        (1..self.labels.len())
            .map(|j| self.rows.iter().map(|r| r[j]).collect())
            .collect()
    }
}

/// The shipped references: `#` lines, a comma-separated header, rows.
fn read_reference(name: &str) -> Table {
    let text = std::fs::read_to_string(Path::new(REF).join(name)).expect("reference file");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let labels = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    Table { labels, rows }
}

/// A minimal OpenSim .mot reader for these tests (the library's readers live in `gait_dyn::io`):
/// header up to `endheader`, tab-separated labels, whitespace-separated rows; returns `inDegrees`.
fn read_mot(name: &str) -> (Table, bool) {
    let text = std::fs::read_to_string(Path::new(DATA).join(name)).expect("motion file");
    let mut lines = text.lines();
    let mut in_degrees = false;
    for line in lines.by_ref() {
        if line.trim() == "endheader" {
            break;
        }
        if let Some(v) = line.trim().strip_prefix("inDegrees=") {
            in_degrees = v.trim() == "yes";
        }
    }
    let labels = lines
        .next()
        .expect("labels")
        .split('\t')
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|v| v.parse().expect("number"))
                .collect()
        })
        .collect();
    (Table { labels, rows }, in_degrees)
}

/// Rotational flags of the trial's columns, from OpenSim's own coordinate list.
fn rotational(labels: &[String]) -> Vec<bool> {
    let text =
        std::fs::read_to_string(Path::new(REF).join("gait2354_pointwise.json")).expect("json");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("valid json");
    let coords = doc["coordinates"].as_array().expect("coordinates");
    labels
        .iter()
        .map(|l| {
            let c = coords
                .iter()
                .find(|c| c["name"] == l.as_str())
                .expect("coordinate in model");
            c["motion_type"] == "rotational"
        })
        .collect()
}

/// Asserts that every column of `ours` is within `tol` × that column's peak |theirs| of the
/// reference (compared by label), and prints the worst.
fn assert_close(what: &str, ours_labels: &[String], ours: &[Vec<f64>], theirs: &Table, tol: f64) {
    let mut worst = (0.0_f64, String::new());
    for (label, col) in ours_labels.iter().zip(ours) {
        let reference = theirs.column(label);
        assert_eq!(reference.len(), col.len(), "{label}: row count");
        let diff = col
            .iter()
            .zip(&reference)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        let peak = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        // The trial's mtp columns are identically zero: compare those absolutely.
        let err = if peak > 0.0 { diff / peak } else { diff };
        if err > worst.0 || worst.1.is_empty() {
            worst = (err, label.clone());
        }
    }
    eprintln!("{what}: worst |diff|/peak {:.2e} ({})", worst.0, worst.1);
    assert!(
        worst.0 <= tol,
        "{what} {}: {:e} > {tol:e}",
        worst.1,
        worst.0
    );
}

fn trial() -> (Vec<f64>, Vec<Vec<f64>>, Vec<String>, bool) {
    let (mot, in_degrees) = read_mot("subject01_walk1_ik.mot");
    (
        mot.time(),
        mot.data_columns(),
        mot.labels[1..].to_vec(),
        in_degrees,
    )
}

fn transpose(rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    (0..rows[0].len())
        .map(|j| rows.iter().map(|r| r[j]).collect())
        .collect()
}

#[test]
fn padding_equals_storage_pad_exactly() {
    let (time, columns, labels, _) = trial();
    let reference = read_reference("gait2354_padded.csv");
    let (t, c) = pad_table(&time, &columns, time.len() / 2);
    assert_eq!(t, reference.time(), "padded time column");
    for (label, col) in labels.iter().zip(&c) {
        assert_eq!(col, &reference.column(label), "{label}");
    }
}

#[test]
fn resampling_matches_storage_resample() {
    let (time, columns, labels, _) = trial();
    let reference = read_reference("gait2354_resampled.csv");
    let (t, c) = pad_table(&time, &columns, time.len() / 2);
    let dt = min_time_step(&t).unwrap();
    let r = resample(&t, &c, dt, 5).unwrap();
    assert_eq!(
        r.time,
        reference.time(),
        "grid (accumulated steps, <= last time)"
    );
    assert_close("resampled", &labels, &r.columns, &reference, 1e-13);
}

#[test]
fn filtering_matches_storage_lowpass_iir() {
    let (time, columns, labels, _) = trial();
    let reference = read_reference("gait2354_filtered.csv");
    let (t, c) = pad_table(&time, &columns, time.len() / 2);
    let f = lowpass_table(&t, &c, 6.0).unwrap();
    assert_eq!(f.time, reference.time());
    assert_close("filtered", &labels, &f.columns, &reference, 1e-13);
}

fn id_trial() -> (gait_dyn::signal::IdCoordinates, Vec<String>) {
    let (time, columns, labels, in_degrees) = trial();
    let options = IdSignalOptions {
        time_range: (0.4, 1.6),
        lowpass_cutoff: Some(6.0),
        in_degrees,
        splines: SplineFit::OpenSimSearch,
    };
    (
        id_coordinates(&time, &columns, &rotational(&labels), &options).unwrap(),
        labels,
    )
}

#[test]
fn q_qdot_qddot_match_the_id_tool_at_its_73_frames() {
    let (id, labels) = id_trial();
    for (name, ours, tol) in [
        ("q", &id.q, 1e-13),
        ("qdot", &id.qdot, 1e-13),
        ("qddot", &id.qddot, 1e-13),
    ] {
        let reference = read_reference(&format!("gait2354_{name}.csv"));
        assert_eq!(id.times, reference.time(), "{name}: frame times");
        assert_eq!(id.times.len(), 73);
        assert_close(name, &labels, &transpose(ours), &reference, tol);
    }
}

#[test]
fn coordinate_splines_match_between_knots() {
    let (id, labels) = id_trial();
    let reference = read_reference("gait2354_spline_offgrid.csv");
    for (d, what) in ["value", "d1", "d2"].iter().enumerate() {
        let names: Vec<String> = labels.iter().map(|l| format!("{l}:{what}")).collect();
        let ours: Vec<Vec<f64>> = id
            .splines
            .iter()
            .map(|s| {
                reference
                    .time()
                    .iter()
                    .map(|&t| s.derivative(d, t).unwrap())
                    .collect()
            })
            .collect();
        assert_close(
            &format!("splines between knots, {what}"),
            &names,
            &ours,
            &reference,
            1e-13,
        );
    }
}

fn grf_check(reference_name: &str, tol: f64) {
    let (grf, _) = read_mot("subject01_walk1_grf.mot");
    let reference = read_reference(reference_name);
    // ExternalLoads' identifiers: the right foot's columns start with "ground_", the left's
    // with "1_ground_" (subject01_walk1_grf.xml).
    let mut labels = Vec::new();
    let mut columns = Vec::new();
    for (side, prefix) in [("right", ""), ("left", "1_")] {
        for (what, id) in [
            ("force", "ground_force_v"),
            ("point", "ground_force_p"),
            ("torque", "ground_torque_"),
        ] {
            for axis in ["x", "y", "z"] {
                labels.push(format!("{side}:{what}_{axis}"));
                columns.push(grf.column(&format!("{prefix}{id}{axis}")));
            }
        }
    }
    let at = reference.time();
    let values = evaluate_columns(&grf.time(), &columns, &at).unwrap();
    assert_close(
        reference_name,
        &labels,
        &transpose(&values),
        &reference,
        tol,
    );
}

#[test]
fn ground_reaction_forces_match_external_force_at_the_frames() {
    grf_check("gait2354_grf.csv", 1e-13);
}

#[test]
fn ground_reaction_forces_match_external_force_between_rows() {
    grf_check("gait2354_grf_offgrid.csv", 1e-13);
}

// ---- properties -------------------------------------------------------------------------

/// Strictly increasing abscissae with uneven steps in [0.2, 1.8]·h.
fn knots(n: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.2_f64..1.8, n).prop_map(|steps| {
        let mut x = vec![0.0];
        for s in steps {
            let last = *x.last().unwrap();
            x.push(last + 0.01 * s);
        }
        x
    })
}

fn poly(c: &[f64], t: f64, order: usize) -> f64 {
    // order-th derivative of Σ c_k t^k
    let mut s = 0.0;
    for (k, &ck) in c.iter().enumerate().skip(order) {
        let falling: f64 = (0..order).map(|i| (k - i) as f64).product();
        s += ck * falling * t.powi((k - order) as i32);
    }
    s
}

proptest! {
    #[test]
    fn gcv_spline_interpolates_its_data(x in knots(12..40), seed in prop::collection::vec(-1.0_f64..1.0, 40), degree in prop::sample::select(vec![1_usize, 3, 5, 7])) {
        let y: Vec<f64> = x.iter().zip(&seed).map(|(t, s)| (7.0 * t).sin() + 0.1 * s).collect();
        let s = GcvSpline::interpolating(degree, &x, &y).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            prop_assert!((s.value(*xi).unwrap() - yi).abs() <= 1e-9, "{} vs {}", s.value(*xi).unwrap(), yi);
        }
    }

    #[test]
    fn gcv_spline_derivatives_agree_with_finite_differences(x in knots(12..30), seed in prop::collection::vec(-1.0_f64..1.0, 30), frac in 0.1_f64..0.9) {
        let y: Vec<f64> = x.iter().zip(&seed).map(|(t, s)| (5.0 * t).cos() + 0.05 * s).collect();
        for degree in [3_usize, 5] {
            let s = GcvSpline::interpolating(degree, &x, &y).unwrap();
            let i = x.len() / 2;
            let t = x[i] + frac * (x[i + 1] - x[i]);
            let h = 1e-5 * (x[i + 1] - x[i]);
            for order in 0..degree - 1 {
                let fd = (s.derivative(order, t + h).unwrap() - s.derivative(order, t - h).unwrap()) / (2.0 * h);
                let exact = s.derivative(order + 1, t).unwrap();
                let scale = exact.abs().max(s.derivative(order, t).unwrap().abs() / (x[i + 1] - x[i])).max(1.0);
                prop_assert!((fd - exact).abs() <= 1e-5 * scale, "degree {degree} order {order}: fd {fd} exact {exact}");
            }
        }
    }

    #[test]
    fn natural_splines_reproduce_polynomials_below_their_half_order(x in knots(10..30), c in prop::collection::vec(-2.0_f64..2.0, 3), frac in 0.0_f64..1.0) {
        // The natural spline of degree 2m − 1 (derivatives m … 2m − 2 zero at the ends) is exact
        // on polynomials of degree < m: lines for the cubic, quadratics for the quintic.
        for (degree, terms) in [(3_usize, 2_usize), (5, 3), (7, 3)] {
            let y: Vec<f64> = x.iter().map(|&t| poly(&c[..terms], t, 0)).collect();
            let s = GcvSpline::interpolating(degree, &x, &y).unwrap();
            let t = x[0] + frac * (x[x.len() - 1] - x[0]);
            for order in 0..3 {
                let err = (s.derivative(order, t).unwrap() - poly(&c[..terms], t, order)).abs();
                prop_assert!(err <= 1e-8 * (1.0 + poly(&c[..terms], t, order).abs()) * 10f64.powi(order as i32 * 2), "degree {degree} order {order}: {err:e}");
            }
        }
    }

    #[test]
    fn simm_spline_interpolates_and_is_exact_on_cubics(x in knots(4..30), c in prop::collection::vec(-2.0_f64..2.0, 4), frac in 0.0_f64..1.0) {
        // SIMM's end conditions match the third derivative of the cubic through the four end
        // points, so any cubic is reproduced exactly.
        let y: Vec<f64> = x.iter().map(|&t| poly(&c, t, 0)).collect();
        let s = SimmSpline::new(&x, &y).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            prop_assert!((s.value(*xi).unwrap() - yi).abs() <= 1e-12);
        }
        let t = x[0] + frac * (x[x.len() - 1] - x[0]);
        for order in 0..3 {
            let err = (s.derivative(order, t).unwrap() - poly(&c, t, order)).abs();
            prop_assert!(err <= 1e-6 * 10f64.powi(order as i32 * 2), "order {order}: {err:e}");
        }
    }

    #[test]
    fn lowpass_keeps_a_constant(level in -100.0_f64..100.0, n in 4_usize..200, fc in 0.5_f64..20.0) {
        let out = lowpass_iir(0.01, fc, &vec![level; n]).unwrap();
        for v in out {
            // Rounding in the recursion is amplified by ~1/(1 − pole)³ at low f_c·dt.
            prop_assert!((v - level).abs() <= 1e-9 * level.abs().max(1.0), "{v} vs {level}");
        }
    }

    #[test]
    fn odd_padding_reflects_about_the_end_samples(s in prop::collection::vec(-10.0_f64..10.0, 2..50), pad in 0_usize..120) {
        let p = pad_odd(&s, pad);
        prop_assert_eq!(p.len(), s.len() + 2 * pad);
        prop_assert_eq!(&p[pad..pad + s.len()], &s[..]);
        let (a, b) = (pad, pad + s.len() - 1);
        for i in 1..=pad.min(s.len() - 1) {
            prop_assert!((p[a - i] - (2.0 * p[a] - p[a + i])).abs() <= 1e-12);
            prop_assert!((p[b + i] - (2.0 * p[b] - p[b - i])).abs() <= 1e-12);
        }
    }
}

#[test]
fn butterworth_gain_is_one_at_dc_and_minus_3_db_per_pass_at_the_cutoff() {
    for (dt, fc) in [(0.01, 6.0), (1.0 / 60.0, 6.0), (0.001, 50.0), (0.01, 45.0)] {
        let f = Butterworth3::new(dt, fc).unwrap();
        assert!((f.gain(dt, 0.0) - 1.0).abs() < 1e-12);
        assert!(
            (f.gain(dt, fc) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12,
            "dt {dt} fc {fc}"
        );
        let sum_a: f64 = f.a.iter().sum();
        let sum_b: f64 = f.b.iter().sum();
        assert!((sum_a - sum_b).abs() < 1e-15, "unit DC gain: Σa = Σb");
    }
    // Measured on a signal: a sinusoid at f_c comes out of the two passes at half its
    // amplitude (−6 dB), as OpenSim applies f_c to each pass without correction.
    let (dt, fc) = (0.001, 10.0);
    let n = 20_000;
    let x: Vec<f64> = (0..n)
        .map(|i| (2.0 * std::f64::consts::PI * fc * i as f64 * dt).sin())
        .collect();
    let y = lowpass_iir(dt, fc, &x).unwrap();
    let middle = &y[n / 4..3 * n / 4];
    let amplitude = middle.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!((amplitude - 0.5).abs() < 2e-3, "{amplitude}");
}

#[test]
fn the_quintic_and_cubic_splines_are_natural_at_the_ends() {
    let x: Vec<f64> = (0..25)
        .map(|i| i as f64 * 0.1 + 0.003 * (i as f64 * 1.7).sin())
        .collect();
    let y: Vec<f64> = x.iter().map(|t| (2.0 * t).sin() + t * t).collect();
    let q = GcvSpline::interpolating(5, &x, &y).unwrap();
    let c = GcvSpline::interpolating(3, &x, &y).unwrap();
    for end in [x[0], x[x.len() - 1]] {
        for order in [3, 4] {
            assert!(
                q.derivative(order, end).unwrap().abs() < 1e-6,
                "quintic d{order} at {end}"
            );
        }
        assert!(
            c.derivative(2, end).unwrap().abs() < 1e-7,
            "cubic d2 at {end}"
        );
    }
    assert_eq!(
        q.derivative(6, 1.0).unwrap(),
        0.0,
        "derivatives of order >= 2m vanish"
    );
}

#[test]
fn column_functions_follow_external_force_for_short_columns() {
    assert_eq!(
        ColumnFunction::new(&[0.5], &[3.0])
            .unwrap()
            .value(9.0)
            .unwrap(),
        3.0
    );
    let lin = ColumnFunction::new(&[0.0, 1.0, 3.0], &[0.0, 2.0, 3.0]).unwrap();
    assert_eq!(lin.value(0.5).unwrap(), 1.0);
    assert_eq!(lin.value(2.0).unwrap(), 2.5);
    assert_eq!(
        lin.value(4.0).unwrap(),
        3.5,
        "extrapolates with the last slope, as OpenSim"
    );
    assert!(matches!(
        ColumnFunction::new(&[0.0, 1.0, 2.0, 3.0], &[0.0; 4]).unwrap(),
        ColumnFunction::Spline(_)
    ));
}

#[test]
fn bad_input_is_an_error_naming_what_is_wrong() {
    let t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let y = [0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0];
    assert!(matches!(
        GcvSpline::interpolating(5, &[0.0, 0.1, 0.1, 0.3, 0.4, 0.5], &y[..6]),
        Err(SignalError::NotIncreasing { row: 2, .. })
    ));
    assert!(matches!(
        GcvSpline::interpolating(5, &t[..5], &y[..5]),
        Err(SignalError::TooFewRows { needed: 6, .. })
    ));
    assert!(matches!(
        GcvSpline::interpolating(4, &t, &y),
        Err(SignalError::InvalidArgument {
            argument: "degree",
            ..
        })
    ));
    let mut bad = y;
    bad[3] = f64::NAN;
    assert!(matches!(
        GcvSpline::interpolating(3, &t, &bad),
        Err(SignalError::NonFinite { row: 3, .. })
    ));
    let s = GcvSpline::interpolating(3, &t, &y).unwrap();
    assert!(matches!(s.value(0.7), Err(SignalError::OutOfRange { .. })));
    assert!(matches!(
        s.value(f64::NAN),
        Err(SignalError::OutOfRange { .. })
    ));
    assert!(matches!(
        lowpass_iir(0.01, 50.0, &y),
        Err(SignalError::CutoffAboveNyquist { .. })
    ));
    assert!(matches!(
        lowpass_iir(0.01, 0.0, &y),
        Err(SignalError::InvalidArgument {
            argument: "cutoff",
            ..
        })
    ));
    assert!(matches!(
        lowpass_iir(0.01, 5.0, &y[..3]),
        Err(SignalError::TooFewRows { .. })
    ));
    let cols = vec![y.to_vec(), y[..6].to_vec()];
    assert!(matches!(
        lowpass_table(&t, &cols, 5.0),
        Err(SignalError::LengthMismatch { column: 1, .. })
    ));
    let cols = vec![y.to_vec(), bad.to_vec()];
    assert!(matches!(
        resample(&t, &cols, 0.05, 5),
        Err(SignalError::NonFinite {
            column: Some(1),
            row: 3,
            ..
        })
    ));
    let options = IdSignalOptions {
        time_range: (2.0, 3.0),
        lowpass_cutoff: None,
        in_degrees: false,
        splines: SplineFit::OpenSimSearch,
    };
    let col = vec![y.to_vec()];
    assert!(matches!(
        id_coordinates(&t, &col, &[true], &options),
        Err(SignalError::EmptyTimeRange { .. })
    ));
    let options = IdSignalOptions {
        time_range: (0.0, 1.0),
        lowpass_cutoff: None,
        in_degrees: false,
        splines: SplineFit::OpenSimSearch,
    };
    assert!(matches!(
        id_coordinates(&t, &col, &[], &options),
        Err(SignalError::InvalidArgument {
            argument: "rotational",
            ..
        })
    ));
    assert!(SimmSpline::new(&[0.0], &[1.0]).is_err());
}

#[test]
fn without_a_cutoff_the_frames_are_the_file_rows() {
    let (time, columns, labels, in_degrees) = trial();
    let options = IdSignalOptions {
        time_range: (0.5, 1.0),
        lowpass_cutoff: None,
        in_degrees,
        splines: SplineFit::OpenSimSearch,
    };
    let id = id_coordinates(&time, &columns, &rotational(&labels), &options).unwrap();
    let first = time.iter().position(|&t| t > 0.5).unwrap() - 1;
    assert_eq!(id.times[0], time[first]);
    assert!(id.times.iter().all(|t| time.contains(t)));
    // Interpolating: q at a frame is the file's value, in radians for rotations.
    let j = labels.iter().position(|l| l == "knee_angle_r").unwrap();
    let expected = columns[j][first].to_radians();
    assert!((id.q[0][j] - expected).abs() < 1e-12);
}

#[test]
fn many_columns_fitted_at_once_equal_one_at_a_time_bit_for_bit() {
    let (grf, _) = read_mot("subject01_walk1_grf.mot");
    let time = grf.time();
    let columns = grf.data_columns();
    for degree in [3, 5] {
        let many =
            GcvSpline::interpolating_many(degree, &time, &columns, SplineFit::Direct).unwrap();
        for (c, s) in columns.iter().zip(&many) {
            let one = GcvSpline::interpolating_with(degree, &time, c, SplineFit::Direct).unwrap();
            assert_eq!(one.coefficients(), s.coefficients());
        }
    }
}
