//! URDF parsing: links with their `<collision>` geometry, joints with origin, axis and limits.
//! Lengths are converted from metres to mm. Every failure names the link, joint or attribute.

use roxmltree::{Document, Node};

use super::frame::Frame;
use crate::kinematics::KinematicsError;
use crate::limits::MIN_JOINT_VELOCITY;
use crate::math::{Mat3, Real, Vec3};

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

/// Millimetres per metre.
const MM: Real = 1000.0;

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

fn err(message: impl Into<String>) -> KinematicsError {
    KinematicsError::field("arm.urdf", message)
}

/// Rotation of URDF roll-pitch-yaw (rad): `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_rotation(roll: Real, pitch: Real, yaw: Real) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Mat3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

fn triple(text: &str, what: &str) -> Result<[Real; 3], KinematicsError> {
    let v: Vec<Real> = text
        .split_whitespace()
        .map(|t| t.parse::<Real>().map_err(|_| err(format!("{what}: \"{t}\" is not a number"))))
        .collect::<Result<_, _>>()?;
    match <[Real; 3]>::try_from(v) {
        Ok(a) if a.iter().all(|x| x.is_finite() && x.abs() <= 1e4) => Ok(a),
        Ok(_) => Err(err(format!("{what}: values must be finite and within ±1e4"))),
        Err(v) => Err(err(format!("{what}: needs 3 numbers, got {}", v.len()))),
    }
}

fn number(node: Node<'_, '_>, attr: &str, what: &str) -> Result<Real, KinematicsError> {
    let text = node.attribute(attr).ok_or_else(|| err(format!("{what}: attribute \"{attr}\" is missing")))?;
    match text.trim().parse::<Real>() {
        Ok(v) if v.is_finite() && v.abs() <= 1e6 => Ok(v),
        _ => Err(err(format!("{what}: {attr}=\"{text}\" is not a finite number"))),
    }
}

fn positive_length(node: Node<'_, '_>, attr: &str, what: &str) -> Result<Real, KinematicsError> {
    let v = number(node, attr, what)?;
    if v > 0.0 && v <= 100.0 { Ok(v * MM) } else { Err(err(format!("{what}: {attr} must be in (0, 100] m, got {v}"))) }
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// `<origin xyz rpy>` as a frame in mm (identity when absent).
fn origin(node: Node<'_, '_>, what: &str) -> Result<Frame, KinematicsError> {
    let Some(o) = child(node, "origin") else { return Ok(Frame::identity()) };
    let xyz = o.attribute("xyz").map_or(Ok([0.0; 3]), |t| triple(t, &format!("{what} origin xyz")))?;
    let rpy = o.attribute("rpy").map_or(Ok([0.0; 3]), |t| triple(t, &format!("{what} origin rpy")))?;
    Ok(Frame { rotation: rpy_rotation(rpy[0], rpy[1], rpy[2]), origin: Vec3::from(xyz) * MM })
}

fn geometry(node: Node<'_, '_>, what: &str) -> Result<UrdfGeometry, KinematicsError> {
    let g = child(node, "geometry").ok_or_else(|| err(format!("{what}: <geometry> is missing")))?;
    let shape = g.children().find(|c| c.is_element()).ok_or_else(|| err(format!("{what}: <geometry> is empty")))?;
    let what = format!("{what} <{}>", shape.tag_name().name());
    match shape.tag_name().name() {
        "sphere" => Ok(UrdfGeometry::Sphere { radius: positive_length(shape, "radius", &what)? }),
        "cylinder" => Ok(UrdfGeometry::Cylinder {
            radius: positive_length(shape, "radius", &what)?,
            length: positive_length(shape, "length", &what)?,
        }),
        "box" => {
            let size = triple(shape.attribute("size").unwrap_or(""), &format!("{what} size"))?;
            if size.iter().any(|&s| s <= 0.0 || s > 100.0) {
                return Err(err(format!("{what}: size must be in (0, 100] m on every axis")));
            }
            Ok(UrdfGeometry::Box { size: size.map(|s| s * MM) })
        }
        "mesh" => {
            let filename = shape.attribute("filename").ok_or_else(|| err(format!("{what}: filename is missing")))?;
            let scale = shape.attribute("scale").map_or(Ok([1.0; 3]), |t| triple(t, &format!("{what} scale")))?;
            if let Some(s) = scale.iter().find(|s| !(MIN_MESH_SCALE..=MAX_MESH_SCALE).contains(&s.abs())) {
                return Err(err(format!(
                    "{what} (\"{filename}\"): scale {s} is outside ±[{MIN_MESH_SCALE}, {MAX_MESH_SCALE}] on an axis; \
                     urdfdom reads any number, but a zero scale flattens the mesh (no volume to collide with) and \
                     a scale this large makes kilometre-sized links: give the factor from the mesh's unit to metres"
                )));
            }
            Ok(UrdfGeometry::Mesh { filename: filename.to_owned(), scale })
        }
        other => Err(err(format!("{what}: unsupported geometry <{other}> (sphere, box, cylinder or mesh)"))),
    }
}

fn kind(text: &str, joint: &str) -> Result<JointKind, KinematicsError> {
    Ok(match text {
        "revolute" => JointKind::Revolute,
        "continuous" => JointKind::Continuous,
        "fixed" => JointKind::Fixed,
        "prismatic" => JointKind::Prismatic,
        "floating" => JointKind::Floating,
        "planar" => JointKind::Planar,
        other => return Err(err(format!("joint \"{joint}\": unknown type \"{other}\""))),
    })
}

fn link_ref(node: Node<'_, '_>, tag: &str, joint: &str, links: &[UrdfLink]) -> Result<usize, KinematicsError> {
    let name = child(node, tag)
        .and_then(|n| n.attribute("link"))
        .ok_or_else(|| err(format!("joint \"{joint}\": <{tag} link> is missing (urdfdom refuses such a joint)")))?;
    links.iter().position(|l| l.name == name).ok_or_else(|| {
        err(format!(
            "joint \"{joint}\": {tag} link \"{name}\" does not exist (urdfdom refuses a joint whose {tag} link \
                 is not a <link> of the robot)"
        ))
    })
}

/// A `<limit lower|upper>`: finite, as MoveIt needs to sample within it.
fn bound(l: Node<'_, '_>, attr: &str, kind: JointKind, what: &str) -> Result<Real, KinematicsError> {
    let text = l.attribute(attr).unwrap_or("");
    match text.trim().parse::<Real>() {
        // A huge finite revolute bound (`-1e16`) means "no bound"; the chain clips it to ±8π.
        Ok(v) if v.is_finite() && kind == JointKind::Revolute => {
            Ok(v.clamp(-8.0 * std::f64::consts::PI, 8.0 * std::f64::consts::PI))
        }
        Ok(v) if !v.is_finite() || v.abs() > 1e6 => Err(err(format!(
            "{what} ({}): <limit {attr}=\"{text}\"> is not finite; MoveIt samples and times motions within a \
             joint's bounds, so a {} joint needs finite limits{}",
            kind.word(),
            kind.word(),
            if kind == JointKind::Revolute { " (an unbounded turn is a continuous joint)" } else { "" }
        ))),
        _ => number(l, attr, &format!("{what} <limit>")),
    }
}

/// The `<mimic>` element as written: master name, multiplier, offset.
type MimicText = Option<(String, Real, Real)>;

fn parse_joint(node: Node<'_, '_>, links: &[UrdfLink]) -> Result<(UrdfJoint, MimicText), KinematicsError> {
    let name = node.attribute("name").ok_or_else(|| err("a <joint> has no name"))?.to_owned();
    let kind = kind(node.attribute("type").unwrap_or(""), &name)?;
    let what = format!("joint \"{name}\"");
    // Joint names become CSV columns: refuse what would break one or run as a formula.
    super::names::check_joint_name(&name).map_err(|why| err(format!("{what}: {why}")))?;
    let axis = match child(node, "axis").and_then(|a| a.attribute("xyz")).filter(|_| kind.moves()) {
        Some(t) => {
            let a = Vec3::from(triple(t, &format!("{what} <axis xyz>"))?);
            if a.norm() < 1e-9 {
                return Err(err(format!(
                    "{what} ({}): <axis xyz=\"{t}\"> is zero, so the joint has no direction of motion; \
                     urdfdom reads it but KDL and MoveIt cannot move it: give a unit axis or make the joint fixed",
                    kind.word()
                )));
            }
            a.normalize()
        }
        _ => Vec3::x(),
    };
    let limit = child(node, "limit");
    let position = match (kind, limit) {
        (JointKind::Revolute | JointKind::Prismatic, Some(l))
            if l.attribute("lower").is_some() || l.attribute("upper").is_some() =>
        {
            let lower = l.attribute("lower").map_or(Ok(0.0), |_| bound(l, "lower", kind, &what))?;
            let upper = l.attribute("upper").map_or(Ok(0.0), |_| bound(l, "upper", kind, &what))?;
            Some((lower, upper))
        }
        _ => None,
    };
    if kind == JointKind::Prismatic && position.is_none() {
        return Err(err(format!(
            "{what} (prismatic): <limit lower upper> is missing; urdfdom requires a <limit> on prismatic joints \
             (lower and upper default to 0, a joint that cannot move)"
        )));
    }
    let velocity = match limit.filter(|l| l.attribute("velocity").is_some()) {
        // A movable joint's limit is used by every plan: refuse at once what no plan accepts.
        Some(l) if matches!(kind, JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic) => {
            let v = number(l, "velocity", &format!("{what} <limit>"))?;
            if v == 0.0 {
                // urdfdom's default, which MoveIt reads as "no velocity bound": Eyrie's default speed.
                None
            } else if !(MIN_JOINT_VELOCITY..=MAX_JOINT_VELOCITY).contains(&v) {
                return Err(err(format!(
                    "{what}: <limit velocity> must be between {MIN_JOINT_VELOCITY} and {MAX_JOINT_VELOCITY} rad/s (m/s for a prismatic joint), got {v}"
                )));
            } else {
                Some(v)
            }
        }
        Some(l) => Some(number(l, "velocity", &format!("{what} <limit>"))?).filter(|&v| v > 0.0),
        None => None,
    };
    let mimic = match child(node, "mimic") {
        Some(m) => {
            let master = m
                .attribute("joint")
                .ok_or_else(|| err(format!("{what}: <mimic> has no joint attribute (urdfdom refuses it too)")))?;
            let multiplier =
                m.attribute("multiplier").map_or(Ok(1.0), |_| number(m, "multiplier", &format!("{what} <mimic>")))?;
            let offset = m.attribute("offset").map_or(Ok(0.0), |_| number(m, "offset", &format!("{what} <mimic>")))?;
            Some((master.to_owned(), multiplier, offset))
        }
        None => None,
    };
    let joint = UrdfJoint {
        parent: link_ref(node, "parent", &name, links)?,
        child: link_ref(node, "child", &name, links)?,
        origin: origin(node, &what)?,
        name,
        kind,
        axis,
        position,
        velocity,
        mimic: None,
    };
    if joint.parent == joint.child {
        return Err(err(format!(
            "{what}: parent and child are both link \"{}\", a loop; urdfdom refuses a link that is its own parent",
            links[joint.child].name
        )));
    }
    Ok((joint, mimic.filter(|_| kind.moves())))
}

/// Resolves every `<mimic>` to a master that is not itself a mimic joint, composing the
/// multipliers and offsets along a mimic chain; a chain that returns to itself is refused.
fn resolve_mimics(joints: &mut [UrdfJoint], texts: &[MimicText]) -> Result<(), KinematicsError> {
    let index = |name: &str| joints.iter().position(|j| j.name == name);
    let mut direct: Vec<Option<(usize, Real, Real)>> = Vec::with_capacity(texts.len());
    for (j, t) in texts.iter().enumerate() {
        direct.push(match t {
            None => None,
            Some((master, m, o)) => {
                // MoveIt logs a mimic of an unknown joint and moves the joint on its own.
                let Some(k) = index(master) else {
                    direct.push(None);
                    continue;
                };
                if !joints[k].kind.moves() {
                    return Err(err(format!(
                        "joint \"{}\": <mimic joint=\"{master}\"> follows a {} joint, which has no position",
                        joints[j].name,
                        joints[k].kind.word()
                    )));
                }
                Some((k, *m, *o))
            }
        });
    }
    for j in 0..joints.len() {
        let Some((mut master, mut multiplier, mut offset)) = direct[j] else { continue };
        let mut seen = vec![j];
        while let Some((k, m, o)) = direct[master] {
            if seen.contains(&master) {
                let names: Vec<&str> = seen.iter().chain([&master]).map(|&i| joints[i].name.as_str()).collect();
                return Err(err(format!(
                    "mimic loop: {} (each follows the next, so none has a position of its own; urdfdom \
                     and MoveIt refuse it)",
                    names.join(" -> ")
                )));
            }
            seen.push(master);
            // v_j = multiplier · v_master + offset, v_master = m · v_k + o.
            offset += multiplier * o;
            multiplier *= m;
            master = k;
        }
        joints[j].mimic = Some(Mimic { master, multiplier, offset });
    }
    Ok(())
}

/// Parses a `<robot>` XML document (URDF or SRDF) of at most [`MAX_URDF_BYTES`]; `err` names
/// the request field in the error.
pub(crate) fn robot_document(text: &str, err: fn(String) -> KinematicsError) -> Result<Document<'_>, KinematicsError> {
    if text.len() > MAX_URDF_BYTES {
        return Err(err(format!("is {} bytes, more than the {MAX_URDF_BYTES} allowed", text.len())));
    }
    if let Err(depth) = super::xml_depth::max_depth(text, super::xml_depth::MAX_XML_DEPTH) {
        return Err(err(format!(
            "elements are nested {depth} deep or more; at most {} levels are allowed",
            super::xml_depth::MAX_XML_DEPTH
        )));
    }
    let doc = Document::parse(text).map_err(|e| err(format!("malformed XML: {e}")))?;
    let robot = doc.root_element();
    if !robot.has_tag_name("robot") {
        return Err(err(format!("the root element must be <robot>, got <{}>", robot.tag_name().name())));
    }
    Ok(doc)
}

/// Parses URDF text into a checked tree: unique names, existing links, one root, no loop.
pub fn parse(text: &str) -> Result<Urdf, KinematicsError> {
    let doc = robot_document(text, err)?;
    let robot = doc.root_element();
    let mut links = Vec::new();
    let mut collisions = 0usize;
    for node in robot.children().filter(|n| n.has_tag_name("link")) {
        let name = node.attribute("name").ok_or_else(|| err("a <link> has no name"))?.to_owned();
        // A link name is repeated in every `/v1/collision` verdict: bounded.
        if name.chars().count() > MAX_LINK_NAME || name.chars().any(char::is_control) {
            return Err(err(format!(
                "a <link> name must be at most {MAX_LINK_NAME} printable characters, got {}",
                name.chars().count()
            )));
        }
        if links.iter().any(|l: &UrdfLink| l.name == name) {
            return Err(err(format!("link \"{name}\" is defined twice")));
        }
        let mut shapes = Vec::new();
        for (k, c) in node.children().filter(|c| c.has_tag_name("collision")).enumerate() {
            let what = format!("link \"{name}\" collision {k}");
            shapes.push(UrdfCollision { origin: origin(c, &what)?, geometry: geometry(c, &what)? });
        }
        collisions += shapes.len();
        links.push(UrdfLink { name, collisions: shapes });
        if links.len() > MAX_URDF_LINKS || collisions > MAX_URDF_COLLISIONS {
            return Err(err(format!(
                "too large: at most {MAX_URDF_LINKS} links and {MAX_URDF_COLLISIONS} collision elements"
            )));
        }
    }
    if links.is_empty() {
        return Err(err("the robot has no <link> (urdfdom refuses a URDF without links: there is nothing to move)"));
    }
    let mut joints: Vec<UrdfJoint> = Vec::new();
    let mut parent_joint = vec![None; links.len()];
    let mut mimics = Vec::new();
    for node in robot.children().filter(|n| n.has_tag_name("joint")) {
        let (j, mimic) = parse_joint(node, &links)?;
        mimics.push(mimic);
        if joints.iter().any(|o| o.name == j.name) {
            return Err(err(format!("joint \"{}\" is defined twice", j.name)));
        }
        if let Some(other) = parent_joint[j.child] {
            let other: &UrdfJoint = &joints[other];
            return Err(err(format!(
                "kinematic loop: link \"{}\" is the child of both joint \"{}\" and joint \"{}\" (urdfdom \
                 refuses a link with two parents: a URDF is a tree)",
                links[j.child].name, other.name, j.name
            )));
        }
        parent_joint[j.child] = Some(joints.len());
        joints.push(j);
        if joints.len() > MAX_URDF_LINKS {
            return Err(err(format!("too large: at most {MAX_URDF_LINKS} joints")));
        }
    }
    let roots: Vec<usize> = (0..links.len()).filter(|&i| parent_joint[i].is_none()).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            // Every link has one parent: following parents from any link returns to a link seen.
            let mut seen = vec![0usize];
            while let Some(j) = parent_joint[seen[seen.len() - 1]] {
                let parent = joints[j].parent;
                if let Some(k) = seen.iter().position(|&l| l == parent) {
                    seen.drain(..k);
                    break;
                }
                seen.push(parent);
            }
            let names: Vec<String> = seen
                .iter()
                .filter_map(|&l| {
                    parent_joint[l].map(|j| format!("joint \"{}\" (child \"{}\")", joints[j].name, links[l].name))
                })
                .collect();
            return Err(err(format!(
                "kinematic loop through {}: every link has a parent joint, so there is no root link (urdfdom \
                 refuses a URDF without one root: a URDF is a tree)",
                names.join(", ")
            )));
        }
        many => {
            let names: Vec<&str> = many.iter().map(|&i| links[i].name.as_str()).collect();
            return Err(err(format!(
                "more than one root link (not joined to the tree): {} (urdfdom refuses two roots: join each to the \
                 tree with a joint, a fixed one if it does not move)",
                names.join(", ")
            )));
        }
    };
    // With one parent per link and one root, a link that cannot reach the root lies on a loop.
    for start in 0..links.len() {
        let (mut at, mut steps) = (start, 0);
        while let Some(j) = parent_joint[at] {
            at = joints[j].parent;
            steps += 1;
            if steps > links.len() {
                return Err(err(format!(
                    "kinematic loop through link \"{}\" (urdfdom refuses a cycle: a URDF is a tree)",
                    links[start].name
                )));
            }
        }
    }
    resolve_mimics(&mut joints, &mimics)?;
    let name = robot.attribute("name").unwrap_or("urdf").to_owned();
    Ok(Urdf { name, links, joints, root, parent_joint })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(body: &str) -> String {
        format!("<robot name=\"r\">{body}</robot>")
    }

    #[test]
    fn rejects_bad_robots_with_a_reason() {
        let cases = [
            ("<robot><link name=\"a\">", "malformed XML"),
            (
                &robot(
                    "<link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>",
                ),
                "\"b\" does not exist",
            ),
            (
                &robot(
                    "<link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint><joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>",
                ),
                "loop",
            ),
            (&robot("<link name=\"a\"/><link name=\"b\"/>"), "more than one root"),
            (
                &robot("<link name=\"a\"><collision><geometry><sphere radius=\"-1\"/></geometry></collision></link>"),
                "radius must be",
            ),
            (
                &robot("<link name=\"a\"><collision><geometry><cone/></geometry></collision></link>"),
                "unsupported geometry",
            ),
        ];
        for (text, want) in cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(want), "{e} should contain {want}");
        }
    }

    #[test]
    fn rpy_is_fixed_axis_xyz() {
        let r = rpy_rotation(0.3, -0.4, 1.1);
        let want = nalgebra::Rotation3::from_euler_angles(0.3, -0.4, 1.1).into_inner();
        assert!((r - want).norm() < 1e-14);
    }
}
