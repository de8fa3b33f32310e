//! The command line's charts, as SVG text drawn by `plotters`: bars (objects per pixel, the
//! pipelines' finish times against the frame's due time), stacked bars (each processor's busy,
//! stalled and idle share) and lines (chips for real time against lights).

use anyhow::{anyhow, Result};
use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;

/// Every chart's size in pixels, and its fonts.
const SIZE: (u32, u32) = (720, 360);
const FONT: &str = "sans-serif";

/// The bars' colour, the due time's, and one per line series.
const BAR: RGBColor = RGBColor(0x3b, 0x6e, 0xa8);
const DUE: RGBColor = RGBColor(0xc0, 0x39, 0x2b);
const SERIES: [RGBColor; 4] = [
    RGBColor(0x3b, 0x6e, 0xa8),
    RGBColor(0xc0, 0x39, 0x2b),
    RGBColor(0x27, 0xae, 0x60),
    RGBColor(0x8e, 0x44, 0xad),
];

/// The parts of a stacked bar, bottom first, with their colours.
pub const BUSY_STALLED_IDLE: [(&str, RGBColor); 3] = [
    ("busy", RGBColor(0x2e, 0x8b, 0x57)),
    ("stalled", RGBColor(0xe6, 0x7e, 0x22)),
    ("idle", RGBColor(0xbd, 0xc3, 0xc7)),
];

/// A chart's words: its title and the axes' labels.
pub struct Labels<'a> {
    pub title: &'a str,
    pub x: &'a str,
    pub y: &'a str,
}

/// plotters' drawing errors, as this crate's.
fn drawing<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing a chart: {e:?}")
}

/// The label of segment `v` of a chart whose categories are `names`.
fn category(names: &[String], v: &SegmentValue<u32>) -> String {
    match v {
        SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
            names.get(*i as usize).cloned().unwrap_or_default()
        }
        SegmentValue::Last => String::new(),
    }
}

/// A bar chart of `bars` (category, value); `due` draws a dashed horizontal line at that value,
/// labelled `due: VALUE YLABEL`.
pub fn bars(l: &Labels, bars: &[(String, f64)], due: Option<f64>) -> Result<String> {
    let top = bars
        .iter()
        .map(|b| b.1)
        .fold(due.unwrap_or(0.0), f64::max)
        .max(1.0)
        * 1.05;
    let names: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
    let n = bars.len().max(1) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(l.title, (FONT, 13))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d((0..n).into_segmented(), 0.0..top)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(names.len().clamp(1, 20))
            .x_label_formatter(&|v| category(&names, v))
            .x_desc(l.x)
            .y_desc(l.y)
            .draw()
            .map_err(drawing)?;
        chart
            .draw_series(bars.iter().enumerate().map(|(i, (_, v))| {
                let at = |i: usize| SegmentValue::Exact(i as u32);
                let mut r = Rectangle::new([(at(i), 0.0), (at(i + 1), *v)], BAR.filled());
                r.set_margin(0, 0, 1, 1);
                r
            }))
            .map_err(drawing)?;
        if let Some(d) = due {
            let line = [(SegmentValue::Exact(0), d), (SegmentValue::Last, d)];
            chart
                .draw_series(DashedLineSeries::new(line, 4, 3, DUE.stroke_width(1)))
                .map_err(drawing)?
                .label(format!("due: {} {}", crate::cost::num(d, 0), l.y))
                .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], DUE));
            chart
                .configure_series_labels()
                .background_style(WHITE)
                .border_style(BLACK)
                .draw()
                .map_err(drawing)?;
        }
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

/// Stacked bars of shares in `[0, 1]` per category, parts bottom first as `parts` names them;
/// the y axis in percent.
pub fn stacked(
    l: &Labels,
    stacks: &[(String, Vec<f64>)],
    parts: &[(&str, RGBColor)],
) -> Result<String> {
    let names: Vec<String> = stacks.iter().map(|s| s.0.clone()).collect();
    let n = stacks.len().max(1) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(l.title, (FONT, 13))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d((0..n).into_segmented(), 0.0..1.0f64)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(names.len().clamp(1, 40))
            .x_label_formatter(&|v| category(&names, v))
            .y_labels(5)
            .y_label_formatter(&|v| format!("{}%", crate::cost::num(v * 100.0, 1)))
            .x_desc(l.x)
            .y_desc(l.y)
            .draw()
            .map_err(drawing)?;
        for (k, (name, colour)) in parts.iter().enumerate() {
            let at = |i: usize| SegmentValue::Exact(i as u32);
            let rects = stacks.iter().enumerate().map(|(i, (_, shares))| {
                let below: f64 = shares[..k].iter().sum();
                let mut r = Rectangle::new(
                    [(at(i), below), (at(i + 1), below + shares[k])],
                    colour.filled(),
                );
                r.set_margin(0, 0, 1, 1);
                r
            });
            let colour = *colour;
            chart
                .draw_series(rects)
                .map_err(drawing)?
                .label(*name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 10, y + 5)], colour.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(drawing)?;
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

/// Lines with points, one per series (name, points `(x, y)`), over integer x ticks.
pub fn lines(l: &Labels, series: &[(String, Vec<(u32, u64)>)]) -> Result<String> {
    let xs = || series.iter().flat_map(|s| s.1.iter().map(|p| p.0));
    let (x0, x1) = (xs().min().unwrap_or(0), xs().max().unwrap_or(1).max(1));
    let top = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .max()
        .unwrap_or(1)
        .max(1) as f64
        * 1.05;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (SIZE.0, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(l.title, (FONT, 13))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(x0 as f64..x1 as f64, 0.0..top)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_labels((x1 - x0 + 1) as usize)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .x_desc(l.x)
            .y_desc(l.y)
            .draw()
            .map_err(drawing)?;
        for (k, (name, pts)) in series.iter().enumerate() {
            let c = SERIES[k % SERIES.len()];
            let at = |&(x, y): &(u32, u64)| (x as f64, y as f64);
            chart
                .draw_series(LineSeries::new(pts.iter().map(at), c.stroke_width(2)))
                .map_err(drawing)?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], c.stroke_width(2)));
            chart
                .draw_series(pts.iter().map(|p| Circle::new(at(p), 2.5, c.filled())))
                .map_err(drawing)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(drawing)?;
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charts_carry_their_words_and_marks() {
        let l = Labels {
            title: "frame 1: pixels & objects",
            x: "objects",
            y: "pixels",
        };
        let b = bars(&l, &[("0".into(), 3.0), ("1".into(), 5.0)], Some(4.0)).unwrap();
        assert!(b.starts_with("<svg"), "{b}");
        assert!(b.contains("frame 1: pixels &amp; objects"), "{b}");
        assert!(b.contains("due: 4 pixels"), "{b}");
        // Two bars of the bar colour.
        assert_eq!(b.matches("#3B6EA8").count(), 2, "{b}");
        let s = stacked(
            &l,
            &[("amb".into(), vec![0.5, 0.25, 0.25])],
            &BUSY_STALLED_IDLE,
        )
        .unwrap();
        for w in ["amb", "busy", "stalled", "idle", "100%"] {
            assert!(s.contains(w), "{w}: {s}");
        }
        let p = lines(&l, &[("design-a".into(), vec![(1, 2), (2, 4)])]).unwrap();
        assert!(p.contains("design-a") && p.contains("<circle"), "{p}");
    }
}
