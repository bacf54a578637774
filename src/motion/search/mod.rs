//! Joint-path search: arm-mode waypoints scored against the collision model, RRT-Connect, and
//! path shortening.

pub mod arm_objective;
pub mod arm_plan;
pub mod nearest;
pub mod rrt_connect;
pub mod shorten;
