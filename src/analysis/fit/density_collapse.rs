//! The collapse of Fig. 1(c)'s inset: G/ρ̃ against κ/(μ l_c²) for the 2D and 3D lattices at
//! the same z. On the bend branch G ∝ κ, so each network has one prefactor
//! c = (G/ρ̃)/(κ/μ l_c²) = G l_c²/(ρ̃ κ) (units μ = ℓ₀ = 1, ρ̃ of the paper's Appendix, l_c the
//! network's measured mean cross-link distance). The two curves collapse when the
//! architectures' prefactors agree: the claim's number is their ratio.

use crate::analysis::ensemble::mean_sem;

/// One converged linear response of one realization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityPoint {
    pub realization: i64,
    pub kappa: f64,
    pub g: f64,
    pub rho_tilde: f64,
    pub l_c: f64,
}

/// c = G l_c²/(ρ̃ κ) of each realization at its smallest κ > 0 (the deepest bend-dominated
/// point swept), in realization order; realizations with G ≤ 0 there (floppy) are left out.
pub fn bend_prefactors(points: &[DensityPoint]) -> Vec<f64> {
    let mut best: std::collections::BTreeMap<i64, DensityPoint> = Default::default();
    for p in points.iter().filter(|p| p.kappa > 0.0 && p.rho_tilde > 0.0) {
        let e = best.entry(p.realization).or_insert(*p);
        if p.kappa < e.kappa {
            *e = *p;
        }
    }
    best.values()
        .filter(|p| p.g > 0.0)
        .map(|p| p.g * p.l_c * p.l_c / (p.rho_tilde * p.kappa))
        .collect()
}

/// mean(a)/mean(b) and its standard error, propagated from the two realization scatters
/// (0 where a side has one realization); `None` if a side is empty.
pub fn prefactor_ratio(a: &[f64], b: &[f64]) -> Option<(f64, f64)> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let ((ma, sa), (mb, sb)) = (mean_sem(a), mean_sem(b));
    let r = ma / mb;
    Some((r, r * ((sa / ma).powi(2) + (sb / mb).powi(2)).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(realization: i64, kappa: f64, g: f64, l_c: f64) -> DensityPoint {
        DensityPoint {
            realization,
            kappa,
            g,
            rho_tilde: 2.0,
            l_c,
        }
    }

    #[test]
    fn prefactor_uses_the_smallest_kappa_and_the_measured_l_c() {
        // G = 3 ρ̃ κ/l_c² below κ = 1e-3, saturating above: c = 3 from the smallest κ only.
        let pts = [
            pt(0, 1e-2, 0.01, 1.5),
            pt(0, 1e-5, 3.0 * 2.0 * 1e-5 / 2.25, 1.5),
            pt(0, 1e-4, 3.0 * 2.0 * 1e-4 / 2.25, 1.5),
            pt(1, 1e-5, 0.0, 1.5),
        ];
        let c = bend_prefactors(&pts);
        assert_eq!(c.len(), 1, "the floppy realization is left out: {c:?}");
        assert!((c[0] - 3.0).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn ratio_of_equal_architectures_is_one_and_errors_propagate() {
        let (r, e) = prefactor_ratio(&[1.0, 1.2], &[1.1, 1.1]).unwrap();
        assert!(
            (r - 1.0).abs() < 1e-12 && (e - 0.1 / 1.1).abs() < 1e-12,
            "{r} {e}"
        );
        let (r, e) = prefactor_ratio(&[5.0], &[1.0]).unwrap();
        assert_eq!((r, e), (5.0, 0.0));
        assert!(prefactor_ratio(&[], &[1.0]).is_none());
    }
}
