//! OpenSim's Inverse Dynamics tool on the gait2354 trial, gait_dyn beside OpenSim 4.6.
//!
//! `cargo run --release --example opensim_id` runs `data/opensim_gait2354/`'s setup with
//! `gait_dyn::tools::inverse_dynamics`, compares every column with OpenSim 4.6's own
//! `inverse_dynamics_opensim46.sto`, and draws all 23 generalized forces, both programs', into
//! `docs/figures/opensim_id_gait2354.png`.
//!
//! `cargo run --release --example opensim_id -- --time N` instead times the tool N times (model
//! loaded once, outside the timing, as for OpenSim's tool in
//! `benches/opensim_id_vs_opensim.py`): reading the coordinates and ground-reaction files,
//! filtering, splines, the 73 frames and writing the `.sto`; prints JSON.

use gait_dyn::io::read_storage;
use gait_dyn::tools::inverse_dynamics::{inverse_dynamics, IdModel, IdSetup};
use plotters::prelude::*;
use std::path::Path;
use std::time::Instant;

const SETUP: &str = "data/opensim_gait2354/subject01_Setup_InverseDynamics.xml";
const OPENSIM: &str = "data/opensim_gait2354/inverse_dynamics_opensim46.sto";
const FIGURE: &str = "docs/figures/opensim_id_gait2354.png";
/// Bundled font (DejaVu Sans), registered for bitmap text.
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let setup = IdSetup::from_file(root.join(SETUP))?;
    let t = Instant::now();
    let model = IdModel::from_osim(&setup.model_file)?;
    let load = t.elapsed().as_secs_f64();
    if let Some(i) = args.iter().position(|a| a == "--time") {
        let runs: usize = args.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(100);
        return time(&model, &setup, load, runs.max(1));
    }
    let result = inverse_dynamics(&model, &setup)?;
    let reference = read_storage(&root.join(OPENSIM))?;
    let mut worst = (0.0_f64, String::new());
    for (k, label) in result.labels.iter().enumerate() {
        let theirs = reference
            .table
            .column(label)
            .ok_or("column missing in OpenSim's file")?;
        let peak = theirs.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let diff = result
            .column(k)
            .iter()
            .zip(theirs)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        let rel = if peak > 0.0 { diff / peak } else { diff };
        if rel >= worst.0 {
            worst = (rel, label.clone());
        }
    }
    println!(
        "{} frames x {} coordinates; worst column |gait_dyn - OpenSim 4.6| / peak: {:.2e} ({})",
        result.times.len(),
        result.ncols(),
        worst.0,
        worst.1
    );
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "assets/fonts/DejaVuSans.ttf is not a valid font")?;
    let path = root.join(FIGURE);
    draw(&path, &result, &reference.table)?;
    println!("wrote {}", path.display());
    Ok(())
}

fn time(
    model: &IdModel,
    setup: &IdSetup,
    load: f64,
    runs: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::temp_dir().join(format!("gait_dyn_id_{}.sto", std::process::id()));
    let mut times = Vec::with_capacity(runs);
    let mut frames = 0;
    for _ in 0..runs {
        let t = Instant::now();
        let result = inverse_dynamics(model, setup)?;
        result.write(&out)?;
        times.push(t.elapsed().as_secs_f64());
        frames = result.times.len();
    }
    let _ = std::fs::remove_file(&out);
    times.sort_by(f64::total_cmp);
    println!(
        "{{\"model_load_s\": {load:e}, \"runs\": {runs}, \"frames\": {frames}, \"best_s\": {:e}, \
         \"median_s\": {:e}}}",
        times[0],
        times[runs / 2]
    );
    Ok(())
}

fn draw(
    path: &Path,
    ours: &gait_dyn::tools::inverse_dynamics::IdResult,
    theirs: &gait_dyn::io::MotionTable,
) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let (cols, rows) = (4, 6);
    let root = BitMapBackend::new(path, (1600, 1900)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(60);
    title.draw(&Text::new(
        "gait2354 walking trial: inverse dynamics, OpenSim 4.6 (grey, thick) and gait_dyn (blue)",
        (20, 20),
        ("sans-serif", 24).into_font(),
    ))?;
    let panels = body.split_evenly((rows, cols));
    let blue = RGBColor(0, 114, 178);
    let grey = RGBColor(150, 150, 150);
    for (k, panel) in panels.iter().enumerate() {
        let Some(label) = ours.labels.get(k) else {
            continue;
        };
        let ys = ours.column(k);
        let reference = theirs.column(label).ok_or("column missing")?;
        let (lo, hi) = ys
            .iter()
            .chain(reference)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        let pad = ((hi - lo) * 0.08).max(1e-6);
        let unit = if label.ends_with("_moment") {
            "N·m"
        } else {
            "N"
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{label} [{unit}]"), ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(26)
            .y_label_area_size(56)
            .build_cartesian_2d(
                ours.times[0]..ours.times[ours.times.len() - 1],
                (lo - pad)..(hi + pad),
            )?;
        chart
            .configure_mesh()
            .x_labels(5)
            .y_labels(5)
            .light_line_style(WHITE)
            .label_style(("sans-serif", 12))
            .draw()?;
        chart.draw_series(LineSeries::new(
            theirs.time.iter().copied().zip(reference.iter().copied()),
            grey.stroke_width(7),
        ))?;
        chart.draw_series(LineSeries::new(
            ours.times.iter().copied().zip(ys.iter().copied()),
            blue.stroke_width(2),
        ))?;
    }
    root.present()?;
    Ok(())
}
