//! Procedural textures, made into pictures once (then filtered, wrapped and
//! mipmapped like any picture, scene-format.md "Textures"):
//!
//! - `checker N c1 c2`: a (K·N)² picture, K = ⌈1024/N⌉ (K·N ≤ 4096), texel
//!   (i, j) of color 1 when ⌊i/K⌋ + ⌊j/K⌋ is even — the cell at
//!   (s, t) ∈ [0, 1/N)² has color 1;
//! - `fakesphere`: the unit's fakesphere(s, t) at the centers of 1024²
//!   texels (gray 1 − r/0.3 for r < 0.3, else 0.2, r = |(s, t) − (½, ½)|);
//! - `wood` and `marble` (Hill's `texture -3`, `-4`): 512² pictures from
//!   Perlin's improved noise (2002); the formulas are in docs/textures.md.
//!
//! Colors are quantized to 8 bits as ⌊255·c + ½⌋ of c clamped to [0, 1].

use glam::Vec3;
use tiler_scene::ProceduralKind;

use super::Level;

/// Side of the wood and marble pictures.
pub const NOISE_SIDE: u32 = 512;

fn quant(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as u8
}

fn quant3(c: Vec3) -> [u8; 3] {
    [quant(c.x as f64), quant(c.y as f64), quant(c.z as f64)]
}

/// The picture of a procedural texture.
pub fn picture(kind: &ProceduralKind) -> Level {
    match *kind {
        ProceduralKind::Checker { n, color1, color2 } => checker(n, color1, color2),
        ProceduralKind::FakeSphere => fakesphere(),
        ProceduralKind::Wood => from_fn(NOISE_SIDE, wood),
        ProceduralKind::Marble => from_fn(NOISE_SIDE, marble),
    }
}

fn checker(n: u32, color1: Vec3, color2: Vec3) -> Level {
    let n = n.clamp(1, 4096);
    let mut k = 1024u32.div_ceil(n);
    if k * n > 4096 {
        k = 4096 / n;
    }
    let k = k.max(1);
    let side = k * n;
    let (c1, c2) = (quant3(color1), quant3(color2));
    let mut texels = Vec::with_capacity((side * side) as usize);
    for j in 0..side {
        for i in 0..side {
            texels.push(if (i / k + j / k).is_multiple_of(2) {
                c1
            } else {
                c2
            });
        }
    }
    Level::new(side, side, texels)
}

fn fakesphere() -> Level {
    let side = 1024u32;
    let mut texels = Vec::with_capacity((side * side) as usize);
    for j in 0..side {
        for i in 0..side {
            let s = (i as f64 + 0.5) / side as f64;
            let t = (j as f64 + 0.5) / side as f64;
            let r = ((s - 0.5) * (s - 0.5) + (t - 0.5) * (t - 0.5)).sqrt();
            let v = quant(if r < 0.3 { 1.0 - r / 0.3 } else { 0.2 });
            texels.push([v, v, v]);
        }
    }
    Level::new(side, side, texels)
}

fn from_fn(side: u32, f: fn(f64, f64) -> Vec3) -> Level {
    let mut texels = Vec::with_capacity((side * side) as usize);
    for j in 0..side {
        for i in 0..side {
            let s = (i as f64 + 0.5) / side as f64;
            let t = (j as f64 + 0.5) / side as f64;
            texels.push(quant3(f(s, t)));
        }
    }
    Level::new(side, side, texels)
}

/// Ken Perlin's permutation of 0..255 (the reference implementation of
/// "Improving Noise", SIGGRAPH 2002).
const PERM: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

fn p(i: i64) -> i64 {
    PERM[(i & 255) as usize] as i64
}

fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

fn grad(hash: i64, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// Perlin's improved noise at (x, y, z), in about [−1, 1].
pub fn noise(x: f64, y: f64, z: f64) -> f64 {
    let (fx, fy, fz) = (x.floor(), y.floor(), z.floor());
    let (xi, yi, zi) = (fx as i64, fy as i64, fz as i64);
    let (x, y, z) = (x - fx, y - fy, z - fz);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = p(xi) + yi;
    let aa = p(a) + zi;
    let ab = p(a + 1) + zi;
    let b = p(xi + 1) + yi;
    let ba = p(b) + zi;
    let bb = p(b + 1) + zi;
    lerp(
        w,
        lerp(
            v,
            lerp(u, grad(p(aa), x, y, z), grad(p(ba), x - 1.0, y, z)),
            lerp(
                u,
                grad(p(ab), x, y - 1.0, z),
                grad(p(bb), x - 1.0, y - 1.0, z),
            ),
        ),
        lerp(
            v,
            lerp(
                u,
                grad(p(aa + 1), x, y, z - 1.0),
                grad(p(ba + 1), x - 1.0, y, z - 1.0),
            ),
            lerp(
                u,
                grad(p(ab + 1), x, y - 1.0, z - 1.0),
                grad(p(bb + 1), x - 1.0, y - 1.0, z - 1.0),
            ),
        ),
    )
}

/// Σ_{k<octaves} |noise(2^k·f·(s, t, z))| / 2^k.
pub fn turbulence(s: f64, t: f64, f: f64, octaves: u32) -> f64 {
    let mut sum = 0.0;
    let mut scale = 1.0;
    for _ in 0..octaves {
        sum += noise(s * f * scale, t * f * scale, 0.5).abs() / scale;
        scale *= 2.0;
    }
    sum
}

/// Wood: rings about (½, ½), r·10 + 0.8·noise(4s, 4t, ½), light where the
/// fractional part is small.
pub fn wood(s: f64, t: f64) -> Vec3 {
    let r = ((s - 0.5).powi(2) + (t - 0.5).powi(2)).sqrt();
    let g = r * 10.0 + 0.8 * noise(4.0 * s, 4.0 * t, 0.5);
    let ring = g - g.floor();
    let k = (0.5 - 0.5 * (std::f64::consts::TAU * ring).cos()).powf(0.6) as f32;
    let light = Vec3::new(0.85, 0.62, 0.36);
    let dark = Vec3::new(0.45, 0.26, 0.11);
    light.lerp(dark, k)
}

/// Marble: veins ½ + ½·sin(2π(3s + 2.5·turbulence(s, t, 4, 5))), white to
/// blue-gray.
pub fn marble(s: f64, t: f64) -> Vec3 {
    let v = 0.5 + 0.5 * (std::f64::consts::TAU * (3.0 * s + 2.5 * turbulence(s, t, 4.0, 5))).sin();
    let k = v.powf(0.5) as f32;
    let vein = Vec3::new(0.25, 0.27, 0.35);
    let white = Vec3::new(0.95, 0.94, 0.92);
    vein.lerp(white, k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_cells_and_sizes() {
        let l = checker(8, Vec3::ONE, Vec3::ZERO);
        assert_eq!((l.width, l.height), (1024, 1024));
        assert_eq!(l.texel(0, 0), [255, 255, 255]);
        assert_eq!(l.texel(127, 0), [255, 255, 255]);
        assert_eq!(l.texel(128, 0), [0, 0, 0]);
        assert_eq!(l.texel(128, 128), [255, 255, 255]);
        // K = ⌈1024/3⌉ = 342, 1026 texels a side; N = 4096: K = 1.
        assert_eq!(checker(3, Vec3::ONE, Vec3::ZERO).width, 1026);
        assert_eq!(checker(4096, Vec3::ONE, Vec3::ZERO).width, 4096);
        // 0.5 quantizes to 128 (⌊127.5 + ½⌋).
        assert_eq!(
            checker(1, Vec3::splat(0.5), Vec3::ZERO).texel(0, 0),
            [128, 128, 128]
        );
    }

    #[test]
    fn fakesphere_center_and_outside() {
        let l = fakesphere();
        // Texel (511, 511) is at r = 0.5/1024·√2 from the center: 1 − r/0.3.
        let r = (0.5f64 / 1024.0) * 2f64.sqrt();
        assert_eq!(l.texel(511, 511)[0], quant(1.0 - r / 0.3));
        assert_eq!(l.texel(0, 0), [51, 51, 51]);
    }

    #[test]
    fn noise_is_zero_on_the_lattice_and_bounded() {
        assert_eq!(noise(3.0, 4.0, 5.0), 0.0);
        let mut lo: f64 = 0.0;
        let mut hi: f64 = 0.0;
        for i in 0..2000 {
            let x = i as f64 * 0.0371;
            let v = noise(x, x * 0.7 + 0.3, 0.5);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        assert!(lo > -1.1 && hi < 1.1 && hi - lo > 0.5, "{lo} {hi}");
    }
}
