//! The command packet the Central Control Module sends to the Robot Control Module
//! (thesis 3.4.2, Fig. 3.10): `N1P1S3I1X0.2Y0.5D2I2X0.2Y0.65D2I3X0.2Y0.8D2T0F`.
//! Header: robot id N, priority P, step count S. Body: per step its number I, X and Y in metres
//! and the compass direction D (0-7). Trailer: T1 if the robot is at its final destination, else
//! T0, then the terminator F. A finished robot gets `S0` and no body: `N2P3S0T1F`.
//!
//! Metres are written with at most three decimals (millimetres; the thesis writes `0.65`, not
//! `0.650`). The parser checks what Fig. 3.10 implies: S equals the number of steps, D is one
//! digit 0-7, T is 0 or 1, and nothing follows F; at most 256 steps ([`super::limits`]).

use super::lex::{self, Cursor, ParseError};
use super::limits::MAX_STEPS;
use crate::control::{CommandList, TargetStep};
use crate::geometry::{format_decimal, Heading};
use std::fmt;

/// Decimals written for X and Y (metres).
pub const METRE_DECIMALS: usize = 3;

#[derive(Clone, Debug, PartialEq)]
pub struct CommandStep {
    /// The plan step number k.
    pub index: u32,
    pub x_m: f64,
    pub y_m: f64,
    pub heading: Heading,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CommandPacket {
    pub robot: u32,
    pub priority: u32,
    pub steps: Vec<CommandStep>,
    pub at_destination: bool,
}

impl CommandPacket {
    /// The packet that carries a command list to robot `robot` (the domain-to-wire edge). At
    /// most the first [`MAX_STEPS`] steps are carried, so that every receiver accepts the packet;
    /// the central resends the list every cycle, so the rest follows as the robot advances.
    pub fn from_list(robot: u32, priority: u32, list: &CommandList) -> Self {
        let steps = list
            .steps
            .iter()
            .take(MAX_STEPS)
            .map(|s| CommandStep {
                index: s.index,
                x_m: s.x_m,
                y_m: s.y_m,
                heading: s.heading,
            })
            .collect();
        Self {
            robot,
            priority,
            steps,
            at_destination: list.at_destination,
        }
    }

    /// The command list this packet carries (the wire-to-domain edge).
    pub fn to_list(&self) -> CommandList {
        CommandList {
            steps: self
                .steps
                .iter()
                .map(|s| TargetStep {
                    index: s.index,
                    x_m: s.x_m,
                    y_m: s.y_m,
                    heading: s.heading,
                })
                .collect(),
            at_destination: self.at_destination,
        }
    }

    /// Parses a whole packet, `N..P..S..` to `F`.
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        let mut cursor = Cursor::new(text)?;
        let robot = cursor.field_u32(b'N', "'N'", "a robot id after 'N'")?;
        let priority = cursor.field_u32(b'P', "'P'", "a priority after 'P'")?;
        cursor.expect(b'S', "'S'")?;
        let count_at = cursor.offset();
        let count = cursor.unsigned("a step count after 'S'")?;
        let count = usize::try_from(count)
            .ok()
            .filter(|&n| n <= MAX_STEPS)
            .ok_or_else(|| cursor.error_at(count_at, "a step count of at most 256"))?;
        let mut steps = Vec::with_capacity(count);
        for _ in 0..count {
            let index = cursor.field_u32(
                b'I',
                "'I' (S promised more steps)",
                "a step number after 'I'",
            )?;
            let x_m = cursor.field_decimal(b'X', "'X'", "a number after 'X'")?;
            let y_m = cursor.field_decimal(b'Y', "'Y'", "a number after 'Y'")?;
            cursor.expect(b'D', "'D'")?;
            let heading = cursor
                .peek()
                .and_then(|b| b.checked_sub(b'0'))
                .and_then(Heading::new)
                .ok_or_else(|| cursor.error("a compass direction 0-7 after 'D'"))?;
            cursor.advance(1);
            steps.push(CommandStep {
                index,
                x_m,
                y_m,
                heading,
            });
        }
        cursor.expect(b'T', "'T' (S steps are done)")?;
        let at_destination = match cursor.peek() {
            Some(b'0') => false,
            Some(b'1') => true,
            _ => return Err(cursor.error("0 or 1 after 'T'")),
        };
        cursor.advance(1);
        cursor.expect(b'F', "the terminator 'F'")?;
        cursor.finish()?;
        Ok(Self {
            robot,
            priority,
            steps,
            at_destination,
        })
    }

    /// [`Self::parse`] on a datagram's bytes; non-UTF-8 is an error.
    pub fn parse_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::parse(lex::utf8(bytes)?)
    }
}

impl fmt::Display for CommandPacket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "N{}P{}S{}", self.robot, self.priority, self.steps.len())?;
        for s in &self.steps {
            write!(
                f,
                "I{}X{}Y{}D{}",
                s.index,
                format_decimal(s.x_m, METRE_DECIMALS),
                format_decimal(s.y_m, METRE_DECIMALS),
                s.heading
            )?;
        }
        write!(f, "T{}F", u8::from(self.at_destination))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_the_thesis_example() {
        let east = Heading::new(2).unwrap();
        let step = |index, y_m| CommandStep {
            index,
            x_m: 0.2,
            y_m,
            heading: east,
        };
        let packet = CommandPacket {
            robot: 1,
            priority: 1,
            steps: vec![step(1, 0.5), step(2, 0.65), step(3, 0.8)],
            at_destination: false,
        };
        assert_eq!(
            packet.to_string(),
            "N1P1S3I1X0.2Y0.5D2I2X0.2Y0.65D2I3X0.2Y0.8D2T0F"
        );
        let done = CommandPacket {
            robot: 2,
            priority: 3,
            steps: vec![],
            at_destination: true,
        };
        assert_eq!(done.to_string(), "N2P3S0T1F");
    }

    #[test]
    fn parses_the_thesis_example_into_a_command_list() {
        let packet =
            CommandPacket::parse("N1P1S3I1X0.2Y0.5D2I2X0.2Y0.65D2I3X0.2Y0.8D2T0F").unwrap();
        assert_eq!((packet.robot, packet.priority), (1, 1));
        let list = packet.to_list();
        let east = Heading::new(2).unwrap();
        let target = |index, y_m| TargetStep {
            index,
            x_m: 0.2,
            y_m,
            heading: east,
        };
        assert_eq!(
            list,
            CommandList {
                steps: vec![target(1, 0.5), target(2, 0.65), target(3, 0.8)],
                at_destination: false,
            }
        );
        assert_eq!(CommandPacket::from_list(1, 1, &list), packet);
        let done = CommandPacket::parse_bytes(b"N2P3S0T1F").unwrap();
        assert_eq!(
            done.to_list(),
            CommandList {
                steps: vec![],
                at_destination: true
            }
        );
    }

    #[test]
    fn negative_and_three_decimal_coordinates_round_trip() {
        let packet = CommandPacket::parse("N12P3S1I40X-1.234Y10D7T1F").unwrap();
        assert_eq!(packet.steps[0].x_m, -1.234);
        assert_eq!(packet.to_string(), "N12P3S1I40X-1.234Y10D7T1F");
    }

    #[test]
    fn what_is_accepted_formats_to_what_is_accepted() {
        // Found by `cargo fuzz run command`: a 16-character X was written back as 17 characters
        // before decimals were capped at 10^12 (limits::MAX_DECIMAL_ABS).
        let found = "N1P1S3I1X0.2Y0.5D2I2X9900449891850.2Y0.65D2I3X0.2Y0.8D2T0F";
        let err = CommandPacket::parse(found).unwrap_err();
        assert_eq!((err.offset, err.expected), (21, "a number within +-10^12"));
        let edge = CommandPacket::parse("N1P1S1I1X999999999999.9999Y-1000000000000D0T0F");
        assert_eq!(
            edge.unwrap_err().expected,
            "a number of at most 16 characters"
        );
        let edge = CommandPacket::parse("N1P1S1I1X999999999999.99Y-1000000000000D0T0F").unwrap();
        assert_eq!(CommandPacket::parse(&edge.to_string()), Ok(edge));
    }

    #[test]
    fn errors_name_the_offset() {
        for (text, offset, expected) in [
            ("", 0, "'N'"),
            ("N1P1S2I1X0Y0D2T0F", 14, "'I' (S promised more steps)"),
            ("N1P1S0I1X0Y0D2T0F", 6, "'T' (S steps are done)"),
            ("N1P1S1I1X0Y0D8T0F", 13, "a compass direction 0-7 after 'D'"),
            ("N1P1S1I1X0Y0DT0F", 13, "a compass direction 0-7 after 'D'"),
            ("N1P1S1I1X0Y0D22T0F", 14, "'T' (S steps are done)"),
            ("N1P1S1I1XaY0D2T0F", 9, "a number after 'X'"),
            ("N1P1S0T2F", 7, "0 or 1 after 'T'"),
            ("N1P1S0T1", 8, "the terminator 'F'"),
            ("N1P1S0T1FF", 9, "end of packet"),
            ("N1P1S257T1F", 5, "a step count of at most 256"),
            ("N1P1S99999999999999999999T1F", 5, "an integer below 2^64"),
            ("N4294967296P1S0T1F", 1, "an integer below 2^32"),
            ("NP1", 1, "a robot id after 'N'"),
        ] {
            let err = CommandPacket::parse(text).unwrap_err();
            assert_eq!(
                (err.offset, err.expected),
                (offset, expected),
                "{text}: {err}"
            );
        }
        let err = CommandPacket::parse("N1P1S1I1XaY0D2T0F").unwrap_err();
        assert_eq!(
            err.to_string(),
            "at byte 9: expected a number after 'X', found 'a'"
        );
    }

    #[test]
    fn a_long_list_is_cut_to_what_receivers_accept() {
        let north = Heading::new(0).unwrap();
        let list = CommandList {
            steps: (0..300)
                .map(|index| TargetStep {
                    index,
                    x_m: -99.999,
                    y_m: -99.999,
                    heading: north,
                })
                .collect(),
            at_destination: false,
        };
        let packet = CommandPacket::from_list(1, 1, &list);
        assert_eq!(packet.steps.len(), MAX_STEPS);
        let text = packet.to_string();
        assert!(
            text.len() < crate::proto::limits::MAX_DATAGRAM_BYTES - 100,
            "{}",
            text.len()
        );
        assert_eq!(CommandPacket::parse(&text), Ok(packet));
    }
}
