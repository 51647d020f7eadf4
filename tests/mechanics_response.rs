//! Physics of relaxed states: the affine modulus of the full triangular lattice, exact K
//! against finite differences of σ, σ and τ against derivatives of the relaxed energy, and
//! scaling of μ and κ.

use fibernet::mechanics::fixtures::{cubic_3d, mikado_like, triangular};
use fibernet::mechanics::{
    Deformation, FiberProblem, Material, ResponseStatus, affine_modulus, linear_response,
};
use fibernet::minimize::newton::Newton;
use fibernet::minimize::{Criterion, Minimizer, Problem, Status};
use fibernet::network::graph::Network;

const TIGHT: Criterion = Criterion {
    tol: 1e-12,
    abs_floor: 1e-14,
    max_iter: 200,
};

/// Relaxes `net` at (γ, ε) from `x0`; returns the relaxed DOFs.
fn relax(net: &Network, mat: Material, gamma: f64, eps: f64, x0: &[f64]) -> Vec<f64> {
    let p = FiberProblem::new(net, mat, Deformation { gamma, eps }).unwrap();
    let mut x = x0.to_vec();
    let r = Newton::new().minimize(&p, &mut x, &TIGHT);
    assert_eq!(r.status, Status::Converged, "γ={gamma} ε={eps}: {r:?}");
    x
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn full_triangular_lattice_is_affine_with_g_sqrt3_over_4() {
    let net = triangular(6, 6, 1.0, 0);
    let mat = Material::new(1.0, 0.01).unwrap();
    let p = FiberProblem::new(&net, mat, Deformation::default()).unwrap();
    let u = vec![0.0; p.n_dof()];
    let r = linear_response(&p, &u);
    assert_eq!(r.status, ResponseStatus::Exact);
    let g_aff = affine_modulus(&net, 1.0);
    assert!(rel(g_aff, 3f64.sqrt() / 4.0) < 1e-14);
    assert!(
        rel(r.stiffness, g_aff) < 1e-10,
        "K = {} vs G_aff = {g_aff}",
        r.stiffness
    );
    // The non-affine tangent vanishes: every node is a centre of inversion symmetry.
    assert!(r.tangent.iter().all(|t| t.abs() < 1e-10));
}

/// A diluted lattice at a smooth, non-affine point.
fn diluted() -> (Network, Material) {
    (
        triangular(6, 6, 0.75, 42),
        Material::new(1.0, 1e-2).unwrap(),
    )
}

#[test]
fn exact_stiffness_matches_finite_difference_of_sigma() {
    for (name, net, mat, gamma) in [
        ("triangular", diluted().0, diluted().1, 0.05),
        (
            "cubic_3d",
            cubic_3d(3, 0.6, 5),
            Material::new(1.0, 1e-2).unwrap(),
            0.05,
        ),
        (
            "mikado_like",
            mikado_like(),
            Material::new(1.0, 1e-3).unwrap(),
            0.02,
        ),
    ] {
        let n = net.dim * (net.n_nodes() - 1);
        let u = relax(&net, mat, gamma, 0.0, &vec![0.0; n]);
        let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: 0.0 }).unwrap();
        let r = linear_response(&p, &u);
        assert!(
            matches!(
                r.status,
                ResponseStatus::Exact | ResponseStatus::Regularized { .. }
            ),
            "{name}: {:?}",
            r.status
        );
        let h = 1e-4;
        let sigma_at = |g: f64| {
            let start: Vec<f64> = u
                .iter()
                .zip(&r.tangent)
                .map(|(a, t)| a + (g - gamma) * t)
                .collect();
            let x = relax(&net, mat, g, 0.0, &start);
            FiberProblem::new(&net, mat, Deformation::shear(g))
                .unwrap()
                .observables(&x)
                .sigma
        };
        let stiffness_fd = (sigma_at(gamma + h) - sigma_at(gamma - h)) / (2.0 * h);
        assert!(
            rel(r.stiffness, stiffness_fd) <= 1e-4,
            "{name}: K = {} vs FD {stiffness_fd} (rel {:e})",
            r.stiffness,
            rel(r.stiffness, stiffness_fd)
        );
        // The point is genuinely non-affine: the relaxed u and the tangent are not zero.
        let tn: f64 = r.tangent.iter().map(|t| t * t).sum::<f64>().sqrt();
        assert!(tn > 1e-3, "{name}: tangent norm {tn:e}");
    }
}

#[test]
fn sigma_and_tau_are_derivatives_of_the_relaxed_energy() {
    let (net, mat) = diluted();
    let (gamma, eps) = (0.1, 0.01);
    let n = 2 * (net.n_nodes() - 1);
    let u = relax(&net, mat, gamma, eps, &vec![0.0; n]);
    let p = FiberProblem::new(&net, mat, Deformation { gamma, eps }).unwrap();
    let obs = p.observables(&u);
    let energy_at = |g: f64, e: f64| {
        let x = relax(&net, mat, g, e, &u);
        FiberProblem::new(&net, mat, Deformation { gamma: g, eps: e })
            .unwrap()
            .energy(&x)
    };
    let h = 1e-5;
    let v = p.volume();
    let sigma_fd = (energy_at(gamma + h, eps) - energy_at(gamma - h, eps)) / (2.0 * h) / v;
    let tau_fd = -(energy_at(gamma, eps + h) - energy_at(gamma, eps - h)) / (2.0 * h) / v;
    assert!(
        rel(obs.sigma, sigma_fd) < 1e-6,
        "σ {} vs {sigma_fd}",
        obs.sigma
    );
    assert!(rel(obs.tau, tau_fd) < 1e-6, "τ {} vs {tau_fd}", obs.tau);
    assert!((obs.u_stretch + obs.u_bend - obs.energy_density).abs() <= 1e-15 * obs.energy_density);
}

#[test]
fn normal_strain_derivatives_match_finite_differences() {
    let (net, mat) = diluted();
    let (gamma, eps) = (0.08, 0.0);
    let n = 2 * (net.n_nodes() - 1);
    let u = relax(&net, mat, gamma, eps, &vec![0.0; n]);
    let p = FiberProblem::new(&net, mat, Deformation { gamma, eps }).unwrap();
    let r = linear_response(&p, &u);
    let h = 1e-4;
    let at = |e: f64| {
        let start: Vec<f64> = u
            .iter()
            .zip(&r.tangent_eps)
            .map(|(a, t)| a + (e - eps) * t)
            .collect();
        let x = relax(&net, mat, gamma, e, &start);
        FiberProblem::new(&net, mat, Deformation { gamma, eps: e })
            .unwrap()
            .observables(&x)
    };
    let (op, om) = (at(eps + h), at(eps - h));
    let dsde = (op.sigma - om.sigma) / (2.0 * h);
    let dtde = (op.tau - om.tau) / (2.0 * h);
    assert!(
        rel(r.dsigma_deps, dsde) < 1e-4,
        "dσ/dε {} vs {dsde}",
        r.dsigma_deps
    );
    assert!(
        rel(r.dtau_deps, dtde) < 1e-4,
        "dτ/dε {} vs {dtde}",
        r.dtau_deps
    );
}

#[test]
fn scaling_mu_and_kappa_scales_stresses_and_moduli() {
    let (net, mat) = diluted();
    let c = 7.3;
    let scaled = Material::new(c * mat.mu, c * mat.kappa).unwrap();
    let n = 2 * (net.n_nodes() - 1);
    let (gamma, eps) = (0.2, -0.005);
    let u1 = relax(&net, mat, gamma, eps, &vec![0.0; n]);
    let u2 = relax(&net, scaled, gamma, eps, &vec![0.0; n]);
    let du: f64 = u1
        .iter()
        .zip(&u2)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let un: f64 = u1.iter().map(|a| a * a).sum::<f64>().sqrt();
    assert!(du <= 1e-9 * un, "relaxed u differs by {:e} rel", du / un);
    let p1 = FiberProblem::new(&net, mat, Deformation { gamma, eps }).unwrap();
    let p2 = FiberProblem::new(&net, scaled, Deformation { gamma, eps }).unwrap();
    let (o1, o2) = (p1.observables(&u1), p2.observables(&u2));
    let (r1, r2) = (linear_response(&p1, &u1), linear_response(&p2, &u2));
    for (what, a, b) in [
        ("σ", o1.sigma, o2.sigma),
        ("τ", o1.tau, o2.tau),
        ("K", r1.stiffness, r2.stiffness),
    ] {
        assert!(
            rel(b, c * a) <= 1e-9,
            "{what}: {b} vs {} (rel {:e})",
            c * a,
            rel(b, c * a)
        );
    }
}
