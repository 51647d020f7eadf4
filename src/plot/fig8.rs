//! Fig. 8: the susceptibility χ to the normal stress (Eq. 16: K ≈ G + χ|τ|) vs L/l_c per κ̃,
//! with the floppy limit χ ∼ (L/l_c)² and the per-κ̃ estimate χ ∼ 1/γ₀ (dashed, same colour).

use anyhow::Result;

use super::chart::{Figure, Panel, Series};
use super::families::{
    kappa_color, kappa_dash, kappa_label, kappa_marker, observables, power_guide,
};
use super::sets;
use super::style;
use super::tables::TableSet;

pub fn fig8(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("L/l_{c}", "χ", true, true);
    // rows (κ̃, L/l_c, χ, γ₀) from every 2D lattice set
    let mut rows = Vec::new();
    for set in sets::LATTICES {
        let o = observables(t, set, "fixed")?;
        let (kt, l, chi, g0) = (
            o.f64("kappa_tilde")?,
            o.f64("l_over_lc")?,
            o.f64("chi")?,
            o.f64("gamma_0")?,
        );
        rows.extend((0..kt.len()).map(|i| (kt[i], l[i], chi[i], g0[i])));
    }
    let mut kappas: Vec<f64> = rows.iter().map(|r| r.0).collect();
    kappas.sort_by(f64::total_cmp);
    kappas.dedup();
    for kt in kappas {
        let mut r: Vec<_> = rows.iter().filter(|r| r.0 == kt).collect();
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
