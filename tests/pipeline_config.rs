//! Malformed pipeline.toml files: each must exit non-zero with FILE:LINE and the key.

mod pipeline_support;

use std::process::Command;

use pipeline_support::TINY;

/// (what is wrong, replace this, with this, expected key in the message, expected line).
fn cases() -> Vec<(
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    usize,
)> {
    vec![
        (
            "syntax error",
            "seed = 11",
            "seed = = 11",
            "profile.tiny.networks.tri.seed",
            7,
        ),
        (
            "unknown key",
            "seed = 11",
            "seed = 11\nsead = 3",
            "profile.tiny.networks.tri.sead",
            8,
        ),
        (
            "unknown top-level table",
            "[profile.tiny.networks.tri]",
            "[profiles.x]\n[profile.tiny.networks.tri]",
            "profiles",
            2,
        ),
        (
            "wrong type",
            "size = 8",
            "size = \"eight\"",
            "profile.tiny.networks.tri.size",
            4,
        ),
        (
            "p > 1",
            "p = 0.6",
            "p = 1.5",
            "profile.tiny.networks.tri.p",
            5,
        ),
        (
            "p = 0",
            "p = 0.6",
            "p = 0.0",
            "profile.tiny.networks.tri.p",
            5,
        ),
        (
            "two targets",
            "p = 0.6",
            "p = 0.6\nz = 3.2",
            "profile.tiny.networks.tri",
            6,
        ),
        (
            "unknown arch",
            "arch = \"triangular\"",
            "arch = \"hexagonal\"",
            "profile.tiny.networks.tri.arch",
            3,
        ),
        (
            "fractional lattice size",
            "size = 8",
            "size = 8.5",
            "profile.tiny.networks.tri.size",
            4,
        ),
        (
            "zero realizations",
            "realizations = 2",
            "realizations = 0",
            "profile.tiny.networks.tri.realizations",
            6,
        ),
        (
            "negative seed",
            "seed = 11",
            "seed = -1",
            "profile.tiny.networks.tri.seed",
            7,
        ),
        (
            "negative kappa",
            "kappa_tilde = [0.001, 0.01]",
            "kappa_tilde = [0.001, -0.01]",
            "profile.tiny.protocols.fixed.kappa_tilde",
            13,
        ),
        (
            "empty kappa list",
            "kappa_tilde = [0.001, 0.01]",
            "kappa_tilde = []",
            "profile.tiny.protocols.fixed.kappa_tilde",
            13,
        ),
        (
            "empty strain range",
            "gamma_max = 1.0",
            "gamma_max = 0.001",
            "profile.tiny.protocols.fixed.gamma_max",
            11,
        ),
        (
            "zero gamma_min",
            "gamma_min = 0.01",
            "gamma_min = 0.0",
            "profile.tiny.protocols.fixed.gamma_min",
            10,
        ),
        (
            "zero per_decade",
            "per_decade = 2",
            "per_decade = 0",
            "profile.tiny.protocols.fixed.per_decade",
            12,
        ),
        (
            "unknown mode",
            "mode = \"fixed\"",
            "mode = \"sliding\"",
            "profile.tiny.protocols.fixed.mode",
            14,
        ),
        (
            "prestrain without eps0",
            "mode = \"fixed\"",
            "mode = \"prestrain\"",
            "profile.tiny.protocols.fixed.eps0",
            14,
        ),
        (
            "eps0 without prestrain",
            "mode = \"fixed\"",
            "mode = \"fixed\"\neps0 = 0.1",
            "profile.tiny.protocols.fixed.eps0",
            15,
        ),
        (
            "bad direction",
            "directions = [1, -1]",
            "directions = [1, 2]",
            "profile.tiny.protocols.fixed.directions",
            15,
        ),
        (
            "unknown solver",
            "solver = \"newton\"",
            "solver = \"gauss\"",
            "profile.tiny.protocols.fixed.solver",
            16,
        ),
        (
            "tolerance too loose",
            "tol = 1e-8",
            "tol = 0.5",
            "profile.tiny.protocols.fixed.tol",
            17,
        ),
        (
            "figure needs undefined network",
            "needs = [{ network = \"tri\", protocol",
            "needs = [{ network = \"fcc\", protocol",
            "profile.tiny.figures.sweepfig.needs.network",
            20,
        ),
        (
            "figure needs undefined protocol",
            "protocol = \"fixed\" }]",
            "protocol = \"free\" }]",
            "profile.tiny.figures.sweepfig.needs.protocol",
            20,
        ),
        (
            "need with neither protocol nor linear",
            "needs = [{ network = \"tri\", linear = [0.01] }]",
            "needs = [{ network = \"tri\" }]",
            "profile.tiny.figures.linfig.needs",
            24,
        ),
        (
            "unknown key in a need",
            "linear = [0.01] }]",
            "linear = [0.01], color = 1 }]",
            "profile.tiny.figures.linfig.needs",
            24,
        ),
        (
            "negative linear kappa",
            "linear = [0.01] }]",
            "linear = [-0.01] }]",
            "profile.tiny.figures.linfig.needs.linear",
            24,
        ),
        (
            "onsets without a rigidity need",
            "linear = [0.01] }]",
            "linear = [0.01], onsets = \"counted\" }]",
            "profile.tiny.figures.linfig.needs.onsets",
            24,
        ),
        (
            "onsets not all or counted",
            "linear = [0.01] }]",
            "rigidity = true, onsets = \"first\" }]",
            "profile.tiny.figures.linfig.needs.onsets",
            24,
        ),
        (
            "zero sweep realizations",
            "tol = 1e-8",
            "tol = 1e-8\nrealizations = 0",
            "profile.tiny.protocols.fixed.realizations",
            18,
        ),
        (
            "refine not a boolean",
            "tol = 1e-8",
            "tol = 1e-8\nrefine = \"yes\"",
            "profile.tiny.protocols.fixed.refine",
            18,
        ),
        (
            "duplicate key",
            "seed = 11",
            "seed = 11\nseed = 12",
            "profile.tiny.networks.tri.seed",
            8,
        ),
    ]
}

#[test]
fn malformed_configs_name_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases = cases();
    assert!(cases.len() >= 20);
    for (what, from, to, key, line) in cases {
        assert!(TINY.contains(from), "{what}: pattern not in TINY");
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, TINY.replacen(from, to, 1)).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_fibernet"))
            .args(["run", "--dry-run", "--profile", "tiny", "--config"])
            .arg(&path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success(),
            "{what}: exit status {:?}",
            out.status
        );
        let place = format!("{}:{line}:", path.display());
        assert!(
            err.starts_with("error: ") && err.contains(&place),
            "{what}: expected {place} in {err}"
        );
        assert!(
            err.contains(&format!("`{key}`")),
            "{what}: expected key `{key}` in {err}"
        );
    }
}

#[test]
fn unknown_profile_lists_the_defined_ones() {
    let dir = tempfile::tempdir().unwrap();
    let path = pipeline_support::write_config(dir.path(), TINY);
    let out = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args(["dag", "--profile", "nope", "--config"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("no profile `nope`; the file defines: tiny")
    );
}

#[test]
fn shipped_config_parses_in_every_profile() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/pipeline.toml");
    for profile in ["paper", "paper_sizes", "ci", "ci_scatter", "ci_scatter2"] {
        fibernet::pipeline::validate::load(
            std::path::Path::new(path),
            profile,
            fibernet::stages::registry().claim_rules(),
        )
        .unwrap();
    }
}
