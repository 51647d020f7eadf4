//! Fits across network families (docs/tables.md "fits_global"): ζ and L_r of the collapse of
//! G/G_aff vs L/λ_NA per architecture (Eqs. 5–6), A and the free exponent of γ_g vs L/l_c
//! (Eq. 11), B of γ₀ = γ_g + Bκ̃ (Eq. 13), the χ vs L/l_c exponent and the χ·γ₀ spread
//! (Eq. 18), and equal γ_c for 2D vs 3D lattices at z = 3.2 and Mikado vs 2D lattice at
//! z = 3.6 (Fig. 1). Families are identified by arch and measured z.

use std::collections::BTreeMap;

use crate::analysis::curve::critical::relative_difference;
use crate::analysis::definitions::{ONSET_FIT_GAMMA_0, ONSET_GAMMA_MAX};
use crate::analysis::ensemble::bootstrap::{Estimate, MIN_REALIZATIONS_FOR_ERROR};
use crate::analysis::fit::collapse::{
    BEND_BRANCH_TOL, CollapsePoint, bend_branch, bootstrap_collapse, fit_collapse,
};
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::fit::fit_rows::{plain, se_row, slope_row};
use crate::analysis::fit::onset_fit::{ONSET_ARCH, OnsetSample, fit_gamma_g, fit_onset};
use crate::analysis::fit::size_step::{family_gamma_c, size_step_rows};
use crate::analysis::frames::{FitRow, LinearPoint, ObservableRow};
use crate::network::Arch;

/// A family is "at z = z*" when its mean measured z is within this of z*.
pub const Z_MATCH: f64 = 0.05;

/// Every cross-family fit from the linear responses and the observables of every family.
/// `size_steps` (family → the same network at another size) feed only the size-step rows.
pub fn global_fits(
    lin: &[LinearPoint],
    obs: &[ObservableRow],
    s: &FitOptions,
    size_steps: &BTreeMap<String, String>,
) -> Vec<FitRow> {
    let is_step = |set: &str| size_steps.values().any(|v| v == set);
    let main_lin: Vec<LinearPoint> = lin.iter().filter(|p| !is_step(&p.set)).cloned().collect();
    let main_obs: Vec<ObservableRow> = obs.iter().filter(|o| !is_step(&o.set)).cloned().collect();
    let mut rows = collapse_rows(&main_lin, &main_obs, s);
    rows.extend(onset_rows(&main_obs));
    rows.extend(gamma_c_rows(&main_obs));
    rows.extend(size_step_rows(lin, obs, size_steps));
    rows
}

/// The collapse (Eqs. 5–6) per architecture: ζ with L_r = 0, ζ and L_r with L → L − L_r, and
/// the lattices' L_r also in ℓ₀.
fn collapse_rows(lin: &[LinearPoint], obs: &[ObservableRow], s: &FitOptions) -> Vec<FitRow> {
    let mut out = Vec::new();
    for (arch, (pts, l_c)) in collapse_points(lin, obs) {
        let branch = bend_branch(&pts, BEND_BRANCH_TOL);
        out.extend(collapse_fit(&arch, &branch, false, s));
        let with_l_r = collapse_fit(&arch, &branch, true, s);
        // the lattices' L_r also in ℓ₀ (Mikado lengths are in rod lengths)
        let in_ell0 = (arch != "mikado")
            .then(|| with_l_r.iter().find(|r| r.quantity == "l_r"))
            .flatten()
            .map(|r| l_r_in_ell0(r, l_c));
        out.extend(with_l_r);
        out.extend(in_ell0);
    }
    out
}

/// Collapse points per architecture, with the mean l_c (units ℓ₀) of the points: linear rows
/// (converged) and the per-realization G of fixed-boundary extractions (l_b/l_c = √κ/l_c, κ
/// from κ̃ by the one conversion of Eq. 2).
fn collapse_points(
    lin: &[LinearPoint],
    obs: &[ObservableRow],
) -> BTreeMap<String, (Vec<CollapsePoint>, f64)> {
    let mut by_arch: BTreeMap<String, (Vec<CollapsePoint>, Vec<f64>)> = BTreeMap::new();
    let mut push = |arch: &str, l_c: f64, p: CollapsePoint| {
        let e = by_arch.entry(arch.to_string()).or_default();
        e.0.push(p);
        e.1.push(l_c);
    };
    for p in lin
        .iter()
        .filter(|p| p.converged && p.g_aff > 0.0 && p.l_c > 0.0)
    {
        let point = CollapsePoint {
            realization: p.realization,
            l_over_lc: p.l_over_lc,
            lb_over_lc: p.kappa.sqrt() / p.l_c,
            g_over_gaff: p.g / p.g_aff,
        };
        push(&p.arch, p.l_c, point);
    }
    for o in obs.iter().filter(|o| {
        o.realization >= 0
            && o.mode == "fixed"
            && o.kappa_tilde > 0.0
            && o.g_aff > 0.0
            && o.l_c > 0.0
    }) {
        let (Some(g), Some(arch)) = (o.g, Arch::from_name(&o.arch)) else {
            continue;
        };
        let point = CollapsePoint {
            realization: o.realization,
            l_over_lc: o.l_over_lc,
            lb_over_lc: arch.kappa(o.kappa_tilde, o.l_c).sqrt() / o.l_c,
            g_over_gaff: g / o.g_aff,
        };
        push(&o.arch, o.l_c, point);
    }
    by_arch
        .into_iter()
        .map(|(a, (pts, l_cs))| {
            let l_c = l_cs.iter().sum::<f64>() / l_cs.len() as f64;
            (a, (pts, l_c))
        })
        .collect()
}

/// ζ (and with `fit_l_r` L_r) of one architecture's bend-branch collapse, with the bootstrap
/// over realizations where it has at least two groups.
fn collapse_fit(
    arch: &str,
    branch: &[CollapsePoint],
    fit_l_r: bool,
    s: &FitOptions,
) -> Vec<FitRow> {
    let Ok(f) = fit_collapse(branch, fit_l_r) else {
        return Vec::new();
    };
    let method = format!(
        "collapse of G/G_aff vs L/lambda_NA on the bend branch{}",
        if fit_l_r {
            ", L -> L - L_r"
        } else {
            ", L_r = 0"
        }
    );
    let zeta_q = if fit_l_r { "zeta_lr" } else { "zeta" };
    let boot = (s.resamples >= 2)
        .then(|| bootstrap_collapse(branch, fit_l_r, s.resamples, s.seed).ok())
        .flatten()
        .filter(|(z, _)| z.n_groups >= MIN_REALIZATIONS_FOR_ERROR);
    let mut out = Vec::new();
    match boot {
        Some((z, l)) => {
            let row = |q: &str, v: f64, e: Estimate| FitRow {
                quantity: q.into(),
                scope: arch.into(),
                value: v,
                stderr: e.stderr,
                ci_low: e.ci_low,
                ci_high: e.ci_high,
                n: f.n,
                method: format!("{method}; bootstrap over realizations"),
            };
            out.push(row(zeta_q, f.zeta, z));
            if fit_l_r {
                out.push(row("l_r", f.l_r, l));
            }
        }
        None => {
            let method = format!(
                "{method}; error not estimated (it needs >= {MIN_REALIZATIONS_FOR_ERROR} realizations and a bootstrap)"
            );
            out.push(plain(zeta_q, arch, f.zeta, f.n, &method));
            if fit_l_r {
                out.push(plain("l_r", arch, f.l_r, f.n, &method));
            }
        }
    }
    out
}

/// L_r of a lattice collapse in lattice spacings ℓ₀: the fit's L_r (units l_c) times the mean
/// l_c/ℓ₀ of the collapse networks (nearly constant on the phantom lattices: 1.45–1.51 in 2D).
/// The paper's L_r ≈ 2.94 is "the average fiber length at rigidity percolation", a length in
/// ℓ₀ (docs/model.md).
fn l_r_in_ell0(r: &FitRow, l_c: f64) -> FitRow {
    FitRow {
        quantity: "l_r_ell0".into(),
        value: r.value * l_c,
        stderr: r.stderr * l_c,
        ci_low: r.ci_low * l_c,
        ci_high: r.ci_high * l_c,
        method: format!("{} (units l_c) x mean l_c = {l_c:.4} l_0", r.method),
        ..r.clone()
    }
}

/// Ensemble rows of fixed-boundary families, per set, sorted by κ̃.
fn families(obs: &[ObservableRow]) -> BTreeMap<String, Vec<&ObservableRow>> {
    let mut fams: BTreeMap<String, Vec<&ObservableRow>> = BTreeMap::new();
    for o in obs
        .iter()
        .filter(|o| o.realization < 0 && o.mode == "fixed")
    {
        fams.entry(o.set.clone()).or_default().push(o);
    }
    fams.values_mut()
        .for_each(|v| v.sort_by(|a, b| a.kappa_tilde.total_cmp(&b.kappa_tilde)));
    fams
}

/// γ_g (γ₀ at the smallest κ̃ > 0 of each family) and Eq. 13 over all κ̃, on the families of
/// `ONSET_ARCH` and (scope `all`, for comparison) on every family. (χ's exponent and the χ γ₀
/// spread are the scorecard's alone: `scorecard::rules::window_chi_claims`.)
fn onset_rows(obs: &[ObservableRow]) -> Vec<FitRow> {
    let fams = families(obs);
    let lattice: BTreeMap<String, Vec<&ObservableRow>> = fams
        .iter()
        .filter(|(_, v)| v.first().is_some_and(|o| o.arch == ONSET_ARCH))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    let all = onset_fits(&fams, "all", "");
    let comparison = all
        .iter()
        .map(|r| format!("{} = {:.3} ± {:.3}", r.quantity, r.value, r.stderr))
        .collect::<Vec<_>>()
        .join(", ");
    let mut out = onset_fits(
        &lattice,
        ONSET_ARCH,
        &format!("; every architecture (scope all): {comparison}"),
    );
    out.extend(all);
    out
}

/// A, the free exponent of γ_g vs L/l_c (Eq. 11) and B (Eq. 13) over `fams`, with γ₀ by the
/// |τ| = |σ| crossing alone, as docs/claims.md registers them (no fallback): γ_g is the crossing
/// at each family's smallest κ̃ > 0, and a family without one there is left out and named;
/// `aside` is appended to each method.
fn onset_fits(
    fams: &BTreeMap<String, Vec<&ObservableRow>>,
    scope: &str,
    aside: &str,
) -> Vec<FitRow> {
    let smallest: Vec<&ObservableRow> = fams
        .values()
        .filter_map(|v| v.iter().find(|o| o.kappa_tilde > 0.0).copied())
        .collect();
    let (floppy, none): (Vec<&ObservableRow>, Vec<&ObservableRow>) = smallest
        .iter()
        .partition(|o| ONSET_FIT_GAMMA_0.gamma_0(o).is_some());
    let left_out = match none.is_empty() {
        true => String::new(),
        false => {
            let names: Vec<&str> = none.iter().map(|o| o.set.as_str()).collect();
            format!(
                "; no crossing at the smallest kappa_tilde: {} left out",
                names.join(", ")
            )
        }
    };
    let mut out = Vec::new();
    let l: Vec<f64> = floppy.iter().map(|o| o.l_over_lc).collect();
    let gg: Vec<f64> = floppy
        .iter()
        .filter_map(|o| ONSET_FIT_GAMMA_0.gamma_0(o))
        .collect();
    if let Ok(f) = fit_gamma_g(&l, &gg) {
        let se = if gg.len() > 1 { f.a_se } else { f64::NAN };
        out.push(se_row("a_gamma_g", scope, f.a, se, gg.len(), &format!("geometric mean of gamma_g (L/l_c)^2 over families; gamma_g = gamma_0 (crossing) at the smallest kappa_tilde{left_out}{aside}")));
        out.push(slope_row(
            "gamma_g_exponent",
            scope,
            &f.free,
            &format!("log-log OLS of gamma_g (crossing) vs L/l_c over families{left_out}{aside}"),
        ));
    }
    let samples: Vec<OnsetSample> = fams
        .values()
        .flatten()
        .filter(|o| o.kappa_tilde > 0.0)
        .filter_map(|o| {
            ONSET_FIT_GAMMA_0.gamma_0(o).map(|g| OnsetSample {
                l_over_lc: o.l_over_lc,
                kappa_tilde: o.kappa_tilde,
                gamma_0: g,
            })
        })
        .collect();
    if let Ok(f) = fit_onset(&samples, ONSET_GAMMA_MAX) {
        out.push(se_row("b_onset", scope, f.b, f.b_se, f.n, &format!("gamma_0 (crossing) = A (l_c/L)^2 + B kappa_tilde, relative least squares, gamma_0 <= {ONSET_GAMMA_MAX}{aside}")));
    }
    out
}

/// A γ_c reading of an observables row (docs/model.md, "Two readings of γ_c").
type Reading = fn(&ObservableRow) -> Option<f64>;

/// The readings of the γ_c pairs: the counted one (`gamma_c`) and the alternatives shown
/// beside it (docs/claims.md, "γ_c readings"), by quantity suffix.
const READINGS: [(&str, Reading, &str); 3] = [
    ("", |o| o.gamma_c, "onset of extensive rigidity"),
    ("_tension", |o| o.gamma_c_tension, "first tension"),
    (
        "_bracket",
        |o| o.gamma_c_bracket,
        "K bracket of the kappa = 0 sweeps",
    ),
];

/// The family of `arch` whose measured z is closest to `z` (within `Z_MATCH`), with its γ_c
/// by `read` or, when that is unresolved, the extract stage's reason.
fn gamma_c_at(
    obs: &[ObservableRow],
    arch: &str,
    z: f64,
    read: Reading,
) -> Option<(String, Result<f64, String>)> {
    families(obs)
        .into_iter()
        .filter_map(|(set, rows)| {
            let first = rows.first()?;
            let dz = (first.z - z).abs();
            let g = family_gamma_c(obs, &set, read);
            (first.arch == arch && dz <= Z_MATCH).then_some((dz, set, g))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, set, g)| (set, g))
}

/// Relative γ_c differences of the Fig. 1 pairs under each reading; NaN, with the reason as
/// its method, where a family's γ_c is unresolved.
fn gamma_c_rows(obs: &[ObservableRow]) -> Vec<FitRow> {
    let pairs = [
        ("gamma_c_2d_3d", ("triangular", "fcc"), 3.2),
        ("gamma_c_2d_3d_111", ("triangular", "fcc111"), 3.2),
        ("gamma_c_mikado_2d", ("mikado", "triangular"), 3.6),
    ];
    let mut rows = Vec::new();
    for (q, (a, b), z) in pairs {
        for (suffix, read, what) in READINGS {
            let (Some((sa, ga)), Some((sb, gb))) =
                (gamma_c_at(obs, a, z, read), gamma_c_at(obs, b, z, read))
            else {
                continue;
            };
            let q = format!("{q}{suffix}");
            rows.push(match (ga, gb) {
                (Ok(ga), Ok(gb)) => plain(
                    &q,
                    "global",
                    relative_difference(ga, gb),
                    2,
                    &format!("|gamma_c({sa}) - gamma_c({sb})| / mean, z = {z}, gamma_c = {what}: {ga:.4}, {gb:.4}"),
                ),
                (Err(e), _) | (_, Err(e)) => plain(&q, "global", f64::NAN, 0, &e),
            });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(set: &str, arch: &str, z: f64, gamma_c: Option<f64>, note: &str) -> ObservableRow {
        ObservableRow {
            set: set.into(),
            arch: arch.into(),
            mode: "fixed".into(),
            realization: -1,
            z,
            gamma_c,
            gamma_c_note: note.into(),
            ..ObservableRow::default()
        }
    }

    #[test]
    fn gamma_c_pairs_take_the_closest_family_and_name_an_unresolved_one() {
        let obs = [
            row("tri_z32", "triangular", 3.201, Some(0.16), ""),
            row("fcc_z32", "fcc", 3.2, Some(0.32), ""),
            row("tri_z36", "triangular", 3.601, Some(0.04), ""),
            row("tri_lc15", "triangular", 3.64, Some(0.016), ""),
            row("mikado_z36", "mikado", 3.6, None, "r0: stalled"),
        ];
        let rows = gamma_c_rows(&obs);
        let two = rows.iter().find(|r| r.quantity == "gamma_c_2d_3d").unwrap();
        assert!((two.value - relative_difference(0.16, 0.32)).abs() < 1e-15);
        let mik = rows
            .iter()
            .find(|r| r.quantity == "gamma_c_mikado_2d")
            .unwrap();
        assert!(mik.value.is_nan());
        assert_eq!(mik.method, "gamma_c(mikado_z36) unresolved: r0: stalled");
        // No FCC {111} family: no row for its pair.
        assert!(!rows.iter().any(|r| r.quantity == "gamma_c_2d_3d_111"));
    }

    /// The {111} pair is its own row beside the cube-face one, and fails the claim's ≤ 0.2
    /// when the orientations differ as 0.16 against 0.32.
    #[test]
    fn the_111_orientation_is_paired_with_the_2d_lattice_on_its_own() {
        let obs = [
            row("tri_z32", "triangular", 3.2, Some(0.16), ""),
            row("fcc_z32", "fcc", 3.2, Some(0.17), ""),
            row("fcc111_z32", "fcc111", 3.2, Some(0.32), ""),
        ];
        let rows = gamma_c_rows(&obs);
        let of = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap().value;
        assert!((of("gamma_c_2d_3d") - relative_difference(0.16, 0.17)).abs() < 1e-15);
        assert!(of("gamma_c_2d_3d_111") > 0.2, "{}", of("gamma_c_2d_3d_111"));
    }

    /// Each reading is its own row: equal onsets pass, the first tension of a 3D string
    /// (0.24 against 0.16) and a bracket unresolved in 3D are read from their own columns; and
    /// a family's realization-0 row does not stand for its ensemble.
    #[test]
    fn the_tension_and_bracket_readings_are_rows_of_their_own() {
        let with = |set: &str, arch: &str, onset: f64, tension: f64, bracket: Option<f64>| {
            let mut ensemble = ObservableRow {
                gamma_c_tension: Some(tension),
                gamma_c_bracket: bracket,
                ..row(set, arch, 3.2, Some(onset), "r0: too wide")
            };
            let r0 = ObservableRow {
                realization: 0,
                gamma_c: Some(10.0 * onset),
                ..ensemble.clone()
            };
            ensemble.gamma_c_note = String::new();
            [r0, ensemble]
        };
        let mut obs = with("tri_z32", "triangular", 0.16, 0.16, Some(0.16)).to_vec();
        obs.extend(with("fcc_z32", "fcc", 0.17, 0.24, None));
        let rows = gamma_c_rows(&obs);
        let of = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap();
        assert!((of("gamma_c_2d_3d").value - relative_difference(0.16, 0.17)).abs() < 1e-15);
        let tension = of("gamma_c_2d_3d_tension").value;
        assert!((tension - relative_difference(0.16, 0.24)).abs() < 1e-15);
        assert!(tension > 0.2, "{tension}");
        let bracket = of("gamma_c_2d_3d_bracket");
        assert!(bracket.value.is_nan());
        assert!(
            bracket.method.contains("gamma_c(fcc_z32) unresolved"),
            "{}",
            bracket.method
        );
    }

    /// A size step of the same arch and z (here closer in z) pairs with nobody: only the
    /// size-step rows see it.
    #[test]
    fn a_size_step_is_not_a_gamma_c_partner() {
        let obs = [
            row("tri_z32", "triangular", 3.201, Some(0.16), ""),
            row("tri_z32_w64", "triangular", 3.2, Some(0.3), ""),
            row("fcc_z32", "fcc", 3.2, Some(0.17), ""),
        ];
        let steps = BTreeMap::from([("tri_z32".to_string(), "tri_z32_w64".to_string())]);
        let s = FitOptions {
            resamples: 10,
            seed: 1,
            kappa_tilde_max: f64::INFINITY,
        };
        let rows = global_fits(&[], &obs, &s, &steps);
        let of = |q: &str, scope: &str| {
            let r = rows.iter().find(|r| r.quantity == q && r.scope == scope);
            r.unwrap().value
        };
        assert!((of("gamma_c_2d_3d", "global") - relative_difference(0.16, 0.17)).abs() < 1e-15);
        assert!(
            (of("size_step_gamma_c", "tri_z32") - relative_difference(0.16, 0.3)).abs() < 1e-15
        );
    }

    #[test]
    fn a_family_off_z_is_no_partner() {
        let obs = [
            row("tri_z32", "triangular", 3.201, Some(0.16), ""),
            row("fcc_z34", "fcc", 3.4, Some(0.16), ""),
        ];
        assert!(gamma_c_rows(&obs).is_empty());
    }

    #[test]
    fn gamma_g_reads_the_crossing_alone_and_names_a_family_without_one() {
        let onset =
            |set: &str, l: f64, kt: f64, chained: f64, crossing: Option<f64>| ObservableRow {
                set: set.into(),
                arch: "triangular".into(),
                mode: "fixed".into(),
                realization: -1,
                l_over_lc: l,
                kappa_tilde: kt,
                gamma_0: Some(chained),
                gamma_0_rule: if crossing.is_some() {
                    "crossing"
                } else {
                    "ratio_peak"
                }
                .into(),
                gamma_0_crossing: crossing,
                ..ObservableRow::default()
            };
        // γ_g = (l_c/L)² exactly on a and b; c has a ratio-peak γ₀ 9× the law and no
        // crossing at its smallest κ̃ (a crossing at a larger κ̃ must not stand in for it).
        let obs = [
            onset("a", 4.0, 1e-6, 1.0 / 16.0, Some(1.0 / 16.0)),
            onset("b", 10.0, 1e-6, 0.01, Some(0.01)),
            onset("c", 5.0, 1e-6, 9.0 / 25.0, None),
            onset("c", 5.0, 1e-2, 0.5, Some(0.45)),
        ];
        let fams = families(&obs);
        let rows = onset_fits(&fams, "all", "");
        let get = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap();
        let a = get("a_gamma_g");
        assert!((a.value - 1.0).abs() < 1e-12, "{a:?}");
        assert!(a.method.contains("c left out"), "{}", a.method);
        let slope = get("gamma_g_exponent");
        assert!((slope.value + 2.0).abs() < 1e-12, "{slope:?}");
    }
}
