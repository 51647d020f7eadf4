//! Fig. 1: stiffening curves K(γ) (Eq. 4: K = dσ/dγ) and the linear modulus G(κ̃).
//! (a) 2D lattice L/l_c = 3 and 9, κ = 0 dashed, onset γ₀ marked; its inset (own stem
//! `fig1a_inset`, so that it never covers data) G vs κ̃ with slopes 1 and 0. (b) 2D Mikado
//! (L/l_c = 11) vs 2D lattice (L/l_c = 6), K/ρ̃. (c) 3D FCC vs 2D lattice at z = 3.2, K/ρ̃; its
//! inset (`fig1c_inset`) G/ρ̃ vs κ/(μ l_c²) with the measured l_c of each.

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{
    self, curves, kappa_marker, legend_entry, observables, per_kappa, power_guide,
};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::TableSet;

const K_LABEL: &str = "K";
const GAMMA: &str = "γ";
/// K below this fraction of a curve's largest K is zero to rounding (a floppy κ = 0 network
/// below γ_c): not drawn on the log axis.
const K_ROUNDING: f64 = 1e-10;

/// The points of (x, K) with K above the rounding floor of the curve.
fn above_rounding(x: Vec<f64>, stiffness: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let floor = K_ROUNDING * stiffness.iter().copied().fold(0.0, f64::max);
    x.into_iter()
        .zip(stiffness)
        .filter(|&(_, stiffness)| stiffness > floor)
        .unzip()
}

/// K vs γ per κ̃ of a set, K divided by `norm`; `open` marks the second set of a comparison.
fn stiffening(t: &TableSet, set: &str, norm: f64, open: bool, labels: bool) -> Result<Vec<Series>> {
    let mut s = per_kappa(&curves(t, set, "fixed")?, true, |r| {
        let (x, y) = r.xy(col::GAMMA, col::STIFFNESS)?;
        let (x, y) = above_rounding(x, y);
        Ok((x, y.into_iter().map(|stiffness| stiffness / norm).collect()))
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
/// as in the paper: large rings around the curve's point, unlike any κ̃ marker.
fn onsets(t: &TableSet, set: &str, norm: f64, label: &str) -> Result<Series> {
    let o = observables(t, set, "fixed")?.above(col::KAPPA_TILDE, 0.0)?;
    let (x, stiffness_0) = o.xy(col::GAMMA_0, col::STIFFNESS_0)?;
    Ok(Series {
        size: 1.8,
        ..Series::scatter(
            label,
            x,
            stiffness_0
                .into_iter()
                .map(|stiffness| stiffness / norm)
                .collect(),
            style::GREEN,
            Marker::Ring,
            false,
        )
    })
}

fn rho_tilde(t: &TableSet, set: &str) -> Result<f64> {
    observables(t, set, "fixed")?.scalar(col::RHO_TILDE)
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
    Ok(Figure {
        main,
        insets: vec![],
    })
}

/// Inset of Fig. 1(a): G vs κ̃ of L/l_c = 3 and 9, with slope 1 (dashed) through the smallest
/// κ̃ and slope 0 (solid) at the largest G of each.
pub fn fig1a_inset(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("~{κ}", "G", true, true);
    for set in [sets::TRI_Z32, sets::TRI_Z38] {
        let lin = t.table("linear")?.eq(col::SET, set)?.nonempty()?;
        let (x, y) = lin.xy(col::KAPPA_TILDE, col::G)?;
        let l = lin.scalar(col::L_OVER_LC)?;
        let color = families::l_color(l);
        let (x0, x1) = families::extent(x.iter().copied()).unwrap_or((1e-6, 1e-1));
        let g_max = y.iter().copied().fold(f64::NAN, f64::max);
        main.guides.push(power_guide(
            "",
            y[0] / x[0],
            1.0,
            x0,
            x1,
            Dash::Dashed,
            color,
        ));
        main.guides.push(Series::line(
            "",
            vec![x0, x1],
            vec![g_max, g_max],
            color,
            Dash::Solid,
        ));
        main.series.push(Series::scatter(
            format!("L/l_{{c}} = {l:.1}"),
            x,
            y,
            color,
            families::set_marker("triangular", l),
            true,
        ));
    }
    main.guides.push(Series::line(
        "G ∼ ~{κ}",
        vec![],
        vec![],
        style::GREY,
        Dash::Dashed,
    ));
    main.guides.push(Series::line(
        "G ∼ ~{κ}^{0}",
        vec![],
        vec![],
        style::GREY,
        Dash::Solid,
    ));
    Ok(Figure {
        main,
        insets: vec![],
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

/// A figure of one `compare` panel.
fn comparison(t: &TableSet, a: (&str, &str), b: (&str, &str)) -> Result<Figure> {
    Ok(Figure {
        main: compare(t, a, b)?,
        insets: vec![],
    })
}

pub fn fig1b(t: &TableSet) -> Result<Figure> {
    comparison(
        t,
        (sets::MIKADO, "Mikado, z = 3.6"),
        (sets::TRI_Z36, "lattice, z = 3.6"),
    )
}

pub fn fig1c(t: &TableSet) -> Result<Figure> {
    comparison(
        t,
        (sets::FCC, "3D FCC, z = 3.2"),
        (sets::TRI_Z32, "2D lattice, z = 3.2"),
    )
}

/// Fig. 1(c) with the FCC lattice sheared in a {111} plane (3 of its 6 fiber directions
/// stretched at first order, against 2 in a cube face): the orientation test of issue 20.
pub fn fig1c_111(t: &TableSet) -> Result<Figure> {
    comparison(
        t,
        (sets::FCC111, "3D FCC, {111} shear, z = 3.2"),
        (sets::TRI_Z32, "2D lattice, z = 3.2"),
    )
}

/// Inset of Fig. 1(c): G/ρ̃ vs κ/(μ l_c²) with the measured l_c of the 3D (filled) and 2D
/// (open) lattice.
pub fn fig1c_inset(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("κ/μl_{c}^{2}", "G/~{ρ}", true, true);
    for (i, (set, name)) in [(sets::FCC, "3D FCC"), (sets::TRI_Z32, "2D lattice")]
        .into_iter()
        .enumerate()
    {
        let lin = t.table("linear")?.eq(col::SET, set)?.nonempty()?;
        let (kappa, g, lc, rho) = (
            lin.f64(col::KAPPA)?,
            lin.f64(col::G)?,
            lin.f64(col::L_C)?,
            lin.f64(col::RHO_TILDE)?,
        );
        let (x, y) = (0..kappa.len())
            .map(|j| (kappa[j] / (lc[j] * lc[j]), g[j] / rho[j]))
            .unzip();
        // l_c in units of the lattice spacing ℓ₀, mean over realizations
        let l_c = lc.iter().sum::<f64>() / lc.len() as f64;
        let label = format!("{name}, l_{{c}} = {l_c:.2}ℓ_{{0}}");
        main.series.push(Series::scatter(
            label,
            x,
            y,
            style::categorical(i),
            Marker::Circle,
            i == 0,
        ));
    }
    Ok(Figure {
        main,
        insets: vec![],
    })
}
