//! What `eyrie robot check` reports about a URDF arm (as urdfdom's `check_urdf` does): the
//! chain with its joint types and limits, the collision bodies, the self-collision pairs in
//! collision at the zero pose and at the SRDF's named poses (`<group_state>`), and every
//! problem found. Lengths mm, angles rad.

use serde::Serialize;

use super::arm_input::UrdfArm;
use super::model::{RobotModel, signed_distance};
use crate::math::Real;

/// One chain joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedJoint {
    /// The joint's name.
    pub name: String,
    /// Its URDF type (`revolute`, `continuous`, `prismatic`, ...).
    pub kind: String,
    /// Lowest position (rad, or mm for a prismatic joint).
    pub lower: Real,
    /// Highest position.
    pub upper: Real,
    /// Speed limit (rad/s, or mm/s).
    pub velocity: Real,
}

/// A link with collision geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedBody {
    /// The link's name.
    pub link: String,
    /// Its collision shapes.
    pub shapes: usize,
}

/// Two links in collision at a pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairContact {
    /// First link.
    pub link: String,
    /// Second link.
    pub other: String,
    /// Signed surface distance (mm, negative: penetration depth).
    pub distance: Real,
}

/// A pose and the checked link pairs in collision there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedPose {
    /// `zero`, or the SRDF `<group_state>` name.
    pub name: String,
    /// Joint positions, chain order.
    pub joints: Vec<Real>,
    /// Checked pairs whose shapes overlap.
    pub in_collision: Vec<PairContact>,
}

/// A problem: `error` (the arm does not register) or `warning`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Problem {
    /// `error` or `warning`.
    pub severity: &'static str,
    /// What is wrong, naming the element.
    pub message: String,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct RobotCheck {
    /// The robot's name.
    pub name: String,
    /// Chain joints, base first.
    pub joints: Vec<CheckedJoint>,
    /// Links with collision geometry.
    pub collision_bodies: Vec<CheckedBody>,
    /// Link pairs checked for self-collision.
    pub self_collision_pairs: usize,
    /// The zero pose and every named pose.
    pub poses: Vec<CheckedPose>,
    /// Every problem found.
    pub problems: Vec<Problem>,
}

impl RobotCheck {
    /// True when a problem is an error.
    pub fn has_error(&self) -> bool {
        self.problems.iter().any(|p| p.severity == "error")
    }
}

/// The checked pairs of `robot` overlapping at `q`.
fn overlapping(robot: &RobotModel, q: &[Real]) -> Vec<PairContact> {
    let placed = robot.shapes_at(q);
    let mut out = Vec::new();
    for &(a, b) in &robot.self_pairs {
        let mut worst: Option<Real> = None;
        for pa in placed.iter().filter(|p| p.link == a) {
            for pb in placed.iter().filter(|p| p.link == b) {
                let d = signed_distance(pa, pb) + robot.links[a].self_inset + robot.links[b].self_inset;
                worst = Some(worst.map_or(d, |w: Real| w.min(d)));
            }
        }
        if let Some(d) = worst.filter(|&d| d < 0.0) {
            out.push(PairContact {
                link: robot.links[a].name.clone(),
                other: robot.links[b].name.clone(),
                distance: d,
            });
        }
    }
    out
}

/// A `<group_state>`: its name, its group and its joint values by joint name.
type NamedState = (String, String, Vec<(String, Real)>);

/// The SRDF's `<group_state>`s.
fn named_states(srdf: &str) -> Vec<NamedState> {
    let Ok(doc) = roxmltree::Document::parse(srdf) else { return Vec::new() };
    doc.descendants()
        .filter(|n| n.has_tag_name("group_state"))
        .map(|n| {
            let joints = n
                .children()
                .filter(|c| c.has_tag_name("joint"))
                .filter_map(|c| {
                    let value = c.attribute("value")?.split_whitespace().next()?.parse().ok()?;
                    Some((c.attribute("name")?.to_owned(), value))
                })
                .collect();
            (n.attribute("name").unwrap_or("?").to_owned(), n.attribute("group").unwrap_or("").to_owned(), joints)
        })
        .collect()
}

fn warn(problems: &mut Vec<Problem>, message: String) {
    problems.push(Problem { severity: "warning", message });
}

/// Checks `arm`: builds it (a failure is the one error) and reports the rest.
pub fn check(arm: &UrdfArm) -> RobotCheck {
    let mut report = RobotCheck::default();
    let robot = match arm.build() {
        Ok(robot) => robot,
        Err(e) => {
            report.problems.push(Problem { severity: "error", message: e.to_string() });
            return report;
        }
    };
    report.name.clone_from(&robot.name);
    let urdf = super::urdf::parse(&arm.urdf).ok();
    for (k, name) in robot.joint_names().into_iter().enumerate() {
        let joint = urdf.as_ref().and_then(|u| u.joints.iter().find(|j| j.name == name));
        let kind = joint.map_or_else(|| "revolute".to_owned(), |j| format!("{:?}", j.kind).to_ascii_lowercase());
        if joint.is_some_and(|j| j.velocity.is_none()) {
            warn(
                &mut report.problems,
                format!(
                    "joint \"{name}\": <limit> gives no velocity; Eyrie plans with {} rad/s",
                    robot.max_velocity[k]
                ),
            );
        }
        let limit = robot.joint_limits[k];
        report.joints.push(CheckedJoint {
            name,
            kind,
            lower: limit.min,
            upper: limit.max,
            velocity: robot.max_velocity[k],
        });
    }
    for link in robot.links.iter().filter(|l| !l.shapes.is_empty()) {
        report.collision_bodies.push(CheckedBody { link: link.name.clone(), shapes: link.shapes.len() });
    }
    report.self_collision_pairs = robot.self_pairs.len();
    let names = robot.joint_names();
    let mut poses = vec![("zero".to_owned(), vec![0.0; robot.dof()])];
    for (state, group, values) in arm.srdf.as_deref().map(named_states).unwrap_or_default() {
        let chosen = arm.group.as_deref().is_none_or(|g| g == group);
        let q: Option<Vec<Real>> = names.iter().map(|n| values.iter().find(|(j, _)| j == n).map(|&(_, v)| v)).collect();
        if let Some(q) = q
            && chosen
        {
            poses.push((state, q));
        }
    }
    for (name, q) in poses {
        if let Err(e) = robot.validate_joints(&format!("pose \"{name}\""), &q) {
            warn(&mut report.problems, e.to_string());
            continue;
        }
        let in_collision = overlapping(&robot, &q);
        for c in &in_collision {
            warn(
                &mut report.problems,
                format!(
                    "pose \"{name}\": links \"{}\" and \"{}\" overlap by {:.1} mm; a pose there is refused \
                     (disable the pair in the SRDF if they touch by design)",
                    c.link, c.other, -c.distance
                ),
            );
        }
        report.poses.push(CheckedPose { name, joints: q, in_collision });
    }
    report
}

/// The report as text, one fact a line, in the manner of `check_urdf`.
pub fn text(report: &RobotCheck) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    if !report.name.is_empty() {
        let _ = writeln!(out, "robot name is: {}", report.name);
        let _ = writeln!(out, "---------- planning chain: {} joints, base first ----------", report.joints.len());
        for (k, j) in report.joints.iter().enumerate() {
            let _ = writeln!(
                out,
                "  {:>2}. {:<28} {:<11} [{:.4}, {:.4}]  {:.4}/s",
                k + 1,
                j.name,
                j.kind,
                j.lower,
                j.upper,
                j.velocity
            );
        }
        let _ = writeln!(out, "---------- collision bodies: {} links ----------", report.collision_bodies.len());
        for b in &report.collision_bodies {
            let _ = writeln!(out, "  {:<28} {} shape{}", b.link, b.shapes, if b.shapes == 1 { "" } else { "s" });
        }
        let _ = writeln!(out, "self-collision pairs checked: {}", report.self_collision_pairs);
        for p in &report.poses {
            if p.in_collision.is_empty() {
                let _ = writeln!(out, "pose \"{}\": no checked pair in collision", p.name);
            } else {
                let _ = writeln!(out, "pose \"{}\": {} pairs in collision", p.name, p.in_collision.len());
                for c in &p.in_collision {
                    let _ = writeln!(out, "  {} - {} ({:.1} mm)", c.link, c.other, c.distance);
                }
            }
        }
    }
    if report.problems.is_empty() {
        let _ = writeln!(out, "problems: none");
    } else {
        let _ = writeln!(out, "problems: {}", report.problems.len());
        for p in &report.problems {
            let _ = writeln!(out, "  {}: {}", p.severity, p.message);
        }
    }
    out
}
