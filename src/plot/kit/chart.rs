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
    /// Horizontal error bars (low, high) per point; empty: none.
    pub x_err: Vec<(f64, f64)>,
    /// Vertical error bars (low, high) per point; empty: none.
    pub y_err: Vec<(f64, f64)>,
    /// Marker size relative to `style::MARKER_PX`.
    pub size: f64,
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
            x_err: vec![],
            y_err: vec![],
            size: 1.0,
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
            x_err: vec![],
            y_err: vec![],
            size: 1.0,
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
            x_err: vec![],
            y_err: vec![],
            size: 1.0,
        }
    }

    pub fn open(mut self) -> Self {
        self.filled = false;
        self
    }

    pub fn with_x_err(mut self, x_err: Vec<(f64, f64)>) -> Self {
        self.x_err = x_err;
        self
    }

    pub fn with_y_err(mut self, y_err: Vec<(f64, f64)>) -> Self {
        self.y_err = y_err;
        self
    }

    pub fn sized(mut self, size: f64) -> Self {
        self.size = size;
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

    /// Whether any series has a point drawable on these axes (empty insets are not drawn).
    pub fn has_data(&self) -> bool {
        let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        self.series.iter().any(|s| {
            s.x.iter()
                .zip(&s.y)
                .any(|(&x, &y)| ok(x, self.x_log) && ok(y, self.y_log))
        })
    }

    pub fn without_legend(mut self) -> Self {
        self.legend = false;
        self
    }

    fn frame(&self, rect: (f64, f64, f64, f64)) -> Frame {
        // only points drawable on both axes set the ranges
        let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        let pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.x.iter().copied().zip(s.y.iter().copied()))
            .filter(|&(x, y)| ok(x, self.x_log) && ok(y, self.y_log))
            .collect();
        let xs = pts.iter().map(|p| p.0);
        let ys = pts.iter().map(|p| p.1);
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

/// Figures stacked vertically in one image (one journal column wide), with footnote lines
/// under them (e.g. what was left out and why).
#[derive(Clone, Debug)]
pub struct Stacked {
    pub panels: Vec<Figure>,
    pub footnote: Vec<String>,
    /// Extra caption text for figures/README.md (plain text, may be empty).
    pub caption_note: String,
}

/// Height (px) of each figure of a stack of several, and of one footnote line.
const STACK_PANEL_H: u32 = 640;
const FOOTNOTE_ROW: u32 = 40;

impl Stacked {
    /// One panel keeps the usual size; more get `STACK_PANEL_H` each.
    pub fn size(&self) -> (u32, u32) {
        let n = self.panels.len() as u32;
        let h = if n <= 1 {
            style::SIZE.1
        } else {
            n * STACK_PANEL_H
        };
        (style::SIZE.0, h + FOOTNOTE_ROW * self.footnote.len() as u32)
    }
}

/// Draw a stack: each figure in its own horizontal band, then the footnote.
pub fn draw_stacked<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    st: &Stacked,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let (_, h) = area.dim_in_pixel();
    let foot = FOOTNOTE_ROW * st.footnote.len() as u32;
    let (top, bottom) = area.split_vertically(h - foot);
    for (band, fig) in top
        .split_evenly((st.panels.len().max(1), 1))
        .iter()
        .zip(&st.panels)
    {
        draw(band, fig)?;
    }
    for (i, line) in st.footnote.iter().enumerate() {
        let y = (FOOTNOTE_ROW as f64) * (i as f64 + 0.5);
        draw_rich(
            &bottom,
            line,
            (24.0, y),
            style::LEGEND_PX,
            0.0,
            false,
            &BLACK,
        )?;
    }
    Ok(())
}

/// Pixel margins (left, top, right, bottom) of the main panel.
const MARGIN: (f64, f64, f64, f64) = (190.0, 24.0, 28.0, 150.0);
/// Gap (px) between the frame and a legend placed outside it, on the right.
const OUTSIDE_GAP: f64 = 14.0;

/// A box in pixels: (left, top, right, bottom).
type Bx = (f64, f64, f64, f64);

/// Where the main frame, the insets (outer box, inner frame) and the main legend go.
struct Layout {
    frame: Frame,
    insets: Vec<(Bx, Frame)>,
    /// The emptiest free corner for the legend and how many data samples it covers.
    legend: Option<(Bx, usize)>,
}

/// Inset sizes tried, as fractions of the full inset size, largest first.
const INSET_SHRINK: [f64; 4] = [1.0, 0.88, 0.78, 0.7];

/// `inset_size` is the size of an inset box, fixed by the full plot area so that insets stay
/// legible when the frame narrows.
fn layout(fig: &Figure, rect: Bx, legend: Option<(f64, f64)>, inset_size: (f64, f64)) -> Layout {
    let frame = fig.main.frame(rect);
    let mut blocked: Vec<Bx> = Vec::new();
    let mut insets = Vec::new();
    for inset in fig.insets.iter().filter(|i| i.has_data()) {
        // An inset takes the emptiest free corner at the largest of `INSET_SHRINK` × its size
        // that covers no data (else the least covering one); its axes labels need room inside.
        let candidates = INSET_SHRINK.iter().map(|f| {
            let size = (f * inset_size.0, f * inset_size.1);
            best_box(&frame, &fig.main, size, &blocked, CORNERS)
        });
        let (outer, _) = candidates
            .clone()
            .find(|&(_, covered)| covered == 0)
            .or_else(|| candidates.min_by_key(|&(_, covered)| covered))
            .expect("INSET_SHRINK is not empty");
        blocked.push(outer);
        let s = style::INSET_SCALE;
        let inner = (
            outer.0 + 150.0 * s,
            outer.1 + 14.0,
            outer.2 - 14.0,
            outer.3 - 115.0 * s,
        );
        insets.push((outer, inset.frame(inner)));
    }
    let legend = legend.map(|size| best_box(&frame, &fig.main, size, &blocked, ANYWHERE));
    Layout {
        frame,
        insets,
        legend,
    }
}

/// Draw `fig` onto `area`. The main legend takes a corner that covers no data (nor an inset);
/// when every corner does, the frame narrows and the legend goes outside it, on the right.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let (w, h) = area.dim_in_pixel();
    let rect = (MARGIN.0, MARGIN.1, w as f64 - MARGIN.2, h as f64 - MARGIN.3);
    let size = legend_size(area, &fig.main, 1.0);
    let inset = (0.46 * (rect.2 - rect.0), 0.46 * (rect.3 - rect.1));
    let mut lay = layout(fig, rect, size, inset);
    let mut legend_box = lay.legend.map(|l| l.0);
    if let (Some(size), Some((_, covered))) = (size, lay.legend)
        && covered > 0
    {
        let right = w as f64 - 8.0 - size.0 - OUTSIDE_GAP;
        lay = layout(fig, (rect.0, rect.1, right, rect.3), None, inset);
        let left = lay.frame.right + OUTSIDE_GAP;
        legend_box = Some((left, rect.1, left + size.0, rect.1 + size.1));
    }
    draw_panel(area, &lay.frame, &fig.main, 1.0, legend_box)?;
    let shown = fig.insets.iter().filter(|i| i.has_data());
    for ((outer, f), inset) in lay.insets.iter().zip(shown) {
        let r = |v: f64| v.round() as i32;
        area.draw(&Rectangle::new(
            [(r(outer.0), r(outer.1)), (r(outer.2), r(outer.3))],
            WHITE.filled(),
        ))?;
        let s = style::INSET_SCALE;
        let at = legend_size(area, inset, s).map(|sz| best_box(f, inset, sz, &[], ANYWHERE).0);
        draw_panel(area, f, inset, s, at)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: &Frame,
    p: &Panel,
    scale: f64,
    legend_at: Option<Bx>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    // Guides under the data; lines without markers (κ = 0 curves, fits) over the markers, so a
    // curve that coincides with data stays visible.
    let (marked, lines): (Vec<&Series>, Vec<&Series>) =
        p.series.iter().partition(|s| s.marker.is_some());
    for s in p.guides.iter().chain(marked).chain(lines) {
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
    if let Some(bx) = legend_at {
        draw_legend(area, p, scale, bx)?;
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
    for (a, b) in error_bars(frame, s) {
        area.draw(&PathElement::new(
            vec![ipt(a), ipt(b)],
            s.color.stroke_width(2),
        ))?;
        let cap = 0.6 * style::MARKER_PX * scale;
        for end in [a, b].into_iter().filter(|e| frame.contains(*e)) {
            area.draw(&PathElement::new(
                vec![ipt((end.0, end.1 - cap)), ipt((end.0, end.1 + cap))],
                s.color.stroke_width(2),
            ))?;
        }
    }
    for run in pixel_runs(frame, s) {
        if let Some(d) = s.line {
            let mut phase = 0.0;
            for seg in run.windows(2) {
                if let Some((a, b)) = clip(frame, seg[0], seg[1]) {
                    for (p, q) in dashes(a, b, style::dash_pattern(d), &mut phase) {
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
                let r = style::MARKER_PX * scale * s.size;
                draw_marker(area, p, m, r, &s.color, s.filled)?;
            }
        }
    }
    Ok(())
}

/// The error bars of a series in pixels (horizontal, then vertical), clipped to the frame.
fn error_bars(frame: &Frame, s: &Series) -> Vec<((f64, f64), (f64, f64))> {
    let usable = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
    let (xl, yl) = (frame.x.log, frame.y.log);
    let horizontal = s
        .x_err
        .iter()
        .zip(&s.y)
        .filter(|((lo, hi), y)| usable(*lo, xl) && usable(*hi, xl) && usable(**y, yl))
        .filter_map(|(&(lo, hi), &y)| clip(frame, frame.px(lo, y), frame.px(hi, y)));
    let vertical = s
        .y_err
        .iter()
        .zip(&s.x)
        .filter(|((lo, hi), x)| usable(*lo, yl) && usable(*hi, yl) && usable(**x, xl))
        .filter_map(|(&(lo, hi), &x)| clip(frame, frame.px(x, lo), frame.px(x, hi)));
    horizontal.chain(vertical).collect()
}

/// Pixel samples of everything drawn in a panel: markers, points every few px along lines
/// and error bars, and note anchors (what a legend or an inset must not cover).
fn occupied(frame: &Frame, p: &Panel) -> Vec<(f64, f64)> {
    let step = 5.0;
    let mut out = Vec::new();
    let mut sample = |a: (f64, f64), b: (f64, f64)| {
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / step).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    };
    for s in p.series.iter().chain(&p.guides) {
        for run in pixel_runs(frame, s) {
            if s.line.is_some() {
                for seg in run.windows(2) {
                    if let Some((a, b)) = clip(frame, seg[0], seg[1]) {
                        sample(a, b);
                    }
                }
            }
            for q in run.into_iter().filter(|q| frame.contains(*q)) {
                sample(q, q);
            }
        }
        for (a, b) in error_bars(frame, s) {
            sample(a, b);
        }
    }
    for n in &p.notes {
        let at = frame.px(n.x, n.y);
        if frame.contains(at) {
            sample(at, at);
        }
    }
    out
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

/// The "on" pieces of a dashed line from a to b. `phase` is the distance along the pattern at
/// a and is advanced to b, so that the dashes of a polyline run on across its vertices (a
/// densely sampled curve would otherwise restart its pattern at every vertex and look solid).
fn dashes(
    a: (f64, f64),
    b: (f64, f64),
    pattern: &[f64],
    phase: &mut f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let period: f64 = pattern.iter().sum();
    if pattern.is_empty() || period <= 0.0 || len == 0.0 {
        return vec![(a, b)];
    }
    let at = |t: f64| (a.0 + (b.0 - a.0) * t / len, a.1 + (b.1 - a.1) * t / len);
    let (mut into, mut k) = (phase.rem_euclid(period), 0);
    while into >= pattern[k] {
        into -= pattern[k];
        k = (k + 1) % pattern.len();
    }
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < len {
        let end = (t + pattern[k] - into).min(len);
        if k % 2 == 0 {
            out.push((at(t), at(end)));
        }
        (into, k) = (0.0, (k + 1) % pattern.len());
        t = end;
    }
    *phase += len;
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
        Marker::Ring => area.draw(&Circle::new(ipt(c), r as i32, color.stroke_width(3)))?,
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

/// Where a box may go, as fractions of the free width and height, in order of preference.
const CORNERS: &[(f64, f64)] = &[(1.0, 0.0), (0.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
/// The corners, then the middles of the edges, then the centre (legends).
const ANYWHERE: &[(f64, f64)] = &[
    (1.0, 0.0),
    (0.0, 0.0),
    (1.0, 1.0),
    (0.0, 1.0),
    (0.5, 0.0),
    (0.5, 1.0),
    (0.0, 0.5),
    (1.0, 0.5),
    (0.5, 0.5),
];

/// The box of size `size` inside the frame, at one of `positions`, covering the fewest drawn
/// samples and no `blocked` box (the first such position wins ties), and how many samples it
/// covers.
fn best_box(
    frame: &Frame,
    p: &Panel,
    size: (f64, f64),
    blocked: &[Bx],
    positions: &[(f64, f64)],
) -> (Bx, usize) {
    let pad = 16.0;
    let (l, t) = (frame.left + pad, frame.top + pad);
    let (free_w, free_h) = (
        frame.right - pad - l - size.0,
        frame.bottom - pad - t - size.1,
    );
    let pts = occupied(frame, p);
    let cost = |bx: Bx| -> usize {
        let overlap = blocked
            .iter()
            .any(|o| bx.0 < o.2 && o.0 < bx.2 && bx.1 < o.3 && o.1 < bx.3);
        let inside = pts
            .iter()
            .filter(|q| {
                q.0 >= bx.0 - 8.0 && q.0 <= bx.2 + 8.0 && q.1 >= bx.1 - 8.0 && q.1 <= bx.3 + 8.0
            })
            .count();
        inside + if overlap { 1_000_000_000 } else { 0 }
    };
    positions
        .iter()
        .map(|&(fx, fy)| {
            let (x, y) = (l + fx * free_w, t + fy * free_h);
            let bx = (x, y, x + size.0, y + size.1);
            (bx, cost(bx))
        })
        .min_by_key(|c| c.1)
        .expect("at least one position")
}

/// The legend entries of a panel: labelled series, then labelled guides.
fn legend_entries(p: &Panel) -> Vec<&Series> {
    if !p.legend {
        return vec![];
    }
    p.series
        .iter()
        .chain(&p.guides)
        .filter(|s| !s.label.is_empty())
        .collect()
}

/// Size (px) of a panel's legend box; `None` without entries.
fn legend_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    scale: f64,
) -> Option<(f64, f64)> {
    let entries = legend_entries(p);
    if entries.is_empty() {
        return None;
    }
    let fs = style::LEGEND_PX * scale;
    let text_w = entries
        .iter()
        .map(|s| rich_width(area, &s.label, fs))
        .fold(0.0, f64::max);
    Some((
        2.2 * fs + 0.5 * fs + text_w + 0.6 * fs,
        1.3 * fs * entries.len() as f64 + 0.4 * fs,
    ))
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    scale: f64,
    bx: Bx,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let fs = style::LEGEND_PX * scale;
    let row = 1.3 * fs;
    let sample = 2.2 * fs;
    let r = |v: f64| v.round() as i32;
    area.draw(&Rectangle::new(
        [(r(bx.0), r(bx.1)), (r(bx.2), r(bx.3))],
        WHITE.mix(0.85).filled(),
    ))?;
    for (i, s) in legend_entries(p).iter().enumerate() {
        let y = bx.1 + 0.2 * fs + row * (i as f64 + 0.5);
        let (x0, x1) = (bx.0 + 0.3 * fs, bx.0 + 0.3 * fs + sample);
        if let Some(d) = s.line {
            for (a, b) in dashes((x0, y), (x1, y), style::dash_pattern(d), &mut 0.0) {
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
                style::MARKER_PX * scale * s.size.min(1.6),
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
        let d = dashes((0.0, 0.0), (280.0, 0.0), &[18.0, 10.0], &mut 0.0);
        let on: f64 = d.iter().map(|(a, b)| b.0 - a.0).sum();
        assert!((on - 180.0).abs() < 1e-9, "{on}");
    }

    #[test]
    fn dashes_run_on_across_the_vertices_of_a_polyline() {
        // 28 segments of 10 px: as many dashes as one 280 px line, not one per segment
        let mut phase = 0.0;
        let pieces: Vec<_> = (0..28)
            .flat_map(|i| {
                let x = 10.0 * i as f64;
                dashes((x, 0.0), (x + 10.0, 0.0), &[18.0, 10.0], &mut phase)
            })
            .collect();
        let on: f64 = pieces.iter().map(|(a, b)| b.0 - a.0).sum();
        assert!((on - 180.0).abs() < 1e-9, "{on}");
        assert!((phase - 280.0).abs() < 1e-12);
    }

    #[test]
    fn a_line_between_far_points_blocks_the_corners_it_crosses() {
        let mut p = Panel::new("x", "y", false, false);
        // one diagonal line from bottom left to top right, only its end points are markers
        p.series.push(Series::line(
            "a",
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            style::BLACK,
            Dash::Solid,
        ));
        let f = Frame {
            right: 400.0,
            bottom: 400.0,
            ..frame()
        };
        let (bx, covered) = best_box(&f, &p, (60.0, 60.0), &[], CORNERS);
        assert_eq!(covered, 0, "{bx:?}");
        // the free corners are top left and bottom right (pixel y grows downwards)
        assert!((bx.0 < 200.0) == (bx.1 < 200.0), "{bx:?}");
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
        let (bx, covered) = best_box(&f, &p, (30.0, 30.0), &[], CORNERS);
        assert!(bx.1 > 50.0 && covered == 0, "{bx:?}");
    }
}
