//! Segment tensions y_j = k_j δ_j (k_j = μ/ℓ_j, δ_j = |d_j| − ℓ_j) as unknowns of their own:
//! the multipliers of the primal–dual Newton iteration (`minimize::newton`, option
//! `primal_dual`). Stretching is a stiff penalty on the segment lengths, and a primal Newton
//! step along a soft (bending) valley changes |d_j| at second order; the tension recomputed
//! from the new state then carries that error into the next Hessian's geometric stiffness
//! y_j/|d_j| (I − t̂t̂ᵀ). The primal–dual iteration instead updates y_j to the tension the
//! linearized length predicts, k_j(δ_j + t̂_j·(B p)_j), so the next matrix sees the tension of
//! the model the step came from. The right-hand side stays the true gradient.

use super::energy::{dot, stretch};
use super::problem::FiberProblem;

impl FiberProblem<'_> {
    /// k_j δ_j(x) per segment.
    pub fn tensions(&self, x: &[f64]) -> Vec<f64> {
        self.linearized_by_dim(x, None)
    }

    /// k_j (δ_j(x) + t̂_j(x)·(B dx)_j) per segment: the tensions the linearized segment lengths
    /// predict after the step dx.
    pub fn linearized_tensions(&self, x: &[f64], dx: &[f64]) -> Vec<f64> {
        self.linearized_by_dim(x, Some(dx))
    }

    fn linearized_by_dim(&self, x: &[f64], dx: Option<&[f64]>) -> Vec<f64> {
        match self.dim {
            2 => self.linearized::<2>(x, dx),
            _ => self.linearized::<3>(x, dx),
        }
    }

    /// k_j (δ_j + t̂_j·(B dx)_j), or k_j δ_j without a step.
    fn linearized<const D: usize>(&self, x: &[f64], dx: Option<&[f64]>) -> Vec<f64> {
        self.check_len(x);
        let bdx = dx.map(|dx| self.gather(dx));
        (0..self.seg_nodes.len())
            .map(|j| {
                let d0: [f64; D] = self.d0[j * D..j * D + D].try_into().unwrap();
                let e = self.increment::<D>(x, j);
                let k = self.k_stretch[j];
                let st = stretch::<D>(&d0, &e, self.l0[j], self.rest[j], k);
                let along = bdx.as_ref().map_or(0.0, |b| {
                    let w: [f64; D] = b[j * D..j * D + D].try_into().unwrap();
                    dot(&st.t, &w)
                });
                k * (st.delta + along)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::convex::Curvature;
    use crate::mechanics::fixtures::triangular;
    use crate::mechanics::{Deformation, Material};
    use crate::minimize::Problem;

    /// A small lattice at γ = 0.05 and an arbitrary state x of it, handed to `check`.
    fn at_a_stressed_state(check: impl FnOnce(&FiberProblem, &[f64])) {
        let net = triangular(4, 4, 1.0, 3);
        let x: Vec<f64> = (0..2 * (net.n_nodes() - 1))
            .map(|i| 0.01 * ((i * 7 % 11) as f64 - 5.0))
            .collect();
        let def = Deformation::shear(0.05);
        let p = FiberProblem::new(&net, Material::new(1.0, 1e-3).unwrap(), def).unwrap();
        check(&p, &x);
    }

    #[test]
    fn tensions_at_their_own_state_give_the_exact_hessian() {
        at_a_stressed_state(|p, x| {
            let y = p.tensions(x);
            assert!(
                y.iter().any(|t| t.abs() > 1e-4),
                "the state must be stressed"
            );
            let exact = p.hessian_values(x, Curvature::Exact);
            let at = p.hessian_values(x, Curvature::AtTensions(&y));
            let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in exact.iter().zip(&at) {
                assert!((a - b).abs() <= 1e-14 * scale, "{a} vs {b}");
            }
            // Other tensions change the matrix.
            let doubled: Vec<f64> = y.iter().map(|t| 2.0 * t).collect();
            let other = p.hessian_values(x, Curvature::AtTensions(&doubled));
            assert!(
                exact
                    .iter()
                    .zip(&other)
                    .any(|(a, b)| (a - b).abs() > 1e-6 * scale)
            );
        });
    }

    #[test]
    fn linearized_tensions_are_first_order_in_the_step() {
        at_a_stressed_state(|p, x| {
            let dir: Vec<f64> = (0..p.n_dof())
                .map(|i| ((i * 5 % 13) as f64 - 6.0) * 1e-2)
                .collect();
            // |y(x + h·dir) − ŷ(x, h·dir)| is O(h²): halving h quarters it.
            let err = |h: f64| {
                let dx: Vec<f64> = dir.iter().map(|d| h * d).collect();
                let xh: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + b).collect();
                let (exact, lin) = (p.tensions(&xh), p.linearized_tensions(x, &dx));
                exact
                    .iter()
                    .zip(&lin)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            };
            let (e1, e2) = (err(1e-2), err(5e-3));
            assert!(e1 > 0.0 && (e1 / e2 - 4.0).abs() < 0.2, "{e1} {e2}");
        });
    }
}
