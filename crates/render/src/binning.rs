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

/// A primitive whose box touches more tiles than this is not listed in
/// every tile but once, with its box of tiles, and each tile looks for it
/// there: so a primitive takes at most this many bin entries, whatever its
/// size and the picture's (a whole-picture triangle of an 8192² shadow map
/// would take 16,384).
pub const BIG_TILES: u32 = 64;

/// One chunk's primitives per tile: a counting sort of (tile, primitive)
/// pairs, stable, so each tile's list keeps submission order; the big
/// primitives ([`BIG_TILES`]) apart, merged back in order by
/// [`Bins::tile`]. Buffers are kept from frame to frame.
#[derive(Default)]
pub struct Bins {
    grid: Grid,
    /// The big primitives in submission order, with their tile boxes
    /// [tx0, ty0, tx1, ty1] (inclusive).
    big: Vec<(u32, [u32; 4])>,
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
        self.big.clear();
        self.pairs.clear();
        self.start.clear();
        self.index.clear();
    }

    /// Adds primitive `index` to every tile its pixel box
    /// [x0..=x1]×[y0..=y1] touches.
    #[inline(always)]
    pub fn insert(&mut self, index: u32, bbox: [i32; 4]) {
        let tx0 = bbox[0] as u32 / TILE_SIZE;
        let ty0 = bbox[1] as u32 / TILE_SIZE;
        let tx1 = bbox[2] as u32 / TILE_SIZE;
        let ty1 = bbox[3] as u32 / TILE_SIZE;
        if (tx1 - tx0 + 1) * (ty1 - ty0 + 1) > BIG_TILES {
            self.big.push((index, [tx0, ty0, tx1, ty1]));
            return;
        }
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
    pub fn tile(&self, tile: usize) -> TileList<'_> {
        let small = if self.start.is_empty() {
            &[]
        } else {
            &self.index[self.start[tile] as usize..self.start[tile + 1] as usize]
        };
        let t = tile as u32;
        TileList {
            small,
            big: &self.big,
            at: (t % self.grid.tiles_x.max(1), t / self.grid.tiles_x.max(1)),
        }
    }

    /// Whether no primitive touches tile `tile`.
    pub fn is_empty_at(&self, tile: usize) -> bool {
        self.tile(tile).next().is_none()
    }

    /// Sets `busy[t]` (one entry per tile of the grid, after
    /// [`Bins::finish`]) for every tile `t` some primitive touches: the
    /// tiles where [`Bins::is_empty_at`] is false, in one pass.
    pub fn mark_busy(&self, busy: &mut [bool]) {
        for (b, w) in busy.iter_mut().zip(self.start.windows(2)) {
            *b |= w[1] > w[0];
        }
        let tiles_x = self.grid.tiles_x;
        for &(_, [tx0, ty0, tx1, ty1]) in &self.big {
            for ty in ty0..=ty1 {
                let row = (ty * tiles_x) as usize;
                busy[row + tx0 as usize..=row + tx1 as usize].fill(true);
            }
        }
    }
}

/// One tile's primitives ([`Bins::tile`]): its own list merged with the
/// big primitives whose tile box holds it, in submission order.
pub struct TileList<'a> {
    small: &'a [u32],
    big: &'a [(u32, [u32; 4])],
    /// The tile's column and row.
    at: (u32, u32),
}

impl TileList<'_> {
    /// The primitive `n` places after the next one of the tile's own list
    /// (what is worth fetching ahead), if any.
    #[inline]
    pub fn ahead(&self, n: usize) -> Option<u32> {
        self.small.get(n).copied()
    }
}

impl Iterator for TileList<'_> {
    type Item = u32;

    #[inline]
    fn next(&mut self) -> Option<u32> {
        let (tx, ty) = self.at;
        while let Some((&(_, [x0, y0, x1, y1]), rest)) = self.big.split_first() {
            if x0 <= tx && tx <= x1 && y0 <= ty && ty <= y1 {
                break;
            }
            self.big = rest;
        }
        match (self.small.split_first(), self.big.split_first()) {
            (Some((&s, rest)), big) if big.is_none_or(|(&(b, _), _)| s < b) => {
                self.small = rest;
                Some(s)
            }
            (_, Some((&(b, _), rest))) => {
                self.big = rest;
                Some(b)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_busy_tiles_are_those_with_a_primitive() {
        let grid = Grid::new(2000, 1300);
        let mut bins = Bins::default();
        bins.reset(grid);
        // Small boxes, one of BIG_TILES tiles exactly, and big ones.
        let boxes = [
            [0, 0, 10, 10],
            [130, 64, 130, 64],
            [63, 0, 64, 0],
            [1000, 200, 1000 + 8 * 64 - 1, 200 + 8 * 64 - 1],
            [300, 700, 1100, 1200],
            [1990, 1290, 1999, 1299],
        ];
        for (i, b) in boxes.iter().enumerate() {
            bins.insert(i as u32, *b);
        }
        bins.finish();
        let mut busy = vec![false; grid.len()];
        bins.mark_busy(&mut busy);
        let want: Vec<bool> = (0..grid.len()).map(|t| !bins.is_empty_at(t)).collect();
        assert_eq!(busy, want);
        assert!(busy.iter().any(|b| !b) && busy.iter().any(|b| *b));
    }

    #[test]
    fn each_tile_lists_its_primitives_in_order() {
        // Boxes of every size, from one pixel to the whole picture, some
        // listed per tile and some big (more than BIG_TILES tiles).
        let grid = Grid::new(2000, 1300);
        let mut bins = Bins::default();
        bins.reset(grid);
        let mut boxes = vec![
            [0, 0, 10, 10],
            [60, 60, 70, 70],
            [0, 0, 1999, 1299],
            [130, 64, 130, 64],
            [63, 0, 64, 0],
        ];
        let mut seed = 12345u64;
        let mut next = |n: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % n) as i32
        };
        for _ in 0..400 {
            let (w, h) = (1 + next(2000), 1 + next(1300));
            let (x0, y0) = (next(2000 - w as u64 + 1), next(1300 - h as u64 + 1));
            boxes.push([x0, y0, x0 + w - 1, y0 + h - 1]);
        }
        let big = boxes
            .iter()
            .filter(|b| {
                let t = |a: i32, b: i32| b as u32 / TILE_SIZE - a as u32 / TILE_SIZE + 1;
                t(b[0], b[2]) * t(b[1], b[3]) > BIG_TILES
            })
            .count();
        assert!(big > 50 && big < 400, "{big} big boxes");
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
                let got: Vec<u32> = bins.tile((ty * grid.tiles_x + tx) as usize).collect();
                assert_eq!(got, want, "tile ({tx}, {ty})");
            }
        }
        bins.reset(grid);
        bins.finish();
        assert!(bins.is_empty_at(3));
        let mut busy = vec![false; grid.len()];
        bins.mark_busy(&mut busy);
        assert!(busy.iter().all(|b| !b));
    }
}
