//! Figures (issue 6): every data figure of the paper, plus network views and the speed report,
//! drawn from result tables only — no module here runs physics.
//!
//! Each figure module turns a [`TableSet`] into a [`chart::Figure`] (or, for network views, a
//! [`network_view::NetworkView`]); [`render`] writes `<stem>.png`, `<stem>.svg` and
//! `data/<stem>.parquet` under the output directory. Set names and the extra tables the figures
//! expect are listed in docs/model.md, "Figures".

pub mod figures;
pub mod kit;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

use figures::{
    fig1, fig2, fig3, fig5, fig6, fig8, fig9, fig10, gamma_c_size, network_view, readme, rigidity,
    size_step, speed,
};
pub use kit::tables::{Table, TableSet};
use kit::{chart, data, style};

/// Every figure stem, in the order of figures/README.md.
pub const STEMS: &[&str] = &[
    "fig1a",
    "fig1a_inset",
    "fig1b",
    "fig1c",
    "fig1c_inset",
    "fig1c_111",
    "size_step",
    "gamma_c_size",
    "fig2a",
    "fig2b",
    "fig3a",
    "fig3b",
    "fig5a",
    "fig5b",
    "fig5c",
    "fig6a",
    "fig6b",
    "fig6c",
    "fig8",
    "fig9a",
    "fig9b",
    "fig10",
    "network_triangular",
    "network_fcc",
    "network_mikado",
    "gamma_c_readings",
    "backbone",
    "speed_vs_error",
    "speed_scaling",
];

/// Something that can be drawn on either backend.
pub trait Drawable {
    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
    fn data(&self) -> Result<polars::prelude::DataFrame>;
    /// Image size in px (PNG) and user units (SVG).
    fn size(&self) -> (u32, u32) {
        style::SIZE
    }
    /// Extra caption text for figures/README.md (e.g. left-out rows).
    fn caption_note(&self) -> String {
        String::new()
    }
}

impl Drawable for chart::Figure {
    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        chart::draw(area, self)
    }
    fn data(&self) -> Result<polars::prelude::DataFrame> {
        data::figure_frame(self)
    }
}

impl Drawable for chart::Stacked {
    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        chart::draw_stacked(area, self)
    }
    fn data(&self) -> Result<polars::prelude::DataFrame> {
        data::stacked_frame(self)
    }
    fn size(&self) -> (u32, u32) {
        chart::Stacked::size(self)
    }
    fn caption_note(&self) -> String {
        self.caption_note.clone()
    }
}

/// Build the chart of a data figure.
fn chart_of(stem: &str, t: &TableSet) -> Result<chart::Figure> {
    match stem {
        "fig1a" => fig1::fig1a(t),
        "fig1a_inset" => fig1::fig1a_inset(t),
        "fig1b" => fig1::fig1b(t),
        "fig1c" => fig1::fig1c(t),
        "fig1c_inset" => fig1::fig1c_inset(t),
        "fig1c_111" => fig1::fig1c_111(t),
        "fig2a" => fig2::fig2a(t),
        "fig2b" => fig2::fig2b(t),
        "fig3a" => fig3::fig3a(t),
        "fig3b" => fig3::fig3b(t),
        "fig5a" => fig5::fig5a(t),
        "fig5b" => fig5::fig5b(t),
        "fig5c" => fig5::fig5c(t),
        "fig6a" => fig6::fig6a(t),
        "fig6b" => fig6::fig6b(t),
        "fig6c" => fig6::fig6c(t),
        "fig8" => fig8::fig8(t),
        "fig9a" => fig9::fig9a(t),
        "fig9b" => fig9::fig9b(t),
        "fig10" => fig10::fig10(t),
        "gamma_c_readings" => rigidity::gamma_c_readings(t),
        _ => Err(anyhow!(
            "unknown figure `{stem}`; known: {}",
            STEMS.join(", ")
        )),
    }
}

/// Render figure `stem` from `tables` into `out_dir` (PNG, SVG) and `out_dir/data` (Parquet).
/// Returns the written paths. Fails, naming the table or column, when data are missing.
pub fn render(stem: &str, tables: &TableSet, out_dir: &Path) -> Result<Vec<PathBuf>> {
    style::ensure_font();
    let result = match (stem, stem.strip_prefix("network_")) {
        (_, Some(arch)) if STEMS.contains(&stem) => {
            network_view::view(tables, arch).and_then(|v| write_all(stem, &v, out_dir))
        }
        ("size_step", _) => size_step::size_step(tables).and_then(|f| write_all(stem, &f, out_dir)),
        ("gamma_c_size", _) => {
            gamma_c_size::gamma_c_size(tables).and_then(|f| write_all(stem, &f, out_dir))
        }
        ("backbone", _) => rigidity::backbone(tables).and_then(|f| write_all(stem, &f, out_dir)),
        ("speed_vs_error", _) => {
            speed::speed_vs_error(tables).and_then(|f| write_all(stem, &f, out_dir))
        }
        ("speed_scaling", _) => {
            speed::speed_scaling(tables).and_then(|f| write_all(stem, &f, out_dir))
        }
        _ => chart_of(stem, tables).and_then(|f| write_all(stem, &f, out_dir)),
    };
    result.with_context(|| format!("figure `{stem}`"))
}

fn write_all<F: Drawable>(stem: &str, fig: &F, out_dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let png = out_dir.join(format!("{stem}.png"));
    let svg = out_dir.join(format!("{stem}.svg"));
    {
        let root = BitMapBackend::new(&png, fig.size()).into_drawing_area();
        fig.draw_on(&root)
            .map_err(|e| anyhow!("drawing {}: {e}", png.display()))?;
        root.present()
            .map_err(|e| anyhow!("writing {}: {e}", png.display()))?;
    }
    {
        let root = SVGBackend::new(&svg, fig.size()).into_drawing_area();
        fig.draw_on(&root)
            .map_err(|e| anyhow!("drawing {}: {e}", svg.display()))?;
        root.present()
            .map_err(|e| anyhow!("writing {}: {e}", svg.display()))?;
    }
    let mut df = fig.data()?;
    if df.height() == 0 {
        bail!("figure `{stem}` has no data to plot");
    }
    let data = data::write(&out_dir.join("data"), stem, &mut df, &fig.caption_note())?;
    Ok(vec![png, svg, data])
}

/// Render every stem; the first failure is returned after trying all, listing every failure.
pub fn render_all(tables: &TableSet, out_dir: &Path) -> Result<Vec<PathBuf>> {
    let mut paths = Vec::new();
    let mut failures = Vec::new();
    for stem in STEMS {
        match render(stem, tables, out_dir) {
            Ok(p) => paths.extend(p),
            Err(e) => failures.push(format!("{e:#}")),
        }
    }
    readme::write(out_dir)?;
    if !failures.is_empty() {
        bail!(
            "{} figure(s) failed:\n{}",
            failures.len(),
            failures.join("\n")
        );
    }
    Ok(paths)
}
