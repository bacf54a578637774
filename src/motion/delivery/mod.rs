//! The last stage of every mode: a joint path (followed, LIN or sequenced) timed, sampled and
//! verified into the trajectory a cell executes, and its export formats.

pub mod deliver;
pub mod export;
pub mod follow;
pub mod lin;
pub mod sequence;
pub mod verify;
pub mod verify_clock;
pub mod waypoint_samples;
