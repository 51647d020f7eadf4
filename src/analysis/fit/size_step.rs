//! The size-step rows (issue 20, docs/claims.md `size_step_gamma_c`, `size_step_g`): each
//! compared family against the same network at another size, by its registered γ_c and its
//! linear G (mean over realizations), per family and as the maximum over the families.

use std::collections::BTreeMap;

use crate::analysis::curve::critical::relative_difference;
use crate::analysis::fit::fit_rows::plain;
use crate::analysis::frames::{FitRow, LinearPoint, ObservableRow};

/// The ensemble γ_c of `set` by `read` (the first ensemble row, realization −1, that has one),
/// or why there is none.
pub fn family_gamma_c(
    obs: &[ObservableRow],
    set: &str,
    read: fn(&ObservableRow) -> Option<f64>,
) -> Result<f64, String> {
    let rows: Vec<&ObservableRow> = obs
        .iter()
        .filter(|o| o.set == set && o.realization < 0)
        .collect();
    if rows.is_empty() {
        return Err(format!("gamma_c({set}): no extraction"));
    }
    rows.iter().find_map(|o| read(o)).ok_or_else(|| {
        let note = rows
            .iter()
            .map(|o| o.gamma_c_note.as_str())
            .find(|n| !n.is_empty());
        format!(
            "gamma_c({set}) unresolved: {}",
            note.unwrap_or("no gamma_c")
        )
    })
}

/// Mean linear G of `set` per κ (converged points only), with the number of realizations.
fn mean_g(lin: &[LinearPoint], set: &str) -> BTreeMap<u64, (f64, usize)> {
    let mut sums: BTreeMap<u64, (f64, usize)> = BTreeMap::new();
    for p in lin
        .iter()
        .filter(|p| p.set == set && p.converged && p.g.is_finite())
    {
        let e = sums.entry(p.kappa.to_bits()).or_default();
        e.0 += p.g;
        e.1 += 1;
    }
    sums.into_iter()
        .map(|(k, (s, n))| (k, (s / n as f64, n)))
        .collect()
}

/// max over the common κ of |Ḡ(step) − Ḡ(family)|/mean, with the per-κ̃ values as text.
fn g_difference(lin: &[LinearPoint], family: &str, step: &str) -> Result<(f64, String), String> {
    let (a, b) = (mean_g(lin, family), mean_g(lin, step));
    let diffs: Vec<(f64, f64, f64, f64)> = a
        .iter()
        .filter_map(|(k, (ga, _))| {
            let (gb, _) = b.get(k)?;
            Some((f64::from_bits(*k), *ga, *gb, relative_difference(*ga, *gb)))
        })
        .collect();
    if diffs.is_empty() {
        return Err(format!("G({family}) and G({step}): no common kappa"));
    }
    let worst = diffs.iter().map(|d| d.3).fold(0.0, f64::max);
    let text: Vec<String> = diffs
        .iter()
        .map(|(k, ga, gb, d)| format!("kappa {k:.0e}: {ga:.3e} vs {gb:.3e} ({d:.3})"))
        .collect();
    Ok((worst, text.join("; ")))
}

/// The per-family rows of one quantity and its maximum over the measured families (scope
/// global; NaN naming every unmeasured family when none is measured).
fn rows_of(quantity: &str, per: Vec<(String, Result<(f64, String), String>)>) -> Vec<FitRow> {
    let mut out = Vec::new();
    let (mut worst, mut left_out) = (None::<(f64, String)>, Vec::new());
    for (family, r) in per {
        match r {
            Ok((v, text)) => {
                out.push(plain(quantity, &family, v, 2, &text));
                if worst.as_ref().is_none_or(|(w, _)| v > *w) {
                    worst = Some((v, family));
                }
            }
            Err(e) => {
                out.push(plain(quantity, &family, f64::NAN, 0, &e));
                left_out.push(e);
            }
        }
    }
    let measured: Vec<String> = out
        .iter()
        .filter(|r| r.value.is_finite())
        .map(|r| format!("{} {:.3}", r.scope, r.value))
        .collect();
    let n = measured.len();
    let unmeasured = if left_out.is_empty() {
        String::new()
    } else {
        format!("; left out: {}", left_out.join("; "))
    };
    let (value, method) = match worst {
        Some((v, f)) => {
            let each = measured.join(", ");
            (
                v,
                format!("max over {n} families ({each}), largest on {f}{unmeasured}"),
            )
        }
        None => (f64::NAN, format!("no family measured{unmeasured}")),
    };
    out.push(plain(quantity, "global", value, n, &method));
    out
}

/// `size_step_gamma_c` and `size_step_g` for every family → step of `steps`.
pub fn size_step_rows(
    lin: &[LinearPoint],
    obs: &[ObservableRow],
    steps: &BTreeMap<String, String>,
) -> Vec<FitRow> {
    if steps.is_empty() {
        return Vec::new();
    }
    let gamma_c = steps
        .iter()
        .map(|(f, s)| {
            let registered = |o: &ObservableRow| o.gamma_c;
            let r = family_gamma_c(obs, f, registered).and_then(|a| {
                let b = family_gamma_c(obs, s, registered)?;
                let text = format!("|gamma_c({s}) - gamma_c({f})| / mean: {b:.4} vs {a:.4}");
                Ok((relative_difference(a, b), text))
            });
            (f.clone(), r)
        })
        .collect();
    let g = steps
        .iter()
        .map(|(f, s)| (f.clone(), g_difference(lin, f, s)))
        .collect();
    let mut out = rows_of("size_step_gamma_c", gamma_c);
    out.extend(rows_of("size_step_g", g));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(set: &str, gamma_c: Option<f64>) -> ObservableRow {
        ObservableRow {
            set: set.into(),
            realization: -1,
            gamma_c,
            gamma_c_note: if gamma_c.is_none() {
                "stalled".into()
            } else {
                String::new()
            },
            ..ObservableRow::default()
        }
    }

    #[test]
    fn the_family_gamma_c_is_the_ensemble_rows_not_a_realizations() {
        let r0 = ObservableRow {
            realization: 0,
            ..obs("a", Some(0.2))
        };
        let all = [r0, obs("a", Some(0.3))];
        assert_eq!(family_gamma_c(&all, "a", |o| o.gamma_c), Ok(0.3));
        let e = family_gamma_c(&all[..1], "a", |o| o.gamma_c).unwrap_err();
        assert!(e.contains("no extraction"), "{e}");
    }

    fn lin(set: &str, kappa: f64, g: f64) -> LinearPoint {
        LinearPoint {
            set: set.into(),
            kappa,
            kappa_tilde: kappa,
            g,
            converged: true,
            ..LinearPoint::default()
        }
    }

    fn steps(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    }

    fn global<'a>(rows: &'a [FitRow], q: &str) -> &'a FitRow {
        rows.iter()
            .find(|r| r.quantity == q && r.scope == "global")
            .unwrap()
    }

    #[test]
    fn a_moved_gamma_c_or_g_is_the_largest_difference() {
        let o = [
            obs("a", Some(0.16)),
            obs("a64", Some(0.24)),
            obs("b", Some(0.3)),
            obs("b7", Some(0.3)),
        ];
        let l = [
            lin("a", 1e-4, 1.0),
            lin("a", 1e-4, 3.0),
            lin("a64", 1e-4, 2.0),
            lin("b", 1e-4, 1.0),
            lin("b7", 1e-4, 1.5),
        ];
        let rows = size_step_rows(&l, &o, &steps(&[("a", "a64"), ("b", "b7")]));
        let gc = global(&rows, "size_step_gamma_c");
        assert!((gc.value - 0.4).abs() < 1e-12 && gc.n == 2, "{gc:?}");
        assert!(
            gc.value > 0.2,
            "a 50% larger γ_c one size up must fail ≤ 0.2"
        );
        let g = global(&rows, "size_step_g");
        assert!(
            (g.value - 0.4).abs() < 1e-12 && g.method.contains("on b"),
            "{g:?}"
        );
    }

    #[test]
    fn an_unresolved_family_is_named_and_left_out() {
        let o = [
            obs("a", Some(0.16)),
            obs("a64", Some(0.17)),
            obs("m", None),
            obs("m7", Some(0.1)),
        ];
        let rows = size_step_rows(&[], &o, &steps(&[("a", "a64"), ("m", "m7")]));
        let gc = global(&rows, "size_step_gamma_c");
        assert!(
            gc.value < 0.2 && gc.n == 1 && gc.method.contains("gamma_c(m) unresolved"),
            "{gc:?}"
        );
        let m = rows
            .iter()
            .find(|r| r.scope == "m" && r.quantity == "size_step_gamma_c")
            .unwrap();
        assert!(m.value.is_nan());
        assert!(
            global(&rows, "size_step_g").value.is_nan(),
            "no G at all: not measured"
        );
    }
}
