//! Fig. 2: collapse of the linear modulus with the non-affinity length λ_NA = l_c (l_c/l_b)^ζ
//! (Eq. 5), G/G_aff ∼ (L/λ_NA)^{2/ζ} (Eq. 6); with l_b = √(κ/μ), l_c/l_b = κ̃^{−1/2}, so
//! L/λ_NA = (L/l_c) κ̃^{ζ/2}. (b) uses L − L_r in place of L; its inset plots G/G_aff against
//! κ̃ (L − L_r)², lengths in units of l_c. ζ and L_r come from the global fits (scope `triangular`: `zeta` without, `zeta_lr` and `l_r` with the L_r correction).

use crate::io::schema::col;
use anyhow::Result;

use crate::analysis::fit::collapse::RIGID_FLOOR;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{l_color, power_guide, set_marker};
use crate::plot::kit::style::{self, Dash};
use crate::plot::kit::tables::{TableSet, fit_value};

/// Points (x(L/l_c, κ̃), G/G_aff), one series per set. A floppy network (a realization with
/// any G/G_aff below the analysis' `RIGID_FLOOR`: G is zero to rounding, at every κ̃) is left
/// out, and a set of floppy networks only too.
fn collapse(t: &TableSet, x_label: &str, x_of: impl Fn(f64, f64) -> f64) -> Result<Panel> {
    let lin = t.table("linear")?.nonempty()?;
    let mut p = Panel::new(x_label, "G/G_{aff}", true, true);
    for set in lin.distinct_str(col::SET)? {
        let r = lin.eq(col::SET, &set)?;
        let (l, kappa_tilde, g, ga, real) = (
            r.f64(col::L_OVER_LC)?,
            r.f64(col::KAPPA_TILDE)?,
            r.f64(col::G)?,
            r.f64(col::G_AFF)?,
            r.f64(col::REALIZATION)?,
        );
        let arch = r.str(col::ARCH)?.first().cloned().unwrap_or_default();
        let floppy: Vec<f64> = (0..l.len())
            .filter(|&i| !(g[i] / ga[i] >= RIGID_FLOOR))
            .map(|i| real[i])
            .collect();
        let mut pts: Vec<(f64, f64)> = (0..l.len())
            .filter(|&i| !floppy.contains(&real[i]))
            .map(|i| (x_of(l[i], kappa_tilde[i]), g[i] / ga[i]))
            .collect();
        if pts.is_empty() {
            continue;
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (x, y) = pts.into_iter().unzip();
        let label = match arch.as_str() {
            "triangular" => format!("L/l_{{c}} = {:.1}", l[0]),
            _ => format!("{arch}, L/l_{{c}} = {:.1}", l[0]),
        };
        p.series.push(Series::scatter(
            label,
            x,
            y,
            l_color(l[0]),
            set_marker(&arch, l[0]),
            true,
        ));
    }
    Ok(p)
}

/// Slope-2/ζ guide through the geometric middle of the bend-dominated points (G/G_aff < 0.1).
fn slope_guide(p: &mut Panel, zeta: f64) {
    let pts: Vec<(f64, f64)> = p
        .series
        .iter()
        .flat_map(|s| s.x.iter().copied().zip(s.y.iter().copied()))
        .filter(|&(x, y)| x > 0.0 && y > 0.0 && y < 0.1)
        .collect();
    if pts.is_empty() {
        return;
    }
    let n = pts.len() as f64;
    let (lx, ly) = pts.iter().fold((0.0, 0.0), |a, &(x, y)| {
        (a.0 + x.log10() / n, a.1 + y.log10() / n)
    });
    let (x0, x1) = pts.iter().fold((f64::INFINITY, 0.0f64), |a, &(x, _)| {
        (a.0.min(x), a.1.max(x))
    });
    let a = 10f64.powf(ly - 2.0 / zeta * lx);
    p.guides.push(power_guide(
        &format!("slope 2/ζ = {:.1}", 2.0 / zeta),
        a,
        2.0 / zeta,
        x0,
        x1,
        Dash::Dashed,
        style::BLACK,
    ));
}

pub fn fig2a(t: &TableSet) -> Result<Figure> {
    let zeta = fit_value(t, "zeta", "triangular")?;
    let mut main = collapse(t, "L/λ_{NA}", |l, kappa_tilde| {
        l * kappa_tilde.powf(zeta / 2.0)
    })?;
    slope_guide(&mut main, zeta);
    Ok(Figure {
        main,
        insets: vec![],
    })
}

pub fn fig2b(t: &TableSet) -> Result<Figure> {
    let zeta = fit_value(t, "zeta_lr", "triangular")?;
    let l_r = fit_value(t, "l_r", "triangular")?;
    let mut main = collapse(t, "(L − L_{r})/λ_{NA}", |l, kappa_tilde| {
        (l - l_r) * kappa_tilde.powf(zeta / 2.0)
    })?;
    slope_guide(&mut main, zeta);
    let inset = collapse(t, "~{κ}(L − L_{r})^{2}", |l, kappa_tilde| {
        kappa_tilde * (l - l_r).powi(2)
    })?
    .without_legend();
    Ok(Figure {
        main,
        insets: vec![inset],
    })
}
