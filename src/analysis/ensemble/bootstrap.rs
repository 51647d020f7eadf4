//! Bootstrap over realizations: resample whole realizations with replacement, seeded, so that
//! every fitted quantity gets a standard error and a 95% percentile interval that are the
//! same bit for bit for the same seed.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::analysis::error::AnalysisError;

/// An error over realizations (a standard error, a bootstrap, a percentile interval) is
/// reported only from at least this many independent realizations; below, none.
pub const MIN_REALIZATIONS_FOR_ERROR: usize = 5;

/// A statistic with its bootstrap uncertainty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The statistic on the full sample.
    pub value: f64,
    /// Standard deviation of the resampled statistics (0 with a single realization: then
    /// there is no scatter to resample and the error is not estimated; `n_groups` says so).
    pub stderr: f64,
    /// 2.5% and 97.5% percentiles of the resampled statistics.
    pub ci_low: f64,
    pub ci_high: f64,
    /// Resamples on which the statistic was defined.
    pub n_resamples: usize,
    /// Realizations in the sample.
    pub n_groups: usize,
}

/// Bootstrap `stat` over `n_groups` realizations. `stat` receives realization indices (the
/// full sample 0..n_groups first, then `resamples` draws with replacement) and returns `None`
/// where the statistic is not defined; such draws are skipped and counted out. A draw repeats
/// indices: a statistic that keys its data on realization ids must relabel the copies (see
/// `tests/analysis_ensemble_chain.rs`).
pub fn bootstrap<F>(
    n_groups: usize,
    resamples: usize,
    seed: u64,
    stat: F,
) -> Result<Estimate, AnalysisError>
where
    F: Fn(&[usize]) -> Option<f64>,
{
    let mut e = bootstrap_many(n_groups, resamples, seed, 1, |idx| {
        stat(idx).map(|v| vec![v])
    })?;
    Ok(e.remove(0))
}

/// As `bootstrap`, for `k` statistics computed together on each draw (one fit, several
/// parameters); a draw counts only where all `k` are defined and finite.
pub fn bootstrap_many<F>(
    n_groups: usize,
    resamples: usize,
    seed: u64,
    k: usize,
    stat: F,
) -> Result<Vec<Estimate>, AnalysisError>
where
    F: Fn(&[usize]) -> Option<Vec<f64>>,
{
    if n_groups == 0 {
        return Err(AnalysisError::TooFew {
            name: "realizations",
            have: 0,
            need: 1,
        });
    }
    if resamples < 2 {
        return Err(AnalysisError::Range {
            name: "resamples",
            value: resamples as f64,
            allowed: ">= 2",
        });
    }
    let defined =
        |v: Option<Vec<f64>>| v.filter(|v| v.len() == k && v.iter().all(|x| x.is_finite()));
    let all: Vec<usize> = (0..n_groups).collect();
    let values = defined(stat(&all)).ok_or(AnalysisError::Degenerate {
        name: "statistic",
        why: "not defined on the full sample",
    })?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draws: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); k];
    let mut pick = vec![0usize; n_groups];
    for _ in 0..resamples {
        for p in pick.iter_mut() {
            *p = rng.random_range(0..n_groups);
        }
        pick.sort_unstable();
        if let Some(v) = defined(stat(&pick)) {
            draws.iter_mut().zip(v).for_each(|(d, x)| d.push(x));
        }
    }
    if draws[0].len() < 2 {
        return Err(AnalysisError::TooFew {
            name: "defined bootstrap resamples",
            have: draws[0].len(),
            need: 2,
        });
    }
    Ok(values
        .into_iter()
        .zip(draws)
        .map(|(value, mut d)| {
            let m = d.iter().sum::<f64>() / d.len() as f64;
            let stderr =
                (d.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (d.len() - 1) as f64).sqrt();
            d.sort_by(f64::total_cmp);
            Estimate {
                value,
                stderr,
                ci_low: quantile(&d, 0.025),
                ci_high: quantile(&d, 0.975),
                n_resamples: d.len(),
                n_groups,
            }
        })
        .collect())
}

/// Linear-interpolated quantile of sorted data.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, t) = (pos.floor() as usize, pos.fract());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - t) + sorted[i + 1] * t
    } else {
        sorted[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mean_of(data: &[f64]) -> impl Fn(&[usize]) -> Option<f64> + '_ {
        move |idx: &[usize]| Some(idx.iter().map(|&i| data[i]).sum::<f64>() / idx.len() as f64)
    }

    #[test]
    fn standard_error_of_a_mean_matches_theory() {
        let data: Vec<f64> = (0..50).map(|i| ((i * 37 % 50) as f64) / 50.0).collect();
        let e = bootstrap(data.len(), 2000, 7, mean_of(&data)).unwrap();
        let sd = (data.iter().map(|v| (v - e.value).powi(2)).sum::<f64>() / 50.0).sqrt();
        let theory = sd / 50f64.sqrt();
        assert!(
            (e.stderr - theory).abs() / theory < 0.1,
            "bootstrap {} vs {}",
            e.stderr,
            theory
        );
        assert!(e.ci_low < e.value && e.value < e.ci_high);
    }

    #[test]
    fn same_seed_same_bits_and_single_realization() {
        let data = [1.0, 2.0, 4.0];
        assert_eq!(
            bootstrap(3, 100, 1, mean_of(&data)).unwrap(),
            bootstrap(3, 100, 1, mean_of(&data)).unwrap()
        );
        assert_ne!(
            bootstrap(3, 100, 1, mean_of(&data)).unwrap(),
            bootstrap(3, 100, 2, mean_of(&data)).unwrap()
        );
        let one = bootstrap(1, 100, 1, mean_of(&data)).unwrap();
        assert_eq!(
            (one.value, one.stderr, one.ci_low, one.ci_high),
            (1.0, 0.0, 1.0, 1.0)
        );
    }

    #[test]
    fn undefined_statistics_are_errors() {
        assert!(bootstrap(0, 100, 1, |_| Some(1.0)).is_err());
        assert!(bootstrap(3, 1, 1, |_| Some(1.0)).is_err());
        assert!(bootstrap(3, 100, 1, |_| None).is_err());
        assert!(
            bootstrap_many(3, 100, 1, 2, |_| Some(vec![1.0])).is_err(),
            "a statistic of the wrong arity is undefined"
        );
    }
}
