//! Parsing a URDF document into a checked tree: unique names, existing links, one root, no loop.

use roxmltree::Document;

use super::joints::{parse_joint, resolve_mimics};
use super::tree::{
    MAX_LINK_NAME, MAX_URDF_BYTES, MAX_URDF_COLLISIONS, MAX_URDF_LINKS, Urdf, UrdfCollision, UrdfJoint, UrdfLink,
};
use super::xml::{err, geometry, origin};
use crate::kinematics::KinematicsError;
use crate::kinematics::robot::xml_depth;

/// Parses a `<robot>` XML document (URDF or SRDF) of at most [`MAX_URDF_BYTES`]; `err` names
/// the request field in the error.
pub(crate) fn robot_document(text: &str, err: fn(String) -> KinematicsError) -> Result<Document<'_>, KinematicsError> {
    if text.len() > MAX_URDF_BYTES {
        return Err(err(format!("is {} bytes, more than the {MAX_URDF_BYTES} allowed", text.len())));
    }
    if let Err(depth) = xml_depth::max_depth(text, xml_depth::MAX_XML_DEPTH) {
        return Err(err(format!(
            "elements are nested {depth} deep or more; at most {} levels are allowed",
            xml_depth::MAX_XML_DEPTH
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

#[cfg(test)]
mod tests {
    use super::parse;
    use crate::kinematics::robot::urdf::rpy_rotation;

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
