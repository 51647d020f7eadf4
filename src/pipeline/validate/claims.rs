//! The `[profile.<p>.claims]` section: CI tolerances and the claim families (the claim ids and
//! the mode each needs come from the stages, `ClaimRules`).

use super::*;
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

#[derive(Deserialize)]
struct File {
    #[serde(default)]
    profile: BTreeMap<String, Profile>,
}

#[derive(Deserialize)]
struct Profile {
    claims: Option<Claims>,
}

#[derive(Deserialize)]
struct Claims {
    #[serde(default)]
    families: BTreeMap<String, Spanned<String>>,
    #[serde(default)]
    size_steps: BTreeMap<String, Spanned<String>>,
    needs: Option<Spanned<Vec<Spanned<RawNeed>>>>,
}

/// What the `[profile.<p>.claims]` sub-tables declare, checked.
pub(super) struct ClaimSections {
    pub families: BTreeMap<String, ClaimFamily>,
    pub needs: Vec<Need>,
    pub size_steps: BTreeMap<String, String>,
}

impl At<'_> {
    /// `[profile.<name>.claims.families]`, checked: each key a single-family claim id, each
    /// value "set" (linear-response claims) or "set/protocol" with the mode the claim needs;
    /// and `[profile.<name>.claims] needs = [{ network, linear = [κ̃, …] }, …]`. Read by a second,
    /// narrow parse of the file so that every entry keeps its span.
    pub(super) fn claim_families(
        &self,
        name: &str,
        nets: &BTreeMap<String, Network>,
        protos: &BTreeMap<String, Protocol>,
    ) -> R<ClaimSections> {
        let pre = format!("profile.{name}.claims.families");
        let mut file: File = toml::from_str(self.src).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            self.err(
                span.clone(),
                pre.clone(),
                format!(
                    "{}; allowed: claim id = \"set\" or \"set/protocol\"",
                    e.message().trim()
                ),
            )
        })?;
        let Some(claims) = file.profile.remove(name).and_then(|p| p.claims) else {
            return Ok(ClaimSections {
                families: BTreeMap::new(),
                needs: Vec::new(),
                size_steps: BTreeMap::new(),
            });
        };
        let needs = match claims.needs {
            None => Vec::new(),
            Some(n) => self.claim_needs(name, n, nets, protos)?,
        };
        let mut families = BTreeMap::new();
        for (id, v) in &claims.families {
            let family = self.claim_family(&format!("{pre}.{id}"), id, v, nets, protos)?;
            families.insert(id.clone(), family);
        }
        let size_steps = self.size_steps(name, &claims.size_steps, nets)?;
        Ok(ClaimSections {
            families,
            needs,
            size_steps,
        })
    }

    /// `[profile.<name>.claims.size_steps]`: family = "its size step", both defined networks of
    /// one architecture and target at different sizes; a step is nobody's family and has one.
    fn size_steps(
        &self,
        name: &str,
        steps: &BTreeMap<String, Spanned<String>>,
        nets: &BTreeMap<String, Network>,
    ) -> R<BTreeMap<String, String>> {
        let mut out = BTreeMap::new();
        for (family, v) in steps {
            let key = format!("profile.{name}.claims.size_steps.{family}");
            let err = |m: String| Err(self.err(v.span(), key.clone(), m));
            let step = v.get_ref();
            let (Some(f), Some(s)) = (nets.get(family), nets.get(step)) else {
                let missing = if nets.contains_key(family) {
                    step
                } else {
                    family
                };
                return err(undefined("network", missing, nets));
            };
            if f.arch != s.arch || f.target != s.target || f.size == s.size {
                return err(format!(
                    "`{step}` must be `{family}` at another size: same arch and target, size ≠ {}",
                    f.size
                ));
            }
            if steps.contains_key(step) || out.values().any(|o: &String| o == step) {
                return err(format!(
                    "`{step}` is already a family or another family's step"
                ));
            }
            out.insert(family.clone(), step.clone());
        }
        Ok(out)
    }

    /// The claims task's own needs: linear responses only, checked as a figure's needs.
    fn claim_needs(
        &self,
        name: &str,
        n: Spanned<Vec<Spanned<RawNeed>>>,
        nets: &BTreeMap<String, Network>,
        protos: &BTreeMap<String, Protocol>,
    ) -> R<Vec<Need>> {
        let key = format!("profile.{name}.claims.needs");
        for need in n.get_ref() {
            let r = need.get_ref();
            if r.linear.is_none() || r.protocol.is_some() || r.view.is_some() {
                return Err(self.err(
                    need.span(),
                    key,
                    "the claims task needs linear responses only: { network = \"…\", linear = [κ̃, …] }".into(),
                ));
            }
        }
        let raw = RawFigure {
            stem: None,
            needs: n,
            plot: None,
            global: None,
            collapse: None,
        };
        let pre = format!("profile.{name}.claims");
        Ok(self
            .figure(
                &pre,
                "claims",
                &Spanned::new(0..0, raw),
                nets,
                protos,
                false,
            )?
            .needs)
    }

    /// One `claim id = "set"` or `"set/protocol"` entry at `key`.
    fn claim_family(
        &self,
        key: &str,
        id: &str,
        v: &Spanned<String>,
        nets: &BTreeMap<String, Network>,
        protos: &BTreeMap<String, Protocol>,
    ) -> R<ClaimFamily> {
        let err = |m: String| Err(self.err(v.span(), key.to_string(), m));
        let Some(kind) = (self.rules.family)(id) else {
            let single: Vec<&str> = (self.rules.ids)()
                .into_iter()
                .filter(|c| (self.rules.family)(c).is_some())
                .collect();
            return err(format!(
                "not a single-family claim id; allowed: {}",
                single.join(", ")
            ));
        };
        let (net, protocol) = match v.get_ref().split_once('/') {
            Some((n, p)) => (n, Some(p)),
            None => (v.get_ref().as_str(), None),
        };
        if !nets.contains_key(net) {
            return err(undefined("network", net, nets));
        }
        match (kind, protocol) {
            (None, None) => {}
            (None, Some(_)) => {
                return err(format!(
                    "`{id}` is measured on linear responses: give a network set, not set/protocol"
                ));
            }
            (Some(_), None) => {
                return err(format!(
                    "`{id}` is measured on sweeps: give \"set/protocol\""
                ));
            }
            (Some(mode), Some(p)) => match protos.get(p) {
                None => return err(undefined("protocol", p, protos)),
                Some(pr) if pr.mode != mode => {
                    return err(format!(
                        "protocol `{p}` has mode {}; `{id}` needs a {mode}-mode protocol",
                        pr.mode.as_str()
                    ));
                }
                Some(_) => {}
            },
        }
        Ok(ClaimFamily {
            network: net.to_string(),
            protocol: protocol.map(str::to_string),
        })
    }
}
