//! The linear modulus from one linear-response solve at γ = 0.

mod sweep_support;

use fibernet::mechanics::fixtures::triangular;
use fibernet::minimize::Status;
use fibernet::sweep::{linear_modulus, run_sweep};
use sweep_support::{lattice, material, protocol};

#[test]
fn full_triangular_lattice_is_affine() {
    // With midpoints and hinges: the fibers stay straight, G = G_aff = (√3/4) μ/ℓ₀ for any κ.
    let row = linear_modulus(&triangular(4, 4, 1.0, 0), material(1e-3)).unwrap();
    let exact = 3f64.sqrt() / 4.0;
    assert_eq!(row.status, Status::Converged);
    assert!((row.g - exact).abs() <= 1e-12 * exact, "G = {}", row.g);
    assert!((row.g_aff - exact).abs() <= 1e-14);
}

#[test]
fn linear_modulus_is_the_small_strain_limit_of_the_sweep() {
    let net = lattice(8, 3.4, 4);
    let g = linear_modulus(&net, material(1e-3)).unwrap();
    let rows = run_sweep(&net, &protocol(1e-3, 1e-4, 1e-3, 1), &mut |_, _| {}).unwrap();
    assert!(
        g.g > 0.0 && g.g < g.g_aff,
        "sub-isostatic: 0 < G = {} < G_aff = {}",
        g.g,
        g.g_aff
    );
    for r in &rows {
        assert!(
            (r.stiffness - g.g).abs() <= 1e-2 * g.g,
            "K(γ = {}) = {} vs G = {}",
            r.gamma,
            r.stiffness,
            g.g
        );
        assert!((r.sigma - g.g * r.gamma).abs() <= 1e-2 * r.sigma, "σ ≈ Gγ");
    }
}
