//! Stage `sweep`: one quasi-static shear sweep of one network under one protocol at one κ̃
//! and one shear direction (issue 3/5). The table is deterministic (same rows for any `-j`
//! and any machine); the per-step wall times, which are not, go to the task's `timing.parquet`
//! file instead.

use crate::io::schema::col;
use anyhow::{Result, bail};
use polars::prelude::{Column, DataFrame};

use super::network_task::{NetworkInfo, load, u64_of};
use crate::analysis::curve::conic_readings::conic_readings;
use crate::analysis::curve::rigidity::{GammaC, brackets_from_sweeps};
use crate::analysis::frames::concat;
use crate::io::parquet::{Metadata, write_atomic};
use crate::mechanics::Material;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{SweepParams, from_params};
use crate::sweep::{
    RecordRule, SweepProtocol, WindowRule, conic_path, rows_to_dataframe, run_sweep,
    run_sweep_with_limit, timing::timing_to_dataframe,
};

pub struct Sweep;

/// The sweep protocol of a task's parameters, with κ from κ̃ for this network.
fn protocol_of(p: &SweepParams, info: &NetworkInfo, seed: u64) -> Result<SweepProtocol> {
    let material = Material::new(1.0, info.arch.kappa(p.kappa_tilde, info.l_c))?;
    let mut pr = SweepProtocol::new(material, p.grid.steps());
    pr.direction = p.direction as f64;
    pr.mode = p.mode;
    pr.eps0 = p.eps0;
    pr.solver = p.solver;
    pr.ordering = p.ordering;
    pr.tol = p.tol;
    pr.max_iter = p.max_iter as usize;
    pr.refine = p.refine;
    pr.record_refine = p.record_refine.then(RecordRule::default);
    pr.seed = seed;
    Ok(pr)
}

/// The window rule from the family's rigidity tasks (`stage` "rigidity": up to the largest
/// upper end of their onsets of extensive rigidity, the registered γ_c) or κ = 0 sweeps (up to
/// the largest first-rigid strain of their resolved brackets, `analysis::curve::rigidity`); None when
/// none resolves (γ_c is then unresolved and no window claim can use the curve).
fn window_of(floppy: &[DataFrame], stage: &str) -> Result<Option<WindowRule>> {
    if floppy.is_empty() {
        bail!("a sweep with `window` needs the family's rigidity tasks or κ = 0 sweeps as inputs");
    }
    let all = concat(floppy)?;
    let brackets = match stage {
        "rigidity" => conic_readings(&all)?.rigid,
        _ => brackets_from_sweeps(&all)?,
    };
    let end = brackets
        .iter()
        .filter_map(|(_, g)| match g {
            GammaC::Bracket(b) => Some(b.first_rigid),
            GammaC::Unresolved(_) => None,
        })
        .reduce(f64::max);
    Ok(end.map(WindowRule::up_to))
}

/// The κ = 0 path by the cone program, on the protocol's grid (`sweep::conic_path`).
fn conic_kappa0(
    net: &crate::network::graph::Network,
    p: &SweepParams,
    pr: &SweepProtocol,
) -> Result<Vec<crate::sweep::SweepRow>> {
    if p.kappa_tilde != 0.0 || pr.mode != crate::sweep::Mode::Fixed {
        bail!(
            "`conic` sweeps are κ = 0 with fixed normal strain; got κ̃ = {} and mode {}",
            p.kappa_tilde,
            pr.mode.as_str()
        );
    }
    let how = (pr.direction, pr.material.mu);
    Ok(conic_path(net, &p.grid.steps(), how, p.ordering)?)
}

/// A κ̃ > 0 sweep with the κ̃ → 0 limit from `from` γ_c on (`sweep::limit`), for the κ̃ it is
/// registered for only.
fn limited(
    net: &crate::network::graph::Network,
    p: &SweepParams,
    pr: &SweepProtocol,
    from: f64,
) -> Result<Vec<crate::sweep::SweepRow>> {
    let max = crate::sweep::limit::MAX_KAPPA_TILDE;
    if !(p.kappa_tilde > 0.0 && p.kappa_tilde <= max) {
        bail!(
            "`kappa0_limit` is registered for 0 < κ̃ ≤ {max}; got κ̃ = {}",
            p.kappa_tilde
        );
    }
    run_sweep_with_limit(net, pr, from)
}

impl Stage for Sweep {
    fn name(&self) -> &str {
        "sweep"
    }

    fn version(&self) -> u32 {
        // 3: a task without `window` runs exactly as before (its key is unchanged).
        // 4: K stored as `stiffness` (was `k`).
        // 5: newton-pd goes on as primal Newton where it stagnates (minimize::newton).
        // 6: attempts from a floppy state are probes with an iteration cap (sweep::record).
        // 7: METIS calls serialized (linalg::metis): under `-j 2` concurrent orderings raced on
        //    METIS's global random generator, so a v6 entry's bits could depend on timing.
        // (`conic`, `window` from rigidity tasks: new parameters and inputs, no version step;
        //  the cone path is versioned in `conic`, sweep::conic_path::VERSION.)
        7
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("sweeps")
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
        let seed = u64_of(&inputs[0], col::SEED)?;
        let p: SweepParams = from_params("sweep", ctx.params)?;
        let mut pr = protocol_of(&p, &info, seed)?;
        if p.window {
            let stage = ctx.input_stages.get(1).copied().unwrap_or("sweep");
            pr.window = window_of(&inputs[1..], stage)?;
        }
        let rows = match (p.conic, p.kappa0_limit) {
            (0, 0.0) => run_sweep(&net, &pr, &mut |_, _| {})?,
            (0, from) => limited(&net, &p, &pr, from)?,
            _ => conic_kappa0(&net, &p, &pr)?,
        };
        let mut df = rows_to_dataframe(&rows, &pr)?;
        let mut timing = timing_to_dataframe(&rows)?;
        write_atomic(
            &ctx.files.join("timing.parquet"),
            &mut timing,
            &Metadata::new(),
        )?;
        df.drop_in_place(col::WALL_TIME_S)?;
        let n = df.height();
        let s = |name: &str, v: &str| Column::new(name.into(), vec![v; n]);
        let f = |name: &str, v: f64| Column::new(name.into(), vec![v; n]);
        let descriptors = vec![
            s(col::SET, &info.set),
            s(col::NETWORK, &info.network),
            s(col::ARCH, info.arch.as_str()),
            Column::new(col::REALIZATION.into(), vec![info.realization; n]),
            f(col::Z, info.z),
            f(col::L_OVER_LC, info.l_over_lc),
            f(col::L_C, info.l_c),
            f(col::RHO_TILDE, info.rho_tilde),
            f(col::G_AFF, info.g_aff),
            f(col::KAPPA_TILDE, p.kappa_tilde),
        ];
        let mut cols = descriptors;
        cols.extend(df.columns().iter().cloned());
        Ok(DataFrame::new(n, cols)?)
    }
}
