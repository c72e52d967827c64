//! The command packet the Central Control Module sends to the Robot Control Module
//! (thesis 3.4.2, Fig. 3.10): `N1P1S3I1X0.2Y0.5D2I2X0.2Y0.65D2I3X0.2Y0.8D2T0F`.
//! Header: robot id N, priority P, step count S. Body: per step its number I, X and Y in metres
//! and the compass direction D (0-7). Trailer: T1 if the robot is at its final destination, else
//! T0, then the terminator F. A finished robot gets `S0` and no body.

use crate::control::CommandList;
use crate::geometry::{format_decimal, Heading};
use std::fmt;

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
    /// The packet that carries a command list to robot `robot` (the domain-to-wire edge).
    pub fn from_list(robot: u32, priority: u32, list: &CommandList) -> Self {
        let steps = list
            .steps
            .iter()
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
}

impl fmt::Display for CommandPacket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "N{}P{}S{}", self.robot, self.priority, self.steps.len())?;
        for s in &self.steps {
            write!(
                f,
                "I{}X{}Y{}D{}",
                s.index,
                format_decimal(s.x_m, 3),
                format_decimal(s.y_m, 3),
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
}
