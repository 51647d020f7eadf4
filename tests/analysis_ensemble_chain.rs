//! Noisy realizations with the sample anisotropy of a finite network (an odd-in-γ part of τ,
//! measured in issue 5 as τ = −0.67σ and +0.54σ at γ = 1e-3 for two W = 16 seeds) go through
//! ±γ symmetrization, the ensemble mean, G, γ₀, γ_c (both estimators) and χ, and give back
//! the values the synthetic curves were built with; the bootstrap gives γ₀ an error bar.

use fibernet::analysis::curve::critical::{
    gamma_c_excess_peak, gamma_c_rigidity, relative_difference,
};
use fibernet::analysis::curve::linear::linear_modulus;
use fibernet::analysis::curve::onset::{OnsetOptions, OnsetRule, extract_onset};
use fibernet::analysis::curve::susceptibility::fit_chi;
use fibernet::analysis::ensemble::bootstrap::bootstrap;
use fibernet::analysis::ensemble::{CurvePoint, Series, ensemble_curve};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const G: f64 = 1e-4;
const GAMMA_0: f64 = 0.08;
const GAMMA_C: f64 = 0.3;
const CHI: f64 = 12.0;

fn grid() -> Vec<f64> {
    (0..73)
        .map(|i| 1e-3 * 10f64.powf(i as f64 / 18.0))
        .collect()
}

/// σ = Gγ(1 + (γ/γ₀)²), τ = −(G/γ₀)γ²(1 + (γ/γ₀)²) (so |τ| = σ at γ₀), K = G + χ|τ|, excess
/// length peaking (÷γ²) at γ_c; plus the odd part `odd`·σ(γ) in τ, and 2% noise per step.
fn realization(r: i64, odd: f64, rng: &mut ChaCha8Rng) -> [Series; 2] {
    let gm = grid();
    [1.0, -1.0].map(|dir| {
        let mut noise = || 1.0 + 0.02 * (rng.random::<f64>() - 0.5);
        let s0: Vec<f64> = gm
            .iter()
            .map(|x| G * x * (1.0 + (x / GAMMA_0).powi(2)))
            .collect();
        let t0: Vec<f64> = gm
            .iter()
            .map(|x| -G / GAMMA_0 * x * x * (1.0 + (x / GAMMA_0).powi(2)))
            .collect();
        Series {
            realization: r,
            direction: dir,
            gamma: gm.clone(),
            sigma: s0.iter().map(|s| dir * s * noise()).collect(),
            tau: t0
                .iter()
                .zip(&s0)
                .map(|(t, s)| t * noise() + odd * dir * s)
                .collect(),
            stiffness: t0.iter().map(|t| (G + CHI * t.abs()) * noise()).collect(),
            u_stretch: vec![0.0; gm.len()],
            u_bend: gm.iter().map(|x| G * x * x).collect(),
            excess_length: gm
                .iter()
                .map(|x| x * x * (1.0 + 5.0 * (-(x / GAMMA_C).ln().powi(2) / 0.1).exp()) * noise())
                .collect(),
            converged: vec![true; gm.len()],
            inserted: vec![false; gm.len()],
        }
    })
}

fn ensemble(n: usize) -> Vec<Series> {
    let mut rng = ChaCha8Rng::seed_from_u64(2016);
    (0..n as i64)
        .flat_map(|r| realization(r, 0.6 * (rng.random::<f64>() * 2.0 - 1.0), &mut rng))
        .collect()
}

fn onset_of(curve: &[CurvePoint]) -> (f64, OnsetRule, f64) {
    let col = |f: fn(&CurvePoint) -> f64| curve.iter().map(f).collect::<Vec<f64>>();
    let (gm, s, t, stiffness) = (
        col(|p| p.gamma),
        col(|p| p.sigma),
        col(|p| p.tau),
        col(|p| p.stiffness),
    );
    let g = linear_modulus(&gm, &stiffness, 0.05).unwrap().g;
    let o = extract_onset(&gm, &s, &t, &stiffness, g, &OnsetOptions::default()).unwrap();
    (o.at.map_or(f64::NAN, |p| p.gamma_0), o.rule, g)
}

#[test]
fn extraction_chain_recovers_the_built_in_values() {
    let series = ensemble(8);
    let curve = ensemble_curve(&series).unwrap();
    let (gamma_0, rule, g) = onset_of(&curve);
    assert!((g - G).abs() / G < 0.02, "G = {g}");
    assert_eq!(rule, OnsetRule::Crossing);
    assert!((gamma_0 - GAMMA_0).abs() / GAMMA_0 < 0.03, "γ0 = {gamma_0}");

    let col = |f: fn(&CurvePoint) -> f64| curve.iter().map(f).collect::<Vec<f64>>();
    let gm = col(|p| p.gamma);
    let stiffness: Vec<f64> = gm
        .iter()
        .map(|x| {
            if *x > GAMMA_C {
                (x - GAMMA_C).powf(0.75)
            } else {
                0.0
            }
        })
        .collect();
    let gc = gamma_c_rigidity(&gm, &stiffness, 1e-3).unwrap();
    let gc_alt = gamma_c_excess_peak(&gm, &col(|p| p.excess_length)).unwrap();
    assert!(relative_difference(gc, gc_alt) < 0.1, "γc = {gc}, {gc_alt}");
    assert!(
        (gc_alt - GAMMA_C).abs() / GAMMA_C < 0.03,
        "γc_alt = {gc_alt}"
    );

    let chi = fit_chi(&gm, &col(|p| p.tau), &col(|p| p.stiffness), g, gamma_0, gc).unwrap();
    assert!(
        (chi.chi - CHI).abs() / CHI < 0.03 && chi.median_rel_dev < 0.02,
        "{chi:?}"
    );
}

#[test]
fn one_direction_of_one_anisotropic_realization_misplaces_gamma_0() {
    // The odd part alone (τ = −0.6σ at small strain) puts |τ|/σ near 0.6 from the start;
    // ±γ removes it.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let [plus, minus] = realization(0, 0.6, &mut rng);
    let (one_way, _, _) = onset_of(&ensemble_curve(std::slice::from_ref(&plus)).unwrap());
    let (both, _, _) = onset_of(&ensemble_curve(&[plus, minus]).unwrap());
    assert!((both - GAMMA_0).abs() / GAMMA_0 < 0.03, "±γ: γ0 = {both}");
    println!("+γ only: γ0 = {one_way}, ±γ: {both}");
    assert!(
        one_way.is_finite() && (one_way - GAMMA_0).abs() / GAMMA_0 >= 0.1,
        "+γ only: γ0 = {one_way}"
    );
}

#[test]
fn bootstrap_error_of_gamma_0_over_realizations() {
    let series = ensemble(8);
    let stat = |idx: &[usize]| {
        let pick: Vec<Series> = idx
            .iter()
            .enumerate()
            .flat_map(|(slot, &r)| {
                series
                    .iter()
                    .filter(move |s| s.realization == r as i64)
                    .map(move |s| Series {
                        realization: slot as i64,
                        ..s.clone()
                    })
            })
            .collect();
        let (g0, _, _) = onset_of(&ensemble_curve(&pick).ok()?);
        g0.is_finite().then_some(g0)
    };
    let e = bootstrap(8, 100, 42, stat).unwrap();
    println!("γ0 bootstrap: {e:?}");
    assert!(e.stderr > 0.0 && e.stderr < 0.05 * GAMMA_0, "{e:?}");
    assert!(e.ci_low <= e.value && e.value <= e.ci_high);
}
