//! Embeds the source revision the binary is built from (`git describe --dirty`), so that a
//! store entry records the code that computed it, not the HEAD of the directory it ran in.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let revision = git(&[
        "describe",
        "--always",
        "--dirty",
        "--abbrev=40",
        "--match=NONE",
    ]);
    println!(
        "cargo:rustc-env=FIBERNET_SOURCE_REVISION={}",
        revision.unwrap_or_default()
    );
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        for f in ["HEAD", "index"] {
            println!("cargo:rerun-if-changed={dir}/{f}");
        }
    }
    for p in ["src", "Cargo.toml", "Cargo.lock", "build.rs"] {
        println!("cargo:rerun-if-changed={p}");
    }
}
