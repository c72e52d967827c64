//! Where in a TOML text something is, for the errors of the format owners (`mission::file`,
//! `sim::faults::file`): the TOML layer reports a byte offset, users want a line and a field.

use std::collections::BTreeMap;

/// Where a TOML syntax or type error is: its line, its dotted field (`"toml"` when the TOML
/// layer gives no position) and the TOML layer's message.
pub struct TomlErrorAt {
    pub line: Option<u32>,
    pub field: String,
    pub message: String,
}

/// Locates `error`, raised while reading `text`.
pub fn locate(text: &str, error: &toml::de::Error) -> TomlErrorAt {
    let start = error.span().map(|s| s.start);
    TomlErrorAt {
        line: start.map(|o| line_at(text, o)),
        field: start
            .map(|o| field_at(text, o))
            .unwrap_or_else(|| "toml".into()),
        message: error.message().to_owned(),
    }
}

/// The 1-based line of a byte offset.
pub fn line_at(text: &str, offset: usize) -> u32 {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count() as u32
        + 1
}

/// The dotted field at a byte offset, e.g. `robots[1].id` or `zones[0].kind`: the key on that
/// line, under the table header before it. Each array of tables (`[[name]]`) is counted on its
/// own; a header may carry a trailing comment.
pub fn field_at(text: &str, offset: usize) -> String {
    let end = offset.min(text.len());
    let before = &text[..end];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    let key = line
        .split_once('=')
        .map(|(k, _)| k.trim())
        .filter(|k| !k.is_empty() && !k.starts_with('['));
    let mut table = None;
    let mut arrays: BTreeMap<&str, usize> = BTreeMap::new();
    for header in before[..line_start]
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with('['))
    {
        if let Some(rest) = header.strip_prefix("[[") {
            let name = rest.split("]]").next().unwrap_or("").trim();
            let count = arrays.entry(name).or_insert(0);
            table = Some(format!("{name}[{count}]"));
            *count += 1;
        } else {
            let name = header[1..].split(']').next().unwrap_or("").trim();
            table = Some(name.to_owned());
        }
    }
    match (table, key) {
        (Some(t), Some(k)) => format!("{t}.{k}"),
        (None, Some(k)) => k.to_owned(),
        (Some(t), None) => t,
        (None, None) => "toml".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\n[supervisor] # the thresholds\nmode = 1\n[[robots]]\nid = 1\n[[zones]]\nkind = 2\n[[robots]]\nid = \"two\"\n";

    fn offset_of(needle: &str) -> usize {
        TEXT.find(needle).unwrap()
    }

    #[test]
    fn lines_count_from_one() {
        assert_eq!(line_at(TEXT, 0), 1);
        assert_eq!(line_at(TEXT, offset_of("mode")), 3);
        assert_eq!(line_at(TEXT, usize::MAX), 10);
    }

    #[test]
    fn fields_name_their_table_and_array_index() {
        assert_eq!(field_at(TEXT, offset_of("name")), "name");
        assert_eq!(field_at(TEXT, offset_of("mode")), "supervisor.mode");
        assert_eq!(field_at(TEXT, offset_of("id = 1")), "robots[0].id");
        assert_eq!(field_at(TEXT, offset_of("kind")), "zones[0].kind");
        // Counted per array: the second robot, although a zone came between.
        assert_eq!(field_at(TEXT, offset_of("id = \"two\"")), "robots[1].id");
        assert_eq!(field_at(TEXT, offset_of("[[zones]]")), "robots[0]");
    }
}
