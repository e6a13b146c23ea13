//! Figures: a small description of a figure (panels of line series, reference lines and the
//! thesis's values as marks) and its rendering to SVG and PNG with plotters.
//!
//! Line styles follow the thesis's convention where it has one (solid = average/normal gait,
//! dashed / dot-dashed / dotted = the model's cases); colours are added so that cases stay
//! distinguishable on screen.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Bundled font (DejaVu Sans, licence beside it), registered for bitmap text.
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Register the bundled font for PNG text (without it, text on a bitmap panics).
pub fn register_font() -> Result<(), String> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "the bundled font assets/fonts/DejaVuSans.ttf is not a valid font".to_string())
}

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dash {
    /// Continuous.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dash-dot (a chain line).
    Chain,
    /// Dots.
    Dotted,
    /// No line: markers at the points only (data samples).
    Points,
}

impl Dash {
    /// On/off lengths in pixels.
    fn pattern(self) -> &'static [f64] {
        match self {
            Dash::Solid | Dash::Points => &[],
            Dash::Dashed => &[11.0, 6.0],
            Dash::Chain => &[11.0, 4.0, 2.5, 4.0],
            Dash::Dotted => &[2.5, 4.0],
        }
    }
}

/// Colours (colour-blind-safe Okabe–Ito set, black first for the reference curve).
pub const BLACK_C: RGBColor = RGBColor(0, 0, 0);
/// Blue.
pub const BLUE_C: RGBColor = RGBColor(0, 114, 178);
/// Vermillion.
pub const RED_C: RGBColor = RGBColor(213, 94, 0);
/// Bluish green.
pub const GREEN_C: RGBColor = RGBColor(0, 158, 115);
/// Reddish purple.
pub const PURPLE_C: RGBColor = RGBColor(204, 121, 167);
/// Orange.
pub const ORANGE_C: RGBColor = RGBColor(230, 159, 0);
/// Sky blue.
pub const SKY_C: RGBColor = RGBColor(86, 180, 233);
/// Grey, for reference lines.
pub const GREY_C: RGBColor = RGBColor(120, 120, 120);

/// The palette for the model's cases, in order.
pub const CASE_COLORS: [RGBColor; 6] = [BLUE_C, RED_C, GREEN_C, PURPLE_C, ORANGE_C, SKY_C];

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Style.
    pub dash: Dash,
    /// Line width, px.
    pub width: u32,
}

impl Series {
    /// A curve from x and y slices.
    pub fn new(
        name: impl Into<String>,
        xs: &[f64],
        ys: &[f64],
        color: RGBColor,
        dash: Dash,
    ) -> Self {
        Self {
            name: name.into(),
            points: xs.iter().copied().zip(ys.iter().copied()).collect(),
            color,
            dash,
            width: 2,
        }
    }

    /// A curve from points.
    pub fn from_points(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        dash: Dash,
    ) -> Self {
        Self {
            name: name.into(),
            points,
            color,
            dash,
            width: 2,
        }
    }
}

/// A value of the thesis (or another reference) drawn as a mark with its label.
#[derive(Debug, Clone)]
pub struct Mark {
    /// Legend text, e.g. "thesis: 0.71 N·m/kg".
    pub label: String,
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
}

/// A horizontal or vertical reference line.
#[derive(Debug, Clone)]
pub struct RefLine {
    /// Legend text.
    pub label: String,
    /// Position (y for horizontal, x for vertical lines).
    pub at: f64,
    /// Colour.
    pub color: RGBColor,
}

/// A shaded x-interval (e.g. double support).
#[derive(Debug, Clone)]
pub struct Band {
    /// Legend text.
    pub label: String,
    /// Start.
    pub x0: f64,
    /// End.
    pub x1: f64,
}

/// One chart.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// The thesis's values.
    pub marks: Vec<Mark>,
    /// Horizontal reference lines.
    pub hlines: Vec<RefLine>,
    /// Vertical reference lines.
    pub vlines: Vec<RefLine>,
    /// Shaded x-intervals.
    pub bands: Vec<Band>,
    /// Fixed x range (else from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (else from the data).
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    /// An empty panel.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            marks: Vec::new(),
            hlines: Vec::new(),
            vlines: Vec::new(),
            bands: Vec::new(),
            x_range: None,
            y_range: None,
        }
    }

    /// Add a curve.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Add a thesis mark.
    pub fn mark(mut self, label: impl Into<String>, x: f64, y: f64) -> Self {
        self.marks.push(Mark {
            label: label.into(),
            x,
            y,
        });
        self
    }

    /// Add a horizontal line.
    pub fn hline(mut self, label: impl Into<String>, y: f64, color: RGBColor) -> Self {
        self.hlines.push(RefLine {
            label: label.into(),
            at: y,
            color,
        });
        self
    }

    /// Add a vertical line.
    pub fn vline(mut self, label: impl Into<String>, x: f64, color: RGBColor) -> Self {
        self.vlines.push(RefLine {
            label: label.into(),
            at: x,
            color,
        });
        self
    }

    /// Add a shaded band.
    pub fn band(mut self, label: impl Into<String>, x0: f64, x1: f64) -> Self {
        self.bands.push(Band {
            label: label.into(),
            x0,
            x1,
        });
        self
    }

    /// Fix the x range.
    pub fn x_range(mut self, a: f64, b: f64) -> Self {
        self.x_range = Some((a, b));
        self
    }

    /// Fix the y range.
    pub fn y_range(mut self, a: f64, b: f64) -> Self {
        self.y_range = Some((a, b));
        self
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut xs: Vec<f64> = Vec::new();
        let mut ys: Vec<f64> = Vec::new();
        for s in &self.series {
            for &(x, y) in &s.points {
                if x.is_finite() && y.is_finite() {
                    xs.push(x);
                    ys.push(y);
                }
            }
        }
        for m in &self.marks {
            xs.push(m.x);
            ys.push(m.y);
        }
        for h in &self.hlines {
            ys.push(h.at);
        }
        for v in &self.vlines {
            xs.push(v.at);
        }
        let span = |v: &[f64], pad: f64| -> (f64, f64) {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !lo.is_finite() || !hi.is_finite() {
                return (0.0, 1.0);
            }
            let d = hi - lo;
            let d = if d > 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
                d
            } else {
                1e-3 + 0.1 * lo.abs()
            };
            (lo - pad * d, hi + pad * d)
        };
        let x = self.x_range.unwrap_or_else(|| span(&xs, 0.02));
        // The legend is drawn under the chart, so the data get the whole range.
        let y = self.y_range.unwrap_or_else(|| span(&ys, 0.06));
        (x, y)
    }
}

/// A figure: one or more panels under a title, with an optional note line.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem (no extension).
    pub name: String,
    /// Figure title.
    pub title: String,
    /// Panels, laid out in a grid of `columns` columns.
    pub panels: Vec<Panel>,
    /// Columns of the grid.
    pub columns: usize,
    /// Note under the figure (what the thesis says, what differs).
    pub note: Option<String>,
}

impl Figure {
    /// A figure with panels side by side (up to 3 a row).
    pub fn new(name: impl Into<String>, title: impl Into<String>, panels: Vec<Panel>) -> Self {
        let columns = panels.len().clamp(1, 3);
        Self {
            name: name.into(),
            title: title.into(),
            panels,
            columns,
            note: None,
        }
    }

    /// Set the note.
    pub fn note(mut self, n: impl Into<String>) -> Self {
        self.note = Some(n.into());
        self
    }

    /// Apply `f` to panel `i` (if there is one).
    pub fn tap_panel_at(mut self, i: usize, f: impl FnOnce(&mut Panel)) -> Self {
        if let Some(p) = self.panels.get_mut(i) {
            f(p);
        }
        self
    }

    /// Set the grid columns.
    pub fn columns(mut self, c: usize) -> Self {
        self.columns = c.max(1);
        self
    }

    fn size(&self) -> (u32, u32) {
        let cols = self.columns.min(self.panels.len().max(1)) as u32;
        let rows = self.panels.len().div_ceil(self.columns.max(1)).max(1) as u32;
        let w = match cols {
            1 => 900,
            2 => 1400,
            _ => 480 * cols,
        };
        let h = 30
            * wrap(
                &self.title,
                ((w as f64 - 30.0) / (0.58 * 22.0)).max(20.0) as usize,
            )
            .len() as u32
            + 40
            + rows * if cols == 1 { 600 } else { 520 }
            + 22 * self.note_lines(w).len() as u32
            + 12;
        (w, h)
    }

    /// The note, wrapped to the figure width (about 7.1 px per character at 14 px).
    fn note_lines(&self, width: u32) -> Vec<String> {
        let Some(note) = &self.note else {
            return Vec::new();
        };
        wrap(note, ((width as f64 - 40.0) / 7.1).max(40.0) as usize)
    }
}

/// Words of `text` in lines of at most `max` characters.
fn wrap(text: &str, max: usize) -> Vec<String> {
    {
        let note = text;
        let mut lines = Vec::new();
        let mut cur = String::new();
        for word in note.split_whitespace() {
            if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > max {
                lines.push(std::mem::take(&mut cur));
            }
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
        if !cur.is_empty() {
            lines.push(cur);
        }
        lines
    }
}

impl Figure {
    /// Write `<name>.svg` and `<name>.png` into `dir`.
    pub fn render(&self, dir: &Path) -> Result<(), String> {
        let size = self.size();
        let svg = dir.join(format!("{}.svg", self.name));
        let png = dir.join(format!("{}.png", self.name));
        {
            let root = SVGBackend::new(&svg, size).into_drawing_area();
            draw_figure(&root, self, size).map_err(|e| format!("{}: {e}", svg.display()))?;
        }
        let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            draw_figure(&root, self, size).map_err(|e| format!("{}: {e}", png.display()))?;
        }
        write_png(&png, size, &rgb)
    }
}

/// Writes an RGB buffer as PNG with fast settings (one filter, fast deflate): the figures are
/// mostly flat colour, and the default adaptive filtering was a tenth of the run's CPU.
pub fn write_png(path: &Path, size: (u32, u32), rgb: &[u8]) -> Result<(), String> {
    let e = |x: String| format!("{}: {x}", path.display());
    let file = std::fs::File::create(path).map_err(|x| e(x.to_string()))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::FilterType::Sub);
    enc.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut w = enc.write_header().map_err(|x| e(x.to_string()))?;
    w.write_image_data(rgb).map_err(|x| e(x.to_string()))
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    size: (u32, u32),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    // The title keeps its size (never below the panels' 16 px captions) and wraps instead.
    let per_line = ((size.0 as f64 - 30.0) / (0.58 * 22.0)).max(20.0) as usize;
    let title_lines = wrap(&fig.title, per_line);
    let th = 30 * title_lines.len() as u32 + 10;
    let (head, titled) = root.split_vertically(th);
    for (i, l) in title_lines.iter().enumerate() {
        head.draw_text(
            l,
            &("sans-serif", 22).into_font().color(&BLACK),
            (15, 8 + 30 * i as i32),
        )
        .map_err(err)?;
    }
    let lines = fig.note_lines(size.0);
    let body = if !lines.is_empty() {
        let h = 22 * lines.len() as u32 + 12;
        let (top, bottom) = titled.split_vertically(titled.dim_in_pixel().1.saturating_sub(h));
        for (i, line) in lines.iter().enumerate() {
            bottom
                .draw_text(
                    line,
                    &("sans-serif", 14).into_font().color(&RGBColor(60, 60, 60)),
                    (20, 6 + 22 * i as i32),
                )
                .map_err(err)?;
        }
        top
    } else {
        titled
    };
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = body.split_evenly((rows, cols));
    let panel_px = (size.0 / cols as u32, size.1 / rows as u32);
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        draw_panel(area, panel, panel_px)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Split a polyline into dash pieces, with the pattern lengths in pixels: the data→pixel scales
/// `sx`, `sy` are approximate (from the panel size), which is enough for even dashes.
fn dash_pieces(points: &[(f64, f64)], pattern: &[f64], sx: f64, sy: f64) -> Vec<Vec<(f64, f64)>> {
    if pattern.is_empty() || points.len() < 2 {
        return vec![points.to_vec()];
    }
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = vec![points[0]];
    let mut k = 0usize; // pattern index: even = on, odd = off
    let mut left = pattern[0];
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (((b.0 - a.0) * sx).powi(2) + ((b.1 - a.1) * sy).powi(2)).sqrt();
        if !len.is_finite() {
            continue;
        }
        let mut pos = 0.0;
        while len - pos > left {
            pos += left;
            let f = pos / len;
            let p = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
            if k.is_multiple_of(2) {
                cur.push(p);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![p];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - pos;
        if k.is_multiple_of(2) {
            cur.push(b);
        }
    }
    if k.is_multiple_of(2) && cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    px: (u32, u32),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = p.ranges();
    // The area's real size (the grid cell under the title, above the note).
    let _ = px;
    let px = area.dim_in_pixel();
    // The legend goes in a strip under the chart, never over the data.
    let entries = legend_entries(p);
    let legend_cols = if px.0 >= 600 { 2 } else { 1 };
    let legend_h = legend_layout(&entries, legend_cols, px.0).1 as u32 + 8;
    let (chart_area, legend_area) = area.split_vertically(px.1.saturating_sub(legend_h));
    draw_legend(&legend_area, &entries, legend_cols, px.0)?;
    let px = (px.0, px.1.saturating_sub(legend_h));
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(&p.title, ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .axis_desc_style(("sans-serif", 16))
        .label_style(("sans-serif", 13))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v, x1 - x0))
        .y_label_formatter(&|v| tick(*v, y1 - y0))
        .draw()
        .map_err(err)?;
    // Approximate pixel scales of the plotting area, for the dash patterns.
    let w = (px.0 as f64 - 78.0 - 24.0).max(50.0);
    let h = (px.1 as f64 - 48.0 - 60.0).max(50.0);
    let sx = w / (x1 - x0);
    let sy = h / (y1 - y0);

    for b in &p.bands {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(b.x0.max(x0), y0), (b.x1.min(x1), y1)],
                RGBColor(200, 200, 200).mix(0.35).filled(),
            )))
            .map_err(err)?
            .label(b.label.as_str())
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 6), (x + 20, y + 6)],
                    RGBColor(200, 200, 200).filled(),
                )
            });
    }
    for r in &p.hlines {
        let c = r.color;
        let pieces = dash_pieces(&[(x0, r.at), (x1, r.at)], &[6.0, 5.0], sx, sy);
        let mut first = true;
        for piece in pieces {
            let s = chart
                .draw_series(LineSeries::new(piece, c.stroke_width(1)))
                .map_err(err)?;
            if first {
                s.label(r.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(1))
                });
                first = false;
            }
        }
    }
    for r in &p.vlines {
        let c = r.color;
        let pieces = dash_pieces(&[(r.at, y0), (r.at, y1)], &[6.0, 5.0], sx, sy);
        let mut first = true;
        for piece in pieces {
            let s = chart
                .draw_series(LineSeries::new(piece, c.stroke_width(1)))
                .map_err(err)?;
            if first {
                s.label(r.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x + 10, y - 7), (x + 10, y + 7)], c.stroke_width(1))
                });
                first = false;
            }
        }
    }
    for (si, s) in p.series.iter().enumerate() {
        let c = s.color;
        let wd = s.width;
        if s.dash != Dash::Points {
            // Markers, offset per series so that coinciding curves still show every marker.
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let stride = (pts.len() / 7).max(1);
            let off = (si * stride / 3) % stride;
            for &pt in pts.iter().skip(off).step_by(stride) {
                draw_marker(chart.plotting_area(), pt, si, c)?;
            }
        }
        if s.dash == Dash::Points {
            // Each point series its own marker shape, so that coinciding dots stay apart.
            for &pt in s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
            {
                draw_marker(chart.plotting_area(), pt, si, c)?;
            }
            continue;
        }
        // NaN breaks the line (a run that stopped early leaves no gap filled in).
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &pt in &s.points {
            if pt.0.is_finite() && pt.1.is_finite() {
                if let Some(last) = segments.last_mut() {
                    last.push(pt);
                }
            } else if segments.last().is_some_and(|l| !l.is_empty()) {
                segments.push(Vec::new());
            }
        }
        let pattern = s.dash.pattern();
        let mut first = true;
        for seg in segments.iter().filter(|s| !s.is_empty()) {
            for piece in dash_pieces(seg, pattern, sx, sy) {
                let drawn = chart
                    .draw_series(LineSeries::new(piece, c.stroke_width(wd)))
                    .map_err(err)?;
                if first {
                    let pat = pattern.to_vec();
                    let sg = legend_segments(&pat);
                    let st = c.stroke_width(wd);
                    drawn.label(s.name.as_str()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(sg[0].0, 0), (sg[0].1, 0)], st)
                            + PathElement::new(vec![(sg[1].0, 0), (sg[1].1, 0)], st)
                            + PathElement::new(vec![(sg[2].0, 0), (sg[2].1, 0)], st)
                    });
                    first = false;
                }
            }
        }
    }
    for (mi, m) in p.marks.iter().enumerate() {
        let px = chart.backend_coord(&(m.x, m.y));
        let root = chart.plotting_area().strip_coord_spec();
        let (ox, oy) = chart.plotting_area().get_base_pixel();
        mark_symbol_at(&root, (px.0 - ox, px.1 - oy), mi)?;
    }
    Ok(())
}

/// A tick label: digits enough for the axis span, trailing zeros dropped, never "-0".
fn tick(v: f64, span: f64) -> String {
    let prec = (2 - span.abs().max(1e-12).log10().floor() as i32).clamp(0, 6) as usize;
    let t = format!("{v:.prec$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" {
        "0".into()
    } else {
        t
    }
}

/// Three pieces (pixel offsets along a 24 px legend sample) that look like the dash pattern.
fn legend_segments(pattern: &[f64]) -> [(i32, i32); 3] {
    match pattern.len() {
        0 => [(0, 8), (8, 16), (16, 24)],
        2 if pattern[0] > 5.0 => [(0, 9), (15, 24), (15, 24)],
        2 => [(0, 2), (10, 12), (20, 22)],
        _ => [(0, 8), (11, 13), (16, 24)],
    }
}

type Area<DB> = DrawingArea<
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// A series marker at data point `pt`: circle, triangle, square, diamond, cross by `i`.
fn draw_marker<DB: DrawingBackend>(
    a: &Area<DB>,
    pt: (f64, f64),
    i: usize,
    c: RGBColor,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let st = c.stroke_width(2);
    let e = EmptyElement::at(pt);
    match i % 5 {
        0 => a.draw(&(e + Circle::new((0, 0), 4, st))),
        1 => a.draw(&(e + TriangleMarker::new((0, 0), 5, st))),
        2 => a.draw(&(e + Rectangle::new([(-4, -4), (4, 4)], st))),
        3 => a.draw(&(e + PathElement::new(vec![(0, -5), (5, 0), (0, 5), (-5, 0), (0, -5)], st))),
        _ => a.draw(&(e + Cross::new((0, 0), 4, st))),
    }
    .map_err(err)
}

/// Pixel version of [`draw_marker`] for the legend.
fn draw_marker_px<DB: DrawingBackend>(
    a: &DrawingArea<DB, Shift>,
    pt: (i32, i32),
    i: usize,
    c: RGBColor,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let st = c.stroke_width(2);
    let e = EmptyElement::at(pt);
    match i % 5 {
        0 => a.draw(&(e + Circle::new((0, 0), 4, st))),
        1 => a.draw(&(e + TriangleMarker::new((0, 0), 5, st))),
        2 => a.draw(&(e + Rectangle::new([(-4, -4), (4, 4)], st))),
        3 => a.draw(&(e + PathElement::new(vec![(0, -5), (5, 0), (0, 5), (-5, 0), (0, -5)], st))),
        _ => a.draw(&(e + Cross::new((0, 0), 4, st))),
    }
    .map_err(err)
}

/// The thesis's values: ✕ in a circle, then a filled triangle, a filled square, … by index.
fn mark_symbol_at<DB: DrawingBackend>(
    a: &DrawingArea<DB, Shift>,
    pt: (i32, i32),
    i: usize,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = EmptyElement::at(pt);
    match i % 3 {
        0 => a.draw(
            &(e + Cross::new((0, 0), 6, BLACK.stroke_width(3))
                + Circle::new((0, 0), 9, BLACK.stroke_width(1))),
        ),
        1 => a.draw(&(e + TriangleMarker::new((0, 0), 8, BLACK.filled()))),
        _ => a.draw(&(e + Rectangle::new([(-6, -6), (6, 6)], BLACK.filled()))),
    }
    .map_err(err)
}

/// One legend line.
enum Entry {
    Band(String),
    Line(String, RGBColor, Vec<f64>, u32, Option<usize>),
    Points(String, RGBColor, usize),
    Mark(String, usize),
}

fn legend_entries(p: &Panel) -> Vec<Entry> {
    let mut v = Vec::new();
    for b in &p.bands {
        v.push(Entry::Band(b.label.clone()));
    }
    for r in p.hlines.iter().chain(&p.vlines) {
        v.push(Entry::Line(
            r.label.clone(),
            r.color,
            vec![6.0, 5.0],
            1,
            None,
        ));
    }
    for (i, s) in p.series.iter().enumerate() {
        v.push(if s.dash == Dash::Points {
            Entry::Points(s.name.clone(), s.color, i)
        } else {
            Entry::Line(
                s.name.clone(),
                s.color,
                s.dash.pattern().to_vec(),
                s.width,
                Some(i),
            )
        });
    }
    for (i, m) in p.marks.iter().enumerate() {
        v.push(Entry::Mark(m.label.clone(), i));
    }
    v
}

/// Legend rows: each label wrapped (never cut) to its column; returns the per-entry line lists
/// with the y of each entry's first line, and the total height in pixels.
fn legend_layout(entries: &[Entry], cols: usize, width: u32) -> (Vec<(Vec<String>, i32)>, i32) {
    let colw = (width as i32 - 90) / cols as i32;
    let max_chars = ((colw - 50) as f64 / 6.6).max(10.0) as usize;
    let mut out = Vec::with_capacity(entries.len());
    let mut y = 10;
    for row in entries.chunks(cols) {
        let mut tallest = 1;
        for e in row {
            let label = match e {
                Entry::Band(l) | Entry::Line(l, ..) | Entry::Points(l, ..) | Entry::Mark(l, _) => l,
            };
            let lines = wrap(label, max_chars);
            tallest = tallest.max(lines.len());
            out.push((lines, y));
        }
        y += 17 * tallest as i32 + 4;
    }
    (out, y - 10)
}

fn draw_legend<DB: DrawingBackend>(
    a: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    cols: usize,
    width: u32,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let colw = (width as i32 - 90) / cols as i32;
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    let (layout, _) = legend_layout(entries, cols, width);
    for (k, (e, (lines, y))) in entries.iter().zip(&layout).enumerate() {
        let x = 80 + colw * (k % cols) as i32;
        let y = *y;
        match e {
            Entry::Band(_) => {
                a.draw(&Rectangle::new(
                    [(x, y - 6), (x + 30, y + 6)],
                    RGBColor(200, 200, 200).filled(),
                ))
                .map_err(err)?;
            }
            Entry::Line(_, c, pat, w, m) => {
                let pieces = dash_pieces(&[(0.0, 0.0), (34.0, 0.0)], pat, 1.0, 1.0);
                for piece in pieces {
                    let pts: Vec<(i32, i32)> = piece.iter().map(|p| (x + p.0 as i32, y)).collect();
                    a.draw(&PathElement::new(pts, c.stroke_width(*w)))
                        .map_err(err)?;
                }
                if let Some(i) = m {
                    draw_marker_px(a, (x + 17, y), *i, *c)?;
                }
            }
            Entry::Points(_, c, i) => draw_marker_px(a, (x + 17, y), *i, *c)?,
            Entry::Mark(_, i) => mark_symbol_at(a, (x + 17, y), *i)?,
        }
        for (i, line) in lines.iter().enumerate() {
            a.draw_text(line, &font, (x + 42, y - 7 + 17 * i as i32))
                .map_err(err)?;
        }
    }
    Ok(())
}
