//! σ and τ of a relaxed state against central differences of the relaxed energy in γ and ε.

mod sweep_support;

use fibernet::mechanics::{Deformation, FiberProblem};
use fibernet::minimize::{Problem, Status};
use fibernet::sweep::relax::{Cost, Relaxer, State};
use sweep_support::{lattice, protocol};

/// Relaxed energy at (γ, ε), warm-started from `u`.
fn relaxed_energy(rx: &mut Relaxer, gamma: f64, eps: f64, u: &[f64]) -> f64 {
    let s = rx
        .relax(gamma, eps, u.to_vec(), &mut Cost::default())
        .unwrap();
    assert_eq!(s.status, Status::Converged);
    rx.problem.energy(&s.u)
}

#[test]
fn stresses_are_derivatives_of_the_relaxed_energy() {
    let net = lattice(8, 3.4, 11);
    let mut p = protocol(1e-2, 0.1, 0.3, 10);
    p.tol = 1e-12;
    let problem = FiberProblem::new(&net, p.material, Deformation::default()).unwrap();
    let mut rx = Relaxer::new(problem, &p);
    let mut u = vec![0.0; rx.problem.n_dof()];
    let mut s: Option<State> = None;
    for g in [0.1, 0.2, 0.3] {
        let next = rx.relax(g, 0.0, u, &mut Cost::default()).unwrap();
        assert_eq!(next.status, Status::Converged);
        u = next.u.clone();
        s = Some(next);
    }
    let s = s.unwrap();
    let v = net.volume();
    let h = 1e-5;
    let sigma_fd = (relaxed_energy(&mut rx, 0.3 + h, 0.0, &u)
        - relaxed_energy(&mut rx, 0.3 - h, 0.0, &u))
        / (2.0 * h * v);
    let tau_fd = -(relaxed_energy(&mut rx, 0.3, h, &u) - relaxed_energy(&mut rx, 0.3, -h, &u))
        / (2.0 * h * v);
    eprintln!(
        "sigma {} fd {sigma_fd}; tau {} fd {tau_fd}",
        s.obs.sigma, s.obs.tau
    );
    assert!(
        s.obs.sigma > 0.0 && s.obs.tau < 0.0,
        "a sheared network pulls the boundaries together"
    );
    assert!((sigma_fd - s.obs.sigma).abs() <= 1e-5 * s.obs.sigma.abs());
    assert!((tau_fd - s.obs.tau).abs() <= 1e-5 * s.obs.tau.abs());
}
