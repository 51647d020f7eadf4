//! The quasi-static sweep: from the relaxed reference state, step along the strain grid.
//!
//! Each step starts from the previous relaxed u plus the linear-response tangent × δγ
//! (with free normal boundaries, the tangent and ε along the τ = 0 path), relaxes, and checks
//! the step (see `needs_refinement`). A step that fails the check is replaced by two half
//! steps (geometric midpoint in |γ|), recursively up to `MAX_DEPTH` levels; the discarded
//! attempt's work is still counted. Only the requested grid is recorded, unless the protocol
//! has a `record_refine` rule (`sweep::record`), which inserts recorded strains.

use std::ops::AddAssign;
use std::time::Instant;

use anyhow::Result;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::affine::affine_normal_modulus;
use super::protocol::{Mode, SweepProtocol};
use super::record::{Path, Point, WindowState, log_midpoint, reach, reach_inserted};
use super::relax::{Cost, Relaxer, State, worse};
use super::row::{SweepRow, set_stiffness_fd};
use super::timing::{StepTiming, thread_cpu_seconds};
use crate::mechanics::{Deformation, FiberProblem};
use crate::minimize::{Problem, Status};
use crate::network::graph::Network;
use crate::network::stats::g_aff;

/// Refine when the relaxed u misses the linear-response prediction by more than this
/// fraction of the step's displacement |u − u_prev|.
pub const MISS_TOL: f64 = 0.3;
/// Refine when dσ/dγ changes by more than this factor in one step…
pub const K_FACTOR: f64 = 2.0;
/// …unless both |K| are below this floor (units of μ; a floppy network has K ≈ 0).
pub const K_FLOOR: f64 = 1e-9;
/// At most 2^MAX_DEPTH substeps per grid interval.
pub const MAX_DEPTH: usize = 5;
/// Free normal boundaries: τ = 0 is met when |τ| ≤ TAU_TOL · max(|σ|, TAU_FLOOR).
pub const TAU_TOL: f64 = 1e-6;
pub const TAU_FLOOR: f64 = 1e-12;
/// Newton steps on ε are clipped to ±MAX_EPS_STEP; the iteration gives up (`stalled`) rather
/// than compress the box below ε = MIN_EPS.
pub const MAX_EPS_STEP: f64 = 0.05;
pub const MIN_EPS: f64 = -0.5;
/// Newton iterations on ε per step.
pub const MAX_EPS_ITER: usize = 30;
/// Amplitude (units of ℓ₀) of the random displacement that lets a prestrained network buckle.
pub const BUCKLING_SEED_AMPLITUDE: f64 = 1e-3;

fn norm(v: impl Iterator<Item = f64>) -> f64 {
    v.map(|x| x * x).sum::<f64>().sqrt()
}

/// Runs `p` on `net`; `on_step(done, total)` after every recorded strain. With a
/// `p.deadline`, the rows of the steps started before it.
pub fn run_sweep(
    net: &Network,
    p: &SweepProtocol,
    on_step: &mut dyn FnMut(usize, usize),
) -> Result<Vec<SweepRow>> {
    run_sweep_to_state(net, p, on_step).map(|(rows, _)| rows)
}

/// The relaxed state at the last recorded strain of a sweep.
#[derive(Clone, Debug)]
pub struct FinalState {
    pub gamma: f64,
    pub eps: f64,
    /// Non-affine displacements u of nodes 1.. (node 0 is pinned), `dim` per node.
    pub u: Vec<f64>,
}

/// Like [`run_sweep`], and also returns the relaxed state at the last strain.
pub fn run_sweep_to_state(
    net: &Network,
    p: &SweepProtocol,
    on_step: &mut dyn FnMut(usize, usize),
) -> Result<(Vec<SweepRow>, FinalState)> {
    p.validate()?;
    let eps_start = -p.prestrain();
    let problem = FiberProblem::new(
        net,
        p.material,
        Deformation {
            gamma: 0.0,
            eps: eps_start,
        },
    )?;
    let mut u0 = vec![0.0; problem.n_dof()];
    if p.mode == Mode::Prestrain {
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        u0.iter_mut()
            .for_each(|x| *x = BUCKLING_SEED_AMPLITUDE * (2.0 * rng.random::<f64>() - 1.0));
    }
    let mut sweep = Sweep {
        rx: Relaxer::new(problem, p),
        p,
        normal_modulus: affine_normal_modulus(net, 1.0),
        rows: Vec::with_capacity(p.gammas.len()),
    };
    let g_aff = g_aff(net);
    let mut cost = Cost::default();
    // Unprestrained, the reference state is the exact minimum (u = 0, every segment at rest).
    let start = match p.mode {
        Mode::Prestrain => sweep.settle(0.0, eps_start, u0, &mut cost)?,
        _ => sweep
            .rx
            .measure(0.0, 0.0, u0, Status::Converged, 0.0, &mut cost)?,
    };
    let rule = p.record_refine.as_ref();
    let mut window = p.window.map(WindowState::new);
    let mut current = start.clone();
    for (i, &g) in p.gammas.iter().enumerate() {
        if p.deadline.is_some_and(|d| Instant::now() > d) {
            break;
        }
        let target = p.direction * g;
        let subs = window.map_or(Vec::new(), |w| w.substeps(current.gamma, target));
        for sub in subs {
            current = reach_inserted(&mut sweep, rule, g_aff, &current, sub)?;
            window
                .iter_mut()
                .for_each(|w| w.observe(sweep.point(&current)));
        }
        current = reach(&mut sweep, rule, g_aff, &current, target)?;
        window
            .iter_mut()
            .for_each(|w| w.observe(sweep.point(&current)));
        on_step(i + 1, p.gammas.len());
    }
    let mut rows = sweep.rows;
    set_stiffness_fd(&mut rows, (start.gamma, start.obs.sigma));
    Ok((
        rows,
        FinalState {
            gamma: current.gamma,
            eps: current.eps,
            u: current.u,
        },
    ))
}

/// The work of one attempt at a strain: solver costs, wall and CPU time.
#[derive(Clone, Copy, Debug, Default)]
struct Work {
    cost: Cost,
    wall_time_s: f64,
    cpu_time_s: f64,
}

impl AddAssign for Work {
    fn add_assign(&mut self, w: Work) {
        self.cost.add(w.cost);
        self.wall_time_s += w.wall_time_s;
        self.cpu_time_s += w.cpu_time_s;
    }
}

fn row(s: &State, stiffness: f64, w: Work, inserted: bool) -> SweepRow {
    let c = w.cost;
    SweepRow {
        gamma: s.gamma,
        eps: s.eps,
        energy_density: s.obs.energy_density,
        u_stretch: s.obs.u_stretch,
        u_bend: s.obs.u_bend,
        sigma: s.obs.sigma,
        tau: s.obs.tau,
        stiffness,
        stiffness_fd: f64::NAN,
        excess_length: s.obs.excess_length,
        status: s.status,
        residual: s.residual,
        iterations: c.iterations,
        grad_evals: c.grad_evals,
        linear_solves: c.linear_solves,
        timing: StepTiming {
            wall_time_s: w.wall_time_s,
            cpu_time_s: w.cpu_time_s,
            phases: c.phases,
            response_s: c.response_s,
            kinds: c.kinds,
        },
        inserted,
    }
}

struct Sweep<'a> {
    rx: Relaxer<'a>,
    p: &'a SweepProtocol,
    /// Affine C_yyyy: −dτ/dε where the linear response gives none.
    normal_modulus: f64,
    /// The recorded rows so far.
    rows: Vec<SweepRow>,
}

impl Path for Sweep<'_> {
    type State = State;
    type Work = Work;

    fn step(&mut self, from: &State, target: f64, cap: Option<usize>) -> Result<(State, Work)> {
        let (clock, cpu) = (Instant::now(), thread_cpu_seconds());
        let mut cost = Cost::default();
        self.rx.cap = cap;
        let s = self.advance(from, target, 0, &mut cost);
        self.rx.cap = None;
        let work = Work {
            cost,
            wall_time_s: clock.elapsed().as_secs_f64(),
            cpu_time_s: thread_cpu_seconds() - cpu,
        };
        Ok((s?, work))
    }

    fn capped(&self, s: &State) -> bool {
        s.status == Status::MaxIterations
    }

    fn point(&self, s: &State) -> Point {
        Point {
            gamma: s.gamma,
            sigma: s.obs.sigma,
            stiffness: self.path_stiffness(s),
        }
    }

    fn record(&mut self, s: &State, work: Work, inserted: bool) {
        let stiffness = self.path_stiffness(s);
        self.rows.push(row(s, stiffness, work, inserted));
    }
}

impl Sweep<'_> {
    fn free(&self) -> bool {
        self.p.mode == Mode::Free
    }

    /// dε/dγ along the path: −(dτ/dγ)/(dτ/dε) on the τ = 0 path of free boundaries, else 0.
    fn eps_rate(&self, s: &State) -> f64 {
        let r = &s.response;
        let rate = -r.dtau_dgamma / r.dtau_deps;
        if self.free() && rate.is_finite() {
            rate
        } else {
            0.0
        }
    }

    /// du/dγ along the path (zero where the linear response failed).
    fn path_tangent(&self, s: &State) -> Vec<f64> {
        let rate = self.eps_rate(s);
        let r = &s.response;
        let t: Vec<f64> = r
            .tangent
            .iter()
            .zip(&r.tangent_eps)
            .map(|(g, e)| g + e * rate)
            .collect();
        if t.iter().all(|x| x.is_finite()) {
            t
        } else {
            vec![0.0; t.len()]
        }
    }

    /// dσ/dγ along the path: K at fixed ε, plus (dσ/dε)(dε/dγ) with free boundaries.
    fn path_stiffness(&self, s: &State) -> f64 {
        let r = &s.response;
        if self.free() {
            r.stiffness + r.dsigma_deps * self.eps_rate(s)
        } else {
            r.stiffness
        }
    }

    /// Steps from `from` to the applied shear `target`, refining if the step fails its check.
    fn advance(
        &mut self,
        from: &State,
        target: f64,
        depth: usize,
        cost: &mut Cost,
    ) -> Result<State> {
        let dg = target - from.gamma;
        let predicted: Vec<f64> = from
            .u
            .iter()
            .zip(self.path_tangent(from))
            .map(|(u, t)| u + t * dg)
            .collect();
        let eps_guess = from.eps + (self.eps_rate(from) * dg).clamp(-MAX_EPS_STEP, MAX_EPS_STEP);
        let s = self.settle(target, eps_guess, predicted.clone(), cost)?;
        if !self.p.refine || depth >= MAX_DEPTH || !self.needs_refinement(from, &predicted, &s) {
            return Ok(s);
        }
        let mid = log_midpoint(from.gamma, target);
        let m = self.advance(from, mid, depth + 1, cost)?;
        self.advance(&m, target, depth + 1, cost)
    }

    /// Relaxes at shear `gamma`: at the protocol's fixed ε, or with ε found so that τ = 0.
    fn settle(&mut self, gamma: f64, eps: f64, u: Vec<f64>, cost: &mut Cost) -> Result<State> {
        if !self.free() {
            return self.rx.relax(gamma, -self.p.prestrain(), u, cost);
        }
        self.relax_free(gamma, eps, u, cost)
    }

    /// Free normal boundaries: Newton iteration on τ(ε) = 0 with the exact dτ/dε of the
    /// linear response (the affine −C_yyyy where that is unavailable), each τ from a full
    /// relaxation warm-started with du/dε · δε. An outer iteration rather than ε as an extra
    /// degree of freedom, so that it works unchanged with every solver and the mechanics'
    /// Hessian, and converges quadratically: typically 1–3 relaxations per step.
    fn relax_free(&mut self, gamma: f64, eps: f64, u: Vec<f64>, cost: &mut Cost) -> Result<State> {
        let done = |s: &State| s.obs.tau.abs() <= TAU_TOL * s.obs.sigma.abs().max(TAU_FLOOR);
        let mut s = self.rx.relax(gamma, eps, u, cost)?;
        let mut status = s.status;
        for _ in 0..MAX_EPS_ITER {
            if done(&s) {
                return Ok(State { status, ..s });
            }
            let r = &s.response;
            let slope = if r.dtau_deps < 0.0 {
                r.dtau_deps
            } else {
                -self.normal_modulus
            };
            let de = (-s.obs.tau / slope).clamp(-MAX_EPS_STEP, MAX_EPS_STEP);
            if s.eps + de <= MIN_EPS {
                break;
            }
            let u: Vec<f64> = if r.tangent_eps.iter().all(|x| x.is_finite()) {
                s.u.iter()
                    .zip(&r.tangent_eps)
                    .map(|(u, t)| u + t * de)
                    .collect()
            } else {
                s.u.clone()
            };
            s = self.rx.relax(gamma, s.eps + de, u, cost)?;
            status = worse(status, s.status);
        }
        let status = if done(&s) {
            status
        } else {
            worse(status, Status::Stalled)
        };
        Ok(State { status, ..s })
    }

    /// A step is refined when its relaxation did not converge, when the relaxed u misses the
    /// linear-response prediction by more than `MISS_TOL` of the step, or when dσ/dγ jumps by
    /// more than `K_FACTOR` (above `K_FLOOR`).
    fn needs_refinement(&self, from: &State, predicted: &[f64], s: &State) -> bool {
        if s.status != Status::Converged {
            return true;
        }
        let miss = norm(s.u.iter().zip(predicted).map(|(a, b)| a - b));
        let step = norm(s.u.iter().zip(&from.u).map(|(a, b)| a - b));
        let floor = 1e-12 * (s.u.len() as f64).sqrt();
        let (stiffness_from, stiffness_to) = (
            self.path_stiffness(from).abs(),
            self.path_stiffness(s).abs(),
        );
        miss > MISS_TOL * step.max(floor)
            || !(stiffness_from.max(stiffness_to)
                <= K_FACTOR * stiffness_from.min(stiffness_to).max(K_FLOOR))
    }
}
