//! The registered key parameters of every counted claim (docs/claims.md: the Claims table, the
//! shared definitions and the amendments): the γ₀ rule it reads, its κ̃ and its strain window.
//! The scorecard's rules and the fits read them from here; the tests below check that each
//! row's registered text names them, so that the code and the document cannot drift apart.

use crate::analysis::frames::ObservableRow;

/// One γ₀ rule alone, without fallback (docs/claims.md, "γ₀ (onset), two rules").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gamma0Rule {
    /// The first |τ| = |σ| of the curve (the paper's definition, Sec. IV A).
    Crossing,
    /// The first K = 2G.
    StiffnessDoubling,
}

impl Gamma0Rule {
    pub fn gamma_0(self, o: &ObservableRow) -> Option<f64> {
        match self {
            Gamma0Rule::Crossing => o.gamma_0_crossing,
            Gamma0Rule::StiffnessDoubling => o.gamma_0_k2g,
        }
    }

    /// σ and τ at γ₀ by this rule.
    pub fn stresses(self, o: &ObservableRow) -> (Option<f64>, Option<f64>) {
        match self {
            Gamma0Rule::Crossing => (o.sigma_0_crossing, o.tau_0_crossing),
            Gamma0Rule::StiffnessDoubling => (o.sigma_0_k2g, o.tau_0_k2g),
        }
    }

    fn phrase(self) -> &'static str {
        match self {
            Gamma0Rule::Crossing => "crossing",
            Gamma0Rule::StiffnessDoubling => "K = 2G",
        }
    }
}

/// The κ̃ a claim reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KappaSet {
    /// The smallest κ̃ > 0 of each curve family.
    Smallest,
    /// The bend branch of G(κ̃), κ̃ ≤ κ̃×/10, with at least `MIN_BRANCH_KAPPA` κ̃.
    BendBranch,
    /// The stretch branch, κ̃ ≥ 10 κ̃×, with at least `min` κ̃.
    StretchBranch { min: usize },
    /// One κ̃.
    At(f64),
    /// Every κ̃ > 0.
    EveryPositive,
}

/// The strains a claim reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StrainWindow {
    /// γ_min ≤ γ ≤ min(max, γ₀/onset_factor), with at least min_points recorded strains.
    SmallStrain(SmallStrain),
    /// The stiffening window W = (γ₀ by `WINDOW_GAMMA_0`, γ_c), ≥ `MIN_WINDOW_POINTS` strains.
    Stiffening,
    /// γ ≥ factor · γ_c.
    BeyondGammaC(f64),
    /// γ₀ ≤ this (the fit of Eq. 13).
    OnsetAtMost(f64),
    /// The smallest recorded strain.
    SmallestStrain,
}

/// The small-strain window of σ ∼ γ and −τ ∼ γ².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmallStrain {
    pub max: f64,
    pub onset_factor: f64,
    pub min_points: usize,
}

/// Slopes over κ̃ need at least this many κ̃ on their branch (docs/claims.md, "Slopes over κ̃").
pub const MIN_BRANCH_KAPPA: usize = 3;
/// G ∼ κ̃⁰ needs at least this many κ̃ on the stretch branch.
pub const STRETCH_MIN_KAPPA: usize = 4;
/// The small-strain slopes of σ and −τ.
pub const SMALL_STRAIN: SmallStrain = SmallStrain {
    max: 1e-2,
    onset_factor: 3.0,
    min_points: 4,
};
/// The γ₀ that ends the small-strain window and starts W.
pub const WINDOW_GAMMA_0: Gamma0Rule = Gamma0Rule::StiffnessDoubling;
/// A claim on W needs at least this many recorded strains strictly inside it.
pub const MIN_WINDOW_POINTS: usize = 8;
/// The γ₀ of A, the γ_g exponent and B (Eqs. 11 and 13) and of γ₀ → 1.
pub const ONSET_FIT_GAMMA_0: Gamma0Rule = Gamma0Rule::Crossing;
/// B is fitted over γ₀ ≤ this.
pub const ONSET_GAMMA_MAX: f64 = 0.5;
/// gamma0_rigid reads γ₀ at this κ̃ (the largest of the original scan).
pub const RIGID_KAPPA_TILDE: f64 = 0.1;
/// K ∼ σ^{1/2} is read for γ ≥ this · γ_c.
pub const LARGE_STRAIN_FACTOR: f64 = 3.0;
/// The γ₀ of the onset stresses σ₀ and σ₀/(−τ₀).
pub const ONSET_STRESS_GAMMA_0: Gamma0Rule = Gamma0Rule::StiffnessDoubling;

/// The key parameters of one counted row; `see` names the rows whose registered text defines
/// its terms (γ_g is defined in a_gamma_g_all's row).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Definition {
    pub id: &'static str,
    pub gamma_0: Option<Gamma0Rule>,
    pub kappa_tilde: Option<KappaSet>,
    pub window: Option<StrainWindow>,
    pub see: &'static [&'static str],
}

const fn d(
    id: &'static str,
    gamma_0: Option<Gamma0Rule>,
    kappa_tilde: Option<KappaSet>,
    window: Option<StrainWindow>,
) -> Definition {
    Definition {
        id,
        gamma_0,
        kappa_tilde,
        window,
        see: &[],
    }
}

use Gamma0Rule::Crossing;
use KappaSet::{At, BendBranch, EveryPositive, Smallest, StretchBranch};
use StrainWindow::{BeyondGammaC, OnsetAtMost, SmallestStrain, Stiffening};

const SMALL: StrainWindow = StrainWindow::SmallStrain(SMALL_STRAIN);

/// Every counted row of docs/claims.md with its key parameters.
pub const DEFINITIONS: &[Definition] = &[
    d("g_kappa_bend", None, Some(BendBranch), None),
    d(
        "g_kappa_stretch",
        None,
        Some(StretchBranch {
            min: STRETCH_MIN_KAPPA,
        }),
        None,
    ),
    d(
        "sigma_gamma",
        Some(WINDOW_GAMMA_0),
        Some(Smallest),
        Some(SMALL),
    ),
    d(
        "tau_gamma2",
        Some(WINDOW_GAMMA_0),
        Some(Smallest),
        Some(SMALL),
    ),
    d("zeta_lattice", None, Some(BendBranch), None),
    d("l_r_lc", None, Some(BendBranch), None),
    d(
        "a_gamma_g_all",
        Some(ONSET_FIT_GAMMA_0),
        Some(Smallest),
        None,
    ),
    Definition {
        see: &["a_gamma_g_all"],
        ..d(
            "gamma_g_exponent_all",
            Some(ONSET_FIT_GAMMA_0),
            Some(Smallest),
            None,
        )
    },
    d(
        "b_onset_all",
        Some(ONSET_FIT_GAMMA_0),
        None,
        Some(OnsetAtMost(ONSET_GAMMA_MAX)),
    ),
    d(
        "gamma0_rigid",
        Some(Crossing),
        Some(At(RIGID_KAPPA_TILDE)),
        None,
    ),
    d(
        "onset_stress_kappa",
        Some(ONSET_STRESS_GAMMA_0),
        Some(BendBranch),
        None,
    ),
    d(
        "onset_stress_ratio",
        Some(ONSET_STRESS_GAMMA_0),
        Some(BendBranch),
        None,
    ),
    d("chi_l_exponent", None, Some(Smallest), Some(Stiffening)),
    d(
        "chi_gamma0",
        Some(WINDOW_GAMMA_0),
        Some(Smallest),
        Some(Stiffening),
    ),
    d(
        "stiffening_relation",
        None,
        Some(EveryPositive),
        Some(Stiffening),
    ),
    d(
        "stiffness_sigma_half",
        None,
        None,
        Some(BeyondGammaC(LARGE_STRAIN_FACTOR)),
    ),
    d("gamma_c_2d_3d", None, None, None),
    d("gamma_c_2d_3d_111", None, None, None),
    d("gamma_c_mikado_2d", None, None, None),
    d("excess_peak_gamma_c", None, Some(Smallest), None),
    d("softening_absent_z32", None, Some(EveryPositive), None),
    d("u_s_kappa", None, Some(BendBranch), Some(SmallestStrain)),
    d("zeta_mikado", None, Some(BendBranch), None),
];

/// The definition of counted row `id`.
pub fn definition(id: &str) -> Option<&'static Definition> {
    DEFINITIONS.iter().find(|d| d.id == id)
}

impl Definition {
    /// What the registered text of the row must say for each key parameter.
    pub fn phrases(&self) -> Vec<String> {
        let mut out: Vec<String> = self.gamma_0.iter().map(|g| g.phrase().into()).collect();
        out.extend(match self.kappa_tilde {
            Some(Smallest) => vec!["smallest κ̃".to_string()],
            Some(BendBranch) => vec!["bend branch".to_string()],
            Some(StretchBranch { min }) => vec!["stretch branch".into(), format!("≥ {min} κ̃")],
            Some(At(k)) => vec![format!("κ̃ = {k}")],
            Some(EveryPositive) => vec!["κ̃ > 0".to_string()],
            None => Vec::new(),
        });
        out.extend(match self.window {
            Some(StrainWindow::SmallStrain(SmallStrain {
                max,
                onset_factor,
                min_points,
            })) => vec![
                format!("min({max:e}, γ₀/{onset_factor})"),
                format!("≥ {min_points} strains"),
            ],
            Some(Stiffening) => vec!["W".to_string()],
            Some(BeyondGammaC(f)) => vec![format!("γ ≥ {f} γ_c")],
            Some(OnsetAtMost(x)) => vec![format!("γ₀ ≤ {x}")],
            Some(SmallestStrain) => vec!["smallest strain".to_string()],
            None => Vec::new(),
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::scorecard::claims::{CLAIMS, RowKind};

    fn docs() -> String {
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/claims.md")).unwrap()
    }

    fn cells(line: &str) -> Vec<String> {
        line.trim()
            .trim_matches('|')
            .split(" | ")
            .map(|c| c.trim().to_string())
            .collect()
    }

    /// The Claims-table row of `id` (7 cells), with the rows it points to by "as <id>".
    fn row_text(docs: &str, id: &str) -> String {
        let Some(row) = docs
            .lines()
            .filter(|l| l.starts_with(&format!("| {id} |")))
            .map(cells)
            .find(|c| c.len() == 7)
        else {
            return String::new();
        };
        let mut text = row.join(" | ");
        for c in &row {
            if let Some(other) = c.strip_prefix("as ").filter(|o| *o != id) {
                text.push_str(&row_text(docs, other.trim()));
            }
        }
        text
    }

    /// The amendment bullets whose bold label names `id`.
    fn amendments(docs: &str, id: &str) -> String {
        docs.lines()
            .filter(|l| {
                l.starts_with("- **") && l.split("**").nth(1).is_some_and(|b| b.contains(id))
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The registered text of `id`: its row, the rows it points to, its amendments.
    fn registered(docs: &str, def: &Definition) -> String {
        let mut text = row_text(docs, def.id) + &amendments(docs, def.id);
        for other in def.see {
            text.push_str(&row_text(docs, other));
        }
        text
    }

    /// The phrases of `def` missing from `text`.
    fn missing(def: &Definition, text: &str) -> Vec<String> {
        def.phrases()
            .into_iter()
            .filter(|p| !text.contains(p.as_str()))
            .collect()
    }

    #[test]
    fn every_counted_row_has_one_definition() {
        let counted: Vec<&str> = CLAIMS
            .iter()
            .filter(|c| c.kind == RowKind::Scored)
            .map(|c| c.id)
            .collect();
        let defined: Vec<&str> = DEFINITIONS.iter().map(|d| d.id).collect();
        assert_eq!(counted, defined);
    }

    #[test]
    fn each_registered_row_names_its_gamma_0_rule_kappa_set_and_window() {
        let docs = docs();
        for def in DEFINITIONS {
            let text = registered(&docs, def);
            assert!(!text.is_empty(), "{}: no row in docs/claims.md", def.id);
            assert_eq!(
                missing(def, &text),
                Vec::<String>::new(),
                "{}: {text}",
                def.id
            );
        }
    }

    #[test]
    fn the_shared_definitions_hold_the_window_and_branch_parameters() {
        let docs = docs();
        let w = docs
            .lines()
            .skip_while(|l| !l.starts_with("- **Stiffening window**"))
            .take(3)
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            w.contains(&format!("γ₀ by the {} rule", WINDOW_GAMMA_0.phrase())),
            "{w}"
        );
        assert!(
            w.contains(&format!("≥ {MIN_WINDOW_POINTS} recorded strains")),
            "{w}"
        );
        let slopes = amendments(&docs, "Slopes over κ̃");
        assert!(
            slopes.contains(&format!("≥ {MIN_BRANCH_KAPPA} κ̃")),
            "{slopes}"
        );
    }

    /// The drift of issue 31 item 1: a rule that feeds the chained γ₀ (or K = 2G) where the
    /// row registers the crossing is caught.
    #[test]
    fn a_definition_that_differs_from_its_row_is_caught() {
        let row = "| a_gamma_g_all | A | γ_g = γ₀ (crossing) at the smallest κ̃ | all | — | 0.5 ≤ A ≤ 2 | scored |";
        let drifted = Definition {
            gamma_0: Some(Gamma0Rule::StiffnessDoubling),
            ..*definition("a_gamma_g_all").unwrap()
        };
        assert_eq!(
            missing(&drifted, &row_text(row, "a_gamma_g_all")),
            ["K = 2G"]
        );
        let window = Definition {
            window: Some(StrainWindow::OnsetAtMost(1.0)),
            ..*definition("a_gamma_g_all").unwrap()
        };
        assert_eq!(missing(&window, row), ["γ₀ ≤ 1"]);
        assert!(missing(definition("a_gamma_g_all").unwrap(), row).is_empty());
    }
}
