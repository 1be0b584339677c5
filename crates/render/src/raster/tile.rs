//! Tiles: the screen cut into squares that threads fill independently.
//! Each tile owns its piece of the color and depth buffers and visits its
//! primitives in submission order, so the picture is the same bit for bit
//! whatever the number of threads.
//!
//! Within a tile, a triangle is filled row by row with integer edge
//! functions stepped incrementally (the unit's double loop of §4.2), the
//! depth tested (`GL_LESS`) before the fragment is shaded.

use crate::framebuffer::TileBuffer;
use crate::raster::setup::{edges, Edge, Plane, PrimInfo, RasterTri, SUBPIXEL_ONE};
use crate::varyings::{Layout, Varyings, MAX_VARYINGS};

pub const TILE_SIZE: u32 = 64;

impl Plane {
    #[inline]
    pub fn at(&self, dx: f32, dy: f32) -> f32 {
        self.a + self.dx * dx + self.dy * dy
    }
}

/// Interpolates the varyings of `tri` at pixel center offset (dx, dy) from
/// its reference point.
#[inline]
pub fn interpolate(
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    dx: f32,
    dy: f32,
    out: &mut Varyings,
) {
    let inv_w = tri.inv_w.at(dx, dy);
    let w = 1.0 / inv_w;
    let p = &planes[tri.planes as usize..tri.planes as usize + layout.count];
    for (k, plane) in p.iter().enumerate() {
        let v = plane.at(dx, dy);
        out[k] = if layout.screen_linear & (1 << k) != 0 {
            v
        } else {
            v * w
        };
    }
}

/// The pixels of row `py` (inclusive range, clipped to [x0, x1]) whose
/// centers the edges cover: solving E(px) = a·(256·px + 128) + b·cy + c ≥ 0
/// for px exactly in integers, so the row's pixels are visited without a
/// test each, and the result is that of testing each center.
#[inline]
fn row_span(edges: &[Edge; 3], cy: i64, x0: i32, x1: i32) -> Option<(i32, i32)> {
    let (mut lo, mut hi) = (x0 as i64, x1 as i64);
    for g in edges {
        let k = g.b * cy + g.c + g.a * (SUBPIXEL_ONE / 2);
        let step = g.a * SUBPIXEL_ONE;
        if step > 0 {
            // px ≥ ⌈−k / step⌉
            lo = lo.max(-(k.div_euclid(step)));
        } else if step < 0 {
            // px ≤ ⌊k / −step⌋
            hi = hi.min(k.div_euclid(-step));
        } else if k < 0 {
            return None;
        }
    }
    (lo <= hi).then_some((lo as i32, hi as i32))
}

/// The tiler's double loop over `tri`'s pixels in `tile` (the unit's §4.2):
/// row by row, each row's covered span, the depth tested (`GL_LESS`) and
/// written; `fragment(i, px, py, depth)` is called for each fragment that
/// passes, with its index in the tile. The one walk both fills share.
#[inline]
fn walk<F>(tile: &mut TileBuffer, tri: &RasterTri, mut fragment: F)
where
    F: FnMut(usize, u32, u32, f32, f32),
{
    let x0 = tri.bbox[0].max(tile.x0 as i32);
    let y0 = tri.bbox[1].max(tile.y0 as i32);
    let x1 = tri.bbox[2].min((tile.x0 + tile.width) as i32 - 1);
    let y1 = tri.bbox[3].min((tile.y0 + tile.height) as i32 - 1);
    if x0 > x1 || y0 > y1 {
        return;
    }
    let edges = edges(&tri.x, &tri.y);
    let half = SUBPIXEL_ONE / 2;
    for py in y0..=y1 {
        let cy = py as i64 * SUBPIXEL_ONE + half;
        let Some((sx0, sx1)) = row_span(&edges, cy, x0, x1) else {
            continue;
        };
        let fy = py as f32 + 0.5 - tri.ref_y;
        let row = ((py as u32 - tile.y0) * tile.width) as usize;
        for px in sx0..=sx1 {
            let fx = px as f32 + 0.5 - tri.ref_x;
            let z = tri.z.at(fx, fy);
            let i = row + (px as u32 - tile.x0) as usize;
            if z < tile.depth[i] {
                tile.depth[i] = z;
                fragment(i, px as u32, py as u32, fx, fy);
            }
        }
    }
}

/// Fills `tri` into `tile`; `shade` gives the color of a fragment from its
/// interpolated varyings.
pub fn fill_triangle<F>(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    mut shade: F,
) where
    F: FnMut(&PrimInfo, &Varyings, u32, u32) -> [u8; 3],
{
    let mut var = [0.0f32; MAX_VARYINGS];
    let mut colors = std::mem::take(&mut tile.color);
    walk(tile, tri, |i, px, py, fx, fy| {
        interpolate(tri, planes, layout, fx, fy, &mut var);
        colors[i] = shade(&tri.info, &var, px, py);
    });
    tile.color = colors;
}

/// Fragments shaded together by [`fill_triangle_batched`].
pub const BATCH: usize = crate::lanes::LANES;

/// As [`fill_triangle`], but the fragments that pass the depth test are
/// shaded [`BATCH`] at a time: `shade` gets their varyings (the first `n`
/// entries are real) and their indices in the tile, and writes their
/// colors. Coverage, depth and the varyings are exactly those of
/// [`fill_triangle`]; only the color writes are deferred, which is safe
/// since a triangle visits each pixel once.
pub fn fill_triangle_batched<F>(
    tile: &mut TileBuffer,
    tri: &RasterTri,
    planes: &[Plane],
    layout: &Layout,
    mut shade: F,
) where
    F: FnMut(&PrimInfo, &[Varyings; BATCH], usize, &[usize; BATCH], &mut [[u8; 3]; BATCH]),
{
    let mut vars = [[0.0f32; MAX_VARYINGS]; BATCH];
    let mut at = [0usize; BATCH];
    let mut out = [[0u8; 3]; BATCH];
    let mut n = 0;
    let mut colors = std::mem::take(&mut tile.color);
    walk(tile, tri, |i, _, _, fx, fy| {
        interpolate(tri, planes, layout, fx, fy, &mut vars[n]);
        at[n] = i;
        n += 1;
        if n == BATCH {
            shade(&tri.info, &vars, n, &at, &mut out);
            for k in 0..n {
                colors[at[k]] = out[k];
            }
            n = 0;
        }
    });
    if n > 0 {
        shade(&tri.info, &vars, n, &at, &mut out);
        for k in 0..n {
            colors[at[k]] = out[k];
        }
    }
    tile.color = colors;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::setup::pixel_center;

    #[test]
    fn row_span_is_exactly_the_covered_centers() {
        let mut seed = 99u64;
        let mut rnd = |m: i64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            ((seed >> 33) as i64) % m
        };
        for _ in 0..3000 {
            let mut x = [rnd(40 * 256), rnd(40 * 256), rnd(40 * 256)];
            let mut y = [rnd(40 * 256), rnd(40 * 256), rnd(40 * 256)];
            let area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
            if area == 0 {
                continue;
            }
            if area < 0 {
                x.swap(1, 2);
                y.swap(1, 2);
            }
            let e = edges(&x, &y);
            for py in 0..40 {
                let cy = pixel_center(py);
                let want: Vec<i32> = (0..40)
                    .filter(|&px| e.iter().all(|g| g.at(pixel_center(px), cy) >= 0))
                    .map(|px| px as i32)
                    .collect();
                let got: Vec<i32> = match row_span(&e, cy, 0, 39) {
                    Some((a, b)) => (a..=b).collect(),
                    None => vec![],
                };
                assert_eq!(got, want, "row {py} of {x:?} {y:?}");
            }
        }
    }
}
