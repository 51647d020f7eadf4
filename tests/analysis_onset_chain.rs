//! End to end on synthetic curves with a known answer: curves built with γ₀ = A (l_c/L)² + B κ̃
//! (Eqs. 11, 13) go through G, γ₀ and the Eq. 13 fit, and the scorecard says "reproduced".

use std::collections::BTreeMap;

use fibernet::analysis::curve::linear::linear_modulus;
use fibernet::analysis::curve::onset::{OnsetOptions, OnsetRule, extract_onset};
use fibernet::analysis::fit::onset_fit::{OnsetSample, fit_gamma_g, fit_onset};
use fibernet::analysis::scorecard::claims::{Measurement, Status, Tolerance, check, scorecard};

/// σ = G γ (1 + (γ/γ₀)²), τ = −(G/γ₀) γ² (1 + (γ/γ₀)²): |τ|/σ = γ/γ₀ crosses 1 at γ₀.
fn curve(g: f64, gamma_0: f64) -> [Vec<f64>; 4] {
    let gm: Vec<f64> = (0..64)
        .map(|i| 1e-3 * 10f64.powf(i as f64 / 16.0))
        .collect();
    let s = gm
        .iter()
        .map(|x| g * x * (1.0 + (x / gamma_0).powi(2)))
        .collect();
    let t = gm
        .iter()
        .map(|x| -g / gamma_0 * x * x * (1.0 + (x / gamma_0).powi(2)))
        .collect();
    let stiffness = gm
        .iter()
        .map(|x| g * (1.0 + 3.0 * (x / gamma_0).powi(2)))
        .collect();
    [gm, s, t, stiffness]
}

#[test]
fn known_a_and_b_are_recovered_through_extraction() {
    let (a, b) = (1.0, 28.0);
    let mut samples = Vec::new();
    let mut floppy = (Vec::new(), Vec::new());
    for l in [3.0, 6.0, 9.0, 15.0] {
        for j in 0..6 {
            let kappa_tilde = 1e-6 * 10f64.powi(j);
            let g0 = a / (l * l) + b * kappa_tilde;
            let [gm, s, t, stiffness] = curve(kappa_tilde, g0);
            let g = linear_modulus(&gm, &stiffness, 0.05).unwrap().g;
            let o = extract_onset(&gm, &s, &t, &stiffness, g, &OnsetOptions::default()).unwrap();
            assert_eq!(o.rule, OnsetRule::Crossing);
            let p = o.at.unwrap();
            assert!(
                (p.gamma_0 - g0).abs() / g0 < 1e-6,
                "γ0 {} vs {}",
                p.gamma_0,
                g0
            );
            samples.push(OnsetSample {
                l_over_lc: l,
                kappa_tilde,
                gamma_0: p.gamma_0,
            });
            if j == 0 {
                floppy.0.push(l);
                floppy.1.push(p.gamma_0);
            }
        }
    }
    let f = fit_onset(&samples, 0.5).unwrap();
    assert!((f.a - a).abs() < 1e-4 && (f.b - b).abs() < 1e-3, "{f:?}");
    let gg = fit_gamma_g(&floppy.0, &floppy.1).unwrap();
    // κ̃ = 1e-6 adds B κ̃ = 2.8e-5 to γ_g, a small bias at L/l_c = 15 (γ_g = 4.4e-3).
    assert!(
        (gg.a - a).abs() < 0.01 && (gg.free.slope + 2.0).abs() < 0.01,
        "{gg:?}"
    );

    let measured = BTreeMap::from([
        (
            "b_onset".to_string(),
            Measurement {
                value: f.b,
                error: f.b_se,
                note: String::new(),
            },
        ),
        (
            "a_gamma_g".to_string(),
            Measurement {
                value: gg.a,
                error: gg.a_se,
                note: String::new(),
            },
        ),
    ]);
    let ci = BTreeMap::from([(
        "b_onset".to_string(),
        Tolerance::Around {
            center: 28.0,
            half_width: 5.0,
        },
    )]);
    let rows = scorecard(&measured, &ci, "ci");
    let st = |id: &str| rows.iter().find(|r| r.id == id).unwrap().status;
    assert_eq!(
        (st("b_onset"), st("a_gamma_g"), st("l_r")),
        (Status::Reproduced, Status::Reproduced, Status::NotMeasured)
    );
    assert!(check(&measured, &ci).is_empty());
}
