//! `fleet.toml`: where each module of the thesis's Fig. 3.1 listens and sends, which ArUco
//! marker is which robot, the timing of the loops, and the command key.
//!
//! ```toml
//! mission = "missions/test-a.toml"     # relative to this file; `--mission` overrides it
//!
//! [timing]                             # thesis 3.3, 3.4.2, 3.4.3, 4.2.1
//! localisation_period_ms = 170         # camera frame
//! control_period_ms = 80               # central and robot-control cycle
//! lost_after_frames = 3                # frames without a pose: lost (central)
//! offline_after_cycles = 4             # cycles without a list: offline (robot control)
//! time_scale = 1.0                     # simulated seconds per wall second, every process
//!
//! [central]
//! bind = "127.0.0.1:47100"             # localisation packets in
//! console = "unix:central.console"    # consoles attach here: a Unix socket (owner-only,
//!                                      # relative to this file) or "HOST:PORT" (TCP, keyed)
//! journal = "central.journal"          # relative to this file
//!
//! [robot_control]
//! bind = "127.0.0.1:47110"             # command, localisation and odometry packets in
//!
//! [sim_fleet]
//! bus = "127.0.0.1:47120"              # the robots' on-board bus: wheel commands in
//! control = "127.0.0.1:47124"          # operator fault zones in (from the central's consoles)
//!
//! [camera]
//! send_to = ["127.0.0.1:47100", "127.0.0.1:47110"]   # default: central and robot control
//!
//! [[robots]]
//! id = 1
//! aruco = 23
//! address = "127.0.0.1:47121"          # the robot: wheel commands in, odometry out
//!
//! [security]
//! command_key = "00112233..."          # optional, hex: HMAC-SHA256 on command packets
//! console_key = "8899aabb..."          # hex: a TCP console port takes only commands signed
//!                                      # with it (without it, TCP consoles may only watch)
//! ```
//!
//! Errors name the file, the line and the field, as the mission and fault files do.

use crate::console::wire::ConsoleEndpoint;
use crate::toml_position::{line_at, locate};
use serde::Deserialize;
use std::collections::BTreeSet;
use std::fmt;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A checked `fleet.toml`.
#[derive(Clone, Debug, PartialEq)]
pub struct FleetConfig {
    /// Where the file was read from (relative paths in it are relative to its folder).
    pub path: PathBuf,
    pub mission: Option<PathBuf>,
    pub timing: Timing,
    pub central: CentralNet,
    pub robot_control: RobotControlNet,
    /// Where the (real or simulated) overhead camera sends its Fig. 3.8 packets.
    pub camera_send_to: Vec<SocketAddr>,
    /// The robots' on-board bus: the Robot Control Module sends wheel commands here, and the
    /// robots answer with odometry (the simulated fleet binds it).
    pub sim_fleet_bus: SocketAddr,
    /// Where the simulated fleet takes operator fault zones (a console attached to the central
    /// injects them there; a real floor has no such port).
    pub sim_fleet_control: SocketAddr,
    pub robots: Vec<RobotNet>,
    /// The HMAC-SHA256 key of command packets, if set.
    pub command_key: Option<Vec<u8>>,
    /// The key a TCP console port's commands are signed with (`console::wire::SignedCommand`);
    /// without it a TCP port takes no commands.
    pub console_key: Option<Vec<u8>>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    pub localisation_period_ms: u32,
    pub control_period_ms: u32,
    pub lost_after_frames: u32,
    pub offline_after_cycles: u32,
    /// Simulated seconds per wall second; every process of a fleet must use the same.
    pub time_scale: f64,
}

impl Default for Timing {
    /// The thesis's timing (3.3: 170 ms frames; 3.4.2: 80 ms cycles; 4.2.1: 3 frames; 3.4.3:
    /// 4 cycles), in real time.
    fn default() -> Self {
        Self {
            localisation_period_ms: 170,
            control_period_ms: 80,
            lost_after_frames: 3,
            offline_after_cycles: 4,
            time_scale: 1.0,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct CentralNet {
    pub bind: SocketAddr,
    /// A Unix socket's path is as written (`FleetConfig::resolve` places it beside the file).
    pub console: ConsoleEndpoint,
    pub journal: PathBuf,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotControlNet {
    pub bind: SocketAddr,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotNet {
    pub id: u32,
    pub aruco: u32,
    pub address: SocketAddr,
}

impl FleetConfig {
    /// The robot a marker id stands for.
    pub fn robot_of_marker(&self, aruco: u32) -> Option<u32> {
        self.robots.iter().find(|r| r.aruco == aruco).map(|r| r.id)
    }

    pub fn robot(&self, id: u32) -> Option<&RobotNet> {
        self.robots.iter().find(|r| r.id == id)
    }

    /// A path of the file made absolute against the file's folder.
    pub fn resolve(&self, relative: &Path) -> PathBuf {
        if relative.is_absolute() {
            relative.to_owned()
        } else {
            self.path.parent().unwrap_or(Path::new(".")).join(relative)
        }
    }
}

/// A bad `fleet.toml`: `file:line: field: problem`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    pub path: PathBuf,
    pub line: Option<u32>,
    pub field: String,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": {}: {}", self.field, self.message)
    }
}

impl std::error::Error for ConfigError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    mission: Option<String>,
    timing: Option<RawTiming>,
    central: Option<RawCentral>,
    robot_control: Option<RawRobotControl>,
    camera: Option<RawCamera>,
    sim_fleet: Option<RawSimFleet>,
    #[serde(default)]
    robots: Vec<RawRobot>,
    security: Option<RawSecurity>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTiming {
    localisation_period_ms: Option<Spanned<u32>>,
    control_period_ms: Option<Spanned<u32>>,
    lost_after_frames: Option<Spanned<u32>>,
    offline_after_cycles: Option<Spanned<u32>>,
    time_scale: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCentral {
    bind: Option<Spanned<String>>,
    console: Option<Spanned<String>>,
    journal: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobotControl {
    bind: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimFleet {
    bus: Option<Spanned<String>>,
    control: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    send_to: Option<Vec<Spanned<String>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    id: Spanned<u32>,
    aruco: Spanned<u32>,
    address: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSecurity {
    command_key: Option<Spanned<String>>,
    console_key: Option<Spanned<String>>,
}

pub const DEFAULT_CENTRAL_BIND: &str = "127.0.0.1:47100";
/// Consoles attach on a Unix socket beside the fleet file by default: only its owner (the
/// user running `agv central`, and whoever logs in as them over SSH) can open it.
pub const DEFAULT_CONSOLE_BIND: &str = "unix:central.console";
pub const DEFAULT_ROBOT_CONTROL_BIND: &str = "127.0.0.1:47110";
pub const DEFAULT_SIM_FLEET_BUS: &str = "127.0.0.1:47120";
pub const DEFAULT_SIM_FLEET_CONTROL: &str = "127.0.0.1:47124";

/// Reads and checks a fleet file.
pub fn load_fleet_config(path: &Path) -> Result<FleetConfig, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        path: path.to_owned(),
        line: None,
        field: "file".into(),
        message: format!("cannot read the file: {e}"),
    })?;
    parse_fleet_config(&text, path)
}

/// Parses fleet TOML; `path` labels errors and anchors relative paths.
pub fn parse_fleet_config(text: &str, path: &Path) -> Result<FleetConfig, ConfigError> {
    let raw: RawConfig = toml::from_str(text).map_err(|e| {
        let at = locate(text, &e);
        ConfigError {
            path: path.to_owned(),
            line: at.line,
            field: at.field,
            message: at.message,
        }
    })?;
    let check = Checker { text, path };
    let defaults = Timing::default();
    let timing = match &raw.timing {
        None => defaults,
        Some(t) => Timing {
            localisation_period_ms: check.positive(
                &t.localisation_period_ms,
                defaults.localisation_period_ms,
                "timing.localisation_period_ms",
            )?,
            control_period_ms: check.positive(
                &t.control_period_ms,
                defaults.control_period_ms,
                "timing.control_period_ms",
            )?,
            lost_after_frames: check.positive(
                &t.lost_after_frames,
                defaults.lost_after_frames,
                "timing.lost_after_frames",
            )?,
            offline_after_cycles: check.positive(
                &t.offline_after_cycles,
                defaults.offline_after_cycles,
                "timing.offline_after_cycles",
            )?,
            time_scale: match &t.time_scale {
                None => defaults.time_scale,
                Some(s) if s.get_ref().is_finite() && (0.01..=100.0).contains(s.get_ref()) => {
                    *s.get_ref()
                }
                Some(s) => {
                    return Err(check.error(
                        s.span().start,
                        "timing.time_scale",
                        format!(
                            "expected 0.01 to 100 (simulated seconds per wall second), found {}",
                            s.get_ref()
                        ),
                    ))
                }
            },
        },
    };
    let central = raw.central.as_ref();
    let central = CentralNet {
        bind: check.address(
            central.and_then(|c| c.bind.as_ref()),
            DEFAULT_CENTRAL_BIND,
            "central.bind",
        )?,
        console: check.console(central.and_then(|c| c.console.as_ref()))?,
        journal: PathBuf::from(
            central
                .and_then(|c| c.journal.clone())
                .unwrap_or_else(|| "central.journal".into()),
        ),
    };
    let robot_control = RobotControlNet {
        bind: check.address(
            raw.robot_control.as_ref().and_then(|r| r.bind.as_ref()),
            DEFAULT_ROBOT_CONTROL_BIND,
            "robot_control.bind",
        )?,
    };
    let sim_fleet_bus = check.address(
        raw.sim_fleet.as_ref().and_then(|s| s.bus.as_ref()),
        DEFAULT_SIM_FLEET_BUS,
        "sim_fleet.bus",
    )?;
    let sim_fleet_control = check.address(
        raw.sim_fleet.as_ref().and_then(|s| s.control.as_ref()),
        DEFAULT_SIM_FLEET_CONTROL,
        "sim_fleet.control",
    )?;
    let camera_send_to = match raw.camera.as_ref().and_then(|c| c.send_to.as_ref()) {
        None => vec![central.bind, robot_control.bind],
        Some(list) => list
            .iter()
            .map(|a| check.address(Some(a), "", "camera.send_to"))
            .collect::<Result<_, _>>()?,
    };
    if raw.robots.is_empty() {
        return Err(ConfigError {
            path: path.to_owned(),
            line: None,
            field: "robots".into(),
            message: "expected at least one [[robots]] table (id, aruco, address)".into(),
        });
    }
    let mut robots = Vec::new();
    let (mut ids, mut markers, mut addresses) = (BTreeSet::new(), BTreeSet::new(), BTreeSet::new());
    for (i, r) in raw.robots.iter().enumerate() {
        let robot = RobotNet {
            id: *r.id.get_ref(),
            aruco: *r.aruco.get_ref(),
            address: check.address(Some(&r.address), "", &format!("robots[{i}].address"))?,
        };
        if !ids.insert(robot.id) {
            return Err(check.error(
                r.id.span().start,
                &format!("robots[{i}].id"),
                format!("robot {} is listed twice", robot.id),
            ));
        }
        if !markers.insert(robot.aruco) {
            return Err(check.error(
                r.aruco.span().start,
                &format!("robots[{i}].aruco"),
                format!("marker {} already stands for another robot", robot.aruco),
            ));
        }
        if !addresses.insert(robot.address) {
            return Err(check.error(
                r.address.span().start,
                &format!("robots[{i}].address"),
                format!("{} is another robot's address", robot.address),
            ));
        }
        robots.push(robot);
    }
    let command_key = match raw.security.as_ref().and_then(|s| s.command_key.as_ref()) {
        None => None,
        Some(key) => Some(check.hex_key(key, "security.command_key")?),
    };
    let console_key = match raw.security.as_ref().and_then(|s| s.console_key.as_ref()) {
        None => None,
        Some(key) => Some(check.hex_key(key, "security.console_key")?),
    };
    Ok(FleetConfig {
        path: path.to_owned(),
        mission: raw.mission.map(PathBuf::from),
        timing,
        central,
        robot_control,
        camera_send_to,
        sim_fleet_bus,
        sim_fleet_control,
        robots,
        command_key,
        console_key,
    })
}

struct Checker<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Checker<'_> {
    fn error(&self, offset: usize, field: &str, message: String) -> ConfigError {
        ConfigError {
            path: self.path.to_owned(),
            line: Some(line_at(self.text, offset)),
            field: field.into(),
            message,
        }
    }

    fn positive(
        &self,
        value: &Option<Spanned<u32>>,
        default: u32,
        field: &str,
    ) -> Result<u32, ConfigError> {
        match value {
            None => Ok(default),
            Some(v) if *v.get_ref() > 0 => Ok(*v.get_ref()),
            Some(v) => Err(self.error(
                v.span().start,
                field,
                "expected a whole number above 0, found 0".into(),
            )),
        }
    }

    fn address(
        &self,
        value: Option<&Spanned<String>>,
        default: &str,
        field: &str,
    ) -> Result<SocketAddr, ConfigError> {
        let (text, offset) = match value {
            Some(v) => (v.get_ref().as_str(), Some(v.span().start)),
            None => (default, None),
        };
        text.parse().map_err(|_| ConfigError {
            path: self.path.to_owned(),
            line: offset.map(|o| line_at(self.text, o)),
            field: field.into(),
            message: format!(
                "expected an address like \"127.0.0.1:47100\"{}, found {text:?}",
                if field == "central.console" {
                    " or \"unix:PATH\""
                } else {
                    ""
                }
            ),
        })
    }

    /// `[central] console`: `unix:PATH` or a TCP address.
    fn console(&self, value: Option<&Spanned<String>>) -> Result<ConsoleEndpoint, ConfigError> {
        let text = value.map_or(DEFAULT_CONSOLE_BIND, |v| v.get_ref().as_str());
        match ConsoleEndpoint::parse(text) {
            ConsoleEndpoint::Unix(path) if path.as_os_str().is_empty() => Err(ConfigError {
                path: self.path.to_owned(),
                line: value.map(|v| line_at(self.text, v.span().start)),
                field: "central.console".into(),
                message: "expected a socket path after \"unix:\"".into(),
            }),
            ConsoleEndpoint::Unix(path) => Ok(ConsoleEndpoint::Unix(path)),
            ConsoleEndpoint::Tcp(_) => self
                .address(value, DEFAULT_CONSOLE_BIND, "central.console")
                .map(|a| ConsoleEndpoint::Tcp(a.to_string())),
        }
    }

    /// The key as bytes, checked as `proto::auth` will use it (16 to 64 bytes of hex).
    fn hex_key(&self, key: &Spanned<String>, field: &str) -> Result<Vec<u8>, ConfigError> {
        let text = key.get_ref().trim();
        crate::proto::auth::AuthKey::from_hex(text).map_err(|e| {
            self.error(
                key.span().start,
                field,
                format!("expected 32 to 128 hex digits (a 16- to 64-byte key): {e}"),
            )
        })?;
        Ok((0..text.len())
            .step_by(2)
            .filter_map(|i| u8::from_str_radix(&text[i..i + 2], 16).ok())
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
mission = "missions/test-a.toml"

[timing]
time_scale = 4.0

[[robots]]
id = 1
aruco = 23
address = "127.0.0.1:47121"

[[robots]]
id = 2
aruco = 33
address = "127.0.0.1:47122"
"#;

    fn parse(text: &str) -> Result<FleetConfig, ConfigError> {
        parse_fleet_config(text, Path::new("/plant/fleet.toml"))
    }

    #[test]
    fn defaults_are_the_thesis_timing_on_loopback() {
        let config = parse(GOOD).unwrap();
        assert_eq!(config.timing.localisation_period_ms, 170);
        assert_eq!(config.timing.control_period_ms, 80);
        assert_eq!(config.timing.time_scale, 4.0);
        assert_eq!(config.central.bind, DEFAULT_CENTRAL_BIND.parse().unwrap());
        assert_eq!(
            config.camera_send_to,
            vec![config.central.bind, config.robot_control.bind]
        );
        assert_eq!(config.robot_of_marker(33), Some(2));
        assert_eq!(
            config.resolve(Path::new("central.journal")),
            Path::new("/plant/central.journal")
        );
        assert_eq!(config.command_key, None);
    }

    #[test]
    fn errors_name_the_line_and_the_field() {
        let text = GOOD.replace("id = 2", "id = 1");
        let e = parse(&text).unwrap_err();
        assert_eq!(
            (e.line, e.field.as_str()),
            (Some(13), "robots[1].id"),
            "{e}"
        );
        let text = GOOD.replace("aruco = 33", "aruco = 23");
        assert_eq!(parse(&text).unwrap_err().field, "robots[1].aruco");
        let text = GOOD.replace("\"127.0.0.1:47122\"", "\"localhost\"");
        let e = parse(&text).unwrap_err();
        assert!(
            e.to_string()
                .contains("fleet.toml:15: robots[1].address: expected an address"),
            "{e}"
        );
        let text = GOOD.replace("time_scale = 4.0", "time_scale = 0.0");
        assert_eq!(parse(&text).unwrap_err().field, "timing.time_scale");
        let text = GOOD.replace("time_scale = 4.0", "tick = 1");
        assert!(parse(&text).unwrap_err().message.contains("unknown field"));
        let text = format!("{GOOD}\n[security]\ncommand_key = \"abc\"\n");
        assert_eq!(parse(&text).unwrap_err().field, "security.command_key");
    }

    #[test]
    fn a_command_key_is_read_as_hex() {
        let text = format!(
            "{GOOD}\n[security]\ncommand_key = \"{}\"\n",
            "0f".repeat(16)
        );
        assert_eq!(parse(&text).unwrap().command_key, Some(vec![0x0f; 16]));
    }

    #[test]
    fn a_fleet_needs_robots() {
        assert_eq!(parse("mission = \"m.toml\"\n").unwrap_err().field, "robots");
    }
}
