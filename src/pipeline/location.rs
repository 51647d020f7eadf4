//! Where in a TOML file an error is: line, column and the dotted key at a byte offset.

/// 1-based (line, column) of byte `offset` in `src`.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Best guess of the dotted key at `offset`: the nearest `[table]` header above the line,
/// joined with the bare key of `key = …` on that line. Used to name the key in a parse error
/// that carries only a span.
pub fn key_at(src: &str, offset: usize) -> String {
    let (line, _) = line_col(src, offset);
    let lines: Vec<&str> = src.lines().collect();
    let here = lines.get(line - 1).copied().unwrap_or("").trim();
    let key = match here.split_once('=') {
        Some((k, _)) if !here.starts_with('[') => k.trim().trim_matches('"').to_string(),
        _ => String::new(),
    };
    let header = lines[..line.min(lines.len())]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string())
        .unwrap_or_default();
    match (header.is_empty(), key.is_empty()) {
        (true, _) => key,
        (false, true) => header,
        (false, false) => format!("{header}.{key}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_line_column_and_dotted_key() {
        let src = "[profile.ci.networks.tri]\narch = \"triangular\"\np = 1.5\n";
        let off = src.find("1.5").unwrap();
        assert_eq!(line_col(src, off), (3, 5));
        assert_eq!(key_at(src, off), "profile.ci.networks.tri.p");
        assert_eq!(key_at(src, 1), "profile.ci.networks.tri");
    }
}
