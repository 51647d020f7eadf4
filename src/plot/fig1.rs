//! Fig. 1: stiffening curves K(γ) (Eq. 4: K = dσ/dγ) and the linear modulus G(κ̃).
//! (a) 2D lattice L/l_c = 3 and 9, κ = 0 dashed, onset γ₀ marked; inset G vs κ̃ with slopes 1
//! and 0. (b) 2D Mikado (L/l_c = 11) vs 2D lattice (L/l_c = 6), K/ρ̃. (c) 3D FCC vs 2D lattice
//! at z = 3.2, K/ρ̃; inset G/ρ̃ vs κ/(μ l_c²) with the measured l_c of each.

use anyhow::Result;

use super::chart::{Figure, Panel, Series};
use super::families::{
    self, curves, kappa_marker, legend_entry, observables, per_kappa, power_guide,
};
use super::sets;
use super::style::{self, Dash, Marker};
use super::tables::TableSet;

const K_LABEL: &str = "K";
const GAMMA: &str = "γ";
/// K below this fraction of a curve's largest K is zero to rounding (a floppy κ = 0 network
/// below γ_c): not drawn on the log axis.
const K_ROUNDING: f64 = 1e-10;

/// The points of (x, k) with k above the rounding floor of the curve.
fn above_rounding(x: Vec<f64>, k: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let floor = K_ROUNDING * k.iter().copied().fold(0.0, f64::max);
    x.into_iter().zip(k).filter(|&(_, k)| k > floor).unzip()
}

/// K vs γ per κ̃ of a set, K divided by `norm`; `open` marks the second set of a comparison.
fn stiffening(t: &TableSet, set: &str, norm: f64, open: bool, labels: bool) -> Result<Vec<Series>> {
    let mut s = per_kappa(&curves(t, set, "fixed")?, true, |r| {
        let (x, y) = r.xy("gamma", "k")?;
        let (x, y) = above_rounding(x, y);
        Ok((x, y.into_iter().map(|k| k / norm).collect()))
    })?;
    for series in &mut s {
        if open {
            series.filled = false;
        }
        if !labels {
            series.label.clear();
        }
    }
    Ok(s)
}

/// Onset points (γ₀, K₀/norm) of a set at κ̃ > 0 (a κ = 0 network has no onset), in green
/// as in the paper.
fn onsets(t: &TableSet, set: &str, norm: f64, label: &str) -> Result<Series> {
    let o = observables(t, set, "fixed")?.above("kappa_tilde", 0.0)?;
    let (x, k0) = o.xy("gamma_0", "k_0")?;
    Ok(Series::scatter(
        label,
        x,
        k0.into_iter().map(|k| k / norm).collect(),
        style::GREEN,
        Marker::Diamond,
        true,
    ))
}

fn rho_tilde(t: &TableSet, set: &str) -> Result<f64> {
    observables(t, set, "fixed")?.scalar("rho_tilde")
}

pub fn fig1a(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new(GAMMA, K_LABEL, true, true);
    main.series
        .extend(stiffening(t, sets::TRI_Z32, 1.0, false, true)?);
    main.series
        .extend(stiffening(t, sets::TRI_Z38, 1.0, true, false)?);
    main.series.push(onsets(t, sets::TRI_Z32, 1.0, "γ_{0}")?);
    main.series.push(onsets(t, sets::TRI_Z38, 1.0, "")?);
    main.guides
        .push(legend_entry("z = 3.2", Marker::Circle, true));
    main.guides
        .push(legend_entry("z = 3.8", Marker::Circle, false));
    let mut inset = Panel::new("~{κ}", "G", true, true).without_legend();
    for set in [sets::TRI_Z32, sets::TRI_Z38] {
        let lin = t.table("linear")?.eq("set", set)?.nonempty()?;
        let (x, y) = lin.xy("kappa_tilde", "g")?;
        let l = lin.scalar("l_over_lc")?;
        let (x0, x1) = families::extent(x.iter().copied()).unwrap_or((1e-6, 1e-1));
        let g_max = y.iter().copied().fold(f64::NAN, f64::max);
        inset.guides.push(power_guide(
            "",
            y[0] / x[0],
            1.0,
            x0,
            x1,
            Dash::Dashed,
            style::GREY,
        ));
        inset.guides.push(Series::line(
            "",
            vec![x0, x1],
            vec![g_max, g_max],
            style::GREY,
            Dash::Solid,
        ));
        inset.series.push(Series::points(
            format!("L/l_{{c}} = {l:.1}"),
            x,
            y,
            families::l_color(l),
            Marker::Circle,
            Dash::Solid,
        ));
    }
    Ok(Figure {
        main,
        insets: vec![inset],
    })
}

/// Two sets compared, K/ρ̃ vs γ; the second in open symbols.
fn compare(t: &TableSet, a: (&str, &str), b: (&str, &str)) -> Result<Panel> {
    let mut p = Panel::new(GAMMA, "K/~{ρ}", true, true);
    p.series
        .extend(stiffening(t, a.0, rho_tilde(t, a.0)?, false, true)?);
    p.series
        .extend(stiffening(t, b.0, rho_tilde(t, b.0)?, true, false)?);
    p.guides.push(legend_entry(a.1, kappa_marker(1e-4), true));
    p.guides.push(legend_entry(b.1, kappa_marker(1e-4), false));
    Ok(p)
}

pub fn fig1b(t: &TableSet) -> Result<Figure> {
    let main = compare(
        t,
        (sets::MIKADO, "Mikado, z = 3.6"),
        (sets::TRI_Z36, "lattice, z = 3.6"),
    )?;
    Ok(Figure {
        main,
        insets: vec![],
    })
}

pub fn fig1c(t: &TableSet) -> Result<Figure> {
    let main = compare(
        t,
        (sets::FCC, "3D FCC, z = 3.2"),
        (sets::TRI_Z32, "2D lattice, z = 3.2"),
    )?;
    let mut inset = Panel::new("κ/μl_{c}^{2}", "G/~{ρ}", true, true).without_legend();
    for (i, set) in [sets::FCC, sets::TRI_Z32].into_iter().enumerate() {
        let lin = t.table("linear")?.eq("set", set)?.nonempty()?;
        let (kappa, g, lc, rho) = (
            lin.f64("kappa")?,
            lin.f64("g")?,
            lin.f64("l_c")?,
            lin.f64("rho_tilde")?,
        );
        let mut pts: Vec<(f64, f64)> = (0..kappa.len())
            .map(|j| (kappa[j] / (lc[j] * lc[j]), g[j] / rho[j]))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (x, y) = pts.into_iter().unzip();
        let s = Series::points("", x, y, style::categorical(i), Marker::Circle, Dash::Solid);
        inset.series.push(if i == 0 { s } else { s.open() });
    }
    Ok(Figure {
        main,
        insets: vec![inset],
    })
}
