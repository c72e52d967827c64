//! Seeded fault injection on the simulated floor: communication dead spots ("induced faults",
//! thesis 4.2, Figs. 4.7, 4.13, 5.2, 5.6) and packet faults outside them. The fault file is
//! parsed by [`file`]; [`FaultInjector`] answers "is this point in an active zone now?"; the
//! seeded transport [`PacketShim`] loses, delays and duplicates packets (the kernel gives the
//! simulator no netem, so it brings its own).
//!
//! Zone geometry. A `nodes` zone is the union of its nodes' circular areas (thesis Fig. 4.11: a
//! node stands for a circular area, and a robot switches node at the middle of a link). A point
//! is inside it when its nearest map node (Euclidean; ties broken by the lowest node index) is
//! one of the zone's nodes *and* the point lies within that node's circle, whose radius is half
//! the node's longest link. So a robot leaving a zone node is out once it passes the middle of
//! the link, and a point off the graph that is far from every node is in no zone. A `polygon`
//! zone is the area inside a polygon in map metres by the even-odd rule.
//!
//! Activity. A persistent zone is always active. A sporadic zone is active inside its windows
//! `[start, end)`, or, with means, in alternating exponential off and on periods (starting off)
//! drawn from a ChaCha8 stream of the run's seed and the zone's index. Activity is a function of
//! time alone: asking about an earlier time gives the same answer as asking in order.

mod activity;
pub mod file;
mod shim;

use crate::geometry::Point;
use crate::map::{Map, NodeIdx};
use activity::Schedule;

pub use file::{load_faults, parse_faults, FaultFileError};
pub use shim::PacketShim;

/// Every fault of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaultSet {
    /// Zones in file order; the first active zone containing a point is the one reported.
    pub zones: Vec<FaultZone>,
    /// Packet faults outside zones.
    pub packets: PacketFaults,
    /// Times the central stops and resumes from its journal, in order of `at_s`.
    pub central_restarts: Vec<CentralRestart>,
    /// From this time on no zone of the set is active, persistent ones included (packet
    /// faults stay): the campaign's liveness phase, in which every robot must finish.
    pub heal_at_s: Option<f64>,
}

/// The central process killed at `at_s` and back `down_s` later, resumed from the journal it
/// wrote last (every `central::journal::JOURNAL_EVERY_S`), as `agv central` after a crash:
/// what it learned since that journal is lost, and while it is down nobody is heard or sent
/// a list, so every robot's link watch counts missed cycles (thesis 3.4.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentralRestart {
    pub at_s: f64,
    pub down_s: f64,
}

impl CentralRestart {
    /// A process manager (systemd) starts a crashed `agv central` again in about this long.
    pub const DEFAULT_DOWN_S: f64 = 2.0;
    /// Longer and every robot would long have planned its own Recovery Mode: that is a
    /// whole-floor fault, not a restart.
    pub const MAX_DOWN_S: f64 = 60.0;
}

impl FaultSet {
    /// One zone covering a whole map, always active: the central hears nobody.
    pub fn whole_floor(map: &Map) -> Self {
        let margin_m = 1.0;
        let (w, h) = (map.width_m + margin_m, map.height_m + margin_m);
        Self {
            zones: vec![FaultZone {
                name: "whole floor".into(),
                kind: ZoneKind::Persistent,
                area: ZoneArea::Polygon(vec![
                    Point::new(-margin_m, -margin_m),
                    Point::new(w, -margin_m),
                    Point::new(w, h),
                    Point::new(-margin_m, h),
                ]),
                activity: Activity::Always,
            }],
            packets: PacketFaults::default(),
            central_restarts: Vec::new(),
            heal_at_s: None,
        }
    }
}

/// One communication dead spot.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultZone {
    pub name: String,
    pub kind: ZoneKind,
    pub area: ZoneArea,
    pub activity: Activity,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZoneKind {
    Persistent,
    Sporadic,
}

/// Where a zone is.
#[derive(Clone, Debug, PartialEq)]
pub enum ZoneArea {
    /// The circular areas of these nodes (see the module doc); never empty.
    Nodes(Vec<NodeIdx>),
    /// A polygon in map metres, at least 3 finite points.
    Polygon(Vec<Point>),
}

/// When a zone is active.
#[derive(Clone, Debug, PartialEq)]
pub enum Activity {
    /// Persistent zones.
    Always,
    /// Active for t in `[start_s, end_s)` of any window; each window has `0 <= start < end`.
    Windows(Vec<(f64, f64)>),
    /// Seeded alternating off/on periods with these exponential means (both > 0), starting off.
    Random { mean_on_s: f64, mean_off_s: f64 },
    /// Active for `period_s`, then inactive for `period_s`, and so on, from `start_s` on (a
    /// sporadic zone the operator injects at run time; `period_s` > 0).
    Periodic { start_s: f64, period_s: f64 },
}

/// Faults of every packet outside zones, either direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PacketFaults {
    /// Probability that a packet is lost, 0..=1.
    pub loss: f64,
    /// Fixed latency of every delivered packet, 0..=5 s.
    pub delay_s: f64,
    /// Probability that a delivered packet is delivered twice, 0..=1.
    pub duplicate: f64,
}

impl PacketFaults {
    pub const MAX_DELAY_S: f64 = 5.0;
}

/// A zone's area, prepared for cheap queries.
#[derive(Clone, Debug)]
enum Shape {
    /// Per map node: whether it is one of the zone's nodes.
    Nodes(Vec<bool>),
    Polygon(Vec<Point>),
}

#[derive(Clone, Debug)]
struct PreparedZone {
    shape: Shape,
    /// A box around the whole area: points outside it skip the exact test.
    min: Point,
    max: Point,
    schedule: Schedule,
    /// Cleared by the operator (`FaultInjector::clear_zone`): never active again.
    cleared: bool,
}

/// Which zone, if any, is active at a point and time; deterministic per seed.
#[derive(Clone, Debug)]
pub struct FaultInjector {
    zones: Vec<PreparedZone>,
    /// Map node positions, by index.
    positions: Vec<Point>,
    /// Per map node: the radius of its circular area, half its longest link.
    radii_m: Vec<f64>,
    /// The fault set's zones (the first this many) are all inactive from this time on.
    heal_at_s: f64,
    healing_zones: usize,
}

/// Zone `z`'s activity stream is `ZONE_STREAM | z`, disjoint from the noise streams.
const ZONE_STREAM: u64 = 3 << 32;

impl FaultInjector {
    pub fn new(faults: &FaultSet, map: &Map, seed: u64) -> Self {
        let positions: Vec<Point> = map.nodes().iter().map(|n| n.position).collect();
        let mut radii_m = vec![0.0_f64; positions.len()];
        for link in map.links() {
            for end in [link.a, link.b] {
                radii_m[end.index()] = radii_m[end.index()].max(link.length_m / 2.0);
            }
        }
        let zones = faults
            .zones
            .iter()
            .enumerate()
            .map(|(z, zone)| prepare_zone(zone, z, &positions, &radii_m, seed))
            .collect();
        Self {
            zones,
            positions,
            radii_m,
            heal_at_s: faults.heal_at_s.unwrap_or(f64::INFINITY),
            healing_zones: faults.zones.len(),
        }
    }

    /// The first zone (in file order) that is active at `t_s` and contains `p`.
    pub fn active_zone_at(&mut self, p: Point, t_s: f64) -> Option<usize> {
        // The nearest node is found at most once per query, and only if some box holds `p`.
        let mut nearest = None;
        for (z, zone) in self.zones.iter_mut().enumerate() {
            if zone.cleared
                || p.x_m < zone.min.x_m
                || p.x_m > zone.max.x_m
                || p.y_m < zone.min.y_m
                || p.y_m > zone.max.y_m
            {
                continue;
            }
            let inside = match &zone.shape {
                Shape::Nodes(member) => {
                    let n = *nearest.get_or_insert_with(|| nearest_index(&self.positions, p));
                    member[n] && self.positions[n].distance_m(p) <= self.radii_m[n]
                }
                Shape::Polygon(corners) => in_polygon(corners, p),
            };
            let healed = z < self.healing_zones && t_s >= self.heal_at_s;
            if inside && !healed && zone.schedule.is_active(t_s) {
                return Some(z);
            }
        }
        None
    }

    /// Prepares one more zone, after those it has (an operator's zone injected at run time);
    /// `z` is its index in the fault set, which names its activity stream.
    pub fn push_zone(&mut self, zone: &FaultZone, seed: u64) {
        let z = self.zones.len();
        self.zones
            .push(prepare_zone(zone, z, &self.positions, &self.radii_m, seed));
    }

    /// Keeps only the first `count` zones (drops the operator's zones again).
    pub fn truncate_zones(&mut self, count: usize) {
        self.zones.truncate(count);
    }

    /// Zone `z` is never active again (its index stays, so the others keep theirs); false
    /// for an unknown zone.
    pub fn clear_zone(&mut self, z: usize) -> bool {
        match self.zones.get_mut(z) {
            Some(zone) => {
                zone.cleared = true;
                true
            }
            None => false,
        }
    }

    pub fn is_cleared(&self, z: usize) -> bool {
        self.zones.get(z).is_some_and(|zone| zone.cleared)
    }

    /// Whether zone `z` is active at `t_s` (false for an unknown zone).
    pub fn is_active(&mut self, z: usize, t_s: f64) -> bool {
        let healed = z < self.healing_zones && t_s >= self.heal_at_s;
        !healed
            && self
                .zones
                .get_mut(z)
                .is_some_and(|zone| !zone.cleared && zone.schedule.is_active(t_s))
    }
}

/// Zone `z` of a fault set, prepared for queries.
fn prepare_zone(
    zone: &FaultZone,
    z: usize,
    positions: &[Point],
    radii_m: &[f64],
    seed: u64,
) -> PreparedZone {
    let (shape, points): (Shape, Vec<(Point, f64)>) = match &zone.area {
        ZoneArea::Nodes(nodes) => {
            let mut member = vec![false; positions.len()];
            for n in nodes {
                member[n.index()] = true;
            }
            let circles = nodes
                .iter()
                .map(|n| (positions[n.index()], radii_m[n.index()]))
                .collect();
            (Shape::Nodes(member), circles)
        }
        ZoneArea::Polygon(corners) => (
            Shape::Polygon(corners.clone()),
            corners.iter().map(|&p| (p, 0.0)).collect(),
        ),
    };
    let (min, max) = bounding_box(&points);
    PreparedZone {
        shape,
        min,
        max,
        schedule: Schedule::new(&zone.activity, seed, ZONE_STREAM | z as u64),
        cleared: false,
    }
}

/// The smallest box around circles `(centre, radius)`.
fn bounding_box(circles: &[(Point, f64)]) -> (Point, Point) {
    let mut min = Point::new(f64::INFINITY, f64::INFINITY);
    let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for &(c, r) in circles {
        min = Point::new(min.x_m.min(c.x_m - r), min.y_m.min(c.y_m - r));
        max = Point::new(max.x_m.max(c.x_m + r), max.y_m.max(c.y_m + r));
    }
    (min, max)
}

/// The index of the position nearest to `p`, ties to the lowest index (as `Map::nearest_node`).
fn nearest_index(positions: &[Point], p: Point) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (i, q) in positions.iter().enumerate() {
        let d = q.distance_m(p);
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}

/// Point in polygon by the even-odd rule: a ray to +X crosses the boundary an odd number of
/// times.
fn in_polygon(corners: &[Point], p: Point) -> bool {
    let mut inside = false;
    let mut j = corners.len().wrapping_sub(1);
    for (i, a) in corners.iter().enumerate() {
        let b = corners[j];
        if (a.y_m > p.y_m) != (b.y_m > p.y_m) {
            let x_cross = a.x_m + (p.y_m - a.y_m) * (b.x_m - a.x_m) / (b.y_m - a.y_m);
            if p.x_m < x_cross {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{MapBuilder, NodeId};

    /// 1 (0,0) - 2 (0.2,0) - 3 (0.6,0): node 2's circle has radius 0.2 (half its 0.4 m link),
    /// node 1's 0.1.
    fn line() -> Map {
        let mut b = MapBuilder::new("line", 1.0, 1.0);
        for (id, x) in [(1, 0.0), (2, 0.2), (3, 0.6)] {
            b.node(NodeId(id), Point::new(x, 0.0)).unwrap();
        }
        b.link(NodeId(1), NodeId(2)).unwrap();
        b.link(NodeId(2), NodeId(3)).unwrap();
        b.build().unwrap()
    }

    fn zone(area: ZoneArea, activity: Activity) -> FaultZone {
        FaultZone {
            name: "z".into(),
            kind: ZoneKind::Sporadic,
            area,
            activity,
        }
    }

    fn injector(zones: Vec<FaultZone>, seed: u64) -> FaultInjector {
        let set = FaultSet {
            zones,
            ..FaultSet::default()
        };
        FaultInjector::new(&set, &line(), seed)
    }

    #[test]
    fn a_node_zone_ends_at_the_middle_of_each_link() {
        let mut inj = injector(
            vec![zone(ZoneArea::Nodes(vec![NodeIdx(1)]), Activity::Always)],
            1,
        );
        let at =
            |inj: &mut FaultInjector, x: f64, y: f64| inj.active_zone_at(Point::new(x, y), 0.0);
        assert_eq!(at(&mut inj, 0.2, 0.0), Some(0), "at the node");
        assert_eq!(at(&mut inj, 0.11, 0.0), Some(0), "before the middle of 1-2");
        assert_eq!(at(&mut inj, 0.09, 0.0), None, "past the middle of 1-2");
        assert_eq!(at(&mut inj, 0.39, 0.0), Some(0), "before the middle of 2-3");
        assert_eq!(at(&mut inj, 0.41, 0.0), None, "past the middle of 2-3");
        // Off the graph: nearest node is 2, but outside its 0.2 m circle.
        assert_eq!(at(&mut inj, 0.2, 0.19), Some(0));
        assert_eq!(at(&mut inj, 0.2, 0.21), None);
    }

    #[test]
    fn a_polygon_zone_uses_the_even_odd_rule() {
        // A square with a square notch cut in from the right (a C shape).
        let c = vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 0.3),
            Point::new(0.4, 0.3),
            Point::new(0.4, 0.7),
            Point::new(1.0, 0.7),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ];
        let mut inj = injector(vec![zone(ZoneArea::Polygon(c), Activity::Always)], 1);
        for (x, y, want) in [
            (0.2, 0.5, true),
            (0.8, 0.1, true),
            (0.8, 0.5, false),
            (1.2, 0.5, false),
            (-0.1, 0.5, false),
        ] {
            assert_eq!(
                inj.active_zone_at(Point::new(x, y), 0.0).is_some(),
                want,
                "({x}, {y})"
            );
        }
    }

    #[test]
    fn the_first_active_zone_wins() {
        let nodes = ZoneArea::Nodes(vec![NodeIdx(0), NodeIdx(1)]);
        let mut inj = injector(
            vec![
                zone(nodes.clone(), Activity::Windows(vec![(1.0, 2.0)])),
                zone(nodes, Activity::Always),
            ],
            1,
        );
        let p = Point::new(0.0, 0.0);
        assert_eq!(inj.active_zone_at(p, 0.5), Some(1));
        assert_eq!(inj.active_zone_at(p, 1.5), Some(0));
    }

    #[test]
    fn every_zone_of_the_set_heals_at_its_heal_time_but_an_injected_one_stays() {
        let set = FaultSet {
            zones: vec![zone(ZoneArea::Nodes(vec![NodeIdx(1)]), Activity::Always)],
            heal_at_s: Some(100.0),
            ..FaultSet::default()
        };
        let mut inj = FaultInjector::new(&set, &line(), 1);
        let p = Point::new(0.2, 0.0);
        assert_eq!(inj.active_zone_at(p, 99.9), Some(0));
        assert!(inj.is_active(0, 99.9));
        assert_eq!(inj.active_zone_at(p, 100.0), None, "healed");
        assert!(!inj.is_active(0, 100.0));
        inj.push_zone(
            &zone(ZoneArea::Nodes(vec![NodeIdx(1)]), Activity::Always),
            1,
        );
        assert_eq!(inj.active_zone_at(p, 150.0), Some(1), "the operator's zone");
        assert!(inj.is_active(1, 150.0));
    }

    #[test]
    fn windows_are_half_open() {
        let mut inj = injector(
            vec![zone(
                ZoneArea::Nodes(vec![NodeIdx(0)]),
                Activity::Windows(vec![(5.0, 40.0), (80.0, 120.0)]),
            )],
            1,
        );
        let p = Point::new(0.0, 0.0);
        for (t, want) in [
            (0.0, false),
            (4.99, false),
            (5.0, true),
            (39.99, true),
            (40.0, false),
            (80.0, true),
            (119.99, true),
            (120.0, false),
            (1e9, false),
        ] {
            assert_eq!(inj.active_zone_at(p, t).is_some(), want, "t = {t}");
            assert_eq!(inj.is_active(0, t), want, "t = {t}");
        }
    }

    /// One random zone on node 0, on for 20 s and off for 60 s on average.
    fn random_injector(seed: u64) -> FaultInjector {
        injector(
            vec![zone(
                ZoneArea::Nodes(vec![NodeIdx(0)]),
                Activity::Random {
                    mean_on_s: 20.0,
                    mean_off_s: 60.0,
                },
            )],
            seed,
        )
    }

    fn random_trace(seed: u64, times: impl Iterator<Item = f64>) -> Vec<bool> {
        let mut inj = random_injector(seed);
        times.map(|t| inj.is_active(0, t)).collect()
    }

    #[test]
    fn random_activity_is_a_function_of_seed_and_time() {
        let times = (0..20_000).map(|i| f64::from(i) * 0.5);
        let a = random_trace(9, times.clone());
        assert_eq!(a, random_trace(9, times.clone()));
        assert_ne!(a, random_trace(10, times));
        assert!(!a[0], "starts off");
        // Backwards gives the same answers as forwards.
        let mut back = random_trace(9, (0..20_000).rev().map(|i| f64::from(i) * 0.5));
        back.reverse();
        assert_eq!(a, back);
    }

    #[test]
    fn random_activity_matches_the_means_over_a_long_time() {
        // 200 000 s is about 2 500 on/off cycles: the on fraction is 20 / 80 within a few %.
        let mut inj = random_injector(3);
        // Sampled every 0.25 s, so few periods are too short to be seen.
        let samples = 800_000;
        let mut on = 0u32;
        let mut switches = 0u32;
        let mut last = false;
        for i in 0..samples {
            let active = inj.is_active(0, f64::from(i) * 0.25);
            on += u32::from(active);
            switches += u32::from(active != last);
            last = active;
        }
        let fraction = f64::from(on) / f64::from(samples);
        assert!((fraction - 0.25).abs() < 0.03, "on {fraction}");
        let cycles = f64::from(switches) / 2.0;
        assert!((cycles / 2500.0 - 1.0).abs() < 0.1, "{cycles} cycles");
    }
}
