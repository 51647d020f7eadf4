//! The convergence test, shared by every solver.
//!
//! The residual is scale-invariant: the norm of the net force on the nodes divided by the
//! force scale of the state (`Problem::force_scale`, the root-sum-square of the forces the
//! individual segments and hinges carry). Multiplying μ and κ by a common factor leaves it
//! unchanged, and it stays meaningful at κ̃ = 1e-8 where all forces are ~1e-12. Where the
//! force scale itself vanishes (a floppy network relaxing to zero energy) the absolute floor
//! `abs_floor` takes its place, so a solve of an exactly floppy state terminates.

/// When a minimization counts as converged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Criterion {
    /// Converged when `residual ≤ tol`.
    pub tol: f64,
    /// Force scale below which forces count as absolute (units of μ).
    pub abs_floor: f64,
    pub max_iter: usize,
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion {
            tol: 1e-10,
            abs_floor: 1e-14,
            max_iter: 10_000,
        }
    }
}

impl Criterion {
    /// Scale-invariant residual |g|₂ / max(force_scale, abs_floor).
    pub fn residual(&self, grad_norm: f64, force_scale: f64) -> f64 {
        grad_norm / force_scale.max(self.abs_floor)
    }

    pub fn is_met(&self, grad_norm: f64, force_scale: f64) -> bool {
        self.residual(grad_norm, force_scale) <= self.tol
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn residual_is_scale_invariant_above_the_floor() {
        let c = Criterion::default();
        let r1 = c.residual(3e-12, 1e-3);
        let r2 = c.residual(3e-9, 1.0);
        assert!((r1 - r2).abs() <= 1e-15 * r2);
    }

    #[test]
    fn floor_replaces_a_vanishing_scale() {
        let c = Criterion {
            tol: 1e-10,
            abs_floor: 1e-14,
            max_iter: 1,
        };
        assert!(c.is_met(1e-25, 0.0));
        assert!(!c.is_met(1e-20, 0.0));
    }
}
