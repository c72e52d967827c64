//! The Map Decomposition Module (thesis 3.2.2): links longer than twice the target length are
//! split into equal sub-links close to the target; shorter links stay whole, which is why the
//! thesis floor has links from 15.6 cm to 25.15 cm.

use super::graph::{GraphError, Map, MapBuilder, NodeId};

/// Splits every link longer than `2 x target_link_m` into `round(length / target)` equal parts.
/// New nodes take ids above the map's largest, in link order, so the output is deterministic.
pub fn decompose(map: &Map, target_link_m: f64) -> Result<Map, GraphError> {
    let mut builder = MapBuilder::new(map.name.clone(), map.width_m, map.height_m);
    for node in map.nodes() {
        builder.node(node.id, node.position)?;
    }
    let mut next_id = map.nodes().iter().map(|n| n.id.0).max().unwrap_or(0) + 1;
    for link in map.links() {
        let (a, b) = (map.node(link.a), map.node(link.b));
        let splits = target_link_m > 0.0 && link.length_m > 2.0 * target_link_m;
        if !splits {
            builder.link(a.id, b.id)?;
            continue;
        }
        let parts = ((link.length_m / target_link_m).round() as u32).max(2);
        let mut previous = a.id;
        for i in 1..parts {
            let t = f64::from(i) / f64::from(parts);
            let id = NodeId(next_id);
            next_id += 1;
            let p = crate::geometry::Point::new(
                a.position.x_m + t * (b.position.x_m - a.position.x_m),
                a.position.y_m + t * (b.position.y_m - a.position.y_m),
            );
            builder.node(id, p)?;
            builder.link(previous, id)?;
            previous = id;
        }
        builder.link(previous, b.id)?;
    }
    for (station, node) in map.stations() {
        builder.station(*station, map.id(*node))?;
    }
    builder.build()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::parse_map;
    use std::path::Path;

    #[test]
    fn splits_only_links_longer_than_twice_the_target() {
        let text = r#"<map name="d" width_m="1" height_m="1">
  <node id="1" x="0" y="0"/><node id="2" x="0.29" y="0"/><node id="3" x="0.29" y="0.62"/>
  <link from="1" to="2"/><link from="2" to="3"/>
</map>"#;
        let map = parse_map(text, Path::new("d.xml")).unwrap();
        let out = decompose(&map, 0.15).unwrap();
        // 0.29 m stays whole (thesis: only links above 30 cm are divided); 0.62 m -> 4 x 0.155 m.
        assert_eq!(out.node_count(), 3 + 3);
        assert_eq!(out.links().len(), 1 + 4);
        for link in &out.links()[1..] {
            assert!((link.length_m - 0.155).abs() < 1e-9, "{}", link.length_m);
        }
        assert_eq!(out.id(out.links()[1].b), NodeId(4));
    }
}
