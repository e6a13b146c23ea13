//! The thesis's 6-DOF forward dynamics (gait::forward) and its metrics (gait::forward::metrics).

use gait_dyn::algorithms::{forward_kinematics, rnea, rnea_ext, ExternalForce};
use gait_dyn::gait::coordinates::SwingLegReading;
use gait_dyn::gait::forward::metrics::{abs_work, run_metrics};
use gait_dyn::gait::forward::{
    CodeQuirks, ForwardStudy, MetricJoints, Perturbation, Sample, StopReason, ThesisMap, Timing,
    TorqueMode,
};
use gait_dyn::gait::skeleton::SkeletonParameters;
use gait_dyn::model::STANDARD_GRAVITY;
use nalgebra::{DVector, Vector3};

fn no_stop(mut s: ForwardStudy) -> ForwardStudy {
    s.stop.toe_strike = false;
    s.stop.pelvis_min_height_m = None;
    s
}

/// ID-baseline mode without a perturbation reproduces the normal-gait 6-DOF trajectory over
/// the whole single support, in both timings and both swing-leg readings. Tolerance 1e-6 rad: the integrator's local error
/// (rtol 1e-9) amplified by the model's instability over 0.4 s stays far below it.
#[test]
fn id_baseline_reproduces_normal_gait() {
    for (timing, reading) in [
        (Timing::DataEvents, SwingLegReading::SagittalSwingLeg),
        (Timing::Thesis, SwingLegReading::SagittalSwingLeg),
        (Timing::DataEvents, SwingLegReading::PerpendicularToPelvis),
    ] {
        let mut s = no_stop(ForwardStudy::new("id", Perturbation::none()))
            .with_mode(TorqueMode::InverseDynamicsBaseline);
        s.timing = timing;
        s.swing_leg = reading;
        s.sample_dt = 0.01;
        let r = s.run().expect("run");
        assert_eq!(r.stop, StopReason::EndOfSingleSupport, "{timing:?}");
        assert!((r.t_end - r.single_support_s).abs() < 1e-12);
        let dev = r.metrics.max_reference_deviation_rad;
        assert!(dev < 1e-6, "{timing:?}: max |z − z_ref| = {dev:e} rad");
        // The reference itself moves (not a trivially static case).
        let first = &r.samples[0];
        let last = r.samples.last().expect("samples");
        assert!((last.z_ref[0] - first.z_ref[0]).abs() > 0.1);
    }
}

/// A perturbed open-loop run (paralysed abductors, tilted torso, angled crutch) over a short
/// horizon gives finite outputs everywhere.
#[test]
fn outputs_finite() {
    for mode in [
        TorqueMode::NormalGaitMoments,
        TorqueMode::InverseDynamicsBaseline,
    ] {
        let p = Perturbation::none()
            .with_hip_abductor_strength(0.0)
            .with_torso_tilt(12f64.to_radians())
            .with_initial_obliquity(0.1)
            .with_crutch(0.15, 0.2);
        let mut s = ForwardStudy::new("all", p).with_mode(mode);
        s.horizon_s = Some(0.08);
        let r = s.run().expect("run");
        assert!(r.samples.len() > 50);
        for x in &r.samples {
            let all =
                x.z.iter()
                    .chain(&x.zd)
                    .chain(&x.q)
                    .chain(&x.qd)
                    .chain(&x.tau)
                    .chain(&x.toe)
                    .chain([
                        &x.pelvis_height,
                        &x.leg_distance,
                        &x.leg_axis_distance,
                        &x.swing_ground_clearance,
                    ]);
            for v in all {
                assert!(v.is_finite(), "non-finite output at t = {}", x.t);
            }
        }
        let m = &r.metrics;
        assert!(m.work_j.is_finite() && m.work_j > 0.0);
        assert!(m.step_length_m.is_finite() && m.pelvis_advance_m > 0.0);
        // Energy cost by another route than metrics.rs: joint rates q̇ = G·ż from the map and
        // the integrated ż (not the samples' q̇), |τ_j·q̇_j| summed by hand with the trapezoid
        // rule, the body mass from the skeleton parameters and the advance from the first and
        // last pelvis positions.
        let params = SkeletonParameters::thesis();
        let map = ThesisMap::new(&params, SwingLegReading::SagittalSwingLeg).expect("map");
        let power = |x: &Sample| -> f64 {
            let qd = map.g() * DVector::from_column_slice(&x.zd);
            x.tau
                .iter()
                .zip(qd.iter())
                .map(|(t, v)| (t * v).abs())
                .sum()
        };
        let mut work = 0.0;
        for w in r.samples.windows(2) {
            work += 0.5 * (w[1].t - w[0].t) * (power(&w[0]) + power(&w[1]));
        }
        let (first, last) = (&r.samples[0], &r.samples[r.samples.len() - 1]);
        let advance = last.pelvis[0] - first.pelvis[0];
        let expected = work / (params.total_mass() * advance);
        let cost = m
            .energy_cost_per_advance_j_per_kg_m
            .expect("pelvis moves forward");
        assert!(
            (cost - expected).abs() < 1e-9 * expected.abs(),
            "energy cost {cost} vs {expected} by hand"
        );
        // Paralysed abductors: zero applied st_hip_add torque.
        let j = r
            .joint_names
            .iter()
            .position(|n| n == "st_hip_add")
            .expect("joint");
        assert!(r.samples.iter().all(|x| x.tau[j] == 0.0));
    }
}

fn synthetic(t: f64, tau: f64, rate: f64, toe_x: f64) -> Sample {
    let mut tau_v = vec![0.0; 12];
    let mut qd = vec![0.0; 12];
    tau_v[2] = tau;
    qd[2] = rate;
    Sample {
        t,
        z: [0.0; 6],
        zd: [0.0; 6],
        z_ref: [0.0; 6],
        q: vec![0.0; 12],
        qd,
        tau: tau_v.clone(),
        tau_base: tau_v,
        pelvis_height: 0.8,
        pelvis: [0.5 * t, 0.09, 0.8],
        toe: [toe_x, 0.17, 0.1],
        toe_height: 0.1,
        swing_ground_clearance: 0.06,
        leg_distance: 0.1,
        leg_axis_distance: 0.2,
        stance_knee_flexion: 0.1,
    }
}

/// Work and energy cost against hand computations: a constant power, and a power
/// `P = τ·ω cos(2πt)` whose absolute integral over one period is `2τω/π`.
#[test]
fn work_and_energy_cost_by_hand() {
    let joints = MetricJoints {
        st_hip_flex: 3,
        st_hip_add: 4,
    };
    let mass = 70.0;
    // Constant: τ = 20 N·m, ω = −1.5 rad/s for 0.4 s → W = 12 J; step 0.6 m → 12/(70·0.6).
    let s: Vec<Sample> = (0..=400)
        .map(|k| synthetic(k as f64 * 1e-3, 20.0, -1.5, 0.6))
        .collect();
    let m = run_metrics(&s, 0.4, mass, &joints, &CodeQuirks::corrected());
    assert!((m.work_j - 12.0).abs() < 1e-9, "{}", m.work_j);
    let cost = m.energy_cost_j_per_kg_m.expect("cost");
    assert!((cost - 12.0 / (70.0 * 0.6)).abs() < 1e-9);
    // The pelvis advances 0.5 m/s × 0.4 s = 0.2 m.
    assert!((m.pelvis_advance_m - 0.2).abs() < 1e-12);
    let c2 = m.energy_cost_per_advance_j_per_kg_m.expect("advance");
    assert!((c2 - 12.0 / (70.0 * 0.2)).abs() < 1e-9);
    // The thesis's sum: 101 points × 0.003 s × |P| × 72/m.
    let mut q = CodeQuirks::corrected();
    q.work_riemann_0_3s = true;
    let mq = run_metrics(&s, 0.4, mass, &joints, &q);
    assert!(
        (mq.work_j - 30.0 * 0.303 * 72.0 / 70.0).abs() < 1e-9,
        "{}",
        mq.work_j
    );
    // Sign-changing power: ∫₀¹ |cos 2πt| dt = 2/π; trapezoid at 1 ms within 1e-5.
    let times: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
    let p: Vec<f64> = times
        .iter()
        .map(|t| 3.0 * (2.0 * std::f64::consts::PI * t).cos())
        .collect();
    let w = abs_work(&times, &p);
    assert!((w - 6.0 / std::f64::consts::PI).abs() < 1e-5, "{w}");
}

/// The crutch force enters as Q = Gᵀ Jᵀ F at the shoulder: equal to the virtual work
/// F·∂r_shoulder/∂z (finite differences, eq. 3.29) and to the engine's external-force RNEA.
#[test]
fn crutch_force_is_jt_f_at_shoulder() {
    let map = ThesisMap::new(
        &SkeletonParameters::thesis(),
        SwingLegReading::SagittalSwingLeg,
    )
    .expect("map");
    let model = map.model();
    let mut data = model.data();
    let z = [0.1, -0.2, 0.15, -0.08, -0.3, 0.4];
    let coords = map.coordinates(0.2).expect("coordinates");
    let mut ld = coords.data();
    let q = DVector::from_column_slice(coords.linear().configuration(&mut ld, &z).expect("q"));
    let f = Vector3::new(0.0, -0.2f64.sin(), 0.2f64.cos()) * 105.9;
    let qf = map
        .crutch_generalized_force(&mut data, &q, &f)
        .expect("force");
    let shoulder = |z: &[f64], data: &mut gait_dyn::model::Data| {
        let mut ld = coords.data();
        let q = coords
            .linear()
            .configuration(&mut ld, z)
            .expect("q")
            .to_vec();
        forward_kinematics(model, data, &q).expect("fk");
        data.frame_position(map.shoulder()).unwrap()
    };
    let h = 1e-6;
    for k in 0..6 {
        let mut zp = z;
        let mut zm = z;
        zp[k] += h;
        zm[k] -= h;
        let dr = (shoulder(&zp, &mut data) - shoulder(&zm, &mut data)) / (2.0 * h);
        let fd = f.dot(&dr);
        assert!(
            (qf[k] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
            "coordinate {k}: Gᵀ Jᵀ F = {} vs F·∂r/∂z = {fd}",
            qf[k]
        );
    }
    // Engine path: rnea(q, v, a) − rnea_ext(q, v, a, F) = Jᵀ F.
    let v = coords
        .linear()
        .velocity(&mut ld, &[0.3, -0.1, 0.2, 0.1, -0.5, 0.7])
        .expect("v")
        .to_vec();
    let a = DVector::from_element(model.nv(), 0.1);
    let tau = DVector::from_column_slice(
        rnea(model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).expect("rnea"),
    );
    let tau_ext = DVector::from_column_slice(
        rnea_ext(
            model,
            &mut data,
            q.as_slice(),
            v.as_slice(),
            a.as_slice(),
            &[ExternalForce::new(map.shoulder(), Vector3::zeros(), f)],
        )
        .expect("rnea_ext"),
    );
    let via_engine = map.g().transpose() * (tau - tau_ext);
    assert!((via_engine - qf).norm() < 1e-9);
}

/// Gᵀτ is the thesis's generalized-force vector (eqs. 3.46–3.60):
/// (M1y − M2y, M2y − M3y, M3z, M3x, M4y − M5y, M5y) for the thesis's seven joint torques.
#[test]
fn generalized_forces_match_thesis() {
    let map = ThesisMap::new(
        &SkeletonParameters::thesis(),
        SwingLegReading::SagittalSwingLeg,
    )
    .expect("map");
    let model = map.model();
    let mut tau = DVector::zeros(model.nv());
    let vals = [
        ("st_ankle_flex", 1.0),
        ("st_knee", 2.0),
        ("st_hip_flex", 4.0),
        ("st_hip_add", 8.0),
        ("st_hip_rot", 16.0),
        ("sw_hip_flex", 32.0),
        ("sw_knee", 64.0),
    ];
    for (n, v) in vals {
        tau[model.joint_index(n).expect("joint")] = v;
    }
    let q = map.g().transpose() * tau;
    let expected = [1.0 - 2.0, 2.0 - 4.0, 16.0, 8.0, 32.0 - 64.0, 64.0];
    for k in 0..6 {
        assert_eq!(q[k], expected[k], "coordinate {k}");
    }
}

/// Open loop with the measured moments the swing toe reaches the floor before single support
/// ends: the event is located (toe height 0 at the event to 1e-9 m, positive before), and the
/// run stops there.
#[test]
fn toe_strike_event_located() {
    let mut s = ForwardStudy::new("normal", Perturbation::none());
    s.stop.pelvis_min_height_m = None;
    s.sample_dt = 0.005;
    let r = s.run().expect("run");
    assert_eq!(r.stop, StopReason::ToeStrike);
    let te = r.toe_strike_t.expect("toe strike");
    assert!(te < r.single_support_s, "{te}");
    assert!((r.t_end - te).abs() < 1e-12);
    let last = r.samples.last().expect("samples");
    assert!((last.t - te).abs() < 1e-12);
    assert!(last.toe_height.abs() < 1e-9, "{}", last.toe_height);
    assert!(r.samples[..r.samples.len() - 1]
        .iter()
        .all(|x| x.toe_height > 0.0));
}

/// The quirk switches do what their docs say: `same_sign_knees` flips the swing knee's measured
/// torque; `crutch_force_mass_not_weight` makes 15 % BW the code's 1.5 × 71.953 = 107.93 N
/// instead of 0.15 × 71.953 × 9.81 = 105.88 N.
#[test]
fn quirk_switches() {
    let p = Perturbation::none().with_crutch(0.15, 0.0);
    let mut a = ForwardStudy::new("corrected", p.clone());
    a.horizon_s = Some(0.01);
    let mut b = a.clone();
    b.quirks = CodeQuirks::thesis_code();
    let (ra, rb) = (a.run().expect("run"), b.run().expect("run"));
    let fa = ra.crutch_force_n.expect("crutch")[2];
    let fb = rb.crutch_force_n.expect("crutch")[2];
    assert!((fa - 0.15 * 71.953 * STANDARD_GRAVITY).abs() < 1e-9, "{fa}");
    assert!((fb - 1.5 * 71.953).abs() < 1e-9, "{fb}");
    let k = ra
        .joint_names
        .iter()
        .position(|n| n == "sw_knee")
        .expect("joint");
    let (ta, tb) = (ra.samples[0].tau[k], rb.samples[0].tau[k]);
    assert!(ta.abs() > 1.0 && (ta + tb).abs() < 1e-12, "{ta} vs {tb}");
}
