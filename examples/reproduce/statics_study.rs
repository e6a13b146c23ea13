//! The static planar model (thesis §1.1.2, §4.2.1, eq. 4.1, fig. 4.20): the hip abductor
//! moment against crutch angle for no crutch, 12.5 % and 25 % BW, the slip limit, and the
//! chapter-1 cane number.

use crate::plot::{Dash, Figure, Panel, Series, BLACK_C, BLUE_C, GREY_C, PURPLE_C, RED_C};
use crate::summary::{Mode, Verdict};
use crate::{Ctx, Part};
use gait_dyn::gait::statics::{figure_4_20_angles, slip_limit, CrutchLoad, StaticPlanarModel};

const STUDY: &str = "Static planar model (§4.2.1, fig. 4.20)";

/// Thesis's friction coefficient for the slip limit (§4.2.1).
fn mu(ctx: &Ctx) -> Result<f64, String> {
    ctx.reference.value("s421_friction_coefficient")
}

/// Run the study.
pub fn run(ctx: &Ctx) -> Result<Part, String> {
    let e = |x: gait_dyn::gait::statics::StaticsError| x.to_string();
    let r = &ctx.reference;
    let mut part = Part::default();
    // The model's distances come from the thesis (statics::StaticPlanarModel::thesis); check them
    // against the reference file so a typo on either side shows.
    let m = StaticPlanarModel::thesis();
    for (id, ours) in [
        ("s421_D1", m.d1 * 100.0),
        ("s421_D2", m.d2 * 100.0),
        ("s421_D3", m.d3 * 100.0),
        ("s421_D4", m.d4 * 100.0),
        ("s421_body_mass", m.body_mass),
        ("s1_supported_weight_fraction", m.supported_weight_fraction),
    ] {
        part.summary.compare(
            r,
            id,
            Some(ours),
            STUDY,
            "parameter of gait_dyn::gait::statics (input, not a result)",
        )?;
    }

    let none = m.abductor_moment_per_kg(CrutchLoad::none()).map_err(e)?;
    part.summary.compare(
        r,
        "fig4_20_no_crutch_moment",
        Some(none),
        STUDY,
        "eq. 4.1 with CF = 0: (5/6)·g·D2; the thesis rounds to 2 digits",
    )?;
    let cane_load = r.value("s1_cane_load")?;
    let reduction = m
        .moment_reduction(CrutchLoad::vertical(cane_load))
        .map_err(e)?;
    part.summary.compare(
        r,
        "s1_cane_abductor_moment_reduction",
        Some(reduction),
        STUDY,
        "eq. 1.2 with a vertical cane at the fig. 4.19 lever arm D2 + D3 = 35.0 cm; the thesis says 'almost 50 %'",
    )?;
    let mu = mu(ctx)?;
    let beta_max = slip_limit(mu).map_err(e)?;
    part.summary.compare(
        r,
        "s421_slip_angle_rad",
        Some(beta_max),
        STUDY,
        "atan(μ) for a two-force crutch; the thesis truncates",
    )?;
    part.summary.compare(
        r,
        "s421_slip_angle_deg",
        Some(beta_max.to_degrees()),
        STUDY,
        "atan(0.5) = 26.57°; the thesis truncates to 26.5°",
    )?;

    // The figure: 0 … 0.6 rad (the x range is not stated; this covers the slip limit and the
    // ID case angles 0.2, 0.4 rad).
    let angles = figure_4_20_angles(0.6, 61).map_err(e)?;
    let lines = m.figure_4_20(&angles).map_err(e)?;
    let deg: Vec<f64> = angles.iter().map(|a| a.to_degrees()).collect();
    let mut cols: Vec<(String, &str, Vec<f64>)> = vec![
        ("crutch_angle".into(), "rad", angles.clone()),
        ("crutch_angle_deg".into(), "deg", deg.clone()),
    ];
    for l in &lines {
        cols.push((
            format!("abductor_moment_cf_{:.1}pct_bw", 100.0 * l.load_fraction),
            "N·m/kg",
            l.moment_per_kg.clone(),
        ));
    }
    part.csv(ctx, "fig4_20_static_abductor_moment.csv", &cols)?;

    let l125 = r.value("fig4_20_load_125")?;
    let l250 = r.value("fig4_20_load_250")?;
    let styles = [
        (BLACK_C, Dash::Solid),
        (BLUE_C, Dash::Dashed),
        (RED_C, Dash::Dotted),
    ];
    let mut panel = Panel::new(
        "Static planar model, eq. 4.1",
        "crutch angle β from vertical (rad)",
        "hip abductor moment (N·m/kg)",
    );
    // Lines end at the slip limit: beyond it the crutch tip slides (shaded, no line).
    let n_valid = angles.iter().filter(|&&a| a <= beta_max).count();
    let x_max = 0.5;
    for (l, (c, d)) in lines.iter().zip(styles) {
        let name = if l.load_fraction == 0.0 {
            "no crutch".to_string()
        } else {
            format!("crutch {:.1} % BW", 100.0 * l.load_fraction)
        };
        panel = panel.with(Series::new(
            name,
            &angles[..n_valid],
            &l.moment_per_kg[..n_valid],
            c,
            d,
        ));
    }
    let invalid = "beyond the slip limit: the crutch tip slides (physically invalid)";
    panel = panel
        .hline("zero moment (full compensation)", 0.0, GREY_C)
        .vline(
            format!(
                "slip limit atan μ = {beta_max:.3} rad (μ = {mu}; thesis: {} rad)",
                fmt(r.value("s421_slip_angle_rad")?)
            ),
            beta_max,
            PURPLE_C,
        )
        .band(invalid, beta_max, x_max)
        .x_range(0.0, x_max)
        .mark(
            format!(
                "thesis: {} N·m/kg without crutch",
                fmt(r.value("fig4_20_no_crutch_moment")?)
            ),
            0.0,
            r.value("fig4_20_no_crutch_moment")?,
        );
    // Load for zero abductor moment against angle: a second panel, the quantity the ID model's
    // fig. 4.18 asks for (here from statics).
    let comp: Vec<f64> = angles
        .iter()
        .map(|&b| m.full_compensation_load_fraction(b).map(|f| 100.0 * f))
        .collect::<Result<_, _>>()
        .map_err(e)?;
    let panel2 = Panel::new(
        "Crutch load that cancels the abductor moment",
        "crutch angle β from vertical (rad)",
        "crutch load (% BW)",
    )
    .with(Series::new(
        "static model: zero abductor moment",
        &angles[..n_valid],
        &comp[..n_valid],
        BLACK_C,
        Dash::Solid,
    ))
    .hline(
        format!("{:.1} % BW (fig. 4.20's lighter crutch)", 100.0 * l125),
        100.0 * l125,
        BLUE_C,
    )
    .hline(
        format!("{:.0} % BW (fig. 4.20's heavier crutch)", 100.0 * l250),
        100.0 * l250,
        RED_C,
    )
    .vline(format!("slip limit {beta_max:.3} rad"), beta_max, PURPLE_C)
    .band(invalid, beta_max, x_max)
    .x_range(0.0, x_max);
    part.csv(
        ctx,
        "static_full_compensation_load.csv",
        &[
            ("crutch_angle".into(), "rad", angles.clone()),
            ("load_for_zero_abductor_moment".into(), "% BW", comp.clone()),
        ],
    )?;
    let v0 = 100.0 * m.full_compensation_load_fraction(0.0).map_err(e)?;
    let v12 = 100.0 * m.full_compensation_load_fraction(0.2).map_err(e)?;
    part.figures.push((
        Figure::new(
            "fig4_20_static_abductor_moment",
            "Fig. 4.20 — hip abductor moment vs crutch angle (static planar model)",
            vec![panel, panel2],
        )
        .note(format!(
            "D1 = {} cm, D2 = {} cm, D3 = {} cm, D4 = {} cm, 5/6 BW above the stance hip. Negative = the crutch over-compensates. \
             Zero moment needs {v0:.1} % BW vertical, {v12:.1} % BW at 0.2 rad. The thesis's ID dots of fig. 4.20 are drawn with these lines in fig4_20_static_and_inverse (inverse study). Lines stop at the slip limit; the CSV has the whole 0–0.6 rad grid.",
            fmt(m.d1 * 100.0), fmt(m.d2 * 100.0), fmt(m.d3 * 100.0), fmt(m.d4 * 100.0)
        )),
        "4.20".into(),
    ));

    // Trends, computed on the lines.
    let dec_load = (0..angles.len())
        .filter(|&i| angles[i] <= beta_max)
        .all(|i| {
            lines[0].moment_per_kg[i] > lines[1].moment_per_kg[i]
                && lines[1].moment_per_kg[i] > lines[2].moment_per_kg[i]
        });
    let within_slip: Vec<usize> = (0..angles.len())
        .filter(|&i| angles[i] <= beta_max)
        .collect();
    let dec_angle = lines[1..].iter().all(|l| {
        within_slip
            .windows(2)
            .all(|w| l.moment_per_kg[w[1]] < l.moment_per_kg[w[0]])
    });
    part.summary.trend(
        "static: more crutch load → less abductor moment",
        "fig. 4.20: the 12.5 % and 25 % BW lines lie below the no-crutch line",
        Verdict::of(dec_load),
        "at every angle up to the slip limit: no crutch > 12.5 % > 25 % BW",
        format!(
            "at β = 0: {:.3} / {:.3} / {:.3} N·m/kg for 0 / {:.1} / {:.0} % BW",
            lines[0].moment_per_kg[0],
            lines[1].moment_per_kg[0],
            lines[2].moment_per_kg[0],
            100.0 * l125,
            100.0 * l250
        ),
        Mode::Thesis,
        STUDY,
    );
    let i12 = angles
        .iter()
        .position(|&a| a >= 0.2 - 1e-9)
        .ok_or("no 0.2 rad sample")?;
    part.summary.trend(
        "static: angling the crutch → less abductor moment",
        "fig. 4.20: the crutch lines fall with the angle (wide stance helps)",
        Verdict::of(dec_angle),
        format!("both crutch lines fall at every step of the angle grid up to the slip limit {beta_max:.3} rad"),
        format!(
            "12.5 % BW: {:.3} N·m/kg at 0 rad → {:.3} at 0.2 rad",
            lines[1].moment_per_kg[0], lines[1].moment_per_kg[i12]
        ),
        Mode::Thesis,
        STUDY,
    );
    let half = (0.45..=0.55).contains(&reduction);
    part.summary.trend(
        "static: 10 % BW cane ≈ halves the abductor moment",
        "§1.1.2: 'almost a 50% reduction'",
        Verdict::of(half),
        "reduction in the band 45–55 %",
        format!("reduction {:.1} %", 100.0 * reduction),
        Mode::Thesis,
        STUDY,
    );
    // The thesis says "not enough to compensate fully" of the ID model (§4.2.1): the static
    // model's answer is a number in details.md, not a verdict on that claim.
    part.summary.notes.push(format!(
        "Static model, vertical crutch: 12.5 % BW leaves {:.3} N·m/kg of abductor moment, 25 % BW gives {:.3} N·m/kg (negative = over-compensation); \
         the thesis's \"not enough to compensate fully\" is said of the ID model and judged there.",
        lines[1].moment_per_kg[0], lines[2].moment_per_kg[0]
    ));
    part.summary.notes.push(
        "Static model: the thesis's \"D2 + D3 is 53.9 cm\" is read as D4 = 53.9 cm (D2 + D3 = 35.0 cm); \
         with it 25 % BW over-compensates (gait_dyn::gait::statics docs)."
            .into(),
    );
    Ok(part)
}

fn fmt(v: f64) -> String {
    crate::summary::fmt_num(v)
}
