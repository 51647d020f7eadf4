//! Issue 20's size step (claims size_step_gamma_c, size_step_g): each compared family at its
//! paper size and one size away. Top: the registered γ_c against the box size (W, or n cells), filled
//! the ensemble value (median over sweeps), open each realization's. Bottom: Ḡ(step)/Ḡ(family)
//! against κ̃, Ḡ the mean linear G over realizations, inside the claims' band (|ΔG|/mean ≤ 0.2).

use anyhow::Result;

use super::sets;
use crate::io::schema::col;
use crate::plot::kit::chart::{Figure, Panel, Series, Stacked};
use crate::plot::kit::families::set_marker;
use crate::plot::kit::style::{self, Dash};
use crate::plot::kit::tables::TableSet;

/// The claims' tolerance on |a − b|/mean, as the ratio b/a it allows: (1 + t/2)/(1 − t/2).
const BAND: f64 = 1.1 / 0.9;

/// (box size, arch, L/l_c) of `set` from its networks row.
fn size_of(t: &TableSet, set: &str) -> Result<(f64, String, f64)> {
    let n = t.table("networks")?.eq(col::SET, set)?.nonempty()?;
    let arch = n.str(col::ARCH)?.remove(0);
    Ok((n.f64(col::SIZE)?[0], arch, n.f64(col::L_OVER_LC)?[0]))
}

/// γ_c of `set` at κ̃ = 0: the ensemble value and each realization's (finite ones only).
fn gamma_cs(t: &TableSet, set: &str) -> Result<(f64, Vec<f64>)> {
    let o = t.table("observables")?.eq(col::SET, set)?;
    let o = o.eq(col::KAPPA_TILDE, "0")?.nonempty()?;
    let (real, gc) = (o.f64(col::REALIZATION)?, o.f64(col::GAMMA_C)?);
    let ensemble = real
        .iter()
        .zip(&gc)
        .find(|(r, _)| **r < 0.0)
        .map_or(f64::NAN, |(_, g)| *g);
    let each = real
        .iter()
        .zip(&gc)
        .filter(|(r, g)| **r >= 0.0 && g.is_finite());
    Ok((ensemble, each.map(|(_, g)| *g).collect()))
}

/// Mean converged linear G of `set` per κ̃, in κ̃ order.
fn mean_g(t: &TableSet, set: &str) -> Result<Vec<(f64, f64)>> {
    let l = t
        .table("linear")?
        .eq(col::SET, set)?
        .eq(col::STATUS, "converged")?;
    let mut out = Vec::new();
    for kappa_tilde in l.distinct(col::KAPPA_TILDE)? {
        let g = l.near(col::KAPPA_TILDE, kappa_tilde)?.f64(col::G)?;
        out.push((kappa_tilde, g.iter().sum::<f64>() / g.len() as f64));
    }
    Ok(out)
}

fn gamma_c_panel(t: &TableSet) -> Result<Panel> {
    let mut p = Panel::new("box size (W, or n cells)", "γ_{c}", true, false);
    for (i, (family, step)) in sets::SIZE_STEPS.iter().enumerate() {
        let color = style::categorical(i);
        let (mut sizes, mut ensemble) = (Vec::new(), Vec::new());
        for set in [family, step] {
            let (size, arch, l) = size_of(t, set)?;
            let (g, each) = gamma_cs(t, set)?;
            sizes.push(size);
            ensemble.push(g);
            let marker = set_marker(&arch, l);
            p.series.push(Series::scatter(
                "",
                vec![size; each.len()],
                each,
                color,
                marker,
                false,
            ));
        }
        let (_, arch, l) = size_of(t, family)?;
        let marker = set_marker(&arch, l);
        p.series.push(Series::points(
            *family,
            sizes,
            ensemble,
            color,
            marker,
            Dash::Solid,
        ));
    }
    Ok(p)
}

fn g_panel(t: &TableSet) -> Result<Panel> {
    let mut p = Panel::new("κ̃", "Ḡ(size step) / Ḡ", true, true);
    let mut span = (f64::INFINITY, 0.0_f64);
    for (i, (family, step)) in sets::SIZE_STEPS.iter().enumerate() {
        let (a, b) = (mean_g(t, family)?, mean_g(t, step)?);
        let pairs: Vec<(f64, f64)> = a
            .iter()
            .filter_map(|(kappa_tilde, ga)| {
                b.iter()
                    .find(|(kappa_tilde_b, _)| kappa_tilde_b == kappa_tilde)
                    .map(|(_, gb)| (*kappa_tilde, gb / ga))
            })
            .collect();
        for (kappa_tilde, _) in &pairs {
            span = (span.0.min(*kappa_tilde), span.1.max(*kappa_tilde));
        }
        let (_, arch, l) = size_of(t, family)?;
        let (x, y) = pairs.into_iter().unzip();
        let color = style::categorical(i);
        p.series.push(Series::points(
            *family,
            x,
            y,
            color,
            set_marker(&arch, l),
            Dash::Solid,
        ));
    }
    if span.1 > 0.0 {
        for (label, r, dash) in [
            ("", 1.0, Dash::Dotted),
            ("|ΔG|/mean = 0.2", BAND, Dash::Dashed),
        ] {
            p.guides.push(Series::line(
                label,
                vec![span.0, span.1],
                vec![r, r],
                style::GREY,
                dash,
            ));
        }
        let x = vec![span.0, span.1];
        p.guides.push(Series::line(
            "",
            x,
            vec![1.0 / BAND; 2],
            style::GREY,
            Dash::Dashed,
        ));
    }
    Ok(p)
}

pub fn size_step(t: &TableSet) -> Result<Stacked> {
    let panel = |main| Figure {
        main,
        insets: vec![],
    };
    Ok(Stacked {
        panels: vec![panel(gamma_c_panel(t)?), panel(g_panel(t)?)],
        footnote: vec![],
        caption_note: String::new(),
    })
}
