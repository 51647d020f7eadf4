//! The onset of stiffening γ₀ and the stresses and stiffness there (σ₀, τ₀, K₀; paper Sec. IV,
//! Figs. 2 and 6): γ₀ is where |σ| = |τ|. On finite networks |τ|/σ can peak just below or just
//! above 1 near the strain where K jumps, so the crossing may be missing or ill-conditioned;
//! the rules tried, in order, and the one that gave the value are recorded (`OnsetRule`).

use crate::analysis::error::{AnalysisError, same_len};
use crate::analysis::regression::{interp_loglog, log_parabola_peak};

/// Which rule gave γ₀ (column `gamma_0_rule`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnsetRule {
    /// |τ|/|σ| crosses 1 upwards with a log–log slope of at least `min_log_slope`; γ₀ is
    /// interpolated linearly in (ln γ, ln |τ|/|σ|) between the bracketing steps.
    Crossing,
    /// No well-conditioned crossing, but max |τ|/|σ| ≥ `peak_threshold` at an interior step
    /// (a maximum at the end of the sweep is no peak): γ₀ is the strain of the maximum
    /// (parabola in ln γ through the three steps around it).
    RatioPeak,
    /// Neither: γ₀ is the first strain where K = `stiffness_ratio`·G, default 2G (log–log
    /// interpolation).
    StiffnessDoubling,
    /// No rule applies (|τ| stays small and K never reaches 2G): γ₀ is not measured.
    None,
}

impl OnsetRule {
    pub fn as_str(self) -> &'static str {
        match self {
            OnsetRule::Crossing => "crossing",
            OnsetRule::RatioPeak => "ratio_peak",
            OnsetRule::StiffnessDoubling => "k_2g",
            OnsetRule::None => "none",
        }
    }
}

/// Thresholds of the rules; `Default` holds the documented values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnsetOptions {
    /// Smallest d ln(|τ|/|σ|)/d ln γ at the crossing for it to count (at small strain the
    /// slope is 1, since σ ∼ γ and τ ∼ γ²). Default 0.25.
    pub min_log_slope: f64,
    /// Smallest max |τ|/|σ| for the peak rule. Default 0.7.
    pub peak_threshold: f64,
    /// K/G that marks the onset in the `k_2g` rule (config `extract.gamma_0_ratio`). Default 2.
    pub stiffness_ratio: f64,
}

impl Default for OnsetOptions {
    fn default() -> Self {
        OnsetOptions {
            min_log_slope: 0.25,
            peak_threshold: 0.7,
            stiffness_ratio: 2.0,
        }
    }
}

/// γ₀ and the state there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnsetPoint {
    pub gamma_0: f64,
    pub sigma_0: f64,
    pub tau_0: f64,
    pub stiffness_0: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onset {
    pub rule: OnsetRule,
    /// The largest |τ|/|σ| on the curve (0 if σ is never non-zero).
    pub ratio_max: f64,
    /// `None` exactly when `rule` is `OnsetRule::None`.
    pub at: Option<OnsetPoint>,
}

fn check_curve(
    gamma: &[f64],
    sigma: &[f64],
    tau: &[f64],
    stiffness: &[f64],
) -> Result<(), AnalysisError> {
    let n = gamma.len();
    same_len("sigma", sigma.len(), n)?;
    same_len("tau", tau.len(), n)?;
    same_len("stiffness", stiffness.len(), n)?;
    if gamma.iter().any(|x| !(x.is_finite() && *x > 0.0)) || gamma.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(AnalysisError::Degenerate {
            name: "gamma",
            why: "strains must be finite, positive and increasing",
        });
    }
    Ok(())
}

/// |τ|/|σ| per step, 0 where σ is zero or either is not finite.
fn stress_ratio(sigma: &[f64], tau: &[f64]) -> Vec<f64> {
    sigma
        .iter()
        .zip(tau)
        .map(|(s, t)| {
            if s.abs() > 0.0 && s.is_finite() && t.is_finite() {
                t.abs() / s.abs()
            } else {
                0.0
            }
        })
        .collect()
}

fn state_at(gamma: &[f64], sigma: &[f64], tau: &[f64], stiffness: &[f64], g0: f64) -> OnsetPoint {
    OnsetPoint {
        gamma_0: g0,
        sigma_0: value_at(gamma, sigma, g0),
        tau_0: value_at(gamma, tau, g0),
        stiffness_0: value_at(gamma, stiffness, g0),
    }
}

/// Extract γ₀ from a curve with positive increasing strains, the shear stress σ, the normal
/// stress τ, the stiffness K, and the linear modulus `g`: the rules of `OnsetRule` in order
/// (the chained rule; `onset_by` applies one rule alone).
pub fn extract_onset(
    gamma: &[f64],
    sigma: &[f64],
    tau: &[f64],
    stiffness: &[f64],
    g: f64,
    opts: &OnsetOptions,
) -> Result<Onset, AnalysisError> {
    check_curve(gamma, sigma, tau, stiffness)?;
    let n = gamma.len();
    let ratio = stress_ratio(sigma, tau);
    let (imax, ratio_max) = ratio
        .iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |b, (i, r)| if r > b.1 { (i, r) } else { b });
    let (rule, gamma_0) = if let Some(g0) = crossing(gamma, &ratio, opts.min_log_slope) {
        (OnsetRule::Crossing, Some(g0))
    } else if ratio_max >= opts.peak_threshold && imax > 0 && imax + 1 < n {
        (
            OnsetRule::RatioPeak,
            Some(log_parabola_peak(gamma, &ratio, imax)),
        )
    } else if let Some(g0) = stiffness_doubling(gamma, stiffness, opts.stiffness_ratio * g) {
        (OnsetRule::StiffnessDoubling, Some(g0))
    } else {
        (OnsetRule::None, None)
    };
    Ok(Onset {
        rule,
        ratio_max,
        at: gamma_0.map(|g0| state_at(gamma, sigma, tau, stiffness, g0)),
    })
}

/// γ₀ by one rule alone, without fallback (docs/claims.md): `Crossing` (|τ| = |σ|) or
/// `StiffnessDoubling` (K = stiffness_ratio·G); None where that rule finds no onset.
pub fn onset_by(
    rule: OnsetRule,
    curve: (&[f64], &[f64], &[f64], &[f64]),
    g: f64,
    opts: &OnsetOptions,
) -> Result<Option<OnsetPoint>, AnalysisError> {
    let (gamma, sigma, tau, stiffness) = curve;
    check_curve(gamma, sigma, tau, stiffness)?;
    let g0 = match rule {
        OnsetRule::Crossing => crossing(gamma, &stress_ratio(sigma, tau), opts.min_log_slope),
        OnsetRule::StiffnessDoubling => {
            stiffness_doubling(gamma, stiffness, opts.stiffness_ratio * g)
        }
        OnsetRule::RatioPeak | OnsetRule::None => {
            return Err(AnalysisError::Degenerate {
                name: "rule",
                why: "onset_by applies the crossing or the K = 2G rule",
            });
        }
    };
    Ok(g0.map(|g0| state_at(gamma, sigma, tau, stiffness, g0)))
}

/// First upward crossing of ratio = 1 with a log–log slope ≥ `min_slope`.
fn crossing(gamma: &[f64], ratio: &[f64], min_slope: f64) -> Option<f64> {
    let i = (0..gamma.len().saturating_sub(1))
        .find(|&i| ratio[i] > 0.0 && ratio[i] < 1.0 && ratio[i + 1] >= 1.0)?;
    let (l0, l1) = (ratio[i].ln(), ratio[i + 1].ln());
    let (x0, x1) = (gamma[i].ln(), gamma[i + 1].ln());
    if (l1 - l0) / (x1 - x0) < min_slope {
        return None;
    }
    Some((x0 + (-l0) / (l1 - l0) * (x1 - x0)).exp())
}

/// First strain where K reaches `level` (stiffness_ratio·G), interpolated in log–log.
fn stiffness_doubling(gamma: &[f64], stiffness: &[f64], level: f64) -> Option<f64> {
    if !(level.is_finite() && level > 0.0) {
        return None;
    }
    let i = (0..gamma.len().saturating_sub(1))
        .find(|&i| stiffness[i] < level && stiffness[i + 1] >= level)?;
    if stiffness[i] <= 0.0 {
        return Some(gamma[i + 1]);
    }
    let t = (level.ln() - stiffness[i].ln()) / (stiffness[i + 1].ln() - stiffness[i].ln());
    Some((gamma[i].ln() + t * (gamma[i + 1].ln() - gamma[i].ln())).exp())
}

/// y at strain `at` by log–log interpolation between the bracketing steps.
fn value_at(gamma: &[f64], y: &[f64], at: f64) -> f64 {
    let j = gamma
        .partition_point(|g| *g < at)
        .clamp(1, gamma.len().max(2) - 1);
    if gamma.len() == 1 {
        return y[0];
    }
    interp_loglog(gamma[j - 1], y[j - 1], gamma[j], y[j], at)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// σ = G γ (1 + (γ/γs)²), τ = −c γ² (1 + (γ/γs)²) so that |τ|/σ = cγ/G crosses 1 at G/c.
    fn curve(g0: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let gm: Vec<f64> = (0..50)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 12.0))
            .collect();
        let (g, c) = (0.01, 0.01 / g0);
        let s: Vec<f64> = gm
            .iter()
            .map(|x| g * x * (1.0 + (x / g0).powi(2)))
            .collect();
        let t: Vec<f64> = gm
            .iter()
            .map(|x| -c * x * x * (1.0 + (x / g0).powi(2)))
            .collect();
        let stiffness: Vec<f64> = gm
            .iter()
            .map(|x| g * (1.0 + 3.0 * (x / g0).powi(2)))
            .collect();
        (gm, s, t, stiffness)
    }

    #[test]
    fn crossing_recovers_known_gamma_0() {
        let (gm, s, t, stiffness) = curve(0.137);
        let o = extract_onset(&gm, &s, &t, &stiffness, 0.01, &OnsetOptions::default()).unwrap();
        assert_eq!(o.rule, OnsetRule::Crossing);
        let p = o.at.unwrap();
        assert!(
            (p.gamma_0 - 0.137).abs() / 0.137 < 1e-9,
            "γ0 = {}",
            p.gamma_0
        );
        assert!(
            (p.sigma_0 + p.tau_0).abs() / p.sigma_0 < 1e-6,
            "σ0 = {}, τ0 = {}",
            p.sigma_0,
            p.tau_0
        );
        assert!((p.stiffness_0 - 0.04).abs() / 0.04 < 0.05);
    }

    #[test]
    fn peak_below_one_uses_ratio_peak() {
        let gm: Vec<f64> = (0..40)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 10.0))
            .collect();
        let s: Vec<f64> = gm.clone();
        // |τ|/σ = 0.87 exp(−(ln(γ/0.3))²): peak 0.87 at γ = 0.3.
        let t: Vec<f64> = gm
            .iter()
            .map(|x| -x * 0.87 * (-(x / 0.3).ln().powi(2)).exp())
            .collect();
        let stiffness = vec![1.0; gm.len()];
        let o = extract_onset(&gm, &s, &t, &stiffness, 1.0, &OnsetOptions::default()).unwrap();
        assert_eq!(o.rule, OnsetRule::RatioPeak);
        assert!((o.ratio_max - 0.87).abs() < 0.01);
        assert!(
            (o.at.unwrap().gamma_0 - 0.3).abs() / 0.3 < 0.02,
            "{:?}",
            o.at
        );
    }

    #[test]
    fn grazing_crossing_is_ill_conditioned_and_falls_back_to_the_peak() {
        let gm: Vec<f64> = (0..40)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 10.0))
            .collect();
        let t: Vec<f64> = gm
            .iter()
            .map(|x| -x * 1.03 * (-(x / 0.3).ln().powi(2) / 0.02).exp())
            .collect();
        let o = extract_onset(&gm, &gm, &t, &vec![1.0; 40], 1.0, &OnsetOptions::default()).unwrap();
        assert_eq!(o.rule, OnsetRule::RatioPeak);
    }

    #[test]
    fn no_crossing_small_tau_uses_stiffness_doubling_or_none() {
        let gm: Vec<f64> = (0..40)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 10.0))
            .collect();
        let t: Vec<f64> = gm.iter().map(|x| -0.1 * x * x).collect();
        // |τ|/σ = 0.1 γ rises to 0.79 at the last step: above the threshold, but no peak.
        let stiffness: Vec<f64> = gm.iter().map(|x| 1.0 + (x / 0.2).powi(2)).collect();
        let o = extract_onset(&gm, &gm, &t, &stiffness, 1.0, &OnsetOptions::default()).unwrap();
        assert_eq!(o.rule, OnsetRule::StiffnessDoubling);
        assert!((o.at.unwrap().gamma_0 - 0.2).abs() / 0.2 < 0.05);
        let flat = extract_onset(
            &gm,
            &gm,
            &vec![0.0; 40],
            &vec![1.0; 40],
            1.0,
            &OnsetOptions::default(),
        )
        .unwrap();
        assert_eq!(
            (flat.rule, flat.at, flat.ratio_max),
            (OnsetRule::None, None, 0.0)
        );
    }

    #[test]
    fn bad_strains_are_rejected() {
        let e = extract_onset(
            &[0.1, 0.05],
            &[1.0; 2],
            &[1.0; 2],
            &[1.0; 2],
            1.0,
            &OnsetOptions::default(),
        );
        assert!(e.is_err());
        assert!(
            extract_onset(
                &[0.1],
                &[1.0; 2],
                &[1.0],
                &[1.0],
                1.0,
                &OnsetOptions::default()
            )
            .is_err()
        );
    }

    #[test]
    fn single_rules_have_no_fallback() {
        let (gm, s, t, stiffness) = curve(0.1);
        let c = (&gm[..], &s[..], &t[..], &stiffness[..]);
        let opts = OnsetOptions::default();
        let x = onset_by(OnsetRule::Crossing, c, 0.01, &opts)
            .unwrap()
            .unwrap();
        assert!((x.gamma_0 / 0.1 - 1.0).abs() < 0.02, "{x:?}");
        // K = G(1 + 3(γ/γ₀)²) doubles at γ₀/√3.
        let d = onset_by(OnsetRule::StiffnessDoubling, c, 0.01, &opts)
            .unwrap()
            .unwrap();
        assert!((d.gamma_0 * 3f64.sqrt() / 0.1 - 1.0).abs() < 0.02, "{d:?}");
        // τ = 0: no crossing, and the crossing rule does not fall back to K = 2G.
        let zero = vec![0.0; gm.len()];
        let c0 = (&gm[..], &s[..], &zero[..], &stiffness[..]);
        assert_eq!(
            onset_by(OnsetRule::Crossing, c0, 0.01, &opts).unwrap(),
            None
        );
        assert!(onset_by(OnsetRule::RatioPeak, c0, 0.01, &opts).is_err());
    }
}
