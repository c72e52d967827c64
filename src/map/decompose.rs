//! The Map Decomposition Module (thesis 3.2.2): links longer than twice the target length are
//! split into equal sub-links close to the target; shorter links stay whole, which is why the
//! thesis floor has links from 15.6 cm to 25.15 cm.

use super::graph::{GraphError, Map, MapBuilder, NodeId};

/// Targets below a centimetre are typos (the thesis floor uses 15 cm for 11 cm robots).
pub const MIN_TARGET_LINK_M: f64 = 0.01;
/// A bound on the nodes one decomposition may add, so a typo cannot make it run for ever.
pub const MAX_NEW_NODES: usize = 100_000;

#[derive(Debug, thiserror::Error)]
pub enum DecomposeError {
    #[error("target link length {0} m is below the {MIN_TARGET_LINK_M} m minimum")]
    TargetTooShort(f64),
    #[error("decomposition would add about {0} nodes, more than the {MAX_NEW_NODES} allowed")]
    TooManyNodes(u64),
    #[error("node ids run out above 4294967295")]
    IdsExhausted,
    #[error(transparent)]
    Graph(#[from] GraphError),
}

/// Splits every link longer than `2 x target_link_m` into `round(length / target)` equal parts.
/// New nodes take ids above the map's largest, in link order, so the output is deterministic.
pub fn decompose(map: &Map, target_link_m: f64) -> Result<Map, DecomposeError> {
    if !(MIN_TARGET_LINK_M..=f64::MAX).contains(&target_link_m) {
        return Err(DecomposeError::TargetTooShort(target_link_m));
    }
    let new_nodes: f64 = map
        .links()
        .iter()
        .filter(|l| l.length_m > 2.0 * target_link_m)
        .map(|l| (l.length_m / target_link_m).round())
        .sum();
    if new_nodes > MAX_NEW_NODES as f64 {
        return Err(DecomposeError::TooManyNodes(new_nodes as u64));
    }
    let mut builder = MapBuilder::new(map.name.clone(), map.width_m, map.height_m);
    for node in map.nodes() {
        builder.node(node.id, node.position)?;
    }
    let highest = map.nodes().iter().map(|n| n.id.0).max().unwrap_or(0);
    let mut next_id = highest.checked_add(1).ok_or(DecomposeError::IdsExhausted)?;
    for link in map.links() {
        let (a, b) = (map.node(link.a), map.node(link.b));
        if link.length_m <= 2.0 * target_link_m {
            builder.link(a.id, b.id)?;
            continue;
        }
        let parts = ((link.length_m / target_link_m).round() as u32).max(2);
        let mut previous = a.id;
        for i in 1..parts {
            let t = f64::from(i) / f64::from(parts);
            let id = NodeId(next_id);
            next_id = next_id.checked_add(1).ok_or(DecomposeError::IdsExhausted)?;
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
    Ok(builder.build()?)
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

    #[test]
    fn refuses_targets_that_would_never_finish_and_ids_that_overflow() {
        let long = r#"<map name="d" width_m="1" height_m="1">
  <node id="4294967295" x="0" y="0"/><node id="1" x="1000" y="0"/><link from="1" to="4294967295"/>
</map>"#;
        let map = parse_map(long, Path::new("d.xml")).unwrap();
        assert!(matches!(
            decompose(&map, 0.001),
            Err(DecomposeError::TargetTooShort(_))
        ));
        assert!(matches!(
            decompose(&map, 0.009),
            Err(DecomposeError::TargetTooShort(_))
        ));
        assert!(matches!(
            decompose(&map, 0.15),
            Err(DecomposeError::IdsExhausted)
        ));
        assert!(matches!(
            decompose(&map, f64::NAN),
            Err(DecomposeError::TargetTooShort(_))
        ));
        let huge = long.replace(r#"x="1000""#, r#"x="100000""#);
        let map = parse_map(&huge, Path::new("d.xml")).unwrap();
        assert!(matches!(
            decompose(&map, 0.5),
            Err(DecomposeError::TooManyNodes(200_000))
        ));
    }
}
