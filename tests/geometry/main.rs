//! Geometry tests: collision checks, the planning scene, point shapes.

mod collision_check;
mod planning_scene;
mod point_shapes;
