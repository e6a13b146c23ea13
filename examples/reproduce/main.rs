//! The project's main command: redo every study of the thesis ("Modeling crutch compensation of
//! hip abductor weakness and paralysis") with gait_dyn, into `out/`.
//!
//! ```text
//! cargo run --release --example reproduce [-- OUT_DIR]
//! ```
//!
//! Writes CSV/JSON data, one SVG and one PNG per thesis figure, and `summary.md` /
//! `summary.json` setting every computed number beside the thesis's (from
//! `data/thesis_reference.json`). Progress goes to stderr. See `docs/reproduce.md`.

mod animate;
mod forward_study;
mod inputs;
mod inverse_study;
mod plot;
mod statics_study;
mod summary;
mod swing_study;

use plot::Figure;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;
use summary::{Reference, Summary};

/// What every study needs.
pub struct Ctx {
    /// Output directory.
    pub out: PathBuf,
    /// The thesis's numbers.
    pub reference: Reference,
}

/// What a study produces: summary rows, figures (with the thesis figure they reproduce), and
/// the data files it wrote.
#[derive(Default)]
pub struct Part {
    /// Comparisons, trends, notes, data files.
    pub summary: Summary,
    /// Figures to render, with the thesis figure number.
    pub figures: Vec<(Figure, String)>,
}

impl Part {
    /// Write a CSV of named columns (`name`, unit, values) into the output directory.
    pub fn csv(
        &mut self,
        ctx: &Ctx,
        file: &str,
        cols: &[(String, &str, Vec<f64>)],
    ) -> Result<(), String> {
        let columns: Vec<gait_dyn::io::OutputColumn<'_>> = cols
            .iter()
            .map(|(n, u, v)| gait_dyn::io::OutputColumn {
                name: n.as_str(),
                unit: u,
                values: v.as_slice(),
            })
            .collect();
        let path = ctx.out.join(file);
        gait_dyn::io::write_csv_file(&path, &columns)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        self.summary.data_files.push(file.to_string());
        Ok(())
    }

    /// Write a text file (JSON) into the output directory.
    pub fn write(&mut self, ctx: &Ctx, file: &str, text: &str) -> Result<(), String> {
        let path = ctx.out.join(file);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        self.summary.data_files.push(file.to_string());
        Ok(())
    }

    fn absorb(&mut self, other: Part) {
        let s = other.summary;
        self.summary.comparisons.extend(s.comparisons);
        self.summary.trends.extend(s.trends);
        self.summary.missing.extend(s.missing);
        self.summary.data_files.extend(s.data_files);
        self.summary.notes.extend(s.notes);
        self.summary.timing_s.extend(s.timing_s);
        self.summary.integrator.extend(s.integrator);
        self.summary.caveats.extend(s.caveats);
        self.summary.conventions.extend(s.conventions);
        self.figures.extend(other.figures);
    }
}

type Study = (&'static str, fn(&Ctx) -> Result<Part, String>);

fn main() {
    if let Err(e) = run() {
        eprintln!("reproduce: error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let t0 = Instant::now();
    let out = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out"));
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    plot::register_font()?;
    let ctx = Ctx {
        out: out.clone(),
        reference: Reference::embedded()?,
    };
    let studies: Vec<Study> = vec![
        ("static planar model", statics_study::run),
        ("normal-gait inputs and Fourier fits", inputs::run),
        ("forward dynamics, thesis set-up", forward_study::run_thesis),
        (
            "forward dynamics, projected hip moment",
            forward_study::run_projected,
        ),
        (
            "forward dynamics, subject's timing",
            forward_study::run_subject_timing,
        ),
        (
            "forward dynamics, ID-baseline torques",
            forward_study::run_id_baseline,
        ),
        (
            "inverse dynamics, subject's timing",
            inverse_study::run_data_timing,
        ),
        (
            "inverse dynamics, thesis timing",
            inverse_study::run_thesis_timing,
        ),
        ("swing-leg double pendulum (chapter 1)", swing_study::run),
    ];
    let n = studies.len();
    eprintln!("reproduce: {n} studies → {}", out.display());
    let done = std::sync::atomic::AtomicUsize::new(0);
    let parts: Vec<Result<Part, String>> = studies
        .par_iter()
        .map(|(name, f)| {
            let t = Instant::now();
            let r = f(&ctx).map(|mut p| {
                p.summary
                    .timing_s
                    .push((format!("study: {name}"), t.elapsed().as_secs_f64()));
                p
            });
            let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            eprintln!(
                "  [{k}/{n}] {name}: {} ({:.3} s)",
                if r.is_ok() { "done" } else { "FAILED" },
                t.elapsed().as_secs_f64()
            );
            r.map_err(|e| format!("{name}: {e}"))
        })
        .collect();
    let mut all = Part::default();
    for p in parts {
        all.absorb(p?);
    }
    timing_convention(&mut all.summary);
    fill_uncomputed(&ctx.reference, &mut all.summary)?;
    all.summary.missing(
        "drawings",
        "4.4, 4.8, 4.16, 4.19",
        "free-body diagrams and sketches: nothing to compute (the static model of fig. 4.19 is fig. 4.20's)",
    );
    all.summary.missing(
        "the thesis code's own arithmetic",
        "FD kinematics figures; all ID figures",
        "the studies use corrected physics; the code's own arithmetic (gait::forward::CodeQuirks::thesis_code) is run only for the \
         four FD work sweeps (figs. 4.3, 4.7, 4.13, 4.15, second curve) and the code's 1.5·m N crutch load only for the ID dots of \
         fig. 4.20. The ID code's work-sum quirks (Q7, Q9–Q11) are not offered by the library",
    );
    let t_fig = Instant::now();
    let figures = std::mem::take(&mut all.figures);
    let nf = figures.len();
    eprintln!("reproduce: rendering {nf} figures (SVG + PNG)");
    let drawn = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<Result<(), String>> = figures
        .par_iter()
        .map(|(f, _)| {
            let r = f.render(&out);
            let k = drawn.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            eprint!("\r  figures {k}/{nf}");
            r
        })
        .collect();
    eprintln!();
    for r in results {
        r?;
    }
    for (f, thesis) in &figures {
        all.summary.figure(&f.name, thesis, &f.title);
    }
    all.summary
        .timing_s
        .push(("render figures".into(), t_fig.elapsed().as_secs_f64()));
    all.summary.timing_s.push((
        format!("total (threads: {})", rayon::current_num_threads()),
        t0.elapsed().as_secs_f64(),
    ));
    all.summary.write(&out)?;
    eprintln!(
        "reproduce: wrote {nf} figures, {} data files, summary.md/json in {} ({:.2} s)",
        all.summary.data_files.len(),
        display(&out),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The timing convention (the thesis's 1 s cycle plays the 1.2317 s stride 1.23× faster), with
/// its effect read from the two timings' own results.
fn timing_convention(s: &mut Summary) {
    let find = |id: &str, study: &str| {
        s.comparisons
            .iter()
            .find(|c| c.id == id && c.study == study)
            .and_then(|c| c.ours)
    };
    let id_thesis = find(
        "ch5_crutch_load_vertical",
        "Inverse dynamics, 10 DOF, thesis timing (1 s cycle)",
    );
    let id_subject = find(
        "ch5_crutch_load_vertical",
        "Inverse dynamics, 10 DOF, subject's timing (§4.2, App. B)",
    );
    let fd_thesis = find(
        "fig4_2_obliquity_range_ratio",
        forward_study::study_name(forward_study::FdMode::Thesis),
    );
    let fd_subject = find(
        "fig4_2_obliquity_range_ratio",
        forward_study::study_name(forward_study::FdMode::SubjectTiming),
    );
    let f = |v: Option<f64>, scale: f64| v.map_or("–".into(), |x| format!("{:.2}", scale * x));
    s.conventions.push(summary::Convention {
        choice: "timing: the thesis's 1 s cycle (single support 0.4 s), which plays the 1.2317 s stride 1.23× faster".into(),
        alternative: "the stride's own events (1.2317 s cycle, single support 0.410 s; column 'subject's timing')".into(),
        effect: format!(
            "ID mean crutch load for zero abductor moment, vertical: {} → {} % BW; FD obliquity-range ratio paralysed / full: {} → {}",
            f(id_thesis, 100.0),
            f(id_subject, 100.0),
            f(fd_thesis, 1.0),
            f(fd_subject, 1.0)
        ),
    });
}

/// Every thesis *result* that no study compared is listed with an empty "ours" and the reason,
/// so the summary shows all of them.
fn fill_uncomputed(reference: &Reference, s: &mut Summary) -> Result<(), String> {
    let reasons: &[(&str, &str)] = &[
        ("s411_energy_cost_average", "the thesis's 'average' energy cost uses its CalcWork with code quirks Q7–Q10 and a step length; our stride is treadmill walking with no step length in the data"),
        ("s411_step_length_average", "the stride is treadmill walking: no step length in the data (data/README.md)"),
        ("appB_model_regen_start", "a timing read off a power curve (no number to compute); see figB_1 (hip and ankle power)"),
        ("appB_model_regen_end", "a timing read off a power curve; see figB_1"),
    ];
    let done: Vec<String> = s.comparisons.iter().map(|c| c.id.clone()).collect();
    for e in reference.entries() {
        if e.kind == "result" && !done.contains(&e.id) {
            let why = reasons
                .iter()
                .find(|(id, _)| *id == e.id)
                .map(|(_, w)| w.to_string())
                .unwrap_or_else(|| "not computed by this run".to_string());
            s.push_comparison(e, None, "Thesis results not computed", why);
        }
    }
    Ok(())
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
