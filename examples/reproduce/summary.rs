//! The summary: every number we compute beside the thesis's (from
//! `data/thesis_reference.json`, never retyped), the trends the thesis claims and whether they
//! hold in our runs, and what is not reproduced. Written as `out/summary.md` and
//! `out/summary.json`.

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// The machine-readable thesis reference, embedded so that the example runs from any directory.
static REFERENCE_JSON: &str = include_str!("../../data/thesis_reference.json");

/// One entry of `data/thesis_reference.json`.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct RefEntry {
    /// Stable identifier.
    pub id: String,
    /// Figure number.
    pub figure: String,
    /// Thesis section.
    pub section: String,
    /// What the number is.
    pub quantity: String,
    /// The number.
    pub value: f64,
    /// Its unit.
    pub unit: String,
    /// Verbatim quote.
    pub text_quote: String,
    /// Model and case.
    pub case: String,
    /// result / case / parameter / code.
    pub kind: String,
}

#[derive(Deserialize)]
struct RefFile {
    entries: Vec<RefEntry>,
}

/// Every thesis id the studies read or compare (besides [`compared_ids`]'s generated ones).
/// [`Reference::get`] refuses any other id, so this list stays complete: a study that asks for
/// an unlisted id fails at run time, and `tests/reproduce_smoke.rs` checks the list against
/// `data/thesis_reference.json` without a run.
pub const COMPARED_IDS: &[&str] = &[
    "appA_double_support_1_end",
    "appA_double_support_2_start",
    "appA_extra_pelvic_depression",
    "appA_swing_knee_power_ratio",
    "appB_ankle_work_ratio",
    "appB_work_ratio_12_5pct",
    "appB_work_ratio_25pct",
    "appB_work_ratio_no_crutch",
    "ch5_crutch_load_12deg",
    "ch5_crutch_load_vertical",
    "code_body_mass",
    "code_c1_beta2",
    "code_c1_beta4",
    "code_c3_beta_angled",
    "code_crutch_force",
    "code_crutch_force_pct_bw",
    "fig4_12_obliquity_range_ratio_25pct",
    "fig4_18_crutch_load_12deg",
    "fig4_18_crutch_load_vertical",
    "fig4_1_double_support_1_end",
    "fig4_1_double_support_2_start",
    "fig4_20_load_125",
    "fig4_20_load_250",
    "fig4_20_no_crutch_moment",
    "fig4_2_hip_rotation_range_full",
    "fig4_2_hip_rotation_range_paralysed",
    "fig4_2_obliquity_range_ratio",
    "fig4_3_work_minimum_strength",
    "fig4_5_toe_zero_velocity_time",
    "fig4_7_work_minimum_tilt",
    "s1_cane_abductor_moment_reduction",
    "s1_cane_load",
    "s1_supported_weight_fraction",
    "s411_abductor_level_full",
    "s411_abductor_level_half",
    "s411_abductor_level_paralysed",
    "s411_energy_cost_model",
    "s411_fourier_terms",
    "s411_step_length_model",
    "s411_winter_power_fraction",
    "s412_torso_tilt_12",
    "s412_torso_tilt_24",
    "s413_hip_hike_12",
    "s413_hip_hike_24",
    "s4141_angled_crutch_load",
    "s414_vertical_crutch_125",
    "s414_vertical_crutch_250",
    "s421_D1",
    "s421_D2",
    "s421_D3",
    "s421_D4",
    "s421_body_mass",
    "s421_friction_coefficient",
    "s421_slip_angle_deg",
    "s421_slip_angle_rad",
    "s42_id_crutch_angle",
];

/// [`COMPARED_IDS`] and the ids the studies build with `format!`: the C-2 sweep angles
/// `code_c2_beta1..=10` (forward study).
pub fn compared_ids() -> Vec<String> {
    let mut ids: Vec<String> = COMPARED_IDS.iter().map(|s| s.to_string()).collect();
    ids.extend((1..=10).map(|k| format!("code_c2_beta{k}")));
    ids
}

/// The thesis's numbers.
#[derive(Debug, Clone)]
pub struct Reference {
    entries: Vec<RefEntry>,
    /// [`compared_ids`].
    compared: Vec<String>,
}

impl Reference {
    /// Parse the embedded `data/thesis_reference.json`.
    pub fn embedded() -> Result<Self, String> {
        let f: RefFile = serde_json::from_str(REFERENCE_JSON)
            .map_err(|e| format!("data/thesis_reference.json: {e}"))?;
        Ok(Self {
            entries: f.entries,
            compared: compared_ids(),
        })
    }

    /// The entry `id`, which must be one of [`compared_ids`].
    pub fn get(&self, id: &str) -> Result<&RefEntry, String> {
        if !self.compared.iter().any(|c| c == id) {
            return Err(format!(
                "thesis id '{id}' is not in COMPARED_IDS (examples/reproduce/summary.rs); add it there"
            ));
        }
        self.entries
            .iter()
            .find(|e| e.id == id)
            .ok_or_else(|| format!("data/thesis_reference.json has no entry '{id}'"))
    }

    /// The value of entry `id`.
    pub fn value(&self, id: &str) -> Result<f64, String> {
        Ok(self.get(id)?.value)
    }

    /// All entries.
    pub fn entries(&self) -> &[RefEntry] {
        &self.entries
    }
}

/// One of our numbers beside the thesis's.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The thesis entry's id.
    pub id: String,
    /// Thesis figure.
    pub figure: String,
    /// What it is.
    pub quantity: String,
    /// The thesis's case.
    pub case: String,
    /// The thesis's value.
    pub thesis: f64,
    /// The thesis's unit (ours is converted to it).
    pub unit: String,
    /// Our value (None: the study that would compute it did not run).
    pub ours: Option<f64>,
    /// ours − thesis.
    pub difference: Option<f64>,
    /// (ours − thesis)/|thesis|.
    pub relative_difference: Option<f64>,
    /// How ours was obtained and why it differs.
    pub why: String,
    /// Which study produced it.
    pub study: String,
}

/// A verdict on a claim, on a stated numeric criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// The evidence meets the criterion.
    Holds,
    /// It does not (opposite, not monotonic, outside the band).
    DoesNotHold,
    /// The values are equal within the stated error: no difference.
    NoDifference,
    /// The quantity the claim is about does not exist in the runs (e.g. no such point).
    NotTestable,
}

impl Verdict {
    /// Table text.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "**yes**",
            Verdict::DoesNotHold => "**no**",
            Verdict::NoDifference => "no diff.",
            Verdict::NotTestable => "n/t",
        }
    }

    /// `Holds` if `b`, else `DoesNotHold`.
    pub fn of(b: bool) -> Self {
        if b {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        }
    }
}

/// The set-up a verdict was obtained in: a column of the summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Mode {
    /// The thesis's own set-up: 6-DOF FD with the measured moments, the thesis's timing and its
    /// code's reading of hip rotation; ID with the thesis's timing; the static model; the inputs.
    Thesis,
    /// FD as the thesis, but the hip-rotation torque projected from the whole hip moment and θ3
    /// read as the world pelvis rotation (the library's defaults).
    ProjectedHipMoment,
    /// The subject's own gait events (FD and ID).
    SubjectTiming,
    /// FD driven by the model's own ID torques along normal gait (not in the thesis).
    IdBaseline,
    /// FD with the thesis code's arithmetic (its quirks; the work sums only).
    CodeArithmetic,
}

impl Mode {
    /// Every mode, in column order.
    pub const ALL: [Mode; 5] = [
        Mode::Thesis,
        Mode::ProjectedHipMoment,
        Mode::SubjectTiming,
        Mode::IdBaseline,
        Mode::CodeArithmetic,
    ];

    /// Column header.
    pub fn header(self) -> &'static str {
        match self {
            Mode::Thesis => "thesis set-up",
            Mode::ProjectedHipMoment => "projected hip moment",
            Mode::SubjectTiming => "subject's timing",
            Mode::IdBaseline => "ID baseline",
            Mode::CodeArithmetic => "code's arithmetic",
        }
    }
}

/// A claimed trend and the verdict of one mode on it.
#[derive(Debug, Clone, Serialize)]
pub struct Trend {
    /// The claim, once per distinct claim (the row of the summary).
    pub claim: String,
    /// What the thesis says (and where).
    pub thesis_says: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The numeric criterion the evidence had to meet.
    pub criterion: String,
    /// The computed numbers behind the verdict.
    pub evidence: String,
    /// The column.
    pub mode: Mode,
    /// Which study.
    pub study: String,
}

/// Direction of a claimed trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dir {
    /// Increasing along the cases.
    Up,
    /// Decreasing along the cases.
    Down,
}

/// The verdict on "the quantity moves in direction `dir` along the ordered cases `v`": holds if
/// every step moves that way by more than `eps` (monotonic, larger than the error); no
/// difference if no step and the total change exceed `eps`; otherwise does not hold. Returns the
/// verdict and the criterion in words.
pub fn monotone(v: &[f64], dir: Dir, eps: f64) -> (Verdict, String) {
    let word = if dir == Dir::Up {
        "increase"
    } else {
        "decrease"
    };
    let crit = format!(
        "monotonic {word} over the {} cases, every step > ε = {eps:.1e}",
        v.len()
    );
    if v.len() < 2 || v.iter().any(|x| !x.is_finite()) {
        return (Verdict::NotTestable, crit);
    }
    let sgn = if dir == Dir::Up { 1.0 } else { -1.0 };
    let steps: Vec<f64> = v.windows(2).map(|w| sgn * (w[1] - w[0])).collect();
    let total = v[v.len() - 1] - v[0];
    if total.abs() <= eps && steps.iter().all(|d| d.abs() <= eps) {
        return (Verdict::NoDifference, crit);
    }
    (Verdict::of(steps.iter().all(|&d| d > eps)), crit)
}

/// A study (or figure) that this run does not reproduce, and why.
#[derive(Debug, Clone, Serialize)]
pub struct Missing {
    /// Study.
    pub study: String,
    /// Thesis figures affected.
    pub figures: String,
    /// Why.
    pub reason: String,
}

/// A figure written to `out/`.
#[derive(Debug, Clone, Serialize)]
pub struct FigureEntry {
    /// File stem (`.svg` and `.png` exist).
    pub file: String,
    /// Thesis figure it reproduces ("-" if none).
    pub thesis_figure: String,
    /// What it shows.
    pub title: String,
}

/// The integrator settings of one forward study, read from the study's own settings.
#[derive(Debug, Clone, Serialize)]
pub struct IntegratorInfo {
    /// Which study.
    pub study: String,
    /// The method.
    pub method: String,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (rad, rad/s).
    pub atol: f64,
    /// Largest step, s.
    pub max_step_s: f64,
    /// Output (dense-output sample) step, s.
    pub sample_step_s: f64,
    /// The terminal events.
    pub stop_events: String,
    /// The library's default rtol, atol, largest step (s).
    pub library_default: [f64; 3],
    /// How the tolerances were checked against the library's defaults.
    pub check: String,
    /// Largest |Δz| between this run and the rerun at the defaults, rad.
    pub check_max_abs_z_diff_rad: f64,
    /// Largest relative difference of run end, work and ψ3/θ3 ranges in that rerun.
    pub check_max_rel_diff: f64,
}

/// Everything the summary reports.
#[derive(Debug, Default, Serialize)]
pub struct Summary {
    /// Numbers beside the thesis's.
    pub comparisons: Vec<Comparison>,
    /// Trends.
    pub trends: Vec<Trend>,
    /// Not reproduced.
    pub missing: Vec<Missing>,
    /// Figures written.
    pub figures: Vec<FigureEntry>,
    /// Data files written.
    pub data_files: Vec<String>,
    /// Wall time of each stage, s.
    pub timing_s: Vec<(String, f64)>,
    /// Notes on departures from the thesis (stated once).
    pub notes: Vec<String>,
    /// Integrator settings of each forward study.
    pub integrator: Vec<IntegratorInfo>,
    /// The main caveats, shown first.
    pub caveats: Vec<String>,
    /// Convention choices that change numbers, with their effect.
    pub conventions: Vec<Convention>,
}

/// A convention choice that changes a number, and by how much.
#[derive(Debug, Clone, Serialize)]
pub struct Convention {
    /// What is chosen.
    pub choice: String,
    /// The alternative.
    pub alternative: String,
    /// The effect on the numbers (measured in this run).
    pub effect: String,
}

impl Summary {
    /// Compare `ours` with the thesis entry `id`.
    pub fn compare(
        &mut self,
        reference: &Reference,
        id: &str,
        ours: Option<f64>,
        study: &str,
        why: impl Into<String>,
    ) -> Result<(), String> {
        let e = reference.get(id)?;
        self.push_comparison(e, ours, study, why);
        Ok(())
    }

    /// Puts `ours` beside the thesis entry `e` (any entry, also one no study compares).
    pub fn push_comparison(
        &mut self,
        e: &RefEntry,
        ours: Option<f64>,
        study: &str,
        why: impl Into<String>,
    ) {
        let ours = ours.filter(|v| v.is_finite());
        let difference = ours.map(|o| o - e.value);
        let relative_difference = difference.and_then(|d| {
            if e.value.abs() > 0.0 {
                Some(d / e.value.abs())
            } else {
                None
            }
        });
        self.comparisons.push(Comparison {
            id: e.id.clone(),
            figure: e.figure.clone(),
            quantity: e.quantity.clone(),
            case: e.case.clone(),
            thesis: e.value,
            unit: e.unit.clone(),
            ours,
            difference,
            relative_difference,
            why: why.into(),
            study: study.into(),
        });
    }

    /// Record the verdict of one mode on a claim.
    #[allow(clippy::too_many_arguments)]
    pub fn trend(
        &mut self,
        claim: impl Into<String>,
        thesis_says: impl Into<String>,
        verdict: Verdict,
        criterion: impl Into<String>,
        evidence: impl Into<String>,
        mode: Mode,
        study: &str,
    ) {
        self.trends.push(Trend {
            claim: claim.into(),
            thesis_says: thesis_says.into(),
            verdict,
            criterion: criterion.into(),
            evidence: evidence.into(),
            mode,
            study: study.into(),
        });
    }

    /// Record a study not reproduced.
    pub fn missing(&mut self, study: &str, figures: &str, reason: impl Into<String>) {
        self.missing.push(Missing {
            study: study.into(),
            figures: figures.into(),
            reason: reason.into(),
        });
    }

    /// Record a figure.
    pub fn figure(&mut self, file: &str, thesis_figure: &str, title: &str) {
        self.figures.push(FigureEntry {
            file: file.into(),
            thesis_figure: thesis_figure.into(),
            title: title.into(),
        });
    }

    /// Write `summary.md` and `summary.json` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let json = serde_json::to_string_pretty(self).map_err(|e| format!("summary.json: {e}"))?;
        std::fs::write(dir.join("summary.json"), json)
            .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
        std::fs::write(dir.join("summary.md"), self.summary_markdown())
            .map_err(|e| format!("{}: {e}", dir.join("summary.md").display()))?;
        std::fs::write(dir.join("details.md"), self.markdown())
            .map_err(|e| format!("{}: {e}", dir.join("details.md").display()))?;
        Ok(())
    }

    fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# Reproduction of the thesis's studies with gait_dyn: details\n\n\
             Generated by `cargo run --release --example reproduce`; `summary.md` has the verdicts. \
             Every number in the \"ours\" column is computed by this run; every thesis number comes \
             from `data/thesis_reference.json`. See `docs/reproduce.md` for the files.\n"
        );
        if !self.missing.is_empty() {
            let _ = writeln!(s, "## Not reproduced in this run\n");
            let _ = writeln!(s, "| study | thesis figures | why |\n|---|---|---|");
            for m in &self.missing {
                let _ = writeln!(s, "| {} | {} | {} |", m.study, m.figures, cell(&m.reason));
            }
            s.push('\n');
        }
        let _ = writeln!(s, "## Claimed trends, every mode\n");
        let _ = writeln!(
            s,
            "| claim | thesis says | mode | verdict | criterion | evidence (computed) | study |\n|---|---|---|---|---|---|---|"
        );
        for t in &self.trends {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                cell(&t.claim),
                cell(&t.thesis_says),
                t.mode.header(),
                t.verdict.text(),
                cell(&t.criterion),
                cell(&t.evidence),
                t.study
            );
        }
        s.push('\n');
        if !self.conventions.is_empty() {
            let _ = writeln!(s, "## Conventions that change numbers\n");
            let _ = writeln!(s, "| choice | alternative | effect |\n|---|---|---|");
            for c in &self.conventions {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} |",
                    cell(&c.choice),
                    cell(&c.alternative),
                    cell(&c.effect)
                );
            }
            s.push('\n');
        }
        let _ = writeln!(s, "## Numbers: ours beside the thesis's\n");
        let _ = writeln!(
            s,
            "Difference = ours − thesis (relative: / |thesis|). \"–\" = not computed in this run.\n"
        );
        let mut studies: Vec<&str> = Vec::new();
        for c in &self.comparisons {
            if !studies.contains(&c.study.as_str()) {
                studies.push(&c.study);
            }
        }
        for st in studies {
            let _ = writeln!(s, "### {st}\n");
            let _ = writeln!(
                s,
                "| fig. | quantity (thesis case) | thesis | ours | difference | unit | why / how |\n|---|---|---|---|---|---|---|"
            );
            for c in self.comparisons.iter().filter(|c| c.study == st) {
                let ours = c.ours.map(fmt_num).unwrap_or_else(|| "–".into());
                let diff = match (c.difference, c.relative_difference) {
                    (Some(d), Some(r)) => format!("{} ({:+.1} %)", fmt_signed(d), 100.0 * r),
                    (Some(d), None) => fmt_signed(d),
                    _ => "–".into(),
                };
                let _ = writeln!(
                    s,
                    "| {} | {} ({}) `{}` | {} | {} | {} | {} | {} |",
                    c.figure,
                    cell(&c.quantity),
                    cell(&c.case),
                    c.id,
                    fmt_num(c.thesis),
                    ours,
                    diff,
                    cell(&c.unit),
                    cell(&c.why)
                );
            }
            s.push('\n');
        }
        self.integrator_markdown(&mut s);
        if !self.notes.is_empty() {
            let _ = writeln!(s, "## Departures from the thesis\n");
            for n in &self.notes {
                let _ = writeln!(s, "- {n}");
            }
            s.push('\n');
        }
        let _ = writeln!(s, "## Figures\n");
        let _ = writeln!(
            s,
            "| file (.svg, .png) | thesis fig. | shows |\n|---|---|---|"
        );
        for f in &self.figures {
            let _ = writeln!(
                s,
                "| `{}` | {} | {} |",
                f.file,
                f.thesis_figure,
                cell(&f.title)
            );
        }
        s.push('\n');
        let _ = writeln!(s, "## Data files\n");
        for d in &self.data_files {
            let _ = writeln!(s, "- `{d}`");
        }
        s.push('\n');
        let _ = writeln!(s, "## Run time\n");
        let _ = writeln!(s, "| stage | wall time (s) |\n|---|---|");
        for (k, v) in &self.timing_s {
            let _ = writeln!(s, "| {k} | {v:.3} |");
        }
        s
    }
}

impl Summary {
    /// The forward studies' integrator and tolerances.
    fn integrator_markdown(&self, s: &mut String) {
        if self.integrator.is_empty() {
            return;
        }
        let _ = writeln!(s, "## Integrator (forward dynamics)\n");
        let _ = writeln!(
            s,
            "Read from each study's own settings (`ForwardStudy::tolerances`, `sample_dt`, `stop`) \
             and its runs' integrator reports. The tolerances are looser than the library's \
             defaults to shorten the run; the last column says how that was checked.\n"
        );
        let _ = writeln!(
            s,
            "| study | method | rtol | atol | max step (s) | sample step (s) | stop events | library default rtol / atol / max step | check against the defaults |\n|---|---|---|---|---|---|---|---|---|"
        );
        for i in &self.integrator {
            let _ = writeln!(
                s,
                "| {} | {} | {:e} | {:e} | {} | {} | {} | {:e} / {:e} / {} s | {} |",
                i.study,
                i.method,
                i.rtol,
                i.atol,
                i.max_step_s,
                i.sample_step_s,
                cell(&i.stop_events),
                i.library_default[0],
                i.library_default[1],
                i.library_default[2],
                cell(&i.check)
            );
        }
        s.push('\n');
    }
}

impl Summary {
    /// `summary.md`: caveats, one row per distinct claim with a column per mode, counts per mode,
    /// the conventions that change numbers. At most 80 lines.
    fn summary_markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# Reproduction of the thesis with gait_dyn: verdicts\n\n\
             `cargo run --release --example reproduce`. Full tables: `details.md`, `summary.json`; \
             criteria and modes: `docs/reproduce.md`.\n"
        );
        let _ = writeln!(s, "## Caveats\n");
        for c in &self.caveats {
            let _ = writeln!(s, "- {c}");
        }
        s.push('\n');
        let mut claims: Vec<&str> = Vec::new();
        for t in &self.trends {
            if !claims.contains(&t.claim.as_str()) {
                claims.push(&t.claim);
            }
        }
        let modes: Vec<Mode> = Mode::ALL
            .into_iter()
            .filter(|m| self.trends.iter().any(|t| t.mode == *m))
            .collect();
        let _ = writeln!(
            s,
            "## Verdicts (yes / no / no diff. = equal within ε / n/t = not testable)\n"
        );
        let mut head = String::from("| claim (thesis) | criterion |");
        let mut rule = String::from("|---|---|");
        for m in &modes {
            let _ = write!(head, " {} |", m.header());
            rule.push_str("---|");
        }
        let _ = writeln!(s, "{head}\n{rule}");
        for c in &claims {
            let first = self.trends.iter().find(|t| t.claim == *c);
            let crit = first.map(|t| t.criterion.as_str()).unwrap_or_default();
            let mut row = format!("| {} | {} |", cell(c), cell(crit));
            for m in &modes {
                let v = self.trends.iter().find(|t| t.claim == *c && t.mode == *m);
                let _ = write!(
                    row,
                    " {} |",
                    v.map(|t| format!("{} {}", t.verdict.text(), cell(&t.evidence)))
                        .unwrap_or_else(|| "–".into())
                );
            }
            let _ = writeln!(s, "{row}");
        }
        s.push('\n');
        let _ = writeln!(
            s,
            "## Count per mode (never pooled)\n\n| mode | yes | no | no diff. | n/t |\n|---|---|---|---|---|"
        );
        for m in &modes {
            let n = |v: Verdict| {
                self.trends
                    .iter()
                    .filter(|t| t.mode == *m && t.verdict == v)
                    .count()
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                m.header(),
                n(Verdict::Holds),
                n(Verdict::DoesNotHold),
                n(Verdict::NoDifference),
                n(Verdict::NotTestable)
            );
        }
        s.push('\n');
        if !self.conventions.is_empty() {
            let _ = writeln!(
                s,
                "## Conventions that change numbers\n\n| choice (thesis set-up) | alternative | effect |\n|---|---|---|"
            );
            for c in &self.conventions {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} |",
                    cell(&c.choice),
                    cell(&c.alternative),
                    cell(&c.effect)
                );
            }
            s.push('\n');
        }
        let total = self
            .timing_s
            .iter()
            .find(|(k, _)| k.starts_with("total"))
            .map_or(f64::NAN, |(_, v)| *v);
        let _ = writeln!(
            s,
            "{} numbers compared, {} thesis results not computed, {} studies not reproduced (details.md). Run: {total:.2} s wall.",
            self.comparisons.iter().filter(|c| c.ours.is_some()).count(),
            self.comparisons.iter().filter(|c| c.ours.is_none()).count(),
            self.missing.len()
        );
        s
    }
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// A number with about 4 significant digits.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let t = format!("{v:.digits$}");
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    } else {
        format!("{v:.3e}")
    }
}

fn fmt_signed(v: f64) -> String {
    let t = fmt_num(v);
    if v > 0.0 {
        format!("+{t}")
    } else {
        t
    }
}
