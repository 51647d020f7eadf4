//! The normal modulus of the affine deformation, the first guess of −dτ/dε when the free
//! normal boundaries are solved for τ = 0.

use crate::network::graph::Network;

/// C_yyyy = (1/V) ∂²E/∂ε² of the affine deformation = (μ/V) Σ_j ℓ_j n_y⁴, with n the
/// reference segment direction.
pub fn affine_normal_modulus(net: &Network, mu: f64) -> f64 {
    let sum: f64 = net
        .segments
        .iter()
        .map(|s| {
            let d = net.reference_vector(s);
            d[1].powi(4) / s.rest_length.powi(3)
        })
        .sum();
    mu * sum / net.volume()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::graph::{NodeKind, Segment};

    /// The full triangular lattice with unit bonds in its 2-node orthogonal cell (1 × √3).
    fn triangular_cell() -> Network {
        let h = 3f64.sqrt() / 2.0;
        let seg = |a, b, sx, sy| Segment { fiber: 0, a, b, shift: [sx, sy, 0], rest_length: 1.0 };
        Network {
            dim: 2,
            box_lengths: [1.0, 2.0 * h, 1.0],
            positions: vec![[0.0, 0.0, 0.0], [0.5, h, 0.0]],
            kinds: vec![NodeKind::Crosslink; 2],
            segments: vec![seg(0, 0, 1, 0), seg(1, 1, 1, 0), seg(0, 1, 0, 0), seg(0, 1, -1, 0), seg(1, 0, 1, 1), seg(1, 0, 0, 1)],
            hinges: vec![],
        }
    }

    #[test]
    fn triangular_lattice_has_the_analytic_affine_normal_modulus() {
        let net = triangular_cell();
        for s in &net.segments {
            let d = net.reference_vector(s);
            assert!(((d[0] * d[0] + d[1] * d[1]).sqrt() - 1.0).abs() < 1e-15);
        }
        // C_yyyy = (3√3/4) μ/ℓ₀ for the triangular lattice (four bonds at ±60° per cell).
        let c = affine_normal_modulus(&net, 1.0);
        assert!((c - 3.0 * 3f64.sqrt() / 4.0).abs() < 1e-15, "{c}");
        assert_eq!(affine_normal_modulus(&net, 2.5), 2.5 * c);
        // The same cell gives the analytic G_aff = (√3/4) μ/ℓ₀ in network::stats.
        assert!((crate::network::stats::g_aff(&net) - 3f64.sqrt() / 4.0).abs() < 1e-15);
    }
}
