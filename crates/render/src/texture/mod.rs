//! Textures: pictures (loaded or procedural) prepared once per scene and
//! sampled per fragment — scene-format.md's "Textures" section and the
//! unit's §4.3.
//!
//! - [`SceneTextures::new`] (called by `Renderer::new`, camera-independent)
//!   turns every distinct picture into a [`Texture`] once: procedural ones
//!   are drawn into pictures (`procedural`), and the mipmap chain (`mipmap`)
//!   is built when some shape samples the picture with `textureFilter
//!   mipmap`. Pictures are keyed by their `Arc` pointer, procedures by their
//!   parameters, so a picture used by a thousand shapes is prepared once.
//! - `sample`: wrap modes and the nearest, linear and trilinear filters.
//! - `envmap`: `GL_SPHERE_MAP` coordinates and the reflectivity blend.
//! - `bump`: Blinn's perturbed normal.
//! - `program`: the per-draw fragment program of a textured (or env-mapped,
//!   bump-mapped, or `perspectiveCorrect F`) shape, specialized once per
//!   triangle on its filter and wrap.
//!
//! The rejected alternative: sampling the scene's `Image`s directly with
//! per-pixel `match`es on filter and wrap. It needed the chain rebuilt per
//! frame (or a lock around a lazily built one), and per-pixel branching on
//! state that is fixed for the whole draw.

pub mod bump;
pub mod envmap;
pub mod mipmap;
pub mod procedural;
pub mod program;
pub mod sample;

use std::collections::HashMap;
use std::sync::Arc;

use tiler_scene::{Image, Scene, TextureFilter, TextureSource, TextureWrap};

pub use program::TexDraw;

/// One level of a texture: 8-bit RGB, bottom row first (row j at t = (j + ½)/h).
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[u8; 3]>,
    /// The same texels packed in 4 bytes (the fourth unused), which the
    /// filters read and turn into c·(1/255) in f32, each row with one
    /// texel more on either side (a row is `width + 2` texels, texel
    /// (i, j) at [`Level::at`]): the neighbours a wrap mode gives column
    /// −1 and column `width` — under `GL_REPEAT` ([`PAD_REPEAT`]) the
    /// row's last and first texels, under `GL_CLAMP_TO_EDGE`
    /// ([`PAD_CLAMP`]) its first and last. A bilinear tap's two texels of
    /// a row are then always side by side: one 8-byte load.
    pub padded: [Vec<[u8; 4]>; 2],
    /// A bilinear tap's four texels as one record, for each wrap mode as
    /// [`Level::padded`]: record `r·(width + 1) + p` holds the texels at
    /// columns p and p + 1 of the padded rows of row pair r ([`quad_rows`])
    /// — the two pairs `padded` gives, read as one 16-byte load. Made by
    /// [`Level::with_quads`] for the modes a scene samples bilinearly
    /// (empty otherwise: the filters then read `padded`, with the same
    /// results).
    pub quads: [Vec<[u32; 4]>; 2],
}

/// The most records a level's [`Level::quads`] holds for one mode
/// (512 kB): a bigger level reads [`Level::padded`]. The records hold
/// each texel four times; past a fraction of a core's L2 they cost more
/// in cache misses than the one load a tap saves. On the 451 × 300
/// photograph of photo_shapes (136k records, 2.2 MB), callgrind's cache
/// model (48 kB L1, 2 MB last level) counts 84 % fewer last-level read
/// misses and 30 % fewer L1 read misses reading the padded rows
/// (0.54 MB), for 5 % more instructions; on bump_env's 256 × 256 env map
/// (1 MB of records) 82 % and 33 % fewer, for 7 % more.
pub const QUAD_RECORDS: usize = 1 << 15;

/// The most bytes of [`Level::quads`] a scene's textures hold in all,
/// given out in the order of the scene's shapes (the rest read
/// [`Level::padded`]: the same pictures, only slower).
pub const QUAD_BUDGET: usize = 64 << 20;

/// The padded rows (lower, upper) of a bilinear tap's row pair `r`
/// (0 ≤ r ≤ height), under `GL_REPEAT` or `GL_CLAMP_TO_EDGE`: those
/// `sample::Wrap::index_low` and `index_high` give for ⌊v⌋ = r − 1.
pub fn quad_rows(r: u32, height: u32, repeat: bool) -> (u32, u32) {
    if repeat {
        ((r + height - 1) % height, r % height)
    } else {
        (r.saturating_sub(1), r.min(height - 1))
    }
}

/// [`Level::padded`]'s rows for `GL_REPEAT` and `GL_CLAMP_TO_EDGE`.
pub const PAD_REPEAT: usize = 0;
pub const PAD_CLAMP: usize = 1;

impl Level {
    pub fn new(width: u32, height: u32, texels: Vec<[u8; 3]>) -> Level {
        let w = width as usize;
        let pack = |c: &[u8; 3]| [c[0], c[1], c[2], 0];
        let pad = |repeat: bool| {
            let mut out = Vec::with_capacity((w + 2) * height as usize);
            if w == 0 {
                return out;
            }
            for row in texels.chunks_exact(w) {
                let (first, last) = (pack(&row[0]), pack(&row[w - 1]));
                out.push(if repeat { last } else { first });
                out.extend(row.iter().map(pack));
                out.push(if repeat { first } else { last });
            }
            out
        };
        let padded = [pad(true), pad(false)];
        Level {
            width,
            height,
            texels,
            padded,
            quads: [Vec::new(), Vec::new()],
        }
    }

    /// The bytes [`Level::with_quads`] would give mode `mode`'s records
    /// (0 for a level too big for them).
    pub fn quad_bytes(&self) -> usize {
        let records = (self.width as usize + 1) * (self.height as usize + 1);
        match self.width == 0 || self.height == 0 || records > QUAD_RECORDS {
            true => 0,
            false => records * std::mem::size_of::<[u32; 4]>(),
        }
    }

    /// Makes [`Level::quads`] for wrap mode `mode` ([`PAD_REPEAT`] or
    /// [`PAD_CLAMP`]) from its padded rows, unless the level is too big
    /// ([`Level::quad_bytes`] 0) or has them already.
    pub fn with_quads(&mut self, mode: usize) {
        if self.quad_bytes() == 0 || !self.quads[mode].is_empty() {
            return;
        }
        let (w, height) = (self.width as usize, self.height);
        let rows = &self.padded[mode];
        let texel = |row: u32, col: usize| u32::from_le_bytes(rows[row as usize * (w + 2) + col]);
        let mut out = Vec::with_capacity((w + 1) * (height as usize + 1));
        for r in 0..=height {
            let (lo, hi) = quad_rows(r, height, mode == PAD_REPEAT);
            for p in 0..=w {
                out.push([
                    texel(lo, p),
                    texel(lo, p + 1),
                    texel(hi, p),
                    texel(hi, p + 1),
                ]);
            }
        }
        self.quads[mode] = out;
    }

    /// The index of texel (i, j), 0 ≤ i < width, in [`Level::padded`]'s
    /// rows.
    #[inline(always)]
    pub fn at(&self, i: u32, j: u32) -> usize {
        (j * (self.width + 2) + i + 1) as usize
    }

    #[inline]
    pub fn texel(&self, i: u32, j: u32) -> [u8; 3] {
        self.texels[(j * self.width + i) as usize]
    }

    /// Level 0 of a scene picture; None when it is empty or inconsistent.
    pub fn from_image(image: &Image) -> Option<Level> {
        let n = image.width as usize * image.height as usize;
        (n > 0 && image.texels.len() == n)
            .then(|| Level::new(image.width, image.height, image.texels.clone()))
    }
}

/// A prepared texture: level 0, followed by the mipmap chain when some
/// shape samples it with `textureFilter mipmap`.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    pub levels: Vec<Level>,
}

/// The prepared pictures of one shape.
#[derive(Clone, Debug, Default)]
pub struct ShapeTextures {
    pub texture: Option<Arc<Texture>>,
    pub env: Option<Arc<Texture>>,
    pub bump: Option<Arc<Texture>>,
}

/// Every shape's prepared pictures, in the scene's shape order.
#[derive(Clone, Debug, Default)]
pub struct SceneTextures {
    pub shapes: Vec<ShapeTextures>,
    /// How many distinct textures were prepared.
    pub distinct: usize,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Key {
    Image(usize),
    Procedural(String),
}

enum Base<'a> {
    Image(&'a Image),
    Procedural(&'a tiler_scene::ProceduralKind),
}

impl SceneTextures {
    /// Prepares every distinct picture of `scene` once.
    pub fn new(scene: &Scene) -> SceneTextures {
        // Per picture: its base, whether it is mipmapped, the wrap modes
        // it is sampled bilinearly under (bit `PAD_*`); and the pictures
        // in the order the shapes first name them.
        let mut wanted: HashMap<Key, (Base<'_>, bool, u8)> = HashMap::new();
        let mut order: Vec<Key> = Vec::new();
        let mut shape_keys: Vec<[Option<Key>; 3]> = Vec::with_capacity(scene.shapes.len());
        for shape in &scene.shapes {
            let tx = &shape.texturing;
            let mip = tx.filter == TextureFilter::Mipmap;
            let mode = match tx.wrap {
                TextureWrap::Repeat => PAD_REPEAT,
                TextureWrap::Clamp => PAD_CLAMP,
            };
            let tex = tx.texture.as_ref().map(|src| match src {
                TextureSource::Image(im) => (Key::Image(Arc::as_ptr(im) as usize), Base::Image(im)),
                TextureSource::Procedural(k) => {
                    (Key::Procedural(format!("{k:?}")), Base::Procedural(k))
                }
            });
            let env = tx
                .env_map
                .as_ref()
                .map(|im| (Key::Image(Arc::as_ptr(im) as usize), Base::Image(im)));
            let bump = tx.bump_map.as_ref().map(|b| {
                (
                    Key::Image(Arc::as_ptr(&b.image) as usize),
                    Base::Image(&b.image),
                )
            });
            let mut ks: [Option<Key>; 3] = [None, None, None];
            // Bump maps are sampled bilinearly whatever the filter.
            let bilinear = |bump: bool| bump || tx.filter != TextureFilter::Nearest;
            for (slot, (item, m)) in [(tex, mip), (env, mip), (bump, false)]
                .into_iter()
                .enumerate()
            {
                if let Some((key, base)) = item {
                    let e = wanted.entry(key.clone()).or_insert_with(|| {
                        order.push(key.clone());
                        (base, false, 0)
                    });
                    e.1 |= m;
                    if bilinear(slot == 2) {
                        e.2 |= 1 << mode;
                    }
                    ks[slot] = Some(key);
                }
            }
            shape_keys.push(ks);
        }
        let mut built: HashMap<Key, Option<Arc<Texture>>> = HashMap::new();
        let mut budget = QUAD_BUDGET;
        for key in order {
            let Some((base, mip, modes)) = wanted.remove(&key) else {
                continue;
            };
            let level0 = match base {
                Base::Image(im) => Level::from_image(im),
                Base::Procedural(k) => Some(procedural::picture(k)),
            };
            let tex = level0.map(|l| {
                let mut levels = if mip { mipmap::build_chain(l) } else { vec![l] };
                for mode in [PAD_REPEAT, PAD_CLAMP] {
                    if modes & (1 << mode) == 0 {
                        continue;
                    }
                    for level in &mut levels {
                        let bytes = level.quad_bytes();
                        if bytes > 0 && bytes <= budget {
                            budget -= bytes;
                            level.with_quads(mode);
                        }
                    }
                }
                Arc::new(Texture { levels })
            });
            built.insert(key, tex);
        }
        let get = |k: &Option<Key>| k.as_ref().and_then(|k| built.get(k).cloned().flatten());
        let shapes = shape_keys
            .iter()
            .map(|ks| ShapeTextures {
                texture: get(&ks[0]),
                env: get(&ks[1]),
                bump: get(&ks[2]),
            })
            .collect();
        SceneTextures {
            shapes,
            distinct: built.values().filter(|t| t.is_some()).count(),
        }
    }
}
