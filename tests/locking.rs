//! Joint locking: the reduced model equals the full model's dynamics restricted to the free
//! joints, and equals a URDF written with those joints `fixed` (mass, gravity torques, M,
//! every frame's placement). An empty lock list gives back the same model.

mod common;

use common::{random_tree_urdf, rel_err, Rng};
use gait_dyn::algorithms::*;
use gait_dyn::error::Error;
use gait_dyn::model::Model;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Writes the URDF with the chosen joints turned into fixed joints whose origin includes the
/// lock rotation (the joint frame rotated by `value` about the axis, composed into `rpy`).
fn urdf_with_fixed(xml: &str, locks: &[(String, f64)]) -> String {
    // Rewrite the <joint> element: type fixed, and a child-side intermediate link rotated by the
    // locked value expressed as a fixed joint with an axis-angle → rpy origin.
    let mut out = xml.to_string();
    for (name, value) in locks {
        let start = out.find(&format!("<joint name=\"{name}\"")).unwrap();
        let end = start + out[start..].find("</joint>").unwrap() + "</joint>".len();
        let elem = out[start..end].to_string();
        let kind_revolute = elem.contains("type=\"revolute\"");
        let axis_start = elem.find("<axis xyz=\"").unwrap() + "<axis xyz=\"".len();
        let axis_end = axis_start + elem[axis_start..].find('"').unwrap();
        let axis: Vec<f64> = elem[axis_start..axis_end]
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        let a = nalgebra::Vector3::new(axis[0], axis[1], axis[2]).normalize();
        let child_start = elem.find("<child link=\"").unwrap() + "<child link=\"".len();
        let child_end = child_start + elem[child_start..].find('"').unwrap();
        let child = elem[child_start..child_end].to_string();
        let (xyz, rpy) = if kind_revolute {
            let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(a), *value);
            let (r0, p0, y0) = r.euler_angles();
            ("0 0 0".to_string(), format!("{r0:.17} {p0:.17} {y0:.17}"))
        } else {
            let t = a * *value;
            (
                format!("{:.17} {:.17} {:.17}", t.x, t.y, t.z),
                "0 0 0".to_string(),
            )
        };
        // The original joint becomes fixed (its own origin kept), leading to a new link which
        // carries the lock motion to the original child.
        let fixed = elem
            .replace("type=\"revolute\"", "type=\"fixed\"")
            .replace("type=\"prismatic\"", "type=\"fixed\"")
            .replace(
                &format!("<child link=\"{child}\""),
                &format!("<child link=\"{child}_lockpre\""),
            );
        let extra = format!(
            r#"<link name="{child}_lockpre"/><joint name="{name}_lockmotion" type="fixed"><parent link="{child}_lockpre"/><child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/></joint>"#
        );
        out.replace_range(start..end, &(fixed + &extra));
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn locked_model_equals_restricted_dynamics_and_fixed_urdf(tape in common::tape()) {
        let mut rng = Rng::from_tape(tape);
        let n = 2 + rng.below(7);
        let xml = random_tree_urdf(&mut rng, n);
        let full = Model::from_urdf_str(&xml).unwrap();
        let nv = full.nv();
        // Lock a random non-empty proper subset.
        let mut locked_idx: Vec<usize> = (0..nv).filter(|_| rng.below(3) == 0).collect();
        if locked_idx.is_empty() { locked_idx.push(rng.below(nv)); }
        if locked_idx.len() == nv { locked_idx.pop(); }
        let locks: Vec<(String, f64)> = locked_idx.iter().map(|&i| (full.joint_names()[i].clone(), rng.uniform(-2.0, 2.0))).collect();
        let lock_refs: Vec<(&str, f64)> = locks.iter().map(|(s, v)| (s.as_str(), *v)).collect();
        let reduced = full.lock_joints(&lock_refs).unwrap();
        let free: Vec<usize> = (0..nv).filter(|i| !locked_idx.contains(i)).collect();
        prop_assert_eq!(reduced.nv(), free.len());
        for (k, &i) in free.iter().enumerate() {
            prop_assert_eq!(&reduced.joint_names()[k], &full.joint_names()[i]);
        }
        prop_assert!((reduced.total_mass() - full.total_mass()).abs() < 1e-12 * full.total_mass());

        // Full state: locked joints at their values with zero velocity and acceleration.
        let mut qf = vec![0.0; nv];
        for (&i, (_, v)) in locked_idx.iter().zip(&locks) { qf[i] = *v; }
        let qr = rng.vec(free.len(), -2.0, 2.0);
        let vr = rng.vec(free.len(), -2.0, 2.0);
        let tr = rng.vec(free.len(), -10.0, 10.0);
        let mut vf = vec![0.0; nv];
        let mut tf = vec![0.0; nv];
        for (k, &i) in free.iter().enumerate() { qf[i] = qr[k]; vf[i] = vr[k]; tf[i] = tr[k]; }
        let mut dfull = full.data();
        let m = crba(&full, &mut dfull, &qf).unwrap().into_owned();
        let nle = DVector::from_column_slice(nonlinear_effects(&full, &mut dfull, &qf, &vf).unwrap());
        let mff = DMatrix::from_fn(free.len(), free.len(), |r, c| m[(free[r], free[c])]);
        let rhs = DVector::from_fn(free.len(), |r, _| tf[free[r]] - nle[free[r]]);
        let a_expect = mff.clone().cholesky().unwrap().solve(&rhs);
        let mut dred = reduced.data();
        let a_red = DVector::from_column_slice(aba(&reduced, &mut dred, &qr, &vr, &tr).unwrap());
        prop_assert!(rel_err(a_red.as_slice(), a_expect.as_slice()) < 1e-9);
        let m_red = crba(&reduced, &mut dred, &qr).unwrap().into_owned();
        prop_assert!(rel_err(m_red.as_slice(), mff.as_slice()) < 1e-11);

        // The same joints written `fixed` in the URDF.
        let fixed_model = Model::from_urdf_str(&urdf_with_fixed(&xml, &locks)).unwrap();
        prop_assert_eq!(fixed_model.joint_names(), reduced.joint_names());
        prop_assert!((fixed_model.total_mass() - reduced.total_mass()).abs() < 1e-12 * full.total_mass());
        let mut dfix = fixed_model.data();
        let g_fix = DVector::from_column_slice(gravity_torques(&fixed_model, &mut dfix, &qr).unwrap());
        let g_red = DVector::from_column_slice(gravity_torques(&reduced, &mut dred, &qr).unwrap());
        prop_assert!(rel_err(g_fix.as_slice(), g_red.as_slice()) < 1e-11);
        let m_fix = crba(&fixed_model, &mut dfix, &qr).unwrap().into_owned();
        prop_assert!(rel_err(m_fix.as_slice(), m_red.as_slice()) < 1e-11);
        // Every frame of the full model keeps its world placement.
        forward_kinematics(&full, &mut dfull, &qf).unwrap();
        forward_kinematics(&reduced, &mut dred, &qr).unwrap();
        forward_kinematics(&fixed_model, &mut dfix, &qr).unwrap();
        for f in full.frames() {
            let id_full = full.frame_id(&f.name).unwrap();
            let id_red = reduced.frame_id(&f.name).unwrap();
            let id_fix = fixed_model.frame_id(&f.name).unwrap();
            let pf = dfull.frame_position(id_full).unwrap();
            prop_assert!((pf - dred.frame_position(id_red).unwrap()).norm() < 1e-12);
            prop_assert!((pf - dfix.frame_position(id_fix).unwrap()).norm() < 1e-12);
            prop_assert!((dfull.frame_rotation(id_full).unwrap() - dred.frame_rotation(id_red).unwrap()).norm() < 1e-12);
        }
    }
}

#[test]
fn empty_lock_list_gives_the_same_model() {
    let mut rng = Rng::new(5);
    let xml = random_tree_urdf(&mut rng, 6);
    let full = Model::from_urdf_str(&xml).unwrap();
    let same = full.lock_joints(&[]).unwrap();
    assert_eq!(full.joint_names(), same.joint_names());
    let q = rng.vec(full.nv(), -1.0, 1.0);
    let v = rng.vec(full.nv(), -1.0, 1.0);
    let (mut d1, mut d2) = (full.data(), same.data());
    let t1 = DVector::from_column_slice(rnea(&full, &mut d1, &q, &v, &v).unwrap());
    let t2 = DVector::from_column_slice(rnea(&same, &mut d2, &q, &v, &v).unwrap());
    assert_eq!(t1, t2);
    assert_eq!(full.total_mass(), same.total_mass());
}

#[test]
fn locking_errors_name_the_joint() {
    let mut rng = Rng::new(9);
    let xml = random_tree_urdf(&mut rng, 4);
    let full = Model::from_urdf_str(&xml).unwrap();
    match full.lock_joints(&[("nope", 0.0)]) {
        Err(Error::UnknownName { name, .. }) => assert_eq!(name, "nope"),
        other => panic!("expected UnknownName, got {other:?}"),
    }
    let j = full.joint_names()[0].clone();
    match full.lock_joints(&[(j.as_str(), 0.1), (j.as_str(), 0.2)]) {
        Err(Error::NotMoving { joint }) => assert_eq!(joint, j),
        other => panic!("expected NotMoving, got {other:?}"),
    }
    match full.lock_joints(&[(j.as_str(), f64::NAN)]) {
        Err(Error::NonFiniteInput { .. }) => {}
        other => panic!("expected NonFiniteInput, got {other:?}"),
    }
    // A fixed joint of the URDF cannot be locked.
    if let Some(fixed) = xml
        .split("<joint name=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .find(|n| n.ends_with("_fix"))
    {
        match full.lock_joints(&[(fixed, 0.0)]) {
            Err(Error::NotMoving { joint }) => assert_eq!(joint, fixed),
            other => panic!("expected NotMoving, got {other:?}"),
        }
    }
}
