//! Fig. 10: the apparent softening K < G just before stiffening at z = 3.8 (2D lattice,
//! the paper's L/l_c = 9, filled), absent at z = 3.2 and when the fibres are undulated by a
//! small normal pre-compression (mode `prestrain`, open). K/G vs γ at one κ̃.

use crate::io::schema::col;
use anyhow::Result;

use super::sets;
use crate::plot::kit::chart::{Figure, Panel, Series};
use crate::plot::kit::families::{curves, kappa_label, l_color, observables};
use crate::plot::kit::style::{self, Dash, Marker};
use crate::plot::kit::tables::TableSet;

fn stiffness_over_g(
    t: &TableSet,
    set: &str,
    mode: &str,
    kappa_tilde: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let g = observables(t, set, mode)?
        .near(col::KAPPA_TILDE, kappa_tilde)?
        .nonempty()?
        .scalar(col::G)?;
    let (x, stiffness) = curves(t, set, mode)?
        .near(col::KAPPA_TILDE, kappa_tilde)?
        .nonempty()?
        .xy(col::GAMMA, col::STIFFNESS)?;
    Ok((
        x,
        stiffness
            .into_iter()
            .map(|stiffness| stiffness / g)
            .collect(),
    ))
}

pub fn fig10(t: &TableSet) -> Result<Figure> {
    let all_kappa_tilde = observables(t, sets::TRI_Z38, "prestrain")?.distinct(col::KAPPA_TILDE)?;
    let kappa_tilde = all_kappa_tilde
        .iter()
        .copied()
        .min_by(|a, b| (a.log10() + 4.0).abs().total_cmp(&(b.log10() + 4.0).abs()))
        .unwrap_or(1e-4);
    let mut main = Panel::new("γ", "K/G", true, false);
    let (x, y) = stiffness_over_g(t, sets::TRI_Z38, "fixed", kappa_tilde)?;
    main.series.push(Series::points(
        format!("z = 3.8, {}", kappa_label(kappa_tilde)),
        x,
        y,
        l_color(9.0),
        Marker::Diamond,
        Dash::Solid,
    ));
    let (x, y) = stiffness_over_g(t, sets::TRI_Z38, "prestrain", kappa_tilde)?;
    main.series.push(
        Series::points(
            "with undulations (ε < 0)",
            x,
            y,
            l_color(9.0),
            Marker::Diamond,
            Dash::Dashed,
        )
        .open(),
    );
    let (x, y) = stiffness_over_g(t, sets::TRI_Z32, "fixed", kappa_tilde)?;
    main.series.push(Series::points(
        "z = 3.2",
        x,
        y,
        style::BLACK,
        Marker::Circle,
        Dash::DashDot,
    ));
    // the strain range where some curve is still on the K/G axis (stiffening leaves it)
    let (y0, y1) = (0.8, 1.6);
    let on_axis = main
        .series
        .iter()
        .flat_map(|s| s.x.iter().zip(&s.y))
        .filter(|(_, y)| (y0..=y1).contains(*y))
        .map(|(x, _)| *x);
    let (x0, x1) = crate::plot::kit::families::extent(on_axis).unwrap_or((1e-3, 1.0));
    main.guides.push(Series::line(
        "K = G",
        vec![x0, 2.0 * x1],
        vec![1.0, 1.0],
        style::GREY,
        Dash::Dotted,
    ));
    main.x_range = Some((x0 / 1.3, 2.0 * x1));
    main.y_range = Some((y0, y1));
    Ok(Figure {
        main,
        insets: vec![],
    })
}
