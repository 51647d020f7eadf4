//! The look shared by every figure: embedded font, sizes, the sequential colour map, markers and
//! line styles.
//!
//! Sizes are for one journal column: 3.4 in at 300 dpi is 1020 px, so a 33 px font prints at
//! about 8 pt.

use std::sync::Once;

use plotters::style::{FontStyle, RGBColor, register_font};

/// Width and height of every figure in pixels (PNG) and user units (SVG).
pub const SIZE: (u32, u32) = (1020, 780);
/// Font family name under which DejaVu Sans is registered; SVG `<text>` elements name it too.
pub const FONT: &str = "DejaVu Sans";
/// Axis-label font size (px).
pub const LABEL_PX: f64 = 38.0;
/// Tick-label font size (px).
pub const TICK_PX: f64 = 32.0;
/// Legend and annotation font size (px).
pub const LEGEND_PX: f64 = 27.0;
/// Font scale inside insets.
pub const INSET_SCALE: f64 = 0.72;
/// Marker radius (px) and line width (px).
pub const MARKER_PX: f64 = 9.0;
pub const LINE_PX: u32 = 3;

static FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Register the embedded font with plotters (idempotent), so output never depends on the
/// fonts installed on the machine.
pub fn ensure_font() {
    REGISTER.call_once(|| {
        if register_font(FONT, FontStyle::Normal, FONT_BYTES).is_err() {
            unreachable!("the embedded DejaVu Sans is a valid TTF");
        }
    });
}

/// Viridis anchor colours (matplotlib's map at t = 0, 1/8, …, 1).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// Viridis at `t` ∈ [0, 1], linearly interpolated between anchors.
pub fn viridis(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (t.floor() as usize).min(VIRIDIS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of the `i`-th of `n` ordered values (κ̃ or L/l_c): the whole figure set uses this one
/// map, stopping at t = 0.85 so the lightest colour stays visible on white.
pub fn sequential(i: usize, n: usize) -> RGBColor {
    if n <= 1 {
        viridis(0.0)
    } else {
        viridis(0.85 * i as f64 / (n - 1) as f64)
    }
}

/// Fixed colours for categorical data sets (architectures, solvers) and guide lines.
pub const BLACK: RGBColor = RGBColor(0, 0, 0);
pub const GREY: RGBColor = RGBColor(120, 120, 120);
pub const RED: RGBColor = RGBColor(200, 40, 40);
pub const BLUE: RGBColor = RGBColor(30, 80, 200);
pub const GREEN: RGBColor = RGBColor(20, 150, 60);
pub const ORANGE: RGBColor = RGBColor(230, 120, 0);

/// Categorical colour `i` (cycled).
pub fn categorical(i: usize) -> RGBColor {
    [BLACK, RED, BLUE, GREEN, ORANGE, GREY][i % 6]
}

/// Marker shapes, chosen so series stay distinct in greyscale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Marker {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    TriangleDown,
    Cross,
    Plus,
    /// An unfilled ring drawn around another marker (e.g. the default setting).
    Ring,
}

/// Marker `i` (cycled).
pub fn marker(i: usize) -> Marker {
    use Marker::*;
    [
        Circle,
        Square,
        TriangleUp,
        Diamond,
        TriangleDown,
        Cross,
        Plus,
    ][i % 7]
}

/// Line styles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
    DashDot,
}

/// Dash pattern in px (on, off, …); empty for solid.
pub fn dash_pattern(d: Dash) -> &'static [f64] {
    match d {
        Dash::Solid => &[],
        Dash::Dashed => &[18.0, 10.0],
        Dash::Dotted => &[4.0, 8.0],
        Dash::DashDot => &[18.0, 8.0, 4.0, 8.0],
    }
}

/// Line style `i` (cycled), paired with `marker(i)` for greyscale.
pub fn dash(i: usize) -> Dash {
    [Dash::Solid, Dash::Dashed, Dash::DashDot, Dash::Dotted][i % 4]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_match_matplotlib() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
    }

    #[test]
    fn sequential_is_monotone_in_lightness() {
        let lum = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let l: Vec<f64> = (0..6).map(|i| lum(sequential(i, 6))).collect();
        assert!(l.windows(2).all(|w| w[1] > w[0]), "{l:?}");
    }
}
