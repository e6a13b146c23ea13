//! The shipped gait skeleton URDF against the thesis (chapter 3, Appendix C) and against
//! `SkeletonParameters::thesis().to_urdf()`.
//!
//! Part 1 reads the URDF text with `urdf-rs` and runs an independent forward kinematics
//! (plain rotation matrices), so the joint signs are checked against the thesis's position
//! vectors eqs. 3.1–3.10 and 3.28 and the Appendix C code without using the engine.
//! Part 2 loads both files with the engine (`Model::from_urdf_str`) and compares the models.

use gait_dyn::model::STANDARD_GRAVITY;
use std::collections::HashMap;

use gait_dyn::gait::skeleton::{Segment, SkeletonParameters};
use nalgebra::{DVector, Matrix3, Rotation3, Unit, Vector3};

const SHIPPED: &str = include_str!("../urdf/gait_skeleton.urdf");
const PELVIS_INERTIA: &str = include_str!("../urdf/gait_skeleton_pelvis_inertia.urdf");

const JOINTS: [&str; 12] = [
    "st_ankle_flex",
    "st_ankle_add",
    "st_knee",
    "st_hip_flex",
    "st_hip_add",
    "st_hip_rot",
    "sw_hip_rot",
    "sw_hip_add",
    "sw_hip_flex",
    "sw_knee",
    "lumbar_flex",
    "lumbar_bend",
];

fn parse(xml: &str) -> urdf_rs::Robot {
    urdf_rs::read_from_string(xml).expect("URDF parses")
}

/// Deterministic pseudo-random numbers in [-1, 1) (no RNG crate needed).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn link<'a>(robot: &'a urdf_rs::Robot, name: &str) -> &'a urdf_rs::Link {
    robot
        .links
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("link {name} missing"))
}

/// World placement (R, p) of every link for joint angles `q` (by joint name), by composing
/// origin translations (all rpy are zero in this model) and axis rotations.
fn fk(
    robot: &urdf_rs::Robot,
    q: &HashMap<&str, f64>,
) -> HashMap<String, (Matrix3<f64>, Vector3<f64>)> {
    let mut pose: HashMap<String, (Matrix3<f64>, Vector3<f64>)> = HashMap::new();
    pose.insert("world".into(), (Matrix3::identity(), Vector3::zeros()));
    // Joints are listed parent-first in these files; loop until every child is placed.
    let mut remaining: Vec<&urdf_rs::Joint> = robot.joints.iter().collect();
    while !remaining.is_empty() {
        let before = remaining.len();
        remaining.retain(|j| {
            let Some(&(rp, pp)) = pose.get(&j.parent.link) else {
                return true;
            };
            let o = j.origin.xyz.0;
            assert_eq!(
                j.origin.rpy.0, [0.0; 3],
                "joint {} has a non-zero rpy",
                j.name
            );
            let angle = q.get(j.name.as_str()).copied().unwrap_or(0.0);
            let axis = Vector3::from(j.axis.xyz.0);
            let r = match j.joint_type {
                urdf_rs::JointType::Revolute => {
                    Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).into_inner()
                }
                urdf_rs::JointType::Fixed => Matrix3::identity(),
                _ => panic!("unexpected joint type in {}", j.name),
            };
            pose.insert(j.child.link.clone(), (rp * r, pp + rp * Vector3::from(o)));
            false
        });
        assert!(remaining.len() < before, "tree is disconnected");
    }
    pose
}

fn com_world(
    robot: &urdf_rs::Robot,
    pose: &HashMap<String, (Matrix3<f64>, Vector3<f64>)>,
    name: &str,
) -> Vector3<f64> {
    let (r, p) = pose[name];
    p + r * Vector3::from(link(robot, name).inertial.origin.xyz.0)
}

fn ry(a: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), a).into_inner()
}
fn rx(a: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), a).into_inner()
}
fn rz(a: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), a).into_inner()
}

#[test]
fn shipped_file_has_the_design_joint_tree() {
    let robot = parse(SHIPPED);
    let revolute: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| matches!(j.joint_type, urdf_rs::JointType::Revolute))
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(revolute, JOINTS);
    let axis = |n: &str| {
        robot
            .joints
            .iter()
            .find(|j| j.name == n)
            .unwrap()
            .axis
            .xyz
            .0
    };
    for (n, a) in [
        ("st_ankle_flex", [0.0, 1.0, 0.0]),
        ("st_ankle_add", [1.0, 0.0, 0.0]),
        ("st_knee", [0.0, 1.0, 0.0]),
        ("st_hip_flex", [0.0, 1.0, 0.0]),
        ("st_hip_add", [1.0, 0.0, 0.0]),
        ("st_hip_rot", [0.0, 0.0, 1.0]),
        ("sw_hip_rot", [0.0, 0.0, 1.0]),
        ("sw_hip_add", [1.0, 0.0, 0.0]),
        ("sw_hip_flex", [0.0, 1.0, 0.0]),
        ("sw_knee", [0.0, 1.0, 0.0]),
        ("lumbar_flex", [0.0, 1.0, 0.0]),
        ("lumbar_bend", [1.0, 0.0, 0.0]),
    ] {
        assert_eq!(axis(n), a, "axis of {n}");
    }
    // Massless intermediate links have no <inertial> (urdf-rs reads it as zero).
    for name in [
        "st_ankle_flex_link",
        "st_hip_flex_link",
        "st_hip_add_link",
        "sw_hip_rot_link",
        "sw_hip_add_link",
        "lumbar_flex_link",
        "swing_toe",
        "shoulder",
    ] {
        assert_eq!(
            link(&robot, name).inertial.mass.value,
            0.0,
            "{name} is massless"
        );
    }
}

/// Every mass, COM and inertia of the shipped file equals the thesis's Appendix C numbers
/// (`SkeletonParameters::thesis()`), and the total is BW = 71.953 kg.
#[test]
fn shipped_file_carries_the_thesis_parameters() {
    let robot = parse(SHIPPED);
    let t = SkeletonParameters::thesis();
    let mut total = 0.0;
    for s in Segment::ALL {
        let p = t.segment(s);
        let l = link(&robot, s.link_name());
        let i = &l.inertial;
        assert_eq!(i.mass.value, p.mass, "{} mass", s.link_name());
        let com = i.origin.xyz.0;
        let expect = match s {
            Segment::Pelvis => [0.0, p.com_offset(), 0.0],
            Segment::SwingThigh | Segment::SwingShank => [0.0, 0.0, -p.com_offset()],
            _ => [0.0, 0.0, p.com_offset()],
        };
        for k in 0..3 {
            // The file prints the exact products (0.24070104); f64 products may differ by an ulp.
            assert!(
                (com[k] - expect[k]).abs() < 1e-15,
                "{} COM {com:?} vs {expect:?}",
                s.link_name()
            );
        }
        assert_eq!(
            [i.inertia.ixx, i.inertia.iyy, i.inertia.izz],
            p.inertia,
            "{} inertia",
            s.link_name()
        );
        assert_eq!([i.inertia.ixy, i.inertia.ixz, i.inertia.iyz], [0.0; 3]);
        total += i.mass.value;
    }
    assert!((total - 71.953).abs() < 1e-9);
    assert_eq!(link(&robot, "pelvis").inertial.inertia.ixx, 0.0);
}

/// `thesis().to_urdf()` is the shipped file up to comments: same joints in the same order,
/// parents, children, origins, axes, and the same inertials.
#[test]
fn written_urdf_equals_the_shipped_file() {
    let a = parse(SHIPPED);
    let b = parse(&SkeletonParameters::thesis().to_urdf());
    assert_eq!(a.name, b.name);
    assert_eq!(a.joints.len(), b.joints.len());
    for (ja, jb) in a.joints.iter().zip(b.joints.iter()) {
        assert_eq!(ja.name, jb.name);
        assert_eq!(ja.parent.link, jb.parent.link, "{}", ja.name);
        assert_eq!(ja.child.link, jb.child.link, "{}", ja.name);
        assert_eq!(ja.axis.xyz.0, jb.axis.xyz.0, "{}", ja.name);
        for k in 0..3 {
            assert!(
                (ja.origin.xyz.0[k] - jb.origin.xyz.0[k]).abs() < 1e-15,
                "{}",
                ja.name
            );
        }
        assert_eq!(
            std::mem::discriminant(&ja.joint_type),
            std::mem::discriminant(&jb.joint_type)
        );
    }
    let names = |r: &urdf_rs::Robot| r.links.iter().map(|l| l.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    for la in &a.links {
        let lb = link(&b, &la.name);
        let (ia, ib) = (&la.inertial, &lb.inertial);
        assert!((ia.mass.value - ib.mass.value).abs() < 1e-15, "{}", la.name);
        for k in 0..3 {
            assert!(
                (ia.origin.xyz.0[k] - ib.origin.xyz.0[k]).abs() < 1e-15,
                "{}",
                la.name
            );
        }
        let ina = [ia.inertia.ixx, ia.inertia.iyy, ia.inertia.izz];
        let inb = [ib.inertia.ixx, ib.inertia.iyy, ib.inertia.izz];
        assert_eq!(ina, inb, "{}", la.name);
    }
}

/// The benchmark variant differs from the shipped file only in the pelvis inertia.
#[test]
fn pelvis_inertia_variant_differs_only_in_pelvis_inertia() {
    let a = parse(SHIPPED);
    let b = parse(PELVIS_INERTIA);
    assert_eq!(a.joints.len(), b.joints.len());
    for (ja, jb) in a.joints.iter().zip(b.joints.iter()) {
        assert_eq!(ja.name, jb.name);
        assert_eq!(ja.parent.link, jb.parent.link);
        assert_eq!(ja.child.link, jb.child.link);
        assert_eq!(ja.axis.xyz.0, jb.axis.xyz.0);
        assert_eq!(ja.origin.xyz.0, jb.origin.xyz.0, "{}", ja.name);
    }
    for la in &a.links {
        let (ia, ib) = (&la.inertial, &link(&b, &la.name).inertial);
        assert_eq!(ia.mass.value, ib.mass.value);
        assert_eq!(ia.origin.xyz.0, ib.origin.xyz.0);
        let ina = [ia.inertia.ixx, ia.inertia.iyy, ia.inertia.izz];
        let inb = [ib.inertia.ixx, ib.inertia.iyy, ib.inertia.izz];
        if la.name == "pelvis" {
            assert_eq!(ina, [0.0; 3]);
            assert_eq!(inb, [0.01; 3]);
        } else {
            assert_eq!(ina, inb, "{}", la.name);
        }
    }
}

/// Joint signs against the thesis's position vectors. Tolerance 1e-12 m (rounding only):
/// these are identities, not approximations.
#[test]
fn kinematics_match_the_thesis_position_vectors() {
    let robot = parse(SHIPPED);
    let t = SkeletonParameters::thesis();
    let (l1, l2, l3, l4, l5, l6) = (
        t.stance_shank.length,
        t.stance_thigh.length,
        t.pelvis.length,
        t.swing_thigh.length,
        t.swing_shank.length,
        t.torso.length,
    );
    let (a1, a2, a3, a4, a5, a6) = (
        t.stance_shank.com_offset(),
        t.stance_thigh.com_offset(),
        t.pelvis.com_offset(),
        t.swing_thigh.com_offset(),
        t.swing_shank.com_offset(),
        t.torso.com_offset(),
    );
    let mut rng = Lcg(7);
    for _ in 0..50 {
        let phi1 = 0.4 * rng.next();
        let psi1 = 0.2 * rng.next();
        let phi2 = 0.4 * rng.next();
        let phi3 = 0.3 * rng.next();
        let psi3 = 0.3 * rng.next();
        let theta3 = 0.3 * rng.next();
        let phi4 = 0.6 * rng.next();
        let phi5 = 0.8 * rng.next();
        let close = |a: Vector3<f64>, b: Vector3<f64>, what: &str| {
            assert!((a - b).norm() < 1e-12, "{what}: tree {a:?} thesis {b:?}");
        };

        // Stance shank with psi1 (eqs. 3.1, 3.2 hold for any psi1).
        let q: HashMap<&str, f64> = [("st_ankle_flex", phi1), ("st_ankle_add", psi1)].into();
        let pose = fk(&robot, &q);
        let u1 = Vector3::new(
            psi1.cos() * phi1.sin(),
            -psi1.sin(),
            psi1.cos() * phi1.cos(),
        );
        close(
            com_world(&robot, &pose, "stance_shank"),
            a1 * u1,
            "r1 (3.1)",
        );
        close(pose["stance_thigh"].1, l1 * u1, "r_KST (3.2)");

        // The rest with psi1 = psi4 = 0, the thesis's 6-DOF setting, through the map of the
        // design note: st_knee = phi2 - phi1, st_hip_flex = phi3 - phi2, ...
        let q: HashMap<&str, f64> = [
            ("st_ankle_flex", phi1),
            ("st_knee", phi2 - phi1),
            ("st_hip_flex", phi3 - phi2),
            ("st_hip_add", psi3),
            ("st_hip_rot", theta3),
            ("sw_hip_rot", -theta3),
            ("sw_hip_add", -psi3),
            ("sw_hip_flex", phi4 - phi3),
            ("sw_knee", phi5 - phi4),
        ]
        .into();
        let pose = fk(&robot, &q);
        let u = |phi: f64| Vector3::new(phi.sin(), 0.0, phi.cos());
        let down = |phi: f64| Vector3::new(-phi.sin(), 0.0, -phi.cos());
        let r_kst = l1 * u(phi1);
        close(
            com_world(&robot, &pose, "stance_thigh"),
            r_kst + a2 * u(phi2),
            "r2 (3.3)",
        );
        let r_hst = r_kst + l2 * u(phi2);
        close(pose["pelvis"].1, r_hst, "r_HST (3.4)");
        // Eq. 3.5 / the ID code's C1 = R_y(phi3) R_x(psi3) R_z(theta3).
        let c1 = ry(phi3) * rx(psi3) * rz(theta3);
        assert!(
            (pose["pelvis"].0 - c1).norm() < 1e-12,
            "pelvis orientation = C1"
        );
        let r3x = -phi3.cos() * theta3.sin() + theta3.cos() * phi3.sin() * psi3.sin();
        let r3y = theta3.cos() * psi3.cos();
        let r3z = theta3.sin() * phi3.sin() + theta3.cos() * phi3.cos() * psi3.sin();
        let e3 = Vector3::new(r3x, r3y, r3z);
        let r3 = r_hst + a3 * e3;
        close(com_world(&robot, &pose, "pelvis"), r3, "r3 (3.5)");
        let r_hsw = r_hst + l3 * e3;
        close(pose["swing_thigh"].1, r_hsw, "r_HSW (3.6)");
        assert!(
            (pose["swing_thigh"].0 - ry(phi4)).norm() < 1e-12,
            "swing thigh = R_y(phi4)"
        );
        close(
            com_world(&robot, &pose, "swing_thigh"),
            r_hsw + a4 * down(phi4),
            "r4 (3.7)",
        );
        let r_ksw = r_hsw + l4 * down(phi4);
        close(pose["swing_shank"].1, r_ksw, "r_KSW (3.8)");
        close(
            com_world(&robot, &pose, "swing_shank"),
            r_ksw + a5 * down(phi5),
            "r5 (3.9)",
        );
        close(pose["swing_toe"].1, r_ksw + l5 * down(phi5), "rtoe");
        // Torso with the lumbar joints at 0: r6 = r3 + C1 (0,0,a6), rcrutch = r3 + C1 (0,a3,L6).
        close(
            com_world(&robot, &pose, "torso"),
            r3 + c1 * Vector3::new(0.0, 0.0, a6),
            "r6",
        );
        close(
            pose["shoulder"].1,
            r3 + c1 * Vector3::new(0.0, a3, l6),
            "rcrutch (3.28)",
        );
        close(
            pose["shoulder"].1,
            r_hsw + l6 * (c1 * Vector3::z()),
            "shoulder above the swing hip",
        );

        // Torso tilt psi6 (lumbar_bend), FD code: r6 = r3 + C2.C1.(0,0,a6), C2 = R_x(psi6),
        // exact when theta3 = phi3 = 0 (then C1 = R_x(psi3) commutes with C2).
        let psi6 = 0.4 * rng.next();
        let q: HashMap<&str, f64> = [
            ("st_ankle_flex", phi1),
            ("st_knee", phi2 - phi1),
            ("st_hip_flex", -phi2),
            ("st_hip_add", psi3),
            ("lumbar_bend", psi6),
        ]
        .into();
        let pose = fk(&robot, &q);
        let r_hst = l1 * u(phi1) + l2 * u(phi2);
        let c1 = rx(psi3);
        let r3 = r_hst + c1 * Vector3::new(0.0, a3, 0.0);
        let c2 = rx(psi6);
        close(
            com_world(&robot, &pose, "torso"),
            r3 + c2 * c1 * Vector3::new(0.0, 0.0, a6),
            "r6 (FD)",
        );
        close(
            pose["shoulder"].1,
            r3 + c2 * c1 * Vector3::new(0.0, a3, l6),
            "rcrutch (FD)",
        );
        // Eq. 3.10 (ID code, pelvis level): r6 = r3 + a6 (sin phi6 cos psi6, -sin psi6, cos phi6 cos psi6)
        // with phi6 = lumbar_flex, psi6 = lumbar_bend.
        let phi6 = 0.3 * rng.next();
        let q: HashMap<&str, f64> = [
            ("st_ankle_flex", phi1),
            ("st_knee", phi2 - phi1),
            ("st_hip_flex", -phi2),
            ("lumbar_flex", phi6),
            ("lumbar_bend", psi6),
        ]
        .into();
        let pose = fk(&robot, &q);
        let r3 = r_hst + Vector3::new(0.0, a3, 0.0);
        let e6 = Vector3::new(
            phi6.sin() * psi6.cos(),
            -psi6.sin(),
            phi6.cos() * psi6.cos(),
        );
        close(com_world(&robot, &pose, "torso"), r3 + a6 * e6, "r6 (3.10)");
    }
}

// ---------------------------------------------------------------------------------------
// Part 2: through the engine.

use gait_dyn::algorithms::{aba, crba, forward_kinematics, potential_energy, rnea};
use gait_dyn::gait::skeleton::Sex;
use gait_dyn::model::Model;

fn shipped_model() -> Model {
    Model::from_urdf(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/urdf/gait_skeleton.urdf"
    ))
    .expect("shipped URDF loads")
}

fn random_vec(rng: &mut Lcg, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| scale * rng.next()).collect()
}

/// The engine reads `thesis().to_urdf()` to the same model as the shipped file: joint order,
/// total mass, every body inertia, frame placements, mass matrix and inverse dynamics at
/// random states (tolerances: rounding of 12-decimal URDF numbers, 1e-12 relative).
#[test]
fn engine_reads_the_written_urdf_to_the_shipped_model() {
    let a = shipped_model();
    let b =
        Model::from_urdf_str(&SkeletonParameters::thesis().to_urdf()).expect("written URDF loads");
    // Same coordinates in the same (engine-defined) order; the set is the design's 12.
    assert_eq!(a.joint_names(), b.joint_names());
    let mut names: Vec<&str> = a.joint_names().iter().map(String::as_str).collect();
    names.sort_unstable();
    let mut expect = JOINTS.to_vec();
    expect.sort_unstable();
    assert_eq!(names, expect);
    assert_eq!(a.nq(), 12);
    assert!(
        (a.total_mass() - 71.953).abs() < 1e-9,
        "total {}",
        a.total_mass()
    );
    assert!((b.total_mass() - 71.953).abs() < 1e-9);
    assert_eq!(a.body_inertias().len(), b.body_inertias().len());
    for (i, (ia, ib)) in a.body_inertias().iter().zip(b.body_inertias()).enumerate() {
        assert!((ia.mass - ib.mass).abs() < 1e-12, "body {i} mass");
        assert!((ia.h - ib.h).norm() < 1e-12, "body {i} first moment");
        assert!((ia.inertia - ib.inertia).norm() < 1e-12, "body {i} inertia");
    }
    let frames = [
        "stance_shank",
        "stance_thigh",
        "pelvis",
        "swing_thigh",
        "swing_shank",
        "torso",
        "shoulder",
        "swing_toe",
    ];
    let robot = parse(SHIPPED);
    let (mut da, mut db) = (a.data(), b.data());
    let mut rng = Lcg(11);
    for _ in 0..20 {
        let q = random_vec(&mut rng, 12, 0.6);
        let v = random_vec(&mut rng, 12, 2.0);
        let acc = random_vec(&mut rng, 12, 5.0);
        forward_kinematics(&a, &mut da, &q).unwrap();
        forward_kinematics(&b, &mut db, &q).unwrap();
        let qmap: HashMap<&str, f64> = a
            .joint_names()
            .iter()
            .map(String::as_str)
            .zip(q.iter().copied())
            .collect();
        let independent = fk(&robot, &qmap);
        for f in frames {
            let (fa, fb) = (a.frame_id(f).unwrap(), b.frame_id(f).unwrap());
            let (pa, pb) = (
                da.frame_placement(fa).unwrap(),
                db.frame_placement(fb).unwrap(),
            );
            assert!(
                (pa.translation.vector - pb.translation.vector).norm() < 1e-12,
                "{f}"
            );
            assert!(
                (pa.rotation.to_rotation_matrix().into_inner()
                    - pb.rotation.to_rotation_matrix().into_inner())
                .norm()
                    < 1e-12
            );
            // ... and both agree with the independent forward kinematics of part 1.
            assert!(
                (pa.translation.vector - independent[f].1).norm() < 1e-12,
                "{f} vs FK"
            );
        }
        let ma = crba(&a, &mut da, &q).unwrap().into_owned();
        let mb = crba(&b, &mut db, &q).unwrap().into_owned();
        assert!(
            (&ma - &mb).norm() < 1e-12 * ma.norm(),
            "mass matrices differ"
        );
        let ta = DVector::from_column_slice(rnea(&a, &mut da, &q, &v, &acc).unwrap());
        let tb = DVector::from_column_slice(rnea(&b, &mut db, &q, &v, &acc).unwrap());
        assert!(
            (&ta - &tb).norm() < 1e-12 * ta.norm(),
            "inverse dynamics differs"
        );
    }
}

/// The point-mass pelvis gives the full tree a null motion: the pelvis spinning about the
/// hip-to-hip line (st_hip_flex at q = 0) with sw_hip_flex and lumbar_flex counter-rotating
/// moves no mass. M is singular at every configuration; the 0.01 kg m^2 pelvis of the
/// benchmark variant removes it.
#[test]
fn point_mass_pelvis_makes_the_full_tree_singular() {
    let a = shipped_model();
    let r = Model::from_urdf(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/urdf/gait_skeleton_pelvis_inertia.urdf"
    ))
    .unwrap();
    let mut da = a.data();
    let mut dr = r.data();
    let idx = |n: &str| a.joint_index(n).unwrap();
    let zero = vec![0.0; 12];
    let m0 = crba(&a, &mut da, &zero).unwrap().into_owned();
    let mut null = nalgebra::DVector::zeros(12);
    null[idx("st_hip_flex")] = 1.0;
    null[idx("sw_hip_flex")] = -1.0;
    null[idx("lumbar_flex")] = -1.0;
    assert!(
        (&m0 * &null).norm() < 1e-12,
        "M * null = {}",
        (&m0 * &null).norm()
    );
    let mut rng = Lcg(5);
    for _ in 0..10 {
        let q = random_vec(&mut rng, 12, 0.5);
        let m = crba(&a, &mut da, &q).unwrap().into_owned();
        let eig = nalgebra::SymmetricEigen::new(m.clone()).eigenvalues;
        let (min, max) = (eig.min(), eig.max());
        let mut sorted: Vec<f64> = eig.iter().copied().collect();
        sorted.sort_by(f64::total_cmp);
        eprintln!(
            "eigenvalues of M: smallest {:e}, next {:.4}, largest {:.3}",
            sorted[0], sorted[1], max
        );
        assert!(
            min.abs() < 1e-12 * max,
            "smallest eigenvalue {min} (largest {max})"
        );
        assert!(
            sorted[1] > 1e-3,
            "only one null motion: next eigenvalue {}",
            sorted[1]
        );
        let eig_r =
            nalgebra::SymmetricEigen::new(crba(&r, &mut dr, &q).unwrap().into_owned()).eigenvalues;
        eprintln!(
            "pelvis-inertia variant: smallest eigenvalue {:.5}",
            eig_r.min()
        );
        assert!(
            eig_r.min() > 1e-3,
            "regularised smallest eigenvalue {}",
            eig_r.min()
        );
        // Forward dynamics refuses the singular tree instead of returning noise.
        assert!(aba(&a, &mut da, &q, &zero, &zero).is_err());
        assert!(aba(&r, &mut dr, &q, &zero, &zero).is_ok());
    }
}

/// A de Leva subject's URDF weighs the subject, and its potential energy at the zero pose is
/// g times the sum of m_i times COM heights built by hand from the segment parameters.
#[test]
fn de_leva_subject_urdf_loads_with_the_right_mass_and_com_heights() {
    let p = SkeletonParameters::de_leva(64.0, 1.68, Sex::Female).unwrap();
    let model = Model::from_urdf_str(&p.to_urdf()).unwrap();
    assert!((model.total_mass() - 64.0).abs() < 1e-9);
    let (l1, l2, l4) = (
        p.stance_shank.length,
        p.stance_thigh.length,
        p.swing_thigh.length,
    );
    let heights = [
        (p.stance_shank.mass, p.stance_shank.com_offset()),
        (p.stance_thigh.mass, l1 + p.stance_thigh.com_offset()),
        (p.pelvis.mass, l1 + l2),
        (p.swing_thigh.mass, l1 + l2 - p.swing_thigh.com_offset()),
        (
            p.swing_shank.mass,
            l1 + l2 - l4 - p.swing_shank.com_offset(),
        ),
        (p.torso.mass, l1 + l2 + p.torso.com_offset()),
    ];
    let expect: f64 = heights.iter().map(|(m, z)| STANDARD_GRAVITY * m * z).sum();
    let mut d = model.data();
    let pe = potential_energy(&model, &mut d, &[0.0; 12]).unwrap();
    assert!((pe - expect).abs() < 1e-9 * expect, "PE {pe} vs {expect}");
}
