//! Line charts as SVG and PNG (plotters, with an embedded DejaVu Sans font so that plots
//! render on machines without system fonts). The charts draw plain data; converting results
//! into charts happens in the callers.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::report::files::write_atomic;
use crate::text::three_decimals_tick;

/// One line of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Dashed line (for a reference or a second family).
    pub dashed: bool,
    /// Mark the data points with circles (for short series).
    pub markers: bool,
}

/// A chart: axes with labels (units in the labels) and lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Title above the plot area.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Horizontal reference lines `(y, label)` drawn dotted.
    pub references: Vec<(f64, String)>,
    /// Fixed y range (points outside are clipped); `None`: fit the data.
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes (clear of the data).
    pub legend: LegendPosition,
    /// How the x axis maps the data.
    pub x_scale: Scale,
    /// How the y axis maps the data.
    pub y_scale: Scale,
}

/// Where a chart's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// Upper right corner.
    #[default]
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Right edge, halfway up.
    MiddleRight,
}

/// An axis scale. The data are mapped before drawing and the tick labels show the data
/// values at the mapped ticks.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Scale {
    /// Linear.
    #[default]
    Linear,
    /// `log₂ v` (for positive data such as element counts: one tick per doubling).
    Log2,
    /// `log₁₀ v` (positive data: amplitudes over decades; one tick per decade).
    Log10,
    /// Symmetric log with a linear part: `v / c` for `|v| ≤ c`, else
    /// `sign(v) (1 + log₁₀(|v|/c))`, so that signs and decades of growth and decay rates
    /// show on one axis (ticks at `0, ±c, ±10c, …`).
    SymLog(f64),
}

impl Scale {
    /// Data value to axis coordinate (NaN where the scale has none).
    pub fn map(self, v: f64) -> f64 {
        match self {
            Scale::Linear => v,
            Scale::Log2 => {
                if v > 0.0 {
                    v.log2()
                } else {
                    f64::NAN
                }
            }
            Scale::Log10 => {
                if v > 0.0 {
                    v.log10()
                } else {
                    f64::NAN
                }
            }
            Scale::SymLog(c) => {
                if v.abs() <= c {
                    v / c
                } else {
                    v.signum() * (1.0 + (v.abs() / c).log10())
                }
            }
        }
    }

    /// Axis coordinate to data value.
    pub(crate) fn unmap(self, t: f64) -> f64 {
        match self {
            Scale::Linear => t,
            Scale::Log2 => t.exp2(),
            Scale::Log10 => 10f64.powf(t),
            Scale::SymLog(c) => {
                if t.abs() <= 1.0 {
                    t * c
                } else {
                    t.signum() * c * 10f64.powf(t.abs() - 1.0)
                }
            }
        }
    }
}

/// A y range fitting `values` with `room_above` × their span left free above them (for
/// the legend) and 5 % below.
pub(crate) fn range_with_room(
    values: impl IntoIterator<Item = f64>,
    room_above: f64,
) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let span = (hi - lo).max(1e-3);
    (lo - 0.05 * span, hi + room_above * span)
}

/// The chart with its data mapped to axis coordinates.
fn mapped(chart: &Chart) -> Chart {
    let (sx, sy) = (chart.x_scale, chart.y_scale);
    let mut c = chart.clone();
    for s in &mut c.series {
        for p in &mut s.points {
            *p = (sx.map(p.0), sy.map(p.1));
        }
    }
    for r in &mut c.references {
        r.0 = sy.map(r.0);
    }
    c.y_range = chart.y_range.map(|(a, b)| (sy.map(a), sy.map(b)));
    c
}

/// Pixel size of a figure of `panels` stacked charts: 800 wide, 500 per chart (or 320 per
/// chart when stacked).
pub(crate) fn figure_size(panels: usize) -> (u32, u32) {
    if panels <= 1 {
        (800, 500)
    } else {
        (800, 60 + 320 * panels as u32)
    }
}

const FONT: &str = "sans-serif";

fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType font shipped by the `dejavu` crate.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Colours for successive series (colour-blind friendly order).
const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];

/// Writes the stacked `charts` as `stem.svg` and `stem.png` (atomically).
pub(crate) fn write_figure(charts: &[Chart], stem: &Path) -> Result<()> {
    register_font();
    let size = figure_size(charts.len());
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root, charts).map_err(|e| plot_error(&svg_path, e))?;
        root.present()
            .map_err(|e| plot_error(&svg_path, DrawingFailed::from(e)))?;
    }
    write_atomic(&svg_path, svg.as_bytes())?;
    // The bitmap backend encodes to a file: draw into a temporary one, then rename.
    let name = png_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = png_path.with_file_name(format!(".{name}.{}.tmp.png", std::process::id()));
    let drawn = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        draw(&root, charts)?;
        root.present().map_err(DrawingFailed::from)
    })();
    let renamed =
        drawn.and_then(|()| std::fs::rename(&tmp, &png_path).map_err(DrawingFailed::from));
    if let Err(message) = renamed {
        let _ = std::fs::remove_file(&tmp);
        return Err(plot_error(&png_path, message));
    }
    Ok(())
}

/// What failed while drawing a figure: the plotting backend's or the file system's error,
/// as its text (plotters' error type is generic over the backend, so only its text travels).
#[derive(Debug)]
struct DrawingFailed(String);

impl<E: std::fmt::Display> From<E> for DrawingFailed {
    fn from(error: E) -> Self {
        DrawingFailed(error.to_string())
    }
}

fn plot_error(path: &Path, DrawingFailed(message): DrawingFailed) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        message: format!("cannot draw the plot: {message}"),
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    charts: &[Chart],
) -> std::result::Result<(), DrawingFailed> {
    root.fill(&WHITE)?;
    let panels = root.split_evenly((charts.len().max(1), 1));
    for (area, chart) in panels.iter().zip(charts) {
        draw_chart(area, chart)?;
    }
    Ok(())
}

fn bounds(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &chart.series {
        for &(px, py) in &s.points {
            if px.is_finite() && py.is_finite() {
                x = (x.0.min(px), x.1.max(px));
                y = (y.0.min(py), y.1.max(py));
            }
        }
    }
    for (r, _) in &chart.references {
        y = (y.0.min(*r), y.1.max(*r));
    }
    let fix = |(lo, hi): (f64, f64)| {
        if !lo.is_finite() {
            (0.0, 1.0)
        } else if hi - lo <= 1e-300 {
            (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
        } else {
            (lo, hi)
        }
    };
    let (x, y) = (fix(x), fix(y));
    let pad = 0.05 * (y.1 - y.0);
    (x, (y.0 - pad, y.1 + pad))
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), DrawingFailed> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| DrawingFailed::from(e);
    let (sx, sy) = (chart.x_scale, chart.y_scale);
    let chart = &mapped(chart);
    let (x, y) = bounds(chart);
    let y = chart.y_range.unwrap_or(y);
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(e)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .y_label_formatter(&|v| three_decimals_tick(sy.unmap(*v)))
        .x_label_formatter(&|v| three_decimals_tick(sx.unmap(*v)))
        // a log₂ axis: ticks at the doublings only
        .x_labels(if matches!(sx, Scale::Log2 | Scale::Log10) {
            (x.1 - x.0).ceil() as usize + 1
        } else {
            10
        })
        // a log₁₀ axis: ticks at the decades
        .y_labels(if sy == Scale::Log10 {
            ((y.1 - y.0).ceil() as usize + 1).min(16)
        } else {
            10
        })
        .draw()
        .map_err(e)?;
    for (i, s) in chart.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let style = ShapeStyle::from(&colour).stroke_width(2);
        // Split at gaps (non-finite values: a value that does not exist) and clip to the
        // y range.
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(a, b) in &s.points {
            if a.is_finite() && b.is_finite() {
                if let Some(last) = segments.last_mut() {
                    last.push((a, b.clamp(y.0, y.1)));
                }
            } else if segments.last().is_some_and(|l| !l.is_empty()) {
                segments.push(Vec::new());
            }
        }
        let mut drawn = None;
        for points in segments.into_iter().filter(|p| !p.is_empty()) {
            if s.markers {
                ctx.draw_series(points.iter().map(|p| Circle::new(*p, 4, style.filled())))
                    .map_err(e)?;
            }
            drawn = Some(if s.dashed {
                ctx.draw_series(DashedLineSeries::new(points, 8, 5, style))
                    .map_err(e)?
            } else {
                ctx.draw_series(LineSeries::new(points, style)).map_err(e)?
            });
        }
        let Some(drawn) = drawn else { continue };
        if !s.label.is_empty() {
            drawn
                .label(s.label.clone())
                .legend(move |(lx, ly)| PathElement::new(vec![(lx, ly), (lx + 20, ly)], style));
        }
    }
    for (value, label) in &chart.references {
        let grey = ShapeStyle::from(&RGBColor(110, 110, 110)).stroke_width(1);
        let drawn = ctx
            .draw_series(DashedLineSeries::new(
                vec![(x.0, *value), (x.1, *value)],
                3,
                4,
                grey,
            ))
            .map_err(e)?;
        if !label.is_empty() {
            drawn
                .label(label.clone())
                .legend(move |(lx, ly)| PathElement::new(vec![(lx, ly), (lx + 20, ly)], grey));
        }
    }
    if chart.series.iter().any(|s| !s.label.is_empty()) {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT, 14))
            .position(match chart.legend {
                LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
                LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
                LegendPosition::MiddleRight => SeriesLabelPosition::MiddleRight,
            })
            .draw()
            .map_err(e)?;
    }
    Ok(())
}
