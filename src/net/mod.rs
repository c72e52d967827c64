//! The thesis's architecture over the wire (Fig. 3.1): the Central Control Module, the Robot
//! Control Module and a simulated fleet with its camera as separate processes on UDP.
//!
//! Each process is a node (pure: datagrams and `now_s` in, datagrams out) inside a shell
//! (`shell`: tokio sockets, timers, signals, the journal file). `proto::wire` is the one place
//! where datagrams become domain values; `proto` owns the formats.

pub mod central_node;
pub mod clock;
pub mod config;
pub mod console_server;
pub mod impair;
pub mod robot_control_node;
pub mod shell;
pub mod sim_fleet_node;
