//! Charts as SVG (plotters): curves of (x, y) points, optionally on a log x axis and with vertical error
//! bars, with a legend and a dashed horizontal reference line.

use crate::error::{OutputError, Result};
use crate::output::write_atomically;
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
    /// The uncertainty of each point's y (half the error bar's height), or no error bars.
    pub errors: Option<Vec<f64>>,
}

impl Curve {
    /// Column `column` of a table's `rows` against its first column, without error bars.
    pub fn of_column(label: &str, rows: &[Vec<f64>], column: usize) -> Self {
        Self { label: label.to_string(), points: rows.iter().map(|r| (r[0], r[column])).collect(), errors: None }
    }

    /// Each point's error bar, `(x, y - error, y + error)` (none without errors).
    fn bars(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let errors = self.errors.iter().flatten();
        self.points.iter().zip(errors).map(|(&(x, y), &e)| (x, y - e, y + e))
    }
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
        return Err(OutputError::Chart(format!(
            "cannot draw {}: {} of its {total} points are drawable (finite, and > 0 on a log axis)",
            path.display(),
            points
        )));
    }
    for curve in &chart.curves {
        let errors = curve.errors.as_deref().unwrap_or_default();
        let bad = errors.iter().any(|e| !(e.is_finite() && *e >= 0.0));
        if curve.errors.is_some() && (errors.len() != curve.points.len() || bad) {
            return Err(OutputError::Chart(format!(
                "cannot draw {}: curve `{}` has {} points but {} error bars, or an error that is not a finite number >= 0",
                path.display(),
                curve.label,
                curve.points.len(),
                errors.len()
            )));
        }
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| OutputError::Chart(e.to_string()))?;
        let xs = chart.curves.iter().flat_map(|c| c.points.iter().map(|p| p.0));
        let (x_lo, x_hi) = if chart.log_x {
            let (lo, hi) = xs.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
            (lo / 1.3, hi * 1.3)
        } else {
            bounds(xs)
        };
        let bar_ends = chart.curves.iter().flat_map(|c| c.bars().flat_map(|(_, lo, hi)| [lo, hi]));
        let ys = chart
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .chain(chart.reference.iter().map(|r| r.1))
            .chain(bar_ends.filter(|y| !chart.log_y || *y > 0.0));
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
                    .map_err(|e| OutputError::Chart(e.to_string()))?;
                for (k, curve) in chart.curves.iter().enumerate() {
                    let color = palette[k % palette.len()];
                    plot.draw_series(LineSeries::new(curve.points.iter().copied(), color.stroke_width(2)))
                        .map_err(|e| OutputError::Chart(e.to_string()))?
                        .label(curve.label.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                    // A bar from y - error to y + error, with caps 1/50 of the x axis wide.
                    let cap = |x: f64, side: f64| {
                        if chart.log_x {
                            x * (x_hi / x_lo).powf(side / 100.0)
                        } else {
                            x + side * (x_hi - x_lo) / 100.0
                        }
                    };
                    for (x, lo, hi) in curve.bars() {
                        let lo = if chart.log_y && lo <= 0.0 { y_lo } else { lo };
                        let lines = [
                            vec![(x, lo), (x, hi)],
                            vec![(cap(x, -1.0), lo), (cap(x, 1.0), lo)],
                            vec![(cap(x, -1.0), hi), (cap(x, 1.0), hi)],
                        ];
                        plot.draw_series(lines.into_iter().map(|l| PathElement::new(l, color.stroke_width(1))))
                            .map_err(|e| OutputError::Chart(e.to_string()))?;
                    }
                    // Markers only where they can be told apart; dense time series are lines.
                    if curve.points.len() <= MAX_MARKED_POINTS {
                        plot.draw_series(curve.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                            .map_err(|e| OutputError::Chart(e.to_string()))?;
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
                        .map_err(|e| OutputError::Chart(e.to_string()))?
                        .label(label.clone())
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
                }
                plot.configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .position(chart.legend.clone())
                    .draw()
                    .map_err(|e| OutputError::Chart(e.to_string()))?;
            }};
        }
        match (chart.log_x, chart.log_y) {
            (true, true) => finish!(
                builder
                    .build_cartesian_2d((x_lo..x_hi).log_scale(), (y_lo..y_hi).log_scale())
                    .map_err(|e| OutputError::Chart(e.to_string()))?
            ),
            (true, false) => {
                finish!(
                    builder
                        .build_cartesian_2d((x_lo..x_hi).log_scale(), y_lo..y_hi)
                        .map_err(|e| OutputError::Chart(e.to_string()))?
                )
            }
            (false, true) => {
                finish!(
                    builder
                        .build_cartesian_2d(x_lo..x_hi, (y_lo..y_hi).log_scale())
                        .map_err(|e| OutputError::Chart(e.to_string()))?
                )
            }
            (false, false) => finish!(
                builder.build_cartesian_2d(x_lo..x_hi, y_lo..y_hi).map_err(|e| OutputError::Chart(e.to_string()))?
            ),
        }
        root.present().map_err(|e| OutputError::Chart(e.to_string()))?;
    }
    write_atomically(path, |out| out.write_all(svg.as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(errors: Option<Vec<f64>>) -> Chart<'static> {
        let curve = Curve { label: "tau*".into(), points: vec![(1e6, 0.5), (1e7, 0.7), (1e8, 0.6)], errors };
        Chart {
            title: "t",
            x_label: "x",
            y_label: "y",
            log_x: true,
            log_y: false,
            curves: vec![curve],
            legend: SeriesLabelPosition::LowerRight,
            reference: None,
        }
    }

    fn svg(chart: &Chart<'_>, name: &str) -> String {
        let path = std::env::temp_dir().join(format!("dem-chart-{}-{name}.svg", std::process::id()));
        draw(&path, chart).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        text
    }

    #[test]
    fn error_bars_add_a_bar_and_two_caps_per_point_and_widen_the_y_range() {
        let plain = svg(&chart(None), "plain");
        let barred = svg(&chart(Some(vec![0.05, 0.0, 0.2])), "barred");
        // The curve's colour (blue) 1 px wide: only the bars (the curve and its legend are 2 px, the mesh black).
        let bars = |svg: &str| svg.matches(r##"stroke="#0000FF" stroke-width="1""##).count();
        assert_eq!((bars(&plain), bars(&barred)), (0, 9), "three points, a bar and two caps each");
        // The y axis reaches 0.6 + 0.2 = 0.8 with the bars only (ticks every 0.05).
        let ticks = |svg: &str| -> Vec<String> {
            svg.split("</text>").filter_map(|t| t.rsplit('>').next()).map(str::to_string).collect()
        };
        let has = |svg: &str, tick: &str| ticks(svg).iter().any(|t| t.trim() == tick);
        assert!(has(&barred, "0.8") && !has(&plain, "0.8"), "{:?}", ticks(&barred));
    }

    #[test]
    fn error_bars_must_match_the_points_and_be_finite() {
        let path = std::env::temp_dir().join(format!("dem-chart-{}-bad.svg", std::process::id()));
        for errors in [vec![0.1], vec![0.1, f64::NAN, 0.1], vec![0.1, -0.1, 0.1]] {
            let error = draw(&path, &chart(Some(errors))).unwrap_err().to_string();
            assert!(error.contains("curve `tau*` has 3 points but"), "{error}");
        }
        assert!(!path.exists());
    }
}
