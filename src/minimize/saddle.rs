//! Saddle escape for Newton: a direction of negative curvature and a descent along it.
//!
//! Projected Newton steps (`Problem::convex_hessian`) drop negative curvature, so they can
//! converge to a saddle: straight compressed fibers are stationary, and a step that ignores
//! their buckling mode never leaves them. Where the last step needed the convex stand-in, a
//! state that meets the tolerance is checked: if H is not positive definite, inverse
//! iteration v ← H_c⁻¹(H − H_c)v finds the most negative generalized eigenvalue θ − 1 of
//! H v = θ H_c v (|θ − 1| > 1 only where vᵀHv < 0, so negative curvature dominates), and an
//! expanding search along ±v (the sign that does not raise E to first order) lowers E. If no
//! step lowers E beyond rounding, the curvature is too weak to matter and the state stands.

use super::Problem;
use crate::linalg::{SparseCholesky, sym_upper_mul_sub};
use faer::sparse::SparseColMatRef;

const ITERATIONS: usize = 30;
/// vᵀHv below −NEGATIVE · mean|diag H| (|v| = 1) counts as negative curvature: far above
/// the rounding of vᵀHv (~1e-14 of it), below the bending scale κ/ℓ³ at κ̃ = 1e-8. (Relative
/// to vᵀH_c v the test would read noise along floppy modes, where both vanish.)
const NEGATIVE: f64 = 1e-10;
/// The search starts where the quadratic model predicts a decrease of START · |E|.
const START: f64 = 1e-12;
const MAX_DOUBLINGS: usize = 80;

/// H v for symmetric H stored as its upper triangle.
fn apply(h: SparseColMatRef<'_, usize, f64>, v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; v.len()];
    sym_upper_mul_sub(h, v, &mut out);
    out.iter_mut().for_each(|o| *o = -*o);
    out
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A unit direction d with dᵀHd < 0 and gᵀd ≤ 0, and its curvature dᵀHd, by inverse
/// iteration with `chol` (a factorization of `hc`, the convex stand-in at the same state);
/// `h_scale` = mean|diag H|.
pub(super) fn negative_curvature(
    h: SparseColMatRef<'_, usize, f64>,
    hc: SparseColMatRef<'_, usize, f64>,
    chol: &SparseCholesky,
    g: &[f64],
    h_scale: f64,
) -> Option<(Vec<f64>, f64)> {
    let n = g.len();
    // A fixed, deterministic start with components on every mode.
    let mut v: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 97) as f64 / 97.0 - 0.5)
        .collect();
    for _ in 0..ITERATIONS {
        let (hv, hcv) = (apply(h, &v), apply(hc, &v));
        let mut y: Vec<f64> = hv.iter().zip(&hcv).map(|(a, b)| a - b).collect();
        chol.solve_in_place(&mut y);
        let norm = dot(&y, &y).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        v = y.iter().map(|x| x / norm).collect();
    }
    let curv = dot(&v, &apply(h, &v));
    if !(curv < -NEGATIVE * h_scale) {
        return None;
    }
    if dot(g, &v) > 0.0 {
        v.iter_mut().for_each(|x| *x = -*x);
    }
    Some((v, curv))
}

/// Moves x along d (curvature `curv` < 0) by an expanding search that keeps doubling the
/// step while E decreases; returns the new energy, or `None` if no step lowered E beyond
/// `rounding` · |E|. `g` is overwritten with the gradient at the new x.
pub(super) fn descend(
    p: &dyn Problem,
    x: &mut [f64],
    g: &mut [f64],
    e: f64,
    (d, curv): (&[f64], f64),
    rounding: f64,
    grad_evals: &mut usize,
) -> Option<f64> {
    let mut alpha = (2.0 * START * e.abs().max(f64::MIN_POSITIVE) / -curv).sqrt();
    let (mut best_alpha, mut best_e) = (0.0, e);
    let mut trial = vec![0.0; x.len()];
    for _ in 0..MAX_DOUBLINGS {
        trial
            .iter_mut()
            .zip(x.iter())
            .zip(d)
            .for_each(|((t, xi), di)| *t = xi + alpha * di);
        let et = p.energy(&trial);
        if !(et < best_e) {
            break;
        }
        (best_alpha, best_e) = (alpha, et);
        alpha *= 2.0;
    }
    if !(e - best_e > rounding * e.abs()) {
        return None;
    }
    x.iter_mut()
        .zip(d)
        .for_each(|(xi, di)| *xi += best_alpha * di);
    *grad_evals += 1;
    Some(p.energy_gradient(x, g))
}
