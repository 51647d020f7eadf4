//! A `[protocols.<name>]` table: networks, mode, κ̃ list, strain grid, solver and refinement.

use super::*;
use toml::Spanned;

impl At<'_> {
    pub(super) fn protocol(&self, pre: &str, v: &Spanned<RawProtocol>) -> R<Protocol> {
        let p = v.get_ref();
        let gamma_min = self.check(
            &p.gamma_min,
            &format!("{pre}.gamma_min"),
            |g| g > 0.0 && g.is_finite(),
            "> 0 (steps are log-spaced)",
        )?;
        let gamma_max = self.check(
            &p.gamma_max,
            &format!("{pre}.gamma_max"),
            |g| g > gamma_min && g <= 1e3,
            &format!("gamma_min ({gamma_min}) < gamma_max ≤ 1000"),
        )?;
        let per_decade = self.check(
            &p.per_decade,
            &format!("{pre}.per_decade"),
            |n| (1..=1000).contains(&n),
            "1 ..= 1000",
        )?;
        let kappa_tilde = self.kappa_tilde_list(&p.kappa_tilde, &format!("{pre}.kappa_tilde"))?;
        let mode = *p.mode.get_ref();
        let eps0 = self.protocol_eps0(pre, p, mode)?;
        let directions = self.protocol_directions(pre, p)?;
        let tol = self.check(
            &p.tol,
            &format!("{pre}.tol"),
            |t| t > 0.0 && t <= 1e-2,
            "0 < tol ≤ 1e-2",
        )?;
        let max_iter = match &p.max_iter {
            Some(m) => self.check(
                m,
                &format!("{pre}.max_iter"),
                |m| (1..=100_000_000).contains(&m),
                "1 ..= 100000000",
            )? as u64,
            None => 100_000,
        };
        let realizations = match &p.realizations {
            Some(r) => Some(self.check(
                r,
                &format!("{pre}.realizations"),
                |n| (1..=1_000_000).contains(&n),
                "1 ..= 1000000 (at most the network's realizations are swept)",
            )? as u32),
            None => None,
        };
        let kappa0_limit = self.protocol_kappa0_limit(pre, p, mode)?;
        Ok(Protocol {
            gamma_min,
            gamma_max,
            per_decade: per_decade as u32,
            kappa_tilde,
            mode,
            eps0,
            directions,
            solver: *p.solver.get_ref(),
            ordering: p
                .ordering
                .as_ref()
                .map(|o| *o.get_ref())
                .unwrap_or_default(),
            tol,
            max_iter,
            refine: p.refine.as_ref().is_none_or(|r| *r.get_ref()),
            record_refine: p.record_refine.as_ref().is_some_and(|r| *r.get_ref()),
            realizations,
            kappa0_solver: p
                .kappa0_solver
                .as_ref()
                .map(|k| *k.get_ref())
                .unwrap_or_default(),
            kappa0_limit,
        })
    }

    /// The multiple of γ_c the κ̃ → 0 limit starts at: ≥ `sweep::limit::MIN_FROM`, fixed mode
    /// only; 0 when absent.
    fn protocol_kappa0_limit(&self, pre: &str, p: &RawProtocol, mode: Mode) -> R<f64> {
        let Some(l) = &p.kappa0_limit else {
            return Ok(0.0);
        };
        let key = format!("{pre}.kappa0_limit");
        if mode != Mode::Fixed {
            return Err(self.err(l.span(), key, "only allowed with mode = \"fixed\"".into()));
        }
        let min = crate::sweep::limit::MIN_FROM;
        self.check(
            l,
            &key,
            |c| c >= min && c.is_finite(),
            &format!("a finite multiple of γ_c ≥ {min}"),
        )
    }

    /// The prestrain ε₀: required with mode = "prestrain", refused with any other mode.
    fn protocol_eps0(&self, pre: &str, p: &RawProtocol, mode: Mode) -> R<f64> {
        Ok(match (&p.eps0, mode) {
            (Some(e), Mode::Prestrain) => self.check(
                e,
                &format!("{pre}.eps0"),
                |x| x > -1.0 && x < 1.0 && x != 0.0,
                "-1 < eps0 < 1, eps0 ≠ 0",
            )?,
            (None, Mode::Prestrain) => {
                return Err(self.err(
                    p.mode.span(),
                    format!("{pre}.eps0"),
                    "mode = \"prestrain\" needs eps0 (-1 < eps0 < 1)".into(),
                ));
            }
            (Some(e), _) => {
                return Err(self.err(
                    e.span(),
                    format!("{pre}.eps0"),
                    "eps0 is only allowed with mode = \"prestrain\"".into(),
                ));
            }
            (None, _) => 0.0,
        })
    }

    /// The shear directions: ±1 each at most once, default [1].
    fn protocol_directions(&self, pre: &str, p: &RawProtocol) -> R<Vec<i64>> {
        let mut directions = Vec::new();
        if let Some(d) = &p.directions {
            if d.get_ref().is_empty() {
                return Err(self.err(
                    d.span(),
                    format!("{pre}.directions"),
                    "empty list; allowed: [1], [-1] or [1, -1]".into(),
                ));
            }
            for x in d.get_ref() {
                let s = self.check(
                    x,
                    &format!("{pre}.directions"),
                    |s| s == 1 || s == -1,
                    "1 or -1",
                )?;
                if directions.contains(&s) {
                    return Err(self.err(
                        x.span(),
                        format!("{pre}.directions"),
                        format!("{s} is listed twice"),
                    ));
                }
                directions.push(s);
            }
        } else {
            directions.push(1);
        }
        Ok(directions)
    }
}
