//! Fig. 8: the susceptibility χ to the normal stress (Eq. 16: K ≈ G + χ|τ|) vs L/l_c per κ̃,
//! with the floppy limit χ ∼ (L/l_c)² and the per-κ̃ estimate χ ∼ 1/γ₀ (dotted, same colour).
//! χ is fitted here from the tables as the claims fit it (`fit_chi_with_ends`).

use anyhow::Result;

use super::chart::{Figure, Panel, Series};
use super::families::{
    curves, kappa_color, kappa_dash, kappa_label, kappa_marker, observables, power_guide,
};
use super::sets;
use super::style;
use super::tables::TableSet;
use crate::analysis::susceptibility::{OnsetState, fit_chi_with_ends};

/// χ of Eq. 17 on the fixed-boundary ensemble curve of `set` at κ̃ = `kt`, fitted like the
/// claims do: over the onset state, the steps in γ₀ < γ ≤ γ_c and the curve at γ_c, with the
/// row's G. `None` when G, the onset or γ_c is unmeasured or the window holds under 2 points
/// (e.g. γ₀ ≥ γ_c at large κ̃).
pub fn chi_with_ends(t: &TableSet, set: &str, kt: f64) -> Result<Option<f64>> {
    let o = observables(t, set, "fixed")?
        .near("kappa_tilde", kt)?
        .nonempty()?;
    let (g, gamma_0, tau_0, k_0, gamma_c) = (
        o.scalar("g")?,
        o.scalar("gamma_0")?,
        o.scalar("tau_0")?,
        o.scalar("k_0")?,
        o.scalar("gamma_c")?,
    );
    if [g, gamma_0, tau_0, k_0, gamma_c]
        .iter()
        .any(|v| !v.is_finite())
    {
        return Ok(None);
    }
    let c = curves(t, set, "fixed")?.near("kappa_tilde", kt)?;
    let (gamma, tau) = c.xy("gamma", "tau")?;
    let (_, k) = c.xy("gamma", "k")?;
    let onset = OnsetState {
        gamma_0,
        tau_0,
        k_0,
    };
    Ok(fit_chi_with_ends(&gamma, &tau, &k, g, onset, gamma_c)
        .ok()
        .map(|s| s.chi))
}

pub fn fig8(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("L/l_{c}", "χ", true, true);
    // rows (κ̃, L/l_c, χ, γ₀) from every 2D lattice set; κ = 0 has no onset, hence no χ
    let mut rows = Vec::new();
    for set in sets::LATTICES {
        let o = observables(t, set, "fixed")?.above("kappa_tilde", 0.0)?;
        let (kt, l, g0) = (
            o.f64("kappa_tilde")?,
            o.f64("l_over_lc")?,
            o.f64("gamma_0")?,
        );
        for i in 0..kt.len() {
            let chi = chi_with_ends(t, set, kt[i])?.unwrap_or(f64::NAN);
            rows.push((kt[i], l[i], chi, g0[i]));
        }
    }
    let mut kappas: Vec<f64> = rows.iter().map(|r| r.0).collect();
    kappas.sort_by(f64::total_cmp);
    kappas.dedup();
    for kt in kappas {
        let mut r: Vec<_> = rows.iter().filter(|r| r.0 == kt).collect();
        if !r.iter().any(|r| r.2.is_finite()) {
            continue; // no χ at this κ̃ (γ₀ ≥ γ_c): neither a legend entry nor a 1/γ₀ line
        }
        r.sort_by(|a, b| a.1.total_cmp(&b.1));
        let l: Vec<f64> = r.iter().map(|r| r.1).collect();
        main.guides.push(Series::line(
            "",
            l.clone(),
            r.iter().map(|r| 1.0 / r.3).collect(),
            kappa_color(kt),
            style::Dash::Dotted,
        ));
        main.series.push(Series::points(
            kappa_label(kt),
            l,
            r.iter().map(|r| r.2).collect(),
            kappa_color(kt),
            kappa_marker(kt),
            kappa_dash(kt),
        ));
    }
    if let Some((l0, l1)) = super::families::extent(rows.iter().map(|r| r.1)) {
        main.guides.push(power_guide(
            "(L/l_{c})^{2}",
            1.0,
            2.0,
            l0,
            l1,
            style::Dash::Dashed,
            style::BLACK,
        ));
    }
    main.guides.push(Series::line(
        "1/γ_{0}",
        vec![],
        vec![],
        style::GREY,
        style::Dash::Dotted,
    ));
    Ok(Figure {
        main,
        insets: vec![],
    })
}
