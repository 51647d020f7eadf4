//! Fig. 5: energy. (a) ⟨δℒ⟩/γ² vs γ (excess length, Eq. 12) with regimes I–III between γ₀ and
//! γ_c; (b) bending fraction U_b/U of the energy vs γ per κ̃; (c) stretching fraction
//! U_s/U = 1 − U_b/U, inset U_b and U_s in the linear regime vs κ̃ with the slopes 1 and 2.
//! All for the 2D lattice with L/l_c = 3.

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::plot::kit::chart::{Figure, Note, Panel, Series};
use crate::plot::kit::families::{curves, observables, per_kappa, power_guide, vertical};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::TableSet;

pub fn fig5a(t: &TableSet) -> Result<Figure> {
    let c = curves(t, sets::TRI_Z32, "fixed")?;
    let mut main = Panel::new("γ", "⟨δℒ⟩/γ^{2}", true, true);
    main.series.extend(per_kappa(&c, false, |r| {
        let (g, e) = r.xy(col::GAMMA, col::EXCESS_LENGTH)?;
        let y = g.iter().zip(&e).map(|(g, e)| e / (g * g)).collect();
        Ok((g, y))
    })?);
    // Regimes from the most floppy network: I below γ₀, II between γ₀ and γ_c, III above.
    let o = observables(t, sets::TRI_Z32, "fixed")?;
    let (kappa_tilde, g0, gc) = (
        o.f64(col::KAPPA_TILDE)?,
        o.f64(col::GAMMA_0)?,
        o.f64(col::GAMMA_C)?,
    );
    if let Some(i) =
        (0..kappa_tilde.len()).min_by(|&a, &b| kappa_tilde[a].total_cmp(&kappa_tilde[b]))
    {
        let (lo, hi) = (
            main.series
                .iter()
                .flat_map(|s| s.x.iter().copied())
                .fold(f64::INFINITY, f64::min),
            main.series
                .iter()
                .flat_map(|s| s.x.iter().copied())
                .fold(0.0, f64::max),
        );
        let top = main
            .series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .filter(|y| y.is_finite())
            .fold(0.0, f64::max);
        let y = top * 1.25;
        main.guides.push(vertical(&main, g0[i], ""));
        main.guides.push(vertical(&main, gc[i], ""));
        for (x, text) in [
            ((lo * g0[i]).sqrt(), "I"),
            ((g0[i] * gc[i]).sqrt(), "II"),
            ((gc[i] * hi).sqrt(), "III"),
        ] {
            main.notes.push(Note {
                x,
                y,
                text: text.into(),
            });
        }
    }
    Ok(Figure {
        main,
        insets: vec![],
    })
}

fn fraction(t: &TableSet, label: &str, bend: bool) -> Result<Panel> {
    let c = curves(t, sets::TRI_Z32, "fixed")?;
    let mut p = Panel::new("γ", label, true, false);
    p.series.extend(per_kappa(&c, false, |r| {
        let (g, f) = r.xy(col::GAMMA, col::BEND_FRACTION)?;
        Ok((
            g,
            f.into_iter()
                .map(|f| if bend { f } else { 1.0 - f })
                .collect(),
        ))
    })?);
    p.y_range = Some((-0.05, 1.05));
    Ok(p)
}

pub fn fig5b(t: &TableSet) -> Result<Figure> {
    Ok(Figure {
        main: fraction(t, "U_{b}/U", true)?,
        insets: vec![],
    })
}

pub fn fig5c(t: &TableSet) -> Result<Figure> {
    let main = fraction(t, "U_{s}/U", false)?;
    let o = observables(t, sets::TRI_Z32, "fixed")?;
    let mut inset = Panel::new("~{κ}", "U_{b},  U_{s}", true, true);
    let (kappa_tilde, ub) = o.xy(col::KAPPA_TILDE, col::U_B_LINEAR)?;
    let (_, us) = o.xy(col::KAPPA_TILDE, col::U_S_LINEAR)?;
    let (x0, x1) = (
        kappa_tilde.first().copied().unwrap_or(1e-5),
        kappa_tilde.last().copied().unwrap_or(1e-2),
    );
    if let (Some(&b), Some(&s)) = (ub.first(), us.first()) {
        inset.guides.push(power_guide(
            "",
            b / x0,
            1.0,
            x0,
            x1,
            Dash::Dashed,
            style::GREY,
        ));
        inset.guides.push(power_guide(
            "",
            s / (x0 * x0),
            2.0,
            x0,
            x1,
            Dash::Dotted,
            style::GREY,
        ));
    }
    inset.series.push(Series::points(
        "U_{b}",
        kappa_tilde.clone(),
        ub,
        style::BLACK,
        Marker::Circle,
        Dash::Solid,
    ));
    inset.series.push(
        Series::points(
            "U_{s}",
            kappa_tilde,
            us,
            style::RED,
            Marker::Square,
            Dash::Solid,
        )
        .open(),
    );
    Ok(Figure {
        main,
        insets: vec![inset],
    })
}
