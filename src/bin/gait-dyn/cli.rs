//! The `gait-dyn` commands: argument parsing (hand-written, no dependency), `inspect`, `id`,
//! `fd`. Every failure is a [`CliError`] carrying the documented exit code.

use gait_dyn::algorithms::{aba, forward_kinematics, rnea_ext, ExternalForce};
use gait_dyn::error::Error as ModelError;
use gait_dyn::integrate::{self, IntegrateError, Options};
use gait_dyn::io::{self, IoError, MotionTable, OutputColumn, ReadOptions};
use gait_dyn::model::{CoordinateMotion, JointKind, Model};
use gait_dyn::signal::{CubicSpline, FourierSeries};
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::Path;

/// Bad command line.
pub const EXIT_USAGE: i32 = 2;
/// An input file is unreadable or malformed.
pub const EXIT_INPUT: i32 = 3;
/// The computation failed numerically.
pub const EXIT_NUMERIC: i32 = 4;
/// The output could not be written.
pub const EXIT_OUTPUT: i32 = 5;

/// An error with its exit code.
#[derive(Debug)]
pub struct CliError {
    /// Exit code (one of the `EXIT_*` constants).
    pub code: i32,
    /// Message for stderr.
    pub message: String,
}

fn usage(message: impl Into<String>) -> CliError {
    CliError {
        code: EXIT_USAGE,
        message: format!("{} (see gait-dyn --help)", message.into()),
    }
}

fn input(message: impl Into<String>) -> CliError {
    CliError {
        code: EXIT_INPUT,
        message: message.into(),
    }
}

fn numeric(message: impl Into<String>) -> CliError {
    CliError {
        code: EXIT_NUMERIC,
        message: message.into(),
    }
}

const MAIN_HELP: &str = "\
gait-dyn: rigid-body dynamics of URDF models for gait biomechanics

USAGE:
    gait-dyn inspect MODEL.urdf [--json]
    gait-dyn id MODEL.urdf MOTION [OPTIONS]
    gait-dyn fd MODEL.urdf TORQUES.csv --t-end T [OPTIONS]
    gait-dyn help COMMAND | COMMAND --help

COMMANDS:
    inspect   bodies, joints, masses, degrees of freedom, frames, total mass
    id        inverse dynamics: joint torques along a recorded motion
    fd        forward dynamics: integrate the motion produced by joint torques

EXIT CODES:
    0 success, 2 usage error, 3 bad input file, 4 numerical failure, 5 cannot write output
";

const INSPECT_HELP: &str = "\
gait-dyn inspect: describe a URDF model

USAGE:
    gait-dyn inspect MODEL.urdf [--json]

Prints the model name, fixed base, degrees of freedom, total moving mass, the joints in
coordinate order (type, axis, limits, parent body), the bodies (mass, centre of mass,
inertia about it, in the body frame) and every frame (its body, its position in the body
frame and in the world at q = 0).

OPTIONS:
    --json      machine-readable output (infinite limits are null)
    -h, --help  this help
";

const ID_HELP: &str = "\
gait-dyn id: joint torques along a motion (recursive Newton-Euler)

USAGE:
    gait-dyn id MODEL.urdf MOTION [OPTIONS]

MOTION is a CSV file (a time column, one column per joint in radians; a header unit
suffix _deg or [deg] marks degrees) or an OpenSim .mot/.sto file (inDegrees=yes converts
degrees to radians). Every moving joint of the model needs a column; other columns are
ignored (listed on stderr). Velocities and accelerations are the exact derivatives of a
fit to each column:
  spline   (default) Reinsch cubic smoothing spline with half gain at --cutoff Hz
  fourier  least-squares Fourier series, --harmonics terms of period --period

OPTIONS:
    --map FILE               CSV of `file_column,joint_name` lines renaming columns
    --time-column NAME       time column (default: `time`, else the first column)
    --diff spline|fourier    differentiation method (default spline)
    --cutoff HZ              spline half-gain frequency (default 6; 0 = interpolate)
    --harmonics N            Fourier harmonics (default 5, as the thesis)
    --period T               Fourier period in s (default: duration + one mean sample step)
    --force FRAME:FX,FY,FZ   constant force (N, world axes) at the origin of FRAME; repeatable
    --gravity GX,GY,GZ       gravity in m/s^2 (default 0,0,-9.81)
    -o, --output FILE        write the CSV there (default: standard output)
    -h, --help               this help

OUTPUT: CSV with header `time [s]` and one column per joint, `NAME [N·m]` (revolute) or
`NAME [N]` (prismatic), the generalised force each joint must supply.
";

const FD_HELP: &str = "\
gait-dyn fd: integrate forward dynamics (articulated-body algorithm, Dormand-Prince 5(4))

USAGE:
    gait-dyn fd MODEL.urdf TORQUES.csv --t-end T [OPTIONS]

TORQUES.csv has a time column and one column per free joint (N·m or N; units in the
header are ignored, so `gait-dyn id` output can be fed back). Torques are interpolated
linearly between samples; integration starts at the first sample time and must end at or
before the last. Columns of locked joints and unknown columns are ignored (listed on stderr).

OPTIONS:
    --t-end T                end time in s (required)
    --q0 VALUES              initial positions: `j1=v1,j2=v2` (others 0) or all nq values in
                             coordinate order (rad or m; default all 0)
    --v0 VALUES              initial velocities, same forms (default all 0)
    --lock JOINT=VALUE       fix a joint at VALUE (rad or m) to integrate a reduced model;
                             repeatable
    --dt DT                  output every DT s (default: at the torque sample times)
    --rtol R, --atol A       integrator tolerances (default 1e-8, 1e-10)
    --velocities             also write joint velocities (`NAME_v [rad/s]` or `[m/s]`)
    --map FILE               CSV of `file_column,joint_name` lines renaming torque columns
    --time-column NAME       time column (default: `time`, else the first column)
    --gravity GX,GY,GZ       gravity in m/s^2 (default 0,0,-9.81)
    -o, --output FILE        write the CSV there (default: standard output)
    -h, --help               this help

OUTPUT: CSV with header `time [s]` and one column per free joint, `NAME [rad]` or `NAME [m]`.
";

/// Parsed options of one subcommand.
struct Args {
    positional: Vec<String>,
    values: HashMap<&'static str, Vec<String>>,
    flags: Vec<&'static str>,
}

impl Args {
    fn one(&self, name: &str) -> Option<&str> {
        self.values
            .get(name)
            .and_then(|v| v.last())
            .map(String::as_str)
    }
    fn all(&self, name: &str) -> &[String] {
        self.values.get(name).map_or(&[], |v| v.as_slice())
    }
    fn flag(&self, name: &str) -> bool {
        self.flags.contains(&name)
    }
}

/// Parses `args` for a subcommand accepting `valued` options (which take a value, as
/// `--opt v` or `--opt=v`) and `flags`. `-o` is `--output`.
fn parse(
    command: &str,
    args: &[String],
    valued: &[&'static str],
    flags: &[&'static str],
) -> Result<Args, CliError> {
    let mut out = Args {
        positional: Vec::new(),
        values: HashMap::new(),
        flags: Vec::new(),
    };
    let mut i = 0;
    let mut only_positional = false;
    while i < args.len() {
        let a = &args[i];
        i += 1;
        if only_positional || !a.starts_with('-') || a == "-" || is_number(a) {
            out.positional.push(a.clone());
            continue;
        }
        if a == "--" {
            only_positional = true;
            continue;
        }
        let (key, inline) = match a.split_once('=') {
            Some((k, v)) => (k, Some(v.to_string())),
            None => (a.as_str(), None),
        };
        let key = if key == "-o" { "--output" } else { key };
        let name = key.trim_start_matches('-');
        if let Some(&v) = valued.iter().find(|&&v| v == name) {
            let value = match inline {
                Some(x) => x,
                None => {
                    let Some(x) = args.get(i) else {
                        return Err(usage(format!("{command}: option {key} needs a value")));
                    };
                    i += 1;
                    x.clone()
                }
            };
            out.values.entry(v).or_default().push(value);
        } else if let Some(&f) = flags.iter().find(|&&f| f == name) {
            if inline.is_some() {
                return Err(usage(format!("{command}: option {key} takes no value")));
            }
            out.flags.push(f);
        } else {
            return Err(usage(format!("{command}: unknown option {a}")));
        }
    }
    Ok(out)
}

fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok()
}

fn wants_help(args: &[String]) -> bool {
    args.iter()
        .take_while(|a| *a != "--")
        .any(|a| a == "-h" || a == "--help")
}

/// Runs the tool on its arguments (without the program name).
pub fn run(args: &[String]) -> Result<(), CliError> {
    let Some(command) = args.first() else {
        return Err(usage("no command given: inspect, id or fd"));
    };
    let rest = &args[1..];
    match command.as_str() {
        "-h" | "--help" => {
            print!("{MAIN_HELP}");
            Ok(())
        }
        "-V" | "--version" => {
            println!("gait-dyn {}", env!("CARGO_PKG_VERSION"));
            Ok(())
        }
        "help" => {
            let text = match rest.first().map(String::as_str) {
                None => MAIN_HELP,
                Some("inspect") => INSPECT_HELP,
                Some("id") => ID_HELP,
                Some("fd") => FD_HELP,
                Some(other) => return Err(usage(format!("no command `{other}`"))),
            };
            print!("{text}");
            Ok(())
        }
        "inspect" if wants_help(rest) => {
            print!("{INSPECT_HELP}");
            Ok(())
        }
        "id" if wants_help(rest) => {
            print!("{ID_HELP}");
            Ok(())
        }
        "fd" if wants_help(rest) => {
            print!("{FD_HELP}");
            Ok(())
        }
        "inspect" => inspect(rest),
        "id" => inverse(rest),
        "fd" => forward(rest),
        other => Err(usage(format!("unknown command `{other}`"))),
    }
}

/// Loads a URDF, naming the file (and line and column when known) on failure.
fn load_model(path: &str) -> Result<Model, CliError> {
    Model::from_urdf(path).map_err(|e| match (&e, e.location()) {
        (ModelError::Io { source, .. }, _) => input(format!("{path}: cannot read: {source}")),
        (_, Some((line, column))) => {
            // The place goes in front, `file:line:column:`, as compilers write it.
            let text = e.cause().to_string();
            let prefix = format!("line {line}, column {column}: ");
            let text = text.strip_prefix(&prefix).unwrap_or(&text);
            input(format!("{path}:{line}:{column}: {text}"))
        }
        _ => input(format!("{path}: {e}")),
    })
}

fn io_error(e: IoError) -> CliError {
    match e {
        IoError::InvalidTable(_) => CliError {
            code: EXIT_OUTPUT,
            message: e.to_string(),
        },
        _ => input(e.to_string()),
    }
}

fn parse_vec3(what: &str, text: &str) -> Result<Vector3<f64>, CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(usage(format!(
            "{what} `{text}` needs three comma-separated numbers"
        )));
    }
    let mut v = Vector3::zeros();
    for (k, p) in parts.iter().enumerate() {
        v[k] = parse_finite(what, p)?;
    }
    Ok(v)
}

fn parse_finite(what: &str, text: &str) -> Result<f64, CliError> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(usage(format!("{what}: `{text}` is not a finite number"))),
    }
}

fn apply_gravity(model: Model, a: &Args) -> Result<Model, CliError> {
    match a.one("gravity") {
        Some(g) => {
            let g = parse_vec3("--gravity", g)?;
            model
                .with_gravity(g)
                .map_err(|e| usage(format!("--gravity: {e}")))
        }
        None => Ok(model),
    }
}

fn model_and_file<'a>(
    command: &str,
    a: &'a Args,
    second: &str,
) -> Result<(&'a str, &'a str), CliError> {
    match a.positional.as_slice() {
        [m, f] => Ok((m, f)),
        [] | [_] => Err(usage(format!("{command}: needs MODEL.urdf and {second}"))),
        _ => Err(usage(format!(
            "{command}: too many arguments ({})",
            a.positional[2..].join(" ")
        ))),
    }
}

fn write_output(a: &Args, columns: &[OutputColumn<'_>]) -> Result<(), CliError> {
    let result = match a.one("output") {
        Some(path) => io::write_csv_file(Path::new(path), columns),
        None => {
            let stdout = std::io::stdout();
            let lock = stdout.lock();
            io::write_csv(std::io::BufWriter::new(lock), columns)
        }
    };
    result.map_err(|e| CliError {
        code: EXIT_OUTPUT,
        message: format!("cannot write output: {e}"),
    })
}

fn fmt3(v: &Vector3<f64>) -> String {
    format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2])
}

fn kind_name(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
        JointKind::Custom(_) => "custom",
    }
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}

fn inspect(args: &[String]) -> Result<(), CliError> {
    let a = parse("inspect", args, &[], &["json"])?;
    let path = match a.positional.as_slice() {
        [p] => p,
        [] => return Err(usage("inspect: needs MODEL.urdf")),
        _ => return Err(usage("inspect: takes one MODEL.urdf")),
    };
    let model = load_model(path)?;
    let mut data = model.data();
    let q0 = model.neutral();
    forward_kinematics(&model, &mut data, &q0).map_err(|e| numeric(e.to_string()))?;
    let body_name = |b: Option<usize>| match b {
        Some(i) => model.body_names()[i].clone(),
        None => model.base_name().to_string(),
    };
    let frames: Vec<(String, String, Vector3<f64>, Vector3<f64>)> = model
        .frames()
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let in_body = f.placement.inv_apply_point(&Vector3::zeros());
            let world = data.frame_position(gait_dyn::model::FrameId(k));
            (f.name.clone(), body_name(f.body), in_body, world)
        })
        .collect();
    if a.flag("json") {
        let joints: Vec<_> = model
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                serde_json::json!({
                    "index": i,
                    "name": j.name,
                    "type": kind_name(j.kind),
                    "axis": [j.axis[0], j.axis[1], j.axis[2]],
                    "lower": finite_or_null(j.lower),
                    "upper": finite_or_null(j.upper),
                    "parent_body": body_name(model.parents()[i]),
                    "body": model.body_names()[i],
                })
            })
            .collect();
        let bodies: Vec<_> = model
            .body_inertias()
            .iter()
            .enumerate()
            .map(|(i, inr)| {
                let c = inr.com();
                let ic = inr.inertia_about_com();
                serde_json::json!({
                    "name": model.body_names()[i],
                    "joint": model.joint_names()[i],
                    "parent": body_name(model.parents()[i]),
                    "mass": inr.mass,
                    "com": [c[0], c[1], c[2]],
                    "inertia_com": [
                        [ic[(0, 0)], ic[(0, 1)], ic[(0, 2)]],
                        [ic[(1, 0)], ic[(1, 1)], ic[(1, 2)]],
                        [ic[(2, 0)], ic[(2, 1)], ic[(2, 2)]]
                    ],
                })
            })
            .collect();
        let frames: Vec<_> = frames
            .iter()
            .map(|(n, b, p, w)| {
                serde_json::json!({
                    "name": n,
                    "body": b,
                    "position_in_body": [p[0], p[1], p[2]],
                    "world_position_at_zero": [w[0], w[1], w[2]],
                })
            })
            .collect();
        let doc = serde_json::json!({
            "name": model.name(),
            "base": model.base_name(),
            "nq": model.nq(),
            "nv": model.nv(),
            "total_mass": model.total_mass(),
            "gravity": [model.gravity()[0], model.gravity()[1], model.gravity()[2]],
            "joints": joints,
            "bodies": bodies,
            "frames": frames,
        });
        let text = serde_json::to_string_pretty(&doc).map_err(|e| CliError {
            code: EXIT_OUTPUT,
            message: e.to_string(),
        })?;
        println!("{text}");
        return Ok(());
    }
    let mut s = String::new();
    use std::fmt::Write as _;
    let _ = writeln!(s, "model:      {}", model.name());
    let _ = writeln!(s, "file:       {path}");
    let _ = writeln!(s, "base:       {}", model.base_name());
    let _ = writeln!(
        s,
        "dof:        {} (nq = {}, nv = {})",
        model.nv(),
        model.nq(),
        model.nv()
    );
    let _ = writeln!(
        s,
        "total mass: {:.6} kg (moving bodies)",
        model.total_mass()
    );
    let _ = writeln!(s, "gravity:    {} m/s^2", fmt3(&model.gravity()));
    let _ = writeln!(s, "\njoints (coordinate order):");
    let _ = writeln!(
        s,
        "  {:>3}  {:<20} {:<9} {:<30} {:>12} {:>12}  parent body",
        "#", "name", "type", "axis", "lower", "upper"
    );
    for (i, j) in model.joints().iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>3}  {:<20} {:<9} {:<30} {:>12.6} {:>12.6}  {}",
            i,
            j.name,
            kind_name(j.kind),
            fmt3(&j.axis),
            j.lower,
            j.upper,
            body_name(model.parents()[i])
        );
    }
    let _ = writeln!(
        s,
        "\nbodies (fixed children merged; body frame coordinates):"
    );
    let _ = writeln!(
        s,
        "  {:<20} {:>10}  {:<30} inertia about the COM (kg·m^2)",
        "name", "mass (kg)", "COM (m)"
    );
    for (i, inr) in model.body_inertias().iter().enumerate() {
        let ic = inr.inertia_about_com();
        let _ = writeln!(
            s,
            "  {:<20} {:>10.4}  {:<30} Ixx {:.6} Iyy {:.6} Izz {:.6} Ixy {:.6} Ixz {:.6} Iyz {:.6}",
            model.body_names()[i],
            inr.mass,
            fmt3(&inr.com()),
            ic[(0, 0)],
            ic[(1, 1)],
            ic[(2, 2)],
            ic[(0, 1)],
            ic[(0, 2)],
            ic[(1, 2)]
        );
    }
    let _ = writeln!(s, "\nframes:");
    let _ = writeln!(
        s,
        "  {:<24} {:<20} {:<30} world position at q = 0 (m)",
        "name", "body", "position in body (m)"
    );
    for (n, b, p, w) in &frames {
        let _ = writeln!(s, "  {:<24} {:<20} {:<30} {}", n, b, fmt3(p), fmt3(w));
    }
    print!("{s}");
    Ok(())
}

/// Reads a motion or torque table, applies `--map`, names the file on failure.
fn read_table(a: &Args, path: &str) -> Result<MotionTable, CliError> {
    let opts = ReadOptions {
        time_column: a.one("time-column").map(str::to_string),
    };
    let table = io::read_motion(Path::new(path), &opts).map_err(io_error)?;
    match a.one("map") {
        Some(map) => {
            let map = io::read_map(Path::new(map)).map_err(io_error)?;
            table.apply_map(&map).map_err(io_error)
        }
        None => Ok(table),
    }
}

/// For each model joint, the table column holding it; warns about the others.
fn match_columns(
    model: &Model,
    table: &MotionTable,
    path: &str,
    what: &str,
    ignore: &[String],
) -> Result<Vec<usize>, CliError> {
    let mut idx = Vec::with_capacity(model.nv());
    let mut missing = Vec::new();
    for j in model.joint_names() {
        match table.names.iter().position(|n| n == j) {
            Some(k) => idx.push(k),
            None => missing.push(j.as_str()),
        }
    }
    if !missing.is_empty() {
        return Err(input(format!(
            "{path}: no {what} column for joint{} {} (columns: {}); use --map to rename columns",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            table.names.join(", ")
        )));
    }
    let unused: Vec<&str> = table
        .names
        .iter()
        .enumerate()
        .filter(|(k, n)| !idx.contains(k) && !ignore.contains(n))
        .map(|(_, n)| n.as_str())
        .collect();
    if !unused.is_empty() {
        eprintln!(
            "gait-dyn: note: {path}: ignoring column{} {}",
            if unused.len() == 1 { "" } else { "s" },
            unused.join(", ")
        );
    }
    Ok(idx)
}

fn torque_unit(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute | JointKind::Custom(CoordinateMotion::Rotational) => "N·m",
        JointKind::Prismatic | JointKind::Custom(_) => "N",
    }
}

fn position_unit(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute | JointKind::Custom(CoordinateMotion::Rotational) => "rad",
        JointKind::Prismatic | JointKind::Custom(CoordinateMotion::Translational) => "m",
        JointKind::Custom(CoordinateMotion::Coupled) => "",
    }
}

/// A fitted coordinate: value, first and second derivative at `t`.
enum Fit {
    Spline(CubicSpline),
    Fourier(FourierSeries),
}

impl Fit {
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Fit::Spline(s) => s.eval(t),
            Fit::Fourier(f) => f.eval(t),
        }
    }
}

fn inverse(args: &[String]) -> Result<(), CliError> {
    let a = parse(
        "id",
        args,
        &[
            "map",
            "time-column",
            "diff",
            "cutoff",
            "harmonics",
            "period",
            "force",
            "gravity",
            "output",
        ],
        &[],
    )?;
    let (model_path, motion_path) = model_and_file("id", &a, "MOTION")?;
    // Options first: a usage error should not wait for file reading.
    let method = a.one("diff").unwrap_or("spline");
    if method != "spline" && method != "fourier" {
        return Err(usage(format!(
            "--diff `{method}`: expected `spline` or `fourier`"
        )));
    }
    let cutoff = match a.one("cutoff") {
        Some(c) => {
            let c = parse_finite("--cutoff", c)?;
            if c < 0.0 {
                return Err(usage("--cutoff must be ≥ 0"));
            }
            c
        }
        None => 6.0,
    };
    let harmonics = match a.one("harmonics") {
        Some(h) => h
            .parse::<usize>()
            .ok()
            .filter(|&h| h > 0)
            .ok_or_else(|| usage(format!("--harmonics `{h}` is not a positive integer")))?,
        None => 5,
    };
    let period = match a.one("period") {
        Some(p) => {
            let p = parse_finite("--period", p)?;
            if p <= 0.0 {
                return Err(usage("--period must be > 0"));
            }
            Some(p)
        }
        None => None,
    };
    let model = apply_gravity(load_model(model_path)?, &a)?;
    let mut forces = Vec::new();
    for f in a.all("force") {
        let (frame, vec) = f
            .rsplit_once(':')
            .ok_or_else(|| usage(format!("--force `{f}`: expected FRAME:FX,FY,FZ")))?;
        let id = model
            .frame_id(frame)
            .map_err(|_| usage(format!("--force: the model has no frame `{frame}`")))?;
        let force = parse_vec3("--force", vec)?;
        forces.push(ExternalForce::new(id, Vector3::zeros(), force));
    }
    let table = read_table(&a, motion_path)?;
    let cols = match_columns(&model, &table, motion_path, "motion", &[])?;
    let t = &table.time;
    let n = t.len();
    let span = t[n - 1] - t[0];
    let fits: Vec<Fit> = cols
        .iter()
        .map(|&k| {
            let y = &table.columns[k];
            let name = &table.names[k];
            let r = if method == "spline" {
                if n < 2 {
                    return Err(input(format!(
                        "{motion_path}: a spline needs at least 3 samples, got {n}"
                    )));
                }
                let dt = span / (n - 1) as f64;
                let lambda = if cutoff == 0.0 {
                    0.0
                } else {
                    CubicSpline::lambda_for_cutoff(dt, cutoff)
                };
                CubicSpline::smoothing(t, y, lambda, None).map(Fit::Spline)
            } else {
                let p = period.unwrap_or(if n > 1 {
                    span + span / (n - 1) as f64
                } else {
                    1.0
                });
                FourierSeries::fit(t, y, p, harmonics).map(Fit::Fourier)
            };
            r.map_err(|e| input(format!("{motion_path}: column `{name}`: {e}")))
        })
        .collect::<Result<_, _>>()?;
    let nv = model.nv();
    let mut data = model.data();
    let (mut q, mut v, mut acc) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let mut tau: Vec<Vec<f64>> = vec![Vec::with_capacity(n); nv];
    for &ti in t {
        for (j, fit) in fits.iter().enumerate() {
            let (x, dx, ddx) = fit.eval(ti);
            q[j] = x;
            v[j] = dx;
            acc[j] = ddx;
        }
        let out = rnea_ext(&model, &mut data, &q, &v, &acc, &forces)
            .map_err(|e| numeric(format!("inverse dynamics at t = {ti}: {e}")))?;
        for (j, col) in tau.iter_mut().enumerate() {
            let x = out[j];
            if !x.is_finite() {
                return Err(numeric(format!(
                    "inverse dynamics at t = {ti}: torque of joint `{}` is not finite",
                    model.joint_names()[j]
                )));
            }
            col.push(x);
        }
    }
    let mut columns = vec![OutputColumn {
        name: "time",
        unit: "s",
        values: t,
    }];
    for (j, joint) in model.joints().iter().enumerate() {
        columns.push(OutputColumn {
            name: &joint.name,
            unit: torque_unit(joint.kind),
            values: &tau[j],
        });
    }
    write_output(&a, &columns)
}

/// Parses `--q0`/`--v0`: `name=value,…` (others 0) or all `n` values in coordinate order.
fn parse_state(what: &str, text: Option<&str>, model: &Model) -> Result<Vec<f64>, CliError> {
    let n = model.nv();
    let mut out = vec![0.0; n];
    let Some(text) = text else {
        return Ok(out);
    };
    let parts: Vec<&str> = text
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .collect();
    if parts.iter().any(|p| p.contains('=')) {
        for p in parts {
            let (name, value) = p
                .split_once('=')
                .ok_or_else(|| usage(format!("{what}: `{p}` is not JOINT=VALUE")))?;
            let i = model.joint_index(name.trim()).map_err(|_| {
                usage(format!(
                    "{what}: `{name}` is not a free joint of the model (joints: {})",
                    model.joint_names().join(", ")
                ))
            })?;
            out[i] = parse_finite(what, value)?;
        }
    } else {
        if parts.len() != n {
            return Err(usage(format!(
                "{what}: {} values given, the model has {n} free joints ({})",
                parts.len(),
                model.joint_names().join(", ")
            )));
        }
        for (o, p) in out.iter_mut().zip(parts) {
            *o = parse_finite(what, p)?;
        }
    }
    Ok(out)
}

/// Linear interpolation of sampled columns (times strictly increasing, `t` inside).
fn interpolate(time: &[f64], columns: &[&[f64]], t: f64, out: &mut [f64]) {
    let i = time
        .partition_point(|&x| x <= t)
        .saturating_sub(1)
        .min(time.len().saturating_sub(2));
    if time.len() < 2 {
        for (o, c) in out.iter_mut().zip(columns) {
            *o = c[0];
        }
        return;
    }
    let w = ((t - time[i]) / (time[i + 1] - time[i])).clamp(0.0, 1.0);
    for (o, c) in out.iter_mut().zip(columns) {
        *o = c[i] + w * (c[i + 1] - c[i]);
    }
}

fn forward(args: &[String]) -> Result<(), CliError> {
    let a = parse(
        "fd",
        args,
        &[
            "t-end",
            "q0",
            "v0",
            "lock",
            "dt",
            "rtol",
            "atol",
            "map",
            "time-column",
            "gravity",
            "output",
        ],
        &["velocities"],
    )?;
    let (model_path, torque_path) = model_and_file("fd", &a, "TORQUES.csv")?;
    let t_end = parse_finite(
        "--t-end",
        a.one("t-end")
            .ok_or_else(|| usage("fd: --t-end T is required"))?,
    )?;
    let tol = |name: &str, default: f64| -> Result<f64, CliError> {
        match a.one(name) {
            Some(x) => {
                let x = parse_finite(&format!("--{name}"), x)?;
                if x <= 0.0 {
                    return Err(usage(format!("--{name} must be > 0")));
                }
                Ok(x)
            }
            None => Ok(default),
        }
    };
    let rtol = tol("rtol", 1e-8)?;
    let atol = tol("atol", 1e-10)?;
    let dt = match a.one("dt") {
        Some(_) => Some(tol("dt", 0.0)?),
        None => None,
    };
    let full = apply_gravity(load_model(model_path)?, &a)?;
    let mut locks: Vec<(String, f64)> = Vec::new();
    for l in a.all("lock") {
        let (name, value) = l
            .split_once('=')
            .ok_or_else(|| usage(format!("--lock `{l}`: expected JOINT=VALUE")))?;
        locks.push((name.trim().to_string(), parse_finite("--lock", value)?));
    }
    let model = if locks.is_empty() {
        full
    } else {
        let pairs: Vec<(&str, f64)> = locks.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        full.lock_joints(&pairs).map_err(|e| match e {
            ModelError::UnknownName { .. } | ModelError::NotMoving { .. } => {
                usage(format!("--lock: {e}"))
            }
            _ => numeric(format!("--lock: {e}")),
        })?
    };
    let q0 = parse_state("--q0", a.one("q0"), &model)?;
    let v0 = parse_state("--v0", a.one("v0"), &model)?;
    let table = read_table(&a, torque_path)?;
    let locked: Vec<String> = locks.iter().map(|(n, _)| n.clone()).collect();
    let cols = match_columns(&model, &table, torque_path, "torque", &locked)?;
    let time = &table.time;
    let t0 = time[0];
    let t_last = time[time.len() - 1];
    if t_end <= t0 || t_end > t_last {
        return Err(usage(format!(
            "--t-end {t_end} must lie in ({t0}, {t_last}], the torque file's time span"
        )));
    }
    let tau_cols: Vec<&[f64]> = cols.iter().map(|&k| &table.columns[k][..]).collect();
    let nv = model.nv();
    let mut output_times: Vec<f64> = match dt {
        Some(dt) => {
            let steps = ((t_end - t0) / dt).floor();
            if steps > 10_000_000.0 {
                return Err(usage(format!("--dt {dt}: more than 10^7 output rows")));
            }
            (0..=steps as usize).map(|k| t0 + k as f64 * dt).collect()
        }
        None => time.iter().copied().filter(|&x| x <= t_end).collect(),
    };
    if output_times.last().is_some_and(|&x| x < t_end) {
        output_times.push(t_end);
    }
    // Torques have kinks at the samples: steps no longer than the sample spacing.
    let min_spacing = time
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let opts = Options {
        rtol,
        atol,
        max_step: min_spacing,
        max_steps: 10_000_000,
        output_times,
        ..Options::default()
    };
    let mut data = model.data();
    let mut tau = vec![0.0; nv];
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), ModelError> {
        interpolate(time, &tau_cols, t, &mut tau);
        let (q, v) = y.split_at(nv);
        let acc = aba(&model, &mut data, q, v, &tau)?;
        dy[..nv].copy_from_slice(v);
        dy[nv..].copy_from_slice(acc.as_slice());
        Ok(())
    };
    let y0: Vec<f64> = q0.iter().chain(&v0).copied().collect();
    let sol = integrate::solve(rhs, t0, &y0, t_end, &opts, &[]).map_err(|e| {
        let coordinate = |i: usize| {
            let names = model.joint_names();
            if i < nv {
                format!("position of `{}`", names[i])
            } else if i < 2 * nv {
                format!("velocity of `{}`", names[i - nv])
            } else {
                format!("component {i}")
            }
        };
        match &e {
            IntegrateError::Rhs { t, source, .. } => {
                numeric(format!("forward dynamics failed at t = {t}: {source}"))
            }
            IntegrateError::InvalidInput(m) => usage(m.clone()),
            other => match other.index() {
                Some(i) => numeric(format!("{other} ({})", coordinate(i))),
                None => numeric(other.to_string()),
            },
        }
    })?;
    let rows = sol.output_times().len();
    let mut q_cols: Vec<Vec<f64>> = vec![Vec::with_capacity(rows); 2 * nv];
    for i in 0..rows {
        for (k, col) in q_cols.iter_mut().enumerate() {
            col.push(sol.output_state(i)[k]);
        }
    }
    let vel_names: Vec<String> = model
        .joint_names()
        .iter()
        .map(|n| format!("{n}_v"))
        .collect();
    let vel_units: Vec<String> = model
        .joints()
        .iter()
        .map(|j| format!("{}/s", position_unit(j.kind)))
        .collect();
    let mut columns = vec![OutputColumn {
        name: "time",
        unit: "s",
        values: sol.output_times(),
    }];
    for (j, joint) in model.joints().iter().enumerate() {
        columns.push(OutputColumn {
            name: &joint.name,
            unit: position_unit(joint.kind),
            values: &q_cols[j],
        });
    }
    if a.flag("velocities") {
        for j in 0..nv {
            columns.push(OutputColumn {
                name: &vel_names[j],
                unit: &vel_units[j],
                values: &q_cols[nv + j],
            });
        }
    }
    write_output(&a, &columns)
}
