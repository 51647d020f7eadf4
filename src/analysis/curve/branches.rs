//! The two elastic branches of the linear modulus over κ̃ (paper Fig. 1a inset) as selections
//! of one network's κ̃ scan: the bend-dominated branch, where G ∼ κ̃, and the stretch-dominated
//! branch, where G ∼ κ̃⁰; and slopes of a quantity over κ̃ on a selection.

use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::{LineFit, power_law};

/// Which κ̃ of a scan to keep, by G relative to the largest G of the scan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModulusBranch {
    /// G ≤ `below` · max G (fibernet: 0.05).
    Bend { below: f64 },
    /// G ≥ `above` · max G (fibernet: 0.8).
    Stretch { above: f64 },
}

/// Indices of the κ̃ > 0 with finite G > 0 on `branch`.
pub fn modulus_branch(kappa_tilde: &[f64], g: &[f64], branch: ModulusBranch) -> Vec<usize> {
    let ok = |i: usize| kappa_tilde[i] > 0.0 && g[i].is_finite() && g[i] > 0.0;
    let n = kappa_tilde.len().min(g.len());
    let g_max = (0..n).filter(|&i| ok(i)).map(|i| g[i]).fold(0.0, f64::max);
    (0..n)
        .filter(|&i| ok(i))
        .filter(|&i| match branch {
            ModulusBranch::Bend { below } => g[i] <= below * g_max,
            ModulusBranch::Stretch { above } => g[i] >= above * g_max,
        })
        .collect()
}

/// Which side of the crossover κ̃× a selection keeps (docs/claims.md, "Bend / stretch branch").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// κ̃ ≤ κ̃×/10.
    Bend,
    /// κ̃ ≥ 10 κ̃×.
    Stretch,
}

/// The crossover κ̃× = G(κ̃_max)·κ̃_min/G(κ̃_min): where the bend-branch line through the smallest
/// κ̃ > 0 meets the largest-κ̃ modulus (κ̃ > 0 with finite G > 0 only; None with fewer than two).
pub fn crossover_kappa(kappa_tilde: &[f64], g: &[f64]) -> Option<f64> {
    let n = kappa_tilde.len().min(g.len());
    let ok: Vec<usize> = (0..n)
        .filter(|&i| kappa_tilde[i] > 0.0 && g[i].is_finite() && g[i] > 0.0)
        .collect();
    let lo = *ok
        .iter()
        .min_by(|a, b| kappa_tilde[**a].total_cmp(&kappa_tilde[**b]))?;
    let hi = *ok
        .iter()
        .max_by(|a, b| kappa_tilde[**a].total_cmp(&kappa_tilde[**b]))?;
    (lo != hi).then(|| g[hi] * kappa_tilde[lo] / g[lo])
}

/// Indices of the κ̃ > 0 with finite G > 0 on `side` of κ̃× (a factor of 10 from it), with κ̃×.
/// The windows are in κ̃, not in G: a selection by G itself would pick flat points.
pub fn crossover_branch(kappa_tilde: &[f64], g: &[f64], side: Side) -> (Option<f64>, Vec<usize>) {
    let Some(x) = crossover_kappa(kappa_tilde, g) else {
        return (None, Vec::new());
    };
    let n = kappa_tilde.len().min(g.len());
    let idx = (0..n)
        .filter(|&i| kappa_tilde[i] > 0.0 && g[i].is_finite() && g[i] > 0.0)
        .filter(|&i| match side {
            Side::Bend => kappa_tilde[i] <= x / 10.0,
            Side::Stretch => kappa_tilde[i] >= 10.0 * x,
        })
        .collect();
    (Some(x), idx)
}

/// The log–log slope of G over κ̃ on `side` of κ̃× (`crossover_branch`), with at least `need`
/// κ̃ on that side: the one estimator of G ∼ κ̃ / κ̃⁰ (claims and per-family fits).
pub fn branch_slope(
    kappa_tilde: &[f64],
    g: &[f64],
    side: Side,
    need: usize,
) -> Result<LineFit, AnalysisError> {
    let (_, idx) = crossover_branch(kappa_tilde, g, side);
    if idx.len() < need {
        return Err(AnalysisError::TooFew {
            name: "kappa_tilde on the branch",
            have: idx.len(),
            need,
        });
    }
    slope_on("G vs kappa_tilde", kappa_tilde, g, &idx)
}

/// The log–log slope of y over κ̃ on the steps `idx` (at least two distinct κ̃ with y > 0).
pub fn slope_on(
    name: &'static str,
    kappa_tilde: &[f64],
    y: &[f64],
    idx: &[usize],
) -> Result<LineFit, AnalysisError> {
    same_len(name, y.len(), kappa_tilde.len())?;
    let xs: Vec<f64> = idx.iter().map(|&i| kappa_tilde[i]).collect();
    let ys: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
    power_law(name, &xs, &ys)
}

/// The slope of ln G vs ln κ̃ on `branch` (Fig. 1a inset: 1 on the bend branch, 0 on the
/// stretch branch).
pub fn modulus_branch_slope(
    kappa_tilde: &[f64],
    g: &[f64],
    branch: ModulusBranch,
) -> Result<LineFit, AnalysisError> {
    same_len("g", g.len(), kappa_tilde.len())?;
    let idx = modulus_branch(kappa_tilde, g, branch);
    let name = match branch {
        ModulusBranch::Bend { .. } => "G vs kappa_tilde (bend branch)",
        ModulusBranch::Stretch { .. } => "G vs kappa_tilde (stretch branch)",
    };
    slope_on(name, kappa_tilde, g, &idx)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BEND: ModulusBranch = ModulusBranch::Bend { below: 0.05 };
    const STRETCH: ModulusBranch = ModulusBranch::Stretch { above: 0.8 };

    fn scan() -> Vec<f64> {
        (0..7).map(|i| 1e-6 * 10f64.powi(i)).collect()
    }

    #[test]
    fn exact_power_laws_give_their_exponents() {
        let kappa_tilde = scan();
        let g: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| 3.0 * kappa_tilde)
            .collect();
        // G = 3 κ̃ exactly: every step is on the bend branch but the largest.
        let b = modulus_branch_slope(&kappa_tilde, &g, BEND).unwrap();
        assert!((b.slope - 1.0).abs() < 1e-12 && b.n == 5, "{b:?}");
        let flat = vec![0.2; 7];
        let s = modulus_branch_slope(&kappa_tilde, &flat, STRETCH).unwrap();
        assert!(s.slope.abs() < 1e-12 && s.n == 7);
    }

    #[test]
    fn crossover_splits_into_two_branches() {
        let kappa_tilde: Vec<f64> = (0..25).map(|i| 1e-7 * 10f64.powf(i as f64 / 4.0)).collect();
        let g: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| 1.0 / (1.0 + 1e-3 / kappa_tilde))
            .collect();
        let b = modulus_branch_slope(&kappa_tilde, &g, BEND).unwrap();
        let s = modulus_branch_slope(&kappa_tilde, &g, STRETCH).unwrap();
        assert!(
            (b.slope - 1.0).abs() < 0.05 && s.slope.abs() < 0.1,
            "{b:?} {s:?}"
        );
        let (_, p) = crossover_branch(&kappa_tilde, &g, Side::Bend);
        assert!(
            p.len() >= 4 && kappa_tilde[*p.last().unwrap()] < 2e-4,
            "{p:?}"
        );
    }

    #[test]
    fn noisy_bend_branch() {
        let kappa_tilde = scan();
        let g: Vec<f64> = kappa_tilde
            .iter()
            .enumerate()
            .map(|(i, kappa_tilde)| {
                2.0 * kappa_tilde * (1.0 + 0.03 * ((i % 3) as f64 - 1.0)) / (1.0 + kappa_tilde)
            })
            .collect();
        let b = modulus_branch_slope(&kappa_tilde, &g, BEND).unwrap();
        assert!((b.slope - 1.0).abs() < 0.03 && b.slope_se > 0.0, "{b:?}");
    }

    #[test]
    fn degenerate_scans_are_errors_not_panics() {
        let kappa_tilde = scan();
        assert!(
            modulus_branch_slope(&kappa_tilde, &[0.2; 7], BEND).is_err(),
            "flat G has no bend branch"
        );
        assert!(modulus_branch_slope(&[1e-4], &[1e-3], STRETCH).is_err());
        assert!(modulus_branch_slope(&[], &[], BEND).is_err());
        let floppy = vec![0.0; 7];
        assert!(modulus_branch(&kappa_tilde, &floppy, STRETCH).is_empty());
        assert!(
            crossover_branch(&kappa_tilde, &floppy, Side::Bend)
                .1
                .is_empty()
        );
        assert!(modulus_branch_slope(&kappa_tilde, &[1.0; 3], BEND).is_err());
        let zero_kappa_tilde = [0.0, 0.0];
        assert!(slope_on("y", &zero_kappa_tilde, &[1.0, 2.0], &[0, 1]).is_err());
    }

    /// G = G_s κ̃/(κ̃ + κ̃_s): bend branch G ∝ κ̃ below κ̃_s, plateau G_s above.
    fn crossover_scan(kappa_tilde: &[f64], kappa_tilde_s: f64) -> Vec<f64> {
        kappa_tilde
            .iter()
            .map(|kappa_tilde| 0.4 * kappa_tilde / (kappa_tilde + kappa_tilde_s))
            .collect()
    }

    #[test]
    fn the_crossover_branches_are_windows_in_kappa() {
        let kappa_tilde: Vec<f64> = (0..13).map(|i| 1e-6 * 10f64.powf(i as f64 / 2.0)).collect();
        let g = crossover_scan(&kappa_tilde, 2e-3);
        let (x, bend) = crossover_branch(&kappa_tilde, &g, Side::Bend);
        // κ̃× ≈ κ̃_s = 2e-3: bend branch κ̃ ≤ 2e-4 (5 κ̃), stretch branch κ̃ ≥ 2e-2 (4 κ̃).
        assert!((x.unwrap() / 2e-3 - 1.0).abs() < 0.01, "{x:?}");
        assert_eq!(bend.len(), 5);
        let s = slope_on("G", &kappa_tilde, &g, &bend).unwrap();
        assert!((s.slope - 1.0).abs() < 0.05, "{s:?}");
        let (_, stretch) = crossover_branch(&kappa_tilde, &g, Side::Stretch);
        assert_eq!(stretch.len(), 4);
        let s = slope_on("G", &kappa_tilde, &g, &stretch).unwrap();
        assert!(s.slope.abs() < 0.1, "{s:?}");
    }

    #[test]
    fn a_scan_that_never_plateaus_has_no_flat_stretch_branch() {
        // G ∝ κ̃^0.5 everywhere: κ̃× = κ̃_max^0.5 κ̃_min^0.5 … the stretch side slope stays 0.5.
        let kappa_tilde: Vec<f64> = (0..13).map(|i| 1e-6 * 10f64.powf(i as f64 / 2.0)).collect();
        let g: Vec<f64> = kappa_tilde
            .iter()
            .map(|kappa_tilde| kappa_tilde.sqrt())
            .collect();
        let (_, stretch) = crossover_branch(&kappa_tilde, &g, Side::Stretch);
        let s = slope_on("G", &kappa_tilde, &g, &stretch).unwrap();
        assert!(
            (s.slope - 0.5).abs() < 1e-9,
            "the G ∼ κ̃⁰ claim must fail here: {s:?}"
        );
    }
}
