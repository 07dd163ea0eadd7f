//! Charts as SVG (plotters): curves of (x, y) points, optionally on a log x axis, with a legend and a
//! dashed horizontal reference line.

use crate::output::write_atomically;
use anyhow::{Result, anyhow};
pub use plotters::chart::SeriesLabelPosition;
use plotters::prelude::*;
use std::path::Path;

/// Curves with more points than this are drawn without markers.
const MAX_MARKED_POINTS: usize = 60;

/// One curve: a label and its points.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Points, in order of x.
    pub points: Vec<(f64, f64)>,
}

/// What to draw.
pub struct Chart<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// X axis label.
    pub x_label: &'a str,
    /// Y axis label.
    pub y_label: &'a str,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
    /// A horizontal reference line and its label.
    pub reference: Option<(String, f64)>,
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = 0.05 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

/// A tick label: large and tiny values in scientific notation, the rest as plain numbers.
fn tick_label(value: &f64) -> String {
    let magnitude = value.abs();
    if magnitude != 0.0 && !(1e-2..1e4).contains(&magnitude) {
        format!("{value:.0e}")
    } else {
        // Six decimals hide the round-off of computed tick positions (0.7000000001 -> 0.7).
        let fixed = format!("{value:.6}");
        fixed.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Draws `chart` to an SVG file at `path` (atomically). A chart without a finite point to draw is refused
/// (its axis ranges would be infinite: plotters then tried to allocate gigabytes).
pub fn draw(path: &Path, chart: &Chart<'_>) -> Result<()> {
    let drawable = |(x, y): &(f64, f64)| {
        x.is_finite() && y.is_finite() && (!chart.log_x || *x > 0.0) && (!chart.log_y || *y > 0.0)
    };
    let points = chart.curves.iter().flat_map(|c| c.points.iter()).filter(|p| drawable(p)).count();
    let total = chart.curves.iter().map(|c| c.points.len()).sum::<usize>();
    if points == 0 || points != total {
        anyhow::bail!(
            "cannot draw {}: {} of its {total} points are drawable (finite, and > 0 on a log axis)",
            path.display(),
            points
        );
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let xs = chart.curves.iter().flat_map(|c| c.points.iter().map(|p| p.0));
        let (x_lo, x_hi) = if chart.log_x {
            let (lo, hi) = xs.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
            (lo / 1.3, hi * 1.3)
        } else {
            bounds(xs)
        };
        let ys =
            chart.curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).chain(chart.reference.iter().map(|r| r.1));
        let (y_lo, y_hi) = if chart.log_y {
            let (lo, hi) = ys.fold((f64::INFINITY, 0.0f64), |(lo, hi), y| (lo.min(y), hi.max(y)));
            (lo / 1.5, hi * 1.5)
        } else {
            bounds(ys)
        };
        let palette = [&BLUE, &RED, &GREEN, &MAGENTA, &BLACK, &CYAN];
        let mut builder = ChartBuilder::on(&root);
        builder.caption(chart.title, ("sans-serif", 24)).margin(15).x_label_area_size(50).y_label_area_size(70);
        macro_rules! finish {
            ($chart:expr) => {{
                let mut plot = $chart;
                plot.configure_mesh()
                    .x_label_formatter(&tick_label)
                    .y_label_formatter(&tick_label)
                    .x_desc(chart.x_label)
                    .y_desc(chart.y_label)
                    .draw()
                    .map_err(|e| anyhow!("{e}"))?;
                for (k, curve) in chart.curves.iter().enumerate() {
                    let color = palette[k % palette.len()];
                    plot.draw_series(LineSeries::new(curve.points.iter().copied(), color.stroke_width(2)))
                        .map_err(|e| anyhow!("{e}"))?
                        .label(curve.label.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                    // Markers only where they can be told apart; dense time series are lines.
                    if curve.points.len() <= MAX_MARKED_POINTS {
                        plot.draw_series(curve.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                            .map_err(|e| anyhow!("{e}"))?;
                    }
                }
                if let Some((label, value)) = &chart.reference {
                    let dashes: Vec<(f64, f64)> = (0..60)
                        .filter(|k| k % 2 == 0)
                        .flat_map(|k| {
                            let at = |k: f64| {
                                if chart.log_x {
                                    x_lo * (x_hi / x_lo).powf(k / 60.0)
                                } else {
                                    x_lo + (x_hi - x_lo) * k / 60.0
                                }
                            };
                            [(at(k as f64), *value), (at(k as f64 + 1.0), *value)]
                        })
                        .collect();
                    plot.draw_series(dashes.chunks(2).map(|d| PathElement::new(d.to_vec(), BLACK.stroke_width(1))))
                        .map_err(|e| anyhow!("{e}"))?
                        .label(label.clone())
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
                }
                plot.configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .position(chart.legend.clone())
                    .draw()
                    .map_err(|e| anyhow!("{e}"))?;
            }};
        }
        match (chart.log_x, chart.log_y) {
            (true, true) => finish!(
                builder
                    .build_cartesian_2d((x_lo..x_hi).log_scale(), (y_lo..y_hi).log_scale())
                    .map_err(|e| anyhow!("{e}"))?
            ),
            (true, false) => {
                finish!(builder.build_cartesian_2d((x_lo..x_hi).log_scale(), y_lo..y_hi).map_err(|e| anyhow!("{e}"))?)
            }
            (false, true) => {
                finish!(builder.build_cartesian_2d(x_lo..x_hi, (y_lo..y_hi).log_scale()).map_err(|e| anyhow!("{e}"))?)
            }
            (false, false) => finish!(builder.build_cartesian_2d(x_lo..x_hi, y_lo..y_hi).map_err(|e| anyhow!("{e}"))?),
        }
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    write_atomically(path, |out| out.write_all(svg.as_bytes()))
}
