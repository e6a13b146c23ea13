//! `gait-dyn`: inspect a URDF model, run inverse dynamics on a recorded motion, or integrate
//! forward dynamics from joint torques. See docs/cli.md for the full description.
//!
//! Exit codes (stable, for scripts): 0 success; 2 usage (bad or missing arguments, names the
//! model does not know); 3 bad input file (unreadable, malformed URDF, motion, map or torque
//! file); 4 numerical failure (singular articulated inertia, integrator divergence, non-finite
//! result); 5 the output could not be written.

mod args;
mod fd;
mod files;
mod id;
mod id_osim;
mod inspect;

use args::{emit, usage, wants_help, CliError};
use fd::FD_HELP;
use id::ID_HELP;
use inspect::INSPECT_HELP;

const MAIN_HELP: &str = "\
gait-dyn: rigid-body dynamics of URDF models for gait biomechanics

USAGE:
    gait-dyn inspect MODEL.urdf|MODEL.osim [--json]
    gait-dyn id MODEL.urdf MOTION [OPTIONS]
    gait-dyn id --setup SETUP.xml | MODEL.osim MOTION.mot [OPTIONS]
    gait-dyn fd MODEL.urdf TORQUES.csv --t-end T [OPTIONS]
    gait-dyn help COMMAND | COMMAND --help

COMMANDS:
    inspect   bodies, joints, masses, degrees of freedom, frames, total mass; for .osim
              also what is skipped, the constraints, where OpenSim is expected to differ
    id        inverse dynamics: joint torques along a recorded motion
    fd        forward dynamics: integrate the motion produced by joint torques

EXIT CODES:
    0 success, 2 usage error, 3 bad input file, 4 numerical failure, 5 cannot write output
";

/// Runs the tool on its arguments (without the program name).
///
/// # Errors
/// A [`CliError`] with the exit code and message: usage errors, unreadable or invalid input
/// files, failures of writing the output.
pub fn run(args: &[String]) -> Result<(), CliError> {
    let Some(command) = args.first() else {
        return Err(usage("no command given: inspect, id or fd"));
    };
    let rest = &args[1..];
    match command.as_str() {
        "-h" | "--help" => emit(MAIN_HELP),
        "-V" | "--version" => emit(&format!("gait-dyn {}\n", env!("CARGO_PKG_VERSION"))),
        "help" => {
            let text = match rest.first().map(String::as_str) {
                None => MAIN_HELP,
                Some("inspect") => INSPECT_HELP,
                Some("id") => ID_HELP,
                Some("fd") => FD_HELP,
                Some(other) => return Err(usage(format!("no command `{other}`"))),
            };
            emit(text)
        }
        "inspect" if wants_help(rest) => emit(INSPECT_HELP),
        "id" if wants_help(rest) => emit(ID_HELP),
        "fd" if wants_help(rest) => emit(FD_HELP),
        "inspect" => inspect::inspect(rest),
        "id" => id::inverse(rest),
        "fd" => fd::forward(rest),
        other => Err(usage(format!("unknown command `{other}`"))),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => {}
        Err(e) => {
            // Not eprintln!: it panics when stderr cannot be written.
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "gait-dyn: error: {}", e.message);
            std::process::exit(e.code);
        }
    }
}
