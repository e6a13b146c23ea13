//! `gait-dyn id` on OpenSim models: OpenSim's Inverse Dynamics tool from a setup XML or from
//! arguments (`gait_dyn::tools::inverse_dynamics`).

use crate::args::*;
use gait_dyn::model::Model;
use gait_dyn::signal::SignalError;
use gait_dyn::tools::inverse_dynamics::{
    inverse_dynamics, output_format, IdModel, IdSetup, IdSpeeds, IdToolError,
};
use std::path::{Path, PathBuf};

/// Whether the arguments ask for the OpenSim tool: `--setup`, or a first file ending in `.osim`.
pub(crate) fn wants_osim(args: &[String]) -> bool {
    args.iter()
        .take_while(|a| *a != "--")
        .any(|a| a == "--setup" || a.starts_with("--setup="))
        || args
            .iter()
            .find(|a| !a.starts_with('-'))
            .is_some_and(|a| a.to_ascii_lowercase().ends_with(".osim"))
}

/// One line for a model with custom joints whose dynamics OpenSim 4.6 computes differently
/// from the physics (`Model::joints_opensim_gets_wrong`).
pub(crate) fn opensim_velocity_note(model: &Model) -> Option<String> {
    let joints = model.joints_opensim_gets_wrong();
    (!joints.is_empty()).then(|| {
        format!(
            "OpenSim 4.6's inverse dynamics is expected to differ from gait_dyn's wherever {} \
             move: Simbody's FunctionBased mobilizer computes the dynamics of custom joints \
             whose rotations are driven this way wrongly (gait_dyn keeps the power balance \
             OpenSim breaks there); see docs/opensim.md",
            joints.join(", ")
        )
    })
}

/// One line for a model with BallJoints or FreeJoints: which speeds the run used, and how to
/// get the other convention.
pub(crate) fn opensim_speeds_note(model: &Model, speeds: IdSpeeds) -> Option<String> {
    let joints = model.angular_velocity_joints();
    (!joints.is_empty()).then(|| match speeds {
        IdSpeeds::OfTheMotion => format!(
            "{} have angular-velocity speeds: their generalized forces here are those of the \
             file's motion (u = W(q)q̇); OpenSim 4.6's tool takes their angles' rates as the \
             angular velocity and differs wherever they turn about more than one axis \
             (`--speeds opensim` reproduces it; see docs/opensim.md)",
            joints.join(", ")
        ),
        IdSpeeds::AsOpenSim => format!(
            "{} have angular-velocity speeds: as OpenSim 4.6's tool (`--speeds opensim`), their \
             angles' rates are taken as the angular velocity, which is not the file's motion \
             wherever they turn about more than one axis (see docs/opensim.md)",
            joints.join(", ")
        ),
    })
}

fn tool_error(e: IdToolError) -> CliError {
    match e {
        IdToolError::Signal {
            source: SignalError::NumericalFailure { .. },
            ..
        } => numeric(e.to_string()),
        _ => input(e.to_string()),
    }
}

/// `--time-range A B` takes two values; the parser takes one, so the pair is joined first.
fn join_time_range(args: &[String]) -> Result<Vec<String>, CliError> {
    let mut out = Vec::with_capacity(args.len());
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--time-range" {
            let (Some(a), Some(b)) = (args.get(i + 1), args.get(i + 2)) else {
                return Err(usage("id: --time-range needs two times, START END"));
            };
            out.push(format!("--time-range={a},{b}"));
            i += 3;
        } else {
            out.push(args[i].clone());
            i += 1;
        }
    }
    Ok(out)
}

pub(crate) fn inverse_osim(args: &[String]) -> Result<(), CliError> {
    let args = join_time_range(args)?;
    let a = parse(
        "id",
        &args,
        &[
            "setup",
            "external-loads",
            "lowpass",
            "time-range",
            "exclude",
            "output",
            "speeds",
        ],
        &[],
    )?;
    // Options first: a usage error should not wait for file reading.
    let lowpass = a
        .one("lowpass")
        .map(|v| parse_finite("--lowpass", v))
        .transpose()?;
    let time_range = match a.one("time-range") {
        Some(v) => {
            let (s, e) = v.split_once(',').unwrap_or((v, ""));
            let (s, e) = (
                parse_finite("--time-range", s)?,
                parse_finite("--time-range", e)?,
            );
            if s > e {
                return Err(usage(format!("--time-range: {s} is after {e}")));
            }
            Some((s, e))
        }
        None => None,
    };
    if let Some(o) = a.one("output") {
        output_format(Path::new(o)).map_err(|e| usage(e.to_string()))?;
    }
    let speeds = match a.one("speeds") {
        None | Some("motion") => IdSpeeds::OfTheMotion,
        Some("opensim") => IdSpeeds::AsOpenSim,
        Some(other) => {
            return Err(usage(format!(
                "--speeds: `{other}` is neither `motion` (the file's motion, the default) nor \
                 `opensim` (OpenSim 4.6's convention)"
            )))
        }
    };
    let mut setup = match (a.one("setup"), a.positional.as_slice()) {
        (Some(s), []) => IdSetup::from_file(s).map_err(tool_error)?,
        (Some(_), extra) => {
            return Err(usage(format!(
                "id: --setup takes no MODEL or MOTION (got {})",
                extra.join(" ")
            )))
        }
        (None, [m, f]) => IdSetup::new(m, f),
        (None, []) | (None, [_]) => {
            return Err(usage(
                "id: needs --setup SETUP.xml, or MODEL.osim and MOTION.mot",
            ))
        }
        (None, more) => {
            return Err(usage(format!(
                "id: too many arguments ({})",
                more[2..].join(" ")
            )))
        }
    };
    if let Some(l) = a.one("external-loads") {
        setup.external_loads_file = Some(PathBuf::from(l));
    }
    if let Some(c) = lowpass {
        // As the setup's value: negative means no filter.
        setup.lowpass_cutoff = (c >= 0.0).then_some(c);
    }
    if let Some(r) = time_range {
        setup.time_range = r;
    }
    setup.speeds = speeds;
    if !a.all("exclude").is_empty() {
        setup.forces_to_exclude = a
            .all("exclude")
            .iter()
            .flat_map(|s| s.split(',').map(str::trim).map(str::to_string))
            .filter(|s| !s.is_empty())
            .collect();
    }
    let output = a.one("output").map(PathBuf::from).or(setup.output.clone());
    if let Some(o) = &output {
        // A setup's output_gen_force_file can have any extension.
        output_format(o).map_err(|e| input(e.to_string()))?;
    }
    let model = IdModel::from_osim(&setup.model_file).map_err(tool_error)?;
    if let Some(note) = opensim_velocity_note(&model.model) {
        eprintln!("gait-dyn: note: {note}");
    }
    if let Some(note) = opensim_speeds_note(&model.model, setup.speeds) {
        eprintln!("gait-dyn: note: {note}");
    }
    let result = inverse_dynamics(&model, &setup).map_err(tool_error)?;
    if let Some((k, v)) = result
        .forces
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(numeric(format!(
            "inverse dynamics at t = {}: {} is {v}",
            result.times[k / result.ncols()],
            result.labels[k % result.ncols()]
        )));
    }
    for c in &result.missing_coordinates {
        eprintln!(
            "gait-dyn: note: {} has no column `{c}`: its default value is used, speed 0",
            setup.coordinates_file.display()
        );
    }
    let write_err = |e: String| CliError {
        code: EXIT_OUTPUT,
        message: format!("cannot write output: {e}"),
    };
    match output {
        Some(o) => {
            if let Some(dir) = o.parent().filter(|d| !d.as_os_str().is_empty()) {
                // OpenSim's tool creates results_directory too.
                std::fs::create_dir_all(dir)
                    .map_err(|e| write_err(format!("{}: {e}", dir.display())))?;
            }
            result.write(&o).map_err(|e| write_err(e.to_string()))?;
            eprintln!(
                "gait-dyn: wrote {} ({} frames, {} coordinates)",
                o.display(),
                result.times.len(),
                result.ncols()
            );
        }
        None => {
            let stdout = std::io::stdout();
            result
                .write_sto(std::io::BufWriter::new(stdout.lock()))
                .map_err(|e| write_err(e.to_string()))?;
        }
    }
    Ok(())
}
