//! Hardening: everything a lenient URDF reader (urdf-rs) lets through is caught with a named
//! error that says where, and bad numeric input to the algorithms is refused.

use gait_dyn::algorithms::{aba, crba, rnea};
use gait_dyn::error::{Error, NameKind};
use gait_dyn::io::{AxisProblem, LinkRole, LoadError};
use gait_dyn::model::Model;

/// The shipped gait skeleton with the thesis's point-mass pelvis (zero rotational inertia).
const SKELETON_POINT_MASS_PELVIS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/urdf/gait_skeleton.urdf"
));
/// The shipped regularised skeleton (pelvis 0.01·I₃), which is well conditioned.
const SKELETON_PELVIS_INERTIA: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/urdf/gait_skeleton_pelvis_inertia.urdf"
));

/// Segment masses of the skeleton (kg): shanks, thighs, pelvis, torso.
const SKELETON_MASS: f64 = 3.16 + 10.34 + 5.0 + 10.34 + 3.16 + 39.953;

/// The regularised skeleton (pelvis 0.01·I₃), which is valid.
fn valid() -> String {
    SKELETON_PELVIS_INERTIA.to_string()
}

/// 1-based line and column of the first occurrence of `needle`.
fn place_of(xml: &str, needle: &str) -> (usize, usize) {
    let at = xml
        .find(needle)
        .unwrap_or_else(|| panic!("test bug: {needle} not in text"));
    let before = &xml[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// Replaces exactly the first occurrence (the test must change what it says it changes).
fn replace_once(xml: &str, from: &str, to: &str) -> String {
    assert!(xml.contains(from), "test bug: {from} not in text");
    xml.replacen(from, to, 1)
}

fn load_err(xml: &str) -> LoadError {
    match Model::from_urdf_str(xml) {
        Ok(m) => panic!("accepted a bad URDF ({} joints)", m.nq()),
        Err(e) => e,
    }
}

#[test]
fn valid_skeleton_loads_with_its_masses() {
    let m = Model::from_urdf_str(&valid()).expect("valid skeleton");
    assert_eq!(m.nq(), 12);
    assert!((m.total_mass() - SKELETON_MASS).abs() < 1e-12);
}

#[test]
fn missing_axis_on_a_moving_joint() {
    let xml = valid();
    // Remove the axis of st_knee only.
    let knee = xml.find(r#"<joint name="st_knee""#).unwrap();
    let axis = knee + xml[knee..].find(r#"<axis xyz="0 1 0"/>"#).unwrap();
    let bad = format!(
        "{}{}",
        &xml[..axis],
        &xml[axis + r#"<axis xyz="0 1 0"/>"#.len()..]
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::MissingAxis { joint, kind, .. } if joint == "st_knee" && kind == "revolute"),
        "{e}"
    );
    assert_eq!(
        e.location(),
        Some(place_of(&bad, r#"<joint name="st_knee""#))
    );
    assert!(e.to_string().contains("st_knee"));
    // A fixed joint needs no axis.
    assert!(Model::from_urdf_str(&xml).is_ok());
}

#[test]
fn zero_axis_is_refused_and_located() {
    let bad = replace_once(&valid(), r#"<axis xyz="1 0 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::BadAxis { joint, reason, .. } if joint == "st_ankle_add" && *reason == AxisProblem::ZeroLength),
        "{e}"
    );
    assert_eq!(e.location(), Some(place_of(&bad, r#"<axis xyz="0 0 0"/>"#)));
}

#[test]
fn non_finite_axis_is_refused() {
    for text in ["nan 0 0", "0 inf 0", "0 0 -infinity"] {
        let bad = replace_once(
            &valid(),
            r#"<axis xyz="1 0 0"/>"#,
            &format!(r#"<axis xyz="{text}"/>"#),
        );
        let e = load_err(&bad);
        assert!(
            matches!(&e, LoadError::BadNumber { attribute, element, .. } if attribute == "xyz" && element.contains("st_ankle_add")),
            "{e}"
        );
    }
}

#[test]
fn unparsable_numbers_are_refused_with_line_and_column() {
    // urdf-rs alone turns this into [1, 2, 3].
    let bad = replace_once(
        &valid(),
        r#"<origin xyz="0 0 0.4344" rpy="0 0 0"/>"#,
        r#"<origin xyz="1 abc 2 3" rpy="0 0 0"/>"#,
    );
    let e = load_err(&bad);
    match &e {
        LoadError::BadNumber {
            element,
            attribute,
            text,
            line,
            column,
            ..
        } => {
            assert!(element.contains("st_knee"), "{e}");
            assert_eq!(attribute, "xyz");
            assert_eq!(text, "1 abc 2 3");
            assert_eq!((*line, *column), place_of(&bad, r#"<origin xyz="1 abc"#));
        }
        other => panic!("expected BadNumber, got {other}"),
    }
    // Too few or too many numbers, an empty list, and a finite number too large for any
    // body (its m·c² would overflow).
    for text in ["1 2", "", "1 2 3 4", "0 1e308 0", "1e12 0 0"] {
        let bad = replace_once(
            &valid(),
            r#"<origin xyz="0 0 0.4344""#,
            &format!(r#"<origin xyz="{text}""#),
        );
        assert!(
            matches!(load_err(&bad), LoadError::BadNumber { .. }),
            "{text}"
        );
    }
}

#[test]
fn negative_or_nan_mass_and_inertia() {
    let bad = replace_once(
        &valid(),
        r#"<mass value="3.16"/>"#,
        r#"<mass value="-3.16"/>"#,
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::Build { source: Error::NonPhysicalInertia { link, .. }, .. } if link == "stance_shank"),
        "{e}"
    );
    assert!(e.location().is_some());

    let bad = replace_once(
        &valid(),
        r#"<mass value="3.16"/>"#,
        r#"<mass value="NaN"/>"#,
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::BadNumber { attribute, element, .. } if attribute == "value" && element.contains("stance_shank")),
        "{e}"
    );

    let bad = replace_once(&valid(), r#"ixx="0.0369""#, r#"ixx="-0.0369""#);
    assert!(matches!(
        &load_err(&bad),
        LoadError::Build { source: Error::NonPhysicalInertia { link, .. }, .. } if link == "stance_shank"
    ));

    // Principal moments violating the triangle inequality (izz > ixx + iyy).
    let bad = replace_once(&valid(), r#"izz="0.475""#, r#"izz="4.75""#);
    assert!(matches!(
        &load_err(&bad),
        LoadError::Build { source: Error::NonPhysicalInertia { link, .. }, .. } if link == "torso"
    ));
}

#[test]
fn inertial_without_mass_or_inertia() {
    let bad = replace_once(&valid(), r#"<mass value="3.16"/>"#, "");
    assert!(matches!(
        load_err(&bad),
        LoadError::MissingElement { missing, .. } if missing == "mass"
    ));
    let bad = replace_once(&valid(), r#" izz="0.0063""#, "");
    assert!(matches!(
        load_err(&bad),
        LoadError::MissingAttribute { attribute, .. } if attribute == "izz"
    ));
}

#[test]
fn links_named_by_joints_but_not_defined() {
    let bad = replace_once(
        &valid(),
        r#"<child link="stance_thigh"/>"#,
        r#"<child link="stance_thig"/>"#,
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::UnknownLink { joint, role: LinkRole::Child, link, .. } if joint == "st_knee" && link == "stance_thig"),
        "{e}"
    );
    assert_eq!(
        e.location(),
        Some(place_of(&bad, r#"<child link="stance_thig"/>"#))
    );

    let bad = replace_once(
        &valid(),
        r#"<parent link="world"/>"#,
        r#"<parent link="ground"/>"#,
    );
    assert!(matches!(
        &load_err(&bad),
        LoadError::UnknownLink {
            role: LinkRole::Parent,
            ..
        }
    ));
}

#[test]
fn duplicate_names() {
    let bad = replace_once(
        &valid(),
        r#"<link name="swing_toe"/>"#,
        r#"<link name="torso"/>"#,
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::DuplicateName { kind: NameKind::Link, name, .. } if name == "torso"),
        "{e}"
    );
    // The second definition in file order is the one at fault.
    let second = bad.rfind(r#"<link name="torso""#).unwrap();
    assert_eq!(e.location(), Some(place_at(&bad, second)));

    let bad = replace_once(
        &valid(),
        r#"<joint name="sw_knee""#,
        r#"<joint name="st_knee""#,
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::DuplicateName { kind: NameKind::Joint, name, .. } if name == "st_knee"),
        "{e}"
    );
    let second = bad.rfind(r#"<joint name="st_knee""#).unwrap();
    assert_eq!(e.location(), Some(place_at(&bad, second)));
}

fn place_at(xml: &str, at: usize) -> (usize, usize) {
    let before = &xml[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

#[test]
fn lower_limit_above_upper() {
    let bad = replace_once(
        &valid(),
        r#"<limit lower="-3.141592653589793" upper="3.141592653589793""#,
        r#"<limit lower="1.5" upper="-1.5""#,
    );
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::BadLimits { joint, lower, upper, .. } if joint == "st_ankle_flex" && *lower == 1.5 && *upper == -1.5),
        "{e}"
    );
    assert_eq!(e.location(), Some(place_of(&bad, r#"<limit lower="1.5""#)));
}

#[test]
fn unknown_root_element() {
    let bad = valid()
        .replace("<robot name=\"gait_ref\">", "<sdf name=\"gait_ref\">")
        .replace("</robot>", "</sdf>");
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::UnknownRoot { found, .. } if found == "sdf"),
        "{e}"
    );
    assert_eq!(e.location(), Some(place_of(&bad, "<sdf")));
}

#[test]
fn unknown_joint_type_and_missing_parent() {
    let bad = replace_once(
        &valid(),
        r#"name="st_knee" type="revolute""#,
        r#"name="st_knee" type="hinge""#,
    );
    assert!(matches!(
        &load_err(&bad),
        LoadError::UnsupportedJoint { joint, kind, .. } if joint == "st_knee" && kind == "hinge"
    ));
    let bad = replace_once(&valid(), r#"<parent link="stance_shank"/>"#, "");
    let e = load_err(&bad);
    assert!(
        matches!(&e, LoadError::MissingElement { element, missing, .. } if missing == "parent" && element.contains("st_knee")),
        "{e}"
    );
    let bad = replace_once(
        &valid(),
        r#"<axis xyz="0 1 0"/>"#,
        r#"<axis xyz="0 1 0"/><axis xyz="1 0 0"/>"#,
    );
    assert!(matches!(
        load_err(&bad),
        LoadError::DuplicateElement { child, .. } if child == "axis"
    ));
}

#[test]
fn package_mesh_paths_load_without_resolving() {
    let bad = replace_once(
        &valid(),
        r#"<link name="swing_toe"/>"#,
        r#"<link name="swing_toe"><visual><geometry><mesh filename="package://no_such_pkg/meshes/toe.stl" scale="1 1 1"/></geometry></visual><collision><geometry><mesh filename="package://x/y.dae"/></geometry></collision></link>"#,
    );
    let m = Model::from_urdf_str(&bad).expect("meshes are never resolved");
    assert_eq!(m.nq(), 12);
    assert!(m.frame_id("swing_toe").is_ok());
    // Geometry is not used, but a broken one is still located rather than left to urdf-rs.
    let broken = bad.replace(r#"<mesh filename="package://x/y.dae"/>"#, "<mesh/>");
    let e = load_err(&broken);
    assert!(
        matches!(&e, LoadError::MissingAttribute { attribute, element, .. } if attribute == "filename" && element.contains("swing_toe")),
        "{e}"
    );
    let broken = bad.replace(
        r#"<collision><geometry><mesh filename="package://x/y.dae"/></geometry></collision>"#,
        "<collision/>",
    );
    assert!(matches!(
        load_err(&broken),
        LoadError::MissingElement { missing, .. } if missing == "geometry"
    ));
}

#[test]
fn deep_nesting_is_bounded_without_stack_overflow() {
    let depth = 100_000;
    let mut xml = String::from("<robot name=\"r\"><link name=\"a\"/>");
    for _ in 0..depth {
        xml.push_str("<g>");
    }
    for _ in 0..depth {
        xml.push_str("</g>");
    }
    xml.push_str("</robot>");
    assert!(matches!(load_err(&xml), LoadError::TooLarge { .. }));
    // Comments and attribute text containing '<' or '>' do not fool the depth count.
    let ok = replace_once(
        &valid(),
        "<link name=\"world\"/>",
        "<link name=\"world\"/><!-- <a><b><c> --><gazebo note=\"a &lt; b &gt; c\"><![CDATA[<x><y>]]></gazebo>",
    );
    assert!(Model::from_urdf_str(&ok).is_ok());
}

#[test]
fn too_large_input_is_refused() {
    let pad = " ".repeat(Model::MAX_URDF_BYTES + 1);
    let xml = format!("{}{pad}", valid());
    assert!(matches!(load_err(&xml), LoadError::TooLarge { .. }));
}

#[test]
fn malformed_xml_and_doctype_are_located() {
    let bad = replace_once(&valid(), "</joint>", "</joynt>");
    let e = load_err(&bad);
    assert!(matches!(&e, LoadError::Xml { .. }), "{e}");
    let (line, _) = e.location().unwrap();
    assert_eq!(line, place_of(&bad, "</joynt>").0);

    let bad = format!(
        "<!DOCTYPE robot [<!ENTITY a \"aaaa\">]>\n{}",
        valid().replacen("<?xml version=\"1.0\"?>\n", "", 1)
    );
    let e = load_err(&bad);
    assert!(matches!(&e, LoadError::Xml { line: 1, .. }), "{e}");
    assert!(matches!(load_err(""), LoadError::Xml { .. }));
    assert!(matches!(
        load_err("<robot name=\"x\">"),
        LoadError::Xml { .. }
    ));
}

#[test]
fn non_finite_state_and_torque_are_refused() {
    let m = Model::from_urdf_str(&valid()).unwrap();
    let mut d = m.data();
    let n = m.nv();
    let ok = vec![0.1; n];
    let mut q = ok.clone();
    q[3] = f64::NAN;
    match rnea(&m, &mut d, &q, &ok, &ok) {
        Err(Error::NonFiniteInput { what, index, value }) => {
            assert_eq!((what, index), ("q", 3));
            assert!(value.is_nan());
        }
        other => panic!("expected NonFiniteInput, got {other:?}"),
    }
    let mut v = ok.clone();
    v[0] = f64::INFINITY;
    assert!(matches!(
        rnea(&m, &mut d, &ok, &v, &ok),
        Err(Error::NonFiniteInput {
            what: "v",
            index: 0,
            ..
        })
    ));
    let mut tau = ok.clone();
    tau[11] = f64::NEG_INFINITY;
    assert!(matches!(
        aba(&m, &mut d, &ok, &ok, &tau),
        Err(Error::NonFiniteInput {
            what: "tau",
            index: 11,
            ..
        })
    ));
    assert!(matches!(
        aba(&m, &mut d, &ok, &ok, &ok[..5]),
        Err(Error::Dimension {
            what: "tau",
            expected: 12,
            got: 5
        })
    ));
    // The same calls with finite input succeed and give finite results.
    assert!(aba(&m, &mut d, &ok, &ok, &ok)
        .unwrap()
        .iter()
        .all(|x| x.is_finite()));
}

#[test]
fn zero_inertia_pelvis_is_a_named_singularity() {
    // With the pelvis a point mass on the hip-to-hip line, turning the pelvis about that line
    // (stance hip flexion, compensated by swing hip flexion and lumbar flexion) moves no mass:
    // M(q) has that null vector, and ABA must say so rather than return noise.
    let m = Model::from_urdf_str(SKELETON_POINT_MASS_PELVIS)
        .expect("a point-mass pelvis is a valid URDF");
    let mut d = m.data();
    let q = m.neutral();
    let mm = crba(&m, &mut d, &q).unwrap().into_owned();
    let mut null = vec![0.0; m.nv()];
    null[m.joint_index("st_hip_flex").unwrap()] = 1.0;
    null[m.joint_index("sw_hip_flex").unwrap()] = -1.0;
    null[m.joint_index("lumbar_flex").unwrap()] = -1.0;
    let mn = &mm * nalgebra::DVector::from_vec(null);
    assert!(mn.norm() < 1e-12 * mm.norm(), "|M n| = {}", mn.norm());

    let zeros = vec![0.0; m.nv()];
    match aba(&m, &mut d, &q, &zeros, &zeros) {
        Err(Error::SingularInertia {
            joint,
            body,
            pivot,
            tolerance,
        }) => {
            assert!(pivot.abs() < 1e-9, "pivot {pivot}");
            // The pivot that vanishes is the pelvis's, or a massless link on the stance hip
            // that carries it.
            let pelvis_side = ["pelvis", "st_hip_add_link", "st_hip_flex_link"];
            assert!(
                pelvis_side.contains(&body.as_str()),
                "body {body}, joint {joint}"
            );
            eprintln!("singular: joint {joint}, body {body}, pivot {pivot:e}");
            let msg = Error::SingularInertia {
                joint: joint.clone(),
                body: body.clone(),
                pivot,
                tolerance,
            }
            .to_string();
            assert!(msg.contains(&body) && msg.contains(&joint));
        }
        other => panic!("expected SingularInertia, got {other:?}"),
    }
    // The regularised pelvis (0.01·I₃) is not singular.
    let reg = Model::from_urdf_str(&valid()).unwrap();
    let mut d = reg.data();
    assert!(aba(&reg, &mut d, &q, &zeros, &zeros).is_ok());
}

#[test]
fn mimic_elements_are_checked_before_linear_coordinates_see_them() {
    let with_mimic = |mimic: &str| {
        replace_once(
            &valid(),
            r#"<axis xyz="0 1 0"/>"#,
            &format!(r#"<axis xyz="0 1 0"/>{mimic}"#),
        )
    };
    // A plain model refuses <mimic> by name (linear coordinates handle it).
    let e = load_err(&with_mimic(
        r#"<mimic joint="st_knee" multiplier="2" offset="0"/>"#,
    ));
    assert!(
        matches!(&e, LoadError::Mimic { joint, .. } if joint == "st_ankle_flex"),
        "{e}"
    );
    let e = load_err(&with_mimic(r#"<mimic multiplier="2"/>"#));
    assert!(
        matches!(
            &e,
            LoadError::MissingAttribute { attribute, .. } if attribute == "joint"
        ),
        "{e}"
    );
    let e = load_err(&with_mimic(r#"<mimic joint="st_knee" multiplier="2 x"/>"#));
    assert!(
        matches!(&e, LoadError::BadNumber { attribute, .. } if attribute == "multiplier"),
        "{e}"
    );
}
