//! An SRDF planning group resolved against its URDF as MoveIt does: the union of the joints of
//! its `<chain>`s (base to tip), its `<joint>`s, the parent joints of its `<link>`s and its
//! subgroups. Eyrie plans one serial chain, so the group's movable joints (mimic joints
//! follow their master and are not planned) must lie on one path from the root.

use super::srdf::Srdf;
use super::urdf::{JointKind, Urdf};
use crate::kinematics::KinematicsError;

/// Deepest subgroup nesting followed.
const MAX_GROUP_DEPTH: usize = 16;

/// A group as a chain: its tip link and its planned joints (URDF indices, root first).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupChain {
    /// The deepest link of the group (the flange).
    pub tip: usize,
    /// The group's movable, non-mimic joints, root first.
    pub joints: Vec<usize>,
}

fn err(message: impl Into<String>) -> KinematicsError {
    KinematicsError::field("arm.group", message)
}

/// Joints and links a group names, subgroups included.
#[derive(Default)]
struct Members {
    joints: Vec<usize>,
    links: Vec<usize>,
}

fn collect(u: &Urdf, s: &Srdf, name: &str, stack: &mut Vec<String>, out: &mut Members) -> Result<(), KinematicsError> {
    let g = s.group(name).ok_or_else(|| {
        let names: Vec<&str> = s.groups.iter().map(|g| g.name.as_str()).collect();
        err(format!("the SRDF has no group \"{name}\" (it has: {})", names.join(", ")))
    })?;
    if stack.iter().any(|n| n == name) || stack.len() >= MAX_GROUP_DEPTH {
        return Err(err(format!(
            "group loop: {} -> {name} (MoveIt refuses a group that contains itself)",
            stack.join(" -> ")
        )));
    }
    stack.push(name.to_owned());
    let what = format!("group \"{name}\"");
    let link = |l: &str| {
        u.link(l).ok_or_else(|| err(format!("{what}: link \"{l}\" is not in the URDF (MoveIt refuses the group too)")))
    };
    for (base, tip) in &g.chains {
        let (b, t) = (link(base)?, link(tip)?);
        let path = u.path_to(t);
        let start = if b == u.root {
            0
        } else {
            path.iter().position(|&j| u.joints[j].child == b).map(|k| k + 1).ok_or_else(|| {
                err(format!(
                    "{what}: <chain base_link=\"{base}\"> is not above tip_link \"{tip}\"; Eyrie plans a chain \
                     from its base down to its tip"
                ))
            })?
        };
        out.joints.extend_from_slice(&path[start..]);
        out.links.push(t);
    }
    for j in &g.joints {
        match u.joints.iter().position(|x| &x.name == j) {
            Some(k) => {
                out.joints.push(k);
                out.links.push(u.joints[k].child);
            }
            None => match s.virtual_joints.iter().find(|v| &v.name == j) {
                Some(v) if v.kind == "fixed" => {}
                Some(v) => {
                    return Err(err(format!(
                        "{what}: joint \"{j}\" is the {} virtual joint of the base; Eyrie plans a fixed-base \
                         chain (MoveIt would plan the base pose too): name a group without it",
                        v.kind
                    )));
                }
                None => {
                    return Err(err(format!(
                        "{what}: joint \"{j}\" is not in the URDF (MoveIt refuses the group too)"
                    )));
                }
            },
        }
    }
    for l in &g.links {
        let k = link(l)?;
        if let Some(j) = u.parent_joint[k] {
            out.joints.push(j);
        }
        out.links.push(k);
    }
    for sub in &g.subgroups {
        collect(u, s, sub, stack, out)?;
    }
    stack.pop();
    Ok(())
}

/// Resolves group `name` of `s` against `u` into one chain.
pub fn resolve(u: &Urdf, s: &Srdf, name: &str) -> Result<GroupChain, KinematicsError> {
    let mut m = Members::default();
    collect(u, s, name, &mut Vec::new(), &mut m)?;
    let what = format!("group \"{name}\"");
    for &j in &m.joints {
        let joint = &u.joints[j];
        if matches!(joint.kind, JointKind::Floating | JointKind::Planar) {
            return Err(err(format!(
                "{what}: joint \"{}\" is {}; Eyrie plans revolute, continuous and prismatic joints (MoveIt \
                 would plan its pose variables too)",
                joint.name,
                joint.kind.word()
            )));
        }
    }
    let tip = m
        .links
        .iter()
        .copied()
        .max_by_key(|&l| u.path_to(l).len())
        .ok_or_else(|| err(format!("{what} is empty: it has no chain, joint, link or subgroup")))?;
    let path = u.path_to(tip);
    for &l in &m.links {
        if l != u.root && !u.parent_joint[l].is_some_and(|j| path.contains(&j)) {
            return Err(err(format!(
                "{what} is not one serial chain: link \"{}\" is not on the path from the root to \"{}\"; Eyrie \
                 plans one chain per arm (MoveIt would plan the tree): name a group for each branch",
                u.links[l].name, u.links[tip].name
            )));
        }
    }
    let joints: Vec<usize> = path
        .iter()
        .copied()
        .filter(|j| m.joints.contains(j) && u.joints[*j].kind.moves() && u.joints[*j].mimic.is_none())
        .collect();
    if joints.is_empty() {
        return Err(err(format!("{what} has no movable joint (all fixed, or all mimic joints)")));
    }
    Ok(GroupChain { tip, joints })
}
