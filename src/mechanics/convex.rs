//! A positive semi-definite stand-in for each term's Hessian, for projected Newton steps.
//!
//! Compressed segments and bent hinges make the exact Hessian indefinite, and a Newton step
//! on an indefinite matrix is not a descent direction. Term by term, the convex curvature keeps
//! what is positive: a segment's geometric stiffness k(δ/|d|)(I − t̂t̂ᵀ) only under tension
//! (δ > 0); a hinge's Gauss–Newton curvature k JᵀJ of its residual r = t̂₂ − t̂₁,
//! J = ∂r/∂(d₁, d₂) = (−P₁/|d₁|, P₂/|d₂|) with P = I − t̂t̂ᵀ. The hinge's off-diagonal block is
//! exact; its diagonal blocks differ from the exact ones by terms of order |r|. Both are exact
//! on a straight fiber under tension, and every block is PSD, so their sum is.

use super::energy::{Block, Stretch, tangent_block};

/// The curvature a Hessian is assembled from: exact, the PSD stand-in of this file, or exact
/// with each segment's geometric stiffness taken at a given tension (one per segment) instead
/// of its own k·δ (the primal–dual Newton matrix, `tension.rs`), or its convex stand-in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Curvature<'a> {
    Exact,
    Convex,
    AtTensions(&'a [f64]),
    /// The convex stand-in with the segments' geometric stiffness at max(y, 0).
    ConvexAtTensions(&'a [f64]),
}

/// Segment block of the convex curvature: the exact block with δ/|d| floored at 0.
#[inline(always)]
pub fn stretch_hessian_convex<const D: usize>(s: &Stretch<D>, k: f64) -> Block<D> {
    tangent_block(&s.t, k, (s.delta * s.inv_r).max(0.0))
}

/// Hinge blocks (H₁₁, H₁₂, H₂₂) of k JᵀJ for tangents t1, t2 of inverse lengths q1, q2.
#[inline(always)]
pub fn bend_hessian_convex<const D: usize>(
    t1: &[f64; D],
    q1: f64,
    t2: &[f64; D],
    q2: f64,
    k: f64,
) -> [Block<D>; 3] {
    let c: f64 = (0..D).map(|i| t1[i] * t2[i]).sum();
    let mut h = [[[0.0; D]; D]; 3];
    for i in 0..D {
        for j in 0..D {
            let id = (i == j) as u8 as f64;
            h[0][i][j] = k * q1 * q1 * (id - t1[i] * t1[j]);
            h[1][i][j] = -k * q1 * q2 * (id - t1[i] * t1[j] - t2[i] * t2[j] + c * t1[i] * t2[j]);
            h[2][i][j] = k * q2 * q2 * (id - t2[i] * t2[j]);
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::energy::{bend_hessian, dot, stretch, stretch_hessian};
    use nalgebra::{DMatrix, SymmetricEigen};

    fn unit(d: &[f64; 3]) -> ([f64; 3], f64) {
        let r = dot(d, d).sqrt();
        ([d[0] / r, d[1] / r, d[2] / r], 1.0 / r)
    }

    /// The 6×6 bond-space matrix of hinge blocks.
    fn hinge_matrix(h: &[Block<3>; 3]) -> DMatrix<f64> {
        DMatrix::from_fn(6, 6, |a, b| match (a / 3, b / 3) {
            (0, 0) => h[0][a][b],
            (0, 1) => h[1][a][b - 3],
            (1, 0) => h[1][b][a - 3],
            _ => h[2][a - 3][b - 3],
        })
    }

    fn min_eigenvalue(m: DMatrix<f64>) -> f64 {
        SymmetricEigen::new(m).eigenvalues.min()
    }

    #[test]
    fn stretch_block_is_exact_under_tension_and_psd_under_compression() {
        let d0 = [0.6, 0.8, 0.0];
        let stretched = stretch(&d0, &[0.06, 0.08, 0.0], 1.0, 1.0, 2.0);
        assert_eq!(
            stretch_hessian_convex(&stretched, 2.0),
            stretch_hessian(&stretched, 2.0)
        );
        let compressed = stretch(&d0, &[-0.06, -0.08, 0.01], 1.0, 1.0, 2.0);
        let exact = DMatrix::from_fn(3, 3, |i, j| stretch_hessian(&compressed, 2.0)[i][j]);
        let convex = DMatrix::from_fn(3, 3, |i, j| stretch_hessian_convex(&compressed, 2.0)[i][j]);
        assert!(min_eigenvalue(exact) < -1e-3);
        assert!(min_eigenvalue(convex) >= -1e-15);
    }

    #[test]
    fn bend_blocks_are_psd_and_exact_where_they_should_be() {
        let (t1, q1) = unit(&[0.9, 0.2, -0.1]);
        let (t2, q2) = unit(&[0.4, 0.7, 0.3]);
        let gn = bend_hessian_convex(&t1, q1, &t2, q2, 0.37);
        let exact = bend_hessian(&t1, q1, &t2, q2, 0.37);
        assert!(min_eigenvalue(hinge_matrix(&exact)) < -1e-3);
        assert!(min_eigenvalue(hinge_matrix(&gn)) >= -1e-14);
        assert_eq!(gn[1], exact[1]);
        // A straight hinge: Gauss–Newton is the exact Hessian.
        let (t, q) = unit(&[0.3, -0.4, 1.2]);
        let (gs, es) = (
            hinge_matrix(&bend_hessian_convex(&t, q, &t, 0.5 * q, 0.37)),
            hinge_matrix(&bend_hessian(&t, q, &t, 0.5 * q, 0.37)),
        );
        assert!((gs - es).amax() < 1e-15);
    }
}
