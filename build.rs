//! Embeds the source revision the binary is built from, so that a store entry records the code
//! that computed it, not the HEAD of the directory it ran in: the commit, with `-dirty` when
//! the code (not the results or the docs) has uncommitted changes.

use std::process::Command;

/// What a binary is built from; the store and the docs change without changing the code.
const CODE: [&str; 7] = [
    "src",
    "build.rs",
    "Cargo.toml",
    "Cargo.lock",
    "tests",
    "benches",
    "examples",
];

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    status.extend(CODE);
    let revision = git(&["rev-parse", "HEAD"]).map(|head| match git(&status) {
        Some(changes) if changes.is_empty() => head,
        _ => format!("{head}-dirty"),
    });
    println!(
        "cargo:rustc-env=FIBERNET_SOURCE_REVISION={}",
        revision.unwrap_or_default()
    );
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        for f in ["HEAD", "index"] {
            println!("cargo:rerun-if-changed={dir}/{f}");
        }
    }
    for p in CODE {
        println!("cargo:rerun-if-changed={p}");
    }
}
