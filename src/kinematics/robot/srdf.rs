//! SRDF parsing as MoveIt reads it: planning groups (`<chain>`, `<joint>` and `<link>` lists,
//! `<group>` subgroups), `<virtual_joint>`, named poses (`<group_state>`), `<end_effector>`
//! and the link pairs whose collisions are disabled (`<disable_collisions link1 link2>`).
//! Resolving a group against the URDF is [`super::srdf_group`].

use crate::kinematics::KinematicsError;
use crate::math::Real;

/// Most disabled pairs in one SRDF.
pub const MAX_DISABLED_PAIRS: usize = 10_000;
/// Most groups, named poses, end effectors and virtual joints (each) in one SRDF.
pub const MAX_SRDF_ITEMS: usize = 1_000;
/// Most members (chains, joints, links, subgroups) of one group.
pub const MAX_GROUP_MEMBERS: usize = 512;

/// A planning group: the union of its chains, joints, links and subgroups (MoveIt's rule).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SrdfGroup {
    /// The group's name.
    pub name: String,
    /// `(base_link, tip_link)` of its `<chain>` elements.
    pub chains: Vec<(String, String)>,
    /// `<joint name>` members.
    pub joints: Vec<String>,
    /// `<link name>` members (MoveIt adds each link's parent joint).
    pub links: Vec<String>,
    /// `<group name>` members (subgroups).
    pub subgroups: Vec<String>,
}

/// A named pose of a group: `<group_state name group>` with `<joint name value>` entries.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GroupState {
    /// The pose's name (`"ready"`, `"home"`).
    pub name: String,
    /// The group it belongs to.
    pub group: String,
    /// Joint values (rad or m), by joint name, in document order.
    pub values: Vec<(String, Real)>,
}

/// `<virtual_joint name type parent_frame child_link>`: how the robot's root is fixed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VirtualJoint {
    /// Its name.
    pub name: String,
    /// `fixed`, `floating` or `planar`.
    pub kind: String,
    /// The URDF link it carries (the root link).
    pub child_link: String,
}

/// `<end_effector name parent_link group parent_group>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EndEffector {
    /// Its name.
    pub name: String,
    /// The link it is attached to.
    pub parent_link: String,
    /// The group of the end effector's own joints (a gripper).
    pub group: String,
    /// The arm group it ends, when given.
    pub parent_group: Option<String>,
}

/// What Eyrie takes from an SRDF.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Srdf {
    /// The groups, in document order.
    pub groups: Vec<SrdfGroup>,
    /// Named poses, in document order.
    pub states: Vec<GroupState>,
    /// Virtual joints.
    pub virtual_joints: Vec<VirtualJoint>,
    /// End effectors.
    pub end_effectors: Vec<EndEffector>,
    /// Link pairs never checked against each other.
    pub disabled: Vec<(String, String)>,
}

fn err(message: impl Into<String>) -> KinematicsError {
    KinematicsError::field("arm.srdf", message)
}

fn attr<'a>(node: roxmltree::Node<'a, '_>, name: &str, what: &str) -> Result<&'a str, KinematicsError> {
    node.attribute(name).ok_or_else(|| err(format!("{what} needs a \"{name}\" attribute (MoveIt refuses it too)")))
}

fn group(node: roxmltree::Node<'_, '_>) -> Result<SrdfGroup, KinematicsError> {
    let name = attr(node, "name", "a <group>")?.to_owned();
    let mut g = SrdfGroup { name, ..SrdfGroup::default() };
    let what = format!("group \"{}\"", g.name);
    for c in node.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "chain" => g.chains.push((
                attr(c, "base_link", &format!("{what}: <chain>"))?.to_owned(),
                attr(c, "tip_link", &format!("{what}: <chain>"))?.to_owned(),
            )),
            "joint" => g.joints.push(attr(c, "name", &format!("{what}: <joint>"))?.to_owned()),
            "link" => g.links.push(attr(c, "name", &format!("{what}: <link>"))?.to_owned()),
            "group" => g.subgroups.push(attr(c, "name", &format!("{what}: <group>"))?.to_owned()),
            _ => {}
        }
        if g.chains.len() + g.joints.len() + g.links.len() + g.subgroups.len() > MAX_GROUP_MEMBERS {
            return Err(err(format!("{what}: more than {MAX_GROUP_MEMBERS} members")));
        }
    }
    Ok(g)
}

/// A `<group_state>`; `None` for one without a name or a group, which srdfdom skips too.
fn state(node: roxmltree::Node<'_, '_>) -> Result<Option<GroupState>, KinematicsError> {
    let (Some(name), Some(group)) = (node.attribute("name"), node.attribute("group")) else { return Ok(None) };
    let (name, group) = (name.to_owned(), group.to_owned());
    let mut values = Vec::new();
    for j in node.children().filter(|c| c.has_tag_name("joint")) {
        let what = format!("group_state \"{name}\": <joint>");
        let joint = attr(j, "name", &what)?.to_owned();
        let text = attr(j, "value", &what)?;
        // A multi-variable joint lists several values; a chain joint has one.
        let first = text.split_whitespace().next().unwrap_or("");
        let value = first
            .parse::<Real>()
            .ok()
            .filter(|v| v.is_finite() && v.abs() <= 1e6)
            .ok_or_else(|| err(format!("{what} \"{joint}\": value=\"{text}\" is not a finite number")))?;
        values.push((joint, value));
        if values.len() > MAX_GROUP_MEMBERS {
            return Err(err(format!("group_state \"{name}\": more than {MAX_GROUP_MEMBERS} joints")));
        }
    }
    Ok(Some(GroupState { name, group, values }))
}

/// Parses SRDF text.
pub fn parse(text: &str) -> Result<Srdf, KinematicsError> {
    let doc = super::urdf::robot_document(text, err)?;
    let robot = doc.root_element();
    let mut srdf = Srdf::default();
    for node in robot.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "group" => srdf.groups.push(group(node)?),
            "group_state" => srdf.states.extend(state(node)?),
            "virtual_joint" => {
                let name = attr(node, "name", "a <virtual_joint>")?.to_owned();
                let what = format!("virtual_joint \"{name}\"");
                let kind = attr(node, "type", &what)?.to_owned();
                let child_link = attr(node, "child_link", &what)?.to_owned();
                srdf.virtual_joints.push(VirtualJoint { name, kind, child_link });
            }
            "end_effector" => {
                let name = attr(node, "name", "an <end_effector>")?.to_owned();
                let what = format!("end_effector \"{name}\"");
                srdf.end_effectors.push(EndEffector {
                    parent_link: attr(node, "parent_link", &what)?.to_owned(),
                    group: attr(node, "group", &what)?.to_owned(),
                    parent_group: node.attribute("parent_group").map(str::to_owned),
                    name,
                });
            }
            "disable_collisions" => {
                match (node.attribute("link1"), node.attribute("link2")) {
                    (Some(a), Some(b)) => srdf.disabled.push((a.to_owned(), b.to_owned())),
                    _ => return Err(err("<disable_collisions> needs link1 and link2")),
                }
                if srdf.disabled.len() > MAX_DISABLED_PAIRS {
                    return Err(err(format!("more than {MAX_DISABLED_PAIRS} disabled pairs")));
                }
            }
            _ => {}
        }
        let items = srdf.groups.len().max(srdf.states.len()).max(srdf.virtual_joints.len());
        if items.max(srdf.end_effectors.len()) > MAX_SRDF_ITEMS {
            return Err(err(format!(
                "more than {MAX_SRDF_ITEMS} groups, group states, virtual joints or end effectors"
            )));
        }
    }
    Ok(srdf)
}

impl Srdf {
    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&SrdfGroup> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The named pose `name` of group `group`.
    pub fn state(&self, group: &str, name: &str) -> Option<&GroupState> {
        self.states.iter().find(|s| s.group == group && s.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_every_group_form_and_the_named_poses() {
        let text = r#"<robot name="r">
            <virtual_joint name="v" type="fixed" parent_frame="world" child_link="base"/>
            <group name="a"><chain base_link="base" tip_link="tip"/></group>
            <group name="b"><joint name="j1"/><joint name="j2"/></group>
            <group name="c"><link name="l1"/><group name="b"/></group>
            <group_state name="ready" group="b"><joint name="j1" value="0.5"/><joint name="j2" value="-1"/></group_state>
            <end_effector name="hand" parent_link="tip" group="c" parent_group="a"/>
            <disable_collisions link1="l1" link2="tip" reason="Adjacent"/>
        </robot>"#;
        let s = parse(text).unwrap();
        assert_eq!(s.groups.len(), 3);
        assert_eq!(s.groups[0].chains, vec![("base".to_owned(), "tip".to_owned())]);
        assert_eq!(s.groups[1].joints, vec!["j1".to_owned(), "j2".to_owned()]);
        assert_eq!((s.groups[2].links.clone(), s.groups[2].subgroups.clone()), (vec!["l1".into()], vec!["b".into()]));
        assert_eq!(s.state("b", "ready").unwrap().values, vec![("j1".into(), 0.5), ("j2".into(), -1.0)]);
        assert_eq!(s.virtual_joints[0].child_link, "base");
        assert_eq!(s.end_effectors[0].parent_group.as_deref(), Some("a"));
        assert_eq!(s.disabled, vec![("l1".into(), "tip".into())]);
        let e = parse(r#"<robot><group_state name="x" group="b"><joint name="j" value="nan"/></group_state></robot>"#);
        assert!(e.unwrap_err().to_string().contains("\"j\": value=\"nan\""));
    }
}
