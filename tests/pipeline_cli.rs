//! The CLI over synthetic stages, in child processes: this test binary re-runs itself with
//! FIBERNET_CHILD_ARGS set, and `child_entry` then acts as the `fibernet` binary.

mod pipeline_support;

use std::fs;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use pipeline_support::{TINY, TINY_TASKS, registry, write_config};

const SEP: char = '\u{1f}';

#[test]
#[ignore = "entry point of the child processes of the other tests"]
fn child_entry() {
    let Ok(args) = std::env::var("FIBERNET_CHILD_ARGS") else {
        return;
    };
    let argv = std::iter::once("fibernet").chain(args.split(SEP));
    let code = match fibernet::cli::main_with(&registry(1), argv) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e:#}");
            1
        }
    };
    std::process::exit(code);
}

fn child(dir: &Path, args: &[&str], slow_ms: Option<u64>) -> Command {
    let mut c = Command::new(std::env::current_exe().unwrap());
    c.args([
        "--ignored",
        "--exact",
        "child_entry",
        "--nocapture",
        "--test-threads=1",
    ])
    .current_dir(dir)
    .env("FIBERNET_CHILD_ARGS", args.join(&SEP.to_string()))
    .env_remove("FIBERNET_TEST_SLOW_MS")
    .env_remove("FIBERNET_TEST_FAIL_CLAIMS");
    if let Some(ms) = slow_ms {
        c.env("FIBERNET_TEST_SLOW_MS", ms.to_string());
    }
    c
}

fn fibernet(dir: &Path, args: &[&str]) -> Output {
    child(dir, args, None).output().unwrap()
}

/// The child's stdout without the test harness's header.
fn stdout(o: &Output) -> String {
    let s = String::from_utf8_lossy(&o.stdout);
    s.trim_start_matches("\nrunning 1 test\n")
        .trim_start_matches("running 1 test\n")
        .trim_start_matches("test child_entry ... ")
        .to_string()
}

const RUN: &[&str] = &["run", "--profile", "tiny", "--quiet"];

/// "ran N tasks, M cached" → (N, M).
fn counts(o: &Output) -> (usize, usize) {
    let s = stdout(o);
    let line = s
        .lines()
        .find(|l| l.starts_with("ran "))
        .unwrap_or_else(|| panic!("no summary in {s}"));
    let w: Vec<&str> = line.split_whitespace().collect();
    (w[1].parse().unwrap(), w[3].parse().unwrap())
}

fn tables(dir: &Path) -> Vec<Vec<u8>> {
    ["sweeps", "observables", "fits", "linear", "claims"]
        .iter()
        .map(|t| fs::read(dir.join(format!("results/{t}.parquet"))).unwrap())
        .collect()
}

#[test]
fn dry_run_lists_every_task_with_reason_then_run_then_nothing() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    let dry = fibernet(dir.path(), &["run", "--profile", "tiny", "--dry-run"]);
    assert!(dry.status.success());
    let out = stdout(&dry);
    assert_eq!(
        out.lines()
            .filter(|l| l.starts_with("would run") && l.ends_with("(new)"))
            .count(),
        TINY_TASKS,
        "{out}"
    );
    assert!(
        !dir.path().join("results/store").exists(),
        "a dry run writes nothing"
    );
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS, 0));
    let t0 = Instant::now();
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (0, TINY_TASKS));
    eprintln!(
        "second run (process included): {:.3} s",
        t0.elapsed().as_secs_f64()
    );
    write_config(
        dir.path(),
        &TINY.replace(
            "plot = { xscale = \"linear\" }",
            "plot = { xscale = \"symlog\" }",
        ),
    );
    let out = stdout(&fibernet(
        dir.path(),
        &["run", "--profile", "tiny", "--dry-run"],
    ));
    assert!(
        out.contains("would run  plot/linfig  (parameters changed)\n1 tasks would run"),
        "{out}"
    );
    let status = stdout(&fibernet(dir.path(), &["status", "--profile", "tiny"]));
    assert!(
        status.contains("stale   plot/linfig  (parameters changed)")
            && status.contains("cached  claims"),
        "{status}"
    );
}

#[test]
fn a_defect_salts_every_key_and_never_touches_results() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    let scratch = [
        "--results",
        "scratch",
        "run",
        "--profile",
        "tiny",
        "--quiet",
    ];
    assert_eq!(counts(&fibernet(dir.path(), &scratch)), (TINY_TASKS, 0));
    let with = |defect: &str, args: &[&str]| {
        let o = child(dir.path(), args, None)
            .env("FIBERNET_DEFECT", defect)
            .output()
            .unwrap();
        (
            o.status.success(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    let (ok, err) = with("bend_doubled", RUN);
    assert!(!ok && err.contains("scratch directory"), "{err}");
    assert!(!dir.path().join("results/store").exists());
    let (ok, err) = with("bend", &scratch);
    assert!(!ok && err.contains("allowed bend_doubled"), "{err}");
    // Every task of the honest run is stale under the defect: no key is shared.
    let mut dry = scratch.to_vec();
    dry.push("--dry-run");
    let o = child(dir.path(), &dry, None)
        .env("FIBERNET_DEFECT", "stretch_dropped")
        .output()
        .unwrap();
    let out = stdout(&o);
    assert!(
        out.contains(&format!("{TINY_TASKS} tasks would run, 0 cached")),
        "{out}"
    );
}

#[test]
fn only_and_stage_select_what_they_need() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    assert_eq!(
        counts(&fibernet(
            dir.path(),
            &[RUN, &["--only", "linfig"]].concat()
        )),
        (5, 0)
    );
    assert_eq!(
        counts(&fibernet(
            dir.path(),
            &[RUN, &["--stage", "sweep"]].concat()
        )),
        (8, 2)
    );
    let bad = fibernet(dir.path(), &[RUN, &["--only", "fig9"]].concat());
    assert!(
        !bad.status.success()
            && String::from_utf8_lossy(&bad.stderr).contains("error: --only fig9")
    );
}

#[test]
fn set_selects_one_network_family() {
    let dir = tempfile::tempdir().unwrap();
    let two = TINY.replace(
        "[profile.tiny.figures.linfig]",
        "[profile.tiny.networks.tri2]\narch = \"triangular\"\nsize = 8\np = 0.6\nrealizations = 2\nseed = 12\n\n[profile.tiny.figures.fig2]\nneeds = [{ network = \"tri2\", protocol = \"fixed\" }]\n\n[profile.tiny.figures.linfig]",
    );
    write_config(dir.path(), &two);
    fn sweeps_of(set: &str) -> Vec<&str> {
        [RUN, &["--set", set, "--stage", "sweep"]].concat()
    }
    // tri2's 2 generates and 8 sweeps, none of tri's; then tri's, none cached
    assert_eq!(counts(&fibernet(dir.path(), &sweeps_of("tri2"))), (10, 0));
    assert_eq!(counts(&fibernet(dir.path(), &sweeps_of("tri"))), (10, 0));
    let bad = fibernet(dir.path(), &[RUN, &["--set", "nope"]].concat());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("error: --set nope"));
}

#[test]
fn run_task_runs_exactly_one_task_by_key() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    let dag = stdout(&fibernet(dir.path(), &["dag", "--profile", "tiny"]));
    let line = dag
        .lines()
        .find(|l| l.starts_with("generate/tri/r1 "))
        .unwrap();
    let prefix = line.split_whitespace().last().unwrap();
    let one = fibernet(
        dir.path(),
        &["run-task", "--profile", "tiny", "--key", prefix],
    );
    assert!(
        one.status.success(),
        "{}",
        String::from_utf8_lossy(&one.stderr)
    );
    assert_eq!(stdout(&one).trim(), "ran generate/tri/r1");
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS - 1, 1));
    // The entry names the source the binary was built from, not the HEAD of the directory it
    // ran in (here none: a temporary directory).
    let describe = Command::new("git")
        .args([
            "describe",
            "--always",
            "--dirty",
            "--abbrev=40",
            "--match=NONE",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output();
    if let Some(o) = describe.ok().filter(|o| o.status.success()) {
        let key = line.split_whitespace().last().unwrap();
        let sidecar = fs::read_dir(dir.path().join("results/store/generate"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| {
                p.extension().is_some_and(|x| x == "toml") && p.to_string_lossy().contains(key)
            })
            .unwrap();
        let text = fs::read_to_string(sidecar).unwrap();
        // The commit; `-dirty` may follow (uncommitted code).
        let revision = String::from_utf8_lossy(&o.stdout)[..40].to_string();
        assert!(text.contains(&format!("git = \"{revision}")), "{text}");
    }
}

fn wait_for(child: &mut Child, deadline: Duration) -> std::process::ExitStatus {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        assert!(t0.elapsed() < deadline, "child did not finish");
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn stored_sweeps(dir: &Path) -> usize {
    fs::read_dir(dir.join("results/store/sweep")).map_or(0, |d| {
        d.filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "toml")
        })
        .count()
    })
}

#[test]
fn sigkill_mid_stage_then_rerun_gives_identical_results() {
    let (killed, clean) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for d in [&killed, &clean] {
        write_config(d.path(), TINY);
    }
    let mut c = child(killed.path(), RUN, Some(150))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while stored_sweeps(killed.path()) < 2 {
        assert!(
            t0.elapsed() < Duration::from_secs(4),
            "no sweep stored in time"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    c.kill().unwrap(); // SIGKILL on unix
    c.wait().unwrap();
    let done = stored_sweeps(killed.path());
    assert!(done < 8, "killed mid-stage (stored {done} of 8 sweeps)");
    let (ran, cached) = counts(&fibernet(killed.path(), RUN));
    assert_eq!(ran + cached, TINY_TASKS);
    assert!(
        ran < TINY_TASKS,
        "the rerun reuses what the killed run stored"
    );
    assert_eq!(counts(&fibernet(clean.path(), RUN)), (TINY_TASKS, 0));
    assert_eq!(tables(killed.path()), tables(clean.path()));
}

#[test]
fn concurrent_runs_wait_or_refuse_and_do_not_corrupt() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    let mut first = child(dir.path(), RUN, Some(60))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while stored_sweeps(dir.path()) < 1 {
        assert!(
            t0.elapsed() < Duration::from_secs(4),
            "first run did not start"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let refused = fibernet(dir.path(), &[RUN, &["--no-wait"]].concat());
    assert!(!refused.status.success());
    assert!(
        String::from_utf8_lossy(&refused.stderr)
            .contains("another fibernet run holds results/.lock; not waiting")
    );
    let second = child(dir.path(), RUN, None).output().unwrap();
    assert!(
        String::from_utf8_lossy(&second.stderr).contains("waiting: another fibernet run holds")
    );
    assert!(wait_for(&mut first, Duration::from_secs(10)).success());
    assert_eq!(
        counts(&second),
        (0, TINY_TASKS),
        "the waiting run found everything done"
    );
    let status = stdout(&fibernet(dir.path(), &["status", "--profile", "tiny"]));
    assert_eq!(
        status.lines().filter(|l| l.starts_with("cached")).count(),
        TINY_TASKS,
        "{status}"
    );
}

#[test]
fn clean_removes_the_store_and_keeps_tidy_tables() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS, 0));
    assert!(fibernet(dir.path(), &["clean"]).status.success());
    assert!(!dir.path().join("results/store").exists());
    assert!(dir.path().join("results/sweeps.parquet").exists());
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS, 0));
}

#[test]
fn failing_check_exits_non_zero_naming_the_task_and_stores_nothing_for_it() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    let out = child(dir.path(), RUN, None)
        .env("FIBERNET_TEST_FAIL_CLAIMS", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("error: task `claims` failed: check `zeta` failed"),
        "{err}"
    );
    let dry = stdout(&fibernet(
        dir.path(),
        &["run", "--profile", "tiny", "--dry-run"],
    ));
    assert!(dry.contains("would run  claims  (new)"), "{dry}");
    assert_eq!(
        counts(&fibernet(dir.path(), RUN)),
        (1, TINY_TASKS - 1),
        "only claims is left to run"
    );
}

const VERIFY: &[&str] = &["verify", "--profile", "tiny"];

/// `verify` fails, naming `what`, after `edit`; passes again once the file is restored.
fn fails_after(dir: &Path, file: &str, what: &str, edit: impl Fn(&mut Vec<u8>)) {
    let path = dir.join(file);
    let good = fs::read(&path).unwrap();
    let mut bad = good.clone();
    edit(&mut bad);
    assert_ne!(bad, good, "the edit of {file} changes it");
    fs::write(&path, &bad).unwrap();
    let out = fibernet(dir, VERIFY);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "verify passed after editing {file}");
    assert!(err.contains(what), "{err}");
    fs::write(&path, &good).unwrap();
    assert!(fibernet(dir, VERIFY).status.success(), "restored {file}");
}

#[test]
fn verify_passes_on_a_published_run_and_fails_after_any_edit() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    let readme = "# tiny\n\n<!-- fibernet:status begin (written by `fibernet run` from the published tables; do not edit) -->\nold\n<!-- fibernet:status end -->\n";
    fs::write(dir.path().join("README.md"), readme).unwrap();
    let before = fibernet(dir.path(), VERIFY);
    assert!(!before.status.success(), "nothing is stored yet");
    assert!(String::from_utf8_lossy(&before.stderr).contains("stale task generate/tri/r0"));
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS, 0));
    let text = fs::read_to_string(dir.path().join("README.md")).unwrap();
    assert!(
        text.contains("claims rows: 1\n"),
        "the block is generated: {text}"
    );
    assert!(
        text.starts_with("# tiny\n"),
        "text outside the markers is kept"
    );
    let ok = fibernet(dir.path(), VERIFY);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    // A number of the status block, a byte of a figure, a row of CLAIMS.md, a tidy table.
    fails_after(dir.path(), "README.md", "README.md differs", |b| {
        let s = String::from_utf8(b.clone())
            .unwrap()
            .replace("rows: 1", "rows: 2");
        *b = s.into_bytes();
    });
    fails_after(
        dir.path(),
        "figures/sweepfig.txt",
        "figures/sweepfig.txt differs",
        |b| b[0] ^= 1,
    );
    fails_after(
        dir.path(),
        "results/CLAIMS.md",
        "results/CLAIMS.md differs",
        |b| {
            let s = String::from_utf8(b.clone())
                .unwrap()
                .replace("1.00", "1.10");
            *b = s.into_bytes();
        },
    );
    fails_after(
        dir.path(),
        "results/sweeps.parquet",
        "results/sweeps.parquet differs",
        |b| {
            let n = b.len() / 2;
            b[n] ^= 0x40
        },
    );
    // A published file no stored task makes.
    fs::write(dir.path().join("figures/old.png"), b"x").unwrap();
    let err = String::from_utf8_lossy(&fibernet(dir.path(), VERIFY).stderr).to_string();
    assert!(
        err.contains("figures/old.png is published but no stored task makes it"),
        "{err}"
    );
    fs::remove_file(dir.path().join("figures/old.png")).unwrap();
    // A stale task of the profile.
    write_config(
        dir.path(),
        &TINY.replace("xscale = \"linear\"", "xscale = \"symlog\""),
    );
    let err = String::from_utf8_lossy(&fibernet(dir.path(), VERIFY).stderr).to_string();
    assert!(
        err.contains("stale task plot/linfig (parameters changed)"),
        "{err}"
    );
}

#[test]
fn a_run_over_the_budget_without_a_terminal_refuses_and_computes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    write_config(dir.path(), TINY);
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS, 0));
    // Stored timings: every sweep took 2,000 s; a third realization adds 4 sweeps of that class
    // (and 2 rigidity tasks of a few ms).
    for e in fs::read_dir(dir.path().join("results/store/sweep")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let t = fs::read_to_string(&p).unwrap();
            let t = t
                .lines()
                .filter(|l| !l.starts_with("seconds"))
                .collect::<Vec<_>>()
                .join("\n");
            fs::write(&p, format!("seconds = 2000.0\n{t}\n")).unwrap();
        }
    }
    write_config(
        dir.path(),
        &TINY.replace("realizations = 2", "realizations = 3"),
    );
    let dry = stdout(&fibernet(
        dir.path(),
        &["run", "--profile", "tiny", "--dry-run", "-j", "2"],
    ));
    assert!(
        dry.contains("estimated 2.22 CPU-h for 17 of 17 tasks"),
        "{dry}"
    );
    assert!(dry.contains("1.11 h wall on 2 workers"), "{dry}");
    let out = fibernet(dir.path(), RUN);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("not run: estimated 2.22 CPU-h"), "{err}");
    assert!(err.contains("--executor slurm"), "{err}");
    assert!(
        !dir.path()
            .join("results/store/generate")
            .read_dir()
            .unwrap()
            .any(|e| {
                fs::read_to_string(e.unwrap().path()).is_ok_and(|t| t.contains("generate/tri/r2"))
            }),
        "nothing was computed"
    );
    let yes: Vec<&str> = RUN.iter().copied().chain(["--yes"]).collect();
    assert!(fibernet(dir.path(), &yes).status.success());
}

/// Issue 32: the README reports how far the store has got with a `[progress]` profile, and
/// `verify` notices when that profile's tasks land after the last publication.
#[test]
fn the_status_block_reports_a_progress_profile_and_verify_sees_it_move() {
    let dir = tempfile::tempdir().unwrap();
    let big = TINY
        .replace("[profile.tiny.", "[profile.big.")
        .replace("seed = 11", "seed = 12");
    write_config(
        dir.path(),
        &format!("[progress]\nprofiles = [\"big\"]\n{TINY}{big}"),
    );
    let readme = "<!-- fibernet:status begin (written by `fibernet run` from the published tables; do not edit) -->\n<!-- fibernet:status end -->\n";
    fs::write(dir.path().join("README.md"), readme).unwrap();
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (TINY_TASKS, 0));
    let text = || fs::read_to_string(dir.path().join("README.md")).unwrap();
    assert!(
        text().contains(&format!("progress big: 0 of {TINY_TASKS}\n")),
        "{}",
        text()
    );
    let generate = ["run", "--profile", "big", "--stage", "generate", "--quiet"];
    assert!(fibernet(dir.path(), &generate).status.success());
    assert!(
        !fibernet(dir.path(), VERIFY).status.success(),
        "the block is stale"
    );
    assert_eq!(counts(&fibernet(dir.path(), RUN)), (0, TINY_TASKS));
    assert!(
        text().contains(&format!("progress big: 2 of {TINY_TASKS}\n")),
        "{}",
        text()
    );
    assert!(fibernet(dir.path(), VERIFY).status.success());
}

#[test]
fn a_progress_profile_the_file_does_not_define_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    write_config(
        dir.path(),
        &format!("[progress]\nprofiles = [\"nope\"]\n{TINY}"),
    );
    let out = fibernet(dir.path(), RUN);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("progress.profiles") && err.contains("nope"),
        "{err}"
    );
}
