//! Every refusal of the .osim reader, on small hand-written files: the error names the
//! component at fault and the place (file, line, column).

use gait_dyn::error::NameKind;
use gait_dyn::io::osim::{parse_osim, MAX_OSIM_DEPTH};
use gait_dyn::io::LoadError;

/// A minimal valid model: one body on a PinJoint to ground; `joint` replaces the joint.
fn model(joint: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="m">
<Ground name="ground"/>
<BodySet><objects>
<Body name="b"><mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet><objects>
{joint}
</objects></JointSet>
</Model>
</OpenSimDocument>
"#
    )
}

const PIN: &str = r#"<PinJoint name="pin">
<socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/b</socket_child_frame>
<coordinates><Coordinate name="q"><range>-1 1</range></Coordinate></coordinates>
</PinJoint>"#;

fn custom(axes: &str, coords: &str) -> String {
    format!(
        r#"<CustomJoint name="cj">
<socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/b</socket_child_frame>
<coordinates>{coords}</coordinates>
<SpatialTransform>{axes}</SpatialTransform>
</CustomJoint>"#
    )
}

fn err(text: &str) -> LoadError {
    parse_osim(text, "test.osim").expect_err("must be refused")
}

fn assert_names(e: &LoadError, needles: &[&str]) {
    let msg = e.to_string();
    assert!(msg.starts_with("test.osim:"), "{msg}");
    for n in needles {
        assert!(msg.contains(n), "'{n}' not in: {msg}");
    }
}

#[test]
fn the_minimal_model_reads() {
    let m = parse_osim(&model(PIN), "test.osim").unwrap();
    assert_eq!(m.bodies.len(), 1);
    assert_eq!(m.joints[0].coordinates[0].name, "q");
    assert_eq!(m.joints[0].coordinates[0].range, [-1.0, 1.0]);
}

#[test]
fn old_or_missing_version_is_refused_with_the_version() {
    let text = model(PIN).replace("Version=\"40000\"", "Version=\"30000\"");
    let e = err(&text);
    assert!(matches!(e, LoadError::Version { ref version, line: 2, .. } if version == "30000"));
    assert_names(&e, &["Version 30000", "OpenSim 4"]);
    let e = err(&model(PIN).replace(" Version=\"40000\"", ""));
    assert_names(&e, &["Version (none)"]);
}

#[test]
fn not_an_opensim_document() {
    let e = err("<robot name=\"r\"/>");
    assert!(matches!(
        e,
        LoadError::NotAModel {
            line: 1,
            column: 1,
            ..
        }
    ));
    assert_names(&e, &["<robot>", "<OpenSimDocument>"]);
    let e = err("<OpenSimDocument Version=\"40000\"><Other/></OpenSimDocument>");
    assert_names(&e, &["no <Model>"]);
}

#[test]
fn malformed_xml_has_a_place() {
    let e = err("<OpenSimDocument Version=\"40000\">\n<Model name=\"m\">\n</Mode>\n");
    assert!(matches!(e, LoadError::Xml { line: 3, .. }), "{e}");
}

#[test]
fn depth_is_bounded() {
    let deep = "<a>".repeat(MAX_OSIM_DEPTH + 1) + &"</a>".repeat(MAX_OSIM_DEPTH + 1);
    let e = err(&deep);
    assert!(matches!(e, LoadError::TooLarge { .. }), "{e}");
}

#[test]
fn unknown_joint_type_is_named() {
    let j = PIN.replace("PinJoint", "EllipsoidJoint");
    let e = err(&model(&j));
    assert!(matches!(e, LoadError::Unsupported { line: 9, .. }), "{e}");
    assert_names(&e, &["EllipsoidJoint 'pin'", "joint type EllipsoidJoint"]);
}

#[test]
fn unknown_function_type_is_named() {
    let axes = r#"<TransformAxis name="rotation1"><coordinates>q</coordinates><axis>0 0 1</axis>
<Sine name="function"><amplitude>1</amplitude></Sine></TransformAxis>"#;
    let e = err(&model(&custom(axes, "<Coordinate name=\"q\"/>")));
    assert_names(&e, &["CustomJoint 'cj' rotation1", "function type Sine"]);
}

#[test]
fn multi_coordinate_axis_is_refused() {
    let axes = r#"<TransformAxis name="translation1"><coordinates>q r</coordinates><axis>1 0 0</axis>
<LinearFunction name="function"><coefficients>1 1 0</coefficients></LinearFunction></TransformAxis>"#;
    let e = err(&model(&custom(
        axes,
        "<Coordinate name=\"q\"/><Coordinate name=\"r\"/>",
    )));
    assert_names(
        &e,
        &["CustomJoint 'cj' translation1", "2 coordinates (q, r)"],
    );
}

#[test]
fn collinear_axes_are_refused() {
    let axes = r#"<TransformAxis name="rotation1"><coordinates>q</coordinates><axis>0 0 1</axis></TransformAxis>
<TransformAxis name="rotation2"><axis>0 0 2</axis></TransformAxis>"#;
    let e = err(&model(&custom(axes, "<Coordinate name=\"q\"/>")));
    assert_names(
        &e,
        &[
            "CustomJoint 'cj'",
            "rotation1 and rotation2 axes are collinear",
        ],
    );
}

#[test]
fn unused_coordinate_is_refused() {
    let axes = r#"<TransformAxis name="rotation1"><coordinates>q</coordinates><axis>1 0 0</axis>
<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>"#;
    let e = err(&model(&custom(
        axes,
        "<Coordinate name=\"q\"/><Coordinate name=\"spare\"/>",
    )));
    assert_names(
        &e,
        &["coordinate 'spare'", "used by none of its transform axes"],
    );
}

#[test]
fn bad_spline_is_named_with_its_axis() {
    let axes = r#"<TransformAxis name="translation2"><coordinates>q</coordinates><axis>0 1 0</axis>
<SimmSpline name="function"><x>0 1 1</x><y>0 1 2</y></SimmSpline></TransformAxis>"#;
    let e = err(&model(&custom(axes, "<Coordinate name=\"q\"/>")));
    assert!(matches!(e, LoadError::Function { .. }), "{e}");
    assert_names(
        &e,
        &["CustomJoint 'cj' translation2", "x must increase strictly"],
    );
}

#[test]
fn wrong_coordinate_count_is_refused() {
    let j = PIN.replace(
        "<Coordinate name=\"q\"><range>-1 1</range></Coordinate>",
        "<Coordinate name=\"q\"/><Coordinate name=\"r\"/>",
    );
    let e = err(&model(&j));
    assert_names(
        &e,
        &["PinJoint 'pin'", "has 1 coordinate, the file lists 2"],
    );
}

#[test]
fn unknown_frame_is_named() {
    let j = PIN.replace("/bodyset/b<", "/bodyset/nobody<");
    let e = err(&model(&j));
    assert!(matches!(e, LoadError::BadFrame { line: 11, .. }), "{e}");
    assert_names(&e, &["PinJoint 'pin'", "'/bodyset/nobody'"]);
}

#[test]
fn circular_frames_are_refused() {
    let j = r#"<PinJoint name="pin">
<socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>f1</socket_child_frame>
<coordinates><Coordinate name="q"/></coordinates>
<frames>
<PhysicalOffsetFrame name="f1"><socket_parent>../f2</socket_parent></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="f2"><socket_parent>../f1</socket_parent></PhysicalOffsetFrame>
</frames>
</PinJoint>"#;
    let e = err(&model(j));
    assert_names(&e, &["PinJoint 'pin'", "attached to itself"]);
}

#[test]
fn same_body_on_both_sides_is_refused() {
    let j = PIN.replace("/ground<", "/bodyset/b<");
    let e = err(&model(&j));
    assert_names(&e, &["PinJoint 'pin'", "same body"]);
}

#[test]
fn non_finite_and_malformed_numbers_are_named() {
    let text = model(PIN).replace("<mass>2</mass>", "<mass>nan</mass>");
    let e = err(&text);
    assert!(matches!(e, LoadError::BadValue { line: 6, .. }), "{e}");
    assert_names(&e, &["Body 'b'", "<mass>", "not finite"]);
    let text = model(PIN).replace("<inertia>1 1 1 0 0 0</inertia>", "<inertia>1 1 1</inertia>");
    assert_names(
        &err(&text),
        &["Body 'b'", "<inertia>", "3 numbers, expected 6"],
    );
    let text = model(PIN).replace("<range>-1 1</range>", "<range>1 -1</range>");
    assert_names(
        &err(&text),
        &["Coordinate 'q'", "minimum above its maximum"],
    );
    let text = model(PIN).replace("<mass>2</mass>", "<mass>-2</mass>");
    assert_names(&err(&text), &["Body 'b'", "negative"]);
    let text = model(PIN).replace(
        "<range>-1 1</range>",
        "<range>-1 1</range><locked>maybe</locked>",
    );
    assert_names(
        &err(&text),
        &["Coordinate 'q'", "<locked>", "true or false"],
    );
}

#[test]
fn duplicates_are_named() {
    let e = err(&model(&format!(
        "{PIN}\n{}",
        PIN.replace("\"q\"", "\"q2\"")
    )));
    assert!(
        matches!(
            e,
            LoadError::DuplicateName {
                kind: NameKind::Joint,
                ..
            }
        ),
        "{e}"
    );
    let e = err(&model(&format!(
        "{PIN}\n{}",
        PIN.replace("name=\"pin\"", "name=\"pin2\"")
    )));
    assert!(
        matches!(
            e,
            LoadError::DuplicateName {
                kind: NameKind::Coordinate,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn ball_and_free_joints_read_but_are_refused_for_rate_coordinates() {
    let j = PIN.replace("PinJoint", "BallJoint").replace(
        "<Coordinate name=\"q\"><range>-1 1</range></Coordinate>",
        "<Coordinate name=\"a\"/><Coordinate name=\"b\"/><Coordinate name=\"c\"/>",
    );
    let m = parse_osim(&model(&j), "test.osim").unwrap();
    let e = m.require_coordinate_rates("test.osim").unwrap_err();
    assert_names(&e, &["BallJoint 'pin'", "angular velocity"]);
}

#[test]
fn opensim3_layout_in_a_version4_file_is_refused() {
    let j = PIN.replace(
        "<coordinates>",
        "<parent_body>ground</parent_body><location_in_parent>0 0 0</location_in_parent><coordinates>",
    );
    let e = err(&model(&j));
    assert_names(&e, &["PinJoint 'pin'", "OpenSim 3.x joint layout"]);
}
