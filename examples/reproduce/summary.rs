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

/// The thesis's numbers.
#[derive(Debug, Clone)]
pub struct Reference {
    entries: Vec<RefEntry>,
}

impl Reference {
    /// Parse the embedded `data/thesis_reference.json`.
    pub fn embedded() -> Result<Self, String> {
        let f: RefFile = serde_json::from_str(REFERENCE_JSON)
            .map_err(|e| format!("data/thesis_reference.json: {e}"))?;
        Ok(Self { entries: f.entries })
    }

    /// The entry `id`.
    pub fn get(&self, id: &str) -> Result<&RefEntry, String> {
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

/// A claimed trend and whether it holds in our runs.
#[derive(Debug, Clone, Serialize)]
pub struct Trend {
    /// Short name.
    pub claim: String,
    /// What the thesis says (and where).
    pub thesis_says: String,
    /// Holds (true), does not hold (false), not computed (None).
    pub holds: Option<bool>,
    /// The computed numbers behind the verdict.
    pub evidence: String,
    /// Which study.
    pub study: String,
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

/// One trend or number of the forward studies under both timings.
#[derive(Debug, Clone, Serialize)]
pub struct TimingRow {
    /// Torque mode.
    pub mode: String,
    /// The two studies compared: thesis timing, subject's timing.
    pub studies: [String; 2],
    /// "trend" or "number".
    pub kind: String,
    /// The claim, or the thesis id and quantity.
    pub item: String,
    /// The thesis's value (numbers).
    pub thesis: Option<f64>,
    /// Verdict (trends: "yes"/"no"/"not computed") or value, thesis timing.
    pub thesis_timing: String,
    /// The same with the subject's timing.
    pub subject_timing: String,
    /// Evidence, thesis timing (trends).
    pub thesis_timing_evidence: String,
    /// Evidence, subject's timing (trends).
    pub subject_timing_evidence: String,
    /// Trends: the two verdicts differ.
    pub verdicts_differ: bool,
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
    /// The forward studies' trends and numbers under both timings.
    pub timing_comparison: Vec<TimingRow>,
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
        Ok(())
    }

    /// Record a trend.
    pub fn trend(
        &mut self,
        claim: impl Into<String>,
        thesis_says: impl Into<String>,
        holds: Option<bool>,
        evidence: impl Into<String>,
        study: &str,
    ) {
        self.trends.push(Trend {
            claim: claim.into(),
            thesis_says: thesis_says.into(),
            holds,
            evidence: evidence.into(),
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

    /// Pair the trends and numbers of study `thesis_timing` with those of `subject_timing`
    /// (same claims and ids) into `timing_comparison`.
    pub fn compare_timings(&mut self, mode: &str, thesis_timing: &str, subject_timing: &str) {
        let verdict = |t: &Trend| match t.holds {
            Some(true) => "yes",
            Some(false) => "no",
            None => "not computed",
        };
        let mut rows = Vec::new();
        for a in self.trends.iter().filter(|t| t.study == thesis_timing) {
            let b = self
                .trends
                .iter()
                .find(|b| b.study == subject_timing && b.claim == a.claim);
            rows.push(TimingRow {
                mode: mode.into(),
                studies: [thesis_timing.into(), subject_timing.into()],
                kind: "trend".into(),
                item: a.claim.clone(),
                thesis: None,
                thesis_timing: verdict(a).into(),
                subject_timing: b.map_or("not run", verdict).into(),
                thesis_timing_evidence: a.evidence.clone(),
                subject_timing_evidence: b.map(|b| b.evidence.clone()).unwrap_or_default(),
                verdicts_differ: b.is_some_and(|b| b.holds != a.holds),
            });
        }
        let num = |c: Option<&Comparison>| {
            c.and_then(|c| c.ours)
                .map(fmt_num)
                .unwrap_or_else(|| "–".into())
        };
        for a in self.comparisons.iter().filter(|c| c.study == thesis_timing) {
            let b = self
                .comparisons
                .iter()
                .find(|b| b.study == subject_timing && b.id == a.id);
            rows.push(TimingRow {
                mode: mode.into(),
                studies: [thesis_timing.into(), subject_timing.into()],
                kind: "number".into(),
                item: format!("{} (`{}`, {})", a.quantity, a.id, a.unit),
                thesis: Some(a.thesis),
                thesis_timing: num(Some(a)),
                subject_timing: num(b),
                thesis_timing_evidence: String::new(),
                subject_timing_evidence: String::new(),
                verdicts_differ: false,
            });
        }
        self.timing_comparison.extend(rows);
    }

    /// Write `summary.md` and `summary.json` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let json = serde_json::to_string_pretty(self).map_err(|e| format!("summary.json: {e}"))?;
        std::fs::write(dir.join("summary.json"), json)
            .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
        std::fs::write(dir.join("summary.md"), self.markdown())
            .map_err(|e| format!("{}: {e}", dir.join("summary.md").display()))?;
        Ok(())
    }

    fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# Reproduction of the thesis's studies with gait_dyn\n\n\
             Generated by `cargo run --release --example reproduce`. Every number in the \
             \"ours\" column is computed by this run; every thesis number comes from \
             `data/thesis_reference.json`. See `docs/reproduce.md` for the files.\n"
        );
        // Verdict counts.
        let holds = self.trends.iter().filter(|t| t.holds == Some(true)).count();
        let fails = self
            .trends
            .iter()
            .filter(|t| t.holds == Some(false))
            .count();
        let open = self.trends.iter().filter(|t| t.holds.is_none()).count();
        let _ = writeln!(
            s,
            "**Trends:** {holds} hold, {fails} do not hold, {open} not computed. \
             **Numbers:** {} compared, {} not computed. **Studies not reproduced:** {}.\n",
            self.comparisons.iter().filter(|c| c.ours.is_some()).count(),
            self.comparisons.iter().filter(|c| c.ours.is_none()).count(),
            self.missing.len()
        );
        // The trends the project singles out (issue 4), in every model that tests them.
        let headline = [
            "larger pelvic-obliquity range",
            "halves the obliquity range",
            "angled crutch needs less load",
            "work per step has a minimum",
            "cane ≈ halves",
        ];
        let _ = writeln!(s, "## Headline trends\n");
        let _ = writeln!(
            s,
            "| claim | holds? | evidence | model |\n|---|---|---|---|"
        );
        let is_headline = |claim: &str| headline.iter().any(|h| claim.contains(h));
        // The FD studies run in both timings are shown below, one column per timing.
        let paired = |study: &str| {
            self.timing_comparison
                .iter()
                .any(|r| r.studies.iter().any(|s| s == study))
        };
        for t in self
            .trends
            .iter()
            .filter(|t| is_headline(&t.claim) && !paired(&t.study))
        {
            let v = match t.holds {
                Some(true) => "**yes**",
                Some(false) => "**no**",
                None => "not computed",
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                cell(&t.claim),
                v,
                cell(&t.evidence),
                t.study
            );
        }
        s.push('\n');
        let fd: Vec<&TimingRow> = self
            .timing_comparison
            .iter()
            .filter(|r| r.kind == "trend" && is_headline(&r.item))
            .collect();
        if !fd.is_empty() {
            let _ = writeln!(
                s,
                "Forward dynamics (corrected physics), in the thesis's timing and in the subject's own \
                 (see the next section):\n\n\
                 | claim | torques | thesis timing | subject's timing |\n|---|---|---|---|"
            );
            for r in fd {
                let v = |verdict: &str, evidence: &str| {
                    let d = if r.verdicts_differ { ", differs" } else { "" };
                    format!("**{verdict}**{d}: {}", cell(evidence))
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} |",
                    cell(&r.item),
                    r.mode,
                    v(&r.thesis_timing, &r.thesis_timing_evidence),
                    v(&r.subject_timing, &r.subject_timing_evidence)
                );
            }
            s.push('\n');
        }
        self.timing_markdown(&mut s);
        if !self.missing.is_empty() {
            let _ = writeln!(s, "## Not reproduced in this run\n");
            let _ = writeln!(s, "| study | thesis figures | why |\n|---|---|---|");
            for m in &self.missing {
                let _ = writeln!(s, "| {} | {} | {} |", m.study, m.figures, cell(&m.reason));
            }
            s.push('\n');
        }
        let _ = writeln!(s, "## Claimed trends\n");
        let _ = writeln!(
            s,
            "| claim | thesis says | holds? | evidence (computed) | study |\n|---|---|---|---|---|"
        );
        for t in &self.trends {
            let v = match t.holds {
                Some(true) => "**yes**",
                Some(false) => "**no**",
                None => "not computed",
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                cell(&t.claim),
                cell(&t.thesis_says),
                v,
                cell(&t.evidence),
                t.study
            );
        }
        s.push('\n');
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
    /// The forward studies under the thesis's and the subject's timing, side by side.
    fn timing_markdown(&self, s: &mut String) {
        if self.timing_comparison.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "## Forward dynamics: thesis timing vs the subject's timing\n"
        );
        let _ = writeln!(
            s,
            "Issue 4: the thesis normalises the cycle to 1 s (stance curves at t + 0.1 s, swing at \
             t + 0.6 s, single support 0.4 s); the subject's own events are a 1.2317 s cycle with \
             single support from opposite toe-off (0.176) to opposite heel strike (0.509), 0.410 s \
             (`Timing::DataEvents`, the library's default). Every forward case runs in both \
             timings; the thesis code's own arithmetic (`CodeQuirks::thesis_code`) is run with the \
             thesis timing only, its 0.3 s work sum being tied to the 1 s cycle.\n"
        );
        let differ: Vec<&TimingRow> = self
            .timing_comparison
            .iter()
            .filter(|r| r.verdicts_differ)
            .collect();
        let trends = self
            .timing_comparison
            .iter()
            .filter(|r| r.kind == "trend")
            .count();
        if differ.is_empty() {
            let _ = writeln!(
                s,
                "**The two timings give the same verdict on all {trends} trends.**\n"
            );
        } else {
            let _ = writeln!(
                s,
                "**The timings give different verdicts on {} of {trends} trends:** {}.\n",
                differ.len(),
                differ
                    .iter()
                    .map(|r| format!(
                        "{} ({}: thesis timing {}, subject's timing {})",
                        r.item, r.mode, r.thesis_timing, r.subject_timing
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
        }
        let _ = writeln!(
            s,
            "| claim | torques | thesis timing | subject's timing | evidence, thesis timing | evidence, subject's timing |\n|---|---|---|---|---|---|"
        );
        for r in self.timing_comparison.iter().filter(|r| r.kind == "trend") {
            let mark = |v: &str| {
                if r.verdicts_differ {
                    format!("**{v}** (differs)")
                } else {
                    v.to_string()
                }
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} |",
                cell(&r.item),
                r.mode,
                mark(&r.thesis_timing),
                mark(&r.subject_timing),
                cell(&r.thesis_timing_evidence),
                cell(&r.subject_timing_evidence)
            );
        }
        s.push('\n');
        let _ = writeln!(
            s,
            "| number (thesis id, unit) | torques | thesis | ours, thesis timing | ours, subject's timing |\n|---|---|---|---|---|"
        );
        for r in self.timing_comparison.iter().filter(|r| r.kind == "number") {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                cell(&r.item),
                r.mode,
                r.thesis.map(fmt_num).unwrap_or_default(),
                r.thesis_timing,
                r.subject_timing
            );
        }
        s.push('\n');
    }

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
