//! The Supervisor of the Central Control Module (thesis 4): the Planning Supervision
//! Sub-Module decides when robots have drifted far enough from their plan to replan (4.1); the
//! Communication Supervision Sub-Module maps where robots go silent (4.2); Recovery Mode brings
//! back a robot that ended its mission silent inside a fault (5.1).

pub mod association;
pub mod communication;
pub mod planning;
pub mod recovery;
