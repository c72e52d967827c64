//! Map-frame points and the discrete compass of the planner.
//!
//! The map frame has its origin at the top-left corner of the shop floor, X to the right and Y
//! down (thesis Fig. 3.5). Angles in degrees follow the thesis tables: counter-clockwise as seen
//! on the map, 0 = +X, 90 = up (-Y), -90 = down (+Y), 180 = left. The planner's heading is the
//! thesis's D field (3.4.2, Fig. 3.11): 0 is -90 degrees (moving toward +Y), then
//! counter-clockwise in 45-degree steps.

use std::fmt;

/// A position in the map frame, in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub x_m: f64,
    pub y_m: f64,
}

impl Point {
    pub fn new(x_m: f64, y_m: f64) -> Self {
        Self { x_m, y_m }
    }

    pub fn distance_m(self, other: Point) -> f64 {
        (self.x_m - other.x_m).hypot(self.y_m - other.y_m)
    }

    /// The distance to the nearest point of the segment from `a` to `b`.
    pub fn distance_to_segment_m(self, a: Point, b: Point) -> f64 {
        let (dx, dy) = (b.x_m - a.x_m, b.y_m - a.y_m);
        let length_sq = dx * dx + dy * dy;
        if length_sq <= f64::EPSILON {
            return self.distance_m(a);
        }
        let along =
            (((self.x_m - a.x_m) * dx + (self.y_m - a.y_m) * dy) / length_sq).clamp(0.0, 1.0);
        self.distance_m(Point::new(a.x_m + along * dx, a.y_m + along * dy))
    }
}

/// The robots near a point, for checks that only a robot within some reach can affect (the
/// safety scanner's field, a move about to begin): their centres sorted along x, so a query is
/// a binary search and a walk over the robots within the reach along x.
#[derive(Clone, Debug, Default)]
pub struct NearIndex {
    /// (x, robot index), ascending.
    by_x: Vec<(f64, usize)>,
}

impl NearIndex {
    pub fn new(centres: impl IntoIterator<Item = Point>) -> Self {
        let mut by_x: Vec<(f64, usize)> = centres
            .into_iter()
            .enumerate()
            .map(|(i, p)| (p.x_m, i))
            .collect();
        by_x.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Self { by_x }
    }

    /// Every robot whose centre is within `reach_m` of `p` along x (a superset of those within
    /// `reach_m`), in index order.
    pub fn within_x(&self, p: Point, reach_m: f64, out: &mut Vec<usize>) {
        out.clear();
        let from = self.by_x.partition_point(|&(x, _)| x < p.x_m - reach_m);
        out.extend(
            self.by_x[from..]
                .iter()
                .take_while(|&&(x, _)| x <= p.x_m + reach_m)
                .map(|&(_, i)| i),
        );
        out.sort_unstable();
    }
}

/// A robot pose in the map frame: position in metres, orientation in radians in the thesis
/// convention (counter-clockwise as seen on the map, 0 = +X; since Y points down, "up" is +pi/2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub x_m: f64,
    pub y_m: f64,
    pub theta_rad: f64,
}

impl Pose {
    pub fn new(x_m: f64, y_m: f64, theta_rad: f64) -> Self {
        Self {
            x_m,
            y_m,
            theta_rad,
        }
    }

    pub fn position(self) -> Point {
        Point::new(self.x_m, self.y_m)
    }
}

/// An angle wrapped into (-pi, pi].
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let a = (angle_rad + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if a <= -std::f64::consts::PI {
        a + two_pi
    } else {
        a
    }
}

/// One of the eight compass directions of thesis Fig. 3.11, as the integer D (0-7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Heading(u8);

impl Heading {
    pub const COUNT: usize = 8;

    /// The compass value D; `None` outside 0-7.
    pub fn new(compass: u8) -> Option<Self> {
        (usize::from(compass) < Self::COUNT).then_some(Self(compass))
    }

    /// The heading for a table index, taken modulo 8.
    pub fn wrapping(index: usize) -> Self {
        Self((index % Self::COUNT) as u8)
    }

    pub fn compass(self) -> u8 {
        self.0
    }

    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    /// Thesis-table degrees to D. Only multiples of 45 degrees are headings the planner can hold.
    pub fn from_degrees(degrees: f64) -> Option<Self> {
        // Beyond a few turns a value is a typo, not a heading (and 1e300 would saturate below).
        if !degrees.is_finite() || degrees.abs() > 3600.0 {
            return None;
        }
        let eighths = (degrees + 90.0) / 45.0;
        let rounded = eighths.round();
        if (eighths - rounded).abs() > 1e-6 {
            return None;
        }
        Some(Self((rounded as i64).rem_euclid(8) as u8))
    }

    /// D to thesis-table degrees, in (-180, 180].
    pub fn to_degrees(self) -> f64 {
        let degrees = f64::from(self.0) * 45.0 - 90.0;
        if degrees > 180.0 {
            degrees - 360.0
        } else {
            degrees
        }
    }

    /// The angle in radians in the thesis convention (counter-clockwise on the map, 0 = +X).
    pub fn to_radians(self) -> f64 {
        self.to_degrees().to_radians()
    }

    /// The compass point nearest to an orientation in radians (thesis convention).
    pub fn nearest(theta_rad: f64) -> Self {
        let degrees = if theta_rad.is_finite() {
            theta_rad.to_degrees()
        } else {
            0.0
        };
        let eighths = ((degrees + 90.0) / 45.0).round() as i64;
        Self(eighths.rem_euclid(8) as u8)
    }

    /// The direction from `from` to `to` on the map, rounded to the nearest 45 degrees.
    pub fn between(from: Point, to: Point) -> Self {
        Self::of_displacement(to.x_m - from.x_m, to.y_m - from.y_m)
    }

    /// The direction of a map-frame displacement, rounded to the nearest 45 degrees.
    pub fn of_displacement(dx_m: f64, dy_m: f64) -> Self {
        // Y points down in the map frame, so "up" on the map is -Y (thesis Fig. 3.5).
        let degrees = (-dy_m).atan2(dx_m).to_degrees();
        let eighths = ((degrees + 90.0) / 45.0).round() as i64;
        Self(eighths.rem_euclid(8) as u8)
    }

    /// This heading turned counter-clockwise by `eighths` x 45 degrees (negative: clockwise).
    pub fn turned(self, eighths: i8) -> Self {
        Self((i16::from(self.0) + i16::from(eighths)).rem_euclid(8) as u8)
    }

    pub fn reversed(self) -> Self {
        self.turned(4)
    }

    /// Plan steps needed to turn from `self` to `other`: one step turns by 45 or 90 degrees.
    pub fn turn_steps(self, other: Heading) -> u32 {
        let diff = (i16::from(other.0) - i16::from(self.0)).rem_euclid(8);
        let eighths = diff.min(8 - diff) as u32;
        eighths.div_ceil(2)
    }
}

impl fmt::Display for Heading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// `value` with at most `places` decimals and no trailing zeros (0.65, not 0.650), as the thesis
/// writes coordinates; shared by every text format that carries metres.
pub fn format_decimal(value: f64, places: usize) -> String {
    let s = format!("{value:.places$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_segment_is_to_its_nearest_point() {
        let (a, b) = (Point::new(0.0, 0.0), Point::new(0.2, 0.0));
        assert!((Point::new(0.1, 0.05).distance_to_segment_m(a, b) - 0.05).abs() < 1e-12);
        assert!((Point::new(-0.03, 0.04).distance_to_segment_m(a, b) - 0.05).abs() < 1e-12);
        assert!((Point::new(0.23, -0.04).distance_to_segment_m(a, b) - 0.05).abs() < 1e-12);
        assert!((Point::new(0.03, 0.04).distance_to_segment_m(a, a) - 0.05).abs() < 1e-12);
    }

    #[test]
    fn thesis_compass_values() {
        // Thesis Fig. 3.11: 0 = -90 degrees (+Y), 2 = 0 degrees, 4 = 90 degrees, 6 = 180 degrees.
        assert_eq!(Heading::from_degrees(-90.0), Heading::new(0));
        assert_eq!(Heading::from_degrees(0.0), Heading::new(2));
        assert_eq!(Heading::from_degrees(90.0), Heading::new(4));
        assert_eq!(Heading::from_degrees(180.0), Heading::new(6));
        assert_eq!(Heading::from_degrees(-180.0), Heading::new(6));
        assert_eq!(Heading::from_degrees(270.0), Heading::new(0));
        assert_eq!(Heading::from_degrees(45.0), Heading::new(3));
        assert_eq!(Heading::from_degrees(30.0), None);
        assert_eq!(Heading::from_degrees(f64::NAN), None);
        assert_eq!(Heading::from_degrees(1e300), None);
        assert_eq!(Heading::new(8), None);
    }

    #[test]
    fn angles_wrap_into_minus_pi_to_pi() {
        use std::f64::consts::PI;
        assert!((wrap_angle_rad(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle_rad(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle_rad(PI) - PI).abs() < 1e-12);
        assert!((wrap_angle_rad(0.25) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn decimals_drop_trailing_zeros() {
        assert_eq!(format_decimal(0.65, 3), "0.65");
        assert_eq!(format_decimal(0.2, 3), "0.2");
        assert_eq!(format_decimal(2.0, 3), "2");
        assert_eq!(format_decimal(-0.0001, 3), "0");
        assert_eq!(format_decimal(1.23456789, 6), "1.234568");
    }

    #[test]
    fn degrees_round_trip() {
        for d in 0..8 {
            let h = Heading::new(d).unwrap();
            assert_eq!(Heading::from_degrees(h.to_degrees()), Some(h));
        }
        assert_eq!(Heading::new(6).unwrap().to_degrees(), 180.0);
        assert_eq!(Heading::new(7).unwrap().to_degrees(), -135.0);
    }

    #[test]
    fn displacement_directions_in_map_frame() {
        assert_eq!(Heading::of_displacement(0.0, 1.0).compass(), 0); // down the map, +Y
        assert_eq!(Heading::of_displacement(1.0, 0.0).compass(), 2); // right, +X
        assert_eq!(Heading::of_displacement(0.0, -1.0).compass(), 4); // up, -Y
        assert_eq!(Heading::of_displacement(-1.0, 0.0).compass(), 6); // left, -X
        assert_eq!(Heading::of_displacement(1.0, -1.0).compass(), 3);
        assert_eq!(Heading::of_displacement(1.0, -0.1).compass(), 2);
    }

    #[test]
    fn nearest_compass_point_of_an_orientation() {
        use std::f64::consts::PI;
        assert_eq!(Heading::nearest(0.0).compass(), 2);
        assert_eq!(Heading::nearest(PI / 2.0 - 0.1).compass(), 4);
        assert_eq!(Heading::nearest(-PI).compass(), 6);
        assert_eq!(Heading::nearest(-PI / 2.0).compass(), 0);
        assert_eq!(Heading::nearest(f64::NAN).compass(), 2);
    }

    #[test]
    fn turning_costs_one_step_per_quarter_turn() {
        let north = Heading::new(4).unwrap();
        assert_eq!(north.turn_steps(north), 0);
        assert_eq!(north.turn_steps(north.turned(1)), 1);
        assert_eq!(north.turn_steps(north.turned(2)), 1);
        assert_eq!(north.turn_steps(north.turned(-2)), 1);
        assert_eq!(north.turn_steps(north.turned(3)), 2);
        assert_eq!(north.turn_steps(north.reversed()), 2);
    }
}
