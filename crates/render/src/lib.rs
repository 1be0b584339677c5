//! Scene + camera → pixels: a software OpenGL 1.x fixed-function pipeline.
//! No I/O: pictures come back as RGB bytes.

// Index loops over varyings read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]
// `unsafe` lives in `simd` alone (the calls of its `#[target_feature]`
// variants).
#![deny(unsafe_code)]

pub mod assembly;
pub mod binning;
pub mod clip;
pub mod csg;
pub mod draw;
pub mod fragment;
pub mod frame;
pub mod framebuffer;
pub mod lanes;
pub mod lighting;
pub mod probe;
pub mod raster;
pub mod shadow;
pub mod simd;
pub mod state;
pub mod texture;
pub mod tiles;
pub mod varyings;
pub mod vertex;

use tiler_scene::{Camera, Scene};

/// Largest picture side accepted.
pub const MAX_SIZE: u32 = 16384;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    /// Worker threads (1 = all on the calling thread's pool of one).
    pub threads: usize,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 640,
            height: 480,
            threads: 1,
        }
    }
}

/// An 8-bit RGB picture, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Picture {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * self.width + x) * 3) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    #[error("picture size {0}x{1} is out of range (1 to {MAX_SIZE} a side)")]
    BadSize(u32, u32),
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, String),
    #[error("pixel {0},{1} is outside the {2}x{3} picture")]
    OutsidePicture(u32, u32, u32, u32),
}

/// A scene prepared for drawing: everything that does not depend on the
/// camera (mipmaps, shadow buffers) is made once here and reused by every
/// frame rendered from it.
pub struct Renderer<'a> {
    scene: &'a Scene,
    options: RenderOptions,
    pool: rayon::ThreadPool,
    /// Every picture prepared once (procedural ones drawn, mipmaps built).
    textures: texture::SceneTextures,
    /// Projected-shadow polygons or shadow maps, made once.
    shadows: shadow::SceneShadows,
    /// The booleans, compiled once (`csg`).
    csg: csg::SceneCsg,
    /// Tile buffers reused from frame to frame.
    tiles: framebuffer::TilePool,
    /// The buffers of a frame, reused by the next.
    memory: std::sync::Mutex<draw::FrameMemory>,
}

impl<'a> Renderer<'a> {
    pub fn new(scene: &'a Scene, options: RenderOptions) -> Result<Renderer<'a>, RenderError> {
        let RenderOptions { width, height, .. } = options;
        if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
            return Err(RenderError::BadSize(width, height));
        }
        let threads = options.threads.max(1);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| RenderError::Threads(threads, e.to_string()))?;
        let textures = pool.install(|| texture::SceneTextures::new(scene));
        let shadows = pool.install(|| shadow::SceneShadows::new(scene));
        Ok(Renderer {
            scene,
            options,
            pool,
            textures,
            shadows,
            csg: csg::SceneCsg::new(scene),
            tiles: framebuffer::TilePool::default(),
            memory: Default::default(),
        })
    }

    /// How many times this renderer rendered its shadow maps (`shadows
    /// buffer`): once, in [`Renderer::new`], however many frames follow.
    pub fn shadow_map_builds(&self) -> usize {
        self.shadows.map_builds
    }

    /// How many shadow maps the scene has (six per point light).
    pub fn shadow_maps(&self) -> usize {
        self.shadows.buffers.as_ref().map_or(0, |b| b.map_count())
    }

    /// How many projected-shadow triangles are drawn per frame.
    pub fn shadow_triangles(&self) -> usize {
        self.shadows
            .projected
            .iter()
            .map(|p| p.shape.mesh.triangles.len())
            .sum()
    }

    fn prepared(&self) -> draw::Prepared<'_> {
        draw::Prepared {
            textures: &self.textures,
            shadows: &self.shadows,
            csg: &self.csg,
            tiles: &self.tiles,
            memory: &self.memory,
        }
    }

    /// The scene's own camera for this picture's aspect ratio.
    pub fn scene_camera(&self) -> Camera {
        self.scene
            .camera(self.options.width as f64 / self.options.height as f64)
    }

    /// Renders one frame through `camera`.
    pub fn render(&self, camera: &Camera) -> Result<Picture, RenderError> {
        let RenderOptions { width, height, .. } = self.options;
        let (rgb, _) = self.pool.install(|| {
            draw::draw_frame(self.scene, &self.prepared(), camera, (width, height), None)
        });
        Ok(Picture { width, height, rgb })
    }

    /// Renders one frame and takes the lighting equation apart at pixel
    /// (x, y) (x right, y down from the top-left corner): what `tiler probe`
    /// prints.
    pub fn probe(&self, camera: &Camera, x: u32, y: u32) -> Result<probe::Probe, RenderError> {
        let RenderOptions { width, height, .. } = self.options;
        if x >= width || y >= height {
            return Err(RenderError::OutsidePicture(x, y, width, height));
        }
        let (rgb, captured) = self.pool.install(|| {
            draw::draw_frame(
                self.scene,
                &self.prepared(),
                camera,
                (width, height),
                Some((x, y)),
            )
        });
        let picture = Picture { width, height, rgb };
        let frame_shadows = self
            .shadows
            .buffers
            .as_ref()
            .map(|b| b.for_frame(camera.eye_from_world().inverse()));
        Ok(probe::explain(
            self.scene,
            camera,
            width,
            height,
            (x, y),
            picture.pixel(x, y),
            captured,
            frame_shadows.as_ref(),
            &self.csg,
        ))
    }
}

/// Renders a scene through its own camera.
pub fn render(scene: &Scene, options: RenderOptions) -> Result<Picture, RenderError> {
    let renderer = Renderer::new(scene, options)?;
    renderer.render(&renderer.scene_camera())
}
