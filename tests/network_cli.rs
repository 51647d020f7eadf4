//! `fibernet generate` flags: help text, errors naming the flag, files written.

use clap::{CommandFactory, Parser};
use fibernet::network::io::read_network;
use fibernet::network::{GenerateArgs, run_generate};

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: GenerateArgs,
}

fn parse(flags: &str) -> GenerateArgs {
    Cli::try_parse_from(std::iter::once("generate").chain(flags.split_whitespace()))
        .unwrap()
        .args
}

#[test]
fn help_explains_every_flag_with_unit_and_range() {
    let help = Cli::command().render_long_help().to_string();
    for needle in [
        "--arch",
        "--W",
        "--n",
        "--p",
        "--density",
        "--z",
        "--l-over-lc",
        "--seed",
        "--out",
    ] {
        assert!(help.contains(needle), "{needle} missing from help:\n{help}");
    }
    for range in [
        "[4, 4096]",
        "[1, 1000]",
        "[2, 256]",
        "(0, 1]",
        "(0, 100]",
        "(2, 4)",
        "(1, 1000]",
        "rod lengths",
    ] {
        assert!(help.contains(range), "{range} missing from help:\n{help}");
    }
}

#[test]
fn generate_writes_three_tables_for_each_architecture() {
    let tmp = tempfile::tempdir().unwrap();
    for (k, flags) in [
        "--arch triangular --W 16 --p 0.78 --seed 7",
        "--arch fcc --n 2 --p 0.8",
        "--arch mikado --W 6 --density 8",
    ]
    .iter()
    .enumerate()
    {
        let out = tmp.path().join(k.to_string());
        run_generate(&parse(&format!("{flags} --out {}", out.display()))).unwrap();
        for t in ["nodes", "segments", "hinges"] {
            assert!(
                out.join(format!("{t}.parquet")).is_file(),
                "{flags}: {t}.parquet missing"
            );
        }
        let meta = fibernet::io::parquet::read_metadata(&out.join("nodes.parquet")).unwrap();
        for key in [
            "fibernet.arch",
            "fibernet.seed",
            "fibernet.params",
            "fibernet.box",
            "fibernet.stats.g_aff",
        ] {
            assert!(meta.contains_key(key), "{flags}: {key} missing");
        }
        assert!(read_network(&out).unwrap().n_nodes() > 0);
    }
}

#[test]
fn bad_flags_name_the_parameter_and_range() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().display();
    for (flags, needle) in [
        ("--arch triangular --W 15 --p 0.8", "W = 15"),
        ("--arch triangular --W 16.5 --p 0.8", "W = 16.5"),
        ("--arch triangular --W 16 --p 0", "p = 0"),
        ("--arch triangular --W 16 --p 1.2", "(0, 1]"),
        ("--arch fcc --p 0.8", "--n is required"),
        ("--arch mikado --W 0 --density 5", "W = 0"),
        ("--arch mikado --W 5 --density -1", "density = -1"),
        ("--arch mikado --W 5 --density 5 --z 3.5", "exactly one"),
        ("--arch mikado --W 3 --l-over-lc 900", "unreachable"),
    ] {
        let e = run_generate(&parse(&format!("{flags} --out {o}")))
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{flags}: {e}");
    }
}
