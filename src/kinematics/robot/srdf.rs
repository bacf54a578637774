//! SRDF parsing: planning groups given as chains, and the link pairs whose collisions are
//! disabled (`<disable_collisions link1 link2>`).

use crate::kinematics::KinematicsError;

/// Most disabled pairs in one SRDF.
pub const MAX_DISABLED_PAIRS: usize = 10_000;

/// A planning group given as `<chain base_link tip_link>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SrdfGroup {
    /// The group's name.
    pub name: String,
    /// `(base_link, tip_link)` when the group is a chain.
    pub chain: Option<(String, String)>,
}

/// What Eyrie takes from an SRDF.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Srdf {
    /// The groups, in document order.
    pub groups: Vec<SrdfGroup>,
    /// Link pairs never checked against each other.
    pub disabled: Vec<(String, String)>,
}

fn err(message: impl Into<String>) -> KinematicsError {
    KinematicsError::field("arm.srdf", message)
}

/// Parses SRDF text.
pub fn parse(text: &str) -> Result<Srdf, KinematicsError> {
    let doc = super::urdf::robot_document(text, err)?;
    let robot = doc.root_element();
    let mut srdf = Srdf::default();
    for node in robot.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "group" => {
                let name = node.attribute("name").ok_or_else(|| err("a <group> has no name"))?.to_owned();
                let chain = node
                    .children()
                    .find(|c| c.has_tag_name("chain"))
                    .map(|c| match (c.attribute("base_link"), c.attribute("tip_link")) {
                        (Some(b), Some(t)) => Ok((b.to_owned(), t.to_owned())),
                        _ => Err(err(format!("group \"{name}\": <chain> needs base_link and tip_link"))),
                    })
                    .transpose()?;
                srdf.groups.push(SrdfGroup { name, chain });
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
    }
    Ok(srdf)
}

impl Srdf {
    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&SrdfGroup> {
        self.groups.iter().find(|g| g.name == name)
    }
}
