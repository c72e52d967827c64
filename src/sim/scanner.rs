//! The robot's safety scanner: the protective field an industrial AGV carries below its control
//! software (ISO 3691-4 asks for one), which cuts the drives when another body is about to be
//! touched. The thesis's robots had none; ours do in the simulator, because a robot that drives
//! its last list blind inside a radio fault cannot be stopped by the central. Every stop is
//! counted (`RunSummary::safety_stops`), so a plan that would have collided still shows.
//!
//! Pure geometry on the robots' true footprints (the sensor sees bodies, not estimates).

use super::footprint::{footprint, footprints_intersect};
use crate::geometry::{Point, Pose};

/// Speeds below these count as standing still.
const MOVING_MPS: f64 = 1e-4;
const TURNING_RADPS: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScannerParams {
    /// How far ahead of the body (in the direction it drives) the field reaches, metres.
    pub field_m: f64,
    /// How far beyond the circle a turning body sweeps the field reaches, metres.
    pub turn_margin_m: f64,
    /// How far beyond each side of the body the field of a driving robot reaches, metres. A
    /// held body brakes at the wheels' acceleration limit, up to 8 mm from full speed, so a
    /// corner braking into the lane from the side must be seen before it is in it: more than
    /// 8 mm. Two robots crossing at right angles each enter the other's lane from the side;
    /// at 5 mm they touched corner to corner when one came 3 mm ahead of the other
    /// (`sim::floor` test of robots crossing at right angles).
    pub side_margin_m: f64,
}

impl Default for ScannerParams {
    fn default() -> Self {
        // 2 cm ahead is about half a second of travel at 4.09 cm/s, and keeps robots passing on
        // neighbouring nodes (15.6 cm apart at the least) out of each other's field.
        Self {
            field_m: 0.02,
            turn_margin_m: 0.005,
            side_margin_m: 0.01,
        }
    }
}

/// Whether a body at `pose` (`length_m` x `width_m`) about to drive at `v_mps` and turn at
/// `w_radps` has another body of `others` inside its protective field. Driving, the field is
/// the footprint stretched by `field_m` in the direction of travel and widened by
/// `side_margin_m` on each side; turning in place, it is the
/// circle the footprint sweeps plus `turn_margin_m`. A body already touching this one does not
/// hold a move that leads away from it.
pub fn field_blocked<'a>(
    pose: Pose,
    v_mps: f64,
    w_radps: f64,
    length_m: f64,
    width_m: f64,
    others: impl Iterator<Item = &'a [Point; 4]>,
    params: &ScannerParams,
) -> bool {
    // Farther than this, centre to centre, no body can reach the field: a cheap test first.
    let reach_m = reach_m(length_m, width_m, params);
    let mut others = others
        .filter(|o| centre(o).distance_m(pose.position()) < reach_m)
        .peekable();
    if others.peek().is_none() {
        return false;
    }
    if v_mps.abs() > MOVING_MPS {
        let ahead = params.field_m.copysign(v_mps);
        let (sin, cos) = pose.theta_rad.sin_cos();
        // Forward is (cos, -sin) on the map (its Y axis points down, see `footprint`).
        let shifted = |d: f64| Pose::new(pose.x_m + cos * d, pose.y_m - sin * d, pose.theta_rad);
        let field = footprint(
            shifted(ahead / 2.0),
            length_m + params.field_m,
            width_m + 2.0 * params.side_margin_m,
        );
        let body = footprint(pose, length_m, width_m);
        let front = footprint(shifted(ahead), length_m, width_m);
        return others.any(|o| {
            footprints_intersect(&field, o)
                // Touching already: only a move that brings the bodies closer is held.
                && (!footprints_intersect(&body, o) || closer(&front, &body, o))
        });
    }
    if w_radps.abs() > TURNING_RADPS {
        let radius = (length_m / 2.0).hypot(width_m / 2.0) + params.turn_margin_m;
        let centre = pose.position();
        return others.any(|o| distance_to_polygon(centre, o) < radius);
    }
    false
}

/// Centre to centre, the farthest another body or turning robot can be and still matter to
/// `field_blocked` or `drive_into_turn`: the field's far corner (`field_m + length / 2` ahead,
/// `width / 2` aside, plus the side margin) and the other's half-diagonal or swept radius.
pub fn reach_m(length_m: f64, width_m: f64, params: &ScannerParams) -> f64 {
    length_m + width_m + params.field_m + params.turn_margin_m + params.side_margin_m
}

/// Whether a body commanded to `v_mps` and `w_radps` turns on the spot (as `field_blocked` tells
/// a turn from a drive).
pub fn is_turning_on_the_spot(v_mps: f64, w_radps: f64) -> bool {
    v_mps.abs() <= MOVING_MPS && w_radps.abs() > TURNING_RADPS
}

/// Whether a body at `pose` driving at `v_mps` would bring its protective field into the
/// circle another robot sweeps while it turns on the spot (`turning`: the centres of the robots
/// commanded to turn), plus `turn_margin_m`, by a move that brings it closer to that centre.
/// The turning robot's own field sees only this body where it is, and this body's field only
/// the other's footprint, so a body driving up diagonally met a turning corner inside the
/// circle (soak case 30906 with central restarts, both robots' scanners on).
pub fn drive_into_turn(
    pose: Pose,
    v_mps: f64,
    length_m: f64,
    width_m: f64,
    mut turning: impl Iterator<Item = Point>,
    params: &ScannerParams,
) -> bool {
    if v_mps.abs() <= MOVING_MPS {
        return false;
    }
    let radius = (length_m / 2.0).hypot(width_m / 2.0) + params.turn_margin_m;
    let ahead = params.field_m.copysign(v_mps);
    let (sin, cos) = pose.theta_rad.sin_cos();
    // Forward is (cos, -sin) on the map (its Y axis points down, see `footprint`).
    let shifted = |d: f64| Pose::new(pose.x_m + cos * d, pose.y_m - sin * d, pose.theta_rad);
    let field = footprint(shifted(ahead / 2.0), length_m + params.field_m, width_m);
    let front = shifted(ahead).position();
    turning.any(|c| {
        distance_to_polygon(c, &field) < radius
            && front.distance_m(c) < pose.position().distance_m(c)
    })
}

fn centre(c: &[Point; 4]) -> Point {
    Point::new(
        c.iter().map(|p| p.x_m).sum::<f64>() / 4.0,
        c.iter().map(|p| p.y_m).sum::<f64>() / 4.0,
    )
}

/// Whether `after` is closer to `other` than `before`, centre to centre.
fn closer(after: &[Point; 4], before: &[Point; 4], other: &[Point; 4]) -> bool {
    let o = centre(other);
    centre(after).distance_m(o) < centre(before).distance_m(o)
}

/// The distance from `p` to a convex quadrilateral (0 inside it).
fn distance_to_polygon(p: Point, corners: &[Point; 4]) -> f64 {
    let ccw = corners_turn_left(corners);
    let mut inside = true;
    let mut best = f64::INFINITY;
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        let (ex, ey) = (b.x_m - a.x_m, b.y_m - a.y_m);
        let (px, py) = (p.x_m - a.x_m, p.y_m - a.y_m);
        let len2 = ex * ex + ey * ey;
        let t = if len2 > 0.0 {
            ((px * ex + py * ey) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        best = best.min((px - t * ex).hypot(py - t * ey));
        // Inside a convex polygon, `p` is on the inner side of every edge.
        let cross = ex * py - ey * px;
        inside &= if ccw { cross >= 0.0 } else { cross <= 0.0 };
    }
    if inside {
        0.0
    } else {
        best
    }
}

/// Whether the corners run counter-clockwise in the map's coordinates.
fn corners_turn_left(c: &[Point; 4]) -> bool {
    let area2: f64 = (0..4)
        .map(|i| {
            let (a, b) = (c[i], c[(i + 1) % 4]);
            a.x_m * b.y_m - b.x_m * a.y_m
        })
        .sum();
    area2 > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.11;
    const W: f64 = 0.09;

    fn body_at(x_m: f64, y_m: f64) -> [Point; 4] {
        footprint(Pose::new(x_m, y_m, 0.0), L, W)
    }

    fn blocked(pose: Pose, v: f64, w: f64, others: &[[Point; 4]]) -> bool {
        field_blocked(pose, v, w, L, W, others.iter(), &ScannerParams::default())
    }

    #[test]
    fn a_body_just_ahead_holds_a_robot_driving_at_it() {
        // Facing +X (theta 0); the other body's rear is 1.5 cm ahead of this one's front.
        let other = body_at(0.11 + 0.015, 0.0);
        assert!(blocked(Pose::new(0.0, 0.0, 0.0), 0.04, 0.0, &[other]));
        // Reversing away from it is not held, nor is standing still.
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), -0.04, 0.0, &[other]));
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), 0.0, 0.0, &[other]));
    }

    #[test]
    fn a_body_beyond_the_field_or_beside_the_path_does_not() {
        let far = body_at(0.11 + 0.03, 0.0);
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), 0.04, 0.0, &[far]));
        // Beside, on the next column 16 cm over.
        let beside = body_at(0.0, 0.16);
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), 0.04, 0.0, &[beside]));
    }

    #[test]
    fn a_turn_is_held_only_when_the_swept_circle_reaches_a_body() {
        // The body sweeps a 7.1 cm circle; a neighbour on a 16 cm link is clear of it...
        let neighbour = body_at(0.16, 0.0);
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), 0.0, 0.5, &[neighbour]));
        // ... one 12 cm away (its near side 6.5 cm off) is not.
        let close = body_at(0.12, 0.0);
        assert!(blocked(Pose::new(0.0, 0.0, 0.0), 0.0, 0.5, &[close]));
    }

    #[test]
    fn a_drive_into_a_turning_robots_circle_is_held_and_one_away_is_not() {
        let p = ScannerParams::default();
        let drive =
            |pose: Pose, v: f64, c: Point| drive_into_turn(pose, v, L, W, [c].into_iter(), &p);
        // A turning robot 14 cm ahead and 6 cm aside: its corners reach 7.1 cm, this body's
        // front corner is 8.6 cm from its centre and the field reaches 2 cm further.
        let centre = Point::new(0.14, 0.06);
        assert!(drive(Pose::new(0.0, 0.0, 0.0), 0.04, centre));
        assert!(
            !drive(Pose::new(0.0, 0.0, 0.0), -0.04, centre),
            "driving away"
        );
        assert!(!drive(Pose::new(0.0, 0.0, 0.0), 0.0, centre), "standing");
        assert!(
            !drive(Pose::new(0.0, 0.0, 0.0), 0.04, Point::new(0.25, 0.06)),
            "far"
        );
    }

    /// A corner that creeps into the lane from the side while this robot drives is seen before
    /// it is in the lane: both bodies brake over a few millimetres after a hold (soak case
    /// 17873, a robot crossing in front of another's corner that was braking into its lane).
    #[test]
    fn the_field_reaches_past_the_sides_by_the_side_margin() {
        let p = ScannerParams::default();
        // The other body's near side is 3 mm beside this one's, within the field's length.
        let beside = body_at(0.05, W + 0.003);
        assert!(blocked(Pose::new(0.0, 0.0, 0.0), 0.04, 0.0, &[beside]));
        let clear = body_at(0.05, W + p.side_margin_m + 0.002);
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), 0.04, 0.0, &[clear]));
    }

    #[test]
    fn a_robot_already_touching_may_drive_away() {
        let touching = body_at(0.105, 0.0);
        assert!(blocked(Pose::new(0.0, 0.0, 0.0), 0.04, 0.0, &[touching]));
        assert!(!blocked(Pose::new(0.0, 0.0, 0.0), -0.04, 0.0, &[touching]));
    }

    #[test]
    fn distance_to_a_body() {
        let b = body_at(0.0, 0.0);
        assert_eq!(distance_to_polygon(Point::new(0.0, 0.0), &b), 0.0);
        let d = distance_to_polygon(Point::new(0.1, 0.0), &b);
        assert!((d - 0.045).abs() < 1e-12, "{d}");
    }
}
