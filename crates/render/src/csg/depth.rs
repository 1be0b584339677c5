//! The booleans in a shadow map's depth pass: the leaves assembled with
//! their facing (which the plain depth pass does not compute), each tile
//! resolved as in the color pass, and the depth of each boolean's visible
//! surface put into the map where it is nearer — so a boolean casts the
//! shadow of its exact solid and receives shadows on its exact surface.

use glam::DMat4;
use tiler_scene::Scene;

use crate::assembly::Facing;
use crate::csg::{mirrors, Leaf, SceneCsg};
use crate::framebuffer::TilePool;
use crate::shadow::buffer::DepthDraw;
use crate::tiles::{draw_waves, tris_of, WaveChunks};

use super::resolve::with_resolver;

/// Lowers `depth` (a `size`×`size` map, top row first) to the depth of
/// every boolean's visible surface seen through `clip_from_world`.
pub fn render_booleans_depth(
    scene: &Scene,
    csg: &SceneCsg,
    clip_from_world: DMat4,
    size: u32,
    depth: &mut [f32],
    tiles: &TilePool,
) {
    if !csg.any() {
        return;
    }
    // The leaves with their facing (`DepthDraw`, as the plain depth pass
    // draws a shape), and which leaf each draw is.
    let (draws, leaves): (Vec<DepthDraw>, Vec<Leaf>) = scene
        .shapes
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let leaf = csg.leaf(i)?;
            let s = csg.shape(i, s);
            Some((DepthDraw::new(s, clip_from_world, size, Facing::Both), leaf))
        })
        .unzip();
    let mut chunks = WaveChunks::default();
    let mirror = mirrors(clip_from_world);
    // One wave: a boolean's tile resolves all of its leaves at once.
    let filled = draw_waves(
        &draws,
        (size, size),
        &mut chunks,
        tiles,
        [0; 3],
        usize::MAX,
        |_| Vec::new(),
        |k, tile, won, chunks| {
            with_resolver(|r| {
                let tris = tris_of(chunks, k).map(|(_, t, _)| (t, leaves[t.draw as usize]));
                r.resolve(tile, tris, &csg.booleans, mirror);
                won.extend(r.winners.iter().map(|w| (w.pixel, w.z)));
            })
        },
    );
    for (t, won) in &filled {
        let Some(won) = won else { continue };
        for &(p, z) in won {
            let (col, row) = (p % t.width, p / t.width);
            let d = &mut depth[((t.y0 + row) * size + t.x0 + col) as usize];
            if z < *d {
                *d = z;
            }
        }
    }
    tiles.give_back(filled.into_iter().map(|(t, _)| t).collect());
}
