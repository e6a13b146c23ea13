//! OpenSim ExternalLoads files (`<ExternalLoads>` of `<ExternalForce>`s with one data file),
//! read, evaluated at any time and applied as the engine's [`ExternalForce`]s, as OpenSim 4.6
//! does (`ExternalLoads::extendConnectToModel`, `ExternalForce::extendConnectToModel`,
//! `ExternalForce::implProduceForces`).
//!
//! - **Reading** ([`ExternalLoadsSpec::from_file`], [`parse_external_loads`]): each
//!   ExternalForce's `applied_to_body`, `force_expressed_in_body` and `point_expressed_in_body`
//!   (both `ground` when absent), `force_identifier`, `point_identifier`, `torque_identifier`
//!   (absent, blank or `Unassigned` means none) and `data_source_name`; `isDisabled` /
//!   `appliesForce` turn a force off. The ExternalLoads' `datafile` is resolved relative to the
//!   XML file's directory (an absolute path as is). Anything else is refused with the element
//!   named: unknown elements, other object types, a non-empty
//!   `external_loads_model_kinematics_file` (OpenSim 4 ignores it, so results would differ from
//!   the OpenSim 3 that honoured it).
//! - **Binding** ([`ExternalLoads::new`]): against a [`Model`] and the data file read as
//!   OpenSim's `Storage` reads it (values as written: the GRF files' `inDegrees=yes` converts
//!   nothing). Each identifier selects the columns whose label starts with it, in file order;
//!   there must be exactly three. Each column becomes the function `ExternalForce` builds:
//!   a constant (1 row), piecewise linear (2–3 rows), else a cubic GCVSPL spline through all rows
//!   ([`crate::signal::ColumnFunction`], fitted as [`SplineFit`] says); the data are never filtered. Body names must be bodies of the model or
//!   its ground (OpenSim falls back to ground with a warning for an unknown expressed-in body;
//!   here that is an error).
//! - **Applying** ([`ExternalLoads::forces_into`]): at time t and configuration q, force and
//!   torque are read in `force_expressed_in_body` and turned into ground, the point is read in
//!   `point_expressed_in_body` and carried into `applied_to_body` (the body origin when no point
//!   is given), and the body gets a point force plus a free couple. Allocates nothing.

// The errors carry file, line, column and component (as `osim`'s): returned once per file.
#![allow(clippy::result_large_err)]

use super::error::{LoadError, Position};
use super::motion::{read_storage, IoError, MotionTable};
use super::osim::{read_tree, Ctx};
use crate::algorithms::{forward_kinematics, ExternalForce};
use crate::model::{Data, FrameId, Model};
use crate::signal::{ColumnFunctions, SignalError, SplineFit};
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors of ExternalLoads reading, binding and evaluation.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExternalLoadsError {
    /// The XML (file, line, column, component).
    #[error(transparent)]
    Xml(#[from] LoadError),
    /// The data file.
    #[error(transparent)]
    Data(#[from] IoError),
    /// A data column that gives no function, or a time outside the data.
    #[error("{file}: ExternalForce '{force}' {what}: {source}")]
    Signal {
        /// The data file.
        file: String,
        /// The ExternalForce.
        force: String,
        /// Which of its data (`force`, `point`, `torque`).
        what: &'static str,
        /// Why.
        #[source]
        source: SignalError,
    },
    /// The model's kinematics (a q of the wrong length or not finite).
    #[error("external loads: {0}")]
    Engine(#[from] crate::error::Error),
}

/// One `<ExternalForce>` as written.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForceSpec {
    /// Its `name`.
    pub name: String,
    /// `applied_to_body`.
    pub applied_to_body: String,
    /// `force_expressed_in_body` (also the frame of the torque).
    pub force_expressed_in_body: String,
    /// `point_expressed_in_body`.
    pub point_expressed_in_body: String,
    /// `force_identifier` (`None` when absent, blank or `Unassigned`).
    pub force_identifier: Option<String>,
    /// `point_identifier` (as above).
    pub point_identifier: Option<String>,
    /// `torque_identifier` (as above).
    pub torque_identifier: Option<String>,
    /// `data_source_name`, informative (the ExternalLoads' `datafile` supplies the data).
    pub data_source_name: Option<String>,
    /// `false` for `<isDisabled>true` or `<appliesForce>false`: OpenSim applies nothing.
    pub enabled: bool,
    /// Where the element starts.
    pub at: Position,
    /// Where `applied_to_body`, `force_expressed_in_body`, `point_expressed_in_body`,
    /// `force_identifier`, `point_identifier`, `torque_identifier` are (else the element's).
    pub field_at: [Position; 6],
}

/// An ExternalLoads file as written.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoadsSpec {
    /// The XML file (for errors).
    pub file: String,
    /// The `<ExternalLoads name>`.
    pub name: String,
    /// `datafile`, resolved against the XML file's directory.
    pub datafile: PathBuf,
    /// The ExternalForces, in file order.
    pub forces: Vec<ExternalForceSpec>,
}

fn identifier(text: Option<&str>) -> Option<String> {
    // ExternalForce::appliesForce & co: blank or "Unassigned" means not given.
    text.map(str::trim)
        .filter(|t| !t.is_empty() && *t != "Unassigned")
        .map(str::to_string)
}

impl ExternalLoadsSpec {
    /// Reads an ExternalLoads XML file.
    ///
    /// # Errors
    /// [`ExternalLoadsError::Xml`] for a file that cannot be read or is not ExternalLoads XML,
    /// as [`parse_external_loads`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ExternalLoadsError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        // Bounded by the bytes actually read, as the model files are (`/dev/zero` is refused).
        let xml = crate::io::read_bounded(path, &file, crate::io::osim::MAX_OSIM_BYTES)?;
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        parse_external_loads(&xml, &file, dir)
    }
}

/// Parses ExternalLoads XML; `file` names it in errors, `dir` is where a relative `datafile`
/// is looked for.
///
/// # Errors
/// [`ExternalLoadsError::Xml`] (file, line, column, component) for malformed XML, a root
/// that is not `<ExternalLoads>`, an `<ExternalForce>` missing a required element, or one
/// this reader refuses.
pub fn parse_external_loads(
    xml: &str,
    file: &str,
    dir: &Path,
) -> Result<ExternalLoadsSpec, ExternalLoadsError> {
    let tree = read_tree(xml, file)?;
    let ctx = Ctx { tree: &tree, file };
    let root = 0;
    let el = if ctx.node(root).name == "ExternalLoads" {
        root
    } else if ctx.node(root).name == "OpenSimDocument" {
        ctx.child(root, "ExternalLoads")
            .ok_or_else(|| ctx.missing(root, "OpenSimDocument", "ExternalLoads"))?
    } else {
        let at = ctx.node(root).at;
        return Err(LoadError::NotAModel {
            file: file.into(),
            line: at.line,
            column: at.column,
            message: format!(
                "the root element is <{}>, an ExternalLoads file needs <OpenSimDocument> or \
                 <ExternalLoads>",
                ctx.node(root).name
            ),
        }
        .into());
    };
    let component = ctx.describe(el);
    let mut datafile = None;
    let mut forces = Vec::new();
    for c in ctx.children(el) {
        match ctx.node(c).name.as_str() {
            "datafile" => datafile = Some(c),
            "groups" | "lowpass_cutoff_frequency_for_load_kinematics" => {}
            "external_loads_model_kinematics_file" => {
                if !ctx.node(c).text.trim().is_empty() {
                    return Err(ctx
                        .unsupported(
                            c,
                            &component,
                            "a load-kinematics file (OpenSim 3 re-expressed the points with it; \
                             OpenSim 4 ignores it, so the results of this file depend on the \
                             version); remove it",
                        )
                        .into());
                }
            }
            "objects" => {
                for f in ctx.children(c) {
                    if ctx.node(f).name != "ExternalForce" {
                        return Err(ctx
                            .unsupported(
                                f,
                                &ctx.describe(f),
                                "an ExternalLoads holds only ExternalForce objects",
                            )
                            .into());
                    }
                    forces.push(external_force(&ctx, f)?);
                }
            }
            other => {
                return Err(ctx
                    .unsupported(c, &component, format!("unknown element <{other}>"))
                    .into())
            }
        }
    }
    let datafile = datafile
        .map(|d| ctx.node(d).text.trim())
        .filter(|t| !t.is_empty() && *t != "Unassigned")
        .ok_or_else(|| ctx.missing(el, &component, "datafile"))?;
    let datafile = Path::new(datafile);
    let datafile = if datafile.is_absolute() {
        datafile.to_path_buf()
    } else {
        dir.join(datafile)
    };
    Ok(ExternalLoadsSpec {
        file: file.into(),
        name: ctx.name_of(el),
        datafile,
        forces,
    })
}

const FIELDS: [&str; 6] = [
    "applied_to_body",
    "force_expressed_in_body",
    "point_expressed_in_body",
    "force_identifier",
    "point_identifier",
    "torque_identifier",
];

fn external_force(ctx: &Ctx<'_>, f: usize) -> Result<ExternalForceSpec, ExternalLoadsError> {
    let component = ctx.describe(f);
    let at = ctx.node(f).at;
    let mut field_at = [at; 6];
    for c in ctx.children(f) {
        let name = ctx.node(c).name.as_str();
        if let Some(k) = FIELDS.iter().position(|&n| n == name) {
            field_at[k] = ctx.node(c).at;
        } else if !matches!(name, "data_source_name" | "isDisabled" | "appliesForce") {
            return Err(ctx
                .unsupported(
                    c,
                    &component,
                    format!("unknown element <{name}> (not an ExternalForce property)"),
                )
                .into());
        }
    }
    let enabled = !ctx.child_bool(f, "isDisabled", &component, false)?
        && ctx.child_bool(f, "appliesForce", &component, true)?;
    let text = |name: &str| ctx.child_text(f, name);
    let body = |name: &str| {
        text(name)
            .filter(|t| !t.is_empty())
            .unwrap_or("ground")
            .to_string()
    };
    let applied_to_body = text("applied_to_body")
        .filter(|t| !t.is_empty())
        .ok_or_else(|| ctx.missing(f, &component, "applied_to_body"))?
        .to_string();
    let spec = ExternalForceSpec {
        name: ctx.name_of(f),
        applied_to_body,
        force_expressed_in_body: body("force_expressed_in_body"),
        point_expressed_in_body: body("point_expressed_in_body"),
        force_identifier: identifier(text("force_identifier")),
        point_identifier: identifier(text("point_identifier")),
        torque_identifier: identifier(text("torque_identifier")),
        data_source_name: identifier(text("data_source_name")),
        enabled,
        at,
        field_at,
    };
    // ExternalForce::extendFinalizeFromProperties / extendConnectToModel refuse these too.
    if spec.force_identifier.is_none() && spec.torque_identifier.is_none() {
        return Err(ctx
            .unsupported(
                f,
                &component,
                "no force_identifier and no torque_identifier",
            )
            .into());
    }
    if spec.force_identifier.is_none() && spec.point_identifier.is_some() {
        return Err(ctx
            .unsupported(
                f,
                &component,
                "a point_identifier without a force_identifier",
            )
            .into());
    }
    Ok(spec)
}

/// Three data columns as functions of time (sharing the data file's fit).
#[derive(Debug, Clone, PartialEq)]
struct Triple(ColumnFunctions);

impl Triple {
    fn at(&self, t: f64) -> Result<Vector3<f64>, SignalError> {
        let mut v = [0.0; 3];
        self.0.values_into(t, &mut v)?;
        Ok(Vector3::from(v))
    }
}

/// One ExternalForce bound to a model: frames resolved, data columns as functions.
#[derive(Debug, Clone, PartialEq)]
struct BoundForce {
    name: String,
    applied: FrameId,
    force_frame: FrameId,
    point_frame: FrameId,
    force: Option<Triple>,
    point: Option<Triple>,
    torque: Option<Triple>,
}

/// An ExternalForce's data at one time, in the frames the file gives them in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadValues {
    /// Force in `force_expressed_in_body` (N), if the force has one.
    pub force: Option<Vector3<f64>>,
    /// Point in `point_expressed_in_body` (m), if given.
    pub point: Option<Vector3<f64>>,
    /// Torque in `force_expressed_in_body` (N·m), if given.
    pub torque: Option<Vector3<f64>>,
}

/// ExternalLoads bound to a model: evaluate at any time, apply at any configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoads {
    datafile: String,
    forces: Vec<BoundForce>,
    span: (f64, f64),
}

impl ExternalLoads {
    /// Reads the XML file and its data file and binds them to `model`, the columns' splines
    /// fitted as `fit` says.
    ///
    /// # Errors
    /// Those of [`ExternalLoads::from_file`] for the XML, [`ExternalLoadsError::Data`] for its
    /// data file, and those of [`ExternalLoads::new`].
    pub fn from_file(
        path: impl AsRef<Path>,
        model: &Model,
        fit: SplineFit,
    ) -> Result<Self, ExternalLoadsError> {
        let spec = ExternalLoadsSpec::from_file(path)?;
        let data = read_storage(&spec.datafile)?;
        Self::new(&spec, &data.table, model, fit)
    }

    /// Binds `spec` to `model` with the data file's table `data` (values as written), the
    /// columns' splines fitted as `fit` says ([`SplineFit::OpenSimSearch`] is OpenSim's own).
    ///
    /// # Errors
    /// [`ExternalLoadsError::Xml`] for an `applied_to_body` or expressed-in body the model does
    /// not have, or an identifier that does not pick exactly three columns of `data`;
    /// [`ExternalLoadsError::Signal`] for a column that gives no function (non-finite values,
    /// times that do not increase).
    pub fn new(
        spec: &ExternalLoadsSpec,
        data: &MotionTable,
        model: &Model,
        fit: SplineFit,
    ) -> Result<Self, ExternalLoadsError> {
        let datafile = spec.datafile.display().to_string();
        // Frames and column indices per force first, then one fit of all used columns.
        struct Resolved<'s> {
            spec: &'s ExternalForceSpec,
            frames: [FrameId; 3],
            cols: [Option<[usize; 3]>; 3],
        }
        let mut resolved = Vec::new();
        for f in spec.forces.iter().filter(|f| f.enabled) {
            let component = format!("ExternalForce '{}'", f.name);
            let unsupported = |k: usize, reason: String| -> ExternalLoadsError {
                LoadError::Unsupported {
                    file: spec.file.clone(),
                    line: f.field_at[k].line,
                    column: f.field_at[k].column,
                    component: component.clone(),
                    reason,
                }
                .into()
            };
            let frame = |k: usize, name: &str| -> Result<FrameId, ExternalLoadsError> {
                // OpenSim accepts a body's name or its path under /bodyset.
                let bare = name
                    .trim_start_matches("./")
                    .trim_start_matches('/')
                    .trim_start_matches("bodyset/");
                model.frame_id(bare).map_err(|_| {
                    unsupported(
                        k,
                        format!(
                            "<{}> '{name}' is not a body of the model (bodies: {})",
                            FIELDS[k],
                            model.body_names().join(", ")
                        ),
                    )
                })
            };
            let columns = |k: usize, id: &Option<String>| {
                let Some(id) = id else {
                    return Ok(None);
                };
                let found: Vec<usize> = (0..data.names.len())
                    .filter(|&j| data.names[j].starts_with(id.as_str()))
                    .collect();
                match found[..] {
                    [a, b, c] => Ok(Some([a, b, c])),
                    _ => {
                        let names: Vec<&str> =
                            found.iter().map(|&j| data.names[j].as_str()).collect();
                        Err(unsupported(
                            k,
                            format!(
                                "<{}> '{id}' starts {} column label(s) of {datafile} ({}); \
                                 OpenSim needs exactly 3",
                                FIELDS[k],
                                found.len(),
                                if names.is_empty() {
                                    "none".to_string()
                                } else {
                                    names.join(", ")
                                }
                            ),
                        ))
                    }
                }
            };
            resolved.push(Resolved {
                spec: f,
                frames: [
                    frame(0, &f.applied_to_body)?,
                    frame(1, &f.force_expressed_in_body)?,
                    frame(2, &f.point_expressed_in_body)?,
                ],
                cols: [
                    columns(3, &f.force_identifier)?,
                    columns(4, &f.point_identifier)?,
                    columns(5, &f.torque_identifier)?,
                ],
            });
        }
        let mut used: Vec<usize> = resolved
            .iter()
            .flat_map(|r| r.cols.iter().flatten().flatten().copied())
            .collect();
        used.sort_unstable();
        used.dedup();
        let picked: Vec<&[f64]> = used.iter().map(|&j| &data.columns[j][..]).collect();
        let functions = ColumnFunctions::new(&data.time, &picked, fit).map_err(|source| {
            ExternalLoadsError::Signal {
                file: datafile.clone(),
                force: resolved
                    .first()
                    .map_or(String::new(), |r| r.spec.name.clone()),
                what: "data",
                source,
            }
        })?;
        let triple = |c: Option<[usize; 3]>| {
            c.map(|c| Triple(functions.select(&c.map(|j| used.binary_search(&j).unwrap_or(0)))))
        };
        let forces = resolved
            .into_iter()
            .map(|r| BoundForce {
                name: r.spec.name.clone(),
                applied: r.frames[0],
                force_frame: r.frames[1],
                point_frame: r.frames[2],
                force: triple(r.cols[0]),
                point: triple(r.cols[1]),
                torque: triple(r.cols[2]),
            })
            .collect();
        let span = match (data.time.first(), data.time.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => (f64::NAN, f64::NAN),
        };
        Ok(ExternalLoads {
            datafile,
            forces,
            span,
        })
    }

    /// Number of applied (enabled) forces: the length [`ExternalLoads::forces_into`] fills.
    pub fn len(&self) -> usize {
        self.forces.len()
    }

    /// Whether no force is applied.
    pub fn is_empty(&self) -> bool {
        self.forces.is_empty()
    }

    /// The forces' names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.forces.iter().map(|f| f.name.as_str())
    }

    /// First and last time of the data file.
    pub fn time_span(&self) -> (f64, f64) {
        self.span
    }

    /// Force `k`'s data at time `t`, in the frames the file gives them in
    /// (`ExternalForce::getForceAtTime`, `getPointAtTime`, `getTorqueAtTime`).
    ///
    /// # Errors
    /// [`ExternalLoadsError::Signal`] for a time at which a column's function cannot be
    /// evaluated (not finite).
    pub fn values(&self, k: usize, t: f64) -> Result<LoadValues, ExternalLoadsError> {
        let f = self.forces.get(k).ok_or_else(|| {
            ExternalLoadsError::Engine(crate::error::Error::UnknownName {
                kind: crate::error::NameKind::Frame,
                name: format!("external force #{k}"),
            })
        })?;
        let eval = |tr: &Option<Triple>, what: &'static str| {
            tr.as_ref()
                .map(|tr| tr.at(t))
                .transpose()
                .map_err(|source| ExternalLoadsError::Signal {
                    file: self.datafile.clone(),
                    force: f.name.clone(),
                    what,
                    source,
                })
        };
        Ok(LoadValues {
            force: eval(&f.force, "force")?,
            point: eval(&f.point, "point")?,
            torque: eval(&f.torque, "torque")?,
        })
    }

    /// The loads at time `t` and configuration `q` as engine forces, written into `out` (length
    /// [`ExternalLoads::len`]): runs [`forward_kinematics`] on `data`, then
    /// [`ExternalLoads::forces_at`] with its frame placements. Allocates nothing.
    ///
    /// # Errors
    /// [`ExternalLoadsError::Engine`] for a `q` of the wrong length or not finite, or an `out`
    /// of the wrong length; those of [`ExternalLoads::values`].
    pub fn forces_into(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        t: f64,
        out: &mut [ExternalForce],
    ) -> Result<(), ExternalLoadsError> {
        self.check_out(out)?;
        forward_kinematics(model, data, q)?;
        self.forces_at(
            t,
            |id| data.frame_rotation(id).zip(data.frame_position(id)),
            out,
        )
    }

    /// The loads at time `t` as engine forces, written into `out` (length
    /// [`ExternalLoads::len`]), with the world placement (rotation, origin) of each frame given
    /// by `placement` (as [`Data::frame_rotation`] and [`Data::frame_position`] give them after
    /// [`forward_kinematics`], e.g. computed earlier for this frame's q). As
    /// `ExternalForce::implProduceForces`: force and torque expressed in ground, the point
    /// carried into the applied-to body. Allocates nothing.
    ///
    /// # Errors
    /// [`ExternalLoadsError::Engine`] for an `out` of the wrong length or a frame `placement`
    /// does not give; those of [`ExternalLoads::values`].
    pub fn forces_at(
        &self,
        t: f64,
        placement: impl Fn(FrameId) -> Option<(Matrix3<f64>, Vector3<f64>)>,
        out: &mut [ExternalForce],
    ) -> Result<(), ExternalLoadsError> {
        self.check_out(out)?;
        let pose = |id: FrameId| -> Result<(Matrix3<f64>, Vector3<f64>), ExternalLoadsError> {
            placement(id).ok_or_else(|| {
                crate::error::Error::UnknownName {
                    kind: crate::error::NameKind::Frame,
                    name: format!("#{} (a workspace of another model?)", id.0),
                }
                .into()
            })
        };
        for (k, (f, o)) in self.forces.iter().zip(out.iter_mut()).enumerate() {
            let v = self.values(k, t)?;
            let (r_force, _) = pose(f.force_frame)?;
            let force = v.force.map_or_else(Vector3::zeros, |x| r_force * x);
            let couple = v.torque.map_or_else(Vector3::zeros, |x| r_force * x);
            let point = match v.point {
                None => Vector3::zeros(),
                Some(p) if f.point_frame == f.applied => p,
                Some(p) => {
                    let (r_p, o_p) = pose(f.point_frame)?;
                    let (r_a, o_a) = pose(f.applied)?;
                    r_a.tr_mul(&(r_p * p + o_p - o_a))
                }
            };
            *o = ExternalForce::new(f.applied, point, force).with_couple(couple);
        }
        Ok(())
    }

    fn check_out(&self, out: &[ExternalForce]) -> Result<(), ExternalLoadsError> {
        if out.len() != self.forces.len() {
            return Err(crate::error::Error::Dimension {
                what: "external forces out",
                expected: self.forces.len(),
                got: out.len(),
            }
            .into());
        }
        Ok(())
    }
}
