//! The TOML fault file (the layout other tools read; documented in the README). This module
//! owns that schema: it parses `[[zones]]` and `[packets]`, resolves node ids against the map
//! and checks every rule, each error naming the file, the line and the field.

use super::{Activity, CentralRestart, FaultSet, FaultZone, PacketFaults, ZoneArea, ZoneKind};
use crate::geometry::Point;
use crate::map::{Map, NodeId};
use crate::toml_position::{line_at, locate};
use serde::Deserialize;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A fault file that could not be used.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {field}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct FaultFileError {
    pub path: PathBuf,
    pub line: Option<u32>,
    /// The field at fault, e.g. `zones[1].nodes`.
    pub field: String,
    pub message: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFaults {
    #[serde(default)]
    zones: Vec<Spanned<RawZone>>,
    packets: Option<RawPackets>,
    #[serde(default)]
    central_restarts: Vec<Spanned<RawRestart>>,
    heal_at_s: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRestart {
    at_s: Spanned<f64>,
    down_s: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawZone {
    name: String,
    kind: Spanned<String>,
    nodes: Option<Spanned<Vec<Spanned<u32>>>>,
    polygon: Option<Spanned<Vec<Spanned<[f64; 2]>>>>,
    windows: Option<Spanned<Vec<Spanned<[f64; 2]>>>>,
    mean_on_s: Option<Spanned<f64>>,
    mean_off_s: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPackets {
    loss: Option<Spanned<f64>>,
    delay_s: Option<Spanned<f64>>,
    duplicate: Option<Spanned<f64>>,
}

/// Reads and checks a fault file against `map`.
pub fn load_faults(path: &Path, map: &Map) -> Result<FaultSet, FaultFileError> {
    let text = std::fs::read_to_string(path).map_err(|e| FaultFileError {
        path: path.to_owned(),
        line: None,
        field: "file".into(),
        message: format!("cannot read the file: {e}"),
    })?;
    parse_faults(&text, path, map)
}

/// Parses fault TOML and checks it against `map`; `path` labels errors.
pub fn parse_faults(text: &str, path: &Path, map: &Map) -> Result<FaultSet, FaultFileError> {
    let checker = Checker { text, path };
    let raw: RawFaults = toml::from_str(text).map_err(|e| {
        let at = locate(text, &e);
        FaultFileError {
            path: path.to_owned(),
            line: at.line,
            field: at.field,
            message: at.message,
        }
    })?;
    let mut zones = Vec::new();
    for (i, zone) in raw.zones.iter().enumerate() {
        zones.push(checker.zone(i, zone, map)?);
    }
    let packets = match &raw.packets {
        None => PacketFaults::default(),
        Some(p) => PacketFaults {
            loss: checker.probability(&p.loss, "packets.loss")?,
            delay_s: checker.delay(&p.delay_s)?,
            duplicate: checker.probability(&p.duplicate, "packets.duplicate")?,
        },
    };
    let mut central_restarts: Vec<CentralRestart> = Vec::new();
    for (i, restart) in raw.central_restarts.iter().enumerate() {
        let restart = checker.restart(i, restart.get_ref(), central_restarts.last())?;
        central_restarts.push(restart);
    }
    let heal_at_s = match &raw.heal_at_s {
        None => None,
        Some(v) if v.get_ref().is_finite() && *v.get_ref() >= 0.0 => Some(*v.get_ref()),
        Some(v) => {
            return checker.error(
                v.span(),
                "heal_at_s",
                format!("expected seconds from 0, found {}", v.get_ref()),
            )
        }
    };
    Ok(FaultSet {
        zones,
        packets,
        central_restarts,
        heal_at_s,
    })
}

struct Checker<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Checker<'_> {
    fn error<T>(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, FaultFileError> {
        Err(FaultFileError {
            path: self.path.to_owned(),
            line: Some(line_at(self.text, span.start)),
            field: field.into(),
            message: message.into(),
        })
    }

    fn zone(
        &self,
        i: usize,
        spanned: &Spanned<RawZone>,
        map: &Map,
    ) -> Result<FaultZone, FaultFileError> {
        let zone = spanned.get_ref();
        let field = |name: &str| format!("zones[{i}].{name}");
        let kind = match zone.kind.get_ref().as_str() {
            "persistent" => ZoneKind::Persistent,
            "sporadic" => ZoneKind::Sporadic,
            other => {
                return self.error(
                    zone.kind.span(),
                    field("kind"),
                    format!("expected \"persistent\" or \"sporadic\", found {other:?}"),
                )
            }
        };
        let area = match (&zone.nodes, &zone.polygon) {
            (Some(nodes), None) => self.nodes(nodes, &field("nodes"), map)?,
            (None, Some(polygon)) => self.polygon(polygon, &field("polygon"))?,
            (Some(_), Some(polygon)) => {
                return self.error(
                    polygon.span(),
                    field("polygon"),
                    "give either `nodes` or `polygon`, not both",
                )
            }
            (None, None) => {
                return self.error(
                    spanned.span(),
                    format!("zones[{i}]"),
                    "missing: give `nodes` (node ids) or `polygon` (points in metres)",
                )
            }
        };
        let activity = match kind {
            ZoneKind::Persistent => {
                if let Some(w) = &zone.windows {
                    return self.error(
                        w.span(),
                        field("windows"),
                        "a persistent zone is always active: no windows",
                    );
                }
                if let Some(m) = zone.mean_on_s.as_ref().or(zone.mean_off_s.as_ref()) {
                    let name = if zone.mean_on_s.is_some() {
                        "mean_on_s"
                    } else {
                        "mean_off_s"
                    };
                    return self.error(
                        m.span(),
                        field(name),
                        "a persistent zone is always active: no mean_on_s or mean_off_s",
                    );
                }
                Activity::Always
            }
            ZoneKind::Sporadic => self.sporadic(i, spanned)?,
        };
        Ok(FaultZone {
            name: zone.name.clone(),
            kind,
            area,
            activity,
        })
    }

    fn nodes(
        &self,
        nodes: &Spanned<Vec<Spanned<u32>>>,
        field: &str,
        map: &Map,
    ) -> Result<ZoneArea, FaultFileError> {
        if nodes.get_ref().is_empty() {
            return self.error(nodes.span(), field, "expected at least one node id");
        }
        let mut out = Vec::new();
        for (j, id) in nodes.get_ref().iter().enumerate() {
            match map.index_of(NodeId(*id.get_ref())) {
                Some(n) => out.push(n),
                None => {
                    return self.error(
                        id.span(),
                        format!("{field}[{j}]"),
                        format!("unknown node {} (not on map `{}`)", id.get_ref(), map.name),
                    )
                }
            }
        }
        Ok(ZoneArea::Nodes(out))
    }

    fn polygon(
        &self,
        polygon: &Spanned<Vec<Spanned<[f64; 2]>>>,
        field: &str,
    ) -> Result<ZoneArea, FaultFileError> {
        let points = polygon.get_ref();
        if points.len() < 3 {
            return self.error(
                polygon.span(),
                field,
                format!("a polygon needs at least 3 points, found {}", points.len()),
            );
        }
        let mut out = Vec::new();
        for (j, p) in points.iter().enumerate() {
            let [x, y] = *p.get_ref();
            if !(x.is_finite() && y.is_finite()) {
                return self.error(
                    p.span(),
                    format!("{field}[{j}]"),
                    format!("expected finite coordinates in metres, found [{x}, {y}]"),
                );
            }
            out.push(Point::new(x, y));
        }
        Ok(ZoneArea::Polygon(out))
    }

    fn sporadic(&self, i: usize, spanned: &Spanned<RawZone>) -> Result<Activity, FaultFileError> {
        let zone = spanned.get_ref();
        let field = |name: &str| format!("zones[{i}].{name}");
        match (&zone.windows, &zone.mean_on_s, &zone.mean_off_s) {
            (Some(w), None, None) => {
                let mut windows = Vec::new();
                for (j, window) in w.get_ref().iter().enumerate() {
                    let [start_s, end_s] = *window.get_ref();
                    let f = field(&format!("windows[{j}]"));
                    if !(start_s.is_finite() && start_s >= 0.0) || end_s.is_nan() {
                        return self.error(
                            window.span(),
                            f,
                            format!(
                                "expected [start, end] in seconds >= 0, found [{start_s}, {end_s}]"
                            ),
                        );
                    }
                    if end_s <= start_s {
                        return self.error(
                            window.span(),
                            f,
                            format!(
                                "the window ends at {end_s} s, not after its start {start_s} s"
                            ),
                        );
                    }
                    windows.push((start_s, end_s));
                }
                if windows.is_empty() {
                    return self.error(w.span(), field("windows"), "expected at least one window");
                }
                Ok(Activity::Windows(windows))
            }
            (None, Some(on), Some(off)) => Ok(Activity::Random {
                mean_on_s: self.mean(on, &field("mean_on_s"))?,
                mean_off_s: self.mean(off, &field("mean_off_s"))?,
            }),
            (Some(w), Some(_), _) | (Some(w), _, Some(_)) => self.error(
                w.span(),
                field("windows"),
                "give either `windows` or `mean_on_s` and `mean_off_s`, not both",
            ),
            (None, Some(m), None) | (None, None, Some(m)) => self.error(
                m.span(),
                field(if zone.mean_on_s.is_some() {
                    "mean_off_s"
                } else {
                    "mean_on_s"
                }),
                "missing: a random sporadic zone needs both `mean_on_s` and `mean_off_s`",
            ),
            (None, None, None) => self.error(
                zone.kind.span(),
                field("kind"),
                "a sporadic zone needs `windows` or both `mean_on_s` and `mean_off_s`",
            ),
        }
    }

    /// A central restart: at or after 0 s, down for more than 0 and at most
    /// `CentralRestart::MAX_DOWN_S`, after the one before has ended.
    fn restart(
        &self,
        i: usize,
        raw: &RawRestart,
        before: Option<&CentralRestart>,
    ) -> Result<CentralRestart, FaultFileError> {
        let at_s = *raw.at_s.get_ref();
        let field = format!("central_restarts[{i}].at_s");
        if !(at_s.is_finite() && at_s >= 0.0) {
            return self.error(
                raw.at_s.span(),
                field,
                format!("expected seconds from 0, found {at_s}"),
            );
        }
        if let Some(before) = before {
            let back_s = before.at_s + before.down_s;
            if at_s < back_s {
                return self.error(
                    raw.at_s.span(),
                    field,
                    format!(
                        "expected a time after the restart before it is over ({back_s} s), found {at_s}"
                    ),
                );
            }
        }
        let down_s = match &raw.down_s {
            None => CentralRestart::DEFAULT_DOWN_S,
            Some(v) if *v.get_ref() > 0.0 && *v.get_ref() <= CentralRestart::MAX_DOWN_S => {
                *v.get_ref()
            }
            Some(v) => {
                return self.error(
                    v.span(),
                    format!("central_restarts[{i}].down_s"),
                    format!(
                        "expected seconds above 0 and at most {}, found {}",
                        CentralRestart::MAX_DOWN_S,
                        v.get_ref()
                    ),
                )
            }
        };
        Ok(CentralRestart { at_s, down_s })
    }

    fn mean(&self, value: &Spanned<f64>, field: &str) -> Result<f64, FaultFileError> {
        let v = *value.get_ref();
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            self.error(
                value.span(),
                field,
                format!("expected seconds > 0, found {v}"),
            )
        }
    }

    fn probability(
        &self,
        value: &Option<Spanned<f64>>,
        field: &str,
    ) -> Result<f64, FaultFileError> {
        match value {
            None => Ok(0.0),
            Some(v) if (0.0..=1.0).contains(v.get_ref()) => Ok(*v.get_ref()),
            Some(v) => self.error(
                v.span(),
                field,
                format!("expected a probability from 0 to 1, found {}", v.get_ref()),
            ),
        }
    }

    fn delay(&self, value: &Option<Spanned<f64>>) -> Result<f64, FaultFileError> {
        match value {
            None => Ok(0.0),
            Some(v) if (0.0..=PacketFaults::MAX_DELAY_S).contains(v.get_ref()) => Ok(*v.get_ref()),
            Some(v) => self.error(
                v.span(),
                "packets.delay_s",
                format!(
                    "expected seconds from 0 to {}, found {}",
                    PacketFaults::MAX_DELAY_S,
                    v.get_ref()
                ),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{MapBuilder, NodeIdx};

    /// Nodes 14, 15 and 42 in a row.
    fn map() -> Map {
        let mut b = MapBuilder::new("row", 1.0, 1.0);
        for (i, id) in [14, 15, 42].into_iter().enumerate() {
            b.node(NodeId(id), Point::new(0.2 * i as f64, 0.0)).unwrap();
        }
        b.link(NodeId(14), NodeId(15)).unwrap();
        b.link(NodeId(15), NodeId(42)).unwrap();
        b.build().unwrap()
    }

    const GOOD: &str = r#"# a comment
[[zones]]
name = "induced fault of Test G"
kind = "persistent"
nodes = [14, 42]

[[zones]]
name = "window"
kind = "sporadic"
polygon = [[0.6, 0.3], [1.0, 0.3], [1.0, 0.7]]
windows = [[5.0, 40.0], [80, 120]]

[[zones]]
name = "random"
kind = "sporadic"
nodes = [15]
mean_on_s = 20.0
mean_off_s = 60

[packets]
loss = 0.02
delay_s = 0.1
duplicate = 0.01

[[central_restarts]]
at_s = 30.5

[[central_restarts]]
at_s = 90
down_s = 4.5
"#;

    fn parse(text: &str) -> Result<FaultSet, FaultFileError> {
        parse_faults(text, Path::new("f/z.toml"), &map())
    }

    fn error_of(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn central_restarts_default_their_downtime_and_keep_their_order() {
        let set = parse(GOOD).unwrap();
        assert_eq!(
            set.central_restarts,
            vec![
                CentralRestart {
                    at_s: 30.5,
                    down_s: CentralRestart::DEFAULT_DOWN_S
                },
                CentralRestart {
                    at_s: 90.0,
                    down_s: 4.5
                },
            ]
        );
        assert!(parse("").unwrap().central_restarts.is_empty());
    }

    #[test]
    fn the_heal_time_is_read_and_checked() {
        let healing = format!("heal_at_s = 600\n{GOOD}");
        assert_eq!(parse(&healing).unwrap().heal_at_s, Some(600.0));
        assert_eq!(parse(GOOD).unwrap().heal_at_s, None);
        assert_eq!(parse("").unwrap().heal_at_s, None);
        assert_eq!(
            error_of("heal_at_s = -0.5\n"),
            "f/z.toml:1: heal_at_s: expected seconds from 0, found -0.5"
        );
    }

    #[test]
    fn a_bad_central_restart_names_its_place() {
        let cases = [
            (
                "[[central_restarts]]\nat_s = -1\n",
                "f/z.toml:2: central_restarts[0].at_s: expected seconds from 0, found -1",
            ),
            (
                "[[central_restarts]]\nat_s = 10\ndown_s = 0\n",
                "f/z.toml:3: central_restarts[0].down_s: expected seconds above 0 and at most 60, found 0",
            ),
            (
                "[[central_restarts]]\nat_s = 10\ndown_s = 5\n[[central_restarts]]\nat_s = 12\n",
                "f/z.toml:5: central_restarts[1].at_s: expected a time after the restart before it is over (15 s), found 12",
            ),
        ];
        for (text, expected) in cases {
            assert_eq!(error_of(text), expected, "{text}");
        }
        assert!(
            error_of("[[central_restarts]]\nat_s = 1\nwhen = 2\n").contains("unknown field `when`")
        );
    }

    #[test]
    fn parses_every_key() {
        let set = parse(GOOD).unwrap();
        assert_eq!(set.zones.len(), 3);
        assert_eq!(set.zones[0].name, "induced fault of Test G");
        assert_eq!(set.zones[0].kind, ZoneKind::Persistent);
        assert_eq!(
            set.zones[0].area,
            ZoneArea::Nodes(vec![NodeIdx(0), NodeIdx(2)])
        );
        assert_eq!(set.zones[0].activity, Activity::Always);
        assert_eq!(
            set.zones[1].activity,
            Activity::Windows(vec![(5.0, 40.0), (80.0, 120.0)])
        );
        assert!(matches!(set.zones[1].area, ZoneArea::Polygon(ref p) if p.len() == 3));
        assert_eq!(
            set.zones[2].activity,
            Activity::Random {
                mean_on_s: 20.0,
                mean_off_s: 60.0
            }
        );
        assert_eq!(
            set.packets,
            PacketFaults {
                loss: 0.02,
                delay_s: 0.1,
                duplicate: 0.01
            }
        );
        assert_eq!(parse("").unwrap(), FaultSet::default());
    }

    #[test]
    fn errors_name_file_line_and_field() {
        let cases = [
            (GOOD.replace("nodes = [14, 42]", "nodes = [14, 99]"), "f/z.toml:5: zones[0].nodes[1]: unknown node 99 (not on map `row`)"),
            (GOOD.replace("nodes = [14, 42]", "nodes = []"), "f/z.toml:5: zones[0].nodes: expected at least one node id"),
            (GOOD.replace("kind = \"persistent\"", "kind = \"sometimes\""), "f/z.toml:4: zones[0].kind: expected \"persistent\" or \"sporadic\", found \"sometimes\""),
            (GOOD.replace("nodes = [14, 42]", "nodes = [14, 42]\npolygon = [[0, 0], [1, 0], [1, 1]]"), "f/z.toml:6: zones[0].polygon: give either `nodes` or `polygon`, not both"),
            (GOOD.replace("nodes = [14, 42]\n", ""), "f/z.toml:2: zones[0]: missing: give `nodes` (node ids) or `polygon` (points in metres)"),
            (GOOD.replace(", [1.0, 0.7]]", "]"), "f/z.toml:10: zones[1].polygon: a polygon needs at least 3 points, found 2"),
            (GOOD.replace("[1.0, 0.7]]", "[nan, 0.7]]"), "f/z.toml:10: zones[1].polygon[2]: expected finite coordinates in metres, found [NaN, 0.7]"),
            (GOOD.replace("nodes = [14, 42]", "nodes = [14, 42]\nwindows = [[1, 2]]"), "f/z.toml:6: zones[0].windows: a persistent zone is always active: no windows"),
            (GOOD.replace("nodes = [14, 42]", "nodes = [14, 42]\nmean_off_s = 2"), "f/z.toml:6: zones[0].mean_off_s: a persistent zone is always active: no mean_on_s or mean_off_s"),
            (GOOD.replace("windows = [[5.0, 40.0], [80, 120]]\n", ""), "f/z.toml:9: zones[1].kind: a sporadic zone needs `windows` or both `mean_on_s` and `mean_off_s`"),
            (GOOD.replace("mean_off_s = 60\n", ""), "f/z.toml:17: zones[2].mean_off_s: missing: a random sporadic zone needs both `mean_on_s` and `mean_off_s`"),
            (GOOD.replace("nodes = [15]", "nodes = [15]\nwindows = [[1, 2]]"), "f/z.toml:17: zones[2].windows: give either `windows` or `mean_on_s` and `mean_off_s`, not both"),
            (GOOD.replace("[80, 120]", "[80, 80]"), "f/z.toml:11: zones[1].windows[1]: the window ends at 80 s, not after its start 80 s"),
            (GOOD.replace("[5.0, 40.0]", "[-5.0, 40.0]"), "f/z.toml:11: zones[1].windows[0]: expected [start, end] in seconds >= 0, found [-5, 40]"),
            (GOOD.replace("mean_on_s = 20.0", "mean_on_s = 0"), "f/z.toml:17: zones[2].mean_on_s: expected seconds > 0, found 0"),
            (GOOD.replace("loss = 0.02", "loss = 1.5"), "f/z.toml:21: packets.loss: expected a probability from 0 to 1, found 1.5"),
            (GOOD.replace("duplicate = 0.01", "duplicate = -0.1"), "f/z.toml:23: packets.duplicate: expected a probability from 0 to 1, found -0.1"),
            (GOOD.replace("delay_s = 0.1", "delay_s = 7"), "f/z.toml:22: packets.delay_s: expected seconds from 0 to 5, found 7"),
        ];
        for (text, want) in cases {
            assert_eq!(error_of(&text), want);
        }
        assert!(
            error_of(&GOOD.replace("name = \"window\"", "name = \"window\"\ncolour = 1"))
                .starts_with("f/z.toml:9: zones[1].colour: unknown field `colour`")
        );
        assert!(error_of(&GOOD.replace("loss = 0.02", "jitter = 0.02"))
            .starts_with("f/z.toml:21: packets.jitter: unknown field `jitter`"));
    }
}
