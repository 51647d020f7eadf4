//! figures/README.md: every figure embedded, with its caption and the panel of the paper
//! (Licup, Sharma & MacKintosh, PRE 93, 012407 (2016)) it reproduces.

use std::path::Path;

use anyhow::{Context, Result};

use super::STEMS;

/// (stem, paper panel, caption)
pub const CAPTIONS: &[(&str, &str, &str)] = &[
    (
        "fig1a",
        "Fig. 1(a) and inset",
        "Stiffness K vs shear strain γ of the 2D lattice, L/l_c = 3 (z = 3.2, filled) and L/l_c = 9 (z = 3.8, open), one colour per κ̃; κ = 0 dashed; green diamonds: onset (γ₀, K₀). Inset: linear modulus G vs κ̃ with slope 1 (dashed) and slope 0 (solid).",
    ),
    (
        "fig1b",
        "Fig. 1(b)",
        "K/ρ̃ vs γ: 2D Mikado (L/l_c = 11, z = 3.6, filled) against the 2D lattice (L/l_c = 6, z = 3.6, open), each normalised by its ρ̃.",
    ),
    (
        "fig1c",
        "Fig. 1(c) and inset",
        "K/ρ̃ vs γ: 3D FCC lattice (filled) against the 2D lattice (open), both z = 3.2. Inset: G/ρ̃ vs κ/(μ l_c²) with the measured l_c of each network.",
    ),
    (
        "fig2a",
        "Fig. 2(a)",
        "G/G_aff vs L/λ_NA, λ_NA = l_c (l_c/l_b)^ζ, all sets; dashed: slope 2/ζ.",
    ),
    (
        "fig2b",
        "Fig. 2(b) and inset",
        "G/G_aff vs (L − L_r)/λ_NA with the fitted L_r; dashed: slope 2/ζ. Inset: G/G_aff vs κ̃ (L − L_r)².",
    ),
    (
        "fig3a",
        "Fig. 3(a) and inset",
        "Shear stress σ (filled) and −τ (open) vs γ per κ̃, 2D lattice L/l_c = 3, and one Mikado curve (red); green: onset stresses; dotted blue: γ_c. Inset: σ₀ and −τ₀ vs κ̃.",
    ),
    (
        "fig3b",
        "Fig. 3(b) and insets",
        "K vs σ per κ̃ (2D lattice, L/l_c = 3); green: (σ₀, K₀); dashed guides K ∼ σ^α and K ∼ σ^{1/2}. Insets: K₀ vs σ₀, and α vs κ̃.",
    ),
    (
        "fig5a",
        "Fig. 5(a)",
        "Mean excess length ⟨δℒ⟩/γ² vs γ per κ̃; regimes I (linear), II (γ₀ < γ < γ_c), III (γ > γ_c) of the most floppy network, dotted at γ₀ and γ_c.",
    ),
    (
        "fig5b",
        "Fig. 5(b)",
        "Bending fraction U_b/U of the elastic energy vs γ per κ̃.",
    ),
    (
        "fig5c",
        "Fig. 5(c) and inset",
        "Stretching fraction U_s/U vs γ per κ̃. Inset: U_b and U_s in the linear regime vs κ̃, guides ∝ κ̃ (dashed) and ∝ κ̃² (dotted).",
    ),
    (
        "fig6a",
        "Fig. 6(a)",
        "Onset strain γ₀ of floppy 2D lattices (smallest κ̃) vs L/l_c; dashed: A (l_c/L)² with the fitted A.",
    ),
    (
        "fig6b",
        "Fig. 6(b)",
        "γ₀ vs κ̃ for the 2D lattices L/l_c = 3 (○), 6 (△), 9 (◇), 15 (□), the 3D lattice (×) and Mikado (+); dashed: fitted γ_g + Bκ̃.",
    ),
    (
        "fig6c",
        "Fig. 6(c)",
        "Collapse of Fig. 6(b): (γ₀ − γ_g)/γ_g vs Bκ̃/γ_g onto y = x.",
    ),
    (
        "fig8",
        "Fig. 8",
        "Susceptibility χ vs L/l_c per κ̃; dashed: (L/l_c)²; dotted, same colour: 1/γ₀.",
    ),
    (
        "fig9a",
        "Fig. 9(a)",
        "K vs σ (filled) against G + χ|τ| vs σ (open) for L/l_c = 3, 9 and Mikado at one κ̃.",
    ),
    (
        "fig9b",
        "Fig. 9(b)",
        "K vs σ of the 2D lattice L/l_c = 3 with fixed (filled) and free (open, dotted) normal boundaries, per κ̃.",
    ),
    (
        "fig10",
        "Fig. 10",
        "K/G vs γ: softening dip of the 2D lattice at z = 3.8, L/l_c = 9 (filled), absent with undulations from a small normal pre-compression (open) and at z = 3.2 (black).",
    ),
    (
        "network_triangular",
        "beyond the paper",
        "2D triangular lattice undeformed and at large shear, segments coloured by tension.",
    ),
    (
        "network_fcc",
        "beyond the paper",
        "3D FCC lattice (a slab projected on the shear plane) undeformed and at large shear, segments coloured by tension.",
    ),
    (
        "network_mikado",
        "beyond the paper",
        "2D Mikado network undeformed and at large shear, segments coloured by tension.",
    ),
    (
        "speed_vs_error",
        "beyond the paper",
        "Speed report (docs/speed.md): max relative error of K (top) and of σ (bottom) against the reference vs wall time relative to the default setting (same task and repeat), one marker per solver (colour per solver, or per case when there are several), filled without and open with adaptive refinement; bars: min–max over repeats; ringed: the default setting; dotted grey: the reference's cost; dashed: the Pareto front.",
    ),
    (
        "speed_scaling",
        "beyond the paper",
        "Wall time per strain step of the default setting vs number of nodes N, per network set (all repeats), with the fitted power law N^p (exponent ± standard error in the legend).",
    ),
];

/// The extra caption a figure stored in its data file's metadata (empty if none).
fn caption_note(dir: &Path, stem: &str) -> String {
    let path = dir.join("data").join(format!("{stem}.parquet"));
    crate::io::parquet::read(&path)
        .ok()
        .and_then(|(_, meta)| meta.get(super::data::CAPTION_NOTE).cloned())
        .map(|n| format!(" {n}"))
        .unwrap_or_default()
}

/// The README text for the figures in `dir`.
pub fn text(dir: &Path) -> String {
    let mut s = String::from(
        "# Figures\n\nReproductions of the data figures of Licup, Sharma & MacKintosh, *Elastic regimes of sub-isostatic \
         athermal fiber networks*, Phys. Rev. E 93, 012407 (2016), drawn from the tables in `results/`. Each figure is \
         a PNG and an SVG; its plotted data are in `data/<stem>.parquet`.\n\n",
    );
    for stem in STEMS {
        let (panel, caption) = CAPTIONS
            .iter()
            .find(|c| c.0 == *stem)
            .map(|c| (c.1, c.2))
            .unwrap_or(("", ""));
        let note = caption_note(dir, stem);
        s.push_str(&format!("## {stem} — {panel}\n\n![{stem}]({stem}.png)\n\n{caption}{note} ([SVG]({stem}.svg), [data](data/{stem}.parquet))\n\n"));
    }
    s
}

/// Write `out_dir/README.md`.
pub fn write(out_dir: &Path) -> Result<()> {
    let path = out_dir.join("README.md");
    std::fs::write(&path, text(out_dir)).with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stem_has_a_caption() {
        for stem in STEMS {
            assert!(
                CAPTIONS.iter().any(|c| c.0 == *stem),
                "{stem} has no caption"
            );
        }
        assert_eq!(CAPTIONS.len(), STEMS.len());
    }
}
