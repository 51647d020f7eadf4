//! The figure model every figure module fills in (panels of series, guides, notes, insets) and
//! its renderer, generic over the PNG and SVG backends.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{Frame, Scale, draw_rich, rich_width};
use super::style::{self, Dash, Marker};

/// One plotted data set. `line: None` draws markers only; `marker: None` a line only.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (rich-text markup); empty: not in the legend.
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub color: RGBColor,
    pub marker: Option<Marker>,
    pub filled: bool,
    pub line: Option<Dash>,
}

impl Series {
    /// Markers joined by a line.
    pub fn points(
        label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        color: RGBColor,
        marker: Marker,
        dash: Dash,
    ) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            color,
            marker: Some(marker),
            filled: true,
            line: Some(dash),
        }
    }

    /// Markers only (open when `filled` is false).
    pub fn scatter(
        label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        color: RGBColor,
        marker: Marker,
        filled: bool,
    ) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            color,
            marker: Some(marker),
            filled,
            line: None,
        }
    }

    /// A line without markers (fits, guides, κ = 0 curves).
    pub fn line(
        label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        color: RGBColor,
        dash: Dash,
    ) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            color,
            marker: None,
            filled: false,
            line: Some(dash),
        }
    }

    pub fn open(mut self) -> Self {
        self.filled = false;
        self
    }
}

/// Text placed at a data position (regime labels, slopes).
#[derive(Clone, Debug)]
pub struct Note {
    pub x: f64,
    pub y: f64,
    pub text: String,
}

/// One set of axes.
#[derive(Clone, Debug)]
pub struct Panel {
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub series: Vec<Series>,
    /// Drawn but not used to set the axis ranges (guides such as γ ∝ slope lines).
    pub guides: Vec<Series>,
    pub notes: Vec<Note>,
    pub legend: bool,
    /// Fixed axis ranges; `None`: cover the series.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    pub fn new(x_label: &str, y_label: &str, x_log: bool, y_log: bool) -> Self {
        Panel {
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log,
            y_log,
            series: vec![],
            guides: vec![],
            notes: vec![],
            legend: true,
            x_range: None,
            y_range: None,
        }
    }

    pub fn without_legend(mut self) -> Self {
        self.legend = false;
        self
    }

    fn frame(&self, rect: (f64, f64, f64, f64)) -> Frame {
        let xs = self.series.iter().flat_map(|s| s.x.iter().copied());
        let ys = self.series.iter().flat_map(|s| s.y.iter().copied());
        let fallback = |log| Scale {
            lo: if log { 0.1 } else { 0.0 },
            hi: 1.0,
            log,
        };
        Frame {
            left: rect.0,
            top: rect.1,
            right: rect.2,
            bottom: rect.3,
            x: self
                .x_range
                .map(|(lo, hi)| Scale {
                    lo,
                    hi,
                    log: self.x_log,
                })
                .or_else(|| Scale::covering(xs, self.x_log))
                .unwrap_or(fallback(self.x_log)),
            y: self
                .y_range
                .map(|(lo, hi)| Scale {
                    lo,
                    hi,
                    log: self.y_log,
                })
                .or_else(|| Scale::covering(ys, self.y_log))
                .unwrap_or(fallback(self.y_log)),
        }
    }
}

/// A figure: the main panel and insets drawn as sub-areas of it.
#[derive(Clone, Debug)]
pub struct Figure {
    pub main: Panel,
    pub insets: Vec<Panel>,
}

/// Pixel margins (left, top, right, bottom) of the main panel.
const MARGIN: (f64, f64, f64, f64) = (190.0, 24.0, 28.0, 150.0);

/// Draw `fig` onto `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let (w, h) = area.dim_in_pixel();
    let rect = (MARGIN.0, MARGIN.1, w as f64 - MARGIN.2, h as f64 - MARGIN.3);
    let frame = fig.main.frame(rect);
    let mut blocked: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut inset_frames = Vec::new();
    for inset in &fig.insets {
        // An inset takes the emptiest free corner; its own axes labels need room inside it.
        let (iw, ih) = (0.46 * (rect.2 - rect.0), 0.46 * (rect.3 - rect.1));
        let outer = best_corner(&frame, &fig.main, (iw, ih), &blocked);
        blocked.push(outer);
        let s = style::INSET_SCALE;
        let inner = (
            outer.0 + 150.0 * s,
            outer.1 + 14.0,
            outer.2 - 14.0,
            outer.3 - 115.0 * s,
        );
        inset_frames.push((outer, inset.frame(inner), inset));
    }
    draw_panel(area, &frame, &fig.main, 1.0, &blocked)?;
    for (outer, f, inset) in inset_frames {
        let r = |v: f64| v.round() as i32;
        area.draw(&Rectangle::new(
            [(r(outer.0), r(outer.1)), (r(outer.2), r(outer.3))],
            WHITE.filled(),
        ))?;
        draw_panel(area, &f, inset, style::INSET_SCALE, &[])?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: &Frame,
    p: &Panel,
    scale: f64,
    blocked: &[(f64, f64, f64, f64)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for s in p.guides.iter().chain(&p.series) {
        draw_series(area, frame, s, scale)?;
    }
    for n in &p.notes {
        let at = frame.px(n.x, n.y);
        if frame.contains(at) {
            draw_rich(
                area,
                &n.text,
                at,
                style::LEGEND_PX * scale,
                0.5,
                false,
                &BLACK,
            )?;
        }
    }
    frame.draw_axes(area, &p.x_label, &p.y_label, scale)?;
    if p.legend {
        draw_legend(area, frame, p, scale, blocked)?;
    }
    Ok(())
}

/// Points of a series in pixels, split into runs of finite, drawable values.
fn pixel_runs(frame: &Frame, s: &Series) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![vec![]];
    for (&x, &y) in s.x.iter().zip(&s.y) {
        let ok = x.is_finite()
            && y.is_finite()
            && (!frame.x.log || x > 0.0)
            && (!frame.y.log || y > 0.0);
        if ok {
            runs.last_mut().unwrap().push(frame.px(x, y));
        } else if !runs.last().unwrap().is_empty() {
            runs.push(vec![]);
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

fn draw_series<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: &Frame,
    s: &Series,
    scale: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let width = ((style::LINE_PX as f64) * scale).max(2.0) as u32;
    for run in pixel_runs(frame, s) {
        if let Some(d) = s.line {
            for seg in run.windows(2) {
                if let Some((a, b)) = clip(frame, seg[0], seg[1]) {
                    for (p, q) in dashes(a, b, style::dash_pattern(d)) {
                        area.draw(&PathElement::new(
                            vec![ipt(p), ipt(q)],
                            s.color.stroke_width(width),
                        ))?;
                    }
                }
            }
        }
        if let Some(m) = s.marker {
            for &p in run.iter().filter(|p| frame.contains(**p)) {
                draw_marker(area, p, m, style::MARKER_PX * scale, &s.color, s.filled)?;
            }
        }
    }
    Ok(())
}

fn ipt(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

/// Clip a segment to the frame (Liang–Barsky).
fn clip(f: &Frame, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - f.left),
        (dx, f.right - a.0),
        (-dy, a.1 - f.top),
        (dy, f.bottom - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t)
            } else {
                t1 = t1.min(t)
            }
        }
    }
    (t0 <= t1).then(|| {
        (
            (a.0 + t0 * dx, a.1 + t0 * dy),
            (a.0 + t1 * dx, a.1 + t1 * dy),
        )
    })
}

/// Split a segment into the "on" pieces of a dash pattern (whole segment if solid).
fn dashes(a: (f64, f64), b: (f64, f64), pattern: &[f64]) -> Vec<((f64, f64), (f64, f64))> {
    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    if pattern.is_empty() || len == 0.0 {
        return vec![(a, b)];
    }
    let at = |t: f64| (a.0 + (b.0 - a.0) * t / len, a.1 + (b.1 - a.1) * t / len);
    let mut out = Vec::new();
    let (mut t, mut k) = (0.0, 0);
    while t < len {
        let end = (t + pattern[k % pattern.len()]).min(len);
        if k % 2 == 0 {
            out.push((at(t), at(end)));
        }
        t = end;
        k += 1;
    }
    out
}

fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: (f64, f64),
    m: Marker,
    r: f64,
    color: &RGBColor,
    filled: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let st = if filled {
        color.filled()
    } else {
        color.stroke_width(2)
    };
    let poly = |pts: &[(f64, f64)]| -> Vec<(i32, i32)> {
        pts.iter()
            .map(|&(x, y)| ipt((c.0 + x * r, c.1 + y * r)))
            .collect()
    };
    let outline = |pts: Vec<(i32, i32)>| {
        let mut closed = pts.clone();
        closed.push(pts[0]);
        closed
    };
    match m {
        Marker::Circle => {
            if !filled {
                area.draw(&Circle::new(ipt(c), r as i32, WHITE.filled()))?;
            }
            area.draw(&Circle::new(ipt(c), r as i32, st))?
        }
        Marker::Cross | Marker::Plus => {
            let d = if m == Marker::Cross { 0.8 } else { 1.1 };
            let (a, b) = if m == Marker::Cross {
                ((d, d), (d, -d))
            } else {
                ((d, 0.0), (0.0, d))
            };
            for (x, y) in [a, b] {
                area.draw(&PathElement::new(
                    poly(&[(-x, -y), (x, y)]),
                    color.stroke_width(3),
                ))?;
            }
        }
        _ => {
            let shape: &[(f64, f64)] = match m {
                Marker::Square => &[(-0.85, -0.85), (0.85, -0.85), (0.85, 0.85), (-0.85, 0.85)],
                Marker::TriangleUp => &[(0.0, -1.15), (1.0, 0.7), (-1.0, 0.7)],
                Marker::TriangleDown => &[(0.0, 1.15), (1.0, -0.7), (-1.0, -0.7)],
                _ => &[(0.0, -1.2), (1.0, 0.0), (0.0, 1.2), (-1.0, 0.0)],
            };
            let pts = poly(shape);
            if filled {
                area.draw(&Polygon::new(pts, color.filled()))?;
            } else {
                area.draw(&Polygon::new(pts.clone(), WHITE.filled()))?;
                area.draw(&PathElement::new(outline(pts), color.stroke_width(2)))?;
            }
        }
    }
    Ok(())
}

/// Choose the corner box of size `size` inside the frame covering the fewest data points and
/// no `blocked` box.
fn best_corner(
    frame: &Frame,
    p: &Panel,
    size: (f64, f64),
    blocked: &[(f64, f64, f64, f64)],
) -> (f64, f64, f64, f64) {
    let pad = 16.0;
    let (l, t, r, b) = (
        frame.left + pad,
        frame.top + pad,
        frame.right - pad,
        frame.bottom - pad,
    );
    let corners = [
        (r - size.0, t),
        (l, t),
        (r - size.0, b - size.1),
        (l, b - size.1),
    ];
    let pts: Vec<(f64, f64)> = p
        .series
        .iter()
        .chain(&p.guides)
        .flat_map(|s| pixel_runs(frame, s))
        .flatten()
        .collect();
    let cost = |bx: (f64, f64, f64, f64)| -> f64 {
        let overlap = blocked
            .iter()
            .any(|o| bx.0 < o.2 && o.0 < bx.2 && bx.1 < o.3 && o.1 < bx.3);
        let inside = pts
            .iter()
            .filter(|q| {
                q.0 >= bx.0 - 8.0 && q.0 <= bx.2 + 8.0 && q.1 >= bx.1 - 8.0 && q.1 <= bx.3 + 8.0
            })
            .count();
        inside as f64 + if overlap { 1e9 } else { 0.0 }
    };
    corners
        .iter()
        .map(|&(x, y)| (x, y, x + size.0, y + size.1))
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
        .expect("four corners")
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: &Frame,
    p: &Panel,
    scale: f64,
    blocked: &[(f64, f64, f64, f64)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries: Vec<&Series> = p
        .series
        .iter()
        .chain(&p.guides)
        .filter(|s| !s.label.is_empty())
        .collect();
    if entries.is_empty() {
        return Ok(());
    }
    let fs = style::LEGEND_PX * scale;
    let row = 1.3 * fs;
    let sample = 2.2 * fs;
    let text_w = entries
        .iter()
        .map(|s| rich_width(area, &s.label, fs))
        .fold(0.0, f64::max);
    let size = (
        sample + 0.5 * fs + text_w + 0.6 * fs,
        row * entries.len() as f64 + 0.4 * fs,
    );
    let bx = best_corner(frame, p, size, blocked);
    let r = |v: f64| v.round() as i32;
    area.draw(&Rectangle::new(
        [(r(bx.0), r(bx.1)), (r(bx.2), r(bx.3))],
        WHITE.mix(0.85).filled(),
    ))?;
    for (i, s) in entries.iter().enumerate() {
        let y = bx.1 + 0.2 * fs + row * (i as f64 + 0.5);
        let (x0, x1) = (bx.0 + 0.3 * fs, bx.0 + 0.3 * fs + sample);
        if let Some(d) = s.line {
            for (a, b) in dashes((x0, y), (x1, y), style::dash_pattern(d)) {
                area.draw(&PathElement::new(
                    vec![ipt(a), ipt(b)],
                    s.color
                        .stroke_width((style::LINE_PX as f64 * scale).max(2.0) as u32),
                ))?;
            }
        }
        if let Some(m) = s.marker {
            draw_marker(
                area,
                (0.5 * (x0 + x1), y),
                m,
                style::MARKER_PX * scale,
                &s.color,
                s.filled,
            )?;
        }
        draw_rich(area, &s.label, (x1 + 0.5 * fs, y), fs, 0.0, false, &BLACK)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            left: 0.0,
            top: 0.0,
            right: 100.0,
            bottom: 100.0,
            x: Scale {
                lo: 0.0,
                hi: 1.0,
                log: false,
            },
            y: Scale {
                lo: 0.0,
                hi: 1.0,
                log: false,
            },
        }
    }

    #[test]
    fn clipping_keeps_the_inside_part() {
        let (a, b) = clip(&frame(), (-50.0, 50.0), (50.0, 50.0)).unwrap();
        assert_eq!((a, b), ((0.0, 50.0), (50.0, 50.0)));
        assert!(clip(&frame(), (-50.0, -1.0), (150.0, -1.0)).is_none());
    }

    #[test]
    fn dashes_cover_the_on_fraction() {
        let d = dashes((0.0, 0.0), (280.0, 0.0), &[18.0, 10.0]);
        let on: f64 = d.iter().map(|(a, b)| b.0 - a.0).sum();
        assert!((on - 180.0).abs() < 1e-9, "{on}");
    }

    #[test]
    fn legend_avoids_the_data() {
        let mut p = Panel::new("x", "y", false, false);
        // data fill the upper half: the legend must go to a lower corner
        p.series.push(Series::scatter(
            "a",
            vec![0.1, 0.5, 0.9, 0.2, 0.8],
            vec![0.9, 0.95, 0.9, 0.8, 0.85],
            style::BLACK,
            Marker::Circle,
            true,
        ));
        let f = Frame {
            y: Scale {
                lo: 0.0,
                hi: 1.0,
                log: false,
            },
            ..frame()
        };
        let bx = best_corner(&f, &p, (30.0, 30.0), &[]);
        assert!(bx.1 > 50.0, "{bx:?}");
    }
}
