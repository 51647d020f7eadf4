//! The cone programs of κ = 0 (src/conic/) against the Newton κ = 0 sweep on small generated
//! networks of each architecture: γ_c inside the sweep's floppy/rigid bracket, the conic QP's
//! energy, σ and K at the rigid strains beyond it, and the γ_c certificate.

use fibernet::analysis::curve::rigidity::RIGID_FRACTION;
use fibernet::conic::energy::SWEEP_POLISH;
use fibernet::conic::solver::ordering_for;
use fibernet::conic::{critical_strain, min_energy, reduce};
use fibernet::mechanics::Material;
use fibernet::minimize::Status;
use fibernet::network::generate::generate;
use fibernet::network::graph::Network;
use fibernet::network::spec::{Architecture, NetworkSpec, Target};
use fibernet::network::stats::g_aff;
use fibernet::sweep::{StrainGrid, SweepProtocol, SweepRow, conic_path, run_sweep};

/// Energy density below which a Newton κ = 0 state is floppy: floppy states relax to
/// rounding-level energies (docs/model.md: E ≈ 1e-33), a state above γ_c holds a finite one.
const FLOPPY_ENERGY: f64 = 1e-20;

fn network(arch: Architecture, target: Target) -> Network {
    generate(&NetworkSpec { arch, target }, 1).unwrap().network
}

/// A Newton κ = 0 sweep of the fixed protocol, γ = 0.02 … 2 at 6 per decade, tol 1e-10.
fn newton_sweep(net: &Network) -> Vec<SweepRow> {
    let grid = StrainGrid {
        gamma_min: 0.02,
        gamma_max: 2.0,
        per_decade: 6,
    };
    let mut p = SweepProtocol::new(Material::new(1.0, 0.0).unwrap(), grid.steps());
    p.tol = 1e-10;
    run_sweep(net, &p, &mut |_, _| {}).unwrap()
}

/// The SOCP γ_c lies in the sweep's (last floppy, first rigid) bracket, read off the energy
/// (floppy: E = 0 to rounding) and off K ≥ RIGID_FRACTION · G_aff, which cannot come first.
fn assert_in_bracket(net: &Network, rows: &[SweepRow], gamma_c: f64) {
    let ok: Vec<&SweepRow> = rows
        .iter()
        .filter(|r| r.status == Status::Converged)
        .collect();
    let last_floppy = ok
        .iter()
        .filter(|r| r.energy_density <= FLOPPY_ENERGY)
        .map(|r| r.gamma)
        .fold(0.0, f64::max);
    let first_tense = ok
        .iter()
        .filter(|r| r.energy_density > FLOPPY_ENERGY)
        .map(|r| r.gamma)
        .fold(f64::INFINITY, f64::min);
    let first_rigid = ok
        .iter()
        .filter(|r| r.stiffness >= RIGID_FRACTION * g_aff(net))
        .map(|r| r.gamma)
        .fold(f64::INFINITY, f64::min);
    assert!(
        last_floppy < gamma_c && gamma_c < first_tense && first_tense <= first_rigid,
        "γ_c = {gamma_c} outside ({last_floppy}, {first_tense}] (first K-rigid {first_rigid})"
    );
}

/// `sweep::conic_path` (the pipeline's κ = 0 path) on the Newton sweep's strains, wherever
/// both converge above γ_c: at the first rigid strain, where Newton's state is only as good as
/// its tolerance, energy density ≤ 1e-7 relative and σ ≤ 1e-6; beyond it energy ≤ 1e-9,
/// σ ≤ 1e-7 and K ≤ 1e-5 (issue 29's test), here K ≤ 1e-7 (its benchmark target, which the
/// sweep path's longer polish meets next to γ_c too: `conic::energy::SWEEP_POLISH`).
fn assert_qp_matches_newton(net: &Network, rows: &[SweepRow], gamma_c: f64) {
    let gammas: Vec<f64> = rows.iter().map(|r| r.gamma).collect();
    let ordering = ordering_for(net.dim);
    let conic = conic_path(net, &gammas, (1.0, 1.0), ordering).unwrap();
    let both: Vec<(&SweepRow, &SweepRow)> = rows
        .iter()
        .zip(&conic)
        .filter(|(n, c)| {
            n.status == Status::Converged && c.status == Status::Converged && n.gamma > gamma_c
        })
        .collect();
    assert!(
        both.len() >= 4,
        "only {} rigid strains where both converge",
        both.len()
    );
    for (i, (n, c)) in both.iter().enumerate() {
        let (e_tol, s_tol) = if i == 0 { (1e-7, 1e-6) } else { (1e-9, 1e-7) };
        assert_rel("E", n.gamma, c.energy_density, n.energy_density, e_tol);
        assert_rel("σ", n.gamma, c.sigma, n.sigma, s_tol);
        if i > 0 {
            assert_rel("K", n.gamma, c.stiffness, n.stiffness, 1e-7);
        }
    }
    let reduced = reduce(net).unwrap();
    let e = min_energy(&reduced, both[1].0.gamma, 1.0, SWEEP_POLISH, ordering).unwrap();
    assert!(
        e.force_residual <= 1e-8,
        "force residual {}",
        e.force_residual
    );
    let stretched = both.iter().find(|(n, _)| n.gamma >= 3.0 * gamma_c).unwrap();
    let e = min_energy(&reduced, stretched.0.gamma, 1.0, SWEEP_POLISH, ordering).unwrap();
    assert!(
        e.polished && e.polish_residual <= 1e-12,
        "γ = {}: polish residual {:.1e} after {} steps",
        stretched.0.gamma,
        e.polish_residual,
        e.polish_iterations
    );
}

fn assert_rel(what: &str, gamma: f64, got: f64, want: f64, tol: f64) {
    let rel = (got - want).abs() / want.abs();
    assert!(
        rel <= tol,
        "γ = {gamma}: {what} {got} vs {want}, relative {rel:.1e} > {tol:.0e}"
    );
}

/// The γ_c certificate: primal feasibility, tensions ≥ 0, force balance, shear virial ±1.
fn assert_certificate(net: &Network, direction: f64) -> f64 {
    let r = critical_strain(net, direction).unwrap();
    let max_t = r.cable_tension.iter().cloned().fold(0.0, f64::max);
    assert!(
        r.cable_tension.iter().all(|&t| t >= -1e-9 * max_t),
        "a compressed cable"
    );
    assert!(
        r.force_residual <= 1e-8,
        "force residual {}",
        r.force_residual
    );
    assert!(r.gap_rel <= 1e-10, "gap {}", r.gap_rel);
    assert!(r.n_taut_cables > 0 && r.backbone_fibers > 0);
    r.gamma_c
}

fn check(net: &Network) {
    let gamma_c = assert_certificate(net, 1.0);
    let rows = newton_sweep(net);
    assert_in_bracket(net, &rows, gamma_c);
    assert_qp_matches_newton(net, &rows, gamma_c);
}

#[test]
fn triangular_w16_gamma_c_energy_and_stress_match_newton() {
    check(&network(Architecture::Triangular { w: 16 }, Target::Z(3.4)));
}

#[test]
fn fcc_n3_gamma_c_energy_and_stress_match_newton() {
    check(&network(Architecture::Fcc { n: 3 }, Target::Z(3.2)));
}

#[test]
fn mikado_w4_gamma_c_energy_and_stress_match_newton() {
    check(&network(
        Architecture::Mikado { w: 4.0 },
        Target::LOverLc(8.0),
    ));
}
