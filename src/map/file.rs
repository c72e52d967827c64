//! The XML map file (the layout other tools read):
//!
//! ```xml
//! <map name="shopfloor" width_m="1.73" height_m="1.23">
//!   <node id="1" x="0.20" y="0.05"/>
//!   <link from="1" to="2"/>
//!   <station id="1" node="1"/>
//! </map>
//! ```
//!
//! This module owns that format: parsing into a validated `Map` with errors that name the file
//! and line, and writing a `Map` back.

use super::graph::{GraphError, Map, MapBuilder, NodeId, StationId};
use crate::geometry::{format_decimal, Point};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A map file that could not be used: where, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {kind}", path.display(), if *line > 0 { format!(":{line}") } else { String::new() })]
pub struct MapError {
    pub path: PathBuf,
    /// 1-based line in the file; 0 when the file could not be read at all.
    pub line: u32,
    pub kind: MapErrorKind,
}

#[derive(Debug, thiserror::Error)]
pub enum MapErrorKind {
    #[error("cannot read the file: {0}")]
    Io(String),
    #[error("not well-formed XML: {0}")]
    Xml(String),
    #[error("the root element must be <map>, found <{0}>")]
    WrongRoot(String),
    #[error("<{element}> needs the attribute `{attribute}`")]
    MissingAttribute {
        element: &'static str,
        attribute: &'static str,
    },
    #[error("<{element}> attribute `{attribute}`: expected {expected}, found {found:?}")]
    BadNumber {
        element: &'static str,
        attribute: &'static str,
        expected: &'static str,
        found: String,
    },
    #[error("unexpected element <{0}>; a map holds <node>, <link> and <station>")]
    UnexpectedElement(String),
    #[error("{0}")]
    Graph(#[from] GraphError),
}

/// Reads and validates a map file.
pub fn read_map(path: &Path) -> Result<Map, MapError> {
    let text = std::fs::read_to_string(path).map_err(|e| MapError {
        path: path.to_owned(),
        line: 0,
        kind: MapErrorKind::Io(e.to_string()),
    })?;
    parse_map(&text, path)
}

/// Parses map XML; `path` only labels errors.
pub fn parse_map(text: &str, path: &Path) -> Result<Map, MapError> {
    let err = |line: u32, kind: MapErrorKind| MapError {
        path: path.to_owned(),
        line,
        kind,
    };
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| err(e.pos().row, MapErrorKind::Xml(e.to_string())))?;
    // roxmltree's `text_pos_at` scans from the start of the text on every call, which made
    // loading quadratic in the file's size (0.45 s for a 5.7k-node map): find lines by a
    // binary search over the offsets of the line breaks instead.
    let line_breaks: Vec<usize> = text.match_indices('\n').map(|(i, _)| i).collect();
    let line_of = |node: roxmltree::Node| {
        u32::try_from(line_breaks.partition_point(|&b| b < node.range().start) + 1)
            .unwrap_or(u32::MAX)
    };
    let root = doc.root_element();
    if root.tag_name().name() != "map" {
        return Err(err(
            line_of(root),
            MapErrorKind::WrongRoot(root.tag_name().name().to_owned()),
        ));
    }
    let name = root.attribute("name").unwrap_or("unnamed");
    let width_m = optional_number(root, "map", "width_m").map_err(|k| err(line_of(root), k))?;
    let height_m = optional_number(root, "map", "height_m").map_err(|k| err(line_of(root), k))?;
    let mut builder = MapBuilder::new(name, width_m.unwrap_or(0.0), height_m.unwrap_or(0.0));
    let mut node_lines = BTreeMap::new();
    let elements: Vec<_> = root.children().filter(|c| c.is_element()).collect();
    // Nodes first, so that a link may name a node declared after it.
    for el in elements.iter().filter(|e| e.tag_name().name() == "node") {
        let line = line_of(*el);
        let id = NodeId(integer(*el, "node", "id").map_err(|k| err(line, k))?);
        let x = number(*el, "node", "x").map_err(|k| err(line, k))?;
        let y = number(*el, "node", "y").map_err(|k| err(line, k))?;
        builder
            .node(id, Point::new(x, y))
            .map_err(|g| err(line, g.into()))?;
        node_lines.insert(id, line);
    }
    for el in &elements {
        let line = line_of(*el);
        match el.tag_name().name() {
            "node" => {}
            "link" => {
                let from = integer(*el, "link", "from").map_err(|k| err(line, k))?;
                let to = integer(*el, "link", "to").map_err(|k| err(line, k))?;
                builder
                    .link(NodeId(from), NodeId(to))
                    .map_err(|g| err(line, g.into()))?;
            }
            "station" => {
                let id = integer(*el, "station", "id").map_err(|k| err(line, k))?;
                let node = integer(*el, "station", "node").map_err(|k| err(line, k))?;
                builder
                    .station(StationId(id), NodeId(node))
                    .map_err(|g| err(line, g.into()))?;
            }
            other => return Err(err(line, MapErrorKind::UnexpectedElement(other.to_owned()))),
        }
    }
    builder.build().map_err(|g| {
        let line = match &g {
            GraphError::NotConnected(id, _) => node_lines.get(id).copied().unwrap_or(1),
            _ => line_of(root),
        };
        err(line, g.into())
    })
}

fn attribute<'a>(
    el: roxmltree::Node<'a, '_>,
    element: &'static str,
    attribute: &'static str,
) -> Result<&'a str, MapErrorKind> {
    el.attribute(attribute)
        .ok_or(MapErrorKind::MissingAttribute { element, attribute })
}

fn integer(
    el: roxmltree::Node,
    element: &'static str,
    name: &'static str,
) -> Result<u32, MapErrorKind> {
    let raw = attribute(el, element, name)?;
    raw.trim().parse().map_err(|_| MapErrorKind::BadNumber {
        element,
        attribute: name,
        expected: "a non-negative integer",
        found: raw.to_owned(),
    })
}

fn number(
    el: roxmltree::Node,
    element: &'static str,
    name: &'static str,
) -> Result<f64, MapErrorKind> {
    let raw = attribute(el, element, name)?;
    parse_metres(raw).ok_or_else(|| MapErrorKind::BadNumber {
        element,
        attribute: name,
        expected: "a finite number of metres",
        found: raw.to_owned(),
    })
}

fn optional_number(
    el: roxmltree::Node,
    element: &'static str,
    name: &'static str,
) -> Result<Option<f64>, MapErrorKind> {
    match el.attribute(name) {
        None => Ok(None),
        Some(_) => number(el, element, name).map(Some),
    }
}

fn parse_metres(raw: &str) -> Option<f64> {
    raw.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Micrometre precision: enough that no two distinct nodes of a decomposed map collapse.
const METRE_DECIMALS: usize = 6;

/// Writes a map in the file layout, nodes and links in map order, stations by number.
pub fn write_map(map: &Map) -> String {
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<map name="{}" width_m="{}" height_m="{}">"#,
        escape(&map.name),
        format_decimal(map.width_m, METRE_DECIMALS),
        format_decimal(map.height_m, METRE_DECIMALS)
    );
    for node in map.nodes() {
        let _ = writeln!(
            out,
            r#"  <node id="{}" x="{}" y="{}"/>"#,
            node.id,
            format_decimal(node.position.x_m, METRE_DECIMALS),
            format_decimal(node.position.y_m, METRE_DECIMALS)
        );
    }
    for link in map.links() {
        let _ = writeln!(
            out,
            r#"  <link from="{}" to="{}"/>"#,
            map.id(link.a),
            map.id(link.b)
        );
    }
    for (station, node) in map.stations() {
        let _ = writeln!(
            out,
            r#"  <station id="{}" node="{}"/>"#,
            station,
            map.id(*node)
        );
    }
    out.push_str("</map>\n");
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Map, MapError> {
        parse_map(text, Path::new("test.xml"))
    }

    const GOOD: &str = r#"<map name="t" width_m="1" height_m="1">
  <node id="1" x="0" y="0"/>
  <node id="2" x="0.2" y="0"/>
  <link from="1" to="2"/>
  <station id="1" node="2"/>
</map>"#;

    #[test]
    fn parses_and_round_trips() {
        let map = parse(GOOD).unwrap();
        assert_eq!(map.node_count(), 2);
        assert_eq!(
            map.station_node(StationId(1)).map(|n| map.id(n)),
            Some(NodeId(2))
        );
        let again = parse(&write_map(&map)).unwrap();
        assert_eq!(again.nodes(), map.nodes());
        assert_eq!(again.links(), map.links());
        assert_eq!(again.stations(), map.stations());
    }

    fn error_of(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_file_line_and_problem() {
        let bad_link = GOOD.replace(r#"<link from="1" to="2"/>"#, r#"<link from="1" to="9"/>"#);
        assert_eq!(
            error_of(&bad_link),
            "test.xml:4: link refers to unknown node 9"
        );
        let bad_number = GOOD.replace(r#"x="0.2""#, r#"x="0,2""#);
        assert_eq!(
            error_of(&bad_number),
            r#"test.xml:3: <node> attribute `x`: expected a finite number of metres, found "0,2""#
        );
        let missing = GOOD.replace(
            r#" y="0"/>
  <link"#,
            r#"/>
  <link"#,
        );
        assert_eq!(
            error_of(&missing),
            "test.xml:3: <node> needs the attribute `y`"
        );
        let root = "<graph/>";
        assert_eq!(
            error_of(root),
            "test.xml:1: the root element must be <map>, found <graph>"
        );
        assert!(error_of("<map>").starts_with("test.xml:1: not well-formed XML"));
        let island = GOOD.replace("</map>", "  <node id=\"3\" x=\"1\" y=\"1\"/>\n</map>");
        assert_eq!(
            error_of(&island),
            "test.xml:6: graph not connected: node 3 cannot be reached from node 1"
        );
        let with_link = |link: &str| GOOD.replace("  <station", &format!("  {link}\n  <station"));
        assert_eq!(
            error_of(&with_link(r#"<link from="2" to="2"/>"#)),
            "test.xml:5: link from node 2 to itself"
        );
        assert_eq!(
            error_of(&with_link(r#"<link from="2" to="1"/>"#)),
            "test.xml:5: duplicate link between nodes 2 and 1"
        );
        let twin = GOOD.replace(
            r#"  <link"#,
            "  <node id=\"2\" x=\"0.5\" y=\"0\"/>\n  <link",
        );
        assert_eq!(error_of(&twin), "test.xml:4: duplicate node id 2");
        let station = GOOD.replace(r#"node="2"/>"#, r#"node="5"/>"#);
        assert_eq!(
            error_of(&station),
            "test.xml:5: station 1 is on unknown node 5"
        );
    }
}
