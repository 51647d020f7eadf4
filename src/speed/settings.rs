//! The settings a case compares.

use super::params::BenchSetting as Setting;
use crate::sweep::Solver;

/// Every setting of a case, each once: the default first, then Newton on tols × per_decade ×
/// refine, L-BFGS and FIRE on tols at the default's grid without refinement (grid density and
/// refinement shape the strain path, not the minimizer: measured with Newton alone), and the
/// reference.
pub(super) fn settings_of(
    solvers: &[Solver],
    tols: &[f64],
    per_decade: &[u32],
    refine: &[bool],
    default: Setting,
    reference: Setting,
) -> Vec<Setting> {
    let mut out = vec![default];
    for &solver in solvers {
        let (grids, refines) = if solver.is_newton() {
            (per_decade, refine)
        } else {
            (&[default.per_decade][..], &[false][..])
        };
        for &tol in tols {
            for &per_decade in grids {
                for &refine in refines {
                    out.push(Setting {
                        solver,
                        tol,
                        per_decade,
                        refine,
                    });
                }
            }
        }
    }
    out.push(reference);
    let mut unique: Vec<Setting> = Vec::new();
    out.into_iter().for_each(|s| {
        if !unique.contains(&s) {
            unique.push(s)
        }
    });
    unique
}
