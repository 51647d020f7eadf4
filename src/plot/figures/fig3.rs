//! Fig. 3: stresses. (a) σ and −τ vs γ per κ̃ (2D lattice, L/l_c = 3) with one Mikado curve,
//! the onset stresses (γ₀, σ₀), (γ₀, −τ₀) and γ_c marked; inset σ₀ and −τ₀ vs κ̃.
//! (b) K vs σ per κ̃ with the guides K ∼ σ^α and K ∼ σ^{1/2}; insets K₀ vs σ₀ and α vs κ̃.
//! τ < 0 by the convention of docs/model.md, so −τ is plotted.

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{
    curves, kappa_color, kappa_label, kappa_marker, legend_entry, observables, per_kappa,
    power_guide, vertical,
};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::{Table, TableSet};

fn neg(v: Vec<f64>) -> Vec<f64> {
    v.into_iter().map(|x| -x).collect()
}

pub fn fig3a(t: &TableSet) -> Result<Figure> {
    let c = curves(t, sets::TRI_Z32, "fixed")?;
    let mut main = Panel::new("γ", "σ,  −τ", true, true);
    main.series
        .extend(per_kappa(&c, false, |r| r.xy(col::GAMMA, col::SIGMA))?);
    let mut taus = per_kappa(&c, false, |r| {
        r.xy(col::GAMMA, col::TAU).map(|(x, y)| (x, neg(y)))
    })?;
    for s in &mut taus {
        s.label.clear();
        s.filled = false;
    }
    main.series.extend(taus);
    add_mikado(&mut main, t)?;
    // A κ = 0 network has no onset (its σ₀ is rounding noise).
    let o = observables(t, sets::TRI_Z32, "fixed")?.above(col::KAPPA_TILDE, 0.0)?;
    let (g0, s0) = o.xy(col::GAMMA_0, col::SIGMA_0)?;
    let (_, t0) = o.xy(col::GAMMA_0, col::TAU_0)?;
    main.series.push(Series::points(
        "(γ_{0}, σ_{0}), (γ_{0}, −τ_{0})",
        g0.clone(),
        s0,
        style::GREEN,
        Marker::Diamond,
        Dash::Dashed,
    ));
    main.series
        .push(Series::points("", g0, neg(t0), style::GREEN, Marker::Diamond, Dash::Dashed).open());
    main.guides
        .push(legend_entry("σ (filled), −τ (open)", Marker::Circle, true));
    let gc = o.f64(col::GAMMA_C)?.into_iter().find(|g| g.is_finite());
    if let Some(gc) = gc {
        main.guides.push(vertical(&main, gc, "γ_{c}"));
    }
    Ok(Figure {
        main,
        insets: vec![onset_inset(&o)?],
    })
}

/// σ and −τ of the Mikado network at its largest κ̃ > 0, beside the lattice's.
fn add_mikado(main: &mut Panel, t: &TableSet) -> Result<()> {
    let mk = curves(t, sets::MIKADO, "fixed")?;
    let kappa_tilde = mk
        .distinct(col::KAPPA_TILDE)?
        .into_iter()
        .filter(|kappa_tilde| *kappa_tilde > 0.0)
        .next_back();
    if let Some(kappa_tilde) = kappa_tilde {
        let r = mk.near(col::KAPPA_TILDE, kappa_tilde)?;
        let (x, s) = r.xy(col::GAMMA, col::SIGMA)?;
        let (_, tau) = r.xy(col::GAMMA, col::TAU)?;
        main.series.push(Series::points(
            format!("Mikado, {}", kappa_label(kappa_tilde)),
            x.clone(),
            s,
            style::RED,
            Marker::Plus,
            Dash::Solid,
        ));
        main.series.push(Series::points(
            "",
            x,
            neg(tau),
            style::RED,
            Marker::Cross,
            Dash::Dashed,
        ));
    }
    Ok(())
}

/// The inset of fig. 3a: σ₀ and −τ₀ against κ̃.
fn onset_inset(o: &Table) -> Result<Panel> {
    let mut inset = Panel::new("~{κ}", "σ_{0},  −τ_{0}", true, true);
    let (kappa_tilde, s0) = o.xy(col::KAPPA_TILDE, col::SIGMA_0)?;
    let (_, t0) = o.xy(col::KAPPA_TILDE, col::TAU_0)?;
    // σ₀ = −τ₀ at the crossing rule's onset: small filled circles inside the open squares
    inset.series.push(
        Series::points(
            "−τ_{0}",
            kappa_tilde.clone(),
            neg(t0),
            style::BLACK,
            Marker::Square,
            Dash::Dashed,
        )
        .open(),
    );
    inset.series.push(
        Series::points(
            "σ_{0}",
            kappa_tilde,
            s0,
            style::BLACK,
            Marker::Circle,
            Dash::Solid,
        )
        .sized(0.6),
    );
    Ok(inset)
}

pub fn fig3b(t: &TableSet) -> Result<Figure> {
    let c = curves(t, sets::TRI_Z32, "fixed")?;
    let mut main = Panel::new("σ", "K", true, true);
    main.series
        .extend(per_kappa(&c, false, |r| r.xy(col::SIGMA, col::STIFFNESS))?);
    // A κ = 0 network has no onset (its σ₀, K₀ are rounding noise).
    let o = observables(t, sets::TRI_Z32, "fixed")?.above(col::KAPPA_TILDE, 0.0)?;
    let (s0, stiffness_0) = o.xy(col::SIGMA_0, col::STIFFNESS_0)?;
    main.series.push(Series::scatter(
        "(σ_{0}, K_{0})",
        s0,
        stiffness_0,
        style::GREEN,
        Marker::Diamond,
        true,
    ));
    add_power_guides(&mut main, &o)?;
    Ok(Figure {
        main,
        insets: insets_3b(&o)?,
    })
}

/// σ^α from the onset of the most floppy network with a measured α, σ^{1/2} through the end
/// of the stiffest curve.
fn add_power_guides(main: &mut Panel, o: &Table) -> Result<()> {
    let (kappa_tilde, alpha, s0, stiffness_0) = (
        o.f64(col::KAPPA_TILDE)?,
        o.f64(col::ALPHA)?,
        o.f64(col::SIGMA_0)?,
        o.f64(col::STIFFNESS_0)?,
    );
    if let Some(i) = (0..kappa_tilde.len())
        .filter(|&i| alpha[i].is_finite())
        .min_by(|&a, &b| kappa_tilde[a].total_cmp(&kappa_tilde[b]))
    {
        if s0[i] > 0.0 {
            main.guides.push(power_guide(
                &format!("σ^{{α}}, α = {:.2}", alpha[i]),
                stiffness_0[i] / s0[i].powf(alpha[i]),
                alpha[i],
                s0[i],
                30.0 * s0[i],
                Dash::Dashed,
                style::GREEN,
            ));
        }
    }
    // drawn at 0.4× the curve's end, so that it runs beside the data, not under it
    if let Some(last) = main.series.iter().filter(|s| !s.x.is_empty()).nth_back(1) {
        let (sigma_end, stiffness_end) = (*last.x.last().unwrap(), *last.y.last().unwrap());
        main.guides.push(power_guide(
            "σ^{1/2}",
            0.4 * stiffness_end / sigma_end.sqrt(),
            0.5,
            sigma_end / 100.0,
            sigma_end,
            Dash::Dashed,
            style::BLUE,
        ));
    }
    Ok(())
}

/// The insets of fig. 3b: K₀ against σ₀, and α against κ̃.
fn insets_3b(o: &Table) -> Result<Vec<Panel>> {
    let mut top = Panel::new("σ_{0}", "K_{0}", true, true).without_legend();
    let (s0, stiffness_0) = o.xy(col::SIGMA_0, col::STIFFNESS_0)?;
    top.series.push(Series::points(
        "",
        s0,
        stiffness_0,
        style::GREEN,
        Marker::Diamond,
        Dash::Solid,
    ));
    let mut bottom = Panel::new("~{κ}", "α", true, false).without_legend();
    let (kappa_tilde, alpha) = o.xy(col::KAPPA_TILDE, col::ALPHA)?;
    for (x, a) in kappa_tilde.iter().zip(&alpha) {
        bottom.series.push(
            Series::scatter(
                "",
                vec![*x],
                vec![*a],
                kappa_color(*x),
                kappa_marker(*x),
                true,
            )
            .sized(0.7),
        );
    }
    Ok(vec![top, bottom])
}
