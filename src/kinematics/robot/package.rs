//! A robot description as it is stored: a folder of files (the URDF, an optional SRDF, the
//! meshes under their relative paths), in memory, turned into a [`UrdfArm`]. The URDF is the
//! one named, else the only `.urdf` nearest the top; each collision mesh is found relative to
//! the URDF's folder, or for `package://pkg/...` inside the folder named `pkg` (or the folder
//! whose `package.xml` names `pkg`), as ROS resolves it.

use std::collections::BTreeMap;
use std::path::Path;

use base64::Engine;

use super::arm_input::UrdfArm;
use crate::kinematics::KinematicsError;

/// Most bytes a package (an archive unpacked, or a folder) may hold (all its entries, tar headers included).
pub const MAX_UNPACKED_BYTES: u64 = 256 << 20;
/// Most entries (files and folders) in one archive.
pub const MAX_ARCHIVE_ENTRIES: usize = 4096;
/// Largest file in an archive (bytes, unpacked).
pub const MAX_ARCHIVE_FILE_BYTES: u64 = 64 << 20;

/// The files of a robot description by normalised relative path (`urdf/ur5.urdf`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotFiles {
    files: BTreeMap<String, Vec<u8>>,
}

/// Which files of a package make the arm, and its chain (the query of an archive upload).
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PackageChoice {
    /// Path of the URDF inside the package (default: the only `.urdf` nearest the top).
    #[serde(default)]
    pub urdf: Option<String>,
    /// Path of the SRDF (default: the only `.srdf`, if any; `none` for none).
    #[serde(default)]
    pub srdf: Option<String>,
    /// The SRDF group of the planning chain.
    #[serde(default)]
    pub group: Option<String>,
    /// Without a group: the chain's last link.
    #[serde(default)]
    pub tip_link: Option<String>,
    /// Each mesh as at most this many convex pieces (2 to 16) instead of its hull.
    #[serde(default)]
    pub convex_parts: Option<usize>,
}

fn refuse(field: &str, message: impl Into<String>) -> KinematicsError {
    KinematicsError::field(field, message)
}

/// `raw` (an archive entry's name) as a relative path without `.` parts; `..`, an absolute
/// path, a drive letter, a backslash or a NUL is refused, naming `at`.
pub fn normalise(raw: &str, at: &str) -> Result<String, KinematicsError> {
    if raw.starts_with('/') {
        return Err(refuse(at, "is an absolute path; an archive entry must be relative to the archive"));
    }
    if raw.contains('\\') || raw.contains('\0') || raw.split('/').next().is_some_and(|c| c.ends_with(':')) {
        return Err(refuse(at, "is not a portable relative path (no `\\`, NUL or drive letter)"));
    }
    let mut parts = Vec::new();
    for part in raw.split('/') {
        match part {
            "" | "." => {}
            ".." => return Err(refuse(at, "escapes the archive (`..`); entries must stay inside it")),
            p => parts.push(p),
        }
    }
    if parts.is_empty() {
        return Err(refuse(at, "is an empty path"));
    }
    Ok(parts.join("/"))
}

/// `reference` (relative, may hold `..`) from folder `base` ("" for the top), or `None` when
/// it leaves the package.
fn join(base: &str, reference: &str) -> Option<String> {
    let mut parts: Vec<&str> = base.split('/').filter(|p| !p.is_empty()).collect();
    for part in reference.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            p => parts.push(p),
        }
    }
    Some(parts.join("/"))
}

fn folder_of(path: &str) -> &str {
    path.rsplit_once('/').map_or("", |(f, _)| f)
}

fn depth(path: &str) -> usize {
    path.matches('/').count()
}

impl RobotFiles {
    /// Adds `data` at `path` (normalised); a second file of the same name is refused.
    pub fn insert(&mut self, path: String, data: Vec<u8>, at: &str) -> Result<(), KinematicsError> {
        if self.files.contains_key(&path) {
            return Err(refuse(at, format!("is a second entry named \"{path}\"; names must be unique")));
        }
        self.files.insert(path, data);
        Ok(())
    }

    /// The file at `path`.
    pub fn get(&self, path: &str) -> Option<&[u8]> {
        self.files.get(path).map(Vec::as_slice)
    }

    /// Every path, sorted.
    pub fn paths(&self) -> impl Iterator<Item = &str> {
        self.files.keys().map(String::as_str)
    }

    /// Number of files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// True when there is no file.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Reads folder `root` from disk with the archive's bounds (links are not followed); paths
    /// start with the folder's own name, as in an archive of it.
    pub fn from_dir(root: &Path) -> Result<Self, KinematicsError> {
        let mut files = Self::default();
        let mut total = 0u64;
        let top = std::fs::canonicalize(root)
            .ok()
            .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_else(|| "robot".to_owned());
        let mut stack = vec![(root.to_path_buf(), top)];
        let mut entries = 0;
        while let Some((dir, rel)) = stack.pop() {
            let at = |p: &Path| p.display().to_string();
            let list = std::fs::read_dir(&dir).map_err(|e| refuse(&at(&dir), format!("cannot be read: {e}")))?;
            let mut list: Vec<_> = list.filter_map(Result::ok).collect();
            list.sort_by_key(std::fs::DirEntry::file_name);
            for e in list {
                entries += 1;
                if entries > MAX_ARCHIVE_ENTRIES {
                    return Err(refuse(&at(root), format!("holds more than {MAX_ARCHIVE_ENTRIES} files and folders")));
                }
                let name = e.file_name().to_string_lossy().into_owned();
                let path = if rel.is_empty() { name } else { format!("{rel}/{name}") };
                let kind = e.file_type().map_err(|err| refuse(&at(&e.path()), err.to_string()))?;
                if kind.is_dir() {
                    stack.push((e.path(), path));
                } else if kind.is_file() {
                    let size = e.metadata().map_or(0, |m| m.len());
                    if size > MAX_ARCHIVE_FILE_BYTES {
                        return Err(refuse(
                            &at(&e.path()),
                            format!("is {size} bytes, more than {MAX_ARCHIVE_FILE_BYTES}"),
                        ));
                    }
                    total += size;
                    if total > MAX_UNPACKED_BYTES {
                        return Err(refuse(&at(root), format!("holds more than {MAX_UNPACKED_BYTES} bytes")));
                    }
                    let data = std::fs::read(e.path()).map_err(|err| refuse(&at(&e.path()), err.to_string()))?;
                    files.files.insert(path, data);
                }
            }
        }
        Ok(files)
    }

    /// The URDF: `named`, else the only `.urdf` nearest the top.
    fn urdf_path(&self, named: Option<&str>, field: &str) -> Result<String, KinematicsError> {
        if let Some(name) = named {
            let path = normalise(name, &format!("{field}.urdf"))?;
            return match self.files.contains_key(&path) {
                true => Ok(path),
                false => Err(refuse(&format!("{field}.urdf"), format!("\"{path}\" is not in the package"))),
            };
        }
        let urdfs: Vec<&str> = self.paths().filter(|p| p.to_ascii_lowercase().ends_with(".urdf")).collect();
        let Some(top) = urdfs.iter().map(|p| depth(p)).min() else {
            let xacro = self.paths().any(|p| p.ends_with(".xacro"));
            return Err(refuse(
                field,
                if xacro {
                    "holds no .urdf, only .xacro files: expand one with `xacro` (as ROS does at launch) and add the .urdf"
                } else {
                    "holds no .urdf file"
                },
            ));
        };
        let nearest: Vec<&str> = urdfs.into_iter().filter(|p| depth(p) == top).collect();
        match nearest.as_slice() {
            [one] => Ok((*one).to_owned()),
            many => Err(refuse(
                &format!("{field}.urdf"),
                format!(
                    "the package holds several URDFs ({}); name one with the `urdf` query parameter",
                    many.join(", ")
                ),
            )),
        }
    }

    /// The SRDF: `named` (`none` for none), else the only `.srdf`, else none.
    fn srdf_path(&self, named: Option<&str>, field: &str) -> Result<Option<String>, KinematicsError> {
        match named {
            Some("none") => Ok(None),
            Some(name) => {
                let path = normalise(name, &format!("{field}.srdf"))?;
                match self.files.contains_key(&path) {
                    true => Ok(Some(path)),
                    false => Err(refuse(&format!("{field}.srdf"), format!("\"{path}\" is not in the package"))),
                }
            }
            None => {
                let srdfs: Vec<&str> = self.paths().filter(|p| p.to_ascii_lowercase().ends_with(".srdf")).collect();
                match srdfs.as_slice() {
                    [] => Ok(None),
                    [one] => Ok(Some((*one).to_owned())),
                    many => Err(refuse(
                        &format!("{field}.srdf"),
                        format!(
                            "the package holds several SRDFs ({}); name one with `srdf` (or `none`)",
                            many.join(", ")
                        ),
                    )),
                }
            }
        }
    }

    /// Folders that are ROS package `pkg`: named `pkg`, or holding a `package.xml` naming it.
    fn package_folders(&self, pkg: &str) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for path in self.paths() {
            // Every ancestor folder named `pkg` is a candidate, not only the file's own folder.
            let mut prefix = 0;
            while let Some(slash) = path[prefix..].find('/') {
                let ancestor = &path[..prefix + slash];
                if ancestor.rsplit('/').next() == Some(pkg) && !out.iter().any(|f| f == ancestor) {
                    out.push(ancestor.to_owned());
                }
                prefix += slash + 1;
            }
            let folder = folder_of(path);
            let named = folder.rsplit('/').next() == Some(pkg);
            let declared = path.rsplit('/').next() == Some("package.xml")
                && roxmltree::Document::parse(&String::from_utf8_lossy(self.get(path).unwrap_or_default()))
                    .ok()
                    .and_then(|d| {
                        d.descendants()
                            .find(|n| n.has_tag_name("name"))
                            .and_then(|n| n.text().map(str::trim).map(str::to_owned))
                    })
                    .is_some_and(|n| n == pkg);
            if (named || declared) && !out.iter().any(|f| f == folder) {
                out.push(folder.to_owned());
            }
        }
        out.sort_by_key(|f| (depth(f), f.clone()));
        out
    }

    /// The package path of mesh `filename` as the URDF at `urdf` names it.
    fn resolve_mesh(&self, urdf: &str, filename: &str, at: &str) -> Result<String, KinematicsError> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (pkg, inner) = rest.split_once('/').unwrap_or((rest, ""));
            let folders = self.package_folders(pkg);
            if folders.is_empty() {
                // A package packed without its own folder: the top, or the URDF folder's parent.
                let top = folder_of(folder_of(urdf));
                if let Some(path) = [top, ""].iter().filter_map(|f| join(f, inner)).find(|p| self.files.contains_key(p))
                {
                    return Ok(path);
                }
                return Err(refuse(
                    at,
                    format!(
                        "names package \"{pkg}\", but no folder of the package is named \"{pkg}\" (nor has a package.xml naming it), and \"{inner}\" is not at its top"
                    ),
                ));
            }
            for folder in &folders {
                if let Some(path) = join(folder, inner).filter(|p| self.files.contains_key(p)) {
                    return Ok(path);
                }
            }
            return Err(refuse(at, format!("is missing: no \"{inner}\" in package folder \"{}\"", folders[0])));
        }
        let reference = filename.strip_prefix("file://").unwrap_or(filename);
        if reference.starts_with('/') {
            return Err(refuse(
                at,
                "is an absolute path, which cannot be found inside the package; use package:// or a path relative to the URDF",
            ));
        }
        match join(folder_of(urdf), reference) {
            Some(path) if self.files.contains_key(&path) => Ok(path),
            Some(path) => {
                Err(refuse(at, format!("is missing: \"{path}\" (relative to the URDF's folder) is not in the package")))
            }
            None => Err(refuse(at, "leaves the package (too many `..`)")),
        }
    }

    /// The URDF arm these files describe: the URDF and SRDF texts, and every collision mesh
    /// the URDF names (base64), keyed by its file name exactly as written; `field` names the
    /// package in errors.
    pub fn urdf_arm(&self, choice: &PackageChoice, field: &str) -> Result<UrdfArm, KinematicsError> {
        let urdf_path = self.urdf_path(choice.urdf.as_deref(), field)?;
        let text = |path: &str| {
            String::from_utf8(self.files[path].clone())
                .map_err(|_| refuse(&format!("{field}[\"{path}\"]"), "is not UTF-8 text"))
        };
        let urdf = text(&urdf_path)?;
        let srdf = self.srdf_path(choice.srdf.as_deref(), field)?.map(|p| text(&p)).transpose()?;
        let doc = roxmltree::Document::parse(&urdf)
            .map_err(|e| refuse(&format!("{field}[\"{urdf_path}\"]"), format!("is not XML: {e}")))?;
        let mut meshes = BTreeMap::new();
        for mesh in doc.descendants().filter(|n| n.has_tag_name("mesh")) {
            let Some(link) = mesh.ancestors().find(|a| a.has_tag_name("link")) else { continue };
            if !mesh.ancestors().any(|a| a.has_tag_name("collision")) {
                continue;
            }
            let Some(name) = mesh.attribute("filename") else { continue };
            if meshes.contains_key(name) {
                continue;
            }
            let at = format!(
                "{field}[\"{urdf_path}\"]: link \"{}\", collision mesh \"{name}\"",
                link.attribute("name").unwrap_or("?")
            );
            let path = self.resolve_mesh(&urdf_path, name, &at)?;
            meshes.insert(name.to_owned(), base64::engine::general_purpose::STANDARD.encode(&self.files[&path]));
        }
        Ok(UrdfArm {
            urdf,
            srdf,
            group: choice.group.clone(),
            tip_link: choice.tip_link.clone(),
            meshes,
            max_acceleration: None,
            max_jerk: None,
            convex_parts: choice.convex_parts,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_normalised_and_escapes_refused() {
        assert_eq!(normalise("./a//b/c.stl", "x").unwrap(), "a/b/c.stl");
        for bad in ["../a", "a/../../b", "/etc/passwd", "C:/x", "a\\b", ""] {
            assert!(normalise(bad, "x").is_err(), "{bad}");
        }
        assert_eq!(join("pkg/urdf", "../meshes/a.stl").as_deref(), Some("pkg/meshes/a.stl"));
        assert_eq!(join("", "../a"), None);
    }

    #[test]
    fn package_urls_resolve_by_folder_name_and_relative_paths_by_the_urdf_folder() {
        let mut f = RobotFiles::default();
        for p in ["top/ur_description/urdf/ur5.urdf", "top/ur_description/meshes/base.stl", "top/other/meshes/base.stl"]
        {
            f.insert(p.to_owned(), vec![1], p).unwrap();
        }
        let urdf = "top/ur_description/urdf/ur5.urdf";
        assert_eq!(
            f.resolve_mesh(urdf, "package://ur_description/meshes/base.stl", "m").unwrap(),
            "top/ur_description/meshes/base.stl"
        );
        assert_eq!(f.resolve_mesh(urdf, "../meshes/base.stl", "m").unwrap(), "top/ur_description/meshes/base.stl");
        let missing = f.resolve_mesh(urdf, "package://ur_description/meshes/wrist.stl", "m").unwrap_err().to_string();
        assert!(missing.contains("wrist.stl") && missing.contains("top/ur_description"), "{missing}");
        assert!(f.resolve_mesh(urdf, "package://nope/a.stl", "m").is_err());
        assert!(f.resolve_mesh(urdf, "file:///abs/a.stl", "m").is_err());
    }
}
