//! The figures, drawn with plotters into PNG and SVG. The font is embedded (DejaVu Sans, in
//! `hybrid-cli/assets/fonts/` with its licence), so nothing depends on the machine's fonts.

use article::figures::{Map, Series};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font as `sans-serif` (once per process).
pub fn init_font() -> Result<(), String> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "the embedded font could not be loaded".to_string())
}

const SIZE: (u32, u32) = (960, 720);
const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

/// A figure to draw.
pub enum Figure<'a> {
    /// Curves (or, with `points`, point sets) in a plane.
    Lines {
        title: &'a str,
        axes: [&'a str; 2],
        series: &'a [Series<2>],
        points: bool,
    },
    /// Point sets in space.
    Points3d {
        title: &'a str,
        axes: [&'a str; 3],
        series: &'a [Series<3>],
    },
    /// Manipulability maps.
    Maps { title: &'a str, map: &'a Map },
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    match fig {
        Figure::Lines {
            title,
            axes,
            series,
            points,
        } => lines(root, title, *axes, series, *points)?,
        Figure::Points3d {
            title,
            axes,
            series,
        } => points3d(root, title, *axes, series)?,
        Figure::Maps { title, map } => maps(root, title, map)?,
    }
    root.present().map_err(err)
}

/// Renders `fig` into `stem.png` and `stem.svg`.
pub fn both(stem: &Path, fig: &Figure) -> Result<(), String> {
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    draw(&BitMapBackend::new(&png, SIZE).into_drawing_area(), fig)?;
    let result = draw(&SVGBackend::new(&svg, SIZE).into_drawing_area(), fig);
    result
}

/// Curves (or point sets) in a plane.
fn lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    axes: [&str; 2],
    series: &[Series<2>],
    points: bool,
) -> Result<(), String> {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = bounds(all().map(|p| p[0]));
    let (y0, y1) = bounds(all().map(|p| p[1]));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(axes[0])
        .y_desc(axes[1])
        .label_style(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    for (k, s) in series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let pts = s.points.iter().map(|p| (p[0], p[1]));
        let drawn = if points {
            chart.draw_series(pts.map(|p| Circle::new(p, 2, color.filled())))
        } else {
            chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))
        };
        drawn
            .map_err(err)?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Point sets in space, seen obliquely.
fn points3d<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    axes: [&str; 3],
    series: &[Series<3>],
) -> Result<(), String> {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = bounds(all().map(|p| p[0]));
    let (y0, y1) = bounds(all().map(|p| p[1]));
    let (z0, z1) = bounds(all().map(|p| p[2]));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 26))
        .margin(20)
        .build_cartesian_3d(x0..x1, z0..z1, y0..y1)
        .map_err(err)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    for (k, s) in series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        chart
            .draw_series(
                s.points
                    .iter()
                    .map(|p| Circle::new((p[0], p[2], p[1]), 1, color.filled())),
            )
            .map_err(err)?
            .label(s.label.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    root.draw(&Text::new(
        format!(
            "axes: x = {}, y (vertical) = {}, z = {}",
            axes[0], axes[2], axes[1]
        ),
        (20, SIZE.1 as i32 - 30),
        ("sans-serif", 16),
    ))
    .map_err(err)?;
    Ok(())
}

/// Three manipulability maps side by side, colour by `log10 w_m`.
fn maps<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    map: &Map,
) -> Result<(), String> {
    let (top, bottom) = root.split_vertically(60);
    top.titled(title, ("sans-serif", 24)).map_err(err)?;
    let panels = bottom.split_evenly((1, map.panels.len().max(1)));
    let logs = || {
        map.panels
            .iter()
            .flat_map(|(_, pts)| pts.iter().map(|p| p[2].max(1e-300).log10()))
    };
    let (lo, hi) = bounds(logs());
    // the same axes on every panel
    let all = || map.panels.iter().flat_map(|(_, pts)| pts.iter());
    let (x0, x1) = bounds(all().map(|p| p[0]));
    let (y0, y1) = bounds(all().map(|p| p[1]));
    for (area, (held, pts)) in panels.iter().zip(&map.panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{} = {held:.3}", map.axes[2]), ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(map.axes[0])
            .y_desc(map.axes[1])
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(pts.iter().map(|p| {
                let t = ((p[2].max(1e-300).log10() - lo) / (hi - lo)).clamp(0.0, 1.0);
                let c = HSLColor(0.7 * (1.0 - t), 0.9, 0.5);
                Circle::new((p[0], p[1]), 3, c.filled())
            }))
            .map_err(err)?;
    }
    root.draw(&Text::new(
        format!("colour: log10 w_m from {lo:.2} (blue) to {hi:.2} (red); blank: unreachable"),
        (20, SIZE.1 as i32 - 24),
        ("sans-serif", 14),
    ))
    .map_err(err)?;
    Ok(())
}
