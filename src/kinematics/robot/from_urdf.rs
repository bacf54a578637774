//! A [`RobotModel`] from a URDF (and optional SRDF): the planning chain (revolute, continuous
//! and prismatic joints; mimic joints follow their master), limits, collision shapes from
//! `<collision>` (meshes from the STL, COLLADA and OBJ files given with the request: convex
//! hulls, or a convex decomposition) and the self-collision pairs.

use std::collections::BTreeMap;

use parry3d_f64::math::Vector;
use parry3d_f64::shape::SharedShape;
use parry3d_f64::transformation::vhacd::{VHACD, VHACDParameters};

use super::arm::{JointLimit, MAX_JOINTS};
use super::chain::{ChainJoint, JointMotion, KinematicChain};
use super::frame::Frame;
use super::mesh_file::{self, MeshFormat};
use super::srdf::{self, Srdf};
use super::srdf_group;
use super::urdf::{self, JointKind, Urdf, UrdfGeometry};
use crate::kinematics::KinematicsError;
use crate::kinematics::robot::model::{LinkShape, RobotLink, RobotModel};
use crate::math::{Mat3, Real, TAU, Vec3};

/// Speed limit (rad/s) of a revolute joint whose `<limit>` gives no velocity.
pub const DEFAULT_URDF_VELOCITY: Real = std::f64::consts::PI;
/// Speed limit (m/s) of a prismatic joint whose `<limit>` gives no velocity.
pub const DEFAULT_PRISMATIC_VELOCITY: Real = 0.5;
/// Acceleration limit (rad/s²) of every revolute joint of a URDF arm without `max_acceleration`.
pub const DEFAULT_URDF_ACCELERATION: Real = 10.0;
/// Acceleration limit (m/s²) of every prismatic joint of a URDF arm without `max_acceleration`.
pub const DEFAULT_PRISMATIC_ACCELERATION: Real = 1.0;
/// Most triangles over all meshes of one robot.
pub const MAX_ROBOT_TRIANGLES: usize = 400_000;
/// Longest travel of a prismatic joint (m): joint values are compared modulo 2π for revolute
/// joints, so a range must not hold two values 2π apart.
pub const MAX_PRISMATIC_TRAVEL: Real = 6.0;
/// Most convex parts one mesh is decomposed into.
pub const MAX_CONVEX_PARTS: usize = 16;
/// Most convex parts over all meshes of one robot.
pub const MAX_ROBOT_PARTS: usize = 512;
/// Voxel resolution of a convex decomposition (per axis of the mesh's box).
const VHACD_RESOLUTION: u32 = 32;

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
    /// Mesh bytes (STL, COLLADA or OBJ) by file name as written in the URDF.
    pub meshes: BTreeMap<String, Vec<u8>>,
    /// Acceleration limit per chain joint (rad/s², or m/s² for prismatic joints).
    pub max_acceleration: Option<&'a [Real]>,
    /// Jerk limit per chain joint (rad/s³, or m/s³ for prismatic joints).
    pub max_jerk: Option<&'a [Real]>,
    /// Convex parts per mesh: 1 (or none) for its convex hull, up to [`MAX_CONVEX_PARTS`] for a
    /// VHACD decomposition.
    pub convex_parts: Option<usize>,
    /// Positions (rad, or m for prismatic joints) of joints off the chain, by name (a scene's
    /// `robot_state.joint_state`); joints not named are held at 0.
    pub held: &'a [(String, Real)],
    /// A model built from the same input without `held`, whose link shapes are reused (meshes
    /// are then not read again).
    pub shapes_of: Option<&'a RobotModel>,
}

/// The field of `robot_state.joint_state` position `k` in a request.
fn joint_state_field(k: usize) -> String {
    format!("planning_scene.robot_state.joint_state.position[{k}]")
}

/// Per URDF joint, the position given in `held` for a joint off the chain (rad or m), checked
/// against its limits. Planned joints are skipped (the start is the request's `start`), as
/// are mimic joints (they follow their master, as in MoveIt), names the URDF does not have and
/// joints that do not move (fixed, floating, planar).
fn held_positions(u: &Urdf, held: &[(String, Real)], planned: &[usize]) -> Result<Vec<Option<Real>>, KinematicsError> {
    let mut out = vec![None; u.joints.len()];
    for (k, (name, value)) in held.iter().enumerate() {
        // Scene files are often written for a fuller model of the robot than the URDF given (the
        // MotionBenchMaker's name wheels and fingers that their URDFs leave out or fix).
        let Some(j) = u.joints.iter().position(|joint| &joint.name == name) else { continue };
        let joint = &u.joints[j];
        if !joint.kind.moves() || planned.contains(&j) || joint.mimic.is_some() {
            continue;
        }
        if joint.kind != JointKind::Continuous {
            let (limit, _) = joint_limit(u, j)?;
            if !(limit.min - 1e-9..=limit.max + 1e-9).contains(value) {
                return Err(KinematicsError::field(
                    joint_state_field(k),
                    format!(
                        "joint \"{name}\" ({}) = {value} is outside its limits [{}, {}] {}",
                        joint.kind.word(),
                        limit.min,
                        limit.max,
                        if joint.kind == JointKind::Prismatic { "m" } else { "rad" }
                    ),
                ));
            }
        }
        out[j] = Some(*value);
    }
    Ok(out)
}

fn field(f: &str, message: impl Into<String>) -> KinematicsError {
    KinematicsError::field(format!("arm.{f}"), message)
}

/// The chain's tip link and its planned joints (URDF indices, root first).
fn chain_plan(u: &Urdf, s: Option<&Srdf>, input: &UrdfInput<'_>) -> Result<(usize, Vec<usize>), KinematicsError> {
    let link = |name: &str, f: &str| {
        u.link(name).ok_or_else(|| field(f, format!("link \"{name}\" does not exist in the URDF")))
    };
    let planned = |tip: usize| -> Vec<usize> {
        u.path_to(tip).into_iter().filter(|&j| u.joints[j].kind.moves() && u.joints[j].mimic.is_none()).collect()
    };
    if let Some(group) = input.group {
        let s = s.ok_or_else(|| field("group", "a group needs an srdf"))?;
        let g = srdf_group::resolve(u, s, group)?;
        return Ok((g.tip, g.joints));
    }
    if let Some(tip) = input.tip_link {
        let tip = link(tip, "tip_link")?;
        return Ok((tip, planned(tip)));
    }
    let movable = |l: usize| u.path_to(l).iter().any(|&j| u.joints[j].kind.moves());
    let leaves: Vec<usize> = u.leaves().into_iter().filter(|&l| movable(l)).collect();
    match leaves.as_slice() {
        [tip] => Ok((*tip, planned(*tip))),
        _ => Err(field("tip_link", "the URDF has several branches: name the chain with tip_link or group")),
    }
}

fn joint_limit(u: &Urdf, j: usize) -> Result<(JointLimit, Real), KinematicsError> {
    let joint = &u.joints[j];
    let what = format!("joint \"{}\" ({})", joint.name, joint.kind.word());
    let (min, max) = match (joint.kind, joint.position) {
        (JointKind::Revolute | JointKind::Prismatic, Some((lo, hi))) => (lo, hi),
        _ => (-TAU, TAU),
    };
    if joint.kind == JointKind::Prismatic {
        if !(min < max && max - min <= MAX_PRISMATIC_TRAVEL) {
            return Err(field(
                "urdf",
                format!(
                    "{what}: limits [{min}, {max}] m must satisfy lower < upper with at most {MAX_PRISMATIC_TRAVEL} m \
                     of travel"
                ),
            ));
        }
        return Ok((JointLimit { min, max }, joint.velocity.unwrap_or(DEFAULT_PRISMATIC_VELOCITY)));
    }
    // `lower = upper` (urdfdom's default of 0 for both) bounds nothing: read as unbounded, ±2π.
    let (min, max) = if min == max { (-TAU, TAU) } else { (min, max) };
    if min > max || min.abs() > 4.0 * TAU || max.abs() > 4.0 * TAU {
        return Err(field("urdf", format!("{what}: limits [{min}, {max}] must satisfy lower < upper within ±8π")));
    }
    Ok((JointLimit { min, max }, joint.velocity.unwrap_or(DEFAULT_URDF_VELOCITY)))
}

fn motion(kind: JointKind) -> JointMotion {
    if kind == JointKind::Prismatic { JointMotion::Prismatic } else { JointMotion::Revolute }
}

/// Position (rad or m) of a joint that is not planned: its `held` value (0 when not given), or
/// for a mimic of a master that is not planned either, the master's held value through the
/// mimic (`multiplier · master + offset`).
fn held_value(u: &Urdf, j: usize, planned: &[usize], held: &[Option<Real>]) -> Option<Real> {
    match u.joints[j].mimic {
        Some(m) if planned.contains(&m.master) => None,
        Some(m) => Some(m.multiplier * held[m.master].unwrap_or(0.0) + m.offset),
        None => Some(held[j].unwrap_or(0.0)),
    }
}

/// The frame after joint `j` held at `v`, from `f` (its origin included).
fn held_frame(u: &Urdf, j: usize, f: &Frame, v: Real) -> Frame {
    let joint = &u.joints[j];
    if !joint.kind.moves() {
        return f.then(&joint.origin);
    }
    ChainJoint::direct(String::new(), joint.origin, joint.axis, motion(joint.kind), 0).apply(f, v)
}

/// Builds the chain to `tip`: the planned joints move (one variable each, root first), mimic
/// joints of planned masters follow them, every other joint is held (fixed at 0 or its mimic
/// offset). Returns the chain and, per chain joint, its URDF joint.
fn chain(
    u: &Urdf,
    tip: usize,
    planned: &[usize],
    held: &[Option<Real>],
) -> Result<(KinematicChain, Vec<usize>), KinematicsError> {
    let path = u.path_to(tip);
    if let Some(&j) = planned.iter().find(|j| !path.contains(j)) {
        return Err(field(
            "group",
            format!(
                "joint \"{}\" is not on the path to \"{}\": the group is not one chain",
                u.joints[j].name, u.links[tip].name
            ),
        ));
    }
    let (mut joints, mut ids, mut acc) = (Vec::new(), Vec::new(), Frame::identity());
    for &j in &path {
        let joint = &u.joints[j];
        let var = planned.iter().position(|&p| p == j);
        let follows = joint.mimic.and_then(|m| planned.iter().position(|&p| p == m.master).map(|v| (v, m)));
        match (var, follows) {
            (Some(v), _) => {
                joints.push(ChainJoint::direct(
                    joint.name.clone(),
                    acc.then(&joint.origin),
                    joint.axis,
                    motion(joint.kind),
                    v,
                ));
            }
            (None, Some((v, m))) => joints.push(ChainJoint {
                name: joint.name.clone(),
                origin: acc.then(&joint.origin),
                axis: joint.axis,
                motion: motion(joint.kind),
                var: v,
                scale: m.multiplier,
                offset: m.offset,
            }),
            (None, None) => {
                acc = held_frame(u, j, &acc, held_value(u, j, planned, held).unwrap_or(0.0));
                continue;
            }
        }
        ids.push(j);
        acc = Frame::identity();
    }
    if planned.is_empty() {
        return Err(field(
            "urdf",
            format!("the chain to \"{}\" has no revolute or prismatic joint", u.links[tip].name),
        ));
    }
    if joints.len() > MAX_JOINTS {
        return Err(field(
            "urdf",
            format!(
                "the chain to \"{}\" has {} moving joints (mimic joints included), more than {MAX_JOINTS}",
                u.links[tip].name,
                joints.len()
            ),
        ));
    }
    let variables = planned.iter().map(|&j| u.joints[j].name.clone()).collect();
    let prismatic = planned.iter().map(|&j| u.joints[j].kind == JointKind::Prismatic).collect();
    Ok((KinematicChain { joints, tip: acc, variables, prismatic }, ids))
}

/// Every link's moving frame and offset: along its root path, chain joints move, others are
/// held at their value.
fn place_links(u: &Urdf, chain_ids: &[usize], planned: &[usize], held: &[Option<Real>]) -> Vec<(usize, Frame)> {
    (0..u.links.len())
        .map(|l| {
            let (mut frame, mut acc) = (0, Frame::identity());
            for j in u.path_to(l) {
                if let Some(k) = chain_ids.iter().position(|&c| c == j) {
                    frame = k + 1;
                    acc = Frame::identity();
                } else {
                    acc = held_frame(u, j, &acc, held_value(u, j, planned, held).unwrap_or(0.0));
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

/// The convex pieces of one mesh (mm, in the mesh's frame): its hull, or up to `parts` pieces
/// of a VHACD decomposition.
fn mesh_shapes(
    link: &str,
    filename: &str,
    scale: [Real; 3],
    input: &UrdfInput<'_>,
    counts: &mut (usize, usize),
) -> Result<Vec<SharedShape>, KinematicsError> {
    let meshes = &input.meshes;
    let bytes =
        meshes.get(filename).or_else(|| filename.strip_prefix("package://").and_then(|f| meshes.get(f))).ok_or_else(
            || field("meshes", format!("link \"{link}\" references mesh \"{filename}\", which is not given")),
        )?;
    let name = format!("meshes[\"{filename}\"]");
    let format = MeshFormat::of(filename).ok_or_else(|| {
        field(&name, format!("link \"{link}\": \"{filename}\" is not .stl, .dae or .obj (the formats Eyrie reads)"))
    })?;
    let mesh = mesh_file::read(format, bytes).map_err(|m| field(&name, format!("the mesh file \"{filename}\" {m}")))?;
    counts.0 += mesh.triangles.len();
    if counts.0 > MAX_ROBOT_TRIANGLES {
        return Err(field(
            &name,
            format!("the meshes have more than {MAX_ROBOT_TRIANGLES} triangles in all (at \"{filename}\")"),
        ));
    }
    let points: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v[0] * scale[0] * 1000.0, v[1] * scale[1] * 1000.0, v[2] * scale[2] * 1000.0))
        .collect();
    let degenerate = || field(&name, format!("the mesh \"{filename}\" is degenerate (no convex hull)"));
    let parts = input.convex_parts.unwrap_or(1);
    // A degenerate point set must be an error, never a panic of the hull or decomposition code.
    let shapes = if parts <= 1 {
        let hull =
            std::panic::catch_unwind(|| SharedShape::convex_hull(&points)).ok().flatten().ok_or_else(degenerate)?;
        vec![hull]
    } else {
        let params = VHACDParameters {
            resolution: VHACD_RESOLUTION,
            max_convex_hulls: parts as u32,
            ..VHACDParameters::default()
        };
        let pieces = std::panic::catch_unwind(|| {
            let d = VHACD::decompose(&params, &points, &mesh.triangles, true);
            d.compute_exact_convex_hulls(&points, &mesh.triangles)
                .into_iter()
                .filter_map(|(p, _)| SharedShape::convex_hull(&p))
                .collect::<Vec<_>>()
        })
        .map_err(|_| degenerate())?;
        if pieces.is_empty() {
            return Err(degenerate());
        }
        pieces
    };
    counts.1 += shapes.len();
    if counts.1 > MAX_ROBOT_PARTS {
        return Err(field(
            &name,
            format!("the meshes make more than {MAX_ROBOT_PARTS} convex parts in all (at \"{filename}\")"),
        ));
    }
    Ok(shapes)
}

fn link_shapes(
    u: &Urdf,
    l: usize,
    input: &UrdfInput<'_>,
    counts: &mut (usize, usize),
) -> Result<Vec<LinkShape>, KinematicsError> {
    let link = &u.links[l];
    let mut out = Vec::with_capacity(link.collisions.len());
    for c in &link.collisions {
        match &c.geometry {
            UrdfGeometry::Sphere { radius } => {
                out.push(LinkShape { local: c.origin, shape: SharedShape::ball(*radius) })
            }
            UrdfGeometry::Box { size } => out.push(LinkShape {
                local: c.origin,
                shape: SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
            }),
            UrdfGeometry::Cylinder { radius, length } => out.push(LinkShape {
                local: c.origin.then(&y_to_z()),
                shape: SharedShape::cylinder(length / 2.0, *radius),
            }),
            UrdfGeometry::Mesh { filename, scale } => {
                for shape in mesh_shapes(&link.name, filename, *scale, input, counts)? {
                    out.push(LinkShape { local: c.origin, shape });
                }
            }
        }
    }
    Ok(out)
}

/// Link pairs to check: not within one rigid body (joints that do not move in the chain), not
/// bodies joined by one chain joint, not disabled by the SRDF, and both carrying shapes.
fn self_pairs(u: &Urdf, s: Option<&Srdf>, has_shapes: &[bool], moving: &[usize]) -> Vec<(usize, usize)> {
    let n = u.links.len();
    let mut body: Vec<usize> = (0..n).collect();
    fn find(body: &mut [usize], mut i: usize) -> usize {
        while body[i] != i {
            body[i] = body[body[i]];
            i = body[i];
        }
        i
    }
    // Joints that do not move in the chain (fixed or held) join their links into one body.
    for j in (0..u.joints.len()).filter(|j| !moving.contains(j)).map(|j| &u.joints[j]) {
        let (a, b) = (find(&mut body, j.parent), find(&mut body, j.child));
        body[a] = b;
    }
    let roots: Vec<usize> = (0..n).map(|i| find(&mut body, i)).collect();
    let adjacent: Vec<(usize, usize)> =
        moving.iter().map(|&j| (roots[u.joints[j].parent], roots[u.joints[j].child])).collect();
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

fn per_joint(name: &str, values: Option<&[Real]>, n: usize) -> Result<Option<Vec<Real>>, KinematicsError> {
    match values {
        None => Ok(None),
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
    if let Some(p) = input.convex_parts.filter(|&p| p == 0 || p > MAX_CONVEX_PARTS) {
        return Err(field("convex_parts", format!("must be 1 (hulls) to {MAX_CONVEX_PARTS}, got {p}")));
    }
    let u = urdf::parse(input.urdf)?;
    let s = input.srdf.map(srdf::parse).transpose()?;
    let (tip, planned) = chain_plan(&u, s.as_ref(), input)?;
    let held = held_positions(&u, input.held, &planned)?;
    let (chain, ids) = chain(&u, tip, &planned, &held)?;
    let n = chain.dof();
    let mut joint_limits = Vec::with_capacity(n);
    let mut max_velocity = Vec::with_capacity(n);
    for &j in &planned {
        let (limit, velocity) = joint_limit(&u, j)?;
        joint_limits.push(limit);
        max_velocity.push(velocity);
    }
    let default_acceleration: Vec<Real> = chain
        .prismatic
        .iter()
        .map(|&p| if p { DEFAULT_PRISMATIC_ACCELERATION } else { DEFAULT_URDF_ACCELERATION })
        .collect();
    let max_acceleration = per_joint("max_acceleration", input.max_acceleration, n)?.unwrap_or(default_acceleration);
    let max_jerk = per_joint("max_jerk", input.max_jerk, n)?;
    let placed = place_links(&u, &ids, &planned, &held);
    let mut counts = (0, 0);
    let mut links = Vec::with_capacity(u.links.len());
    for (l, (frame, offset)) in placed.into_iter().enumerate() {
        let shapes = match input.shapes_of.and_then(|m| m.links.get(l)) {
            Some(built) => built.shapes.clone(),
            None => link_shapes(&u, l, input, &mut counts)?,
        };
        links.push(RobotLink { name: u.links[l].name.clone(), frame, offset, shapes, self_inset: 0.0 });
    }
    let has_shapes: Vec<bool> = links.iter().map(|l| !l.shapes.is_empty()).collect();
    let self_pairs = self_pairs(&u, s.as_ref(), &has_shapes, &ids);
    let named_poses = named_poses(&u, s.as_ref(), input.group, &planned, &joint_limits)?;
    Ok(RobotModel {
        name: u.name,
        chain,
        joint_limits,
        max_velocity,
        max_acceleration,
        max_jerk,
        links,
        self_pairs,
        obstacle_pairs: Vec::new(),
        named_poses,
    })
}

/// The SRDF's `group_state`s as joint vectors of the chain: each named pose of the planning
/// group (or, without a group, of any group whose joints it sets are all chain joints), the
/// joints it leaves out at 0 clamped into their limits.
fn named_poses(
    u: &Urdf,
    s: Option<&Srdf>,
    group: Option<&str>,
    planned: &[usize],
    limits: &[JointLimit],
) -> Result<Vec<(String, Vec<Real>)>, KinematicsError> {
    let Some(s) = s else { return Ok(Vec::new()) };
    let mut out: Vec<(String, Vec<Real>)> = Vec::new();
    for state in &s.states {
        if group.is_some_and(|g| g != state.group) || out.iter().any(|(n, _)| n == &state.name) {
            continue;
        }
        let mut q: Vec<Real> = limits.iter().map(|l| 0.0_f64.clamp(l.min, l.max)).collect();
        let mut fits = true;
        for (name, value) in &state.values {
            match planned.iter().position(|&j| &u.joints[j].name == name) {
                Some(k) => q[k] = *value,
                None if group.is_some() => {}
                None => fits = false,
            }
        }
        if !fits {
            continue;
        }
        if let Some(k) = q.iter().zip(limits).position(|(v, l)| *v < l.min - 1e-9 || *v > l.max + 1e-9) {
            return Err(field(
                "srdf",
                format!(
                    "group_state \"{}\": joint \"{}\" = {} is outside its limits [{}, {}]",
                    state.name, u.joints[planned[k]].name, q[k], limits[k].min, limits[k].max
                ),
            ));
        }
        out.push((state.name.clone(), q));
    }
    Ok(out)
}
