//! Adapters between the analysis structs and the polars tables of `docs/tables.md`:
//! sweeps → per-realization `Series`, curves ↔ `CurvePoint`, and the observables, fits and
//! claims tables. Column names are exactly those of `docs/tables.md`.

use crate::io::schema::col;
use std::collections::BTreeMap;

use anyhow::{Context, Result};
use polars::prelude::{Column, DataFrame, DataType};

use crate::analysis::ensemble::{CurvePoint, Series};
use crate::analysis::scorecard::claims::ClaimRow;
use crate::network::Arch;

/// The keys of one ensemble curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveKey {
    pub set: String,
    pub arch: String,
    pub kappa_tilde: f64,
    pub mode: String,
}

type MapKey = (String, String, u64, String);

fn map_key(k: &CurveKey) -> MapKey {
    (
        k.set.clone(),
        k.arch.clone(),
        k.kappa_tilde.to_bits(),
        k.mode.clone(),
    )
}

fn f64s(df: &DataFrame, name: &str) -> Result<Vec<f64>> {
    let col = df
        .column(name)
        .with_context(|| format!("column `{name}` is missing"))?;
    let cast = col
        .cast(&DataType::Float64)
        .with_context(|| format!("column `{name}` is not numeric"))?;
    Ok(cast.f64()?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

/// A boolean column, null as false; all false where the column is absent.
fn bools_or_false(df: &DataFrame, name: &str) -> Result<Vec<bool>> {
    let Ok(col) = df.column(name) else {
        return Ok(vec![false; df.height()]);
    };
    let b = col
        .bool()
        .with_context(|| format!("column `{name}` is not a boolean column"))?;
    Ok(b.iter().map(|v| v.unwrap_or(false)).collect())
}

fn strs(df: &DataFrame, name: &str) -> Result<Vec<String>> {
    let col = df
        .column(name)
        .with_context(|| format!("column `{name}` is missing"))?;
    let s = col
        .str()
        .with_context(|| format!("column `{name}` is not a string column"))?;
    Ok(s.iter().map(|v| v.unwrap_or("").to_string()).collect())
}

/// Group `results/sweeps.parquet` rows into one `Series` per curve key, realization and
/// direction, steps ordered by `step`, every step kept with its `converged` flag (status
/// "converged"); `inserted` is false where the column is absent or null.
pub fn series_from_sweeps(df: &DataFrame) -> Result<Vec<(CurveKey, Vec<Series>)>> {
    let (set, arch, mode) = (
        strs(df, col::SET)?,
        strs(df, col::ARCH)?,
        strs(df, col::MODE)?,
    );
    let [
        kappa_tilde,
        real,
        dir,
        step,
        gamma,
        sigma,
        tau,
        stiffness,
        us,
        ub,
        ex,
    ] = [
        col::KAPPA_TILDE,
        col::REALIZATION,
        col::DIRECTION,
        col::STEP,
        col::GAMMA,
        col::SIGMA,
        col::TAU,
        col::STIFFNESS,
        col::U_STRETCH,
        col::U_BEND,
        col::EXCESS_LENGTH,
    ]
    .map(|c| f64s(df, c));
    let (kappa_tilde, real, dir, step) = (kappa_tilde?, real?, dir?, step?);
    let status = strs(df, col::STATUS)?;
    let inserted = bools_or_false(df, col::INSERTED)?;
    let (gamma, sigma, tau, stiffness, us, ub, ex) =
        (gamma?, sigma?, tau?, stiffness?, us?, ub?, ex?);
    let mut rows: BTreeMap<(MapKey, i64, i64), Vec<usize>> = BTreeMap::new();
    let mut keys: BTreeMap<MapKey, CurveKey> = BTreeMap::new();
    for i in 0..df.height() {
        let key = CurveKey {
            set: set[i].clone(),
            arch: arch[i].clone(),
            kappa_tilde: kappa_tilde[i],
            mode: mode[i].clone(),
        };
        let mk = map_key(&key);
        keys.entry(mk.clone()).or_insert(key);
        rows.entry((mk, real[i] as i64, dir[i] as i64))
            .or_default()
            .push(i);
    }
    let mut out: BTreeMap<MapKey, Vec<Series>> = BTreeMap::new();
    for ((mk, r, d), mut idx) in rows {
        idx.sort_by(|a, b| step[*a].total_cmp(&step[*b]));
        let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        out.entry(mk).or_default().push(Series {
            realization: r,
            direction: d as f64,
            gamma: pick(&gamma),
            sigma: pick(&sigma),
            tau: pick(&tau),
            stiffness: pick(&stiffness),
            u_stretch: pick(&us),
            u_bend: pick(&ub),
            excess_length: pick(&ex),
            converged: idx.iter().map(|&i| status[i] == "converged").collect(),
            inserted: idx.iter().map(|&i| inserted[i]).collect(),
        });
    }
    Ok(out
        .into_iter()
        .map(|(mk, s)| (keys[&mk].clone(), s))
        .collect())
}

/// `results/curves.parquet` from ensemble curves.
pub fn curves_frame(curves: &[(CurveKey, Vec<CurvePoint>)]) -> Result<DataFrame> {
    let rows: Vec<(&CurveKey, &CurvePoint)> = curves
        .iter()
        .flat_map(|(k, ps)| ps.iter().map(move |p| (k, p)))
        .collect();
    let s = |f: fn(&CurveKey) -> &str| {
        rows.iter()
            .map(|(k, _)| f(k).to_string())
            .collect::<Vec<String>>()
    };
    let v = |f: fn(&CurvePoint) -> f64| rows.iter().map(|(_, p)| f(p)).collect::<Vec<f64>>();
    let b = |f: fn(&CurvePoint) -> bool| rows.iter().map(|(_, p)| f(p)).collect::<Vec<bool>>();
    let cols = vec![
        Column::new(col::SET.into(), s(|k| &k.set)),
        Column::new(col::ARCH.into(), s(|k| &k.arch)),
        Column::new(
            col::KAPPA_TILDE.into(),
            rows.iter()
                .map(|(k, _)| k.kappa_tilde)
                .collect::<Vec<f64>>(),
        ),
        Column::new(col::MODE.into(), s(|k| &k.mode)),
        Column::new(col::GAMMA.into(), v(|p| p.gamma)),
        Column::new(
            col::N.into(),
            rows.iter().map(|(_, p)| p.n as u32).collect::<Vec<u32>>(),
        ),
        Column::new(col::RESOLVED.into(), b(|p| p.resolved)),
        Column::new(col::INSERTED.into(), b(|p| p.inserted)),
        Column::new(col::SIGMA.into(), v(|p| p.sigma)),
        Column::new(col::SIGMA_SEM.into(), v(|p| p.sigma_sem)),
        Column::new(col::TAU.into(), v(|p| p.tau)),
        Column::new(col::TAU_SEM.into(), v(|p| p.tau_sem)),
        Column::new(col::STIFFNESS.into(), v(|p| p.stiffness)),
        Column::new(col::STIFFNESS_SEM.into(), v(|p| p.stiffness_sem)),
        Column::new(col::U_STRETCH.into(), v(|p| p.u_stretch)),
        Column::new(col::U_BEND.into(), v(|p| p.u_bend)),
        Column::new(
            col::BEND_FRACTION.into(),
            rows.iter()
                .map(|(_, p)| p.bend_fraction)
                .collect::<Vec<Option<f64>>>(),
        ),
        Column::new(col::EXCESS_LENGTH.into(), v(|p| p.excess_length)),
        Column::new(col::EXCESS_LENGTH_SEM.into(), v(|p| p.excess_length_sem)),
    ];
    Ok(DataFrame::new(rows.len(), cols)?)
}

/// The numeric columns of `results/curves.parquet` after set, arch and mode, in table order.
pub const CURVE_VALUE_COLUMNS: [&str; 14] = [
    col::KAPPA_TILDE,
    col::GAMMA,
    col::N,
    col::SIGMA,
    col::SIGMA_SEM,
    col::TAU,
    col::TAU_SEM,
    col::STIFFNESS,
    col::STIFFNESS_SEM,
    col::U_STRETCH,
    col::U_BEND,
    col::BEND_FRACTION,
    col::EXCESS_LENGTH,
    col::EXCESS_LENGTH_SEM,
];

/// Ensemble curves back from `results/curves.parquet`, rows in table order within a key.
pub fn curves_from_frame(df: &DataFrame) -> Result<Vec<(CurveKey, Vec<CurvePoint>)>> {
    let (set, arch, mode) = (
        strs(df, col::SET)?,
        strs(df, col::ARCH)?,
        strs(df, col::MODE)?,
    );
    let resolved = bools_or_false(df, col::RESOLVED)?;
    let inserted = bools_or_false(df, col::INSERTED)?;
    if !has_column(df, col::RESOLVED) {
        anyhow::bail!("column `resolved` is missing (a curves table of curves stage version < 2)");
    }
    let c: Vec<Vec<f64>> = CURVE_VALUE_COLUMNS
        .iter()
        .map(|n| f64s(df, n))
        .collect::<Result<_>>()?;
    let mut out: BTreeMap<MapKey, (CurveKey, Vec<CurvePoint>)> = BTreeMap::new();
    for i in 0..df.height() {
        let key = CurveKey {
            set: set[i].clone(),
            arch: arch[i].clone(),
            kappa_tilde: c[0][i],
            mode: mode[i].clone(),
        };
        let bf = c[11][i];
        let p = CurvePoint {
            gamma: c[1][i],
            n: c[2][i] as usize,
            resolved: resolved[i],
            inserted: inserted[i],
            sigma: c[3][i],
            sigma_sem: c[4][i],
            tau: c[5][i],
            tau_sem: c[6][i],
            stiffness: c[7][i],
            stiffness_sem: c[8][i],
            u_stretch: c[9][i],
            u_bend: c[10][i],
            bend_fraction: bf.is_finite().then_some(bf),
            excess_length: c[12][i],
            excess_length_sem: c[13][i],
        };
        out.entry(map_key(&key))
            .or_insert_with(|| (key, Vec::new()))
            .1
            .push(p);
    }
    Ok(out.into_values().collect())
}

/// One row of `results/observables.parquet`; `None` is written as null (not measured).
/// Column meanings: docs/tables.md "observables".
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ObservableRow {
    pub set: String,
    pub arch: String,
    pub kappa_tilde: f64,
    pub mode: String,
    /// −1 for the ensemble curve.
    pub realization: i64,
    pub z: f64,
    pub l_over_lc: f64,
    pub l_c: f64,
    pub rho_tilde: f64,
    pub g: Option<f64>,
    pub g_aff: f64,
    /// γ₀ by the chained rule (crossing, ratio peak, K = 2G: `gamma_0_rule`).
    pub gamma_0: Option<f64>,
    pub gamma_0_rule: String,
    pub sigma_0: Option<f64>,
    pub tau_0: Option<f64>,
    pub stiffness_0: Option<f64>,
    /// γ₀ by the crossing |τ| = |σ| alone, and the stresses there.
    pub gamma_0_crossing: Option<f64>,
    pub sigma_0_crossing: Option<f64>,
    pub tau_0_crossing: Option<f64>,
    /// γ₀ by K = 2G alone, and the stresses and K there.
    pub gamma_0_k2g: Option<f64>,
    pub sigma_0_k2g: Option<f64>,
    pub tau_0_k2g: Option<f64>,
    pub stiffness_0_k2g: Option<f64>,
    /// The registered γ_c (docs/model.md, "Two readings of γ_c"): the median over the rigidity
    /// tasks of the onset of extensive rigidity (fixed mode), else the bracket; its standard
    /// error (≥ 5 realizations).
    pub gamma_c: Option<f64>,
    pub gamma_c_err: Option<f64>,
    /// κ = 0 sweeps with a resolved bracket, and why the others (and the rigidity tasks) are not.
    pub gamma_c_sweeps: u32,
    pub gamma_c_note: String,
    pub gamma_c_alt: Option<f64>,
    /// The first-tension γ_c (the SOCP) and the K-threshold bracket, with their errors.
    pub gamma_c_tension: Option<f64>,
    pub gamma_c_tension_err: Option<f64>,
    pub gamma_c_bracket: Option<f64>,
    pub gamma_c_bracket_err: Option<f64>,
    /// Rigidity tasks with a resolved onset of extensive rigidity.
    pub gamma_c_tasks: u32,
    /// Resolved curve points strictly inside (γ₀ by K = 2G, γ_c).
    pub window_points: Option<u32>,
    /// The largest strain up to which the curve is resolved from its first strain.
    pub resolved_to: Option<f64>,
    pub chi: Option<f64>,
    pub alpha: Option<f64>,
    pub stiffness_sigma_exponent: Option<f64>,
    pub u_b_linear: Option<f64>,
    pub u_s_linear: Option<f64>,
}

/// The optional numeric columns of `results/observables.parquet`, in table order after
/// `gamma_0_rule` (read and written through `optional_field`).
const OBSERVABLE_OPTIONAL: [&str; 24] = [
    col::GAMMA_0,
    col::SIGMA_0,
    col::TAU_0,
    col::STIFFNESS_0,
    col::GAMMA_0_CROSSING,
    col::SIGMA_0_CROSSING,
    col::TAU_0_CROSSING,
    col::GAMMA_0_K2G,
    col::SIGMA_0_K2G,
    col::TAU_0_K2G,
    col::STIFFNESS_0_K2G,
    col::GAMMA_C,
    col::GAMMA_C_ERR,
    col::GAMMA_C_ALT,
    col::GAMMA_C_TENSION,
    col::GAMMA_C_TENSION_ERR,
    col::GAMMA_C_BRACKET,
    col::GAMMA_C_BRACKET_ERR,
    col::RESOLVED_TO,
    col::CHI,
    col::ALPHA,
    col::STIFFNESS_SIGMA_EXPONENT,
    col::U_B_LINEAR,
    col::U_S_LINEAR,
];

fn optional_field<'a>(r: &'a mut ObservableRow, name: &str) -> &'a mut Option<f64> {
    match name {
        col::GAMMA_0 => &mut r.gamma_0,
        col::SIGMA_0 => &mut r.sigma_0,
        col::TAU_0 => &mut r.tau_0,
        col::STIFFNESS_0 => &mut r.stiffness_0,
        col::GAMMA_0_CROSSING => &mut r.gamma_0_crossing,
        col::SIGMA_0_CROSSING => &mut r.sigma_0_crossing,
        col::TAU_0_CROSSING => &mut r.tau_0_crossing,
        col::GAMMA_0_K2G => &mut r.gamma_0_k2g,
        col::SIGMA_0_K2G => &mut r.sigma_0_k2g,
        col::TAU_0_K2G => &mut r.tau_0_k2g,
        col::STIFFNESS_0_K2G => &mut r.stiffness_0_k2g,
        col::GAMMA_C => &mut r.gamma_c,
        col::GAMMA_C_ERR => &mut r.gamma_c_err,
        col::GAMMA_C_ALT => &mut r.gamma_c_alt,
        col::GAMMA_C_TENSION => &mut r.gamma_c_tension,
        col::GAMMA_C_TENSION_ERR => &mut r.gamma_c_tension_err,
        col::GAMMA_C_BRACKET => &mut r.gamma_c_bracket,
        col::GAMMA_C_BRACKET_ERR => &mut r.gamma_c_bracket_err,
        col::RESOLVED_TO => &mut r.resolved_to,
        col::CHI => &mut r.chi,
        col::ALPHA => &mut r.alpha,
        col::STIFFNESS_SIGMA_EXPONENT => &mut r.stiffness_sigma_exponent,
        col::U_B_LINEAR => &mut r.u_b_linear,
        col::U_S_LINEAR => &mut r.u_s_linear,
        _ => unreachable!("`{name}` is not an optional observables column"),
    }
}

/// `results/observables.parquet`.
pub fn observables_frame(rows: &[ObservableRow]) -> Result<DataFrame> {
    let s = |f: fn(&ObservableRow) -> &str| {
        rows.iter()
            .map(|r| f(r).to_string())
            .collect::<Vec<String>>()
    };
    let v = |f: fn(&ObservableRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let mut cols = vec![
        Column::new(col::SET.into(), s(|r| &r.set)),
        Column::new(col::ARCH.into(), s(|r| &r.arch)),
        Column::new(col::KAPPA_TILDE.into(), v(|r| r.kappa_tilde)),
        Column::new(col::MODE.into(), s(|r| &r.mode)),
        Column::new(
            col::REALIZATION.into(),
            rows.iter().map(|r| r.realization).collect::<Vec<i64>>(),
        ),
        Column::new(col::Z.into(), v(|r| r.z)),
        Column::new(col::L_OVER_LC.into(), v(|r| r.l_over_lc)),
        Column::new(col::L_C.into(), v(|r| r.l_c)),
        Column::new(col::RHO_TILDE.into(), v(|r| r.rho_tilde)),
        Column::new(col::G.into(), rows.iter().map(|r| r.g).collect::<Vec<_>>()),
        Column::new(col::G_AFF.into(), v(|r| r.g_aff)),
        Column::new(col::GAMMA_0_RULE.into(), s(|r| &r.gamma_0_rule)),
    ];
    for name in OBSERVABLE_OPTIONAL {
        let vals: Vec<Option<f64>> = rows
            .iter()
            .map(|r| *optional_field(&mut r.clone(), name))
            .collect();
        cols.push(Column::new(name.into(), vals));
    }
    cols.push(Column::new(
        col::GAMMA_C_SWEEPS.into(),
        rows.iter().map(|r| r.gamma_c_sweeps).collect::<Vec<u32>>(),
    ));
    cols.push(Column::new(
        col::GAMMA_C_TASKS.into(),
        rows.iter().map(|r| r.gamma_c_tasks).collect::<Vec<u32>>(),
    ));
    cols.push(Column::new(
        col::GAMMA_C_NOTE.into(),
        s(|r| &r.gamma_c_note),
    ));
    cols.push(Column::new(
        col::WINDOW_POINTS.into(),
        rows.iter()
            .map(|r| r.window_points)
            .collect::<Vec<Option<u32>>>(),
    ));
    Ok(DataFrame::new(rows.len(), cols)?)
}

/// One row of `results/fits.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct FitRow {
    pub quantity: String,
    pub scope: String,
    pub value: f64,
    pub stderr: f64,
    pub ci_low: f64,
    pub ci_high: f64,
    pub n: usize,
    pub method: String,
}

/// `results/fits.parquet`.
pub fn fits_frame(rows: &[FitRow]) -> Result<DataFrame> {
    let s = |f: fn(&FitRow) -> &str| {
        rows.iter()
            .map(|r| f(r).to_string())
            .collect::<Vec<String>>()
    };
    let v = |f: fn(&FitRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let cols = vec![
        Column::new(col::QUANTITY.into(), s(|r| &r.quantity)),
        Column::new(col::SCOPE.into(), s(|r| &r.scope)),
        Column::new(col::VALUE.into(), v(|r| r.value)),
        Column::new(col::STDERR.into(), v(|r| r.stderr)),
        Column::new(col::CI_LOW.into(), v(|r| r.ci_low)),
        Column::new(col::CI_HIGH.into(), v(|r| r.ci_high)),
        Column::new(
            col::N.into(),
            rows.iter().map(|r| r.n as u32).collect::<Vec<u32>>(),
        ),
        Column::new(col::METHOD.into(), s(|r| &r.method)),
    ];
    Ok(DataFrame::new(rows.len(), cols)?)
}

/// `results/claims.parquet`; measured and error are null when not measured.
pub fn claims_frame(rows: &[ClaimRow]) -> Result<DataFrame> {
    let s = |f: fn(&ClaimRow) -> &str| {
        rows.iter()
            .map(|r| f(r).to_string())
            .collect::<Vec<String>>()
    };
    let cols = vec![
        Column::new(col::ID.into(), s(|r| r.id)),
        Column::new(col::ROW.into(), s(|r| r.kind.as_str())),
        Column::new(col::CLAIM.into(), s(|r| r.claim)),
        Column::new(col::REFERENCE.into(), s(|r| r.reference)),
        Column::new(col::PAPER_VALUE.into(), s(|r| r.paper_value)),
        Column::new(
            col::MEASURED.into(),
            rows.iter()
                .map(|r| r.measured)
                .collect::<Vec<Option<f64>>>(),
        ),
        Column::new(
            col::ERROR.into(),
            rows.iter().map(|r| r.error).collect::<Vec<Option<f64>>>(),
        ),
        Column::new(col::TOLERANCE.into(), s(|r| &r.tolerance)),
        Column::new(col::CI_TOLERANCE.into(), s(|r| &r.ci_tolerance)),
        Column::new(col::STATUS.into(), s(|r| r.status.as_str())),
        Column::new(col::PROFILE.into(), s(|r| &r.profile)),
        Column::new(col::NOTE.into(), s(|r| &r.note)),
        Column::new(col::WHY.into(), s(|r| &r.why)),
        Column::new(col::SCOPE.into(), s(|r| &r.scope)),
        Column::new(col::ACROSS_FAMILIES.into(), s(|r| &r.across_families)),
    ];
    Ok(DataFrame::new(rows.len(), cols)?)
}

fn opt_f64s(df: &DataFrame, name: &str) -> Result<Vec<Option<f64>>> {
    let col = df
        .column(name)
        .with_context(|| format!("column `{name}` is missing"))?;
    let cast = col
        .cast(&DataType::Float64)
        .with_context(|| format!("column `{name}` is not numeric"))?;
    Ok(cast
        .f64()?
        .iter()
        .map(|v| v.filter(|x| x.is_finite()))
        .collect())
}

/// Observables rows back from `results/observables.parquet` (nulls and NaN read as `None`).
pub fn observables_from_frame(df: &DataFrame) -> Result<Vec<ObservableRow>> {
    let [set, arch, mode, rule, note] = [
        col::SET,
        col::ARCH,
        col::MODE,
        col::GAMMA_0_RULE,
        col::GAMMA_C_NOTE,
    ]
    .map(|c| strs(df, c));
    let (set, arch, mode, rule, note) = (set?, arch?, mode?, rule?, note?);
    let [kappa_tilde, real, z, llc, lc, rho, gaff, sweeps, tasks] = [
        col::KAPPA_TILDE,
        col::REALIZATION,
        col::Z,
        col::L_OVER_LC,
        col::L_C,
        col::RHO_TILDE,
        col::G_AFF,
        col::GAMMA_C_SWEEPS,
        col::GAMMA_C_TASKS,
    ]
    .map(|c| f64s(df, c));
    let (kappa_tilde, real, z, llc, lc, rho, gaff, sweeps, tasks) = (
        kappa_tilde?,
        real?,
        z?,
        llc?,
        lc?,
        rho?,
        gaff?,
        sweeps?,
        tasks?,
    );
    let g = opt_f64s(df, col::G)?;
    let window = opt_f64s(df, col::WINDOW_POINTS)?;
    let o: Vec<Vec<Option<f64>>> = OBSERVABLE_OPTIONAL
        .iter()
        .map(|n| opt_f64s(df, n))
        .collect::<Result<_>>()?;
    Ok((0..df.height())
        .map(|i| {
            let mut r = ObservableRow {
                set: set[i].clone(),
                arch: arch[i].clone(),
                kappa_tilde: kappa_tilde[i],
                mode: mode[i].clone(),
                realization: real[i] as i64,
                z: z[i],
                l_over_lc: llc[i],
                l_c: lc[i],
                rho_tilde: rho[i],
                g: g[i],
                g_aff: gaff[i],
                gamma_0_rule: rule[i].clone(),
                gamma_c_sweeps: sweeps[i] as u32,
                gamma_c_tasks: tasks[i] as u32,
                gamma_c_note: note[i].clone(),
                window_points: window[i].map(|w| w as u32),
                ..ObservableRow::default()
            };
            for (name, col) in OBSERVABLE_OPTIONAL.iter().zip(&o) {
                *optional_field(&mut r, name) = col[i];
            }
            r
        })
        .collect())
}

/// Fit rows back from `results/fits.parquet`.
pub fn fits_from_frame(df: &DataFrame) -> Result<Vec<FitRow>> {
    let (q, scope, method) = (
        strs(df, col::QUANTITY)?,
        strs(df, col::SCOPE)?,
        strs(df, col::METHOD)?,
    );
    let [value, se, lo, hi, n] =
        [col::VALUE, col::STDERR, col::CI_LOW, col::CI_HIGH, col::N].map(|c| f64s(df, c));
    let (value, se, lo, hi, n) = (value?, se?, lo?, hi?, n?);
    Ok((0..df.height())
        .map(|i| FitRow {
            quantity: q[i].clone(),
            scope: scope[i].clone(),
            value: value[i],
            stderr: se[i],
            ci_low: lo[i],
            ci_high: hi[i],
            n: n[i] as usize,
            method: method[i].clone(),
        })
        .collect())
}

/// The rows of all `tables` (same columns) in input order.
pub fn concat(tables: &[DataFrame]) -> Result<DataFrame> {
    let mut it = tables.iter();
    let mut out = it.next().context("no input tables")?.clone();
    for t in it {
        out.vstack_mut(t)
            .context("input tables have different columns")?;
    }
    Ok(out)
}

/// Whether `df` has a column `name` (stages with mixed inputs tell the tables apart this way).
pub fn has_column(df: &DataFrame, name: &str) -> bool {
    df.column(name).is_ok()
}

/// The network columns of a sweeps table (constant along a sweep), per realization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetworkColumns {
    pub z: f64,
    pub l_over_lc: f64,
    pub l_c: f64,
    pub rho_tilde: f64,
    pub g_aff: f64,
}

/// `NetworkColumns` of the first row of each realization in a sweeps table.
pub fn network_columns(df: &DataFrame) -> Result<BTreeMap<i64, NetworkColumns>> {
    let [real, z, llc, lc, rho, gaff] = [
        col::REALIZATION,
        col::Z,
        col::L_OVER_LC,
        col::L_C,
        col::RHO_TILDE,
        col::G_AFF,
    ]
    .map(|c| f64s(df, c));
    let (real, z, llc, lc, rho, gaff) = (real?, z?, llc?, lc?, rho?, gaff?);
    let mut out = BTreeMap::new();
    for i in 0..df.height() {
        out.entry(real[i] as i64).or_insert(NetworkColumns {
            z: z[i],
            l_over_lc: llc[i],
            l_c: lc[i],
            rho_tilde: rho[i],
            g_aff: gaff[i],
        });
    }
    Ok(out)
}

/// Per row of `results/networks.parquet`: its set and the fiber length over the box side
/// (`Architecture::box_side`; docs/claims.md, "Boxes too small").
pub fn fiber_box_from_frame(df: &DataFrame) -> Result<Vec<(String, f64)>> {
    let (set, arch) = (strs(df, col::SET)?, strs(df, col::ARCH)?);
    let (size, length) = (f64s(df, col::SIZE)?, f64s(df, col::FIBER_LENGTH)?);
    (0..df.height())
        .map(|i| {
            let a = Arch::from_name(&arch[i])
                .with_context(|| format!("networks table: unknown arch `{}`", arch[i]))?;
            Ok((set[i].clone(), length[i] / a.at_size(size[i]).box_side()))
        })
        .collect()
}

/// One row of `results/linear.parquet` (the columns the collapse needs).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LinearPoint {
    pub set: String,
    pub arch: String,
    pub realization: i64,
    pub kappa: f64,
    /// κ̃ of the scan (on Mikado κ differs between realizations at one κ̃: κ = κ̃ μ L²).
    pub kappa_tilde: f64,
    pub g: f64,
    pub g_aff: f64,
    pub l_c: f64,
    pub l_over_lc: f64,
    /// ρ̃, fiber length per volume in units ℓ₀^{1−d} (paper Appendix).
    pub rho_tilde: f64,
    pub z: f64,
    pub converged: bool,
}

/// `results/linear.parquet` rows.
pub fn linear_from_frame(df: &DataFrame) -> Result<Vec<LinearPoint>> {
    let (set, arch, status) = (
        strs(df, col::SET)?,
        strs(df, col::ARCH)?,
        strs(df, col::STATUS)?,
    );
    let [real, kappa, kappa_tilde, g, gaff, lc, llc, rho, z] = [
        col::REALIZATION,
        col::KAPPA,
        col::KAPPA_TILDE,
        col::G,
        col::G_AFF,
        col::L_C,
        col::L_OVER_LC,
        col::RHO_TILDE,
        col::Z,
    ]
    .map(|c| f64s(df, c));
    let (real, kappa, kappa_tilde) = (real?, kappa?, kappa_tilde?);
    let (g, gaff, lc, llc, rho, z) = (g?, gaff?, lc?, llc?, rho?, z?);
    Ok((0..df.height())
        .map(|i| LinearPoint {
            set: set[i].clone(),
            arch: arch[i].clone(),
            realization: real[i] as i64,
            kappa: kappa[i],
            kappa_tilde: kappa_tilde[i],
            g: g[i],
            g_aff: gaff[i],
            l_c: lc[i],
            l_over_lc: llc[i],
            rho_tilde: rho[i],
            z: z[i],
            converged: status[i] == "converged",
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/networks.md's paper_sizes table: fcc_z32 n = 6 4.18 / 8.49 = 0.49, fcc111_z32
    /// n = 7 4.19 over its shortest side 9.80 = 0.43, tri_z38 W = 32 28.0 / 32 = 0.88.
    #[test]
    fn fiber_box_is_the_fiber_length_over_the_box_side() {
        let df = DataFrame::new(
            3,
            vec![
                Column::new(col::SET.into(), ["fcc_z32", "fcc111_z32", "tri_z38"]),
                Column::new(col::ARCH.into(), ["fcc", "fcc111", "triangular"]),
                Column::new(col::SIZE.into(), [6.0, 7.0, 32.0]),
                Column::new(col::FIBER_LENGTH.into(), [4.18, 4.19, 28.0]),
            ],
        )
        .unwrap();
        let r: Vec<f64> = fiber_box_from_frame(&df)
            .unwrap()
            .into_iter()
            .map(|(_, r)| (r * 100.0).round() / 100.0)
            .collect();
        assert_eq!(r, [0.49, 0.43, 0.88]);
    }
}
