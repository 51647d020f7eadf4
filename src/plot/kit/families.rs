//! Shared building blocks of the figures: the κ̃ and L/l_c colour/marker conventions (the same
//! value gets the same colour and marker in every figure) and per-κ̃ families of curves.

use crate::io::schema::col;
use anyhow::Result;
use plotters::style::RGBColor;

use super::chart::Series;
use super::style::{self, Dash, Marker};
use super::tables::{Table, TableSet};

/// Colour of κ̃ = kappa_tilde: viridis position by log₁₀ κ̃ over [10⁻⁶, 1] (every κ̃ the
/// profiles sweep or solve gets its own colour); κ̃ = 0 is black.
pub fn kappa_color(kappa_tilde: f64) -> RGBColor {
    if kappa_tilde <= 0.0 {
        style::BLACK
    } else {
        style::viridis(0.85 * ((kappa_tilde.log10() + 6.0) / 6.0).clamp(0.0, 1.0))
    }
}

/// Marker of κ̃: by decade, so one κ̃ has one marker everywhere.
pub fn kappa_marker(kappa_tilde: f64) -> Marker {
    if kappa_tilde <= 0.0 {
        Marker::Plus
    } else {
        style::marker((-kappa_tilde.log10()).round().max(0.0) as usize)
    }
}

/// Line style of κ̃, paired with its marker.
pub fn kappa_dash(kappa_tilde: f64) -> Dash {
    if kappa_tilde <= 0.0 {
        Dash::Dashed
    } else {
        style::dash((-kappa_tilde.log10()).round().max(0.0) as usize)
    }
}

/// Colour of L/l_c: viridis position by log L/l_c over [2, 20].
pub fn l_color(l: f64) -> RGBColor {
    style::viridis(0.85 * ((l / 2.0).log10() / 1.0).clamp(0.0, 1.0))
}

/// Marker of a set, in the order of the caption of Fig. 6 (○ △ ◇ □ for increasing L/l_c),
/// by the measured L/l_c of fibernet's 2D lattices (≈ 4, 9, 15, 19); × FCC, ▽ FCC sheared in
/// a {111} plane, + Mikado.
pub fn set_marker(arch: &str, l: f64) -> Marker {
    match arch {
        "fcc" => Marker::Cross,
        "fcc111" => Marker::TriangleDown,
        "mikado" => Marker::Plus,
        _ if l < 6.0 => Marker::Circle,
        _ if l < 12.0 => Marker::TriangleUp,
        _ if l < 17.0 => Marker::Diamond,
        _ => Marker::Square,
    }
}

/// "10^{−4}", "3×10^{−4}", "0.5" — a number as rich text.
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let e = v.abs().log10().floor() as i32;
    if (-2..=2).contains(&e) {
        return format!("{}", (v * 1e4).round() / 1e4).replace('-', "−");
    }
    let m = v / 10f64.powi(e);
    let exp = format!("10^{{{}}}", e.to_string().replace('-', "−"));
    if (m - 1.0).abs() < 1e-6 {
        return exp;
    }
    let mantissa = format!("{m:.2}");
    format!(
        "{}×{exp}",
        mantissa.trim_end_matches('0').trim_end_matches('.')
    )
}

/// Legend text "κ̃ = value".
pub fn kappa_label(kappa_tilde: f64) -> String {
    if kappa_tilde <= 0.0 {
        "κ = 0".into()
    } else {
        format!("~{{κ}} = {}", number(kappa_tilde))
    }
}

/// `curves` of one set and boundary mode.
pub fn curves(t: &TableSet, set: &str, mode: &str) -> Result<Table> {
    t.table("curves")?
        .eq(col::SET, set)?
        .eq(col::MODE, mode)?
        .nonempty()
}

/// `observables` ensemble rows (realization −1) of one set and mode.
pub fn observables(t: &TableSet, set: &str, mode: &str) -> Result<Table> {
    t.table("observables")?
        .eq(col::SET, set)?
        .eq(col::MODE, mode)?
        .eq(col::REALIZATION, "-1")?
        .nonempty()
}

/// One series per κ̃ of `table` with `f` giving (x, y) of the rows of that κ̃; κ̃ = 0 becomes a
/// dashed line when `with_zero`, and is skipped otherwise.
pub fn per_kappa(
    table: &Table,
    with_zero: bool,
    f: impl Fn(&Table) -> Result<(Vec<f64>, Vec<f64>)>,
) -> Result<Vec<Series>> {
    let mut out = Vec::new();
    for kappa_tilde in table.distinct(col::KAPPA_TILDE)? {
        if kappa_tilde <= 0.0 && !with_zero {
            continue;
        }
        let (x, y) = f(&table.near(col::KAPPA_TILDE, kappa_tilde)?)?;
        out.push(if kappa_tilde <= 0.0 {
            Series::line(kappa_label(kappa_tilde), x, y, style::BLACK, Dash::Dashed)
        } else {
            Series::points(
                kappa_label(kappa_tilde),
                x,
                y,
                kappa_color(kappa_tilde),
                kappa_marker(kappa_tilde),
                kappa_dash(kappa_tilde),
            )
        });
    }
    Ok(out)
}

/// A legend-only entry (no data), e.g. "open symbols: L/l_c = 9".
pub fn legend_entry(label: &str, marker: Marker, filled: bool) -> Series {
    Series::scatter(label, vec![], vec![], style::GREY, marker, filled)
}

/// A power-law guide y = a x^p across [x0, x1].
pub fn power_guide(
    label: &str,
    a: f64,
    p: f64,
    x0: f64,
    x1: f64,
    dash: Dash,
    color: RGBColor,
) -> Series {
    let xs = log_space(x0, x1, 20);
    let ys = xs.iter().map(|x| a * x.powf(p)).collect();
    Series::line(label, xs, ys, color, dash)
}

/// n + 1 points from x0 to x1 evenly spaced on a log axis (curves that must not cut a knee).
pub fn log_space(x0: f64, x1: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| x0 * (x1 / x0).powf(i as f64 / n as f64))
        .collect()
}

/// A vertical guide line at x across the positive y extent of the panel's series.
pub fn vertical(p: &super::chart::Panel, x: f64, label: &str) -> Series {
    let ys = p
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .filter(|y| y.is_finite() && (!p.y_log || *y > 0.0));
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |a, y| {
        (a.0.min(y), a.1.max(y))
    });
    Series::line(label, vec![x, x], vec![lo, hi], style::BLUE, Dash::Dotted)
}

/// Finite positive extent of some values.
pub fn extent(v: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    v.into_iter()
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold(None, |acc, x| match acc {
            None => Some((x, x)),
            Some((a, b)) => Some((a.min(x), b.max(x))),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_like_a_paper() {
        assert_eq!(number(1e-4), "10^{−4}");
        assert_eq!(number(3e-5), "3×10^{−5}");
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(2.5e-6), "2.5×10^{−6}");
        assert_eq!(kappa_label(1e-3), "~{κ} = 10^{−3}");
    }

    #[test]
    fn kappa_colour_is_a_function_of_the_value() {
        assert_eq!(kappa_color(1e-4), kappa_color(1e-4 * (1.0 + 1e-12)));
        assert_ne!(kappa_color(1e-4), kappa_color(1e-3));
        assert_eq!(kappa_color(0.0), style::BLACK);
    }
}
