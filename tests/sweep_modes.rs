//! Boundary modes: fixed ε = 0, free normal boundaries (τ = 0 at every step), prestrain.

mod sweep_support;

use fibernet::minimize::Status;
use fibernet::sweep::driver::{TAU_FLOOR, TAU_TOL};
use fibernet::sweep::{Mode, run_sweep};
use sweep_support::{lattice, material, protocol};

#[test]
fn free_normal_boundaries_leave_tau_below_tolerance_at_every_step() {
    let net = lattice(8, 3.4, 3);
    // Up to γ = 0.5: beyond, this floppy sample collapses its box (ε → −0.9 at γ = 1).
    let mut p = protocol(1e-2, 1e-2, 0.5, 3);
    p.mode = Mode::Free;
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    let mut fixed = p.clone();
    fixed.mode = Mode::Fixed;
    let fixed_rows = run_sweep(&net, &fixed, &mut |_, _| {}).unwrap();
    for (r, f) in rows.iter().zip(&fixed_rows) {
        eprintln!(
            "γ {:.3e} ε {:+.3e} σ {:.3e} τ {:+.3e} (fixed: σ {:.3e} τ {:+.3e})",
            r.gamma, r.eps, r.sigma, r.tau, f.sigma, f.tau
        );
        assert_eq!(r.status, Status::Converged);
        assert!(
            r.tau.abs() <= TAU_TOL * r.sigma.abs().max(TAU_FLOOR),
            "γ = {}: τ = {}",
            r.gamma,
            r.tau
        );
    }
    // With the fixed box the same network develops a normal stress of order σ at large strain.
    let last = fixed_rows.last().unwrap();
    assert!(last.tau < 0.0 && last.tau.abs() > 1e3 * TAU_TOL * last.sigma);
    // Released boundaries contract (ε < 0) and soften the shear stress.
    let free_last = rows.last().unwrap();
    assert!(free_last.eps < 0.0 && free_last.sigma < last.sigma);
}

#[test]
fn prestrain_holds_the_compression_and_fixed_holds_zero() {
    let net = lattice(8, 3.4, 3);
    let mut p = protocol(1e-3, 1e-2, 0.1, 2);
    p.mode = Mode::Prestrain;
    p.eps0 = 0.005;
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    for r in &rows {
        assert_eq!(r.eps, -0.005);
        assert_eq!(r.status, Status::Converged);
        assert!(r.sigma.is_finite() && r.tau.is_finite() && r.stiffness.is_finite());
    }
    p.mode = Mode::Fixed;
    assert!(
        run_sweep(&net, &p, &mut |_, _| {})
            .unwrap()
            .iter()
            .all(|r| r.eps == 0.0)
    );
}

#[test]
fn shearing_by_minus_gamma_records_the_signed_strain() {
    let net = lattice(8, 3.4, 5);
    let mut p = protocol(1e-2, 1e-3, 1e-2, 2);
    let plus = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    p.direction = -1.0;
    let minus = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    for (a, b) in plus.iter().zip(&minus) {
        assert_eq!(b.gamma, -a.gamma);
        // In the linear regime σ is odd in γ: σ(−γ) ≈ −σ(γ) to O(γ²), and K is even.
        assert!(
            (a.sigma + b.sigma).abs() <= 0.05 * a.sigma.abs(),
            "{} vs {}",
            a.sigma,
            b.sigma
        );
        assert!((a.stiffness - b.stiffness).abs() <= 0.05 * a.stiffness);
    }
}

#[test]
fn prestrain_relaxes_into_undulations_below_the_straight_compressed_state() {
    use fibernet::mechanics::{Deformation, FiberProblem};
    use fibernet::minimize::Problem;
    use fibernet::sweep::relax::{Cost, Relaxer};
    let net = lattice(8, 3.4, 3);
    let mut p = fibernet::sweep::SweepProtocol::new(material(1e-4), vec![1e-3]);
    p.mode = Mode::Prestrain;
    p.eps0 = 0.005;
    let rows = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
    let problem = FiberProblem::new(&net, p.material, Deformation::default()).unwrap();
    let mut rx = Relaxer::new(problem, &p);
    let n = rx.problem.n_dof();
    let straight = rx
        .measure(
            1e-3,
            -0.005,
            vec![0.0; n],
            Status::Converged,
            0.0,
            &mut Cost::default(),
        )
        .unwrap();
    eprintln!(
        "prestrained U {:.4e} (bend {:.3e}) vs straight {:.4e}",
        rows[0].energy_density, rows[0].u_bend, straight.obs.energy_density
    );
    // Euler buckling: at κ̃ = 1e-4 a 0.5% compression exceeds the threshold ~π²κ̃ of unit segments.
    assert_eq!(rows[0].status, Status::Converged);
    assert!(rows[0].u_bend > 0.0);
    assert!(rows[0].energy_density < 0.5 * straight.obs.energy_density);
}
