//! The frame-level passes around draw.rs's main pass, for shadows:
//!
//! 1. shadow buffers — depth maps from each light (`shadow::buffer`), made
//!    once per [`crate::Renderer`] (a light that moves with the camera: once
//!    per place the camera puts it, `shadow::CameraCache`), carried into
//!    each frame's eye space;
//! 2. the main pass (draw.rs) — under `shadows projected` it also keeps,
//!    per pixel, the id of the receiver that is the visible surface there
//!    (0: none), as glref's stencil buffer does (`GL_REPLACE` on depth pass);
//! 3. projected shadows — after every primitive of a tile, each receiver's
//!    shadow polygons are filled only where the stencil holds that
//!    receiver's id, with no depth test and no depth write against the
//!    receiver (the stencil decides: no z-fighting), each polygon over the
//!    previous ones (overlapping shadows are not darker).
//!
//! The stencil is written by the tile walk itself (`raster::tile`, and the
//! wire edges' walk), wherever a fragment passes the depth test; the
//! stencil test works through any fill routine (plain or textured) without
//! changing it: a depth buffer made to pass exactly where the stencil
//! matches.

use crate::framebuffer::TileBuffer;

/// Pixels of `bbox` (inclusive) inside `tile`, as tile-local ranges.
fn local_box(tile: &TileBuffer, bbox: [i32; 4]) -> Option<(usize, usize, usize, usize)> {
    let x0 = bbox[0].max(tile.x0 as i32);
    let y0 = bbox[1].max(tile.y0 as i32);
    let x1 = bbox[2].min((tile.x0 + tile.width) as i32 - 1);
    let y1 = bbox[3].min((tile.y0 + tile.height) as i32 - 1);
    (x0 <= x1 && y0 <= y1).then(|| {
        (
            (x0 - tile.x0 as i32) as usize,
            (y0 - tile.y0 as i32) as usize,
            (x1 - tile.x0 as i32) as usize,
            (y1 - tile.y0 as i32) as usize,
        )
    })
}

/// Every finite depth of rows `y0..=y1`, columns `x0..=x1` of a mask made
/// +∞ again. The only finite depths of a mask are those the last polygon
/// wrote, so the columns are widened to whole groups of 8 from a multiple
/// of 8 (within the row): branch-free groups, no scalar loop per row.
/// Not inlined: compiled for AVX2 (inside `draw::fill_tris_isa`), its
/// loops of 8 become masked moves, microcoded on AMD cores.
#[inline(never)]
fn reopen(depth: &mut [f32], w: usize, (x0, y0, x1, y1): (usize, usize, usize, usize)) {
    const G: usize = 8;
    let a = x0 / G * G;
    let b = (x1 + 1).div_ceil(G) * G;
    for y in y0..=y1 {
        let row = &mut depth[y * w..(y + 1) * w];
        let row = &mut row[a..b.min(w)];
        let mut groups = row.chunks_exact_mut(G);
        for g in &mut groups {
            for d in g {
                *d = reopened(*d);
            }
        }
        for d in groups.into_remainder() {
            *d = reopened(*d);
        }
    }
}

/// +∞ for a finite depth, the others (±∞, the mask's) as they are: in bits,
/// so that a group is one compare and one select.
#[inline(always)]
fn reopened(d: f32) -> f32 {
    const INF: u32 = 0x7f80_0000;
    let bits = d.to_bits();
    f32::from_bits(if bits & 0x7fff_ffff < INF { INF } else { bits })
}

/// One tile's stencil state: the receiver ids live in the tile
/// ([`TileBuffer::ids`], written by the walk itself where a fragment
/// passes the depth test); here, the real depth while a receiver's mask
/// stands in the depth buffer, and the mask's memory.
pub struct StencilTile {
    saved: Option<(u32, Vec<f32>)>,
    spare: Vec<f32>,
}

impl StencilTile {
    /// Opens the tile's stencil, every pixel 0 (no receiver).
    pub fn new(tile: &mut TileBuffer) -> StencilTile {
        tile.ids.clear();
        tile.ids.resize((tile.width * tile.height) as usize, 0);
        StencilTile {
            saved: None,
            spare: Vec::new(),
        }
    }

    /// Runs `fill` (a main-pass primitive) writing `id` wherever it passes
    /// the depth test.
    #[inline(always)]
    pub fn record<F: FnOnce(&mut TileBuffer)>(&mut self, tile: &mut TileBuffer, id: u32, fill: F) {
        tile.id = id;
        fill(tile);
    }

    /// Runs `fill` (a shadow polygon of receiver `id`, pixel box `bbox`)
    /// only where the stencil holds `id`, with no depth test against the
    /// scene, every polygon passing where an earlier one wrote.
    #[inline(always)]
    pub fn stenciled<F: FnOnce(&mut TileBuffer)>(
        &mut self,
        tile: &mut TileBuffer,
        bbox: [i32; 4],
        id: u32,
        fill: F,
    ) {
        if self.saved.as_ref().is_none_or(|(s, _)| *s != id) {
            self.finish(tile);
            let mut mask = std::mem::take(&mut self.spare);
            mask.clear();
            mask.extend(tile.ids.iter().map(|&s| {
                if s == id {
                    f32::INFINITY
                } else {
                    f32::NEG_INFINITY
                }
            }));
            let real = std::mem::replace(&mut tile.depth, mask);
            self.saved = Some((id, real));
        }
        // The walk writes the stencil where the polygon passes: only where
        // it holds `id` already.
        tile.id = id;
        fill(tile);
        // Reopen what the polygon wrote.
        if let Some((x0, y0, x1, y1)) = local_box(tile, bbox) {
            reopen(&mut tile.depth, tile.width as usize, (x0, y0, x1, y1));
        }
    }

    /// Puts the real depth back after the shadow polygons.
    pub fn finish(&mut self, tile: &mut TileBuffer) {
        if let Some((_, real)) = self.saved.take() {
            self.spare = std::mem::replace(&mut tile.depth, real);
        }
    }

    /// Closes the tile's stencil (its fills write no id any more).
    pub fn close(mut self, tile: &mut TileBuffer) {
        self.finish(tile);
        tile.ids.clear();
    }
}
