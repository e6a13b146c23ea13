//! The normal-gait inputs (thesis §4.1.1, fig. 4.1) and their 5-harmonic Fourier fits
//! (Appendix C `CurveParams`), against the data.

use crate::plot::{Dash, Figure, Panel, Series, BLACK_C, BLUE_C, GREY_C, RED_C};
use crate::summary::{Mode, Verdict};
use crate::{Ctx, Part};
use gait_dyn::gait::data::THESIS_HARMONICS;
use gait_dyn::gait::data::{NormalGait, OpenSimToSkeleton};
use gait_dyn::signal::FourierSeries;
use serde::Serialize;

const STUDY: &str = "Normal-gait inputs and Fourier fits (§4.1.1, App. C)";

/// One fitted signal.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// Signal name (skeleton clinical convention).
    pub signal: String,
    /// Unit of the data and coefficients.
    pub unit: String,
    /// Constant term.
    pub a0: f64,
    /// cos(2πkc) coefficients, k = 1..5 (c = cycle fraction).
    pub cos: Vec<f64>,
    /// sin(2πkc) coefficients.
    pub sin: Vec<f64>,
    /// RMS of data − fit over the cycle.
    pub rms_error: f64,
    /// Range of the data over the cycle (for scale).
    pub data_range: f64,
    /// Fraction of the signal's variance captured by harmonics 1..5.
    pub variance_fraction_5: f64,
    /// Fraction captured by harmonics 1..7 (≈ below 6 Hz at this stride's 1.23 s cycle).
    pub variance_fraction_below_6hz: f64,
}

struct Signal {
    name: &'static str,
    title: &'static str,
    unit: &'static str,
    values: Vec<f64>,
}

fn variance_fraction(cycle: &[f64], y: &[f64], k: usize) -> Result<f64, String> {
    let f = FourierSeries::fit(cycle, y, 1.0, k).map_err(|e| e.to_string())?;
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let sst: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let sse: f64 = cycle
        .iter()
        .zip(y)
        .map(|(&c, &v)| (v - f.value(c)).powi(2))
        .sum();
    Ok(if sst > 0.0 { 1.0 - sse / sst } else { 1.0 })
}

/// Run the study.
pub fn run(ctx: &Ctx) -> Result<Part, String> {
    let r = &ctx.reference;
    let mut part = Part::default();
    let gait = NormalGait::embedded().map_err(|e| e.to_string())?;
    let conv = OpenSimToSkeleton::default();
    // One period: the files carry one frame either side of [0, 1].
    let idx: Vec<usize> = (0..gait.len())
        .filter(|&i| gait.angles[i].cycle >= 0.0 && gait.angles[i].cycle < 1.0)
        .collect();
    let cycle: Vec<f64> = idx.iter().map(|&i| gait.angles[i].cycle).collect();
    let clin: Vec<_> = idx
        .iter()
        .map(|&i| conv.clinical(&gait.angles[i]))
        .collect();
    let forces: Vec<_> = idx
        .iter()
        .map(|&i| conv.clinical_forces(&gait.moments[i]))
        .collect();
    let deg = |f: &dyn Fn(&gait_dyn::gait::clinical::ClinicalAngles) -> f64| -> Vec<f64> {
        clin.iter().map(|c| f(c).to_degrees()).collect()
    };
    let angles = vec![
        Signal {
            name: "pelvis_obliquity",
            title: "Pelvic obliquity (+ swing side up)",
            unit: "deg",
            values: deg(&|c| c.pelvis_obliquity),
        },
        Signal {
            name: "pelvis_rotation",
            title: "Pelvic rotation (+ stance hip forward)",
            unit: "deg",
            values: deg(&|c| c.pelvis_rotation),
        },
        Signal {
            name: "pelvis_tilt",
            title: "Pelvic tilt (+ anterior)",
            unit: "deg",
            values: deg(&|c| c.pelvis_tilt),
        },
        Signal {
            name: "st_hip_adduction",
            title: "Hip adduction (+) / abduction (−)",
            unit: "deg",
            values: deg(&|c| c.st_hip_adduction),
        },
        Signal {
            name: "st_hip_flexion",
            title: "Hip flexion (+)",
            unit: "deg",
            values: deg(&|c| c.st_hip_flexion),
        },
        Signal {
            name: "st_hip_rotation",
            title: "Hip internal rotation (+)",
            unit: "deg",
            values: deg(&|c| c.st_hip_rotation),
        },
        Signal {
            name: "st_knee_flexion",
            title: "Knee flexion (+)",
            unit: "deg",
            values: deg(&|c| c.st_knee_flexion),
        },
        Signal {
            name: "st_ankle_flexion",
            title: "Ankle dorsiflexion (+)",
            unit: "deg",
            values: deg(&|c| c.st_ankle_flexion),
        },
        Signal {
            name: "trunk_flexion",
            title: "Trunk flexion (+) rel. pelvis",
            unit: "deg",
            values: deg(&|c| c.trunk_flexion),
        },
        Signal {
            name: "trunk_lateral_bend",
            title: "Trunk lateral bend (+ to stance side)",
            unit: "deg",
            values: deg(&|c| c.trunk_lateral_bend),
        },
    ];
    let sub: Vec<f64> = idx
        .iter()
        .map(|&i| gait.moments[i].subtalar_angle_r)
        .collect();
    let moments = vec![
        Signal {
            name: "st_hip_adduction_moment",
            title: "Hip adductor (+) / abductor (−) moment",
            unit: "N·m/kg",
            values: forces.iter().map(|f| f.st_hip_adduction).collect(),
        },
        Signal {
            name: "st_hip_flexion_moment",
            title: "Hip flexor (+) moment",
            unit: "N·m/kg",
            values: forces.iter().map(|f| f.st_hip_flexion).collect(),
        },
        Signal {
            name: "st_hip_rotation_moment",
            title: "Hip internal rotator (+) moment",
            unit: "N·m/kg",
            values: forces.iter().map(|f| f.st_hip_rotation).collect(),
        },
        Signal {
            name: "st_knee_flexion_moment",
            title: "Knee flexor (+) moment",
            unit: "N·m/kg",
            values: forces.iter().map(|f| f.st_knee_flexion).collect(),
        },
        Signal {
            name: "st_ankle_flexion_moment",
            title: "Ankle dorsiflexor (+) moment",
            unit: "N·m/kg",
            values: forces.iter().map(|f| f.st_ankle_flexion).collect(),
        },
        Signal {
            name: "st_subtalar_moment",
            title: "Subtalar inversion (+) moment",
            unit: "N·m/kg",
            values: sub,
        },
    ];

    let dense: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let ev = gait.events;
    let (ss0, ss1) = ev.single_support();
    let mut fits = Vec::new();
    let mut dense_cols: Vec<(String, &str, Vec<f64>)> = vec![("cycle".into(), "", dense.clone())];
    let mut data_cols: Vec<(String, &str, Vec<f64>)> = vec![
        ("cycle".into(), "", cycle.clone()),
        (
            "time_s".into(),
            "s",
            idx.iter().map(|&i| gait.angles[i].time_s).collect(),
        ),
    ];
    let mut figs = Vec::new();
    for (group, signals, title) in [
        (
            "normal_gait_angles",
            &angles,
            "Normal-gait input angles (right = stance leg) and 5-harmonic Fourier fits",
        ),
        (
            "normal_gait_moments",
            &moments,
            "Normal-gait input joint moments (right leg) and 5-harmonic Fourier fits",
        ),
    ] {
        let mut panels = Vec::new();
        for s in signals.iter() {
            let fit = FourierSeries::fit(&cycle, &s.values, 1.0, THESIS_HARMONICS)
                .map_err(|e| format!("{}: {e}", s.name))?;
            let rms = fit
                .rms_error(&cycle, &s.values)
                .map_err(|e| e.to_string())?;
            let lo = s.values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = s.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let v5 = variance_fraction(&cycle, &s.values, 5)?;
            let v7 = variance_fraction(&cycle, &s.values, 7)?;
            let yfit: Vec<f64> = dense.iter().map(|&c| fit.value(c)).collect();
            dense_cols.push((format!("{}_fit", s.name), s.unit, yfit.clone()));
            data_cols.push((s.name.to_string(), s.unit, s.values.clone()));
            panels.push(
                Panel::new(
                    s.title,
                    "gait cycle (fraction, right heel strike = 0)",
                    format!("{} ({})", short(s.name), s.unit),
                )
                .with(Series::new(
                    "data (OpenSim subject01)",
                    &cycle,
                    &s.values,
                    BLACK_C,
                    Dash::Points,
                ))
                .with(Series::new(
                    format!("5-harmonic fit, RMS {:.2} {}", rms, s.unit),
                    &dense,
                    &yfit,
                    BLUE_C,
                    Dash::Solid,
                ))
                .band("single support (right stance)", ss0, ss1)
                .x_range(0.0, 1.0),
            );
            fits.push(FitReport {
                signal: s.name.into(),
                unit: s.unit.into(),
                a0: fit.constant(),
                cos: fit.cos_coefficients().to_vec(),
                sin: fit.sin_coefficients().to_vec(),
                rms_error: rms,
                data_range: hi - lo,
                variance_fraction_5: v5,
                variance_fraction_below_6hz: v7,
            });
        }
        let n = panels.len();
        figs.push((
            Figure::new(group, title, panels)
                .columns(if n > 6 { 4 } else { 3 })
                .note("Data: OpenSim subject01_walk1 (one stride, 1.2317 s, treadmill), skeleton sign conventions (docs/conventions.md). \
                       Fit: least squares on {1, cos 2πkc, sin 2πkc}, k = 1..5 (the thesis's CurveParams) over one cycle."),
            "4.1 inputs".to_string(),
        ));
    }
    part.figures.extend(figs);
    part.csv(ctx, "normal_gait_inputs.csv", &data_cols)?;
    part.csv(ctx, "fourier_fits_dense.csv", &dense_cols)?;
    let json = serde_json::to_string_pretty(&fits).map_err(|e| e.to_string())?;
    part.write(ctx, "fourier_coefficients.json", &json)?;

    // Fig. 4.1: the knee over the stride, with the double-support phases shaded.
    let knee = &angles[6];
    let pct: Vec<f64> = cycle.iter().map(|c| 100.0 * c).collect();
    let ds1 = r.value("fig4_1_double_support_1_end")?;
    let ds2 = r.value("fig4_1_double_support_2_start")?;
    let p = Panel::new(
        "Knee flexion over one stride",
        "stride (%)",
        "knee flexion (deg)",
    )
    .with(Series::new(
        "knee flexion (data)",
        &pct,
        &knee.values,
        BLACK_C,
        Dash::Solid,
    ))
    .band("double support (this stride)", 0.0, 100.0 * ev.left_toe_off)
    .band(
        "double support",
        100.0 * ev.left_heel_strike,
        100.0 * ev.right_toe_off,
    )
    .vline(
        format!("thesis: end of 1st double support {ds1:.0} %"),
        ds1,
        RED_C,
    )
    .vline(
        format!("thesis: start of 2nd double support {ds2:.0} %"),
        ds2,
        BLUE_C,
    )
    .vline(
        "right toe-off (swing starts)",
        100.0 * ev.right_toe_off,
        GREY_C,
    )
    .x_range(0.0, 100.0);
    part.figures.push((
        Figure::new("fig4_1_knee_angle", "Fig. 4.1 — knee angle over one normal gait cycle", vec![p])
            .note("Shaded: double support of this stride (events from the ground reaction forces, data/README.md)."),
        "4.1".into(),
    ));

    let s = &mut part.summary;
    s.compare(r, "fig4_1_double_support_1_end", Some(100.0 * ev.left_toe_off), STUDY,
        "left toe-off of OpenSim subject01_walk1 (force-plate events); the thesis's data are Neumann's average")?;
    s.compare(
        r,
        "fig4_1_double_support_2_start",
        Some(100.0 * ev.left_heel_strike),
        STUDY,
        "left heel strike of subject01_walk1 (the thesis's caption says '50-50%', sic)",
    )?;
    s.compare(
        r,
        "appA_double_support_1_end",
        Some(ev.left_toe_off),
        STUDY,
        "cycle fraction of left toe-off (= s on the thesis's 1 s normalised cycle)",
    )?;
    s.compare(
        r,
        "appA_double_support_2_start",
        Some(ev.left_heel_strike),
        STUDY,
        "cycle fraction of left heel strike",
    )?;
    s.compare(
        r,
        "s411_fourier_terms",
        Some(THESIS_HARMONICS as f64),
        STUDY,
        "harmonics used (constant + 5 sin + 5 cos, as the code's CurveParams)",
    )?;
    // Winter's statement is about kinematics: the angle signals only.
    let kin = &fits[..angles.len()];
    let min7 = kin
        .iter()
        .map(|f| f.variance_fraction_below_6hz)
        .fold(f64::INFINITY, f64::min);
    let min5 = kin
        .iter()
        .map(|f| f.variance_fraction_5)
        .fold(f64::INFINITY, f64::min);
    let min5_all = fits
        .iter()
        .map(|f| f.variance_fraction_5)
        .fold(f64::INFINITY, f64::min);
    let worst5 = kin
        .iter()
        .min_by(|a, b| a.variance_fraction_5.total_cmp(&b.variance_fraction_5))
        .map(|f| f.signal.clone())
        .unwrap_or_default();
    s.compare(r, "s411_winter_power_fraction", Some(min7), STUDY,
        format!("smallest over our {} input angles of the variance (power without the mean) in harmonics 1–7 (≤ 5.7 Hz at 1.2317 s/cycle); \
                 the thesis's 5 harmonics capture at least {:.4} ({worst5}); small-range signals (trunk flexion, pelvic tilt: ~2° range) carry \
                 relatively more marker noise", angles.len(), min5))?;
    let winter = r.value("s411_winter_power_fraction")?;
    s.trend(
        "inputs: >99 % of the kinematic power below 6 Hz",
        "§4.1.1 (Winter): 'more than 99% of the power is contained in frequencies below 6 Hz', the reason for the five-term fit",
        Verdict::of(min7 >= winter),
        format!("smallest variance fraction in harmonics 1–7 over the angles ≥ {winter}"),
        format!(
            "variance captured below 6 Hz (harmonics 1–7): min {min7:.4} over the angles; by the 5-harmonic fit: min {min5:.4} ({worst5}) over the angles, {min5_all:.4} over angles and moments; \
             {} of {} angles reach {winter} with 5 harmonics",
            kin.iter().filter(|f| f.variance_fraction_5 >= winter).count(),
            kin.len()
        ),
        Mode::Thesis,
        STUDY,
    );
    s.notes.push(format!(
        "Inputs: one OpenSim stride (subject01_walk1, {:.4} s cycle, single support {:.3}–{:.3} of the cycle) replaces Neumann's and Winter's averages; \
         the thesis's model assumes a 1 s cycle with single support 0.1–0.5.",
        ev.cycle_time_s, ss0, ss1
    ));
    Ok(part)
}

fn short(name: &str) -> String {
    name.trim_start_matches("st_").replace('_', " ")
}
