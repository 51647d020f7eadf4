//! Small numerical kernels shared by the extractors: least squares with standard errors,
//! log–log power laws, a weighted median, log–log interpolation.

use super::error::AnalysisError;

/// A straight-line fit y = intercept + slope · x with standard errors (ordinary least squares).
/// With exactly two points the standard errors are 0 (no residual degrees of freedom; `n` says so).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    pub slope: f64,
    pub intercept: f64,
    pub slope_se: f64,
    pub intercept_se: f64,
    pub n: usize,
}

/// Ordinary least squares on the finite pairs of (x, y).
pub fn ols(name: &'static str, x: &[f64], y: &[f64]) -> Result<LineFit, AnalysisError> {
    super::error::same_len(name, y.len(), x.len())?;
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    let n = pts.len();
    if n < 2 {
        return Err(AnalysisError::TooFew {
            name,
            have: n,
            need: 2,
        });
    }
    let nf = n as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 1e-300 * nf.max(1.0) || sxx <= 1e-24 * pts.iter().map(|p| p.0 * p.0).sum::<f64>() {
        return Err(AnalysisError::Degenerate {
            name,
            why: "all abscissae are equal",
        });
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let (slope_se, intercept_se) = if n > 2 {
        let rss: f64 = pts
            .iter()
            .map(|p| (p.1 - intercept - slope * p.0).powi(2))
            .sum();
        let s2 = rss / (nf - 2.0);
        ((s2 / sxx).sqrt(), (s2 * (1.0 / nf + mx * mx / sxx)).sqrt())
    } else {
        (0.0, 0.0)
    };
    Ok(LineFit {
        slope,
        intercept,
        slope_se,
        intercept_se,
        n,
    })
}

/// Power law y = c · x^slope fitted by least squares in log–log; only pairs with x > 0 and
/// y > 0 are used. The intercept is ln c.
pub fn power_law(name: &'static str, x: &[f64], y: &[f64]) -> Result<LineFit, AnalysisError> {
    super::error::same_len(name, y.len(), x.len())?;
    let (lx, ly): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0)
        .map(|(a, b)| (a.ln(), b.ln()))
        .unzip();
    ols(name, &lx, &ly)
}

/// The weighted median of `values` (weights ≥ 0): the value v minimising Σ w_i |values_i − v|.
/// Returns `None` when no weight is positive.
pub fn weighted_median(values: &[f64], weights: &[f64]) -> Option<f64> {
    let mut pairs: Vec<(f64, f64)> = values
        .iter()
        .zip(weights)
        .filter(|(v, w)| v.is_finite() && w.is_finite() && **w > 0.0)
        .map(|(v, w)| (*v, *w))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = pairs.iter().map(|p| p.1).sum();
    let mut acc = 0.0;
    for (i, (v, w)) in pairs.iter().enumerate() {
        acc += w;
        if acc > 0.5 * total * (1.0 + 1e-12) {
            return Some(*v);
        }
        if (acc - 0.5 * total).abs() <= 1e-12 * total {
            return Some(pairs.get(i + 1).map_or(*v, |n| 0.5 * (v + n.0)));
        }
    }
    pairs.last().map(|p| p.0)
}

/// The median of the finite values, `None` if there are none.
pub fn median(values: &[f64]) -> Option<f64> {
    weighted_median(values, &vec![1.0; values.len()])
}

/// Interpolate y at `at` between (x0, y0) and (x1, y1), linear in ln x and in ln |y| when both
/// y have the same sign and are non-zero, linear in y otherwise. The sign of y is kept.
pub fn interp_loglog(x0: f64, y0: f64, x1: f64, y1: f64, at: f64) -> f64 {
    let t = if x0 > 0.0 && x1 > 0.0 && at > 0.0 && x0 != x1 {
        (at.ln() - x0.ln()) / (x1.ln() - x0.ln())
    } else if x0 != x1 {
        (at - x0) / (x1 - x0)
    } else {
        0.0
    };
    if y0 * y1 > 0.0 {
        y0.signum() * (y0.abs().ln() + t * (y1.abs().ln() - y0.abs().ln())).exp()
    } else {
        y0 + t * (y1 - y0)
    }
}

/// The abscissa of the maximum of y near index `i` (the largest y): the vertex of the parabola
/// in ln x through steps i−1, i, i+1, kept within them; x[i] at an end or if not concave.
pub fn log_parabola_peak(x: &[f64], y: &[f64], i: usize) -> f64 {
    if i == 0 || i + 1 >= x.len() {
        return x[i];
    }
    let (x0, x1, x2) = (x[i - 1].ln(), x[i].ln(), x[i + 1].ln());
    let (y0, y1, y2) = (y[i - 1], y[i], y[i + 1]);
    let den = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
    if a < 0.0 {
        (-b / (2.0 * a)).clamp(x0, x2).exp()
    } else {
        x[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ols_recovers_line_and_error_scales_with_noise() {
        let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 - 0.5 * v).collect();
        let f = ols("y", &x, &y).unwrap();
        assert!((f.slope + 0.5).abs() < 1e-12 && (f.intercept - 3.0).abs() < 1e-12);
        assert!(f.slope_se < 1e-12);
        let yn: Vec<f64> = y
            .iter()
            .enumerate()
            .map(|(i, v)| v + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        let g = ols("y", &x, &yn).unwrap();
        assert!(g.slope_se > 1e-4 && (g.slope + 0.5).abs() < 3.0 * g.slope_se + 1e-3);
    }

    #[test]
    fn ols_rejects_degenerate_and_short_input() {
        assert!(matches!(
            ols("y", &[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]),
            Err(AnalysisError::Degenerate { .. })
        ));
        assert!(matches!(
            ols("y", &[1.0], &[1.0]),
            Err(AnalysisError::TooFew { .. })
        ));
        assert!(matches!(
            ols("y", &[1.0, 2.0], &[1.0]),
            Err(AnalysisError::Length { .. })
        ));
    }

    #[test]
    fn power_law_exponent() {
        let x: Vec<f64> = (1..30).map(|i| 1e-3 * 1.3f64.powi(i)).collect();
        let y: Vec<f64> = x.iter().map(|v| 7.0 * v.powf(1.7)).collect();
        let f = power_law("y", &x, &y).unwrap();
        assert!((f.slope - 1.7).abs() < 1e-10 && (f.intercept - 7f64.ln()).abs() < 1e-9);
    }

    #[test]
    fn weighted_median_minimises_weighted_absolute_deviation() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[1.0, 2.0, 3.0, 4.0]), Some(2.5));
        assert_eq!(weighted_median(&[1.0, 10.0], &[1.0, 3.0]), Some(10.0));
        assert_eq!(weighted_median(&[1.0], &[0.0]), None);
    }

    #[test]
    fn parabola_peak_in_log_strain() {
        let x: Vec<f64> = (0..9).map(|i| 0.1 * 1.5f64.powi(i)).collect();
        let y: Vec<f64> = x.iter().map(|v| -(v.ln() - 0.37f64.ln()).powi(2)).collect();
        let i = (0..9).max_by(|a, b| y[*a].total_cmp(&y[*b])).unwrap();
        assert!((log_parabola_peak(&x, &y, i) - 0.37).abs() < 1e-12);
        assert_eq!(log_parabola_peak(&x, &y, 0), x[0]);
    }

    #[test]
    fn loglog_interpolation_is_exact_for_power_laws() {
        let f = |x: f64| -2.0 * x.powf(2.0);
        let y = interp_loglog(0.1, f(0.1), 0.4, f(0.4), 0.2);
        assert!((y - f(0.2)).abs() < 1e-14);
    }
}
