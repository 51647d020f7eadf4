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
    use crate::mechanics::fixtures::triangular;

    #[test]
    fn triangular_lattice_has_the_analytic_affine_normal_modulus() {
        let net = triangular(4, 4, 1.0, 0);
        // C_yyyy = (3√3/4) μ/ℓ₀ for the full triangular lattice (per vertex: two bonds at ±60°,
        // n_y⁴ = 9/16, in an area √3/2).
        let c = affine_normal_modulus(&net, 1.0);
        assert!((c - 3.0 * 3f64.sqrt() / 4.0).abs() < 1e-14, "{c}");
        assert_eq!(affine_normal_modulus(&net, 2.5), 2.5 * c);
    }
}
