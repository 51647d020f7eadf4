//! ζ and L_r (Eqs. 5–6) from a synthetic linear-modulus crossover built with known values,
//! with realization-to-realization and point noise, through `bend_branch`, `fit_collapse` and
//! the bootstrap over realizations.

use fibernet::analysis::fit::collapse::{
    CollapsePoint, bend_branch, bootstrap_collapse, fit_collapse,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// G/G_aff = x^{2/ζ} / (1 + x^{2/ζ}) with x = (L/l_c − L_r)(l_b/l_c)^ζ: the bend branch
/// x^{2/ζ} for L < λ_NA, the affine plateau above.
fn crossover(zeta: f64, l_r: f64, noise: f64, seed: u64) -> Vec<CollapsePoint> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    for real in 0..6 {
        let offset = 1.0 + noise * (rng.random::<f64>() - 0.5);
        for l in [3.3, 4.0, 6.0, 9.0, 15.0] {
            for j in 0..13 {
                let kappa_tilde = 1e-7 * 10f64.powf(0.5 * j as f64);
                let lb = kappa_tilde.sqrt();
                let x = ((l - l_r) * lb.powf(zeta)).powf(2.0 / zeta);
                let wiggle = 1.0 + noise * (rng.random::<f64>() - 0.5);
                out.push(CollapsePoint {
                    realization: real,
                    l_over_lc: l,
                    lb_over_lc: lb,
                    g_over_gaff: x / (1.0 + x) * offset * wiggle,
                });
            }
        }
    }
    out
}

#[test]
fn zeta_and_l_r_of_a_noisy_lattice_like_crossover() {
    let pts = crossover(1.0, 2.94, 0.1, 3);
    let bend = bend_branch(&pts, 0.1);
    assert!(
        bend.len() > 40 && bend.len() < pts.len(),
        "bend branch has {} of {} points",
        bend.len(),
        pts.len()
    );
    let (zeta, l_r) = bootstrap_collapse(&bend, true, 60, 5).unwrap();
    println!("ζ = {zeta:?}\nL_r = {l_r:?}");
    assert!((zeta.value - 1.0).abs() < 0.15, "ζ = {zeta:?}");
    assert!((l_r.value - 2.94).abs() < 0.5, "L_r = {l_r:?}");
    assert!(zeta.stderr > 0.0 && zeta.ci_low <= zeta.value && zeta.value <= zeta.ci_high);
    let plain = fit_collapse(&bend, false).unwrap();
    let corrected = fit_collapse(&bend, true).unwrap();
    assert!(
        corrected.spread < plain.spread,
        "the L − L_r correction improves the collapse"
    );
}

#[test]
fn mikado_like_zeta_without_correction() {
    let pts = crossover(0.4, 0.0, 0.05, 9);
    let f = fit_collapse(&bend_branch(&pts, 0.1), false).unwrap();
    assert!((f.zeta - 0.4).abs() < 0.05, "ζ = {}", f.zeta);
}
