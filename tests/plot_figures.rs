//! Every declared figure is drawn from the synthetic fixture as PNG (expected size), SVG
//! (well-formed XML with <text> axis labels) and data Parquet; missing data fail by name.

use std::path::Path;

use fibernet::plot::kit::{fixture, style};
use fibernet::plot::{STEMS, TableSet, render, render_all};
use quick_xml::Reader;
use quick_xml::events::Event;

/// Parse the SVG fully; return the concatenated text content of its <text> elements.
fn svg_texts(path: &Path) -> Vec<String> {
    let xml = std::fs::read_to_string(path).unwrap();
    let mut reader = Reader::from_str(&xml);
    let (mut depth, mut in_text, mut texts) = (0i64, false, Vec::new());
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                depth += 1;
                if e.name().as_ref() == b"text" {
                    in_text = true;
                    texts.push(String::new());
                }
            }
            Ok(Event::End(e)) => {
                depth -= 1;
                if e.name().as_ref() == b"text" {
                    in_text = false;
                }
            }
            Ok(Event::Text(t)) if in_text => {
                texts.last_mut().unwrap().push_str(&t.decode().unwrap())
            }
            Ok(Event::Eof) => break,
            Err(e) => panic!("{} is not well-formed XML: {e}", path.display()),
            _ => {}
        }
    }
    assert_eq!(depth, 0, "{}: unbalanced elements", path.display());
    texts
}

#[test]
fn every_stem_is_drawn_as_png_svg_and_data() {
    let dir = tempfile::tempdir().unwrap();
    let tables = fixture::synthetic();
    let out = std::env::var_os("FIBERNET_FIGURES_DIR").map(std::path::PathBuf::from);
    let dir_path = out.as_deref().unwrap_or(dir.path());
    let paths = render_all(&tables, dir_path).unwrap();
    assert_eq!(paths.len(), 3 * STEMS.len());
    let dir = dir_path;
    for stem in STEMS {
        let png = image::open(dir.join(format!("{stem}.png"))).unwrap();
        // every figure is one column wide; the stacked ones (speed report, size step, γ_c over
        // box size) are taller, a network view (and the backbones) only as tall as its panels need
        assert_eq!(png.width(), style::SIZE.0, "{stem}.png width");
        if stem.starts_with("network_") || *stem == "backbone" {
            assert!(
                (420..=style::SIZE.1).contains(&png.height()),
                "{stem}.png height {}",
                png.height()
            );
        } else if !stem.starts_with("speed_") && !["size_step", "gamma_c_size"].contains(stem) {
            assert_eq!(png.height(), style::SIZE.1, "{stem}.png height");
        }
        let texts = svg_texts(&dir.join(format!("{stem}.svg")));
        assert!(
            texts.len() >= 3,
            "{stem}.svg has {} <text> elements",
            texts.len()
        );
        let (df, meta) =
            fibernet::io::parquet::read(&dir.join("data").join(format!("{stem}.parquet"))).unwrap();
        assert!(df.height() > 0, "{stem} data is empty");
        assert_eq!(meta.get("fibernet.figure").map(String::as_str), Some(*stem));
    }
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(STEMS.iter().all(|s| readme.contains(&format!("({s}.png)"))));
}

#[test]
fn axis_labels_are_svg_text_with_greek_letters() {
    let dir = tempfile::tempdir().unwrap();
    render("fig3a", &fixture::synthetic(), dir.path()).unwrap();
    let texts = svg_texts(&dir.path().join("fig3a.svg"));
    for label in ["γ", "σ,  −τ", "κ", "0"] {
        assert!(
            texts.iter().any(|t| t.trim() == label),
            "no <text>{label}</text> in {texts:?}"
        );
    }
}

#[test]
fn missing_table_or_column_is_named_not_panicked() {
    let dir = tempfile::tempdir().unwrap();
    let mut tables = fixture::synthetic();
    tables.remove("observables");
    let e = format!("{:#}", render("fig6b", &tables, dir.path()).unwrap_err());
    assert!(e.contains("`observables`") && e.contains("fig6b"), "{e}");
    assert!(
        !dir.path().join("fig6b.png").exists(),
        "no figure may be written without its data"
    );

    let mut tables = fixture::synthetic();
    let curves = tables.remove("curves").unwrap().drop("sigma").unwrap();
    tables.insert("curves", curves);
    let e = format!("{:#}", render("fig3b", &tables, dir.path()).unwrap_err());
    assert!(e.contains("`sigma`") && e.contains("curves"), "{e}");

    let e = format!(
        "{:#}",
        render("fig4", &TableSet::new(), dir.path()).unwrap_err()
    );
    assert!(e.contains("unknown figure `fig4`"), "{e}");
}

#[test]
fn speed_figures_read_the_bench_table_and_name_a_missing_column() {
    let dir = tempfile::tempdir().unwrap();
    let tables = fixture::synthetic();
    for stem in ["speed_vs_error", "speed_scaling"] {
        render(stem, &tables, dir.path()).unwrap();
        let (df, _) =
            fibernet::io::parquet::read(&dir.path().join("data").join(format!("{stem}.parquet")))
                .unwrap();
        assert!(df.height() > 0, "{stem} data is empty");
    }
    // the skipped FIRE settings are left out and listed in the caption
    fibernet::plot::figures::readme::write(dir.path()).unwrap();
    let readme = std::fs::read_to_string(dir.path().join("README.md")).unwrap();
    let caption = readme
        .lines()
        .find(|l| l.contains("Not plotted ("))
        .unwrap_or_else(|| panic!("no caption note: {readme}"));
    assert!(
        caption.contains("skipped — fire tol 1e-8, ") && caption.contains("on tri_z32, κ̃ = "),
        "{caption}"
    );
    assert!(
        !caption.contains("~{"),
        "chart markup in the caption: {caption}"
    );
    for (stem, col) in [
        ("speed_vs_error", "err_stiffness_max"),
        ("speed_scaling", "cost_per_step_s"),
    ] {
        let mut tables = fixture::synthetic();
        let t = tables.remove("speed_vs_error").unwrap().drop(col).unwrap();
        tables.insert("speed_vs_error", t);
        let e = format!("{:#}", render(stem, &tables, dir.path()).unwrap_err());
        assert!(e.contains(&format!("`{col}`")) && e.contains(stem), "{e}");
    }
}
