//! γ_c per realization, bracketed (issue 16): each recorded step of a κ = 0 sweep is floppy,
//! rigid or unresolved; rigidity is bracketed by the last floppy and the first rigid step, and
//! never interpolated. The ensemble γ_c is the median of the brackets' geometric centres.
//!
//! *Threshold.* A step is rigid when K ≥ `RIGID_FRACTION` · G_aff, G_aff the network's affine
//! modulus (μ/V) Σ ℓ n_x² n_y² (the stretching scale, μρ/8 on lattices). Measured on the paper
//! store's κ = 0 sweeps: floppy steps have |K| ≤ 6.6e-9 G_aff (Mikado; ≤ 1e-10 G_aff on lattices,
//! rounding of the linear response), and a network that turns rigid jumps to K ≥ 0.047 G_aff
//! (FCC; ≥ 0.066 on lattices, ≥ 0.13 Mikado). 1e-4 sits four decades above the first and
//! nearly three below the second, so rounding-level K is floppy and the bracket does not depend
//! on the threshold. A fraction of the sweep's own maximum K would instead move with γ_max.
//!
//! *Bisection.* The brackets are refined by the sweep itself: a protocol with a
//! `sweep::RecordRule` bisects the rigidity jump (Δln K from the K floor to ≥ 0.047 G_aff always
//! exceeds its bound) with recorded strains, on the quasi-static path, down to
//! 10^{1/(n·2^depth)} − 1 (1.2% at n = 6 per decade and depth 5). A separate bisection would
//! have to relax the same intermediate states, and its strains would not be in the table.

use std::collections::{BTreeMap, BTreeSet};

use anyhow::{Context, Result};
use polars::prelude::{DataFrame, DataType};
use thiserror::Error;

use crate::analysis::ensemble::bootstrap::MIN_REALIZATIONS_FOR_ERROR;
use crate::analysis::error::AnalysisError;
use crate::io::schema::col;

/// K ≥ RIGID_FRACTION · G_aff is rigid (see the module doc).
pub const RIGID_FRACTION: f64 = 1e-4;
/// The largest relative bracket width first_rigid/last_floppy − 1 a γ_c is reported with.
pub const BRACKET_WIDTH: f64 = 0.02;

/// One recorded step of a κ = 0 sweep: |γ|, K and whether its relaxation and linear response
/// both succeeded (status `converged`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidityStep {
    pub gamma: f64,
    pub stiffness: f64,
    pub converged: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepClass {
    Floppy,
    Rigid,
    /// Stalled, not converged, or K not finite: neither floppy nor rigid.
    Unresolved,
}

/// The class of one step; `g_aff` > 0 is the network's affine modulus.
pub fn classify(s: &RigidityStep, g_aff: f64) -> StepClass {
    if !s.converged || !s.stiffness.is_finite() {
        StepClass::Unresolved
    } else if s.stiffness >= RIGID_FRACTION * g_aff {
        StepClass::Rigid
    } else {
        StepClass::Floppy
    }
}

/// γ_c lies in (last_floppy, first_rigid].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracket {
    pub last_floppy: f64,
    pub first_rigid: f64,
}

impl Bracket {
    /// The geometric centre, the γ_c of this sweep.
    pub fn centre(&self) -> f64 {
        (self.last_floppy * self.first_rigid).sqrt()
    }

    /// first_rigid / last_floppy − 1.
    pub fn relative_width(&self) -> f64 {
        self.first_rigid / self.last_floppy - 1.0
    }
}

/// Why a sweep gives no γ_c.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum Unresolved {
    #[error("no rigid step: gamma_c lies beyond the sweep")]
    NeverRigid,
    #[error("rigid at the smallest strain: gamma_c lies below the sweep")]
    RigidAtStart,
    #[error("the step at gamma = {gamma} before the first rigid one is not converged")]
    UnresolvedStep { gamma: f64 },
    #[error("floppy again at gamma = {gamma} after the first rigid step")]
    Reentrant { gamma: f64 },
    #[error("bracket {} .. {} wider than {}", .bracket.last_floppy, .bracket.first_rigid, BRACKET_WIDTH)]
    TooWide { bracket: Bracket },
    #[error("the cone program or the onset search was not solved")]
    NotSolved,
}

/// γ_c of one sweep, or why there is none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GammaC {
    Bracket(Bracket),
    Unresolved(Unresolved),
}

/// The rigidity bracket of one κ = 0 sweep, steps in increasing |γ|. Input errors (strains
/// not positive and increasing, G_aff ≤ 0) are errors; curves that do not determine γ_c are
/// `GammaC::Unresolved`.
pub fn gamma_c_bracket(steps: &[RigidityStep], g_aff: f64) -> Result<GammaC, AnalysisError> {
    if !(g_aff > 0.0 && g_aff.is_finite()) {
        return Err(AnalysisError::Range {
            name: "g_aff",
            value: g_aff,
            allowed: "a finite number > 0",
        });
    }
    if steps
        .iter()
        .any(|s| !(s.gamma > 0.0 && s.gamma.is_finite()))
        || steps.windows(2).any(|w| w[1].gamma <= w[0].gamma)
    {
        return Err(AnalysisError::Degenerate {
            name: "gamma",
            why: "strains must be positive and strictly increasing",
        });
    }
    let class: Vec<StepClass> = steps.iter().map(|s| classify(s, g_aff)).collect();
    let unresolved = |u| Ok(GammaC::Unresolved(u));
    let Some(i) = class.iter().position(|c| *c == StepClass::Rigid) else {
        return unresolved(Unresolved::NeverRigid);
    };
    if i == 0 {
        return unresolved(Unresolved::RigidAtStart);
    }
    if class[i - 1] != StepClass::Floppy {
        let gamma = steps[i - 1].gamma;
        return unresolved(Unresolved::UnresolvedStep { gamma });
    }
    if let Some(j) = (i..steps.len()).find(|&j| class[j] == StepClass::Floppy) {
        let gamma = steps[j].gamma;
        return unresolved(Unresolved::Reentrant { gamma });
    }
    let bracket = Bracket {
        last_floppy: steps[i - 1].gamma,
        first_rigid: steps[i].gamma,
    };
    if bracket.relative_width() > BRACKET_WIDTH {
        return unresolved(Unresolved::TooWide { bracket });
    }
    Ok(GammaC::Bracket(bracket))
}

/// The ensemble γ_c.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnsembleGammaC {
    /// Median over the sweeps of the bracket centres.
    pub gamma_c: f64,
    /// Standard error of the median from the scatter of the centres, 1.2533 · 1.4826 MAD/√n
    /// with n the number of realizations; None with fewer than `MIN_REALIZATIONS_FOR_ERROR`.
    pub error: Option<f64>,
    pub resolved: usize,
    /// Sweeps that are rigid before or floppy beyond the sweep (`RigidAtStart`, `NeverRigid`).
    pub censored: usize,
    /// Sweeps left out for another reason (unresolved step, re-entrant, bracket too wide).
    pub left_out: usize,
}

/// The median γ_c of sweeps `(realization, γ_c)` (±γ of one realization are two sweeps).
/// A censored sweep counts as γ_c = 0 (`RigidAtStart`) or ∞ (`NeverRigid`): it moves the
/// median, as it should. None when the median is not a resolved centre (e.g. most sweeps never
/// turn rigid) or nothing is resolved.
pub fn ensemble_gamma_c(sweeps: &[(i64, GammaC)]) -> Option<EnsembleGammaC> {
    let mut values = Vec::new();
    let (mut censored, mut left_out) = (0, 0);
    let mut realizations = BTreeSet::new();
    for (r, g) in sweeps {
        match g {
            GammaC::Bracket(b) => {
                values.push(b.centre());
                realizations.insert(*r);
            }
            GammaC::Unresolved(Unresolved::RigidAtStart) => values.push(0.0),
            GammaC::Unresolved(Unresolved::NeverRigid) => values.push(f64::INFINITY),
            GammaC::Unresolved(_) => left_out += 1,
        }
        censored += matches!(
            g,
            GammaC::Unresolved(Unresolved::RigidAtStart | Unresolved::NeverRigid)
        ) as usize;
    }
    let gamma_c = median(&values).filter(|m| *m > 0.0 && m.is_finite())?;
    let centres: Vec<f64> = sweeps
        .iter()
        .filter_map(|(_, g)| match g {
            GammaC::Bracket(b) => Some(b.centre()),
            GammaC::Unresolved(_) => None,
        })
        .collect();
    let n = realizations.len();
    let error = (n >= MIN_REALIZATIONS_FOR_ERROR).then(|| {
        let m = median(&centres).expect("n ≥ 5 centres");
        let dev: Vec<f64> = centres.iter().map(|c| (c - m).abs()).collect();
        1.2533 * 1.4826 * median_deviation(&dev).expect("n ≥ 5 deviations") / (n as f64).sqrt()
    });
    Some(EnsembleGammaC {
        gamma_c,
        error,
        resolved: centres.len(),
        censored,
        left_out,
    })
}

/// The two middle values of `values` sorted (the same value twice for an odd count).
fn middle(values: &[f64]) -> Option<(f64, f64)> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (n > 0).then(|| (v[(n - 1) / 2], v[n / 2]))
}

/// The median strain: the geometric mean of the middle two, NaN when that pair straddles a
/// censored value (0 or ∞).
fn median(values: &[f64]) -> Option<f64> {
    middle(values).map(|(a, b)| match (a, b) {
        _ if a == b => a,
        _ if a == 0.0 || b.is_infinite() => f64::NAN,
        _ => (a * b).sqrt(),
    })
}

/// The median of absolute deviations: the arithmetic mean of the middle two.
fn median_deviation(values: &[f64]) -> Option<f64> {
    middle(values).map(|(a, b)| 0.5 * (a + b))
}

/// The rigidity brackets of a κ = 0 sweeps table (`results/sweeps.parquet` columns
/// realization, direction, step, gamma, stiffness, status, g_aff): one `(realization, γ_c)` per
/// realization and direction, every step used whatever its status.
pub fn brackets_from_sweeps(df: &DataFrame) -> Result<Vec<(i64, GammaC)>> {
    let floats = |name: &str| -> Result<Vec<f64>> {
        let c = df
            .column(name)
            .with_context(|| format!("column `{name}` is missing"))?;
        let c = c.cast(&DataType::Float64)?;
        Ok(c.f64()?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    };
    let [real, dir, step, gamma, stiffness, g_aff] = [
        col::REALIZATION,
        col::DIRECTION,
        col::STEP,
        col::GAMMA,
        col::STIFFNESS,
        col::G_AFF,
    ]
    .map(floats);
    let (real, dir, step, gamma, stiffness, g_aff) =
        (real?, dir?, step?, gamma?, stiffness?, g_aff?);
    let status = df
        .column(col::STATUS)
        .context("column `status` is missing")?;
    let status = status
        .str()
        .context("column `status` is not a string column")?;
    let mut sweeps: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for i in 0..df.height() {
        sweeps
            .entry((real[i] as i64, dir[i] as i64))
            .or_default()
            .push(i);
    }
    sweeps
        .into_iter()
        .map(|((r, d), mut rows)| {
            rows.sort_by(|a, b| step[*a].total_cmp(&step[*b]));
            let steps: Vec<RigidityStep> = rows
                .iter()
                .map(|&i| RigidityStep {
                    gamma: gamma[i].abs(),
                    stiffness: stiffness[i],
                    converged: status.get(i) == Some("converged"),
                })
                .collect();
            let g = gamma_c_bracket(&steps, g_aff[rows[0]])
                .with_context(|| format!("realization {r}, direction {d}"))?;
            Ok((r, g))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A κ = 0 curve on `gammas`: K at rounding level (±1e-12) below γ_c, 0.1 above.
    fn jump(gammas: &[f64], gc: f64) -> Vec<RigidityStep> {
        gammas
            .iter()
            .enumerate()
            .map(|(i, &gamma)| RigidityStep {
                gamma,
                stiffness: if gamma >= gc {
                    0.1
                } else {
                    1e-12 * (-1f64).powi(i as i32)
                },
                converged: true,
            })
            .collect()
    }

    fn fine_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
            .collect()
    }

    #[test]
    fn a_resolved_jump_is_bracketed_not_interpolated() {
        let g = fine_grid(0.1, 0.2, 70); // ratio 1.0101 per step
        let GammaC::Bracket(b) = gamma_c_bracket(&jump(&g, 0.143), 1.0).unwrap() else {
            panic!("unresolved");
        };
        assert!(b.last_floppy < 0.143 && b.first_rigid >= 0.143, "{b:?}");
        assert!(b.relative_width() <= BRACKET_WIDTH);
        assert!((b.centre() / 0.143 - 1.0).abs() < 0.011);
    }

    #[test]
    fn a_dropped_step_inside_the_bracket_is_unresolved() {
        let g = fine_grid(0.1, 0.2, 70);
        let mut steps = jump(&g, 0.143);
        let i = steps.iter().position(|s| s.stiffness == 0.1).unwrap();
        steps[i - 1].converged = false;
        let got = gamma_c_bracket(&steps, 1.0).unwrap();
        let gamma = steps[i - 1].gamma;
        assert_eq!(
            got,
            GammaC::Unresolved(Unresolved::UnresolvedStep { gamma })
        );
        // A step left out of the table altogether widens the bracket past 2%.
        let mut steps = jump(&g, 0.143);
        steps.drain(i - 2..i);
        let got = gamma_c_bracket(&steps, 1.0).unwrap();
        assert!(
            matches!(got, GammaC::Unresolved(Unresolved::TooWide { .. })),
            "{got:?}"
        );
        // A NaN K (a refused response) is unresolved too.
        let mut steps = jump(&g, 0.143);
        steps[i - 1].stiffness = f64::NAN;
        assert!(matches!(
            gamma_c_bracket(&steps, 1.0).unwrap(),
            GammaC::Unresolved(Unresolved::UnresolvedStep { .. })
        ));
    }

    #[test]
    fn rounding_level_stiffness_is_floppy_never_rigid() {
        // The Mikado case: |K| ≤ 1e-10 everywhere, never rigid, whatever the largest K.
        let g = fine_grid(0.01, 1.0, 13);
        let steps: Vec<RigidityStep> = g
            .iter()
            .map(|&gamma| RigidityStep {
                gamma,
                stiffness: -7.8e-11 * gamma,
                converged: true,
            })
            .collect();
        let got = gamma_c_bracket(&steps, 1.63).unwrap();
        assert_eq!(got, GammaC::Unresolved(Unresolved::NeverRigid));
        assert!(steps.iter().all(|s| classify(s, 1.63) == StepClass::Floppy));
        // Rigidity counts against G_aff, not against the sweep's own maximum.
        let tiny = RigidityStep {
            gamma: 0.1,
            stiffness: 1e-6,
            converged: true,
        };
        assert_eq!(classify(&tiny, 1.0), StepClass::Floppy);
    }

    #[test]
    fn rigid_at_start_reentrant_and_coarse_jumps_are_unresolved() {
        let g = fine_grid(0.1, 0.2, 70);
        let u = |steps: &[RigidityStep]| match gamma_c_bracket(steps, 1.0).unwrap() {
            GammaC::Unresolved(u) => u,
            GammaC::Bracket(b) => panic!("{b:?}"),
        };
        assert_eq!(u(&jump(&g, 0.05)), Unresolved::RigidAtStart);
        let mut steps = jump(&g, 0.143);
        steps[60].stiffness = 0.0;
        assert_eq!(u(&steps), Unresolved::Reentrant { gamma: g[60] });
        let coarse = fine_grid(1e-3, 1.0, 19); // 6 per decade
        assert!(matches!(
            u(&jump(&coarse, 0.143)),
            Unresolved::TooWide { .. }
        ));
        assert!(gamma_c_bracket(&jump(&g, 0.143), 0.0).is_err());
        assert!(gamma_c_bracket(&jump(&[0.2, 0.1], 0.15), 1.0).is_err());
    }

    fn bracket(c: f64) -> GammaC {
        GammaC::Bracket(Bracket {
            last_floppy: c / 1.005,
            first_rigid: c * 1.005,
        })
    }

    #[test]
    fn ensemble_median_and_its_error() {
        let four: Vec<(i64, GammaC)> = [0.10, 0.12, 0.13, 0.30]
            .iter()
            .enumerate()
            .map(|(r, &c)| (r as i64, bracket(c)))
            .collect();
        let e = ensemble_gamma_c(&four).unwrap();
        assert!((e.gamma_c - (0.12f64 * 0.13).sqrt()).abs() < 1e-12);
        assert_eq!(e.error, None, "four realizations give no error");
        let five: Vec<(i64, GammaC)> = [0.10, 0.12, 0.13, 0.14, 0.30]
            .iter()
            .enumerate()
            .map(|(r, &c)| (r as i64, bracket(c)))
            .collect();
        let e = ensemble_gamma_c(&five).unwrap();
        assert!((e.gamma_c - 0.13).abs() < 1e-12);
        // MAD of the centres = 0.01 (deviations 0.03, 0.01, 0, 0.01, 0.17).
        let want = 1.2533 * 1.4826 * 0.01 / 5f64.sqrt();
        assert!((e.error.unwrap() - want).abs() < 1e-9, "{:?}", e.error);
        // ±γ of one realization are two sweeps but one realization: no error.
        let one: Vec<(i64, GammaC)> = five.iter().map(|(_, g)| (0, *g)).collect();
        assert_eq!(ensemble_gamma_c(&one).unwrap().error, None);
    }

    #[test]
    fn censored_sweeps_move_the_median_and_unresolved_ones_are_left_out() {
        let never = GammaC::Unresolved(Unresolved::NeverRigid);
        let stalled = GammaC::Unresolved(Unresolved::UnresolvedStep { gamma: 0.1 });
        // Three of four never rigid (the Mikado case): no γ_c, not the fourth's value.
        let mostly_floppy = [(0, bracket(0.05)), (1, never), (2, never), (3, never)];
        assert_eq!(ensemble_gamma_c(&mostly_floppy), None);
        let e = ensemble_gamma_c(&[(0, bracket(0.1)), (1, bracket(0.2)), (2, never)]).unwrap();
        assert!((e.gamma_c - 0.2).abs() < 1e-12);
        assert_eq!((e.resolved, e.censored, e.left_out), (2, 1, 0));
        let e = ensemble_gamma_c(&[(0, bracket(0.1)), (1, stalled)]).unwrap();
        assert!((e.gamma_c - 0.1).abs() < 1e-12);
        assert_eq!((e.resolved, e.censored, e.left_out), (1, 0, 1));
        assert_eq!(ensemble_gamma_c(&[(0, stalled)]), None);
    }
}
