//! Each counted claim's registration precedes the first stored result under it (issue 31),
//! checked from git against the ledger of docs/claims.md ("Registration ledger"):
//! - the registration commit exists, is an ancestor of HEAD, has the ledger's date, and its
//!   docs/claims.md holds the row (or its former id) with today's tolerance cell;
//! - the ledger's "newest result then" is the newest commit before it that touched results/;
//! - every stored scorecard row of the claim under its current definition (the registry's
//!   measure label), published or in the store, in any commit, comes from a commit strictly
//!   after the registration and carries today's tolerance;
//! - every claims store entry at HEAD with that row was computed by code that descends from the
//!   registration (the sidecar's `git`).
//!
//! And each plan registration of issue 32 (`PLANS`: the γ_c size series, the cut κ̃ > 0 plan)
//! precedes every stored task it plans: each such entry's code descends from the first commit
//! of docs/claims.md that holds the plan's heading.
//!
//! Needs the full history: a shallow clone fails with a message saying so.

use std::path::{Path, PathBuf};
use std::process::Command;

use fibernet::analysis::scorecard::claims::{CLAIMS, RowKind, Tolerance};

/// A counted row as the registry has it today.
struct Counted {
    id: String,
    measure: String,
    tolerance: String,
}

/// A line of the ledger: id | former ids | registered | registration commit | newest result then.
struct Ledger {
    id: String,
    former: Vec<String>,
    registered: String,
    commit: String,
    newest_result: String,
}

/// A scorecard row stored in some commit.
struct Stored {
    commit: String,
    id: String,
    tolerance: String,
    note: String,
}

fn git_bytes(repo: &Path, args: &[&str]) -> Result<Vec<u8>, String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(repo)
        .args(args)
        .output()
        .map_err(|e| format!("git {args:?}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "git {args:?}: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(out.stdout)
}

fn git(repo: &Path, args: &[&str]) -> Result<String, String> {
    git_bytes(repo, args).map(|b| String::from_utf8_lossy(&b).to_string())
}

fn is_ancestor(repo: &Path, a: &str, b: &str) -> bool {
    Command::new("git")
        .arg("-C")
        .arg(repo)
        .args(["merge-base", "--is-ancestor", a, b])
        .status()
        .is_ok_and(|s| s.success())
}

/// The cells of a Markdown table line, split on unescaped `|`.
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    let mut out = vec![String::new()];
    let mut prev = ' ';
    for ch in inner.chars() {
        if ch == '|' && prev != '\\' {
            out.push(String::new());
        } else {
            out.last_mut().unwrap().push(ch);
        }
        prev = ch;
    }
    out.iter().map(|c| c.trim().to_string()).collect()
}

/// The ledger section of docs/claims.md.
fn ledger(docs: &str) -> Vec<Ledger> {
    let Some(start) = docs.find("## Registration ledger") else {
        return Vec::new();
    };
    docs[start..]
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .filter(|l| l.starts_with("| ") && !l.starts_with("| id ") && !l.starts_with("|---"))
        .map(cells)
        .filter(|c| c.len() == 5)
        .map(|c| Ledger {
            id: c[0].clone(),
            former: c[1]
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty() && *s != "—")
                .map(String::from)
                .collect(),
            registered: c[2].clone(),
            commit: c[3].clone(),
            newest_result: c[4].clone(),
        })
        .collect()
}

/// The tolerance cell of `id`'s row in the Claims table of a docs/claims.md (7 cells:
/// id, claim, estimator, window, units, tolerance, row).
fn docs_tolerance(docs: &str, id: &str) -> Option<String> {
    docs.lines()
        .filter(|l| l.starts_with(&format!("| {id} |")))
        .map(cells)
        .find(|c| c.len() == 7)
        .map(|c| c[5].clone())
}

/// The rows of a CLAIMS.md with an `id` column and a measured value.
fn scorecard_rows(commit: &str, text: &str) -> Vec<Stored> {
    let mut header: Vec<String> = Vec::new();
    let mut out = Vec::new();
    for line in text.lines().filter(|l| l.starts_with('|')) {
        let c = cells(line);
        if c.first().is_some_and(|h| h == "id") {
            header = c;
            continue;
        }
        let at = |name: &str| {
            header
                .iter()
                .position(|h| h.starts_with(name))
                .and_then(|i| c.get(i))
        };
        if let (Some(id), Some(m), Some(tol), Some(note)) = (
            at("id"),
            at("measured"),
            at("tolerance (paper)"),
            at("note"),
        ) && m != "—"
        {
            out.push(Stored {
                commit: commit.to_string(),
                id: id.clone(),
                tolerance: tol.clone(),
                note: note.clone(),
            });
        }
    }
    out
}

/// The measured rows of a claims parquet (entries before ids had no `id` column: none).
fn parquet_rows(commit: &str, bytes: &[u8]) -> Vec<Stored> {
    let file = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(file.path(), bytes).unwrap();
    let Ok((df, _)) = fibernet::io::parquet::read(file.path()) else {
        return Vec::new();
    };
    let col = |n: &str| df.column(n).ok().and_then(|c| c.str().ok().cloned());
    let (Some(id), Some(tol), Some(note), Ok(m)) = (
        col("id"),
        col("tolerance"),
        col("note"),
        df.column("measured").and_then(|c| c.f64().cloned()),
    ) else {
        return Vec::new();
    };
    (0..df.height())
        .filter(|&i| m.get(i).is_some_and(f64::is_finite))
        .map(|i| Stored {
            commit: commit.to_string(),
            id: id.get(i).unwrap_or("").to_string(),
            tolerance: tol.get(i).unwrap_or("").to_string(),
            note: note.get(i).unwrap_or("").to_string(),
        })
        .collect()
}

/// Every stored scorecard row in the history of HEAD: the published CLAIMS.md of each profile
/// at each commit that changed it, and each claims store entry (its table and its CLAIMS.md)
/// in the commit that added it.
fn stored_rows(repo: &Path) -> Result<Vec<Stored>, String> {
    let published = ["results/CLAIMS.md", "results/ci-profile/CLAIMS.md"];
    let mut out = Vec::new();
    for path in published {
        for c in git(repo, &["log", "--format=%H", "--", path])?.lines() {
            if let Ok(text) = git(repo, &["show", &format!("{c}:{path}")]) {
                out.extend(scorecard_rows(c, &text));
            }
        }
    }
    let added = git(
        repo,
        &[
            "log",
            "--diff-filter=A",
            "--format=commit %H",
            "--name-only",
            "--",
            "results/store/claims",
        ],
    )?;
    let mut commit = String::new();
    for line in added.lines() {
        if let Some(c) = line.strip_prefix("commit ") {
            commit = c.to_string();
        } else if line.ends_with(".files/CLAIMS.md") {
            let text = git(repo, &["show", &format!("{commit}:{line}")])?;
            out.extend(scorecard_rows(&commit, &text));
        } else if line.ends_with(".parquet") {
            let bytes = git_bytes(repo, &["show", &format!("{commit}:{line}")])?;
            out.extend(parquet_rows(&commit, &bytes));
        }
    }
    Ok(out)
}

/// What is wrong with the registrations of `counted` in `repo` (empty: nothing).
fn check_order(repo: &Path, counted: &[Counted]) -> Result<Vec<String>, String> {
    if git(repo, &["rev-parse", "--is-shallow-repository"])?.trim() == "true" {
        return Err(
            "a shallow clone: the registration order needs the full history \
                    (git fetch --unshallow)"
                .into(),
        );
    }
    let docs = std::fs::read_to_string(repo.join("docs/claims.md"))
        .map_err(|e| format!("docs/claims.md: {e}"))?;
    let lines = ledger(&docs);
    let stored = stored_rows(repo)?;
    let mut problems = Vec::new();
    for c in counted {
        let mine: Vec<&Ledger> = lines.iter().filter(|l| l.id == c.id).collect();
        let [l] = mine[..] else {
            problems.push(format!("{}: {} ledger lines, need 1", c.id, mine.len()));
            continue;
        };
        problems.extend(check_line(repo, c, l, &docs, &stored));
        let mut names: Vec<&str> = vec![c.id.as_str()];
        names.extend(l.former.iter().map(String::as_str));
        if let Ok(r) = git(repo, &["rev-parse", &l.commit]) {
            for e in entries_before(repo, &names, &c.measure, r.trim()) {
                problems.push(format!(
                    "{}: store entry computed before the registration: {e}",
                    c.id
                ));
            }
        }
    }
    Ok(problems)
}

/// The checks of one counted row against its ledger line.
fn check_line(repo: &Path, c: &Counted, l: &Ledger, docs: &str, stored: &[Stored]) -> Vec<String> {
    let mut p = Vec::new();
    let id = &c.id;
    let Ok(full) = git(
        repo,
        &["rev-parse", "--verify", &format!("{}^{{commit}}", l.commit)],
    ) else {
        return vec![format!("{id}: registration commit {} not found", l.commit)];
    };
    let r = full.trim();
    if !is_ancestor(repo, r, "HEAD") {
        p.push(format!(
            "{id}: registration {} is not an ancestor of HEAD",
            l.commit
        ));
    }
    let date = git(repo, &["log", "-1", "--format=%cs", r]).unwrap_or_default();
    if date.trim() != l.registered {
        p.push(format!(
            "{id}: {} is dated {}, the ledger says {}",
            l.commit,
            date.trim(),
            l.registered
        ));
    }
    let then = git(repo, &["show", &format!("{r}:docs/claims.md")]).unwrap_or_default();
    let names: Vec<&String> = std::iter::once(id).chain(&l.former).collect();
    let now_tol = docs_tolerance(docs, id);
    let then_tol = names.iter().find_map(|i| docs_tolerance(&then, i));
    let in_docs = then_tol.is_some() && then_tol == now_tol;
    if !in_docs && !registry_holds(repo, r, &names, c) {
        p.push(format!(
            "{id}: at {} docs/claims.md has tolerance {then_tol:?} (today {now_tol:?}), and the \
             claims registry does not hold the row with today's measure and tolerance",
            l.commit
        ));
    }
    let newest = git(
        repo,
        &[
            "log",
            "-1",
            "--format=%H",
            &format!("{r}^"),
            "--",
            "results/",
        ],
    )
    .unwrap_or_default();
    let newest_ok = match l.newest_result.as_str() {
        "—" => newest.trim().is_empty(),
        n => n.len() >= 7 && newest.trim().starts_with(n),
    };
    if !newest_ok {
        p.push(format!(
            "{id}: the newest result before {} is {}, the ledger says {}",
            l.commit,
            newest.trim(),
            l.newest_result
        ));
    }
    for s in stored
        .iter()
        .filter(|s| names.contains(&&s.id) && s.note.starts_with(&c.measure))
    {
        if s.commit == r || !is_ancestor(repo, r, &s.commit) {
            p.push(format!(
                "{id}: a result stored in {} does not follow its registration {}",
                &s.commit[..10],
                l.commit
            ));
        }
        if s.tolerance != c.tolerance {
            p.push(format!(
                "{id}: stored in {} with tolerance {}, registered {}",
                &s.commit[..10],
                s.tolerance,
                c.tolerance
            ));
        }
    }
    p
}

/// Where the registry of claims has lived (before docs/claims.md, 2026-12-17, it was the
/// registration: id, measure label and tolerance in one entry).
const REGISTRY: &[&str] = &["src/analysis/scorecard/claims.rs", "src/analysis/claims.rs"];

/// Whether the claims registry at commit `r` holds an entry of `names` with `c`'s measure
/// label and a tolerance that renders as today's.
fn registry_holds(repo: &Path, r: &str, names: &[&String], c: &Counted) -> bool {
    REGISTRY.iter().any(|path| {
        let text = git(repo, &["show", &format!("{r}:{path}")]).unwrap_or_default();
        names.iter().any(|name| {
            text.match_indices(&format!("\"{name}\"")).any(|(at, _)| {
                let entry: String = text[at..].chars().take(600).collect();
                let label = format!("\"{}\"", c.measure);
                entry.find(&label).is_some_and(|k| {
                    parse_tolerance(&entry[k + label.len()..])
                        .is_some_and(|tol| tol.to_string() == c.tolerance)
                })
            })
        })
    })
}

/// The first tolerance expression of registry source: `around(c, h)`, `between(lo, hi)`,
/// `Tolerance::Between { lo, hi }`, `AtMost(m)`, `AtLeast(m)`.
fn parse_tolerance(src: &str) -> Option<Tolerance> {
    let forms = ["around(", "between(", "Between {", "AtMost(", "AtLeast("];
    let (at, form) = forms
        .iter()
        .filter_map(|f| src.find(f).map(|i| (i, *f)))
        .min()?;
    let args = &src[at + form.len()..];
    let end = args.find([')', '}'])?;
    let nums: Vec<f64> = args[..end]
        .split([',', ' ', ':'])
        .filter_map(|w| w.trim().parse().ok())
        .collect();
    match (form, nums.as_slice()) {
        ("around(", [center, half_width]) => Some(Tolerance::Around {
            center: *center,
            half_width: *half_width,
        }),
        ("between(" | "Between {", [lo, hi]) => Some(Tolerance::Between { lo: *lo, hi: *hi }),
        ("AtMost(", [m]) => Some(Tolerance::AtMost(*m)),
        ("AtLeast(", [m]) => Some(Tolerance::AtLeast(*m)),
        _ => None,
    }
}

/// Claims store entries at HEAD holding a row of `names` under `measure` whose sidecar `git`
/// does not descend from the registration `r`.
fn entries_before(repo: &Path, names: &[&str], measure: &str, r: &str) -> Vec<String> {
    let dir = repo.join("results/store/claims");
    let Ok(read) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for toml in read
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
    {
        let parquet = toml.with_extension("parquet");
        let Ok((df, _)) = fibernet::io::parquet::read(&parquet) else {
            out.push(format!("{}: unreadable", parquet.display()));
            continue;
        };
        let (ids, notes) = (
            df.column("id").unwrap().str().unwrap(),
            df.column("note").unwrap().str().unwrap(),
        );
        let holds = (0..df.height()).any(|i| {
            ids.get(i).is_some_and(|x| names.contains(&x))
                && notes.get(i).is_some_and(|n| n.starts_with(measure))
        });
        let side = std::fs::read_to_string(&toml).unwrap_or_default();
        let rev = side
            .lines()
            .find_map(|l| l.strip_prefix("git = \""))
            .map(|v| {
                v.trim_end_matches('"')
                    .trim_end_matches("-dirty")
                    .to_string()
            });
        if holds && !rev.as_deref().is_some_and(|v| is_ancestor(repo, r, v)) {
            out.push(format!("{} computed at {rev:?}", toml.display()));
        }
    }
    out
}

fn counted_rows() -> Vec<Counted> {
    CLAIMS
        .iter()
        .filter(|c| c.kind == RowKind::Scored)
        .map(|c| Counted {
            id: c.id.into(),
            measure: c.measure.into(),
            tolerance: c.tolerance.to_string(),
        })
        .collect()
}

#[test]
fn every_counted_registration_precedes_the_results_under_it() {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let counted = counted_rows();
    let problems = check_order(&repo, &counted).unwrap_or_else(|e| panic!("{e}"));
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// A throwaway repository with `commits` (path, text, date) committed in order.
fn synthetic_repo(commits: &[(&str, &str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str], date: &str| {
        let ok = Command::new("git")
            .arg("-C")
            .arg(dir.path())
            .args(args)
            .env("GIT_AUTHOR_NAME", "t")
            .env("GIT_AUTHOR_EMAIL", "t@t")
            .env("GIT_COMMITTER_NAME", "t")
            .env("GIT_COMMITTER_EMAIL", "t@t")
            .env("GIT_AUTHOR_DATE", date)
            .env("GIT_COMMITTER_DATE", date)
            .status()
            .unwrap()
            .success();
        assert!(ok, "git {args:?}");
    };
    run(&["init", "-q"], "2026-12-01T00:00:00Z");
    for (path, text, date) in commits {
        let p = dir.path().join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, text).unwrap();
        run(&["add", "-A"], date);
        run(&["commit", "-qm", path], date);
    }
    dir
}

const SCORECARD: &str = "| id | row | measured | tolerance (paper) | status | note |\n|---|---|---|---|---|---|\n\
                         | slope | scored | 1.02 | 1.00 ± 0.0500 | reproduced | slope of ln G; tri |\n";

/// A docs/claims.md with the row `slope` at `tolerance` and its ledger line.
fn docs(tolerance: &str, registered: &str, commit: &str, newest: &str) -> String {
    format!(
        "# Claims\n\n| id | claim | estimator | window | units | tolerance | row |\n|---|---|---|---|---|---|---|\n\
         | slope | G ∼ κ̃ | OLS | bend | — | {tolerance} | scored |\n\n\
         ## Registration ledger\n\n| id | former ids | registered | registration commit | newest result then |\n\
         |---|---|---|---|---|\n| slope | — | {registered} | {commit} | {newest} |\n"
    )
}

fn slope() -> Vec<Counted> {
    vec![Counted {
        id: "slope".into(),
        measure: "slope of ln G".into(),
        tolerance: "1.00 ± 0.0500".into(),
    }]
}

/// An unrelated result, the registration of `slope` at `tolerance`, the scored row, at `day`.
fn old(day: u32) -> (&'static str, String, String) {
    (
        "results/old.txt",
        "x".into(),
        format!("2026-12-{day:02}T10:00:00Z"),
    )
}
fn registration(tolerance: &str, day: u32) -> (&'static str, String, String) {
    let text = docs(tolerance, "?", "?", "?");
    (
        "docs/claims.md",
        text,
        format!("2026-12-{day:02}T10:00:00Z"),
    )
}
fn scored(day: u32) -> (&'static str, String, String) {
    (
        "results/CLAIMS.md",
        SCORECARD.into(),
        format!("2026-12-{day:02}T11:00:00Z"),
    )
}

/// The problems of a repository of `commits` whose docs/claims.md (written last, not committed)
/// has the row at `tolerance` and a ledger naming commit number `registered` on `date` and
/// commit number `newest` ("—" for none) as the newest result then.
fn problems(
    commits: &[(&str, String, String)],
    tolerance: &str,
    date: &str,
    registered: usize,
    newest: Option<usize>,
) -> Vec<String> {
    let commits: Vec<(&str, &str, &str)> = commits
        .iter()
        .map(|(p, t, d)| (*p, t.as_str(), d.as_str()))
        .collect();
    let repo = synthetic_repo(&commits);
    let hash = |n: usize| {
        let all = git(repo.path(), &["log", "--reverse", "--format=%H"]).unwrap();
        all.lines().nth(n).unwrap()[..8].to_string()
    };
    let newest = newest.map_or("—".to_string(), hash);
    let ledger = docs(tolerance, date, &hash(registered), &newest);
    std::fs::write(repo.path().join("docs/claims.md"), ledger).unwrap();
    check_order(repo.path(), &slope()).unwrap()
}

fn has(p: &[String], what: &str) -> bool {
    p.iter().any(|m| m.contains(what))
}

#[test]
fn a_registration_before_its_result_passes_and_after_it_fails() {
    let tol = "1 ± 0.05";
    let before = [old(1), registration(tol, 2), scored(3)];
    assert_eq!(
        problems(&before, tol, "2026-12-02", 1, Some(0)),
        Vec::<String>::new()
    );
    let after = [old(1), scored(1), registration(tol, 2)];
    let p = problems(&after, tol, "2026-12-02", 2, Some(1));
    assert!(has(&p, "does not follow its registration"), "{p:?}");
}

#[test]
fn a_tolerance_changed_after_the_registration_and_a_wrong_ledger_fail() {
    // Registered at 1 ± 0.1, today 1 ± 0.05.
    let commits = [old(1), registration("1 ± 0.1", 2), scored(3)];
    let p = problems(&commits, "1 ± 0.05", "2026-12-02", 1, Some(0));
    assert!(has(&p, "has tolerance"), "{p:?}");
    // A ledger that names the wrong newest result and the wrong date.
    let p = problems(&commits, "1 ± 0.1", "2026-12-05", 1, Some(1));
    assert!(has(&p, "newest result") && has(&p, "dated"), "{p:?}");
}

#[test]
fn a_registration_in_the_code_registry_counts_with_its_tolerance() {
    let registry = |tol: &str| {
        format!(
            "pub const CLAIMS: &[ClaimSpec] = &[\n    c(\n        \"slope\",\n        \"G ∼ κ̃\",\n        \"slope of ln G\",\n        {tol},\n    ),\n];\n"
        )
    };
    for (tol, passes) in [("around(1.0, 0.05)", true), ("around(1.0, 0.1)", false)] {
        let code = (
            "src/analysis/claims.rs",
            registry(tol),
            "2026-12-02T10:00:00Z".into(),
        );
        let commits = [code, scored(3), registration("1 ± 0.05", 4)];
        let p = problems(&commits, "1 ± 0.05", "2026-12-02", 0, None);
        assert_eq!(p.is_empty(), passes, "{tol}: {p:?}");
    }
}

/// The plan registrations of docs/claims.md (issue 32) and the stored task names under them.
const PLANS: &[(&str, &str)] = &[
    ("## γ_c over box size", "rigidity/gc_"),
    ("## The κ̃ > 0 plan at the paper sizes", "/window_3d/"),
];

/// The first commit whose docs/claims.md holds `heading`.
fn first_commit_with(repo: &Path, heading: &str) -> Result<String, String> {
    let s = format!("-S{heading}");
    let log = git(
        repo,
        &[
            "log",
            "--reverse",
            "--format=%H",
            &s,
            "--",
            "docs/claims.md",
        ],
    )?;
    log.lines()
        .next()
        .map(str::to_string)
        .ok_or_else(|| format!("no commit of docs/claims.md holds `{heading}`"))
}

/// Stored entries (any stage; not the `names` index) whose task name contains `pattern` and whose code (the
/// sidecar's `git`) does not descend from `registration`.
fn plan_entries_before(repo: &Path, pattern: &str, registration: &str) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(stages) = std::fs::read_dir(repo.join("results/store")) else {
        return out;
    };
    for toml in stages
        .flatten()
        .filter(|d| d.file_name() != "names")
        .filter_map(|d| std::fs::read_dir(d.path()).ok())
        .flat_map(|files| files.flatten().map(|f| f.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
    {
        let side = std::fs::read_to_string(&toml).unwrap_or_default();
        let field = |k: &str| {
            side.lines()
                .find_map(|l| l.strip_prefix(k))
                .map(|v| v.trim_matches('"').trim_end_matches("-dirty").to_string())
        };
        if !field("name = ").is_some_and(|n| n.contains(pattern)) {
            continue;
        }
        let rev = field("git = ");
        if !rev
            .as_deref()
            .is_some_and(|v| is_ancestor(repo, registration, v))
        {
            out.push(format!("{} computed at {rev:?}", toml.display()));
        }
    }
    out
}

fn plan_problems(repo: &Path) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    for (heading, pattern) in PLANS {
        let reg = first_commit_with(repo, heading)?;
        out.extend(
            plan_entries_before(repo, pattern, &reg)
                .into_iter()
                .map(|p| format!("{heading}: {p}, before its registration {reg}")),
        );
    }
    Ok(out)
}

#[test]
fn every_plan_registration_precedes_the_tasks_it_plans() {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let problems = plan_problems(&repo).unwrap_or_else(|e| panic!("{e}"));
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn a_task_computed_before_its_plan_was_registered_fails() {
    let plans = format!("{}\n{}\n", PLANS[0].0, PLANS[1].0);
    let repo = synthetic_repo(&[
        ("src/lib.rs", "// code", "2026-12-02T10:00:00Z"),
        ("docs/claims.md", &plans, "2026-12-03T10:00:00Z"),
    ]);
    let all = git(repo.path(), &["log", "--reverse", "--format=%H"]).unwrap();
    let (before, after) = (all.lines().next().unwrap(), all.lines().nth(1).unwrap());
    let side = |rev: &str| {
        let p = repo.path().join("results/store/rigidity/k.toml");
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        let text = format!("name = \"rigidity/gc_tri_w32/r0/+1\"\ngit = \"{rev}-dirty\"\n");
        std::fs::write(p, text).unwrap();
    };
    side(before);
    let p = plan_problems(repo.path()).unwrap();
    assert!(
        has(&p, "rigidity/k.toml") && has(&p, "γ_c over box size"),
        "{p:?}"
    );
    side(after);
    assert!(plan_problems(repo.path()).unwrap().is_empty());
}
