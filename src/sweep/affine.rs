//! Moduli of the affine deformation of the reference network, from the segment directions.

use crate::network::graph::Network;

/// Affine moduli per unit reference volume with μ = `mu`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AffineModuli {
    /// Shear modulus G_aff = (μ/V) Σ_j ℓ_j n_x² n_y² (docs/model.md).
    pub shear: f64,
    /// Normal modulus C_yyyy = (1/V) ∂²E/∂ε² = (μ/V) Σ_j ℓ_j n_y⁴.
    pub normal: f64,
}

pub fn affine_moduli(net: &Network, mu: f64) -> AffineModuli {
    let (mut shear, mut normal) = (0.0, 0.0);
    for s in &net.segments {
        let d = net.reference_vector(s);
        let len2: f64 = d.iter().map(|v| v * v).sum();
        let (nx2, ny2) = (d[0] * d[0] / len2, d[1] * d[1] / len2);
        shear += s.rest_length * nx2 * ny2;
        normal += s.rest_length * ny2 * ny2;
    }
    let v = net.volume();
    AffineModuli { shear: mu * shear / v, normal: mu * normal / v }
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
    fn triangular_lattice_has_the_analytic_affine_moduli() {
        let net = triangular_cell();
        for s in &net.segments {
            let d = net.reference_vector(s);
            assert!(((d[0] * d[0] + d[1] * d[1]).sqrt() - 1.0).abs() < 1e-15);
        }
        let m = affine_moduli(&net, 1.0);
        // G_aff = (√3/4) μ/ℓ₀ and C_yyyy = (3√3/4) μ/ℓ₀ for the triangular lattice.
        assert!((m.shear - 3f64.sqrt() / 4.0).abs() < 1e-15, "{}", m.shear);
        assert!((m.normal - 3.0 * 3f64.sqrt() / 4.0).abs() < 1e-15, "{}", m.normal);
        assert_eq!(affine_moduli(&net, 2.5).shear, 2.5 * m.shear);
    }
}
