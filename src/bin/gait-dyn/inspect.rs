//! `gait-dyn inspect`: what a URDF or OpenSim model contains.

use crate::args::*;
use crate::files::*;
use gait_dyn::algorithms::forward_kinematics;
use gait_dyn::io::osim::{Component, OsimModel};
use gait_dyn::model::Model;
use nalgebra::Vector3;

pub(crate) const INSPECT_HELP: &str = "\
gait-dyn inspect: describe a URDF or OpenSim model

USAGE:
    gait-dyn inspect MODEL.urdf|MODEL.osim [--json]

Prints the model name, fixed base, degrees of freedom, total moving mass, the joints in
coordinate order (type, axis, limits, parent body), the bodies (mass, centre of mass,
inertia about it, in the body frame) and every frame (its body, its position in the body
frame and in the world at q = 0). For an .osim file also the components the dynamics does
not use (muscles, other forces, markers, ...), the constraints (listed, not enforced), and
a note where OpenSim 4.6's results are expected to differ (docs/opensim.md).

OPTIONS:
    --json      machine-readable output (infinite limits are null)
    -h, --help  this help
";

pub(crate) fn fmt3(v: &Vector3<f64>) -> String {
    format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2])
}

pub(crate) fn inspect(args: &[String]) -> Result<(), CliError> {
    let a = parse("inspect", args, &[], &["json"])?;
    let path = match a.positional.as_slice() {
        [p] => p,
        [] => return Err(usage("inspect: needs MODEL.urdf or MODEL.osim")),
        _ => return Err(usage("inspect: takes one MODEL.urdf or MODEL.osim")),
    };
    let osim = path.to_ascii_lowercase().ends_with(".osim");
    let (model, extra) = if osim {
        let file = OsimModel::from_file(path).map_err(|e| input(e.to_string()))?;
        let model = Model::from_osim_model(&file, path).map_err(|e| input(e.to_string()))?;
        (model, Some(file))
    } else {
        (load_model(path)?, None)
    };
    let note = crate::id_osim::opensim_velocity_note(&model);
    let component = |c: &Component| serde_json::json!({"owner": c.owner, "type": c.kind, "name": c.name, "line": c.at.line});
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
            // Every index of model.frames() is a frame of the model.
            let world = data
                .frame_position(gait_dyn::model::FrameId(k))
                .unwrap_or_else(Vector3::zeros);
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
        let mut doc = serde_json::json!({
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
        if let Some(f) = &extra {
            doc["skipped"] = f.skipped.iter().map(component).collect();
            doc["constraints"] = f.constraints.iter().map(component).collect();
            doc["notes"] = note.iter().cloned().collect();
        }
        let text = serde_json::to_string_pretty(&doc).map_err(|e| CliError {
            code: EXIT_OUTPUT,
            message: e.to_string(),
        })?;
        return emit(&format!("{text}\n"));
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
    if let Some(f) = &extra {
        for (title, list) in [
            ("skipped (not used by the dynamics)", &f.skipped),
            (
                "constraints (listed; inverse dynamics ignores them)",
                &f.constraints,
            ),
        ] {
            let mut kinds: Vec<(&str, usize)> = Vec::new();
            for c in list.iter() {
                match kinds.iter_mut().find(|(k, _)| *k == c.kind) {
                    Some(k) => k.1 += 1,
                    None => kinds.push((&c.kind, 1)),
                }
            }
            let counts: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
            let _ = writeln!(s, "\n{title}: {} ({})", list.len(), counts.join(", "));
            for c in list {
                let _ = writeln!(
                    s,
                    "  {:<28} {:<28} {} (line {})",
                    c.kind, c.name, c.owner, c.at.line
                );
            }
        }
    }
    if let Some(n) = note {
        let _ = writeln!(s, "\nnote: {n}");
    }
    emit(&s)
}
