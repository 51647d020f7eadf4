//! Rows that read a set whose fibers exceed half its box (docs/claims.md, "Boxes too small"):
//! every row is measured on all its tables and again without the too-small sets; a row whose
//! value changes, or whose note names one of them, reads them. Size-step rows read their
//! families and steps by definition.

use std::collections::{BTreeMap, BTreeSet};

use super::claims::{CLAIMS, Measurement, sig};
use super::score::measure_all;
use super::tables::{Family, Tables};
use crate::analysis::fit::fit_options::FitOptions;

/// A set is too small when its mean fiber length exceeds this fraction of its box side.
pub const MAX_FIBER_BOX: f64 = 0.5;

/// The note of every row (by id) that reads a too-small set: the profile's too-small sets
/// with their fiber/box and the value measured without them.
pub fn box_too_small(
    t: &Tables,
    fams: &BTreeMap<String, Family>,
    s: &FitOptions,
    size_steps: &BTreeMap<String, String>,
) -> BTreeMap<&'static str, String> {
    let small: BTreeMap<&String, f64> = t
        .fiber_box
        .iter()
        .filter(|(_, r)| **r > MAX_FIBER_BOX)
        .map(|(set, r)| (set, *r))
        .collect();
    if small.is_empty() {
        return BTreeMap::new();
    }
    let named = small
        .iter()
        .map(|(set, r)| format!("{set} {r:.2}"))
        .collect::<Vec<_>>()
        .join(", ");
    let sets: BTreeSet<String> = small.keys().map(|s| s.to_string()).collect();
    let all = measure_all(&t.with_global_fits(s), fams, s);
    let without = measure_all(&t.without(&sets).with_global_fits(s), fams, s);
    let steps_small: Vec<&String> = size_steps
        .iter()
        .flat_map(|(family, step)| [family, step])
        .filter(|set| small.contains_key(set))
        .collect();
    let mut out = BTreeMap::new();
    for c in CLAIMS {
        let (a, b) = (value(&all, c.id), value(&without, c.id));
        let note = all.get(c.id).map_or("", |m| m.note.as_str());
        let reads = if c.id.starts_with("size_step_") {
            !steps_small.is_empty()
        } else {
            a.map(f64::to_bits) != b.map(f64::to_bits) || small.keys().any(|s| names(note, s))
        };
        if reads {
            let rest = b.map_or("not measured".to_string(), sig);
            out.insert(
                c.id,
                format!(
                    "box too small: reads a set with fiber/box > {MAX_FIBER_BOX} ({named}); \
                     without them: {rest}"
                ),
            );
        }
    }
    out
}

/// Whether `note` names `set` as a whole word (not as the start of a longer set name).
fn names(note: &str, set: &str) -> bool {
    let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
    note.match_indices(set).any(|(i, _)| {
        !word(note[..i].chars().next_back()) && !word(note[i + set.len()..].chars().next())
    })
}

fn value(m: &BTreeMap<String, Measurement>, id: &str) -> Option<f64> {
    m.get(id).map(|m| m.value).filter(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::fit::fit_rows::plain;
    use crate::analysis::frames::ObservableRow;

    fn gamma_c(set: &str, arch: &str, z: f64, g: f64) -> ObservableRow {
        ObservableRow {
            set: set.into(),
            arch: arch.into(),
            mode: "fixed".into(),
            realization: -1,
            z,
            gamma_c: Some(g),
            ..ObservableRow::default()
        }
    }

    /// tri_z32, fcc_z32 (the 2D/3D pair), tri_z36 and mikado_z36 (the Mikado pair), and a
    /// per-family σ ∼ γ fit on tri_z32; fcc_z32 and tri_z32 at the given fiber/box.
    fn tables(fcc_box: f64, tri_box: f64) -> (Tables, BTreeMap<String, Family>) {
        let t = Tables {
            observables: vec![
                gamma_c("tri_z32", "triangular", 3.2, 0.16),
                gamma_c("fcc_z32", "fcc", 3.2, 0.30),
                gamma_c("tri_z36", "triangular", 3.6, 0.035),
                gamma_c("mikado_z36", "mikado", 3.6, 0.11),
            ],
            fits: vec![plain("sigma_gamma", "tri_z32/fixed", 1.0, 5, "")],
            fiber_box: BTreeMap::from([
                ("tri_z32".into(), tri_box),
                ("fcc_z32".into(), fcc_box),
                ("tri_z36".into(), 0.41),
                ("mikado_z36".into(), 0.2),
            ]),
            ..Tables::default()
        };
        let fam = Family {
            set: "tri_z32".into(),
            protocol: Some("fixed".into()),
            mode: Some("fixed".into()),
        };
        (t, BTreeMap::from([("sigma_gamma".to_string(), fam)]))
    }

    fn options() -> FitOptions {
        FitOptions {
            resamples: 20,
            seed: 1,
            kappa_tilde_max: f64::INFINITY,
        }
    }

    fn flagged(
        fcc_box: f64,
        tri_box: f64,
        steps: &[(&str, &str)],
    ) -> BTreeMap<&'static str, String> {
        let (t, fams) = tables(fcc_box, tri_box);
        let steps = steps
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        box_too_small(&t, &fams, &options(), &steps)
    }

    #[test]
    fn a_row_reading_a_too_small_set_is_flagged_and_the_others_are_not() {
        let f = flagged(0.73, 0.18, &[]);
        assert!(f["gamma_c_2d_3d"].contains("fcc_z32 0.73"), "{f:?}");
        assert!(f["gamma_c_2d_3d"].ends_with("without them: not measured"));
        // The Mikado pair and the tri_z32 family fit do not read fcc_z32.
        assert!(!f.contains_key("gamma_c_mikado_2d"), "{f:?}");
        assert!(!f.contains_key("sigma_gamma_v1"), "{f:?}");
    }

    #[test]
    fn a_single_family_row_on_a_too_small_family_is_flagged() {
        let f = flagged(0.3, 0.6, &[]);
        assert!(f.contains_key("sigma_gamma_v1"), "{f:?}");
        assert!(f.contains_key("gamma_c_2d_3d"), "{f:?}");
    }

    #[test]
    fn nothing_is_flagged_when_every_fiber_is_at_most_half_its_box() {
        assert!(flagged(0.5, 0.18, &[("tri_z32", "fcc_z32")]).is_empty());
    }

    #[test]
    fn a_note_names_a_set_only_as_a_whole_word() {
        assert!(names(
            "tri_lc15 k0.000001 0.300, tri_z38 k1: no window",
            "tri_z38"
        ));
        assert!(names("(fcc_z32)", "fcc_z32"));
        assert!(!names("gc_fcc_z32_n6 and fcc_z32_n7", "fcc_z32"));
    }

    /// A median over families can be unchanged when a family is left out (values on both
    /// sides of it): the note, which lists what the rule read, still flags the row.
    #[test]
    fn a_row_whose_note_names_a_too_small_set_is_flagged_though_its_value_is_unchanged() {
        let (mut t, fams) = tables(0.3, 0.18);
        t.fiber_box.insert("tri_z38".into(), 0.88);
        t.fits[0].method = "median over tri_z32 and tri_z38".into();
        let f = box_too_small(&t, &fams, &options(), &BTreeMap::new());
        assert!(f.contains_key("sigma_gamma_v1"), "{f:?}");
        assert!(!f.contains_key("gamma_c_2d_3d"), "{f:?}");
    }

    #[test]
    fn size_step_rows_read_their_steps() {
        let f = flagged(0.73, 0.18, &[("tri_z32", "fcc_z32")]);
        assert!(f.contains_key("size_step_gamma_c") && f.contains_key("size_step_g"));
        assert!(!flagged(0.73, 0.18, &[("tri_z32", "tri_z36")]).contains_key("size_step_g"));
    }
}
