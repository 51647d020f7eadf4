//! The `[bench]` section: cases, solvers, tolerances, grids, the reference and the scaling runs.

use super::*;
use std::collections::BTreeMap;

/// The setting grid of a bench: solvers × tols × per_decade × refine, and the reference.
struct Ladder {
    solvers: Vec<Solver>,
    tols: Vec<f64>,
    per_decade: Vec<u32>,
    refine: Vec<bool>,
    reference: BenchSetting,
}

impl At<'_> {
    pub(super) fn bench(
        &self,
        pre: &str,
        b: &RawBench,
        nets: &BTreeMap<String, Network>,
        protos: &BTreeMap<String, Protocol>,
    ) -> R<Bench> {
        let networks = b
            .networks
            .get_ref()
            .iter()
            .map(|n| self.defined(n, format!("{pre}.networks"), "network", nets))
            .collect::<R<Vec<_>>>()?;
        let protocol = self.defined(&b.protocol, format!("{pre}.protocol"), "protocol", protos)?;
        let kappa_tilde = self.kappa_tilde_list(&b.kappa_tilde, &format!("{pre}.kappa_tilde"))?;
        let ladder = self.bench_ladder(pre, b)?;
        let default = self.bench_default(pre, b, &ladder)?;
        let (samples, max_iter, step_budget_s, max_cost_ratio) = self.bench_budget(pre, b)?;
        let scaling = self.bench_scaling(pre, b, nets)?;
        let skip = self.bench_skip(pre, b, nets, &networks, &kappa_tilde)?;
        let Ladder {
            solvers,
            tols,
            per_decade,
            refine,
            reference,
        } = ladder;
        Ok(Bench {
            skip,
            networks,
            protocol,
            kappa_tilde,
            solvers,
            tols,
            per_decade,
            refine,
            reference,
            default,
            samples,
            max_iter,
            step_budget_s,
            max_cost_ratio,
            scaling,
        })
    }

    /// tols, per_decade, solvers, the reference (the tightest tol on a grid every per_decade
    /// divides) and refine.
    fn bench_ladder(&self, pre: &str, b: &RawBench) -> R<Ladder> {
        let tol_ok = |t: f64| t > 0.0 && t < 1.0;
        let tols = self.list(&b.tols, &format!("{pre}.tols"), tol_ok, "each 0 < tol < 1")?;
        let per_decade: Vec<u32> = self
            .list(
                &b.per_decade,
                &format!("{pre}.per_decade"),
                |n| (1..=100).contains(&n),
                "each 1 ..= 100",
            )?
            .into_iter()
            .map(|n| n as u32)
            .collect();
        let solvers: Vec<Solver> = b.solvers.get_ref().iter().map(|s| *s.get_ref()).collect();
        if solvers.is_empty() {
            return Err(self.err(
                b.solvers.span(),
                format!("{pre}.solvers"),
                "at least one of newton | newton-pd | lbfgs | fire".into(),
            ));
        }
        let ref_tol = self.check(
            &b.reference_tol,
            &format!("{pre}.reference_tol"),
            tol_ok,
            "0 < reference_tol < 1",
        )?;
        if tols.iter().any(|&t| t < ref_tol) {
            return Err(self.err(b.reference_tol.span(), format!("{pre}.reference_tol"), format!("{ref_tol} is out of range; allowed: ≤ every entry of tols (the reference is the tightest)")));
        }
        let ref_pd = self.check(&b.reference_per_decade, &format!("{pre}.reference_per_decade"), |n| {
            n >= 1 && per_decade.iter().all(|&p| n % i64::from(p) == 0)
        }, "a multiple of every per_decade (the coarser grids must be subsets of the reference grid)")? as u32;
        let refine: Vec<bool> = match &b.refine {
            Some(r) if r.get_ref().is_empty() => {
                return Err(self.err(
                    r.span(),
                    format!("{pre}.refine"),
                    "empty list; allowed: [false], [true] or [false, true]".into(),
                ));
            }
            Some(r) => r.get_ref().iter().map(|x| *x.get_ref()).collect(),
            None => vec![false, true],
        };
        let reference = BenchSetting {
            solver: Solver::Newton,
            tol: ref_tol,
            per_decade: ref_pd,
            refine: true,
        };
        Ok(Ladder {
            solvers,
            tols,
            per_decade,
            refine,
            reference,
        })
    }

    /// The default setting: one of the ladder's settings, or the reference.
    fn bench_default(&self, pre: &str, b: &RawBench, l: &Ladder) -> R<BenchSetting> {
        let d = b.default.get_ref();
        let default = BenchSetting {
            solver: *d.solver.get_ref(),
            tol: *d.tol.get_ref(),
            per_decade: *d.per_decade.get_ref() as u32,
            refine: d.refine.as_ref().is_some_and(|r| *r.get_ref()),
        };
        let in_ladder = l.solvers.contains(&default.solver)
            && l.tols.contains(&default.tol)
            && l.per_decade.contains(&default.per_decade)
            && l.refine.contains(&default.refine);
        if !in_ladder && default != l.reference {
            return Err(self.err(b.default.span(), format!("{pre}.default"), "must be one of the settings: solver in solvers, tol in tols, per_decade in per_decade, refine in refine (or the reference)".into()));
        }
        Ok(default)
    }

    /// samples, max_iter, step_budget_s and max_cost_ratio.
    fn bench_budget(&self, pre: &str, b: &RawBench) -> R<(u32, u64, f64, f64)> {
        let samples = self.check(
            &b.samples,
            &format!("{pre}.samples"),
            |s| (1..=1000).contains(&s),
            "1 ..= 1000",
        )? as u32;
        let max_iter = self.check(
            &b.max_iter,
            &format!("{pre}.max_iter"),
            |m| (1..=10_000_000).contains(&m),
            "1 ..= 10000000",
        )? as u64;
        let step_budget_s = self.check(
            &b.step_budget_s,
            &format!("{pre}.step_budget_s"),
            |t| t > 0.0 && t.is_finite(),
            "a finite time > 0 (seconds)",
        )?;
        let max_cost_ratio = self.check(
            &b.max_cost_ratio,
            &format!("{pre}.max_cost_ratio"),
            |t| t > 1.0 && t.is_finite(),
            "a finite ratio > 1",
        )?;
        Ok((samples, max_iter, step_budget_s, max_cost_ratio))
    }

    /// The `scaling` runs: a bench network, at least two sizes, one κ̃.
    fn bench_scaling(
        &self,
        pre: &str,
        b: &RawBench,
        nets: &BTreeMap<String, Network>,
    ) -> R<Vec<Scaling>> {
        let mut scaling = Vec::new();
        for (i, s) in b.scaling.iter().enumerate() {
            let key = format!("{pre}.scaling[{i}]");
            let s = s.get_ref();
            let network = self.defined(&s.network, format!("{key}.network"), "network", nets)?;
            let sizes = self.list(
                &s.sizes,
                &format!("{key}.sizes"),
                |w| w >= 1.0 && w.is_finite(),
                "each a network size ≥ 1",
            )?;
            if sizes.len() < 2 {
                return Err(self.err(
                    s.sizes.span(),
                    format!("{key}.sizes"),
                    "at least two sizes (the exponent is a fit)".into(),
                ));
            }
            let kappa_tilde = self.kappa_tilde(
                &s.kappa_tilde,
                &format!("{key}.kappa_tilde"),
                KappaTilde::ZeroAllowed,
            )?;
            scaling.push(Scaling {
                network,
                sizes,
                kappa_tilde,
            });
        }
        Ok(scaling)
    }

    /// The `skip` entries: cases (network × κ̃) of the bench product left out.
    fn bench_skip(
        &self,
        pre: &str,
        b: &RawBench,
        nets: &BTreeMap<String, Network>,
        networks: &[String],
        kappa_tilde: &[f64],
    ) -> R<Vec<(String, f64)>> {
        let mut skip = Vec::new();
        for (i, s) in b.skip.iter().enumerate() {
            let key = format!("{pre}.skip[{i}]");
            let s = s.get_ref();
            let net = self.defined(&s.network, format!("{key}.network"), "network", nets)?;
            if !networks.contains(&net) {
                return Err(self.err(
                    s.network.span(),
                    format!("{key}.network"),
                    format!("`{net}` is not a bench case; allowed: one of {pre}.networks"),
                ));
            }
            let skipped = self.list(
                &s.kappa_tilde,
                &format!("{key}.kappa_tilde"),
                |x| kappa_tilde.contains(&x),
                &format!("values of {pre}.kappa_tilde"),
            )?;
            skip.extend(
                skipped
                    .into_iter()
                    .map(|kappa_tilde| (net.clone(), kappa_tilde)),
            );
        }
        Ok(skip)
    }
}
