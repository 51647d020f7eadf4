//! Cross-check against LAMMPS (Debian's `lammps`, binary `lmp`): a small 2D lattice and a
//! small FCC network are exported with `fibernet export --format lammps`, relaxed by LAMMPS's
//! conjugate gradients over the same strain path as the fibernet sweep, and compared.
//!
//! - At every step, fibernet's energy of the LAMMPS state (read back from its dump) equals
//!   LAMMPS's energy to 1e-10 and the rounding of LAMMPS's K(1 + cos θ): the export reproduces
//!   the energy function itself.
//! - On the linear part of the curve (K within 1% of G) energy density, σ and τ agree within
//!   1e-6 relative.
//! - Above it, where the two minimizers may settle in different local minima, every step whose
//!   values differ by more must be a minimum on both sides: fibernet's Hessian at either state
//!   has no eigenvalue below −1e-10 mean|diag H| (the threshold of Newton's saddle test,
//!   `minimize/saddle.rs`), and the LAMMPS state is relaxed by fibernet's criterion too.
//!
//! Skipped, saying so, where `lmp` is not on PATH. Prints the wall times of both from this run.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use fibernet::export::lammps_script::{StepLine, parse_steps};
use fibernet::linalg::{SparseCholesky, mean_abs_diag};
use fibernet::mechanics::{Deformation, FiberProblem, Material};
use fibernet::minimize::{Problem, Status};
use fibernet::network::graph::Network;
use fibernet::network::io::write_network;
use fibernet::network::{Architecture, NetworkSpec, Target, generate};
use fibernet::sweep::{StrainGrid, SweepProtocol, run_sweep_to_state};

const KAPPA_TILDE: f64 = 1e-2;
/// Relative agreement required on the linear part.
const AGREE: f64 = 1e-6;
/// Steps whose K is within this fraction of G (K at the smallest strain) are the linear part.
const LINEAR: f64 = 0.01;
/// Negative curvature beyond this · mean|diag H| is a saddle (as `minimize/saddle.rs`).
const NEGATIVE: f64 = 1e-10;

fn lmp_available() -> bool {
    Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success())
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// fibernet's sweep: Newton at tol 1e-10 without refinement (the pipeline's setting), so both
/// codes walk exactly the same strain path.
fn protocol(gammas: Vec<f64>) -> SweepProtocol {
    SweepProtocol {
        refine: false,
        ..SweepProtocol::new(Material::new(1.0, KAPPA_TILDE).unwrap(), gammas)
    }
}

/// Non-affine displacements u (node 0 pinned) of the state in LAMMPS dump `path`:
/// unwrapped position x + i_x a + i_y b + i_z c minus F·X.
fn dump_to_u(net: &Network, path: &Path, gamma: f64) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let xy: f64 = lines[5].split_whitespace().nth(2).unwrap().parse().unwrap();
    let l = net.box_lengths;
    assert!(
        rel(xy, gamma * l[1]) < 1e-12,
        "dump tilt {xy} at γ = {gamma}"
    );
    let atoms = lines
        .iter()
        .position(|l| l.starts_with("ITEM: ATOMS"))
        .unwrap()
        + 1;
    let dim = net.dim;
    let mut full = vec![[0.0; 3]; net.n_nodes()];
    for line in &lines[atoms..] {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let (id, r, img) = (v[0] as usize - 1, &v[1..4], &v[4..7]);
        let x0 = net.positions[id];
        let unwrapped = [
            r[0] + img[0] * l[0] + img[1] * xy,
            r[1] + img[1] * l[1],
            r[2] + img[2] * l[2],
        ];
        let affine = [x0[0] + gamma * x0[1], x0[1], x0[2]];
        for k in 0..dim {
            full[id][k] = unwrapped[k] - affine[k];
        }
    }
    let u0 = full[0];
    full[1..]
        .iter()
        .flat_map(|u| (0..dim).map(move |k| u[k] - u0[k]))
        .collect()
}

/// No eigenvalue of fibernet's Hessian at `u` below −NEGATIVE · mean|diag H|: H + sI
/// factorizes with s = NEGATIVE · mean|diag H|.
fn is_minimum(p: &FiberProblem, u: &[f64]) -> bool {
    let h = p.hessian(u);
    let s = NEGATIVE * mean_abs_diag(h.as_ref());
    let mut chol = SparseCholesky::new(h.symbolic()).unwrap();
    chol.factorize(h.as_ref(), s).is_ok()
}

fn at(net: &Network, gamma: f64) -> FiberProblem<'_> {
    FiberProblem::new(
        net,
        Material::new(1.0, KAPPA_TILDE).unwrap(),
        Deformation::shear(gamma),
    )
    .unwrap()
}

/// Runs LAMMPS on the export of `net` and returns its step lines and wall time.
fn run_lammps(net_dir: &Path, out: &Path, gammas: &[f64]) -> (Vec<StepLine>, f64) {
    let list: Vec<String> = gammas.iter().map(|g| format!("{g:?}")).collect();
    let export = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args(["export", "--format", "lammps"])
        .arg(net_dir)
        .arg("--out")
        .arg(out)
        .args(["--kappa-tilde", &format!("{KAPPA_TILDE:?}"), "--dump"])
        .arg(format!("--gamma={}", list.join(",")))
        .output()
        .unwrap();
    assert!(
        export.status.success(),
        "{}",
        String::from_utf8_lossy(&export.stderr)
    );
    let clock = Instant::now();
    let run = Command::new("lmp")
        .args(["-in", "in.fibernet", "-nocite", "-log", "log.lammps"])
        .current_dir(out)
        .output()
        .unwrap();
    let wall = clock.elapsed().as_secs_f64();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "lmp failed:\n{stdout}");
    (parse_steps(&stdout), wall)
}

fn crosscheck(name: &str, arch: Architecture, seed: u64) {
    if !lmp_available() {
        eprintln!(
            "skipping the LAMMPS cross-check ({name}): `lmp` not found on PATH \
             (Debian: apt-get install lammps; `make deps` does it)"
        );
        return;
    }
    let spec = NetworkSpec {
        arch,
        target: Target::Z(3.2),
    };
    let g = generate(&spec, seed).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let net_dir = dir.path().join("net");
    let extra = [("fibernet.arch".to_string(), spec.arch.name().to_string())];
    write_network(&net_dir, &g, &extra).unwrap();
    let net = &g.network;
    let gammas = StrainGrid {
        gamma_min: 1e-4,
        gamma_max: 1.0,
        per_decade: 4,
    }
    .steps();

    let clock = Instant::now();
    let (rows, last) = run_sweep_to_state(net, &protocol(gammas.clone()), &mut |_, _| {}).unwrap();
    let t_fibernet = clock.elapsed().as_secs_f64();
    let (steps, t_lammps) = run_lammps(&net_dir, &dir.path().join("lammps"), &gammas);
    assert_eq!(steps.len(), gammas.len() + 1, "one line per step and γ = 0");
    let newton: usize = rows.iter().map(|r| r.iterations).sum();
    let cg = steps.last().unwrap().step;
    println!(
        "{name}: {} nodes; fibernet {t_fibernet:.3} s ({newton} Newton iterations), LAMMPS \
         {t_lammps:.3} s ({cg} CG iterations): LAMMPS/fibernet = {:.2}",
        net.n_nodes(),
        t_lammps / t_fibernet
    );

    // LAMMPS evaluates each angle as K(1 + cos θ), which near θ = π keeps only the absolute
    // rounding ε_mach K of cos θ; fibernet's |t̂₂ − t̂₁|² keeps its digits.
    let angle_rounding = f64::EPSILON * KAPPA_TILDE / net.volume()
        * net
            .hinges
            .iter()
            .map(|h| {
                2.0 / (net.segments[h.seg_in as usize].rest_length
                    + net.segments[h.seg_out as usize].rest_length)
            })
            .sum::<f64>();
    let g0 = rows[0].stiffness;
    let (mut linear, mut differ) = (0, 0);
    for (i, (row, lmp)) in rows.iter().zip(&steps[1..]).enumerate() {
        assert_eq!(row.status, Status::Converged, "fibernet step {i}");
        let gamma = gammas[i];
        let p = at(net, gamma);
        let u_lmp = dump_to_u(
            net,
            &dir.path().join(format!("lammps/state_{}.dump", i + 1)),
            gamma,
        );
        let obs = p.observables(&u_lmp);
        let diff = (obs.energy_density - lmp.energy_density).abs();
        assert!(
            diff <= 1e-10 * obs.energy_density + angle_rounding,
            "{name} γ = {gamma}: fibernet's energy of the LAMMPS state {} vs LAMMPS {}",
            obs.energy_density,
            lmp.energy_density
        );
        let errs = [
            rel(row.energy_density, lmp.energy_density),
            rel(row.sigma, lmp.sigma),
            rel(row.tau, lmp.tau),
        ];
        let worst = errs.iter().cloned().fold(0.0, f64::max);
        println!(
            "{name} γ = {gamma:.4}: U {:.6e} vs {:.6e}, σ {:.6e} vs {:.6e}, τ {:.6e} vs {:.6e} (max rel {worst:.1e})",
            row.energy_density, lmp.energy_density, row.sigma, lmp.sigma, row.tau, lmp.tau
        );
        if rel(row.stiffness, g0) <= LINEAR {
            linear += 1;
            assert!(
                worst <= AGREE,
                "{name} γ = {gamma}: linear part differs by {worst:e}"
            );
            continue;
        }
        // Above the linear part every LAMMPS state must be a relaxed minimum by fibernet's own
        // measures; where the two differ, fibernet's state at that step must be one too.
        let mut grad = vec![0.0; u_lmp.len()];
        p.energy_gradient(&u_lmp, &mut grad);
        let residual = grad.iter().map(|x| x * x).sum::<f64>().sqrt() / p.force_scale(&u_lmp);
        assert!(
            residual < 1e-6,
            "{name} γ = {gamma}: LAMMPS state residual {residual:e}"
        );
        assert!(
            is_minimum(&p, &u_lmp),
            "{name} γ = {gamma}: LAMMPS state is a saddle"
        );
        if worst > AGREE {
            differ += 1;
            let path = protocol(gammas[..=i].to_vec());
            let (_, state) = run_sweep_to_state(net, &path, &mut |_, _| {}).unwrap();
            assert!(
                is_minimum(&p, &state.u),
                "{name} γ = {gamma}: fibernet state is a saddle"
            );
        }
    }
    let p = at(net, last.gamma);
    assert!(
        is_minimum(&p, &last.u),
        "{name}: fibernet's last state is a saddle"
    );
    println!(
        "{name}: {linear} steps on the linear part, {differ} nonlinear steps in different minima"
    );
    assert!(
        linear >= 3,
        "{name}: the linear part must hold several steps, has {linear}"
    );
}

#[test]
fn lammps_agrees_on_a_2d_lattice() {
    crosscheck("2D W = 8", Architecture::Triangular { w: 8 }, 1);
}

#[test]
fn lammps_agrees_on_an_fcc_network() {
    crosscheck("FCC n = 3", Architecture::Fcc { n: 3 }, 1);
}
