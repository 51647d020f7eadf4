//! Bootstrap over realizations: resample whole realizations with replacement, seeded, so that
//! every fitted quantity gets a standard error and a 95% percentile interval that are the
//! same bit for bit for the same seed.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::error::AnalysisError;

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
/// where the statistic is not defined; such draws are skipped and counted out.
pub fn bootstrap<F>(n_groups: usize, resamples: usize, seed: u64, stat: F) -> Result<Estimate, AnalysisError>
where
    F: Fn(&[usize]) -> Option<f64>,
{
    if n_groups == 0 {
        return Err(AnalysisError::TooFew { name: "realizations", have: 0, need: 1 });
    }
    if resamples < 2 {
        return Err(AnalysisError::Range { name: "resamples", value: resamples as f64, allowed: ">= 2" });
    }
    let all: Vec<usize> = (0..n_groups).collect();
    let value = stat(&all)
        .filter(|v| v.is_finite())
        .ok_or(AnalysisError::Degenerate { name: "statistic", why: "not defined on the full sample" })?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draws = Vec::with_capacity(resamples);
    let mut pick = vec![0usize; n_groups];
    for _ in 0..resamples {
        for p in pick.iter_mut() {
            *p = rng.random_range(0..n_groups);
        }
        pick.sort_unstable();
        if let Some(v) = stat(&pick).filter(|v| v.is_finite()) {
            draws.push(v);
        }
    }
    if draws.len() < 2 {
        return Err(AnalysisError::TooFew { name: "defined bootstrap resamples", have: draws.len(), need: 2 });
    }
    let m = draws.iter().sum::<f64>() / draws.len() as f64;
    let stderr = (draws.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (draws.len() - 1) as f64).sqrt();
    draws.sort_by(f64::total_cmp);
    Ok(Estimate { value, stderr, ci_low: quantile(&draws, 0.025), ci_high: quantile(&draws, 0.975), n_resamples: draws.len(), n_groups })
}

/// Linear-interpolated quantile of sorted data.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, t) = (pos.floor() as usize, pos.fract());
    if i + 1 < sorted.len() { sorted[i] * (1.0 - t) + sorted[i + 1] * t } else { sorted[i] }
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
        assert!((e.stderr - theory).abs() / theory < 0.1, "bootstrap {} vs {}", e.stderr, theory);
        assert!(e.ci_low < e.value && e.value < e.ci_high);
    }

    #[test]
    fn same_seed_same_bits_and_single_realization() {
        let data = [1.0, 2.0, 4.0];
        assert_eq!(bootstrap(3, 100, 1, mean_of(&data)).unwrap(), bootstrap(3, 100, 1, mean_of(&data)).unwrap());
        assert_ne!(bootstrap(3, 100, 1, mean_of(&data)).unwrap(), bootstrap(3, 100, 2, mean_of(&data)).unwrap());
        let one = bootstrap(1, 100, 1, mean_of(&data)).unwrap();
        assert_eq!((one.value, one.stderr, one.ci_low, one.ci_high), (1.0, 0.0, 1.0, 1.0));
    }

    #[test]
    fn undefined_statistics_are_errors() {
        assert!(bootstrap(0, 100, 1, |_| Some(1.0)).is_err());
        assert!(bootstrap(3, 1, 1, |_| Some(1.0)).is_err());
        assert!(bootstrap(3, 100, 1, |_| None).is_err());
    }
}
