//! The booleans in a shadow map's depth pass: the leaves assembled with
//! their facing (which the plain depth pass does not compute), each tile
//! resolved as in the color pass, and the depth of each boolean's visible
//! surface put into the map where it is nearer — so a boolean casts the
//! shadow of its exact solid and receives shadows on its exact surface.

use glam::{DMat4, Vec4};
use tiler_scene::Scene;

use crate::assembly::{assemble, screen_vertices, Chunk, Facing, Primitives, ScreenVertex};
use crate::binning::Grid;
use crate::clip::ClipVertex;
use crate::csg::{mirrors, Leaf, SceneCsg};
use crate::framebuffer::TilePool;
use crate::raster::PrimInfo;
use crate::tiles::{busy, for_each_tile, tris_of};
use crate::varyings::{Layout, MAX_VARYINGS};

use super::resolve::with_resolver;

/// A leaf as the depth pass draws it: positions in the light's clip
/// space, its facing, no varyings.
struct LeafDepth<'a> {
    leaf: Leaf,
    positions: Vec<Vec4>,
    screen: Vec<ScreenVertex>,
    triangles: &'a [[u32; 3]],
    layout: Layout,
}

impl Primitives for LeafDepth<'_> {
    fn triangles(&self) -> &[[u32; 3]] {
        self.triangles
    }

    #[inline]
    fn position(&self, vertex: u32) -> Vec4 {
        self.positions[vertex as usize]
    }

    #[inline]
    fn screen(&self, vertex: u32) -> ScreenVertex {
        self.screen[vertex as usize]
    }

    fn facing(&self) -> Facing {
        Facing::Both
    }

    fn wire(&self) -> bool {
        false
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn corners(
        &self,
        draw: u32,
        triangle: u32,
        tri: [u32; 3],
        back: bool,
    ) -> (PrimInfo, [ClipVertex; 3]) {
        let cv = tri.map(|i| ClipVertex {
            pos: self.positions[i as usize],
            var: [0.0; MAX_VARYINGS],
        });
        let info = PrimInfo {
            draw,
            triangle,
            back,
            flat: [0.0; 3],
        };
        (info, cv)
    }
}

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
    let draws: Vec<LeafDepth> = scene
        .shapes
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let leaf = csg.leaf(i)?;
            let s = csg.shape(i, s);
            let m = (clip_from_world * s.world_from_object.as_dmat4()).as_mat4();
            let positions: Vec<Vec4> = s.mesh.positions.iter().map(|&p| m * p).collect();
            let mut screen = Vec::new();
            screen_vertices(positions.len(), |i| positions[i], (size, size), &mut screen);
            Some(LeafDepth {
                leaf,
                positions,
                screen,
                triangles: &s.mesh.triangles,
                layout: Layout::default(),
            })
        })
        .collect();
    let mut chunks: Vec<Chunk> = Vec::new();
    assemble(&draws, (size, size), &mut chunks);
    let grid = Grid::new(size, size);
    let mirror = mirrors(clip_from_world);
    let busy = |k| busy(&chunks, k);
    let filled = for_each_tile(grid, (size, size), tiles, [0; 3], busy, |k, tile| {
        with_resolver(|r| {
            let tris = tris_of(&chunks, k).map(|(_, t, _)| (t, draws[t.info.draw as usize].leaf));
            r.resolve(tile, tris, &csg.booleans, mirror);
            r.winners.iter().map(|w| (w.pixel, w.z)).collect::<Vec<_>>()
        })
    });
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
