//! Ensemble curves: ±γ symmetrization of each realization and means with standard errors over
//! realizations (issue 5 item 2).
//!
//! A single finite network has a part of τ that is odd in γ (sample anisotropy) and hides
//! −τ ∼ γ² at small strain. Shearing the same network by +γ and −γ and keeping the even part
//! of τ (and of K and the energies) and the odd part of σ removes that anisotropy exactly to
//! leading order; the remaining realization-to-realization scatter is in the standard error.

use std::collections::BTreeMap;

use super::error::{AnalysisError, same_len};
use super::exponents::bend_fraction;

/// One sweep of one realization in one direction. Rows of direction −1 carry the state at
/// strain −|γ| (σ then has the opposite sign); `gamma` may hold γ or |γ|, only |γ| is used.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub realization: i64,
    /// +1 or −1.
    pub direction: f64,
    pub gamma: Vec<f64>,
    pub sigma: Vec<f64>,
    pub tau: Vec<f64>,
    pub k: Vec<f64>,
    pub u_stretch: Vec<f64>,
    pub u_bend: Vec<f64>,
    pub excess_length: Vec<f64>,
}

/// One row of `results/curves.parquet` (without the set/arch/κ̃/mode keys).
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    pub gamma: f64,
    /// Realizations averaged; with n = 1 the standard errors are 0 and mean "not estimated".
    pub n: usize,
    pub sigma: f64,
    pub sigma_sem: f64,
    pub tau: f64,
    pub tau_sem: f64,
    pub k: f64,
    pub k_sem: f64,
    pub u_stretch: f64,
    pub u_bend: f64,
    /// U_b/(U_b + U_s) of the mean energies; `None` where no energy is stored.
    pub bend_fraction: Option<f64>,
    pub excess_length: f64,
    pub excess_length_sem: f64,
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
        ("k", &s.k),
        ("u_stretch", &s.u_stretch),
        ("u_bend", &s.u_bend),
        ("excess_length", &s.excess_length),
    ] {
        same_len(name, v.len(), n)?;
    }
    if s.direction != 1.0 && s.direction != -1.0 {
        return Err(AnalysisError::Range {
            name: "direction",
            value: s.direction,
            allowed: "+1 or -1",
        });
    }
    if s.gamma.iter().any(|g| !(g.is_finite() && *g != 0.0)) {
        return Err(AnalysisError::Degenerate {
            name: "gamma",
            why: "strains must be finite and non-zero",
        });
    }
    Ok(())
}

/// The ±γ average of one realization on the strains both sweeps share: σ odd, the rest even.
/// The result has direction +1.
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
    let at: BTreeMap<i64, usize> = minus
        .gamma
        .iter()
        .enumerate()
        .map(|(i, g)| (key(*g), i))
        .collect();
    let mut out = Series {
        realization: plus.realization,
        direction: 1.0,
        gamma: vec![],
        sigma: vec![],
        tau: vec![],
        k: vec![],
        u_stretch: vec![],
        u_bend: vec![],
        excess_length: vec![],
    };
    for (i, g) in plus.gamma.iter().enumerate() {
        let Some(&j) = at.get(&key(*g)) else { continue };
        let even = |a: &[f64], b: &[f64]| 0.5 * (a[i] + b[j]);
        out.gamma.push(g.abs());
        out.sigma.push(0.5 * (plus.sigma[i] - minus.sigma[j]));
        out.tau.push(even(&plus.tau, &minus.tau));
        out.k.push(even(&plus.k, &minus.k));
        out.u_stretch.push(even(&plus.u_stretch, &minus.u_stretch));
        out.u_bend.push(even(&plus.u_bend, &minus.u_bend));
        out.excess_length
            .push(even(&plus.excess_length, &minus.excess_length));
    }
    Ok(out)
}

/// Ensemble curve over realizations: each realization swept both ways is symmetrized first;
/// one swept only by −γ contributes −σ at |γ|. Only strains present in every realization are
/// kept (an adaptively refined step of one realization alone would make n jump along the
/// curve). Rows are in increasing |γ|.
pub fn ensemble_curve(series: &[Series]) -> Result<Vec<CurvePoint>, AnalysisError> {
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
    let reals: Vec<Series> = by_real
        .values()
        .map(|pair| match pair {
            (Some(p), Some(m)) => symmetrize(p, m),
            (Some(p), None) => Ok((*p).clone()),
            (None, Some(m)) => Ok(Series {
                sigma: m.sigma.iter().map(|s| -s).collect(),
                direction: 1.0,
                ..(*m).clone()
            }),
            (None, None) => unreachable!("entries are created with a series"),
        })
        .collect::<Result<_, _>>()?;
    if reals.is_empty() {
        return Err(AnalysisError::TooFew {
            name: "series",
            have: 0,
            need: 1,
        });
    }
    let index: Vec<BTreeMap<i64, usize>> = reals
        .iter()
        .map(|s| {
            s.gamma
                .iter()
                .enumerate()
                .map(|(i, g)| (key(*g), i))
                .collect()
        })
        .collect();
    let mut rows = Vec::new();
    for (kk, &i0) in &index[0] {
        let Some(idx) = index
            .iter()
            .map(|m| m.get(kk).copied())
            .collect::<Option<Vec<usize>>>()
        else {
            continue;
        };
        let col = |f: fn(&Series) -> &Vec<f64>| -> Vec<f64> {
            reals.iter().zip(&idx).map(|(s, &i)| f(s)[i]).collect()
        };
        let (sigma, sigma_sem) = mean_sem(&col(|s| &s.sigma));
        let (tau, tau_sem) = mean_sem(&col(|s| &s.tau));
        let (k, k_sem) = mean_sem(&col(|s| &s.k));
        let (u_stretch, _) = mean_sem(&col(|s| &s.u_stretch));
        let (u_bend, _) = mean_sem(&col(|s| &s.u_bend));
        let (excess_length, excess_length_sem) = mean_sem(&col(|s| &s.excess_length));
        rows.push(CurvePoint {
            gamma: reals[0].gamma[i0].abs(),
            n: reals.len(),
            sigma,
            sigma_sem,
            tau,
            tau_sem,
            k,
            k_sem,
            u_stretch,
            u_bend,
            bend_fraction: bend_fraction(u_bend, u_stretch),
            excess_length,
            excess_length_sem,
        });
    }
    Ok(rows)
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
            k: vec![1.0; 5],
            u_stretch: vec![0.0; 5],
            u_bend: g.iter().map(|x| x * x).collect(),
            excess_length: g.iter().map(|x| 0.1 * x * x).collect(),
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
        assert!((p.tau + 0.03f64.powi(2)).abs() < 1e-15 && p.tau_sem < 1e-15);
        assert_eq!(p.bend_fraction, Some(1.0));
        let (m, e) = mean_sem(&[1.0, 2.0, 3.0]);
        assert!((m - 2.0).abs() < 1e-15 && (e - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn single_realization_and_unshared_strains() {
        let mut one = series(7, 1.0, 0.3);
        let c = ensemble_curve(std::slice::from_ref(&one)).unwrap();
        assert!(
            c.iter()
                .all(|p| p.n == 1 && p.sigma_sem == 0.0 && p.tau.is_finite())
        );
        let mut other = series(8, 1.0, 0.3);
        other.gamma[4] = 0.07;
        one.u_bend = vec![0.0; 5];
        let c2 = ensemble_curve(&[one, other]).unwrap();
        assert_eq!(
            c2.len(),
            4,
            "a strain missing from one realization is dropped"
        );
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
