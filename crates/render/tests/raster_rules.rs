//! Rasterization rules on tiny framebuffers: pixel centers at half-integers,
//! shared edges owned by exactly one triangle.

use tiler_render::framebuffer::TileBuffer;
use tiler_render::raster::tile::fill_triangle;
use tiler_render::raster::{setup_triangle, PrimInfo, RasterTri, WinVertex};
use tiler_render::varyings::{Layout, MAX_VARYINGS};

fn wv(x: f32, y: f32) -> WinVertex {
    WinVertex {
        x,
        y,
        z: 0.5,
        inv_w: 1.0,
        var: [0.0; MAX_VARYINGS],
    }
}

/// Adds 1 to `counts` for every pixel each triangle covers.
fn cover(tris: &[[WinVertex; 3]], w: u32, h: u32) -> Vec<u32> {
    let mut counts = vec![0u32; (w * h) as usize];
    let layout = Layout::default();
    for t in tris {
        let mut arena = Vec::new();
        if let Some(rec) = setup_triangle([&t[0], &t[1], &t[2]], &layout, w, h, &mut arena) {
            let info = PrimInfo::default();
            let rt = RasterTri::new(&rec, &info, 0);
            let mut tile = TileBuffer::new(0, 0, w, h, [0, 0, 0]);
            fill_triangle(&mut tile, &rt, &arena, &layout, |_, _, x, y| {
                counts[(y * w + x) as usize] += 1;
                [255, 255, 255]
            });
        }
    }
    counts
}

#[test]
fn two_triangles_sharing_an_edge_cover_every_pixel_once() {
    // A square split along its diagonal, corners exactly on pixel centers'
    // grid lines and on centers, both windings.
    for (w, h) in [(8u32, 8u32), (7, 5), (16, 3)] {
        let (fw, fh) = (w as f32, h as f32);
        let a = wv(0.0, 0.0);
        let b = wv(fw, 0.0);
        let c = wv(fw, fh);
        let d = wv(0.0, fh);
        let counts = cover(&[[a, b, c], [a, c, d]], w, h);
        assert!(counts.iter().all(|&n| n == 1), "{w}x{h}: {counts:?}");
        let counts = cover(&[[a, c, b], [a, d, c]], w, h);
        assert!(
            counts.iter().all(|&n| n == 1),
            "{w}x{h} reversed: {counts:?}"
        );
    }
}

#[test]
fn edges_through_pixel_centers_are_owned_once() {
    // The shared edge runs exactly through pixel centers (x = 2.5).
    let (w, h) = (6, 4);
    let t1 = [wv(0.0, 0.0), wv(2.5, 0.0), wv(2.5, 4.0)];
    let t2 = [wv(0.0, 0.0), wv(2.5, 4.0), wv(0.0, 4.0)];
    let t3 = [wv(2.5, 0.0), wv(6.0, 0.0), wv(6.0, 4.0)];
    let t4 = [wv(2.5, 0.0), wv(6.0, 4.0), wv(2.5, 4.0)];
    let counts = cover(&[t1, t2, t3, t4], w, h);
    assert!(counts.iter().all(|&n| n == 1), "{counts:?}");
}

#[test]
fn a_fan_of_many_thin_triangles_leaves_no_gap_and_no_double_hit() {
    // 10 000 triangles tiling a 100x100 square: a 50x100 grid of cells, each
    // cell split into two, with vertices jittered off the pixel grid.
    let (w, h) = (100u32, 100u32);
    let n = 50;
    let m = 100;
    let jitter = |i: usize, j: usize| -> (f32, f32) {
        if i == 0 || j == 0 || i == n || j == m {
            return (0.0, 0.0);
        }
        let s = ((i * 7919 + j * 104729) % 1000) as f32 / 1000.0;
        (0.37 * (s - 0.5), 0.23 * (0.5 - s))
    };
    let p = |i: usize, j: usize| {
        let (jx, jy) = jitter(i, j);
        wv(
            i as f32 * w as f32 / n as f32 + jx,
            j as f32 * h as f32 / m as f32 + jy,
        )
    };
    let mut tris = Vec::new();
    for j in 0..m {
        for i in 0..n {
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    assert_eq!(tris.len(), 10_000);
    let counts = cover(&tris, w, h);
    let gaps = counts.iter().filter(|&&n| n == 0).count();
    let doubles = counts.iter().filter(|&&n| n > 1).count();
    assert_eq!((gaps, doubles), (0, 0));
}

#[test]
fn a_triangle_covers_exactly_the_centers_inside() {
    // Right triangle (0,0)-(4,0)-(0,4): centers (x+.5, y+.5) with x+y+1 < 4
    // strictly inside; on the hypotenuse x+y+1 = 4 (not top-left: it runs
    // up-left... it is a right edge) the centers are excluded.
    let counts = cover(&[[wv(0.0, 0.0), wv(4.0, 0.0), wv(0.0, 4.0)]], 4, 4);
    for y in 0..4u32 {
        for x in 0..4u32 {
            let inside = (x + y + 1) < 4;
            assert_eq!(counts[(y * 4 + x) as usize] == 1, inside, "pixel {x},{y}");
        }
    }
}
