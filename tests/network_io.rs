//! Parquet tables of a network: byte-reproducible, read back exactly, readable by pandas.

use std::path::Path;
use std::process::Command;

use fibernet::network::io::{read_network, write_network};
use fibernet::network::{Architecture, Generated, NetworkSpec, Target, generate};

fn make(arch: Architecture, target: Target, seed: u64) -> Generated {
    generate(&NetworkSpec { arch, target }, seed).unwrap()
}

fn bytes(dir: &Path) -> Vec<Vec<u8>> {
    ["nodes", "segments", "hinges"]
        .iter()
        .map(|t| std::fs::read(dir.join(format!("{t}.parquet"))).unwrap())
        .collect()
}

fn cases() -> Vec<Generated> {
    vec![
        make(Architecture::Triangular { w: 8 }, Target::P(0.9), 1),
        make(Architecture::Fcc { n: 2 }, Target::P(0.9), 2),
        make(Architecture::Mikado { w: 4.0 }, Target::Density(10.0), 3),
    ]
}

#[test]
fn same_parameters_and_seed_give_identical_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    // Generate twice from scratch: nothing may depend on time, threads or hash order.
    for (k, (ga, gb)) in cases().iter().zip(cases().iter()).enumerate() {
        let (a, b) = (
            tmp.path().join(format!("{k}a")),
            tmp.path().join(format!("{k}b")),
        );
        write_network(&a, ga, &[]).unwrap();
        write_network(&b, gb, &[]).unwrap();
        assert_eq!(bytes(&a), bytes(&b), "case {k}");
    }
}

#[test]
fn read_back_gives_the_same_network() {
    let tmp = tempfile::tempdir().unwrap();
    for (k, g) in cases().iter().enumerate() {
        let dir = tmp.path().join(k.to_string());
        write_network(&dir, g, &[("fibernet.seed".into(), "1".into())]).unwrap();
        assert_eq!(read_network(&dir).unwrap(), g.network, "case {k}");
    }
}

#[test]
fn a_corrupted_table_is_an_error_not_a_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let mut g = make(Architecture::Triangular { w: 8 }, Target::P(0.9), 1);
    g.network.hinges[0].seg_out = g.network.hinges[0].seg_in;
    write_network(tmp.path(), &g, &[]).unwrap();
    let e = format!("{:#}", read_network(tmp.path()).unwrap_err());
    assert!(e.contains("hinge 0 does not join"), "{e}");
}

#[test]
fn pandas_reads_the_tables_as_a_user_would() {
    let tmp = tempfile::tempdir().unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/read_network.py");
    let gs = cases();
    let dirs: Vec<_> = (0..gs.len())
        .map(|k| tmp.path().join(k.to_string()))
        .collect();
    for (g, dir) in gs.iter().zip(&dirs) {
        write_network(dir, g, &[]).unwrap();
    }
    let out = Command::new("python3").arg(&script).args(&dirs).output().unwrap_or_else(|e| {
        panic!("python3 is required for this test (CI installs python3 with pyarrow and pandas): {e}")
    });
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "scripts/read_network.py failed (needs python3 with pyarrow and pandas: `pip install pyarrow pandas`):\n{stderr}"
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines.len(),
        gs.len(),
        "one JSON line per network expected:\n{stdout}"
    );
    for (k, (g, json)) in gs.iter().zip(lines).enumerate() {
        let s = &g.stats;
        for expected in [
            format!("\"n_nodes\": {}", s.n_nodes),
            format!("\"n_segments\": {}", s.n_segments),
            format!("\"n_hinges\": {}", s.n_hinges),
            format!("\"midpoint\": {}", s.n_midpoints),
            "\"id\": \"uint32\"".to_string(),
            "\"sx\": \"int32\"".to_string(),
            format!("\"fibernet.stats.z\": \"{:?}\"", s.z),
            format!("\"fibernet.dim\": \"{}\"", g.network.dim),
        ] {
            assert!(
                json.contains(&expected),
                "case {k}: {expected} not in {json}"
            );
        }
        let err: f64 = json
            .split("\"max_rest_length_error\": ")
            .nth(1)
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            err < 1e-12,
            "case {k}: rest length error {err} as read by numpy"
        );
    }
}
