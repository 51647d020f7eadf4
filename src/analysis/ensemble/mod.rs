//! Ensemble curves: ±γ symmetrization of each realization and means with standard errors over
//! realizations (issue 5 item 2); `bootstrap`, the resampling of whole realizations.
//!
//! A single finite network has a part of τ that is odd in γ (sample anisotropy) and hides
//! −τ ∼ γ² at small strain. Shearing the same network by +γ and −γ and keeping the even part
//! of τ (and of K and the energies) and the odd part of σ removes that anisotropy exactly to
//! leading order; the remaining realization-to-realization scatter is in the standard error.

pub mod bootstrap;

use std::collections::BTreeMap;

use crate::analysis::curve::exponents::bend_fraction;
use crate::analysis::ensemble::bootstrap::MIN_REALIZATIONS_FOR_ERROR;
use crate::analysis::error::{AnalysisError, same_len};

/// One sweep of one realization in one direction. Rows of direction −1 carry the state at
/// strain −|γ| (σ then has the opposite sign); `gamma` may hold γ or |γ|, only |γ| is used.
/// Every recorded step is kept, `converged` or not.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub realization: i64,
    /// +1 or −1.
    pub direction: f64,
    pub gamma: Vec<f64>,
    pub sigma: Vec<f64>,
    pub tau: Vec<f64>,
    pub stiffness: Vec<f64>,
    pub u_stretch: Vec<f64>,
    pub u_bend: Vec<f64>,
    pub excess_length: Vec<f64>,
    /// The step's relaxation and linear response succeeded (status `converged`).
    pub converged: Vec<bool>,
    /// Inserted by recorded refinement (not a strain of the protocol's grid).
    pub inserted: Vec<bool>,
}

/// One row of `results/curves.parquet` (without the set/arch/κ̃/mode keys).
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    pub gamma: f64,
    /// Realizations resolved at this strain; with n = 1 the standard errors are 0 and mean
    /// "not estimated".
    pub n: usize,
    /// Every realization is resolved here (else the values are NaN: see `ensemble_curve`).
    pub resolved: bool,
    /// No sweep of the ensemble has this strain on its grid (recorded refinement inserted it).
    pub inserted: bool,
    pub sigma: f64,
    pub sigma_sem: f64,
    pub tau: f64,
    pub tau_sem: f64,
    pub stiffness: f64,
    pub stiffness_sem: f64,
    pub u_stretch: f64,
    pub u_bend: f64,
    /// U_b/(U_b + U_s) of the mean energies; `None` where no energy is stored.
    pub bend_fraction: Option<f64>,
    pub excess_length: f64,
    pub excess_length_sem: f64,
}

impl CurvePoint {
    /// A resolved grid point of one realization with the given σ, τ, K and no errors or
    /// energies (synthetic curves in tests and examples).
    pub fn resolved(gamma: f64, sigma: f64, tau: f64, stiffness: f64) -> Self {
        CurvePoint {
            gamma,
            n: 1,
            resolved: true,
            inserted: false,
            sigma,
            sigma_sem: 0.0,
            tau,
            tau_sem: 0.0,
            stiffness,
            stiffness_sem: 0.0,
            u_stretch: 0.0,
            u_bend: 0.0,
            bend_fraction: None,
            excess_length: 0.0,
            excess_length_sem: 0.0,
        }
    }
}

/// The mean and its standard error (sample standard deviation / √n); sem = 0 for n = 1.
pub fn mean_sem(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// A strain key that matches |γ| up to a relative 1e-9.
fn key(gamma: f64) -> i64 {
    (gamma.abs().ln() * 1e9).round() as i64
}

fn check(s: &Series) -> Result<(), AnalysisError> {
    let n = s.gamma.len();
    for (name, v) in [
        ("sigma", &s.sigma),
        ("tau", &s.tau),
        ("stiffness", &s.stiffness),
        ("u_stretch", &s.u_stretch),
        ("u_bend", &s.u_bend),
        ("excess_length", &s.excess_length),
    ] {
        same_len(name, v.len(), n)?;
    }
    same_len("converged", s.converged.len(), n)?;
    same_len("inserted", s.inserted.len(), n)?;
    if s.direction != 1.0 && s.direction != -1.0 {
        return Err(AnalysisError::Range {
            name: "direction",
            value: s.direction,
            allowed: "+1 or -1",
        });
    }
    if s.gamma.iter().any(|g| !(g.is_finite() && *g != 0.0))
        || s.gamma.windows(2).any(|w| w[1].abs() <= w[0].abs())
    {
        return Err(AnalysisError::Degenerate {
            name: "gamma",
            why: "strains must be finite, non-zero and increasing in |γ|",
        });
    }
    Ok(())
}

/// σ, τ, K, U_s, U_b, excess length of one state.
type Sample = [f64; 6];

fn sample(s: &Series, i: usize) -> Sample {
    [
        s.sigma[i],
        s.tau[i],
        s.stiffness[i],
        s.u_stretch[i],
        s.u_bend[i],
        s.excess_length[i],
    ]
}

/// Between two recorded values at fraction `t` of ln γ: log–log where both have one sign and
/// are non-zero (power laws stay exact), linear in ln γ otherwise.
fn between(a: f64, b: f64, t: f64) -> f64 {
    if a * b > 0.0 {
        a.signum() * (a.abs().ln() * (1.0 - t) + b.abs().ln() * t).exp()
    } else {
        a + t * (b - a)
    }
}

/// The state of one series at |γ| = g: a converged recorded step, or interpolated inside one
/// recorded step whose two ends converged (never across a stalled step). None outside the
/// series or next to a step that did not converge.
fn sample_at(s: &Series, g: f64) -> Option<Sample> {
    let kg = key(g);
    let j = s.gamma.partition_point(|x| key(*x) < kg);
    if j < s.gamma.len() && key(s.gamma[j]) == kg {
        return s.converged[j].then(|| sample(s, j));
    }
    if j == 0 || j == s.gamma.len() || !(s.converged[j - 1] && s.converged[j]) {
        return None;
    }
    let (a, b) = (s.gamma[j - 1].abs().ln(), s.gamma[j].abs().ln());
    let t = (g.ln() - a) / (b - a);
    let (va, vb) = (sample(s, j - 1), sample(s, j));
    Some(std::array::from_fn(|q| between(va[q], vb[q], t)))
}

/// The union of the series' |γ|, increasing, each with "inserted": no series has it on its grid.
fn union_strains(series: &[&Series]) -> Vec<(f64, bool)> {
    let mut at: BTreeMap<i64, (f64, bool)> = BTreeMap::new();
    for s in series {
        for (g, ins) in s.gamma.iter().zip(&s.inserted) {
            let e = at.entry(key(*g)).or_insert((g.abs(), true));
            e.1 &= *ins;
        }
    }
    at.into_values().collect()
}

/// A series with direction +1 from states at the given strains (None: unresolved, NaN values).
fn series_from(realization: i64, strains: &[(f64, bool)], states: &[Option<Sample>]) -> Series {
    let v = |q: usize| -> Vec<f64> {
        states
            .iter()
            .map(|x| x.map_or(f64::NAN, |x| x[q]))
            .collect()
    };
    Series {
        realization,
        direction: 1.0,
        gamma: strains.iter().map(|x| x.0).collect(),
        sigma: v(0),
        tau: v(1),
        stiffness: v(2),
        u_stretch: v(3),
        u_bend: v(4),
        excess_length: v(5),
        converged: states.iter().map(Option::is_some).collect(),
        inserted: strains.iter().map(|x| x.1).collect(),
    }
}

/// The ±γ average of one realization on the union of both sweeps' strains (each sweep's
/// value at a strain it did not record interpolated inside one of its converged steps,
/// `sample_at`): σ odd, the rest even. A strain where either sweep is unresolved is
/// unresolved (`converged` false, NaN values). The result has direction +1.
pub fn symmetrize(plus: &Series, minus: &Series) -> Result<Series, AnalysisError> {
    check(plus)?;
    check(minus)?;
    if plus.direction != 1.0 || minus.direction != -1.0 {
        return Err(AnalysisError::Range {
            name: "direction",
            value: plus.direction,
            allowed: "plus = +1 and minus = -1",
        });
    }
    let strains = union_strains(&[plus, minus]);
    let states: Vec<Option<Sample>> = strains
        .iter()
        .map(|(g, _)| {
            let (p, m) = (sample_at(plus, *g)?, sample_at(minus, *g)?);
            let mut even: Sample = std::array::from_fn(|q| 0.5 * (p[q] + m[q]));
            even[0] = 0.5 * (p[0] - m[0]);
            Some(even)
        })
        .collect();
    Ok(series_from(plus.realization, &strains, &states))
}

/// One realization's curve with direction +1: symmetrized when swept both ways; one swept only
/// by −γ contributes −σ at |γ|.
fn realization_curve(pair: (Option<&Series>, Option<&Series>)) -> Result<Series, AnalysisError> {
    match pair {
        (Some(p), Some(m)) => symmetrize(p, m),
        (Some(p), None) => Ok(p.clone()),
        (None, Some(m)) => Ok(Series {
            sigma: m.sigma.iter().map(|s| -s).collect(),
            direction: 1.0,
            ..m.clone()
        }),
        (None, None) => unreachable!("entries are created with a series"),
    }
}

fn by_realization(series: &[Series]) -> Result<Vec<Series>, AnalysisError> {
    let mut by_real: BTreeMap<i64, (Option<&Series>, Option<&Series>)> = BTreeMap::new();
    for s in series {
        check(s)?;
        let e = by_real.entry(s.realization).or_default();
        let slot = if s.direction > 0.0 {
            &mut e.0
        } else {
            &mut e.1
        };
        if slot.replace(s).is_some() {
            return Err(AnalysisError::Range {
                name: "realization",
                value: s.realization as f64,
                allowed: "one series per realization and direction",
            });
        }
    }
    by_real.into_values().map(realization_curve).collect()
}

/// Ensemble curve over realizations, on the union of every sweep's recorded strains, in
/// increasing |γ|. Each realization (±γ-symmetrized first) contributes its state at each
/// strain, recorded or interpolated inside one of its converged steps (`sample_at`); a strain
/// where any realization is unresolved is kept as unresolved (`resolved` false, NaN values,
/// n the realizations resolved there), never dropped.
pub fn ensemble_curve(series: &[Series]) -> Result<Vec<CurvePoint>, AnalysisError> {
    let reals = by_realization(series)?;
    if reals.is_empty() {
        return Err(AnalysisError::TooFew {
            name: "series",
            have: 0,
            need: 1,
        });
    }
    let strains = union_strains(&reals.iter().collect::<Vec<_>>());
    Ok(strains
        .iter()
        .map(|&(gamma, inserted)| {
            let got: Vec<Sample> = reals.iter().filter_map(|s| sample_at(s, gamma)).collect();
            point(gamma, inserted, &got, got.len() == reals.len())
        })
        .collect())
}

/// The ensemble point of the realizations' states at one strain; NaN values unless `resolved`,
/// NaN standard errors below `MIN_REALIZATIONS_FOR_ERROR` realizations.
fn point(gamma: f64, inserted: bool, got: &[Sample], resolved: bool) -> CurvePoint {
    let stat = |q: usize| -> (f64, f64) {
        if !resolved {
            return (f64::NAN, f64::NAN);
        }
        let (mean, sem) = mean_sem(&got.iter().map(|x| x[q]).collect::<Vec<f64>>());
        (
            mean,
            if got.len() >= MIN_REALIZATIONS_FOR_ERROR {
                sem
            } else {
                f64::NAN
            },
        )
    };
    let [
        (sigma, sigma_sem),
        (tau, tau_sem),
        (stiffness, stiffness_sem),
        (u_stretch, _),
        (u_bend, _),
        (excess_length, excess_length_sem),
    ] = std::array::from_fn(stat);
    CurvePoint {
        gamma,
        n: got.len(),
        resolved,
        inserted,
        sigma,
        sigma_sem,
        tau,
        tau_sem,
        stiffness,
        stiffness_sem,
        u_stretch,
        u_bend,
        bend_fraction: bend_fraction(u_bend, u_stretch),
        excess_length,
        excess_length_sem,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// σ = γ, τ = −γ² + a γ (a: the odd anisotropic part), K = 1.
    fn series(real: i64, dir: f64, a: f64) -> Series {
        let g: Vec<f64> = (1..=5).map(|i| 0.01 * i as f64).collect();
        let s: Vec<f64> = g.iter().map(|x| dir * x).collect();
        let t: Vec<f64> = g.iter().map(|x| -x * x + a * dir * x).collect();
        Series {
            realization: real,
            direction: dir,
            gamma: g.clone(),
            sigma: s,
            tau: t,
            stiffness: vec![1.0; 5],
            u_stretch: vec![0.0; 5],
            u_bend: g.iter().map(|x| x * x).collect(),
            excess_length: g.iter().map(|x| 0.1 * x * x).collect(),
            converged: vec![true; 5],
            inserted: vec![false; 5],
        }
    }

    #[test]
    fn symmetrization_removes_the_odd_part_of_tau() {
        let s = symmetrize(&series(0, 1.0, 0.6), &series(0, -1.0, 0.6)).unwrap();
        for (g, t) in s.gamma.iter().zip(&s.tau) {
            assert!((t + g * g).abs() < 1e-15);
        }
        assert!(
            s.sigma
                .iter()
                .zip(&s.gamma)
                .all(|(a, b)| (a - b).abs() < 1e-15)
        );
    }

    #[test]
    fn ensemble_means_and_standard_errors() {
        let all = [
            series(0, 1.0, 0.5),
            series(0, -1.0, 0.5),
            series(1, 1.0, -0.4),
            series(1, -1.0, -0.4),
            series(2, 1.0, 0.0),
        ];
        let c = ensemble_curve(&all).unwrap();
        assert_eq!(c.len(), 5);
        let p = &c[2];
        assert_eq!(p.n, 3);
        // realization 2 has no −γ sweep, so its odd part (here 0) stays; the mean τ is −γ².
        assert!((p.tau + 0.03f64.powi(2)).abs() < 1e-15);
        assert!(p.tau_sem.is_nan(), "3 < 5 realizations: no error");
        assert_eq!(p.bend_fraction, Some(1.0));
        let five: Vec<Series> = (0..5).map(|r| series(r, 1.0, 0.0)).collect();
        let q = &ensemble_curve(&five).unwrap()[2];
        assert_eq!(q.n, 5);
        assert!(
            q.tau_sem < 1e-15 && q.sigma_sem < 1e-15,
            "5 realizations: an error"
        );
        let (m, e) = mean_sem(&[1.0, 2.0, 3.0]);
        assert!((m - 2.0).abs() < 1e-15 && (e - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn single_realization_and_unshared_strains() {
        let mut one = series(7, 1.0, 0.3);
        let c = ensemble_curve(std::slice::from_ref(&one)).unwrap();
        assert!(
            c.iter()
                .all(|p| p.n == 1 && p.resolved && p.sigma_sem.is_nan() && p.tau.is_finite())
        );
        let mut other = series(8, 1.0, 0.3);
        other.gamma[4] = 0.07;
        other.sigma[4] = 0.07;
        other.inserted[4] = true;
        one.u_bend = vec![0.0; 5];
        let c2 = ensemble_curve(&[one, other]).unwrap();
        assert_eq!(c2.len(), 6, "the union of both realizations' strains");
        // 0.05: `other` interpolated inside its step 0.04 … 0.07 (σ = γ is exact in log–log).
        assert!(
            c2[4].resolved && !c2[4].inserted && (c2[4].sigma - 0.05).abs() < 1e-12,
            "{:?}",
            c2[4]
        );
        // 0.07: beyond `one`'s sweep, so unresolved, kept with n = 1 and NaN values.
        assert!(!c2[5].resolved && c2[5].inserted && c2[5].n == 1 && c2[5].stiffness.is_nan());
    }

    #[test]
    fn a_stalled_step_is_unresolved_and_never_interpolated_across() {
        let mut plus = series(0, 1.0, 0.0);
        plus.converged[2] = false;
        let mut minus = series(0, -1.0, 0.0);
        minus.gamma.insert(3, -0.035);
        minus.sigma.insert(3, -0.035);
        minus.tau.insert(3, -0.035f64.powi(2));
        for v in [
            &mut minus.stiffness,
            &mut minus.u_stretch,
            &mut minus.u_bend,
            &mut minus.excess_length,
        ] {
            v.insert(3, v[3]);
        }
        minus.converged.insert(3, true);
        minus.inserted.insert(3, true);
        let c = ensemble_curve(&[plus, minus]).unwrap();
        let resolved: Vec<bool> = c.iter().map(|p| p.resolved).collect();
        // 0.03 stalled on +γ; 0.035 would need +γ interpolated across it.
        assert_eq!(resolved, [true, true, false, false, true, true]);
        assert!(c[2].sigma.is_nan() && c[3].inserted && !c[4].inserted);
    }

    #[test]
    fn bad_series_are_rejected() {
        let mut s = series(0, 1.0, 0.0);
        s.tau.pop();
        assert!(matches!(
            ensemble_curve(&[s]),
            Err(AnalysisError::Length { name: "tau", .. })
        ));
        assert!(ensemble_curve(&[series(0, 1.0, 0.0), series(0, 1.0, 0.0)]).is_err());
        assert!(ensemble_curve(&[]).is_err());
    }
}
