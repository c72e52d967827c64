//! Wire formats. This module is the one owner of each packet layout; domain types are
//! converted at this edge and never cross the wire as they are.

pub mod command;
