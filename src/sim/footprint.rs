//! Collision geometry of the simulated fleet: each robot is the 11 cm x 9 cm rectangle of
//! thesis 3.2.1 around its pose, two robots collide when their rectangles intersect (separating
//! axis theorem), and a [`ContactCounter`] turns per-tick overlaps into collision events, one
//! per contact however long it lasts.
//!
//! Touching counts as intersecting: a zero gap between two robots is reported as a contact,
//! because a supervisor that calls it safe would be wrong the moment anything moves. No
//! tolerance is added, so a gap within float rounding of zero may go either way.

use std::collections::BTreeSet;

use crate::geometry::{Point, Pose};

/// The corners of a `length_m` x `width_m` rectangle centred on `pose` with its long side along
/// the heading, in the order front-left, front-right, rear-right, rear-left ("left" as the robot
/// sees it). The map's Y axis points down, so forward is `(cos theta, -sin theta)` and the
/// robot's left is `(-sin theta, -cos theta)`.
pub fn footprint(pose: Pose, length_m: f64, width_m: f64) -> [Point; 4] {
    let (sin, cos) = pose.theta_rad.sin_cos();
    let (fx, fy) = (cos * length_m / 2.0, -sin * length_m / 2.0);
    let (lx, ly) = (-sin * width_m / 2.0, -cos * width_m / 2.0);
    let at = |along: f64, across: f64| {
        Point::new(
            pose.x_m + along * fx + across * lx,
            pose.y_m + along * fy + across * ly,
        )
    };
    [at(1.0, 1.0), at(1.0, -1.0), at(-1.0, -1.0), at(-1.0, 1.0)]
}

/// Whether two convex quadrilaterals (corners in order around the boundary) intersect or touch.
/// By the separating axis theorem two convex polygons are disjoint exactly when their
/// projections on the normal of some edge of either polygon do not overlap.
pub fn footprints_intersect(a: &[Point; 4], b: &[Point; 4]) -> bool {
    !(separated_along_edges_of(a, a, b) || separated_along_edges_of(b, a, b))
}

fn separated_along_edges_of(edges: &[Point; 4], a: &[Point; 4], b: &[Point; 4]) -> bool {
    (0..4).any(|i| {
        let from = edges[i];
        let to = edges[(i + 1) % 4];
        // The normal's length does not matter: both polygons are projected on the same axis.
        let axis = (from.y_m - to.y_m, to.x_m - from.x_m);
        let (a_min, a_max) = project(a, axis);
        let (b_min, b_max) = project(b, axis);
        a_max < b_min || b_max < a_min
    })
}

fn project(corners: &[Point; 4], axis: (f64, f64)) -> (f64, f64) {
    corners
        .iter()
        .map(|p| p.x_m * axis.0 + p.y_m * axis.1)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
            (lo.min(d), hi.max(d))
        })
}

/// Every intersecting pair `(i, j)` with `i < j`, in ascending order. Sort and sweep: the
/// footprints' bounding boxes in order of their left edges, each tested only against those
/// whose boxes overlap it along x and y, so a tick of a large fleet costs about its size, not
/// its square.
pub fn overlapping_pairs(footprints: &[[Point; 4]]) -> Vec<(usize, usize)> {
    let boxes: Vec<(f64, f64, f64, f64)> = footprints.iter().map(bounding_box).collect();
    let mut by_left: Vec<usize> = (0..footprints.len()).collect();
    by_left.sort_by(|&a, &b| boxes[a].0.total_cmp(&boxes[b].0).then(a.cmp(&b)));
    let mut pairs = Vec::new();
    for (at, &i) in by_left.iter().enumerate() {
        let (_, right, top, bottom) = boxes[i];
        for &j in &by_left[at + 1..] {
            let (left_j, _, top_j, bottom_j) = boxes[j];
            if left_j > right {
                break;
            }
            if top_j <= bottom
                && top <= bottom_j
                && footprints_intersect(&footprints[i], &footprints[j])
            {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// (left, right, top, bottom) of a footprint's corners.
fn bounding_box(corners: &[Point; 4]) -> (f64, f64, f64, f64) {
    corners.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(l, r, t, b), p| (l.min(p.x_m), r.max(p.x_m), t.min(p.y_m), b.max(p.y_m)),
    )
}

/// Counts collisions as contacts: a pair that stays in contact for many ticks is one
/// collision, and it counts again only after the robots have separated for at least one tick.
#[derive(Clone, Debug, Default)]
pub struct ContactCounter {
    /// Pairs `(i, j)`, `i < j`, in contact at the last update.
    touching: BTreeSet<(usize, usize)>,
    total: u64,
}

impl ContactCounter {
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes this tick's overlapping pairs (either order, duplicates and self-pairs ignored) and
    /// returns those that were not in contact at the previous tick, in ascending order.
    pub fn update(
        &mut self,
        overlapping_pairs: impl IntoIterator<Item = (usize, usize)>,
    ) -> Vec<(usize, usize)> {
        let now: BTreeSet<(usize, usize)> = overlapping_pairs
            .into_iter()
            .filter(|(i, j)| i != j)
            .map(|(i, j)| (i.min(j), i.max(j)))
            .collect();
        let started: Vec<(usize, usize)> = now.difference(&self.touching).copied().collect();
        self.total = self.total.saturating_add(started.len() as u64);
        self.touching = now;
        started
    }

    /// Pairs in contact at the last update, in ascending order.
    pub fn touching(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.touching.iter().copied()
    }

    /// Collisions counted so far.
    pub fn total(&self) -> u64 {
        self.total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::NearIndex;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    fn close(a: Point, x_m: f64, y_m: f64) -> bool {
        (a.x_m - x_m).abs() < 1e-12 && (a.y_m - y_m).abs() < 1e-12
    }

    fn square(x_m: f64, y_m: f64, theta_rad: f64) -> [Point; 4] {
        footprint(Pose::new(x_m, y_m, theta_rad), 1.0, 1.0)
    }

    #[test]
    fn corners_facing_right_and_up() {
        // Facing +X, the robot's left is up the map (-Y).
        let c = footprint(Pose::new(1.0, 2.0, 0.0), 0.11, 0.09);
        assert!(close(c[0], 1.055, 1.955), "{c:?}");
        assert!(close(c[1], 1.055, 2.045));
        assert!(close(c[2], 0.945, 2.045));
        assert!(close(c[3], 0.945, 1.955));
        // Facing up the map (-Y), the long side is vertical and the robot's left is -X.
        let c = footprint(Pose::new(1.0, 2.0, FRAC_PI_2), 0.11, 0.09);
        assert!(close(c[0], 0.955, 1.945), "{c:?}");
        assert!(close(c[1], 1.045, 1.945));
        assert!(close(c[2], 1.045, 2.055));
        assert!(close(c[3], 0.955, 2.055));
    }

    #[test]
    fn separating_axes_decide_overlap() {
        let a = square(0.0, 0.0, 0.0);
        assert!(footprints_intersect(&a, &square(0.9, 0.3, 0.0)));
        assert!(footprints_intersect(&a, &square(0.0, 0.0, 0.3)));
        assert!(!footprints_intersect(&a, &square(1.2, 0.0, 0.0)));
        assert!(!footprints_intersect(&a, &square(0.0, -1.01, 0.0)));
        // Edge to edge and corner to corner count as contact.
        assert!(footprints_intersect(&a, &square(1.0, 0.0, 0.0)));
        assert!(footprints_intersect(&a, &square(1.0, 1.0, 0.0)));
    }

    #[test]
    fn rotated_near_miss_is_found_by_the_diagonal_axis() {
        // A diamond's edge x + y = 2c - sqrt(2)/2 passes the square's corner (0.5, 0.5) when
        // c > 0.8536; their bounding boxes overlap either way.
        let a = square(0.0, 0.0, 0.0);
        assert!(!footprints_intersect(&a, &square(0.87, 0.87, FRAC_PI_4)));
        assert!(footprints_intersect(&a, &square(0.84, 0.84, FRAC_PI_4)));
        // Robot-sized: two robots side by side 9.5 cm apart miss, 8.5 cm apart hit.
        let robot = |x_m: f64| footprint(Pose::new(x_m, 0.5, FRAC_PI_2), 0.11, 0.09);
        assert!(!footprints_intersect(&robot(0.5), &robot(0.595)));
        assert!(footprints_intersect(&robot(0.5), &robot(0.585)));
    }

    proptest::proptest! {
        /// Sort and sweep finds exactly the pairs that testing every pair finds.
        #[test]
        fn the_sweep_finds_every_overlapping_pair(
            poses in proptest::collection::vec((0.0f64..1.5, 0.0f64..1.0, -4.0f64..4.0), 0..40)
        ) {
            let fleet: Vec<[Point; 4]> = poses
                .iter()
                .map(|&(x, y, theta)| footprint(Pose::new(x, y, theta), 0.11, 0.09))
                .collect();
            let mut every_pair = Vec::new();
            for i in 0..fleet.len() {
                for j in i + 1..fleet.len() {
                    if footprints_intersect(&fleet[i], &fleet[j]) {
                        every_pair.push((i, j));
                    }
                }
            }
            proptest::prop_assert_eq!(overlapping_pairs(&fleet), every_pair);
            // And the index finds every centre within a reach.
            let index = NearIndex::new(poses.iter().map(|&(x, y, _)| Point::new(x, y)));
            let mut near = Vec::new();
            for &(x, y, _) in &poses {
                let p = Point::new(x, y);
                index.within_x(p, 0.3, &mut near);
                for (j, &(xj, yj, _)) in poses.iter().enumerate() {
                    if p.distance_m(Point::new(xj, yj)) < 0.3 {
                        proptest::prop_assert!(near.contains(&j));
                    }
                }
            }
        }
    }

    #[test]
    fn pairs_come_out_sorted() {
        let fleet = [
            square(0.0, 0.0, 0.0),
            square(5.0, 0.0, 0.0),
            square(0.5, 0.0, 0.0),
            square(5.5, 0.0, 0.0),
        ];
        assert_eq!(overlapping_pairs(&fleet), vec![(0, 2), (1, 3)]);
    }

    #[test]
    fn a_long_contact_counts_once_and_again_after_separation() {
        let mut counter = ContactCounter::new();
        assert_eq!(counter.update([(2, 0)]), vec![(0, 2)]);
        for _ in 0..50 {
            assert!(counter.update([(0, 2), (2, 0), (1, 1)]).is_empty());
        }
        assert_eq!(counter.total(), 1);
        assert_eq!(counter.update([(1, 0)]), vec![(0, 1)]);
        assert_eq!(counter.touching().collect::<Vec<_>>(), vec![(0, 1)]);
        assert_eq!(counter.update([(0, 2), (0, 1)]), vec![(0, 2)]);
        assert!(counter.update(std::iter::empty()).is_empty());
        assert_eq!(counter.update([(3, 1), (0, 2)]), vec![(0, 2), (1, 3)]);
        assert_eq!(counter.total(), 5);
    }
}
