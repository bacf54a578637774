//! Reading a MotionBenchMaker family folder: every `sceneNNNN.yaml` with its
//! `requestNNNN.yaml`, MoveIt's YAML as written (`yaml_serde`). The scene becomes the plan
//! request's `planning_scene`; the request's `start_state.joint_state` and
//! `goal_constraints[0].joint_constraints` are mapped by joint name onto the planning chain.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value;

use super::{MbmError, MbmProblem};
use crate::math::Real;

/// The part of a MoveIt `MotionPlanRequest` the benchmark uses.
#[derive(Debug, Deserialize)]
struct MotionPlanRequest {
    #[serde(default)]
    group_name: Option<String>,
    start_state: RobotState,
    goal_constraints: Vec<Constraints>,
}

#[derive(Debug, Deserialize)]
struct RobotState {
    joint_state: JointState,
}

#[derive(Debug, Deserialize)]
struct JointState {
    name: Vec<String>,
    position: Vec<Real>,
}

#[derive(Debug, Deserialize)]
struct Constraints {
    #[serde(default)]
    joint_constraints: Vec<JointConstraint>,
}

#[derive(Debug, Deserialize)]
struct JointConstraint {
    joint_name: String,
    position: Real,
}

fn parse<T: serde::de::DeserializeOwned>(file: &Path, text: &str) -> Result<T, MbmError> {
    let de = yaml_serde::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        MbmError::field(file, field, e.into_inner().to_string())
    })
}

/// Reads a scene file as the JSON `planning_scene` of a plan request (metres, as written).
pub fn read_scene(file: &Path, text: &str) -> Result<Value, MbmError> {
    let scene: Value = parse(file, text)?;
    if !scene.is_object() {
        return Err(MbmError::field(file, ".", "must be a MoveIt PlanningScene (a mapping)"));
    }
    Ok(scene)
}

/// Reads a request file: start and goal (rad) in the order of `joints` (the planning chain's
/// joint names). `group`, when given, must equal the request's `group_name`.
pub fn read_request(
    file: &Path,
    text: &str,
    joints: &[String],
    group: Option<&str>,
) -> Result<(Vec<Real>, Vec<Real>), MbmError> {
    let request: MotionPlanRequest = parse(file, text)?;
    if let (Some(want), Some(got)) = (group, request.group_name.as_deref())
        && want != got
    {
        return Err(MbmError::field(
            file,
            "group_name",
            format!("is \"{got}\", but the robot's planning group is \"{want}\""),
        ));
    }
    let state = &request.start_state.joint_state;
    if state.name.len() != state.position.len() {
        return Err(MbmError::field(
            file,
            "start_state.joint_state.position",
            format!("has {} values for {} names", state.position.len(), state.name.len()),
        ));
    }
    let start =
        joints
            .iter()
            .map(|j| {
                state.name.iter().position(|n| n == j).map(|k| state.position[k]).ok_or_else(|| {
                    MbmError::field(file, "start_state.joint_state.name", format!("has no joint \"{j}\""))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
    let Some(goal) = request.goal_constraints.first() else {
        return Err(MbmError::field(file, "goal_constraints", "is empty; a joint-space goal is needed"));
    };
    let goal = joints
        .iter()
        .map(|j| {
            goal.joint_constraints.iter().find(|c| &c.joint_name == j).map(|c| c.position).ok_or_else(|| {
                MbmError::field(
                    file,
                    "goal_constraints[0].joint_constraints",
                    format!("has no constraint on joint \"{j}\""),
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    for (field, values) in [("start_state.joint_state.position", &start), ("goal_constraints[0]", &goal)] {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(MbmError::field(file, field, format!("holds {v}, not a finite angle")));
        }
    }
    Ok((start, goal))
}

/// The number `NNNN` of `prefixNNNN.yaml`.
fn number(name: &str, prefix: &str) -> Option<usize> {
    let digits = name.strip_prefix(prefix)?.strip_suffix(".yaml")?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// True when `dir` is a folder holding at least one `requestNNNN.yaml` (a family folder).
pub fn is_family(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.filter_map(Result::ok).any(|e| number(&e.file_name().to_string_lossy(), "request").is_some())
    })
}

/// The `group_name` of the first request of family folder `dir`, if it names one.
pub fn family_group(dir: &Path) -> Option<String> {
    let mut requests: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().is_some_and(|n| number(&n.to_string_lossy(), "request").is_some()))
        .collect();
    requests.sort();
    let text = std::fs::read_to_string(requests.first()?).ok()?;
    let request: MotionPlanRequest = parse(&requests[0], &text).ok()?;
    request.group_name
}

/// Every problem of the family folder `dir`, by number: `sceneNNNN.yaml` with
/// `requestNNNN.yaml` (a file without its partner is an error naming it). The family is the
/// folder's name; `limit` keeps the first problems only.
pub fn load_family(
    dir: &Path,
    joints: &[String],
    group: Option<&str>,
    limit: Option<usize>,
) -> Result<Vec<MbmProblem>, MbmError> {
    let family = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| dir.display().to_string());
    let mut pairs: BTreeMap<usize, (Option<PathBuf>, Option<PathBuf>)> = BTreeMap::new();
    for entry in std::fs::read_dir(dir).map_err(|e| MbmError::io(dir, &e))? {
        let path = entry.map_err(|e| MbmError::io(dir, &e))?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if let Some(k) = number(&name, "scene") {
            pairs.entry(k).or_default().0 = Some(path);
        } else if let Some(k) = number(&name, "request") {
            pairs.entry(k).or_default().1 = Some(path);
        }
    }
    if pairs.is_empty() {
        return Err(MbmError::Io {
            file: dir.display().to_string(),
            message: "holds no sceneNNNN.yaml / requestNNNN.yaml pairs".into(),
        });
    }
    let read = |p: &Path| std::fs::read_to_string(p).map_err(|e| MbmError::io(p, &e));
    let mut out = Vec::new();
    for (k, (scene, request)) in pairs.into_iter().take(limit.unwrap_or(usize::MAX)) {
        let (scene, request) = match (scene, request) {
            (Some(s), Some(r)) => (s, r),
            (Some(s), None) => return Err(MbmError::field(&s, ".", format!("has no request{k:04}.yaml beside it"))),
            (None, Some(r)) => return Err(MbmError::field(&r, ".", format!("has no scene{k:04}.yaml beside it"))),
            (None, None) => continue,
        };
        let planning_scene = read_scene(&scene, &read(&scene)?)?;
        let (start, goal) = read_request(&request, &read(&request)?, joints, group)?;
        out.push(MbmProblem { family: Some(family.clone()), index: Some(k), planning_scene, start, goal });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joints() -> Vec<String> {
        ["a", "b"].map(str::to_owned).to_vec()
    }

    const REQUEST: &str = "group_name: arm\ngoal_constraints:\n  - joint_constraints:\n      - joint_name: b\n        position: 0.5\n      - joint_name: a\n        position: -0.25\nstart_state:\n  joint_state:\n    position: [1, 2, 3]\n    name: [x, b, a]\n";

    #[test]
    fn joints_are_mapped_by_name_onto_the_chain() {
        let (s, g) = read_request(Path::new("r.yaml"), REQUEST, &joints(), Some("arm")).unwrap();
        assert_eq!((s, g), (vec![3.0, 2.0], vec![-0.25, 0.5]));
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let f = Path::new("dir/request0007.yaml");
        let e = read_request(f, REQUEST, &joints(), Some("manipulator")).unwrap_err().to_string();
        assert!(e.starts_with("dir/request0007.yaml: group_name:"), "{e}");
        let missing = REQUEST.replace("name: [x, b, a]", "name: [x, b, c]");
        let e = read_request(f, &missing, &joints(), None).unwrap_err().to_string();
        assert_eq!(e, "dir/request0007.yaml: start_state.joint_state.name: has no joint \"a\"");
        let short = REQUEST.replace("position: [1, 2, 3]", "position: [1, 2]");
        let e = read_request(f, &short, &joints(), None).unwrap_err().to_string();
        assert!(e.contains("start_state.joint_state.position: has 2 values for 3 names"), "{e}");
        let goal = REQUEST.replace("joint_name: a", "joint_name: z");
        let e = read_request(f, &goal, &joints(), None).unwrap_err().to_string();
        assert!(e.contains("goal_constraints[0].joint_constraints: has no constraint on joint \"a\""), "{e}");
        let typed = REQUEST.replace("position: 0.5", "position: high");
        let e = read_request(f, &typed, &joints(), None).unwrap_err().to_string();
        assert!(e.starts_with("dir/request0007.yaml: goal_constraints[0].joint_constraints[0].position:"), "{e}");
        let e = read_request(f, "start_state: {}\n", &joints(), None).unwrap_err().to_string();
        assert!(e.contains("joint_state"), "{e}");
        let e = read_scene(Path::new("s.yaml"), "- 1\n- 2\n").unwrap_err().to_string();
        assert!(e.starts_with("s.yaml: .:"), "{e}");
        let e = read_scene(Path::new("s.yaml"), "world: [unclosed\n").unwrap_err().to_string();
        assert!(e.starts_with("s.yaml:"), "{e}");
    }

    #[test]
    fn files_pair_by_number() {
        assert_eq!(number("scene0042.yaml", "scene"), Some(42));
        assert_eq!(number("request0001.yaml", "request"), Some(1));
        assert_eq!(number("scene.yaml", "scene"), None);
        assert_eq!(number("scene12a.yaml", "scene"), None);
        assert_eq!(number("scene0001.yml", "scene"), None);
    }
}
