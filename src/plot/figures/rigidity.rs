//! The κ = 0 rigidity figures of the cone program (issue 29; docs/model.md, "Two readings of
//! γ_c").
//! - `gamma_c_readings`: per realization × direction of every family, the onset of extensive
//!   rigidity (K ≥ 0.1 G_aff) against the first-tension γ_c; on the diagonal the first
//!   tension-bearing path is already extensive, above it the first path is a string (table
//!   `rigidity`, with `networks` for the markers).
//! - `backbone`: realization 0 of each architecture at +γ_c, taut segments coloured by their
//!   dual tension over the largest, the rest faint (table `backbone`).

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::network_view::{bounds, tension_color};
use crate::io::schema::col;
use crate::plot::Drawable;
use crate::plot::kit::axes::draw_rich;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::set_marker;
use crate::plot::kit::style::{self, Dash};
use crate::plot::kit::tables::TableSet;

pub fn gamma_c_readings(t: &TableSet) -> Result<Figure> {
    let rig = t.table("rigidity")?.nonempty()?;
    let nets = t.table("networks")?;
    let mut p = Panel::new(
        "γ_{c} at first tension",
        "γ_{c} at K = 0.1 G_{aff}",
        true,
        true,
    );
    let mut span = (f64::INFINITY, 0.0_f64);
    for (i, set) in rig.distinct_str(col::SET)?.iter().enumerate() {
        let r = rig.eq(col::SET, set)?;
        let (x, y) = r.xy(col::GAMMA_C_TENSION, col::GAMMA_C_RIGID)?;
        let n = nets.eq(col::SET, set)?.nonempty()?;
        let marker = set_marker(&n.str(col::ARCH)?[0], n.f64(col::L_OVER_LC)?[0]);
        for v in x.iter().chain(&y).filter(|v| v.is_finite() && **v > 0.0) {
            span = (span.0.min(*v), span.1.max(*v));
        }
        let color = style::categorical(i);
        p.series
            .push(Series::scatter(set.as_str(), x, y, color, marker, true));
    }
    if span.1 > 0.0 {
        let ends = vec![span.0, span.1];
        p.guides.push(Series::line(
            "onset = first tension",
            ends.clone(),
            ends,
            style::GREY,
            Dash::Dotted,
        ));
    }
    Ok(Figure {
        main: p,
        insets: vec![],
    })
}

/// One network's backbone: its segments at γ_c and their tension over the largest.
#[derive(Clone, Debug)]
struct Drawn {
    set: String,
    gamma: f64,
    segments: Vec<[f64; 4]>,
    share: Vec<f64>,
    taut: usize,
    fibers: usize,
}

/// The backbone panels, side by side.
#[derive(Clone, Debug)]
pub struct Backbones {
    panels: Vec<Drawn>,
}

pub fn backbone(t: &TableSet) -> Result<Backbones> {
    let b = t.table("backbone")?.nonempty()?;
    let mut panels = Vec::new();
    for set in b.distinct_str(col::SET)? {
        let r = b.eq(col::SET, &set)?;
        let (x0, y0, x1, y1) = (r.f64("x0")?, r.f64("y0")?, r.f64("x1")?, r.f64("y1")?);
        let share = r.f64(col::TENSION)?;
        let fiber = r.f64(col::FIBER)?;
        let taut: Vec<usize> = (0..share.len()).filter(|&i| is_taut(&share, i)).collect();
        let mut fibers: Vec<u64> = taut.iter().map(|&i| fiber[i] as u64).collect();
        fibers.sort_unstable();
        fibers.dedup();
        panels.push(Drawn {
            set,
            gamma: r.scalar(col::GAMMA)?,
            segments: (0..x0.len())
                .map(|i| [x0[i], y0[i], x1[i], y1[i]])
                .collect(),
            taut: taut.len(),
            fibers: fibers.len(),
            share,
        });
    }
    Ok(Backbones { panels })
}

/// Taut as the backbone stage marks it (`conic::rigidity::TAUT_FRACTION` of the largest).
fn is_taut(share: &[f64], i: usize) -> bool {
    share[i] > crate::conic::rigidity::TAUT_FRACTION
}

/// Title rows and margins (px); the panels share one column's width.
const TOP: f64 = 105.0;
const MARGIN: f64 = 12.0;

impl Drawable for Backbones {
    fn size(&self) -> (u32, u32) {
        let side = style::SIZE.0 as f64 / self.panels.len().max(1) as f64;
        (style::SIZE.0, (side + TOP).max(420.0) as u32)
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        area.fill(&WHITE)?;
        let (w, h) = area.dim_in_pixel();
        let width = w as f64 / self.panels.len().max(1) as f64;
        for (k, d) in self.panels.iter().enumerate() {
            let left = k as f64 * width;
            let lines = [
                d.set.clone(),
                format!("γ_{{c}} = {:.4}", d.gamma),
                format!("{} taut, {} fibers", d.taut, d.fibers),
            ];
            for (i, text) in lines.iter().enumerate() {
                let at = (left + 0.5 * width, 18.0 + 30.0 * i as f64);
                draw_rich(area, text, at, 0.85 * style::LEGEND_PX, 0.5, false, &BLACK)?;
            }
            let b = bounds(&d.segments);
            let side = (b[1] - b[0]).max(b[3] - b[2]);
            let scale = (width - 2.0 * MARGIN).min(h as f64 - TOP - MARGIN) / side;
            let px = |x: f64, y: f64| {
                (
                    (left + MARGIN + (x - b[0]) * scale).round() as i32,
                    (h as f64 - MARGIN - (y - b[2]) * scale).round() as i32,
                )
            };
            let faint = RGBColor(225, 225, 225);
            let order = (0..d.share.len()).filter(|&i| !is_taut(&d.share, i));
            let order = order.chain((0..d.share.len()).filter(|&i| is_taut(&d.share, i)));
            for i in order {
                let s = d.segments[i];
                let (color, stroke) = match is_taut(&d.share, i) {
                    true => (tension_color(0.25 + 0.75 * d.share[i]), 2),
                    false => (faint, 1),
                };
                area.draw(&PathElement::new(
                    vec![px(s[0], s[1]), px(s[2], s[3])],
                    color.stroke_width(stroke),
                ))?;
            }
        }
        Ok(())
    }

    fn caption_note(&self) -> String {
        "Segments at the affine positions F(γ_c) X (the cone program's positions are not kept); 3D projected on the shear plane, every segment drawn.".into()
    }

    fn data(&self) -> Result<polars::prelude::DataFrame> {
        let mut set = Vec::new();
        let mut cols: [Vec<f64>; 6] = Default::default();
        for d in &self.panels {
            for (s, share) in d.segments.iter().zip(&d.share) {
                set.push(d.set.as_str());
                for (c, v) in cols
                    .iter_mut()
                    .zip([d.gamma, s[0], s[1], s[2], s[3], *share])
                {
                    c.push(v);
                }
            }
        }
        let [gamma, x0, y0, x1, y1, tension] = cols;
        Ok(
            polars::prelude::df!("set" => set, "gamma" => gamma, "x0" => x0, "y0" => y0, "x1" => x1, "y1" => y1, "tension" => tension)?,
        )
    }
}
