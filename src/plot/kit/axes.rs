//! Axes: linear and logarithmic scales with decade ticks, the plot frame, and rich-text labels.
//!
//! Rich text is a small markup drawn piece by piece with the embedded font, so that it looks the
//! same in PNG and SVG: `_{…}` subscript, `^{…}` superscript, `~{…}` a tilde drawn above
//! (κ̃: a combining tilde does not render reliably), everything else verbatim (Unicode Greek).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{self, FONT};

/// One run of rich text: `level` −1 subscript, 0 normal, +1 superscript.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    pub text: String,
    pub level: i8,
    pub tilde: bool,
}

/// Parse the markup into pieces. An unmatched brace is kept as text.
pub fn parse_rich(s: &str) -> Vec<Piece> {
    let mut out = Vec::new();
    let mut plain = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        let kind = match c {
            '_' => Some((-1, false)),
            '^' => Some((1, false)),
            '~' => Some((0, true)),
            _ => None,
        };
        if let (Some((level, tilde)), Some('{')) = (kind, chars.peek()) {
            chars.next();
            let inner: String = chars.by_ref().take_while(|&c| c != '}').collect();
            if !plain.is_empty() {
                out.push(Piece {
                    text: std::mem::take(&mut plain),
                    level: 0,
                    tilde: false,
                });
            }
            out.push(Piece {
                text: inner,
                level,
                tilde,
            });
        } else {
            plain.push(c);
        }
    }
    if !plain.is_empty() {
        out.push(Piece {
            text: plain,
            level: 0,
            tilde: false,
        });
    }
    out
}

/// Markup with the markup removed (for data files and plain captions).
pub fn plain(s: &str) -> String {
    parse_rich(s).into_iter().map(|p| p.text).collect()
}

fn piece_size(p: &Piece, size: f64) -> f64 {
    if p.level == 0 { size } else { 0.7 * size }
}

fn piece_raise(p: &Piece, size: f64) -> f64 {
    match p.level {
        -1 => -0.22 * size,
        1 => 0.38 * size,
        _ => 0.0,
    }
}

fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// Width of rich text in px.
pub fn rich_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, s: &str, size: f64) -> f64 {
    parse_rich(s)
        .iter()
        .map(|p| {
            area.estimate_text_size(&p.text, &font(piece_size(p, size)))
                .map(|(w, _)| w as f64)
                .unwrap_or(0.0)
        })
        .sum()
}

/// Draw rich text. `at` is the anchor point; `h` is 0 (left), 0.5 (centre) or 1 (right) of the
/// text; the text is vertically centred on `at`. `vertical` rotates it to read bottom-to-top.
pub fn draw_rich<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    at: (f64, f64),
    size: f64,
    h: f64,
    vertical: bool,
    color: &RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let total = rich_width(area, s, size);
    // local (advance, raise) → screen
    let map = |a: f64, r: f64| -> (i32, i32) {
        if vertical {
            ((at.0 - r).round() as i32, (at.1 - a).round() as i32)
        } else {
            ((at.0 + a).round() as i32, (at.1 - r).round() as i32)
        }
    };
    let mut adv = -h * total;
    for p in parse_rich(s) {
        let sz = piece_size(&p, size);
        let r = piece_raise(&p, size);
        let mut st = font(sz)
            .color(color)
            .pos(Pos::new(HPos::Left, VPos::Center));
        if vertical {
            st = st.transform(FontTransform::Rotate270);
        }
        let w = area
            .estimate_text_size(&p.text, &font(sz))
            .map(|(w, _)| w as f64)
            .unwrap_or(0.0);
        area.draw(&Text::new(p.text.clone(), map(adv, r), st))?;
        if p.tilde {
            let pts: Vec<(i32, i32)> = (0..=12)
                .map(|k| {
                    let f = k as f64 / 12.0;
                    let a = adv + w * (0.15 + 0.7 * f);
                    let rr = r + 0.6 * sz + 0.05 * sz * (std::f64::consts::TAU * f).sin();
                    map(a, rr)
                })
                .collect();
            area.draw(&PathElement::new(
                pts,
                color.stroke_width((sz / 14.0).max(1.5) as u32),
            ))?;
        }
        adv += w;
    }
    Ok(())
}

/// One axis scale: data range and whether it is logarithmic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl Scale {
    /// A scale covering `values` (finite, and positive for log) with a small margin;
    /// `None` when no value is usable.
    pub fn covering(values: impl IntoIterator<Item = f64>, log: bool) -> Option<Scale> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values
            .into_iter()
            .filter(|v| v.is_finite() && (!log || *v > 0.0))
        {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            return None;
        }
        if log {
            let (a, b) = (lo.log10(), hi.log10());
            let pad = ((b - a) * 0.06).max(0.15);
            Some(Scale {
                lo: 10f64.powf(a - pad),
                hi: 10f64.powf(b + pad),
                log,
            })
        } else {
            // Wider than the log margin: markers keep their pixel size in small insets.
            let pad = if hi > lo {
                (hi - lo) * 0.12
            } else {
                lo.abs().max(1.0) * 0.1
            };
            Some(Scale {
                lo: lo - pad,
                hi: hi + pad,
                log,
            })
        }
    }

    /// Position of `v` in [0, 1] across the axis (outside for values out of range).
    pub fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// Major ticks (value, rich label) and minor tick values.
    pub fn ticks(&self) -> (Vec<(f64, String)>, Vec<f64>) {
        self.ticks_at_most(5)
    }

    /// Like [`ticks`](Self::ticks), with at most `max` labelled decades on a log scale (every
    /// 1, 2, 3, 5, 10 … decades; only decade minor ticks when decades are skipped).
    pub fn ticks_at_most(&self, max: usize) -> (Vec<(f64, String)>, Vec<f64>) {
        if self.log {
            self.log_ticks(max.max(2))
        } else {
            self.linear_ticks()
        }
    }

    fn log_ticks(&self, max: usize) -> (Vec<(f64, String)>, Vec<f64>) {
        let (a, b) = (
            self.lo.log10().ceil() as i32,
            self.hi.log10().floor() as i32,
        );
        let every = [1, 2, 3, 5, 10, 20, 50]
            .into_iter()
            .find(|e| ((b - a) / e + 1) as usize <= max)
            .unwrap_or(100);
        let mut major = Vec::new();
        let mut minor = Vec::new();
        for e in (self.lo.log10().floor() as i32)..=(self.hi.log10().ceil() as i32) {
            let d = 10f64.powi(e);
            if e >= a && e <= b && (e - a) % every == 0 {
                major.push((d, decade_label(e)));
            } else if e >= a && e <= b {
                minor.push(d);
            }
            for m in (2..10).filter(|_| every <= 2) {
                let v = m as f64 * d;
                if v > self.lo && v < self.hi {
                    minor.push(v);
                }
            }
        }
        if major.len() < 2 {
            // Less than a decade shown: label 2× and 5× positions too.
            for &v in &minor {
                let m = (v / 10f64.powf(v.log10().floor())).round() as i32;
                if m == 2 || m == 5 {
                    major.push((v, number_label(v, v)));
                }
            }
            major.sort_by(|x, y| x.0.total_cmp(&y.0));
        }
        (major, minor)
    }

    fn linear_ticks(&self) -> (Vec<(f64, String)>, Vec<f64>) {
        let span = self.hi - self.lo;
        let raw = span / 5.0;
        let p = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .map(|m| m * p)
            .find(|s| span / s <= 6.5)
            .unwrap_or(10.0 * p);
        let first = (self.lo / step).ceil() as i64;
        let last = (self.hi / step).floor() as i64;
        let major = (first..=last)
            .map(|k| k as f64 * step)
            .map(|v| (v, number_label(v, step)))
            .collect();
        let minor = ((self.lo / (step / 2.0)).ceil() as i64
            ..=(self.hi / (step / 2.0)).floor() as i64)
            .filter(|k| k % 2 != 0)
            .map(|k| k as f64 * step / 2.0)
            .collect();
        (major, minor)
    }
}

fn decade_label(e: i32) -> String {
    match e {
        0 => "1".into(),
        1 => "10".into(),
        _ => format!("10^{{{}}}", e.to_string().replace('-', "−")),
    }
}

fn number_label(v: f64, step: f64) -> String {
    let digits = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil() as usize
            + usize::from((step / 10f64.powf(step.log10().floor()) - 2.5).abs() < 1e-9)
    };
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    format!("{v:.digits$}").replace('-', "−")
}

/// A plot rectangle in pixels with its two scales.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub left: f64,
    pub top: f64,
    pub right: f64,
    pub bottom: f64,
    pub x: Scale,
    pub y: Scale,
}

impl Frame {
    /// Pixel position of a data point.
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.left + self.x.frac(x) * (self.right - self.left),
            self.bottom - self.y.frac(y) * (self.bottom - self.top),
        )
    }

    pub fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.left - 0.5
            && p.0 <= self.right + 0.5
            && p.1 >= self.top - 0.5
            && p.1 <= self.bottom + 0.5
    }

    /// Draw the box, inward ticks, tick labels and both axis labels; `scale` shrinks the text
    /// (insets).
    pub fn draw_axes<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        x_label: &str,
        y_label: &str,
        scale: f64,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let r = |v: f64| v.round() as i32;
        area.draw(&Rectangle::new(
            [(r(self.left), r(self.top)), (r(self.right), r(self.bottom))],
            BLACK.stroke_width(2),
        ))?;
        self.draw_x_ticks(area, scale)?;
        let widest = self.draw_y_ticks(area, scale)?;
        let (tick_px, label_px) = (style::TICK_PX * scale, style::LABEL_PX * scale);
        let xc = 0.5 * (self.left + self.right);
        draw_rich(
            area,
            x_label,
            (xc, self.bottom + 1.6 * tick_px + 0.7 * label_px),
            label_px,
            0.5,
            false,
            &BLACK,
        )?;
        let yc = 0.5 * (self.top + self.bottom);
        draw_rich(
            area,
            y_label,
            (self.left - 0.35 * tick_px - widest - 0.75 * label_px, yc),
            label_px,
            0.5,
            true,
            &BLACK,
        )?;
        Ok(())
    }

    /// Major and minor ticks at the bottom and top, labels below the major ones; room for a
    /// label ~2.6 font sizes wide.
    fn draw_x_ticks<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let tick_px = style::TICK_PX * scale;
        let fit = ((self.right - self.left) / (2.6 * tick_px)) as usize;
        let (xmaj, xmin) = self.x.ticks_at_most(fit);
        draw_ticks(area, &self.x, &xmaj, &xmin, scale, |f, len| {
            let px = self.left + f * (self.right - self.left);
            [
                [(px, self.bottom), (px, self.bottom - len)],
                [(px, self.top), (px, self.top + len)],
            ]
        })?;
        for (v, label) in &xmaj {
            let px = self.left + self.x.frac(*v) * (self.right - self.left);
            draw_rich(
                area,
                label,
                (px, self.bottom + 0.75 * tick_px),
                tick_px,
                0.5,
                false,
                &BLACK,
            )?;
        }
        Ok(())
    }

    /// Major and minor ticks at the left and right, labels left of the major ones (room for
    /// ~1.5 font sizes each); returns the widest label's width.
    fn draw_y_ticks<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<f64, DrawingAreaErrorKind<DB::ErrorType>> {
        let tick_px = style::TICK_PX * scale;
        let fit = ((self.bottom - self.top) / (1.5 * tick_px)) as usize;
        let (ymaj, ymin) = self.y.ticks_at_most(fit);
        draw_ticks(area, &self.y, &ymaj, &ymin, scale, |f, len| {
            let py = self.bottom - f * (self.bottom - self.top);
            [
                [(self.left, py), (self.left + len, py)],
                [(self.right, py), (self.right - len, py)],
            ]
        })?;
        let mut widest: f64 = 0.0;
        for (v, label) in &ymaj {
            let py = self.bottom - self.y.frac(*v) * (self.bottom - self.top);
            widest = widest.max(rich_width(area, label, tick_px));
            draw_rich(
                area,
                label,
                (self.left - 0.35 * tick_px, py),
                tick_px,
                1.0,
                false,
                &BLACK,
            )?;
        }
        Ok(widest)
    }
}

/// Inward major (14 px) and minor (7 px) ticks, × `scale`: `marks(f, len)` gives the two
/// segments of a tick at fraction f of the axis.
fn draw_ticks<DB: DrawingBackend, L>(
    area: &DrawingArea<DB, Shift>,
    scale_of_axis: &Scale,
    major: &[(f64, L)],
    minor: &[f64],
    scale: f64,
    marks: impl Fn(f64, f64) -> [[(f64, f64); 2]; 2],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (stroke, r) = (BLACK.stroke_width(2), |v: f64| v.round() as i32);
    let (major_len, minor_len) = (14.0 * scale, 7.0 * scale);
    for (v, len) in major
        .iter()
        .map(|t| (t.0, major_len))
        .chain(minor.iter().map(|&v| (v, minor_len)))
    {
        for [a, b] in marks(scale_of_axis.frac(v), len) {
            area.draw(&PathElement::new(
                vec![(r(a.0), r(a.1)), (r(b.0), r(b.1))],
                stroke,
            ))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_splits_sub_sup_and_tilde() {
        let p = parse_rich("G/~{κ}^{2}_{0}x");
        let t: Vec<(&str, i8, bool)> = p
            .iter()
            .map(|p| (p.text.as_str(), p.level, p.tilde))
            .collect();
        assert_eq!(
            t,
            vec![
                ("G/", 0, false),
                ("κ", 0, true),
                ("2", 1, false),
                ("0", -1, false),
                ("x", 0, false)
            ]
        );
        assert_eq!(plain("γ_{0}"), "γ0");
    }

    #[test]
    fn log_ticks_are_decades() {
        let s = Scale {
            lo: 2e-4,
            hi: 3.0,
            log: true,
        };
        let (major, minor) = s.ticks();
        let v: Vec<f64> = major.iter().map(|m| m.0).collect();
        assert_eq!(v, vec![1e-3, 1e-2, 1e-1, 1.0]);
        assert_eq!(major[0].1, "10^{−3}");
        assert!(minor.iter().all(|&m| m > 2e-4 && m < 3.0));
        assert!((s.frac(s.lo)).abs() < 1e-12 && (s.frac(s.hi) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn linear_ticks_use_round_steps() {
        let (major, _) = Scale {
            lo: -0.03,
            hi: 1.03,
            log: false,
        }
        .ticks();
        let labels: Vec<&str> = major.iter().map(|m| m.1.as_str()).collect();
        assert_eq!(labels, vec!["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    }
}
