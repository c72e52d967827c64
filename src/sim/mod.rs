//! The deterministic physical layer of the simulated fleet: robot bodies with differential-drive
//! kinematics ([`kinematics`]), seeded wheel and camera noise ([`noise`]), collision geometry
//! ([`footprint`]), seeded fault injection (dead zones and packet faults, [`faults`]) and the
//! virtual clock the whole simulation steps on ([`clock`]). [`floor::Floor`] puts the physical
//! part together (bodies, scanners, camera, zones: what `agv sim-fleet` serves), and
//! [`world::World`] runs it with the central and the robot controllers in one process. Nothing
//! here reads the wall clock or uses a global random generator, and only the fault file's owner
//! (`faults::file`) reads a file: a run is a function of its seed, so a scenario replays tick
//! for tick.

pub mod clock;
pub mod faults;
pub mod floor;
pub mod footprint;
pub mod kinematics;
pub mod noise;
pub mod outcome;
pub mod scanner;
pub mod world;

pub use clock::{Tick, CONTROL_PERIOD_MS, LOCALISATION_PERIOD_MS, TICK_MS, TICK_S};
pub use faults::{
    load_faults, parse_faults, Activity, CentralRestart, FaultFileError, FaultInjector, FaultSet,
    FaultZone, PacketFaults, PacketShim, ZoneArea, ZoneKind,
};
pub use floor::{CameraFix, Floor, FloorConfig, FloorTick, Odometry, UnknownRobot};
pub use footprint::{footprint, footprints_intersect, overlapping_pairs, ContactCounter};
pub use kinematics::{
    integrate_arc, Body, BodyParams, WheelCommand, WheelDisturbance, NOMINAL_WHEEL_SPEED_MPS,
};
pub use noise::{Noise, NoiseParams};
pub use outcome::{Outcome, StuckReason, StuckRobot};
pub use world::{RunSummary, TickOutcome, World, WorldConfig};
