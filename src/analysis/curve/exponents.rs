//! Power laws of the paper, all as log–log least squares with standard errors:
//! the stiffening exponent α (K ∼ σ^α in regime II, Fig. 2b), the large-strain K ∼ σ^{1/2},
//! the small-strain σ ∼ γ and −τ ∼ γ² (Fig. 2a), G ∼ κ̃ → κ̃⁰ (Fig. 1a inset), and the
//! energy split U_b ∼ κ̃, U_s ∼ κ̃² in the linear regime (Fig. 5c inset, Eqs. 14–15).

use crate::analysis::curve::regime_ii::window_with_ends;
use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::{LineFit, power_law};

/// Fit y ∼ x^slope over the steps whose strain lies in [lo, hi].
fn windowed(
    name: &'static str,
    gamma: &[f64],
    x: &[f64],
    y: &[f64],
    lo: f64,
    hi: f64,
) -> Result<LineFit, AnalysisError> {
    same_len(name, x.len(), gamma.len())?;
    same_len(name, y.len(), gamma.len())?;
    let idx: Vec<usize> = (0..gamma.len())
        .filter(|&i| gamma[i] >= lo && gamma[i] <= hi)
        .collect();
    let xs: Vec<f64> = idx.iter().map(|&i| x[i]).collect();
    let ys: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
    power_law(name, &xs, &ys)
}

/// α of K ∼ σ^α over regime II, γ₀ ≤ γ ≤ γ_c, on the window of
/// `regime_ii::window_with_ends` (from the onset point (σ₀, K₀) to (σ, K) at γ_c).
pub fn stiffening_exponent(
    gamma: &[f64],
    sigma: &[f64],
    stiffness: &[f64],
    onset: (f64, f64),
    gamma_0: f64,
    gamma_c: f64,
) -> Result<LineFit, AnalysisError> {
    let window = window_with_ends(gamma, sigma, stiffness, onset, gamma_0, gamma_c)?;
    let (xs, ys): (Vec<f64>, Vec<f64>) = window.into_iter().unzip();
    power_law("alpha (K vs sigma, gamma_0..gamma_c)", &xs, &ys)
}

/// The exponent of K ∼ σ^e for γ ≥ `gamma_min` (the paper: 1/2 for γ ≫ γ_c; fibernet uses
/// `gamma_min` = 3 γ_c, see docs/model.md).
pub fn large_strain_exponent(
    gamma: &[f64],
    sigma: &[f64],
    stiffness: &[f64],
    gamma_min: f64,
) -> Result<LineFit, AnalysisError> {
    windowed(
        "K vs sigma, gamma >= gamma_min",
        gamma,
        sigma,
        stiffness,
        gamma_min,
        f64::INFINITY,
    )
}

/// Slopes of σ ∼ γ and −τ ∼ γ² over γ ≤ `gamma_max` (steps with −τ ≤ 0 are left out of the
/// second fit and show up as a smaller `n`).
pub fn small_strain_slopes(
    gamma: &[f64],
    sigma: &[f64],
    tau: &[f64],
    gamma_max: f64,
) -> Result<(LineFit, LineFit), AnalysisError> {
    let minus_tau: Vec<f64> = tau.iter().map(|t| -t).collect();
    Ok((
        windowed("sigma vs gamma", gamma, gamma, sigma, 0.0, gamma_max)?,
        windowed("-tau vs gamma", gamma, gamma, &minus_tau, 0.0, gamma_max)?,
    ))
}

/// Slopes of U_b ∼ κ̃^s and U_s ∼ κ̃^s at one small strain over bend-dominated networks
/// (Eqs. 14–15: 1 and 2).
pub fn energy_kappa_slopes(
    kappa_tilde: &[f64],
    u_bend: &[f64],
    u_stretch: &[f64],
) -> Result<(LineFit, LineFit), AnalysisError> {
    Ok((
        power_law("U_b vs kappa_tilde", kappa_tilde, u_bend)?,
        power_law("U_s vs kappa_tilde", kappa_tilde, u_stretch)?,
    ))
}

/// Fraction U_b / (U_b + U_s) of the energy stored in bending; `None` when no energy is stored.
pub fn bend_fraction(u_bend: f64, u_stretch: f64) -> Option<f64> {
    let total = u_bend + u_stretch;
    (total > 0.0 && total.is_finite()).then(|| u_bend / total)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gm() -> Vec<f64> {
        (0..50)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 12.0))
            .collect()
    }

    #[test]
    fn regime_exponents_of_a_piecewise_power_law() {
        let g = gm();
        // σ ∝ γ^4 in regime II (0.05..0.3) with K ∝ σ^0.75 ⇔ K ∝ γ^3.
        let sigma: Vec<f64> = g.iter().map(|x| x.powi(4)).collect();
        let stiffness: Vec<f64> = g.iter().map(|x| 4.0 * x.powi(3)).collect();
        // The onset point on the same law, γ₀ = 0.05; the γ_c end interpolated at 0.3.
        let onset = (0.05f64.powi(4), 4.0 * 0.05f64.powi(3));
        let a = stiffening_exponent(&g, &sigma, &stiffness, onset, 0.05, 0.3).unwrap();
        assert!((a.slope - 0.75).abs() < 1e-10, "{a:?}");
        let s2: Vec<f64> = g.iter().map(|x| x * x).collect();
        let stiffness2: Vec<f64> = g.iter().map(|x| 2.0 * x).collect();
        assert!(
            (large_strain_exponent(&g, &s2, &stiffness2, 1.0)
                .unwrap()
                .slope
                - 0.5)
                .abs()
                < 1e-10
        );
    }

    #[test]
    fn small_strain_slopes_ignore_wrong_sign_steps() {
        let g = gm();
        let sigma: Vec<f64> = g.iter().map(|x| 0.1 * x).collect();
        let mut tau: Vec<f64> = g.iter().map(|x| -0.3 * x * x).collect();
        tau[0] = 1e-9;
        let (s, t) = small_strain_slopes(&g, &sigma, &tau, 1e-2).unwrap();
        assert!((s.slope - 1.0).abs() < 1e-10 && (t.slope - 2.0).abs() < 1e-10);
        assert_eq!(s.n, t.n + 1);
    }

    #[test]
    fn energy_slopes_of_the_floppy_limit() {
        let kappa_tilde = [1e-6, 1e-5, 1e-4];
        let ub: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| 3.0 * kappa_tilde)
            .collect();
        let us: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| 50.0 * kappa_tilde * kappa_tilde)
            .collect();
        let (b, s) = energy_kappa_slopes(&kappa_tilde, &ub, &us).unwrap();
        assert!((b.slope - 1.0).abs() < 1e-12 && (s.slope - 2.0).abs() < 1e-12);
        assert!(
            energy_kappa_slopes(&kappa_tilde, &ub, &[0.0; 3]).is_err(),
            "no stretching energy: no slope"
        );
    }

    #[test]
    fn bend_fraction_is_defined_only_with_energy() {
        assert_eq!(bend_fraction(3.0, 1.0), Some(0.75));
        assert_eq!(bend_fraction(0.0, 0.0), None);
    }
}
