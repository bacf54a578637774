//! A [`RobotModel`] from a URDF (and optional SRDF): the planning chain, limits, collision
//! shapes from `<collision>` (meshes from the STL files given with the request) and the
//! self-collision pairs.

use std::collections::BTreeMap;

use parry3d_f64::math::Vector;
use parry3d_f64::shape::SharedShape;

use super::arm::{JointLimit, MAX_JOINTS};
use super::chain::{ChainJoint, KinematicChain};
use super::frame::Frame;
use super::srdf::{self, Srdf};
use super::stl;
use super::urdf::{self, JointKind, Urdf, UrdfGeometry};
use crate::kinematics::KinematicsError;
use crate::kinematics::robot::model::{LinkShape, RobotLink, RobotModel};
use crate::math::{Mat3, Real, TAU, Vec3};

/// Speed limit (rad/s) of a joint whose `<limit>` gives no velocity.
pub const DEFAULT_URDF_VELOCITY: Real = std::f64::consts::PI;
/// Acceleration limit (rad/s²) of every joint of a URDF arm without `max_acceleration`.
pub const DEFAULT_URDF_ACCELERATION: Real = 10.0;
/// Most triangles over all meshes of one robot.
pub const MAX_ROBOT_TRIANGLES: usize = 400_000;

/// What a URDF arm is built from: the texts, the choice of chain and the mesh files' bytes.
#[derive(Debug, Clone, Default)]
pub struct UrdfInput<'a> {
    /// The URDF text.
    pub urdf: &'a str,
    /// The SRDF text, if any.
    pub srdf: Option<&'a str>,
    /// The SRDF planning group naming the chain.
    pub group: Option<&'a str>,
    /// The chain's last link when no group is named.
    pub tip_link: Option<&'a str>,
    /// STL bytes by file name as written in the URDF.
    pub meshes: BTreeMap<String, Vec<u8>>,
    /// Acceleration limit per chain joint (rad/s²).
    pub max_acceleration: Option<&'a [Real]>,
    /// Jerk limit per chain joint (rad/s³).
    pub max_jerk: Option<&'a [Real]>,
}

fn field(f: &str, message: impl Into<String>) -> KinematicsError {
    KinematicsError::field(format!("arm.{f}"), message)
}

/// The chain's base and tip links.
fn chain_ends(u: &Urdf, s: Option<&Srdf>, input: &UrdfInput<'_>) -> Result<(usize, usize), KinematicsError> {
    let link = |name: &str, f: &str| {
        u.link(name).ok_or_else(|| field(f, format!("link \"{name}\" does not exist in the URDF")))
    };
    if let Some(group) = input.group {
        let s = s.ok_or_else(|| field("group", "a group needs an srdf"))?;
        let g = s.group(group).ok_or_else(|| {
            let names: Vec<&str> = s.groups.iter().map(|g| g.name.as_str()).collect();
            field("group", format!("the SRDF has no group \"{group}\" (it has: {})", names.join(", ")))
        })?;
        let (base, tip) =
            g.chain.as_ref().ok_or_else(|| field("group", format!("group \"{group}\" is not a <chain>")))?;
        return Ok((link(base, "srdf")?, link(tip, "srdf")?));
    }
    if let Some(tip) = input.tip_link {
        return Ok((u.root, link(tip, "tip_link")?));
    }
    let movable = |l: usize| u.path_to(l).iter().any(|&j| u.joints[j].kind != JointKind::Fixed);
    let leaves: Vec<usize> = u.leaves().into_iter().filter(|&l| movable(l)).collect();
    match leaves.as_slice() {
        [tip] => Ok((u.root, *tip)),
        _ => Err(field("tip_link", "the URDF has several branches: name the chain with tip_link or group")),
    }
}

fn joint_limit(u: &Urdf, j: usize) -> Result<(JointLimit, Real), KinematicsError> {
    let joint = &u.joints[j];
    let (min, max) = match (joint.kind, joint.position) {
        (JointKind::Revolute, Some((lo, hi))) => (lo, hi),
        _ => (-TAU, TAU),
    };
    if min >= max || min.abs() > 4.0 * TAU || max.abs() > 4.0 * TAU {
        return Err(field(
            "urdf",
            format!("joint \"{}\": limits [{min}, {max}] must satisfy lower < upper within ±8π", joint.name),
        ));
    }
    Ok((JointLimit { min, max }, joint.velocity.unwrap_or(DEFAULT_URDF_VELOCITY)))
}

/// Builds the chain: movable joints between base and tip turn; everything else is fixed at zero.
fn chain(u: &Urdf, base: usize, tip: usize) -> Result<(KinematicChain, Vec<usize>), KinematicsError> {
    let path = u.path_to(tip);
    let start = if base == u.root {
        0
    } else {
        let k = path.iter().position(|&j| u.joints[j].child == base).ok_or_else(|| {
            field("srdf", format!("link \"{}\" is not above \"{}\"", u.links[base].name, u.links[tip].name))
        })?;
        k + 1
    };
    let (mut joints, mut ids, mut acc) = (Vec::new(), Vec::new(), Frame::identity());
    for (k, &j) in path.iter().enumerate() {
        let joint = &u.joints[j];
        acc = acc.then(&joint.origin);
        let in_chain = k >= start;
        match joint.kind {
            JointKind::Revolute | JointKind::Continuous if in_chain => {
                joints.push(ChainJoint { name: joint.name.clone(), origin: acc, axis: joint.axis });
                ids.push(j);
                acc = Frame::identity();
            }
            JointKind::Prismatic | JointKind::Floating | JointKind::Planar if in_chain => {
                let kind = match joint.kind {
                    JointKind::Prismatic => "prismatic",
                    JointKind::Floating => "floating",
                    _ => "planar",
                };
                return Err(field(
                    "urdf",
                    format!(
                        "joint \"{}\" in the planning chain is {kind}; only revolute and continuous joints are supported",
                        joint.name
                    ),
                ));
            }
            _ => {}
        }
    }
    if joints.is_empty() {
        return Err(field("urdf", format!("the chain to \"{}\" has no revolute joint", u.links[tip].name)));
    }
    if joints.len() > MAX_JOINTS {
        return Err(field("urdf", format!("the chain has {} joints, more than {MAX_JOINTS}", joints.len())));
    }
    Ok((KinematicChain { joints, tip: acc }, ids))
}

/// Every link's moving frame and offset: along its root path, chain joints turn, others are fixed.
fn place_links(u: &Urdf, chain_ids: &[usize]) -> Vec<(usize, Frame)> {
    (0..u.links.len())
        .map(|l| {
            let (mut frame, mut acc) = (0, Frame::identity());
            for j in u.path_to(l) {
                acc = acc.then(&u.joints[j].origin);
                if let Some(k) = chain_ids.iter().position(|&c| c == j) {
                    frame = k + 1;
                    acc = Frame::identity();
                }
            }
            (frame, acc)
        })
        .collect()
}

/// A URDF cylinder's axis is z; parry's is y: turn y onto z.
fn y_to_z() -> Frame {
    Frame { rotation: Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0), origin: Vec3::zeros() }
}

fn mesh_shape(
    link: &str,
    filename: &str,
    scale: [Real; 3],
    meshes: &BTreeMap<String, Vec<u8>>,
    triangles: &mut usize,
) -> Result<SharedShape, KinematicsError> {
    let bytes =
        meshes.get(filename).or_else(|| filename.strip_prefix("package://").and_then(|f| meshes.get(f))).ok_or_else(
            || field("meshes", format!("link \"{link}\" references mesh \"{filename}\", which is not given")),
        )?;
    let mesh = stl::parse(bytes).map_err(|m| field(&format!("meshes[\"{filename}\"]"), format!("the STL {m}")))?;
    *triangles += mesh.triangles.len();
    if *triangles > MAX_ROBOT_TRIANGLES {
        return Err(field("meshes", format!("the meshes have more than {MAX_ROBOT_TRIANGLES} triangles in all")));
    }
    let points: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v[0] * scale[0] * 1000.0, v[1] * scale[1] * 1000.0, v[2] * scale[2] * 1000.0))
        .collect();
    // A degenerate point set must be an error, never a panic of the hull code.
    std::panic::catch_unwind(|| SharedShape::convex_hull(&points))
        .ok()
        .flatten()
        .ok_or_else(|| field(&format!("meshes[\"{filename}\"]"), "the mesh is degenerate (no convex hull)"))
}

fn link_shapes(
    u: &Urdf,
    l: usize,
    input: &UrdfInput<'_>,
    triangles: &mut usize,
) -> Result<Vec<LinkShape>, KinematicsError> {
    let link = &u.links[l];
    link.collisions
        .iter()
        .map(|c| {
            let (local, shape) = match &c.geometry {
                UrdfGeometry::Sphere { radius } => (c.origin, SharedShape::ball(*radius)),
                UrdfGeometry::Box { size } => {
                    (c.origin, SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0))
                }
                UrdfGeometry::Cylinder { radius, length } => {
                    (c.origin.then(&y_to_z()), SharedShape::cylinder(length / 2.0, *radius))
                }
                UrdfGeometry::Mesh { filename, scale } => {
                    (c.origin, mesh_shape(&link.name, filename, *scale, &input.meshes, triangles)?)
                }
            };
            Ok(LinkShape { local, shape })
        })
        .collect()
}

/// Link pairs to check: not within one rigid body (fixed joints), not bodies joined by one
/// joint, not disabled by the SRDF, and both carrying shapes.
fn self_pairs(u: &Urdf, s: Option<&Srdf>, has_shapes: &[bool]) -> Vec<(usize, usize)> {
    let n = u.links.len();
    let mut body: Vec<usize> = (0..n).collect();
    fn find(body: &mut [usize], mut i: usize) -> usize {
        while body[i] != i {
            body[i] = body[body[i]];
            i = body[i];
        }
        i
    }
    for j in u.joints.iter().filter(|j| j.kind == JointKind::Fixed) {
        let (a, b) = (find(&mut body, j.parent), find(&mut body, j.child));
        body[a] = b;
    }
    let roots: Vec<usize> = (0..n).map(|i| find(&mut body, i)).collect();
    let adjacent: Vec<(usize, usize)> =
        u.joints.iter().filter(|j| j.kind != JointKind::Fixed).map(|j| (roots[j.parent], roots[j.child])).collect();
    let disabled: Vec<(usize, usize)> =
        s.map(|s| s.disabled.iter().filter_map(|(a, b)| Some((u.link(a)?, u.link(b)?))).collect()).unwrap_or_default();
    let mut pairs = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let (ra, rb) = (roots[a], roots[b]);
            let skip = !has_shapes[a]
                || !has_shapes[b]
                || ra == rb
                || adjacent.contains(&(ra, rb))
                || adjacent.contains(&(rb, ra))
                || disabled.contains(&(a, b))
                || disabled.contains(&(b, a));
            if !skip {
                pairs.push((a, b));
            }
        }
    }
    pairs
}

fn per_joint(
    name: &str,
    values: Option<&[Real]>,
    n: usize,
    default: Option<Real>,
) -> Result<Option<Vec<Real>>, KinematicsError> {
    match values {
        None => Ok(default.map(|d| vec![d; n])),
        Some(v) if v.len() != n => {
            Err(field(name, format!("must have one entry per chain joint ({n}), got {}", v.len())))
        }
        Some(v) => match v.iter().position(|x| !x.is_finite() || *x <= 0.0 || *x > 1e6) {
            Some(i) => {
                Err(field(&format!("{name}[{i}]"), format!("must be a positive finite number up to 1e6, got {}", v[i])))
            }
            None => Ok(Some(v.to_vec())),
        },
    }
}

/// Builds the robot described by `input`.
pub fn build(input: &UrdfInput<'_>) -> Result<RobotModel, KinematicsError> {
    let u = urdf::parse(input.urdf)?;
    let s = input.srdf.map(srdf::parse).transpose()?;
    let (base, tip) = chain_ends(&u, s.as_ref(), input)?;
    let (chain, ids) = chain(&u, base, tip)?;
    let n = chain.dof();
    let mut joint_limits = Vec::with_capacity(n);
    let mut max_velocity = Vec::with_capacity(n);
    for &j in &ids {
        let (limit, velocity) = joint_limit(&u, j)?;
        joint_limits.push(limit);
        max_velocity.push(velocity);
    }
    let max_acceleration =
        per_joint("max_acceleration", input.max_acceleration, n, Some(DEFAULT_URDF_ACCELERATION))?.unwrap_or_default();
    let max_jerk = per_joint("max_jerk", input.max_jerk, n, None)?;
    let placed = place_links(&u, &ids);
    let mut triangles = 0;
    let mut links = Vec::with_capacity(u.links.len());
    for (l, (frame, offset)) in placed.into_iter().enumerate() {
        let shapes = link_shapes(&u, l, input, &mut triangles)?;
        links.push(RobotLink { name: u.links[l].name.clone(), frame, offset, shapes, self_inset: 0.0 });
    }
    let has_shapes: Vec<bool> = links.iter().map(|l| !l.shapes.is_empty()).collect();
    let self_pairs = self_pairs(&u, s.as_ref(), &has_shapes);
    Ok(RobotModel { name: u.name, chain, joint_limits, max_velocity, max_acceleration, max_jerk, links, self_pairs })
}
