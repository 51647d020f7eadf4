//! Hard cases: κ̃ = 1e-8, γ = 10, κ = 0 exactly (floppy), a strain step across γ_c, segment
//! lengths differing by 10³, and a singular Hessian in the linear-response solve.

use fibernet::linalg::SparseCholesky;
use fibernet::mechanics::fixtures::{mikado_like, triangular};
use fibernet::mechanics::{
    Deformation, FiberProblem, Material, ResponseStatus, affine_modulus, linear_response,
};
use fibernet::minimize::newton::{Newton, NewtonOptions};
use fibernet::minimize::{Criterion, Minimizer, Problem, Report, Status};
use fibernet::network::graph::Network;

fn solve(net: &Network, mat: Material, gamma: f64, x: &mut [f64], c: &Criterion) -> Report {
    let p = FiberProblem::new(net, mat, Deformation { gamma, eps: 0.0 }).unwrap();
    Newton::new().minimize(&p, x, c)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A sub-isostatic diluted triangular lattice (z ≈ 3.6).
fn floppy_lattice() -> Network {
    triangular(8, 8, 0.6, 3)
}

/// The floppy lattice at κ = 0 with a bounded iteration budget.
fn zero_kappa_case() -> (Network, Material, Criterion) {
    let c = Criterion {
        max_iter: 300,
        ..Criterion::default()
    };
    (floppy_lattice(), Material::new(1.0, 0.0).unwrap(), c)
}

#[test]
fn tiny_kappa_converges_and_stiffness_matches_fd() {
    let net = floppy_lattice();
    let mat = Material::new(1.0, 1e-8).unwrap();
    let c = Criterion::default();
    // γ = 1e-3 ≫ the Euler buckling strain ~ κ/(μℓ²) = 1e-8: the relaxed state carries
    // buckled fibers and K, a bending-scale number, need not be positive (a strain-controlled
    // minimum may soften); what must hold is that it is far below affine and exact.
    let gamma = 1e-3;
    let mut u = vec![0.0; 2 * (net.n_nodes() - 1)];
    let r = solve(&net, mat, gamma, &mut u, &c);
    assert_eq!(r.status, Status::Converged, "{r:?}");
    let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: 0.0 }).unwrap();
    let resp = linear_response(&p, &u);
    assert_ne!(resp.status, ResponseStatus::Failed);
    let h = 1e-5;
    let sigma_at = |g: f64| {
        let mut x: Vec<f64> = u
            .iter()
            .zip(&resp.tangent)
            .map(|(a, t)| a + (g - gamma) * t)
            .collect();
        let r = solve(&net, mat, g, &mut x, &c);
        assert_eq!(r.status, Status::Converged, "{r:?}");
        FiberProblem::new(&net, mat, Deformation::shear(g))
            .unwrap()
            .observables(&x)
            .sigma
    };
    let stiffness_fd = (sigma_at(gamma + h) - sigma_at(gamma - h)) / (2.0 * h);
    assert!(
        resp.stiffness.abs() < 1e-3 * affine_modulus(&net, 1.0),
        "bending-dominated K = {}",
        resp.stiffness
    );
    assert!(
        rel(resp.stiffness, stiffness_fd) <= 1e-4,
        "K = {} vs FD {stiffness_fd} (rel {:e})",
        resp.stiffness,
        rel(resp.stiffness, stiffness_fd)
    );
}

#[test]
fn large_strain_gamma_10_is_exact_and_converges() {
    let net = floppy_lattice();
    let mat = Material::new(1.0, 1e-3).unwrap();
    let c = Criterion::default();
    let mut u = vec![0.0; 2 * (net.n_nodes() - 1)];
    let mut prev = 0.0;
    for gamma in [0.3, 1.0, 2.0, 4.0, 7.0, 10.0] {
        let p = FiberProblem::new(&net, mat, Deformation::shear(prev)).unwrap();
        if prev > 0.0 {
            let t = linear_response(&p, &u).tangent;
            u.iter_mut()
                .zip(&t)
                .for_each(|(a, t)| *a += (gamma - prev) * t);
        }
        let r = solve(&net, mat, gamma, &mut u, &c);
        assert_eq!(r.status, Status::Converged, "γ = {gamma}: {r:?}");
        prev = gamma;
    }
    let p = FiberProblem::new(&net, mat, Deformation::shear(10.0)).unwrap();
    let o = p.observables(&u);
    assert!(o.sigma.is_finite() && o.sigma > 0.0 && o.tau < 0.0, "{o:?}");
}

#[test]
fn zero_kappa_floppy_network_relaxes_to_zero_energy_honestly() {
    let (net, mat, c) = zero_kappa_case();
    let gamma = 0.05;
    let mut u = vec![0.0; 2 * (net.n_nodes() - 1)];
    let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: 0.0 }).unwrap();
    let e_affine = p.energy(&u);
    let r = Newton::new().minimize(&p, &mut u, &c);
    assert!(u.iter().all(|x| x.is_finite()) && r.energy.is_finite());
    assert!(
        r.energy <= 1e-12 * e_affine,
        "E = {:e} of affine {e_affine:e}",
        r.energy
    );
    // The force scale vanishes, so the criterion falls back to |g| ≤ tol·abs_floor, which may
    // lie below the rounding floor of |g|: then the honest outcome is Stalled, early.
    match r.status {
        Status::Converged => assert!(r.residual <= c.tol),
        Status::Stalled => assert!(r.iterations < 100, "{r:?}"),
        s => panic!("unexpected status {s:?}: {r:?}"),
    }
}

#[test]
fn strain_steps_across_gamma_c_at_zero_kappa() {
    let (net, mat, c) = zero_kappa_case();
    let mut u = vec![0.0; 2 * (net.n_nodes() - 1)];
    let mut densities = Vec::new();
    for gamma in [0.05, 0.1, 0.2, 0.4, 0.8, 1.6] {
        let r = solve(&net, mat, gamma, &mut u, &c);
        assert!(r.energy.is_finite());
        assert!(
            r.status == Status::Converged || r.status == Status::Stalled,
            "γ = {gamma}: {r:?}"
        );
        if r.status == Status::Stalled {
            // Only the exactly floppy (zero-force-scale) steps may stall at the rounding floor.
            assert!(r.energy < 1e-25, "γ = {gamma}: {r:?}");
        }
        let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: 0.0 }).unwrap();
        densities.push(p.observables(&u).energy_density);
    }
    // Floppy (zero energy) at small strain, stretched (finite energy) past γ_c.
    assert!(densities[0] < 1e-20, "{densities:?}");
    assert!(*densities.last().unwrap() > 1e-4, "{densities:?}");
}

#[test]
fn segment_lengths_differing_by_1e3_relax_and_respond() {
    let net = mikado_like();
    let ls: Vec<f64> = net.segments.iter().map(|s| s.rest_length).collect();
    let ratio =
        ls.iter().cloned().fold(0.0, f64::max) / ls.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(ratio > 500.0);
    let mat = Material::new(1.0, 1e-4).unwrap();
    let mut u = vec![0.0; 2 * (net.n_nodes() - 1)];
    let r = solve(&net, mat, 0.3, &mut u, &Criterion::default());
    assert_eq!(r.status, Status::Converged, "{r:?}");
    let p = FiberProblem::new(&net, mat, Deformation::shear(0.3)).unwrap();
    let resp = linear_response(&p, &u);
    assert_ne!(resp.status, ResponseStatus::Failed);
    assert!(resp.stiffness.is_finite() && resp.stiffness > 0.0);
}

#[test]
fn singular_hessian_in_linear_response_is_regularized_not_garbage() {
    // κ = 0: the transverse motion of every midpoint is a zero mode of H. The full lattice
    // still deforms affinely, so K = G_aff = √3/4 exactly. The W = 24 case is large enough
    // for faer's supernodal factorization, whose singular-pivot detection must also hold.
    for w in [6, 24] {
        let net = triangular(w, w, 1.0, 0);
        let mat = Material::new(1.0, 0.0).unwrap();
        let p = FiberProblem::new(&net, mat, Deformation::default()).unwrap();
        let u = vec![0.0; p.n_dof()];
        let supernodal = SparseCholesky::new(p.hessian(&u).symbolic())
            .unwrap()
            .is_supernodal();
        assert_eq!(supernodal, w == 24, "W={w}: factorization kind");
        let r = linear_response(&p, &u);
        let status = r.status;
        assert!(
            matches!(status, ResponseStatus::Regularized { .. }),
            "W={w}: {status:?}"
        );
        assert!(r.residual <= 1e-8, "W={w}: residual {:e}", r.residual);
        let err = rel(r.stiffness, 3f64.sqrt() / 4.0);
        assert!(err <= 1e-8, "W={w}: K = {} (rel {err:e})", r.stiffness);
        // The tangent is unique only up to zero modes; rounding noise in Ξ (~1e-16) along
        // them is amplified by 1/shift, so only finiteness and the residual are asserted.
        assert!(r.tangent.iter().all(|t| t.is_finite()));
    }
}

#[test]
fn compressed_lattice_is_indefinite_but_its_convex_stand_in_is_not_and_newton_relaxes_it() {
    // Uniform 5% normal compression buckles the fibers of a stiff-bending-poor lattice.
    let net = triangular(8, 8, 0.9, 4);
    let mat = Material::new(1.0, 1e-5).unwrap();
    let d = Deformation {
        gamma: 0.0,
        eps: -0.05,
    };
    let p = FiberProblem::new(&net, mat, d).unwrap();
    let u = vec![0.0; p.n_dof()];
    let exact = p.hessian(&u);
    let convex = p.convex_hessian(&u).unwrap();
    let mut chol = SparseCholesky::new(exact.symbolic()).unwrap();
    assert!(
        chol.factorize(exact.as_ref(), 0.0).is_err(),
        "compression makes H indefinite"
    );
    let scale = fibernet::linalg::mean_abs_diag(convex.as_ref());
    chol.factorize(convex.as_ref(), 1e-12 * scale)
        .expect("the convex stand-in is positive semi-definite");
    // From a slightly perturbed start (the straight state is a saddle), Newton converges.
    let mut x: Vec<f64> = (0..p.n_dof())
        .map(|i| 1e-4 * ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let r = Newton::new().minimize(&p, &mut x, &Criterion::default());
    assert_eq!(r.status, Status::Converged, "{r:?}");
    assert!(p.energy(&x) < p.energy(&u), "buckling lowers the energy");
}

/// Primal and primal–dual (tensions as multipliers) Newton from the unstrained state at
/// shear `gamma`, κ̃ = 1e-6: both reports and the primal–dual state.
fn primal_and_primal_dual(p: &FiberProblem) -> (Report, Report, Vec<f64>) {
    let c = Criterion {
        tol: 1e-10,
        ..Criterion::default()
    };
    let (mut primal, mut pd) = (vec![0.0; p.n_dof()], vec![0.0; p.n_dof()]);
    let r = Newton::new().minimize(p, &mut primal, &c);
    let options = NewtonOptions {
        primal_dual: true,
        ..NewtonOptions::default()
    };
    let rd = Newton::with_options(options).minimize(p, &mut pd, &c);
    assert_eq!(
        (r.status, rd.status),
        (Status::Converged, Status::Converged),
        "{r:?} {rd:?}"
    );
    (r, rd, pd)
}

fn sheared_floppy_lattice(net: &Network, gamma: f64) -> FiberProblem<'_> {
    FiberProblem::new(
        net,
        Material::new(1.0, 1e-6).unwrap(),
        Deformation::shear(gamma),
    )
    .unwrap()
}

/// Below γ_c the relaxed state is unique enough that both iterations reach the same one.
#[test]
fn primal_dual_newton_reaches_the_primal_minimum_below_gamma_c() {
    let net = floppy_lattice();
    let (r, rd, _) = primal_and_primal_dual(&sheared_floppy_lattice(&net, 0.02));
    assert!(
        rel(rd.energy, r.energy) < 1e-10,
        "{} vs {}",
        rd.energy,
        r.energy
    );
}

/// One strain step across γ_c (0 → 0.3): the landscape has many minima and the two
/// iterations may end in different ones, but the primal–dual state must be a minimum of the
/// energy (exact Hessian positive definite), not merely a state where its own matrix
/// factorized. (Which minimum it reaches is not asserted: here it is 4.4e-4 below the
/// primal one.)
#[test]
fn primal_dual_newton_ends_in_a_minimum_across_gamma_c() {
    let net = floppy_lattice();
    let p = sheared_floppy_lattice(&net, 0.3);
    let (_, _, pd) = primal_and_primal_dual(&p);
    let h = p.hessian(&pd);
    let mut chol = SparseCholesky::new(h.symbolic()).unwrap();
    assert!(
        chol.factorize(h.as_ref(), 0.0).is_ok(),
        "H not positive definite at the PD state"
    );
}
