//! Wire formats. This module is the one owner of each packet layout; domain types are
//! converted at this edge and never cross the wire as they are.
//!
//! | packet | from -> to | owner |
//! |---|---|---|
//! | localisation `i23x0y117z194t-76;` (thesis Fig. 3.8) | camera -> central, robots | [`localisation`] |
//! | command list `N1P1S3I1X0.2..T0F` (thesis Fig. 3.10) | central -> robot | [`command`] |
//! | wheel speeds `W1L40.9R38.2F` (ours) | Robot Control Module -> motor board | [`wheels`] |
//! | odometry `O1L1234.5R1230.1T52340F` (ours) | motor board -> Robot Control Module | [`odometry`] |
//! | envelope `E<epoch>Q<counter>\|<packet>\|H<mac>` (ours) | around every datagram of ours | [`sequence`], MAC in [`auth`] |
//!
//! Every parser reads with the one cursor in [`lex`], is total (no input panics it), rejects
//! trailing bytes, and enforces the caps of [`limits`]. Nothing here does I/O or reads a clock.

pub mod auth;
pub mod command;
pub mod lex;
pub mod limits;
pub mod localisation;
pub mod odometry;
pub mod sequence;
pub mod wheels;
pub mod wire;

pub use lex::ParseError;
