//! E_min(γ) at κ = 0 as a conic QP, and the stresses of its minimizer.
//!
//! E_min(γ) = min over (u, t) of Σ_c (μ/2ℓ_c) t_c² s.t. |d_c(u, γ)| ≤ ℓ_c + t_c
//! (`program::energy_program`). The interior-point minimizer is then polished by Newton on the
//! tension-only energy Σ_c (μ/2ℓ_c) max(|d_c| − ℓ_c, 0)², convex and C¹ in u (`polish`):
//! where the polish reaches force balance, its state replaces the interior-point one
//! (measured on tri_z38 W = 64 at γ = 0.32: K 4.6e-7 off Newton's before, 1e-8 after). Just
//! above γ_c, where barely taut cables make the energy far from its quadratic model, it
//! converges slowly: the sweep path runs it longer and keeps its last state (`SWEEP_POLISH`),
//! the onset search stops it early and keeps only a converged state (`SHORT_POLISH`). The
//! energy and tensions are read off the cable vectors, T_c = μ max(|d_c| − ℓ_c, 0)/ℓ_c. By the envelope theorem dE_min/dγ = ∂E/∂γ at
//! fixed u, so σ = (1/V) Σ_c T_c t̂_{c,x} D⁰_{c,y} and τ = −(1/V) Σ_c T_c t̂_{c,y} D⁰_{c,y}
//! (docs/model.md, "Stresses and moduli"; V the reference volume, ε = 0), the same virial
//! sums as `mechanics::stress` over the original segments: a taut cable's segments carry
//! its tension along its direction, and their D⁰_y add up to the cable's.

use super::ConicError;
use super::cones::{cable_vectors, norm};
use super::dofs::Dofs;
use super::polish::{NewtonLimits, minimize_terms};
use super::program::{cable_dofs, energy_program};
use super::reduce::Reduced;
use super::rigidity::{dual_forces, force_residual};
use super::solver::solve_feasible;
use super::tension::TensionOnly;
use crate::linalg::Ordering;
use crate::network::graph::Network;

/// The relaxed κ = 0 state at one strain.
#[derive(Clone, Debug)]
pub struct EnergyState {
    /// The applied shear (signed).
    pub gamma: f64,
    pub mu: f64,
    /// E/V, σ, τ (docs/model.md).
    pub energy_density: f64,
    pub sigma: f64,
    pub tau: f64,
    pub status: String,
    pub iterations: u32,
    pub solve_time: f64,
    pub gap_abs: f64,
    pub gap_rel: f64,
    /// Per cable of the reduced network: the vector d_c and the tension T_c.
    pub cable_vectors: Vec<[f64; 3]>,
    pub cable_tension: Vec<f64>,
    /// Force balance of the dual tensions (`rigidity::force_residual`; 0 if no cable is taut).
    pub force_residual: f64,
    /// The polish: Newton steps, its residual (max node force / largest tension), and whether
    /// it converged (its state then replaced the interior-point one; also unconverged with
    /// `Polish::keep_partial`).
    pub polish_iterations: u32,
    pub polish_residual: f64,
    pub polished: bool,
}

/// How far the interior-point minimizer is polished: force balance to `limits.tol` of the
/// largest tension within `limits.max_iter` Newton steps; an unconverged polish replaces the
/// interior-point state only if `keep_partial` (each accepted step lowered the energy).
#[derive(Clone, Copy, Debug)]
pub struct Polish {
    pub limits: NewtonLimits,
    pub keep_partial: bool,
}

/// The onset search's polish (`onset`, rigidity stage v5): 8 steps (1–2 where it converges
/// far above γ_c), kept only at force balance. Its K is compared with fractions of G_aff to
/// the search's 1e-3 bracket; the 1e-5 relative K error left near γ_c is far below that.
pub const SHORT_POLISH: Polish = Polish {
    limits: NewtonLimits {
        tol: 1e-12,
        max_iter: 8,
    },
    keep_partial: false,
};

/// The sweep path's polish (`sweep::conic_path` v5): up to 100 steps, the last state kept.
/// Measured on tri_z38 W = 64 at γ = 0.0147 (1.47 γ_c): the interior-point state's K is 1.0e-5
/// off Newton's (tol 1e-10, converged), after 8 steps too, after 30 steps 1.3e-7, after 100
/// 2.4e-10 (200: 2e-11), the residual still 1.1e-6 (it is not monotone; the energy is).
/// docs/speed.md, session 21.
pub const SWEEP_POLISH: Polish = Polish {
    limits: NewtonLimits {
        tol: 1e-12,
        max_iter: 100,
    },
    keep_partial: true,
};

/// A stretched state is resolved when Clarabel's absolute duality gap is at most this fraction
/// of its total energy. Clarabel's relative gap is |p − d| / max(1, min(|p|, |d|)), an absolute
/// gap wherever the optimum (the total energy) is below 1: just above γ_c, where the energy is
/// ~1e-8, its 1e-12 is a 1e-4 relative error and K, which depends on which cables are taut, is
/// then not resolved (measured: tri_z36 W = 32 at 1.0007 γ_c, K 65% off the Newton value;
/// rescaling the objective made the energy worse, not better).
pub const MAX_GAP_TO_ENERGY: f64 = 1e-9;

impl EnergyState {
    /// Whether the energy is resolved: zero (a floppy state: no cable stretched), polished to
    /// force balance, or known to `MAX_GAP_TO_ENERGY` of itself by the duality gap.
    pub fn resolved(&self, volume: f64) -> bool {
        let total = self.energy_density * volume;
        total == 0.0 || self.polished || self.gap_abs <= MAX_GAP_TO_ENERGY * total
    }
}

/// The cable vectors of the interior-point minimizer `x` (indexed by `dofs`) at shear
/// `gamma`, polished as `how` says; its steps, residual and whether it converged.
fn polish(
    net: &Network,
    dofs: &Dofs,
    x: &[f64],
    (gamma, mu): (f64, f64),
    how: Polish,
    ordering: Ordering,
) -> (Vec<[f64; 3]>, u32, f64, bool) {
    let at = |f: &Option<usize>, k: usize| f.filter(|_| k < net.dim).map_or(0.0, |i| x[i + k]);
    let u = dofs
        .first
        .iter()
        .map(|f| std::array::from_fn(|k| at(f, k)))
        .collect();
    // No unknowns: the affine cable vectors F·D⁰.
    let affine = Dofs::new(net.n_nodes(), net.dim, std::iter::empty());
    let base = cable_vectors(net, &affine, &[], gamma);
    let rest: Vec<f64> = net.segments.iter().map(|s| s.rest_length).collect();
    let terms = TensionOnly { mu, rest: &rest };
    let m = minimize_terms(net, &base, &terms, u, how.limits, ordering);
    let y = if m.converged || how.keep_partial && m.iterations > 0 {
        m.y
    } else {
        cable_vectors(net, dofs, x, gamma)
    };
    (y, m.iterations, m.residual, m.converged)
}

/// The κ = 0 minimum of `reduced` at applied shear `gamma`, fibers of stretch modulus `mu`,
/// the interior-point minimizer polished as `how` says, every factorization in `ordering`.
pub fn min_energy(
    reduced: &Reduced,
    gamma: f64,
    mu: f64,
    how: Polish,
    ordering: Ordering,
) -> Result<EnergyState, ConicError> {
    if !gamma.is_finite() {
        return Err(ConicError::Param {
            name: "gamma",
            value: gamma,
            allowed: "finite",
        });
    }
    if !(mu.is_finite() && mu > 0.0) {
        return Err(ConicError::Param {
            name: "mu",
            value: mu,
            allowed: "finite and > 0",
        });
    }
    let net = &reduced.net;
    let dofs: Dofs = cable_dofs(net);
    let s = solve_feasible(&energy_program(net, &dofs, gamma, mu), ordering)?;
    let (d, polish_iterations, polish_residual, polished) =
        polish(net, &dofs, &s.x, (gamma, mu), how, ordering);
    let (mut energy, mut sigma, mut tau) = (0.0, 0.0, 0.0);
    let mut tension = Vec::with_capacity(d.len());
    for (c, dc) in net.segments.iter().zip(&d) {
        let (len, l) = (norm(dc), c.rest_length);
        let stretch = (len - l).max(0.0);
        let t = mu * stretch / l;
        let d0y = net.reference_vector(c)[1];
        energy += 0.5 * mu * stretch * stretch / l;
        if len > 0.0 {
            sigma += t * dc[0] / len * d0y;
            tau -= t * dc[1] / len * d0y;
        }
        tension.push(t);
    }
    let v = net.volume();
    let residual = match tension.iter().any(|&t| t > 0.0) {
        true => force_residual(net, &dual_forces(&s.z, d.len(), net.dim)),
        false => 0.0,
    };
    Ok(EnergyState {
        gamma,
        mu,
        energy_density: energy / v,
        sigma: sigma / v,
        tau: tau / v,
        status: s.status.to_string(),
        iterations: s.iterations,
        solve_time: s.solve_time,
        gap_abs: s.gap_abs,
        gap_rel: s.gap_rel,
        cable_vectors: d,
        cable_tension: tension,
        force_residual: residual,
        polish_iterations,
        polish_residual,
        polished,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::fixtures::strand;
    use crate::conic::reduce::reduce;

    #[test]
    fn the_polished_strand_has_its_analytic_energy_and_force_balance() {
        let (l_x, l_y, contour) = (3.0, 4.0, 5.5);
        let net = strand(6, l_x, l_y, contour, [0, 1]);
        let reduced = reduce(&net).unwrap();
        let gamma = 1.2;
        let e = min_energy(&reduced, gamma, 1.0, SHORT_POLISH, Ordering::Amd).unwrap();
        let d = l_y * (1.0 + gamma * gamma).sqrt();
        let want = 0.5 * (d - contour).powi(2) / contour / (l_x * l_y);
        assert!(
            e.polished && e.polish_residual <= SHORT_POLISH.limits.tol,
            "{e:?}"
        );
        assert!(
            (e.energy_density - want).abs() < 1e-13 * want,
            "{} vs {want}",
            e.energy_density
        );
        assert!(e.resolved(net.volume()));
    }
}
