//! Wavefront OBJ text → [`PolyMesh`], read by hand (tobj panics on some
//! out-of-range negative indices, and the subset needed is small).
//!
//! Reads `v x y z [w]`, `vt u [v [w]]`, `vn x y z` and `f` with corners
//! `v`, `v/t`, `v//n`, `v/t/n`; indices are 1-based, negative ones count
//! back from the last element read so far. Every index is checked. Other
//! lines (`o g s usemtl mtllib l p`, comments) are ignored. Errors are
//! texts such as "line 7: face index 9 is out of range (4 vertices)".

use glam::{Vec2, Vec3};

use crate::polymesh::{Corner, PolyMesh};

fn numbers<'a>(
    words: impl Iterator<Item = &'a str>,
    line: usize,
    what: &str,
    min: usize,
) -> Result<Vec<f32>, String> {
    let mut out = Vec::new();
    for w in words {
        match w.parse::<f32>() {
            Ok(x) if x.is_finite() => out.push(x),
            _ => {
                return Err(format!(
                    "line {line}: bad {what}: expected a number, got '{w}'"
                ))
            }
        }
    }
    if out.len() < min {
        return Err(format!(
            "line {line}: bad {what}: expected {min} numbers, got {}",
            out.len()
        ));
    }
    Ok(out)
}

/// Resolves an OBJ index (1-based, or negative from the end) against `count`.
fn index(word: &str, count: usize, line: usize, what: &str) -> Result<u32, String> {
    let i: i64 = word
        .parse()
        .map_err(|_| format!("line {line}: bad face: expected a {what} index, got '{word}'"))?;
    let resolved = if i > 0 { i - 1 } else { count as i64 + i };
    if i == 0 || resolved < 0 || resolved >= count as i64 {
        let things = if what == "vertex" {
            "vertices".to_string()
        } else {
            format!("{what}s")
        };
        return Err(format!(
            "line {line}: face {what} index {i} is out of range ({count} {things} read so far)"
        ));
    }
    Ok(resolved as u32)
}

/// Parses an OBJ file's text.
pub fn parse_obj(text: &str) -> Result<PolyMesh, String> {
    let mut m = PolyMesh::default();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let mut words = raw.split_whitespace();
        let Some(head) = words.next() else { continue };
        match head {
            "v" => {
                let x = numbers(words, line, "vertex", 3)?;
                m.positions.push(Vec3::new(x[0], x[1], x[2]));
            }
            "vt" => {
                let x = numbers(words, line, "texture coordinate", 1)?;
                m.texcoords
                    .push(Vec2::new(x[0], x.get(1).copied().unwrap_or(0.0)));
            }
            "vn" => {
                let x = numbers(words, line, "normal", 3)?;
                m.normals.push(Vec3::new(x[0], x[1], x[2]));
            }
            "f" => {
                let mut face = Vec::new();
                for w in words {
                    let mut parts = w.split('/');
                    let v = index(
                        parts.next().unwrap_or(""),
                        m.positions.len(),
                        line,
                        "vertex",
                    )?;
                    let t = match parts.next() {
                        None | Some("") => None,
                        Some(s) => Some(index(s, m.texcoords.len(), line, "texture coordinate")?),
                    };
                    let n = match parts.next() {
                        None => None,
                        Some(s) => Some(index(s, m.normals.len(), line, "normal")?),
                    };
                    if parts.next().is_some() {
                        return Err(format!("line {line}: bad face corner '{w}'"));
                    }
                    face.push(Corner { v, t, n });
                }
                if face.len() < 3 {
                    return Err(format!(
                        "line {line}: a face needs at least 3 corners, got {}",
                        face.len()
                    ));
                }
                m.faces.push(face);
            }
            _ => {}
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_corner_forms_and_negative_indices() {
        let m = parse_obj(
            "# c\no x\nv 0 0 0\nv 1 0 0\nv 1 1 0 1\nvt 0 0\nvt 1\nvn 0 0 1\n\
             f 1 2 3\nf 1/1 2/2 3/1\r\nf 1//1 2//1 3//1\n\
             f -3/-2/-1 -2/-1/-1 -1/-2/-1\nusemtl m\ns 1\n",
        )
        .unwrap();
        assert_eq!(m.positions.len(), 3);
        assert_eq!(m.texcoords, vec![Vec2::ZERO, Vec2::X]);
        assert_eq!(m.faces.len(), 4);
        assert_eq!(
            m.faces[0][2],
            Corner {
                v: 2,
                t: None,
                n: None
            }
        );
        assert_eq!(
            m.faces[1][1],
            Corner {
                v: 1,
                t: Some(1),
                n: None
            }
        );
        assert_eq!(
            m.faces[2][0],
            Corner {
                v: 0,
                t: None,
                n: Some(0)
            }
        );
        assert_eq!(m.faces[3], m.faces[3].clone());
        assert_eq!(
            m.faces[3][0],
            Corner {
                v: 0,
                t: Some(0),
                n: Some(0)
            }
        );
        assert_eq!(
            m.faces[3][1],
            Corner {
                v: 1,
                t: Some(1),
                n: Some(0)
            }
        );
    }

    #[test]
    fn out_of_range_indices_are_errors_not_panics() {
        // the input that makes tobj panic
        let e = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 1 0\nf 4/-4 3 2\n").unwrap_err();
        assert_eq!(
            e,
            "line 6: face texture coordinate index -4 is out of range (1 texture coordinates \
             read so far)"
        );
        let e = parse_obj("v 0 0 0\nf 1 2 0\n").unwrap_err();
        assert!(
            e.starts_with("line 2: face vertex index 2 is out of range"),
            "{e}"
        );
        let e = parse_obj("v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 0\n").unwrap_err();
        assert!(e.starts_with("line 4: face vertex index 0"), "{e}");
        assert!(parse_obj("v 0 0\n")
            .unwrap_err()
            .starts_with("line 1: bad vertex"));
        assert!(parse_obj("v 0 0 x\n").unwrap_err().contains("got 'x'"));
        assert!(parse_obj("v 0 0 0\nf 1 1\n")
            .unwrap_err()
            .contains("at least 3"));
        assert!(parse_obj("v 0 0 nan\n").is_err());
    }
}
