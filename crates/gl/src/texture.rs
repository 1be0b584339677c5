//! The texture state (Mesa's `main/teximage.c`, `texparam.c`, `texenv.c`,
//! `texobj.c`): `glTexImage2D`, `gluBuild2DMipmaps`, `glTexParameter`,
//! `glTexEnv`, the texture objects (`glGenTextures`, `glBindTexture`,
//! `glDeleteTextures`, `glIsTexture`), and the renderer's [`Texturing`] of
//! a shape drawn with the bound one.

use std::collections::BTreeMap;
use std::sync::Arc;

use tiler_scene::{Image, TextureFilter, TextureMode, TextureSource, TextureWrap, Texturing};

use crate::{Gl, GlError, PixelFormat, TexEnvMode, TexParam, TexValue};

/// Most texture names one `glGenTextures` gives (a bound on the memory a
/// call can ask for; GL itself has none).
const MAX_TEXTURE_NAMES: usize = 1 << 16;

/// What a texture object keeps that is not bound now.
#[derive(Clone, Debug)]
struct TextureObject {
    image: Option<Arc<Image>>,
    mipmapped: bool,
    min_filter: TexValue,
    mag_filter: TexValue,
    wrap_s: TexValue,
    wrap_t: TexValue,
}

impl TextureObject {
    /// A new object: no picture, `GL_NEAREST_MIPMAP_LINEAR` and
    /// `GL_LINEAR`, `GL_REPEAT`.
    fn new() -> TextureObject {
        TextureObject {
            image: None,
            mipmapped: false,
            min_filter: TexValue::NearestMipmapLinear,
            mag_filter: TexValue::Linear,
            wrap_s: TexValue::Repeat,
            wrap_t: TexValue::Repeat,
        }
    }
}

/// The texture unit's state with the bound object's inline (the others in
/// `objects`).
#[derive(Clone, Debug)]
pub(crate) struct TextureState {
    /// `GL_TEXTURE_2D`.
    pub(crate) enabled: bool,
    /// The objects not bound now, by name; names generated and not bound
    /// yet map to `None`.
    objects: BTreeMap<u32, Option<TextureObject>>,
    bound: u32,
    image: Option<Arc<Image>>,
    /// Levels above 0 were given (`gluBuild2DMipmaps`).
    mipmapped: bool,
    min_filter: TexValue,
    mag_filter: TexValue,
    wrap_s: TexValue,
    wrap_t: TexValue,
    env: TexEnvMode,
}

impl TextureState {
    /// GL's initial state: disabled, no picture, `GL_NEAREST_MIPMAP_LINEAR`
    /// and `GL_LINEAR`, `GL_REPEAT`, `GL_MODULATE`.
    pub(crate) fn new() -> TextureState {
        let o = TextureObject::new();
        TextureState {
            enabled: false,
            objects: BTreeMap::new(),
            bound: 0,
            image: o.image,
            mipmapped: o.mipmapped,
            min_filter: o.min_filter,
            mag_filter: o.mag_filter,
            wrap_s: o.wrap_s,
            wrap_t: o.wrap_t,
            env: TexEnvMode::Modulate,
        }
    }

    /// Swaps the bound object's state for `o`'s, giving back the old one.
    fn swap_object(&mut self, o: TextureObject) -> TextureObject {
        TextureObject {
            image: std::mem::replace(&mut self.image, o.image),
            mipmapped: std::mem::replace(&mut self.mipmapped, o.mipmapped),
            min_filter: std::mem::replace(&mut self.min_filter, o.min_filter),
            mag_filter: std::mem::replace(&mut self.mag_filter, o.mag_filter),
            wrap_s: std::mem::replace(&mut self.wrap_s, o.wrap_s),
            wrap_t: std::mem::replace(&mut self.wrap_t, o.wrap_t),
        }
    }
}

impl Gl {
    /// `glTexImage2D(GL_TEXTURE_2D, level, …, GL_UNSIGNED_BYTE, data)`:
    /// rows bottom first, as GL reads them. Level 0 sets the picture;
    /// other levels are accepted and ignored (the renderer builds the
    /// mipmap chain itself, as `gluBuild2DMipmaps` would).
    pub fn tex_image_2d(
        &mut self,
        level: i32,
        width: u32,
        height: u32,
        format: PixelFormat,
        data: &[u8],
    ) {
        if self.in_begin() {
            return;
        }
        if level < 0 || width == 0 || height == 0 || width > 16384 || height > 16384 {
            self.record(GlError::InvalidValue);
            return;
        }
        let bpp = format.bytes();
        if data.len() < width as usize * height as usize * bpp {
            self.record(GlError::InvalidValue);
            return;
        }
        if level > 0 {
            self.texture.mipmapped = true;
            return;
        }
        let texels = data
            .chunks_exact(bpp)
            .take(width as usize * height as usize)
            .map(|t| match format {
                PixelFormat::Luminance => [t[0]; 3],
                _ => [t[0], t[1], t[2]],
            })
            .collect();
        self.texture.image = Some(Arc::new(Image {
            width,
            height,
            texels,
            name: "glTexImage2D".into(),
        }));
        self.texture.mipmapped = false;
    }

    /// `gluBuild2DMipmaps`: level 0 and (implicitly) the whole chain.
    pub fn build_2d_mipmaps(&mut self, width: u32, height: u32, format: PixelFormat, data: &[u8]) {
        self.tex_image_2d(0, width, height, format, data);
        if self.texture.image.is_some() {
            self.texture.mipmapped = true;
        }
    }

    /// `glTexParameteri(GL_TEXTURE_2D, …)`.
    pub fn tex_parameter(&mut self, pname: TexParam, value: TexValue) {
        if self.in_begin() {
            return;
        }
        let wrap = matches!(
            value,
            TexValue::Repeat | TexValue::ClampToEdge | TexValue::Clamp
        );
        let ok = match pname {
            TexParam::MinFilter => !wrap,
            TexParam::MagFilter => matches!(value, TexValue::Nearest | TexValue::Linear),
            TexParam::WrapS | TexParam::WrapT => wrap,
        };
        if !ok {
            self.record(GlError::InvalidEnum);
            return;
        }
        match pname {
            TexParam::MinFilter => self.texture.min_filter = value,
            TexParam::MagFilter => self.texture.mag_filter = value,
            TexParam::WrapS => self.texture.wrap_s = value,
            TexParam::WrapT => self.texture.wrap_t = value,
        }
    }

    /// `glGenTextures(n)`: `n` names no texture object uses (they become
    /// objects when first bound).
    pub fn gen_textures(&mut self, n: usize) -> Vec<u32> {
        if self.in_begin() {
            return Vec::new();
        }
        if n > MAX_TEXTURE_NAMES {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        let mut names = Vec::with_capacity(n);
        let mut next = 1u32;
        while names.len() < n {
            if next != self.texture.bound && !self.texture.objects.contains_key(&next) {
                self.texture.objects.insert(next, None);
                names.push(next);
            }
            next += 1;
        }
        names
    }

    /// `glBindTexture(GL_TEXTURE_2D, name)`: makes `name` the texture that
    /// `glTexImage2D`, `glTexParameter` and drawing use, creating it on its
    /// first bind (0: the default texture).
    pub fn bind_texture(&mut self, name: u32) {
        if self.in_begin() || name == self.texture.bound {
            return;
        }
        let t = &mut self.texture;
        let next = t
            .objects
            .remove(&name)
            .flatten()
            .unwrap_or_else(TextureObject::new);
        let old = t.swap_object(next);
        t.objects.insert(t.bound, Some(old));
        t.bound = name;
    }

    /// `glDeleteTextures`: the objects go (a bound one leaves the default
    /// texture bound); 0 and unused names are ignored.
    pub fn delete_textures(&mut self, names: &[u32]) {
        if self.in_begin() {
            return;
        }
        for &name in names.iter().filter(|&&n| n != 0) {
            if name == self.texture.bound {
                self.bind_texture(0);
            }
            self.texture.objects.remove(&name);
        }
    }

    /// `glIsTexture`: whether `name` is a texture object (bound once, not
    /// deleted).
    pub fn is_texture(&self, name: u32) -> bool {
        let t = &self.texture;
        name != 0 && (name == t.bound || t.objects.get(&name).is_some_and(Option::is_some))
    }

    /// `glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, mode)`.
    pub fn tex_env(&mut self, mode: TexEnvMode) {
        if !self.in_begin() {
            self.texture.env = mode;
        }
    }

    /// The texturing of a shape drawn now.
    pub(crate) fn texturing(&mut self) -> Texturing {
        let t = self.texture.clone();
        let mut out = Texturing::default();
        if !self.texture.enabled {
            return out;
        }
        let Some(image) = t.image else {
            return out;
        };
        if t.min_filter.is_mipmap() && !t.mipmapped {
            self.warn(
                "the texture has a mipmap filter but no mipmaps: incomplete, so not applied \
                 (as GL)",
            );
            return out;
        }
        out.texture = Some(TextureSource::Image(image));
        out.mode = match t.env {
            TexEnvMode::Replace => TextureMode::Replace,
            TexEnvMode::Modulate => TextureMode::Modulate,
            TexEnvMode::Decal => TextureMode::Replace,
        };
        out.filter = match (t.min_filter, t.mag_filter) {
            (TexValue::Nearest, TexValue::Nearest) => TextureFilter::Nearest,
            (TexValue::Linear, TexValue::Linear) => TextureFilter::Linear,
            (TexValue::LinearMipmapLinear, TexValue::Linear) => TextureFilter::Mipmap,
            (min, _) => {
                self.warn(format!(
                    "texture filters {min:?}/{:?} drawn as the nearest of nearest, linear, \
                     linear-mipmap-linear",
                    t.mag_filter
                ));
                match min {
                    TexValue::Nearest | TexValue::NearestMipmapNearest => TextureFilter::Nearest,
                    TexValue::Linear | TexValue::LinearMipmapNearest => TextureFilter::Linear,
                    _ => TextureFilter::Mipmap,
                }
            }
        };
        let clamp = |v: TexValue| v != TexValue::Repeat;
        if clamp(t.wrap_s) != clamp(t.wrap_t) {
            self.warn("different wrap modes for s and t: drawn with s's");
        }
        out.wrap = if clamp(t.wrap_s) {
            TextureWrap::Clamp
        } else {
            TextureWrap::Repeat
        };
        out
    }
}
