//! The benchmark's robot from files: a URDF, its SRDF, and the STL files its collision
//! geometry names (relative to the URDF's folder, `package://` stripped).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use base64::Engine;

use super::MbmError;
use crate::kinematics::UrdfArm;

/// Most bytes of one URDF or SRDF file read from disk.
const MAX_ROBOT_FILE_BYTES: u64 = 1 << 20;

fn read_text(file: &Path) -> Result<String, MbmError> {
    let size = std::fs::metadata(file).map_err(|e| MbmError::io(file, &e))?.len();
    if size > MAX_ROBOT_FILE_BYTES {
        return Err(MbmError::Io {
            file: file.display().to_string(),
            message: format!("is {size} bytes, more than {MAX_ROBOT_FILE_BYTES}"),
        });
    }
    std::fs::read_to_string(file).map_err(|e| MbmError::io(file, &e))
}

/// The file a URDF mesh `filename` names, relative to the URDF's folder.
fn mesh_path(folder: &Path, filename: &str) -> PathBuf {
    let relative = filename.strip_prefix("package://").unwrap_or(filename);
    let direct = folder.join(relative);
    if direct.exists() {
        return direct;
    }
    // `package://<package>/meshes/...`: the package is the URDF's folder.
    relative.split_once('/').map_or(direct.clone(), |(_, rest)| {
        let inner = folder.join(rest);
        if inner.exists() { inner } else { direct }
    })
}

/// A URDF arm read from `urdf` (and `srdf`), planning `group`: every collision mesh the URDF
/// names is read from beside it and attached (base64), as a request would carry it.
pub fn urdf_arm_from_files(urdf: &Path, srdf: Option<&Path>, group: Option<&str>) -> Result<UrdfArm, MbmError> {
    let text = read_text(urdf)?;
    let srdf_text = srdf.map(read_text).transpose()?;
    let deepest = crate::kinematics::robot::xml_depth::MAX_XML_DEPTH;
    if crate::kinematics::robot::xml_depth::max_depth(&text, deepest).is_err() {
        return Err(MbmError::field(urdf, ".", format!("nests elements more than {deepest} deep")));
    }
    let doc = roxmltree::Document::parse(&text).map_err(|e| MbmError::field(urdf, ".", format!("is not XML: {e}")))?;
    let folder = urdf.parent().unwrap_or_else(|| Path::new("."));
    let mut meshes = BTreeMap::new();
    for mesh in doc.descendants().filter(|n| n.has_tag_name("mesh")) {
        if !mesh.ancestors().any(|a| a.has_tag_name("collision")) {
            continue;
        }
        let Some(name) = mesh.attribute("filename") else { continue };
        if meshes.contains_key(name) {
            continue;
        }
        let path = mesh_path(folder, name);
        let bytes = std::fs::read(&path).map_err(|e| MbmError::io(&path, &e))?;
        meshes.insert(name.to_owned(), base64::engine::general_purpose::STANDARD.encode(bytes));
    }
    Ok(UrdfArm {
        urdf: text,
        srdf: srdf_text,
        group: srdf.and(group).map(str::to_owned),
        tip_link: None,
        meshes,
        max_acceleration: None,
        max_jerk: None,
    })
}

/// The spheres URDF (`*_spherized.urdf`, else the only `*.urdf`) and the only `*.srdf` of
/// `folder`, the benchmark folder holding the family folders.
pub fn benchmark_robot_files(folder: &Path) -> (Option<PathBuf>, Option<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(folder) else { return (None, None) };
    let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    files.sort();
    let named = |suffix: &str| -> Vec<PathBuf> {
        files.iter().filter(|p| p.to_string_lossy().ends_with(suffix)).cloned().collect()
    };
    let spheres = named("_spherized.urdf");
    let urdfs = named(".urdf");
    let srdfs = named(".srdf");
    let urdf = match (spheres.as_slice(), urdfs.as_slice()) {
        ([one], _) | ([], [one]) => Some(one.clone()),
        _ => None,
    };
    let srdf = match srdfs.as_slice() {
        [one] => Some(one.clone()),
        _ => None,
    };
    (urdf, srdf)
}
