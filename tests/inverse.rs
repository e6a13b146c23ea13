//! Physics checks of `gait::inverse`: ID torques drive forward dynamics back to the input
//! kinematics, the solved crutch force zeroes the stance abductor, the crutch's contribution is
//! `JᵀF` (against finite differences of the shoulder position), the static limit, finiteness.

use gait_dyn::algorithms::{aba_ext, forward_kinematics, rnea, rnea_ext, ExternalForce};
use gait_dyn::gait::data::NormalGait;
use gait_dyn::gait::inverse::{
    CrutchMagnitude, InverseError, InverseOptions, InverseStudy, Timing, THESIS_ANGLED_BETA,
};
use gait_dyn::gait::statics::{self, StaticPlanarModel};
use gait_dyn::model::Model;
use gait_dyn::model::STANDARD_GRAVITY;
use nalgebra::{DVector, Vector3};

type R = Result<(), Box<dyn std::error::Error>>;

fn pelvis_inertia_study(timing: Timing) -> Result<InverseStudy, InverseError> {
    let model = Model::from_urdf(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/urdf/gait_skeleton_pelvis_inertia.urdf"
    ))?;
    InverseStudy::new(
        model,
        NormalGait::embedded()?,
        InverseOptions {
            timing,
            samples: 11,
            ..Default::default()
        },
    )
}

/// RK4 of `q̈ = ABA(q, q̇, τ(t), F(t))` from the input state at `t0`; returns the state error
/// (max |Δq|, max |Δq̇|) against the input kinematics at `t0 + n·h`.
fn replay(
    study: &InverseStudy,
    t0: f64,
    h: f64,
    n: usize,
    beta: Option<f64>,
) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let model = study.model();
    let mut data = model.data();
    let s0 = study.kinematics_at(t0)?;
    let nv = model.nv();
    let mut q = DVector::from_vec(s0.q);
    let mut v = DVector::from_vec(s0.v);
    // Torques and crutch force along the input trajectory at time t (not at the state).
    let drive = |t: f64| -> Result<(DVector<f64>, Vec<ExternalForce>), InverseError> {
        match beta {
            None => Ok((study.torques_at(t, 0.0, 0.0)?, vec![])),
            Some(b) => {
                let cf = study.crutch_force_at(t, b)?;
                Ok((study.torques_at(t, cf, b)?, vec![study.crutch_force(cf, b)]))
            }
        }
    };
    let mut accel = |t: f64,
                     q: &DVector<f64>,
                     v: &DVector<f64>|
     -> Result<DVector<f64>, Box<dyn std::error::Error>> {
        let (tau, f) = drive(t)?;
        Ok(DVector::from_column_slice(aba_ext(
            model,
            &mut data,
            q.as_slice(),
            v.as_slice(),
            tau.as_slice(),
            &f,
        )?))
    };
    let mut t = t0;
    for _ in 0..n {
        let k1v = accel(t, &q, &v)?;
        let k1q = v.clone();
        let q2 = &q + &k1q * (h / 2.0);
        let v2 = &v + &k1v * (h / 2.0);
        let k2v = accel(t + h / 2.0, &q2, &v2)?;
        let k2q = v2.clone();
        let q3 = &q + &k2q * (h / 2.0);
        let v3 = &v + &k2v * (h / 2.0);
        let k3v = accel(t + h / 2.0, &q3, &v3)?;
        let k3q = v3.clone();
        let q4 = &q + &k3q * h;
        let v4 = &v + &k3v * h;
        let k4v = accel(t + h, &q4, &v4)?;
        let k4q = v4.clone();
        q += (&k1q + &k2q * 2.0 + &k3q * 2.0 + &k4q) * (h / 6.0);
        v += (&k1v + &k2v * 2.0 + &k3v * 2.0 + &k4v) * (h / 6.0);
        t += h;
    }
    let s1 = study.kinematics_at(t)?;
    let mut eq: f64 = 0.0;
    let mut ev: f64 = 0.0;
    for i in 0..nv {
        eq = eq.max((q[i] - s1.q[i]).abs());
        ev = ev.max((v[i] - s1.v[i]).abs());
    }
    Ok((eq, ev))
}

#[test]
fn id_torques_fed_to_forward_dynamics_reproduce_the_kinematics() -> R {
    // Pelvis with rotational inertia: the full tree is regular (design note).
    for timing in [Timing::DataEvents, Timing::Thesis] {
        let study = pelvis_inertia_study(timing)?;
        let (eq, ev) = replay(&study, 0.1, 1e-3, 30, None)?;
        eprintln!("{timing:?}: replay |Δq| = {eq:e} rad, |Δq̇| = {ev:e} rad/s");
        // RK4 with h = 1 ms over 30 ms: truncation far below these tolerances; a wrong sign or
        // a missing term in the torques would be off by orders of magnitude more.
        assert!(eq < 1e-8, "{timing:?}: |Δq| = {eq:e} rad");
        assert!(ev < 1e-6, "{timing:?}: |Δq̇| = {ev:e} rad/s");
    }
    Ok(())
}

#[test]
fn paralysed_abductor_with_solved_crutch_force_reproduces_the_kinematics() -> R {
    let study = pelvis_inertia_study(Timing::DataEvents)?;
    let (eq, ev) = replay(&study, 0.2, 1e-3, 30, Some(THESIS_ANGLED_BETA))?;
    eprintln!("crutch replay |Δq| = {eq:e} rad, |Δq̇| = {ev:e} rad/s");
    assert!(eq < 1e-8, "|Δq| = {eq:e} rad");
    assert!(ev < 1e-6, "|Δq̇| = {ev:e} rad/s");
    Ok(())
}

#[test]
fn solved_crutch_force_zeroes_the_stance_abductor() -> R {
    let study = InverseStudy::thesis()?;
    let model = study.model();
    let add = model.joint_index("st_hip_add")?;
    let mut data = model.data();
    for beta in [0.0, THESIS_ANGLED_BETA, 0.4] {
        let cf = study.crutch_force_needed(beta)?;
        for (i, &t) in cf.t.iter().enumerate() {
            let s = study.kinematics_at(t)?;
            let f = [study.crutch_force(cf.cf_newton[i], beta)];
            let tau = rnea_ext(model, &mut data, &s.q, &s.v, &s.a, &f)?;
            assert!(
                tau[add].abs() < 1e-9,
                "β = {beta}, t = {t}: τ_add = {:e}",
                tau[add]
            );
            // The series' torques are the engine's with that force, every joint.
            for (j, tau_j) in tau.iter().enumerate() {
                let d = (tau_j - cf.torques.torque_nm[j][i]).abs();
                assert!(d < 1e-9, "joint {j} t = {t}: {d:e}");
            }
        }
    }
    Ok(())
}

#[test]
fn crutch_contribution_is_j_transpose_f_by_finite_differences() -> R {
    let study = InverseStudy::thesis()?;
    let model = study.model();
    let shoulder = model.frame_id("shoulder")?;
    let mut data = model.data();
    let beta = 0.3;
    let cf = 123.0;
    let force = InverseStudy::crutch_direction(beta) * cf;
    for t in [0.0, 0.13, 0.41] {
        let s = study.kinematics_at(t)?;
        let tau0 = DVector::from_column_slice(rnea(model, &mut data, &s.q, &s.v, &s.a)?);
        let tau1 = DVector::from_column_slice(rnea_ext(
            model,
            &mut data,
            &s.q,
            &s.v,
            &s.a,
            &[study.crutch_force(cf, beta)],
        )?);
        let jtd = study.crutch_torque_per_newton(&s.q, beta)?;
        for k in 0..model.nv() {
            // ∂p/∂q_k by central differences of the shoulder's world position.
            let h = 1e-6;
            let mut qp = s.q.clone();
            let mut qm = s.q.clone();
            qp[k] += h;
            qm[k] -= h;
            forward_kinematics(model, &mut data, &qp)?;
            let pp: Vector3<f64> = data.frame_position(shoulder).unwrap();
            forward_kinematics(model, &mut data, &qm)?;
            let pm: Vector3<f64> = data.frame_position(shoulder).unwrap();
            let fd = ((pp - pm) / (2.0 * h)).dot(&force);
            let relief = tau0[k] - tau1[k];
            assert!(
                (relief - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "t = {t}, joint {k}: {relief} vs {fd}"
            );
            assert!((jtd[k] * cf - fd).abs() < 1e-6 * (1.0 + fd.abs()));
        }
    }
    Ok(())
}

#[test]
fn static_limit_matches_the_lever_arms_and_the_static_model() -> R {
    let study = InverseStudy::thesis()?;
    let model = study.model();
    let mut data = model.data();
    let zero = vec![0.0; model.nv()];
    let add = model.joint_index("st_hip_add")?;
    let m = model.total_mass();
    let tau = rnea(model, &mut data, &zero, &zero, &zero)?[add];
    // Standing on the stance leg, all segments vertical: the stance abductor holds the pelvis
    // (5 kg) and torso (39.953 kg) at a3 = L3/2 and the swing leg (13.5 kg) at L3 (Appendix C).
    let (l3, l6) = (0.171, 0.5319);
    let expected = STANDARD_GRAVITY * ((5.0 + 39.953) * l3 / 2.0 + (10.34 + 3.16) * l3);
    assert!((tau - expected).abs() < 1e-9, "{tau} vs {expected}");
    // The static planar model (eq. 4.1): 0.706 N·m/kg; ours 0.84 N·m/kg. Same order.
    let sp = StaticPlanarModel::thesis().abductor_moment_per_kg(statics::CrutchLoad::none())?;
    let ratio = (tau / m) / sp;
    assert!(
        (0.5..2.0).contains(&ratio),
        "ID static {} vs SP {sp}",
        tau / m
    );
    // The crutch's arm about the stance hip's frontal axis at the zero pose: L3 cos β + L6 sin β.
    for beta in [0.0, 0.2, 0.4] {
        let lever = study.crutch_torque_per_newton(&zero, beta)?[add];
        let exp = l3 * f64::cos(beta) + l6 * f64::sin(beta);
        assert!((lever - exp).abs() < 1e-12, "β = {beta}: {lever} vs {exp}");
    }
    Ok(())
}

#[test]
fn outputs_are_finite_and_trends_are_physical() -> R {
    for timing in [Timing::DataEvents, Timing::Thesis] {
        let study = InverseStudy::with_options(InverseOptions {
            timing,
            ..Default::default()
        })?;
        let n = study.normal_gait_torques()?;
        assert_eq!(n.t.len(), 41);
        for series in [
            &n.torque_nm,
            &n.torque_nm_per_kg,
            &n.data_nm_per_kg,
            &n.velocity,
        ] {
            assert!(series.iter().flatten().all(|x| x.is_finite()));
        }
        let w = study.work_per_step(&n);
        assert!(w.model_total_j.is_finite() && w.model_total_j > 0.0);
        assert!(w.data_total_j_per_kg.is_finite() && w.data_total_j_per_kg > 0.0);
        let vertical = study.crutch_force_needed(0.0)?;
        let angled = study.crutch_force_needed(THESIS_ANGLED_BETA)?;
        assert!(vertical
            .cf_newton
            .iter()
            .chain(&angled.cf_newton)
            .all(|x| x.is_finite()));
        // A wider crutch has a longer arm (L3 cos β + L6 sin β > L3): less force needed.
        assert!(angled.mean_percent_bw < vertical.mean_percent_bw);
        // A heavier crutch load leaves less for the abductor, by exactly the crutch's moment.
        let a0 = study.abductor_moment_with_crutch(CrutchMagnitude::Newtons(0.0), 0.0)?;
        let a1 =
            study.abductor_moment_with_crutch(CrutchMagnitude::FractionOfWeight(0.125), 0.0)?;
        let a2 = study.abductor_moment_with_crutch(CrutchMagnitude::FractionOfWeight(0.25), 0.0)?;
        assert!(a2.mean_nm_per_kg < a1.mean_nm_per_kg && a1.mean_nm_per_kg < a0.mean_nm_per_kg);
        // Affine in the load: equal steps.
        let (d1, d2) = (
            a0.mean_nm_per_kg - a1.mean_nm_per_kg,
            a1.mean_nm_per_kg - a2.mean_nm_per_kg,
        );
        assert!((d1 - d2).abs() < 1e-12, "{d1} vs {d2}");
        // The no-crutch series equals the normal-gait torques.
        let add = n.joint("st_hip_add").ok_or("no st_hip_add")?;
        for (x, y) in a0
            .stance_abductor_nm_per_kg
            .iter()
            .zip(&n.torque_nm_per_kg[add])
        {
            assert!((x - y).abs() < 1e-12);
        }
    }
    Ok(())
}

#[test]
fn data_timing_spans_the_data_single_support() -> R {
    let study = InverseStudy::thesis()?;
    let t = study.sample_times();
    assert!((study.stance_cycle(t[0]) - 0.176).abs() < 1e-12);
    let end = t.last().copied().ok_or("no samples")?;
    assert!((study.stance_cycle(end) - 0.509).abs() < 1e-12);
    assert!((end - (0.509 - 0.176) * 1.2317).abs() < 1e-12);
    Ok(())
}

#[test]
fn bad_options_are_errors() -> R {
    let study = InverseStudy::thesis()?;
    assert!(study.crutch_force_needed(f64::NAN).is_err());
    assert!(study.crutch_force_needed(2.0).is_err());
    assert!(study
        .abductor_moment_with_crutch(CrutchMagnitude::Newtons(-1.0), 0.0)
        .is_err());
    assert!(InverseStudy::with_options(InverseOptions {
        samples: 1,
        ..Default::default()
    })
    .is_err());
    Ok(())
}

#[test]
fn stance_abductor_of_normal_gait_is_within_the_normal_range() -> R {
    // Thesis §4.2: "The hip abductor torques predicted by the model are within the range of what
    // is considered normal". Tolerance: the model's time-mean stance abductor moment within ±50 %
    // of the data's own (OpenSim ID of the same trial), in both timings; and positive throughout
    // single support (the abductors, not the adductors, hold the pelvis).
    for timing in [Timing::DataEvents, Timing::Thesis] {
        let study = InverseStudy::with_options(InverseOptions {
            timing,
            ..Default::default()
        })?;
        let n = study.normal_gait_torques()?;
        let add = n.joint("st_hip_add").ok_or("no st_hip_add")?;
        let c = &n.comparison()[add];
        let rel = (c.model_mean - c.data_mean) / c.data_mean;
        assert!(
            rel.abs() < 0.5,
            "{timing:?}: model {} vs data {}",
            c.model_mean,
            c.data_mean
        );
        assert!(n.torque_nm_per_kg[add].iter().all(|&x| x > 0.0));
    }
    Ok(())
}

#[test]
fn report_round_trips_through_json() -> R {
    let study = InverseStudy::with_options(InverseOptions {
        samples: 9,
        ..Default::default()
    })?;
    let report = study.report()?;
    assert_eq!(report.crutch_needed.len(), 3);
    assert_eq!(report.abductor.len(), 18);
    assert_eq!(report.work.len(), report.work_cases.len());
    let json = serde_json::to_string(&report)?;
    let back: gait_dyn::gait::inverse::InverseReport = serde_json::from_str(&json)?;
    // serde_json's default float parser may differ from the written value in the last bit.
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-14 * (1.0 + x.abs()))
    };
    assert_eq!(back.options, report.options);
    assert_eq!(back.work_cases, report.work_cases);
    assert_eq!(back.normal.joints, report.normal.joints);
    for (x, y) in back.normal.torque_nm.iter().zip(&report.normal.torque_nm) {
        assert!(close(x, y));
    }
    for (x, y) in back.crutch_needed.iter().zip(&report.crutch_needed) {
        assert!(close(&x.cf_newton, &y.cf_newton));
        assert!(close(&[x.mean_percent_bw], &[y.mean_percent_bw]));
    }
    for (x, y) in back.abductor.iter().zip(&report.abductor) {
        assert_eq!(x.load, y.load);
        assert!(close(
            &x.stance_abductor_nm_per_kg,
            &y.stance_abductor_nm_per_kg
        ));
    }
    Ok(())
}
