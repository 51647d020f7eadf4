//! E_min(γ) at κ = 0 as a conic QP, and the stresses of its minimizer.
//!
//! E_min(γ) = min over (u, t) of Σ_c (μ/2ℓ_c) t_c² s.t. |d_c(u, γ)| ≤ ℓ_c + t_c
//! (`program::energy_program`). The energy and tensions are read off the minimizer's cable
//! vectors, T_c = μ max(|d_c| − ℓ_c, 0)/ℓ_c. By the envelope theorem dE_min/dγ = ∂E/∂γ at
//! fixed u, so σ = (1/V) Σ_c T_c t̂_{c,x} D⁰_{c,y} and τ = −(1/V) Σ_c T_c t̂_{c,y} D⁰_{c,y}
//! (docs/model.md, "Stresses and moduli"; V the reference volume, ε = 0), the same virial
//! sums as `mechanics::stress` over the original segments: a taut cable's segments carry
//! its tension along its direction, and their D⁰_y add up to the cable's.

use super::ConicError;
use super::cones::{cable_vectors, norm};
use super::dofs::Dofs;
use super::program::{cable_dofs, energy_program};
use super::reduce::Reduced;
use super::rigidity::{dual_forces, force_residual};
use super::solver::solve_feasible;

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
}

/// A stretched state is resolved when Clarabel's absolute duality gap is at most this fraction
/// of its total energy. Clarabel's relative gap is |p − d| / max(1, min(|p|, |d|)), an absolute
/// gap wherever the optimum (the total energy) is below 1: just above γ_c, where the energy is
/// ~1e-8, its 1e-12 is a 1e-4 relative error and K, which depends on which cables are taut, is
/// then not resolved (measured: tri_z36 W = 32 at 1.0007 γ_c, K 65% off the Newton value;
/// rescaling the objective made the energy worse, not better).
pub const MAX_GAP_TO_ENERGY: f64 = 1e-9;

impl EnergyState {
    /// Whether the energy is resolved: zero (a floppy state: no cable stretched) or known to
    /// `MAX_GAP_TO_ENERGY` of itself.
    pub fn resolved(&self, volume: f64) -> bool {
        let total = self.energy_density * volume;
        total == 0.0 || self.gap_abs <= MAX_GAP_TO_ENERGY * total
    }
}

/// The κ = 0 minimum of `reduced` at applied shear `gamma`, fibers of stretch modulus `mu`.
pub fn min_energy(reduced: &Reduced, gamma: f64, mu: f64) -> Result<EnergyState, ConicError> {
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
    let s = solve_feasible(&energy_program(net, &dofs, gamma, mu))?;
    let d = cable_vectors(net, &dofs, &s.x, gamma);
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
    })
}
