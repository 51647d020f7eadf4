//! The two elastic branches of the linear modulus over κ̃ (paper Fig. 1a inset) as selections
//! of one network's κ̃ scan: the bend-dominated branch, where G ∼ κ̃, and the stretch-dominated
//! branch, where G ∼ κ̃⁰; and slopes of a quantity over κ̃ on a selection.

use super::error::{AnalysisError, same_len};
use super::regression::{LineFit, power_law};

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

/// Indices, from the smallest κ̃ > 0 up, of the steps where G/κ̃ stays within `rel_tol` of its
/// value at the smallest κ̃: the κ̃ over which G ∝ κ̃ holds (bend-dominated, floppy in the
/// κ → 0 limit). Fewer than two indices mean no such branch was seen.
pub fn proportional_branch(kappa_tilde: &[f64], g: &[f64], rel_tol: f64) -> Vec<usize> {
    let n = kappa_tilde.len().min(g.len());
    let mut idx: Vec<usize> = (0..n)
        .filter(|&i| kappa_tilde[i] > 0.0 && g[i].is_finite() && g[i] > 0.0)
        .collect();
    idx.sort_by(|a, b| kappa_tilde[*a].total_cmp(&kappa_tilde[*b]));
    let Some(&first) = idx.first() else {
        return idx;
    };
    let reference = g[first] / kappa_tilde[first];
    idx.into_iter()
        .take_while(|&i| (g[i] / kappa_tilde[i] / reference - 1.0).abs() <= rel_tol)
        .collect()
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
        let kt = scan();
        let g: Vec<f64> = kt.iter().map(|k| 3.0 * k).collect();
        // G = 3 κ̃ exactly: every step is on the bend branch but the largest.
        let b = modulus_branch_slope(&kt, &g, BEND).unwrap();
        assert!((b.slope - 1.0).abs() < 1e-12 && b.n == 5, "{b:?}");
        assert_eq!(proportional_branch(&kt, &g, 0.1).len(), 7);
        let flat = vec![0.2; 7];
        let s = modulus_branch_slope(&kt, &flat, STRETCH).unwrap();
        assert!(s.slope.abs() < 1e-12 && s.n == 7);
    }

    #[test]
    fn crossover_splits_into_two_branches() {
        let kt: Vec<f64> = (0..25).map(|i| 1e-7 * 10f64.powf(i as f64 / 4.0)).collect();
        let g: Vec<f64> = kt.iter().map(|k| 1.0 / (1.0 + 1e-3 / k)).collect();
        let b = modulus_branch_slope(&kt, &g, BEND).unwrap();
        let s = modulus_branch_slope(&kt, &g, STRETCH).unwrap();
        assert!(
            (b.slope - 1.0).abs() < 0.05 && s.slope.abs() < 0.1,
            "{b:?} {s:?}"
        );
        let p = proportional_branch(&kt, &g, 0.1);
        assert!(p.len() >= 4 && kt[*p.last().unwrap()] < 2e-4, "{p:?}");
    }

    #[test]
    fn noisy_bend_branch() {
        let kt = scan();
        let g: Vec<f64> = kt
            .iter()
            .enumerate()
            .map(|(i, k)| 2.0 * k * (1.0 + 0.03 * ((i % 3) as f64 - 1.0)) / (1.0 + k))
            .collect();
        let b = modulus_branch_slope(&kt, &g, BEND).unwrap();
        assert!((b.slope - 1.0).abs() < 0.03 && b.slope_se > 0.0, "{b:?}");
    }

    #[test]
    fn degenerate_scans_are_errors_not_panics() {
        let kt = scan();
        assert!(
            modulus_branch_slope(&kt, &[0.2; 7], BEND).is_err(),
            "flat G has no bend branch"
        );
        assert!(modulus_branch_slope(&[1e-4], &[1e-3], STRETCH).is_err());
        assert!(modulus_branch_slope(&[], &[], BEND).is_err());
        let floppy = vec![0.0; 7];
        assert!(modulus_branch(&kt, &floppy, STRETCH).is_empty());
        assert!(proportional_branch(&kt, &floppy, 0.1).is_empty());
        assert!(modulus_branch_slope(&kt, &[1.0; 3], BEND).is_err());
        let zero_k = [0.0, 0.0];
        assert!(slope_on("y", &zero_k, &[1.0, 2.0], &[0, 1]).is_err());
    }
}
