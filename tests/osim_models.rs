//! The shipped public OpenSim models (tests/data/opensim/models/, see its README, and the
//! gait2354, arm26 and double-pendulum files the signal tests ship) read into
//! `OsimModel`: counts, names and numbers as in the files, and body poses composed from the
//! parsed frames, axes and functions equal to OpenSim 4.6's (tests/data/opensim/kinematics.json,
//! made by tests/reference/opensim/kinematics.py).

// Numbers are quoted digit for digit as the .osim files print them.
#![allow(clippy::excessive_precision)]

use gait_dyn::io::osim::{BodyRef, Function, JointType, MotionType, OsimModel, Speeds};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use std::collections::HashMap;

const MODELS: &str = "tests/data/opensim/models";

/// Reads a model by its path from the repository root.
fn load(file: &str) -> OsimModel {
    OsimModel::from_file(format!("{}/{file}", env!("CARGO_MANIFEST_DIR")))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn model(file: &str) -> OsimModel {
    load(&format!("{MODELS}/{file}"))
}

#[test]
fn gait2354_structure_and_numbers_as_in_the_file() {
    let m = load("data/opensim_gait2354/subject01_simbody.osim");
    assert_eq!(m.version, 40000);
    assert_eq!(m.name, "subject01");
    assert_eq!(m.ground, "ground");
    assert_eq!(m.gravity, Vector3::new(0.0, -9.8066499999999994, 0.0));
    assert_eq!(m.bodies.len(), 12);
    assert_eq!(m.joints.len(), 12);
    assert!(m.joints.iter().all(|j| j.kind == JointType::Custom));
    let names: Vec<&str> = m.coordinates().map(|(_, c)| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "pelvis_tilt",
            "pelvis_list",
            "pelvis_rotation",
            "pelvis_tx",
            "pelvis_ty",
            "pelvis_tz",
            "hip_flexion_r",
            "hip_adduction_r",
            "hip_rotation_r",
            "knee_angle_r",
            "ankle_angle_r",
            "subtalar_angle_r",
            "mtp_angle_r",
            "hip_flexion_l",
            "hip_adduction_l",
            "hip_rotation_l",
            "knee_angle_l",
            "ankle_angle_l",
            "subtalar_angle_l",
            "mtp_angle_l",
            "lumbar_extension",
            "lumbar_bending",
            "lumbar_rotation"
        ]
    );
    let pelvis = m.body("pelvis").unwrap();
    assert_eq!(pelvis.mass, 11.3751712907406);
    assert_eq!(
        pelvis.mass_center,
        Vector3::new(-0.072437600000000005, 0.0, 0.0)
    );
    assert_eq!(
        pelvis.inertia,
        [
            0.099292500000000006,
            0.0841282,
            0.055924500000000002,
            0.0,
            0.0,
            0.0
        ]
    );
    assert_eq!(m.body("femur_r").unwrap().mass, 8.9840382307628808);
    // The right knee: its angle about z, and the tibia translating along splines of it.
    let knee = m.joint("knee_r").unwrap();
    assert_eq!(knee.coordinates.len(), 1);
    let c = &knee.coordinates[0];
    assert_eq!(c.name, "knee_angle_r");
    assert_eq!(c.range, [-2.0943950999999998, 0.17453293]);
    assert_eq!(c.motion_type, MotionType::Rotational);
    assert!(!c.locked && !c.clamped && !c.prescribed);
    let tx = &knee.transform.axes[3];
    assert_eq!(tx.coordinate, Some(0));
    assert_eq!(tx.axis, Vector3::x());
    let Function::Multiplier { scale, function } = &tx.function else {
        panic!("knee_r translation1 is {:?}", tx.function)
    };
    assert_eq!(*scale, 1.14724);
    let Function::SimmSpline(s) = function.as_ref() else {
        panic!("knee_r translation1 wraps {function:?}")
    };
    assert_eq!(s.x().len(), 12);
    assert_eq!(s.x()[0], -2.0944);
    assert_eq!(s.x()[7], 0.197344);
    assert_eq!(s.y()[7], -0.005227);
    assert_eq!(s.y()[11], -0.00525);
    // A spline through its knots: the function's value at a knot is scale × y (to rounding:
    // OpenSim's bisection may evaluate a knot on the piece to its left).
    assert!((tx.function.value(s.x()[7]) - 1.14724 * -0.005227).abs() < 1e-17);
    assert_eq!(knee.transform.axes[5].coordinate, None);
    assert!(knee.transform.axes[5].function.is_constant());
    // Parent and child frames.
    let hip = m.joint("hip_r").unwrap();
    assert_eq!(hip.parent.body, BodyRef::Body(0));
    assert_eq!(hip.parent.path, "pelvis_offset");
    assert_eq!(
        hip.parent.translation,
        Vector3::new(
            -0.072437600000000005,
            -0.067724500000000007,
            0.085552199999999995
        )
    );
    let pelvis_joint = m.joint("ground_pelvis").unwrap();
    assert_eq!(pelvis_joint.parent.body, BodyRef::Ground);
    assert_eq!(pelvis_joint.coordinates[4].name, "pelvis_ty");
    assert_eq!(
        pelvis_joint.coordinates[4].default_value,
        1.0149999999999999
    );
    assert_eq!(pelvis_joint.coordinates[4].range, [-1.0, 2.0]);
    assert_eq!(
        pelvis_joint.coordinates[4].motion_type,
        MotionType::Translational
    );
    assert_eq!(m.constraints.len(), 0);
    // 54 muscles (inverse dynamics excludes them) among the skipped components.
    let muscles = m
        .skipped
        .iter()
        .filter(|c| c.owner == "ForceSet" && c.kind == "Thelen2003Muscle")
        .count();
    assert_eq!(muscles, 54);
    assert!(m.skipped.iter().any(|c| c.owner == "MarkerSet"));
}

#[test]
fn joint_types_and_constraints_of_the_public_models() {
    let walker = model("WalkerModel.osim");
    let planar = walker
        .joints
        .iter()
        .find(|j| j.kind == JointType::Planar)
        .unwrap();
    assert_eq!(planar.coordinates.len(), 3);
    assert_eq!(planar.coordinates[0].motion_type, MotionType::Rotational);
    assert_eq!(planar.transform.axes[0].axis, Vector3::z());
    assert_eq!(planar.transform.axes[3].coordinate, Some(1));
    assert_eq!(planar.transform.axes[4].coordinate, Some(2));

    let soccer = model("SoccerKickingModel.osim");
    let free = soccer
        .joints
        .iter()
        .find(|j| j.kind == JointType::Free)
        .unwrap();
    assert_eq!(free.speeds, Speeds::AngularVelocity);
    let err = soccer
        .require_coordinate_rates("SoccerKickingModel.osim")
        .unwrap_err();
    assert!(
        err.to_string()
            .contains(&format!("FreeJoint '{}'", free.name)),
        "{err}"
    );
    assert_eq!(soccer.constraints.len(), 1);
    assert_eq!(soccer.constraints[0].kind, "CoordinateCouplerConstraint");

    let raj = model("Rajagopal2016.osim");
    assert_eq!(raj.constraints.len(), 2);
    assert!(raj.joints.iter().any(|j| j.kind == JointType::Universal));
    raj.require_coordinate_rates("Rajagopal2016.osim").unwrap();
}

type Pose = (Matrix3<f64>, Vector3<f64>);

/// Every body's pose in ground, composed from the parsed joints: ground → parent body →
/// parent frame F → X_FM(q) → child frame M → child body.
fn body_poses(m: &OsimModel, q_by_name: &HashMap<String, f64>) -> Vec<Pose> {
    let mut pose: Vec<Option<Pose>> = vec![None; m.bodies.len()];
    let mut progress = true;
    while progress {
        progress = false;
        for j in &m.joints {
            let BodyRef::Body(child) = j.child.body else {
                panic!("joint '{}' has ground as its child", j.name)
            };
            if pose[child].is_some() {
                continue;
            }
            let parent = match j.parent.body {
                BodyRef::Ground => (Matrix3::identity(), Vector3::zeros()),
                BodyRef::Body(b) => match pose[b] {
                    Some(p) => p,
                    None => continue,
                },
            };
            let q: Vec<f64> = j.coordinates.iter().map(|c| q_by_name[&c.name]).collect();
            let (r_fm, p_fm) = j.transform.transform(&q);
            // Ground → F.
            let r_gf = parent.0 * j.parent.rotation;
            let p_gf = parent.1 + parent.0 * j.parent.translation;
            // Ground → M.
            let r_gm = r_gf * r_fm;
            let p_gm = p_gf + r_gf * p_fm;
            // Child body B with M = X_BM: R_GB = R_GM R_BMᵀ, p_GB = p_GM − R_GB p_BM.
            let r_gb = r_gm * j.child.rotation.transpose();
            let p_gb = p_gm - r_gb * j.child.translation;
            pose[child] = Some((r_gb, p_gb));
            progress = true;
        }
    }
    pose.into_iter()
        .enumerate()
        .map(|(i, p)| p.unwrap_or_else(|| panic!("body '{}' is not reached", m.bodies[i].name)))
        .collect()
}

#[test]
fn body_poses_equal_opensim46() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/opensim/kinematics.json"
    ))
    .unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let models = reference["models"].as_array().unwrap();
    assert_eq!(models.len(), 12);
    let mut worst = 0.0f64;
    for r in models {
        let file = r["file"].as_str().unwrap();
        let m = load(file);
        let names: Vec<&str> = m.coordinates().map(|(_, c)| c.name.as_str()).collect();
        let expected: Vec<&str> = r["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(names, expected, "{file}: coordinate order");
        let types: Vec<&str> = r["motion_types"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        for ((_, c), t) in m.coordinates().zip(&types) {
            let want = match *t {
                "1" => MotionType::Rotational,
                "2" => MotionType::Translational,
                "3" => MotionType::Coupled,
                other => panic!("{file}: motion type {other}"),
            };
            assert_eq!(c.motion_type, want, "{file}: {}", c.name);
        }
        let bodies: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
        let expected_bodies: Vec<&str> = r["bodies"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(bodies, expected_bodies, "{file}: bodies");
        for p in r["poses"].as_array().unwrap() {
            let q: HashMap<String, f64> = expected
                .iter()
                .zip(p["q"].as_array().unwrap())
                .map(|(n, v)| (n.to_string(), v.as_f64().unwrap()))
                .collect();
            let poses = body_poses(&m, &q);
            for (b, (r_gb, p_gb)) in m.bodies.iter().zip(&poses) {
                let want = &p["bodies"][&b.name];
                for i in 0..3 {
                    let dp = (p_gb[i] - want["p"][i].as_f64().unwrap()).abs();
                    worst = worst.max(dp);
                    assert!(dp < 1e-12, "{file}: body {} p[{i}] off by {dp:e}", b.name);
                    for k in 0..3 {
                        let dr = (r_gb[(i, k)] - want["R"][i][k].as_f64().unwrap()).abs();
                        worst = worst.max(dr);
                        assert!(
                            dr < 1e-12,
                            "{file}: body {} R[{i}][{k}] off by {dr:e}",
                            b.name
                        );
                    }
                }
            }
        }
    }
    eprintln!("largest difference from OpenSim 4.6 over all body poses: {worst:e}");
}
