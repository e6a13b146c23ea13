//! `gait-dyn`: inspect a URDF model, run inverse dynamics on a recorded motion, or integrate
//! forward dynamics from joint torques. See docs/cli.md for the full description.
//!
//! Exit codes (stable, for scripts): 0 success; 2 usage (bad or missing arguments, names the
//! model does not know); 3 bad input file (unreadable, malformed URDF, motion, map or torque
//! file); 4 numerical failure (singular articulated inertia, integrator divergence, non-finite
//! result); 5 the output could not be written.

mod cli;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match cli::run(&args) {
        Ok(()) => {}
        Err(e) => {
            eprintln!("gait-dyn: error: {}", e.message);
            std::process::exit(e.code);
        }
    }
}
