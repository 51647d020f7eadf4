//! The stiffening window W = (γ₀, γ_c) of docs/claims.md ("Stiffening window") and the
//! Eq. 17 measures on it: χ over W, and the deviation |K − G − χ|τ||/K with the paper's
//! χ = (L/l_c)² (Eq. 18) or with a χ fitted on one half of W's strains and scored on the other
//! (interleaved, or the lower half against the upper).

use crate::analysis::curve::susceptibility::{chi_weighted_median, relation_deviation};
use crate::analysis::definitions::MIN_WINDOW_POINTS;
use crate::analysis::ensemble::CurvePoint;
use crate::analysis::error::AnalysisError;

/// The points (|τ|, K) of the resolved curve points strictly inside (gamma_0, gamma_c), in
/// increasing strain; an error when W is empty or holds fewer than `MIN_WINDOW_POINTS`.
pub fn window(
    curve: &[CurvePoint],
    gamma_0: f64,
    gamma_c: f64,
) -> Result<Vec<(f64, f64)>, AnalysisError> {
    if !(gamma_0 > 0.0 && gamma_c > gamma_0) {
        return Err(AnalysisError::Range {
            name: "gamma_c",
            value: gamma_c,
            allowed: "gamma_c > gamma_0 > 0 (a non-empty window)",
        });
    }
    let pts: Vec<(f64, f64)> = curve
        .iter()
        .filter(|p| p.resolved && p.gamma > gamma_0 && p.gamma < gamma_c)
        .map(|p| (p.tau.abs(), p.stiffness))
        .collect();
    if pts.len() < MIN_WINDOW_POINTS {
        return Err(AnalysisError::TooFew {
            name: "recorded strains inside (gamma_0, gamma_c): window unresolved",
            have: pts.len(),
            need: MIN_WINDOW_POINTS,
        });
    }
    Ok(pts)
}

/// χ over W: the |τ|-weighted median of (K − G)/|τ|.
pub fn window_chi(w: &[(f64, f64)], g: f64) -> Result<f64, AnalysisError> {
    chi_weighted_median(w, g)
}

/// Eq. 17 with a χ given in advance (the paper's (L/l_c)²): median |K − G − χ|τ||/K over W.
pub fn deviation_with(w: &[(f64, f64)], g: f64, chi: f64) -> f64 {
    relation_deviation(w, g, chi)
}

/// Eq. 17 out of sample: χ fitted on the odd-indexed points of W (1st, 3rd, … in strain
/// order: indices 0, 2, …), the deviation scored on the even-indexed ones (indices 1, 3, …).
pub fn deviation_cross_validated(w: &[(f64, f64)], g: f64) -> Result<f64, AnalysisError> {
    let (fit, score): (Vec<(usize, &(f64, f64))>, Vec<_>) =
        w.iter().enumerate().partition(|(i, _)| i % 2 == 0);
    let fit: Vec<(f64, f64)> = fit.into_iter().map(|(_, p)| *p).collect();
    let score: Vec<(f64, f64)> = score.into_iter().map(|(_, p)| *p).collect();
    let chi = chi_weighted_median(&fit, g)?;
    Ok(relation_deviation(&score, g, chi))
}

/// Eq. 17 out of sample on a contiguous split: χ fitted on the lower half of W (its first
/// ⌊n/2⌋ points in strain order), the deviation scored on the upper half.
pub fn deviation_split(w: &[(f64, f64)], g: f64) -> Result<f64, AnalysisError> {
    let (fit, score) = w.split_at(w.len() / 2);
    let chi = chi_weighted_median(fit, g)?;
    Ok(relation_deviation(score, g, chi))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// K = G + χ|τ| with −τ = c γ², 4 points per tenth of a decade from 0.05 to 0.5.
    fn curve(chi: f64, wobble: f64) -> Vec<CurvePoint> {
        (0..41)
            .map(|i| {
                let gamma = 0.05 * 10f64.powf(i as f64 / 40.0);
                let tau = -0.1 * gamma * gamma;
                let stiffness = 0.01 + chi * tau.abs() * (1.0 + wobble * (-1f64).powi(i));
                CurvePoint::resolved(gamma, 0.0, tau, stiffness)
            })
            .collect()
    }

    #[test]
    fn eq_17_with_the_right_chi_holds_and_with_the_wrong_chi_fails() {
        let w = window(&curve(16.0, 0.0), 0.06, 0.4).unwrap();
        assert!(deviation_with(&w, 0.01, 16.0) < 1e-12);
        assert!((window_chi(&w, 0.01).unwrap() - 16.0).abs() < 1e-9);
        // The paper's χ off by 3.5× (tri_z32's case): the deviation is large, the claim fails.
        let d = deviation_with(&w, 0.01, 16.0 / 3.5);
        assert!(d > 0.25, "{d}");
    }

    #[test]
    fn an_alternating_curve_fails_out_of_sample_but_not_in_sample() {
        // K alternates ±60% about the line: fitted on the +60% points, scored on the −60% ones.
        let w = window(&curve(16.0, 0.6), 0.06, 0.4).unwrap();
        let cv = deviation_cross_validated(&w, 0.01).unwrap();
        assert!(cv > 0.25, "{cv}");
        let in_sample = deviation_with(&w, 0.01, window_chi(&w, 0.01).unwrap());
        assert!(in_sample < cv, "{in_sample} vs {cv}");
    }

    #[test]
    fn a_window_with_too_few_strains_is_unresolved() {
        let c = curve(16.0, 0.0);
        // (0.1, 0.12) holds 3 of the 41 strains.
        assert!(matches!(
            window(&c, 0.1, 0.12),
            Err(AnalysisError::TooFew { have: 3, .. })
        ));
        let mut c2 = c.clone();
        c2.iter_mut().step_by(2).for_each(|p| p.resolved = false);
        assert!(window(&c2, 0.06, 0.4).unwrap().len() < window(&c, 0.06, 0.4).unwrap().len());
        assert!(window(&c, 0.4, 0.06).is_err());
    }

    #[test]
    fn a_chi_that_steps_inside_w_passes_the_interleaved_split_and_fails_the_contiguous_one() {
        // K = G + χ|τ| with χ = 16 on the lowest 40% of W's strains and 32 above: each odd
        // strain has an even neighbour with its χ, but the lower half is mostly χ = 16 and
        // the upper half all χ = 32.
        let pts: Vec<CurvePoint> = (0..41)
            .map(|i| {
                let gamma = 0.05 * 10f64.powf(i as f64 / 40.0);
                let tau = -0.1 * gamma * gamma;
                let chi = if i <= 16 { 16.0 } else { 32.0 };
                CurvePoint::resolved(gamma, 0.0, tau, 0.01 + chi * tau.abs())
            })
            .collect();
        let w = window(&pts, 0.05, 0.6).unwrap();
        assert_eq!(w.len(), 40);
        let interleaved = deviation_cross_validated(&w, 0.01).unwrap();
        let contiguous = deviation_split(&w, 0.01).unwrap();
        assert!(interleaved < 1e-12, "{interleaved}");
        assert!(contiguous > 0.25, "{contiguous}");
        // On the constant χ of Eq. 17 both hold.
        let w = window(&curve(16.0, 0.0), 0.06, 0.4).unwrap();
        assert!(deviation_split(&w, 0.01).unwrap() < 1e-12);
    }
}
