//! The wheel command the Robot Control Module sends to its robot's motor board, one per control
//! cycle: `W1L40.9R38.2F` (robot 1, left wheel 40.9 mm/s, right wheel 38.2 mm/s, rim speeds,
//! positive forward, as [`crate::control::wheels::WheelSpeeds`] after eqs. 3.1-3.2).
//!
//! The thesis gives no layout for this link (its robots computed wheel speeds on board, thesis
//! 3.4); this one is ours, in the spirit of Fig. 3.10: a letter per field and the terminator `F`.
//! It carries no sequence number of its own: like every datagram of our processes it travels in
//! the [`super::sequence`] envelope, whose sequence number lets the robot drop a command that
//! arrives after a newer one. A speed, not a distance, is sent because a lost command is then
//! harmless: the next cycle's command replaces it 80 ms later (thesis 3.4.2), and a robot that
//! hears none stops on its own timeout (the robot link's concern).
//!
//! Speeds are written with at most one decimal (0.1 mm/s, 0.25% of the 40.9 mm/s nominal speed,
//! thesis 3.4.3), must be finite and fit the 16-character number cap ([`super::limits`]).

use super::lex::{self, Cursor, ParseError};
use crate::control::wheels::WheelSpeeds;
use crate::geometry::format_decimal;
use std::fmt;

/// Decimals written for a wheel speed (mm/s).
pub const SPEED_DECIMALS: usize = 1;

/// Rim speeds for one robot's two wheels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelCommand {
    pub robot: u32,
    pub left_mmps: f64,
    pub right_mmps: f64,
}

impl WheelCommand {
    /// The command for wheel speeds in m/s (the domain-to-wire edge).
    pub fn from_speeds(robot: u32, speeds: WheelSpeeds) -> Self {
        Self {
            robot,
            left_mmps: speeds.left_mps * 1000.0,
            right_mmps: speeds.right_mps * 1000.0,
        }
    }

    /// The wheel speeds in m/s (the wire-to-domain edge).
    pub fn to_speeds(&self) -> WheelSpeeds {
        WheelSpeeds {
            left_mps: self.left_mmps / 1000.0,
            right_mps: self.right_mmps / 1000.0,
        }
    }

    /// Parses a whole packet, `W..` to `F`.
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        let mut cursor = Cursor::new(text)?;
        let robot = cursor.field_u32(b'W', "'W'", "a robot id after 'W'")?;
        let left_mmps = cursor.field_decimal(b'L', "'L'", "a speed after 'L'")?;
        let right_mmps = cursor.field_decimal(b'R', "'R'", "a speed after 'R'")?;
        cursor.expect(b'F', "the terminator 'F'")?;
        cursor.finish()?;
        Ok(Self {
            robot,
            left_mmps,
            right_mmps,
        })
    }

    /// [`Self::parse`] on a datagram's bytes; non-UTF-8 is an error.
    pub fn parse_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::parse(lex::utf8(bytes)?)
    }
}

impl fmt::Display for WheelCommand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "W{}L{}R{}F",
            self.robot,
            format_decimal(self.left_mmps, SPEED_DECIMALS),
            format_decimal(self.right_mmps, SPEED_DECIMALS)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_parses_and_converts() {
        let command = WheelCommand::from_speeds(
            1,
            WheelSpeeds {
                left_mps: 0.0409,
                right_mps: -0.0382,
            },
        );
        assert_eq!(command.to_string(), "W1L40.9R-38.2F");
        let parsed = WheelCommand::parse("W1L40.9R-38.2F").unwrap();
        assert_eq!(parsed.to_string(), command.to_string());
        assert!((parsed.to_speeds().left_mps - 0.0409).abs() < 1e-12);
        assert_eq!(WheelCommand::parse_bytes(b"W3L0R0F").unwrap().robot, 3);
    }

    #[test]
    fn errors_name_the_offset() {
        for (text, offset, expected) in [
            ("", 0, "'W'"),
            ("W1L40.9F", 7, "'R'"),
            ("W1L40.9R1", 9, "the terminator 'F'"),
            ("W1L40.9R1F;", 10, "end of packet"),
            ("W1Lx", 3, "a speed after 'L'"),
            ("W1L1R1e3F", 6, "the terminator 'F'"),
        ] {
            let err = WheelCommand::parse(text).unwrap_err();
            assert_eq!(
                (err.offset, err.expected),
                (offset, expected),
                "{text}: {err}"
            );
        }
    }
}
