//! The conic γ_c readings of a family's rigidity tasks (rows of `results/rigidity.parquet`),
//! as `GammaC` per task for `rigidity::ensemble_gamma_c`: the first-tension γ_c (exact, a
//! bracket of zero width), the onset of extensive rigidity (its search bracket) and the onset
//! at the K bracket's threshold 1e-4 G_aff (its centre). A network
//! that never turns rigid, or whose onset lies beyond the search, is censored at ∞
//! (`Unresolved::NeverRigid`); an unsolved program is left out (`Unresolved::NotSolved`).

use anyhow::{Context, Result};
use polars::prelude::{DataFrame, DataType};

use crate::analysis::curve::rigidity::{Bracket, GammaC, Unresolved};
use crate::io::schema::col;

/// The status of a rigidity row without a γ_c (`stages::rigidity`).
const NEVER_RIGID: &str = "never_rigid";
const NOT_SOLVED: &str = "not_solved";
/// The note of a row whose onset search failed.
const ONSET_FAILED: &str = "onset search";

/// Per rigidity task `(realization, γ_c)`: the two readings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConicReadings {
    pub tension: Vec<(i64, GammaC)>,
    pub rigid: Vec<(i64, GammaC)>,
    pub threshold: Vec<(i64, GammaC)>,
}

/// The readings of the rows of `df` (columns realization, status, gamma_c_tension,
/// gamma_c_rigid_lower, gamma_c_rigid_upper, gamma_c_k_threshold, note).
pub fn conic_readings(df: &DataFrame) -> Result<ConicReadings> {
    let floats = |name: &str| -> Result<Vec<Option<f64>>> {
        let c = df
            .column(name)
            .with_context(|| format!("rigidity table: column `{name}` is missing"))?;
        Ok(c.cast(&DataType::Float64)?.f64()?.iter().collect())
    };
    let strs = |name: &str| -> Result<Vec<String>> {
        let c = df
            .column(name)
            .with_context(|| format!("rigidity table: column `{name}` is missing"))?;
        Ok(c.str()?
            .iter()
            .map(|v| v.unwrap_or_default().to_string())
            .collect())
    };
    let [real, tension, lower, upper, threshold] = [
        col::REALIZATION,
        col::GAMMA_C_TENSION,
        col::GAMMA_C_RIGID_LOWER,
        col::GAMMA_C_RIGID_UPPER,
        col::GAMMA_C_K_THRESHOLD,
    ]
    .map(floats);
    let (real, tension, lower, upper, threshold) = (real?, tension?, lower?, upper?, threshold?);
    let (status, note) = (strs(col::STATUS)?, strs(col::NOTE)?);
    let mut out = ConicReadings::default();
    for i in 0..df.height() {
        let r = real[i].context("rigidity table: null realization")? as i64;
        let missing = match status[i].as_str() {
            NEVER_RIGID => Unresolved::NeverRigid,
            NOT_SOLVED => Unresolved::NotSolved,
            _ if note[i].starts_with(ONSET_FAILED) => Unresolved::NotSolved,
            _ => Unresolved::NeverRigid,
        };
        let reading = |b: Option<Bracket>| b.map_or(GammaC::Unresolved(missing), GammaC::Bracket);
        let point = |g: f64| Bracket {
            last_floppy: g,
            first_rigid: g,
        };
        let onset = lower[i].zip(upper[i]).map(|(l, u)| Bracket {
            last_floppy: l,
            first_rigid: u,
        });
        out.tension.push((r, reading(tension[i].map(point))));
        out.rigid.push((r, reading(onset)));
        out.threshold.push((r, reading(threshold[i].map(point))));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::Column;

    /// Rows (realization, status, first tension, onset bracket, note); the threshold onset is
    /// the first tension's value when the onset is there.
    fn table(rows: &[(i64, &str, Option<f64>, Option<(f64, f64)>, &str)]) -> DataFrame {
        let c = |n: &str, v: Vec<Option<f64>>| Column::new(n.into(), v);
        let s = |n: &str, v: Vec<&str>| Column::new(n.into(), v);
        DataFrame::new(
            rows.len(),
            vec![
                Column::new(
                    col::REALIZATION.into(),
                    rows.iter().map(|r| r.0).collect::<Vec<i64>>(),
                ),
                s(col::STATUS, rows.iter().map(|r| r.1).collect()),
                c(col::GAMMA_C_TENSION, rows.iter().map(|r| r.2).collect()),
                c(
                    col::GAMMA_C_RIGID_LOWER,
                    rows.iter().map(|r| r.3.map(|b| b.0)).collect(),
                ),
                c(
                    col::GAMMA_C_RIGID_UPPER,
                    rows.iter().map(|r| r.3.map(|b| b.1)).collect(),
                ),
                c(
                    col::GAMMA_C_K_THRESHOLD,
                    rows.iter().map(|r| r.3.and(r.2)).collect(),
                ),
                s(col::NOTE, rows.iter().map(|r| r.4).collect()),
            ],
        )
        .unwrap()
    }

    #[test]
    fn each_status_becomes_its_reading() {
        let df = table(&[
            (0, "AlmostSolved", Some(0.16), Some((0.26, 0.2601)), ""),
            (1, "Solved", Some(0.2), None, ""),
            (
                2,
                "AlmostSolved",
                Some(0.2),
                None,
                "onset search: the conic solver ended",
            ),
            (3, "never_rigid", None, None, "never rigid in direction +1"),
            (4, "not_solved", None, None, "the conic solver ended"),
        ]);
        let r = conic_readings(&df).unwrap();
        let b = |l, u| {
            GammaC::Bracket(Bracket {
                last_floppy: l,
                first_rigid: u,
            })
        };
        let u = GammaC::Unresolved;
        assert_eq!(
            r.tension.iter().map(|t| t.1).collect::<Vec<_>>(),
            [
                b(0.16, 0.16),
                b(0.2, 0.2),
                b(0.2, 0.2),
                u(Unresolved::NeverRigid),
                u(Unresolved::NotSolved)
            ]
        );
        assert_eq!(
            r.rigid.iter().map(|t| t.1).collect::<Vec<_>>(),
            [
                b(0.26, 0.2601),
                u(Unresolved::NeverRigid),
                u(Unresolved::NotSolved),
                u(Unresolved::NeverRigid),
                u(Unresolved::NotSolved)
            ]
        );
        assert_eq!(r.threshold[0].1, b(0.16, 0.16));
        assert_eq!(r.threshold[1].1, u(Unresolved::NeverRigid));
    }

    #[test]
    fn a_table_without_the_readings_is_an_error_naming_the_column() {
        let df = table(&[(0, "Solved", Some(0.1), None, "")])
            .drop(col::GAMMA_C_TENSION)
            .unwrap();
        let e = conic_readings(&df).unwrap_err();
        assert!(format!("{e:#}").contains("gamma_c_tension"), "{e:#}");
    }
}
