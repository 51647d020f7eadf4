//! Observables of a (relaxed) state: energy density and its split, the virial stresses σ and
//! τ, and the mean excess length of the strands between adjacent cross-links (paper Eq. 14).
//!
//! σ = (1/V) ∂E/∂γ and τ = −(1/V) ∂E/∂ε at fixed u, evaluated in virial form
//! Σ_j (∂E/∂d_j)·(∂d_j/∂strain) (docs/model.md). At a relaxed state (∂E/∂u = 0) these are the
//! total strain derivatives of the relaxed energy.

use super::deformation::Strain;
use super::energy::dot;
use super::problem::FiberProblem;
use crate::network::graph::{Network, NodeKind};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observables {
    /// U = E/V.
    pub energy_density: f64,
    /// Stretching part of U.
    pub u_stretch: f64,
    /// Bending part of U.
    pub u_bend: f64,
    /// Shear stress σ = (1/V) ∂E/∂γ.
    pub sigma: f64,
    /// Normal stress τ = −(1/V) ∂E/∂ε (negative when the network pulls the boundaries in).
    pub tau: f64,
    /// Mean over cross-link-to-cross-link strands of max(0, contour − end-to-end) (Eq. 14);
    /// NaN when the network has no such strand.
    pub excess_length: f64,
}

impl FiberProblem<'_> {
    /// All observables at DOFs `u`.
    pub fn observables(&self, u: &[f64]) -> Observables {
        let mut bond = vec![0.0; self.d0.len()];
        let s = self.sums_with_bond_forces(u, &mut bond);
        let v = self.volume();
        let de = |st: Strain| dot_slices(&bond, &self.strain_direction(st));
        Observables {
            energy_density: (s.e_stretch + s.e_bend) / v,
            u_stretch: s.e_stretch / v,
            u_bend: s.e_bend / v,
            sigma: de(Strain::Gamma) / v,
            tau: -de(Strain::Eps) / v,
            excess_length: self.excess_length(u),
        }
    }

    /// Current segment vectors d_j = F·D⁰ + u_b − u_a, stride dim.
    pub fn segment_vectors(&self, u: &[f64]) -> Vec<f64> {
        let mut d = self.gather(u);
        for ((x, e), d0) in d.iter_mut().zip(&self.e_aff).zip(&self.d0) {
            *x += e + d0;
        }
        d
    }

    /// Mean excess length (Eq. 14) of the strands of `strands(net)` at DOFs `u`.
    pub fn excess_length(&self, u: &[f64]) -> f64 {
        let dim = self.dim;
        let d = self.segment_vectors(u);
        let strands = strands(self.net);
        let total: f64 = strands
            .iter()
            .map(|st| {
                let mut end = [0.0; 3];
                let mut contour = 0.0;
                for &j in st {
                    contour += self.rest[j as usize];
                    for k in 0..dim {
                        end[k] += d[j as usize * dim + k];
                    }
                }
                (contour - dot(&end, &end).sqrt()).max(0.0)
            })
            .sum();
        total / strands.len() as f64
    }
}

fn dot_slices(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The strands: maximal runs of consecutive segments of one fiber (joined by hinges) that
/// start and end at cross-link nodes and pass through none. Strands ending at a free fiber
/// end are not strands between adjacent cross-links and are left out.
pub fn strands(net: &Network) -> Vec<Vec<u32>> {
    let mut next = vec![u32::MAX; net.segments.len()];
    for h in &net.hinges {
        next[h.seg_in as usize] = h.seg_out;
    }
    let is_xl = |n: u32| net.kinds[n as usize] == NodeKind::Crosslink;
    let mut out = Vec::new();
    for (j, s) in net.segments.iter().enumerate() {
        if !is_xl(s.a) {
            continue;
        }
        let mut strand = vec![j as u32];
        let mut cur = j;
        loop {
            let end = net.segments[cur].b;
            if is_xl(end) {
                out.push(strand);
                break;
            }
            // A closed fiber without cross-links would loop forever; the length bound stops it.
            match next[cur] {
                u32::MAX => break,
                _ if strand.len() > net.segments.len() => break,
                n => {
                    strand.push(n);
                    cur = n as usize;
                }
            }
        }
    }
    out
}

/// Affine shear modulus G_aff = (μ/V) Σ_j ℓ_j n_x² n_y² (n̂ the reference segment direction).
pub fn affine_modulus(net: &Network, mu: f64) -> f64 {
    let s: f64 = net
        .segments
        .iter()
        .map(|seg| {
            let d = net.reference_vector(seg);
            let l2 = dot(&d, &d);
            seg.rest_length * d[0] * d[0] * d[1] * d[1] / (l2 * l2)
        })
        .sum();
    mu * s / net.volume()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::fixtures::triangular;
    use crate::mechanics::{Deformation, Material};

    #[test]
    fn full_triangular_lattice_affine_modulus_is_sqrt3_over_4() {
        let net = triangular(6, 4, 1.0, 0);
        assert!((affine_modulus(&net, 1.0) - 3f64.sqrt() / 4.0).abs() < 1e-14);
    }

    #[test]
    fn strands_of_the_lattice_are_its_bonds_and_have_no_excess_undeformed() {
        let net = triangular(4, 4, 1.0, 0);
        let st = strands(&net);
        assert_eq!(st.len(), 48);
        assert!(st.iter().all(|s| s.len() == 2));
        let p = FiberProblem::new(
            &net,
            Material::new(1.0, 0.1).unwrap(),
            Deformation::default(),
        )
        .unwrap();
        // Zero up to the rounding of the midpoint positions.
        assert!(p.excess_length(&vec![0.0; 2 * (net.n_nodes() - 1)]) < 1e-15);
    }

    #[test]
    fn compressed_strand_has_excess_length() {
        // Uniform compression ε < 0 of the lattice: vertical-ish bonds shorten by ~|ε| n_y² ℓ.
        let net = triangular(4, 4, 1.0, 0);
        let eps = -1e-3;
        let p = FiberProblem::new(
            &net,
            Material::new(1.0, 0.1).unwrap(),
            Deformation { gamma: 0.0, eps },
        )
        .unwrap();
        let x = vec![0.0; 2 * (net.n_nodes() - 1)];
        // Two of three bond directions have n_y² = 3/4 and shorten by 1 − |(½, (√3/2)(1+ε))|.
        let shortened = 1.0 - (0.25 + 0.75 * (1.0 + eps) * (1.0 + eps)).sqrt();
        let expect = 2.0 / 3.0 * shortened;
        assert!(
            (p.excess_length(&x) - expect).abs() < 1e-15,
            "{} vs {expect}",
            p.excess_length(&x)
        );
    }
}
