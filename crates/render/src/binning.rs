//! Stage 4, binning: which primitives of a chunk touch which screen tile,
//! in submission order. Each assembly chunk bins its own primitives (on
//! its own thread); a tile then visits the chunks in order, so the order
//! of the whole frame is kept without merging the chunks.

use crate::raster::TILE_SIZE;

/// The screen cut into [`TILE_SIZE`] squares.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Grid {
    pub tiles_x: u32,
    pub tiles_y: u32,
}

impl Grid {
    pub fn new(width: u32, height: u32) -> Grid {
        Grid {
            tiles_x: width.div_ceil(TILE_SIZE),
            tiles_y: height.div_ceil(TILE_SIZE),
        }
    }

    pub fn len(&self) -> usize {
        (self.tiles_x * self.tiles_y) as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One chunk's primitives per tile: a counting sort of (tile, primitive)
/// pairs, stable, so each tile's list keeps submission order. Buffers are
/// kept from frame to frame.
#[derive(Default)]
pub struct Bins {
    grid: Grid,
    /// (tile, primitive) in insertion order, before [`Bins::finish`].
    pairs: Vec<(u32, u32)>,
    /// Tile t's primitives are `index[start[t]..start[t + 1]]`.
    start: Vec<u32>,
    index: Vec<u32>,
}

impl Bins {
    /// Empties the bins for a grid.
    pub fn reset(&mut self, grid: Grid) {
        self.grid = grid;
        self.pairs.clear();
        self.start.clear();
        self.index.clear();
    }

    /// Adds primitive `index` to every tile its pixel box
    /// [x0..=x1]×[y0..=y1] touches.
    #[inline]
    pub fn insert(&mut self, index: u32, bbox: [i32; 4]) {
        let tx0 = bbox[0] as u32 / TILE_SIZE;
        let ty0 = bbox[1] as u32 / TILE_SIZE;
        let tx1 = bbox[2] as u32 / TILE_SIZE;
        let ty1 = bbox[3] as u32 / TILE_SIZE;
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                self.pairs.push((ty * self.grid.tiles_x + tx, index));
            }
        }
    }

    /// Sorts the pairs into per-tile lists (stable).
    pub fn finish(&mut self) {
        if self.pairs.is_empty() {
            return;
        }
        let n = self.grid.len();
        self.start.resize(n + 1, 0);
        for &(t, _) in &self.pairs {
            self.start[t as usize + 1] += 1;
        }
        for t in 0..n {
            self.start[t + 1] += self.start[t];
        }
        self.index.resize(self.pairs.len(), 0);
        // Scatter in insertion order through a moving cursor per tile
        // (`start[t]` is advanced, then restored by shifting).
        for &(t, i) in &self.pairs {
            let at = &mut self.start[t as usize];
            self.index[*at as usize] = i;
            *at += 1;
        }
        for t in (1..=n).rev() {
            self.start[t] = self.start[t - 1];
        }
        self.start[0] = 0;
    }

    /// The primitives touching tile `tile`, in submission order.
    #[inline]
    pub fn tile(&self, tile: usize) -> &[u32] {
        if self.start.is_empty() {
            return &[];
        }
        &self.index[self.start[tile] as usize..self.start[tile + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_tile_lists_its_primitives_in_order() {
        let grid = Grid::new(200, 130);
        let mut bins = Bins::default();
        bins.reset(grid);
        let boxes = [
            [0, 0, 10, 10],
            [60, 60, 70, 70],
            [0, 0, 199, 129],
            [130, 64, 130, 64],
            [63, 0, 64, 0],
        ];
        for (i, b) in boxes.iter().enumerate() {
            bins.insert(i as u32, *b);
        }
        bins.finish();
        // The naive per-tile lists.
        for ty in 0..grid.tiles_y {
            for tx in 0..grid.tiles_x {
                let want: Vec<u32> = boxes
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| {
                        b[0] as u32 / TILE_SIZE <= tx
                            && tx <= b[2] as u32 / TILE_SIZE
                            && b[1] as u32 / TILE_SIZE <= ty
                            && ty <= b[3] as u32 / TILE_SIZE
                    })
                    .map(|(i, _)| i as u32)
                    .collect();
                assert_eq!(bins.tile((ty * grid.tiles_x + tx) as usize), &want[..]);
            }
        }
        bins.reset(grid);
        bins.finish();
        assert!(bins.tile(3).is_empty());
    }
}
