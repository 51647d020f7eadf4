//! The collapse of the linear modulus (paper Eqs. 5–6, Figs. 3 and 4): with the non-affinity
//! length λ_NA = l_c (l_c/l_b)^ζ (Eq. 5) and l_b = √(κ/μ), the bend-dominated branch obeys
//! G/G_aff ∝ (L/λ_NA)^{2/ζ} (Eq. 6), with L replaced by L − L_r near rigidity percolation.
//! Lengths are in units of l_c: ℓ = L/l_c, and L_r is on the paper's L/l_c axis, so
//! L/λ_NA → (ℓ − L_r)(l_b/l_c)^ζ.
//!
//! For given L_r, ln(G/G_aff) = c + (2/ζ) ln(ℓ − L_r) + 2 ln(l_b/l_c) on the bend branch, so
//! the ζ that minimises the spread about the master line is a least-squares slope; L_r is
//! found by minimising that spread (grid search, then golden section).

use std::collections::BTreeMap;

use crate::analysis::ensemble::bootstrap::{Estimate, bootstrap_many};
use crate::analysis::error::AnalysisError;
use crate::analysis::regression::ols;

/// The bend branch of a network: G/κ within 10% of its value at the smallest κ (docs/model.md).
pub const BEND_BRANCH_TOL: f64 = 0.1;

/// One network at one κ: its realization (the bootstrap unit), ℓ = L/l_c, l_b/l_c and G/G_aff.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollapsePoint {
    pub realization: i64,
    pub l_over_lc: f64,
    pub lb_over_lc: f64,
    pub g_over_gaff: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollapseFit {
    pub zeta: f64,
    /// L_r in units of l_c (0 when not fitted).
    pub l_r: f64,
    /// ln of the prefactor of the master line.
    pub ln_prefactor: f64,
    /// Root-mean-square residual of ln(G/G_aff) about the master line.
    pub spread: f64,
    pub n: usize,
}

/// G/G_aff below which a network counts as floppy: the exact-K solve resolves G to about
/// 1e-15 G_aff, and a network below its rigidity threshold returns ±rounding at every κ̃.
pub const RIGID_FLOOR: f64 = 1e-12;

/// The bend-dominated branch: per network (realization and ℓ), the points whose G/κ (∝
/// (G/G_aff)/(l_b/l_c)²) stays within `rel_tol` of its value at the smallest κ, i.e. G ∝ κ.
/// A network whose smallest-κ point is below [`RIGID_FLOOR`] (floppy), or whose branch has
/// fewer than two points (no G ∝ κ seen), contributes nothing.
pub fn bend_branch(points: &[CollapsePoint], rel_tol: f64) -> Vec<CollapsePoint> {
    let mut nets: BTreeMap<(i64, u64), Vec<CollapsePoint>> = BTreeMap::new();
    for p in points
        .iter()
        .filter(|p| p.lb_over_lc > 0.0 && p.g_over_gaff > 0.0 && p.l_over_lc.is_finite())
    {
        nets.entry((p.realization, p.l_over_lc.to_bits()))
            .or_default()
            .push(*p);
    }
    let mut out = Vec::new();
    for mut net in nets.into_values() {
        net.sort_by(|a, b| a.lb_over_lc.total_cmp(&b.lb_over_lc));
        let per_kappa = |p: &CollapsePoint| p.g_over_gaff / (p.lb_over_lc * p.lb_over_lc);
        if net[0].g_over_gaff < RIGID_FLOOR {
            continue;
        }
        let reference = per_kappa(&net[0]);
        let branch: Vec<_> = net
            .iter()
            .take_while(|p| (per_kappa(p) / reference - 1.0).abs() <= rel_tol)
            .collect();
        if branch.len() >= 2 {
            out.extend(branch);
        }
    }
    out
}

/// ζ (and L_r if `fit_l_r`) of the bend branch `points`. Needs at least three points at two
/// or more distinct ℓ (three for L_r).
pub fn fit_collapse(points: &[CollapsePoint], fit_l_r: bool) -> Result<CollapseFit, AnalysisError> {
    let pts: Vec<&CollapsePoint> = points
        .iter()
        .filter(|p| p.l_over_lc > 0.0 && p.lb_over_lc > 0.0 && p.g_over_gaff > 0.0)
        .collect();
    let mut distinct: Vec<f64> = pts.iter().map(|p| p.l_over_lc).collect();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let need = if fit_l_r { 3 } else { 2 };
    if distinct.len() < need || pts.len() < 3 {
        return Err(AnalysisError::TooFew {
            name: "distinct L/l_c on the bend branch",
            have: distinct.len(),
            need,
        });
    }
    let profile = |l_r: f64| -> Option<CollapseFit> {
        let x: Vec<f64> = pts.iter().map(|p| (p.l_over_lc - l_r).ln()).collect();
        let y: Vec<f64> = pts
            .iter()
            .map(|p| p.g_over_gaff.ln() - 2.0 * p.lb_over_lc.ln())
            .collect();
        let f = ols("collapse", &x, &y).ok()?;
        let rss: f64 = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (b - f.intercept - f.slope * a).powi(2))
            .sum();
        (f.slope > 0.0).then(|| CollapseFit {
            zeta: 2.0 / f.slope,
            l_r,
            ln_prefactor: f.intercept,
            spread: (rss / x.len() as f64).sqrt(),
            n: x.len(),
        })
    };
    let spread = |l_r: f64| profile(l_r).map_or(f64::INFINITY, |f| f.spread);
    let fit = if fit_l_r {
        let hi = distinct[0] * (1.0 - 1e-6);
        let steps = 100;
        let grid: Vec<f64> = (0..=steps).map(|i| hi * i as f64 / steps as f64).collect();
        let best = (0..grid.len())
            .min_by(|a, b| spread(grid[*a]).total_cmp(&spread(grid[*b])))
            .expect("grid is not empty");
        let (mut a, mut b) = (grid[best.saturating_sub(1)], grid[(best + 1).min(steps)]);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let (c, d) = (b - phi * (b - a), a + phi * (b - a));
            if spread(c) <= spread(d) { b = d } else { a = c }
        }
        profile(0.5 * (a + b))
    } else {
        profile(0.0)
    };
    fit.ok_or(AnalysisError::Degenerate {
        name: "collapse",
        why: "G/G_aff does not grow with L/l_c on the bend branch",
    })
}

/// ζ and L_r with bootstrap errors over realizations (the unit of resampling).
pub fn bootstrap_collapse(
    points: &[CollapsePoint],
    fit_l_r: bool,
    resamples: usize,
    seed: u64,
) -> Result<(Estimate, Estimate), AnalysisError> {
    let mut groups: BTreeMap<i64, Vec<CollapsePoint>> = BTreeMap::new();
    for p in points {
        groups.entry(p.realization).or_default().push(*p);
    }
    let groups: Vec<Vec<CollapsePoint>> = groups.into_values().collect();
    let fit_on = |idx: &[usize]| -> Option<CollapseFit> {
        let pts: Vec<CollapsePoint> = idx
            .iter()
            .flat_map(|&i| groups[i].iter().copied())
            .collect();
        fit_collapse(&pts, fit_l_r).ok()
    };
    fit_collapse(points, fit_l_r)?;
    let mut e = bootstrap_many(groups.len(), resamples, seed, 2, |idx| {
        fit_on(idx).map(|f| vec![f.zeta, f.l_r])
    })?;
    let l_r = e.pop().expect("two statistics");
    Ok((e.pop().expect("two statistics"), l_r))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// G/G_aff = 0.3 (L/λ_NA)^{2/ζ} with L → L − L_r, on a bend branch, with a small
    /// deterministic multiplicative noise.
    fn synthetic(zeta: f64, l_r: f64, noise: f64) -> Vec<CollapsePoint> {
        let mut out = Vec::new();
        for (r, l) in [3.2, 4.0, 6.0, 9.0, 15.0].iter().enumerate() {
            for j in 0..6 {
                let lb = 10f64.powf(-3.5 + 0.25 * j as f64);
                let x = (l - l_r) * lb.powf(zeta);
                let wiggle = 1.0 + noise * (((r * 7 + j * 3) % 5) as f64 - 2.0) / 2.0;
                out.push(CollapsePoint {
                    realization: r as i64,
                    l_over_lc: *l,
                    lb_over_lc: lb,
                    g_over_gaff: 0.3 * x.powf(2.0 / zeta) * wiggle,
                });
            }
        }
        out
    }

    #[test]
    fn floppy_networks_are_left_out_of_the_branch() {
        let mut pts = synthetic(1.0, 0.0, 0.0);
        let n = bend_branch(&pts, 0.1).len();
        pts.extend([1e-6, 1e-5, 1e-4].map(|lb| CollapsePoint {
            realization: 99,
            l_over_lc: 1.7,
            lb_over_lc: lb,
            g_over_gaff: 3e-15,
        }));
        assert_eq!(bend_branch(&pts, 0.1).len(), n);
    }

    #[test]
    fn recovers_zeta_and_l_r() {
        let f = fit_collapse(&synthetic(1.0, 2.94, 0.0), true).unwrap();
        assert!(
            (f.zeta - 1.0).abs() < 1e-6 && (f.l_r - 2.94).abs() < 1e-4,
            "{f:?}"
        );
        assert!(f.spread < 1e-6);
        let m = fit_collapse(&synthetic(0.4, 0.0, 0.0), false).unwrap();
        assert!((m.zeta - 0.4).abs() < 1e-9);
    }

    #[test]
    fn noisy_collapse_and_without_the_correction() {
        let noisy = fit_collapse(&synthetic(1.0, 2.94, 0.05), true).unwrap();
        assert!(
            (noisy.zeta - 1.0).abs() < 0.15 && (noisy.l_r - 2.94).abs() < 0.3,
            "{noisy:?}"
        );
        let plain = fit_collapse(&synthetic(1.0, 2.94, 0.0), false).unwrap();
        assert!(
            plain.zeta < 0.8 && plain.spread > 0.1,
            "ignoring L_r steepens the L dependence, so ζ comes out small: {plain:?}"
        );
    }

    #[test]
    fn bend_branch_drops_the_stretch_plateau() {
        let mut pts = synthetic(1.0, 0.0, 0.0);
        let n = pts.len();
        pts.push(CollapsePoint {
            realization: 0,
            l_over_lc: 3.2,
            lb_over_lc: 0.5,
            g_over_gaff: 0.2,
        });
        assert_eq!(bend_branch(&pts, 0.3).len(), n);
    }

    #[test]
    fn degenerate_collapses_are_errors() {
        let one_l: Vec<CollapsePoint> = synthetic(1.0, 0.0, 0.0)
            .into_iter()
            .filter(|p| p.l_over_lc == 6.0)
            .collect();
        assert!(fit_collapse(&one_l, false).is_err());
        let flat: Vec<CollapsePoint> = synthetic(1.0, 0.0, 0.0)
            .into_iter()
            .map(|p| CollapsePoint {
                g_over_gaff: 1e-3,
                ..p
            })
            .collect();
        assert!(fit_collapse(&flat, false).is_err());
    }

    #[test]
    fn bootstrap_over_realizations_is_deterministic() {
        let pts: Vec<CollapsePoint> = (0..4)
            .flat_map(|r| {
                synthetic(1.0, 2.94, 0.05)
                    .into_iter()
                    .map(move |p| CollapsePoint {
                        realization: r * 10 + p.realization,
                        ..p
                    })
            })
            .collect();
        let (z1, l1) = bootstrap_collapse(&pts, true, 30, 11).unwrap();
        let (z2, _) = bootstrap_collapse(&pts, true, 30, 11).unwrap();
        assert_eq!(z1, z2);
        assert!(
            z1.stderr > 0.0 && z1.stderr < 0.2 && (l1.value - 2.94).abs() < 0.3,
            "{z1:?} {l1:?}"
        );
    }
}
