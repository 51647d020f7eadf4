//! The critical strain γ_c at which the κ = 0 (stretching-only) network becomes rigid (paper
//! Sec. III, Figs. 1, 2, 5), by two independent estimators:
//! 1. `gamma_c_rigidity`: the first strain where K of the κ = 0 curve reaches a small fraction
//!    of its largest value on the sweep (default 1e-3);
//! 2. `gamma_c_excess_peak`: the strain of the maximum of ⟨excess length⟩/γ² (Fig. 5a: it
//!    "peaks at γ_c"), on a curve chosen by the caller (the smallest κ̃).

use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::log_parabola_peak;

/// Estimator 1. Strains increasing and positive; K ≤ 0 or non-finite steps count as floppy.
/// Between the last floppy and the first rigid step γ_c is interpolated in (ln γ, ln K), or
/// in (ln γ, K) when the floppy K is not positive.
pub fn gamma_c_rigidity(
    gamma: &[f64],
    stiffness: &[f64],
    fraction: f64,
) -> Result<f64, AnalysisError> {
    same_len("stiffness", stiffness.len(), gamma.len())?;
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(AnalysisError::Range {
            name: "fraction",
            value: fraction,
            allowed: "0 < fraction < 1",
        });
    }
    let stiffness_max = stiffness
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    if stiffness_max <= 0.0 {
        return Err(AnalysisError::Degenerate {
            name: "stiffness",
            why: "the kappa = 0 network never becomes rigid on this sweep",
        });
    }
    let level = fraction * stiffness_max;
    let i = stiffness
        .iter()
        .position(|v| v.is_finite() && *v >= level)
        .expect("stiffness_max is attained");
    if i == 0 {
        return Err(AnalysisError::Degenerate {
            name: "stiffness",
            why: "rigid already at the smallest strain; extend the sweep downwards",
        });
    }
    let (x0, x1) = (gamma[i - 1].ln(), gamma[i].ln());
    let stiffness_prev = if stiffness[i - 1].is_finite() {
        stiffness[i - 1]
    } else {
        0.0
    };
    let t = if stiffness_prev > 0.0 {
        (level.ln() - stiffness_prev.ln()) / (stiffness[i].ln() - stiffness_prev.ln())
    } else {
        (level - stiffness_prev) / (stiffness[i] - stiffness_prev)
    };
    Ok((x0 + t * (x1 - x0)).exp())
}

/// Estimator 2: strain of the maximum of ⟨excess length⟩/γ², refined by a parabola in ln γ.
/// A maximum at either end of the sweep is not a peak and is reported as degenerate.
pub fn gamma_c_excess_peak(gamma: &[f64], excess_length: &[f64]) -> Result<f64, AnalysisError> {
    same_len("excess_length", excess_length.len(), gamma.len())?;
    let scaled: Vec<f64> = gamma
        .iter()
        .zip(excess_length)
        .map(|(g, e)| {
            if *g > 0.0 && e.is_finite() {
                e / (g * g)
            } else {
                f64::NEG_INFINITY
            }
        })
        .collect();
    let i = (0..scaled.len())
        .max_by(|a, b| scaled[*a].total_cmp(&scaled[*b]))
        .ok_or(AnalysisError::TooFew {
            name: "excess_length",
            have: 0,
            need: 3,
        })?;
    let flat = scaled
        .iter()
        .all(|v| (*v - scaled[i]).abs() <= 1e-12 * scaled[i].abs());
    if flat || i == 0 || i + 1 == scaled.len() || !scaled[i].is_finite() {
        return Err(AnalysisError::Degenerate {
            name: "excess_length",
            why: "excess length / gamma^2 has no interior maximum",
        });
    }
    Ok(log_parabola_peak(gamma, &scaled, i))
}

/// Relative difference |a − b| / ((a + b)/2) of two estimates.
pub fn relative_difference(a: f64, b: f64) -> f64 {
    (a - b).abs() / (0.5 * (a + b)).abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<f64> {
        (0..61)
            .map(|i| 1e-2 * 10f64.powf(i as f64 / 20.0))
            .collect()
    }

    #[test]
    fn rigidity_onset_of_a_power_law_rise() {
        let g = grid();
        // K = 0 below γc = 0.31, K = (γ − γc)^0.75 above, with numerical noise 1e-13 below.
        let stiffness: Vec<f64> = g
            .iter()
            .map(|x| {
                if *x > 0.31 {
                    (x - 0.31f64).powf(0.75)
                } else {
                    1e-13
                }
            })
            .collect();
        let gc = gamma_c_rigidity(&g, &stiffness, 1e-3).unwrap();
        assert!((gc - 0.31).abs() / 0.31 < 0.05, "γc = {gc}");
    }

    #[test]
    fn excess_peak_at_known_strain() {
        let g = grid();
        let e: Vec<f64> = g
            .iter()
            .map(|x| x * x * (1.0 + 5.0 * (-(x / 0.3f64).ln().powi(2) / 0.1).exp()))
            .collect();
        let gc = gamma_c_excess_peak(&g, &e).unwrap();
        assert!((gc - 0.3).abs() / 0.3 < 0.01, "γc = {gc}");
    }

    #[test]
    fn the_two_estimators_agree_on_a_consistent_synthetic_network() {
        let g = grid();
        let stiffness: Vec<f64> = g
            .iter()
            .map(|x| {
                if *x > 0.3 {
                    (x - 0.3f64).powf(0.75)
                } else {
                    0.0
                }
            })
            .collect();
        let e: Vec<f64> = g
            .iter()
            .map(|x| x * x * (1.0 + 5.0 * (-(x / 0.3f64).ln().powi(2) / 0.1).exp()))
            .collect();
        let d = relative_difference(
            gamma_c_rigidity(&g, &stiffness, 1e-3).unwrap(),
            gamma_c_excess_peak(&g, &e).unwrap(),
        );
        assert!(d < 0.1, "relative difference {d}");
    }

    #[test]
    fn degenerate_curves_are_errors_not_nan() {
        let g = grid();
        assert!(gamma_c_rigidity(&g, &vec![0.0; g.len()], 1e-3).is_err());
        assert!(gamma_c_rigidity(&g, &vec![1.0; g.len()], 1e-3).is_err());
        assert!(gamma_c_rigidity(&g, &vec![1.0; g.len()], 2.0).is_err());
        let flat: Vec<f64> = g.iter().map(|x| x * x).collect();
        assert!(gamma_c_excess_peak(&g, &flat).is_err());
        assert!(gamma_c_excess_peak(&[], &[]).is_err());
    }
}
