//! `teapot`: Newell's 32 bicubic Bézier patches (shapes.md, "teapot").
//!
//! Takes slices (k = max(2, ⌊slices/4⌋) cells per patch side; stacks are not
//! used) and the patch data compiled in from `data/newell_teapot.txt`
//! (parsed at run time); gives, per patch in file order, the grid
//! G(a, b) = B(a/k, b/k), where control point P[4i + j] weighs
//! Bernstein_i(u)·Bernstein_j(v). Normal: normalize(∂B/∂v × ∂B/∂u) in
//! Newell's frame — where that is shorter than 1e-9 it is taken at
//! (u + (0.5 − u)·10⁻³, v + (0.5 − v)·10⁻³) — texture (v, u). Placed as
//! `glutSolidTeapot(1.0)`: (x, y, z) ↦ (0.5x, 0.5(z − 1.5), −0.5y), normals
//! (x, y, z) ↦ (x, z, −y). Cells a outer, b inner: (G(a,b), G(a+1,b+1),
//! G(a+1,b)) and (G(a,b), G(a,b+1), G(a+1,b+1)); coincident corners (the
//! lid's and bottom's centers) drop their triangles.

use crate::mesh::Mesh;
use glam::{DVec3, Vec2, Vec3};

const NEWELL: &str = include_str!("../../data/newell_teapot.txt");

/// Newell's data: 32 patches of 16 control-point indices, and the points.
struct Patches {
    patches: Vec<[usize; 16]>,
    points: Vec<DVec3>,
}

/// Reads `patches` / `vertices` sections ('#' starts a comment). `None` if
/// the text is malformed (it is compiled in, so that is a build mistake).
fn parse(text: &str) -> Option<Patches> {
    let mut patches = Vec::new();
    let mut points = Vec::new();
    let mut section = "";
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if line == "patches" || line == "vertices" {
            section = if line == "patches" { "p" } else { "v" };
            continue;
        }
        match section {
            "p" => {
                let idx: Vec<usize> = line
                    .split_whitespace()
                    .map(|w| w.parse().ok())
                    .collect::<Option<_>>()?;
                patches.push(<[usize; 16]>::try_from(idx).ok()?);
            }
            "v" => {
                let c: Vec<f64> = line
                    .split_whitespace()
                    .map(|w| w.parse().ok())
                    .collect::<Option<_>>()?;
                if c.len() != 3 {
                    return None;
                }
                points.push(DVec3::new(c[0], c[1], c[2]));
            }
            _ => return None,
        }
    }
    let ok = patches.len() == 32 && patches.iter().flatten().all(|&i| i < points.len());
    ok.then_some(Patches { patches, points })
}

/// Bernstein polynomials of degree 3 at t and their derivatives.
fn bernstein(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t],
        [
            -3.0 * s * s,
            3.0 * s * s - 6.0 * t * s,
            6.0 * t * s - 3.0 * t * t,
            3.0 * t * t,
        ],
    )
}

/// B(u, v), ∂B/∂u, ∂B/∂v of one patch.
fn eval(p: &[usize; 16], pts: &[DVec3], u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
    let (bu, dbu) = bernstein(u);
    let (bv, dbv) = bernstein(v);
    let (mut b, mut du, mut dv) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for i in 0..4 {
        for j in 0..4 {
            let c = pts[p[4 * i + j]];
            b += c * bu[i] * bv[j];
            du += c * dbu[i] * bv[j];
            dv += c * bu[i] * dbv[j];
        }
    }
    (b, du, dv)
}

pub(super) fn teapot(slices: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let Some(data) = parse(NEWELL) else {
        return mesh;
    };
    let k = (slices / 4).max(2);
    let row = k + 1;
    for patch in &data.patches {
        let base = mesh.vertex_count() as u32;
        for a in 0..=k {
            for b in 0..=k {
                let (u, v) = (f64::from(a) / f64::from(k), f64::from(b) / f64::from(k));
                let (p, du, dv) = eval(patch, &data.points, u, v);
                let mut n = dv.cross(du);
                if n.length() < 1e-9 {
                    let (_, du, dv) = eval(
                        patch,
                        &data.points,
                        u + (0.5 - u) * 1e-3,
                        v + (0.5 - v) * 1e-3,
                    );
                    n = dv.cross(du);
                }
                let l = n.length();
                if l > 0.0 {
                    n /= l;
                }
                mesh.push_vertex(
                    Vec3::new(
                        (0.5 * p.x) as f32,
                        (0.5 * (p.z - 1.5)) as f32,
                        (-0.5 * p.y) as f32,
                    ),
                    Vec3::new(n.x as f32, n.z as f32, (-n.y) as f32),
                    Vec2::new(v as f32, u as f32),
                );
            }
        }
        for a in 0..k {
            for b in 0..k {
                let g = base + a * row + b;
                mesh.push_triangle(g, g + row + 1, g + row);
                mesh.push_triangle(g, g + 1, g + row + 1);
            }
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_parses() {
        let d = parse(NEWELL).expect("compiled-in teapot data");
        assert_eq!((d.patches.len(), d.points.len()), (32, 306));
        assert_eq!(d.points[0], DVec3::new(1.4, 0.0, 2.4));
        assert!(parse("patches\n1 2 3\n").is_none());
    }

    #[test]
    fn placement_is_glut_solid_teapot() {
        let m = teapot(8); // k = 2
                           // G(0, 0) of patch 0 is Newell point 0, (1.4, 0, 2.4) → (0.7, 0.45, 0).
        assert_eq!(m.positions[0].truncate(), Vec3::new(0.7, 0.45, 0.0));
        // Texture (v, u): G(0, 1) has v = 1/2.
        assert_eq!(m.texcoords[1], Vec2::new(0.5, 0.0));
        assert_eq!(m.texcoords[3], Vec2::new(0.0, 0.5));
        // G(0, 0) of patch 0 (the lip's inner edge): ∂B/∂u = 3(P4 − P0) =
        // 3(−0.0625, 0, 0.13125), ∂B/∂v = 3(P1 − P0) = 3(0, −0.784, 0), so
        // ∂B/∂v × ∂B/∂u ∝ (−0.13125, 0, −0.0625): toward the axis and down
        // (the outside of the lip's arch), rotated to (x, z, −y).
        let l = (0.13125f32 * 0.13125 + 0.0625 * 0.0625).sqrt();
        let want = Vec3::new(-0.13125 / l, -0.0625 / l, 0.0);
        assert!((m.normals[0] - want).length() < 1e-6, "{}", m.normals[0]);
    }

    /// Solid angle of triangle (a, b, c) seen from p (Van Oosterom–Strackee).
    fn solid_angle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
        let (a, b, c) = (a - p, b - p, c - p);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let num = a.dot(b.cross(c));
        let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
        2.0 * num.atan2(den)
    }

    /// The winding check of shapes.md: just off each patch center, the
    /// winding number of the (CCW-from-outside) triangles is 0 along +normal
    /// and 1 along −normal.
    #[test]
    fn winding_agrees_with_normals() {
        let m = teapot(32); // k = 8
        let per_patch = 9 * 9;
        let at = |k: u32| m.positions[k as usize].truncate().as_dvec3();
        let winding = |p: DVec3| {
            m.triangles
                .iter()
                .map(|t| solid_angle(p, at(t[0]), at(t[1]), at(t[2])))
                .sum::<f64>()
                / (4.0 * std::f64::consts::PI)
        };
        for patch in 0..32 {
            let center = patch * per_patch + 4 * 9 + 4; // G(4, 4): u = v = 1/2
            let (c, n) = (
                m.positions[center].truncate().as_dvec3(),
                m.normals[center].as_dvec3(),
            );
            let outside = winding(c + 1e-3 * n);
            let inside = winding(c - 1e-3 * n);
            // The teapot is not closed (lid gap, spout), so the values are
            // near 0 and 1; crossing the surface steps by exactly 1.
            assert_eq!(outside.round(), 0.0, "patch {patch}: outside {outside}");
            assert_eq!(inside.round(), 1.0, "patch {patch}: inside {inside}");
            assert!((inside - outside - 1.0).abs() < 0.02, "patch {patch}");
        }
    }
}
