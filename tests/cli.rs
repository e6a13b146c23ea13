//! The `gait-dyn` binary driven as a user would: files in a temporary directory, arguments,
//! exit codes, stdout and stderr. Physics checked against closed forms (a pendulum), and
//! forward dynamics against inverse dynamics (round trip) and locking against merging.

use gait_dyn::model::STANDARD_GRAVITY;
use std::f64::consts::PI;
use std::path::Path;

mod common;
use common::cli::{code, run, stderr, stdout, Dir};

/// A pendulum: 2 kg at 0.5 m below a y-axis hinge 1 m up, Iyy about the COM 0.01 kg·m², a
/// fixed `tip` frame 0.5 m below the hinge (at the COM). Its equation: τ = I_o q̈ + m g l sin q,
/// I_o = 0.01 + 2·0.5² = 0.51 kg·m².
const PENDULUM: &str = r#"<robot name="pendulum">
  <link name="world"/>
  <joint name="swing" type="revolute">
    <parent link="world"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.5"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="tip_fixed" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0 0 -0.5"/></joint>
  <link name="tip"/>
</robot>
"#;
const I_O: f64 = 0.51;
const MGL: f64 = 2.0 * STANDARD_GRAVITY * 0.5;

/// A double pendulum (hip, knee about y) and the single rigid pendulum it becomes with the
/// knee locked at 0.4 rad (built by hand: the shank's mass placed where the lock puts it).
const DOUBLE: &str = r#"<robot name="double">
  <link name="world"/>
  <joint name="hip" type="revolute"><parent link="world"/><child link="thigh"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint>
  <link name="thigh"><inertial><origin xyz="0 0 -0.2"/><mass value="8"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.02"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/></joint>
  <link name="shank"><inertial><origin xyz="0 0 -0.2"/><mass value="3"/>
    <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.006"/></inertial></link>
</robot>
"#;

fn single_with_knee_at(angle: f64) -> String {
    // The locked shank hangs from the knee frame rotated by `angle` about y.
    format!(
        r#"<robot name="single">
  <link name="world"/>
  <joint name="hip" type="revolute"><parent link="world"/><child link="thigh"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint>
  <link name="thigh"><inertial><origin xyz="0 0 -0.2"/><mass value="8"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.02"/></inertial></link>
  <joint name="knee_fixed" type="fixed"><parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 -0.4" rpy="0 {angle} 0"/></joint>
  <link name="shank"><inertial><origin xyz="0 0 -0.2"/><mass value="3"/>
    <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.006"/></inertial></link>
</robot>
"#
    )
}

/// A body whose mass sits on its own joint axis with no rotational inertia: its joint moves
/// no mass, so forward dynamics is singular there.
const SINGULAR: &str = r#"<robot name="singular">
  <link name="world"/>
  <joint name="spin" type="revolute"><parent link="world"/><child link="bead"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/></joint>
  <link name="bead"><inertial><mass value="5"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
</robot>
"#;

/// Parses our CSV output: header names, then rows.
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|x| x.trim().parse::<f64>().expect("number"))
                .collect()
        })
        .collect();
    (header, rows)
}

/// q(t) = 0.5 sin(2πt), 100 samples over one period (end point left out).
fn sine_motion_csv(column: &str) -> String {
    let mut s = format!("time,{column}\n");
    for i in 0..100 {
        let t = i as f64 * 0.01;
        s.push_str(&format!("{t},{}\n", 0.5 * (2.0 * PI * t).sin()));
    }
    s
}

fn pendulum_torque(t: f64) -> f64 {
    let w = 2.0 * PI;
    let q = 0.5 * (w * t).sin();
    let a = -0.5 * w * w * (w * t).sin();
    I_O * a + MGL * q.sin()
}

#[test]
fn help_for_every_command() {
    for args in [
        vec!["--help"],
        vec!["help"],
        vec!["inspect", "--help"],
        vec!["id", "-h"],
        vec!["fd", "--help"],
        vec!["help", "fd"],
    ] {
        let o = run(&args);
        assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
        assert!(stdout(&o).contains("USAGE"), "{args:?}");
    }
    assert!(stdout(&run(&["id", "--help"])).contains("--force FRAME:FX,FY,FZ"));
    assert!(stdout(&run(&["fd", "--help"])).contains("--lock JOINT=VALUE"));
}

#[test]
fn usage_errors_exit_2() {
    let d = Dir::new("usage");
    let model = d.file("p.urdf", PENDULUM);
    let motion = d.file("m.csv", &sine_motion_csv("swing"));
    for args in [
        vec![],
        vec!["frobnicate"],
        vec!["inspect"],
        vec!["inspect", &model, "--bogus"],
        vec!["id", &model],
        vec!["id", &model, &motion, "--diff", "wavelet"],
        vec!["id", &model, &motion, "--force", "nowhere:1,0,0"],
        vec!["id", &model, &motion, "--force", "tip:1,0"],
        vec!["id", &model, &motion, "--cutoff"],
        vec!["fd", &model, &motion],
        vec!["fd", &model, &motion, "--t-end", "7"],
        vec!["fd", &model, &motion, "--t-end", "0.5", "--q0", "1,2"],
        vec!["fd", &model, &motion, "--t-end", "0.5", "--lock", "elbow=0"],
    ] {
        let o = run(&args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).starts_with("gait-dyn: error:"), "{args:?}");
    }
}

#[test]
fn inspect_text_and_json() {
    let d = Dir::new("inspect");
    let model = d.file("p.urdf", PENDULUM);
    let o = run(&["inspect", &model]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    for needle in [
        "pendulum",
        "dof:        1",
        "2.000000 kg",
        "swing",
        "revolute",
        "tip",
    ] {
        assert!(text.contains(needle), "missing {needle} in\n{text}");
    }
    let o = run(&["inspect", "--json", &model]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(v["nq"], 1);
    assert!((v["total_mass"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(v["joints"][0]["name"], "swing");
    assert!(v["joints"][0]["lower"].is_null(), "no <limit>: unlimited");
    let tip = v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["name"] == "tip")
        .expect("tip frame");
    assert_eq!(tip["body"], "arm");
    // 1 m hinge height minus 0.5 m: the tip is 0.5 m up at q = 0.
    let z = tip["world_position_at_zero"][2].as_f64().unwrap();
    assert!((z - 0.5).abs() < 1e-12, "tip z {z}");
    let com = v["bodies"][0]["com"][2].as_f64().unwrap();
    assert!((com + 0.5).abs() < 1e-12);
}

#[test]
fn bad_urdf_names_file_line_and_column() {
    let d = Dir::new("badurdf");
    let bad = PENDULUM.replace(r#"<origin xyz="0 0 1"/>"#, r#"<origin xyz="0 abc 1"/>"#);
    let model = d.file("bad.urdf", &bad);
    let o = run(&["inspect", &model]);
    assert_eq!(code(&o), 3);
    let err = stderr(&o);
    // Line 5 of the file, column 5 (after four spaces).
    assert!(err.contains(&format!("{model}:5:5:")), "{err}");
    assert!(err.contains("swing") && err.contains("abc"), "{err}");

    let no_axis = PENDULUM.replace(r#"<axis xyz="0 1 0"/>"#, "");
    let model = d.file("noaxis.urdf", &no_axis);
    let o = run(&["inspect", &model]);
    assert_eq!(code(&o), 3);
    assert!(
        stderr(&o).contains(&format!("{model}:3:3:")),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("no <axis>"), "{}", stderr(&o));

    let o = run(&["inspect", &d.path("missing.urdf")]);
    assert_eq!(code(&o), 3);
    assert!(stderr(&o).contains("missing.urdf"));
    let motion = d.file("m.csv", &sine_motion_csv("swing"));
    assert_eq!(code(&run(&["id", &model, &motion])), 3);
}

#[test]
fn id_matches_the_pendulum_equation() {
    let d = Dir::new("idpend");
    let model = d.file("p.urdf", PENDULUM);
    let motion = d.file("m.csv", &sine_motion_csv("swing"));
    // Fourier differentiation is exact for a sinusoid sampled over its period.
    let o = run(&[
        "id",
        &model,
        &motion,
        "--diff",
        "fourier",
        "--harmonics",
        "3",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (header, rows) = parse_csv(&stdout(&o));
    assert_eq!(header, ["time [s]", "swing [N·m]"]);
    assert_eq!(rows.len(), 100);
    let peak = rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
    for r in &rows {
        let want = pendulum_torque(r[0]);
        assert!(
            (r[1] - want).abs() < 1e-9 * peak,
            "t {}: {} vs {want}",
            r[0],
            r[1]
        );
    }
    // The smoothing spline (default): exact up to its filtering; away from the ends the
    // 6 Hz half-gain filter attenuates a 1 Hz signal by 1/(1 + (1/6)^4) ≈ 0.9992.
    let o = run(&["id", &model, &motion, "-o", &d.path("tau.csv")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).is_empty(), "-o writes the file, not stdout");
    let (_, rows) = parse_csv(&std::fs::read_to_string(d.path("tau.csv")).unwrap());
    for r in rows.iter().filter(|r| r[0] > 0.2 && r[0] < 0.8) {
        let want = pendulum_torque(r[0]);
        assert!(
            (r[1] - want).abs() < 5e-3 * peak,
            "t {}: {} vs {want}",
            r[0],
            r[1]
        );
    }
}

#[test]
fn id_reads_opensim_mot_in_degrees_and_column_maps() {
    let d = Dir::new("idmot");
    let model = d.file("p.urdf", PENDULUM);
    let mut mot = String::from(
        "Coordinates\nversion=1\nnRows=100\nnColumns=3\ninDegrees=yes\nendheader\ntime\tpendulum_angle\tpelvis_tx\n",
    );
    for i in 0..100 {
        let t = i as f64 * 0.01;
        let deg = (0.5 * (2.0 * PI * t).sin()).to_degrees();
        mot.push_str(&format!("{t}\t{deg}\t0.1\n"));
    }
    let mot = d.file("walk.mot", &mot);
    let map = d.file("map.csv", "file_column,joint_name\npendulum_angle,swing\n");
    let o = run(&["id", &model, &mot, "--map", &map, "--diff", "fourier"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (_, rows) = parse_csv(&stdout(&o));
    let peak = rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
    for r in &rows {
        assert!((r[1] - pendulum_torque(r[0])).abs() < 1e-8 * peak);
    }
    // Without the map the joint has no column: a bad input file, naming the joint.
    let o = run(&["id", &model, &mot]);
    assert_eq!(code(&o), 3);
    assert!(stderr(&o).contains("swing"), "{}", stderr(&o));
}

#[test]
fn id_with_a_point_force() {
    let d = Dir::new("idforce");
    let model = d.file("p.urdf", PENDULUM);
    let mut still = String::from("time,swing\n");
    for i in 0..10 {
        still.push_str(&format!("{},0\n", i as f64 * 0.1));
    }
    let motion = d.file("still.csv", &still);
    // Hanging still, a 10 N push along +x at the tip (0.5 m below the hinge) has moment
    // r × F = (0,0,−0.5) × (10,0,0) = (0,−5,0) about the hinge: the joint must supply +5 N·m.
    let o = run(&["id", &model, &motion, "--force", "tip:10,0,0"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (_, rows) = parse_csv(&stdout(&o));
    for r in &rows {
        assert!((r[1] - 5.0).abs() < 1e-9, "{}", r[1]);
    }
    // Two forces add; one on the fixed base moves nothing.
    let o = run(&[
        "id",
        &model,
        &motion,
        "--force",
        "tip:10,0,0",
        "--force=arm:0,0,5",
        "--force",
        "world:100,0,0",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (_, rows) = parse_csv(&stdout(&o));
    // A vertical force at the hinge itself has no moment.
    assert!((rows[0][1] - 5.0).abs() < 1e-9, "{}", rows[0][1]);
}

#[test]
fn bad_motion_file_names_file_and_line() {
    let d = Dir::new("badmotion");
    let model = d.file("p.urdf", PENDULUM);
    let motion = d.file("m.csv", "time,swing\n0,0\n0.01,abc\n0.02,0\n");
    let o = run(&["id", &model, &motion]);
    assert_eq!(code(&o), 3);
    assert!(
        stderr(&o).contains(&format!("{motion}:3")),
        "{}",
        stderr(&o)
    );
    let motion = d.file("back.csv", "time,swing\n0,0\n0.02,0\n0.01,0\n");
    let o = run(&["id", &model, &motion]);
    assert_eq!(code(&o), 3);
    assert!(stderr(&o).contains(":4"), "{}", stderr(&o));
}

#[test]
fn fd_reproduces_the_motion_id_was_given() {
    let d = Dir::new("roundtrip");
    let model = d.file("p.urdf", PENDULUM);
    let motion = d.file("m.csv", &sine_motion_csv("swing"));
    let tau = d.path("tau.csv");
    let o = run(&["id", &model, &motion, "--diff", "fourier", "-o", &tau]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // Start on the motion: q(0) = 0, q̇(0) = 0.5·2π = π.
    let o = run(&[
        "fd",
        &model,
        &tau,
        "--t-end",
        "0.5",
        "--v0",
        "swing=3.141592653589793",
        "--velocities",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (header, rows) = parse_csv(&stdout(&o));
    assert_eq!(header, ["time [s]", "swing [rad]", "swing_v [rad/s]"]);
    assert_eq!(rows.len(), 51);
    // The torques are sampled every 10 ms and interpolated linearly, which is the only error:
    // O(dt²·τ''/8) ≈ 5e-4 relative in the acceleration.
    for r in &rows {
        let q = 0.5 * (2.0 * PI * r[0]).sin();
        let v = PI * (2.0 * PI * r[0]).cos();
        assert!((r[1] - q).abs() < 1e-3, "t {}: q {} vs {q}", r[0], r[1]);
        assert!((r[2] - v).abs() < 1e-2, "t {}: v {} vs {v}", r[0], r[2]);
    }
    // --dt sets the output grid.
    let o = run(&["fd", &model, &tau, "--t-end", "0.5", "--dt", "0.1"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(parse_csv(&stdout(&o)).1.len(), 6);
}

#[test]
fn fd_with_a_locked_joint_equals_the_merged_model() {
    let d = Dir::new("lock");
    let double = d.file("double.urdf", DOUBLE);
    let single = d.file("single.urdf", &single_with_knee_at(0.4));
    // Zero torque: a free swing from 0.3 rad, the knee (column present) ignored when locked.
    let torques = d.file("tau.csv", "time,hip,knee\n0,0,0\n1,0,0\n");
    let a = run(&[
        "fd", &double, &torques, "--t-end", "1", "--lock", "knee=0.4", "--q0", "hip=0.3", "--dt",
        "0.05",
    ]);
    assert_eq!(code(&a), 0, "{}", stderr(&a));
    let (ha, ra) = parse_csv(&stdout(&a));
    assert_eq!(ha, ["time [s]", "hip [rad]"]);
    let b = run(&[
        "fd", &single, &torques, "--t-end", "1", "--q0", "0.3", "--dt", "0.05",
    ]);
    assert_eq!(code(&b), 0, "{}", stderr(&b));
    let (_, rb) = parse_csv(&stdout(&b));
    assert_eq!(ra.len(), rb.len());
    let swing = ra.iter().map(|r| (r[1] - 0.3).abs()).fold(0.0, f64::max);
    assert!(swing > 0.1, "the pendulum must actually swing ({swing})");
    for (x, y) in ra.iter().zip(&rb) {
        assert!(
            (x[1] - y[1]).abs() < 1e-6,
            "t {}: {} vs {}",
            x[0],
            x[1],
            y[1]
        );
    }
}

#[test]
fn fd_singular_model_exits_4_naming_the_body() {
    let d = Dir::new("singular");
    let model = d.file("s.urdf", SINGULAR);
    let torques = d.file("tau.csv", "time,spin\n0,1\n1,1\n");
    let o = run(&["fd", &model, &torques, "--t-end", "1"]);
    assert_eq!(code(&o), 4, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("bead") && err.contains("spin"), "{err}");
}

#[test]
fn unwritable_output_exits_5() {
    let d = Dir::new("output");
    let model = d.file("p.urdf", PENDULUM);
    let motion = d.file("m.csv", &sine_motion_csv("swing"));
    let target = Path::new(&d.path("no_such_dir")).join("tau.csv");
    let o = run(&["id", &model, &motion, "-o", &target.to_string_lossy()]);
    assert_eq!(code(&o), 5, "{}", stderr(&o));
}

#[test]
fn the_shipped_gait_skeleton() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf");
    let full = dir
        .join("gait_skeleton.urdf")
        .to_string_lossy()
        .into_owned();
    let o = run(&["inspect", "--json", &full]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["nq"], 12);
    // Shanks 3.16, thighs 10.34, pelvis 5, torso 39.953 kg.
    let mass = v["total_mass"].as_f64().unwrap();
    assert!((mass - 71.953).abs() < 1e-9, "{mass}");
    let names: Vec<String> = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["name"].as_str().unwrap().to_string())
        .collect();
    // Zero torque from rest: the point-mass pelvis makes a motion that moves no mass.
    let d = Dir::new("skeleton");
    let zeros = vec!["0"; names.len()].join(",");
    let torques = d.file(
        "zero.csv",
        &format!("time,{}\n0,{zeros}\n1,{zeros}\n", names.join(",")),
    );
    let o = run(&["fd", &full, &torques, "--t-end", "0.1"]);
    assert_eq!(code(&o), 4, "{}", stderr(&o));
    assert!(stderr(&o).contains("st_hip_flex"), "{}", stderr(&o));
    // Locking the swing hip flexion removes that motion: the reduced model integrates.
    let o = run(&[
        "fd",
        &full,
        &torques,
        "--t-end",
        "0.1",
        "--lock",
        "sw_hip_flex=0",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (header, rows) = parse_csv(&stdout(&o));
    assert_eq!(header.len(), names.len(), "time + 11 free joints");
    assert!(rows.iter().all(|r| r.iter().all(|x| x.is_finite())));
}
