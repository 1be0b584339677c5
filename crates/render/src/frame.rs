//! The frame-level passes around draw.rs's main pass, for shadows:
//!
//! 1. shadow buffers — depth maps from each light (`shadow::buffer`), made
//!    once per [`crate::Renderer`], carried into each frame's eye space;
//! 2. the main pass (draw.rs) — under `shadows projected` it also keeps,
//!    per pixel, the id of the receiver that is the visible surface there
//!    (0: none), as glref's stencil buffer does (`GL_REPLACE` on depth pass);
//! 3. projected shadows — after every primitive of a tile, each receiver's
//!    shadow polygons are filled only where the stencil holds that
//!    receiver's id, with no depth test and no depth write against the
//!    receiver (the stencil decides: no z-fighting), each polygon over the
//!    previous ones (overlapping shadows are not darker).
//!
//! The helpers here work on one tile's buffers through any fill routine
//! (plain or textured) without changing it: the stencil is recorded where a
//! fill changed the depth (a fragment passes `GL_LESS` exactly when it
//! lowers the depth), and the stencil test is a depth buffer made to pass
//! exactly where the stencil matches.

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

/// One tile's stencil buffer (receiver ids) and scratch space.
pub struct StencilTile {
    pub ids: Vec<u32>,
    scratch: Vec<f32>,
    /// The real depth while a receiver's mask is in the depth buffer.
    saved: Option<(u32, Vec<f32>)>,
}

impl StencilTile {
    pub fn new(tile: &TileBuffer) -> StencilTile {
        StencilTile {
            ids: vec![0; (tile.width * tile.height) as usize],
            scratch: Vec::new(),
            saved: None,
        }
    }

    /// Runs `fill` (a main-pass primitive with pixel box `bbox`) and writes
    /// `id` wherever it passed the depth test.
    pub fn record<F: FnOnce(&mut TileBuffer)>(
        &mut self,
        tile: &mut TileBuffer,
        bbox: [i32; 4],
        id: u32,
        fill: F,
    ) {
        let Some((x0, y0, x1, y1)) = local_box(tile, bbox) else {
            return;
        };
        let w = tile.width as usize;
        self.scratch.clear();
        for y in y0..=y1 {
            self.scratch
                .extend_from_slice(&tile.depth[y * w + x0..=y * w + x1]);
        }
        fill(tile);
        let mut k = 0;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let i = y * w + x;
                if tile.depth[i] != self.scratch[k] {
                    self.ids[i] = id;
                }
                k += 1;
            }
        }
    }

    /// Runs `fill` (a shadow polygon of receiver `id`, pixel box `bbox`)
    /// only where the stencil holds `id`, with no depth test against the
    /// scene, every polygon passing where an earlier one wrote.
    pub fn stenciled<F: FnOnce(&mut TileBuffer)>(
        &mut self,
        tile: &mut TileBuffer,
        bbox: [i32; 4],
        id: u32,
        fill: F,
    ) {
        if self.saved.as_ref().is_none_or(|(s, _)| *s != id) {
            self.finish(tile);
            let mask: Vec<f32> = self
                .ids
                .iter()
                .map(|&s| {
                    if s == id {
                        f32::INFINITY
                    } else {
                        f32::NEG_INFINITY
                    }
                })
                .collect();
            let real = std::mem::replace(&mut tile.depth, mask);
            self.saved = Some((id, real));
        }
        fill(tile);
        // Reopen what the polygon wrote.
        if let Some((x0, y0, x1, y1)) = local_box(tile, bbox) {
            let w = tile.width as usize;
            for y in y0..=y1 {
                for d in &mut tile.depth[y * w + x0..=y * w + x1] {
                    if d.is_finite() {
                        *d = f32::INFINITY;
                    }
                }
            }
        }
    }

    /// Puts the real depth back after the shadow polygons.
    pub fn finish(&mut self, tile: &mut TileBuffer) {
        if let Some((_, real)) = self.saved.take() {
            tile.depth = real;
        }
    }
}
