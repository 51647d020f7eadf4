//! The mechanics on networks from the generator (all three architectures): gradient against
//! finite differences at γ = 0.3, zero energy undeformed, relaxation by Newton, and exact K
//! against finite differences of σ.

use fibernet::mechanics::{Deformation, FiberProblem, Material, ResponseStatus, linear_response};
use fibernet::minimize::newton::Newton;
use fibernet::minimize::{Criterion, Minimizer, Problem, Status};
use fibernet::network::generate::generate;
use fibernet::network::graph::Network;
use fibernet::network::spec::{Architecture, NetworkSpec, Target};

fn networks() -> Vec<(&'static str, Network)> {
    let g = |arch, target, seed| {
        generate(&NetworkSpec { arch, target }, seed)
            .unwrap()
            .network
    };
    vec![
        (
            "triangular",
            g(Architecture::Triangular { w: 16 }, Target::P(0.8), 1),
        ),
        ("fcc", g(Architecture::Fcc { n: 2 }, Target::P(0.95), 2)),
        (
            "mikado",
            g(Architecture::Mikado { w: 3.0 }, Target::Density(12.0), 3),
        ),
    ]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn gradient_and_reference_state_on_generated_networks() {
    for (name, net) in networks() {
        let mat = Material::new(1.0, 1e-2).unwrap();
        let p0 = FiberProblem::new(&net, mat, Deformation::default()).unwrap();
        let zero = vec![0.0; p0.n_dof()];
        let mut g = vec![0.0; p0.n_dof()];
        let e0 = p0.energy_gradient(&zero, &mut g);
        // Compared with the affine state at γ = 1e-3. Generated Mikado cross-links are rounded
        // intersection points, so hinges carry reference angles up to ~1e-12 rad; with 5e-4
        // segments that leaves |g| ≈ 4e-8 at κ = 1e-2 (measured, seed 3), 1e-5 of the forces
        // at γ = 1e-3. The lattices are exact to ~1e-16.
        let pa = FiberProblem::new(&net, mat, Deformation::shear(1e-3)).unwrap();
        let (ea, fa) = (pa.energy(&zero), pa.force_scale(&zero));
        assert!(
            e0 <= 1e-16 * ea,
            "{name}: undeformed E = {e0:e} vs affine {ea:e}"
        );
        assert!(
            norm(&g) <= 1e-4 * fa,
            "{name}: undeformed |g| = {:e} vs force scale {fa:e}",
            norm(&g)
        );
        let p = FiberProblem::new(&net, mat, Deformation::shear(0.3)).unwrap();
        let x: Vec<f64> = (0..p.n_dof())
            .map(|i| 0.01 * ((i * 7919 % 101) as f64 / 101.0 - 0.5))
            .collect();
        p.energy_gradient(&x, &mut g);
        // Five-point stencil: Mikado segments down to ~4e-4 make the O(h²) error of central
        // differences visible at h = 1e-6.
        let h = 1e-6;
        let mut xp = x.clone();
        let mut err = 0.0;
        for i in 0..x.len() {
            let mut at = |s: f64| {
                xp[i] = x[i] + s * h;
                let e = p.energy(&xp);
                xp[i] = x[i];
                e
            };
            let fd = (8.0 * (at(1.0) - at(-1.0)) - (at(2.0) - at(-2.0))) / (12.0 * h);
            err += (fd - g[i]).powi(2);
        }
        let rel = err.sqrt() / norm(&g);
        assert!(rel <= 1e-6, "{name}: gradient rel error {rel:e}");
    }
}

#[test]
fn exact_stiffness_matches_fd_on_generated_networks() {
    let c = Criterion::default();
    for (name, net) in networks() {
        let mat = Material::new(1.0, 1e-2).unwrap();
        let gamma = 0.05;
        let relax = |g: f64, x: &mut Vec<f64>| {
            let p = FiberProblem::new(&net, mat, Deformation::shear(g)).unwrap();
            let r = Newton::new().minimize(&p, x, &c);
            assert_eq!(r.status, Status::Converged, "{name} γ={g}: {r:?}");
            p.observables(x).sigma
        };
        let mut u = vec![0.0; net.dim * (net.n_nodes() - 1)];
        relax(gamma, &mut u);
        let p = FiberProblem::new(&net, mat, Deformation { gamma, eps: 0.0 }).unwrap();
        let r = linear_response(&p, &u);
        assert_ne!(r.status, ResponseStatus::Failed, "{name}");
        let h = 1e-4;
        let sig = |s: f64| {
            let mut x: Vec<f64> = u
                .iter()
                .zip(&r.tangent)
                .map(|(a, t)| a + s * h * t)
                .collect();
            relax(gamma + s * h, &mut x)
        };
        let stiffness_fd = (sig(1.0) - sig(-1.0)) / (2.0 * h);
        let rel = (r.stiffness - stiffness_fd).abs() / stiffness_fd.abs();
        assert!(
            rel <= 1e-4,
            "{name}: K = {} vs FD {stiffness_fd} (rel {rel:e})",
            r.stiffness
        );
    }
}
