//! Mesh files as ROS reads them: STL (binary or ASCII), COLLADA (`.dae`, its `<unit meter>`
//! and node transforms applied) and Wavefront OBJ, through the `mesh-loader` crate, into one
//! triangle soup in metres (COLLADA) or the file's units (STL, OBJ: metres by ROS convention).

use std::path::Path;

use crate::math::Real;

/// Largest mesh file accepted (bytes, after base64 decoding).
pub const MAX_MESH_BYTES: usize = super::stl::MAX_STL_BYTES;
/// Most triangles in one mesh file.
pub const MAX_MESH_TRIANGLES: usize = super::stl::MAX_STL_TRIANGLES;

/// A file's format, from its extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// `.stl`
    Stl,
    /// `.dae`
    Collada,
    /// `.obj`
    Obj,
}

impl MeshFormat {
    /// The format of `filename`, or `None` for another extension.
    pub fn of(filename: &str) -> Option<Self> {
        let ext = Path::new(filename).extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Some(Self::Stl),
            "dae" => Some(Self::Collada),
            "obj" => Some(Self::Obj),
            _ => None,
        }
    }
}

/// A triangle mesh: vertices and index triples.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    /// Vertices (m, or the file's units).
    pub vertices: Vec<[Real; 3]>,
    /// Vertex indices per triangle.
    pub triangles: Vec<[u32; 3]>,
}

/// Whether an STL file is binary: its size is what its header's triangle count says
/// (the rule assimp applies first, since a binary header may begin with `solid` too).
fn is_binary_stl(bytes: &[u8]) -> bool {
    bytes.len() >= 84
        && 84 + 50 * u64::from(u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]])) == bytes.len() as u64
}

/// An STL that is not ASCII must be as long as its header's triangle count says.
fn check_stl(bytes: &[u8]) -> Result<(), String> {
    if is_binary_stl(bytes) {
        let n = (bytes.len() - 84) / 50;
        if n > MAX_MESH_TRIANGLES {
            return Err(format!("has {n} triangles, more than the {MAX_MESH_TRIANGLES} allowed per file"));
        }
        return Ok(());
    }
    let start = bytes.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(bytes.len());
    if bytes[start..].starts_with(b"solid") {
        return Ok(());
    }
    if bytes.len() < 84 {
        return Err(format!("is {} bytes: too short for binary STL (84-byte header) and not ASCII STL", bytes.len()));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
    Err(format!(
        "says it holds {n} triangles, which take {} bytes, but it is {} bytes (a binary STL that lies about its \
         size; urdfdom's readers refuse it too)",
        84 + 50 * u64::from(n),
        bytes.len()
    ))
}

/// Reads `bytes` as `format`. Every failure is a message to follow the file's name.
pub fn read(format: MeshFormat, bytes: &[u8]) -> Result<MeshData, String> {
    if bytes.len() > MAX_MESH_BYTES {
        return Err(format!("is {} bytes, more than the {MAX_MESH_BYTES} allowed", bytes.len()));
    }
    let mut owned = None;
    if format == MeshFormat::Stl {
        check_stl(bytes)?;
        if is_binary_stl(bytes) && bytes.starts_with(b"solid") {
            // The header is free text: blank its `solid` so that the reader takes it as binary.
            let mut copy = bytes.to_vec();
            copy[..5].fill(b' ');
            owned = Some(copy);
        }
    }
    let bytes = owned.as_deref().unwrap_or(bytes);
    // The parsers index into what they read; a malformed file must be an error, never a panic.
    let scene = std::panic::catch_unwind(|| match format {
        MeshFormat::Stl => mesh_loader::stl::from_slice(bytes),
        MeshFormat::Collada => mesh_loader::collada::from_slice(bytes),
        // Materials (`mtllib`) are not needed for collision: no file is read.
        MeshFormat::Obj => {
            mesh_loader::obj::from_slice(bytes, None, |_| Err::<Vec<u8>, _>(std::io::ErrorKind::NotFound.into()))
        }
    })
    .map_err(|_| "could not be parsed (the reader failed on it)".to_owned())?
    .map_err(|e| format!("could not be parsed: {e}"))?;
    let mut mesh = MeshData::default();
    for m in &scene.meshes {
        let base = u32::try_from(mesh.vertices.len()).map_err(|_| "has too many vertices".to_owned())?;
        let count = m.vertices.len() as u32;
        for f in &m.faces {
            if f.iter().any(|&i| i >= count) {
                return Err(format!("mesh \"{}\" has a face with a vertex index beyond its {count} vertices", m.name));
            }
            mesh.triangles.push([base + f[0], base + f[1], base + f[2]]);
            if mesh.triangles.len() > MAX_MESH_TRIANGLES {
                return Err(format!("has more than {MAX_MESH_TRIANGLES} triangles"));
            }
        }
        for v in &m.vertices {
            let v = v.map(Real::from);
            if !v.iter().all(|x| x.is_finite() && x.abs() <= 1e7) {
                return Err("has a vertex that is not finite or beyond ±1e7".to_owned());
            }
            mesh.vertices.push(v);
        }
    }
    if mesh.triangles.is_empty() {
        return Err("has no triangles".to_owned());
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DAE: &str = r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.001" name="millimeter"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 100 0 0 0 200 50</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##;

    #[test]
    fn collada_units_and_obj_and_stl_read_the_same_triangle() {
        let dae = read(MeshFormat::Collada, DAE.as_bytes()).unwrap();
        let obj = read(MeshFormat::Obj, b"v 0 0 0\nv 0.1 0 0\nv 0 0.2 0.05\nf 1 2 3\n").unwrap();
        let stl = read(
            MeshFormat::Stl,
            b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.2 0.05\nendloop\nendfacet\nendsolid t\n",
        )
        .unwrap();
        for m in [&dae, &obj, &stl] {
            assert_eq!(m.triangles.len(), 1);
            let v: Vec<[Real; 3]> = m.triangles[0].iter().map(|&i| m.vertices[i as usize]).collect();
            let want = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.2, 0.05]];
            for (a, b) in v.iter().zip(want) {
                assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-6), "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn a_binary_stl_that_lies_about_its_size_is_refused() {
        let mut bin = b"solid but binary".to_vec();
        bin.resize(80, 0);
        bin.extend(1u32.to_le_bytes());
        bin.extend([0u8; 12]);
        for v in [[0.0f32, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.2, 0.05]] {
            v.iter().for_each(|c| bin.extend(c.to_le_bytes()));
        }
        bin.extend([0u8; 2]);
        let m = read(MeshFormat::Stl, &bin).unwrap();
        assert_eq!((m.triangles.len(), m.vertices[1]), (1, [0.1f32 as Real, 0.0, 0.0]));
        let mut bin = vec![0u8; 80];
        bin.extend(1_000_000u32.to_le_bytes());
        bin.extend([0u8; 50]);
        let e = read(MeshFormat::Stl, &bin).unwrap_err();
        assert!(e.contains("1000000 triangles") && e.contains("lies"), "{e}");
        assert!(MeshFormat::of("package://x/meshes/a.DAE") == Some(MeshFormat::Collada));
        assert!(MeshFormat::of("a.ply").is_none());
    }
}
