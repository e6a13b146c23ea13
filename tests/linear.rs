//! Explicit linear coordinates q = G·z + q0 (RBDA ch. 8): locking equals ABA on the reduced
//! tree and a URDF written with those joints fixed; `<mimic>` models load and run; singular
//! GᵀMG is reported by coordinate; dimension checks; no heap allocation per evaluation.

mod common;

use common::{random_tree_urdf, rel_err, Rng};
use gait_dyn::algorithms::*;
use gait_dyn::error::Error;
use gait_dyn::io::LoadError;
use gait_dyn::linear::LinearCoordinates;
use gait_dyn::model::Model;
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

// ---------------------------------------------------------------- allocation counter
struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
fn bump() {
    let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
}
// SAFETY: forwards to the system allocator; the counter is a const-initialised thread-local
// Cell, which neither allocates nor has a destructor.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

// ---------------------------------------------------------------- helpers
const SKELETON: &str = include_str!("../urdf/gait_skeleton.urdf");
const SKELETON_PELVIS_INERTIA: &str = include_str!("../urdf/gait_skeleton_pelvis_inertia.urdf");

/// Rewrites a joint of the skeleton URDF (unit axis, rpy = 0) as a fixed joint at `value`.
fn fix_joint(xml: &str, name: &str, value: f64) -> String {
    let start = xml
        .find(&format!("<joint name=\"{name}\""))
        .unwrap_or_else(|| panic!("joint {name} in the URDF"));
    let end = start + xml[start..].find("</joint>").unwrap() + "</joint>".len();
    let block = &xml[start..end];
    let attr = |tag: &str, key: &str| -> String {
        let t = block.find(&format!("<{tag} ")).unwrap();
        let k = t + block[t..].find(&format!("{key}=\"")).unwrap() + key.len() + 2;
        let e = k + block[k..].find('"').unwrap();
        block[k..e].to_string()
    };
    assert_eq!(
        attr("origin", "rpy"),
        "0 0 0",
        "{name}: helper needs rpy = 0"
    );
    let rpy = match attr("axis", "xyz").as_str() {
        "1 0 0" => format!("{value} 0 0"),
        "0 1 0" => format!("0 {value} 0"),
        "0 0 1" => format!("0 0 {value}"),
        other => panic!("{name}: helper needs a unit axis, got {other}"),
    };
    let fixed = format!(
        r#"<joint name="{name}" type="fixed"><parent link="{}"/><child link="{}"/><origin xyz="{}" rpy="{rpy}"/></joint>"#,
        attr("parent", "link"),
        attr("child", "link"),
        attr("origin", "xyz"),
    );
    format!("{}{}{}", &xml[..start], fixed, &xml[end..])
}

/// Column of coordinate `name` of `lc` in a reduced model's joint order.
fn reduced_index(reduced: &Model, lc: &LinearCoordinates) -> Vec<usize> {
    lc.names()
        .iter()
        .map(|n| reduced.joint_index(n).unwrap())
        .collect()
}

/// Picks a random subset of joints to lock, with random values.
fn random_locks(model: &Model, rng: &mut Rng) -> Vec<(String, f64)> {
    let n = model.nq();
    let mut locks = Vec::new();
    for i in 0..n {
        if locks.len() + 1 < n && rng.below(3) == 0 {
            locks.push((model.joint_names()[i].clone(), rng.uniform(-1.0, 1.0)));
        }
    }
    locks
}

// ---------------------------------------------------------------- locking
proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// `LinearCoordinates::locking` equals ABA, RNEA and CRBA on `model.lock_joints(...)` for
    /// random trees, random locks, random states.
    #[test]
    fn locking_equals_lock_joints(tape in common::tape(), n in 2usize..9) {
        let mut rng = Rng::from_tape(tape);
        let model = Model::from_urdf_str(&random_tree_urdf(&mut rng, n)).unwrap();
        let locks = random_locks(&model, &mut rng);
        let lock_refs: Vec<(&str, f64)> = locks.iter().map(|(s, v)| (s.as_str(), *v)).collect();
        let lc = LinearCoordinates::locking(&model, &lock_refs).unwrap();
        let reduced = model.lock_joints(&lock_refs).unwrap();
        prop_assert_eq!(lc.nz(), reduced.nq());
        let idx = reduced_index(&reduced, &lc);
        let nz = lc.nz();
        let z = rng.vec(nz, -1.5, 1.5);
        let zd = rng.vec(nz, -2.0, 2.0);
        let zdd = rng.vec(nz, -3.0, 3.0);
        let tz = rng.vec(nz, -5.0, 5.0);
        let to_red = |x: &[f64]| {
            let mut y = vec![0.0; nz];
            for (c, &i) in idx.iter().enumerate() {
                y[i] = x[c];
            }
            y
        };
        let from_red = |y: &[f64]| idx.iter().map(|&i| y[i]).collect::<Vec<f64>>();
        let (zr, zdr, zddr, tzr) = (to_red(&z), to_red(&zd), to_red(&zdd), to_red(&tz));
        let mut ld = lc.data();
        let mut data = reduced.data();

        let fd = lc.forward_dynamics(&mut ld, &z, &zd, &tz).unwrap().to_vec();
        let aba_r = from_red(aba(&reduced, &mut data, &zr, &zdr, &tzr).unwrap());
        let e = rel_err(&fd, &aba_r);
        prop_assert!(e < 1e-9, "FD vs ABA on lock_joints: {e:e}");

        let id = lc.inverse_dynamics(&mut ld, &z, &zd, &zdd).unwrap().to_vec();
        let rnea_r = from_red(rnea(&reduced, &mut data, &zr, &zdr, &zddr).unwrap());
        let e = rel_err(&id, &rnea_r);
        prop_assert!(e < 1e-9, "ID vs RNEA on lock_joints: {e:e}");

        let mz = lc.mass_matrix(&mut ld, &z).unwrap().into_owned();
        let mr = crba(&reduced, &mut data, &zr).unwrap();
        for a in 0..nz {
            for b in 0..nz {
                let d = (mz[(a, b)] - mr[(idx[a], idx[b])]).abs();
                prop_assert!(d < 1e-10 * (1.0 + mr.abs().max()), "M[{a},{b}]");
            }
        }
        // The projected Jacobian is the reduced model's: a frame's point velocity agrees.
        let frame = gait_dyn::model::FrameId(model.frames().len() - 1);
        let name = model.frames()[frame.0].name.clone();
        let p = Vector3::new(0.1, -0.2, 0.3);
        let jz = lc.point_jacobian(&mut ld, &z, frame, &p).unwrap() * DVector::from_column_slice(&zd);
        let jr = frame_point_jacobian(&reduced, &mut data, &zr, reduced.frame_id(&name).unwrap(), &p).unwrap()
            * DVector::from_column_slice(&zdr);
        prop_assert!((jz - jr).norm() < 1e-10, "point velocity of frame {name}");
    }
}

/// Locking four skeleton joints at non-zero values equals the skeleton URDF written with those
/// joints `fixed` at the same angles: mass matrix, gravity torques, total mass and every frame
/// placement. ABA on the rewritten URDF gives the same accelerations (lumbar_flex is locked,
/// which removes the point-mass pelvis's null motion).
#[test]
fn locking_equals_fixed_urdf() {
    let model = Model::from_urdf_str(SKELETON).unwrap();
    let locks = [
        ("st_ankle_add", 0.03),
        ("sw_hip_rot", -0.07),
        ("lumbar_flex", 0.12),
        ("lumbar_bend", -0.05),
    ];
    let mut xml = SKELETON.to_string();
    for (n, v) in locks {
        xml = fix_joint(&xml, n, v);
    }
    let fixed = Model::from_urdf_str(&xml).unwrap();
    let lc = LinearCoordinates::locking(&model, &locks).unwrap();
    assert_eq!(lc.nz(), 8);
    assert_eq!(fixed.nq(), 8);
    assert!((lc.model().total_mass() - fixed.total_mass()).abs() < 1e-12);
    assert!((fixed.total_mass() - 71.953).abs() < 1e-9);
    let idx = reduced_index(&fixed, &lc);
    let mut rng = Rng::new(7);
    let mut ld = lc.data();
    let mut data = fixed.data();
    for _ in 0..20 {
        let z = rng.vec(8, -1.0, 1.0);
        let zd = rng.vec(8, -2.0, 2.0);
        let tz = rng.vec(8, -50.0, 50.0);
        let mut zr = vec![0.0; 8];
        let mut zdr = vec![0.0; 8];
        let mut tzr = vec![0.0; 8];
        for (c, &i) in idx.iter().enumerate() {
            zr[i] = z[c];
            zdr[i] = zd[c];
            tzr[i] = tz[c];
        }
        let mz = lc.mass_matrix(&mut ld, &z).unwrap().into_owned();
        let mf = crba(&fixed, &mut data, &zr).unwrap().into_owned();
        for a in 0..8 {
            for b in 0..8 {
                assert!(
                    (mz[(a, b)] - mf[(idx[a], idx[b])]).abs() < 1e-11,
                    "M[{},{}]",
                    lc.names()[a],
                    lc.names()[b]
                );
            }
        }
        let gz = lc.gravity_forces(&mut ld, &z).unwrap().to_vec();
        let gf = gravity_torques(&fixed, &mut data, &zr).unwrap();
        for a in 0..8 {
            assert!((gz[a] - gf[idx[a]]).abs() < 1e-10, "g[{}]", lc.names()[a]);
        }
        let fd = lc.forward_dynamics(&mut ld, &z, &zd, &tz).unwrap().to_vec();
        let af = aba(&fixed, &mut data, &zr, &zdr, &tzr).unwrap();
        for a in 0..8 {
            assert!(
                (fd[a] - af[idx[a]]).abs()
                    < 1e-8 * (1.0 + af.iter().fold(0.0f64, |m, x| m.max(x.abs()))),
                "z̈[{}]",
                lc.names()[a]
            );
        }
        lc.forward_kinematics(&mut ld, &z).unwrap();
        forward_kinematics(&fixed, &mut data, &zr).unwrap();
        for f in fixed.frames() {
            let a = lc.model().frame_id(&f.name).unwrap();
            let b = fixed.frame_id(&f.name).unwrap();
            let dp =
                (ld.data().frame_position(a).unwrap() - data.frame_position(b).unwrap()).norm();
            let dr =
                (ld.data().frame_rotation(a).unwrap() - data.frame_rotation(b).unwrap()).norm();
            assert!(dp < 1e-14 && dr < 1e-14, "frame {}: {dp:e}, {dr:e}", f.name);
        }
    }
}

/// Locking errors name the joint.
#[test]
fn locking_errors() {
    let model = Model::from_urdf_str(SKELETON).unwrap();
    let e = LinearCoordinates::locking(&model, &[("nope", 0.0)]).unwrap_err();
    assert!(matches!(e, Error::UnknownName { .. }) && e.to_string().contains("nope"));
    let e = LinearCoordinates::locking(&model, &[("st_knee", 0.0), ("st_knee", 0.1)]).unwrap_err();
    assert!(matches!(e, Error::NotMoving { .. }) && e.to_string().contains("st_knee"));
    let e = LinearCoordinates::locking(&model, &[("st_knee", f64::NAN)]).unwrap_err();
    assert!(matches!(e, Error::NonFiniteInput { .. }));
    let all: Vec<(&str, f64)> = model
        .joint_names()
        .iter()
        .map(|n| (n.as_str(), 0.0))
        .collect();
    assert!(matches!(
        LinearCoordinates::locking(&model, &all).unwrap_err(),
        Error::NoDof
    ));
}

// ---------------------------------------------------------------- singular GᵀMG
/// The full point-mass-pelvis skeleton (G = I) has a null motion (the pelvis turning about its
/// hip-to-hip line while the swing hip and lumbar joints counter-rotate): forward dynamics
/// reports it by coordinate instead of returning noise. With a pelvis inertia it runs and
/// equals ABA.
#[test]
fn singular_reduced_mass_is_reported() {
    let model = Model::from_urdf_str(SKELETON).unwrap();
    let lc = LinearCoordinates::locking(&model, &[]).unwrap();
    let mut ld = lc.data();
    let mut rng = Rng::new(11);
    let null_motion = [
        "st_hip_flex",
        "st_hip_add",
        "st_hip_rot",
        "sw_hip_rot",
        "sw_hip_add",
        "sw_hip_flex",
        "lumbar_flex",
        "lumbar_bend",
    ];
    for _ in 0..10 {
        let z = rng.vec(12, -0.5, 0.5);
        let zd = rng.vec(12, -1.0, 1.0);
        let tz = rng.vec(12, -10.0, 10.0);
        match lc.forward_dynamics(&mut ld, &z, &zd, &tz) {
            Err(Error::SingularReduced { coordinate, pivot }) => {
                println!("singular at coordinate {coordinate}, pivot {pivot:e}");
                assert!(null_motion.contains(&coordinate.as_str()), "{coordinate}");
                assert!(pivot.abs() < 1e-9, "pivot {pivot}");
            }
            other => panic!("expected SingularReduced, got {other:?}"),
        }
    }
    let inertial = Model::from_urdf_str(SKELETON_PELVIS_INERTIA).unwrap();
    let lc = LinearCoordinates::locking(&inertial, &[]).unwrap();
    let mut ld = lc.data();
    let mut data = inertial.data();
    let z = rng.vec(12, -0.5, 0.5);
    let zd = rng.vec(12, -1.0, 1.0);
    let tz = rng.vec(12, -10.0, 10.0);
    let fd = lc.forward_dynamics(&mut ld, &z, &zd, &tz).unwrap();
    let a = aba(&inertial, &mut data, &z, &zd, &tz).unwrap();
    assert!(rel_err(fd, a) < 1e-8);
}

/// Dependent columns of G (two coordinates driving the same joint) are singular whatever the
/// masses: the error names the second coordinate.
#[test]
fn dependent_columns_are_singular() {
    let model = Model::from_urdf_str(&common::chain_urdf(3)).unwrap();
    let mut g = DMatrix::zeros(3, 3);
    g[(0, 0)] = 1.0;
    g[(0, 1)] = 2.0; // same direction as column 0
    g[(1, 2)] = 1.0;
    g[(2, 2)] = -1.0;
    let names = vec!["a".to_string(), "twice_a".to_string(), "b".to_string()];
    let lc = LinearCoordinates::new(model, g, DVector::zeros(3), names).unwrap();
    let mut ld = lc.data();
    let e = lc
        .forward_dynamics(&mut ld, &[0.1, 0.2, 0.3], &[0.0; 3], &[1.0; 3])
        .unwrap_err();
    assert!(
        matches!(&e, Error::SingularReduced { coordinate, .. } if coordinate == "twice_a"),
        "{e}"
    );
    // Inverse dynamics is well defined.
    assert!(lc
        .inverse_dynamics(&mut ld, &[0.1, 0.2, 0.3], &[0.0; 3], &[0.0; 3])
        .is_ok());
}

// ---------------------------------------------------------------- construction checks
#[test]
fn dimension_and_value_checks() {
    let model = Model::from_urdf_str(&common::chain_urdf(3)).unwrap();
    let n = |k: usize| (0..k).map(|i| format!("c{i}")).collect::<Vec<_>>();
    let e = LinearCoordinates::new(model.clone(), DMatrix::zeros(2, 1), DVector::zeros(3), n(1))
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::Dimension {
                expected: 3,
                got: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = LinearCoordinates::new(model.clone(), DMatrix::zeros(3, 1), DVector::zeros(2), n(1))
        .unwrap_err();
    assert!(matches!(e, Error::Dimension { what: "q0", .. }), "{e}");
    let e = LinearCoordinates::new(model.clone(), DMatrix::zeros(3, 2), DVector::zeros(3), n(1))
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::Dimension {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = LinearCoordinates::new(model.clone(), DMatrix::zeros(3, 0), DVector::zeros(3), n(0))
        .unwrap_err();
    assert!(matches!(e, Error::NoDof), "{e}");
    let mut g = DMatrix::identity(3, 2);
    g[(2, 1)] = f64::INFINITY;
    let e = LinearCoordinates::new(model.clone(), g, DVector::zeros(3), n(2)).unwrap_err();
    assert!(matches!(e, Error::NonFiniteInput { index: 5, .. }), "{e}");
    let e = LinearCoordinates::new(
        model.clone(),
        DMatrix::identity(3, 2),
        DVector::zeros(3),
        vec!["x".into(), "x".into()],
    )
    .unwrap_err();
    assert!(matches!(e, Error::DuplicateName { .. }), "{e}");
    let lc =
        LinearCoordinates::new(model, DMatrix::identity(3, 2), DVector::zeros(3), n(2)).unwrap();
    let mut ld = lc.data();
    let e = lc
        .inverse_dynamics(&mut ld, &[0.0; 3], &[0.0; 2], &[0.0; 2])
        .unwrap_err();
    assert!(matches!(e, Error::Dimension { what: "z", .. }), "{e}");
    let e = lc
        .forward_dynamics(&mut ld, &[0.0; 2], &[f64::NAN, 0.0], &[0.0; 2])
        .unwrap_err();
    assert!(matches!(e, Error::NonFiniteInput { what: "zd", .. }), "{e}");
    assert_eq!(lc.coordinate_index("c1").unwrap(), 1);
    assert!(lc.coordinate_index("zz").is_err());
}

// ---------------------------------------------------------------- mimic joints
/// A 4-link chain: j3 mimics j2 (q3 = −0.5·q2 + 0.2), j4 mimics j3 (q4 = 2·q3 − 0.1, so
/// q4 = −q2 + 0.3 through the chain).
fn mimic_urdf() -> String {
    let link = |n: &str| {
        format!(
            r#"<link name="{n}"><inertial><origin xyz="0 0.02 -0.1"/><mass value="1.3"/><inertia ixx="0.012" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.004"/></inertial></link>"#
        )
    };
    let joint = |n: &str, p: &str, c: &str, axis: &str, mimic: &str| {
        format!(
            r#"<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/><origin xyz="0 0 -0.2" rpy="0.1 0 0"/><axis xyz="{axis}"/><limit lower="-3" upper="3" effort="10" velocity="10"/>{mimic}</joint>"#
        )
    };
    format!(
        r#"<robot name="mimic"><link name="base"/>{}{}{}{}{}{}{}{}</robot>"#,
        joint("j1", "base", "l1", "0 1 0", ""),
        link("l1"),
        joint("j2", "l1", "l2", "1 0 0", ""),
        link("l2"),
        joint(
            "j3",
            "l2",
            "l3",
            "0 1 0",
            r#"<mimic joint="j2" multiplier="-0.5" offset="0.2"/>"#
        ),
        link("l3"),
        joint(
            "j4",
            "l3",
            "l4",
            "0 0 1",
            r#"<mimic joint="j3" multiplier="2" offset="-0.1"/>"#
        ),
        link("l4"),
    )
}

fn strip_mimic(xml: &str) -> String {
    let mut s = xml.to_string();
    while let Some(a) = s.find("<mimic ") {
        let b = a + s[a..].find("/>").unwrap() + 2;
        s.replace_range(a..b, "");
    }
    s
}

#[test]
fn mimic_model_loads_and_runs() {
    let xml = mimic_urdf();
    assert!(matches!(
        Model::from_urdf_str(&xml).unwrap_err(),
        LoadError::Mimic { .. }
    ));
    let lc = LinearCoordinates::from_urdf_str(&xml).unwrap();
    assert_eq!(lc.names(), ["j1", "j2"]);
    let m = lc.model();
    let (j1, j2, j3, j4) = (
        m.joint_index("j1").unwrap(),
        m.joint_index("j2").unwrap(),
        m.joint_index("j3").unwrap(),
        m.joint_index("j4").unwrap(),
    );
    let g = lc.g();
    assert_eq!((g[(j1, 0)], g[(j1, 1)], g[(j2, 1)]), (1.0, 0.0, 1.0));
    assert_eq!((g[(j3, 0)], g[(j3, 1)], lc.q0()[j3]), (0.0, -0.5, 0.2));
    assert!((g[(j4, 1)] + 1.0).abs() < 1e-15 && (lc.q0()[j4] - 0.3).abs() < 1e-15);

    // Against the plain model (mimic removed) driven by hand through q3, q4.
    let plain = Model::from_urdf_str(&strip_mimic(&xml)).unwrap();
    let mut data = plain.data();
    let mut ld = lc.data();
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let z = rng.vec(2, -1.0, 1.0);
        let zd = rng.vec(2, -2.0, 2.0);
        let zdd = rng.vec(2, -3.0, 3.0);
        let mut q = vec![0.0; 4];
        let mut v = vec![0.0; 4];
        let mut a = vec![0.0; 4];
        for (x, y) in [(&mut q, &z), (&mut v, &zd), (&mut a, &zdd)] {
            x[j1] = y[0];
            x[j2] = y[1];
            x[j3] = -0.5 * y[1];
            x[j4] = -y[1];
        }
        q[j3] += 0.2;
        q[j4] += 0.3;
        let tau = DVector::from_column_slice(rnea(&plain, &mut data, &q, &v, &a).unwrap());
        // Virtual work: τ_z1 = τ1, τ_z2 = τ2 − 0.5·τ3 − τ4.
        let expect = [tau[j1], tau[j2] - 0.5 * tau[j3] - tau[j4]];
        let tz = lc
            .inverse_dynamics(&mut ld, &z, &zd, &zdd)
            .unwrap()
            .to_vec();
        assert!(rel_err(&tz, &expect) < 1e-12);
        // Energy: ½ żᵀ·M_z·ż is the kinetic energy of the full model.
        let mz = lc.mass_matrix(&mut ld, &z).unwrap().into_owned();
        let zdv = DVector::from_column_slice(&zd);
        let t = 0.5 * zdv.dot(&(&mz * &zdv));
        let te = kinetic_energy(&plain, &mut data, &q, &v).unwrap();
        assert!((t - te).abs() < 1e-12 * (1.0 + te));
        // Forward dynamics inverts inverse dynamics.
        let zdd2 = lc.forward_dynamics(&mut ld, &z, &zd, &tz).unwrap().to_vec();
        assert!(rel_err(&zdd2, &zdd) < 1e-9);
    }
}

#[test]
fn mimic_errors() {
    let xml = mimic_urdf();
    let unknown = xml.replace(r#"mimic joint="j2""#, r#"mimic joint="nowhere""#);
    let e = LinearCoordinates::from_urdf_str(&unknown).unwrap_err();
    assert!(e.to_string().contains("nowhere"), "{e}");
    let cycle = xml.replace(
        "<axis xyz=\"1 0 0\"/>",
        r#"<axis xyz="1 0 0"/><mimic joint="j4"/>"#,
    );
    let e = LinearCoordinates::from_urdf_str(&cycle).unwrap_err();
    assert!(e.to_string().contains("cycle"), "{e}");
    let bad = xml.replace(r#"multiplier="2""#, r#"multiplier="nan""#);
    assert!(LinearCoordinates::from_urdf_str(&bad).is_err());
    // A file without mimic gives G = I.
    let lc = LinearCoordinates::from_urdf_str(&strip_mimic(&xml)).unwrap();
    assert_eq!(lc.g(), &DMatrix::<f64>::identity(4, 4));
    // from_urdf on a file.
    let lc = LinearCoordinates::from_urdf(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/urdf/gait_skeleton.urdf"
    ))
    .unwrap();
    assert_eq!(lc.nz(), 12);
    assert!(matches!(
        LinearCoordinates::from_urdf("/nonexistent/x.urdf").unwrap_err(),
        LoadError::Io { .. }
    ));
}

// ---------------------------------------------------------------- no allocation
/// After the workspace is made, evaluations allocate nothing.
#[test]
fn evaluations_do_not_allocate() {
    let model = Model::from_urdf_str(SKELETON).unwrap();
    let tc = gait_dyn::gait::coordinates::ThesisCoordinates::thesis(&model).unwrap();
    let lc = tc.linear();
    let mut ld = lc.data();
    let z = [0.1, -0.2, 0.05, 0.03, 0.3, -0.4];
    let zd = [0.5, -0.4, 0.2, 0.1, 2.0, -1.0];
    let tz = [10.0, -5.0, 2.0, 30.0, 4.0, -1.0];
    let crutch = [tc.crutch_force(Vector3::new(0.0, -20.0, 130.0))];
    let shoulder = model.frame_id("shoulder").unwrap();
    let mut q = [0.0; 6];
    let tau = [1.0; 12];
    // The counter sees allocations (so the zero below means something).
    let probe = allocations();
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > probe);
    drop(v);
    let before = allocations();
    for _ in 0..3 {
        lc.inverse_dynamics_ext(&mut ld, &z, &zd, &tz, &crutch)
            .unwrap();
        lc.forward_dynamics_ext(&mut ld, &z, &zd, &tz, &crutch)
            .unwrap();
        lc.forward_dynamics(&mut ld, &z, &zd, &tz).unwrap();
        lc.mass_matrix(&mut ld, &z).unwrap();
        lc.bias(&mut ld, &z, &zd).unwrap();
        lc.gravity_forces(&mut ld, &z).unwrap();
        lc.point_jacobian(&mut ld, &z, shoulder, &Vector3::zeros())
            .unwrap();
        lc.kinetic_energy(&mut ld, &z, &zd).unwrap();
        lc.project_joint_forces(&tau, &mut q).unwrap();
        tc.points(&mut ld, &z).unwrap();
    }
    assert_eq!(
        allocations() - before,
        0,
        "heap allocations during evaluations"
    );
}

/// `z_from_q` inverts `q = G·z + q0` on reachable configurations and reports the distance of
/// others; `z_from_v` likewise for velocities.
#[test]
fn z_from_q_round_trip() {
    let model = Model::from_urdf_str(SKELETON).unwrap();
    let tc = gait_dyn::gait::coordinates::ThesisCoordinates::new(
        &model,
        gait_dyn::gait::coordinates::SwingLegReading::SagittalSwingLeg,
        0.1,
    )
    .unwrap();
    let lc = tc.linear();
    let mut ld = lc.data();
    let z = [0.1, -0.2, 0.05, 0.03, 0.3, -0.4];
    let q = lc.configuration(&mut ld, &z).unwrap().to_vec();
    let (z2, r) = lc.z_from_q(&q).unwrap();
    assert!(rel_err(z2.as_slice(), &z) < 1e-14 && r < 1e-14);
    let v = lc.velocity(&mut ld, &z).unwrap().to_vec();
    let (zd2, r) = lc.z_from_v(&v).unwrap();
    assert!(rel_err(zd2.as_slice(), &z) < 1e-14 && r < 1e-14);
    // Off the constraint: pelvic tilt 0.1 rad via st_hip_flex is not reachable.
    let mut q_off = q.clone();
    q_off[model.joint_index("st_hip_flex").unwrap()] += 0.1;
    let (_, r) = lc.z_from_q(&q_off).unwrap();
    assert!(r > 0.01, "residual {r}");
    // Dependent columns: z is not determined.
    let chain = Model::from_urdf_str(&common::chain_urdf(2)).unwrap();
    let g = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 0.0]);
    let lc =
        LinearCoordinates::new(chain, g, DVector::zeros(2), vec!["a".into(), "b".into()]).unwrap();
    assert!(lc.z_from_q(&[0.0, 0.0]).is_err());
}
