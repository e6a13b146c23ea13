//! The URDF loader reads exactly what it checks (issue 10, parts A, B and E): spellings that
//! other readers interpret differently (namespace prefixes, attributes written as child
//! elements, text) are refused with file, line and column; messages stay on one line and
//! print numbers shortly; large inputs are loaded or refused by a named bound.

use gait_dyn::error::Error;
use gait_dyn::io::LoadError;
use gait_dyn::model::Model;

/// A two-link pendulum: `{ORIGIN}`, `{AXIS}`, `{LIMIT}`, `{INERTIAL}`, `{JOINT_ATTR}` and
/// `{ROBOT_ATTR}` are replaced by the tests.
const TEMPLATE: &str = r#"<?xml version="1.0"?>
<robot name="p"{ROBOT_ATTR}>
  <link name="base"/>
  <joint name="k" type="revolute"{JOINT_ATTR}>
    <parent link="base"/>
    <child link="pole"/>
    {ORIGIN}
    {AXIS}
    {LIMIT}
  </joint>
  <link name="pole">
    {INERTIAL}
  </link>
</robot>
"#;

const ORIGIN: &str = r#"<origin xyz="0 0 1" rpy="0 0 0"/>"#;
const AXIS: &str = r#"<axis xyz="0 1 0"/>"#;
const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#;
const INERTIAL: &str = r#"<inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial>"#;

struct Parts<'a> {
    robot_attr: &'a str,
    joint_attr: &'a str,
    origin: &'a str,
    axis: &'a str,
    limit: &'a str,
    inertial: &'a str,
}

impl Default for Parts<'_> {
    fn default() -> Self {
        Parts {
            robot_attr: "",
            joint_attr: "",
            origin: ORIGIN,
            axis: AXIS,
            limit: LIMIT,
            inertial: INERTIAL,
        }
    }
}

fn urdf(p: Parts<'_>) -> String {
    TEMPLATE
        .replace("{ROBOT_ATTR}", p.robot_attr)
        .replace("{JOINT_ATTR}", p.joint_attr)
        .replace("{ORIGIN}", p.origin)
        .replace("{AXIS}", p.axis)
        .replace("{LIMIT}", p.limit)
        .replace("{INERTIAL}", p.inertial)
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

fn refused(xml: &str) -> LoadError {
    match Model::from_urdf_str(xml) {
        Ok(m) => panic!(
            "accepted ({} joints, mass {}):\n{xml}",
            m.nq(),
            m.total_mass()
        ),
        Err(e) => {
            let text = e.to_string();
            assert!(!text.contains('\n'), "a message is one line: {text:?}");
            assert!(text.starts_with("<string>:"), "{text}");
            e
        }
    }
}

/// A refusal of a spelling, located at `needle`, whose message names `names`.
fn refused_spelling_at(xml: &str, needle: &str, names: &[&str]) {
    let e = refused(xml);
    assert!(matches!(e, LoadError::Spelling { .. }), "{e}");
    assert_eq!(e.location(), Some(place_of(xml, needle)), "{e}");
    for n in names {
        assert!(e.to_string().contains(n), "'{n}' not in: {e}");
    }
}

#[test]
fn the_template_loads() {
    let m = Model::from_urdf_str(&urdf(Parts::default())).unwrap();
    assert_eq!(m.nq(), 1);
    assert_eq!(m.joints()[0].lower, -1.0);
    // The namespace declaration itself is fine (xacro output keeps it).
    let m = Model::from_urdf_str(&urdf(Parts {
        robot_attr: r#" xmlns:xacro="http://www.ros.org/wiki/xacro""#,
        ..Parts::default()
    }));
    assert!(m.is_ok(), "{m:?}");
}

#[test]
fn prefixed_elements_are_refused() {
    // A prefixed joint: another reader would take it for a joint with axis (1, 0, 0).
    let xml = urdf(Parts::default()).replace(
        "</robot>",
        r#"<x:joint name="k2" type="revolute"><parent link="pole"/><child link="tip"/></x:joint><link name="tip"/></robot>"#,
    );
    let xml = xml.replace(r#"<robot name="p""#, r#"<robot name="p" xmlns:x="urn:x""#);
    refused_spelling_at(&xml, "<x:joint", &["<x:joint>", "namespace"]);
    // A prefixed inertial with an absurd mass.
    let xml = urdf(Parts {
        robot_attr: r#" xmlns:x="urn:x""#,
        inertial: r#"<x:inertial><mass value="1e300"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></x:inertial>"#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, "<x:inertial", &["link 'pole'", "<x:inertial>"]);
    // Prefixed children deeper down: an axis of 1e308s.
    let xml = urdf(Parts {
        robot_attr: r#" xmlns:x="urn:x""#,
        axis: r#"<x:axis xyz="1e308 1e308 0"/>"#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, "<x:axis", &["joint 'k'"]);
}

#[test]
fn prefixed_attributes_are_refused() {
    let xml = urdf(Parts {
        robot_attr: r#" xmlns:x="urn:x""#,
        origin: r#"<origin x:xyz="1e308 0 0"/>"#,
        ..Parts::default()
    });
    refused_spelling_at(
        &xml,
        r#"<origin x:xyz"#,
        &["x:xyz", "<origin> of joint 'k'"],
    );
    let xml = urdf(Parts {
        joint_attr: r#" x:type="prismatic""#,
        robot_attr: r#" xmlns:x="urn:x""#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, r#"<joint name="k""#, &["x:type"]);
}

#[test]
fn attributes_written_as_child_elements_are_refused() {
    // urdf-rs read <origin><xyz>1 abc 2 3</xyz></origin> as (1, 2, 3).
    let xml = urdf(Parts {
        origin: "<origin><xyz>1 abc 2 3</xyz></origin>",
        ..Parts::default()
    });
    refused_spelling_at(
        &xml,
        "<xyz>",
        &["<xyz>", "xyz=\"…\"", "<origin> of joint 'k'"],
    );
    // An inertial origin 1e100 m away.
    let xml = urdf(Parts {
        inertial: r#"<inertial><origin><xyz>1e100 0 0</xyz></origin><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial>"#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, "<xyz>", &["link 'pole'"]);
    // A limit of 1e300 as a child element.
    let xml = urdf(Parts {
        limit: r#"<limit effort="1" velocity="1"><lower>1e300</lower></limit>"#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, "<lower>", &["<lower>", "<limit> of joint 'k'"]);
    // Any child of an attribute-only element, and text where URDF has none.
    let xml = urdf(Parts {
        axis: r#"<axis xyz="0 1 0"><note/></axis>"#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, "<note/>", &["no child elements"]);
    let xml = urdf(Parts {
        inertial: r#"<inertial><mass value="1">5</mass><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial>"#,
        ..Parts::default()
    });
    refused_spelling_at(&xml, "5</mass>", &["text", "<mass> of link 'pole'"]);
}

#[test]
fn extensions_are_skipped_unread() {
    // Gazebo and transmission blocks, and unknown elements in a link, are not URDF's model.
    let xml = urdf(Parts::default()).replace(
        "</robot>",
        r#"<gazebo reference="pole"><x:plugin xmlns:x="urn:x"><mu1>0.2</mu1></x:plugin></gazebo><transmission name="t"><type>simple</type></transmission></robot>"#,
    );
    let xml = xml.replace(
        "<link name=\"pole\">",
        "<link name=\"pole\"><contact><lateral_friction value=\"1\"/></contact>",
    );
    let m = Model::from_urdf_str(&xml).expect("extensions are skipped");
    assert_eq!(m.nq(), 1);
}

#[test]
fn quaternion_origins_are_read_not_ignored() {
    // A quarter turn about z as quat_xyzw equals rpy="0 0 π/2".
    let half = std::f64::consts::FRAC_PI_4;
    let quat = format!(
        r#"<origin xyz="0 0 1" quat_xyzw="0 0 {} {}"/>"#,
        half.sin(),
        half.cos()
    );
    let rpy = format!(
        r#"<origin xyz="0 0 1" rpy="0 0 {}"/>"#,
        std::f64::consts::FRAC_PI_2
    );
    let a = Model::from_urdf_str(&urdf(Parts {
        origin: &quat,
        ..Parts::default()
    }))
    .unwrap();
    let b = Model::from_urdf_str(&urdf(Parts {
        origin: &rpy,
        ..Parts::default()
    }))
    .unwrap();
    let (ra, rb) = (a.tree_transforms()[0].rot, b.tree_transforms()[0].rot);
    assert!((ra - rb).abs().max() < 1e-15, "{ra} vs {rb}");
    let both = urdf(Parts {
        origin: r#"<origin quat_xyzw="0 0 0 1" rpy="0 0 0"/>"#,
        ..Parts::default()
    });
    assert!(matches!(refused(&both), LoadError::BadNumber { .. }));
    let zero = urdf(Parts {
        origin: r#"<origin quat_xyzw="0 0 0 0"/>"#,
        ..Parts::default()
    });
    assert!(matches!(refused(&zero), LoadError::BadNumber { .. }));
}

#[test]
fn empty_geometry_is_located_on_one_line() {
    let xml = urdf(Parts {
        inertial: &format!("{INERTIAL}<visual><geometry></geometry></visual>"),
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(matches!(e, LoadError::MissingElement { .. }), "{e}");
    assert_eq!(e.location(), Some(place_of(&xml, "<geometry>")));
    assert!(e.to_string().contains("<geometry> of link 'pole'"), "{e}");
    // Two shapes in one geometry.
    let xml = urdf(Parts {
        inertial: &format!(
            "{INERTIAL}<visual><geometry><box size=\"1 1 1\"/><sphere radius=\"1\"/></geometry></visual>"
        ),
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(matches!(e, LoadError::DuplicateElement { .. }), "{e}");
    assert_eq!(e.location(), Some(place_of(&xml, "<sphere")));
}

#[test]
fn positions_are_the_users_text() {
    // A comment with `--` (not well-formed XML, accepted by the reader): errors after it are
    // placed in the user's file, not in a re-serialised copy.
    let xml = urdf(Parts {
        axis: "<!-- a -- b -->",
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(matches!(e, LoadError::MissingAxis { .. }), "{e}");
    assert_eq!(e.location(), Some(place_of(&xml, r#"<joint name="k""#)));
    let bad = urdf(Parts {
        origin: r#"<!-- a -- b --><origin xyz="0 abc 1"/>"#,
        ..Parts::default()
    });
    let e = refused(&bad);
    assert_eq!(e.location(), Some(place_of(&bad, "<origin")), "{e}");
}

#[test]
fn messages_are_one_line_and_numbers_short() {
    // An attribute value with a line break.
    let xml = urdf(Parts {
        origin: "<origin xyz=\"0\n0 abc\"/>",
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(e.to_string().contains(r"0\n0 abc"), "{e}");
    // A 300-digit number: shortened, not printed in full.
    let long = format!("1{}", "0".repeat(300));
    let xml = urdf(Parts {
        origin: &format!(r#"<origin xyz="{long} 0 0"/>"#),
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(e.to_string().len() < 300, "{e}");
    assert!(e.to_string().contains('…'), "{e}");
    // Limits print shortly too.
    let xml = urdf(Parts {
        limit: r#"<limit lower="1e300" upper="-1e300" effort="1" velocity="1"/>"#,
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(matches!(e, LoadError::BadNumber { .. }), "{e}");
    let xml = urdf(Parts {
        limit: r#"<limit lower="inf" upper="-inf" effort="1" velocity="1"/>"#,
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(matches!(e, LoadError::BadLimits { .. }), "{e}");
    assert!(e.to_string().len() < 200, "{e}");
}

#[test]
fn every_error_names_the_file() {
    let dir = std::env::temp_dir().join(format!("gait_dyn_spell_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.urdf");
    std::fs::write(
        &path,
        urdf(Parts {
            axis: "",
            ..Parts::default()
        }),
    )
    .unwrap();
    let e = Model::from_urdf(&path).unwrap_err();
    assert_eq!(e.file(), path.display().to_string());
    assert!(
        e.to_string()
            .starts_with(&format!("{}:4:3:", path.display())),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(unix)]
#[test]
fn unbounded_files_are_refused_at_the_size_bound() {
    // /dev/zero reports size 0: the bound counts the bytes read.
    let e = Model::from_urdf("/dev/zero").unwrap_err();
    assert!(matches!(e, LoadError::TooLarge { .. }), "{e}");
    let e = Model::from_osim("/dev/zero").unwrap_err();
    assert!(matches!(e, LoadError::TooLarge { .. }), "{e}");
}

/// A chain of `n` revolute joints on one line (no line breaks at all).
fn chain_one_line(n: usize) -> String {
    let mut s = String::from(r#"<robot name="c"><link name="l0"/>"#);
    for i in 1..=n {
        s.push_str(&format!(
            r#"<joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint><link name="l{i}"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#,
            i - 1
        ));
    }
    s.push_str("</robot>");
    s
}

#[test]
fn coordinates_above_the_bound_are_refused_by_name() {
    let m = Model::from_urdf_str(&chain_one_line(Model::MAX_DOF)).expect("at the bound");
    assert_eq!(m.nv(), Model::MAX_DOF);
    let e = refused(&chain_one_line(Model::MAX_DOF + 1));
    match &e {
        LoadError::Build {
            source: Error::TooManyCoordinates { coordinates, max },
            ..
        } => assert_eq!((*coordinates, *max), (Model::MAX_DOF + 1, Model::MAX_DOF)),
        other => panic!("{other}"),
    }
    assert!(std::error::Error::source(&e).is_some());
}

#[test]
fn many_attributes_on_one_element_are_read_once() {
    // 50,000 distinct attributes on one element: accepted (unknown attributes are ignored);
    // a repeated one is refused by name.
    let attrs: String = (0..50_000).map(|i| format!(" a{i}=\"{i}\"")).collect();
    let xml = urdf(Parts {
        joint_attr: &attrs,
        ..Parts::default()
    });
    assert!(Model::from_urdf_str(&xml).is_ok());
    let xml = urdf(Parts {
        joint_attr: &format!("{attrs} a7=\"8\""),
        ..Parts::default()
    });
    let e = refused(&xml);
    assert!(matches!(e, LoadError::Xml { .. }), "{e}");
    assert!(e.to_string().contains("a7"), "{e}");
}
