//! The localisation packet the Robot Localisation Module sends to the Central Control Module and
//! to every Robot Control Module each camera frame, about every 170 ms (thesis 3.3, Fig. 3.8):
//! `i23x0y117z194t-76;i33x0y0z194t90;i43x50y50z194t180;`. Per robot seen: its ArUco marker id
//! `i`, the position `x`, `y`, `z` in centimetres and the orientation `t` (theta) in degrees, then
//! the terminator `;`. A frame in which no marker is seen is the empty packet. The thesis's
//! receivers drop z; it is kept here so a packet round-trips.
//!
//! Written with at most one decimal: positions to the millimetre (0.1 cm, finer than the
//! ArUco pose on the thesis floor) and angles to 0.1 degree; trailing zeros are dropped, so the
//! thesis's integer values are written as the thesis wrote them. Values must be finite and fit
//! the 16-character number cap ([`super::limits`]); at most 64 markers, each id once.

use super::lex::{self, Cursor, ParseError};
use super::limits::MAX_MARKERS;
use crate::geometry::format_decimal;
use std::fmt;

/// Decimals written for x, y and z (centimetres).
pub const POSITION_DECIMALS: usize = 1;
/// Decimals written for theta (degrees).
pub const ANGLE_DECIMALS: usize = 1;

/// One robot's pose as the camera saw it (one `i..x..y..z..t..;` group of Fig. 3.8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarkerPose {
    /// The ArUco marker id; the Control Modules map it to a robot (thesis 3.3).
    pub marker: u32,
    pub x_cm: f64,
    pub y_cm: f64,
    pub z_cm: f64,
    pub theta_deg: f64,
}

/// Every marker seen in one camera frame (thesis Fig. 3.8).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LocalisationPacket {
    pub markers: Vec<MarkerPose>,
}

impl LocalisationPacket {
    /// Parses a whole packet; anything after the last `;` is an error.
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        let mut cursor = Cursor::new(text)?;
        let mut markers: Vec<MarkerPose> = Vec::new();
        while !cursor.is_at_end() {
            let start = cursor.offset();
            if markers.len() == MAX_MARKERS {
                return Err(cursor.error("end of packet after 64 markers"));
            }
            let marker = cursor.field_u32(b'i', "'i' or end of packet", "a marker id after 'i'")?;
            if markers.iter().any(|m| m.marker == marker) {
                return Err(cursor.error_at(start, "a marker id not already in this packet"));
            }
            let x_cm = cursor.field_decimal(b'x', "'x'", "a number after 'x'")?;
            let y_cm = cursor.field_decimal(b'y', "'y'", "a number after 'y'")?;
            let z_cm = cursor.field_decimal(b'z', "'z'", "a number after 'z'")?;
            let theta_deg = cursor.field_decimal(b't', "'t'", "a number after 't'")?;
            cursor.expect(b';', "';' after a marker")?;
            markers.push(MarkerPose {
                marker,
                x_cm,
                y_cm,
                z_cm,
                theta_deg,
            });
        }
        Ok(Self { markers })
    }

    /// [`Self::parse`] on a datagram's bytes; non-UTF-8 is an error.
    pub fn parse_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::parse(lex::utf8(bytes)?)
    }
}

impl fmt::Display for LocalisationPacket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for m in &self.markers {
            write!(
                f,
                "i{}x{}y{}z{}t{};",
                m.marker,
                format_decimal(m.x_cm, POSITION_DECIMALS),
                format_decimal(m.y_cm, POSITION_DECIMALS),
                format_decimal(m.z_cm, POSITION_DECIMALS),
                format_decimal(m.theta_deg, ANGLE_DECIMALS)
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIG_3_8: &str = "i23x0y117z194t-76;i33x0y0z194t90;i43x50y50z194t180;";

    fn pose(marker: u32, x_cm: f64, y_cm: f64, theta_deg: f64) -> MarkerPose {
        MarkerPose {
            marker,
            x_cm,
            y_cm,
            z_cm: 194.0,
            theta_deg,
        }
    }

    #[test]
    fn parses_and_formats_the_thesis_example() {
        let packet = LocalisationPacket::parse(FIG_3_8).unwrap();
        assert_eq!(
            packet.markers,
            vec![
                pose(23, 0.0, 117.0, -76.0),
                pose(33, 0.0, 0.0, 90.0),
                pose(43, 50.0, 50.0, 180.0)
            ]
        );
        assert_eq!(packet.to_string(), FIG_3_8);
        assert_eq!(
            LocalisationPacket::parse_bytes(FIG_3_8.as_bytes()),
            Ok(packet)
        );
    }

    #[test]
    fn decimals_and_negatives_round_trip_at_one_decimal() {
        let packet = LocalisationPacket {
            markers: vec![MarkerPose {
                marker: 7,
                x_cm: -12.3,
                y_cm: 0.5,
                z_cm: 194.1,
                theta_deg: -179.9,
            }],
        };
        assert_eq!(packet.to_string(), "i7x-12.3y0.5z194.1t-179.9;");
        assert_eq!(LocalisationPacket::parse(&packet.to_string()), Ok(packet));
        // Finer values are rounded on the way out.
        let fine = LocalisationPacket {
            markers: vec![pose(1, 1.26, 2.0, 0.04)],
        };
        assert_eq!(fine.to_string(), "i1x1.3y2z194t0;");
    }

    #[test]
    fn an_empty_frame_is_the_empty_packet() {
        assert_eq!(
            LocalisationPacket::parse(""),
            Ok(LocalisationPacket::default())
        );
        assert_eq!(LocalisationPacket::default().to_string(), "");
    }

    #[test]
    fn errors_name_the_offset() {
        for (text, offset, expected) in [
            ("i23x0y117z194t-76", 17, "';' after a marker"),
            ("i23x0y117z194t-76;junk", 18, "'i' or end of packet"),
            ("i23x0ya", 6, "a number after 'y'"),
            (
                "i23x0y1z1t1;i23x0y1z1t1;",
                12,
                "a marker id not already in this packet",
            ),
            ("ix0", 1, "a marker id after 'i'"),
            ("i1y0", 2, "'x'"),
            ("i1x1.y", 5, "a digit after the decimal point"),
            ("I23x0y117z194t-76;", 0, "'i' or end of packet"),
        ] {
            let err = LocalisationPacket::parse(text).unwrap_err();
            assert_eq!(
                (err.offset, err.expected),
                (offset, expected),
                "{text}: {err}"
            );
        }
        let err = LocalisationPacket::parse("i23x0ya").unwrap_err();
        assert_eq!(
            err.to_string(),
            "at byte 6: expected a number after 'y', found 'a'"
        );
    }

    #[test]
    fn at_most_64_markers() {
        let packet = LocalisationPacket {
            markers: (0..64).map(|i| pose(i, 1.0, 2.0, 3.0)).collect(),
        };
        let text = packet.to_string();
        assert_eq!(LocalisationPacket::parse(&text), Ok(packet));
        let one_more = format!("{text}i64x1y2z194t3;");
        let err = LocalisationPacket::parse(&one_more).unwrap_err();
        assert_eq!(
            (err.offset, err.expected),
            (text.len(), "end of packet after 64 markers")
        );
    }
}
