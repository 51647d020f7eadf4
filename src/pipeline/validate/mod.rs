//! Strict checking of pipeline.toml: every error names FILE:LINE:COLUMN, the dotted key and
//! the allowed range.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::config::*;
use super::location::{key_at, line_col};
use super::slurm::SlurmSettings;
use super::stage::ClaimRules;

mod bench;
mod claims;
mod figure;
mod network;
mod protocol;
mod slurm;

/// The range a κ̃ may take.
#[derive(Clone, Copy)]
enum KappaTilde {
    ZeroAllowed,
    Positive,
}

/// A configuration error at a place in a file.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    pub file: String,
    pub line: usize,
    pub col: usize,
    pub key: String,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: key `{}`: {}",
            self.file, self.line, self.col, self.key, self.message
        )
    }
}

impl std::error::Error for ConfigError {}

/// Read and check profile `profile` of the file at `path`; `rules` (from the stage registry)
/// check the `[claims.families]` section.
pub fn load(path: &Path, profile: &str, rules: &ClaimRules) -> Result<Config, ConfigError> {
    let file = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| ConfigError {
        file: file.clone(),
        line: 0,
        col: 0,
        key: String::new(),
        message: format!("cannot read the config: {e}"),
    })?;
    parse(&file, &src, profile, rules)
}

/// Check profile `profile` of `src` (the text of `file`).
pub fn parse(
    file: &str,
    src: &str,
    profile: &str,
    rules: &ClaimRules,
) -> Result<Config, ConfigError> {
    let at = At { file, src, rules };
    let raw: RawFile = toml::from_str(src).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        at.err(
            span.clone(),
            key_at(src, span.start),
            e.message().trim().to_string(),
        )
    })?;
    let Some(p) = raw.profile.get(profile) else {
        let known: Vec<_> = raw.profile.keys().map(String::as_str).collect();
        return Err(at.err(
            0..0,
            "profile".into(),
            format!(
                "no profile `{profile}`; the file defines: {}",
                known.join(", ")
            ),
        ));
    };
    let slurm = at.slurm(raw.slurm.as_ref())?;
    let mut progress = Vec::new();
    for name in raw.progress.iter().flat_map(|p| &p.get_ref().profiles) {
        if !raw.profile.contains_key(name.get_ref()) {
            return Err(at.err(
                name.span(),
                "progress.profiles".into(),
                format!("no profile `{}` in this file", name.get_ref()),
            ));
        }
        progress.push(name.get_ref().clone());
    }
    Ok(Config {
        slurm,
        progress,
        ..at.profile(profile, p)?
    })
}

struct At<'a> {
    file: &'a str,
    src: &'a str,
    rules: &'a ClaimRules,
}

type R<T> = Result<T, ConfigError>;

impl At<'_> {
    fn err(&self, span: Range<usize>, key: String, message: String) -> ConfigError {
        let (line, col) = line_col(self.src, span.start);
        ConfigError {
            file: self.file.into(),
            line,
            col,
            key,
            message,
        }
    }

    /// `v` must satisfy `ok`; otherwise an error saying `allowed`.
    fn check<T: Copy + fmt::Display>(
        &self,
        v: &Spanned<T>,
        key: &str,
        ok: impl Fn(T) -> bool,
        allowed: &str,
    ) -> R<T> {
        let x = *v.get_ref();
        if ok(x) {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                key.into(),
                format!("{x} is out of range; allowed: {allowed}"),
            ))
        }
    }

    fn profile(&self, name: &str, p: &Spanned<RawProfile>) -> R<Config> {
        let pre = format!("profile.{name}");
        let raw = p.get_ref();
        let mut networks = BTreeMap::new();
        for (n, v) in &raw.networks {
            networks.insert(n.clone(), self.network(&format!("{pre}.networks.{n}"), v)?);
        }
        let mut protocols = BTreeMap::new();
        for (n, v) in &raw.protocols {
            protocols.insert(
                n.clone(),
                self.protocol(&format!("{pre}.protocols.{n}"), v)?,
            );
        }
        let extract = self.extract_settings(&pre, raw.extract.as_ref())?;
        let fit = self.fit_settings(&pre, raw.fit.as_ref())?;
        let mut figures = BTreeMap::new();
        for (n, v) in &raw.figures {
            figures.insert(
                n.clone(),
                self.figure(
                    &format!("{pre}.figures.{n}"),
                    n,
                    v,
                    &networks,
                    &protocols,
                    raw.bench.is_some(),
                )?,
            );
        }
        let bench = match &raw.bench {
            None => None,
            Some(b) => {
                Some(self.bench(&format!("{pre}.bench"), b.get_ref(), &networks, &protocols)?)
            }
        };
        let mut claims = raw.claims.clone().unwrap_or_default();
        for sub in ["families", "needs", "size_steps"] {
            claims.remove(sub);
        }
        let sections = self.claim_families(name, &networks, &protocols)?;
        Ok(Config {
            profile: name.into(),
            networks,
            protocols,
            extract,
            fit,
            figures,
            bench,
            claims,
            claim_families: sections.families,
            claim_needs: sections.needs,
            size_steps: sections.size_steps,
            slurm: SlurmSettings::default(),
            progress: Vec::new(),
        })
    }

    /// `[extract]`: γ₀'s K/G ratio.
    fn extract_settings(&self, pre: &str, raw: Option<&RawExtract>) -> R<ExtractSettings> {
        let mut extract = ExtractSettings::default();
        if let Some(r) = raw.and_then(|e| e.gamma_0_ratio.as_ref()) {
            let v = self.check(
                r,
                &format!("{pre}.extract.gamma_0_ratio"),
                |x| x > 1.0 && x.is_finite(),
                "> 1 (γ0 is where K/G first exceeds it)",
            )?;
            extract.gamma_0_ratio = Some(v);
        }
        Ok(extract)
    }

    /// `[fit]`: the κ̃ range of the κ̃-scaling fits, bootstrap resamples and seed.
    fn fit_settings(&self, pre: &str, raw: Option<&RawFit>) -> R<FitSettings> {
        let mut fit = FitSettings::default();
        if let Some(f) = raw {
            if let Some(r) = &f.kappa_tilde_max {
                let v = self.check(
                    r,
                    &format!("{pre}.fit.kappa_tilde_max"),
                    |x| x > 0.0 && x.is_finite(),
                    "> 0",
                )?;
                fit.kappa_tilde_max = Some(v);
            }
            if let Some(r) = &f.bootstrap {
                let v = self.check(
                    r,
                    &format!("{pre}.fit.bootstrap"),
                    |x| (0..=100_000).contains(&x),
                    "0 ..= 100000",
                )?;
                fit.bootstrap = Some(v);
            }
            if let Some(r) = &f.seed {
                let v = self.check(r, &format!("{pre}.fit.seed"), |x| x >= 0, "≥ 0")?;
                fit.seed = Some(v);
            }
        }
        Ok(fit)
    }

    /// A non-empty list whose every entry satisfies `ok`.
    /// `name` at `key`, which must be one of the `defined` `what`s (network | protocol).
    fn defined<T>(
        &self,
        name: &Spanned<String>,
        key: String,
        what: &str,
        defined: &BTreeMap<String, T>,
    ) -> R<String> {
        if defined.contains_key(name.get_ref()) {
            Ok(name.get_ref().clone())
        } else {
            Err(self.err(name.span(), key, undefined(what, name.get_ref(), defined)))
        }
    }

    /// κ̃ (Eq. 2) at `key`: finite and ≥ 0, or > 0 where κ = 0 has no meaning (the linear
    /// modulus G = 0 of a floppy network). The one check of κ̃: downstream, κ̃ is trusted.
    fn kappa_tilde(&self, v: &Spanned<f64>, key: &str, range: KappaTilde) -> R<f64> {
        match range {
            KappaTilde::ZeroAllowed => self.check(
                v,
                key,
                |x| x >= 0.0 && x.is_finite(),
                "a finite κ̃ ≥ 0 (0 is the stretching-only limit κ = 0)",
            ),
            KappaTilde::Positive => {
                self.check(v, key, |x| x > 0.0 && x.is_finite(), "a finite κ̃ > 0")
            }
        }
    }

    /// A non-empty list of distinct κ̃ ≥ 0 at `key`.
    fn kappa_tilde_list(&self, v: &Spanned<Vec<Spanned<f64>>>, key: &str) -> R<Vec<f64>> {
        if v.get_ref().is_empty() {
            return Err(self.err(
                v.span(),
                key.into(),
                "empty list; give at least one κ̃ ≥ 0".into(),
            ));
        }
        let mut kappa_tilde = Vec::new();
        for entry in v.get_ref() {
            let x = self.kappa_tilde(entry, key, KappaTilde::ZeroAllowed)?;
            if kappa_tilde.contains(&x) {
                return Err(self.err(entry.span(), key.into(), format!("{x} is listed twice")));
            }
            kappa_tilde.push(x);
        }
        Ok(kappa_tilde)
    }

    fn list<T: Copy + fmt::Display>(
        &self,
        v: &Spanned<Vec<Spanned<T>>>,
        key: &str,
        ok: impl Fn(T) -> bool,
        allowed: &str,
    ) -> R<Vec<T>> {
        if v.get_ref().is_empty() {
            return Err(self.err(
                v.span(),
                key.into(),
                format!("an empty list; allowed: {allowed}"),
            ));
        }
        v.get_ref()
            .iter()
            .map(|x| self.check(x, key, &ok, allowed))
            .collect()
    }
}

/// "undefined `what` `name`; defined: …".
fn undefined<T>(what: &str, name: &str, defined: &BTreeMap<String, T>) -> String {
    format!("undefined {what} `{name}`; defined: {}", names(defined))
}

fn names<T>(m: &BTreeMap<String, T>) -> String {
    if m.is_empty() {
        "none".into()
    } else {
        m.keys().map(String::as_str).collect::<Vec<_>>().join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The claims of the tests below: g_kappa_bend on a set, sigma_gamma and tau_gamma2 on a
    /// fixed-mode protocol, free_normal on a free-mode one; chi_gamma0 across families.
    fn parse(file: &str, src: &str, profile: &str) -> Result<Config, ConfigError> {
        let rules = ClaimRules {
            ids: || {
                vec![
                    "g_kappa_bend",
                    "sigma_gamma",
                    "tau_gamma2",
                    "free_normal",
                    "chi_gamma0",
                ]
            },
            family: |id| match id {
                "g_kappa_bend" => Some(None),
                "sigma_gamma" | "tau_gamma2" => Some(Some(Mode::Fixed)),
                "free_normal" => Some(Some(Mode::Free)),
                _ => None,
            },
        };
        super::parse(file, src, profile, &rules)
    }

    const NET: &str = "[profile.x.networks.m]\narch = \"mikado\"\nsize = 10\ndensity = 7.0\nrealizations = 1\nseed = 0\n";

    #[test]
    fn bench_need_requires_a_bench_table_and_stands_alone() {
        let fig = "[profile.x.figures.s]\nneeds = [{ bench = true }]\n";
        let err = parse("f.toml", &format!("{NET}{fig}"), "x").unwrap_err();
        assert_eq!(
            (err.line, err.key.as_str()),
            (8, "profile.x.figures.s.needs.bench")
        );
        assert!(
            err.to_string().contains("no [profile.x.bench] table"),
            "{err}"
        );
        let fig = "[profile.x.figures.s]\nneeds = [{ bench = true, network = \"m\" }]\n";
        let err = parse("f.toml", &format!("{NET}{fig}"), "x").unwrap_err();
        assert_eq!(
            (err.line, err.key.as_str()),
            (8, "profile.x.figures.s.needs")
        );
    }

    #[test]
    fn bench_skip_leaves_out_cases_and_names_a_bad_one() {
        let bench = |skip: &str| {
            format!(
                "{TRI}[profile.x.bench]\nnetworks = [\"t\"]\nprotocol = \"fixed\"\nkappa_tilde = [0.01, 0.0001]\nsolvers = [\"newton\"]\ntols = [1e-6]\nper_decade = [2]\nreference_tol = 1e-8\nreference_per_decade = 4\ndefault = {{ solver = \"newton\", tol = 1e-6, per_decade = 2 }}\nsamples = 1\nmax_iter = 10\nstep_budget_s = 1.0\nmax_cost_ratio = 2.0\n{skip}"
            )
        };
        let cfg = parse(
            "f.toml",
            &bench("skip = [{ network = \"t\", kappa_tilde = [0.0001] }]\n"),
            "x",
        )
        .unwrap();
        let cases: Vec<_> = cfg.bench.as_ref().unwrap().cases().collect();
        assert_eq!(cases, vec![("t", 0.01)]);
        let src = bench("skip = [{ network = \"t\", kappa_tilde = [0.001] }]\n");
        let err = parse("f.toml", &src, "x").unwrap_err();
        assert_eq!(
            (err.line, err.key.as_str()),
            (src.lines().count(), "profile.x.bench.skip[0].kappa_tilde")
        );
        assert!(
            err.to_string()
                .contains("values of profile.x.bench.kappa_tilde"),
            "{err}"
        );
    }

    #[test]
    fn valid_network_parses_and_wrong_target_names_place() {
        let cfg = parse("f.toml", NET, "x").unwrap();
        assert_eq!(cfg.networks["m"].target, Target::Density(7.0));
        let err = parse("f.toml", &NET.replace("density = 7.0", "p = 0.5"), "x").unwrap_err();
        assert_eq!((err.line, err.key.as_str()), (4, "profile.x.networks.m.p"));
        assert!(
            err.to_string()
                .starts_with("f.toml:4:5: key `profile.x.networks.m.p`: p is for lattices"),
            "{err}"
        );
    }

    const TRI: &str = "[profile.x.networks.t]\narch = \"triangular\"\nsize = 8\nz = 3.2\nrealizations = 1\nseed = 0\n[profile.x.protocols.fixed]\ngamma_min = 0.001\ngamma_max = 1.0\nper_decade = 2\nkappa_tilde = [0.001]\nmode = \"fixed\"\ndirections = [1]\nsolver = \"newton\"\ntol = 1e-8\n";

    /// `kappa0_limit`: a multiple of γ_c ≥ 3 on a fixed-mode protocol, absent means off; a bad
    /// value names its key and the allowed range.
    #[test]
    fn kappa0_limit_is_checked_and_named() {
        let off = parse("f.toml", TRI, "x").unwrap();
        assert_eq!(off.protocols["fixed"].kappa0_limit, 0.0);
        let ok = format!("{TRI}kappa0_limit = 3.0\n");
        assert_eq!(
            parse("f.toml", &ok, "x").unwrap().protocols["fixed"].kappa0_limit,
            3.0
        );
        let free = TRI.replace("mode = \"fixed\"", "mode = \"free\"");
        for (src, msg) in [
            (format!("{TRI}kappa0_limit = 2.0\n"), "≥ 3"),
            (format!("{TRI}kappa0_limit = inf\n"), "≥ 3"),
            (format!("{free}kappa0_limit = 3.0\n"), "mode = \"fixed\""),
        ] {
            let err = parse("f.toml", &src, "x").unwrap_err();
            assert_eq!(err.key, "profile.x.protocols.fixed.kappa0_limit", "{err}");
            assert!(err.to_string().contains(msg), "{err}");
        }
    }

    #[test]
    fn size_steps_pair_a_network_with_itself_at_another_size() {
        let nets = "[profile.x.networks.t16]\narch = \"triangular\"\nsize = 16\nz = 3.2\nrealizations = 1\nseed = 0\n[profile.x.networks.t36]\narch = \"triangular\"\nsize = 16\nz = 3.6\nrealizations = 1\nseed = 0\n";
        let ok = format!("{TRI}{nets}[profile.x.claims.size_steps]\nt = \"t16\"\n");
        let cfg = parse("f.toml", &ok, "x").unwrap();
        assert_eq!(cfg.size_steps["t"], "t16");
        assert!(!cfg.claims.contains_key("size_steps"));
        for (bad, msg) in [
            ("t = \"t36\"", "at another size"),
            ("t = \"t\"", "at another size"),
            ("t = \"u\"", "undefined network `u`"),
            ("u = \"t16\"", "undefined network `u`"),
        ] {
            let src = ok.replace("t = \"t16\"", bad);
            let err = parse("f.toml", &src, "x").unwrap_err();
            let id = bad.split(' ').next().unwrap();
            assert_eq!(
                err.key,
                format!("profile.x.claims.size_steps.{id}"),
                "{err}"
            );
            assert!(err.to_string().contains(msg), "{err}");
        }
    }

    #[test]
    fn claim_families_are_checked_and_errors_name_their_line() {
        let ok = format!(
            "{TRI}[profile.x.claims]\nsigma_gamma = {{ min = 0.9, max = 1.1 }}\n[profile.x.claims.families]\nsigma_gamma = \"t/fixed\"\ng_kappa_bend = \"t\"\n"
        );
        let cfg = parse("f.toml", &ok, "x").unwrap();
        assert_eq!(
            cfg.claim_families["sigma_gamma"].protocol.as_deref(),
            Some("fixed")
        );
        assert_eq!(cfg.claim_families["g_kappa_bend"].network, "t");
        assert!(!cfg.claims.contains_key("families") && cfg.claims.contains_key("sigma_gamma"));
        let line = ok.lines().count();
        for (bad, msg) in [
            ("g_kappa_bend = \"t/fixed\"", "linear responses"),
            ("g_kappa_bend = \"u\"", "undefined network `u`"),
            ("free_normal = \"t/fixed\"", "needs a free-mode protocol"),
            ("tau_gamma2 = \"t\"", "set/protocol"),
            ("tau_gamma2 = \"t/slow\"", "undefined protocol `slow`"),
            ("chi_gamma0 = \"t\"", "not a single-family claim id"),
        ] {
            let src = ok.replace("g_kappa_bend = \"t\"", bad);
            let err = parse("f.toml", &src, "x").unwrap_err();
            let id = bad.split(' ').next().unwrap();
            assert_eq!(
                (err.line, err.key.clone()),
                (line, format!("profile.x.claims.families.{id}")),
                "{err}"
            );
            assert!(err.to_string().contains(msg), "{err}");
        }
        let with_needs = ok.replace(
            "[profile.x.claims]\n",
            "[profile.x.claims]\nneeds = [{ network = \"t\", linear = [1e-5, 1e-4] }]\n",
        );
        let cfg = parse("f.toml", &with_needs, "x").unwrap();
        assert_eq!(
            cfg.claim_needs,
            [Need::Linear {
                network: "t".into(),
                kappa_tilde: vec![1e-5, 1e-4]
            }]
        );
        assert!(!cfg.claims.contains_key("needs"));
        let need = "network = \"t\", linear = [1e-5, 1e-4]";
        let need_line = with_needs
            .lines()
            .position(|l| l.starts_with("needs"))
            .unwrap()
            + 1;
        for (to, msg) in [
            ("network = \"u\", linear = [1e-5]", "undefined network `u`"),
            (
                "network = \"t\", protocol = \"fixed\"",
                "linear responses only",
            ),
        ] {
            let err = parse("f.toml", &with_needs.replace(need, to), "x").unwrap_err();
            assert_eq!(err.line, need_line, "{err}");
            assert!(err.to_string().contains(msg), "{err}");
            assert!(err.key.starts_with("profile.x.claims.needs"), "{err}");
        }
        let err = parse("f.toml", &ok.replace("\"t\"\n", "3\n"), "x").unwrap_err();
        assert!(
            err.to_string().starts_with(&format!("f.toml:{line}:")),
            "{err}"
        );
    }

    #[test]
    fn slurm_table_is_optional_strict_and_errors_name_its_line() {
        assert_eq!(
            parse("f.toml", NET, "x").unwrap().slurm,
            SlurmSettings::default()
        );
        let cfg = parse(
            "f.toml",
            &format!("{NET}[slurm]\npartition = \"short\"\nthrottle = 4\n"),
            "x",
        )
        .unwrap();
        assert_eq!(
            (cfg.slurm.partition.as_deref(), cfg.slurm.throttle),
            (Some("short"), Some(4))
        );
        let err = parse(
            "f.toml",
            &format!("{NET}[slurm]\npartition = \"short\"\ntime = \"1 hour\"\n"),
            "x",
        )
        .unwrap_err();
        assert_eq!((err.line, err.col, err.key.as_str()), (9, 1, "slurm.time"));
        assert!(
            err.to_string()
                .contains("\"1 hour\" is invalid; allowed: a positive Slurm time"),
            "{err}"
        );
        let err = parse(
            "f.toml",
            &format!("{NET}[slurm]\nparititon = \"short\"\n"),
            "x",
        )
        .unwrap_err();
        assert_eq!(
            (err.line, err.key.as_str()),
            (8, "slurm.parititon"),
            "{err}"
        );
        assert!(err.to_string().contains("unknown field"), "{err}");
        let err = parse("f.toml", &format!("{NET}[slurm]\ntime = \"1:00\"\n"), "x").unwrap_err();
        assert_eq!(
            (err.line, err.key.as_str()),
            (7, "slurm.pack_seconds"),
            "a defaulted field points at the table: {err}"
        );
    }
}
