//! The validated graph. Nodes live in a dense vector (`NodeIdx`) so that the planner can index
//! per-node tables directly; the file's ids (`NodeId`) are kept for display and output.

use crate::geometry::{Heading, Point};
use std::collections::BTreeMap;
use std::fmt;

/// A node id as written in the map file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeId(pub u32);

/// A station number as written in the map and mission files (1..N).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StationId(pub u32);

/// A dense index into `Map::nodes`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeIdx(pub u32);

impl NodeIdx {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl fmt::Display for StationId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub id: NodeId,
    pub position: Point,
}

/// An undirected link between two nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub a: NodeIdx,
    pub b: NodeIdx,
    pub length_m: f64,
}

/// Why a set of nodes, links and stations is not a usable map. The file layer adds file and line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GraphError {
    #[error("duplicate node id {0}")]
    DuplicateNode(NodeId),
    #[error("link refers to unknown node {0}")]
    UnknownLinkNode(NodeId),
    #[error("link from node {0} to itself")]
    SelfLoop(NodeId),
    #[error("duplicate link between nodes {0} and {1}")]
    DuplicateLink(NodeId, NodeId),
    #[error("links {0}-{1} and {0}-{2} leave node {0} in the same 45-degree direction, so a heading cannot tell them apart")]
    AmbiguousDirection(NodeId, NodeId, NodeId),
    #[error("link between nodes {0} and {1} has zero length")]
    ZeroLength(NodeId, NodeId),
    #[error("duplicate station id {0}")]
    DuplicateStation(StationId),
    #[error("station {0} is on unknown node {1}")]
    UnknownStationNode(StationId, NodeId),
    #[error("stations {0} and {1} are both on node {2}")]
    SharedStationNode(StationId, StationId, NodeId),
    #[error("the map has no nodes")]
    Empty,
    #[error("graph not connected: node {0} cannot be reached from node {1}")]
    NotConnected(NodeId, NodeId),
    #[error(
        "stations must be numbered 1..N without gaps: station {0} is missing (highest is {1})"
    )]
    StationNumbering(StationId, StationId),
}

/// Collects nodes, links and stations and validates them into a `Map`.
#[derive(Default)]
pub struct MapBuilder {
    name: String,
    width_m: f64,
    height_m: f64,
    nodes: Vec<Node>,
    index_of: BTreeMap<NodeId, NodeIdx>,
    links: Vec<Link>,
    /// Per node: its neighbours so far, so that each link is checked in O(degree).
    adjacent: Vec<Vec<NodeIdx>>,
    stations: BTreeMap<StationId, NodeIdx>,
}

impl MapBuilder {
    pub fn new(name: impl Into<String>, width_m: f64, height_m: f64) -> Self {
        Self {
            name: name.into(),
            width_m,
            height_m,
            ..Self::default()
        }
    }

    pub fn node(&mut self, id: NodeId, position: Point) -> Result<NodeIdx, GraphError> {
        if self.index_of.contains_key(&id) {
            return Err(GraphError::DuplicateNode(id));
        }
        let idx = NodeIdx(self.nodes.len() as u32);
        self.nodes.push(Node { id, position });
        self.adjacent.push(Vec::new());
        self.index_of.insert(id, idx);
        Ok(idx)
    }

    pub fn link(&mut self, from: NodeId, to: NodeId) -> Result<(), GraphError> {
        let a = *self
            .index_of
            .get(&from)
            .ok_or(GraphError::UnknownLinkNode(from))?;
        let b = *self
            .index_of
            .get(&to)
            .ok_or(GraphError::UnknownLinkNode(to))?;
        if a == b {
            return Err(GraphError::SelfLoop(from));
        }
        if self.adjacent[a.index()].contains(&b) {
            return Err(GraphError::DuplicateLink(from, to));
        }
        let pa = self.nodes[a.index()].position;
        let pb = self.nodes[b.index()].position;
        let length_m = pa.distance_m(pb);
        if length_m <= f64::EPSILON {
            return Err(GraphError::ZeroLength(from, to));
        }
        // The planner moves along a link only when the robot's heading equals the link's
        // direction rounded to 45 degrees (thesis 3.4.2), so two links of one node must differ.
        for (near, far) in [(a, b), (b, a)] {
            let dir = self.direction(near, far);
            if let Some(&other) = self.adjacent[near.index()]
                .iter()
                .find(|&&o| self.direction(near, o) == dir)
            {
                let id = |i: NodeIdx| self.nodes[i.index()].id;
                return Err(GraphError::AmbiguousDirection(id(near), id(other), id(far)));
            }
        }
        self.adjacent[a.index()].push(b);
        self.adjacent[b.index()].push(a);
        self.links.push(Link { a, b, length_m });
        Ok(())
    }

    pub fn station(&mut self, id: StationId, node: NodeId) -> Result<(), GraphError> {
        let idx = *self
            .index_of
            .get(&node)
            .ok_or(GraphError::UnknownStationNode(id, node))?;
        if self.stations.contains_key(&id) {
            return Err(GraphError::DuplicateStation(id));
        }
        if let Some((&other, _)) = self.stations.iter().find(|(_, &n)| n == idx) {
            return Err(GraphError::SharedStationNode(other, id, node));
        }
        self.stations.insert(id, idx);
        Ok(())
    }

    fn direction(&self, from: NodeIdx, to: NodeIdx) -> Heading {
        Heading::between(
            self.nodes[from.index()].position,
            self.nodes[to.index()].position,
        )
    }

    pub fn build(self) -> Result<Map, GraphError> {
        if self.nodes.is_empty() {
            return Err(GraphError::Empty);
        }
        // Stations are numbered 1..N (thesis Fig. 4.3; mission files refer to them by number).
        if let Some(missing) = (1..=self.stations.len() as u32)
            .map(StationId)
            .find(|s| !self.stations.contains_key(s))
        {
            let highest = self.stations.keys().next_back().copied().unwrap_or(missing);
            return Err(GraphError::StationNumbering(missing, highest));
        }
        let n = self.nodes.len();
        let mut neighbours = vec![Vec::new(); n];
        for (li, l) in self.links.iter().enumerate() {
            neighbours[l.a.index()].push((l.b, li));
            neighbours[l.b.index()].push((l.a, li));
        }
        for list in &mut neighbours {
            list.sort_by_key(|&(node, _)| self.nodes[node.index()].id);
        }
        let mut move_target = vec![None; n * Heading::COUNT];
        for (i, list) in neighbours.iter().enumerate() {
            for &(to, _) in list {
                let dir = self.direction(NodeIdx(i as u32), to);
                move_target[i * Heading::COUNT + dir.index()] = Some(to);
            }
        }
        let map = Map {
            name: self.name,
            width_m: self.width_m,
            height_m: self.height_m,
            nodes: self.nodes,
            index_of: self.index_of,
            links: self.links,
            neighbours,
            move_target,
            stations: self.stations,
        };
        map.check_connected()?;
        Ok(map)
    }
}

/// A validated shop-floor graph: unique ids, no self-loops or duplicate links, connected, and
/// at most one link per node in each 45-degree direction.
#[derive(Clone, Debug)]
pub struct Map {
    pub name: String,
    pub width_m: f64,
    pub height_m: f64,
    nodes: Vec<Node>,
    index_of: BTreeMap<NodeId, NodeIdx>,
    links: Vec<Link>,
    /// Per node: (neighbour, link index), sorted by the neighbour's id.
    neighbours: Vec<Vec<(NodeIdx, usize)>>,
    /// Per (node, heading): the node reached by one move step, if any.
    move_target: Vec<Option<NodeIdx>>,
    stations: BTreeMap<StationId, NodeIdx>,
}

impl Map {
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    pub fn node(&self, idx: NodeIdx) -> &Node {
        &self.nodes[idx.index()]
    }

    pub fn id(&self, idx: NodeIdx) -> NodeId {
        self.nodes[idx.index()].id
    }

    pub fn position(&self, idx: NodeIdx) -> Point {
        self.nodes[idx.index()].position
    }

    pub fn index_of(&self, id: NodeId) -> Option<NodeIdx> {
        self.index_of.get(&id).copied()
    }

    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Neighbours of a node with the index of the link to each, sorted by neighbour id.
    pub fn neighbours(&self, idx: NodeIdx) -> impl Iterator<Item = (NodeIdx, &Link)> + '_ {
        self.neighbours[idx.index()]
            .iter()
            .map(move |&(n, li)| (n, &self.links[li]))
    }

    pub fn degree(&self, idx: NodeIdx) -> usize {
        self.neighbours[idx.index()].len()
    }

    /// The node reached by moving one link from `from` with heading `heading`, if a link leaves
    /// in that direction.
    pub fn move_target(&self, from: NodeIdx, heading: Heading) -> Option<NodeIdx> {
        self.move_target[from.index() * Heading::COUNT + heading.index()]
    }

    pub fn stations(&self) -> &BTreeMap<StationId, NodeIdx> {
        &self.stations
    }

    pub fn station_node(&self, id: StationId) -> Option<NodeIdx> {
        self.stations.get(&id).copied()
    }

    pub fn station_at(&self, idx: NodeIdx) -> Option<StationId> {
        self.stations
            .iter()
            .find_map(|(&s, &n)| (n == idx).then_some(s))
    }

    /// The smallest box holding every node: its lowest and highest corners.
    pub fn bounds(&self) -> (Point, Point) {
        let mut min = Point::new(f64::INFINITY, f64::INFINITY);
        let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for node in self.nodes() {
            let p = node.position;
            min = Point::new(min.x_m.min(p.x_m), min.y_m.min(p.y_m));
            max = Point::new(max.x_m.max(p.x_m), max.y_m.max(p.y_m));
        }
        (min, max)
    }

    /// The node whose position is nearest to `p` (ties: lowest index).
    pub fn nearest_node(&self, p: Point) -> NodeIdx {
        let mut best = (f64::INFINITY, NodeIdx(0));
        for (i, node) in self.nodes.iter().enumerate() {
            let d = node.position.distance_m(p);
            if d < best.0 {
                best = (d, NodeIdx(i as u32));
            }
        }
        best.1
    }

    /// Shortest path lengths in metres from `source` to every node (Dijkstra over links).
    pub fn distances_m(&self, source: NodeIdx) -> Vec<f64> {
        let mut dist = vec![f64::INFINITY; self.nodes.len()];
        let mut done = vec![false; self.nodes.len()];
        dist[source.index()] = 0.0;
        // Maps are small (hundreds of nodes); an O(n^2) Dijkstra keeps this dependency-free and
        // its tie-breaking (lowest index) obvious.
        for _ in 0..self.nodes.len() {
            let Some(u) = (0..self.nodes.len())
                .filter(|&i| !done[i] && dist[i].is_finite())
                .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
            else {
                break;
            };
            done[u] = true;
            for &(v, li) in &self.neighbours[u] {
                let nd = dist[u] + self.links[li].length_m;
                if nd < dist[v.index()] {
                    dist[v.index()] = nd;
                }
            }
        }
        dist
    }

    fn check_connected(&self) -> Result<(), GraphError> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![0usize];
        seen[0] = true;
        while let Some(u) = stack.pop() {
            for &(v, _) in &self.neighbours[u] {
                if !seen[v.index()] {
                    seen[v.index()] = true;
                    stack.push(v.index());
                }
            }
        }
        match seen.iter().position(|s| !s) {
            Some(i) => Err(GraphError::NotConnected(self.nodes[i].id, self.nodes[0].id)),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> MapBuilder {
        let mut b = MapBuilder::new("t", 1.0, 1.0);
        for (id, x, y) in [(1, 0.0, 0.0), (2, 0.2, 0.0), (3, 0.2, 0.2), (4, 0.0, 0.2)] {
            b.node(NodeId(id), Point::new(x, y)).unwrap();
        }
        for (a, c) in [(1, 2), (2, 3), (3, 4), (4, 1)] {
            b.link(NodeId(a), NodeId(c)).unwrap();
        }
        b
    }

    #[test]
    fn move_targets_follow_link_directions() {
        let map = square().build().unwrap();
        let n1 = map.index_of(NodeId(1)).unwrap();
        let east = Heading::from_degrees(0.0).unwrap();
        let south = Heading::from_degrees(-90.0).unwrap();
        assert_eq!(
            map.move_target(n1, east).map(|n| map.id(n)),
            Some(NodeId(2))
        );
        assert_eq!(
            map.move_target(n1, south).map(|n| map.id(n)),
            Some(NodeId(4))
        );
        assert_eq!(map.move_target(n1, east.reversed()), None);
        assert!((map.links()[0].length_m - 0.2).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_graphs() {
        let mut b = square();
        assert_eq!(
            b.link(NodeId(1), NodeId(1)),
            Err(GraphError::SelfLoop(NodeId(1)))
        );
        assert_eq!(
            b.link(NodeId(2), NodeId(1)),
            Err(GraphError::DuplicateLink(NodeId(2), NodeId(1)))
        );
        assert_eq!(
            b.link(NodeId(1), NodeId(9)),
            Err(GraphError::UnknownLinkNode(NodeId(9)))
        );
        assert_eq!(
            b.node(NodeId(1), Point::new(0.5, 0.5)),
            Err(GraphError::DuplicateNode(NodeId(1)))
        );
        b.node(NodeId(5), Point::new(0.4, 0.0)).unwrap();
        assert_eq!(
            b.link(NodeId(1), NodeId(5)),
            Err(GraphError::AmbiguousDirection(
                NodeId(1),
                NodeId(2),
                NodeId(5)
            ))
        );
        b.station(StationId(1), NodeId(1)).unwrap();
        assert_eq!(
            b.station(StationId(1), NodeId(2)),
            Err(GraphError::DuplicateStation(StationId(1)))
        );
        assert_eq!(
            b.station(StationId(2), NodeId(1)),
            Err(GraphError::SharedStationNode(
                StationId(1),
                StationId(2),
                NodeId(1)
            ))
        );
        assert_eq!(
            b.station(StationId(3), NodeId(7)),
            Err(GraphError::UnknownStationNode(StationId(3), NodeId(7)))
        );
        assert_eq!(
            b.build().unwrap_err(),
            GraphError::NotConnected(NodeId(5), NodeId(1))
        );
    }

    #[test]
    fn distances_follow_links() {
        let map = square().build().unwrap();
        let d = map.distances_m(map.index_of(NodeId(1)).unwrap());
        let n3 = map.index_of(NodeId(3)).unwrap();
        assert!((d[n3.index()] - 0.4).abs() < 1e-12);
    }
}
