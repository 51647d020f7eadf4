//! Hard cases: the floppy κ = 0 network, a strain step across γ_c, and γ = 10.

mod sweep_support;

use fibernet::minimize::Status;
use fibernet::sweep::{SweepProtocol, run_sweep};
use sweep_support::{lattice, material, protocol};

#[test]
fn floppy_network_at_kappa_zero_has_no_energy_and_no_nan() {
    let net = lattice(8, 3.4, 7);
    let mut p = protocol(0.0, 1e-3, 1e-2, 2);
    p.max_iter = 2000;
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    for r in &rows {
        eprintln!(
            "γ {:.1e} U {:.3e} σ {:.3e} K {:.3e} {:?} res {:.1e} it {}",
            r.gamma, r.energy_density, r.sigma, r.stiffness, r.status, r.residual, r.iterations
        );
        assert!(
            r.energy_density.is_finite()
                && r.sigma.is_finite()
                && r.stiffness.is_finite()
                && r.tau.is_finite()
        );
        // Below γ_c a sub-isostatic spring network deforms without stretching anything.
        assert!(r.energy_density <= 1e-12, "U = {}", r.energy_density);
        assert!(
            r.status == Status::Converged || r.residual > p.tol,
            "an unconverged step is never called converged"
        );
    }
}

#[test]
fn a_step_across_gamma_c_of_a_floppy_network_lands_on_the_stiff_branch() {
    let net = lattice(8, 3.4, 7);
    let p = SweepProtocol::new(material(0.0), vec![0.02, 1.0]);
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    for r in &rows {
        eprintln!(
            "γ {:.2} U {:.3e} σ {:.3e} K {:.3e} {:?} it {}",
            r.gamma, r.energy_density, r.sigma, r.stiffness, r.status, r.iterations
        );
        assert_eq!(r.status, Status::Converged);
    }
    assert!(rows[0].energy_density <= 1e-12);
    // Past γ_c the stretching network carries stress and has a stiffness of order μ.
    assert!(
        rows[1].sigma > 1e-3 && rows[1].stiffness > 1e-2,
        "σ = {}, K = {}",
        rows[1].sigma,
        rows[1].stiffness
    );
}

#[test]
fn sweep_reaches_gamma_ten() {
    let net = lattice(8, 3.4, 9);
    let rows = run_sweep(&net, &protocol(1e-2, 1.0, 10.0, 2), &mut |_, _| {}).unwrap();
    let last = rows.last().unwrap();
    assert_eq!(last.gamma, 10.0);
    for r in &rows {
        assert_eq!(r.status, Status::Converged, "γ = {}", r.gamma);
        assert!(r.sigma > 0.0 && r.stiffness > 0.0 && r.stiffness.is_finite());
    }
    // Stress keeps rising with strain on the stretching-dominated branch.
    assert!(rows.windows(2).all(|w| w[1].sigma > w[0].sigma));
}

#[test]
fn mikado_sweep_at_kappa_tilde_1e3_converges_with_finite_stiffness() {
    // Segment lengths here span 1e-5 … 0.4 L: the gradient's rounding floor and the
    // ill-conditioned response solve must both be handled (docs/model.md).
    let net = fibernet::network::generate::generate(
        &fibernet::network::spec::NetworkSpec {
            arch: fibernet::network::spec::Architecture::Mikado { w: 3.0 },
            target: fibernet::network::spec::Target::Z(3.6),
        },
        6000,
    )
    .unwrap()
    .network;
    // κ̃ = κ/(μ l_c²) = 1e-3 with l_c ≈ L/10 at z = 3.6.
    let mut p = protocol(1e-5, 1e-2, 0.3, 2);
    p.tol = 1e-8;
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    for r in &rows {
        assert_eq!(r.status, Status::Converged, "γ {}: {:?}", r.gamma, r.status);
        assert!(
            r.stiffness.is_finite() && r.stiffness > 0.0,
            "γ {}: K {}",
            r.gamma,
            r.stiffness
        );
    }
}
