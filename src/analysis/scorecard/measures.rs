//! The measures kept from before the pre-registered
//! definitions (docs/claims.md; the current ones are in `rules`): G ∼ κ̃⁰ over G ≥ 0.8
//! max G, the in-sample K ≈ G + χ|τ|, the one-sided free-normal K/G, and the cross-family
//! measures that did not change (excess-length peak, 2D/3D density collapse, Mikado ζ). Each result is a `Measurement` whose note says the
//! rule; one that cannot be made is NaN with the reason (shown as "not measured").

use std::collections::{BTreeMap, BTreeSet};

use anyhow::Result;

use super::tables::{Family, Scan, Tables, ensemble_at, not_measured};
use crate::analysis::curve::branches::{ModulusBranch, modulus_branch_slope};
use crate::analysis::curve::critical::relative_difference;
use crate::analysis::curve::linear::max_stiffening_below;
use crate::analysis::curve::susceptibility::{OnsetState, Susceptibility, fit_chi_with_ends};
use crate::analysis::ensemble::{CurvePoint, mean_sem};
use crate::analysis::fit::collapse::{
    BEND_BRANCH_TOL, CollapsePoint, bend_branch, bootstrap_collapse, fit_collapse,
};
use crate::analysis::fit::density_collapse::{DensityPoint, bend_prefactors, prefactor_ratio};
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::frames::ObservableRow;
use crate::analysis::regression::median;
use crate::analysis::scorecard::claims::Measurement;

/// The superseded branch thresholds of G(κ̃) (g_kappa_stretch_v1): the bend branch G ≤ 0.05
/// max G, the stretch branch G ≥ 0.8 max G (a selection by G itself; docs/claims.md).
const BEND_BELOW: f64 = 0.05;
const STRETCH_ABOVE: f64 = 0.8;

/// G ∼ κ̃ (`bend`) or ∼ κ̃⁰ of one set's linear responses at γ = 0 (converged rows, κ̃ > 0).
pub fn modulus_slope(t: &Tables, set: &str, bend: bool, s: &FitOptions) -> Measurement {
    let rows = t
        .linear
        .iter()
        .filter(|p| p.set == set && p.converged && p.kappa > 0.0)
        .map(|p| (p.realization, p.kappa, vec![p.g]))
        .collect();
    let (branch, rule) = if bend {
        (
            ModulusBranch::Bend { below: BEND_BELOW },
            format!(
                "{set}: log-log OLS of the linear-response G (gamma = 0) over kappa_tilde with G <= {BEND_BELOW} max G"
            ),
        )
    } else {
        (
            ModulusBranch::Stretch {
                above: STRETCH_ABOVE,
            },
            format!(
                "{set}: log-log OLS of the linear-response G (gamma = 0) over kappa_tilde with G >= {STRETCH_ABOVE} max G"
            ),
        )
    };
    Scan::new(rows).estimate(s, &rule, |kappa_tilde, c| {
        modulus_branch_slope(kappa_tilde, &c[0], branch).map(|f| f.slope)
    })
}

/// χ of Eq. 17 on one ensemble curve, with the row's G, onset state and γ_c
/// (`fit_chi_with_ends`).
fn chi_of(o: &ObservableRow, curve: &[CurvePoint]) -> Result<Susceptibility, String> {
    let (Some(g), Some(gamma_0), Some(tau_0), Some(stiffness_0), Some(gamma_c)) =
        (o.g, o.gamma_0, o.tau_0, o.stiffness_0, o.gamma_c)
    else {
        return Err("G, gamma_0, tau_0, K_0 or gamma_c not measured".into());
    };
    let col = |f: fn(&CurvePoint) -> f64| curve.iter().map(f).collect::<Vec<f64>>();
    fit_chi_with_ends(
        &col(|p| p.gamma),
        &col(|p| p.tau),
        &col(|p| p.stiffness),
        g,
        OnsetState {
            gamma_0,
            tau_0,
            stiffness_0,
        },
        gamma_c,
    )
    .map_err(|e| e.to_string())
}

/// Sets with fixed-boundary ensemble rows, in set order, with their κ̃ > 0 (increasing).
fn fixed_families(t: &Tables) -> BTreeMap<&str, Vec<&ObservableRow>> {
    let mut fams: BTreeMap<&str, Vec<&ObservableRow>> = BTreeMap::new();
    for o in t
        .observables
        .iter()
        .filter(|o| o.mode == "fixed" && o.realization < 0 && o.kappa_tilde > 0.0)
    {
        fams.entry(o.set.as_str()).or_default().push(o);
    }
    fams.values_mut()
        .for_each(|v| v.sort_by(|a, b| a.kappa_tilde.total_cmp(&b.kappa_tilde)));
    fams
}

/// K ≈ G + χ|τ| (Eq. 17): per fixed-boundary family, the median over κ̃ > 0 of the median
/// |K − G − χ|τ||/K on the window of `fit_chi_with_ends` with that curve's G and χ; the claim
/// is the median over families.
pub fn stiffening_relation(t: &Tables) -> Measurement {
    let mut per_family = Vec::new();
    let mut used = Vec::new();
    for (set, rows) in fixed_families(t) {
        let devs: Vec<f64> = rows
            .iter()
            .filter_map(|o| ensemble_at(t, set, "fixed", o.kappa_tilde))
            .filter_map(|(o, c)| chi_of(o, c).ok())
            .map(|x| x.median_rel_dev)
            .collect();
        if let Some(m) = median(&devs) {
            per_family.push(m);
            used.push(format!("{set} {m:.3} ({} kappa_tilde)", devs.len()));
        }
    }
    let rule = "median over fixed-boundary families of the median over kappa_tilde > 0 of median |K - G - chi|tau||/K over the onset state, the steps in gamma_0 < gamma <= gamma_c and the curve at gamma_c (each curve's own G and chi)";
    match median(&per_family) {
        Some(v) => Measurement {
            value: v,
            error: f64::NAN,
            note: format!(
                "{rule}: {}; error not estimated (ensemble curves only)",
                used.join(", ")
            ),
        },
        None => not_measured(format!(
            "{rule}: no family with gamma_c > gamma_0 and |tau| > 0 in the window"
        )),
    }
}

/// Free normal boundaries (Fig. 9b): the largest K/G for γ < γ_c over the family's κ̃ > 0,
/// with G of its own curve and γ_c of the same set's fixed-boundary κ = 0 curve.
pub fn free_normal(t: &Tables, fam: &Family) -> Measurement {
    let mode = fam.mode.as_deref().unwrap_or("free");
    let Some(gamma_c) = t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == "fixed" && o.realization < 0)
        .find_map(|o| o.gamma_c)
    else {
        return not_measured(format!(
            "{}: no gamma_c (no fixed-boundary kappa = 0 curve of {})",
            fam.scope(),
            fam.set
        ));
    };
    let mut ratios = Vec::new();
    for o in t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == mode && o.realization < 0 && o.kappa_tilde > 0.0)
    {
        let Some((o, c)) = ensemble_at(t, &fam.set, mode, o.kappa_tilde) else {
            continue;
        };
        let col = |f: fn(&CurvePoint) -> f64| c.iter().map(f).collect::<Vec<f64>>();
        if let Some(g) = o.g
            && let Ok(r) =
                max_stiffening_below(&col(|p| p.gamma), &col(|p| p.stiffness), g, gamma_c)
        {
            ratios.push(r);
        }
    }
    let rule = format!(
        "{}: max over kappa_tilde > 0 of max K/G for gamma < gamma_c = {gamma_c:.4} (gamma_c of {}/fixed, G of the free curve)",
        fam.scope(),
        fam.set
    );
    match ratios.iter().copied().reduce(f64::max) {
        Some(v) => Measurement {
            value: v,
            error: f64::NAN,
            note: format!(
                "{rule}; {} curve(s); error not estimated (ensemble curves only)",
                ratios.len()
            ),
        },
        None => not_measured(format!(
            "{rule}: no curve with G > 0 and a step below gamma_c"
        )),
    }
}

/// Fig. 5a: ⟨excess length⟩/γ² peaks at γ_c. The relative difference |γ_c,alt − γ_c|/mean of
/// the two γ_c estimators (`analysis::curve::critical`) on the family's ensemble curve at its smallest
/// κ̃ > 0 with a peak; the error is the standard error of the same difference per realization
/// (each realization's peak against the ensemble γ_c).
pub fn excess_peak_at_gamma_c(t: &Tables, fam: &Family) -> Measurement {
    let mode = fam.mode.as_deref().unwrap_or("fixed");
    let rows: Vec<&ObservableRow> = t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == mode && o.kappa_tilde > 0.0)
        .collect();
    let Some(kappa_tilde) = rows
        .iter()
        .filter(|o| o.realization < 0 && o.gamma_c.is_some() && o.gamma_c_alt.is_some())
        .map(|o| o.kappa_tilde)
        .reduce(f64::min)
    else {
        return not_measured(format!(
            "{}: no ensemble curve with both gamma_c (kappa = 0 curve) and an excess-length peak",
            fam.scope()
        ));
    };
    let diff = |o: &ObservableRow| Some(relative_difference(o.gamma_c_alt?, o.gamma_c?));
    let at: Vec<&ObservableRow> = rows
        .into_iter()
        .filter(|o| o.kappa_tilde == kappa_tilde)
        .collect();
    let value = at.iter().find(|o| o.realization < 0).and_then(|o| diff(o));
    let per: Vec<f64> = at
        .iter()
        .filter(|o| o.realization >= 0)
        .filter_map(|o| diff(o))
        .collect();
    let (_, sem) = mean_sem(&per);
    Measurement {
        value: value.unwrap_or(f64::NAN),
        error: if per.len() >= 2 { sem } else { f64::NAN },
        note: format!(
            "{}: |gamma_c_alt - gamma_c|/mean at kappa_tilde = {kappa_tilde} (ensemble curve; gamma_c_alt = peak of <excess length>/gamma^2, gamma_c = onset of extensive rigidity of the rigidity tasks); error: SE over {} realizations",
            fam.scope(),
            per.len()
        ),
    }
}

/// z of the Fig. 1(c) pair (2D and 3D lattices) and how far a realization's z may be from it.
const COLLAPSE_Z: f64 = 3.2;
const COLLAPSE_Z_TOL: f64 = 0.02;

/// Fig. 1(c) inset: ratio of the 2D to the 3D lattice's bend-branch prefactor of G/ρ̃ against
/// κ/(μ l_c²) (`analysis::fit::density_collapse`), over the linear sets at z = 3.2; 1 = collapse.
pub fn density_collapse_2d_3d(t: &Tables) -> Measurement {
    let side = |arch: &str| {
        let sets: BTreeSet<&str> = t
            .linear
            .iter()
            .filter(|p| p.arch == arch && (p.z - COLLAPSE_Z).abs() <= COLLAPSE_Z_TOL)
            .map(|p| p.set.as_str())
            .collect();
        let prefactors: Vec<f64> = sets
            .iter()
            .flat_map(|set| {
                let pts: Vec<DensityPoint> = t
                    .linear
                    .iter()
                    .filter(|p| p.set == *set && p.converged)
                    .map(|p| DensityPoint {
                        realization: p.realization,
                        kappa: p.kappa,
                        g: p.g,
                        rho_tilde: p.rho_tilde,
                        l_c: p.l_c,
                    })
                    .collect();
                bend_prefactors(&pts)
            })
            .collect();
        (sets.into_iter().collect::<Vec<_>>().join(", "), prefactors)
    };
    let ((s2, c2), (s3, c3)) = (side("triangular"), side("fcc"));
    let rule = format!(
        "mean G l_c^2/(rho_tilde kappa) at the smallest kappa of each realization, 2D ({s2}: {} realizations) / 3D ({s3}: {}), z = {COLLAPSE_Z}; error propagated from the realization scatter",
        c2.len(),
        c3.len()
    );
    match prefactor_ratio(&c2, &c3) {
        Some((value, error)) => Measurement {
            value,
            error,
            note: rule,
        },
        None => not_measured(format!("{rule}: a side has no rigid realization")),
    }
}

/// ζ of the Mikado collapse (Eqs. 5–6 with L_r = 0, as Head et al.'s mean-field ζ ≈ 2/5): the
/// converged linear responses of every Mikado set in the inputs (l_b/l_c = √κ/l_c), on the bend
/// branch (G/κ within `BEND_BRANCH_TOL` of its smallest-κ value), with the bootstrap over
/// realization indices (jointly across sets, as the lattice collapse of fit/global). The lattice
/// collapse stays in fit/global.
pub fn mikado_zeta(t: &Tables, s: &FitOptions) -> Measurement {
    let pts: Vec<CollapsePoint> = t
        .linear
        .iter()
        .filter(|p| p.arch == "mikado" && p.converged && p.g_aff > 0.0 && p.l_c > 0.0)
        .map(|p| CollapsePoint {
            realization: p.realization,
            l_over_lc: p.l_over_lc,
            lb_over_lc: p.kappa.sqrt() / p.l_c,
            g_over_gaff: p.g / p.g_aff,
        })
        .collect();
    let sets: BTreeSet<&str> = t
        .linear
        .iter()
        .filter(|p| p.arch == "mikado")
        .map(|p| p.set.as_str())
        .collect();
    let branch = bend_branch(&pts, BEND_BRANCH_TOL);
    let rule = format!(
        "collapse of G/G_aff vs L/lambda_NA, L_r = 0, on the bend branch of the Mikado linear responses ({}: {} of {} points)",
        sets.into_iter().collect::<Vec<_>>().join(", "),
        branch.len(),
        pts.len()
    );
    let f = match fit_collapse(&branch, false) {
        Ok(f) => f,
        Err(e) => return not_measured(format!("{rule}: {e}")),
    };
    let boot = (s.resamples >= 2)
        .then(|| bootstrap_collapse(&branch, false, s.resamples, s.seed).ok())
        .flatten()
        .filter(|(z, _)| z.n_groups >= 2);
    match boot {
        Some((z, _)) => Measurement {
            value: f.zeta,
            error: z.stderr,
            note: format!("{rule}; bootstrap over {} realizations", z.n_groups),
        },
        None => Measurement {
            value: f.zeta,
            error: f64::NAN,
            note: format!("{rule}; error not estimated"),
        },
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::analysis::frames::{CurveKey, LinearPoint};

    fn settings() -> FitOptions {
        FitOptions {
            resamples: 200,
            seed: 3,
            kappa_tilde_max: f64::INFINITY,
        }
    }

    /// A converged triangular linear response (shared with `rules`' tests).
    pub(crate) fn lin(set: &str, r: i64, kappa: f64, g: f64) -> LinearPoint {
        LinearPoint {
            set: set.into(),
            arch: "triangular".into(),
            realization: r,
            kappa,
            kappa_tilde: kappa,
            g,
            g_aff: 1.0,
            l_c: 1.4,
            l_over_lc: 4.0,
            rho_tilde: 2.3,
            z: 3.2,
            converged: true,
        }
    }

    fn scan_kappa_tilde() -> Vec<f64> {
        (0..7).map(|i| 1e-6 * 10f64.powi(i)).collect()
    }

    #[test]
    fn g_proportional_to_kappa_has_slope_one() {
        let mut t = Tables::default();
        for r in 0..3 {
            for kappa_tilde in scan_kappa_tilde() {
                // G = c κ̃ exactly, c differing per realization; the stretch plateau at κ̃ = 1.
                let c = 2.0 + r as f64;
                t.linear.push(lin(
                    "a",
                    r,
                    kappa_tilde,
                    c * kappa_tilde / (1.0 + kappa_tilde * 1e-9),
                ));
            }
        }
        let m = modulus_slope(&t, "a", true, &settings());
        assert!((m.value - 1.0).abs() < 1e-9 && m.error < 1e-9, "{m:?}");
        assert!(
            m.note.contains("bootstrap over 3 realizations"),
            "{}",
            m.note
        );
    }

    #[test]
    fn noisy_stretch_plateau_and_single_realization() {
        let mut t = Tables::default();
        for r in 0..4 {
            for (i, kappa_tilde) in scan_kappa_tilde().into_iter().enumerate() {
                let wiggle = 1.0 + 0.02 * (((i + r as usize) % 3) as f64 - 1.0);
                t.linear.push(lin(
                    "b",
                    r,
                    kappa_tilde,
                    wiggle * kappa_tilde / (kappa_tilde + 1e-3),
                ));
            }
        }
        let m = modulus_slope(&t, "b", false, &settings());
        assert!(
            m.value.abs() < 0.1 && m.error > 0.0 && m.error < 0.1,
            "{m:?}"
        );
        t.linear.retain(|p| p.realization == 0);
        let one = modulus_slope(&t, "b", false, &settings());
        assert!(one.value.is_finite() && one.error.is_nan());
        assert!(one.note.contains("error not estimated (1 realization(s))"));
        let none = modulus_slope(&t, "missing", true, &settings());
        assert!(none.value.is_nan() && none.note.starts_with("not measured"));
    }

    fn obs(set: &str, r: i64, kappa_tilde: f64) -> ObservableRow {
        ObservableRow {
            set: set.into(),
            arch: "triangular".into(),
            kappa_tilde,
            mode: "fixed".into(),
            realization: r,
            l_over_lc: 4.0,
            gamma_0_rule: "ratio_peak".into(),
            ..ObservableRow::default()
        }
    }

    fn fam(set: &str, protocol: &str, mode: &str) -> Family {
        Family {
            set: set.into(),
            protocol: Some(protocol.into()),
            mode: Some(mode.into()),
        }
    }

    #[test]
    fn excess_peak_is_compared_with_gamma_c_at_the_smallest_kappa_with_a_peak() {
        let mut t = Tables::default();
        for r in [-1, 0, 1] {
            for (kappa_tilde, peak) in [(1e-5, Some(0.22)), (1e-4, Some(0.5)), (1e-3, None)] {
                let wiggle = if r == 1 { 0.02 } else { 0.0 };
                t.observables.push(ObservableRow {
                    gamma_c: Some(0.2),
                    gamma_c_alt: peak.map(|p| p + wiggle),
                    ..obs("a", r, kappa_tilde)
                });
            }
        }
        let m = excess_peak_at_gamma_c(&t, &fam("a", "fixed", "fixed"));
        // |0.22 − 0.2|/0.21 on the ensemble row of κ̃ = 1e-5, not the 1e-4 peak.
        assert!((m.value - 0.02 / 0.21).abs() < 1e-12, "{m:?}");
        assert!(m.error > 0.0 && m.note.contains("2 realizations"), "{m:?}");
        for o in &mut t.observables {
            o.gamma_c = None;
        }
        let none = excess_peak_at_gamma_c(&t, &fam("a", "fixed", "fixed"));
        assert!(
            none.value.is_nan() && none.note.contains("no ensemble curve"),
            "{none:?}"
        );
    }

    fn point(gamma: f64, tau: f64, stiffness: f64) -> CurvePoint {
        CurvePoint::resolved(gamma, 0.0, tau, stiffness)
    }

    /// A family whose curve obeys K = G + χ|τ| exactly, −τ ∝ γ², on 4 steps per decade, with
    /// γ₀ = 1/χ and γ_c on the first step beyond 3γ₀ (no interpolated end).
    fn stiffening_family(t: &mut Tables, set: &str, l: f64, chi: f64, g: f64) {
        let gamma_0 = 1.0 / chi;
        let tau = |x: f64| -g * gamma_0 * (x / gamma_0).powi(2);
        let grid: Vec<f64> = (0..16).map(|i| 1e-3 * 10f64.powf(i as f64 / 4.0)).collect();
        let gamma_c = *grid.iter().find(|x| **x >= 3.0 * gamma_0).unwrap();
        let curve: Vec<CurvePoint> = grid
            .iter()
            .map(|&x| point(x, tau(x), g + chi * tau(x).abs()))
            .collect();
        let kappa_tilde = 1e-4;
        t.curves.push((
            CurveKey {
                set: set.into(),
                arch: "triangular".into(),
                kappa_tilde,
                mode: "fixed".into(),
            },
            curve,
        ));
        t.observables.push(ObservableRow {
            g: Some(g),
            gamma_0: Some(gamma_0),
            tau_0: Some(tau(gamma_0)),
            stiffness_0: Some(g + chi * tau(gamma_0).abs()),
            gamma_c: Some(gamma_c),
            l_over_lc: l,
            ..obs(set, -1, kappa_tilde)
        });
    }

    #[test]
    fn exact_stiffening_relation_gives_zero_in_sample_deviation() {
        let mut t = Tables::default();
        for (set, l) in [("a", 3.0), ("b", 6.0), ("c", 9.0)] {
            stiffening_family(&mut t, set, l, l * l, 1e-3);
        }
        let dev = stiffening_relation(&t);
        assert!(dev.value.abs() < 1e-9, "{dev:?}");
    }

    #[test]
    fn the_in_sample_relation_without_families_or_gamma_c_is_not_measured() {
        let mut t = Tables::default();
        assert!(stiffening_relation(&t).value.is_nan());
        stiffening_family(&mut t, "a", 3.0, 9.0, 1e-3);
        t.observables[0].gamma_c = None;
        assert!(stiffening_relation(&t).value.is_nan());
    }

    #[test]
    fn density_collapse_ratio_is_one_for_equal_prefactors_and_not_measured_without_3d() {
        let mut t = Tables::default();
        for (set, arch, l_c, rho) in [("t", "triangular", 1.45, 2.3), ("f", "fcc", 1.03, 6.4)] {
            for r in 0..2 {
                for kappa in [1e-5, 1e-4, 1e-1] {
                    // Bend branch G = 0.4 ρ̃ κ/l_c² (±5% between realizations); saturated at 0.1.
                    let bend = 0.4 * (1.0 + 0.05 * r as f64) * rho * kappa / (l_c * l_c);
                    let mut p = lin(set, r, kappa, bend.min(0.01));
                    (p.arch, p.l_c, p.rho_tilde) = (arch.into(), l_c, rho);
                    t.linear.push(p);
                }
            }
        }
        let m = density_collapse_2d_3d(&t);
        assert!(
            (m.value - 1.0).abs() < 1e-12 && m.error > 0.0 && m.error < 0.1,
            "{m:?}"
        );
        t.linear.retain(|p| p.arch != "fcc");
        let m = density_collapse_2d_3d(&t);
        assert!(
            m.value.is_nan() && m.note.contains("no rigid realization"),
            "{m:?}"
        );
    }

    #[test]
    fn mikado_collapse_recovers_zeta_two_fifths() {
        let zeta = 0.4;
        let mut t = Tables::default();
        for (set, l) in [("m6", 6.0), ("m9", 9.0), ("m14", 14.0)] {
            for r in 0..3 {
                for j in 0..4 {
                    let kappa = 1e-7 * 10f64.powi(j);
                    // G/G_aff = 0.2 (L/λ_NA)^{2/ζ}, λ_NA = l_c (l_c/l_b)^ζ, l_c = 1: G ∝ κ.
                    let x = l * kappa.sqrt().powf(zeta);
                    let noise = 1.0 + 0.01 * r as f64;
                    t.linear.push(LinearPoint {
                        set: set.into(),
                        arch: "mikado".into(),
                        realization: r,
                        kappa,
                        kappa_tilde: kappa,
                        g: 0.2 * x.powf(2.0 / zeta) * noise,
                        g_aff: 1.0,
                        l_c: 1.0,
                        l_over_lc: l,
                        rho_tilde: 1.0,
                        z: 3.6,
                        converged: true,
                    });
                }
            }
        }
        let m = mikado_zeta(&t, &settings());
        assert!((m.value - zeta).abs() < 1e-6 && m.error < 0.01, "{m:?}");
        assert!(
            m.note.contains("m14, m6, m9: 36 of 36 points"),
            "{}",
            m.note
        );
        t.linear.retain(|p| p.set == "m6");
        let one = mikado_zeta(&t, &settings());
        assert!(
            one.value.is_nan() && one.note.contains("distinct L/l_c"),
            "{}",
            one.note
        );
    }

    #[test]
    fn free_normal_ratio_below_gamma_c() {
        let mut t = Tables::default();
        stiffening_family(&mut t, "a", 3.0, 9.0, 1e-3);
        let curve: Vec<CurvePoint> = [0.01, 0.1, 0.2, 0.5, 1.0]
            .iter()
            .zip([1e-3, 1.2e-3, 1.1e-3, 1.15e-3, 1.0])
            .map(|(x, stiffness)| point(*x, 0.0, stiffness))
            .collect();
        let key = CurveKey {
            set: "a".into(),
            arch: "triangular".into(),
            kappa_tilde: 1e-4,
            mode: "free".into(),
        };
        t.curves.push((key, curve));
        t.observables.push(ObservableRow {
            g: Some(1e-3),
            mode: "free".into(),
            ..obs("a", -1, 1e-4)
        });
        // γ_c ≈ 0.56 from the fixed family: steps 0.01, 0.1, 0.2, 0.5 lie below it.
        let m = free_normal(&t, &fam("a", "free", "free"));
        assert!((m.value - 1.2).abs() < 1e-12, "{m:?}");
        let none = free_normal(&t, &fam("b", "free", "free"));
        assert!(none.value.is_nan() && none.note.contains("no gamma_c"));
    }
}
