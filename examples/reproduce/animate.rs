//! The skeleton in motion: animated GIFs of the headline runs, frontal and sagittal views side
//! by side, the crutch force as an arrow at the shoulder, the pelvis line against the level.

use gait_dyn::algorithms::forward_kinematics;
use gait_dyn::gait::coordinates::SwingLegReading;
use gait_dyn::gait::forward::{ForwardRun, ThesisMap};
use gait_dyn::gait::skeleton::SkeletonParameters;
use plotters::prelude::*;
use std::path::Path;

/// Landmarks drawn, in chain order: stance ankle, knee, hip; swing hip, knee, toe; shoulder.
const FRAMES: [&str; 7] = [
    "stance_shank",
    "stance_thigh",
    "pelvis",
    "swing_thigh",
    "swing_shank",
    "swing_toe",
    "shoulder",
];

/// One animation: a title and, per frame, the joint coordinates and the crutch force (N).
pub struct Clip {
    /// File stem under `animations/`.
    pub name: String,
    /// Caption.
    pub title: String,
    /// Per frame: time (s), q, obliquity ψ3 (rad).
    pub frames: Vec<(f64, Vec<f64>, f64)>,
    /// Crutch force at the shoulder (world), N.
    pub crutch: Option<[f64; 3]>,
}

impl Clip {
    /// Every `step`-th sample of a run.
    pub fn from_run(name: &str, title: &str, r: &ForwardRun, step: usize) -> Self {
        Self {
            name: name.into(),
            title: title.into(),
            frames: r
                .samples
                .iter()
                .step_by(step.max(1))
                .map(|s| (s.t, s.q.clone(), s.z[3]))
                .collect(),
            crutch: r.crutch_force_n,
        }
    }
}

/// Frame size, px.
const SIZE: (u32, u32) = (560, 300);
/// Delay between frames, in GIF centiseconds (120 ms).
const DELAY_CS: u16 = 12;

/// Writes `dir/animations/<name>.gif` (and a PNG still of the middle frame) for each clip, the
/// clips in parallel. Frames are drawn into an RGB buffer and mapped onto one fixed palette
/// (the drawing's colours and their blends toward white, for antialiased edges and text,
/// plus a colour cube for anything else) through a lookup table, instead of a NeuQuant
/// palette trained per frame: the encoding is the cheap part of the run.
pub fn write(dir: &Path, clips: &[Clip]) -> Result<Vec<String>, String> {
    use rayon::prelude::*;
    let out = dir.join("animations");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let map = ThesisMap::new(
        &SkeletonParameters::thesis(),
        SwingLegReading::SagittalSwingLeg,
    )
    .map_err(|e| e.to_string())?;
    let model = map.model();
    let ids = FRAMES
        .iter()
        .map(|n| model.frame_id(n).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let palette = Palette::new();
    clips
        .par_iter()
        .map(|c| write_clip(&out, model, &ids, &palette, c))
        .collect()
}

fn write_clip(
    out: &Path,
    model: &gait_dyn::model::Model,
    ids: &[gait_dyn::model::FrameId],
    palette: &Palette,
    c: &Clip,
) -> Result<String, String> {
    let path = out.join(format!("{}.gif", c.name));
    let e = |x: String| format!("{}: {x}", path.display());
    let file = std::fs::File::create(&path).map_err(|x| e(x.to_string()))?;
    let mut enc = gif::Encoder::new(
        std::io::BufWriter::new(file),
        SIZE.0 as u16,
        SIZE.1 as u16,
        &palette.rgb,
    )
    .map_err(|x| e(x.to_string()))?;
    enc.set_repeat(gif::Repeat::Infinite)
        .map_err(|x| e(x.to_string()))?;
    let mut data = model.data();
    let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    let mut lut = vec![u16::MAX; 1 << 15];
    let mut idx = vec![0u8; (SIZE.0 * SIZE.1) as usize];
    let mid = c.frames.len() / 2;
    for (k, (t, q, psi3)) in c.frames.iter().enumerate() {
        forward_kinematics(model, &mut data, q).map_err(|x| e(x.to_string()))?;
        let p = ids
            .iter()
            .map(|&f| {
                let v = data
                    .frame_position(f)
                    .ok_or_else(|| e(format!("no frame #{}", f.0)))?;
                Ok([v.x, v.y, v.z])
            })
            .collect::<Result<Vec<[f64; 3]>, String>>()?;
        {
            let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
            draw_frame(&root, c, *t, *psi3, &p).map_err(e)?;
            root.present().map_err(|x| e(x.to_string()))?;
        }
        if k == mid {
            // A still of the middle frame, for documents and reviews.
            crate::plot::write_png(&out.join(format!("{}.png", c.name)), SIZE, &rgb)?;
        }
        for (i, px) in rgb.chunks_exact(3).enumerate() {
            idx[i] = palette.index(&mut lut, [px[0], px[1], px[2]]);
        }
        let mut frame = gif::Frame::from_indexed_pixels(SIZE.0 as u16, SIZE.1 as u16, &idx, None);
        frame.delay = DELAY_CS;
        enc.write_frame(&frame).map_err(|x| e(x.to_string()))?;
    }
    Ok(format!("animations/{}.gif", c.name))
}

/// The animations' fixed palette (≤ 256 colours).
struct Palette {
    /// r, g, b per entry.
    rgb: Vec<u8>,
}

impl Palette {
    /// The colours the frames draw with, each in 24 steps toward white, and a 4×4×4 cube.
    fn new() -> Self {
        let base: [[u8; 3]; 7] = [
            [0, 0, 0],
            [0, 114, 178],
            [213, 94, 0],
            [0, 158, 115],
            [90, 90, 90],
            [120, 120, 120],
            [170, 170, 170],
        ];
        let mut rgb = Vec::with_capacity(3 * 256);
        for c in base {
            for k in 0..24u32 {
                for ch in c {
                    let v = ch as u32 + (255 - ch as u32) * k / 23;
                    rgb.push(v as u8);
                }
            }
        }
        for r in 0..4u32 {
            for g in 0..4u32 {
                for b in 0..4u32 {
                    rgb.extend([r, g, b].map(|v| (v * 85) as u8));
                }
            }
        }
        Palette { rgb }
    }

    /// Nearest palette entry of a colour, cached by its 15-bit RGB.
    fn index(&self, lut: &mut [u16], c: [u8; 3]) -> u8 {
        let key = ((c[0] as usize >> 3) << 10) | ((c[1] as usize >> 3) << 5) | (c[2] as usize >> 3);
        if lut[key] == u16::MAX {
            let d = |e: &[u8]| -> i32 { (0..3).map(|k| (e[k] as i32 - c[k] as i32).pow(2)).sum() };
            let best = self
                .rgb
                .chunks_exact(3)
                .enumerate()
                .min_by_key(|(_, e)| d(e))
                .map_or(0, |(i, _)| i);
            lut[key] = best as u16;
        }
        lut[key] as u8
    }
}

/// Draws one frame: the title line, the frontal and the sagittal view.
fn draw_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    c: &Clip,
    t: f64,
    psi3: f64,
    p: &[[f64; 3]],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: String| x;
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    root.draw_text(
        &format!(
            "{} — t = {t:.2} s, pelvic obliquity ψ3 = {:+.1}°",
            c.title,
            psi3.to_degrees()
        ),
        &("sans-serif", 13).into_font().color(&BLACK),
        (8, 6),
    )
    .map_err(|x| e(x.to_string()))?;
    let body = root.margin(22, 0, 0, 0);
    let (l, r) = body.split_horizontally(280);
    for (area, view, xr) in [
        (&l, "frontal (y)", (-0.45, 0.65)),
        (&r, "sagittal (x)", (-0.55, 0.55)),
    ] {
        let frontal = view.starts_with("frontal");
        let mut ch = ChartBuilder::on(area)
            .caption(view, ("sans-serif", 12))
            .margin(6)
            .build_cartesian_2d(xr.0..xr.1, -0.05..1.55)
            .map_err(|x| e(x.to_string()))?;
        let h = |k: usize| (if frontal { p[k][1] } else { p[k][0] }, p[k][2]);
        ch.draw_series(std::iter::once(PathElement::new(
            vec![(xr.0, 0.0), (xr.1, 0.0)],
            RGBColor(120, 120, 120),
        )))
        .map_err(|x| e(x.to_string()))?;
        // Level line through the stance hip: the pelvis dropping below it is the drop.
        ch.draw_series(std::iter::once(PathElement::new(
            vec![(h(2).0 - 0.25, h(2).1), (h(2).0 + 0.35, h(2).1)],
            RGBColor(170, 170, 170),
        )))
        .map_err(|x| e(x.to_string()))?;
        let torso_top = [
            p[6][0] - (p[3][0] - p[2][0]) * 0.5,
            p[6][1] - (p[3][1] - p[2][1]) * 0.5,
            p[6][2] - (p[3][2] - p[2][2]) * 0.5,
        ];
        let mid = [
            (p[2][0] + p[3][0]) * 0.5,
            (p[2][1] + p[3][1]) * 0.5,
            (p[2][2] + p[3][2]) * 0.5,
        ];
        let pt = |v: [f64; 3]| (if frontal { v[1] } else { v[0] }, v[2]);
        let blue = RGBColor(0, 114, 178);
        let red = RGBColor(213, 94, 0);
        for (pts, col, w) in [
            (vec![h(0), h(1), h(2)], blue, 3),
            (vec![h(3), h(4), h(5)], red, 3),
            (vec![h(2), h(3)], BLACK, 4),
            (vec![pt(mid), pt(torso_top)], RGBColor(90, 90, 90), 3),
            (vec![pt(torso_top), h(6)], RGBColor(90, 90, 90), 2),
        ] {
            ch.draw_series(std::iter::once(PathElement::new(pts, col.stroke_width(w))))
                .map_err(|x| e(x.to_string()))?;
        }
        ch.draw_series((0..6).map(|k| Circle::new(h(k), 3, BLACK.filled())))
            .map_err(|x| e(x.to_string()))?;
        if let Some(f) = c.crutch {
            // The crutch pushes on the shoulder: arrow from below, 1 mm per N.
            let k = 1e-3;
            let s = h(6);
            let from = (s.0 - k * if frontal { f[1] } else { f[0] }, s.1 - k * f[2]);
            let green = RGBColor(0, 158, 115);
            ch.draw_series(std::iter::once(PathElement::new(
                vec![from, s],
                green.stroke_width(3),
            )))
            .map_err(|x| e(x.to_string()))?;
            ch.draw_series(std::iter::once(TriangleMarker::new(s, 6, green.filled())))
                .map_err(|x| e(x.to_string()))?;
        }
    }
    Ok(())
}
