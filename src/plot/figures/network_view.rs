//! `network_<arch>`: the network undeformed (left) and at a large strain (right), segments
//! coloured by tension (blue compression, grey zero, red tension) with a colour bar. Large
//! networks are drawn through a square window ([`window`]: 16 lattice spacings of the
//! triangular lattice, 3 rod lengths of Mikado; the FCC slab whole) at the centre of the
//! undeformed network, the same segments in both states, so that single segments stay
//! readable; the caption states the window.
//! Table `view_<arch>`: one row per segment and state: state (undeformed | strained),
//! gamma, x0, y0, x1, y1 (segment end points, deformed, unwrapped; 3D networks as a slab
//! projected on the shear plane), tension (f64, the segment's axial force).

use crate::io::schema::col;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::Drawable;
use crate::plot::kit::axes::draw_rich;
use crate::plot::kit::style;
use crate::plot::kit::tables::TableSet;

/// One state of the network.
#[derive(Clone, Debug)]
pub struct State {
    pub gamma: f64,
    pub segments: Vec<[f64; 4]>,
    pub tension: Vec<f64>,
}

/// Both states and the symmetric tension range of the colour bar.
#[derive(Clone, Debug)]
pub struct NetworkView {
    pub arch: String,
    pub states: [State; 2],
    pub t_max: f64,
    /// Side of the drawn window over the side of the whole network (1: all of it).
    pub window: (f64, f64),
}

/// Side of the zoom window of an architecture and its unit (lengths are in lattice spacings,
/// Mikado in rod lengths); `None`: drawn whole.
pub fn window(arch: &str) -> Option<(f64, &'static str)> {
    match arch {
        "triangular" => Some((16.0, "lattice spacings")),
        "mikado" => Some((3.0, "rod lengths")),
        _ => None,
    }
}

/// Keep the segments whose undeformed midpoint lies in a centred square of side `w`, in both
/// states; returns (drawn side, network side) in length units.
fn zoom(states: &mut [State; 2], w: Option<f64>) -> (f64, f64) {
    let u = &states[0].segments;
    let mid = |s: &[f64; 4]| (0.5 * (s[0] + s[2]), 0.5 * (s[1] + s[3]));
    let (mut xl, mut xh, mut yl, mut yh) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for m in u
        .iter()
        .map(mid)
        .filter(|m| m.0.is_finite() && m.1.is_finite())
    {
        (xl, xh, yl, yh) = (xl.min(m.0), xh.max(m.0), yl.min(m.1), yh.max(m.1));
    }
    let side = (xh - xl).max(yh - yl);
    let Some(w) = w.filter(|&w| w < 0.8 * side && states[1].segments.len() == u.len()) else {
        return (side, side);
    };
    let c = (0.5 * (xl + xh), 0.5 * (yl + yh));
    let keep: Vec<bool> = u
        .iter()
        .map(|s| {
            let m = mid(s);
            (m.0 - c.0).abs() <= 0.5 * w && (m.1 - c.1).abs() <= 0.5 * w
        })
        .collect();
    for st in states.iter_mut() {
        let mut k = keep.iter();
        st.segments.retain(|_| *k.next().expect("same length"));
        let mut k = keep.iter();
        st.tension.retain(|_| *k.next().expect("same length"));
    }
    (w, side)
}

/// Read `view_<arch>`.
pub fn view(t: &TableSet, arch: &str) -> Result<NetworkView> {
    let table = t.table(&format!("view_{arch}"))?.nonempty()?;
    let state = |name: &str| -> Result<State> {
        let r = table.eq("state", name)?.nonempty()?;
        let (x0, y0, x1, y1) = (r.f64("x0")?, r.f64("y0")?, r.f64("x1")?, r.f64("y1")?);
        Ok(State {
            gamma: r.scalar(col::GAMMA)?,
            segments: (0..x0.len())
                .map(|i| [x0[i], y0[i], x1[i], y1[i]])
                .collect(),
            tension: r.f64("tension")?,
        })
    };
    let mut states = [state("undeformed")?, state("strained")?];
    let window = zoom(&mut states, window(arch).map(|w| w.0));
    let t_max = states
        .iter()
        .flat_map(|s| s.tension.iter())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    Ok(NetworkView {
        arch: arch.to_string(),
        states,
        t_max: if t_max > 0.0 { t_max } else { 1.0 },
        window,
    })
}

/// (x min, x max, y min, y max) of the finite segment end points.
pub(super) fn bounds(segments: &[[f64; 4]]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for s in segments {
        for (x, y) in [(s[0], s[1]), (s[2], s[3])] {
            if x.is_finite() && y.is_finite() {
                b = [b[0].min(x), b[1].max(x), b[2].min(y), b[3].max(y)];
            }
        }
    }
    b
}

/// Diverging colour: blue (−1) — light grey (0) — red (+1).
pub fn tension_color(f: f64) -> RGBColor {
    let f = f.clamp(-1.0, 1.0);
    let grey = (190.0, 190.0, 190.0);
    let end = if f < 0.0 {
        (30.0, 70.0, 200.0)
    } else {
        (200.0, 30.0, 30.0)
    };
    let a = f.abs();
    let mix = |g: f64, e: f64| (g + a * (e - g)).round() as u8;
    RGBColor(mix(grey.0, end.0), mix(grey.1, end.1), mix(grey.2, end.2))
}

/// Layout of the two states side by side at one scale, each panel as wide as its state.
struct Layout {
    /// px per length unit.
    scale: f64,
    /// Left edge (px) and bounds of each state.
    panels: [(f64, [f64; 4]); 2],
    height: f64,
}

/// Width of the colour bar column, the title row and the margins (px).
const BAR_W: f64 = 120.0;
const TOP: f64 = 70.0;
const MARGIN: f64 = 20.0;

impl NetworkView {
    /// The figure is as tall as the states need (at least room for the colour bar), so that a
    /// sheared network twice as wide as tall leaves no empty band above and below.
    fn layout(&self) -> Layout {
        let (w, h_max) = (style::SIZE.0 as f64, style::SIZE.1 as f64);
        let b = [
            bounds(&self.states[0].segments),
            bounds(&self.states[1].segments),
        ];
        let widths: f64 = b.iter().map(|b| b[1] - b[0]).sum();
        let tallest = b.iter().map(|b| b[3] - b[2]).fold(0.0, f64::max);
        let scale = ((w - BAR_W - 3.0 * MARGIN) / widths).min((h_max - TOP - MARGIN) / tallest);
        let left0 = MARGIN;
        let left1 = left0 + (b[0][1] - b[0][0]) * scale + MARGIN;
        Layout {
            scale,
            panels: [(left0, b[0]), (left1, b[1])],
            height: (TOP + tallest * scale + MARGIN).clamp(420.0, h_max),
        }
    }
}

impl Drawable for NetworkView {
    fn size(&self) -> (u32, u32) {
        (style::SIZE.0, self.layout().height.round() as u32)
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        area.fill(&WHITE)?;
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (w as f64, h as f64);
        let Layout { scale, panels, .. } = self.layout();
        // thicker segments when few are drawn (a zoomed window)
        let width = if self.window.0 < self.window.1 { 4 } else { 3 };
        for (s, (left, b)) in self.states.iter().zip(panels) {
            let [xl, xh, yl, yh] = b;
            let title = if s.gamma == 0.0 {
                "undeformed".to_string()
            } else {
                format!("γ = {}", s.gamma)
            };
            draw_rich(
                area,
                &title,
                (left + 0.5 * (xh - xl) * scale, 35.0),
                style::LABEL_PX,
                0.5,
                false,
                &BLACK,
            )?;
            let oy = TOP + 0.5 * (h - TOP - MARGIN + (yh - yl) * scale);
            let px = |x: f64, y: f64| {
                (
                    (left + (x - xl) * scale).round() as i32,
                    (oy - (y - yl) * scale).round() as i32,
                )
            };
            for (seg, t) in s.segments.iter().zip(&s.tension) {
                let c = tension_color(t / self.t_max);
                area.draw(&PathElement::new(
                    vec![px(seg[0], seg[1]), px(seg[2], seg[3])],
                    c.stroke_width(width),
                ))?;
            }
        }
        draw_colour_bar(area, self.t_max, w, h)
    }

    fn caption_note(&self) -> String {
        let (w, side) = self.window;
        match window(&self.arch) {
            Some((_, unit)) if w < side => format!(
                "Drawn: the central {w} × {w} {unit} of the undeformed network (about {side:.0} wide), the same segments in both states."
            ),
            _ => String::new(),
        }
    }

    fn data(&self) -> Result<polars::prelude::DataFrame> {
        let rows = self.states.iter().flat_map(|s| {
            s.segments
                .iter()
                .zip(&s.tension)
                .map(move |(g, t)| (s.gamma, g, *t))
        });
        let (mut state, mut cols): (Vec<&str>, [Vec<f64>; 6]) = (vec![], Default::default());
        for (gamma, g, t) in rows {
            state.push(if gamma == 0.0 {
                "undeformed"
            } else {
                "strained"
            });
            for (c, v) in cols.iter_mut().zip([gamma, g[0], g[1], g[2], g[3], t]) {
                c.push(v);
            }
        }
        let [gamma, x0, y0, x1, y1, tension] = cols;
        Ok(
            polars::prelude::df!("state" => state, "gamma" => gamma, "x0" => x0, "y0" => y0, "x1" => x1, "y1" => y1, "tension" => tension)?,
        )
    }
}

/// The tension colour bar at the right edge, from −t_max to t_max.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t_max: f64,
    w: f64,
    h: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (bx, b0, b1) = (w - BAR_W + 20.0, TOP + 40.0, h - 60.0);
    for i in 0..100 {
        let f = 1.0 - 2.0 * i as f64 / 99.0;
        let y = b0 + (b1 - b0) * i as f64 / 100.0;
        let y2 = b0 + (b1 - b0) * (i + 1) as f64 / 100.0;
        area.draw(&Rectangle::new(
            [
                (bx as i32, y as i32),
                ((bx + 28.0) as i32, y2.ceil() as i32),
            ],
            tension_color(f).filled(),
        ))?;
    }
    let lab = |v: f64| crate::plot::kit::families::number(v);
    let labels = [
        (lab(t_max), b0 - 22.0),
        (lab(-t_max), b1 + 22.0),
        ("tension".to_string(), TOP - 25.0),
    ];
    for (text, y) in labels {
        draw_rich(
            area,
            &text,
            (bx + 14.0, y),
            style::LEGEND_PX,
            0.5,
            false,
            &BLACK,
        )?;
    }
    Ok(())
}
