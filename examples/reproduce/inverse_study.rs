//! The 10-DOF inverse-dynamics studies of thesis §4.2 and Appendix B (figs. 4.17, 4.18, the
//! dots of 4.20, B.1–B.3), run with `gait_dyn::gait::inverse`.

use crate::plot::{
    Dash, Figure, Panel, Series, BLACK_C, BLUE_C, CASE_COLORS, GREEN_C, GREY_C, PURPLE_C, RED_C,
};
use crate::summary::{monotone, Dir, Mode, Verdict};
use crate::{Ctx, Part};
use gait_dyn::gait::inverse::{
    CrutchMagnitude, InverseOptions, InverseStudy, Timing, TorqueSeries, THESIS_CRUTCH_COEFFICIENT,
};
use gait_dyn::gait::statics::{slip_limit, CrutchLoad, StaticPlanarModel};
use rayon::prelude::*;

fn ie(e: gait_dyn::gait::inverse::InverseError) -> String {
    e.to_string()
}

/// The subject's own timing (the inverse helper's default): figures and numbers.
pub fn run_data_timing(ctx: &Ctx) -> Result<Part, String> {
    run_mode(ctx, Timing::DataEvents)
}

/// The thesis's 1 s timing: numbers only (the figures are drawn for the data timing).
pub fn run_thesis_timing(ctx: &Ctx) -> Result<Part, String> {
    run_mode(ctx, Timing::Thesis)
}

fn joint(ts: &TorqueSeries, name: &str) -> Result<usize, String> {
    ts.joint(name)
        .ok_or_else(|| format!("inverse torques have no joint {name}"))
}

fn run_mode(ctx: &Ctx, timing: Timing) -> Result<Part, String> {
    let figures = timing == Timing::DataEvents;
    let study_name = match timing {
        Timing::DataEvents => "Inverse dynamics, 10 DOF, subject's timing (§4.2, App. B)",
        Timing::Thesis => "Inverse dynamics, 10 DOF, thesis timing (1 s cycle)",
    };
    let pre = match timing {
        Timing::DataEvents => "id",
        Timing::Thesis => "id_thesis_timing",
    };
    let r = &ctx.reference;
    let mut part = Part::default();
    let st = InverseStudy::with_options(InverseOptions {
        timing,
        ..Default::default()
    })
    .map_err(ie)?;
    let mass = st.body_mass();
    let l125 = r.value("fig4_20_load_125")?;
    let l250 = r.value("fig4_20_load_250")?;
    let deg12 = r.value("s42_id_crutch_angle")?.to_radians();
    let beta_code = r.value("code_c3_beta_angled")?;

    // The cases, in parallel: normal gait, fixed loads (vertical), CF needed at three angles.
    let normal = st.normal_gait_torques().map_err(ie)?;
    let loads = [l125, l250];
    let fixed: Vec<_> = loads
        .par_iter()
        .map(|&f| st.abductor_moment_with_crutch(CrutchMagnitude::FractionOfWeight(f), 0.0))
        .collect::<Result<_, _>>()
        .map_err(ie)?;
    let cf_betas = [0.0, beta_code, deg12];
    let cfs: Vec<_> = cf_betas
        .par_iter()
        .map(|&b| st.crutch_force_needed(b))
        .collect::<Result<_, _>>()
        .map_err(ie)?;
    // Fig. 4.20 dots: mean stance abductor moment on a grid of angles up to the slip limit.
    let mu = r.value("s421_friction_coefficient")?;
    let beta_max = slip_limit(mu).map_err(|e| e.to_string())?;
    let dot_angles: Vec<f64> = (0..=8).map(|i| beta_max * i as f64 / 8.0).collect();
    let dot_loads = [
        CrutchMagnitude::FractionOfWeight(l125),
        CrutchMagnitude::FractionOfWeight(l250),
        CrutchMagnitude::CoefficientTimesMass(THESIS_CRUTCH_COEFFICIENT),
    ];
    let grid: Vec<(usize, f64)> = (0..dot_loads.len())
        .flat_map(|k| dot_angles.iter().map(move |&b| (k, b)))
        .collect();
    let dots: Vec<f64> = grid
        .par_iter()
        .map(|&(k, b)| {
            st.abductor_moment_with_crutch(dot_loads[k], b)
                .map(|a| a.mean_nm_per_kg)
        })
        .collect::<Result<_, _>>()
        .map_err(ie)?;
    let work_none = st.work_per_step(&normal);
    let work_fixed: Vec<_> = fixed.iter().map(|a| st.work_per_step(&a.torques)).collect();

    let i_add = joint(&normal, "st_hip_add")?;
    let i_ank_add = joint(&normal, "st_ankle_add")?;
    let i_rot = joint(&normal, "st_hip_rot")?;
    let i_ank = joint(&normal, "st_ankle_flex")?;
    let i_knee = joint(&normal, "st_knee")?;
    let i_hip = joint(&normal, "st_hip_flex")?;
    let t = normal.t.clone();
    let mean = |v: &[f64]| {
        // Trapezoid time mean.
        let span = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
        let s: f64 = t
            .windows(2)
            .zip(v.windows(2))
            .map(|(a, b)| 0.5 * (a[1] - a[0]) * (b[0] + b[1]))
            .sum();
        if span > 0.0 {
            s / span
        } else {
            f64::NAN
        }
    };

    // ---- data files
    {
        let mut cols: Vec<(String, &str, Vec<f64>)> = vec![
            ("t".into(), "s", t.clone()),
            ("stance_cycle".into(), "", normal.cycle.clone()),
        ];
        for (j, n) in normal.joints.iter().enumerate() {
            cols.push((
                format!("{n}_model"),
                "N·m/kg",
                normal.torque_nm_per_kg[j].clone(),
            ));
            cols.push((
                format!("{n}_data"),
                "N·m/kg",
                normal.data_nm_per_kg[j].clone(),
            ));
            cols.push((format!("{n}_rate"), "rad/s", normal.velocity[j].clone()));
        }
        for (a, f) in fixed.iter().zip(loads) {
            cols.push((
                format!("st_hip_add_cf_{:.1}pct", 100.0 * f),
                "N·m/kg",
                a.stance_abductor_nm_per_kg.clone(),
            ));
        }
        for (c, b) in cfs.iter().zip(cf_betas) {
            cols.push((
                format!("crutch_force_needed_beta_{b:.4}"),
                "% BW",
                c.cf_percent_bw.clone(),
            ));
        }
        part.csv(ctx, &format!("{pre}_torques.csv"), &cols)?;
        let mut dcols: Vec<(String, &str, Vec<f64>)> =
            vec![("crutch_angle".into(), "rad", dot_angles.clone())];
        for (k, l) in dot_loads.iter().enumerate() {
            let name = match l {
                CrutchMagnitude::FractionOfWeight(f) => {
                    format!("mean_stance_abductor_cf_{:.1}pct_bw", 100.0 * f)
                }
                CrutchMagnitude::CoefficientTimesMass(c) => {
                    format!("mean_stance_abductor_cf_{c}_times_mass_N")
                }
                CrutchMagnitude::Newtons(n) => format!("mean_stance_abductor_cf_{n}N"),
            };
            dcols.push((
                name,
                "N·m/kg",
                dots[k * dot_angles.len()..(k + 1) * dot_angles.len()].to_vec(),
            ));
        }
        part.csv(ctx, &format!("{pre}_fig4_20_dots.csv"), &dcols)?;
        let json = serde_json::json!({
            "timing": timing.label(),
            "no_crutch": work_none,
            "vertical_crutch": loads.iter().zip(&work_fixed).map(|(f, w)| serde_json::json!({"load_fraction_bw": f, "work": w})).collect::<Vec<_>>(),
            "crutch_force_needed": cfs.iter().map(|c| serde_json::json!({"beta": c.beta, "mean_percent_bw": c.mean_percent_bw, "peak_percent_bw": c.peak_percent_bw, "pull_instants": c.pull_instants})).collect::<Vec<_>>(),
            "comparison_no_crutch": normal.comparison(),
        });
        part.write(
            ctx,
            &format!("{pre}_summary.json"),
            &serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?,
        )?;
    }

    // ---- numbers
    let s = &mut part.summary;
    let cf_v = &cfs[0];
    let cf_12 = &cfs[2];
    let cf_code = &cfs[1];
    s.compare(r, "ch5_crutch_load_vertical", Some(cf_v.mean_percent_bw / 100.0), study_name,
        format!("mean over single support of CF(t) that zeroes the stance abductor torque, vertical; peak {:.1} % BW; {} pull instants", cf_v.peak_percent_bw, cf_v.pull_instants.len()))?;
    s.compare(
        r,
        "ch5_crutch_load_12deg",
        Some(cf_12.mean_percent_bw / 100.0),
        study_name,
        format!(
            "the same at 12° = {deg12:.4} rad (text); at the code's {beta_code} rad: {:.1} % BW",
            cf_code.mean_percent_bw
        ),
    )?;
    for id in ["fig4_18_crutch_load_vertical", "fig4_18_crutch_load_12deg"] {
        s.compare(r, id, None, study_name,
            "not computed: '% of the hip abductor moment' for a force has no consistent unit (thesis-reference §2.2); the comparable pair is chapter 5's % BW (rows above)")?;
    }
    s.compare(r, "appB_work_ratio_no_crutch", Some(work_none.ratio_to_data), study_name,
        format!("model work Σ∫|τq̇| over single support / the data's moments on the same joint rates ({:.3} vs {:.3} J/kg); the thesis's 'literature' work has code quirks Q7–Q11", work_none.model_total_j_per_kg, work_none.data_total_j_per_kg))?;
    s.compare(
        r,
        "appB_work_ratio_12_5pct",
        Some(work_fixed[0].ratio_to_data),
        study_name,
        "the same with 12.5 % BW on a vertical crutch (data work without crutch)",
    )?;
    s.compare(
        r,
        "appB_work_ratio_25pct",
        Some(work_fixed[1].ratio_to_data),
        study_name,
        "the same with 25 % BW",
    )?;
    let ankle = |w: &gait_dyn::gait::inverse::WorkPerStep| -> (f64, f64) {
        let mut m = 0.0;
        let mut d = 0.0;
        for (j, n) in w.joints.iter().enumerate() {
            if n.starts_with("st_ankle") {
                m += w.model_joint_j[j] / mass;
                d += w.data_joint_j_per_kg[j];
            }
        }
        (m, d)
    };
    let (am, ad) = ankle(&work_none);
    s.compare(r, "appB_ankle_work_ratio", Some(am / ad), study_name,
        format!("stance ankle work (flexion + frontal) model / data: {am:.3} / {ad:.3} J/kg; no foot: the frontal ankle torque replaces the centre of pressure"))?;
    let add_mean = mean(&normal.torque_nm_per_kg[i_add]);
    let add_data = mean(&normal.data_nm_per_kg[i_add]);
    if timing == Timing::DataEvents {
        s.compare(
            r,
            "code_body_mass",
            Some(mass),
            study_name,
            "total mass of the thesis skeleton (urdf/gait_skeleton.urdf parameters)",
        )?;
        s.compare(
            r,
            "code_crutch_force",
            Some(
                CrutchMagnitude::CoefficientTimesMass(THESIS_CRUTCH_COEFFICIENT)
                    .newtons(mass, st.gravity()),
            ),
            study_name,
            "1.5 × body mass (the code's 1.5 nBW, quirk Q2)",
        )?;
        s.compare(
            r,
            "code_crutch_force_pct_bw",
            Some(
                CrutchMagnitude::CoefficientTimesMass(THESIS_CRUTCH_COEFFICIENT)
                    .newtons(mass, st.gravity())
                    / st.body_weight(),
            ),
            study_name,
            "the same / (m·g)",
        )?;
    }

    // ---- trends
    let f_add: Vec<f64> = fixed.iter().map(|a| a.mean_nm_per_kg).collect();
    let mode = if figures {
        Mode::SubjectTiming
    } else {
        Mode::Thesis
    };
    // ID is deterministic: values equal to rounding (1e-9 relative) are "no difference".
    let eps = |v: f64| 1e-9 * v.abs().max(1e-9);
    let (v, crit) = monotone(&[add_mean, f_add[0], f_add[1]], Dir::Down, eps(add_mean));
    s.trend(
        "more crutch load → smaller stance abductor moment (ID)",
        "App. B.2: 'As the crutch load increases, the hip abductor moment predicted decreases'",
        v,
        format!("mean stance abductor moment: {crit}"),
        format!(
            "{add_mean:.3} / {:.3} / {:.3} N·m/kg at 0 / 12.5 / 25 % BW",
            f_add[0], f_add[1]
        ),
        mode,
        study_name,
    );
    s.trend("an angled crutch needs less load (ID, fig. 4.18)", "fig. 4.18, abstract: less load 'if the crutch is used at an angle' (50 %→30 %; ch. 5: 40 %→30 % BW)",
        Verdict::of(cf_code.mean_percent_bw < cf_v.mean_percent_bw && cf_12.mean_percent_bw < cf_v.mean_percent_bw),
        "mean CF for zero abductor moment lower at 0.2 rad and at 12° than vertical",
        format!("{:.1} / {:.1} / {:.1} % BW (vertical / {beta_code} rad / 12°), ratio {:.2} (thesis ch. 5: {:.2})",
            cf_v.mean_percent_bw, cf_code.mean_percent_bw, cf_12.mean_percent_bw, cf_12.mean_percent_bw / cf_v.mean_percent_bw,
            r.value("ch5_crutch_load_12deg")? / r.value("ch5_crutch_load_vertical")?), mode, study_name);
    s.trend(
        "12.5 % and 25 % BW are not enough to compensate fully (ID)",
        "§4.2.1: 'not enough of a load to fully compensate for paralyzed hip abductors'",
        Verdict::of(f_add[1] > eps(add_mean)),
        "mean stance abductor moment left with 25 % BW > 0",
        format!(
            "{:.3} / {:.3} N·m/kg left (12.5 / 25 % BW)",
            f_add[0], f_add[1]
        ),
        mode,
        study_name,
    );
    let rot0 = &normal.torque_nm_per_kg[i_rot];
    let rot25 = &fixed[1].torques.torque_nm_per_kg[i_rot];
    let peak = rot0.iter().fold(0.0_f64, |p, v| p.max(v.abs()));
    let dmax = rot0
        .iter()
        .zip(rot25)
        .fold(0.0_f64, |p, (a, b)| p.max((a - b).abs()));
    s.trend(
        "the crutch does not change the hip rotation torque (ID)",
        "App. B.3: 'The crutch also has no effect on the predicted hip rotation torque'",
        Verdict::of(dmax <= 0.1 * peak),
        "largest change with 25 % BW ≤ 10 % of the torque's peak",
        format!("{dmax:.4} vs peak {peak:.4} N·m/kg"),
        mode,
        study_name,
    );
    let w0 = work_none.model_total_j;
    let w25 = work_fixed[1].model_total_j;
    let w125 = work_fixed[0].model_total_j;
    let (vm, _) = monotone(&[w0, w125, w25], Dir::Up, eps(w0));
    let slight = vm == Verdict::Holds && (w25 - w0) / w0 <= 0.10;
    s.trend("vertical crutch load → slight increase of work (ID)", "§4.2.2: 'slight, nearly negligible, increase' (App. B prints ratios that fall: 3.00 → 2.99 → 2.96)",
        if vm == Verdict::NoDifference { vm } else { Verdict::of(slight) },
        "monotonic increase 0 → 12.5 → 25 % BW, total ≤ +10 % ('slight')",
        format!("{w0:.1} / {w125:.1} / {w25:.1} J ({:+.1} %)", 100.0 * (w25 - w0) / w0), mode, study_name);
    let corr = normal
        .comparison()
        .get(i_add)
        .map_or(f64::NAN, |c| c.correlation);
    s.trend(
        "normal-gait abductor moment within the normal range (ID, fig. 4.17)",
        "fig. 4.17: 'within the range of what is considered normal'",
        Verdict::of((add_mean - add_data).abs() <= 0.3 * add_data.abs() && corr >= 0.7),
        "stance mean within ±30 % of the data's and shape correlation ≥ 0.7",
        format!("mean {add_mean:.3} vs data {add_data:.3} N·m/kg, correlation {corr:.2}"),
        mode,
        study_name,
    );

    if !figures {
        part.summary.notes.push("Inverse dynamics with the thesis's timing (1 s cycle, stance at t + 0.1, swing at t + 0.6 from the right leg): numbers only; the ID figures use the subject's own events.".into());
        return Ok(part);
    }
    part.summary.notes.push("Inverse dynamics: the 12-joint tree (RNEA) driven by the OpenSim stride, the subject's own single support (0.41 s), crutch loads as % of m·g (docs/inverse-dynamics.md lists the departures: no shared ψ1, the tree's generalized forces instead of the hand-written RHS, rigid torso).".into());

    // ---- fig. 4.17
    // OpenSim's own hip_adduction_r coordinate moment (+ abductor after the sign flip), raw
    // samples in single support: the curve the "data" line is mapped from, to show the mapping.
    let gait = gait_dyn::gait::data::NormalGait::embedded().map_err(|e| e.to_string())?;
    let ev = gait.events;
    let t_ss0 = ev.time_of_cycle(ev.left_toe_off);
    let raw_add: Vec<(f64, f64)> = gait
        .time()
        .iter()
        .zip(
            gait.moment_column("hip_adduction_r")
                .ok_or("no hip_adduction_r moment column")?,
        )
        .map(|(&ts, m)| (ts - t_ss0, -m))
        .filter(|(t, _)| (0.0..=ev.single_support_s() + 1e-9).contains(t))
        .collect();
    let raw_mean = raw_add.iter().map(|p| p.1).sum::<f64>() / raw_add.len().max(1) as f64;
    let xl = "time from start of single support (s)";
    let cmp_panel = |title: &str, y: &str, j: usize| -> Panel {
        Panel::new(title, xl, y)
            .with(Series::new(
                "data: OpenSim ID of the same stride, its whole hip (ankle) moment mapped to this skeleton joint's axis",
                &t,
                &normal.data_nm_per_kg[j],
                BLACK_C,
                Dash::Solid,
            ))
            .with(Series::new(
                "10-DOF model, no crutch",
                &t,
                &normal.torque_nm_per_kg[j],
                BLUE_C,
                Dash::Dashed,
            ))
            .hline("zero", 0.0, GREY_C)
    };
    part.figures.push((
        Figure::new("fig4_17_frontal_torques", "Fig. 4.17 — frontal-plane torques of normal gait: model (inverse dynamics) vs data",
            vec![cmp_panel("(a) stance ankle inversion/eversion (+ shank tilts outward)", "torque (N·m/kg)", i_ank_add),
                 cmp_panel("(b) stance hip abduction (+ abductor)", "torque (N·m/kg)", i_add).with(Series::from_points(
                     "OpenSim's hip_adduction_r coordinate moment, sign flipped (60 Hz samples)", raw_add, GREY_C, Dash::Points))])
            .note(format!("Mean stance abductor: model {add_mean:.3}, data mapped to st_hip_add {add_data:.3}, OpenSim's hip_adduction_r coordinate moment {raw_mean:.3} N·m/kg (the mapping projects OpenSim's whole hip moment vector, flexion and rotation included, on the skeleton's axes: docs/conventions.md). The model has no foot: its frontal ankle torque stands in for the centre of pressure.")),
        "4.17".into(),
    ));
    part.summary.conventions.push(crate::summary::Convention {
        choice: "fig. 4.17's and App. B's 'data': OpenSim's whole hip moment vector (flexion, adduction, rotation) mapped by virtual power onto the skeleton's st_hip_add axis".into(),
        alternative: "OpenSim's hip_adduction_r coordinate moment as it stands (its own axis)".into(),
        effect: format!("stance mean abductor moment of the data {add_data:.3} → {raw_mean:.3} N·m/kg (the model's: {add_mean:.3})"),
    });
    // ---- fig. 4.18
    let mut p18 = Panel::new(
        "crutch load that replaces paralysed stance abductors",
        xl,
        "crutch force (% BW)",
    )
    .hline(
        format!(
            "thesis ch. 5: {:.0} % BW vertical (mean)",
            100.0 * r.value("ch5_crutch_load_vertical")?
        ),
        100.0 * r.value("ch5_crutch_load_vertical")?,
        BLUE_C,
    )
    .hline(
        format!(
            "thesis ch. 5: {:.0} % BW at 12° (mean)",
            100.0 * r.value("ch5_crutch_load_12deg")?
        ),
        100.0 * r.value("ch5_crutch_load_12deg")?,
        RED_C,
    );
    for (i, (c, name)) in cfs
        .iter()
        .zip(["vertical", "0.2 rad (code)", "12° (text)"])
        .enumerate()
    {
        p18 = p18.with(Series::new(
            format!("{name}: mean {:.1} % BW", c.mean_percent_bw),
            &c.t,
            &c.cf_percent_bw,
            [BLUE_C, RED_C, GREEN_C][i],
            [Dash::Dashed, Dash::Chain, Dash::Dotted][i],
        ));
    }
    part.figures.push((Figure::new("fig4_18_crutch_force_needed", "Fig. 4.18 — crutch force needed for normal kinematics with paralysed hip abductors (10-DOF inverse dynamics)", vec![p18])
        .note("CF(t) solves τ_st_hip_add = 0 at each instant (the code's C-3); the crutch pushes at the swing-side shoulder along (0, −sin β, cos β)."), "4.18".into()));
    // ---- fig. 4.20 with the ID dots
    let sm = StaticPlanarModel::thesis();
    // Lines end at the slip limit; the range beyond it is shaded as invalid.
    let line: Vec<f64> = (0..=60)
        .map(|i| 0.6 * i as f64 / 60.0)
        .filter(|&b| b <= beta_max)
        .collect();
    let mut p20 = Panel::new(
        "static lines and 10-DOF inverse-dynamics means (dots)",
        "crutch angle β from vertical (rad)",
        "stance hip abductor moment (N·m/kg)",
    );
    let styles = [
        (BLACK_C, Dash::Solid),
        (BLUE_C, Dash::Dashed),
        (RED_C, Dash::Dotted),
    ];
    for (k, f) in [0.0, l125, l250].iter().enumerate() {
        let y: Vec<f64> = line
            .iter()
            .map(|&b| sm.abductor_moment_per_kg(CrutchLoad::angled(*f, b)))
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?;
        p20 = p20.with(Series::new(
            format!("static model, {:.1} % BW", 100.0 * f),
            &line,
            &y,
            styles[k].0,
            styles[k].1,
        ));
    }
    p20 = p20.with(Series::from_points(
        format!("10-DOF ID, no crutch (mean {add_mean:.3})"),
        vec![(0.0, add_mean)],
        BLACK_C,
        Dash::Points,
    ));
    for (k, l) in dot_loads.iter().enumerate() {
        let name = match l {
            CrutchMagnitude::FractionOfWeight(f) => format!("10-DOF ID, {:.1} % BW", 100.0 * f),
            CrutchMagnitude::CoefficientTimesMass(c) => format!(
                "10-DOF ID, code's {c}·m N ({:.2} % BW)",
                100.0 * c / st.gravity()
            ),
            CrutchMagnitude::Newtons(n) => format!("10-DOF ID, {n} N"),
        };
        let pts: Vec<(f64, f64)> = dot_angles
            .iter()
            .copied()
            .zip(
                dots[k * dot_angles.len()..(k + 1) * dot_angles.len()]
                    .iter()
                    .copied(),
            )
            .collect();
        p20 = p20.with(Series::from_points(
            name,
            pts,
            CASE_COLORS[[0, 1, 2][k]],
            Dash::Points,
        ));
    }
    p20 = p20
        .hline("zero", 0.0, GREY_C)
        .vline(format!("slip limit {beta_max:.3} rad"), beta_max, PURPLE_C)
        .band(
            "beyond the slip limit: the crutch tip slides (physically invalid)",
            beta_max,
            0.5,
        )
        .x_range(0.0, 0.5)
        .mark(
            format!(
                "thesis: {} N·m/kg (static, no crutch)",
                r.value("fig4_20_no_crutch_moment")?
            ),
            0.0,
            r.value("fig4_20_no_crutch_moment")?,
        );
    part.figures.push((Figure::new("fig4_20_static_and_inverse", "Fig. 4.20 — hip abductor moment vs crutch angle: static model (lines) and 10-DOF inverse dynamics (dots)", vec![p20])
        .note("Dots: mean stance abductor moment (M3x) over single support with a constant crutch load. The dynamic models' crutch acts L3 = 0.171 m lateral to the stance hip, the static model's 0.350 m (quirk Q25)."), "4.20".into()));

    // ---- B.1–B.3
    let cases: Vec<(&str, &TorqueSeries, Dash, plotters::style::RGBColor)> = vec![
        ("no crutch", &normal, Dash::Dashed, BLUE_C),
        (
            "12.5 % BW vertical crutch",
            &fixed[0].torques,
            Dash::Dotted,
            RED_C,
        ),
        (
            "25 % BW vertical crutch",
            &fixed[1].torques,
            Dash::Chain,
            GREEN_C,
        ),
    ];
    let tp = |title: &str, j: usize, power: bool| -> Panel {
        let y = if power {
            "power (W/kg)"
        } else {
            "torque (N·m/kg)"
        };
        let val = |ts: &TorqueSeries, model: bool| -> Vec<f64> {
            let src = if model {
                &ts.torque_nm_per_kg[j]
            } else {
                &ts.data_nm_per_kg[j]
            };
            if power {
                src.iter()
                    .zip(&ts.velocity[j])
                    .map(|(a, b)| a * b)
                    .collect()
            } else {
                src.clone()
            }
        };
        let mut p = Panel::new(title, xl, y).with(Series::new(
            "data (OpenSim ID)",
            &t,
            &val(&normal, false),
            BLACK_C,
            Dash::Solid,
        ));
        for (n, ts, d, c) in &cases {
            p = p.with(Series::new(*n, &ts.t, &val(ts, true), *c, *d));
        }
        p.hline("zero", 0.0, GREY_C)
    };
    part.figures.push((Figure::new("figB_1_sagittal_torques_powers", "Fig. B.1 — sagittal joint torques and powers, stance leg (10-DOF inverse dynamics)",
        vec![tp("(a) ankle flexion torque (+ shank forward)", i_ank, false), tp("(b) ankle flexion power", i_ank, true),
             tp("(c) knee torque (st_knee, + extension)", i_knee, false), tp("(d) knee power", i_knee, true),
             tp("(e) hip flexion torque (st_hip_flex)", i_hip, false), tp("(f) hip flexion power", i_hip, true)]).columns(2)
        .note("Skeleton joint conventions (docs/conventions.md). Data: OpenSim ID of the same stride mapped to the skeleton's joints."), "B.1".into()));
    part.figures.push((
        Figure::new(
            "figB_2_frontal_torques_powers",
            "Fig. B.2 — frontal joint torques and powers, stance leg (10-DOF inverse dynamics)",
            vec![
                tp("(a) ankle inversion/eversion torque", i_ank_add, false),
                tp("(b) ankle frontal power", i_ank_add, true),
                tp("(c) hip abduction torque (+ abductor)", i_add, false),
                tp("(d) hip abduction power", i_add, true),
            ],
        )
        .columns(2)
        .note(format!(
            "Stance ankle work model/data: {:.1}× (thesis: 20×).",
            am / ad
        )),
        "B.2".into(),
    ));
    part.figures.push((Figure::new("figB_3_horizontal_torques_powers", "Fig. B.3 — hip rotation torque and power, stance leg (10-DOF inverse dynamics)",
        vec![tp("(a) hip rotation torque", i_rot, false), tp("(b) hip rotation power", i_rot, true)])
        .note(format!("Work per step, model / data: {:.2} (no crutch), {:.2} (12.5 % BW), {:.2} (25 % BW); thesis 3, 2.99, 2.96.",
            work_none.ratio_to_data, work_fixed[0].ratio_to_data, work_fixed[1].ratio_to_data)), "B.3".into()));
    Ok(part)
}
