//! From a checked profile to the task list. Figures decide which tasks exist: only the
//! networks, protocols and κ̃ that some figure `needs` get tasks ("model only what a scene
//! needs"). Shapes:
//!
//! ```text
//! generate/{net}/r{r}                      one network realization
//! linear/{net}/r{r}/k{κ̃}                  G at γ = 0 (only for `linear` needs)   <- generate
//! sweep/{net}/r{r}/{protocol}/k{κ̃}/{±1}   one quasi-static sweep                 <- generate
//! extract/{net}/{protocol}/k{κ̃}           observables over realizations          <- sweeps
//! fit/{net}/{protocol}                     fits over κ̃                            <- extracts
//! claims                                   the claims table                        <- fits, linears
//! plot/{figure}                            one figure                              <- its needs
//! bench/{net}/{protocol}                   one benchmark case (only with --stage bench) <- generate r0
//! ```

use std::collections::HashSet;

use super::config::{Config, Need};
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
            self.tasks.push(Task { name: name.clone(), stage: stage.into(), params, inputs });
        }
        name
    }
}

fn params(pairs: Vec<(&str, toml::Value)>) -> Params {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// The tasks of a profile, in a deterministic order.
pub fn plan(cfg: &Config) -> Vec<Task> {
    let mut b = Builder { tasks: Vec::new(), seen: HashSet::new() };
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
    let mut fits = Vec::new();
    let mut linears = Vec::new();
    let mut plots = Vec::new();
    for (fig_name, fig) in &cfg.figures {
        let mut fig_inputs = Vec::new();
        for need in &fig.needs {
            match need {
                Need::Linear { network, kappa_tilde } => {
                    for r in 0..cfg.networks[network].realizations {
                        let g = generate(&mut b, network, r);
                        for &k in kappa_tilde {
                            let p = params(vec![("set", network.as_str().into()), ("realization", i64::from(r).into()), ("kappa_tilde", k.into())]);
                            let t = b.add(format!("linear/{network}/r{r}/k{k}"), "linear", p, vec![g.clone()]);
                            fig_inputs.push(t.clone());
                            linears.push(t);
                        }
                    }
                }
                Need::Sweep { network, protocol } => {
                    let pr = &cfg.protocols[protocol];
                    let mut extracts = Vec::new();
                    for &k in &pr.kappa_tilde {
                        let mut sweeps = Vec::new();
                        for r in 0..cfg.networks[network].realizations {
                            let g = generate(&mut b, network, r);
                            for &d in &pr.directions {
                                let p = params(vec![
                                    ("set", network.as_str().into()),
                                    ("realization", i64::from(r).into()),
                                    ("protocol", protocol.as_str().into()),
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
                                ]);
                                let sign = if d > 0 { "+1" } else { "-1" };
                                sweeps.push(b.add(format!("sweep/{network}/r{r}/{protocol}/k{k}/{sign}"), "sweep", p, vec![g.clone()]));
                            }
                        }
                        let mut p = cfg.extract.clone();
                        p.extend(params(vec![
                            ("set", network.as_str().into()),
                            ("protocol", protocol.as_str().into()),
                            ("kappa_tilde", k.into()),
                            ("mode", pr.mode.as_str().into()),
                        ]));
                        extracts.push(b.add(format!("extract/{network}/{protocol}/k{k}"), "extract", p, sweeps));
                    }
                    let mut p = cfg.fit.clone();
                    p.extend(params(vec![("set", network.as_str().into()), ("protocol", protocol.as_str().into())]));
                    fig_inputs.extend(extracts.iter().cloned());
                    let f = b.add(format!("fit/{network}/{protocol}"), "fit", p, extracts);
                    fig_inputs.push(f.clone());
                    fits.push(f);
                }
            }
        }
        let mut seen = HashSet::new();
        fig_inputs.retain(|n| seen.insert(n.clone()));
        let p = params(vec![("figure", fig_name.as_str().into()), ("stem", fig.stem.as_str().into()), ("plot", toml::Value::Table(fig.plot.clone()))]);
        plots.push((format!("plot/{fig_name}"), p, fig_inputs));
    }
    let mut seen = HashSet::new();
    let claim_inputs: Vec<String> = fits.iter().chain(&linears).filter(|n| seen.insert(n.to_string())).cloned().collect();
    if !claim_inputs.is_empty() {
        b.add("claims".into(), "claims", params(vec![("profile", cfg.profile.as_str().into())]), claim_inputs);
    }
    for (name, p, inputs) in plots {
        b.add(name, "plot", p, inputs);
    }
    if let Some(bench) = &cfg.bench {
        let pr = &cfg.protocols[&bench.protocol];
        for net in &bench.networks {
            let g = generate(&mut b, net, 0);
            let p = params(vec![
                ("set", net.as_str().into()),
                ("protocol", bench.protocol.as_str().into()),
                ("kappa_tilde", pr.kappa_tilde[0].into()),
                ("samples", i64::from(bench.samples).into()),
            ]);
            b.add(format!("bench/{net}/{}", bench.protocol), "bench", p, vec![g]);
        }
    }
    b.tasks
}

#[cfg(test)]
mod tests {
    use super::*;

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
