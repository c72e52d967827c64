//! Node association (thesis 4.2.3, Fig. 4.11): a node stands for a circular area, so a robot
//! belongs to the node it is nearest to and switches to the next node at the middle of a link.

use crate::geometry::Point;
use crate::map::{Map, NodeIdx};

/// The node a robot at `position` belongs to. With the node it belonged to before, only that
/// node and its neighbours are candidates, so a robot on a link switches exactly at the link's
/// middle and a robot passing close to an unrelated node never jumps to it; a robot farther than
/// `max_jump_m` from all of them (relocated by hand, or a fresh start) is placed globally.
pub fn associate(
    map: &Map,
    position: Point,
    previous: Option<NodeIdx>,
    max_jump_m: f64,
) -> NodeIdx {
    if let Some(prev) = previous.filter(|p| p.index() < map.node_count()) {
        let candidates = std::iter::once(prev).chain(map.neighbours(prev).map(|(n, _)| n));
        let mut best = (map.position(prev).distance_m(position), prev);
        for n in candidates {
            let d = map.position(n).distance_m(position);
            // Ties keep the previous node, so a robot exactly at the middle does not flicker.
            if d < best.0 {
                best = (d, n);
            }
        }
        if best.0 <= max_jump_m {
            return best.1;
        }
    }
    map.nearest_node(position)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{MapBuilder, NodeId};

    /// 1 - 2 - 3 in a row, 0.2 m apart, and node 4 just below the middle of link 1-2 but
    /// reached only round by 5 and 3, so a robot on link 1-2 passes close to it.
    fn map() -> Map {
        let mut b = MapBuilder::new("t", 1.0, 1.0);
        for (id, x, y) in [
            (1, 0.0, 0.0),
            (2, 0.2, 0.0),
            (3, 0.4, 0.0),
            (4, 0.1, 0.06),
            (5, 0.1, 0.26),
        ] {
            b.node(NodeId(id), Point::new(x, y)).unwrap();
        }
        for (a, c) in [(1, 2), (2, 3), (4, 5), (5, 3)] {
            b.link(NodeId(a), NodeId(c)).unwrap();
        }
        b.build().unwrap()
    }

    fn id(map: &Map, n: NodeIdx) -> u32 {
        map.id(n).0
    }

    #[test]
    fn switches_at_the_middle_of_the_link() {
        let map = map();
        let n1 = map.index_of(NodeId(1));
        assert_eq!(
            id(&map, associate(&map, Point::new(0.099, 0.0), n1, 0.3)),
            1
        );
        assert_eq!(
            id(&map, associate(&map, Point::new(0.101, 0.0), n1, 0.3)),
            2
        );
        // Exactly at the middle the robot keeps the node it had.
        assert_eq!(id(&map, associate(&map, Point::new(0.1, 0.0), n1, 0.3)), 1);
    }

    #[test]
    fn never_jumps_to_an_unlinked_node_it_passes() {
        let map = map();
        // At (0.09, 0.0) node 4 is nearer (0.061 m) than node 1 (0.09 m), but it is no
        // neighbour of node 1: the robot stays on node 1.
        let n1 = map.index_of(NodeId(1));
        assert_eq!(id(&map, associate(&map, Point::new(0.09, 0.0), n1, 0.3)), 1);
        // Without history the nearest node wins.
        assert_eq!(
            id(&map, associate(&map, Point::new(0.09, 0.0), None, 0.3)),
            4
        );
    }

    #[test]
    fn far_jumps_fall_back_to_the_nearest_node() {
        let map = map();
        let n1 = map.index_of(NodeId(1));
        assert_eq!(
            id(&map, associate(&map, Point::new(0.4, 0.01), n1, 0.15)),
            3
        );
    }
}
