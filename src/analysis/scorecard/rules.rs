//! The claims measured under the pre-registered definitions of docs/claims.md (2026-12-17):
//! the κ̃× branches of G(κ̃), the small-strain slopes below min(1e-2, γ₀/3), γ₀ by one rule
//! alone, the stiffening window W = (γ₀ by K = 2G, γ_c registered) with ≥ 8 recorded strains,
//! Eq. 17 with the paper's χ = (L/l_c)² and out of sample, the two-sided free-normal test and
//! the softening dip against K at the smallest strain. The superseded definitions beside them
//! stay in `measures`.

use super::tables::{Family, Scan, Tables, ensemble_at, not_measured};
use crate::analysis::curve::branches::{Side, branch_slope, crossover_branch, slope_on};
use crate::analysis::curve::linear::softening_dip;
use crate::analysis::curve::susceptibility::{chi_exponent, chi_gamma0_spread};
use crate::analysis::curve::window::{
    deviation_cross_validated, deviation_split, deviation_with, window, window_chi,
};
use crate::analysis::definitions::{
    Gamma0Rule, MIN_BRANCH_KAPPA, ONSET_STRESS_GAMMA_0, RIGID_KAPPA_TILDE, SMALL_STRAIN,
    WINDOW_GAMMA_0, definition,
};
use crate::analysis::ensemble::CurvePoint;
use crate::analysis::error::AnalysisError;
use crate::analysis::fit::fit_options::FitOptions;
use crate::analysis::frames::ObservableRow;
use crate::analysis::regression::{median, power_law};
use crate::analysis::scorecard::claims::Measurement;

/// A value without an error, with its rule.
fn plain(value: f64, note: String) -> Measurement {
    Measurement {
        value,
        error: f64::NAN,
        note,
    }
}

/// `set`'s converged linear responses at κ > 0 as a scan of G over κ.
fn linear_scan(t: &Tables, set: &str) -> Scan {
    Scan::new(
        t.linear
            .iter()
            .filter(|p| p.set == set && p.converged && p.kappa_tilde > 0.0)
            .map(|p| (p.realization, p.kappa_tilde, vec![p.g]))
            .collect(),
    )
}

/// The κ̃ of `set`'s linear responses on `side` of κ̃×, from the realization means of G at
/// each κ̃ (on Mikado, realizations at one κ̃ have different κ).
fn branch_kappas(t: &Tables, set: &str, side: Side) -> (Option<f64>, Vec<f64>) {
    let scan = linear_scan(t, set);
    let (kappa, g) = scan.mean_by_kappa(&(0..scan.realizations()).collect::<Vec<_>>());
    let Some(g) = g.first() else {
        return (None, Vec::new());
    };
    let (x, idx) = crossover_branch(&kappa, g, side);
    (x, idx.into_iter().map(|i| kappa[i]).collect())
}

/// G ∼ κ̃ (bend) or ∼ κ̃⁰ (stretch): the slope of ln G vs ln κ̃ on that side of κ̃×, with at
/// least `need` κ̃ there.
pub fn g_kappa_branch(
    t: &Tables,
    set: &str,
    side: Side,
    need: usize,
    s: &FitOptions,
) -> Measurement {
    let rule = format!(
        "{set}: log-log OLS of the linear-response G over kappa_tilde on the {} branch (kappa_tilde {} of kappa_x = G(max) kappa_min/G(min)), >= {need} kappa_tilde",
        if side == Side::Bend {
            "bend"
        } else {
            "stretch"
        },
        if side == Side::Bend {
            "<= 1/10"
        } else {
            ">= 10x"
        },
    );
    linear_scan(t, set).estimate(s, &rule, |kappa_tilde, c| {
        branch_slope(kappa_tilde, &c[0], side, need).map(|f| f.slope)
    })
}

/// The ensemble row and curve of `fam` at its smallest κ̃ > 0.
fn smallest_kappa<'a>(
    t: &'a Tables,
    fam: &Family,
    mode: &str,
) -> Option<(&'a ObservableRow, &'a [CurvePoint])> {
    let kappa_tilde = t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == mode && o.realization < 0 && o.kappa_tilde > 0.0)
        .map(|o| o.kappa_tilde)
        .reduce(f64::min)?;
    ensemble_at(t, &fam.set, mode, kappa_tilde)
}

/// σ ∼ γ (`tau` false) or −τ ∼ γ² (`tau` true) at small strain: the log–log slope over the
/// resolved run of the ensemble curve from γ_min to min(1e-2, γ₀/3), γ₀ by K = 2G (1e-2 where
/// there is none), at the smallest κ̃ > 0; at least 4 strains, every one with σ > 0 (τ < 0).
pub fn small_strain_slope(t: &Tables, fam: &Family, tau: bool) -> Measurement {
    let mode = fam.mode.as_deref().unwrap_or("fixed");
    let Some((o, c)) = smallest_kappa(t, fam, mode) else {
        return not_measured(format!(
            "{}: no ensemble curve at kappa_tilde > 0",
            fam.scope()
        ));
    };
    let w = SMALL_STRAIN;
    let end = WINDOW_GAMMA_0
        .gamma_0(o)
        .map_or(w.max, |g0| w.max.min(g0 / w.onset_factor));
    let pts: Vec<&CurvePoint> = c
        .iter()
        .take_while(|p| p.resolved)
        .filter(|p| p.gamma <= end)
        .collect();
    let rule = format!(
        "{}: log-log OLS of {} vs gamma on the ensemble curve at kappa_tilde = {}, gamma <= {end:.3e} = min(1e-2, gamma_0(K = 2G)/3), {} strains; error not estimated (ensemble curve)",
        fam.scope(),
        if tau { "-tau" } else { "sigma" },
        o.kappa_tilde,
        pts.len()
    );
    if pts.len() < w.min_points {
        return not_measured(format!("{rule}: fewer than {} strains", w.min_points));
    }
    let x: Vec<f64> = pts.iter().map(|p| p.gamma).collect();
    let y: Vec<f64> = pts
        .iter()
        .map(|p| if tau { -p.tau } else { p.sigma })
        .collect();
    if y.iter().any(|v| !(*v > 0.0)) {
        return not_measured(format!(
            "{rule}: a strain with {} <= 0",
            if tau { "-tau" } else { "sigma" }
        ));
    }
    match power_law("small-strain slope", &x, &y) {
        Ok(f) => plain(f.slope, rule),
        Err(e) => not_measured(format!("{rule}: {e}")),
    }
}

/// The γ₀ rule registered for gamma0_rigid.
fn rigid_rule() -> Gamma0Rule {
    definition("gamma0_rigid")
        .and_then(|d| d.gamma_0)
        .expect("gamma0_rigid has a registered gamma_0 rule")
}

/// γ₀ → 1: γ₀ by the crossing alone on the ensemble curve at κ̃ = 0.1.
pub fn gamma0_rigid(t: &Tables, fam: &Family) -> Measurement {
    let mode = fam.mode.as_deref().unwrap_or("fixed");
    let rule = format!(
        "{}: gamma_0 by the |tau| = |sigma| crossing alone (no fallback) on the ensemble curve at kappa_tilde = {RIGID_KAPPA_TILDE}",
        fam.scope()
    );
    match ensemble_at(t, &fam.set, mode, RIGID_KAPPA_TILDE) {
        None => not_measured(format!("{rule}: no such curve")),
        Some((o, _)) => match rigid_rule().gamma_0(o) {
            Some(g0) => plain(g0, rule),
            None => not_measured(format!(
                "{rule}: no crossing (resolved to gamma = {:?})",
                o.resolved_to
            )),
        },
    }
}

/// Which onset or energy quantity a bend-branch claim uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BranchQuantity {
    /// Slope of ln σ₀ vs ln κ̃, σ₀ at γ₀ by K = 2G.
    OnsetStressSlope,
    /// Median of σ/(−τ) at γ₀ by K = 2G.
    OnsetStressRatio,
    /// Median of σ/(−τ) at γ₀ by the crossing (= 1 by construction).
    CrossingStressRatio,
    /// Slope of ln U_s vs ln κ̃ at the smallest strain.
    StretchEnergySlope,
    /// Slope of ln U_b vs ln κ̃ at the smallest strain.
    BendEnergySlope,
}

/// A quantity of `fam`'s per-realization observables over the κ̃ of its set's bend branch
/// (κ̃ ≤ κ̃×/10 from the linear responses), at least `MIN_BRANCH_KAPPA` of them.
pub fn bend_branch_claim(
    t: &Tables,
    fam: &Family,
    q: BranchQuantity,
    s: &FitOptions,
) -> Measurement {
    let mode = fam.mode.as_deref().unwrap_or("fixed");
    let (x, kappas) = branch_kappas(t, &fam.set, Side::Bend);
    let Some(x) = x else {
        return not_measured(format!(
            "{}: no linear responses of {} for kappa_x",
            fam.scope(),
            fam.set
        ));
    };
    let kappa_tilde = branch_kappa_tildes(t, &fam.set, mode, &kappas);
    let rows = t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == mode && o.realization >= 0)
        .filter(|o| kappa_tilde.contains(&o.kappa_tilde))
        .map(|o| {
            let v = |x: Option<f64>| x.unwrap_or(f64::NAN);
            let ratio = |s: Option<f64>, t: Option<f64>| match (s, t) {
                (Some(s), Some(t)) if t < 0.0 => s / -t,
                _ => f64::NAN,
            };
            let (onset, crossing) = (
                ONSET_STRESS_GAMMA_0.stresses(o),
                Gamma0Rule::Crossing.stresses(o),
            );
            let value = match q {
                BranchQuantity::OnsetStressSlope => v(onset.0),
                BranchQuantity::OnsetStressRatio => ratio(onset.0, onset.1),
                BranchQuantity::CrossingStressRatio => ratio(crossing.0, crossing.1),
                BranchQuantity::StretchEnergySlope => v(o.u_s_linear),
                BranchQuantity::BendEnergySlope => v(o.u_b_linear),
            };
            (o.realization, o.kappa_tilde, vec![value])
        })
        .collect();
    let what = match q {
        BranchQuantity::OnsetStressSlope => {
            "log-log OLS of sigma_0 (at gamma_0 by K = 2G) over kappa_tilde"
        }
        BranchQuantity::OnsetStressRatio => {
            "median over kappa_tilde of sigma/(-tau) at gamma_0 by K = 2G"
        }
        BranchQuantity::CrossingStressRatio => {
            "median over kappa_tilde of sigma/(-tau) at gamma_0 by the crossing"
        }
        BranchQuantity::StretchEnergySlope => {
            "log-log OLS of U_s at the smallest strain over kappa_tilde"
        }
        BranchQuantity::BendEnergySlope => {
            "log-log OLS of U_b at the smallest strain over kappa_tilde"
        }
    };
    let rule = format!(
        "{}: {what}, bend branch kappa_tilde <= kappa_x/10 of the linear responses ({} kappa_tilde: {kappa_tilde:?}; kappa_x {x:.3e})",
        fam.scope(),
        kappa_tilde.len()
    );
    Scan::new(rows).estimate(s, &rule, |kappa_tilde, c| {
        let ok: Vec<usize> = (0..kappa_tilde.len())
            .filter(|&i| c[0][i].is_finite())
            .collect();
        if ok.len() < MIN_BRANCH_KAPPA {
            return Err(AnalysisError::TooFew {
                name: "bend-branch kappa_tilde with the quantity measured",
                have: ok.len(),
                need: MIN_BRANCH_KAPPA,
            });
        }
        match q {
            BranchQuantity::OnsetStressRatio | BranchQuantity::CrossingStressRatio => {
                let r: Vec<f64> = ok.iter().map(|&i| c[0][i]).collect();
                Ok(median(&r).expect("at least MIN_BRANCH_KAPPA values"))
            }
            _ => slope_on("quantity vs kappa_tilde", kappa_tilde, &c[0], &ok).map(|f| f.slope),
        }
    })
}

/// The observables' κ̃ of `set`/`mode` that are among the linear responses' `kappas` (κ̃).
fn branch_kappa_tildes(t: &Tables, set: &str, mode: &str, kappas: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = t
        .observables
        .iter()
        .filter(|o| o.set == set && o.mode == mode && o.kappa_tilde > 0.0)
        .filter(|o| {
            kappas
                .iter()
                .any(|k| (k / o.kappa_tilde - 1.0).abs() < 1e-6)
        })
        .map(|o| o.kappa_tilde)
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// One curve's stiffening window: its ensemble row, the window points (|τ|, K) and G.
struct Window<'a> {
    o: &'a ObservableRow,
    points: Vec<(f64, f64)>,
    g: f64,
}

/// The window W = (γ₀ by K = 2G, the registered γ_c) of an ensemble curve, or why there is none.
fn window_of<'a>(o: &'a ObservableRow, c: &[CurvePoint]) -> Result<Window<'a>, String> {
    let g = o.g.filter(|g| *g > 0.0).ok_or("no G")?;
    let g0 = WINDOW_GAMMA_0.gamma_0(o).ok_or("no gamma_0 (K = 2G)")?;
    let gc = o
        .gamma_c
        .ok_or_else(|| format!("gamma_c unresolved ({})", o.gamma_c_note))?;
    if g0 >= gc {
        return Err(format!("no window: gamma_0 = {g0:.4} >= gamma_c = {gc:.4}"));
    }
    let points = window(c, g0, gc).map_err(|e| format!("window ({g0:.4}, {gc:.4}): {e}"))?;
    Ok(Window { o, points, g })
}

/// The fixed-boundary ensemble rows with κ̃ > 0 of every set (`lattice_only`: 2D lattices).
fn fixed_rows(t: &Tables, lattice_only: bool) -> Vec<&ObservableRow> {
    let mut rows: Vec<&ObservableRow> = t
        .observables
        .iter()
        .filter(|o| o.mode == "fixed" && o.realization < 0 && o.kappa_tilde > 0.0)
        .filter(|o| !lattice_only || o.arch == "triangular")
        .collect();
    rows.sort_by(|a, b| {
        (&a.set, a.kappa_tilde)
            .partial_cmp(&(&b.set, b.kappa_tilde))
            .expect("finite")
    });
    rows
}

/// χ over W at the smallest κ̃ > 0 of each fixed-boundary 2D-lattice family with a resolved W:
/// (set, L/l_c, γ₀ by K = 2G, χ), and the families left out with why.
fn window_chis(t: &Tables) -> (Vec<(String, f64, f64, f64)>, Vec<String>) {
    let (mut ok, mut out) = (Vec::new(), Vec::new());
    let rows = fixed_rows(t, true);
    let mut sets: Vec<&str> = rows.iter().map(|o| o.set.as_str()).collect();
    sets.dedup();
    for set in sets {
        let o = rows
            .iter()
            .find(|o| o.set == set)
            .expect("a row of the set");
        let r = ensemble_at(t, set, "fixed", o.kappa_tilde)
            .ok_or("no ensemble curve".to_string())
            .and_then(|(o, c)| window_of(o, c))
            .and_then(|w| {
                let g0 = WINDOW_GAMMA_0
                    .gamma_0(w.o)
                    .expect("a window has its gamma_0");
                window_chi(&w.points, w.g)
                    .map(|chi| (w.o.l_over_lc, g0, chi))
                    .map_err(|e| e.to_string())
            });
        match r {
            Ok((l, g0, chi)) => ok.push((set.to_string(), l, g0, chi)),
            Err(e) => out.push(format!("{set} (kappa_tilde {}): {e}", o.kappa_tilde)),
        }
    }
    (ok, out)
}

/// χ = (L/l_c)² (exponent of χ vs L/l_c) and χ ∼ 1/γ₀ (max/min of χ·γ₀), χ over W.
pub fn window_chi_claims(t: &Tables) -> (Measurement, Measurement) {
    let (ok, left_out) = window_chis(t);
    let used: Vec<String> = ok
        .iter()
        .map(|(s, l, g0, c)| format!("{s} (L/l_c = {l:.3}, gamma_0 = {g0:.4}, chi = {c:.3})"))
        .collect();
    let mut note = format!(
        "chi = |tau|-weighted median of (K - G)/|tau| over the resolved strains inside W = (gamma_0 by K = 2G, gamma_c at the onset of extensive rigidity), >= 8 of them, at the smallest kappa_tilde > 0 of each fixed-boundary 2D lattice: {}; error not estimated (ensemble curves)",
        used.join(", ")
    );
    if !left_out.is_empty() {
        note.push_str(&format!("; left out: {}", left_out.join("; ")));
    }
    let l: Vec<f64> = ok.iter().map(|r| r.1).collect();
    let g0: Vec<f64> = ok.iter().map(|r| r.2).collect();
    let chi: Vec<f64> = ok.iter().map(|r| r.3).collect();
    let m = |r: Result<f64, AnalysisError>, rule: &str| match r {
        Ok(v) => plain(v, format!("{rule}; {note}")),
        Err(e) => not_measured(format!("{rule}: {e}; {note}")),
    };
    (
        m(
            chi_exponent(&l, &chi).map(|f| f.slope),
            "log-log OLS of chi vs L/l_c over families",
        ),
        m(
            chi_gamma0_spread(&chi, &g0),
            "max/min of chi gamma_0 over families",
        ),
    )
}

/// How Eq. 17 is scored on a window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// With the paper's χ = (L/l_c)² (Eq. 18).
    PaperChi,
    /// χ fitted on the odd-indexed strains of W, scored on the even-indexed ones.
    CrossValidated,
    /// χ fitted on the lower half of W's strains, scored on the upper half.
    Split,
}

/// K ≈ G + χ|τ| (Eq. 17): the median over every fixed-boundary family and κ̃ > 0 with a
/// resolved W of the median |K − G − χ|τ||/K over W.
pub fn stiffening_relation_on_window(t: &Tables, how: Relation) -> Measurement {
    let (mut devs, mut used, mut left_out) = (Vec::new(), Vec::new(), Vec::new());
    for o in fixed_rows(t, false) {
        let r = ensemble_at(t, &o.set, "fixed", o.kappa_tilde)
            .ok_or("no ensemble curve".to_string())
            .and_then(|(o, c)| window_of(o, c))
            .and_then(|w| match how {
                Relation::PaperChi => Ok(deviation_with(&w.points, w.g, w.o.l_over_lc.powi(2))),
                Relation::CrossValidated => {
                    deviation_cross_validated(&w.points, w.g).map_err(|e| e.to_string())
                }
                Relation::Split => deviation_split(&w.points, w.g).map_err(|e| e.to_string()),
            });
        match r {
            Ok(d) => {
                devs.push(d);
                used.push(format!("{} k{} {d:.3}", o.set, o.kappa_tilde));
            }
            Err(e) => left_out.push(format!("{} k{}: {e}", o.set, o.kappa_tilde)),
        }
    }
    let chi = match how {
        Relation::PaperChi => "chi = (L/l_c)^2 (Eq. 18)",
        Relation::CrossValidated => {
            "chi fitted on the odd-indexed strains of W, scored on the even-indexed"
        }
        Relation::Split => "chi fitted on the lower half of W's strains, scored on the upper half",
    };
    let note = format!(
        "median over (family, kappa_tilde) of median |K - G - chi|tau||/K over W = (gamma_0 by K = 2G, gamma_c at the onset of extensive rigidity), >= 8 strains; {chi}: {}; left out: {}; error not estimated (ensemble curves)",
        used.join(", "),
        if left_out.is_empty() {
            "none".to_string()
        } else {
            left_out.join("; ")
        }
    );
    match median(&devs) {
        Some(v) => plain(v, note),
        None => not_measured(format!("no curve with a resolved window; {note}")),
    }
}

/// The κ = 0 γ_c of `set`'s fixed-boundary sweeps (every ensemble row carries it).
fn fixed_gamma_c(t: &Tables, set: &str) -> Option<f64> {
    t.observables
        .iter()
        .filter(|o| o.set == set && o.mode == "fixed" && o.realization < 0)
        .find_map(|o| o.gamma_c)
}

/// Free normal boundaries (Fig. 9b): max |ln(K/G)| over the resolved strains γ < γ_c of every
/// κ̃ > 0 curve of the family, G of its own curve, γ_c of the set's fixed-boundary κ = 0 sweeps.
pub fn free_normal_two_sided(t: &Tables, fam: &Family) -> Measurement {
    let mode = fam.mode.as_deref().unwrap_or("free");
    let Some(gamma_c) = fixed_gamma_c(t, &fam.set) else {
        return not_measured(format!("{}: no gamma_c of {}/fixed", fam.scope(), fam.set));
    };
    let (mut worst, mut range) = (Vec::new(), Vec::new());
    for o in t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == mode && o.realization < 0 && o.kappa_tilde > 0.0)
    {
        let (Some((o, c)), Some(g)) = (ensemble_at(t, &fam.set, mode, o.kappa_tilde), o.g) else {
            continue;
        };
        let r: Vec<f64> = c
            .iter()
            .filter(|p| p.resolved && p.gamma < gamma_c && g > 0.0)
            .map(|p| p.stiffness / g)
            .collect();
        let (lo, hi) = r
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
        if !r.is_empty() && lo > 0.0 {
            worst.push(lo.ln().abs().max(hi.ln().abs()));
            range.push(format!("k{}: K/G {lo:.3} .. {hi:.3}", o.kappa_tilde));
        } else if !r.is_empty() {
            worst.push(f64::INFINITY);
            range.push(format!("k{}: K/G reaches {lo:.3} <= 0", o.kappa_tilde));
        }
    }
    let rule = format!(
        "{}: max over kappa_tilde > 0 of max |ln(K/G)| for gamma < gamma_c = {gamma_c:.4} ({}/fixed, onset of extensive rigidity); {}; error not estimated (ensemble curves)",
        fam.scope(),
        fam.set,
        range.join(", ")
    );
    match worst.iter().copied().reduce(f64::max) {
        Some(v) => plain(v, rule),
        None => not_measured(format!("{rule}: no resolved strain below gamma_c")),
    }
}

/// The softening dip against K at the smallest strain: 1 − min K/K(γ_min) over the resolved
/// run before K first exceeds 2K(γ_min), the maximum over the family's κ̃ > 0 curves.
pub fn softening_vs_initial(t: &Tables, fam: &Family) -> Measurement {
    let Some(mode) = fam.mode.as_deref() else {
        return not_measured(format!("{}: no protocol declared", fam.scope()));
    };
    let mut dips = Vec::new();
    for o in t
        .observables
        .iter()
        .filter(|o| o.set == fam.set && o.mode == mode && o.realization < 0 && o.kappa_tilde > 0.0)
    {
        let Some((_, c)) = ensemble_at(t, &fam.set, mode, o.kappa_tilde) else {
            continue;
        };
        let stiffness: Vec<f64> = c
            .iter()
            .take_while(|p| p.resolved)
            .map(|p| p.stiffness)
            .collect();
        if let Some(&stiffness_initial) = stiffness.first()
            && let Ok(d) = softening_dip(&stiffness, stiffness_initial)
        {
            dips.push((o.kappa_tilde, d));
        }
    }
    let rule = format!(
        "{}: max over kappa_tilde > 0 of 1 - min K/K(gamma_min) before K exceeds 2 K(gamma_min) (ensemble curves, resolved run from gamma_min): {}; error not estimated",
        fam.scope(),
        dips.iter()
            .map(|(kappa_tilde, d)| format!("k{kappa_tilde} {d:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    match dips.iter().map(|d| d.1).reduce(f64::max) {
        Some(v) => plain(v, rule),
        None => not_measured(format!("{rule}: no curve")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::frames::CurveKey;

    fn settings() -> FitOptions {
        FitOptions {
            resamples: 50,
            seed: 3,
            kappa_tilde_max: f64::INFINITY,
        }
    }

    fn fam(set: &str, mode: &str) -> Family {
        Family {
            set: set.into(),
            protocol: Some(mode.into()),
            mode: Some(mode.into()),
        }
    }

    use super::super::measures::tests::lin;

    fn obs(set: &str, mode: &str, r: i64, kappa_tilde: f64) -> ObservableRow {
        ObservableRow {
            set: set.into(),
            arch: "triangular".into(),
            kappa_tilde,
            mode: mode.into(),
            realization: r,
            l_c: 1.4,
            l_over_lc: 4.0,
            ..ObservableRow::default()
        }
    }

    fn point(gamma: f64, sigma: f64, tau: f64, stiffness: f64) -> CurvePoint {
        CurvePoint::resolved(gamma, sigma, tau, stiffness)
    }

    fn push_curve(t: &mut Tables, set: &str, mode: &str, kappa_tilde: f64, c: Vec<CurvePoint>) {
        let key = CurveKey {
            set: set.into(),
            arch: "triangular".into(),
            kappa_tilde,
            mode: mode.into(),
        };
        t.curves.push((key, c));
    }

    /// Strains 1e-3 … 10 at `n` per decade.
    fn grid(n: usize) -> Vec<f64> {
        (0..=4 * n)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / n as f64))
            .collect()
    }

    fn kappas() -> Vec<f64> {
        (0..13).map(|i| 1e-6 * 10f64.powf(i as f64 / 2.0)).collect()
    }

    /// On Mikado κ = κ̃ μ l_c² differs between realizations at one κ̃: G ∝ κ̃ read per κ̃ has
    /// slope 1; grouped per κ (the rule before claims v22) each κ holds one realization and the
    /// slope is not 1.
    #[test]
    fn g_kappa_groups_realizations_by_kappa_tilde_not_kappa() {
        let mut by_tilde = Tables::default();
        for r in 0..3 {
            for kappa_tilde in kappas() {
                let mut p = lin("m", r, kappa_tilde * 3f64.powi(r as i32), 0.0);
                p.kappa_tilde = kappa_tilde;
                p.g = 0.4 * kappa_tilde / (kappa_tilde + 2e-3);
                by_tilde.linear.push(p);
            }
        }
        let mut by_kappa = Tables::default();
        by_kappa.linear = by_tilde.linear.clone();
        for p in &mut by_kappa.linear {
            p.kappa_tilde = p.kappa;
        }
        let good = g_kappa_branch(&by_tilde, "m", Side::Bend, 3, &settings());
        assert!((good.value - 1.0).abs() < 0.05, "{good:?}");
        let old = g_kappa_branch(&by_kappa, "m", Side::Bend, 3, &settings());
        assert!(!((old.value - 1.0).abs() < 0.05), "{old:?}");
    }

    #[test]
    fn g_kappa_branches_pass_on_a_crossover_and_fail_on_a_power_law() {
        let mut t = Tables::default();
        for r in 0..3 {
            for kappa_tilde in kappas() {
                t.linear.push(lin(
                    "a",
                    r,
                    kappa_tilde,
                    (0.4 + 0.01 * r as f64) * kappa_tilde / (kappa_tilde + 2e-3),
                ));
                t.linear
                    .push(lin("half", r, kappa_tilde, kappa_tilde.sqrt()));
            }
        }
        let bend = g_kappa_branch(&t, "a", Side::Bend, 3, &settings());
        assert!((bend.value - 1.0).abs() < 0.05, "{bend:?}");
        let stretch = g_kappa_branch(&t, "a", Side::Stretch, 4, &settings());
        assert!(stretch.value.abs() < 0.1, "{stretch:?}");
        assert!(
            g_kappa_branch(&t, "a", Side::Stretch, 5, &settings())
                .value
                .is_nan()
        );
        // G ∝ κ̃^½ has no plateau: the G ∼ κ̃⁰ claim must fail (the v1 rule picked ≤ 2 κ̃).
        let half = g_kappa_branch(&t, "half", Side::Stretch, 4, &settings());
        assert!((half.value - 0.5).abs() < 1e-9, "{half:?}");
    }

    #[test]
    fn small_strain_slopes_stop_below_the_onset_and_fail_on_a_wrong_power() {
        let mut t = Tables::default();
        let c = |p: f64| {
            grid(6)
                .into_iter()
                .map(|x| point(x, 0.01 * x.powf(p), -0.1 * x * x, 0.01))
                .collect()
        };
        push_curve(&mut t, "a", "fixed", 1e-5, c(1.0));
        push_curve(&mut t, "b", "fixed", 1e-5, c(1.2));
        for set in ["a", "b"] {
            t.observables.push(ObservableRow {
                gamma_0_k2g: Some(0.03),
                ..obs(set, "fixed", -1, 1e-5)
            });
        }
        let s = small_strain_slope(&t, &fam("a", "fixed"), false);
        assert!(
            (s.value - 1.0).abs() < 1e-9 && s.note.contains("1.000e-2"),
            "{s:?}"
        );
        let tau = small_strain_slope(&t, &fam("a", "fixed"), true);
        assert!((tau.value - 2.0).abs() < 1e-9, "{tau:?}");
        let wrong = small_strain_slope(&t, &fam("b", "fixed"), false);
        assert!(
            (wrong.value - 1.2).abs() < 1e-9,
            "σ ∼ γ^1.2 must fail: {wrong:?}"
        );
        // γ₀ = 6e-3: the window ends at 2e-3, 2 strains only.
        t.observables[0].gamma_0_k2g = Some(6e-3);
        assert!(
            small_strain_slope(&t, &fam("a", "fixed"), false)
                .value
                .is_nan()
        );
    }

    #[test]
    fn gamma0_rigid_has_no_fallback() {
        let mut t = Tables::default();
        t.observables.push(ObservableRow {
            gamma_0_k2g: Some(0.8),
            ..obs("a", "fixed", -1, RIGID_KAPPA_TILDE)
        });
        push_curve(&mut t, "a", "fixed", RIGID_KAPPA_TILDE, vec![]);
        assert!(gamma0_rigid(&t, &fam("a", "fixed")).value.is_nan());
        t.observables[0].gamma_0_crossing = Some(0.9);
        assert_eq!(gamma0_rigid(&t, &fam("a", "fixed")).value, 0.9);
    }

    /// Linear responses with κ̃× = 2e-3 and observables on 1e-6 … 1 for two realizations.
    fn onset_tables(sigma_power: f64) -> Tables {
        let mut t = Tables::default();
        for r in 0..2 {
            for kappa_tilde in kappas() {
                t.linear.push(lin(
                    "a",
                    r,
                    kappa_tilde,
                    0.4 * kappa_tilde / (kappa_tilde + 2e-3),
                ));
                let s0 = 3.0 * kappa_tilde.powf(sigma_power);
                t.observables.push(ObservableRow {
                    sigma_0_k2g: Some(s0),
                    tau_0_k2g: Some(-s0 / 1.2),
                    sigma_0_crossing: Some(s0),
                    tau_0_crossing: Some(-s0),
                    u_s_linear: Some(70.0 * kappa_tilde * kappa_tilde),
                    u_b_linear: Some(5.0 * kappa_tilde),
                    ..obs("a", "fixed", r, kappa_tilde)
                });
            }
        }
        t
    }

    #[test]
    fn onset_stress_claims_on_the_bend_branch() {
        let t = onset_tables(1.0);
        let (f, s) = (fam("a", "fixed"), settings());
        let m = |q| bend_branch_claim(&t, &f, q, &s);
        let slope = m(BranchQuantity::OnsetStressSlope);
        assert!(
            (slope.value - 1.0).abs() < 1e-9 && slope.note.contains("5 kappa_tilde"),
            "{slope:?}"
        );
        assert!((m(BranchQuantity::OnsetStressRatio).value - 1.2).abs() < 1e-9);
        assert!((m(BranchQuantity::CrossingStressRatio).value - 1.0).abs() < 1e-12);
        assert!((m(BranchQuantity::StretchEnergySlope).value - 2.0).abs() < 1e-9);
        assert!((m(BranchQuantity::BendEnergySlope).value - 1.0).abs() < 1e-9);
        // σ₀ ∝ κ̃^½: the σ₀ ∝ κ̃ claim must fail.
        let t2 = onset_tables(0.5);
        let half = bend_branch_claim(&t2, &f, BranchQuantity::OnsetStressSlope, &s);
        assert!((half.value - 0.5).abs() < 1e-9, "{half:?}");
    }

    /// A family obeying K = G + χ|τ| with −τ = G γ²/γ₀ on `n` strains per decade, W = (γ₀, 4γ₀).
    fn stiffening_family(t: &mut Tables, set: &str, l: f64, chi: f64, n: usize) {
        let (g, gamma_0) = (1e-3, 1.0 / chi);
        let tau = |x: f64| -g * x * x / gamma_0;
        let c = grid(n)
            .into_iter()
            .map(|x| point(x, g * x, tau(x), g + chi * tau(x).abs()))
            .collect();
        push_curve(t, set, "fixed", 1e-5, c);
        t.observables.push(ObservableRow {
            g: Some(g),
            gamma_0_k2g: Some(gamma_0),
            gamma_c: Some(4.0 * gamma_0),
            l_over_lc: l,
            ..obs(set, "fixed", -1, 1e-5)
        });
    }

    #[test]
    fn window_claims_with_the_paper_chi() {
        let mut t = Tables::default();
        for (set, l) in [("a", 3.0), ("b", 6.0), ("c", 9.0)] {
            stiffening_family(&mut t, set, l, l * l, 24);
        }
        let (exponent, spread) = window_chi_claims(&t);
        assert!((exponent.value - 2.0).abs() < 1e-6, "{exponent:?}");
        assert!((spread.value - 1.0).abs() < 1e-6, "{spread:?}");
        let paper = stiffening_relation_on_window(&t, Relation::PaperChi);
        assert!(paper.value < 1e-9, "{paper:?}");
        let cv = stiffening_relation_on_window(&t, Relation::CrossValidated);
        assert!(cv.value < 1e-9, "{cv:?}");
        let split = stiffening_relation_on_window(&t, Relation::Split);
        assert!(split.value < 1e-9, "{split:?}");
        // χ = 3.5 (L/l_c)² on every family (tri_z32's case): Eq. 17 with the paper's χ fails,
        // while χ ∼ (L/l_c)² and the fitted out-of-sample relation still hold.
        let mut t2 = Tables::default();
        for (set, l) in [("a", 3.0), ("b", 6.0), ("c", 9.0)] {
            stiffening_family(&mut t2, set, l, 3.5 * l * l, 24);
        }
        let off = stiffening_relation_on_window(&t2, Relation::PaperChi);
        assert!(off.value > 0.25, "{off:?}");
        assert!(stiffening_relation_on_window(&t2, Relation::CrossValidated).value < 1e-9);
        assert!(stiffening_relation_on_window(&t2, Relation::Split).value < 1e-9);
        // χ independent of L/l_c: the exponent claim fails.
        let mut t3 = Tables::default();
        for (set, l) in [("a", 3.0), ("b", 6.0), ("c", 9.0)] {
            stiffening_family(&mut t3, set, l, 20.0, 24);
        }
        assert!(window_chi_claims(&t3).0.value.abs() < 1e-6);
    }

    #[test]
    fn a_window_of_one_grid_step_is_not_measured() {
        let mut t = Tables::default();
        // 4 per decade: W = (γ₀, 4γ₀) holds 2 strains.
        stiffening_family(&mut t, "a", 3.0, 9.0, 4);
        stiffening_family(&mut t, "b", 6.0, 36.0, 4);
        let paper = stiffening_relation_on_window(&t, Relation::PaperChi);
        assert!(
            paper.value.is_nan() && paper.note.contains("window unresolved"),
            "{paper:?}"
        );
        assert!(window_chi_claims(&t).0.value.is_nan());
    }

    #[test]
    fn free_normal_is_two_sided() {
        let mut t = Tables::default();
        t.observables.push(ObservableRow {
            gamma_c: Some(0.2),
            ..obs("a", "fixed", -1, 0.0)
        });
        t.observables.push(ObservableRow {
            g: Some(1.0),
            ..obs("a", "free", -1, 1e-4)
        });
        let flat: Vec<CurvePoint> = grid(6).into_iter().map(|x| point(x, x, 0.0, 1.0)).collect();
        push_curve(&mut t, "a", "free", 1e-4, flat.clone());
        assert!(free_normal_two_sided(&t, &fam("a", "free")).value.abs() < 1e-12);
        // K falls to 0.4 G below γ_c: the one-sided rule (max K/G ≤ 2) passes, this one fails.
        let mut soft = flat;
        soft.iter_mut()
            .filter(|p| p.gamma > 0.05)
            .for_each(|p| p.stiffness = 0.4);
        t.curves[0].1 = soft;
        let m = free_normal_two_sided(&t, &fam("a", "free"));
        assert!((m.value - 0.4f64.ln().abs()).abs() < 1e-12, "{m:?}");
        assert!(m.value > std::f64::consts::LN_2);
    }

    #[test]
    fn softening_is_measured_against_the_smallest_strain() {
        let mut t = Tables::default();
        // A monotonically rising curve (1, 1.014, 1.048, … × K(γ_min)): no dip.
        let rising: Vec<CurvePoint> = grid(6)
            .into_iter()
            .map(|x| point(x, x, 0.0, 1.0 + 5.0 * x))
            .collect();
        push_curve(&mut t, "a", "prestrain", 1e-5, rising);
        t.observables.push(obs("a", "prestrain", -1, 1e-5));
        assert_eq!(softening_vs_initial(&t, &fam("a", "prestrain")).value, 0.0);
        // A 10% dip before the stiffening.
        let dip: Vec<CurvePoint> = grid(6)
            .into_iter()
            .map(|x| {
                point(
                    x,
                    x,
                    0.0,
                    if (0.01..0.1).contains(&x) {
                        0.9
                    } else {
                        1.0 + x * x
                    },
                )
            })
            .collect();
        push_curve(&mut t, "b", "fixed", 1e-5, dip);
        t.observables.push(obs("b", "fixed", -1, 1e-5));
        let m = softening_vs_initial(&t, &fam("b", "fixed"));
        assert!((m.value - (1.0 - 0.9 / (1.0 + 1e-6))).abs() < 1e-9, "{m:?}");
    }
}
