//! Varyings: the per-vertex values interpolated across a primitive, laid
//! out per draw. Each stage reads them through the draw's [`Layout`].

/// Most varyings a draw can carry.
pub const MAX_VARYINGS: usize = 16;

pub type Varyings = [f32; MAX_VARYINGS];

/// Where each quantity sits in a draw's varyings (None: not carried).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Layout {
    /// Clamped vertex color (Gouraud); the primary color under `modulate`.
    pub color: Option<usize>,
    /// Clamped secondary (specular) vertex color (`modulate` with a texture).
    pub specular: Option<usize>,
    /// Eye-space normal (Phong).
    pub normal: Option<usize>,
    /// Eye-space position, homogeneous (Phong): 4 values.
    pub pos_eye: Option<usize>,
    /// Texture coordinates (s, t, q): 3 values.
    pub texcoord: Option<usize>,
    /// Sphere-map coordinates (s, t): 2 values.
    pub env: Option<usize>,
    /// The triangle's bump-mapping tangents p_u, p_v in eye space: 6 values,
    /// the same at every corner.
    pub tangents: Option<usize>,
    /// Shadow buffers under flat/Gouraud: the barycentric coordinates of
    /// the fragment in its unclipped mesh triangle (3 values,
    /// perspective-correct), then the triangle's index (screen-linear, the
    /// same at every corner, so exact).
    pub shadow: Option<usize>,
    /// How many varyings in all.
    pub count: usize,
    /// Bit k set: varying k is interpolated linearly in screen space
    /// (`perspectiveCorrect F`), not hyperbolically.
    pub screen_linear: u32,
}

impl Layout {
    /// Reserves `n` consecutive varyings and returns the first index.
    pub fn reserve(&mut self, n: usize, screen_linear: bool) -> usize {
        let at = self.count;
        self.count += n;
        assert!(self.count <= MAX_VARYINGS, "too many varyings");
        if screen_linear {
            for k in at..self.count {
                self.screen_linear |= 1 << k;
            }
        }
        at
    }
}
