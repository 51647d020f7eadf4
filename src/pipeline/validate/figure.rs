//! A `[figures.<name>]` table: the scenes and what each needs.

use super::*;
use std::collections::BTreeMap;
use toml::Spanned;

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
        let stem = match &f.stem {
            Some(s)
                if s.get_ref().is_empty()
                    || !s
                        .get_ref()
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') =>
            {
                return Err(self.err(
                    s.span(),
                    format!("{pre}.stem"),
                    "allowed: a non-empty file stem of letters, digits, _ and -".into(),
                ));
            }
            Some(s) => s.get_ref().clone(),
            None => name.to_string(),
        };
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
            let r = n.get_ref();
            if let Some(b) = &r.bench {
                if r.network.is_some()
                    || r.protocol.is_some()
                    || r.linear.is_some()
                    || r.view.is_some()
                {
                    return Err(self.err(
                        n.span(),
                        key.clone(),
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
                needs.push(Need::Bench);
                continue;
            }
            let Some(network) = &r.network else {
                return Err(self.err(
                    n.span(),
                    key.clone(),
                    "each need names a network (or is { bench = true })".into(),
                ));
            };
            let net = &self.defined(network, format!("{key}.network"), "network", nets)?;
            needs.push(match (&r.protocol, &r.linear) {
                (None, None) if r.view.is_some() => {
                    let v = r.view.as_ref().expect("checked");
                    let gamma = self.check(v, &format!("{key}.view"), |g| g > 1e-3 && g <= 10.0, "1e-3 < view ≤ 10 (shear strain)")?;
                    Need::View { network: net.clone(), gamma }
                }
                (Some(_), _) | (_, Some(_)) if r.view.is_some() => {
                    return Err(self.err(n.span(), key.clone(), "each need has exactly one of protocol = \"…\" | linear = [κ̃, …] | view = γ".into()));
                }
                (Some(p), None) => {
                    let protocol = self.defined(p, format!("{key}.protocol"), "protocol", protos)?;
                    Need::Sweep { network: net.clone(), protocol }
                }
                (None, Some(l)) => {
                    if l.get_ref().is_empty() {
                        return Err(self.err(l.span(), format!("{key}.linear"), "empty list; give at least one κ̃ > 0".into()));
                    }
                    let mut ks = Vec::new();
                    for k in l.get_ref() {
                        ks.push(self.kappa_tilde(k, &format!("{key}.linear"), KappaTilde::Positive)?);
                    }
                    Need::Linear { network: net.clone(), kappa_tilde: ks }
                }
                _ => return Err(self.err(n.span(), key.clone(), "each need has exactly one of protocol = \"…\" | linear = [κ̃, …] | view = γ".into())),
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
}
