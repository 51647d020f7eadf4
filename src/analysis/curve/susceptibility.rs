//! The susceptibility χ to the normal stress (paper Eqs. 17–18, Figs. 8–9): in the stiffening
//! regime γ₀ ≤ γ ≤ γ_c, K ≃ G + χ|τ| (Eq. 17), and χ = (L/l_c)² ∼ 1/γ₀ (Eq. 18).

use crate::analysis::curve::regime_ii::window_with_ends;
use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::{LineFit, median, power_law, weighted_median};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Susceptibility {
    /// χ of Eq. 17.
    pub chi: f64,
    /// Median over the window of |K − (G + χ|τ|)| / K: how well Eq. 17 holds.
    pub median_rel_dev: f64,
    /// Strain steps in the window.
    pub n: usize,
}

/// χ from K − G = χ|τ| over `gamma_0 ≤ γ ≤ gamma_c`, fitted through the origin by least
/// absolute deviations: χ minimises Σ |K − G − χ|τ||, which is the |τ|-weighted median of
/// (K − G)/|τ|; a few steps off the line (a jump, a solver hiccup) do not move it.
pub fn fit_chi(
    gamma: &[f64],
    tau: &[f64],
    stiffness: &[f64],
    g: f64,
    gamma_0: f64,
    gamma_c: f64,
) -> Result<Susceptibility, AnalysisError> {
    same_len("tau", tau.len(), gamma.len())?;
    same_len("stiffness", stiffness.len(), gamma.len())?;
    if !(gamma_0 > 0.0 && gamma_c > gamma_0) {
        return Err(AnalysisError::Range {
            name: "gamma_c",
            value: gamma_c,
            allowed: "gamma_c > gamma_0 > 0",
        });
    }
    let window: Vec<(f64, f64)> = (0..gamma.len())
        .filter(|&i| {
            gamma[i] >= gamma_0
                && gamma[i] <= gamma_c
                && tau[i].is_finite()
                && stiffness[i].is_finite()
        })
        .map(|i| (tau[i].abs(), stiffness[i]))
        .collect();
    chi_of_window(&window, g)
}

/// χ of Eq. 17 on window points (|τ|, K): the |τ|-weighted median of (K − G)/|τ| over the
/// points with τ ≠ 0 (at least two).
pub fn chi_weighted_median(window: &[(f64, f64)], g: f64) -> Result<f64, AnalysisError> {
    let usable: Vec<&(f64, f64)> = window.iter().filter(|p| p.0 > 0.0).collect();
    if usable.len() < 2 {
        return Err(AnalysisError::TooFew {
            name: "steps with gamma_0 <= gamma <= gamma_c and tau != 0",
            have: usable.len(),
            need: 2,
        });
    }
    let ratios: Vec<f64> = usable.iter().map(|p| (p.1 - g) / p.0).collect();
    let weights: Vec<f64> = usable.iter().map(|p| p.0).collect();
    Ok(weighted_median(&ratios, &weights).expect("weights are positive"))
}

/// How well Eq. 17 holds on window points (|τ|, K) for a given χ: the median of
/// |K − G − χ|τ||/K over the points with K ≠ 0 (0 for none).
pub fn relation_deviation(window: &[(f64, f64)], g: f64, chi: f64) -> f64 {
    let devs: Vec<f64> = window
        .iter()
        .filter(|p| p.1 != 0.0)
        .map(|p| (p.1 - g - chi * p.0).abs() / p.1.abs())
        .collect();
    median(&devs).unwrap_or(0.0)
}

/// χ of Eq. 17 and its in-sample check on window points (|τ|, K).
fn chi_of_window(window: &[(f64, f64)], g: f64) -> Result<Susceptibility, AnalysisError> {
    let chi = chi_weighted_median(window, g)?;
    Ok(Susceptibility {
        chi,
        median_rel_dev: relation_deviation(window, g, chi),
        n: window.len(),
    })
}

/// The state at the onset of stiffening, as extracted (`onset::OnsetPoint` without σ₀).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnsetState {
    pub gamma_0: f64,
    pub tau_0: f64,
    pub stiffness_0: f64,
}

/// χ as in [`fit_chi`], on the window of `regime_ii::window_with_ends`: the onset state
/// (γ₀, τ₀, K₀), the steps inside, and K, τ interpolated at γ_c.
pub fn fit_chi_with_ends(
    gamma: &[f64],
    tau: &[f64],
    stiffness: &[f64],
    g: f64,
    onset: OnsetState,
    gamma_c: f64,
) -> Result<Susceptibility, AnalysisError> {
    let tau_abs: Vec<f64> = tau.iter().map(|t| t.abs()).collect();
    let start = (onset.tau_0.abs(), onset.stiffness_0);
    let window = window_with_ends(gamma, &tau_abs, stiffness, start, onset.gamma_0, gamma_c)?;
    chi_of_window(&window, g)
}

/// The exponent of χ ∼ (L/l_c)^e (Eq. 18 predicts 2), log–log least squares over networks.
pub fn chi_exponent(l_over_lc: &[f64], chi: &[f64]) -> Result<LineFit, AnalysisError> {
    power_law("chi vs L/l_c", l_over_lc, chi)
}

/// The spread max/min of χ·γ₀ over networks (Eq. 18: χ ∼ 1/γ₀ makes it constant).
pub fn chi_gamma0_spread(chi: &[f64], gamma_0: &[f64]) -> Result<f64, AnalysisError> {
    same_len("gamma_0", gamma_0.len(), chi.len())?;
    let prod: Vec<f64> = chi
        .iter()
        .zip(gamma_0)
        .map(|(c, g)| c * g)
        .filter(|p| p.is_finite() && *p > 0.0)
        .collect();
    if prod.len() < 2 {
        return Err(AnalysisError::TooFew {
            name: "chi * gamma_0 > 0",
            have: prod.len(),
            need: 2,
        });
    }
    let (lo, hi) = prod
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), p| (l.min(*p), h.max(*p)));
    Ok(hi / lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stiffening(chi: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let gm: Vec<f64> = (0..40)
            .map(|i| 1e-2 * 10f64.powf(i as f64 / 20.0))
            .collect();
        let tau: Vec<f64> = gm.iter().map(|x| -1e-3 * (x / 0.05).powi(3)).collect();
        let stiffness: Vec<f64> = tau.iter().map(|t| 1e-3 + chi * t.abs()).collect();
        (gm, tau, stiffness)
    }

    #[test]
    fn chi_of_an_exact_stiffening_relation() {
        let (gm, tau, stiffness) = stiffening(9.0);
        let s = fit_chi(&gm, &tau, &stiffness, 1e-3, 0.05, 0.3).unwrap();
        assert!((s.chi - 9.0).abs() < 1e-9 && s.median_rel_dev < 1e-9 && s.n > 5);
    }

    #[test]
    fn chi_is_robust_to_outlying_steps() {
        let (gm, tau, mut stiffness) = stiffening(9.0);
        let idx: Vec<usize> = (0..gm.len())
            .filter(|&i| gm[i] >= 0.05 && gm[i] <= 0.3)
            .collect();
        stiffness[idx[2]] *= 5.0;
        stiffness[idx[5]] *= 0.1;
        let s = fit_chi(&gm, &tau, &stiffness, 1e-3, 0.05, 0.3).unwrap();
        assert!((s.chi - 9.0).abs() / 9.0 < 1e-6, "chi = {}", s.chi);
    }

    #[test]
    fn empty_window_and_flat_tau_are_errors() {
        let (gm, _, stiffness) = stiffening(9.0);
        assert!(fit_chi(&gm, &vec![0.0; gm.len()], &stiffness, 1e-3, 0.05, 0.3).is_err());
        assert!(fit_chi(&gm, &stiffness, &stiffness, 1e-3, 0.3, 0.05).is_err());
    }

    #[test]
    fn chi_with_ends_on_a_coarse_grid() {
        // Four steps per decade: no step inside [γ₀, γ_c] = [0.06, 0.09].
        let gm: Vec<f64> = (0..12).map(|i| 1e-3 * 10f64.powf(i as f64 / 4.0)).collect();
        let tau: Vec<f64> = gm.iter().map(|x| -1e-3 * (x / 0.05).powi(2)).collect();
        let stiffness: Vec<f64> = tau.iter().map(|t| 1e-3 + 9.0 * t.abs()).collect();
        assert!(fit_chi(&gm, &tau, &stiffness, 1e-3, 0.06, 0.09).is_err());
        let t0 = -1e-3 * (0.06f64 / 0.05).powi(2);
        let onset = OnsetState {
            gamma_0: 0.06,
            tau_0: t0,
            stiffness_0: 1e-3 + 9.0 * t0.abs(),
        };
        let s = fit_chi_with_ends(&gm, &tau, &stiffness, 1e-3, onset, 0.09).unwrap();
        // The γ_c end is interpolated in log–log: exact for the power law τ ∝ γ², close for K.
        assert!((s.chi - 9.0).abs() < 0.2, "chi = {}", s.chi);
        assert_eq!(s.n, 2);
        assert!(s.median_rel_dev < 0.02, "{s:?}");
        let flat = OnsetState {
            tau_0: 0.0,
            ..onset
        };
        assert!(
            fit_chi_with_ends(&gm, &vec![0.0; 12], &stiffness, 1e-3, flat, 0.09).is_err(),
            "τ = 0 everywhere: no χ"
        );
        assert!(fit_chi_with_ends(&gm, &tau, &stiffness, 1e-3, onset, 0.05).is_err());
    }

    #[test]
    fn eq18_scalings() {
        let l = [3.0, 6.0, 9.0, 15.0];
        let chi: Vec<f64> = l.iter().map(|x| x * x).collect();
        let f = chi_exponent(&l, &chi).unwrap();
        assert!((f.slope - 2.0).abs() < 1e-12);
        let g0: Vec<f64> = chi.iter().map(|c| 0.8 / c).collect();
        assert!((chi_gamma0_spread(&chi, &g0).unwrap() - 1.0).abs() < 1e-12);
        assert!(chi_gamma0_spread(&[1.0], &[1.0]).is_err());
    }
}
