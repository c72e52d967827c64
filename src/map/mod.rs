//! The shop-floor graph: nodes, links and stations (thesis 3.2.2), its XML file and the Map
//! Decomposition Module that splits long links; the Moving AI benchmark grids as graphs.

mod decompose;
mod file;
mod graph;
pub mod movingai;

pub use decompose::{decompose, DecomposeError};
pub use file::{parse_map, read_map, write_map, MapError, MapErrorKind};
pub use graph::{GraphError, Link, Map, MapBuilder, Node, NodeId, NodeIdx, StationId};
