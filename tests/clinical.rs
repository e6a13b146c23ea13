//! Clinical angles ↔ the skeleton's 12 joint coordinates (`gait_dyn::gait::clinical`):
//! round trips, segment orientations both ways (rotation composition and the engine's forward
//! kinematics), and exact derivatives (against high-order finite differences and against
//! independent angular-velocity identities).

use gait_dyn::algorithms::{forward_kinematics, frame_jacobian};
use gait_dyn::gait::clinical::*;
use gait_dyn::model::Model;
use nalgebra::{Matrix3, Vector3};

/// The shipped regularised skeleton (pelvis given a small rotational inertia); only its
/// kinematics matter here, and they equal the thesis skeleton's.
const SKELETON_URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/urdf/gait_skeleton_pelvis_inertia.urdf"
));

/// A smooth clinical motion: every angle a different sinusoid of gait-like amplitude, with large
/// pelvis angles so the composition is far from linear.
fn clinical_at(t: f64) -> ClinicalAngles<Jet> {
    let amp = [
        0.15, 0.12, 0.2, 0.5, 0.15, 0.25, 0.6, 0.2, 0.6, 0.2, 0.3, 1.0, 0.2, 0.2, 0.15, 0.2,
    ];
    let off = [
        0.05, -0.02, 0.03, 0.1, -0.05, 0.1, 0.3, 0.0, -0.1, 0.05, -0.1, 0.5, 0.0, 0.1, 0.02, 0.05,
    ];
    ClinicalAngles::from_array(std::array::from_fn(|k| {
        let w = 2.0 * std::f64::consts::PI * (1.0 + 0.37 * k as f64);
        let ph = 0.9 * k as f64;
        let (s, c) = (w * t + ph).sin_cos();
        Jet::new(off[k] + amp[k] * s, amp[k] * w * c, -amp[k] * w * w * s)
    }))
}

fn joint_jet_at(t: f64) -> SkeletonJoints<Jet> {
    let amp = [0.3, 0.1, 0.5, 0.4, 0.15, 0.3, 0.3, 0.2, 0.6, 0.9, 0.2, 0.15];
    SkeletonJoints::from_array(std::array::from_fn(|k| {
        let w = 2.0 * std::f64::consts::PI * (0.8 + 0.29 * k as f64);
        let ph = 1.3 * k as f64;
        let (s, c) = (w * t + ph).sin_cos();
        Jet::new(
            0.05 * k as f64 - 0.2 + amp[k] * s,
            amp[k] * w * c,
            -amp[k] * w * w * s,
        )
    }))
}

const TIMES: [f64; 7] = [0.0, 0.11, 0.27, 0.4, 0.55, 0.71, 0.93];

fn max_abs(m: &Matrix3<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fn close(a: Jet, b: Jet, tol: f64) -> bool {
    (a.v - b.v).abs() < tol && (a.d1 - b.d1).abs() < tol * 10.0 && (a.d2 - b.d2).abs() < tol * 100.0
}

/// joints → clinical → joints is the identity (every skeleton pose is a clinical pose with zero
/// stance-shank twist), for values, rates and accelerations.
#[test]
fn joints_clinical_joints_round_trip() {
    for t in TIMES {
        let q = joint_jet_at(t);
        let c = joints_to_clinical_jet(&q).unwrap();
        let sol = clinical_to_joints_jet(&c).unwrap();
        assert!(sol.stance_shank_twist.v.abs() < 1e-12);
        for (name, (a, b)) in SkeletonJoints::<Jet>::NAMES
            .iter()
            .zip(q.to_array().into_iter().zip(sol.joints.to_array()))
        {
            assert!(close(a, b, 1e-11), "t={t} {name}: {a:?} vs {b:?}");
        }
    }
}

/// clinical → joints → clinical: exact for every representable quantity (pelvis, knees, swing
/// hip, trunk flexion and bend); the stance hip comes back exact only when the measured pose has
/// no stance-shank twist, and the twist is exactly the difference of the shank orientations.
#[test]
fn clinical_joints_clinical_round_trip() {
    let exact = [
        "pelvis_tilt",
        "pelvis_obliquity",
        "pelvis_rotation",
        "st_knee_flexion",
        "sw_hip_flexion",
        "sw_hip_adduction",
        "sw_hip_rotation",
        "sw_knee_flexion",
        "trunk_flexion",
        "trunk_lateral_bend",
    ];
    for t in TIMES {
        let c = clinical_at(t);
        let sol = clinical_to_joints_jet(&c).unwrap();
        let back = joints_to_clinical_jet(&sol.joints).unwrap();
        for name in exact {
            let (a, b) = (c.get(name).unwrap(), back.get(name).unwrap());
            assert!(close(a, b, 1e-11), "t={t} {name}: {a:?} vs {b:?}");
        }
        // Not representable: ankles and trunk rotation come back as 0.
        assert_eq!(back.trunk_rotation, Jet::constant(0.0));
        // The measured shank = the skeleton's shank turned by the twist about its long axis.
        let clin = segments_from_clinical(&c);
        let skel = segments_from_joints(&sol.joints);
        let rz = JetRot::about(Axis::Z, sol.stance_shank_twist);
        let d = (skel.stance_shank * rz).value() - clin.stance_shank.value();
        assert!(max_abs(&d) < 1e-12, "t={t}");
        // With the twist removed (clinical angles re-derived from the skeleton pose), the stance
        // hip round-trips exactly.
        let again = clinical_to_joints_jet(&back).unwrap();
        for k in 0..12 {
            assert!(close(
                again.joints.to_array()[k],
                sol.joints.to_array()[k],
                1e-11
            ));
        }
    }
}

/// Every segment's world orientation, rebuilt both ways: by composing the clinical rotations
/// and from the 12 joint coordinates, with values, Ṙ and R̈.
#[test]
fn segment_orientations_agree_both_ways() {
    for t in TIMES {
        let c = clinical_at(t);
        let sol = clinical_to_joints_jet(&c).unwrap();
        let clin = segments_from_clinical(&c);
        let skel = segments_from_joints(&sol.joints);
        let check = |a: &JetRot, b: &JetRot, what: &str| {
            for (x, y, part) in [
                (a.value(), b.value(), "R"),
                (a.rate(), b.rate(), "Rdot"),
                (a.accel(), b.accel(), "Rddot"),
            ] {
                assert!(
                    max_abs(&(x - y)) < 1e-10,
                    "t={t} {what} {part}: {}",
                    max_abs(&(x - y))
                );
            }
        };
        // Exact: pelvis, swing thigh and shank.
        check(&clin.pelvis, &skel.pelvis, "pelvis");
        check(&clin.swing_thigh, &skel.swing_thigh, "swing thigh");
        check(&clin.swing_shank, &skel.swing_shank, "swing shank");
        // Stance shank: same long axis (knee position exact), twist removed.
        let rz_t = JetRot::about(Axis::Z, sol.stance_shank_twist);
        check(
            &clin.stance_shank,
            &(skel.stance_shank * rz_t),
            "stance shank",
        );
        // Stance thigh: measured = skeleton shank · R_z(τ) · R_y(−knee).
        let knee = JetRot::about(Axis::Y, -c.st_knee_flexion);
        check(
            &clin.stance_thigh,
            &(skel.stance_shank * rz_t * knee),
            "stance thigh",
        );
        // Torso: the axial rotation is the only thing dropped.
        let rz_tr = JetRot::about(Axis::Z, c.trunk_rotation);
        check(&clin.torso, &(skel.torso * rz_tr), "torso");
        let axis = |r: &JetRot| r.value() * Vector3::z();
        assert!((axis(&clin.torso) - axis(&skel.torso)).norm() < 1e-12);
    }
}

/// The engine's forward kinematics on the docs/model.md tree gives the same segment
/// orientations as the composition in `segments_from_joints`, and its frame Jacobian gives the
/// same angular velocities as the jets (an independent path).
#[test]
fn engine_forward_kinematics_agrees() {
    for xml in [SKELETON_URDF, SHIPPED_SKELETON_URDF] {
        engine_forward_kinematics_agrees_on(xml);
    }
}

/// The shipped skeleton (`urdf/gait_skeleton.urdf`).
const SHIPPED_SKELETON_URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/urdf/gait_skeleton.urdf"
));

fn engine_forward_kinematics_agrees_on(xml: &str) {
    let model = Model::from_urdf_str(xml).unwrap();
    assert_eq!(model.nq(), 12);
    let mut data = model.data();
    for t in TIMES {
        let c = clinical_at(t);
        let sol = clinical_to_joints_jet(&c).unwrap();
        let q = sol.joints.values().in_order(model.joint_names()).unwrap();
        let v = sol.joints.rates().in_order(model.joint_names()).unwrap();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let skel = segments_from_joints(&sol.joints);
        let clin = segments_from_clinical(&c);
        for (name, r) in skel.named() {
            let f = model.frame_id(name).unwrap();
            let d = data.frame_rotation(f).unwrap() - r.value();
            assert!(max_abs(&d) < 1e-12, "t={t} {name}: {}", max_abs(&d));
        }
        // Landmarks (docs/model.md lengths) by composing the same rotations.
        let (l1, l2, l3, l4, l5, l6) = (0.4344, 0.4222, 0.171, 0.4222, 0.4344, 0.5319);
        let knee = skel.stance_shank.value() * Vector3::new(0.0, 0.0, l1);
        let hip = knee + skel.stance_thigh.value() * Vector3::new(0.0, 0.0, l2);
        let p = skel.pelvis.value();
        let hip_sw = hip + p * Vector3::new(0.0, l3, 0.0);
        let knee_sw = hip_sw + skel.swing_thigh.value() * Vector3::new(0.0, 0.0, -l4);
        let toe = knee_sw + skel.swing_shank.value() * Vector3::new(0.0, 0.0, -l5);
        let com3 = hip + p * Vector3::new(0.0, l3 / 2.0, 0.0);
        let shoulder = com3 + skel.torso.value() * Vector3::new(0.0, l3 / 2.0, l6);
        for (name, x) in [
            ("stance_thigh", knee),
            ("pelvis", hip),
            ("swing_thigh", hip_sw),
            ("swing_shank", knee_sw),
            ("swing_toe", toe),
            ("torso", com3),
            ("shoulder", shoulder),
        ] {
            let f = model.frame_id(name).unwrap();
            let d = (data.frame_position(f).unwrap() - x).norm();
            assert!(d < 1e-12, "t={t} {name} position differs by {d}");
        }
        // The pelvis and the swing leg are the measured ones.
        for (name, r) in [
            ("pelvis", &clin.pelvis),
            ("swing_thigh", &clin.swing_thigh),
            ("swing_shank", &clin.swing_shank),
        ] {
            let f = model.frame_id(name).unwrap();
            assert!(
                max_abs(&(data.frame_rotation(f).unwrap() - r.value())) < 1e-12,
                "{name}"
            );
        }
        for (name, r) in skel.named() {
            let f = model.frame_id(name).unwrap();
            let j = frame_jacobian(&model, &mut data, &q, f, &Vector3::zeros()).unwrap();
            let w = j.rows(0, 3) * nalgebra::DVector::from_column_slice(&v);
            let d = (w - r.angular_velocity()).norm();
            assert!(d < 1e-10, "t={t} {name}: omega differs by {d}");
        }
    }
}

/// Joint rates and accelerations against an 8th-order central finite difference of the joint
/// values (h = 1e-3: truncation ≈ h⁸·q⁽⁹⁾ ≈ 1e-13, rounding ≈ 1e-16/h ≈ 1e-13 for rates and
/// 1e-16/h² ≈ 1e-10 for accelerations).
#[test]
fn joint_derivatives_match_high_order_finite_differences() {
    let values = |t: f64| {
        clinical_to_joints(&clinical_at(t).values())
            .unwrap()
            .to_array()
    };
    let h = 1e-3;
    let c1 = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
    let c2 = [8.0 / 5.0, -1.0 / 5.0, 8.0 / 315.0, -1.0 / 560.0];
    let c20 = -205.0 / 72.0;
    let mut worst = (0.0f64, 0.0f64);
    for t in TIMES {
        let sol = clinical_to_joints_jet(&clinical_at(t))
            .unwrap()
            .joints
            .to_array();
        let v0 = values(t);
        let mut d1 = [0.0; 12];
        let mut d2 = v0.map(|x| c20 * x);
        for k in 1..=4 {
            let (p, m) = (values(t + k as f64 * h), values(t - k as f64 * h));
            for i in 0..12 {
                d1[i] += c1[k - 1] * (p[i] - m[i]);
                d2[i] += c2[k - 1] * (p[i] + m[i]);
            }
        }
        for i in 0..12 {
            let (e1, e2) = (
                (d1[i] / h - sol[i].d1).abs(),
                (d2[i] / (h * h) - sol[i].d2).abs(),
            );
            worst = (worst.0.max(e1), worst.1.max(e2));
            assert!(
                e1 < 1e-9,
                "t={t} {}: rate {} vs {}",
                SkeletonJoints::<f64>::NAMES[i],
                sol[i].d1,
                d1[i] / h
            );
            assert!(
                e2 < 1e-7,
                "t={t} {}: accel {} vs {}",
                SkeletonJoints::<f64>::NAMES[i],
                sol[i].d2,
                d2[i] / (h * h)
            );
        }
    }
    eprintln!(
        "worst |rate error| {:.2e}, |accel error| {:.2e}",
        worst.0, worst.1
    );
}

/// Exact identities of the derivatives: each segment's angular velocity and acceleration
/// computed three independent ways agree to rounding: (a) from the jets of the clinical
/// composition, (b) from the clinical rates through the clinical axes, (c) from the joint rates
/// and accelerations through the joint axes (`ω = Σ aᵢ q̇ᵢ`, `ω̇ = Σ aᵢ q̈ᵢ + Σ ωᵢ₋₁ × aᵢ q̇ᵢ`).
#[test]
fn angular_velocity_identities() {
    for t in TIMES {
        let c = clinical_at(t);
        let sol = clinical_to_joints_jet(&c).unwrap();
        let (q, qd, qdd) = (sol.joints.values(), sol.joints.rates(), sol.joints.accels());
        let ax = joint_axes_world(&q).to_array();
        let (rates, accels) = (qd.to_array(), qdd.to_array());
        // Chains from the ground, as joint indices in SkeletonJoints order.
        let stance_to_pelvis = [0, 1, 2, 3, 4, 5];
        let chains: [(&str, Vec<usize>); 6] = [
            ("stance_shank", vec![0, 1]),
            ("stance_thigh", vec![0, 1, 2]),
            ("pelvis", stance_to_pelvis.to_vec()),
            ("swing_thigh", [&stance_to_pelvis[..], &[6, 7, 8]].concat()),
            (
                "swing_shank",
                [&stance_to_pelvis[..], &[6, 7, 8, 9]].concat(),
            ),
            ("torso", [&stance_to_pelvis[..], &[10, 11]].concat()),
        ];
        let skel = segments_from_joints(&sol.joints);
        let named = skel.named();
        for (k, (name, chain)) in chains.iter().enumerate() {
            let mut w = Vector3::zeros();
            let mut a = Vector3::zeros();
            for &i in chain {
                a += ax[i] * accels[i] + w.cross(&(ax[i] * rates[i]));
                w += ax[i] * rates[i];
            }
            let r = named[k].1;
            assert_eq!(named[k].0, *name);
            assert!(
                (w - r.angular_velocity()).norm() < 1e-11,
                "t={t} {name} omega"
            );
            assert!(
                (a - r.angular_acceleration()).norm() < 1e-9,
                "t={t} {name} alpha"
            );
        }
        // (b): the pelvis and the swing thigh from the clinical rates, through the clinical axes.
        let cv = c.values();
        let cax = clinical_axes_world(&cv);
        let cr = c.rates();
        let w_pelvis = cax.pelvis_tilt * cr.pelvis_tilt
            + cax.pelvis_obliquity * cr.pelvis_obliquity
            + cax.pelvis_rotation * cr.pelvis_rotation;
        let w_swing = w_pelvis
            + cax.sw_hip_flexion * cr.sw_hip_flexion
            + cax.sw_hip_adduction * cr.sw_hip_adduction
            + cax.sw_hip_rotation * cr.sw_hip_rotation;
        let clin = segments_from_clinical(&c);
        assert!((w_pelvis - skel.pelvis.angular_velocity()).norm() < 1e-11);
        assert!((w_pelvis - clin.pelvis.angular_velocity()).norm() < 1e-11);
        assert!((w_swing - skel.swing_thigh.angular_velocity()).norm() < 1e-11);
        assert!(
            (clin.pelvis.angular_acceleration() - skel.pelvis.angular_acceleration()).norm() < 1e-9
        );
    }
}

/// Bad input is an error naming what is at fault, never NaN out.
#[test]
fn singular_and_non_finite_inputs_are_errors() {
    let mut c = clinical_at(0.3).values();
    c.sw_hip_adduction = std::f64::consts::FRAC_PI_2;
    c.sw_hip_rotation = 0.0;
    c.sw_hip_flexion = 0.0;
    let e = clinical_to_joints(&c).unwrap_err();
    assert!(e.to_string().contains("swing hip"), "{e}");
    let mut c = clinical_at(0.3).values();
    c.st_knee_flexion = f64::NAN;
    let e = clinical_to_joints(&c).unwrap_err();
    assert!(
        matches!(
            e,
            ClinicalError::NotFinite {
                name: "st_knee_flexion",
                ..
            }
        ),
        "{e}"
    );
    let q = SkeletonJoints::<f64>::default();
    let e = q.in_order(&["st_knee", "no_such_joint"]).unwrap_err();
    assert!(e.to_string().contains("no_such_joint"), "{e}");
}

/// In the sagittal plane (pelvis level and unrotated, no ad/abduction or hip rotation) the map
/// is the thesis code's initial-condition map (Appendix C: `phi1 = KF − HF`, `phi2 = −HF`,
/// `phi4 = −HF_sw`, `phi5 = KF_sw − HF_sw`, thesis angles φ1 = st_ankle_flex,
/// φ2 = φ1 + st_knee, φ4 = sw_hip_flex, φ5 = φ4 + sw_knee), and a pelvis rotation θ3 over a
/// straight stance leg is `θ3 = −HR` (`theta3 = HRST = −HR`).
#[test]
fn sagittal_case_matches_the_thesis_code_map() {
    for (hf, kf, hf_sw, kf_sw) in [(0.3, 0.2, -0.2, 0.9), (-0.25, 0.05, 0.4, 0.3)] {
        let c = ClinicalAngles {
            st_hip_flexion: hf,
            st_knee_flexion: kf,
            sw_hip_flexion: hf_sw,
            sw_knee_flexion: kf_sw,
            ..Default::default()
        };
        let q = clinical_to_joints(&c).unwrap();
        let phi1 = q.st_ankle_flex;
        let phi2 = phi1 + q.st_knee;
        let phi4 = q.sw_hip_flex;
        let phi5 = phi4 + q.sw_knee;
        assert!((phi1 - (kf - hf)).abs() < 1e-14);
        assert!((phi2 + hf).abs() < 1e-14);
        assert!((phi4 + hf_sw).abs() < 1e-14);
        assert!((phi5 - (kf_sw - hf_sw)).abs() < 1e-14);
        assert!(q.st_ankle_add.abs() < 1e-14 && q.st_hip_add.abs() < 1e-14);
    }
    let hr = 0.2;
    let c = ClinicalAngles {
        pelvis_rotation: -hr,
        st_hip_rotation: hr,
        ..Default::default()
    };
    let q = clinical_to_joints(&c).unwrap();
    assert!((q.st_hip_rot + hr).abs() < 1e-14);
}
