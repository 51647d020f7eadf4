//! A `[figures.<name>]` table: the scenes and what each needs.

use super::*;
use std::collections::BTreeMap;
use toml::Spanned;

const ONE_OF: &str =
    "each need has exactly one of protocol = \"…\" | linear = [κ̃, …] | view = γ | rigidity = true";

impl At<'_> {
    pub(super) fn figure(
        &self,
        pre: &str,
        name: &str,
        v: &Spanned<RawFigure>,
        nets: &BTreeMap<String, Network>,
        protos: &BTreeMap<String, Protocol>,
        has_bench: bool,
    ) -> R<Figure> {
        let f = v.get_ref();
        let stem = self.figure_stem(pre, name, f)?;
        let key = format!("{pre}.needs");
        if f.needs.get_ref().is_empty() {
            return Err(self.err(
                f.needs.span(),
                key,
                "empty list; a figure needs at least one { network, protocol | linear }".into(),
            ));
        }
        let mut needs = Vec::new();
        for n in f.needs.get_ref() {
            needs.push(match &n.get_ref().bench {
                Some(b) => self.bench_need(pre, &key, n, b, has_bench)?,
                None => self.need(&key, n, nets, protos)?,
            });
        }
        let global = f.global.as_ref().is_some_and(|g| *g.get_ref());
        let collapse = f.collapse.as_ref().is_some_and(|g| *g.get_ref());
        Ok(Figure {
            stem,
            needs,
            plot: f.plot.clone().unwrap_or_default(),
            global,
            collapse,
        })
    }

    /// The figure's file stem: `stem = "…"` if given (letters, digits, _ and -), else its name.
    fn figure_stem(&self, pre: &str, name: &str, f: &RawFigure) -> R<String> {
        match &f.stem {
            Some(s)
                if s.get_ref().is_empty()
                    || !s
                        .get_ref()
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') =>
            {
                Err(self.err(
                    s.span(),
                    format!("{pre}.stem"),
                    "allowed: a non-empty file stem of letters, digits, _ and -".into(),
                ))
            }
            Some(s) => Ok(s.get_ref().clone()),
            None => Ok(name.to_string()),
        }
    }

    /// `{ bench = true }`: alone in its need, and only where the profile has a bench.
    fn bench_need(
        &self,
        pre: &str,
        key: &str,
        n: &Spanned<RawNeed>,
        b: &Spanned<bool>,
        has_bench: bool,
    ) -> R<Need> {
        let r = n.get_ref();
        if r.network.is_some()
            || r.protocol.is_some()
            || r.linear.is_some()
            || r.view.is_some()
            || r.rigidity.is_some()
            || r.onsets.is_some()
        {
            return Err(self.err(
                n.span(),
                key.to_string(),
                "a bench need stands alone: { bench = true }".into(),
            ));
        }
        if !*b.get_ref() {
            return Err(self.err(
                b.span(),
                format!("{key}.bench"),
                "allowed: true (leave the need out otherwise)".into(),
            ));
        }
        if !has_bench {
            return Err(self.err(
                b.span(),
                format!("{key}.bench"),
                format!(
                    "the profile has no [{}.bench] table to depend on",
                    pre.rsplit_once(".figures.").map_or(pre, |p| p.0)
                ),
            ));
        }
        Ok(Need::Bench)
    }

    /// `{ network, protocol | linear | view | rigidity }`.
    fn need(
        &self,
        key: &str,
        n: &Spanned<RawNeed>,
        nets: &BTreeMap<String, Network>,
        protos: &BTreeMap<String, Protocol>,
    ) -> R<Need> {
        let r = n.get_ref();
        let Some(network) = &r.network else {
            return Err(self.err(
                n.span(),
                key.to_string(),
                "each need names a network (or is { bench = true })".into(),
            ));
        };
        let net = self.defined(network, format!("{key}.network"), "network", nets)?;
        if let Some(b) = &r.rigidity {
            if r.protocol.is_some() || r.linear.is_some() || r.view.is_some() {
                return Err(self.err(n.span(), key.to_string(), ONE_OF.into()));
            }
            if !*b.get_ref() {
                return Err(self.err(
                    b.span(),
                    format!("{key}.rigidity"),
                    "allowed: true (leave the need out otherwise)".into(),
                ));
            }
            let onsets = self.onsets(key, r.onsets.as_ref())?;
            return Ok(Need::Rigidity {
                network: net,
                onsets,
            });
        }
        if let Some(o) = &r.onsets {
            return Err(self.err(
                o.span(),
                format!("{key}.onsets"),
                "onsets qualifies a rigidity need: give it with rigidity = true".into(),
            ));
        }
        match (&r.protocol, &r.linear, &r.view) {
            (None, None, Some(v)) => {
                let gamma = self.check(
                    v,
                    &format!("{key}.view"),
                    |g| g > 1e-3 && g <= 10.0,
                    "1e-3 < view ≤ 10 (shear strain)",
                )?;
                Ok(Need::View {
                    network: net,
                    gamma,
                })
            }
            (Some(p), None, None) => {
                let protocol = self.defined(p, format!("{key}.protocol"), "protocol", protos)?;
                Ok(Need::Sweep {
                    network: net,
                    protocol,
                })
            }
            (None, Some(l), None) => self.linear_need(key, net, l),
            _ => Err(self.err(n.span(), key.to_string(), ONE_OF.into())),
        }
    }

    /// `onsets = "all" | "counted"` of a rigidity need (default "all").
    fn onsets(&self, key: &str, o: Option<&Spanned<String>>) -> R<Onsets> {
        match o.map(|o| (o, o.get_ref().as_str())) {
            None | Some((_, "all")) => Ok(Onsets::All),
            Some((_, "counted")) => Ok(Onsets::Counted),
            Some((o, _)) => Err(self.err(
                o.span(),
                format!("{key}.onsets"),
                "allowed: \"all\" (every onset fraction) or \"counted\" (the counted one)".into(),
            )),
        }
    }

    /// `{ network, linear = [κ̃, …] }`: a non-empty list of κ̃ > 0.
    fn linear_need(&self, key: &str, network: String, l: &Spanned<Vec<Spanned<f64>>>) -> R<Need> {
        if l.get_ref().is_empty() {
            return Err(self.err(
                l.span(),
                format!("{key}.linear"),
                "empty list; give at least one κ̃ > 0".into(),
            ));
        }
        let mut kappa_tilde = Vec::new();
        for entry in l.get_ref() {
            kappa_tilde.push(self.kappa_tilde(
                entry,
                &format!("{key}.linear"),
                KappaTilde::Positive,
            )?);
        }
        Ok(Need::Linear {
            network,
            kappa_tilde,
        })
    }
}
