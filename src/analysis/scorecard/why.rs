//! What is known to keep a claim from being reproduced in fibernet: shown beside every
//! "not reproduced" row of the scorecard (results/CLAIMS.md). Every number in these texts is
//! computed here from the claims task's own tables and measurements, so it is the run's
//! (issue 31); what the tables cannot show is said without numbers.

use std::collections::BTreeMap;

use crate::analysis::frames::ObservableRow;
use crate::analysis::scorecard::claims::Measurement;
use crate::analysis::scorecard::tables::Tables;

/// The explanation of row `id` (empty where none is known), from the run's tables `t` and
/// measurements `m` (keyed by claim id).
pub fn why(id: &str, t: &Tables, m: &BTreeMap<String, Measurement>) -> String {
    let value = |id: &str| m.get(id).map(|x| x.value).filter(|v| v.is_finite());
    match id {
        "zeta_lattice" | "l_r" | "zeta_mikado" => {
            "finite size: the collapse needs several L/l_c decades on the bend branch".into()
        }
        "l_r_lc" => match (value("l_r_lc"), value("l_r")) {
            (Some(lc), Some(l0)) => format!(
                "unit of L_r: the lattice collapse gives L_r = {} l_c = {} l_0 (mean l_c = {} \
                 l_0); compare the paper's 2.94 with {} l_0 (row l_r), the second reading",
                sig(lc),
                sig(l0),
                sig(l0 / lc),
                sig(l0)
            ),
            _ => String::new(),
        },
        "a_gamma_g_all" | "gamma_g_exponent_all" | "b_onset_all" => onset_amplitudes(t),
        "gamma0_rigid" => match value("gamma0_rigid_v2") {
            Some(v) => format!(
                "no |tau| = |sigma| crossing on the curve the rule reads (note); the session-4 \
                 rule with the K = 2G fallback gives {} (row gamma0_rigid_v2)",
                sig(v)
            ),
            None => String::new(),
        },
        "tau_gamma2" => {
            "finite networks: the odd part of tau is removed only to leading order by the ±gamma \
             average"
                .into()
        }
        "stiffness_sigma_half" => {
            "K saturates at the largest strains (aligned fibers, linear springs), and the window \
             gamma >= 3 gamma_c reaches gamma = 10: a hypothesis, not measured by this row"
                .into()
        }
        "chi_l_exponent" | "chi_gamma0" => chi_by_family(t),
        "stiffening_relation" | "stiffening_relation_split" => match (
            value("stiffening_relation"),
            value("stiffening_relation_split"),
        ) {
            (Some(a), Some(b)) => format!(
                "with the paper's chi = (L/l_c)^2 the median deviation over W is {} (per curve \
                 in the note); with chi fitted on the lower half of W and scored on the upper \
                 half (row stiffening_relation_split) it is {}",
                sig(a),
                sig(b)
            ),
            _ => String::new(),
        },
        "softening_absent_z32" => match value(id) {
            Some(v) => format!(
                "the largest dip over kappa_tilde is {}% below K(gamma_min) (per kappa_tilde in \
                 the note); the paper reports no dip at z = 3.2; not understood",
                sig(100.0 * v)
            ),
            None => String::new(),
        },
        "softening_undulated_v1" => {
            "superseded: its G is the median of the first three K, so a curve rising from its \
             first strain reads as a dip; the scored rule (softening_undulated) compares with \
             K(gamma_min)"
                .into()
        }
        "excess_peak_gamma_c" => {
            "the excess-length peak is read on the smallest kappa_tilde swept only".into()
        }
        "g_collapse_2d_3d" => collapse_lengths(t, value(id)),
        "gamma_c_2d_3d" | "gamma_c_2d_3d_tension" | "gamma_c_2d_3d_bracket" => {
            gamma_c_readings(t, &["triangular", "fcc"], 3.2)
        }
        "gamma_c_mikado_2d" | "gamma_c_mikado_2d_tension" | "gamma_c_mikado_2d_bracket" => {
            gamma_c_readings(t, &["mikado", "triangular"], 3.6)
        }
        _ => String::new(),
    }
}

/// Three significant digits.
fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// The ensemble rows of fixed-boundary sets, one per set: the row at the smallest κ̃ > 0.
fn smallest_kappa_rows(t: &Tables) -> Vec<&ObservableRow> {
    let mut by_set: BTreeMap<&str, &ObservableRow> = BTreeMap::new();
    for o in t
        .observables
        .iter()
        .filter(|o| o.realization < 0 && o.mode == "fixed" && o.kappa_tilde > 0.0)
    {
        let e = by_set.entry(o.set.as_str()).or_insert(o);
        if o.kappa_tilde < e.kappa_tilde {
            *e = o;
        }
    }
    by_set.into_values().collect()
}

/// A = γ₀ (L/l_c)² per family at its smallest κ̃, by the crossing and by the chained rule.
fn onset_amplitudes(t: &Tables) -> String {
    let per: Vec<String> = smallest_kappa_rows(t)
        .iter()
        .map(|o| {
            let a = |g: Option<f64>| g.map_or("-".into(), |g| sig(g * o.l_over_lc.powi(2)));
            match o.gamma_0_rule.as_str() {
                "crossing" => format!("{} {}", o.set, a(o.gamma_0_crossing)),
                rule => format!(
                    "{} {} (by the chained rule's {rule}: {})",
                    o.set,
                    a(o.gamma_0_crossing),
                    a(o.gamma_0)
                ),
            }
        })
        .collect();
    format!(
        "A = gamma_0 (L/l_c)^2 per family at its smallest kappa_tilde, gamma_0 by the |tau| = \
         |sigma| crossing ('-': none): {}",
        per.join(", ")
    )
}

/// χ against (L/l_c)² and χ γ₀ (K = 2G) per family at its smallest κ̃.
fn chi_by_family(t: &Tables) -> String {
    let per: Vec<String> = smallest_kappa_rows(t)
        .iter()
        .filter_map(|o| {
            let chi = o.chi?;
            let g0 = o.gamma_0_k2g.map_or("-".into(), |g| sig(chi * g));
            Some(format!(
                "{} {} vs {} (chi gamma_0 {g0})",
                o.set,
                sig(chi),
                sig(o.l_over_lc.powi(2))
            ))
        })
        .collect();
    format!(
        "chi against (L/l_c)^2 per family at its smallest kappa_tilde: {}",
        per.join(", ")
    )
}

/// The G l_c²/(ρ̃κ) ratio and the two lattices' mean l_c.
fn collapse_lengths(t: &Tables, ratio: Option<f64>) -> String {
    let l_c = |arch: &str| {
        t.observables
            .iter()
            .find(|o| o.arch == arch && (o.z - 3.2).abs() < 0.05)
            .map(|o| (o.set.clone(), o.l_c))
    };
    match (ratio, l_c("triangular"), l_c("fcc")) {
        (Some(r), Some((s2, l2)), Some((s3, l3))) => format!(
            "not understood: on the bend branch G l_c^2/(rho_tilde kappa) of {s2} is {}x that \
             of {s3}; mean l_c {} and {} l_0",
            sig(r),
            sig(l2),
            sig(l3)
        ),
        _ => String::new(),
    }
}

/// The three γ_c readings of the families of `archs` at coordination `z` (κ = 0 rows).
fn gamma_c_readings(t: &Tables, archs: &[&str], z: f64) -> String {
    let reading = |v: Option<f64>, e: Option<f64>| match (v, e) {
        (Some(v), Some(e)) if e.is_finite() => format!("{} ± {}", sig(v), sig(e)),
        (Some(v), _) => sig(v),
        (None, _) => "-".into(),
    };
    let per: Vec<String> = archs
        .iter()
        .filter_map(|arch| {
            let o = t.observables.iter().find(|o| {
                o.arch == *arch
                    && (o.z - z).abs() < 0.05
                    && o.mode == "fixed"
                    && o.realization < 0
                    && o.kappa_tilde == 0.0
            })?;
            Some(format!(
                "{}: onset {}, first tension {}, bracket {} ({} rigidity tasks)",
                o.set,
                reading(o.gamma_c, o.gamma_c_err),
                reading(o.gamma_c_tension, o.gamma_c_tension_err),
                reading(o.gamma_c_bracket, o.gamma_c_bracket_err),
                o.gamma_c_tasks
            ))
        })
        .collect();
    format!(
        "gamma_c per family (median over realizations and ±gamma; errors from >= 5 \
         realizations): {}",
        per.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits() {
        assert_eq!(sig(0.15640), "0.156");
        assert_eq!(sig(2.9142), "2.91");
        assert_eq!(sig(486.03), "486");
        assert_eq!(sig(-2.241), "-2.24");
    }

    #[test]
    fn the_l_r_text_carries_the_run_numbers_not_fixed_ones() {
        let m: BTreeMap<String, Measurement> = [("l_r_lc", 2.0), ("l_r", 3.0)]
            .into_iter()
            .map(|(k, v)| {
                let x = Measurement {
                    value: v,
                    error: f64::NAN,
                    note: String::new(),
                };
                (k.to_string(), x)
            })
            .collect();
        let w = why("l_r_lc", &Tables::default(), &m);
        assert!(
            w.contains("L_r = 2.00 l_c = 3.00 l_0 (mean l_c = 1.50 l_0)"),
            "{w}"
        );
        assert!(why("l_r_lc", &Tables::default(), &BTreeMap::new()).is_empty());
    }
}
