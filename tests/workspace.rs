//! The workspace contract: a `Data` (and a `LinearData`) serves only the model (coordinates) of
//! its tree shape and is refused otherwise with a named error, never a panic or a wrong `Ok`;
//! `_into` forms check their output buffers and equal the borrowing forms; CRBA writes every
//! entry of M whatever the buffer held.

use gait_dyn::algorithms::*;
use gait_dyn::error::Error;
use gait_dyn::gait::skeleton::thesis_model;
use gait_dyn::linear::LinearCoordinates;
use gait_dyn::model::{Data, FrameId, Model};
use nalgebra::{DMatrix, Matrix3, Matrix3xX, Matrix6xX, Vector3};
use proptest::prelude::*;

const PENDULUM: &str = r#"<robot name="pendulum">
  <link name="base"/>
  <link name="bob">
    <inertial><origin xyz="0 0 -1"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>"#;

fn pendulum() -> Model {
    Model::from_urdf_str(PENDULUM).unwrap()
}

fn is_mismatch<T: std::fmt::Debug>(r: Result<T, Error>, what: &str) {
    match r {
        Err(Error::DataMismatch {
            workspace,
            made_for,
            used_with,
            fix,
        }) => {
            assert!(workspace == "Data" || workspace == "LinearData", "{what}");
            assert_ne!(made_for, used_with, "{what}");
            let msg = Error::DataMismatch {
                workspace,
                made_for,
                used_with,
                fix,
            }
            .to_string();
            assert!(msg.contains(".data()"), "{what}: {msg}");
        }
        other => panic!("{what}: expected DataMismatch, got {other:?}"),
    }
}

/// Every algorithm entry point, with a workspace of `made_for` run on `model`.
fn refuses_foreign(model: &Model, made_for: &Model) {
    let mut d = made_for.data();
    let n = model.nv();
    let (q, v, a) = (vec![0.1; n], vec![0.2; n], vec![0.3; n]);
    let frame = FrameId(model.frames().len() - 1);
    let p = Vector3::new(0.0, 0.0, 0.1);
    let f = [ExternalForce::new(frame, p, Vector3::new(0.0, 0.0, 10.0))];
    let mut out = vec![0.0; n];
    let mut m = DMatrix::zeros(n, n);
    let mut j6 = Matrix6xX::zeros(n);
    let mut j3 = Matrix3xX::zeros(n);
    is_mismatch(rnea(model, &mut d, &q, &v, &a).map(<[f64]>::to_vec), "rnea");
    is_mismatch(
        rnea_ext(model, &mut d, &q, &v, &a, &f).map(<[f64]>::to_vec),
        "rnea_ext",
    );
    is_mismatch(
        rnea_into(model, &mut d, &q, &v, &a, &f, &mut out),
        "rnea_into",
    );
    is_mismatch(aba(model, &mut d, &q, &v, &a).map(<[f64]>::to_vec), "aba");
    is_mismatch(
        aba_ext(model, &mut d, &q, &v, &a, &f).map(<[f64]>::to_vec),
        "aba_ext",
    );
    is_mismatch(
        aba_into(model, &mut d, &q, &v, &a, &[], &mut out),
        "aba_into",
    );
    is_mismatch(crba(model, &mut d, &q).map(|m| m.into_owned()), "crba");
    is_mismatch(crba_into(model, &mut d, &q, m.as_view_mut()), "crba_into");
    is_mismatch(
        nonlinear_effects(model, &mut d, &q, &v).map(<[f64]>::to_vec),
        "nonlinear_effects",
    );
    is_mismatch(
        nonlinear_effects_into(model, &mut d, &q, &v, &mut out),
        "nonlinear_effects_into",
    );
    is_mismatch(
        gravity_torques(model, &mut d, &q).map(<[f64]>::to_vec),
        "gravity_torques",
    );
    is_mismatch(
        gravity_torques_into(model, &mut d, &q, &mut out),
        "gravity_torques_into",
    );
    is_mismatch(
        frame_jacobian(model, &mut d, &q, frame, &p).map(|j| j.into_owned()),
        "frame_jacobian",
    );
    is_mismatch(
        frame_jacobian_into(model, &mut d, &q, frame, &p, j6.as_view_mut()),
        "frame_jacobian_into",
    );
    is_mismatch(
        frame_point_jacobian(model, &mut d, &q, frame, &p).map(|j| j.into_owned()),
        "frame_point_jacobian",
    );
    is_mismatch(
        frame_point_jacobian_into(model, &mut d, &q, frame, &p, j3.as_view_mut()),
        "frame_point_jacobian_into",
    );
    is_mismatch(kinetic_energy(model, &mut d, &q, &v), "kinetic_energy");
    is_mismatch(potential_energy(model, &mut d, &q), "potential_energy");
    is_mismatch(center_of_mass(model, &mut d, &q), "center_of_mass");
    is_mismatch(forward_kinematics(model, &mut d, &q), "forward_kinematics");
}

#[test]
fn data_of_another_model_is_refused() {
    let skeleton = thesis_model().unwrap();
    let pendulum = pendulum();
    refuses_foreign(&pendulum, &skeleton);
    refuses_foreign(&skeleton, &pendulum);
    // Same coordinate count, other tree: the collapsed and uncollapsed skeletons.
    assert_eq!(skeleton.nv(), skeleton.uncollapsed().nv());
    refuses_foreign(&skeleton.uncollapsed(), &skeleton);
    // A locked joint changes the tree.
    refuses_foreign(
        &skeleton.lock_joints(&[("st_knee", 0.1)]).unwrap(),
        &skeleton,
    );
}

/// Other gravity or inertias on the same tree keep the layout: one workspace serves both.
#[test]
fn copies_with_other_inertia_or_gravity_share_the_workspace() {
    let skeleton = thesis_model().unwrap();
    let heavy = skeleton
        .with_link_inertial(
            "torso",
            50.0,
            Vector3::new(0.0, 0.0, 0.3),
            Matrix3::identity() * 2.0,
        )
        .unwrap();
    let moon = skeleton
        .with_gravity(Vector3::new(0.0, 0.0, -1.62))
        .unwrap();
    assert_eq!(heavy.layout_fingerprint(), skeleton.layout_fingerprint());
    assert_eq!(moon.layout_fingerprint(), skeleton.layout_fingerprint());
    let mut shared = skeleton.data();
    let q = vec![0.1; 12];
    let z = vec![0.0; 12];
    for m in [&skeleton, &heavy, &moon] {
        let fresh = rnea(m, &mut m.data(), &q, &z, &z).unwrap().to_vec();
        assert_eq!(rnea(m, &mut shared, &q, &z, &z).unwrap(), &fresh[..]);
    }
}

#[test]
fn linear_data_of_other_coordinates_is_refused() {
    let skeleton = thesis_model().unwrap();
    let a = LinearCoordinates::locking(&skeleton, &[("st_knee", 0.0)]).unwrap();
    let b = LinearCoordinates::locking(&skeleton, &[]).unwrap();
    let c = LinearCoordinates::locking(&pendulum(), &[]).unwrap();
    for (lc, other) in [(&a, &b), (&b, &a), (&a, &c), (&c, &a)] {
        let mut ld = other.data();
        let nz = lc.nz();
        let z = vec![0.1; nz];
        let frame = FrameId(lc.model().frames().len() - 1);
        let p = Vector3::zeros();
        let mut out = vec![0.0; nz];
        let mut m = DMatrix::zeros(nz, nz);
        let mut j = Matrix3xX::zeros(nz);
        let mut tq = vec![0.0; lc.model().nq()];
        is_mismatch(
            lc.configuration(&mut ld, &z).map(<[f64]>::to_vec),
            "configuration",
        );
        is_mismatch(lc.velocity(&mut ld, &z).map(<[f64]>::to_vec), "velocity");
        is_mismatch(lc.forward_kinematics(&mut ld, &z), "lin forward_kinematics");
        is_mismatch(
            lc.inverse_dynamics(&mut ld, &z, &z, &z)
                .map(<[f64]>::to_vec),
            "inverse_dynamics",
        );
        is_mismatch(
            lc.inverse_dynamics_ext(&mut ld, &z, &z, &z, &[])
                .map(<[f64]>::to_vec),
            "inverse_dynamics_ext",
        );
        is_mismatch(
            lc.inverse_dynamics_into(&mut ld, &z, &z, &z, &[], &mut out),
            "inverse_dynamics_into",
        );
        is_mismatch(
            lc.mass_matrix(&mut ld, &z).map(|m| m.into_owned()),
            "mass_matrix",
        );
        is_mismatch(
            lc.mass_matrix_into(&mut ld, &z, m.as_view_mut()),
            "mass_matrix_into",
        );
        is_mismatch(lc.bias(&mut ld, &z, &z).map(<[f64]>::to_vec), "bias");
        is_mismatch(lc.bias_into(&mut ld, &z, &z, &mut out), "bias_into");
        is_mismatch(
            lc.gravity_forces(&mut ld, &z).map(<[f64]>::to_vec),
            "gravity_forces",
        );
        is_mismatch(
            lc.gravity_forces_into(&mut ld, &z, &mut out),
            "gravity_forces_into",
        );
        is_mismatch(
            lc.forward_dynamics(&mut ld, &z, &z, &z)
                .map(<[f64]>::to_vec),
            "forward_dynamics",
        );
        is_mismatch(
            lc.forward_dynamics_ext(&mut ld, &z, &z, &z, &[])
                .map(<[f64]>::to_vec),
            "forward_dynamics_ext",
        );
        is_mismatch(
            lc.forward_dynamics_into(&mut ld, &z, &z, &z, &[], &mut out),
            "forward_dynamics_into",
        );
        is_mismatch(
            lc.point_jacobian(&mut ld, &z, frame, &p)
                .map(|j| j.into_owned()),
            "point_jacobian",
        );
        is_mismatch(
            lc.point_jacobian_into(&mut ld, &z, frame, &p, j.as_view_mut()),
            "point_jacobian_into",
        );
        is_mismatch(lc.kinetic_energy(&mut ld, &z, &z), "lin kinetic_energy");
        is_mismatch(lc.potential_energy(&mut ld, &z), "lin potential_energy");
        is_mismatch(
            lc.joint_torques(&mut ld, &z, &z, &z).map(<[f64]>::to_vec),
            "joint_torques",
        );
        is_mismatch(
            lc.joint_torques_into(&mut ld, &z, &z, &z, &mut tq),
            "joint_torques_into",
        );
    }
}

#[test]
fn output_buffers_are_checked_by_name() {
    let m = thesis_model().unwrap();
    let mut d = m.data();
    let q = vec![0.0; 12];
    let mut short = vec![0.0; 11];
    match rnea_into(&m, &mut d, &q, &q, &q, &[], &mut short) {
        Err(Error::Dimension {
            what: "out",
            expected: 12,
            got: 11,
        }) => {}
        other => panic!("{other:?}"),
    }
    let mut wrong = DMatrix::zeros(12, 11);
    match crba_into(&m, &mut d, &q, wrong.as_view_mut()) {
        Err(e @ Error::Shape { what: "out", .. }) => {
            assert_eq!(e.to_string(), "out is 12 × 11, expected 12 × 12")
        }
        other => panic!("{other:?}"),
    }
    let mut j = Matrix6xX::zeros(3);
    let frame = m.frame_id("shoulder").unwrap();
    assert!(matches!(
        frame_jacobian_into(&m, &mut d, &q, frame, &Vector3::zeros(), j.as_view_mut()),
        Err(Error::Shape {
            what: "out",
            expected: (6, 12),
            got: (6, 3)
        })
    ));
}

fn skeleton_state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    let v = || prop::collection::vec(-1.0..1.0f64, 12);
    (v(), v(), v())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The `_into` forms give the borrowing forms' results exactly, whatever the buffers held;
    /// CRBA's every entry is rewritten (garbage first, in a contiguous buffer and in a block of
    /// a larger matrix whose other entries stay untouched), also in the workspace's own matrix
    /// after a call at another state.
    #[test]
    fn into_forms_equal_borrowing_forms((q, v, a) in skeleton_state(), (q2, _, _) in skeleton_state()) {
        let m = thesis_model().unwrap()
            .with_link_inertial("pelvis", 5.0, Vector3::new(0.0, 0.0855, 0.0), Matrix3::identity() * 0.01)
            .unwrap();
        let mut d = m.data();
        let shoulder = m.frame_id("shoulder").unwrap();
        let f = [ExternalForce::new(shoulder, Vector3::zeros(), Vector3::new(5.0, -3.0, 100.0))];
        let mut out = vec![f64::NAN; 12];
        let mut fresh_data = m.data();
        rnea_into(&m, &mut d, &q, &v, &a, &f, &mut out).unwrap();
        prop_assert_eq!(&out[..], rnea_ext(&m, &mut fresh_data, &q, &v, &a, &f).unwrap());
        aba_into(&m, &mut d, &q, &v, &a, &f, &mut out).unwrap();
        prop_assert_eq!(&out[..], aba_ext(&m, &mut fresh_data, &q, &v, &a, &f).unwrap());
        nonlinear_effects_into(&m, &mut d, &q, &v, &mut out).unwrap();
        prop_assert_eq!(&out[..], nonlinear_effects(&m, &mut fresh_data, &q, &v).unwrap());
        gravity_torques_into(&m, &mut d, &q, &mut out).unwrap();
        prop_assert_eq!(&out[..], gravity_torques(&m, &mut fresh_data, &q).unwrap());

        let fresh = crba(&m, &mut m.data(), &q).unwrap().into_owned();
        let mut garbage = DMatrix::from_fn(12, 12, |i, j| if (i + j) % 2 == 0 { f64::NAN } else { 1e300 });
        crba_into(&m, &mut d, &q, garbage.as_view_mut()).unwrap();
        prop_assert_eq!(&garbage, &fresh);
        let mut big = DMatrix::from_element(15, 14, 7.0);
        crba_into(&m, &mut d, &q, big.view_mut((2, 1), (12, 12))).unwrap();
        prop_assert_eq!(big.view((2, 1), (12, 12)).into_owned(), fresh.clone());
        let outside = (0..15).flat_map(|i| (0..14).map(move |j| (i, j)))
            .filter(|&(i, j)| !(2..14).contains(&i) || !(1..13).contains(&j));
        for (i, j) in outside {
            prop_assert_eq!(big[(i, j)], 7.0);
        }
        // The workspace's matrix after another state.
        crba(&m, &mut d, &q2).unwrap();
        prop_assert_eq!(crba(&m, &mut d, &q).unwrap().into_owned(), fresh);

        let p = Vector3::new(0.01, 0.02, 0.03);
        let mut j6 = Matrix6xX::from_element(12, f64::NAN);
        frame_jacobian_into(&m, &mut d, &q, shoulder, &p, j6.as_view_mut()).unwrap();
        prop_assert_eq!(&j6, &frame_jacobian(&m, &mut m.data(), &q, shoulder, &p).unwrap().into_owned());
        let mut j3 = Matrix3xX::from_element(12, f64::NAN);
        frame_point_jacobian_into(&m, &mut d, &q, shoulder, &p, j3.as_view_mut()).unwrap();
        prop_assert_eq!(&j3, &j6.fixed_rows::<3>(3).into_owned());
        // The borrowing form leaves its result in the workspace too (the `_into` form does not).
        let jp = frame_point_jacobian(&m, &mut d, &q, shoulder, &p).unwrap().into_owned();
        prop_assert_eq!(&jp, &j3);
        prop_assert_eq!(d.point_jacobian().into_owned(), jp);
    }

    /// A pelvis of 1e-9 kg·m² (issue 9: refused in 73 of 200 states under the old model-wide
    /// tolerance, 1e-11 of the summed masses and inertia traces; 9 of 5000 under a per-joint 1e-11)
    /// is accepted everywhere, and
    /// ABA inverts RNEA to within what the conditioning of M allows: the smallest eigenvalue of
    /// M is ~1e-9 against a largest ~10, so |Δa| ≤ 1e3·ε·cond(M)·max(1, |a|).
    #[test]
    fn tiny_pelvis_inertia_is_well_defined((q, v, a) in skeleton_state()) {
        let m = thesis_model().unwrap()
            .with_link_inertial("pelvis", 5.0, Vector3::new(0.0, 0.0855, 0.0), Matrix3::identity() * 1e-9)
            .unwrap();
        let mut d = m.data();
        let tau = rnea(&m, &mut d, &q, &v, &a).unwrap().to_vec();
        let a2 = aba(&m, &mut d, &q, &v, &tau).unwrap().to_vec();
        let eig = crba(&m, &mut d, &q).unwrap().into_owned().symmetric_eigen().eigenvalues;
        prop_assert!(eig.min() > 0.0);
        let cond = eig.max() / eig.min();
        let err = a.iter().zip(&a2).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let amax = a.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        prop_assert!(err <= 1e3 * f64::EPSILON * cond * amax, "|Δa| = {err:e}, cond {cond:e}");
        // The tolerance is the caller's: a coarse one refuses the light pelvis.
        d.set_pivot_tolerance(1e-6).unwrap();
        let refused = matches!(aba(&m, &mut d, &q, &v, &tau), Err(Error::SingularInertia { .. }));
        prop_assert!(refused);
    }

    /// The point-mass pelvis (a true null motion) stays refused at every state.
    #[test]
    fn point_mass_pelvis_stays_singular((q, v, a) in skeleton_state()) {
        let m = thesis_model().unwrap();
        let mut d = m.data();
        prop_assert!(
            matches!(aba(&m, &mut d, &q, &v, &a), Err(Error::SingularInertia { .. })),
            "collapsed"
        );
        let u = m.uncollapsed();
        prop_assert!(
            matches!(aba(&u, &mut u.data(), &q, &v, &a), Err(Error::SingularInertia { .. })),
            "uncollapsed"
        );
    }
}

/// A chain whose last link is a point mass on its joint's axis: turning that joint moves no
/// mass (the loader accepts it: the link has mass), so ABA names it; a little inertia cures it.
#[test]
fn massless_chain_end_motion_is_refused() {
    let xml = |izz: f64| {
        format!(
            r#"<robot name="chain">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/></inertial></link>
  <link name="tip"><inertial><origin xyz="0 0 -0.2"/><mass value="0.5"/>
    <inertia ixx="{izz}" ixy="0" ixz="0" iyy="{izz}" iyz="0" izz="{izz}"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="twist" type="continuous"><parent link="arm"/><child link="tip"/>
    <origin xyz="0 0 -1"/><axis xyz="0 0 1"/></joint>
</robot>"#
        )
    };
    let m = Model::from_urdf_str(&xml(0.0)).unwrap();
    let mut d: Data = m.data();
    let q = [0.3, 0.7];
    match aba(&m, &mut d, &q, &q, &q) {
        Err(Error::SingularInertia {
            joint,
            body,
            pivot,
            tolerance,
        }) => {
            assert_eq!((joint.as_str(), body.as_str()), ("twist", "tip"));
            assert!(
                pivot <= tolerance && tolerance > 0.0,
                "{pivot:e} {tolerance:e}"
            );
        }
        other => panic!("expected SingularInertia, got {other:?}"),
    }
    // Tolerance 0 still refuses an exactly zero pivot.
    d.set_pivot_tolerance(0.0).unwrap();
    assert!(matches!(
        aba(&m, &mut d, &q, &q, &q),
        Err(Error::SingularInertia { .. })
    ));
    let ok = Model::from_urdf_str(&xml(1e-6)).unwrap();
    assert!(aba(&ok, &mut ok.data(), &q, &q, &q).is_ok());
}

#[test]
fn pivot_tolerance_is_validated() {
    let m = pendulum();
    let mut d = m.data();
    assert_eq!(d.pivot_tolerance(), DEFAULT_PIVOT_TOLERANCE);
    for bad in [-1e-3, 1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            d.set_pivot_tolerance(bad),
            Err(Error::Invalid { .. })
        ));
    }
    assert_eq!(d.pivot_tolerance(), DEFAULT_PIVOT_TOLERANCE);
    d.set_pivot_tolerance(1e-13).unwrap();
    assert_eq!(d.pivot_tolerance(), 1e-13);
}
