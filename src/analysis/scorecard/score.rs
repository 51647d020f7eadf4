//! The scorecard's measurements: each claim id by its rule (`rules` for the pre-registered
//! definitions of docs/claims.md, `measures` for the superseded and unchanged ones), or off a
//! fit row of fit/global (`ALIASES`). A single-family claim is measured on the family the
//! profile declares; any other claim takes the fit quantity named like it, the first in input
//! order (fit/global, then the families in plan order); the note names the scope.

use std::collections::BTreeMap;

use super::measures::{
    density_collapse_2d_3d, excess_peak_at_gamma_c, free_normal, mikado_zeta, modulus_slope,
    stiffening_relation,
};
use super::rules::{
    BranchQuantity, Relation, bend_branch_claim, free_normal_two_sided, g_kappa_branch,
    gamma0_rigid, small_strain_slope, softening_vs_initial, stiffening_relation_on_window,
    window_chi_claims,
};
use super::tables::{Family, Tables, from_fit, not_measured};
use crate::analysis::curve::branches::Side;
use crate::analysis::definitions::{MIN_BRANCH_KAPPA, STRETCH_MIN_KAPPA};
use crate::analysis::ensemble::bootstrap::MIN_REALIZATIONS_FOR_ERROR;
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::fit::onset_fit::ONSET_ARCH;
use crate::analysis::frames::FitRow;
use crate::analysis::scorecard::claims::{CLAIMS, Measurement, family_kind, family_of};

/// The claims read off a fit row of fit/global: (claim id, quantity, scope).
const ALIASES: &[(&str, &str, &str)] = &[
    ("zeta_lattice", "zeta_lr", "triangular"),
    ("l_r_lc", "l_r", "triangular"),
    ("l_r", "l_r_ell0", "triangular"),
    ("a_gamma_g_all", "a_gamma_g", "all"),
    ("a_gamma_g", "a_gamma_g", ONSET_ARCH),
    ("gamma_g_exponent_all", "gamma_g_exponent", "all"),
    ("gamma_g_exponent", "gamma_g_exponent", ONSET_ARCH),
    ("b_onset_all", "b_onset", "all"),
    ("b_onset", "b_onset", ONSET_ARCH),
    ("gamma_c_2d_3d", "gamma_c_2d_3d", "global"),
    ("gamma_c_2d_3d_111", "gamma_c_2d_3d_111", "global"),
    ("gamma_c_mikado_2d", "gamma_c_mikado_2d", "global"),
    ("gamma_c_2d_3d_tension", "gamma_c_2d_3d_tension", "global"),
    ("gamma_c_2d_3d_bracket", "gamma_c_2d_3d_bracket", "global"),
    (
        "gamma_c_2d_3d_111_tension",
        "gamma_c_2d_3d_111_tension",
        "global",
    ),
    (
        "gamma_c_2d_3d_111_bracket",
        "gamma_c_2d_3d_111_bracket",
        "global",
    ),
    (
        "gamma_c_mikado_2d_tension",
        "gamma_c_mikado_2d_tension",
        "global",
    ),
    (
        "gamma_c_mikado_2d_bracket",
        "gamma_c_mikado_2d_bracket",
        "global",
    ),
    ("size_step_gamma_c", "size_step_gamma_c", "global"),
    ("size_step_g", "size_step_g", "global"),
];

/// Measurements keyed by claim id from the fit rows of `ALIASES`: the first finite row wins;
/// a NaN row (its method says why) is kept as "not measured" until a finite one comes.
pub fn measurements(fits: &[FitRow]) -> BTreeMap<String, Measurement> {
    let mut out: BTreeMap<String, Measurement> = BTreeMap::new();
    for f in fits {
        for (id, _, _) in ALIASES
            .iter()
            .filter(|(_, q, s)| *q == f.quantity && *s == f.scope)
        {
            let m = if f.value.is_finite() {
                Measurement {
                    value: f.value,
                    error: f.stderr,
                    note: format!("{}: {}", f.scope, f.method),
                }
            } else {
                not_measured(format!("{}: {}", f.scope, f.method))
            };
            match out.get(*id) {
                Some(old) if old.value.is_finite() || !m.value.is_finite() => {}
                _ => {
                    out.insert(id.to_string(), m);
                }
            }
        }
    }
    out
}

/// Claim `id` (or a superseded row beside it, `family_of`) measured on the declared family.
pub fn measure_family(t: &Tables, id: &str, fam: &Family, s: &FitOptions) -> Measurement {
    let branch = |q| bend_branch_claim(t, fam, q, s);
    match id {
        "g_kappa_bend" => g_kappa_branch(t, &fam.set, Side::Bend, MIN_BRANCH_KAPPA, s),
        "g_kappa_stretch" => g_kappa_branch(t, &fam.set, Side::Stretch, STRETCH_MIN_KAPPA, s),
        "g_kappa_stretch_v1" => modulus_slope(t, &fam.set, false, s),
        "sigma_gamma" => small_strain_slope(t, fam, false),
        "tau_gamma2" => small_strain_slope(t, fam, true),
        "sigma_gamma_v1" => from_fit(t, "sigma_gamma", fam),
        "gamma0_rigid" => gamma0_rigid(t, fam),
        "gamma0_rigid_v2" => from_fit(t, "gamma0_rigid", fam),
        "onset_stress_kappa" => branch(BranchQuantity::OnsetStressSlope),
        "onset_stress_ratio" => branch(BranchQuantity::OnsetStressRatio),
        "onset_stress_ratio_v1" => branch(BranchQuantity::CrossingStressRatio),
        "u_s_kappa" => branch(BranchQuantity::StretchEnergySlope),
        "u_b_kappa" => branch(BranchQuantity::BendEnergySlope),
        "free_normal" => free_normal_two_sided(t, fam),
        "free_normal_v1" => free_normal(t, fam),
        "softening_dip" | "softening_absent_z32" | "softening_undulated" => {
            softening_vs_initial(t, fam)
        }
        "softening_undulated_v1" => from_fit(t, "softening_undulated", fam),
        "excess_peak_gamma_c" => excess_peak_at_gamma_c(t, fam),
        _ => from_fit(t, id, fam),
    }
}

/// Every measurement of the scorecard (see the module doc for which rule wins). Errors are
/// kept only where every set of the inputs has at least `MIN_REALIZATIONS_FOR_ERROR`
/// realizations (docs/claims.md, "Errors").
pub fn measure_all(
    t: &Tables,
    fams: &BTreeMap<String, Family>,
    s: &FitOptions,
) -> BTreeMap<String, Measurement> {
    let mut out = measurements(&t.fits);
    for c in CLAIMS {
        let base = family_of(c.id);
        if family_kind(base).is_none() {
            continue;
        }
        let m = match fams.get(base) {
            Some(fam) => measure_family(t, c.id, fam, s),
            None => not_measured("no family declared in [profile.<p>.claims.families]"),
        };
        out.insert(c.id.to_string(), m);
    }
    let (exponent, spread) = window_chi_claims(t);
    out.insert("chi_l_exponent".into(), exponent);
    out.insert("chi_gamma0".into(), spread);
    out.insert(
        "stiffening_relation".into(),
        stiffening_relation_on_window(t, Relation::PaperChi),
    );
    out.insert(
        "stiffening_relation_cv".into(),
        stiffening_relation_on_window(t, Relation::CrossValidated),
    );
    out.insert(
        "stiffening_relation_split".into(),
        stiffening_relation_on_window(t, Relation::Split),
    );
    out.insert("stiffening_relation_v1".into(), stiffening_relation(t));
    out.insert("zeta_mikado".into(), mikado_zeta(t, s));
    out.insert("g_collapse_2d_3d".into(), density_collapse_2d_3d(t));
    let n = t.min_realizations();
    if n < MIN_REALIZATIONS_FOR_ERROR {
        for m in out.values_mut().filter(|m| m.error.is_finite()) {
            m.error = f64::NAN;
            m.note.push_str(&format!(
                "; no error shown (sets with {n} < {MIN_REALIZATIONS_FOR_ERROR} realizations)"
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(value: f64, method: &str) -> FitRow {
        FitRow {
            quantity: "gamma_c_mikado_2d".into(),
            scope: "global".into(),
            value,
            stderr: f64::NAN,
            ci_low: f64::NAN,
            ci_high: f64::NAN,
            n: 2,
            method: method.into(),
        }
    }

    #[test]
    fn an_unresolved_fit_row_is_not_measured_with_its_reason() {
        let m = measurements(&[row(f64::NAN, "gamma_c(mikado_z36) unresolved: stalled")]);
        let c = &m["gamma_c_mikado_2d"];
        assert!(c.value.is_nan());
        assert!(
            c.note
                .starts_with("not measured: global: gamma_c(mikado_z36) unresolved")
        );
    }

    #[test]
    fn a_finite_row_wins_over_a_nan_row_in_either_order() {
        for fits in [
            vec![row(f64::NAN, "a"), row(0.5, "b")],
            vec![row(0.5, "b"), row(f64::NAN, "a")],
        ] {
            assert_eq!(measurements(&fits)["gamma_c_mikado_2d"].value, 0.5);
        }
    }
}
