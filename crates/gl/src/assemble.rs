//! Primitive assembly: the vertices between `glBegin` and `glEnd` become
//! triangles whose *last* corner is OpenGL's provoking vertex (the renderer
//! flat-shades a triangle with its last corner's color), in GL's order.
//!
//! | primitive | triangle k (0-based vertex indices) | provoking |
//! |---|---|---|
//! | `GL_TRIANGLES` | (3k, 3k+1, 3k+2) | 3k+2 |
//! | `GL_TRIANGLE_STRIP` | (k, k+1, k+2), odd k (k+1, k, k+2) | k+2 |
//! | `GL_TRIANGLE_FAN` | (0, k+1, k+2) | k+2 |
//! | `GL_QUADS` | quad q: (4q, 4q+1, 4q+3), (4q+1, 4q+2, 4q+3) | 4q+3 |
//! | `GL_QUAD_STRIP` | quad q: (2q, 2q+1, 2q+3), (2q+2, 2q, 2q+3) | 2q+3 |
//! | `GL_POLYGON` | (k+1, k+2, 0) | 0 (GL: a polygon's first vertex) |
//!
//! The quads are split along the diagonal from their second to their fourth
//! vertex, as Mesa's `_swrast_Quad` does; a polygon is fanned around its
//! first vertex, each triangle rotated (which keeps its winding) so that
//! vertex 0 — the polygon's provoking vertex in OpenGL's table 2.12 — comes
//! last, as Mesa's `render_poly` does under the last-vertex convention.
//! Incomplete trailing primitives are dropped, as GL drops them.

use crate::enums::Primitive;

/// The triangles of `n` vertices sent as `prim` (empty for points and lines).
pub fn triangles(prim: Primitive, n: usize) -> Vec<[u32; 3]> {
    let n = n as u32;
    let mut out = Vec::new();
    match prim {
        Primitive::Triangles => {
            for k in 0..n / 3 {
                out.push([3 * k, 3 * k + 1, 3 * k + 2]);
            }
        }
        Primitive::TriangleStrip => {
            for k in 0..n.saturating_sub(2) {
                out.push(if k % 2 == 0 {
                    [k, k + 1, k + 2]
                } else {
                    [k + 1, k, k + 2]
                });
            }
        }
        Primitive::TriangleFan => {
            for k in 0..n.saturating_sub(2) {
                out.push([0, k + 1, k + 2]);
            }
        }
        Primitive::Quads => {
            for q in 0..n / 4 {
                let a = 4 * q;
                out.push([a, a + 1, a + 3]);
                out.push([a + 1, a + 2, a + 3]);
            }
        }
        Primitive::QuadStrip => {
            for q in 0..n.saturating_sub(2) / 2 {
                let a = 2 * q;
                out.push([a, a + 1, a + 3]);
                out.push([a + 2, a, a + 3]);
            }
        }
        Primitive::Polygon => {
            if n >= 3 {
                for k in 0..n - 2 {
                    out.push([k + 1, k + 2, 0]);
                }
            }
        }
        Primitive::Points | Primitive::Lines | Primitive::LineStrip | Primitive::LineLoop => {}
    }
    out
}

/// The segments of `n` vertices sent as a line primitive (empty otherwise).
pub fn segments(prim: Primitive, n: usize) -> Vec<[u32; 2]> {
    let n = n as u32;
    match prim {
        Primitive::Lines => (0..n / 2).map(|k| [2 * k, 2 * k + 1]).collect(),
        Primitive::LineStrip => (1..n.max(1)).map(|k| [k - 1, k]).collect(),
        Primitive::LineLoop => {
            let mut s: Vec<[u32; 2]> = (1..n.max(1)).map(|k| [k - 1, k]).collect();
            if n >= 2 {
                s.push([n - 1, 0]);
            }
            s
        }
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts() {
        assert_eq!(triangles(Primitive::Triangles, 7).len(), 2);
        assert_eq!(triangles(Primitive::TriangleStrip, 5).len(), 3);
        assert_eq!(triangles(Primitive::TriangleFan, 5).len(), 3);
        assert_eq!(triangles(Primitive::Quads, 9).len(), 4);
        assert_eq!(triangles(Primitive::QuadStrip, 6).len(), 4);
        assert_eq!(triangles(Primitive::QuadStrip, 3).len(), 0);
        assert_eq!(triangles(Primitive::Polygon, 2).len(), 0);
        assert_eq!(triangles(Primitive::Polygon, 5).len(), 3);
        assert_eq!(segments(Primitive::Lines, 5).len(), 2);
        assert_eq!(segments(Primitive::LineStrip, 4).len(), 3);
        assert_eq!(segments(Primitive::LineLoop, 4).len(), 4);
        assert_eq!(segments(Primitive::LineLoop, 1).len(), 0);
    }

    #[test]
    fn provoking_vertex_is_last() {
        // GL's table 2.12: strip/fan triangle k provokes with vertex k+2,
        // quad q with 4q+3, quad-strip quad q with 2q+3, a polygon with 0.
        for (k, t) in triangles(Primitive::TriangleStrip, 6).iter().enumerate() {
            assert_eq!(t[2], k as u32 + 2);
        }
        for (k, t) in triangles(Primitive::TriangleFan, 6).iter().enumerate() {
            assert_eq!(t[2], k as u32 + 2);
        }
        for (k, t) in triangles(Primitive::Quads, 8).iter().enumerate() {
            assert_eq!(t[2], 4 * (k as u32 / 2) + 3);
        }
        for (k, t) in triangles(Primitive::QuadStrip, 8).iter().enumerate() {
            assert_eq!(t[2], 2 * (k as u32 / 2) + 3);
        }
        assert!(triangles(Primitive::Polygon, 6).iter().all(|t| t[2] == 0));
    }

    /// Twice the signed area of triangle t over the convex polygon's corners.
    fn area(p: &[(f32, f32)], t: [u32; 3]) -> f32 {
        let [a, b, c] = t.map(|i| p[i as usize]);
        (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)
    }

    #[test]
    fn winding_is_kept() {
        // Counter-clockwise input: every triangle stays counter-clockwise.
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        for prim in [Primitive::Quads, Primitive::Polygon, Primitive::TriangleFan] {
            for t in triangles(prim, 4) {
                assert!(area(&square, t) > 0.0, "{prim:?} {t:?}");
            }
        }
        // A strip zig-zags: (0,0) (0,1)… sent bottom, top, bottom, top.
        let strip = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.0, 2.0)];
        for t in triangles(Primitive::TriangleStrip, 5) {
            assert!(area(&strip, t) > 0.0, "strip {t:?}");
        }
        // A quad strip: pairs (left, right) going up, quads CCW as v0 v1 v3 v2.
        let qs = [
            (0.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (1.0, 1.0),
            (0.0, 2.0),
            (1.0, 2.0),
        ];
        for t in triangles(Primitive::QuadStrip, 6) {
            assert!(area(&qs, t) > 0.0, "quad strip {t:?}");
        }
    }
}
