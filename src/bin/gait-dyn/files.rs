//! Reading the model and motion files and writing the output, naming the file at fault.

use crate::args::*;
use gait_dyn::io::{self, IoError, MotionTable, OutputColumn, ReadOptions};
use gait_dyn::model::{CoordinateMotion, JointKind, Model};
use std::path::Path;

/// Loads a URDF; the error names the file, line and column (`file:line:column:`, as
/// compilers write it).
pub(crate) fn load_model(path: &str) -> Result<Model, CliError> {
    Model::from_urdf(path).map_err(|e| input(e.to_string()))
}

pub(crate) fn io_error(e: IoError) -> CliError {
    match e {
        IoError::InvalidTable(_) => CliError {
            code: EXIT_OUTPUT,
            message: e.to_string(),
        },
        _ => input(e.to_string()),
    }
}

pub(crate) fn apply_gravity(model: Model, a: &Args) -> Result<Model, CliError> {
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

pub(crate) fn model_and_file<'a>(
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

pub(crate) fn write_output(a: &Args, columns: &[OutputColumn<'_>]) -> Result<(), CliError> {
    // Output that `gait-dyn fd` (or any reader) cannot read back is refused, not written: a
    // joint named `time` would repeat the time column's name, a joint `x_v` the velocity
    // column of joint `x`.
    for (j, c) in columns.iter().enumerate() {
        if let Some(k) = columns[..j].iter().position(|d| d.name == c.name) {
            let what = if k == 0 {
                "the time column".to_string()
            } else {
                format!("output column {}", k + 1)
            };
            return Err(input(format!(
                "output column {} would be named `{}` like {what}: the file could not be read \
                 back (duplicate column names); rename the joint `{}` in the model",
                j + 1,
                c.name,
                c.name
            )));
        }
    }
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

pub(crate) fn kind_name(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
        JointKind::Custom(_) => "custom",
    }
}

pub(crate) fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// Reads a motion or torque table, applies `--map`, names the file on failure.
pub(crate) fn read_table(a: &Args, path: &str) -> Result<MotionTable, CliError> {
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
pub(crate) fn match_columns(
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
        use std::io::Write as _;
        // A note that cannot be written is no reason to fail (eprintln! would panic).
        let _ = writeln!(
            std::io::stderr(),
            "gait-dyn: note: {path}: ignoring column{} {}",
            if unused.len() == 1 { "" } else { "s" },
            unused.join(", ")
        );
    }
    Ok(idx)
}

pub(crate) fn torque_unit(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute | JointKind::Custom(CoordinateMotion::Rotational) => "N·m",
        JointKind::Prismatic | JointKind::Custom(_) => "N",
    }
}

pub(crate) fn position_unit(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute | JointKind::Custom(CoordinateMotion::Rotational) => "rad",
        JointKind::Prismatic | JointKind::Custom(CoordinateMotion::Translational) => "m",
        JointKind::Custom(CoordinateMotion::Coupled) => "",
    }
}
