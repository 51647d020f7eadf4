//! `figures/data/<stem>.parquet`: every plotted point of a figure in long format, so anyone can
//! replot it: panel (main | inset1 | …), series (legend text, or `guide`), x, y, and the panel's
//! axis labels as plain text; `y_low`, `y_high` (the vertical error bar, NaN without one) only in
//! figures that draw vertical error bars.

use std::path::Path;

use anyhow::Result;
use polars::prelude::*;

use super::axes::plain;
use super::chart::{Figure, Panel, Stacked};
use crate::io::parquet::{Metadata, write_atomic};

/// Long-format table of a chart figure.
pub fn figure_frame(fig: &Figure) -> Result<DataFrame> {
    let mut rows = Rows::default();
    rows.panel("main", &fig.main);
    for (i, p) in fig.insets.iter().enumerate() {
        rows.panel(&format!("inset{}", i + 1), p);
    }
    rows.frame()
}

/// Long-format table of stacked figures: panels `a.main`, `a.inset1`, `b.main`, …
pub fn stacked_frame(st: &Stacked) -> Result<DataFrame> {
    let mut rows = Rows::default();
    for (fig, letter) in st.panels.iter().zip('a'..='z') {
        rows.panel(&format!("{letter}.main"), &fig.main);
        for (i, p) in fig.insets.iter().enumerate() {
            rows.panel(&format!("{letter}.inset{}", i + 1), p);
        }
    }
    rows.frame()
}

/// Columns of a long-format figure table, filled row by row.
#[derive(Default)]
pub struct Rows {
    panel: Vec<String>,
    series: Vec<String>,
    x: Vec<f64>,
    y: Vec<f64>,
    x_label: Vec<String>,
    y_label: Vec<String>,
    y_err: Vec<(f64, f64)>,
}

impl Rows {
    fn panel(&mut self, name: &str, p: &Panel) {
        let series = p
            .series
            .iter()
            .map(|s| (s, false))
            .chain(p.guides.iter().map(|s| (s, true)));
        for (s, guide) in series {
            let label = if s.label.is_empty() && guide {
                "guide".to_string()
            } else {
                plain(&s.label)
            };
            for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
                self.push(name, &label, x, y, &plain(&p.x_label), &plain(&p.y_label));
                if let (Some(e), Some(last)) = (s.y_err.get(i), self.y_err.last_mut()) {
                    *last = *e;
                }
            }
        }
    }

    pub fn push(
        &mut self,
        panel: &str,
        series: &str,
        x: f64,
        y: f64,
        x_label: &str,
        y_label: &str,
    ) {
        self.panel.push(panel.into());
        self.series.push(series.into());
        self.x.push(x);
        self.y.push(y);
        self.x_label.push(x_label.into());
        self.y_label.push(y_label.into());
        self.y_err.push((f64::NAN, f64::NAN));
    }

    pub fn frame(self) -> Result<DataFrame> {
        let bars = self
            .y_err
            .iter()
            .any(|e| e.0.is_finite() || e.1.is_finite());
        let (low, high): (Vec<f64>, Vec<f64>) = self.y_err.into_iter().unzip();
        let mut df = df!(
            "panel" => self.panel,
            "series" => self.series,
            "x" => self.x,
            "y" => self.y,
            "x_label" => self.x_label,
            "y_label" => self.y_label,
        )?;
        if bars {
            df.with_column(Column::new("y_low".into(), low))?;
            df.with_column(Column::new("y_high".into(), high))?;
        }
        Ok(df)
    }
}

/// Metadata key of a figure's extra caption text (read back by the README generator).
pub const CAPTION_NOTE: &str = "fibernet.caption_note";

/// Write `df` as `data_dir/<stem>.parquet` with the figure stem (and a non-empty extra caption
/// `note`) in the metadata.
pub fn write(
    data_dir: &Path,
    stem: &str,
    df: &mut DataFrame,
    note: &str,
) -> Result<std::path::PathBuf> {
    let path = data_dir.join(format!("{stem}.parquet"));
    let mut meta = Metadata::from([
        ("fibernet.figure".to_string(), stem.to_string()),
        (
            "fibernet.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
    ]);
    if !note.is_empty() {
        meta.insert(CAPTION_NOTE.to_string(), note.to_string());
    }
    write_atomic(&path, df, &meta)?;
    Ok(path)
}
