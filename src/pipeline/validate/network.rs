//! A `[networks.<name>]` table: architecture, size, target, realizations, seed.

use super::*;
use toml::Spanned;

impl At<'_> {
    pub(super) fn network(&self, pre: &str, v: &Spanned<RawNetwork>) -> R<Network> {
        let n = v.get_ref();
        let arch = *n.arch.get_ref();
        let size = self.network_size(pre, arch, &n.size)?;
        let target = self.network_target(pre, arch, v)?;
        let realizations = self.check(
            &n.realizations,
            &format!("{pre}.realizations"),
            |r| (1..=10_000).contains(&r),
            "1 ..= 10000",
        )?;
        let seed = self.check(&n.seed, &format!("{pre}.seed"), |s| s >= 0, "≥ 0")?;
        Ok(Network {
            arch,
            size,
            target,
            realizations: realizations as u32,
            seed: seed as u64,
        })
    }

    /// `size`: the box in rod lengths (Mikado), cells per side (FCC), vertices per side (2D).
    fn network_size(&self, pre: &str, arch: Arch, size: &Spanned<f64>) -> R<f64> {
        let key = format!("{pre}.size");
        if arch == Arch::Mikado {
            return self.check(
                size,
                &key,
                |x| x > 0.0 && x <= 1e4,
                "0 < size ≤ 10000 (box width in rod lengths)",
            );
        }
        if arch.is_fcc() {
            let (min, allowed) = if arch == Arch::Fcc {
                (2.0, "an integer 2 ..= 256 (conventional cells per side)")
            } else {
                (3.0, "an integer 3 ..= 256 (the cubic box's cells per side)")
            };
            return self.check(
                size,
                &key,
                |x| x.fract() == 0.0 && (min..=256.0).contains(&x),
                allowed,
            );
        }
        self.check(
            size,
            &key,
            |x| x.fract() == 0.0 && x % 2.0 == 0.0 && (4.0..=4096.0).contains(&x),
            "an even integer 4 ..= 4096 (vertices per side)",
        )
    }

    /// Exactly one of p | z | l_over_lc | density, in the range the architecture allows.
    fn network_target(&self, pre: &str, arch: Arch, v: &Spanned<RawNetwork>) -> R<Target> {
        let n = v.get_ref();
        let given: Vec<(&str, &Spanned<f64>)> = [
            ("p", &n.p),
            ("z", &n.z),
            ("l_over_lc", &n.l_over_lc),
            ("density", &n.density),
        ]
        .into_iter()
        .filter_map(|(k, x)| x.as_ref().map(|x| (k, x)))
        .collect();
        let [(kind, x)] = given[..] else {
            let span = given.get(1).map_or(v.span(), |g| g.1.span());
            return Err(self.err(
                span,
                pre.into(),
                "give exactly one of p | z | l_over_lc | density".into(),
            ));
        };
        let key = format!("{pre}.{kind}");
        let z_max = if arch.is_fcc() {
            12.0
        } else if arch == Arch::Triangular {
            6.0
        } else {
            4.0
        };
        Ok(match kind {
            "p" if arch == Arch::Mikado => {
                return Err(self.err(
                    x.span(),
                    key,
                    "p is for lattices; use density or l_over_lc for mikado".into(),
                ));
            }
            "density" if arch != Arch::Mikado => {
                return Err(self.err(
                    x.span(),
                    key,
                    "density is for mikado; use p, z or l_over_lc for lattices".into(),
                ));
            }
            "p" => Target::P(self.check(x, &key, |p| p > 0.0 && p <= 1.0, "0 < p ≤ 1")?),
            "z" => Target::Z(self.check(
                x,
                &key,
                |z| z > 2.0 && z <= z_max,
                &format!("2 < z ≤ {z_max} for {}", arch.as_str()),
            )?),
            "l_over_lc" => {
                Target::LOverLc(self.check(x, &key, |l| l > 1.0 && l.is_finite(), "> 1")?)
            }
            _ => {
                Target::Density(self.check(x, &key, |d| d > 0.0 && d.is_finite(), "> 0 (n L²)")?)
            }
        })
    }
}
