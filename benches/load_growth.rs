//! How the loaders' cost grows with the input, up to the documented bounds: wall time and
//! peak memory (resident set) of loading files of growing size, each in a fresh process so
//! that one case's peak does not hide the next's.
//!
//! ```sh
//! cargo bench --bench load_growth            # prints one line per case
//! ```
//!
//! Cases: URDF chains and stars of growing degrees of freedom up to `Model::MAX_DOF` and past
//! it (refused by name), one-line URDFs of fixed links up to the element bound, one element
//! with up to a million attributes, a file of the byte bound, `/dev/zero` as URDF, `.osim` and
//! motion file (refused at the byte bound), and CSV motion files of growing row counts. Peak
//! memory is `VmHWM` of `/proc/self/status` (Linux); elsewhere it prints `-`.

use gait_dyn::io::{read_motion, ReadOptions};
use gait_dyn::model::Model;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const CASE_VAR: &str = "GAIT_DYN_GROWTH_CASE";

/// Inertial of a 1 kg link.
const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

/// `n` revolute joints, each the child of the previous (`star`: each a child of the base).
fn tree(n: usize, star: bool) -> String {
    let mut s = String::from("<robot name=\"g\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        let parent = if star { 0 } else { i - 1 };
        s.push_str(&format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{parent}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/></joint>\n<link name=\"l{i}\">{INERTIAL}</link>\n"
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// One revolute joint carrying `n` fixed links, all on one line (no line break at all).
fn fixed_one_line(n: usize) -> String {
    let mut s = format!(
        "<robot name=\"f\"><link name=\"b\"/><joint name=\"m\" type=\"revolute\"><parent link=\"b\"/><child link=\"l0\"/><axis xyz=\"0 0 1\"/></joint><link name=\"l0\">{INERTIAL}</link>"
    );
    for i in 1..=n {
        s.push_str(&format!(
            "<joint name=\"f{i}\" type=\"fixed\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.01\"/></joint><link name=\"l{i}\">{INERTIAL}</link>",
            i - 1
        ));
    }
    s.push_str("</robot>");
    s
}

/// A pendulum whose joint element carries `n` extra attributes.
fn attributes(n: usize) -> String {
    let attrs: String = (0..n).map(|i| format!(" a{i}=\"1\"")).collect();
    format!(
        "<robot name=\"a\"><link name=\"b\"/><joint name=\"j\" type=\"revolute\"{attrs}><parent link=\"b\"/><child link=\"p\"/><axis xyz=\"0 1 0\"/></joint><link name=\"p\">{INERTIAL}</link></robot>"
    )
}

/// A pendulum padded with a comment to exactly `bytes` bytes.
fn padded(bytes: usize) -> String {
    let body = attributes(0);
    let pad = bytes.saturating_sub(body.len() + 7);
    format!("{body}<!--{}-->", "x".repeat(pad))
}

/// A one-pendulum `.osim` whose ForceSet lists `n` (skipped) components, on one line.
fn osim(n: usize) -> String {
    let mut s = String::from(
        r#"<OpenSimDocument Version="40000"><Model name="m"><Ground name="ground"/><BodySet><objects><Body name="b"><mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet><JointSet><objects><PinJoint name="pin"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/b</socket_child_frame><coordinates><Coordinate name="q"><range>-1 1</range></Coordinate></coordinates></PinJoint></objects></JointSet><ForceSet><objects>"#,
    );
    for _ in 0..n {
        s.push_str("<a/>");
    }
    s.push_str("</objects></ForceSet></Model></OpenSimDocument>");
    s
}

/// An `.osim` chain of `n` bodies on PinJoints, each on the previous.
fn osim_chain(n: usize) -> String {
    let mut bodies = String::new();
    let mut joints = String::new();
    for i in 1..=n {
        bodies.push_str(&format!(
            "<Body name=\"b{i}\"><mass>1</mass><mass_center>0 -0.05 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body>\n"
        ));
        let parent = if i == 1 {
            "/ground".to_string()
        } else {
            format!("/bodyset/b{}", i - 1)
        };
        joints.push_str(&format!(
            "<PinJoint name=\"j{i}\"><socket_parent_frame>{parent}</socket_parent_frame><socket_child_frame>/bodyset/b{i}</socket_child_frame><coordinates><Coordinate name=\"q{i}\"/></coordinates></PinJoint>\n"
        ));
    }
    format!(
        "<OpenSimDocument Version=\"40000\"><Model name=\"c\"><Ground name=\"ground\"/><BodySet><objects>{bodies}</objects></BodySet><JointSet><objects>{joints}</objects></JointSet></Model></OpenSimDocument>"
    )
}

/// The pendulum `.osim` with `bytes` of text in a skipped element.
fn osim_text(bytes: usize) -> String {
    osim(0).replace(
        "<objects></objects></ForceSet>",
        &format!(
            "<objects><a>{}</a></objects></ForceSet>",
            "1 ".repeat(bytes / 2)
        ),
    )
}

/// A CSV motion of `rows` rows and 12 joint columns.
fn csv(rows: usize) -> String {
    let mut s = String::from("time");
    for j in 0..12 {
        s.push_str(&format!(",q{j}"));
    }
    s.push('\n');
    for i in 0..rows {
        s.push_str(&format!("{}", i as f64 * 0.001));
        for j in 0..12 {
            s.push_str(&format!(",{:.6}", ((i + j) as f64 * 0.01).sin()));
        }
        s.push('\n');
    }
    s
}

/// What a case loads.
enum Input {
    Urdf(String),
    Osim(String),
    Motion(String),
}

fn cases() -> Vec<(String, Input)> {
    let mut v = Vec::new();
    for n in [256, 512, 1024, 2048, 2049] {
        v.push((
            format!("urdf chain, {n} joints"),
            Input::Urdf(tree(n, false)),
        ));
    }
    for n in [2048, 20_000] {
        v.push((format!("urdf star, {n} joints"), Input::Urdf(tree(n, true))));
    }
    for n in [1_000, 10_000, 24_000, 30_000] {
        v.push((
            format!("urdf one line, {n} fixed links"),
            Input::Urdf(fixed_one_line(n)),
        ));
    }
    for n in [10_000, 100_000, 1_000_000] {
        v.push((
            format!("urdf one element, {n} attributes"),
            Input::Urdf(attributes(n)),
        ));
    }
    v.push((
        "urdf of the byte bound".into(),
        Input::Urdf(padded(Model::MAX_URDF_BYTES)),
    ));
    v.push((
        "urdf one byte above".into(),
        Input::Urdf(padded(Model::MAX_URDF_BYTES + 1)),
    ));
    for n in [100_000, 499_950, 500_000] {
        v.push((format!("osim one line, {n} elements"), Input::Osim(osim(n))));
    }
    for n in [512, 2048, 20_000] {
        v.push((
            format!("osim chain, {n} joints"),
            Input::Osim(osim_chain(n)),
        ));
    }
    v.push((
        "osim, 60 MB of text".into(),
        Input::Osim(osim_text(60 * 1024 * 1024)),
    ));
    v.push(("urdf /dev/zero".into(), Input::Urdf("/dev/zero".into())));
    v.push(("osim /dev/zero".into(), Input::Osim("/dev/zero".into())));
    v.push(("motion /dev/zero".into(), Input::Motion("/dev/zero".into())));
    for rows in [10_000, 100_000, 500_000] {
        v.push((format!("csv, {rows} rows × 13"), Input::Motion(csv(rows))));
    }
    v
}

/// Peak resident set of this process, MB (`VmHWM`, Linux).
fn peak_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Child: loads one file and prints `seconds peak_mb outcome`.
fn run_case(kind: &str, path: &Path) {
    let start = Instant::now();
    let outcome = match kind {
        "urdf" => match Model::from_urdf(path) {
            Ok(m) => format!("ok, nv = {}, {} frames", m.nv(), m.frames().len()),
            Err(e) => format!("refused: {}", head(&e.to_string())),
        },
        "osim" => match Model::from_osim(path) {
            Ok(m) => format!("ok, nv = {}", m.nv()),
            Err(e) => format!("refused: {}", head(&e.to_string())),
        },
        _ => match read_motion(path, &ReadOptions::default()) {
            Ok(t) => format!("ok, {} rows", t.len()),
            Err(e) => format!("refused: {}", head(&e.to_string())),
        },
    };
    let secs = start.elapsed().as_secs_f64();
    let peak = peak_mb().map_or("-".to_string(), |p| format!("{p:.0}"));
    println!("{secs:.3}\t{peak}\t{outcome}");
}

/// The message without the (long) file path, at most 90 characters.
fn head(message: &str) -> String {
    let m = message
        .split_once(": ")
        .map_or(message, |(_, rest)| rest)
        .to_string();
    m.chars().take(90).collect()
}

fn main() {
    if let Ok(case) = std::env::var(CASE_VAR) {
        let (kind, path) = case.split_once(':').expect("kind:path");
        run_case(kind, Path::new(path));
        return;
    }
    let dir = std::env::temp_dir().join(format!("gait_dyn_growth_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let exe = std::env::current_exe().expect("own path");
    println!(
        "{:<36} {:>10} {:>8} {:>8}  outcome",
        "case", "bytes", "s", "peak MB"
    );
    for (i, (name, input)) in cases().into_iter().enumerate() {
        let (kind, path, bytes): (&str, PathBuf, String) = match input {
            Input::Urdf(text) | Input::Osim(text) | Input::Motion(text)
                if text.starts_with("/dev/") =>
            {
                let kind = if name.starts_with("urdf") {
                    "urdf"
                } else if name.starts_with("osim") {
                    "osim"
                } else {
                    "motion"
                };
                (kind, PathBuf::from(text), "∞".into())
            }
            Input::Urdf(text) => write(&dir, i, "urdf", &text),
            Input::Osim(text) => write(&dir, i, "osim", &text),
            Input::Motion(text) => write(&dir, i, "csv", &text),
        };
        let out = Command::new(&exe)
            .env(CASE_VAR, format!("{kind}:{}", path.display()))
            .output()
            .expect("run the case");
        let text = String::from_utf8_lossy(&out.stdout);
        let mut parts = text.trim().splitn(3, '\t');
        let (s, peak, outcome) = (
            parts.next().unwrap_or("?"),
            parts.next().unwrap_or("?"),
            parts.next().unwrap_or("(no output: crashed?)"),
        );
        println!("{name:<36} {bytes:>10} {s:>8} {peak:>8}  {outcome}");
        if path.starts_with(&dir) {
            std::fs::remove_file(&path).ok();
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn write(dir: &Path, i: usize, ext: &str, text: &str) -> (&'static str, PathBuf, String) {
    let path = dir.join(format!("case{i}.{ext}"));
    std::fs::write(&path, text).expect("write the case");
    let kind = match ext {
        "urdf" => "urdf",
        "osim" => "osim",
        _ => "motion",
    };
    (kind, path, text.len().to_string())
}
