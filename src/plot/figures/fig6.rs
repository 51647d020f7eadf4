//! Fig. 6: the onset strain γ₀. (a) γ₀ of the most floppy network of each 2D lattice vs L/l_c
//! with γ_g = A (l_c/L)² (Eq. 11); (b) γ₀ vs κ̃ for each set with the fitted γ₀ = γ_g + Bκ̃
//! (Eq. 13) dashed; (c) the collapse γ₀/γ_g vs Bκ̃/γ_g onto 1 + x.
//! A and B come from the global fits of the 2D lattices (`a_gamma_g`, `b_onset`, scope
//! `ONSET_ARCH`); a family's γ_g = A (l_c/L)² with its measured L/l_c (Eq. 11).

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::analysis::fit::onset_fit::ONSET_ARCH;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{l_color, log_space, observables, power_guide, set_marker};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::{Table, TableSet, fit_value};

/// In order of measured L/l_c (≈ 4, 9, 15, 19), then the 3D lattice and Mikado.
const ALL: [&str; 6] = [
    sets::TRI_Z32,
    sets::TRI_Z36,
    sets::TRI_LC15,
    sets::TRI_Z38,
    sets::FCC,
    sets::MIKADO,
];

/// The architecture of a set, as its observables record it.
fn arch_of(o: &Table) -> Result<String> {
    Ok(o.str(col::ARCH)?.first().cloned().unwrap_or_default())
}

/// Legend name, L/l_c, marker and colour of a set.
fn describe(t: &TableSet, set: &str) -> Result<(String, f64, Marker, plotters::style::RGBColor)> {
    let o = observables(t, set, "fixed")?;
    let arch = arch_of(&o)?;
    let l = o.scalar(col::L_OVER_LC)?;
    let name = match arch.as_str() {
        "fcc" => format!("3D lattice, L/l_{{c}} ≈ {l:.1}"),
        "fcc111" => format!("3D lattice, {{111}} shear, L/l_{{c}} ≈ {l:.1}"),
        "mikado" => format!("Mikado, L/l_{{c}} ≈ {l:.1}"),
        _ => format!("L/l_{{c}} = {l:.1}"),
    };
    Ok((name, l, set_marker(&arch, l), l_color(l)))
}

pub fn fig6a(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("L/l_{c}", "γ_{0}", true, true);
    let (mut x, mut y) = (vec![], vec![]);
    // the floppy limit is the smallest κ̃ > 0 (a κ = 0 network has no onset)
    for set in sets::LATTICES {
        let o = observables(t, set, "fixed")?.above(col::KAPPA_TILDE, 0.0)?;
        let (kappa_tilde, g0) = o.xy(col::KAPPA_TILDE, col::GAMMA_0)?;
        if !kappa_tilde.is_empty() {
            x.push(o.scalar(col::L_OVER_LC)?);
            y.push(g0[0]);
        }
    }
    let a = fit_value(t, "a_gamma_g", ONSET_ARCH)?;
    let (x0, x1) = (
        x.iter().copied().fold(f64::INFINITY, f64::min),
        x.iter().copied().fold(0.0, f64::max),
    );
    main.guides.push(power_guide(
        &format!("{a:.2}(l_{{c}}/L)^{{2}}"),
        a,
        -2.0,
        x0 / 1.3,
        x1 * 1.3,
        Dash::Dashed,
        style::BLACK,
    ));
    main.series.push(Series::scatter(
        "γ_{0}, smallest ~{κ}",
        x,
        y,
        style::BLACK,
        Marker::Circle,
        true,
    ));
    Ok(Figure {
        main,
        insets: vec![],
    })
}

/// γ_g = A (l_c/L)² of family `set` and the global B of Eq. 13.
fn onset_law(t: &TableSet, set: &str) -> Result<(f64, f64)> {
    let l = observables(t, set, "fixed")?.scalar(col::L_OVER_LC)?;
    Ok((
        fit_value(t, "a_gamma_g", ONSET_ARCH)? / (l * l),
        fit_value(t, "b_onset", ONSET_ARCH)?,
    ))
}

pub fn fig6b(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("~{κ}", "γ_{0}", true, true);
    for set in ALL {
        let (name, _, marker, color) = describe(t, set)?;
        let o = observables(t, set, "fixed")?;
        let (kappa_tilde, g0) = o
            .above(col::KAPPA_TILDE, 0.0)?
            .xy(col::KAPPA_TILDE, col::GAMMA_0)?;
        let (gg, b) = onset_law(t, set)?;
        // the fit of the lattices (3D and Mikado are for comparison), sampled densely (a
        // straight line would cut the knee on log axes) up to γ₀ = 1, where rigid fibers saturate
        let extent = crate::plot::kit::families::extent(kappa_tilde.iter().copied());
        if let (true, Some((x0, x1))) = (arch_of(&o)? == ONSET_ARCH, extent) {
            let (x, fit): (Vec<f64>, Vec<f64>) = log_space(x0, x1, 40)
                .into_iter()
                .map(|x| (x, gg + b * x))
                .filter(|&(_, g)| g <= 1.0)
                .unzip();
            main.guides
                .push(Series::line("", x, fit, color, Dash::Dashed));
        }
        main.series
            .push(Series::scatter(name, kappa_tilde, g0, color, marker, false));
    }
    main.guides.push(Series::line(
        "γ_{g} + B~{κ}",
        vec![],
        vec![],
        style::GREY,
        Dash::Dashed,
    ));
    Ok(Figure {
        main,
        insets: vec![],
    })
}

/// The collapse of Eq. 13 as γ₀/γ_g = 1 + Bκ̃/γ_g: positive at every κ̃, so no point is lost
/// on the log axes (γ₀ < γ_g happens in the floppy limit).
pub fn fig6c(t: &TableSet) -> Result<Figure> {
    let mut main = Panel::new("B~{κ}/γ_{g}", "γ_{0}/γ_{g}", true, true);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for set in ALL {
        let (name, _, marker, color) = describe(t, set)?;
        let (kappa_tilde, g0) = observables(t, set, "fixed")?
            .above(col::KAPPA_TILDE, 0.0)?
            .xy(col::KAPPA_TILDE, col::GAMMA_0)?;
        let (gg, b) = onset_law(t, set)?;
        let x: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| b * kappa_tilde / gg)
            .collect();
        let y: Vec<f64> = g0.iter().map(|g| g / gg).collect();
        x.iter().for_each(|&v| {
            lo = lo.min(v);
            hi = hi.max(v);
        });
        main.series
            .push(Series::scatter(name, x, y, color, marker, false));
    }
    if hi > 0.0 {
        let xs = log_space(lo, hi, 40);
        let ys = xs.iter().map(|x| 1.0 + x).collect();
        main.guides
            .push(Series::line("1 + x", xs, ys, style::BLACK, Dash::Dashed));
    }
    Ok(Figure {
        main,
        insets: vec![],
    })
}
