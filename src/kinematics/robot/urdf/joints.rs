//! Reading URDF `<joint>` elements: type, axis, limits, and `<mimic>` chains resolved to a master.

use roxmltree::Node;

use super::tree::{JointKind, MAX_JOINT_VELOCITY, Mimic, UrdfJoint, UrdfLink};
use super::xml::{child, err, number, origin, triple};
use crate::kinematics::KinematicsError;
use crate::kinematics::robot::names::check_joint_name;
use crate::limits::MIN_JOINT_VELOCITY;
use crate::math::{Real, Vec3};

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
pub(super) type MimicText = Option<(String, Real, Real)>;

pub(super) fn parse_joint(node: Node<'_, '_>, links: &[UrdfLink]) -> Result<(UrdfJoint, MimicText), KinematicsError> {
    let name = node.attribute("name").ok_or_else(|| err("a <joint> has no name"))?.to_owned();
    let kind = kind(node.attribute("type").unwrap_or(""), &name)?;
    let what = format!("joint \"{name}\"");
    // Joint names become CSV columns: refuse what would break one or run as a formula.
    check_joint_name(&name).map_err(|why| err(format!("{what}: {why}")))?;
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
pub(super) fn resolve_mimics(joints: &mut [UrdfJoint], texts: &[MimicText]) -> Result<(), KinematicsError> {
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
