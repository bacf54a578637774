//! Mesh checks: triangle indices in range, closed and consistently oriented (every directed
//! edge once, its reverse once), so the mesh bounds a solid. Inward-facing meshes are flipped.

use std::collections::HashMap;

use super::GeometryError;
use crate::math::Real;

/// Checks the triangles of a mesh with `vertices` (the field is `field`, e.g. `obstacles[3]`)
/// and returns them as `u32` indices, oriented outwards (positive signed volume).
pub fn check_closed_oriented(
    field: &str,
    vertices: &[[Real; 3]],
    triangles: &[[u64; 3]],
) -> Result<Vec<[u32; 3]>, GeometryError> {
    if triangles.len() < 4 {
        return Err(GeometryError::invalid(
            format!("{field}.triangles"),
            format!("a closed mesh needs at least 4 triangles, got {}", triangles.len()),
        ));
    }
    let mut out = Vec::with_capacity(triangles.len());
    for (i, t) in triangles.iter().enumerate() {
        for (k, &v) in t.iter().enumerate() {
            if v >= vertices.len() as u64 {
                return Err(GeometryError::invalid(
                    format!("{field}.triangles[{i}][{k}]"),
                    format!("vertex index {v} is out of range (the mesh has {} vertices)", vertices.len()),
                ));
            }
        }
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(GeometryError::invalid(format!("{field}.triangles[{i}]"), "repeats a vertex"));
        }
        out.push([t[0] as u32, t[1] as u32, t[2] as u32]);
    }
    let mut directed: HashMap<(u32, u32), usize> = HashMap::with_capacity(3 * out.len());
    for (i, t) in out.iter().enumerate() {
        for k in 0..3 {
            let e = (t[k], t[(k + 1) % 3]);
            if let Some(j) = directed.insert(e, i) {
                return Err(GeometryError::invalid(
                    format!("{field}.triangles[{i}]"),
                    format!(
                        "edge {}–{} runs the same way as in triangles[{j}]: the mesh is inconsistently oriented (or not manifold)",
                        e.0, e.1
                    ),
                ));
            }
        }
    }
    for (i, t) in out.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if !directed.contains_key(&(b, a)) {
                return Err(GeometryError::invalid(
                    format!("{field}.triangles[{i}]"),
                    format!("edge {a}–{b} has no neighbouring triangle: the mesh is open"),
                ));
            }
        }
    }
    if signed_volume(vertices, &out) < 0.0 {
        for t in &mut out {
            t.swap(1, 2);
        }
    }
    Ok(out)
}

/// Signed volume of a closed mesh (mm³): positive when its triangles face outwards.
pub fn signed_volume(vertices: &[[Real; 3]], triangles: &[[u32; 3]]) -> Real {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let cross = [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]];
            (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]) / 6.0
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> (Vec<[Real; 3]>, Vec<[u64; 3]>) {
        let v = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let t = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        (v, t)
    }

    #[test]
    fn a_closed_tetrahedron_passes_with_volume_one_sixth() {
        let (v, t) = tetra();
        let out = check_closed_oriented("m", &v, &t).unwrap();
        assert!((signed_volume(&v, &out) - 1.0 / 6.0).abs() < 1e-15);
    }

    #[test]
    fn an_inside_out_mesh_is_flipped() {
        let (v, t) = tetra();
        let inward: Vec<[u64; 3]> = t.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let out = check_closed_oriented("m", &v, &inward).unwrap();
        assert!(signed_volume(&v, &out) > 0.0);
    }

    #[test]
    fn open_flipped_and_out_of_range_meshes_are_refused_naming_the_triangle() {
        let (v, mut t) = tetra();
        t[3] = [1, 3, 2];
        let err = check_closed_oriented("m", &v, &t).unwrap_err();
        assert!(matches!(err, GeometryError::InvalidField { ref field, .. } if field == "m.triangles[3]"), "{err}");
        let (v, mut t) = tetra();
        t[2] = [0, 3, 7];
        let err = check_closed_oriented("m", &v, &t).unwrap_err();
        assert!(matches!(err, GeometryError::InvalidField { ref field, .. } if field == "m.triangles[2][2]"), "{err}");
        let (v, mut t) = tetra();
        t.push([1, 2, 3]);
        t.push([1, 3, 2]);
        assert!(check_closed_oriented("m", &v, &t).is_err());
        let (v, t) = tetra();
        assert!(check_closed_oriented("m", &v, &t[..3]).is_err());
    }
}
