//! From a checked profile to the task list. Figures decide which tasks exist: only the
//! networks, protocols and κ̃ that some figure `needs` get tasks ("model only what a scene
//! needs"). Shapes:
//!
//! ```text
//! generate/{net}/r{r}                      one network realization
//! linear/{net}/r{r}/k{κ̃}                  G at γ = 0 (only for `linear` needs)   <- generate
//! sweep/{net}/r{r}/{protocol}/k{κ̃}/{±1}   one quasi-static sweep                 <- generate
//! rigidity/{net}/r{r}/{±1}                γ_c at κ = 0, cone program (fixed mode)  <- generate
//! curves/{net}/{protocol}/k{κ̃}            ensemble-mean curves (±γ symmetrized)  <- sweeps
//! extract/{net}/{protocol}/k{κ̃}           observables per realization + ensemble <- curves, κ=0 sweeps, sweeps, rigidity
//! fit/{net}/{protocol}                     fits over κ̃ of one network family     <- extracts, curves
//! fit/global                               fits across families (ζ, L_r, A, B, χ) <- fits, extracts, linears
//! fit/collapse                             ζ, L_r only (figures 2a, 2b)            <- linears
//! claims                                   the claims scorecard                    <- fit/global, fits, linears, extracts, curves
//! view/{net}                               r0 undeformed + relaxed at large γ     <- generate r0
//! backbone/{net}                           r0's critical backbone at +γ_c          <- generate r0, rigidity r0 +1
//! plot/{figure}                            one figure                              <- its needs (+ fit/global; every bench task for a bench need)
//! bench/{net}/k{κ̃}                        one speed-against-error case (only with --stage bench) <- generate r0
//! bench/scaling/{net}                      cost per strain step vs size (networks made in the task)
//! ```

use std::collections::{BTreeMap, HashSet};

use serde::Serialize;

use super::config::{Bench, Config, Figure, Need, Onsets};
use super::dag::Task;
use super::task_params::*;
use crate::conic::COUNTED_FRACTION;
use crate::conic::solver::ordering_for;
use crate::sweep::{Kappa0Solver, Mode, StrainGrid, conic_path, limit};

/// κ̃ of the relaxed state a network figure shows.
pub const VIEW_KAPPA_TILDE: f64 = 1e-3;

/// The tasks added so far (each name once) and the profile they come from.
struct Planner<'a> {
    cfg: &'a Config,
    tasks: Vec<Task>,
    seen: HashSet<String>,
    /// Networks whose rigidity tasks search only the counted onset (`counted_only`).
    counted_only: HashSet<String>,
}

/// Names of the tasks one `Need::Sweep` brings in (in protocol order of κ̃).
/// Which sweep of a protocol: realization, κ̃ and direction (±1).
#[derive(Clone, Copy)]
struct SweepAt {
    realization: u32,
    kappa_tilde: f64,
    direction: i64,
}

struct SweepFamily {
    curves: Vec<String>,
    extracts: Vec<String>,
    fit: String,
}

/// What the figures' needs bring in, gathered for the tasks that read across figures.
#[derive(Default)]
struct Gathered {
    fits: Vec<String>,
    /// Extract and linear tasks: the global fit's inputs besides the fits.
    global_inputs: Vec<String>,
    curves: Vec<String>,
}

impl Planner<'_> {
    /// Adds task `name` (once) and returns its name.
    fn add(
        &mut self,
        name: String,
        stage: &str,
        params: &impl Serialize,
        inputs: Vec<String>,
    ) -> String {
        if self.seen.insert(name.clone()) {
            self.tasks.push(Task {
                name: name.clone(),
                stage: stage.into(),
                params: to_params(params),
                inputs,
            });
        }
        name
    }

    fn generate(&mut self, net: &str, r: u32) -> String {
        let n = &self.cfg.networks[net];
        let p = GenerateParams {
            set: net.into(),
            arch: n.arch,
            size: n.size,
            target: n.target,
            realization: i64::from(r),
            seed: n.seed + u64::from(r),
        };
        self.add(format!("generate/{net}/r{r}"), "generate", &p, vec![])
    }

    /// The sweep task of one realization, κ̃ and direction; `floppy` (the protocol's rigidity
    /// tasks, or its κ = 0 sweeps without them) are inputs that set its stiffening window when
    /// recorded refinement is on. κ = 0 of a fixed-mode protocol is a cone-program path unless
    /// the protocol asks for its minimizer (`kappa0_solver`).
    fn sweep(&mut self, network: &str, protocol: &str, at: SweepAt, floppy: &[String]) -> String {
        let pr = &self.cfg.protocols[protocol];
        let window = pr.record_refine && at.kappa_tilde > 0.0 && !floppy.is_empty();
        let conic = at.kappa_tilde == 0.0
            && pr.mode == Mode::Fixed
            && pr.kappa0_solver == Kappa0Solver::Conic;
        let p = SweepParams {
            set: network.into(),
            realization: i64::from(at.realization),
            protocol: protocol.into(),
            grid: StrainGrid {
                gamma_min: pr.gamma_min,
                gamma_max: pr.gamma_max,
                per_decade: pr.per_decade,
            },
            kappa_tilde: at.kappa_tilde,
            mode: pr.mode,
            eps0: pr.eps0,
            direction: at.direction,
            solver: pr.solver,
            tol: pr.tol,
            max_iter: pr.max_iter,
            refine: pr.refine,
            record_refine: pr.record_refine && !conic,
            window,
            conic: if conic { conic_path::VERSION } else { 0 },
            ordering: match conic {
                true => ordering_for(self.cfg.networks[network].arch.dim()),
                false => pr.ordering,
            },
            kappa0_limit: match at.kappa_tilde > 0.0 && at.kappa_tilde <= limit::MAX_KAPPA_TILDE {
                true => pr.kappa0_limit,
                false => 0.0,
            },
        };
        let (r, kappa_tilde) = (at.realization, at.kappa_tilde);
        let sign = if at.direction > 0 { "+1" } else { "-1" };
        let name = format!("sweep/{network}/r{r}/{protocol}/k{kappa_tilde}/{sign}");
        let mut inputs = vec![self.generate(network, r)];
        if window {
            inputs.extend(floppy.iter().cloned());
        }
        self.add(name, "sweep", &p, inputs)
    }

    /// The sweeps of one family per κ̃ (κ = 0 planned first), in the configuration's κ̃ order.
    /// `rigidity`: the family's rigidity tasks, which set the window of the others; without
    /// them (free-normal and prestrained protocols) its κ = 0 sweeps do.
    fn family_sweeps(
        &mut self,
        network: &str,
        protocol: &str,
        rigidity: &[String],
    ) -> Vec<(f64, Vec<String>)> {
        let pr = &self.cfg.protocols[protocol];
        let mut sweeps_by_kappa_tilde = Vec::new();
        // κ = 0 first: with recorded refinement its sweeps may set the window of the others.
        let mut order: Vec<f64> = pr.kappa_tilde.clone();
        order.sort_by_key(|kappa_tilde| *kappa_tilde != 0.0);
        let mut floppy: Vec<String> = rigidity.to_vec();
        for kappa_tilde in order {
            let mut sweeps = Vec::new();
            for realization in 0..self.swept_realizations(network, protocol) {
                for &direction in &pr.directions {
                    let at = SweepAt {
                        realization,
                        kappa_tilde,
                        direction,
                    };
                    sweeps.push(self.sweep(network, protocol, at, &floppy));
                }
            }
            if kappa_tilde == 0.0 && rigidity.is_empty() {
                floppy = sweeps.clone();
            }
            sweeps_by_kappa_tilde.push((kappa_tilde, sweeps));
        }
        // Back to the configuration's κ̃ order (curves, extracts and tables follow it).
        sweeps_by_kappa_tilde.sort_by_key(|(kappa_tilde, _)| {
            pr.kappa_tilde
                .iter()
                .position(|x| x == kappa_tilde)
                .expect("a configured κ̃")
        });
        sweeps_by_kappa_tilde
    }

    /// How many realizations of `network` the protocol sweeps (at most its `realizations`).
    fn swept_realizations(&self, network: &str, protocol: &str) -> u32 {
        let n = self.cfg.networks[network].realizations;
        self.cfg.protocols[protocol]
            .realizations
            .map_or(n, |m| m.min(n))
    }

    /// The rigidity task of one realization and direction.
    fn rigidity(&mut self, network: &str, r: u32, direction: i64) -> String {
        let g = self.generate(network, r);
        let p = RigidityParams {
            set: network.into(),
            realization: i64::from(r),
            direction,
            fractions: self
                .counted_only
                .contains(network)
                .then(|| vec![COUNTED_FRACTION]),
            ordering: ordering_for(self.cfg.networks[network].arch.dim()),
        };
        let sign = if direction > 0 { "+1" } else { "-1" };
        self.add(
            format!("rigidity/{network}/r{r}/{sign}"),
            "rigidity",
            &p,
            vec![g],
        )
    }

    /// The rigidity tasks of the sweeps of a fixed-mode protocol (its realizations and
    /// directions); none for the free-normal and prestrained protocols, which no cone program
    /// models. They set the κ̃ > 0 windows only where κ = 0 is a cone-program path (`window`).
    fn rigidity_family(&mut self, network: &str, protocol: &str) -> Vec<String> {
        let pr = &self.cfg.protocols[protocol];
        if pr.mode != Mode::Fixed {
            return Vec::new();
        }
        let n = self.swept_realizations(network, protocol);
        let directions = pr.directions.clone();
        (0..n)
            .flat_map(|r| directions.iter().map(move |&d| (r, d)))
            .map(|(r, d)| self.rigidity(network, r, d))
            .collect()
    }

    /// The sweeps, curves, extractions and fit of `network` under `protocol`.
    fn sweep_family(&mut self, network: &str, protocol: &str) -> SweepFamily {
        let cfg = self.cfg;
        let pr = &cfg.protocols[protocol];
        let rigidity = self.rigidity_family(network, protocol);
        let window = match pr.kappa0_solver {
            Kappa0Solver::Conic => &rigidity[..],
            Kappa0Solver::Newton => &[],
        };
        let sweeps_by_kappa_tilde = self.family_sweeps(network, protocol, window);
        let curve_params = |kappa_tilde: f64| CurvesParams {
            set: network.into(),
            protocol: protocol.into(),
            kappa_tilde,
            mode: pr.mode,
        };
        let curves: Vec<String> = sweeps_by_kappa_tilde
            .iter()
            .map(|(kappa_tilde, sweeps)| {
                let name = format!("curves/{network}/{protocol}/k{kappa_tilde}");
                self.add(name, "curves", &curve_params(*kappa_tilde), sweeps.clone())
            })
            .collect();
        // Without rigidity tasks, the κ = 0 sweeps, when the protocol has them, give γ_c to
        // every finite-κ̃ extraction.
        let floppy: Vec<String> = sweeps_by_kappa_tilde
            .iter()
            .find(|(kappa_tilde, _)| *kappa_tilde == 0.0 && rigidity.is_empty())
            .map(|(_, s)| s.clone())
            .unwrap_or_default();
        let mut extracts = Vec::new();
        for ((kappa_tilde, sweeps), c) in sweeps_by_kappa_tilde.iter().zip(&curves) {
            let mut inputs = vec![c.clone()];
            let floppy_sweeps = if *kappa_tilde == 0.0 {
                &[][..]
            } else {
                &floppy[..]
            };
            inputs.extend(floppy_sweeps.iter().cloned());
            inputs.extend(sweeps.iter().cloned());
            inputs.extend(rigidity.iter().cloned());
            let p = ExtractParams {
                settings: cfg.extract.clone(),
                curve: curve_params(*kappa_tilde),
                floppy_sweeps: floppy_sweeps.len() as u64,
                rigidity: rigidity.len() as u64,
            };
            let name = format!("extract/{network}/{protocol}/k{kappa_tilde}");
            extracts.push(self.add(name, "extract", &p, inputs));
        }
        let p = FitParams {
            settings: cfg.fit.clone(),
            set: network.into(),
            protocol: protocol.into(),
            mode: pr.mode,
        };
        let inputs = extracts.iter().chain(&curves).cloned().collect();
        let fit = self.add(format!("fit/{network}/{protocol}"), "fit", &p, inputs);
        SweepFamily {
            curves,
            extracts,
            fit,
        }
    }

    /// Per realization of `network`: its generate task and its linear tasks at `kappa_tilde`.
    fn linear_family(&mut self, network: &str, kappa_tilde: &[f64]) -> Vec<(String, Vec<String>)> {
        (0..self.cfg.networks[network].realizations)
            .map(|r| {
                let g = self.generate(network, r);
                let ts = kappa_tilde
                    .iter()
                    .map(|&kappa_tilde| {
                        let p = LinearParams {
                            set: network.into(),
                            realization: i64::from(r),
                            kappa_tilde,
                        };
                        let name = format!("linear/{network}/r{r}/k{kappa_tilde}");
                        self.add(name, "linear", &p, vec![g.clone()])
                    })
                    .collect();
                (g, ts)
            })
            .collect()
    }

    /// The tasks of one figure's needs (bench tasks come later); returns the figure's inputs.
    fn needs(&mut self, fig: &Figure, got: &mut Gathered) -> Vec<String> {
        let mut inputs = Vec::new();
        for need in &fig.needs {
            match need {
                Need::Linear {
                    network,
                    kappa_tilde,
                } => {
                    for (g, ts) in self.linear_family(network, kappa_tilde) {
                        inputs.push(g);
                        inputs.extend(ts.iter().cloned());
                        got.global_inputs.extend(ts);
                    }
                }
                Need::View { network, gamma } => {
                    let g = self.generate(network, 0);
                    let p = ViewParams {
                        set: network.clone(),
                        gamma: *gamma,
                        kappa_tilde: VIEW_KAPPA_TILDE,
                    };
                    inputs.push(self.add(format!("view/{network}"), "view", &p, vec![g]));
                }
                Need::Rigidity { network, .. } => {
                    for r in 0..self.cfg.networks[network].realizations {
                        inputs.push(self.generate(network, r));
                        inputs.extend([1, -1].map(|d| self.rigidity(network, r, d)));
                    }
                    let g = self.generate(network, 0);
                    let r0 = self.rigidity(network, 0, 1);
                    let p = BackboneParams {
                        set: network.clone(),
                    };
                    inputs.push(self.add(
                        format!("backbone/{network}"),
                        "backbone",
                        &p,
                        vec![g, r0],
                    ));
                }
                // added in `plots`, once the bench tasks exist
                Need::Bench => {}
                Need::Sweep { network, protocol } => {
                    inputs.push(self.generate(network, 0));
                    let fam = self.sweep_family(network, protocol);
                    inputs.extend(fam.curves.iter().chain(&fam.extracts).cloned());
                    inputs.push(fam.fit.clone());
                    got.global_inputs.extend(fam.extracts);
                    got.curves.extend(fam.curves);
                    got.fits.push(fam.fit);
                }
            }
        }
        inputs
    }

    /// `fit/global` and the `claims` scorecard, from everything the figures brought in;
    /// false when there is nothing to fit.
    fn global(&mut self, got: &mut Gathered) -> bool {
        let cfg = self.cfg;
        let mut seen = HashSet::new();
        got.fits.retain(|n| seen.insert(n.clone()));
        got.global_inputs.retain(|n| seen.insert(n.clone()));
        if got.fits.is_empty() && got.global_inputs.is_empty() {
            return false;
        }
        let p = GlobalFitParams {
            settings: cfg.fit.clone(),
            profile: cfg.profile.clone(),
            size_steps: cfg.size_steps.clone(),
        };
        let inputs = got.fits.iter().chain(&got.global_inputs).cloned().collect();
        let global = self.add("fit/global".into(), "globalfit", &p, inputs);
        // The scorecard measures some claims from the linear, observables and curves tables;
        // a size step's tasks reach it only through fit/global's size-step rows.
        let of_step = |t: &String| {
            let set = t.split('/').nth(1).unwrap_or("");
            cfg.size_steps.values().any(|s| s == set)
        };
        let mut claim_inputs = vec![global];
        claim_inputs.extend(got.fits.iter().chain(&got.global_inputs).cloned());
        claim_inputs.extend(
            got.curves
                .iter()
                .filter(|c| seen.insert((*c).clone()))
                .cloned(),
        );
        claim_inputs.retain(|t| !of_step(t));
        // Every network's generate table: its fiber/box (docs/claims.md, "Boxes too small").
        claim_inputs.extend(
            self.tasks
                .iter()
                .filter(|t| t.stage == "generate")
                .map(|t| t.name.clone()),
        );
        for need in &cfg.claim_needs {
            if let Need::Linear {
                network,
                kappa_tilde,
            } = need
            {
                let ts = self.linear_family(network, kappa_tilde).into_iter();
                claim_inputs.extend(ts.flat_map(|(_, ts)| ts).filter(|t| seen.insert(t.clone())));
            }
        }
        let families: BTreeMap<String, ClaimFamilyParams> = cfg
            .claim_families
            .iter()
            .map(|(id, f)| {
                let p = ClaimFamilyParams {
                    set: f.network.clone(),
                    protocol: f.protocol.clone(),
                    mode: f.protocol.as_ref().map(|pr| cfg.protocols[pr].mode),
                };
                (id.clone(), p)
            })
            .collect();
        let p = ClaimsParams {
            settings: cfg.fit.clone(),
            profile: cfg.profile.clone(),
            ci: cfg.claims.clone(),
            families,
            size_steps: cfg.size_steps.clone(),
        };
        self.add("claims".into(), "claims", &p, claim_inputs);
        true
    }

    /// `fit/collapse` (ζ, L_r from the linear tasks) when a figure asks for it.
    fn collapse(&mut self, got: &Gathered) {
        let linears: Vec<String> = got
            .global_inputs
            .iter()
            .filter(|n| n.starts_with("linear/"))
            .cloned()
            .collect();
        if self.cfg.figures.values().any(|f| f.collapse) && !linears.is_empty() {
            let p = GlobalFitParams {
                settings: self.cfg.fit.clone(),
                profile: self.cfg.profile.clone(),
                size_steps: BTreeMap::new(),
            };
            self.add("fit/collapse".into(), "globalfit", &p, linears);
        }
    }

    /// The speed report's case and scaling tasks.
    fn bench(&mut self, bench: &Bench) -> Vec<String> {
        let pr = &self.cfg.protocols[&bench.protocol];
        let common = BenchCommon {
            gamma_min: pr.gamma_min,
            gamma_max: pr.gamma_max,
            mode: pr.mode,
            eps0: pr.eps0,
            default: bench.default,
            samples: i64::from(bench.samples),
            max_iter: bench.max_iter,
            step_budget_s: bench.step_budget_s,
            max_cost_ratio: bench.max_cost_ratio,
        };
        let mut tasks = Vec::new();
        for (net, kappa_tilde) in bench.cases() {
            let g = self.generate(net, 0);
            let p = BenchParams::Case(BenchCase {
                common: common.clone(),
                set: net.into(),
                kappa_tilde,
                solvers: bench.solvers.clone(),
                tols: bench.tols.clone(),
                per_decade: bench.per_decade.clone(),
                refine: bench.refine.clone(),
                reference: bench.reference,
            });
            tasks.push(self.add(format!("bench/{net}/k{kappa_tilde}"), "bench", &p, vec![g]));
        }
        for sc in &bench.scaling {
            let n = &self.cfg.networks[&sc.network];
            let p = BenchParams::Scaling(BenchScaling {
                common: common.clone(),
                set: sc.network.clone(),
                arch: n.arch,
                target: n.target,
                seed: n.seed,
                sizes: sc.sizes.clone(),
                kappa_tilde: sc.kappa_tilde,
            });
            let name = format!("bench/scaling/{}", sc.network);
            tasks.push(self.add(name, "bench", &p, vec![]));
        }
        tasks
    }

    /// One plot task per figure, on its needs' tasks and the cross-figure tasks it asks for.
    fn plot(
        &mut self,
        name: &str,
        fig: &Figure,
        mut inputs: Vec<String>,
        has_global: bool,
        bench: &[String],
    ) {
        if fig.global && has_global {
            inputs.push("fit/global".into());
        }
        if fig.collapse && self.seen.contains("fit/collapse") {
            inputs.push("fit/collapse".into());
        }
        if fig.needs.contains(&Need::Bench) {
            inputs.extend(bench.iter().cloned());
        }
        let mut seen = HashSet::new();
        inputs.retain(|n| seen.insert(n.clone()));
        let p = PlotParams {
            figure: name.into(),
            stem: fig.stem.clone(),
            plot: fig.plot.clone(),
        };
        self.add(format!("plot/{name}"), "plot", &p, inputs);
    }
}

/// The networks every rigidity need of which reads only the counted onset and that no sweep
/// need names (a fixed-mode family's rigidity tasks feed its extraction every reading).
fn counted_only(cfg: &Config) -> HashSet<String> {
    let needs = || cfg.figures.values().flat_map(|f| &f.needs);
    let mut counted: HashSet<String> = needs()
        .filter_map(|n| match n {
            Need::Rigidity {
                network,
                onsets: Onsets::Counted,
            } => Some(network.clone()),
            _ => None,
        })
        .collect();
    for n in needs() {
        match n {
            Need::Rigidity {
                network,
                onsets: Onsets::All,
            }
            | Need::Sweep { network, .. } => {
                counted.remove(network);
            }
            _ => {}
        }
    }
    counted
}

/// The tasks of a profile, in a deterministic order.
pub fn plan(cfg: &Config) -> Vec<Task> {
    let mut pl = Planner {
        cfg,
        tasks: Vec::new(),
        seen: HashSet::new(),
        counted_only: counted_only(cfg),
    };
    let mut got = Gathered::default();
    let plots: Vec<_> = cfg
        .figures
        .iter()
        .map(|(name, fig)| (name, fig, pl.needs(fig, &mut got)))
        .collect();
    let has_global = pl.global(&mut got);
    pl.collapse(&got);
    let bench = cfg.bench.as_ref().map(|b| pl.bench(b)).unwrap_or_default();
    for (name, fig, inputs) in plots {
        pl.plot(name, fig, inputs, has_global, &bench);
    }
    pl.tasks
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two sets, `a` needed for its counted onset only, `b` for it and by a sweep too.
    const COUNTED: &str = r#"
[profile.t.networks.a]
arch = "triangular"
size = 8
z = 3.2
realizations = 1
seed = 1
[profile.t.networks.b]
arch = "triangular"
size = 8
z = 3.2
realizations = 1
seed = 2
[profile.t.protocols.fixed]
gamma_min = 0.01
gamma_max = 1.0
per_decade = 2
kappa_tilde = [0.001]
mode = "fixed"
directions = [1, -1]
solver = "newton"
tol = 1e-8
[profile.t.figures.sizes]
needs = [{ network = "a", rigidity = true, onsets = "counted" }, { network = "b", rigidity = true, onsets = "counted" }]
[profile.t.figures.curves]
needs = [{ network = "b", protocol = "fixed" }]
"#;

    #[test]
    fn a_counted_onset_need_cuts_the_search_unless_another_need_reads_every_onset() {
        let rules = crate::stages::registry();
        let cfg = super::super::validate::parse("t.toml", COUNTED, "t", rules.claim_rules());
        let tasks = plan(&cfg.unwrap());
        let fractions = |name: &str| {
            let t = tasks.iter().find(|t| t.name == name).expect(name);
            from_params::<RigidityParams>("rigidity", &t.params)
                .unwrap()
                .fractions
        };
        for d in ["+1", "-1"] {
            assert_eq!(
                fractions(&format!("rigidity/a/r0/{d}")),
                Some(vec![COUNTED_FRACTION])
            );
            assert_eq!(fractions(&format!("rigidity/b/r0/{d}")), None);
        }
        let all = super::super::validate::parse(
            "t.toml",
            &COUNTED.replace(
                ", onsets = \"counted\" }, { network = \"b\"",
                " }, { network = \"b\"",
            ),
            "t",
            rules.claim_rules(),
        );
        let tasks = plan(&all.unwrap());
        let a = tasks.iter().find(|t| t.name == "rigidity/a/r0/+1").unwrap();
        assert!(!a.params.contains_key("fractions"), "{:?}", a.params);
    }

    #[test]
    fn a_3d_networks_cone_programs_are_ordered_by_metis_and_2d_keys_keep_their_params() {
        let b_2d = "size = 8\nz = 3.2\nrealizations = 1\nseed = 2";
        let text = COUNTED
            .replace(
                &format!("arch = \"triangular\"\n{b_2d}"),
                "arch = \"fcc\"\nsize = 4\nz = 3.2\nrealizations = 1\nseed = 2",
            )
            .replace("kappa_tilde = [0.001]", "kappa_tilde = [0.0, 0.001]");
        assert!(text.contains("arch = \"fcc\""));
        let rules = crate::stages::registry();
        let cfg = super::super::validate::parse("t.toml", &text, "t", rules.claim_rules());
        let tasks = plan(&cfg.unwrap());
        let ordering = |name: &str| {
            let t = tasks.iter().find(|t| t.name == name).expect(name);
            t.params
                .get("ordering")
                .map(|v| v.as_str().unwrap().to_owned())
        };
        assert_eq!(ordering("rigidity/a/r0/+1"), None);
        assert_eq!(ordering("rigidity/b/r0/+1").as_deref(), Some("metis"));
        assert_eq!(ordering("sweep/b/r0/fixed/k0/+1").as_deref(), Some("metis"));
        assert_eq!(ordering("sweep/b/r0/fixed/k0.001/+1"), None);
    }

    #[test]
    fn a_bench_need_makes_the_figure_depend_on_every_bench_task() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline.toml");
        let rules = crate::stages::registry();
        let cfg = super::super::validate::load(&path, "ci", rules.claim_rules()).unwrap();
        let tasks = plan(&cfg);
        let bench: Vec<&str> = tasks
            .iter()
            .filter(|t| t.stage == "bench")
            .map(|t| t.name.as_str())
            .collect();
        assert!(bench.len() >= 2, "{bench:?}");
        for fig in ["plot/speed_vs_error", "plot/speed_scaling"] {
            let t = tasks.iter().find(|t| t.name == fig).unwrap();
            assert!(
                bench.iter().all(|b| t.inputs.iter().any(|i| i == b)),
                "{fig}: {:?}",
                t.inputs
            );
        }
    }
}
