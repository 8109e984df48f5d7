//! `hybrid show`: a picture of the manipulator in a configuration (links, legs, platforms,
//! frames) from a chosen view, as PNG or SVG, and the trajectory of Section 5.3 as an animated
//! GIF or a strip of frames. Everything drawn comes from the generated functions: the D-H
//! frames, the declared points and the legs that join them.

use crate::plot::{err, COLORS};
use dh_runtime::nalgebra::Matrix4;
use generated::hybrid::{Hybrid, HybridParams};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Where the picture is seen from. Up is the base frame's `-y`: the base triangle lies in its
/// `x`-`z` plane, and the article's assembly modes lie on its `-y` side.
#[derive(Clone, Copy, Debug, PartialEq, clap::ValueEnum)]
pub enum View {
    /// Oblique, from the front right and above.
    Iso,
    /// Along `z`: `x` to the right, `-y` up.
    Front,
    /// Along `-x`: `-z` to the right, `-y` up.
    Side,
    /// From above, along `y`: `x` to the right, `z` up the page.
    Top,
}

impl View {
    /// Yaw about the up axis and pitch downwards (rad).
    fn angles(self) -> (f64, f64) {
        match self {
            View::Iso => (0.6, 0.45),
            View::Front => (0.0, 0.0),
            View::Side => (std::f64::consts::FRAC_PI_2, 0.0),
            View::Top => (0.0, std::f64::consts::FRAC_PI_2),
        }
    }

    /// The orthographic projection of a point onto the page: in the right-handed axes
    /// `x`, up `= -y`, towards the viewer `= -z`, turned by the yaw, then tilted by the pitch.
    fn project(self, p: [f64; 3]) -> (f64, f64) {
        let (yaw, pitch) = self.angles();
        let (up, toward) = (-p[1], -p[2]);
        let x = p[0] * yaw.cos() + toward * yaw.sin();
        let depth = -p[0] * yaw.sin() + toward * yaw.cos();
        (x, up * pitch.cos() - depth * pitch.sin())
    }
}

/// The manipulator at one configuration, in the base frame (cm).
pub struct Scene {
    /// Every D-H frame: their origins after the base's make the reference limb B1 M1 H1.
    frames: Vec<Matrix4<f64>>,
    /// The declared points.
    points: Vec<[f64; 3]>,
    /// Each platform as a polygon: a frame's origin and the points declared in it.
    platforms: Vec<Vec<[f64; 3]>>,
}

fn origin(t: &Matrix4<f64>) -> [f64; 3] {
    [t[(0, 3)], t[(1, 3)], t[(2, 3)]]
}

impl Scene {
    /// The scene at joints `q`.
    pub fn at(q: &[f64; 6], p: &HybridParams) -> Scene {
        let frames: Vec<Matrix4<f64>> = Hybrid::frames(q, p).to_vec();
        let points = Hybrid::points(q, p).to_vec();
        // the frame each point is declared in: its origin closes the platform's polygon
        let frame_origin = |name: &str| match name {
            "base" => Some([0.0; 3]),
            "end" => Some(origin(&Hybrid::transform(q, p))),
            "F4l" => Some(origin(&Hybrid::frame_f4l(q, p))),
            "F4u" => Some(origin(&Hybrid::frame_f4u(q, p))),
            _ => None,
        };
        let mut platforms = Vec::new();
        let mut seen: Vec<&str> = Vec::new();
        for &frame in &Hybrid::POINT_FRAMES {
            if seen.contains(&frame) {
                continue;
            }
            seen.push(frame);
            if let Some(o) = frame_origin(frame) {
                let mut polygon = vec![o];
                polygon.extend(
                    (0..points.len())
                        .filter(|&k| Hybrid::POINT_FRAMES[k] == frame)
                        .map(|k| points[k]),
                );
                // one body seen from two frames (M from 4_l and 4_u) is one platform
                let same = |a: &Vec<[f64; 3]>| {
                    a.len() == polygon.len()
                        && a.iter().zip(&polygon).all(|(x, y)| {
                            (0..3).all(|r| (x[r] - y[r]).abs() <= 1e-9 * (1.0 + y[r].abs()))
                        })
                };
                if !platforms.iter().any(same) {
                    platforms.push(polygon);
                }
            }
        }
        Scene {
            frames,
            points,
            platforms,
        }
    }

    /// The reference limb: the base origin, then the origin of every D-H frame.
    fn limb(&self) -> impl Iterator<Item = [f64; 3]> + '_ {
        std::iter::once([0.0; 3]).chain(self.frames.iter().map(origin))
    }

    fn all_points(&self) -> impl Iterator<Item = [f64; 3]> + '_ {
        self.limb()
            .chain(self.points.iter().copied())
            .chain(self.platforms.iter().flatten().copied())
    }
}

/// The page range that holds every scene from `view` with equal scales on both axes, for a
/// drawing area of `size` pixels.
fn page<'a>(
    scenes: impl IntoIterator<Item = &'a Scene>,
    view: View,
    size: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    let projected = scenes
        .into_iter()
        .flat_map(|s| s.all_points())
        .map(|p| view.project(p));
    for (x, y) in projected {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
        return ((-1.0, 1.0), (-1.0, 1.0));
    }
    let pad = 0.08 * (x1 - x0).max(y1 - y0).max(1.0);
    let (w, h) = (x1 - x0 + 2.0 * pad, y1 - y0 + 2.0 * pad);
    // the same cm per pixel both ways
    let per_pixel = (w / size.0 as f64).max(h / size.1 as f64);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hw, hh) = (
        0.5 * per_pixel * size.0 as f64,
        0.5 * per_pixel * size.1 as f64,
    );
    ((cx - hw, cx + hw), (cy - hh, cy + hh))
}

/// The colours of a frame's x, y and z axes: red, green, blue.
const AXIS_COLORS: [RGBColor; 3] = [COLORS[1], COLORS[2], COLORS[0]];

/// Draws one scene into `area` with the page range `range` and a caption.
fn draw_scene<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    view: View,
    range: ((f64, f64), (f64, f64)),
    caption: &str,
    labels: bool,
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", if w > 500 { 18 } else { 13 }))
        .margin(10)
        .build_cartesian_2d(range.0 .0..range.0 .1, range.1 .0..range.1 .1)
        .map_err(err)?;
    let pr = |p: [f64; 3]| view.project(p);
    // platforms first, filled light, then the legs and the limb over them
    for (k, polygon) in scene.platforms.iter().enumerate() {
        let shade = [
            RGBColor(200, 200, 200),
            RGBColor(255, 220, 150),
            RGBColor(190, 220, 255),
        ][k % 3];
        let pts: Vec<(f64, f64)> = polygon.iter().map(|&p| pr(p)).collect();
        chart
            .draw_series([Polygon::new(pts.clone(), shade.mix(0.6).filled())])
            .map_err(err)?;
        let mut closed = pts;
        closed.push(closed[0]);
        chart
            .draw_series([PathElement::new(closed, BLACK.stroke_width(1))])
            .map_err(err)?;
    }
    for &[from, to] in &Hybrid::LEG_ENDS {
        let (a, b) = (pr(scene.points[from]), pr(scene.points[to]));
        chart
            .draw_series([PathElement::new(
                vec![a, b],
                RGBColor(148, 103, 189).stroke_width(4),
            )])
            .map_err(err)?;
    }
    chart
        .draw_series([PathElement::new(
            scene.limb().map(pr).collect::<Vec<_>>(),
            BLACK.stroke_width(3),
        )])
        .map_err(err)?;
    // each D-H frame's axes, 8 cm long: x red, y green, z blue
    for t in &scene.frames {
        let o = origin(t);
        for (axis, color) in AXIS_COLORS.iter().enumerate() {
            let tip = [0, 1, 2].map(|r| o[r] + 8.0 * t[(r, axis)]);
            chart
                .draw_series([PathElement::new(
                    vec![pr(o), pr(tip)],
                    color.stroke_width(2),
                )])
                .map_err(err)?;
        }
    }
    chart
        .draw_series(scene.limb().map(|p| Circle::new(pr(p), 3, BLACK.filled())))
        .map_err(err)?;
    if labels {
        for (k, &p) in scene.points.iter().enumerate() {
            chart
                .draw_series([Text::new(Hybrid::POINTS[k], pr(p), ("sans-serif", 13))])
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The picture size.
pub const SIZE: (u32, u32) = (900, 720);

/// A legend line under every picture.
const KEY: &str = "black: limb B1 M1 H1 (D-H chain); purple: legs; platforms shaded; frame axes x red, y green, z blue (8 cm)";

fn key<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: View,
    height: u32,
) -> Result<(), String> {
    root.draw(&Text::new(
        format!("{KEY}; view: {view:?}"),
        (12, height as i32 - 22),
        ("sans-serif", 13),
    ))
    .map_err(err)
}

/// One configuration, into a PNG, SVG or (one frame) GIF file, by the extension of `path`.
pub fn picture(path: &Path, scene: &Scene, view: View, caption: &str) -> Result<(), String> {
    match extension(path)? {
        Format::Png => single(
            BitMapBackend::new(path, SIZE).into_drawing_area(),
            scene,
            view,
            caption,
        ),
        Format::Svg => single(
            SVGBackend::new(path, SIZE).into_drawing_area(),
            scene,
            view,
            caption,
        ),
        Format::Gif => {
            let root = BitMapBackend::gif(path, SIZE, 1000).map_err(err)?;
            single(root.into_drawing_area(), scene, view, caption)
        }
    }
}

fn single<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    scene: &Scene,
    view: View,
    caption: &str,
) -> Result<(), String> {
    let range = page([scene], view, (SIZE.0 - 20, SIZE.1 - 80));
    frame(&root, scene, view, range, caption)
}

/// One full-size frame: the scene, its caption and the key.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    view: View,
    range: ((f64, f64), (f64, f64)),
    caption: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (body, _) = root.split_vertically(SIZE.1 - 30);
    draw_scene(&body, scene, view, range, caption, true)?;
    key(root, view, SIZE.1)?;
    root.present().map_err(err)
}

/// The size of a strip of frames.
const STRIP: (u32, u32) = (1350, 760);

/// Scenes one after another: an animated GIF (`delay_ms` per frame), or, into a PNG or SVG, a
/// strip of six frames evenly spaced.
pub fn animation(
    path: &Path,
    scenes: &[(Scene, String)],
    view: View,
    delay_ms: u32,
) -> Result<(), String> {
    if scenes.is_empty() {
        return Err("nothing to show".into());
    }
    match extension(path)? {
        Format::Gif => {
            let root = BitMapBackend::gif(path, SIZE, delay_ms.max(10))
                .map_err(err)?
                .into_drawing_area();
            // one range for every frame, so the camera stays still
            let range = page(
                scenes.iter().map(|(s, _)| s),
                view,
                (SIZE.0 - 20, SIZE.1 - 80),
            );
            for (scene, caption) in scenes {
                frame(&root, scene, view, range, caption)?;
            }
            Ok(())
        }
        Format::Svg => strip(
            SVGBackend::new(path, STRIP).into_drawing_area(),
            scenes,
            view,
        ),
        Format::Png => strip(
            BitMapBackend::new(path, STRIP).into_drawing_area(),
            scenes,
            view,
        ),
    }
}

fn strip<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    scenes: &[(Scene, String)],
    view: View,
) -> Result<(), String> {
    let picks: Vec<usize> = (0..6).map(|k| k * (scenes.len() - 1) / 5).collect();
    let range = page(
        scenes.iter().map(|(s, _)| s),
        view,
        (STRIP.0 / 3 - 20, (STRIP.1 - 30) / 2 - 40),
    );
    root.fill(&WHITE).map_err(err)?;
    let (body, _) = root.split_vertically(STRIP.1 - 30);
    for (area, &k) in body.split_evenly((2, 3)).iter().zip(&picks) {
        draw_scene(area, &scenes[k].0, view, range, &scenes[k].1, false)?;
    }
    key(&root, view, STRIP.1)?;
    root.present().map_err(err)
}

/// The image formats `show` writes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Format {
    Png,
    Svg,
    Gif,
}

/// The format a file name asks for.
pub fn extension(path: &Path) -> Result<Format, String> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        Some("gif") => Ok(Format::Gif),
        _ => Err(format!(
            "--out {}: the file name must end in .png, .svg or .gif",
            path.display()
        )),
    }
}
