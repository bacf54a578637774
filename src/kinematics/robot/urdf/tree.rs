//! A parsed URDF's tree (links, joints, geometry, in mm) and the limits on what one may hold.

use crate::kinematics::robot::frame::Frame;
use crate::math::{Real, Vec3};

/// Largest URDF text accepted (bytes).
pub const MAX_URDF_BYTES: usize = 1 << 20;
/// Most links (and joints) in one URDF.
pub const MAX_URDF_LINKS: usize = 512;
/// Most `<collision>` elements in one URDF.
pub const MAX_URDF_COLLISIONS: usize = 4096;

/// Longest link name (characters).
pub const MAX_LINK_NAME: usize = 128;
/// Largest `<limit velocity>` of a movable joint (rad/s), as for a D-H arm's `max_velocity`.
pub const MAX_JOINT_VELOCITY: Real = 1.0e6;

/// Smallest `<mesh scale>` factor on an axis (absolute value; a mesh in µm is 1e-6).
pub const MIN_MESH_SCALE: Real = 1e-6;
/// Largest `<mesh scale>` factor on an axis (absolute value).
pub const MAX_MESH_SCALE: Real = 1e3;

/// One collision shape of a link, in the link frame (mm).
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfGeometry {
    /// `<sphere radius>`.
    Sphere {
        /// Radius (mm).
        radius: Real,
    },
    /// `<box size>`, centred.
    Box {
        /// Edge lengths (mm).
        size: [Real; 3],
    },
    /// `<cylinder radius length>`, axis along the local z, centred.
    Cylinder {
        /// Radius (mm).
        radius: Real,
        /// Length (mm).
        length: Real,
    },
    /// `<mesh filename scale>`; the scale is applied with the metre-to-mm factor.
    Mesh {
        /// The file name exactly as in the URDF.
        filename: String,
        /// Per-axis scale (unitless).
        scale: [Real; 3],
    },
}

/// A `<collision>` element: its origin in the link frame (mm) and its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfCollision {
    /// Shape pose in the link frame (mm).
    pub origin: Frame,
    /// The shape.
    pub geometry: UrdfGeometry,
}

/// A `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfLink {
    /// The link's name.
    pub name: String,
    /// Its collision shapes.
    pub collisions: Vec<UrdfCollision>,
}

/// A joint's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Revolute with limits.
    Revolute,
    /// Revolute without limits.
    Continuous,
    /// Rigid.
    Fixed,
    /// Sliding along the axis (position in m).
    Prismatic,
    /// Six degrees of freedom (not supported in a planning chain).
    Floating,
    /// Planar (not supported in a planning chain).
    Planar,
}

impl JointKind {
    /// True for the joints that move in a chain: revolute, continuous, prismatic.
    pub fn moves(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous | Self::Prismatic)
    }

    /// The URDF `type` word.
    pub fn word(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Continuous => "continuous",
            Self::Fixed => "fixed",
            Self::Prismatic => "prismatic",
            Self::Floating => "floating",
            Self::Planar => "planar",
        }
    }
}

/// `<mimic joint multiplier offset>`: this joint's position is `multiplier · q_master + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the master joint (after following mimic chains: never itself a mimic joint).
    pub master: usize,
    /// Multiplier (unitless; default 1).
    pub multiplier: Real,
    /// Offset (rad or m; default 0).
    pub offset: Real,
}

/// A `<joint>`: `T = origin · Rot(axis, q)` from the parent link frame to the child's.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfJoint {
    /// The joint's name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// `<origin>` (mm).
    pub origin: Frame,
    /// Unit `<axis>` (default x; ignored on fixed, floating and planar joints, as urdfdom does).
    pub axis: Vec3,
    /// `<limit lower upper>` (rad, or m for prismatic), if given.
    pub position: Option<(Real, Real)>,
    /// `<limit velocity>` (rad/s, or m/s for prismatic), if given and positive.
    pub velocity: Option<Real>,
    /// `<mimic>`, resolved to a master that is not itself a mimic joint.
    pub mimic: Option<Mimic>,
}

/// A parsed URDF: a tree of links joined by joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Urdf {
    /// The robot's name.
    pub name: String,
    /// Links in document order.
    pub links: Vec<UrdfLink>,
    /// Joints in document order.
    pub joints: Vec<UrdfJoint>,
    /// Index of the root link (the world frame).
    pub root: usize,
    /// Per link, the index of the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
}

impl Urdf {
    /// Index of the link called `name`.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The joints from the root link down to `link`, root first.
    pub fn path_to(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint[at] {
            path.push(j);
            at = self.joints[j].parent;
        }
        path.reverse();
        path
    }

    /// Links with no child joint (candidates for the tip), in document order.
    pub fn leaves(&self) -> Vec<usize> {
        (0..self.links.len()).filter(|&l| !self.joints.iter().any(|j| j.parent == l)).collect()
    }
}
