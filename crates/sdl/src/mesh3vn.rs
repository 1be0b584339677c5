//! Hill's `.3vn` mesh files → [`PolyMesh`].
//!
//! The format (Hill's `Mesh::readMesh`): white-space separated numbers —
//! `numVerts numNorms numFaces`, the vertices (x y z each), the normals
//! (x y z each), then per face: its corner count k, k vertex indices and k
//! normal indices, all 0-based. Every corner has a normal. Errors are texts
//! naming what was short or out of range ("face 3: vertex index 20 is out
//! of range (20 vertices)").

use glam::Vec3;

use crate::polymesh::{Corner, PolyMesh};

struct Numbers<'a> {
    words: std::str::SplitWhitespace<'a>,
}

impl Numbers<'_> {
    fn float(&mut self, what: &dyn Fn() -> String) -> Result<f32, String> {
        match self.words.next() {
            None => Err(format!("the file ended before {}", what())),
            Some(w) => match w.parse::<f32>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(format!("expected a number for {}, got '{w}'", what())),
            },
        }
    }

    fn count(&mut self, what: &dyn Fn() -> String) -> Result<u32, String> {
        match self.words.next() {
            None => Err(format!("the file ended before {}", what())),
            Some(w) => w
                .parse::<u32>()
                .map_err(|_| format!("expected a non-negative integer for {}, got '{w}'", what())),
        }
    }

    fn vec3(&mut self, what: &dyn Fn() -> String) -> Result<Vec3, String> {
        Ok(Vec3::new(
            self.float(what)?,
            self.float(what)?,
            self.float(what)?,
        ))
    }
}

/// Parses a `.3vn` file's text.
pub fn parse_3vn(text: &str) -> Result<PolyMesh, String> {
    let mut r = Numbers {
        words: text.split_whitespace(),
    };
    let nv = r.count(&|| "the vertex count".into())? as usize;
    let nn = r.count(&|| "the normal count".into())? as usize;
    let nf = r.count(&|| "the face count".into())? as usize;
    let mut m = PolyMesh::default();
    for i in 0..nv {
        m.positions.push(r.vec3(&|| format!("vertex {i} of {nv}"))?);
    }
    for i in 0..nn {
        m.normals.push(r.vec3(&|| format!("normal {i} of {nn}"))?);
    }
    for f in 0..nf {
        let what = || format!("face {f} of {nf}");
        let k = r.count(&what)? as usize;
        if k < 3 {
            return Err(format!("face {f} has {k} vertices (at least 3 are needed)"));
        }
        let mut face = Vec::with_capacity(k.min(64));
        for _ in 0..k {
            let v = r.count(&what)?;
            if v as usize >= nv {
                return Err(format!(
                    "face {f}: vertex index {v} is out of range ({nv} vertices)"
                ));
            }
            face.push(Corner {
                v,
                t: None,
                n: None,
            });
        }
        for c in face.iter_mut() {
            let n = r.count(&what)?;
            if n as usize >= nn {
                return Err(format!(
                    "face {f}: normal index {n} is out of range ({nn} normals)"
                ));
            }
            c.n = Some(n);
        }
        m.faces.push(face);
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_triangle() {
        let m = parse_3vn("3 1 1\n0 0 0  1 0 0\r\n 0 1 0\n0 0 1\n3 0 1 2 0 0 0\n").unwrap();
        assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
        assert_eq!(m.normals, vec![Vec3::Z]);
        assert_eq!(
            m.faces,
            vec![vec![
                Corner {
                    v: 0,
                    t: None,
                    n: Some(0)
                },
                Corner {
                    v: 1,
                    t: None,
                    n: Some(0)
                },
                Corner {
                    v: 2,
                    t: None,
                    n: Some(0)
                }
            ]]
        );
    }

    #[test]
    fn short_and_broken_files() {
        assert_eq!(
            parse_3vn("").unwrap_err(),
            "the file ended before the vertex count"
        );
        assert_eq!(
            parse_3vn("3 1 1\n0 0 0 1 0 0").unwrap_err(),
            "the file ended before vertex 2 of 3"
        );
        assert_eq!(
            parse_3vn("3 1 2\n0 0 0 1 0 0 0 1 0 0 0 1 3 0 1 2 0 0 0").unwrap_err(),
            "the file ended before face 1 of 2"
        );
        assert_eq!(
            parse_3vn("3 1 1\n0 0 0 1 0 0 0 1 0 0 0 1 3 0 1 3 0 0 0").unwrap_err(),
            "face 0: vertex index 3 is out of range (3 vertices)"
        );
        assert_eq!(
            parse_3vn("3 1 1\n0 0 0 1 0 0 0 1 0 0 0 1 3 0 1 2 0 1 0").unwrap_err(),
            "face 0: normal index 1 is out of range (1 normals)"
        );
        assert!(parse_3vn("3 1 1\n0 0 0 1 0 0 0 1 0 0 0 1 2 0 1 0 0").is_err());
        assert!(parse_3vn("3 1 1\n0 0 x").unwrap_err().contains("got 'x'"));
        assert!(parse_3vn("-3 1 1").is_err());
    }
}
