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
/// The series colours (blue, red, green, purple), shared with `show`.
pub(crate) const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// A plotters error as the command's message.
pub(crate) fn err<E: std::fmt::Debug>(e: E) -> String {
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

/// A curve or point set of a figure, and how it is drawn.
pub struct Layer<'a, const N: usize> {
    /// The data.
    pub series: &'a Series<N>,
    /// Its colour index, or `None` for light grey context (drawn first, small).
    pub color: Option<usize>,
    /// Drawn as a line (else as points).
    pub line: bool,
    /// A dashed line (a line drawn over another stays visible).
    pub dashed: bool,
}

impl<'a, const N: usize> Layer<'a, N> {
    /// Points in colour `k`.
    pub fn points(series: &'a Series<N>, k: usize) -> Self {
        Layer {
            series,
            color: Some(k),
            line: false,
            dashed: false,
        }
    }
    /// A line in colour `k`.
    pub fn line(series: &'a Series<N>, k: usize) -> Self {
        Layer {
            line: true,
            ..Layer::points(series, k)
        }
    }
    /// Grey points for context.
    pub fn context(series: &'a Series<N>) -> Self {
        Layer {
            color: None,
            ..Layer::points(series, 0)
        }
    }
}

/// One panel of a figure in space.
pub struct Panel3d<'a> {
    /// The panel's caption.
    pub caption: &'a str,
    /// What it shows.
    pub layers: Vec<Layer<'a, 3>>,
}

/// A figure to draw.
pub enum Figure<'a> {
    /// Curves or point sets in a plane.
    Lines {
        title: &'a str,
        axes: [&'a str; 2],
        layers: Vec<Layer<'a, 2>>,
    },
    /// Point sets in space, one or more panels side by side on the same axes.
    Points3d {
        title: &'a str,
        axes: [&'a str; 3],
        panels: Vec<Panel3d<'a>>,
        note: &'a str,
    },
    /// Manipulability maps, coloured on the scale `scale` (`log10 w_m`, shared by the maps
    /// that are to be compared).
    Maps {
        title: &'a str,
        map: &'a Map,
        units: [&'a str; 3],
        scale: (f64, f64),
    },
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    match fig {
        Figure::Lines {
            title,
            axes,
            layers,
        } => lines(root, title, *axes, layers)?,
        Figure::Points3d {
            title,
            axes,
            panels,
            note,
        } => points3d(root, title, *axes, panels, note)?,
        Figure::Maps {
            title,
            map,
            units,
            scale,
        } => maps(root, title, map, *units, *scale)?,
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

const GREY: RGBColor = RGBColor(190, 190, 190);

fn color_of(c: Option<usize>) -> RGBColor {
    c.map_or(GREY, |k| COLORS[k % COLORS.len()])
}

/// Curves (or point sets) in a plane.
fn lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    axes: [&str; 2],
    layers: &[Layer<2>],
) -> Result<(), String> {
    let all = || layers.iter().flat_map(|l| l.series.points.iter());
    let (x0, x1) = bounds(all().map(|p| p[0]));
    let (y0, y1) = bounds(all().map(|p| p[1]));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 24))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(axes[0])
        .y_desc(axes[1])
        .label_style(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    for layer in layers {
        // a dashed line is drawn darker, so it shows on a wide line of its colour
        let color = match (color_of(layer.color), layer.dashed) {
            (RGBColor(r, g, b), true) => RGBColor(r / 2, g / 2, b / 2),
            (c, false) => c,
        };
        let pts = layer.series.points.iter().map(|p| (p[0], p[1]));
        let drawn = match (layer.line, layer.dashed) {
            (false, _) => chart.draw_series(pts.map(|p| Circle::new(p, 2, color.filled()))),
            (true, false) => chart.draw_series(LineSeries::new(pts, color.stroke_width(5))),
            (true, true) => {
                chart.draw_series(DashedLineSeries::new(pts, 8, 6, color.stroke_width(2)))
            }
        }
        .map_err(err)?;
        let width = if layer.dashed { 2 } else { 5 };
        drawn
            .label(layer.series.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(width))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Point sets in space, seen obliquely, one panel per entry of `panels` on common axes.
fn points3d<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    axes: [&str; 3],
    panels: &[Panel3d],
    note: &str,
) -> Result<(), String> {
    let (top, rest) = root.split_vertically(50);
    top.titled(title, ("sans-serif", 22)).map_err(err)?;
    let (body, foot) = rest.split_vertically(SIZE.1 as i32 - 50 - 56);
    let all = || {
        panels
            .iter()
            .flat_map(|p| p.layers.iter().flat_map(|l| l.series.points.iter()))
    };
    let (x0, x1) = bounds(all().map(|p| p[0]));
    let (y0, y1) = bounds(all().map(|p| p[1]));
    let (z0, z1) = bounds(all().map(|p| p[2]));
    for (area, panel) in body
        .split_evenly((1, panels.len().max(1)))
        .iter()
        .zip(panels)
    {
        let mut chart = ChartBuilder::on(area)
            .caption(panel.caption, ("sans-serif", 18))
            .margin(16)
            .build_cartesian_3d(x0..x1, z0..z1, y0..y1)
            .map_err(err)?;
        chart.with_projection(|mut p| {
            p.yaw = 0.6;
            p.pitch = 0.35;
            p.scale = 0.8;
            p.into_matrix()
        });
        // few labels: the corners where two axes meet stay legible
        chart
            .configure_axes()
            .x_labels(4)
            .y_labels(4)
            .z_labels(4)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        let mut layers: Vec<&Layer<3>> = panel.layers.iter().collect();
        layers.sort_by_key(|l| l.color.is_some());
        for layer in layers {
            let color = color_of(layer.color);
            let pts = layer.series.points.iter().map(|p| (p[0], p[2], p[1]));
            let drawn = if layer.line {
                chart.draw_series(LineSeries::new(pts, color.stroke_width(3)))
            } else {
                chart.draw_series(pts.map(|p| Circle::new(p, 1, color.filled())))
            }
            .map_err(err)?;
            drawn
                .label(layer.series.label.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 16, y + 4)], color.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(err)?;
    }
    let axes_line = format!(
        "axes: x = {}, y (vertical) = {}, z = {}",
        axes[0], axes[2], axes[1]
    );
    for (k, line) in [axes_line.as_str(), note].iter().enumerate() {
        foot.draw(&Text::new(
            line.to_string(),
            (20, 6 + 24 * k as i32),
            ("sans-serif", 15),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// The colour of `log10 w_m = v` on the scale `(lo, hi)`: blue (low) to red (high).
fn heat(v: f64, (lo, hi): (f64, f64)) -> HSLColor {
    let t = ((v - lo) / (hi - lo).max(1e-12)).clamp(0.0, 1.0);
    HSLColor(0.7 * (1.0 - t), 0.9, 0.5)
}

/// Three manipulability maps side by side, coloured by `log10 w_m` on `scale`, each grid
/// point a filled cell (no gaps between rows), with a colour bar and each panel's peak.
fn maps<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    map: &Map,
    units: [&str; 3],
    scale: (f64, f64),
) -> Result<(), String> {
    let (top, rest) = root.split_vertically(50);
    top.titled(title, ("sans-serif", 22)).map_err(err)?;
    let (body, foot) = rest.split_vertically(SIZE.1 as i32 - 50 - 130);
    let (panels_area, bar_area) = body.split_horizontally(SIZE.0 as i32 - 110);
    let panels = panels_area.split_evenly((1, map.panels.len().max(1)));
    let [(x0, x1), (y0, y1)] = map.ranges;
    let (dx, dy) = (
        (x1 - x0) / (map.n.max(2) - 1) as f64,
        (y1 - y0) / (map.n.max(2) - 1) as f64,
    );
    let mut peaks = Vec::new();
    for (k, (area, panel)) in panels.iter().zip(&map.panels).enumerate() {
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{} = {:.3} {}", map.axes[2], panel.held, units[2]),
                ("sans-serif", 16),
            )
            .margin(8)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(x0 - dx / 2.0..x1 + dx / 2.0, y0 - dy / 2.0..y1 + dy / 2.0)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(5)
            .y_labels(5)
            .x_desc(format!("{} ({})", map.axes[0], units[0]))
            .y_desc(format!("{} ({})", map.axes[1], units[1]))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(map.points(k).map(|[x, y, w]| {
                let c = heat(w.max(1e-300).log10(), scale);
                Rectangle::new(
                    [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                    c.filled(),
                )
            }))
            .map_err(err)?;
        if let Some(peak) = map.peak(k) {
            chart
                .draw_series([Cross::new(
                    (peak.at[0], peak.at[1]),
                    7,
                    BLACK.stroke_width(2),
                )])
                .map_err(err)?;
            peaks.push((panel.held, peak));
        }
    }
    colour_bar(&bar_area, scale)?;
    let boundary = peaks.iter().filter(|(_, p)| p.on_reach_boundary).count();
    let lines = [
        "blank: out of reach of the worked example's assembly mode; x: each panel's largest w_m".to_string(),
        format!(
            "{boundary} of {} peaks lie on the reach boundary, a type A singularity (det J_p = 0), where w_m grows without bound:",
            peaks.len()
        ),
        "a peak there is the singularity, not a good design; compare the maps on their common scale.".to_string(),
    ];
    for (k, line) in lines.iter().enumerate() {
        foot.draw(&Text::new(
            line.clone(),
            (20, 8 + 22 * k as i32),
            ("sans-serif", 14),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// A vertical colour bar of `log10 w_m` over `(lo, hi)`, labelled.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(30)
        .margin_bottom(50)
        .margin_right(10)
        .y_label_area_size(56)
        .caption("log10 w_m", ("sans-serif", 13))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    let steps = 100;
    chart
        .draw_series((0..steps).map(|i| {
            let a = lo + (hi - lo) * i as f64 / steps as f64;
            let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], heat(0.5 * (a + b), (lo, hi)).filled())
        }))
        .map_err(err)?;
    Ok(())
}
