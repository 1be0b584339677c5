//! The mipmap chain of scene-format.md ("Textures"): level k+1 has
//! max(1, ⌊w/2⌋) × max(1, ⌊h/2⌋) texels, each the mean, rounded to nearest,
//! of the 2×2 texels (2i, 2i+1) × (2j, 2j+1) of level k, indices clamped to
//! level k, down to 1×1 — the chain glref uploads level by level, so that
//! both renderers sample the same pictures.

use super::Level;

/// The next level of the chain, or None when `level` is already 1×1.
pub fn next_level(level: &Level) -> Option<Level> {
    let (w, h) = (level.width, level.height);
    if w <= 1 && h <= 1 {
        return None;
    }
    let nw = (w / 2).max(1);
    let nh = (h / 2).max(1);
    let mut texels = Vec::with_capacity((nw * nh) as usize);
    for j in 0..nh {
        let y0 = 2 * j;
        let y1 = (2 * j + 1).min(h - 1);
        for i in 0..nw {
            let x0 = 2 * i;
            let x1 = (2 * i + 1).min(w - 1);
            let a = level.texel(x0, y0);
            let b = level.texel(x1, y0);
            let c = level.texel(x0, y1);
            let d = level.texel(x1, y1);
            let mut out = [0u8; 3];
            for k in 0..3 {
                let s = a[k] as u32 + b[k] as u32 + c[k] as u32 + d[k] as u32;
                out[k] = ((s + 2) / 4) as u8;
            }
            texels.push(out);
        }
    }
    Some(Level::new(nw, nh, texels))
}

/// Level 0 followed by every smaller level down to 1×1.
pub fn build_chain(base: Level) -> Vec<Level> {
    let mut levels = vec![base];
    while let Some(next) = levels.last().and_then(next_level) {
        levels.push(next);
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odd_sizes_clamp_and_round() {
        // 3×1: level 1 is 1×1 from texels 0 and 1 (2 and 3 dropped: ⌊3/2⌋ = 1).
        let base = Level::new(3, 1, vec![[0, 10, 255], [1, 11, 254], [200, 0, 0]]);
        let chain = build_chain(base);
        assert_eq!(chain.len(), 2);
        assert_eq!((chain[1].width, chain[1].height), (1, 1));
        // (0 + 1 + 0 + 1 + 2)/4 = 1 (rows clamped: y1 = y0); (10+11+10+11+2)/4 = 11.
        assert_eq!(chain[1].texels[0], [1, 11, 255]);
    }

    #[test]
    fn chain_of_a_rectangle_goes_down_to_one_texel() {
        let base = Level::new(8, 2, vec![[100, 100, 100]; 16]);
        let sizes: Vec<(u32, u32)> = build_chain(base)
            .iter()
            .map(|l| (l.width, l.height))
            .collect();
        assert_eq!(sizes, vec![(8, 2), (4, 1), (2, 1), (1, 1)]);
    }
}
