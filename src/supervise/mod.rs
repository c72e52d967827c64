//! The Supervisor of the Central Control Module (thesis 4): the Planning Supervision
//! Sub-Module decides when robots have drifted far enough from their plan to replan (4.1). The
//! Communication Supervision Sub-Module and Recovery Mode (4.2, 5) follow in their own files.

pub mod association;
pub mod planning;
