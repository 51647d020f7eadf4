//! Stage `rigidity`: γ_c of one network realization in one direction at κ = 0 by the cone
//! program (`conic::critical_strain`), and the onset of extensive rigidity (`conic::onset`).
//! Its table is the row of `results/rigidity.parquet`; its file `backbone.parquet` holds the
//! dual tension of every segment at γ_c (the critical backbone; 0 on slack and pruned ones).
//! A network that never turns rigid, or a program the solver does not solve, is a row with
//! its status and no numbers; an onset fraction the task does not search (its `fractions`)
//! is a null.

use anyhow::{Result, bail};
use polars::prelude::{Column, DataFrame};

use super::network_task::{load, u64_of};
use crate::analysis::curve::rigidity::RIGID_FRACTION;
use crate::conic::{
    COUNTED_FRACTION, ConicError, ONSET_FRACTIONS, OnsetScan, Rigidity as Critical,
    critical_strain_of, reduce, rigidity_onset,
};
use crate::io::parquet::{Metadata, write_atomic};
use crate::io::schema::col;
use crate::network::graph::Network;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{RigidityParams, from_params};

pub struct Rigidity;

impl Stage for Rigidity {
    fn name(&self) -> &str {
        "rigidity"
    }

    fn version(&self) -> u32 {
        // 2: the onset at the bracket's threshold 1e-4 G_aff (gamma_c_k_threshold)
        // 3: onset_ambiguous also counts solves whose gap exceeds 1e-9 of the energy
        // 4: faer's LDLᵀ in 2D too (conic::solver::ldl_method)
        // 5: the onset search's K on polished minimizers, over every stretched cable
        5
    }

    fn tidy_table(&self) -> Option<&str> {
        Some("rigidity")
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let p: RigidityParams = from_params("rigidity", ctx.params)?;
        let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
        let direction = p.direction as f64;
        let fractions = p.fractions.as_deref().unwrap_or(&ONSET_FRACTIONS);
        if let Some(f) = fractions.iter().find(|f| !ONSET_FRACTIONS.contains(f)) {
            bail!("rigidity task: fraction {f} is not one of {ONSET_FRACTIONS:?}");
        }
        let solved = reduce(&net).and_then(|reduced| {
            let r = critical_strain_of(&net, &reduced, direction, p.ordering)?;
            let (gamma_c, g_aff) = (r.gamma_c, info.g_aff);
            let scan = rigidity_onset(&reduced, direction, gamma_c, g_aff, fractions, p.ordering);
            Ok((r, scan))
        });
        let (r, scan, note) = match solved {
            Ok((r, Ok(scan))) => (Some(r), Some(scan), String::new()),
            Ok((r, Err(e))) => (Some(r), None, format!("onset search: {e}")),
            Err(e @ (ConicError::NeverRigid { .. } | ConicError::NotSolved { .. })) => {
                (None, None, e.to_string())
            }
            Err(e) => return Err(e.into()),
        };
        write_backbone(ctx, &net, r.as_ref())?;
        let status = match &r {
            Some(r) => r.status.clone(),
            None if note.starts_with("never rigid") => "never_rigid".into(),
            None => "not_solved".into(),
        };
        let s = |n: &str, v: &str| Column::new(n.into(), [v]);
        let f = |n: &str, v: Option<f64>| Column::new(n.into(), [v]);
        let u = |n: &str, v: Option<usize>| Column::new(n.into(), [v.map(|v| v as u64)]);
        let of = |g: fn(&Critical) -> f64| r.as_ref().map(g);
        let count = |g: fn(&Critical) -> usize| r.as_ref().map(g);
        let onset = |fraction: f64| onset_at(scan.as_ref(), fractions, fraction);
        let counted = onset(COUNTED_FRACTION);
        let cols = vec![
            s(col::SET, &info.set),
            s(col::NETWORK, &info.network),
            s(col::ARCH, info.arch.as_str()),
            Column::new(col::REALIZATION.into(), [info.realization]),
            Column::new(col::DIRECTION.into(), [p.direction as i32]),
            f(col::Z, Some(info.z)),
            f(col::G_AFF, Some(info.g_aff)),
            s(col::STATUS, &status),
            f(col::GAMMA_C_TENSION, of(|r| r.gamma_c)),
            f(col::GAP_ABS, of(|r| r.gap_abs)),
            f(col::GAP_REL, of(|r| r.gap_rel)),
            Column::new(col::ITERATIONS.into(), [r.as_ref().map(|r| r.iterations)]),
            u(col::N_CABLES, count(|r| r.n_cables)),
            u(col::N_TAUT_CABLES, count(|r| r.n_taut_cables)),
            u(col::N_TAUT_SEGMENTS, count(|r| r.n_taut_segments)),
            u(col::BACKBONE_FIBERS, count(|r| r.backbone_fibers)),
            Column::new(col::N_FIBERS.into(), [u64_of(&inputs[0], col::N_FIBERS)?]),
            f(col::FORCE_RESIDUAL, of(|r| r.force_residual)),
            f(col::GAMMA_C_RIGID, counted.map(|o| o.0)),
            f(col::GAMMA_C_RIGID_LOWER, counted.map(|o| o.1)),
            f(col::GAMMA_C_RIGID_UPPER, counted.map(|o| o.2)),
            f(col::GAMMA_C_RIGID_F1PCT, onset(1e-2).map(|o| o.0)),
            f(col::GAMMA_C_RIGID_F3PCT, onset(3e-2).map(|o| o.0)),
            f(col::GAMMA_C_K_THRESHOLD, onset(RIGID_FRACTION).map(|o| o.0)),
            Column::new(col::ONSET_SOLVES.into(), [scan.as_ref().map(|s| s.solves)]),
            Column::new(
                col::ONSET_AMBIGUOUS.into(),
                [scan.as_ref().map(|s| s.ambiguous)],
            ),
            f(col::ONSET_GAP_REL, scan.as_ref().map(|s| s.max_gap_rel)),
            s(col::NOTE, &note),
        ];
        Ok(DataFrame::new(1, cols)?)
    }
}

/// (centre, lower, upper) of the onset at `fraction`, if it was searched (the scan's
/// `fractions`) and reached.
fn onset_at(scan: Option<&OnsetScan>, fractions: &[f64], fraction: f64) -> Option<(f64, f64, f64)> {
    let i = fractions.iter().position(|&f| f == fraction)?;
    let o = scan?.onsets[i]?;
    Some((o.gamma(), o.lower, o.upper))
}

/// `backbone.parquet`: segment, fiber and dual tension at γ_c (all zero without a γ_c).
fn write_backbone(ctx: &TaskCtx, net: &Network, r: Option<&Critical>) -> Result<()> {
    let n = net.segments.len();
    let tension = r.map_or(vec![0.0; n], |r| r.segment_tension.clone());
    let mut df = DataFrame::new(
        n,
        vec![
            Column::new(col::SEGMENT.into(), (0..n as u32).collect::<Vec<u32>>()),
            Column::new(
                col::FIBER.into(),
                net.segments.iter().map(|s| s.fiber).collect::<Vec<u32>>(),
            ),
            Column::new(col::TENSION.into(), tension),
        ],
    )?;
    write_atomic(
        &ctx.files.join("backbone.parquet"),
        &mut df,
        &Metadata::new(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conic::onset::ONSET_REL_WIDTH;
    use crate::network::{Arch, Target};
    use crate::pipeline::task_params::{GenerateParams, to_params};
    use crate::stages::generate::Generate;
    use polars::prelude::DataType;
    use std::path::Path;

    /// A W = 16 triangular network at z = 3.2 stored in `dir`: its generate row.
    fn network(dir: &Path) -> DataFrame {
        let p = to_params(&GenerateParams {
            set: "t".into(),
            arch: Arch::Triangular,
            size: 16.0,
            target: Target::Z(3.2),
            realization: 0,
            seed: 7,
        });
        let ctx = TaskCtx {
            name: "generate/t/r0",
            key: "g",
            params: &p,
            results: dir,
            files: dir,
            input_files: &[],
            input_stages: &[],
        };
        Generate.run(&ctx, &[]).unwrap()
    }

    fn rigidity(dir: &Path, row: &DataFrame, fractions: Option<Vec<f64>>) -> Result<DataFrame> {
        let p = to_params(&RigidityParams {
            set: "t".into(),
            realization: 0,
            direction: 1,
            fractions,
            ordering: Default::default(),
        });
        let files = dir.join("out");
        std::fs::create_dir_all(&files)?;
        let ctx = TaskCtx {
            name: "rigidity/t/r0/+1",
            key: "r",
            params: &p,
            results: dir,
            files: &files,
            input_files: &[dir.to_path_buf()],
            input_stages: &["generate"],
        };
        Rigidity.run(&ctx, std::slice::from_ref(row))
    }

    fn value(df: &DataFrame, c: &str) -> Option<f64> {
        df.column(c)
            .unwrap()
            .cast(&DataType::Float64)
            .unwrap()
            .f64()
            .unwrap()
            .get(0)
    }

    #[test]
    fn a_counted_only_task_searches_that_onset_alone_and_finds_it_as_the_full_search() {
        let dir = tempfile::tempdir().unwrap();
        let row = network(dir.path());
        let all = rigidity(dir.path(), &row, None).unwrap();
        let counted = rigidity(dir.path(), &row, Some(vec![COUNTED_FRACTION])).unwrap();
        let (a, c) = (
            value(&all, col::GAMMA_C_RIGID).expect("the full search reaches 0.1 G_aff"),
            value(&counted, col::GAMMA_C_RIGID).expect("the counted search too"),
        );
        assert!((a / c - 1.0).abs() <= 2.0 * ONSET_REL_WIDTH, "{a} {c}");
        assert_eq!(
            value(&all, col::GAMMA_C_TENSION),
            value(&counted, col::GAMMA_C_TENSION)
        );
        for other in [
            col::GAMMA_C_RIGID_F1PCT,
            col::GAMMA_C_RIGID_F3PCT,
            col::GAMMA_C_K_THRESHOLD,
        ] {
            assert!(value(&all, other).is_some(), "{other}");
            assert_eq!(value(&counted, other), None, "{other} was not searched");
        }
        // Never more solves (fewer where the fractions' onsets differ: `conic::onset`'s tests).
        let solves = |df: &DataFrame| value(df, col::ONSET_SOLVES).unwrap();
        assert!(solves(&counted) <= solves(&all));
    }

    #[test]
    fn a_fraction_that_is_not_registered_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let row = network(dir.path());
        let e = rigidity(dir.path(), &row, Some(vec![0.2])).unwrap_err();
        assert!(e.to_string().contains("fraction 0.2"), "{e}");
    }
}
