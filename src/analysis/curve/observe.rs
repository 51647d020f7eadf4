//! All per-curve extractions in one call, with the documented defaults (docs/model.md):
//! G from the plateau (5%), γ₀ by the chained rule and by the crossing and K = 2G rules alone,
//! σ ∼ γ and −τ ∼ γ² over the plateau, and, given γ_c, χ and α over the stiffening window
//! (γ₀ by K = 2G, γ_c) and the K ∼ σ^e exponent over γ ≥ 3γ_c. A quantity whose data are
//! missing is `None`, never NaN.

use crate::analysis::curve::exponents::{
    large_strain_exponent, small_strain_slopes, stiffening_exponent,
};
use crate::analysis::curve::linear::{Plateau, linear_modulus};
use crate::analysis::curve::onset::{
    Onset, OnsetOptions, OnsetPoint, OnsetRule, extract_onset, onset_by,
};
use crate::analysis::curve::susceptibility::{Susceptibility, fit_chi};
use crate::analysis::definitions::LARGE_STRAIN_FACTOR;
use crate::analysis::ensemble::CurvePoint;
use crate::analysis::error::AnalysisError;
use crate::analysis::regression::LineFit;

/// Relative tolerance of the G plateau.
pub const PLATEAU_REL_TOL: f64 = 0.05;

#[derive(Clone, Debug, PartialEq)]
pub struct CurveObservables {
    pub plateau: Plateau,
    /// γ₀ by the chained rule (`extract_onset`).
    pub onset: Onset,
    /// γ₀ by the crossing alone and by K = 2G alone (docs/claims.md, "γ₀ (onset)").
    pub crossing: Option<OnsetPoint>,
    pub stiffness_doubling: Option<OnsetPoint>,
    /// The largest strain of the resolved run of points that starts at the first strain.
    pub resolved_to: Option<f64>,
    /// Slopes of σ ∼ γ and −τ ∼ γ² over the plateau.
    pub small_strain: Option<(LineFit, LineFit)>,
    /// Resolved points strictly inside the stiffening window (γ₀ by K = 2G, γ_c).
    pub window_points: Option<usize>,
    pub chi: Option<Susceptibility>,
    pub alpha: Option<LineFit>,
    pub stiffness_sigma_exponent: Option<LineFit>,
}

/// The columns γ, σ, τ, K of a run of curve points.
fn columns(points: &[CurvePoint]) -> [Vec<f64>; 4] {
    let col = |f: fn(&CurvePoint) -> f64| points.iter().map(f).collect::<Vec<f64>>();
    [
        col(|p| p.gamma),
        col(|p| p.sigma),
        col(|p| p.tau),
        col(|p| p.stiffness),
    ]
}

/// Extract everything from one ensemble curve (strains increasing); `gamma_c` from the κ = 0
/// sweeps of the same network family, if there are any; `opts` are the γ₀ rule thresholds.
/// What is found by scanning from the first strain (G, γ₀, the small-strain slopes) reads only
/// the resolved run that starts there, so it never reaches across an unresolved strain; the
/// window fits (χ, α, K ∼ σ^e) read every resolved point of their window.
pub fn observe(
    curve: &[CurvePoint],
    gamma_c: Option<f64>,
    opts: &OnsetOptions,
) -> Result<CurveObservables, AnalysisError> {
    let head_len = curve
        .iter()
        .position(|p| !p.resolved)
        .unwrap_or(curve.len());
    let [gamma, sigma, tau, stiffness] = columns(&curve[..head_len]);
    let plateau = linear_modulus(&gamma, &stiffness, PLATEAU_REL_TOL)?;
    let onset = extract_onset(&gamma, &sigma, &tau, &stiffness, plateau.g, opts)?;
    let head = (&gamma[..], &sigma[..], &tau[..], &stiffness[..]);
    let crossing = onset_by(OnsetRule::Crossing, head, plateau.g, opts)?;
    let stiffness_doubling = onset_by(OnsetRule::StiffnessDoubling, head, plateau.g, opts)?;
    let small_strain = small_strain_slopes(&gamma, &sigma, &tau, plateau.gamma_max).ok();
    let resolved: Vec<CurvePoint> = curve.iter().filter(|p| p.resolved).cloned().collect();
    let [gamma, sigma, tau, stiffness] = columns(&resolved);
    let window = stiffness_doubling
        .zip(gamma_c)
        .filter(|(p, gc)| *gc > p.gamma_0);
    let window_points =
        window.map(|(p, gc)| gamma.iter().filter(|g| **g > p.gamma_0 && **g < gc).count());
    let chi =
        window.and_then(|(p, gc)| fit_chi(&gamma, &tau, &stiffness, plateau.g, p.gamma_0, gc).ok());
    let alpha = window.and_then(|(p, gc)| {
        stiffening_exponent(
            &gamma,
            &sigma,
            &stiffness,
            (p.sigma_0, p.stiffness_0),
            p.gamma_0,
            gc,
        )
        .ok()
    });
    let stiffness_sigma_exponent = gamma_c.and_then(|gc| {
        large_strain_exponent(&gamma, &sigma, &stiffness, LARGE_STRAIN_FACTOR * gc).ok()
    });
    Ok(CurveObservables {
        plateau,
        onset,
        crossing,
        stiffness_doubling,
        resolved_to: curve[..head_len].last().map(|p| p.gamma),
        small_strain,
        window_points,
        chi,
        alpha,
        stiffness_sigma_exponent,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(gamma: f64, sigma: f64, tau: f64, stiffness: f64) -> CurvePoint {
        CurvePoint::resolved(gamma, sigma, tau, stiffness)
    }

    #[test]
    fn a_stiffening_curve_yields_every_observable() {
        let (g, g0) = (1e-3, 0.1);
        let curve: Vec<CurvePoint> = (0..60)
            .map(|i| {
                let x = 1e-3 * 10f64.powf(i as f64 / 15.0);
                let s = g * x * (1.0 + (x / g0).powi(2));
                let t = -g / g0 * x * x * (1.0 + (x / g0).powi(2));
                point(x, s, t, g + 5.0 * t.abs())
            })
            .collect();
        let o = observe(&curve, Some(0.3), &OnsetOptions::default()).unwrap();
        assert!((o.plateau.g - g).abs() / g < 0.05);
        assert_eq!(o.onset.rule, OnsetRule::Crossing);
        let (s, t) = o.small_strain.unwrap();
        assert!(
            (s.slope - 1.0).abs() < 0.03 && (t.slope - 2.0).abs() < 0.05,
            "{s:?} {t:?}"
        );
        // χ inherits the small bias of the plateau median G (K already rises within 5%).
        let chi = o.chi.unwrap().chi;
        println!("G = {}, chi = {chi}", o.plateau.g);
        assert!((chi - 5.0).abs() / 5.0 < 0.01, "chi = {chi}");
        assert!(o.alpha.is_some() && o.stiffness_sigma_exponent.is_some());
    }

    #[test]
    fn without_gamma_c_or_stiffening_the_regime_ii_quantities_are_none() {
        let curve: Vec<CurvePoint> = (1..20)
            .map(|i| point(0.01 * i as f64, 0.01 * i as f64, 0.0, 1.0))
            .collect();
        let o = observe(&curve, None, &OnsetOptions::default()).unwrap();
        assert_eq!(
            (o.onset.rule, o.chi, o.alpha, o.stiffness_sigma_exponent),
            (OnsetRule::None, None, None, None)
        );
        assert!(o.small_strain.is_none(), "τ = 0 has no −τ ∼ γ² slope");
    }
}
