//! OpenSim's Inverse Dynamics tool (`InverseDynamicsTool::run`, opensim-core 4.6), from its setup
//! XML ([`IdSetup::from_file`]) or from arguments ([`IdSetup::new`]): generalized forces per
//! frame, in OpenSim's multibody-tree order, written as OpenSim storage (`.sto`) or CSV.
//!
//! The steps and what each costs when done differently are in `docs/opensim.md`: the
//! coordinates file is read as OpenSim's `Storage` reads it, padded, resampled, low-pass
//! filtered, converted to radians and fitted with quintic splines
//! ([`crate::signal::id_coordinates`]); the frames are rows of the processed grid in
//! `time_range`; the ExternalLoads are evaluated at each frame time
//! ([`crate::io::ExternalLoads`]); the generalized forces are the engine's RNEA with gravity and
//! those loads ([`crate::algorithms::rnea_into`]), constraints ignored as OpenSim's solver
//! ignores them. Per frame nothing is allocated: one [`Data`](crate::model::Data) and fixed buffers
//! serve all the frames of a thread. The loads are read and fitted on a second thread while the
//! coordinates are processed and the frames' kinematics computed; the frames' RNEA runs in two
//! halves on two threads (results equal to one thread's, bit for bit).
//!
//! **Setup elements** (`<InverseDynamicsTool>`): `model_file`, `coordinates_file`,
//! `external_loads_file`, `time_range`, `lowpass_cutoff_frequency_for_coordinates` (negative:
//! none), `results_directory` + `output_gen_force_file` (a name without extension gets `.sto`,
//! as OpenSim's `Storage::printResult`), `forces_to_exclude` are honoured, every path relative
//! to the setup file's directory. `coordinates_in_degrees` is accepted when it agrees with the
//! coordinates file's `inDegrees` header (OpenSim 4.6 reads only the header); `input_directory`
//! when empty; `joints_to_report_body_forces` when empty (`output_body_forces_file` is then
//! unused). Anything else is refused with the element named.
//!
//! **Forces.** The engine models no OpenSim force element, so every force of the model's
//! `ForceSet` must be excluded: by `All`, `Muscles` (every muscle type), `Actuators` (muscles
//! and the actuator types), or by name; a force left in is refused by name. As in OpenSim 4.6
//! (measured), `All` does not remove the external loads.

// Errors carry file, line, column and component, as `io::osim`'s.
#![allow(clippy::result_large_err)]

use crate::algorithms::{forward_kinematics, rnea_into, ExternalForce};
use crate::io::external_loads::{ExternalLoads, ExternalLoadsError, ExternalLoadsSpec};
use crate::io::osim::{read_tree, Component, Ctx, MotionType, OsimModel};
use crate::io::{read_storage, write_csv, IoError, MotionTable, OutputColumn};
use crate::io::{LoadError, Position};
use crate::model::{FrameId, Model};
use crate::signal::{id_coordinates, IdCoordinates, IdSignalOptions, SignalError, SplineFit};
use nalgebra::{Matrix3, Vector3};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors of the inverse dynamics tool.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IdToolError {
    /// The setup XML, the model file, or something in either that is refused (file, line,
    /// column, component, reason).
    #[error(transparent)]
    Setup(#[from] LoadError),
    /// The model could not be built.
    #[error(transparent)]
    Model(#[from] crate::error::Error),
    /// The coordinates file, or writing the result.
    #[error(transparent)]
    Io(#[from] IoError),
    /// The external loads.
    #[error(transparent)]
    Loads(#[from] ExternalLoadsError),
    /// The signal pipeline on the coordinates file.
    #[error("{file}: {source}")]
    Signal {
        /// The coordinates file.
        file: String,
        /// Why.
        #[source]
        source: SignalError,
    },
    /// Nothing to compute or nowhere to write (no coordinate column, bad output extension).
    #[error("{0}")]
    Invalid(String),
}

/// What to run: the setup's elements, paths resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct IdSetup {
    /// The tool's `name`.
    pub name: String,
    /// `model_file`.
    pub model_file: PathBuf,
    /// `coordinates_file` (`.mot`/`.sto`).
    pub coordinates_file: PathBuf,
    /// `external_loads_file`, if any.
    pub external_loads_file: Option<PathBuf>,
    /// `time_range` (default: all of the processed grid).
    pub time_range: (f64, f64),
    /// `lowpass_cutoff_frequency_for_coordinates` in Hz; `None` for a negative value.
    pub lowpass_cutoff: Option<f64>,
    /// `forces_to_exclude`, as written.
    pub forces_to_exclude: Vec<String>,
    /// `coordinates_in_degrees`, if written (must agree with the file's `inDegrees`).
    pub coordinates_in_degrees: Option<bool>,
    /// `results_directory` joined with `output_gen_force_file`.
    pub output: Option<PathBuf>,
    /// How the splines are fitted (not a setup element): [`SplineFit::Direct`] by default,
    /// [`SplineFit::OpenSimSearch`] for OpenSim's own search (bit-identical splines, ~100×
    /// the spline work).
    pub splines: SplineFit,
    /// The generalized speeds and accelerations from the coordinates' splines (not a setup
    /// element): [`IdSpeeds::OfTheMotion`] (the physics) by default, [`IdSpeeds::AsOpenSim`]
    /// for OpenSim 4.6's numbers. They differ only for joints whose speeds are the angular
    /// velocity (BallJoint, FreeJoint).
    pub speeds: IdSpeeds,
    /// The setup file and where `forces_to_exclude` and `coordinates_in_degrees` are, for
    /// errors (`None` for a setup made from arguments).
    pub origin: Option<SetupOrigin>,
}

/// How the inverse dynamics tool makes the generalized speeds `u` and accelerations `u̇` of a
/// frame from the coordinates' splines (`q̇`, `q̈`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IdSpeeds {
    /// As OpenSim 4.6's tool: each speed is its coordinate's spline derivative, `u = q̇`,
    /// `u̇ = q̈` (`InverseDynamicsSolver::solve` with `coordinatesToSpeedsIndexMap`), also for
    /// a BallJoint's or FreeJoint's angles, whose speeds are the angular velocity in the
    /// parent: their rates are taken as that angular velocity. This reproduces OpenSim's files;
    /// where those joints turn about more than one axis it is not the motion of the file
    /// (`gait-dyn id --speeds opensim`).
    AsOpenSim,
    /// The speeds of the motion in the file: `u = W(q)q̇`, `u̇ = W q̈ + Ẇ q̇`
    /// ([`Model::speeds_from_rates_into`](crate::model::Model::speeds_from_rates_into)); the
    /// generalized forces are then those that produce the coordinates' motion (moments about
    /// the parent frame's axes for the BallJoint and FreeJoint angles). The default: the
    /// physics of the file's motion, as everywhere else in gait_dyn (`gait-dyn id --speeds
    /// motion`).
    #[default]
    OfTheMotion,
}

/// Where a setup came from, for error messages.
#[derive(Debug, Clone, PartialEq)]
pub struct SetupOrigin {
    /// The setup file.
    pub file: String,
    /// `<forces_to_exclude>` (else the tool element).
    pub forces_to_exclude: Position,
    /// `<coordinates_in_degrees>` (else the tool element).
    pub coordinates_in_degrees: Position,
}

impl IdSetup {
    /// A setup from arguments: the whole processed grid, no filter, every model force excluded
    /// (`All`: the engine models none; external loads stay), no output file.
    pub fn new(model_file: impl Into<PathBuf>, coordinates_file: impl Into<PathBuf>) -> Self {
        IdSetup {
            name: "inverse_dynamics".into(),
            model_file: model_file.into(),
            coordinates_file: coordinates_file.into(),
            external_loads_file: None,
            time_range: (f64::NEG_INFINITY, f64::INFINITY),
            lowpass_cutoff: None,
            forces_to_exclude: vec!["All".into()],
            coordinates_in_degrees: None,
            output: None,
            splines: SplineFit::default(),
            speeds: IdSpeeds::default(),
            origin: None,
        }
    }

    /// Reads an `<InverseDynamicsTool>` setup file; relative paths are taken from its directory.
    ///
    /// # Errors
    /// [`IdToolError::Setup`] when the file cannot be read or holds a setup this tool refuses
    /// (file, line, column and element named), as [`parse_setup`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, IdToolError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        // Bounded by the bytes actually read, as the model files are (`/dev/zero` is refused).
        let xml = crate::io::read_bounded(path, &file, crate::io::osim::MAX_OSIM_BYTES)?;
        parse_setup(&xml, &file, path.parent().unwrap_or_else(|| Path::new("")))
    }
}

/// Parses an ID setup; `file` names it in errors, `dir` resolves its relative paths.
///
/// # Errors
/// [`IdToolError::Setup`] for XML that is not an `<InverseDynamicsTool>` setup, a missing
/// `model_file` or `coordinates_file`, a number that does not parse, or an element whose
/// value this tool does not honour (see docs/opensim.md), each with line and column.
pub fn parse_setup(xml: &str, file: &str, dir: &Path) -> Result<IdSetup, IdToolError> {
    let tree = read_tree(xml, file)?;
    let ctx = Ctx { tree: &tree, file };
    let tool = if ctx.node(0).name == "InverseDynamicsTool" {
        0
    } else {
        ctx.child(0, "InverseDynamicsTool")
            .filter(|_| ctx.node(0).name == "OpenSimDocument")
            .ok_or_else(|| {
                let at = ctx.node(0).at;
                LoadError::NotAModel {
                    file: file.into(),
                    line: at.line,
                    column: at.column,
                    message: format!(
                        "the root element is <{}>, an ID setup needs <OpenSimDocument> holding \
                         <InverseDynamicsTool>",
                        ctx.node(0).name
                    ),
                }
            })?
    };
    let component = ctx.describe(tool);
    let at = ctx.node(tool).at;
    let path_of = |text: &str| {
        let p = Path::new(text);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            dir.join(p)
        }
    };
    let given = |name: &str| {
        ctx.child_text(tool, name)
            .filter(|t| !t.is_empty() && *t != "Unassigned")
    };
    let mut setup = IdSetup::new(PathBuf::new(), PathBuf::new());
    setup.name = ctx.name_of(tool);
    setup.forces_to_exclude.clear();
    let mut origin = SetupOrigin {
        file: file.into(),
        forces_to_exclude: at,
        coordinates_in_degrees: at,
    };
    let mut results_dir = PathBuf::from(".");
    let mut output_name = "inverse_dynamics.sto".to_string();
    for c in ctx.children(tool) {
        let node = ctx.node(c);
        let text = node.text.trim();
        match node.name.as_str() {
            "model_file" | "coordinates_file" | "external_loads_file" => {}
            "results_directory" => {
                if !text.is_empty() {
                    results_dir = PathBuf::from(text);
                }
            }
            "output_gen_force_file" => {
                if !text.is_empty() {
                    let p = Path::new(text);
                    if p.parent().is_some_and(|d| !d.as_os_str().is_empty()) {
                        return Err(ctx
                            .unsupported(
                                c,
                                &component,
                                "a directory in output_gen_force_file (OpenSim 4.6 ignores it \
                                 and writes into results_directory); put it in \
                                 <results_directory>",
                            )
                            .into());
                    }
                    output_name = if p.extension().is_none() {
                        format!("{text}.sto")
                    } else {
                        text.to_string()
                    };
                }
            }
            "time_range" => {
                let v = ctx.numbers(c, &component, Some(2))?;
                if v[0] > v[1] {
                    return Err(ctx.bad(c, &component, "starts after it ends").into());
                }
                setup.time_range = (v[0], v[1]);
            }
            "lowpass_cutoff_frequency_for_coordinates" => {
                let v = ctx.numbers(c, &component, Some(1))?[0];
                setup.lowpass_cutoff = (v >= 0.0).then_some(v);
            }
            "forces_to_exclude" => {
                origin.forces_to_exclude = node.at;
                setup.forces_to_exclude = text.split_whitespace().map(str::to_string).collect();
            }
            "coordinates_in_degrees" => {
                origin.coordinates_in_degrees = node.at;
                setup.coordinates_in_degrees =
                    Some(ctx.child_bool(tool, "coordinates_in_degrees", &component, true)?);
            }
            "input_directory" | "joints_to_report_body_forces" => {
                if !text.is_empty() {
                    let reason = if node.name == "input_directory" {
                        "a non-empty input_directory (OpenSim 4.6 ignores it; paths are taken \
                         from the setup file's directory)"
                    } else {
                        "joint reaction body forces (only generalized forces are computed)"
                    };
                    return Err(ctx.unsupported(c, &component, reason).into());
                }
            }
            "output_body_forces_file" => {}
            other => {
                return Err(ctx
                    .unsupported(c, &component, format!("unknown element <{other}>"))
                    .into())
            }
        }
    }
    setup.model_file =
        path_of(given("model_file").ok_or_else(|| ctx.missing(tool, &component, "model_file"))?);
    setup.coordinates_file = path_of(
        given("coordinates_file")
            .ok_or_else(|| ctx.missing(tool, &component, "coordinates_file"))?,
    );
    setup.external_loads_file = given("external_loads_file").map(path_of);
    setup.output = Some(path_of(
        &results_dir.join(output_name).display().to_string(),
    ));
    setup.origin = Some(origin);
    Ok(setup)
}

/// An OpenSim model ready for the tool: the engine model and what the tool needs of the file
/// (coordinate motion types and defaults, the force set).
#[derive(Debug, Clone)]
pub struct IdModel {
    /// The engine model (coordinates in OpenSim's multibody-tree order).
    pub model: Model,
    file: String,
    /// Per model coordinate: rotational (for `inDegrees`, `_moment`), default value.
    coordinates: Vec<(MotionType, f64)>,
    forces: Vec<Component>,
}

impl IdModel {
    /// Loads an `.osim` file.
    ///
    /// # Errors
    /// [`IdToolError::Setup`] for a file that cannot be read or a model that is refused
    /// ([`crate::io::LoadError`], with file, line, column and component).
    pub fn from_osim(path: impl AsRef<Path>) -> Result<Self, IdToolError> {
        let path = path.as_ref();
        let osim = OsimModel::from_file(path)?;
        Self::from_osim_model(&osim, &path.display().to_string())
    }

    /// From an already read model file (`file` names it in errors).
    ///
    /// # Errors
    /// [`IdToolError::Setup`] for a component the engine cannot represent, or a model the engine
    /// refuses to build.
    pub fn from_osim_model(osim: &OsimModel, file: &str) -> Result<Self, IdToolError> {
        let model = Model::from_osim_model(osim, file)?;
        let coordinates = model
            .joint_names()
            .iter()
            .map(|n| {
                osim.coordinates()
                    .find(|(_, c)| &c.name == n)
                    .map(|(_, c)| (c.motion_type, c.default_value))
                    .ok_or_else(|| {
                        IdToolError::Invalid(format!("{file}: no coordinate '{n}' in the file"))
                    })
            })
            .collect::<Result<_, _>>()?;
        let forces = osim
            .skipped
            .iter()
            .filter(|c| c.owner == "ForceSet")
            .cloned()
            .collect();
        Ok(IdModel {
            model,
            file: file.into(),
            coordinates,
            forces,
        })
    }

    /// The output column names: `<coordinate>_moment` for rotational coordinates, else
    /// `<coordinate>_force` (as OpenSim's tool labels them).
    pub fn column_labels(&self) -> Vec<String> {
        self.model
            .joint_names()
            .iter()
            .zip(&self.coordinates)
            .map(|(n, (m, _))| match m {
                MotionType::Rotational => format!("{n}_moment"),
                _ => format!("{n}_force"),
            })
            .collect()
    }
}

/// The tool's result: frame times and generalized forces per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct IdResult {
    /// Frame times (rows of the processed grid), s.
    pub times: Vec<f64>,
    /// Column names, `<coordinate>_moment` / `<coordinate>_force`, in multibody-tree order.
    pub labels: Vec<String>,
    /// `forces[frame * nv + k]`: column `k` at `times[frame]` (N·m or N).
    pub forces: Vec<f64>,
    /// Model coordinates the coordinates file has no column for (default value, speed 0).
    pub missing_coordinates: Vec<String>,
}

impl IdResult {
    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.labels.len()
    }

    /// One frame's generalized forces.
    pub fn frame(&self, i: usize) -> &[f64] {
        let n = self.ncols();
        &self.forces[i * n..(i + 1) * n]
    }

    /// Column `k` over the frames.
    pub fn column(&self, k: usize) -> Vec<f64> {
        (0..self.times.len()).map(|i| self.frame(i)[k]).collect()
    }

    /// Writes OpenSim storage as the tool's `Storage::print` does: header
    /// `Inverse Dynamics Generalized Forces`, `version=1`, `nRows`, `nColumns`, `inDegrees=no`,
    /// `endheader`, tab-separated labels, then rows of `%16.8f` fields separated by tabs.
    ///
    /// # Errors
    /// [`IoError`] when writing to `out` fails.
    pub fn write_sto<W: Write>(&self, mut out: W) -> Result<(), IoError> {
        // One buffer, handed to `out` in one write.
        let mut s: Vec<u8> =
            Vec::with_capacity(64 + 17 * (self.ncols() + 1) * (self.times.len() + 1));
        let _ = write!(
            s,
            "Inverse Dynamics Generalized Forces\nversion=1\nnRows={}\nnColumns={}\n\
             inDegrees=no\nendheader\ntime",
            self.times.len(),
            self.ncols() + 1
        );
        for l in &self.labels {
            s.push(b'\t');
            s.extend_from_slice(l.as_bytes());
        }
        s.push(b'\n');
        for (i, &t) in self.times.iter().enumerate() {
            push_fixed8(&mut s, t);
            for &v in self.frame(i) {
                s.push(b'\t');
                push_fixed8(&mut s, v);
            }
            s.push(b'\n');
        }
        let io = |source| IoError::Io {
            path: "<output>".into(),
            source,
        };
        out.write_all(&s).map_err(io)?;
        out.flush().map_err(io)
    }

    /// Writes CSV: `time [s]`, then `<label> [N·m]` or `<label> [N]`, full precision.
    ///
    /// # Errors
    /// [`IoError`] when writing to `out` fails.
    pub fn write_csv<W: Write>(&self, out: W) -> Result<(), IoError> {
        let columns: Vec<Vec<f64>> = (0..self.ncols()).map(|k| self.column(k)).collect();
        let mut cols = vec![OutputColumn {
            name: "time",
            unit: "s",
            values: &self.times,
        }];
        for (l, c) in self.labels.iter().zip(&columns) {
            cols.push(OutputColumn {
                name: l,
                unit: if l.ends_with("_moment") { "N·m" } else { "N" },
                values: c,
            });
        }
        write_csv(out, &cols)
    }

    /// Writes to `path`: `.sto` as OpenSim storage, `.csv` as CSV (case-insensitive); any other
    /// extension is refused before the file is created.
    ///
    /// # Errors
    /// [`IdToolError::Invalid`] for an extension other than `.sto` or `.csv` (nothing is
    /// created); [`IdToolError::Io`] when the file cannot be created or written.
    pub fn write(&self, path: &Path) -> Result<(), IdToolError> {
        let sto = output_format(path)?;
        let file = std::fs::File::create(path).map_err(|source| IoError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let out = std::io::BufWriter::new(file);
        let r = if sto {
            self.write_sto(out)
        } else {
            self.write_csv(out)
        };
        r.map_err(|e| match e {
            IoError::Io { source, .. } => IoError::Io {
                path: path.display().to_string(),
                source,
            },
            other => other,
        })?;
        Ok(())
    }
}

/// Appends `v` as `format!("{v:16.8}")` writes it (OpenSim's `%16.8f`): eight decimals of the
/// exact binary value rounded half to even, the sign kept (also of a value that rounds to
/// zero), right-aligned in 16 characters. For |v| < 10¹⁰ the rounding is done in integers:
/// v = m·2^e exactly, so v·10⁸ = m·10⁸·2^e (m·10⁸ < 2⁸⁰) shifted right by −e with the
/// remainder compared to half; larger or non-finite values go through `core::fmt`, which gives
/// the same digits at ~10× the cost (the 1 700 fields of the gait2354 result were a tenth of
/// the tool's run).
fn push_fixed8(s: &mut Vec<u8>, v: f64) {
    // (NaN fails the comparison too.)
    if v.is_nan() || v.abs() >= 1e10 {
        let _ = write!(s, "{v:16.8}");
        return;
    }
    let bits = v.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), exponent - 1075)
    };
    let x = u128::from(m) * 100_000_000;
    let scaled: u128 = if e >= 0 {
        x << e
    } else {
        let shift = (-e) as u32;
        if shift >= 128 {
            0 // below 2⁻⁷⁴ · 10⁸: far under half of the last decimal
        } else {
            let (q, r) = (x >> shift, x & ((1_u128 << shift) - 1));
            let half = 1_u128 << (shift - 1);
            q + u128::from(r > half || (r == half && q & 1 == 1))
        }
    };
    // |v| < 10¹⁰, so v·10⁸ rounded is below 10¹⁸ + 1: a u64.
    let scaled = scaled as u64;
    let (int, mut frac) = (scaled / 100_000_000, scaled % 100_000_000);
    let mut digits = [0_u8; 32];
    let mut at = digits.len();
    for _ in 0..8 {
        at -= 1;
        digits[at] = b'0' + (frac % 10) as u8;
        frac /= 10;
    }
    at -= 1;
    digits[at] = b'.';
    let mut rest = int;
    loop {
        at -= 1;
        digits[at] = b'0' + (rest % 10) as u8;
        rest /= 10;
        if rest == 0 {
            break;
        }
    }
    if v.is_sign_negative() {
        at -= 1;
        digits[at] = b'-';
    }
    let width = digits.len() - at;
    s.resize(s.len() + 16_usize.saturating_sub(width), b' ');
    s.extend_from_slice(&digits[at..]);
}

/// `true` for `.sto`, `false` for `.csv`, else an error naming the path.
///
/// # Errors
/// [`IdToolError::Invalid`] for any other extension, or none.
pub fn output_format(path: &Path) -> Result<bool, IdToolError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("sto") => Ok(true),
        Some("csv") => Ok(false),
        _ => Err(IdToolError::Invalid(format!(
            "{}: the output must end in .sto (OpenSim storage) or .csv",
            path.display()
        ))),
    }
}

const ACTUATORS: [&str; 8] = [
    "CoordinateActuator",
    "ActivationCoordinateActuator",
    "PointActuator",
    "TorqueActuator",
    "PointToPointActuator",
    "McKibbenActuator",
    "ClutchedPathSpring",
    "PathActuator",
];

fn is_muscle(kind: &str) -> bool {
    kind.contains("Muscle")
}

/// Refuses the first force of the model that `exclude` leaves in; refuses an entry that names
/// nothing (force groups are not read).
fn check_forces(
    m: &IdModel,
    exclude: &[String],
    origin: Option<&SetupOrigin>,
) -> Result<(), IdToolError> {
    let refuse = |component: String, reason: String| -> IdToolError {
        match origin {
            Some(o) => LoadError::Unsupported {
                file: o.file.clone(),
                line: o.forces_to_exclude.line,
                column: o.forces_to_exclude.column,
                component,
                reason,
            }
            .into(),
            None => IdToolError::Invalid(format!("{component}: not supported: {reason}")),
        }
    };
    let keyword = |w: &str| exclude.iter().any(|e| e.eq_ignore_ascii_case(w));
    for e in exclude {
        let known = ["All", "Muscles", "Actuators"]
            .iter()
            .any(|k| e.eq_ignore_ascii_case(k))
            || m.forces.iter().any(|f| &f.name == e);
        if !known {
            return Err(refuse(
                "forces_to_exclude".into(),
                format!(
                    "'{e}' is not a force of {} nor All, Muscles or Actuators (force groups are \
                     not read)",
                    m.file
                ),
            ));
        }
    }
    if keyword("All") {
        return Ok(());
    }
    for f in &m.forces {
        let muscle = is_muscle(&f.kind);
        let excluded = exclude.contains(&f.name)
            || (muscle && (keyword("Muscles") || keyword("Actuators")))
            || (ACTUATORS.contains(&f.kind.as_str()) && keyword("Actuators"));
        if !excluded {
            return Err(refuse(
                format!("{} '{}' of {}", f.kind, f.name, m.file),
                "the model's force elements are not computed here; add it (or Muscles, \
                 Actuators, All) to forces_to_exclude"
                    .into(),
            ));
        }
    }
    Ok(())
}

/// Rows of a load data file kept beyond the time range on each side when the splines are fitted
/// directly. A natural cubic interpolating spline's value depends on data k knots away by a
/// factor of about (2 − √3)^k = 0.268^k; at 40 rows that is 1e-23, so fitting the window instead
/// of all rows changes nothing above rounding (OpenSim fits all rows).
const LOAD_MARGIN_ROWS: usize = 40;

/// The rows of `table` from `margin` rows before the last row at or before `span.0` to `margin`
/// rows after the first row at or after `span.1`; `None` when that is all of them.
fn rows_around(table: &MotionTable, span: (f64, f64), margin: usize) -> Option<MotionTable> {
    let t = &table.time;
    let first = t.partition_point(|&x| x <= span.0).saturating_sub(1);
    let last = t.partition_point(|&x| x < span.1);
    let (a, b) = (
        first.saturating_sub(margin),
        (last + margin).min(t.len() - 1),
    );
    if a == 0 && b + 1 >= t.len() {
        return None;
    }
    Some(MotionTable {
        names: table.names.clone(),
        time: t[a..=b].to_vec(),
        columns: table.columns.iter().map(|c| c[a..=b].to_vec()).collect(),
    })
}

/// Runs a setup: loads its model, then [`inverse_dynamics`].
///
/// # Errors
/// Those of [`IdModel::from_osim`] and [`inverse_dynamics`].
pub fn run_setup(setup: &IdSetup) -> Result<IdResult, IdToolError> {
    let model = IdModel::from_osim(&setup.model_file)?;
    inverse_dynamics(&model, setup)
}

/// The tool on an already loaded model (OpenSim's `InverseDynamicsTool::run` after
/// `setModel`): reads the coordinates file and the external loads, runs the signal pipeline
/// and the dynamics at every frame. Allocates nothing per frame.
///
/// # Errors
/// [`IdToolError::Io`] for a coordinates file that cannot be read; [`IdToolError::Signal`]
/// when its columns cannot be filtered or splined (too few rows, times that do not increase,
/// an empty time range); [`IdToolError::Loads`] for external loads that cannot be read,
/// bound to the model or evaluated; [`IdToolError::Invalid`] when no column of the file is a
/// model coordinate; [`IdToolError::Model`] when the dynamics fails at a frame (e.g. a
/// non-finite result).
pub fn inverse_dynamics(m: &IdModel, setup: &IdSetup) -> Result<IdResult, IdToolError> {
    check_forces(m, &setup.forces_to_exclude, setup.origin.as_ref())?;
    let model = &m.model;
    let coords_file = setup.coordinates_file.display().to_string();
    let storage = read_storage(&setup.coordinates_file)?;
    if let Some(deg) = setup.coordinates_in_degrees {
        if deg != storage.in_degrees {
            let o = setup.origin.as_ref();
            let at = o.map_or(Position::default(), |o| o.coordinates_in_degrees);
            return Err(LoadError::Unsupported {
                file: o.map_or("(arguments)".into(), |o| o.file.clone()),
                line: at.line,
                column: at.column,
                component: "coordinates_in_degrees".into(),
                reason: format!(
                    "says {deg} but {coords_file} says inDegrees={}; OpenSim 4.6 follows the \
                     file's header",
                    if storage.in_degrees { "yes" } else { "no" }
                ),
            }
            .into());
        }
    }
    let table = &storage.table;
    // Model coordinate k ← column slot (index into `columns`), or its default.
    let mut slot = Vec::with_capacity(model.nv());
    let mut columns = Vec::new();
    let mut rotational = Vec::new();
    let mut missing = Vec::new();
    for (name, &(motion, _)) in model.joint_names().iter().zip(&m.coordinates) {
        match table.column(name) {
            Some(c) => {
                slot.push(Some(columns.len()));
                columns.push(c.to_vec());
                rotational.push(motion == MotionType::Rotational);
            }
            None => {
                slot.push(None);
                missing.push(name.clone());
            }
        }
    }
    if columns.is_empty() {
        return Err(IdToolError::Invalid(format!(
            "{coords_file}: no column names a coordinate of {} (coordinates: {})",
            m.file,
            model.joint_names().join(", ")
        )));
    }
    let options = IdSignalOptions {
        time_range: setup.time_range,
        lowpass_cutoff: setup.lowpass_cutoff,
        in_degrees: storage.in_degrees,
        splines: setup.splines,
    };
    let coordinates = || {
        id_coordinates(&table.time, &columns, &rotational, &options).map_err(|source| {
            IdToolError::Signal {
                file: coords_file.clone(),
                source,
            }
        })
    };
    let external = || -> Result<Option<ExternalLoads>, IdToolError> {
        let Some(p) = &setup.external_loads_file else {
            return Ok(None);
        };
        let spec = ExternalLoadsSpec::from_file(p)?;
        let data = read_storage(&spec.datafile).map_err(ExternalLoadsError::from)?;
        let table = match setup.splines {
            SplineFit::Direct => rows_around(&data.table, setup.time_range, LOAD_MARGIN_ROWS),
            SplineFit::OpenSimSearch => None,
        };
        let table = table.as_ref().unwrap_or(&data.table);
        Ok(Some(ExternalLoads::new(
            &spec,
            table,
            model,
            setup.splines,
        )?))
    };
    // The two inputs are independent: read and fit the loads on a second thread while this one
    // runs the coordinates' pipeline and the frames' kinematics (results are the same either
    // way).
    let with_loads = setup.external_loads_file.is_some();
    let (states, loads) = std::thread::scope(|scope| {
        let handle = scope.spawn(external);
        let states = coordinates().and_then(|id| {
            let mut states = FrameStates::new(m, &slot, id);
            if setup.speeds == IdSpeeds::OfTheMotion && !model.speeds_are_rates() {
                states.convert_to_speeds_of_the_motion(model)?;
            }
            let poses = if with_loads {
                frame_placements(model, &states)?
            } else {
                Vec::new()
            };
            Ok((states, poses))
        });
        let loads = handle.join().unwrap_or_else(|_| {
            Err(IdToolError::Invalid(
                "reading the external loads failed (thread panicked)".into(),
            ))
        });
        (states, loads)
    });
    let ((states, poses), loads) = (states?, loads?);
    let forces = generalized_forces(model, &states, &poses, loads.as_ref())?;
    Ok(IdResult {
        times: states.times,
        labels: m.column_labels(),
        forces,
        missing_coordinates: missing,
    })
}

/// A frame's world placement: rotation and origin.
type Placement = (Matrix3<f64>, Vector3<f64>);

/// q, q̇, q̈ of every model coordinate at every frame (`q[frame · nv + k]`): the file's
/// columns as the pipeline processed them, a coordinate without a column at its default value
/// and at rest.
struct FrameStates {
    times: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

impl FrameStates {
    /// `slot[k]`: the pipeline column of model coordinate `k`, if the file has one.
    fn new(m: &IdModel, slot: &[Option<usize>], id: IdCoordinates) -> Self {
        let nv = slot.len();
        let nf = id.times.len();
        let mut states = FrameStates {
            times: id.times,
            q: vec![0.0; nf * nv],
            v: vec![0.0; nf * nv],
            a: vec![0.0; nf * nv],
        };
        for i in 0..nf {
            for (k, s) in slot.iter().enumerate() {
                let at = i * nv + k;
                match *s {
                    Some(j) => {
                        states.q[at] = id.q[i][j];
                        states.v[at] = id.qdot[i][j];
                        states.a[at] = id.qddot[i][j];
                    }
                    None => states.q[at] = m.coordinates[k].1,
                }
            }
        }
        states
    }

    /// Replaces the coordinates' rates in `v`, `a` by the speeds of their motion,
    /// `u = W(q)q̇`, `u̇ = W q̈ + Ẇ q̇` ([`IdSpeeds::OfTheMotion`]).
    fn convert_to_speeds_of_the_motion(&mut self, model: &Model) -> Result<(), IdToolError> {
        let nv = model.nv();
        let (mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv]);
        for ((q, v), a) in self
            .q
            .chunks_exact(nv.max(1))
            .zip(self.v.chunks_exact_mut(nv.max(1)))
            .zip(self.a.chunks_exact_mut(nv.max(1)))
        {
            qd.copy_from_slice(v);
            qdd.copy_from_slice(a);
            model.speeds_from_rates_into(q, &qd, &qdd, v, a)?;
        }
        Ok(())
    }
}

/// The world placement (rotation, origin) of every frame of the model at every frame's q
/// (`[frame · nframes + id]`), by [`forward_kinematics`]: what the external loads need to carry
/// their points into the bodies. Computed while the loads are still being read.
fn frame_placements(model: &Model, states: &FrameStates) -> Result<Vec<Placement>, IdToolError> {
    let (nv, nframes) = (model.nv(), model.frames().len());
    let mut data = model.data();
    let mut poses = Vec::with_capacity(states.times.len() * nframes);
    for q in states.q.chunks_exact(nv.max(1)).take(states.times.len()) {
        forward_kinematics(model, &mut data, q)?;
        for k in 0..nframes {
            let id = FrameId(k);
            let pose = data.frame_rotation(id).zip(data.frame_position(id));
            poses.push(pose.unwrap_or((Matrix3::identity(), Vector3::zeros())));
        }
    }
    Ok(poses)
}

/// The generalized forces at every frame (`[frame · nv + k]`): the external loads at the
/// frame's time and placements, then the RNEA with gravity and those loads (RBDA §5.3, the
/// engine's [`rnea_into`]). The frames are independent: with more than a few, the second half
/// runs on a second thread. Nothing is allocated per frame.
fn generalized_forces(
    model: &Model,
    states: &FrameStates,
    poses: &[Placement],
    loads: Option<&ExternalLoads>,
) -> Result<Vec<f64>, IdToolError> {
    let nv = model.nv();
    let nf = states.times.len();
    let mut forces = vec![0.0; nf * nv];
    let half = if nf >= 16 { nf / 2 } else { nf };
    let (first, second) = forces.split_at_mut(half * nv);
    std::thread::scope(|scope| {
        let later = (half < nf)
            .then(|| scope.spawn(move || solve_frames(model, states, poses, loads, half, second)));
        let r = solve_frames(model, states, poses, loads, 0, first);
        let later = later.map_or(Ok(()), |h| {
            h.join().unwrap_or_else(|_| {
                Err(IdToolError::Invalid(
                    "the inverse dynamics failed (thread panicked)".into(),
                ))
            })
        });
        r.and(later)
    })?;
    Ok(forces)
}

/// [`generalized_forces`] for the frames from `from` on, as many as `out` holds.
fn solve_frames(
    model: &Model,
    states: &FrameStates,
    poses: &[Placement],
    loads: Option<&ExternalLoads>,
    from: usize,
    out: &mut [f64],
) -> Result<(), IdToolError> {
    let nv = model.nv();
    let nframes = model.frames().len();
    let mut data = model.data();
    let nloads = loads.map_or(0, ExternalLoads::len);
    let mut fext = vec![ExternalForce::new(FrameId(0), Vector3::zeros(), Vector3::zeros()); nloads];
    for (k, out) in out.chunks_exact_mut(nv.max(1)).enumerate() {
        let i = from + k;
        let at = i * nv..(i + 1) * nv;
        if let Some(l) = loads {
            let placed = &poses[i * nframes..(i + 1) * nframes];
            l.forces_at(states.times[i], |id| placed.get(id.0).copied(), &mut fext)?;
        }
        rnea_into(
            model,
            &mut data,
            &states.q[at.clone()],
            &states.v[at.clone()],
            &states.a[at],
            &fext,
            out,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::push_fixed8;

    /// The integer formatter writes what `core::fmt`'s `{:16.8}` writes: ties of the exact
    /// binary value (k/512 and the like), values that round to ±0, subnormals, the 10¹⁰ edge,
    /// and pseudo-random values over the magnitudes a generalized force can take.
    #[test]
    fn fixed8_is_cores_16_8() {
        let mut values = vec![
            0.0,
            -0.0,
            0.001953125,
            0.005859375,
            -0.001953125,
            2.5e-9,
            5e-9,
            -5e-9,
            4.999999999e-9,
            1e-12,
            -1e-12,
            5e-324,
            -5e-324,
            0.5,
            1.5,
            123_456_789.123_456_78,
            9_999_999_999.999_998,
            1e10,
            -1e10,
            1e300,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.39999976,
        ];
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let mantissa = (x >> 11) as f64 / (1_u64 << 53) as f64;
            let power = (x % 25) as i32 - 12;
            let v = mantissa * 10f64.powi(power);
            values.push(if x & (1 << 5) == 0 { v } else { -v });
            // Exact ties at the 9th decimal: odd multiples of 2⁻⁹ · 10⁰ … scaled by 2^k.
            values.push(((x % 100_000) as f64 * 2.0 + 1.0) / 512.0);
        }
        for v in values {
            let mut s = Vec::new();
            push_fixed8(&mut s, v);
            assert_eq!(String::from_utf8(s).unwrap(), format!("{v:16.8}"), "{v:e}");
        }
    }
}
