//! The odometry report a robot's motor board sends to its Robot Control Module:
//! `O1L1234.5R1230.1T52340S1F` (robot 1; the left wheel has travelled 1234.5 mm and the right
//! 1230.1 mm since the board started, backwards counted negative; the board's clock reads
//! 52,340 ms since it started; its safety scanner cut the drives on the last tick). `S0` says
//! the scanner's field is clear; a board without a scanner leaves the field out.
//!
//! The thesis gives no layout (its robots were localised by the camera alone, thesis 3.3); this
//! one is ours, in the spirit of Fig. 3.10. Travel is cumulative, not per interval, so a lost
//! datagram costs nothing: the next one carries the total, and the receiver differences the two
//! newest readings it has ([`Odometry::travel_since`]). The board's clock dates the reading
//! without trusting the network's delay. Like every datagram of ours it travels in the
//! [`super::sequence`] envelope, whose sequence number drops a reading that arrives late.
//!
//! Travel is written with at most one decimal (0.1 mm) and must be finite and fit the
//! 16-character number cap ([`super::limits`]): about 10^14 mm, more than a wheel will roll.

use super::lex::{self, Cursor, ParseError};
use crate::geometry::format_decimal;
use std::fmt;

/// Decimals written for a wheel's travel (mm).
pub const TRAVEL_DECIMALS: usize = 1;

/// One robot's cumulative wheel travel at a moment of its own clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometry {
    pub robot: u32,
    /// Left wheel rim travel since the board started, mm, forward positive.
    pub left_travel_mm: f64,
    /// Right wheel rim travel since the board started, mm, forward positive.
    pub right_travel_mm: f64,
    /// The board's clock, ms since it started.
    pub clock_ms: u64,
    /// The safety scanner's "protective field interrupted" output on the last tick (it cut the
    /// drives), if the robot has a scanner. The Velocity Control settles a held turn on it
    /// (`control::velocity::VelocityControl::scanner_held`).
    pub scanner_held: Option<bool>,
}

impl Odometry {
    /// How far each wheel rolled, (left, right) in mm, and over how many ms, since `earlier`;
    /// `None` if `earlier` is another robot's or not earlier on the board's clock (a board that
    /// restarted has counted from zero again).
    pub fn travel_since(&self, earlier: &Odometry) -> Option<(f64, f64, u64)> {
        if earlier.robot != self.robot || earlier.clock_ms > self.clock_ms {
            return None;
        }
        Some((
            self.left_travel_mm - earlier.left_travel_mm,
            self.right_travel_mm - earlier.right_travel_mm,
            self.clock_ms - earlier.clock_ms,
        ))
    }

    /// Parses a whole packet, `O..` to `F`.
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        let mut cursor = Cursor::new(text)?;
        let robot = cursor.field_u32(b'O', "'O'", "a robot id after 'O'")?;
        let left_travel_mm = cursor.field_decimal(b'L', "'L'", "a distance after 'L'")?;
        let right_travel_mm = cursor.field_decimal(b'R', "'R'", "a distance after 'R'")?;
        cursor.expect(b'T', "'T'")?;
        let clock_ms = cursor.unsigned("a clock reading in ms after 'T'")?;
        let scanner_held = if cursor.eat(b'S') {
            let held = match cursor.peek() {
                Some(b'0') => false,
                Some(b'1') => true,
                _ => return Err(cursor.error("the scanner's 0 or 1 after 'S'")),
            };
            cursor.advance(1);
            Some(held)
        } else {
            None
        };
        cursor.expect(b'F', "the terminator 'F'")?;
        cursor.finish()?;
        Ok(Self {
            robot,
            left_travel_mm,
            right_travel_mm,
            clock_ms,
            scanner_held,
        })
    }

    /// [`Self::parse`] on a datagram's bytes; non-UTF-8 is an error.
    pub fn parse_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::parse(lex::utf8(bytes)?)
    }
}

impl fmt::Display for Odometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "O{}L{}R{}T{}",
            self.robot,
            format_decimal(self.left_travel_mm, TRAVEL_DECIMALS),
            format_decimal(self.right_travel_mm, TRAVEL_DECIMALS),
            self.clock_ms
        )?;
        if let Some(held) = self.scanner_held {
            write!(f, "S{}", u8::from(held))?;
        }
        f.write_str("F")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_and_parses() {
        let reading = Odometry {
            robot: 1,
            left_travel_mm: 1234.5,
            right_travel_mm: -1230.1,
            clock_ms: 52_340,
            scanner_held: None,
        };
        assert_eq!(reading.to_string(), "O1L1234.5R-1230.1T52340F");
        assert_eq!(Odometry::parse(&reading.to_string()), Ok(reading));
        assert_eq!(
            Odometry::parse_bytes(b"O1L1234.5R-1230.1T52340F"),
            Ok(reading)
        );
    }

    #[test]
    fn the_scanner_field_is_optional() {
        let held = Odometry::parse("O2L1R2T30S1F").unwrap();
        assert_eq!(held.scanner_held, Some(true));
        assert_eq!(held.to_string(), "O2L1R2T30S1F");
        assert_eq!(
            Odometry::parse("O2L1R2T30S0F").unwrap().scanner_held,
            Some(false)
        );
        assert_eq!(Odometry::parse("O2L1R2T30F").unwrap().scanner_held, None);
    }

    #[test]
    fn a_lost_reading_loses_no_travel() {
        let first = Odometry::parse("O1L100R100T1000F").unwrap();
        // The reading at 1080 ms was lost; the one at 1160 ms still carries the total.
        let third = Odometry::parse("O1L108.2R104T1160F").unwrap();
        let (left, right, dt) = third.travel_since(&first).unwrap();
        assert!((left - 8.2).abs() < 1e-9 && (right - 4.0).abs() < 1e-9 && dt == 160);
        assert_eq!(
            first.travel_since(&third),
            None,
            "the board restarted, or out of order"
        );
    }

    #[test]
    fn errors_name_the_offset() {
        for (text, offset, expected) in [
            ("O1L1R1F", 6, "'T'"),
            ("O1L1R1T-5F", 7, "a clock reading in ms after 'T'"),
            ("O1L1R1T5", 8, "the terminator 'F'"),
            ("O1L1R1T5Fx", 9, "end of packet"),
            ("W1L1R1F", 0, "'O'"),
            ("O1L1R1T5S2F", 9, "the scanner's 0 or 1 after 'S'"),
            ("O1L1R1T5SF", 9, "the scanner's 0 or 1 after 'S'"),
            ("O1L1R1T5S1", 10, "the terminator 'F'"),
            ("O1L1R1T5S01F", 10, "the terminator 'F'"),
        ] {
            let err = Odometry::parse(text).unwrap_err();
            assert_eq!(
                (err.offset, err.expected),
                (offset, expected),
                "{text}: {err}"
            );
        }
    }
}
