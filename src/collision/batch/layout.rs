//! The robot laid out for the batched core, in `f32`: the chain's joints (fixed origin, then
//! the turn or slide), every ball (its moving frame, its centre in that frame, its radius, and
//! whether it *is* the body or only covers one), the ball holding each link's balls, and the
//! checked self pairs by link pair, as [`RobotBodies`] keeps them (SRDF-disabled pairs and
//! the planning scene's allowed collisions already left out there).

use super::lanes::{Lanes, WIDTH};
use crate::collision::bodies::RobotBodies;
use crate::kinematics::JointMotion;
use crate::math::{Real, Vec3};

/// One ball of the robot as the batched core checks it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoreBall {
    /// The chain's moving frame carrying it (0 = world).
    pub frame: usize,
    /// Centre in that frame (mm).
    pub center: Vec3,
    /// Radius (mm).
    pub radius: Real,
    /// True when the ball is the body itself (a hit is a collision); false for a ball covering
    /// a body (a hit means "near: ask the exact check").
    pub exact: bool,
}

/// Every ball of `bodies`, in body order, or `None` when a body is neither a ball nor covered
/// by balls (then the batched core declines).
pub fn robot_balls(bodies: &RobotBodies) -> Option<Vec<CoreBall>> {
    bodies
        .bodies
        .iter()
        .map(|b| b.ball.map(|radius| CoreBall { frame: b.frame, center: b.center, radius, exact: true }))
        .collect()
}

/// How a joint moves its child frame, in `f32`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Turn {
    /// About ±x (the sign of the axis).
    X(f32),
    /// About ±y.
    Y(f32),
    /// About ±z.
    Z(f32),
    /// About a general unit axis.
    Axis([f32; 3]),
    /// Sliding along a unit axis (mm per unit of the variable).
    Slide([f32; 3]),
}

/// One chain joint in `f32`: `T = O · motion(scale · q[var] + offset)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneJoint {
    /// The origin's rotation, by rows.
    pub rotation: [[f32; 3]; 3],
    /// The origin's translation (mm).
    pub translation: [f32; 3],
    /// The motion.
    pub turn: Turn,
    /// The variable read.
    pub var: usize,
    /// Its multiplier.
    pub scale: f32,
    /// Its offset (rad or m).
    pub offset: f32,
}

/// One ball in `f32`: frame, centre in it (mm), radius (mm), exact or covering.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneBall {
    /// Moving frame.
    pub frame: usize,
    /// Centre in the frame (mm).
    pub center: [f32; 3],
    /// Radius (mm).
    pub radius: f32,
    /// The ball is the body.
    pub exact: bool,
}

/// The balls of one link: `balls[start..end]` on one frame, and a ball holding them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneGroup {
    /// First ball.
    pub start: usize,
    /// One past the last ball.
    pub end: usize,
    /// The holding ball (its centre in the group's frame, mm).
    pub hold: LaneBall,
}

/// The checked pairs between two groups: `pairs[start..end]`, the links' insets added (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneBlock {
    /// First group.
    pub a: usize,
    /// Second group.
    pub b: usize,
    /// First pair.
    pub start: usize,
    /// One past the last pair.
    pub end: usize,
    /// Insets added (mm).
    pub inset: f32,
}

/// The robot for the batched core.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Chain joints, base first.
    pub joints: Vec<LaneJoint>,
    /// Planned variables.
    pub dof: usize,
    /// Balls, in body order.
    pub balls: Vec<LaneBall>,
    /// Per link with balls.
    pub groups: Vec<LaneGroup>,
    /// Checked self pairs (ball indices).
    pub pairs: Vec<(usize, usize)>,
    /// Pairs by link pair.
    pub blocks: Vec<LaneBlock>,
    /// Smallest ball radius (mm).
    pub smallest_radius: Real,
    /// The groups' holding-ball radii, [`WIDTH`] groups per entry (mm; 0 past the last).
    pub hold_radii: Vec<Lanes<WIDTH>>,
    /// The blocks' holding-ball reach `r_a + r_b − inset`, [`WIDTH`] blocks per entry (mm; 0
    /// past the last).
    pub block_reach: Vec<Lanes<WIDTH>>,
}

fn f32s(v: &Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

impl Layout {
    /// The layout of `bodies`, `None` when [`robot_balls`] declines.
    pub fn new(bodies: &RobotBodies) -> Option<Self> {
        let balls = robot_balls(bodies)?;
        let joints = bodies
            .chain
            .joints
            .iter()
            .map(|j| {
                let r = &j.origin.rotation;
                let k = &j.axis;
                let turn = match j.motion {
                    JointMotion::Prismatic => Turn::Slide(f32s(&(k * crate::kinematics::robot::chain::MM_PER_M))),
                    JointMotion::Revolute if k.y == 0.0 && k.z == 0.0 => Turn::X(k.x.signum() as f32),
                    JointMotion::Revolute if k.x == 0.0 && k.z == 0.0 => Turn::Y(k.y.signum() as f32),
                    JointMotion::Revolute if k.x == 0.0 && k.y == 0.0 => Turn::Z(k.z.signum() as f32),
                    JointMotion::Revolute => Turn::Axis(f32s(k)),
                };
                LaneJoint {
                    rotation: std::array::from_fn(|a| std::array::from_fn(|b| r[(a, b)] as f32)),
                    translation: f32s(&j.origin.origin),
                    turn,
                    var: j.var,
                    scale: j.scale as f32,
                    offset: j.offset as f32,
                }
            })
            .collect();
        let lane = |b: &CoreBall| LaneBall {
            frame: b.frame,
            center: f32s(&b.center),
            radius: b.radius as f32,
            exact: b.exact,
        };
        let groups: Vec<LaneGroup> = bodies
            .groups
            .iter()
            .zip(&bodies.group_balls)
            .map(|(&(start, end), g)| LaneGroup {
                start,
                end,
                hold: lane(&CoreBall { frame: g.frame, center: g.center, radius: g.radius, exact: false }),
            })
            .collect();
        let blocks: Vec<LaneBlock> = bodies
            .pair_blocks
            .iter()
            .map(|b| LaneBlock { a: b.a, b: b.b, start: b.start, end: b.end, inset: b.inset as f32 })
            .collect();
        let smallest_radius = balls.iter().map(|b| b.radius).fold(Real::INFINITY, Real::min);
        let mut hold_radii = vec![[0.0; WIDTH]; groups.len().div_ceil(WIDTH)];
        for (g, group) in groups.iter().enumerate() {
            hold_radii[g / WIDTH][g % WIDTH] = group.hold.radius;
        }
        let mut block_reach = vec![[0.0; WIDTH]; blocks.len().div_ceil(WIDTH)];
        for (k, b) in blocks.iter().enumerate() {
            block_reach[k / WIDTH][k % WIDTH] = groups[b.a].hold.radius + groups[b.b].hold.radius - b.inset;
        }
        Some(Self {
            joints,
            dof: bodies.dof(),
            balls: balls.iter().map(lane).collect(),
            groups,
            pairs: bodies.pairs.clone(),
            blocks,
            smallest_radius,
            hold_radii,
            block_reach,
        })
    }
}
