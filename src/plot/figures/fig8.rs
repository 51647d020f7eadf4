//! Fig. 8: the susceptibility χ to the normal stress (Eq. 16: K ≈ G + χ|τ|) vs L/l_c per κ̃,
//! with the floppy limit χ ∼ (L/l_c)² and the per-κ̃ estimate χ ∼ 1/γ₀ (dotted, same colour).
//! χ is the observables' `chi`, over the stiffening window W = (γ₀ by K = 2G, γ_c) the claims
//! use, drawn only where W holds ≥ `MIN_WINDOW_POINTS` recorded strains.

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::analysis::definitions::MIN_WINDOW_POINTS;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{
    kappa_color, kappa_dash, kappa_label, kappa_marker, observables, power_guide,
};
use crate::plot::kit::style;
use crate::plot::kit::tables::TableSet;

/// χ over W of `set` at every κ̃ > 0: (κ̃, L/l_c, χ, γ₀ by K = 2G), χ NaN where W is unresolved.
pub fn window_chis(t: &TableSet, set: &str) -> Result<Vec<(f64, f64, f64, f64)>> {
    let o = observables(t, set, "fixed")?.above(col::KAPPA_TILDE, 0.0)?;
    let [kappa_tilde, l, chi, g0, n] = [
        col::KAPPA_TILDE,
        col::L_OVER_LC,
        col::CHI,
        col::GAMMA_0_K2G,
        col::WINDOW_POINTS,
    ]
    .map(|c| o.f64(c));
    let (kappa_tilde, l, chi, g0, n) = (kappa_tilde?, l?, chi?, g0?, n?);
    Ok((0..kappa_tilde.len())
        .map(|i| {
            let resolved = n[i] >= MIN_WINDOW_POINTS as f64;
            (
                kappa_tilde[i],
                l[i],
                if resolved { chi[i] } else { f64::NAN },
                g0[i],
            )
        })
        .collect())
}

pub fn fig8(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("L/l_{c}", "χ", true, true);
    // rows (κ̃, L/l_c, χ, γ₀) from every 2D lattice set; κ = 0 has no onset, hence no χ
    let mut rows = Vec::new();
    for set in sets::LATTICES {
        rows.extend(window_chis(t, set)?);
    }
    let mut kappas: Vec<f64> = rows.iter().map(|r| r.0).collect();
    kappas.sort_by(f64::total_cmp);
    kappas.dedup();
    for kappa_tilde in kappas {
        let mut r: Vec<_> = rows.iter().filter(|r| r.0 == kappa_tilde).collect();
        if !r.iter().any(|r| r.2.is_finite()) {
            continue; // no χ at this κ̃ (γ₀ ≥ γ_c): neither a legend entry nor a 1/γ₀ line
        }
        r.sort_by(|a, b| a.1.total_cmp(&b.1));
        let l: Vec<f64> = r.iter().map(|r| r.1).collect();
        main.guides.push(Series::line(
            "",
            l.clone(),
            r.iter().map(|r| 1.0 / r.3).collect(),
            kappa_color(kappa_tilde),
            style::Dash::Dotted,
        ));
        main.series.push(Series::points(
            kappa_label(kappa_tilde),
            l,
            r.iter().map(|r| r.2).collect(),
            kappa_color(kappa_tilde),
            kappa_marker(kappa_tilde),
            kappa_dash(kappa_tilde),
        ));
    }
    if let Some((l0, l1)) = crate::plot::kit::families::extent(rows.iter().map(|r| r.1)) {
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
