//! Exact non-affine linear response at a relaxed state (docs/model.md, "Stresses and moduli").
//!
//! K = dσ/dγ = (1/V)[∂²E/∂γ² − Ξᵀ H⁺ Ξ], Ξ = ∂²E/∂u∂γ = Bᵀ H_bond v_γ, ∂²E/∂γ² = v_γ·H_bond v_γ,
//! with v_γ = ∂d/∂γ = D⁰_y e_x per segment (d is linear in γ, so there is no first-order
//! term). The same machinery gives the ε derivatives. The tangent du/dγ = −H⁺Ξ is what the
//! sweep adds to warm-start the next strain step.
//!
//! Zero modes. Node 0 is pinned, so translations are gone; floppy modes (dangling parts,
//! κ = 0) leave H singular. When the Cholesky of H fails, H + sI is factorized with
//! s = 10⁻¹² · mean|diag H|, raised ×100 up to 10⁻⁴ · mean|diag H| until it succeeds, and the
//! solve is refined by iterations z ← z + (H + sI)⁻¹(Ξ − H z), which converge to the
//! pseudo-inverse solution on the range of H. Ξ lies in that range whenever the bond
//! Hessian is positive semi-definite, so this is H⁺Ξ, not a guess. The status says which
//! path was taken, and the relative residual |Hz − Ξ|/|Ξ| is returned; if it stays above
//! 1e-8 (Ξ couples to a zero or negative mode: not a stable minimum) the status is `Failed`
//! and K is NaN. One exception: an unshifted (positive definite) solve whose relative
//! residual is above 1e-8 only because H is very ill-conditioned (Mikado: segments of
//! length 1e-5 L give hinge stiffnesses ‖H‖_F ~ 1e11) is accepted when it is backward stable,
//! |Hz − Ξ| ≤ 1e-12 (‖H‖_F |z| + |Ξ|), and its relaxation is physical,
//! 0 ≤ ΞᵀH⁻¹Ξ ≤ ∂²E/∂γ² (likewise for ε); a rounding-level pivot that blows z up fails
//! the second test.

use faer::sparse::SparseColMatRef;

use super::deformation::Strain;
use super::problem::FiberProblem;
use crate::linalg::{
    FactorOptions, Ordering, SparseCholesky, mean_abs_diag, sym_upper_frobenius, sym_upper_mul_sub,
};
use crate::minimize::Problem;

/// How the linear-response solve went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ResponseStatus {
    /// H was positive definite.
    Exact,
    /// H was singular or nearly so; solved with the documented shift and refinement.
    Regularized { shift: f64 },
    /// No reliable solve (indefinite H, or Ξ not in the range of H). Moduli are NaN.
    Failed,
}

impl ResponseStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            ResponseStatus::Exact => "exact",
            ResponseStatus::Regularized { .. } => "regularized",
            ResponseStatus::Failed => "failed",
        }
    }
}

/// Linear response at a relaxed state.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// K = dσ/dγ.
    pub stiffness: f64,
    /// dσ/dε.
    pub dsigma_deps: f64,
    /// dτ/dγ.
    pub dtau_dgamma: f64,
    /// dτ/dε.
    pub dtau_deps: f64,
    /// du/dγ = −H⁺Ξ_γ (length n_dof).
    pub tangent: Vec<f64>,
    /// du/dε = −H⁺Ξ_ε.
    pub tangent_eps: Vec<f64>,
    pub status: ResponseStatus,
    /// Largest relative residual |H z − Ξ|/|Ξ| of the two solves.
    pub residual: f64,
}

/// Reusable linear-response solver: keeps the symbolic Cholesky of the network's pattern.
pub struct ResponseSolver {
    chol: SparseCholesky,
}

const REFINE_STEPS: usize = 4;
const RESIDUAL_OK: f64 = 1e-8;
/// Accepted normwise backward error of an unshifted solve (module doc).
const BACKWARD_OK: f64 = 1e-12;

impl ResponseSolver {
    pub fn new(p: &FiberProblem) -> Self {
        Self::with_ordering(p, Ordering::default())
    }

    /// A response solver whose factorization uses the fill-reducing `ordering`.
    pub fn with_ordering(p: &FiberProblem, ordering: Ordering) -> Self {
        let options = FactorOptions::ordered(ordering);
        let chol = SparseCholesky::with_options(p.pattern.symbolic.as_ref(), options)
            .expect("the Hessian pattern is square");
        ResponseSolver { chol }
    }

    /// Linear response of `p` at DOFs `u` (meant to be a relaxed state).
    pub fn solve(&mut self, p: &FiberProblem, u: &[f64]) -> Response {
        let h = p.hessian(u);
        let (vg, ve) = (
            p.strain_direction(Strain::Gamma),
            p.strain_direction(Strain::Eps),
        );
        let (yg, ye) = (p.bond_hessian_apply(u, &vg), p.bond_hessian_apply(u, &ve));
        let n = p.n_dof();
        let (mut xg, mut xe) = (vec![0.0; n], vec![0.0; n]);
        p.scatter(&yg, &mut xg);
        p.scatter(&ye, &mut xe);
        let (egg, ege, eee) = (dot(&vg, &yg), dot(&vg, &ye), dot(&ve, &ye));
        let status = self.factorize(h.as_ref());
        let (zg, rg) = self.refined_solve(h.as_ref(), &xg, norm(&yg), status);
        let (ze, re) = self.refined_solve(h.as_ref(), &xe, norm(&ye), status);
        let residual = rg.max(re);
        let accurate = residual <= RESIDUAL_OK
            || (status == ResponseStatus::Exact
                && backward_error(h.as_ref(), &zg, &xg) <= BACKWARD_OK
                && backward_error(h.as_ref(), &ze, &xe) <= BACKWARD_OK
                && within_affine(dot(&xg, &zg), egg)
                && within_affine(dot(&xe, &ze), eee));
        let status = if status == ResponseStatus::Failed || !accurate {
            ResponseStatus::Failed
        } else {
            status
        };
        let obs = p.observables(u);
        let (v, eps) = (p.volume(), p.deformation().eps);
        let mge = ege - dot(&xg, &ze);
        let nan_if_failed = |x: f64| {
            if status == ResponseStatus::Failed {
                f64::NAN
            } else {
                x
            }
        };
        Response {
            stiffness: nan_if_failed((egg - dot(&xg, &zg)) / v),
            dsigma_deps: nan_if_failed(-obs.sigma / (1.0 + eps) + mge / v),
            dtau_dgamma: nan_if_failed(-mge / v),
            dtau_deps: nan_if_failed(-obs.tau / (1.0 + eps) - (eee - dot(&xe, &ze)) / v),
            tangent: zg.iter().map(|z| -z).collect(),
            tangent_eps: ze.iter().map(|z| -z).collect(),
            status,
            residual,
        }
    }

    fn factorize(&mut self, h: SparseColMatRef<'_, usize, f64>) -> ResponseStatus {
        if self.chol.factorize(h, 0.0).is_ok() {
            return ResponseStatus::Exact;
        }
        let mean_diag = mean_abs_diag(h).max(f64::MIN_POSITIVE);
        let mut shift = 1e-12 * mean_diag;
        while shift <= 1e-4 * mean_diag {
            if self.chol.factorize(h, shift).is_ok() {
                return ResponseStatus::Regularized { shift };
            }
            shift *= 100.0;
        }
        ResponseStatus::Failed
    }

    /// z ≈ H⁺ b by the (shifted) factorization plus iterative refinement; returns z and
    /// |H z − b| / max(|b|, 1e-5 |y|), where y is the bond-space vector b was summed from
    /// (b = Bᵀy): in an affine state b = 0 up to the rounding of that sum (~1e-16 |y|), whose
    /// zero-mode part no z can cancel; the floor keeps that rounding from reading as failure.
    fn refined_solve(
        &self,
        h: SparseColMatRef<'_, usize, f64>,
        b: &[f64],
        y_norm: f64,
        status: ResponseStatus,
    ) -> (Vec<f64>, f64) {
        let bn = norm(b).max(1e-5 * y_norm);
        if status == ResponseStatus::Failed {
            return (vec![f64::NAN; b.len()], f64::NAN);
        }
        if bn == 0.0 {
            return (vec![0.0; b.len()], 0.0);
        }
        let mut z = b.to_vec();
        self.chol.solve_in_place(&mut z);
        let mut r = residual(h, &z, b);
        for _ in 0..REFINE_STEPS {
            if norm(&r) <= 1e-14 * bn {
                break;
            }
            self.chol.solve_in_place(&mut r);
            for (zi, ri) in z.iter_mut().zip(&r) {
                *zi += ri;
            }
            r = residual(h, &z, b);
        }
        let rel = norm(&r) / bn;
        (z, rel)
    }
}

/// Linear response at `u` with a one-off solver.
pub fn linear_response(p: &FiberProblem, u: &[f64]) -> Response {
    ResponseSolver::new(p).solve(p, u)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Normwise backward error |b − Hz| / (‖H‖_F |z| + |b|) of a solve.
fn backward_error(h: SparseColMatRef<'_, usize, f64>, z: &[f64], b: &[f64]) -> f64 {
    let r = norm(&residual(h, z, b));
    r / (sym_upper_frobenius(h) * norm(z) + norm(b)).max(f64::MIN_POSITIVE)
}

/// 0 ≤ ΞᵀH⁻¹Ξ ≤ ∂²E/∂γ²: at a stable state the non-affine relaxation lowers the modulus
/// without making it negative (the Hessian of E in (u, γ) is positive semi-definite).
fn within_affine(relaxation: f64, affine: f64) -> bool {
    relaxation >= 0.0 && relaxation <= affine * (1.0 + 1e-6)
}

/// b − H z for H stored as its upper triangle.
fn residual(h: SparseColMatRef<'_, usize, f64>, z: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = b.to_vec();
    sym_upper_mul_sub(h, z, &mut r);
    r
}
