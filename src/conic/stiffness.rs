//! K = dσ/dγ at κ = 0 by linear response on the taut cables of a conic QP minimizer.
//!
//! K = (1/V)[Σ_c v_cᵀH_c v_c − Ξᵀ H⁻¹ Ξ] (docs/model.md, "Stresses and moduli"), v_c = D⁰_{c,y} e_x,
//! Ξ = Σ_c B_cᵀ H_c v_c, over the taut cables with the tension-only Hessian
//! H_c = (μ/ℓ_c) t̂t̂ᵀ + (T_c/|d_c|)(I − t̂t̂ᵀ), positive definite (slack cables contribute 0).
//! One node per connected piece of the taut cables is pinned, so H is positive definite.
//!
//! Taut means stretched, |d_c| > ℓ_c, whatever the tension: a cable's axial stiffness μ/ℓ_c
//! does not scale with its tension (a cutoff at 1e-6 of the largest tension put K 4.6e-7 off
//! Newton's on tri_z38 W = 64 at γ = 0.32; all stretched cables: 3e-9).
//!
//! *Certificate caveat.* Just above γ_c some cables sit at |d_c| ≈ ℓ_c: whether they count as
//! taut changes K. K is computed again without the cables stretched by at most
//! `AMBIGUOUS_STRETCH` ℓ_c; `ambiguous` says the two differ by more than `K_AGREEMENT` relative.

use faer::sparse::{SparseColMat, Triplet};

use super::ConicError;
use super::cones::norm;
use super::dofs::Dofs;
use super::energy::EnergyState;
use super::reduce::Reduced;
use super::tension::cable_hessian;
use crate::linalg::{FactorOptions, Ordering, SparseCholesky};

/// Cables stretched by at most this (relative to ℓ_c) are ambiguous.
pub const AMBIGUOUS_STRETCH: f64 = 1e-9;
/// K of the two taut sets agreeing to this (relative) is unambiguous.
pub const K_AGREEMENT: f64 = 1e-6;

/// K of one state and how far the taut set decides it.
#[derive(Clone, Debug, PartialEq)]
pub struct Stiffness {
    /// K with every stretched cable.
    pub k: f64,
    /// K without the cables stretched by at most `AMBIGUOUS_STRETCH` ℓ_c.
    pub k_without_ambiguous: f64,
    pub n_taut: usize,
    /// Stretched cables within the band.
    pub n_ambiguous: usize,
    pub ambiguous: bool,
}

/// K of the minimizer `state` of `reduced` (0 if no cable is taut), H factorized in `ordering`.
pub fn stiffness(
    reduced: &Reduced,
    state: &EnergyState,
    ordering: Ordering,
) -> Result<Stiffness, ConicError> {
    let net = &reduced.net;
    let stretched = |band: f64| -> Vec<usize> {
        (0..net.segments.len())
            .filter(|&c| {
                let rest = net.segments[c].rest_length;
                norm(&state.cable_vectors[c]) - rest > band * rest
            })
            .collect()
    };
    let (taut, sure) = (stretched(0.0), stretched(AMBIGUOUS_STRETCH));
    let k = modulus(reduced, state, &taut, ordering)?;
    let k_without_ambiguous = modulus(reduced, state, &sure, ordering)?;
    Ok(Stiffness {
        k,
        k_without_ambiguous,
        n_taut: taut.len(),
        n_ambiguous: taut.len() - sure.len(),
        ambiguous: (k - k_without_ambiguous).abs() > K_AGREEMENT * k.abs().max(f64::MIN_POSITIVE),
    })
}

/// K over the cables `taut`: the affine term minus the relaxation Ξᵀ H⁻¹ Ξ.
fn modulus(
    reduced: &Reduced,
    state: &EnergyState,
    taut: &[usize],
    ordering: Ordering,
) -> Result<f64, ConicError> {
    let net = &reduced.net;
    let dim = net.dim;
    let edges = taut.iter().map(|&c| (net.segments[c].a, net.segments[c].b));
    let dofs = Dofs::new(net.n_nodes(), dim, edges);
    let mut triplets = Vec::new();
    let mut xi = vec![0.0; dofs.len];
    let mut affine = 0.0;
    for &c in taut {
        let s = &net.segments[c];
        let h = cable_hessian(
            state.mu,
            s.rest_length,
            &state.cable_vectors[c],
            state.cable_tension[c],
        );
        let d0y = net.reference_vector(s)[1];
        // H_c v_c with v_c = D⁰_y e_x is D⁰_y times H_c's first column.
        affine += d0y * d0y * h[0][0];
        if s.a == s.b {
            continue;
        }
        let ends = [(s.b, 1.0), (s.a, -1.0)];
        for &(n, sign) in &ends {
            let Some(i) = dofs.first[n as usize] else {
                continue;
            };
            (0..dim).for_each(|k| xi[i + k] += sign * d0y * h[k][0]);
            for &(m, sign_m) in &ends {
                let Some(j) = dofs.first[m as usize] else {
                    continue;
                };
                for (k, l) in (0..dim).flat_map(|k| (0..dim).map(move |l| (k, l))) {
                    if i + k <= j + l {
                        triplets.push(Triplet::new(i + k, j + l, sign * sign_m * h[k][l]));
                    }
                }
            }
        }
    }
    let relaxation = relaxation(dofs.len, &triplets, &xi, ordering)?;
    Ok((affine - relaxation) / net.volume())
}

/// Ξᵀ H⁻¹ Ξ for H given by its upper-triangle triplets (duplicates add up).
fn relaxation(
    n: usize,
    triplets: &[Triplet<usize, usize, f64>],
    xi: &[f64],
    ordering: Ordering,
) -> Result<f64, ConicError> {
    if n == 0 {
        return Ok(0.0);
    }
    let h = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, triplets)
        .map_err(|e| ConicError::Response(format!("Hessian assembly: {e:?}")))?;
    let options = FactorOptions::ordered(ordering);
    let mut chol = SparseCholesky::with_options(h.symbolic(), options)
        .map_err(|e| ConicError::Response(e.to_string()))?;
    chol.factorize(h.as_ref(), 0.0)
        .map_err(|e| ConicError::Response(e.to_string()))?;
    let mut z = xi.to_vec();
    chol.solve_in_place(&mut z);
    Ok(xi.iter().zip(&z).map(|(a, b)| a * b).sum())
}
