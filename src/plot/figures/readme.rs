//! figures/README.md: every figure embedded, with its caption and the panel of the paper
//! (Licup, Sharma & MacKintosh, PRE 93, 012407 (2016)) it reproduces.

use std::path::Path;

use anyhow::{Context, Result};

use crate::analysis::scorecard::claims::spec;
use crate::plot::STEMS;

/// (stem, paper panel, caption)
pub const CAPTIONS: &[(&str, &str, &str)] = &[
    (
        "fig1a",
        "Fig. 1(a)",
        "Stiffness K vs shear strain γ of the 2D lattice, L/l_c = 3 (z = 3.2, filled) and L/l_c = 9 (z = 3.8, open), one colour per κ̃; κ = 0 dashed; green diamonds: onset (γ₀, K₀). The inset is `fig1a_inset`. (L/l_c are the paper's nominal values; the measured ones are about 4 and 19.)",
    ),
    (
        "fig1a_inset",
        "Fig. 1(a), inset",
        "Linear modulus G vs κ̃ of the 2D lattice, L/l_c = 3 (z = 3.2) and 9 (z = 3.8), all realizations, with G ∼ κ̃ (dashed, through the smallest κ̃) and G ∼ κ̃⁰ (solid, at the largest G) per network, in its colour.",
    ),
    (
        "fig1b",
        "Fig. 1(b)",
        "K/ρ̃ vs γ: 2D Mikado (L/l_c = 11, z = 3.6, filled) against the 2D lattice (L/l_c = 6, z = 3.6, open), each normalised by its ρ̃.",
    ),
    (
        "fig1c",
        "Fig. 1(c)",
        "K/ρ̃ vs γ: 3D FCC lattice (filled) against the 2D lattice (open), both z = 3.2. The inset is `fig1c_inset`.",
    ),
    (
        "fig1c_inset",
        "Fig. 1(c), inset",
        "Linear modulus G/ρ̃ vs κ/(μ l_c²) of the 3D FCC (filled) and 2D (open) lattice at z = 3.2, all realizations, each with its measured l_c (mean over realizations in the legend, in lattice spacings ℓ₀).",
    ),
    (
        "fig1c_111",
        "Fig. 1(c), {111} shear",
        "As Fig. 1(c) with the FCC lattice sheared in a {111} plane (y ∥ [111], x ∥ [11-2]; filled) against the 2D lattice (open), both z = 3.2: the orientation test of issue 20.",
    ),
    (
        "size_step",
        "— (issue 20)",
        "Box-size convergence of the compared families. Top: γ_c (onset of extensive rigidity, cone program) against the box size, W for 2D, n cells for FCC, W in rod lengths for Mikado; filled: the ensemble γ_c (median over sweeps) at the family's size and one size step away, open: each realization. Bottom: Ḡ at the size step over Ḡ at the family's size vs κ̃ (Ḡ the mean linear G over realizations); dashed: the claims' |ΔG|/mean = 0.2.",
    ),
    (
        "gamma_c_size",
        "— (issue 32)",
        "γ_c over box size by the cone program (docs/claims.md, \"γ_c over box size\"). Top: per family, the onset of extensive rigidity (filled, joined) and the first-tension γ_c (open) against the box size (W for 2D, n cells for FCC, W in rod lengths for Mikado), mean over realizations (each the mean of ±γ) ± one standard error (≥ 5 realizations); dashed: the fit γ_c = γ_∞ + a/s of the onset, γ_∞ ± its standard error in the legend. Bottom: the fraction of realizations × directions whose first-tension backbone is a string (its taut cables on fewer than 10% of the fibers).",
    ),
    (
        "fig2a",
        "Fig. 2(a)",
        "G/G_aff vs L/λ_NA, λ_NA = l_c (l_c/l_b)^ζ, all sets; dashed: slope 2/ζ. Floppy networks (G/G_aff below 10⁻¹², i.e. zero to rounding, at some κ̃) are left out.",
    ),
    (
        "fig2b",
        "Fig. 2(b) and inset",
        "G/G_aff vs (L − L_r)/λ_NA with the fitted L_r; dashed: slope 2/ζ. Inset: G/G_aff vs κ̃ (L − L_r)². Floppy networks left out as in fig2a.",
    ),
    (
        "fig3a",
        "Fig. 3(a) and inset",
        "Shear stress σ (filled) and −τ (open) vs γ per κ̃, 2D lattice L/l_c = 3, and one Mikado curve (red); green: onset stresses; dotted blue: γ_c. Inset: σ₀ (small filled circles) and −τ₀ (open squares) vs κ̃; they coincide, as the onset is where σ = −τ.",
    ),
    (
        "fig3b",
        "Fig. 3(b) and insets",
        "K vs σ per κ̃ (2D lattice, L/l_c = 3); green: (σ₀, K₀) at κ̃ > 0; dashed guides K ∼ σ^α (from the smallest κ̃ with a measured α) and K ∼ σ^{1/2}. Insets: K₀ vs σ₀, and α vs κ̃. α is drawn only where the tables measure it (a fit over γ₀ ≤ γ ≤ γ_c); when no κ̃ > 0 has α, the σ^α guide and the α inset are absent.",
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
        "Onset strain γ₀ of floppy 2D lattices (smallest κ̃ > 0) vs measured L/l_c; dashed: A (l_c/L)² with the globally fitted A.",
    ),
    (
        "fig6b",
        "Fig. 6(b)",
        "γ₀ vs κ̃ for the 2D lattices (paper: L/l_c = 3, 6, 9, 15; measured here ≈ 4 ○, 9 △, 15 ◇, 19 □ — z = 3.8 gives 19), the 3D lattice (×) and Mikado (+); dashed, same colour: γ_g + Bκ̃ with A and B fitted on the 2D lattices (as the paper's caption, 3D and Mikado are for comparison), γ_g = A (l_c/L)².",
    ),
    (
        "fig6c",
        "Fig. 6(c)",
        "Collapse of Fig. 6(b) by Eq. 13: γ₀/γ_g vs Bκ̃/γ_g onto 1 + x (plateau at 1 in the floppy limit, then linear); every κ̃ > 0 is drawn, including γ₀ < γ_g.",
    ),
    (
        "fig8",
        "Fig. 8",
        "Susceptibility χ vs L/l_c per κ̃ > 0: the |τ|-weighted median of (K − G)/|τ| over the stiffening window W = (γ₀ by K = 2G, γ_c at the onset of extensive rigidity), drawn only where W holds ≥ 8 recorded strains (as the claims score it); dashed: (L/l_c)²; dotted, same colour: 1/γ₀ (K = 2G).",
    ),
    (
        "fig9a",
        "Fig. 9(a)",
        "K vs σ (filled) against G + χ|τ| vs σ with the paper's χ = (L/l_c)² (Eq. 18; open) at every recorded strain of the stiffening window W = (γ₀ by K = 2G, γ_c at the onset of extensive rigidity), for L/l_c = 3, 9 and Mikado at the smallest κ̃ all three have (the widest window). No open symbols where W is empty (γ₀ ≥ γ_c) or γ_c is unresolved.",
    ),
    (
        "fig9b",
        "Fig. 9(b)",
        "K vs σ of the 2D lattice L/l_c = 3 with fixed (filled) and free (open circles, dotted) normal boundaries, per κ̃ (free boundaries were run at the κ̃ of the free protocol only).",
    ),
    (
        "fig10",
        "Fig. 10",
        "K/G vs γ: softening dip of the 2D lattice at z = 3.8, L/l_c = 9 (filled), absent with undulations from a small normal pre-compression (open) and at z = 3.2 (black); dotted grey: K = G.",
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
        "gamma_c_readings",
        "beyond the paper (issue 29)",
        "The two κ = 0 readings of γ_c from the cone program, one point per realization × shear direction of every family: the onset of extensive rigidity (the first |γ| ≥ γ_c with K ≥ 0.1 G_aff, y) against the first-tension γ_c (the SOCP, x). On the dotted diagonal the first tension-bearing path is already an extensive backbone; far above it (FCC) the first path is a single taut string (docs/model.md, \"Two readings of γ_c\").",
    ),
    (
        "backbone",
        "beyond the paper (issue 29)",
        "The critical backbone at +γ_c (first tension) of realization 0 of each architecture: taut segments (dual tension > 1e-6 of the largest) coloured by their tension over the largest, every other segment faint.",
    ),
    (
        "speed_vs_error",
        "beyond the paper",
        "Speed report (docs/speed.md): one panel per network, max relative error of K against the reference vs wall time relative to the default setting (same task and repeat); colour per κ̃ (the κ̃ colours of every figure), one marker per solver, filled without and open with adaptive refinement; bars: min–max over repeats; ringed: the default setting; dotted grey: the reference's cost; dashed: the Pareto front of each κ̃; on the grey dashed line at the top: settings that left a step unconverged (its linear response failed, K error ∞). The errors of σ and τ are in results/speed_vs_error.parquet (docs/speed.md tabulates them).",
    ),
    (
        "speed_scaling",
        "beyond the paper",
        "Wall time per strain step of the default setting vs number of nodes N, per network set (all repeats), with the fitted power law N^p (exponent ± standard error in the legend).",
    ),
];

/// The claims (ids of `analysis::scorecard::claims::CLAIMS`, scored in results/CLAIMS.md) each figure
/// shows, by what the figure draws; figures without a claim have none.
pub const CLAIMS_OF: &[(&str, &[&str])] = &[
    (
        "fig1a_inset",
        &["g_kappa_bend", "g_kappa_stretch", "g_kappa_stretch_v1"],
    ),
    (
        "fig1b",
        &[
            "gamma_c_mikado_2d",
            "gamma_c_mikado_2d_tension",
            "gamma_c_mikado_2d_bracket",
        ],
    ),
    (
        "fig1c",
        &[
            "gamma_c_2d_3d",
            "gamma_c_2d_3d_tension",
            "gamma_c_2d_3d_bracket",
        ],
    ),
    (
        "fig1c_111",
        &[
            "gamma_c_2d_3d_111",
            "gamma_c_2d_3d_111_tension",
            "gamma_c_2d_3d_111_bracket",
        ],
    ),
    ("size_step", &["size_step_gamma_c", "size_step_g"]),
    ("gamma_c_size", &[]),
    ("fig1c_inset", &["g_collapse_2d_3d"]),
    ("fig2a", &["zeta_mikado"]),
    ("fig2b", &["zeta_lattice", "l_r_lc", "l_r"]),
    (
        "fig3a",
        &[
            "sigma_gamma",
            "sigma_gamma_v1",
            "tau_gamma2",
            "onset_stress_kappa",
            "onset_stress_ratio",
            "onset_stress_ratio_v1",
        ],
    ),
    ("fig3b", &["stiffness_sigma_half"]),
    ("fig5a", &["excess_peak_gamma_c"]),
    ("fig5c", &["u_b_kappa", "u_s_kappa"]),
    (
        "fig6a",
        &[
            "a_gamma_g_all",
            "a_gamma_g",
            "gamma_g_exponent_all",
            "gamma_g_exponent",
        ],
    ),
    (
        "fig6b",
        &["b_onset_all", "b_onset", "gamma0_rigid", "gamma0_rigid_v2"],
    ),
    ("fig8", &["chi_l_exponent", "chi_gamma0"]),
    (
        "fig9a",
        &[
            "stiffening_relation",
            "stiffening_relation_split",
            "stiffening_relation_cv",
            "stiffening_relation_v1",
        ],
    ),
    ("fig9b", &["free_normal", "free_normal_v1"]),
    (
        "fig10",
        &[
            "softening_dip",
            "softening_absent_z32",
            "softening_undulated",
            "softening_undulated_v1",
        ],
    ),
];

/// Whether figure `stem` is drawn in `dir` (a figure whose tasks are not stored is left out).
fn present(dir: &Path, stem: &str) -> bool {
    dir.join(format!("{stem}.png")).exists()
}

/// The one-screen index of the figures in `dir`: figure → paper panel → claims.
fn index(dir: &Path) -> String {
    let mut s = String::from(
        "| figure | paper panel | claims (status in [results/CLAIMS.md](../results/CLAIMS.md)) |\n\
         | --- | --- | --- |\n",
    );
    for (stem, panel, _) in CAPTIONS.iter().filter(|c| present(dir, c.0)) {
        let claims = CLAIMS_OF
            .iter()
            .find(|c| c.0 == *stem)
            .map(|c| {
                let names: Vec<&str> =
                    c.1.iter()
                        .filter_map(|id| spec(id))
                        .map(|c| c.claim)
                        .collect();
                names.join("; ")
            })
            .unwrap_or_default();
        s.push_str(&format!("| [{stem}](#{stem}) | {panel} | {claims} |\n"));
    }
    s + "\n"
}

/// The extra caption a figure stored in its data file's metadata (empty if none).
fn caption_note(dir: &Path, stem: &str) -> String {
    let path = dir.join("data").join(format!("{stem}.parquet"));
    crate::io::parquet::read(&path)
        .ok()
        .and_then(|(_, meta)| meta.get(crate::plot::kit::data::CAPTION_NOTE).cloned())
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
    s.push_str(&index(dir));
    for stem in STEMS.iter().filter(|s| present(dir, s)) {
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
    use crate::analysis::scorecard::claims::CLAIMS;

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

    #[test]
    fn the_index_names_real_figures_and_claims() {
        for (stem, ids) in CLAIMS_OF {
            assert!(STEMS.contains(stem), "{stem} is no figure");
            for id in *ids {
                assert!(spec(id).is_some(), "{id} is no claim");
            }
        }
        // Every claim with a figure in the paper is indexed (ζ for Mikado is Sec. III's, shown
        // by the collapse of fig2a).
        for c in CLAIMS {
            assert!(
                CLAIMS_OF.iter().any(|(_, ids)| ids.contains(&c.id)),
                "claim {} is in no figure's row",
                c.id
            );
        }
        let all = tempfile::tempdir().unwrap();
        for stem in STEMS {
            std::fs::write(all.path().join(format!("{stem}.png")), b"").unwrap();
        }
        let index_all = index(all.path());
        assert!(index_all.lines().count() < 40, "the index fits one screen");
        assert_eq!(index_all.lines().count(), STEMS.len() + 3);
        std::fs::remove_file(all.path().join("fig1a.png")).unwrap();
        assert!(
            !text(all.path()).contains("## fig1a —"),
            "a figure not drawn is left out"
        );
    }
}
