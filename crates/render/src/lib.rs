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
pub mod waves;
pub mod wide;

use std::borrow::Borrow;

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
    /// An empty picture (0 × 0, no memory): something for
    /// [`Renderer::render_into`] to grow.
    pub fn empty() -> Picture {
        Picture {
            width: 0,
            height: 0,
            rgb: Vec::new(),
        }
    }

    /// Makes this picture `width × height`, keeping its memory when it has
    /// enough: the bytes are then what they were (a frame overwrites them
    /// all), only new ones are zeroed.
    fn resize(&mut self, width: u32, height: u32) {
        (self.width, self.height) = (width, height);
        self.rgb.resize((width * height * 3) as usize, 0);
    }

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

/// Worker threads, shared by every renderer given them: frames of several
/// scenes, or the scenes one after another of `tiler-gl`'s frames, start
/// no thread of their own.
///
/// The thread that draws is itself one of the workers: a frame runs on a
/// pool whose first worker is the calling thread (`own_pool`), with
/// `count − 1` more, made when that thread first creates or uses a
/// `Threads` and kept until the thread ends (so clones used on one thread
/// share it; used on two threads, each thread has its own). Handing a
/// frame to a pool's thread and waiting for it to finish cost two thread
/// wake-ups a frame, which on a virtual machine took 90 to 210 µs (a tenth
/// of a 640 × 480 frame of `hill_pixmap`); drawing on the calling thread
/// costs none, and at one thread the frame is drawn with no other thread
/// at all. A thread can be a worker of one pool only: one that is already
/// (of another count, or of someone else's pool) uses a pool shared by the
/// clones.
#[derive(Clone)]
pub struct Threads {
    count: usize,
    shared: std::sync::Arc<std::sync::OnceLock<Result<rayon::ThreadPool, String>>>,
}

thread_local! {
    /// This thread's own pool (it is worker 0) and its count: a thread can
    /// be a worker of one pool only, so there is at most one, kept until
    /// the thread ends (dropping it stops its other workers).
    static OWN: std::cell::RefCell<Option<(usize, std::rc::Rc<rayon::ThreadPool>)>> =
        const { std::cell::RefCell::new(None) };
}

/// The calling thread's own pool of `count` workers, the thread itself the
/// first: made on first use, if the thread is not a worker of some pool
/// already. `None` when it cannot be (the caller then uses a shared pool).
fn own_pool(count: usize) -> Option<std::rc::Rc<rayon::ThreadPool>> {
    OWN.with(|own| {
        let mut own = own.borrow_mut();
        if let Some((c, pool)) = &*own {
            return (*c == count).then(|| pool.clone());
        }
        if rayon::current_thread_index().is_some() {
            return None;
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(count)
            .use_current_thread()
            .build()
            .ok()?;
        let pool = std::rc::Rc::new(pool);
        *own = Some((count, pool.clone()));
        Some(pool)
    })
}

impl Threads {
    /// `count` workers (at least one; 1 = all on the calling thread).
    /// Starts them for the calling thread at once, so that a failure to
    /// start them is reported here.
    pub fn new(count: usize) -> Result<Threads, RenderError> {
        let count = count.max(1);
        let threads = Threads {
            count,
            shared: Default::default(),
        };
        if own_pool(count).is_none() {
            if let Err(e) = threads.shared_pool() {
                return Err(RenderError::Threads(count, e.clone()));
            }
        }
        Ok(threads)
    }

    fn shared_pool(&self) -> &Result<rayon::ThreadPool, String> {
        self.shared.get_or_init(|| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(self.count)
                .build()
                .map_err(|e| e.to_string())
        })
    }

    /// How many workers the pool has.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Runs `f` on the workers: on the calling thread's own pool where it
    /// can have one, or else on the shared pool (and, should even that
    /// fail to start, on the calling thread with rayon's global pool).
    fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        if let Some(pool) = own_pool(self.count) {
            return pool.install(f);
        }
        match self.shared_pool() {
            Ok(pool) => pool.install(f),
            Err(_) => f(),
        }
    }
}

impl std::fmt::Debug for Threads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Threads")
            .field("count", &self.count())
            .finish()
    }
}

/// Whether a picture of `width × height` can be drawn (1 to [`MAX_SIZE`]
/// a side).
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
        return Err(RenderError::BadSize(width, height));
    }
    Ok(())
}

/// A scene prepared for drawing, and the frames drawn from it.
///
/// Three lifetimes, kept apart: the worker [`Threads`] are shared (and
/// outlive any scene); the scene's preparation — everything that depends
/// on neither the camera nor the picture size (pictures and mipmaps,
/// projected-shadow polygons, shadow maps, the booleans) — is made once, in
/// [`Renderer::new`] or [`Renderer::set_scene`], and reused by every
/// frame (the shadows of a light that moves with the camera are made from
/// the frame's camera and kept while it stays); the picture size is the
/// frame's own ([`Renderer::render`]), so a window resize redraws without
/// preparing anything again. The scene is
/// owned (`Renderer<Scene>`), shared (`Renderer<Arc<Scene>>`) or borrowed
/// (`Renderer<&Scene>`). The tile buffers and the frame's buffers are kept
/// from frame to frame, whatever the scene.
pub struct Renderer<S: Borrow<Scene>> {
    scene: S,
    threads: Threads,
    /// Every picture prepared once (procedural ones drawn, mipmaps built).
    textures: texture::SceneTextures,
    /// Projected-shadow polygons or shadow maps, made once.
    shadows: shadow::SceneShadows,
    /// Those of the lights that move with the camera, for the last camera.
    camera_shadows: shadow::CameraCache,
    /// The booleans, compiled once (`csg`).
    csg: csg::SceneCsg,
    /// How many times shadow maps were rendered, over every scene.
    map_builds: usize,
    /// Tile buffers reused from frame to frame.
    tiles: framebuffer::TilePool,
    /// The buffers of a frame, reused by the next.
    memory: std::sync::Mutex<draw::FrameMemory>,
    /// Assembly chunks per wave ([`Renderer::set_wave`]; None: each
    /// frame's own, [`tiles::wave_for`]).
    wave: Option<usize>,
}

impl<S: Borrow<Scene>> Renderer<S> {
    /// Prepares `scene` on `threads`.
    pub fn new(scene: S, threads: Threads) -> Renderer<S> {
        let mut r = Renderer {
            scene,
            threads,
            textures: Default::default(),
            shadows: Default::default(),
            camera_shadows: Default::default(),
            csg: Default::default(),
            map_builds: 0,
            tiles: framebuffer::TilePool::default(),
            memory: Default::default(),
            wave: None,
        };
        r.prepare();
        r
    }

    /// Draws `scene` from now on: prepares it, keeping the threads and the
    /// buffers (`tiler-gl`'s frames, each a new scene).
    pub fn set_scene(&mut self, scene: S) {
        self.scene = scene;
        self.prepare();
    }

    fn prepare(&mut self) {
        let scene = self.scene.borrow();
        let (textures, shadows) = self.threads.install(|| {
            (
                texture::SceneTextures::new(scene),
                shadow::SceneShadows::new(scene),
            )
        });
        self.map_builds += shadows.map_builds;
        (self.textures, self.shadows) = (textures, shadows);
        self.camera_shadows.clear();
        self.csg = csg::SceneCsg::new(scene);
    }

    /// Draws frames in waves of `chunks` assembly chunks (of up to 4096
    /// triangles; at least 1 chunk; by default as [`tiles::wave_for`]
    /// says for the frame): the memory a frame's primitives and their
    /// bins take is bounded by the waves in flight ([`waves`]). The
    /// picture is the same bytes whatever the wave (frames with booleans
    /// are drawn in one wave).
    pub fn set_wave(&mut self, chunks: usize) {
        self.wave = Some(chunks.max(1));
    }

    /// The scene drawn.
    pub fn scene(&self) -> &Scene {
        self.scene.borrow()
    }

    /// The scene back.
    pub fn into_scene(self) -> S {
        self.scene
    }

    /// The worker threads.
    pub fn threads(&self) -> &Threads {
        &self.threads
    }

    /// How many times this renderer rendered the shadow maps of the lights
    /// fixed in the world (`shadows buffer`): once per scene prepared,
    /// however many frames follow, at whatever sizes.
    pub fn shadow_map_builds(&self) -> usize {
        self.map_builds
    }

    /// How many times this renderer made the shadows (maps or projected
    /// polygons) of the lights that move with the camera (`cameraLight`):
    /// once per frame whose camera puts them elsewhere than the frame
    /// before did (a fixed camera, a resize: none).
    pub fn camera_shadow_builds(&self) -> usize {
        self.camera_shadows.builds()
    }

    /// How many shadow maps a frame tests (six per point light, a
    /// `cameraLight`'s included).
    pub fn shadow_maps(&self) -> usize {
        self.shadows.map_count(self.scene())
    }

    /// How many projected-shadow triangles are drawn per frame (with a
    /// `cameraLight`, in the last frame drawn; before any, those of the
    /// other lights).
    pub fn shadow_triangles(&self) -> usize {
        let triangles =
            |p: &[shadow::ProjectedShadow]| p.iter().map(|p| p.shape.mesh.triangles.len()).sum();
        match self.camera_shadows.kept() {
            Some(c) => triangles(&c.projected),
            None if self.shadows.camera_lights => self
                .shadows
                .parts
                .iter()
                .flat_map(|p| p.lights.iter().flatten())
                .map(|m| m.triangles.len())
                .sum(),
            None => triangles(&self.shadows.projected),
        }
    }

    fn prepared(&self) -> draw::Prepared<'_> {
        draw::Prepared {
            textures: &self.textures,
            shadows: &self.shadows,
            camera: &self.camera_shadows,
            csg: &self.csg,
            tiles: &self.tiles,
            memory: &self.memory,
            wave: self.wave,
        }
    }

    /// The scene's own camera for a picture of `(width, height)` (its
    /// aspect ratio).
    pub fn scene_camera(&self, (width, height): (u32, u32)) -> Camera {
        self.scene().camera(width as f64 / height as f64)
    }

    /// Renders one `(width, height)` frame through `camera`.
    pub fn render(&self, camera: &Camera, size: (u32, u32)) -> Result<Picture, RenderError> {
        let mut picture = Picture::empty();
        self.render_into(camera, size, &mut picture)?;
        Ok(picture)
    }

    /// Renders one `(width, height)` frame through `camera` into
    /// `picture`, whatever it held, reusing its memory: frame after frame
    /// into the same picture, nothing is allocated, zeroed or faulted in
    /// (only a picture grown past its capacity allocates). The bytes are
    /// those [`Renderer::render`] gives. On an error `picture` is left as
    /// it was.
    pub fn render_into(
        &self,
        camera: &Camera,
        size: (u32, u32),
        picture: &mut Picture,
    ) -> Result<(), RenderError> {
        let (width, height) = size;
        check_size(width, height)?;
        picture.resize(width, height);
        self.draw(camera, size, None, &mut picture.rgb, |_, _| ());
        Ok(())
    }

    /// Renders one `(width, height)` frame and takes the lighting equation
    /// apart at pixel (x, y) (x right, y down from the top-left corner):
    /// what `tiler probe` prints.
    pub fn probe(
        &self,
        camera: &Camera,
        size: (u32, u32),
        (x, y): (u32, u32),
    ) -> Result<probe::Probe, RenderError> {
        let (width, height) = size;
        check_size(width, height)?;
        if x >= width || y >= height {
            return Err(RenderError::OutsidePicture(x, y, width, height));
        }
        let mut picture = Picture::empty();
        picture.resize(width, height);
        let (scene, csg) = (self.scene(), &self.csg);
        let hit = self.draw(
            camera,
            size,
            Some((x, y)),
            &mut picture.rgb,
            |frame, captured| {
                captured.and_then(|c| probe::explain(scene, frame, size, (x, y), c, csg))
            },
        );
        Ok(probe::Probe {
            pixel: (x, y),
            rendered: picture.pixel(x, y),
            hit,
        })
    }

    /// Draws one frame through `camera` into `rgb` on the worker threads
    /// (with `probe`, capturing the fragment that colored that pixel), then
    /// gives `then` the frame and the capture: the one place a frame is
    /// derived from its camera, for a render and a probe alike.
    fn draw<R: Send>(
        &self,
        camera: &Camera,
        size: (u32, u32),
        probe: Option<(u32, u32)>,
        rgb: &mut [u8],
        then: impl FnOnce(&draw::Frame, Option<probe::Captured>) -> R + Send,
    ) -> R {
        let (scene, prepared) = (self.scene(), self.prepared());
        self.threads.install(|| {
            let camera_shadows = prepared.camera_shadows(scene, camera);
            let frame = draw::Frame::new(scene, &prepared, camera, camera_shadows.as_deref());
            let captured = draw::draw_frame(scene, &prepared, &frame, size, probe, rgb);
            then(&frame, captured)
        })
    }
}

/// Renders a scene through its own camera.
pub fn render(scene: &Scene, options: RenderOptions) -> Result<Picture, RenderError> {
    let RenderOptions {
        width,
        height,
        threads,
    } = options;
    check_size(width, height)?;
    let renderer = Renderer::new(scene, Threads::new(threads)?);
    renderer.render(&renderer.scene_camera((width, height)), (width, height))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    /// Work of a pool with `count` workers, seen from inside: the thread it
    /// ran on and the pool's size.
    fn inside(threads: &Threads) -> (std::thread::ThreadId, usize) {
        threads.install(|| (std::thread::current().id(), rayon::current_num_threads()))
    }

    #[test]
    fn the_calling_thread_is_the_first_worker() {
        std::thread::spawn(|| {
            let me = std::thread::current().id();
            for count in [1, 1, 0] {
                let t = Threads::new(count).unwrap();
                assert_eq!(t.count(), 1);
                assert_eq!(inside(&t), (me, 1), "one thread is the caller");
            }
            // Another count on the same thread: a pool of its own, of that
            // size, and the caller waits for it.
            let three = Threads::new(3).unwrap();
            assert_eq!(inside(&three).1, 3);
            // The parallel loops of a frame run on both pools' workers.
            let sum: u64 = three.install(|| (0..1000u64).into_par_iter().sum());
            assert_eq!(sum, 499_500);
        })
        .join()
        .unwrap();
    }

    #[test]
    fn two_threads_on_the_callers_pool_share_the_work() {
        std::thread::spawn(|| {
            let me = std::thread::current().id();
            let t = Threads::new(2).unwrap();
            let clone = t.clone();
            assert_eq!(inside(&clone), (me, 2));
            // Both workers take part: a join whose halves wait for each
            // other can finish only if another thread runs one of them.
            let met = std::sync::Barrier::new(2);
            t.install(|| rayon::join(|| met.wait(), || met.wait()));
        })
        .join()
        .unwrap();
    }

    #[test]
    fn a_worker_of_another_pool_draws_on_a_shared_pool() {
        let other = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        other.install(|| {
            let t = Threads::new(2).unwrap();
            let (at, n) = inside(&t);
            assert_eq!(n, 2);
            assert_ne!(at, std::thread::current().id());
        });
    }
}
