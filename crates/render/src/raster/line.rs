//! Lines for `drawMode wire` (`glPolygonMode(GL_FRONT_AND_BACK, GL_LINE)`):
//! each edge one pixel wide, one fragment per column of an x-major line
//! (per row of a y-major one) whose center the segment passes, varyings
//! interpolated perspective-correctly along it, depth-tested like faces.

use crate::framebuffer::TileBuffer;
use crate::raster::setup::{PrimInfo, WinVertex};
use crate::varyings::{Layout, Varyings, MAX_VARYINGS};

/// A clipped segment in image coordinates.
#[derive(Clone, Copy, Debug)]
pub struct RasterLine {
    pub a: WinVertex,
    pub b: WinVertex,
    pub bbox: [i32; 4],
    pub info: PrimInfo,
}

impl RasterLine {
    /// None when the segment touches no pixel of the picture.
    pub fn new(
        a: WinVertex,
        b: WinVertex,
        width: u32,
        height: u32,
        info: PrimInfo,
    ) -> Option<RasterLine> {
        let bbox = [
            (a.x.min(b.x).floor() as i32).max(0),
            (a.y.min(b.y).floor() as i32).max(0),
            (a.x.max(b.x).floor() as i32).min(width as i32 - 1),
            (a.y.max(b.y).floor() as i32).min(height as i32 - 1),
        ];
        (bbox[0] <= bbox[2] && bbox[1] <= bbox[3]).then_some(RasterLine { a, b, bbox, info })
    }
}

/// Draws the part of `line` that falls in `tile`.
pub fn draw_line<F>(tile: &mut TileBuffer, line: &RasterLine, layout: &Layout, mut shade: F)
where
    F: FnMut(&PrimInfo, &Varyings, u32, u32) -> [u8; 3],
{
    let (a, b) = (&line.a, &line.b);
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let x_major = dx.abs() >= dy.abs();
    let (len, start) = if x_major { (dx, a.x) } else { (dy, a.y) };
    if len == 0.0 {
        return;
    }
    // Pixel centers c + 0.5 in [min, max) along the major axis.
    let (lo, hi) = if len > 0.0 {
        (start, start + len)
    } else {
        (start + len, start)
    };
    let first = (lo - 0.5).ceil() as i64;
    let last = (hi - 0.5).ceil() as i64 - 1;
    let (tlo, thi) = if x_major {
        (tile.x0 as i64, (tile.x0 + tile.width) as i64 - 1)
    } else {
        (tile.y0 as i64, (tile.y0 + tile.height) as i64 - 1)
    };
    let mut var = [0.0f32; MAX_VARYINGS];
    for c in first.max(tlo)..=last.min(thi) {
        let t = ((c as f32 + 0.5) - start) / len;
        let (px, py) = if x_major {
            (c, (a.y + dy * t).floor() as i64)
        } else {
            ((a.x + dx * t).floor() as i64, c)
        };
        if px < tile.x0 as i64
            || py < tile.y0 as i64
            || px >= (tile.x0 + tile.width) as i64
            || py >= (tile.y0 + tile.height) as i64
        {
            continue;
        }
        let z = a.z + (b.z - a.z) * t;
        let i = ((py as u32 - tile.y0) * tile.width + (px as u32 - tile.x0)) as usize;
        if z < tile.depth[i] {
            tile.depth[i] = z;
            if let Some(id) = tile.ids.get_mut(i) {
                *id = tile.id;
            }
            let inv_w = a.inv_w + (b.inv_w - a.inv_w) * t;
            for k in 0..layout.count {
                var[k] = if layout.screen_linear & (1 << k) != 0 {
                    a.var[k] + (b.var[k] - a.var[k]) * t
                } else {
                    (a.var[k] * a.inv_w + (b.var[k] * b.inv_w - a.var[k] * a.inv_w) * t) / inv_w
                };
            }
            tile.color[i] = crate::framebuffer::pack(shade(&line.info, &var, px as u32, py as u32));
        }
    }
}
