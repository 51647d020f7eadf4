//! Fig. 9: the stiffening hypothesis K ≈ G + χ|τ| (Eq. 16). (a) K vs σ (filled) against
//! G + χ|τ| vs σ (open) with the paper's χ = (L/l_c)² (Eq. 18) over the whole stiffening window
//! W = (γ₀ by K = 2G, γ_c), for L/l_c = 3, 9 and Mikado at the smallest common κ̃ (the widest
//! window); (b) K vs σ with fixed (filled) and free (open) normal boundaries, L/l_c = 3, per κ̃.

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{
    curves, kappa_label, l_color, legend_entry, observables, per_kappa, set_marker,
};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::TableSet;

/// The smallest κ̃ > 0 that every compared set has.
fn common_kappa(t: &TableSet, sets_: &[&str]) -> Result<f64> {
    let mut common = curves(t, sets_[0], "fixed")?.distinct(col::KAPPA_TILDE)?;
    for s in &sets_[1..] {
        let kappa_tilde = curves(t, s, "fixed")?.distinct(col::KAPPA_TILDE)?;
        common.retain(|c| kappa_tilde.iter().any(|x| (x - c).abs() <= 1e-9 * c.abs()));
    }
    common
        .into_iter()
        .filter(|kappa_tilde| *kappa_tilde > 0.0)
        .min_by(f64::total_cmp)
        .ok_or_else(|| {
            anyhow::anyhow!(
                "sets {} have no common κ̃ > 0 in table `curves`",
                sets_.join(", ")
            )
        })
}

pub fn fig9a(t: &TableSet) -> Result<Figure> {
    let compared = [sets::TRI_Z32, sets::TRI_Z38, sets::MIKADO];
    let kappa_tilde = common_kappa(t, &compared)?;
    let mut main = Panel::new("σ", "K,  G + χ|τ|", true, true);
    for set in compared {
        let o = observables(t, set, "fixed")?
            .near(col::KAPPA_TILDE, kappa_tilde)?
            .nonempty()?;
        let (g, l, gamma_c) = (
            o.scalar(col::G)?,
            o.scalar(col::L_OVER_LC)?,
            o.scalar(col::GAMMA_C)?,
        );
        let gamma_0 = o.scalar(col::GAMMA_0_K2G)?;
        let arch = o.str(col::ARCH)?.first().cloned().unwrap_or_default();
        let c = curves(t, set, "fixed")?.near(col::KAPPA_TILDE, kappa_tilde)?;
        let (s, stiffness) = c.xy(col::SIGMA, col::STIFFNESS)?;
        let (_, tau) = c.xy(col::SIGMA, col::TAU)?;
        let (_, gamma) = c.xy(col::SIGMA, col::GAMMA)?;
        // Eq. 17 with Eq. 18's χ = (L/l_c)² inside W (none where γ₀ or γ_c is unmeasured).
        let chi = l * l;
        let hyp = tau
            .iter()
            .zip(&gamma)
            .map(|(tau, &gm)| {
                if gm > gamma_0 && gm < gamma_c {
                    g + chi * tau.abs()
                } else {
                    f64::NAN
                }
            })
            .collect();
        let color = if arch == "mikado" {
            style::BLACK
        } else {
            l_color(l)
        };
        let name = if arch == "mikado" {
            format!("Mikado, L/l_{{c}} = {l:.1}")
        } else {
            format!("L/l_{{c}} = {l:.1}")
        };
        let marker = set_marker(&arch, l);
        main.series.push(Series::scatter(
            name,
            s.clone(),
            stiffness,
            color,
            marker,
            true,
        ));
        main.series.push(Series::scatter(
            "",
            s,
            hyp,
            color,
            if marker == Marker::Plus {
                Marker::Square
            } else {
                marker
            },
            false,
        ));
    }
    main.guides.push(legend_entry(
        &format!("K (filled), {}", kappa_label(kappa_tilde)),
        Marker::Circle,
        true,
    ));
    main.guides.push(legend_entry(
        "G + (L/l_{c})²|τ| (open)",
        Marker::Circle,
        false,
    ));
    Ok(Figure {
        main,
        insets: vec![],
    })
}

pub fn fig9b(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("σ", "K", true, true);
    main.series.extend(per_kappa(
        &curves(t, sets::TRI_Z32, "fixed")?,
        false,
        |r| r.xy(col::SIGMA, col::STIFFNESS),
    )?);
    let mut free = per_kappa(&curves(t, sets::TRI_Z32, "free")?, false, |r| {
        r.xy(col::SIGMA, col::STIFFNESS)
    })?;
    // open circles: the κ̃ markers (× +) have no open form
    for s in &mut free {
        s.label.clear();
        s.filled = false;
        s.marker = Some(Marker::Circle);
        s.line = Some(Dash::Dotted);
    }
    main.series.extend(free);
    main.guides.push(legend_entry(
        "fixed normal boundaries",
        Marker::Circle,
        true,
    ));
    main.guides.push(legend_entry(
        "free normal boundaries",
        Marker::Circle,
        false,
    ));
    Ok(Figure {
        main,
        insets: vec![],
    })
}
