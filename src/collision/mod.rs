//! The world model: the robot's collision bodies (link capsules or URDF shapes) against the
//! obstacles and each other, continuous certificates of joint motions, and the discrete precheck.

pub mod batch;
pub mod bodies;
pub mod certificate;
pub mod clearance_bound;
pub mod covering;
pub mod fast;
pub mod model;
pub mod polyline;
pub mod precheck;
