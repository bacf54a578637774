//! Test helpers for robots: a reader for the block-YAML subset of MotionBenchMaker's files,
//! and an independent URDF forward kinematics written from the URDF specification.

#![allow(dead_code)]

use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use serde_json::{Map, Value};

pub mod dense;
pub mod mbm;

/// The shared MotionBenchMaker folder.
pub const MBM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/benchmarks/mbm-ur5");

/// Parses block YAML (mappings, `- ` sequences, flow sequences of scalars) into JSON.
pub fn yaml(text: &str) -> Value {
    let mut lines: Vec<(usize, String)> = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|l| (l.len() - l.trim_start().len(), l.trim().to_owned()))
        .collect();
    let mut at = 0;
    block(&mut lines, &mut at)
}

fn block(lines: &mut [(usize, String)], at: &mut usize) -> Value {
    let indent = lines[*at].0;
    if lines[*at].1.starts_with("- ") || lines[*at].1 == "-" {
        let mut items = Vec::new();
        while *at < lines.len() && lines[*at].0 == indent && lines[*at].1.starts_with('-') {
            let rest = lines[*at].1[1..].trim_start().to_owned();
            if rest.is_empty() {
                *at += 1;
                items.push(block(lines, at));
            } else if rest.contains(": ") || rest.ends_with(':') {
                lines[*at] = (indent + 2, rest);
                items.push(block(lines, at));
            } else {
                items.push(scalar(&rest));
                *at += 1;
            }
        }
        return Value::Array(items);
    }
    let mut map = Map::new();
    while *at < lines.len() && lines[*at].0 == indent && !lines[*at].1.starts_with("- ") {
        let line = lines[*at].1.clone();
        let (key, value) = line.split_once(':').expect("key: value");
        let value = value.trim();
        *at += 1;
        let v = if value.is_empty() {
            if *at < lines.len() && (lines[*at].0 > indent || lines[*at].1.starts_with("- ")) {
                block(lines, at)
            } else {
                Value::Null
            }
        } else {
            scalar(value)
        };
        map.insert(key.trim().to_owned(), v);
    }
    Value::Object(map)
}

fn scalar(s: &str) -> Value {
    if let Some(inner) = s.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
        return Value::Array(inner.split(',').map(str::trim).filter(|x| !x.is_empty()).map(scalar).collect());
    }
    match s {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        "\"\"" | "''" => Value::String(String::new()),
        _ => s.parse::<f64>().map_or_else(|_| Value::String(s.trim_matches('"').to_owned()), |x| serde_json::json!(x)),
    }
}

/// Numbers of a JSON array.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// `xyz` and `rpy` as an isometry in mm, from the URDF definition `Rz(y) Ry(p) Rx(r)`.
pub fn origin(node: roxmltree::Node<'_, '_>) -> Isometry3<f64> {
    let read = |attr: &str| -> Vector3<f64> {
        node.children()
            .find(|c| c.has_tag_name("origin"))
            .and_then(|o| o.attribute(attr))
            .map(|t| {
                let v: Vec<f64> = t.split_whitespace().map(|x| x.parse().unwrap()).collect();
                Vector3::new(v[0], v[1], v[2])
            })
            .unwrap_or_else(Vector3::zeros)
    };
    let (xyz, rpy) = (read("xyz") * 1000.0, read("rpy"));
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy.z)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), rpy.y)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), rpy.x);
    Isometry3::from_parts(Translation3::from(xyz), UnitQuaternion::from_rotation_matrix(&r))
}

/// A joint as read: `(name, type, parent link, child link, origin, axis)`.
pub type JointRow = (String, String, usize, usize, Isometry3<f64>, Vector3<f64>);

/// An independent reading of a URDF: every link's world pose (mm) for named joint values
/// (others at zero), and every link's collision spheres (centre in the link frame, mm; radius).
pub struct UrdfCheck {
    /// Link names.
    pub links: Vec<String>,
    /// Per link, spheres `(centre, radius)` in the link frame (mm).
    pub spheres: Vec<Vec<(Vector3<f64>, f64)>>,
    /// Joints: `(name, type, parent link, child link, origin, axis)`.
    pub joints: Vec<JointRow>,
    /// [`Self::checked_pairs_rigid`]'s answers by their arguments, computed once each.
    pairs_memo: std::sync::Mutex<Vec<PairsMemo>>,
}

/// One memoised [`UrdfCheck::checked_pairs_rigid`]: its arguments and its answer.
type PairsMemo = (Vec<(usize, usize)>, Vec<usize>, std::sync::Arc<Vec<(usize, usize)>>);

impl UrdfCheck {
    /// Reads `text`.
    pub fn new(text: &str) -> Self {
        let doc = roxmltree::Document::parse(text).unwrap();
        let robot = doc.root_element();
        let mut links = Vec::new();
        let mut spheres = Vec::new();
        for l in robot.children().filter(|n| n.has_tag_name("link")) {
            links.push(l.attribute("name").unwrap().to_owned());
            let mut s = Vec::new();
            for c in l.children().filter(|n| n.has_tag_name("collision")) {
                let sphere = c.descendants().find(|n| n.has_tag_name("sphere"));
                if let Some(sp) = sphere {
                    let r: f64 = sp.attribute("radius").unwrap().parse().unwrap();
                    s.push((origin(c).translation.vector, r * 1000.0));
                }
            }
            spheres.push(s);
        }
        let index = |name: &str| links.iter().position(|l| l == name).unwrap();
        let mut joints = Vec::new();
        for j in robot.children().filter(|n| n.has_tag_name("joint")) {
            let link_of = |tag: &str| j.children().find(|c| c.has_tag_name(tag)).unwrap().attribute("link").unwrap();
            let axis = j
                .children()
                .find(|c| c.has_tag_name("axis"))
                .and_then(|a| a.attribute("xyz"))
                .map(|t| {
                    let v: Vec<f64> = t.split_whitespace().map(|x| x.parse().unwrap()).collect();
                    Vector3::new(v[0], v[1], v[2]).normalize()
                })
                .unwrap_or_else(Vector3::x);
            joints.push((
                j.attribute("name").unwrap().to_owned(),
                j.attribute("type").unwrap().to_owned(),
                index(link_of("parent")),
                index(link_of("child")),
                origin(j),
                axis,
            ));
        }
        Self { links, spheres, joints, pairs_memo: std::sync::Mutex::default() }
    }

    /// The link pairs a self-collision check looks at: every pair except the SRDF's `disabled`
    /// ones, links of one rigid body (joined by fixed joints) and bodies joined by one joint.
    pub fn checked_pairs(&self, disabled: &[(usize, usize)]) -> Vec<(usize, usize)> {
        let fixed: Vec<usize> = (0..self.joints.len()).filter(|&j| self.joints[j].1 == "fixed").collect();
        self.checked_pairs_rigid(disabled, &fixed)
    }

    /// [`Self::checked_pairs_rigid`], computed once per distinct `disabled` and `rigid`.
    pub fn checked_pairs_rigid_once(
        &self,
        disabled: &[(usize, usize)],
        rigid: &[usize],
    ) -> std::sync::Arc<Vec<(usize, usize)>> {
        let mut memo = self.pairs_memo.lock().unwrap();
        if let Some((_, _, pairs)) = memo.iter().find(|(d, r, _)| d == disabled && r == rigid) {
            return pairs.clone();
        }
        let pairs = std::sync::Arc::new(self.checked_pairs_rigid(disabled, rigid));
        memo.push((disabled.to_vec(), rigid.to_vec(), pairs.clone()));
        pairs
    }

    /// [`Self::checked_pairs`] where the joints `rigid` (indices) do not move.
    pub fn checked_pairs_rigid(&self, disabled: &[(usize, usize)], rigid: &[usize]) -> Vec<(usize, usize)> {
        let n = self.links.len();
        // Rigid bodies: links joined by joints that do not move share a label.
        let mut body: Vec<usize> = (0..n).collect();
        for _ in 0..n {
            for j in rigid.iter().map(|&j| &self.joints[j]) {
                let m = body[j.2].min(body[j.3]);
                body[j.2] = m;
                body[j.3] = m;
            }
        }
        let adjacent = |a: usize, b: usize| {
            self.joints.iter().enumerate().any(|(k, j)| {
                !rigid.contains(&k) && ((body[j.2] == a && body[j.3] == b) || (body[j.2] == b && body[j.3] == a))
            })
        };
        let mut pairs = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                let skipped = body[a] == body[b]
                    || adjacent(body[a], body[b])
                    || disabled.contains(&(a, b))
                    || disabled.contains(&(b, a));
                if !skipped {
                    pairs.push((a, b));
                }
            }
        }
        pairs
    }

    /// Index of a link.
    pub fn link(&self, name: &str) -> usize {
        self.links.iter().position(|l| l == name).unwrap()
    }

    /// Every link's world pose: the product of `origin · Rot(axis, q)` (or `origin ·
    /// Trans(1000 q axis)` for a prismatic joint, q in m) from the root down.
    pub fn poses(&self, values: &[(&str, f64)]) -> Vec<Isometry3<f64>> {
        let mut pose: Vec<Option<Isometry3<f64>>> = vec![None; self.links.len()];
        let root = (0..self.links.len()).find(|&l| !self.joints.iter().any(|j| j.3 == l)).unwrap();
        pose[root] = Some(Isometry3::identity());
        for _ in 0..self.links.len() {
            for (name, kind, parent, child, origin, axis) in &self.joints {
                if let (Some(p), None) = (pose[*parent], pose[*child]) {
                    let q = values.iter().find(|(n, _)| n == name).map_or(0.0, |v| v.1);
                    // A fixed joint does not move (its axis may be zero: urdfdom ignores it).
                    let motion = if kind == "fixed" || q == 0.0 {
                        Isometry3::identity()
                    } else if kind == "prismatic" {
                        Isometry3::from_parts(Translation3::from(axis * (1000.0 * q)), UnitQuaternion::identity())
                    } else {
                        let turn = UnitQuaternion::from_axis_angle(&Unit::new_normalize(*axis), q);
                        Isometry3::from_parts(Translation3::identity(), turn)
                    };
                    pose[*child] = Some(p * origin * motion);
                }
            }
        }
        pose.into_iter().map(Option::unwrap).collect()
    }
}
