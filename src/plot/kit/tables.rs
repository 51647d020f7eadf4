//! `TableSet`: the named result tables a figure reads (loaded from `results/` by file name), and
//! `Table`, a filtered view whose errors name the table, the filter and the missing column.

use crate::io::schema::col;
use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use polars::prelude::*;

/// Named DataFrames: `networks`, `linear`, `sweeps`, `curves`, `observables`, `fits`,
/// `speed_vs_error`, `view_<arch>` (see docs/tables.md and docs/model.md, "Figures").
#[derive(Clone, Debug, Default)]
pub struct TableSet {
    tables: BTreeMap<String, DataFrame>,
}

impl TableSet {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn insert(&mut self, name: &str, df: DataFrame) {
        self.tables.insert(name.to_string(), df);
    }

    pub fn remove(&mut self, name: &str) -> Option<DataFrame> {
        self.tables.remove(name)
    }

    /// Every `*.parquet` directly in `dir`, named by file stem.
    pub fn load(dir: &Path) -> Result<Self> {
        let mut set = TableSet::new();
        let entries = std::fs::read_dir(dir)
            .with_context(|| format!("reading results directory {}", dir.display()))?;
        for e in entries {
            let path = e?.path();
            if path.extension().is_some_and(|x| x == "parquet") {
                let stem = path
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or_default()
                    .to_string();
                let (df, _) = crate::io::parquet::read(&path)?;
                set.insert(&stem, df);
            }
        }
        Ok(set)
    }

    /// The table `name`, or an error naming it and the file it comes from.
    pub fn table(&self, name: &str) -> Result<Table> {
        let df = self
            .tables
            .get(name)
            .ok_or_else(|| anyhow!("missing table `{name}` (results/{name}.parquet)"))?;
        Ok(Table {
            what: name.to_string(),
            df: df.clone(),
        })
    }
}

/// A table, possibly filtered; `what` describes it in errors, e.g. `curves[set=tri_l3]`.
#[derive(Clone, Debug)]
pub struct Table {
    pub what: String,
    pub df: DataFrame,
}

impl Table {
    fn column(&self, col: &str) -> Result<&Column> {
        self.df
            .column(col)
            .map_err(|_| anyhow!("table `{}` has no column `{col}`", self.what))
    }

    /// The same table, failing with the first of `cols` it lacks.
    pub fn require(self, cols: &[&str]) -> Result<Table> {
        for c in cols {
            self.column(c)?;
        }
        Ok(self)
    }

    pub fn len(&self) -> usize {
        self.df.height()
    }

    pub fn is_empty(&self) -> bool {
        self.df.height() == 0
    }

    /// A numeric column as f64 (nulls become NaN).
    pub fn f64(&self, col: &str) -> Result<Vec<f64>> {
        let c = self
            .column(col)?
            .cast(&DataType::Float64)
            .map_err(|_| anyhow!("column `{col}` of `{}` is not numeric", self.what))?;
        Ok(c.f64()?.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    }

    /// A string column (nulls become "").
    pub fn str(&self, col: &str) -> Result<Vec<String>> {
        let c = self.column(col)?.cast(&DataType::String)?;
        Ok(c.str()?
            .iter()
            .map(|v| v.unwrap_or_default().to_string())
            .collect())
    }

    /// `what` with one more filter condition.
    fn refined(&self, cond: &str) -> String {
        match self.what.strip_suffix(']') {
            Some(head) => format!("{head}, {cond}]"),
            None => format!("{}[{cond}]", self.what),
        }
    }

    fn filter(&self, mask: Vec<bool>, what: String) -> Result<Table> {
        let mask = BooleanChunked::from_slice("mask".into(), &mask);
        Ok(Table {
            what,
            df: self.df.filter(&mask)?,
        })
    }

    /// Rows whose column `col` equals `value` (string or number compared as text).
    pub fn eq(&self, col: &str, value: &str) -> Result<Table> {
        let what = self.refined(&format!("{col}={value}"));
        let v = self.column(col)?;
        let mask: Vec<bool> = if v.dtype().is_primitive_numeric() {
            let x: f64 = value
                .parse()
                .map_err(|_| anyhow!("`{value}` is not a number for column `{col}`"))?;
            self.f64(col)?.iter().map(|&y| y == x).collect()
        } else {
            self.str(col)?.iter().map(|s| s == value).collect()
        };
        self.filter(mask, what)
    }

    /// Rows where `col` is above `value`.
    pub fn above(&self, col: &str, value: f64) -> Result<Table> {
        let mask = self.f64(col)?.iter().map(|&y| y > value).collect();
        self.filter(mask, self.refined(&format!("{col}>{value}")))
    }

    /// Rows where `col` is within a relative 1e-6 of `value` (κ̃ values from floats).
    pub fn near(&self, col: &str, value: f64) -> Result<Table> {
        let mask = self
            .f64(col)?
            .iter()
            .map(|&y| (y - value).abs() <= 1e-6 * value.abs().max(1e-300))
            .collect();
        self.filter(mask, self.refined(&format!("{col}≈{value}")))
    }

    /// The same table, failing if it has no rows.
    pub fn nonempty(self) -> Result<Table> {
        if self.is_empty() {
            bail!("table `{}` has no rows", self.what);
        }
        Ok(self)
    }

    /// Sorted distinct finite values of a numeric column.
    pub fn distinct(&self, col: &str) -> Result<Vec<f64>> {
        let mut v: Vec<f64> = self
            .f64(col)?
            .into_iter()
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        Ok(v)
    }

    /// Sorted distinct values of a string column.
    pub fn distinct_str(&self, col: &str) -> Result<Vec<String>> {
        let mut v = self.str(col)?;
        v.sort();
        v.dedup();
        Ok(v)
    }

    /// Columns `x` and `y`, paired and sorted by `x`.
    pub fn xy(&self, x: &str, y: &str) -> Result<(Vec<f64>, Vec<f64>)> {
        let (xs, ys) = (self.f64(x)?, self.f64(y)?);
        let mut p: Vec<(f64, f64)> = xs.into_iter().zip(ys).collect();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(p.into_iter().unzip())
    }

    /// The single value of `col` (first row), failing on an empty table.
    pub fn scalar(&self, col: &str) -> Result<f64> {
        self.f64(col)?
            .first()
            .copied()
            .ok_or_else(|| anyhow!("table `{}` has no rows (needed `{col}`)", self.what))
    }
}

/// `fits` value of `quantity` in `scope`.
pub fn fit_value(tables: &TableSet, quantity: &str, scope: &str) -> Result<f64> {
    tables
        .table("fits")?
        .eq(col::QUANTITY, quantity)?
        .eq(col::SCOPE, scope)?
        .nonempty()?
        .scalar(col::VALUE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set() -> TableSet {
        let mut s = TableSet::new();
        s.insert(
            "curves",
            df!("set" => ["a", "a", "b"], "gamma" => [0.2, 0.1, 0.3], "stiffness" => [2.0, 1.0, 3.0])
                .unwrap(),
        );
        s
    }

    #[test]
    fn missing_table_and_column_are_named() {
        let e = set().table("fits").unwrap_err().to_string();
        assert!(e.contains("`fits`"), "{e}");
        let e = set()
            .table("curves")
            .unwrap()
            .eq(col::SET, "a")
            .unwrap()
            .f64(col::SIGMA)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`sigma`") && e.contains("curves[set=a]"), "{e}");
    }

    #[test]
    fn filters_and_sorts() {
        let t = set().table("curves").unwrap().eq(col::SET, "a").unwrap();
        assert_eq!(
            t.xy(col::GAMMA, col::STIFFNESS).unwrap(),
            (vec![0.1, 0.2], vec![1.0, 2.0])
        );
        let e = t
            .eq(col::SET, "b")
            .unwrap()
            .nonempty()
            .unwrap_err()
            .to_string();
        assert!(e.contains("no rows"), "{e}");
    }
}
