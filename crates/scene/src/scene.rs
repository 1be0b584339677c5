//! The scene: scene-wide settings, the camera statements, the lights and the
//! shapes, each shape carrying the transformation, material and texture
//! state it was read with.

use std::sync::Arc;

use glam::{DVec3, Mat4, Vec3};

use crate::camera::{Camera, Projection};
use crate::light::Light;
use crate::material::{Material, MaterialPair};
use crate::mesh::Mesh;
use crate::texture::{Image, TextureFilter, TextureMode, TextureSource, TextureWrap};

/// `shading`: `glShadeModel`, or the unit's Phong shading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShadeModel {
    /// `GL_FLAT`: one color per triangle, that of its last (provoking) vertex.
    Flat,
    /// `GL_SMOOTH`: colors computed per vertex and interpolated.
    #[default]
    Gouraud,
    /// Normals interpolated and renormalized per pixel, lighting per pixel.
    Phong,
}

/// `specularModel`: OpenGL's halfway vector or the unit's mirror vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SpecularModel {
    /// phong = max(0, h·m), h = s + v (OpenGL).
    #[default]
    Blinn,
    /// phong = max(0, r·v), r = −s + 2(s·m)m/|m|² (the unit's §4.1.3).
    Mirror,
}

/// `drawMode`: `glPolygonMode(GL_FRONT_AND_BACK, GL_FILL | GL_LINE)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DrawMode {
    #[default]
    Solid,
    Wire,
}

/// `shadows`: none, the unit's projected "shadows as texture", or shadow buffers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shadows {
    #[default]
    None,
    Projected,
    Buffer,
}

/// Scene-wide state: wherever these statements stand, the last one wins.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub background: Vec3,
    pub global_ambient: Vec3,
    pub local_viewer: bool,
    pub two_sided: bool,
    pub shade_model: ShadeModel,
    pub specular_model: SpecularModel,
    pub draw_mode: DrawMode,
    pub cull_back_faces: bool,
    pub shadows: Shadows,
    pub shadow_buffer_size: u32,
    pub shadow_bias: f32,
    /// Percentage-closer filtering radius in texels (0: hard shadows).
    pub shadow_softness: u32,
    /// Hill's ray-tracer settings: read and kept, no effect on rasterizing.
    pub max_recursion_depth: i32,
    pub min_reflectivity: f32,
    pub min_transparency: f32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            background: Vec3::new(0.0, 0.0, 0.6),
            global_ambient: Vec3::splat(0.1),
            local_viewer: false,
            two_sided: false,
            shade_model: ShadeModel::Gouraud,
            specular_model: SpecularModel::Blinn,
            draw_mode: DrawMode::Solid,
            cull_back_faces: false,
            shadows: Shadows::None,
            shadow_buffer_size: 1024,
            shadow_bias: 0.05,
            shadow_softness: 0,
            max_recursion_depth: 3,
            min_reflectivity: 0.5,
            min_transparency: 0.5,
        }
    }
}

/// One of the camera's own moves, applied in file order after `camera`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraMove {
    Slide(f64, f64, f64),
    Roll(f64),
    Pitch(f64),
    Yaw(f64),
}

/// The projection statements: `cameraShape` or `cameraOrtho` (the last wins).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProjectionSpec {
    /// `cameraShape viewAngle near far`; `near_far` None when no statement
    /// gave them (automatic framing then chooses them).
    Perspective {
        view_angle: f64,
        near_far: Option<(f64, f64)>,
    },
    Ortho {
        left: f64,
        right: f64,
        bottom: f64,
        top: f64,
        near: f64,
        far: f64,
    },
}

/// The camera statements of a scene, resolved into a [`Camera`] once the
/// picture's aspect ratio is known ([`Scene::camera`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CameraSpec {
    /// The last `camera eye look up` statement.
    pub set: Option<(DVec3, DVec3, DVec3)>,
    /// The moves after it, in file order.
    pub moves: Vec<CameraMove>,
    pub projection: ProjectionSpec,
}

impl Default for CameraSpec {
    fn default() -> Self {
        CameraSpec {
            set: None,
            moves: Vec::new(),
            projection: ProjectionSpec::Perspective {
                view_angle: 30.0,
                near_far: None,
            },
        }
    }
}

/// Blinn bump mapping on a shape (`bumpMap FILE strength`).
#[derive(Clone, Debug, PartialEq)]
pub struct BumpMap {
    pub image: Arc<Image>,
    pub strength: f32,
}

/// Everything about how a shape is textured, copied from the current state
/// when the shape is read.
#[derive(Clone, Debug, PartialEq)]
pub struct Texturing {
    pub texture: Option<TextureSource>,
    pub mode: TextureMode,
    pub filter: TextureFilter,
    pub wrap: TextureWrap,
    /// `perspectiveCorrect`: hyperbolic (T) or screen-linear (F) interpolation.
    pub perspective_correct: bool,
    /// `envMap`: a sphere-map picture.
    pub env_map: Option<Arc<Image>>,
    pub bump_map: Option<BumpMap>,
}

impl Default for Texturing {
    fn default() -> Self {
        Texturing {
            texture: None,
            mode: TextureMode::Modulate,
            filter: TextureFilter::Linear,
            wrap: TextureWrap::Repeat,
            perspective_correct: true,
            env_map: None,
            bump_map: None,
        }
    }
}

/// Hill's ray-tracer fields of a material: read and kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayTraceFields {
    pub reflectivity: f32,
    pub transparency: f32,
    pub speed_of_light: f32,
    pub specular_fraction: f32,
    pub surface_roughness: f32,
}

impl Default for RayTraceFields {
    fn default() -> Self {
        RayTraceFields {
            reflectivity: 0.0,
            transparency: 0.0,
            speed_of_light: 1.0,
            specular_fraction: 0.0,
            surface_roughness: 1.0,
        }
    }
}

/// A shape ready to draw: its triangles in object space and the state it was read with.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// What the scene called it (`sphere`, `mesh bunny.obj`), for messages and `probe`.
    pub name: String,
    /// Where it was read (file:line), for messages and `probe`.
    pub origin: String,
    pub mesh: Arc<Mesh>,
    /// The CT when the shape was read.
    pub world_from_object: Mat4,
    pub material: MaterialPair,
    pub texturing: Texturing,
    pub ray_trace: RayTraceFields,
    /// `shadowReceiver` was in effect for this shape.
    pub shadow_receiver: bool,
    /// The infinite `plane`: excluded from automatic framing and from casting.
    pub is_plane: bool,
    /// Hill's `parameters k …` in effect when the shape was read.
    pub parameters: Vec<f32>,
}

impl Shape {
    /// A shape with `mesh` under `world_from_object`, the same material on
    /// both faces, and every other field at its default (no texture, not a
    /// receiver, not a plane): what a program that builds scenes itself
    /// starts from.
    pub fn new(name: &str, mesh: Arc<Mesh>, world_from_object: Mat4, material: Material) -> Shape {
        Shape {
            name: name.into(),
            origin: String::new(),
            mesh,
            world_from_object,
            material: MaterialPair {
                front: material,
                back: material,
            },
            texturing: Texturing::default(),
            ray_trace: RayTraceFields::default(),
            shadow_receiver: false,
            is_plane: false,
            parameters: Vec::new(),
        }
    }
}

/// A whole scene.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    /// A name for outputs and messages (the file's stem).
    pub name: String,
    pub settings: Settings,
    pub camera: CameraSpec,
    pub lights: Vec<Light>,
    pub shapes: Vec<Shape>,
    /// `union`, `intersection`, `difference`: each boolean's tree over
    /// `shapes` (a shape is a leaf of at most one boolean; the others are
    /// drawn as they are).
    pub booleans: Vec<crate::csg::CsgExpr>,
    /// The files the scene read besides its own (meshes, pictures), as
    /// resolved: a command never writes its output over one of them.
    pub files_read: Vec<std::path::PathBuf>,
}

impl Scene {
    /// The axis-aligned box of every vertex of every triangle of every shape
    /// except `plane`, after the CT; None when there is no such vertex.
    pub fn bounding_box(&self) -> Option<(DVec3, DVec3)> {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        let mut any = false;
        for shape in self.shapes.iter().filter(|s| !s.is_plane) {
            let m = shape.world_from_object.as_dmat4();
            let mut used = vec![false; shape.mesh.positions.len()];
            for t in &shape.mesh.triangles {
                for &i in t {
                    used[i as usize] = true;
                }
            }
            for (p, _) in shape.mesh.positions.iter().zip(used).filter(|(_, u)| *u) {
                let w = m * p.as_dvec4();
                if w.w == 0.0 {
                    continue;
                }
                let w = w.truncate() / w.w;
                lo = lo.min(w);
                hi = hi.max(w);
                any = true;
            }
        }
        any.then_some((lo, hi))
    }

    /// The center and radius of the automatic framing: the bounding box's
    /// center and half its diagonal (no vertex: c = 0, r = 1).
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        match self.bounding_box() {
            Some((lo, hi)) => {
                let r = (hi - lo).length() / 2.0;
                ((lo + hi) / 2.0, if r > 0.0 { r } else { 1.0 })
            }
            None => (DVec3::ZERO, 1.0),
        }
    }

    /// The camera for a picture of the given aspect ratio (width / height):
    /// the scene's `camera` statement and moves, or the automatic framing of
    /// scene-format.md when it has none.
    pub fn camera(&self, aspect: f64) -> Camera {
        let spec = &self.camera;
        let mut cam = Camera::default();
        let view_angle = match spec.projection {
            ProjectionSpec::Perspective { view_angle, .. } => view_angle,
            ProjectionSpec::Ortho { .. } => 30.0,
        };
        let mut auto_near_far = None;
        match spec.set {
            Some((eye, look, up)) => cam.set(eye, look, up),
            None => {
                let (c, r) = self.bounding_sphere();
                let dir = DVec3::new(2.3, 1.3, 2.0).normalize();
                let half_v = view_angle.to_radians() / 2.0;
                let half_h = (aspect * half_v.tan()).atan();
                let alpha = half_v.min(half_h);
                let d = r / alpha.sin();
                cam.set(c + d * dir, c, DVec3::Y);
                auto_near_far = Some(((d - 1.1 * r).max(0.001 * d), d + 1.1 * r));
            }
        }
        for m in &spec.moves {
            match *m {
                CameraMove::Slide(du, dv, dn) => cam.slide(du, dv, dn),
                CameraMove::Roll(a) => cam.roll(a),
                CameraMove::Pitch(a) => cam.pitch(a),
                CameraMove::Yaw(a) => cam.yaw(a),
            }
        }
        cam.projection = match spec.projection {
            ProjectionSpec::Perspective {
                view_angle,
                near_far,
            } => {
                let (near, far) = near_far.or(auto_near_far).unwrap_or((0.5, 50.0));
                Projection::Perspective {
                    view_angle,
                    aspect,
                    near,
                    far,
                }
            }
            ProjectionSpec::Ortho {
                left,
                right,
                bottom,
                top,
                near,
                far,
            } => Projection::Ortho {
                left,
                right,
                bottom,
                top,
                near,
                far,
            },
        };
        cam
    }

    pub fn triangle_count(&self) -> usize {
        self.shapes.iter().map(|s| s.mesh.triangle_count()).sum()
    }
}
