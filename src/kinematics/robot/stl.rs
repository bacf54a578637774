//! STL reading, binary and ASCII, into vertices and triangles (the file's units, unwelded).

use crate::math::Real;

/// Largest STL file accepted (bytes, after base64 decoding).
pub const MAX_STL_BYTES: usize = 8 << 20;
/// Most triangles in one STL file.
pub const MAX_STL_TRIANGLES: usize = 200_000;

/// A triangle soup: three vertices per triangle.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StlMesh {
    /// Vertices, three per triangle, in the file's units.
    pub vertices: Vec<[Real; 3]>,
    /// Vertex indices per triangle.
    pub triangles: Vec<[u32; 3]>,
}

/// Parses binary or ASCII STL. Binary when the size matches the header's triangle count.
pub fn parse(bytes: &[u8]) -> Result<StlMesh, String> {
    if bytes.len() > MAX_STL_BYTES {
        return Err(format!("is {} bytes, more than the {MAX_STL_BYTES} allowed", bytes.len()));
    }
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            return binary(bytes, n);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "is neither binary STL nor ASCII STL".to_owned())?;
    if !text.trim_start().starts_with("solid") {
        return Err("is neither binary STL (size does not match its triangle count) nor ASCII STL".to_owned());
    }
    ascii(text)
}

fn finite(v: [Real; 3]) -> Result<[Real; 3], String> {
    if v.iter().all(|x| x.is_finite() && x.abs() <= 1e7) {
        Ok(v)
    } else {
        Err("has a vertex that is not finite or beyond ±1e7".to_owned())
    }
}

fn push_triangle(mesh: &mut StlMesh, tri: [[Real; 3]; 3]) -> Result<(), String> {
    if mesh.triangles.len() >= MAX_STL_TRIANGLES {
        return Err(format!("has more than {MAX_STL_TRIANGLES} triangles"));
    }
    let base = mesh.vertices.len() as u32;
    for v in tri {
        mesh.vertices.push(finite(v)?);
    }
    mesh.triangles.push([base, base + 1, base + 2]);
    Ok(())
}

fn binary(bytes: &[u8], n: usize) -> Result<StlMesh, String> {
    let mut mesh = StlMesh::default();
    let f = |o: usize| Real::from(f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]));
    for t in 0..n {
        let at = 84 + 50 * t + 12;
        let v = |k: usize| [f(at + 12 * k), f(at + 12 * k + 4), f(at + 12 * k + 8)];
        push_triangle(&mut mesh, [v(0), v(1), v(2)])?;
    }
    Ok(mesh)
}

fn ascii(text: &str) -> Result<StlMesh, String> {
    let mut mesh = StlMesh::default();
    let mut corners: Vec<[Real; 3]> = Vec::with_capacity(3);
    for (line_no, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let xyz: Vec<Real> = words
                    .map(|w| w.parse::<Real>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| format!("line {}: a vertex needs three numbers", line_no + 1))?;
                let v: [Real; 3] =
                    xyz.try_into().map_err(|_| format!("line {}: a vertex needs three numbers", line_no + 1))?;
                corners.push(v);
                if corners.len() > 3 {
                    return Err(format!("line {}: a facet has more than three vertices", line_no + 1));
                }
            }
            Some("endfacet") => {
                let tri: [[Real; 3]; 3] = std::mem::take(&mut corners)
                    .try_into()
                    .map_err(|_| format!("line {}: a facet needs three vertices", line_no + 1))?;
                push_triangle(&mut mesh, tri)?;
            }
            _ => {}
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

    #[test]
    fn binary_and_ascii_read_the_same_triangle() {
        let tri = [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.5]];
        let mut bin = vec![0u8; 80];
        bin.extend(1u32.to_le_bytes());
        bin.extend([0u8; 12]);
        for v in tri {
            for c in v {
                bin.extend(c.to_le_bytes());
            }
        }
        bin.extend([0u8; 2]);
        let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 2 0.5\nendloop\nendfacet\nendsolid t\n";
        let (a, b) = (parse(&bin).unwrap(), parse(ascii.as_bytes()).unwrap());
        assert_eq!(a, b);
        assert_eq!(a.vertices[2], [0.0, 2.0, 0.5]);
        assert!(parse(b"garbage").is_err());
        assert!(parse(b"solid x\nfacet\nvertex 1 2\nendfacet\n").is_err());
    }
}
