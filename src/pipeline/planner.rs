//! From a checked profile to the task list. Figures decide which tasks exist: only the
//! networks, protocols and κ̃ that some figure `needs` get tasks ("model only what a scene
//! needs"). Shapes:
//!
//! ```text
//! generate/{net}/r{r}                      one network realization
//! linear/{net}/r{r}/k{κ̃}                  G at γ = 0 (only for `linear` needs)   <- generate
//! sweep/{net}/r{r}/{protocol}/k{κ̃}/{±1}   one quasi-static sweep                 <- generate
//! curves/{net}/{protocol}/k{κ̃}            ensemble-mean curves (±γ symmetrized)  <- sweeps
//! extract/{net}/{protocol}/k{κ̃}           observables per realization + ensemble <- curves, κ=0 curves, sweeps
//! fit/{net}/{protocol}                     fits over κ̃ of one network family     <- extracts, curves
//! fit/global                               fits across families (ζ, L_r, A, B, χ) <- fits, extracts, linears
//! fit/collapse                             ζ, L_r only (figures 2a, 2b)            <- linears
//! claims                                   the claims scorecard                    <- fit/global, fits, linears, extracts, curves
//! view/{net}                               r0 undeformed + relaxed at large γ     <- generate r0
//! plot/{figure}                            one figure                              <- its needs (+ fit/global; every bench task for a bench need)
//! bench/{net}/k{κ̃}                        one speed-against-error case (only with --stage bench) <- generate r0
//! bench/scaling/{net}                      cost per strain step vs size (networks made in the task)
//! ```

use std::collections::HashSet;

use super::config::{BenchSetting, Config, Need};
use super::dag::Task;
use super::key::Params;

/// Log-spaced strains γ_k = gamma_min · 10^(k / per_decade), k = 0, 1, …, while ≤ gamma_max
/// (with a relative slack of 1e-9 so that gamma_max itself is reached when it lies on the grid).
pub fn strain_steps(gamma_min: f64, gamma_max: f64, per_decade: u32) -> Vec<f64> {
    (0..)
        .map(|k| gamma_min * 10f64.powf(k as f64 / per_decade as f64))
        .take_while(|g| *g <= gamma_max * (1.0 + 1e-9))
        .collect()
}

struct Builder {
    tasks: Vec<Task>,
    seen: HashSet<String>,
}

impl Builder {
    fn add(&mut self, name: String, stage: &str, params: Params, inputs: Vec<String>) -> String {
        if self.seen.insert(name.clone()) {
            self.tasks.push(Task {
                name: name.clone(),
                stage: stage.into(),
                params,
                inputs,
            });
        }
        name
    }
}

fn params(pairs: Vec<(&str, toml::Value)>) -> Params {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// κ̃ of the relaxed state a network figure shows.
pub const VIEW_KAPPA_TILDE: f64 = 1e-3;

/// Names of the tasks one `Need::Sweep` brings in, per κ̃ (in protocol order).
struct SweepFamily {
    curves: Vec<String>,
    extracts: Vec<String>,
    fit: String,
}

/// The tasks of a profile, in a deterministic order.
pub fn plan(cfg: &Config) -> Vec<Task> {
    let mut b = Builder {
        tasks: Vec::new(),
        seen: HashSet::new(),
    };
    let generate = |b: &mut Builder, net: &str, r: u32| {
        let n = &cfg.networks[net];
        let (kind, value) = n.target.parts();
        let p = params(vec![
            ("set", net.into()),
            ("arch", n.arch.as_str().into()),
            ("size", n.size.into()),
            (kind, value.into()),
            ("realization", i64::from(r).into()),
            ("seed", ((n.seed + u64::from(r)) as i64).into()),
        ]);
        b.add(format!("generate/{net}/r{r}"), "generate", p, vec![])
    };
    let sweep_family = |b: &mut Builder, network: &str, protocol: &str| -> SweepFamily {
        let pr = &cfg.protocols[protocol];
        let mut sweeps_by_k = Vec::new();
        for &k in &pr.kappa_tilde {
            let mut sweeps = Vec::new();
            let n = cfg.networks[network].realizations;
            for r in 0..pr.realizations.map_or(n, |m| m.min(n)) {
                let g = generate(b, network, r);
                for &d in &pr.directions {
                    let p = params(vec![
                        ("set", network.into()),
                        ("realization", i64::from(r).into()),
                        ("protocol", protocol.into()),
                        ("gamma_min", pr.gamma_min.into()),
                        ("gamma_max", pr.gamma_max.into()),
                        ("per_decade", i64::from(pr.per_decade).into()),
                        ("kappa_tilde", k.into()),
                        ("mode", pr.mode.as_str().into()),
                        ("eps0", pr.eps0.into()),
                        ("direction", d.into()),
                        ("solver", pr.solver.as_str().into()),
                        ("tol", pr.tol.into()),
                        ("max_iter", (pr.max_iter as i64).into()),
                        ("refine", pr.refine.into()),
                    ]);
                    let sign = if d > 0 { "+1" } else { "-1" };
                    sweeps.push(b.add(
                        format!("sweep/{network}/r{r}/{protocol}/k{k}/{sign}"),
                        "sweep",
                        p,
                        vec![g.clone()],
                    ));
                }
            }
            sweeps_by_k.push((k, sweeps));
        }
        let curve_params = |k: f64| {
            params(vec![
                ("set", network.into()),
                ("protocol", protocol.into()),
                ("kappa_tilde", k.into()),
                ("mode", pr.mode.as_str().into()),
            ])
        };
        let curves: Vec<String> = sweeps_by_k
            .iter()
            .map(|(k, sweeps)| {
                b.add(
                    format!("curves/{network}/{protocol}/k{k}"),
                    "curves",
                    curve_params(*k),
                    sweeps.clone(),
                )
            })
            .collect();
        // The κ = 0 curve, when the protocol has one, gives γ_c to every finite-κ̃ extraction.
        let floppy = pr
            .kappa_tilde
            .iter()
            .position(|&k| k == 0.0)
            .map(|i| curves[i].clone());
        let mut extracts = Vec::new();
        for ((k, sweeps), c) in sweeps_by_k.iter().zip(&curves) {
            let mut p = cfg.extract.clone();
            p.extend(curve_params(*k));
            let mut inputs = vec![c.clone()];
            inputs.extend(floppy.iter().filter(|f| *f != c).cloned());
            inputs.extend(sweeps.iter().cloned());
            p.insert(
                "has_floppy".into(),
                (inputs.len() > sweeps.len() + 1).into(),
            );
            extracts.push(b.add(
                format!("extract/{network}/{protocol}/k{k}"),
                "extract",
                p,
                inputs,
            ));
        }
        let mut p = cfg.fit.clone();
        p.extend(params(vec![
            ("set", network.into()),
            ("protocol", protocol.into()),
            ("mode", pr.mode.as_str().into()),
        ]));
        let fit = b.add(
            format!("fit/{network}/{protocol}"),
            "fit",
            p,
            extracts.iter().chain(&curves).cloned().collect(),
        );
        SweepFamily {
            curves,
            extracts,
            fit,
        }
    };
    // Per realization of `network`: its generate task and its linear tasks at `kappa_tilde`.
    let linear_family = |b: &mut Builder, network: &str, kappa_tilde: &[f64]| {
        (0..cfg.networks[network].realizations)
            .map(|r| {
                let g = generate(b, network, r);
                let ts = kappa_tilde
                    .iter()
                    .map(|&k| {
                        let p = params(vec![
                            ("set", network.into()),
                            ("realization", i64::from(r).into()),
                            ("kappa_tilde", k.into()),
                        ]);
                        b.add(
                            format!("linear/{network}/r{r}/k{k}"),
                            "linear",
                            p,
                            vec![g.clone()],
                        )
                    })
                    .collect::<Vec<String>>();
                (g, ts)
            })
            .collect::<Vec<(String, Vec<String>)>>()
    };
    let mut fits = Vec::new();
    let mut global_inputs = Vec::new();
    let mut curves = Vec::new();
    let mut plots = Vec::new();
    for (fig_name, fig) in &cfg.figures {
        let mut fig_inputs = Vec::new();
        for need in &fig.needs {
            match need {
                Need::Linear {
                    network,
                    kappa_tilde,
                } => {
                    for (g, ts) in linear_family(&mut b, network, kappa_tilde) {
                        fig_inputs.push(g);
                        fig_inputs.extend(ts.iter().cloned());
                        global_inputs.extend(ts);
                    }
                }
                Need::View { network, gamma } => {
                    let g = generate(&mut b, network, 0);
                    let p = params(vec![
                        ("set", network.as_str().into()),
                        ("gamma", (*gamma).into()),
                        ("kappa_tilde", VIEW_KAPPA_TILDE.into()),
                    ]);
                    fig_inputs.push(b.add(format!("view/{network}"), "view", p, vec![g]));
                }
                // added below, once the bench tasks exist
                Need::Bench => {}
                Need::Sweep { network, protocol } => {
                    fig_inputs.push(generate(&mut b, network, 0));
                    let fam = sweep_family(&mut b, network, protocol);
                    fig_inputs.extend(fam.curves.iter().chain(&fam.extracts).cloned());
                    fig_inputs.push(fam.fit.clone());
                    global_inputs.extend(fam.extracts);
                    curves.extend(fam.curves);
                    fits.push(fam.fit);
                }
            }
        }
        plots.push((fig_name, fig, fig_inputs));
    }
    let mut seen = HashSet::new();
    fits.retain(|n| seen.insert(n.clone()));
    global_inputs.retain(|n| seen.insert(n.clone()));
    let has_global = !fits.is_empty() || !global_inputs.is_empty();
    if has_global {
        let mut p = cfg.fit.clone();
        p.insert("profile".into(), cfg.profile.as_str().into());
        let inputs = fits.iter().chain(&global_inputs).cloned().collect();
        let global = b.add("fit/global".into(), "globalfit", p, inputs);
        // The scorecard measures some claims from the linear, observables and curves tables.
        let mut claim_inputs = vec![global];
        claim_inputs.extend(fits.iter().chain(&global_inputs).cloned());
        claim_inputs.extend(curves.iter().filter(|c| seen.insert((*c).clone())).cloned());
        for need in &cfg.claim_needs {
            if let Need::Linear {
                network,
                kappa_tilde,
            } = need
            {
                let ts = linear_family(&mut b, network, kappa_tilde).into_iter();
                claim_inputs.extend(ts.flat_map(|(_, ts)| ts).filter(|t| seen.insert(t.clone())));
            }
        }
        let families: toml::Table = cfg
            .claim_families
            .iter()
            .map(|(id, f)| {
                let mut t = params(vec![("set", f.network.as_str().into())]);
                if let Some(pr) = &f.protocol {
                    t.insert("protocol".into(), pr.as_str().into());
                    t.insert("mode".into(), cfg.protocols[pr].mode.as_str().into());
                }
                (id.clone(), toml::Value::Table(t))
            })
            .collect();
        let mut p = cfg.fit.clone();
        p.extend(params(vec![
            ("profile", cfg.profile.as_str().into()),
            ("ci", toml::Value::Table(cfg.claims.clone())),
            ("families", toml::Value::Table(families)),
        ]));
        b.add("claims".into(), "claims", p, claim_inputs);
    }
    let linears: Vec<String> = global_inputs
        .iter()
        .filter(|n| n.starts_with("linear/"))
        .cloned()
        .collect();
    if plots.iter().any(|(_, f, _)| f.collapse) && !linears.is_empty() {
        let mut p = cfg.fit.clone();
        p.insert("profile".into(), cfg.profile.as_str().into());
        b.add("fit/collapse".into(), "globalfit", p, linears);
    }
    let mut bench_tasks = Vec::new();
    if let Some(bench) = &cfg.bench {
        let pr = &cfg.protocols[&bench.protocol];
        let setting = |s: &BenchSetting| {
            toml::Value::Table(params(vec![
                ("solver", s.solver.as_str().into()),
                ("tol", s.tol.into()),
                ("per_decade", i64::from(s.per_decade).into()),
                ("refine", s.refine.into()),
            ]))
        };
        let common = params(vec![
            ("gamma_min", pr.gamma_min.into()),
            ("gamma_max", pr.gamma_max.into()),
            ("mode", pr.mode.as_str().into()),
            ("eps0", pr.eps0.into()),
            ("default", setting(&bench.default)),
            ("samples", i64::from(bench.samples).into()),
            ("max_iter", (bench.max_iter as i64).into()),
            ("step_budget_s", bench.step_budget_s.into()),
            ("max_cost_ratio", bench.max_cost_ratio.into()),
        ]);
        for (net, k) in bench.cases() {
            let g = generate(&mut b, net, 0);
            let mut p = common.clone();
            p.extend(params(vec![
                ("series", "case".into()),
                ("set", net.into()),
                ("kappa_tilde", k.into()),
                (
                    "solvers",
                    bench
                        .solvers
                        .iter()
                        .map(|s| toml::Value::from(s.as_str()))
                        .collect::<Vec<_>>()
                        .into(),
                ),
                ("tols", bench.tols.clone().into()),
                (
                    "per_decade",
                    bench
                        .per_decade
                        .iter()
                        .map(|&n| i64::from(n))
                        .collect::<Vec<_>>()
                        .into(),
                ),
                ("refine", bench.refine.clone().into()),
                ("reference", setting(&bench.reference)),
            ]));
            bench_tasks.push(b.add(format!("bench/{net}/k{k}"), "bench", p, vec![g]));
        }
        for sc in &bench.scaling {
            let n = &cfg.networks[&sc.network];
            let (kind, value) = n.target.parts();
            let mut p = common.clone();
            p.extend(params(vec![
                ("series", "scaling".into()),
                ("set", sc.network.as_str().into()),
                ("arch", n.arch.as_str().into()),
                (kind, value.into()),
                ("seed", (n.seed as i64).into()),
                ("sizes", sc.sizes.clone().into()),
                ("kappa_tilde", sc.kappa_tilde.into()),
            ]));
            bench_tasks.push(b.add(format!("bench/scaling/{}", sc.network), "bench", p, vec![]));
        }
    }
    for (fig_name, fig, mut inputs) in plots {
        if fig.global && has_global {
            inputs.push("fit/global".into());
        }
        if fig.collapse && b.seen.contains("fit/collapse") {
            inputs.push("fit/collapse".into());
        }
        if fig.needs.contains(&Need::Bench) {
            inputs.extend(bench_tasks.iter().cloned());
        }
        let mut seen = HashSet::new();
        inputs.retain(|n| seen.insert(n.clone()));
        let p = params(vec![
            ("figure", fig_name.as_str().into()),
            ("stem", fig.stem.as_str().into()),
            ("plot", toml::Value::Table(fig.plot.clone())),
        ]);
        b.add(format!("plot/{fig_name}"), "plot", p, inputs);
    }
    b.tasks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bench_need_makes_the_figure_depend_on_every_bench_task() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline.toml");
        let tasks = plan(&super::super::validate::load(&path, "ci").unwrap());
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

    #[test]
    fn strain_steps_are_log_spaced_and_reach_gamma_max() {
        let g = strain_steps(1e-3, 1.0, 2);
        assert_eq!(g.len(), 7);
        assert!((g[6] - 1.0).abs() < 1e-12);
        for w in g.windows(2) {
            assert!((w[1] / w[0] - 10f64.sqrt()).abs() < 1e-12);
        }
    }
}
