//! Projected shadows, the unit's "shadows as texture" (§4.4.1), as
//! scene-format.md's "Shadows" section defines them.
//!
//! For every receiver and every light, every shape that is neither a
//! receiver nor a `plane` casts: each of its triangles (world coordinates)
//! is clipped to the part strictly on the light's side of the receiver's
//! plane (and, for a point light, on the plane's side of the light's
//! parallel plane, so that no vertex projects through the light: faces that
//! cross the light's plane give no garbage), then each vertex is projected
//! onto the plane,
//!
//! * point light S:  V' = S + (V − S)·(n·(A − S))/(n·(V − S)),
//! * directional d:  V' = V − d·(n·(V − A))/(n·d),
//!
//! and the polygons are kept in the receiver's object space with the
//! receiver's normal and its texture coordinates continued affinely, so
//! that they are drawn like the receiver itself (its material, texture and
//! CT). Built once per scene, in f64, in glref's order; those of a light
//! that moves with the camera (`cameraLight`) once per camera, from the
//! light's world place for that camera ([`ReceiverParts`]).

use std::collections::HashMap;
use std::sync::Arc;

use glam::{DMat4, DVec2, DVec3, Vec2, Vec3};
use tiler_scene::{Mesh, Scene, Shape};

use super::LightPlace;

/// The plane of a receiver.
#[derive(Clone, Copy, Debug)]
pub struct ReceiverPlane {
    /// A world point of the plane and its unit world normal.
    pub a: DVec3,
    pub n: DVec3,
    /// Object space: a point, two edges spanning the plane, the unit normal.
    lo: DVec3,
    e1: DVec3,
    e2: DVec3,
    ln: DVec3,
    /// (s, t) = st0 + M·(a, b) for the object point lo + a·e1 + b·e2.
    st0: DVec2,
    m: [[f64; 2]; 2],
    object_from_world: DMat4,
}

/// The plane of the receiver's first non-degenerate triangle (`plane`:
/// z = 0 with the square's texture coordinates). None when there is none
/// or the CT is singular.
pub fn receiver_plane(shape: &Shape) -> Option<ReceiverPlane> {
    let world_from_object = shape.world_from_object.as_dmat4();
    if world_from_object.determinant() == 0.0 {
        return None;
    }
    let object_from_world = world_from_object.inverse();
    let (p, t) = if shape.is_plane {
        (
            [
                DVec3::new(-1.0, -1.0, 0.0),
                DVec3::new(1.0, -1.0, 0.0),
                DVec3::new(-1.0, 1.0, 0.0),
            ],
            [DVec2::ZERO, DVec2::X, DVec2::Y],
        )
    } else {
        let mesh = &shape.mesh;
        mesh.triangles.iter().find_map(|tri| {
            let p = tri.map(|i| mesh.positions[i as usize].truncate().as_dvec3());
            let t = tri.map(|i| mesh.texcoords[i as usize].as_dvec2());
            ((p[1] - p[0]).cross(p[2] - p[0]).length() > 1e-12).then_some((p, t))
        })?
    };
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let ln = e1.cross(e2).try_normalize()?;
    let a = world_from_object.transform_point3(p[0]);
    let n = object_from_world
        .transpose()
        .transform_vector3(ln)
        .try_normalize()?;
    Some(ReceiverPlane {
        a,
        n,
        lo: p[0],
        e1,
        e2,
        ln,
        st0: t[0],
        m: [
            [t[1].x - t[0].x, t[2].x - t[0].x],
            [t[1].y - t[0].y, t[2].y - t[0].y],
        ],
        object_from_world,
    })
}

impl ReceiverPlane {
    /// The texture coordinates of an object-space point of the plane.
    fn st(&self, x: DVec3) -> Vec2 {
        let d = x - self.lo;
        let (g11, g12, g22) = (
            self.e1.dot(self.e1),
            self.e1.dot(self.e2),
            self.e2.dot(self.e2),
        );
        let (r1, r2) = (d.dot(self.e1), d.dot(self.e2));
        let det = g11 * g22 - g12 * g12;
        let a = (r1 * g22 - r2 * g12) / det;
        let b = (r2 * g11 - r1 * g12) / det;
        Vec2::new(
            (self.st0.x + self.m[0][0] * a + self.m[0][1] * b) as f32,
            (self.st0.y + self.m[1][0] * a + self.m[1][1] * b) as f32,
        )
    }
}

/// A convex polygon of world points (a triangle clipped twice has at most 5).
type Poly = Vec<DVec3>;

/// Clips a convex polygon to the half-space n·x ≥ d.
pub fn clip_half_space(poly: &[DVec3], n: DVec3, d: f64) -> Poly {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (da, db) = (n.dot(a) - d, n.dot(b) - d);
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

/// How one light projects onto one plane.
#[derive(Clone, Copy, Debug)]
pub enum Projector {
    /// From the point S.
    Point(DVec3),
    /// Along the unit direction d (towards the light).
    Directional(DVec3),
}

impl Projector {
    /// The unit's V' = S + (V − S)·(n·(A − S))/(n·(V − S)); directional:
    /// V' = V − d·(n·(V − A))/(n·d).
    pub fn project(&self, v: DVec3, a: DVec3, n: DVec3) -> DVec3 {
        match *self {
            Projector::Point(s) => s + (v - s) * (n.dot(a - s) / n.dot(v - s)),
            Projector::Directional(d) => v - d * (n.dot(v - a) / n.dot(d)),
        }
    }
}

/// What every light's polygons on one receiver share.
struct Casting<'a> {
    scene: &'a Scene,
    plane: ReceiverPlane,
    eps: f64,
    /// A boolean casts as its leaves that are not subtracted (docs/csg.md).
    subtracted: Vec<bool>,
}

impl<'a> Casting<'a> {
    /// None when the receiver has no plane.
    fn new(scene: &'a Scene, receiver: &Shape) -> Option<Casting<'a>> {
        let plane = receiver_plane(receiver)?;
        let (_, radius) = scene.bounding_sphere();
        Some(Casting {
            scene,
            plane,
            eps: 1e-5 * (2.0 * radius + 1e-9),
            subtracted: crate::csg::subtracted(scene),
        })
    }

    /// Appends the polygons of every caster from the light at `place` to
    /// `mesh`.
    fn cast(&self, place: LightPlace, mesh: &mut Mesh) {
        let (scene, plane, eps) = (self.scene, &self.plane, self.eps);
        let ln = plane.ln.as_vec3();
        let mut n = plane.n;
        let p = place.position;
        let projector = if p.w == 0.0 {
            let Some(d) = p.truncate().try_normalize() else {
                return;
            };
            if n.dot(d) < 0.0 {
                n = -n;
            }
            if n.dot(d) < 1e-6 {
                return; // grazing the plane
            }
            Projector::Directional(d)
        } else {
            let s = p.truncate() / p.w;
            if n.dot(s - plane.a) < 0.0 {
                n = -n;
            }
            if n.dot(s - plane.a) < eps * 10.0 {
                return; // the light on the plane
            }
            Projector::Point(s)
        };
        let d_a = n.dot(plane.a);
        let mut shared: HashMap<[u32; 5], u32> = HashMap::new();
        for (_, caster) in scene
            .shapes
            .iter()
            .enumerate()
            .filter(|(i, s)| !s.shadow_receiver && !s.is_plane && !self.subtracted[*i])
        {
            let m = caster.world_from_object.as_dmat4();
            let cm = &caster.mesh;
            for tri in &cm.triangles {
                let world: Poly = tri
                    .iter()
                    .map(|&i| {
                        let q = m * cm.positions[i as usize].as_dvec4();
                        q.truncate() / q.w
                    })
                    .collect();
                if world.iter().any(|v| !v.is_finite()) {
                    continue;
                }
                // The part on the light's side of the receiver ...
                let mut poly = clip_half_space(&world, n, d_a + eps);
                // ... and, for a point light, on the plane's side of the light.
                if let Projector::Point(s) = projector {
                    if poly.len() >= 3 {
                        poly = clip_half_space(&poly, -n, -n.dot(s) + eps);
                    }
                }
                if poly.len() < 3 {
                    continue;
                }
                let local: Vec<DVec3> = poly
                    .iter()
                    .map(|&v| {
                        plane
                            .object_from_world
                            .transform_point3(projector.project(v, plane.a, n))
                    })
                    .collect();
                if local.iter().any(|v| !v.is_finite()) {
                    continue;
                }
                // Oriented like the receiver's front face.
                let k = local.len();
                let flip = (local[1] - local[0])
                    .cross(local[k - 1] - local[0])
                    .dot(plane.ln)
                    < 0.0;
                for j in 1..k - 1 {
                    let ids = if flip { [0, j + 1, j] } else { [0, j, j + 1] };
                    let tri = ids.map(|id| {
                        let x = local[id];
                        let (pos, st) = (x.as_vec3(), plane.st(x));
                        // One vertex for every corner of the same bits (the
                        // casters' shared corners): the vertex stage then
                        // transforms and lights each once, and gives each
                        // corner what it gave it before.
                        let key = [pos.x, pos.y, pos.z, st.x, st.y].map(f32::to_bits);
                        *shared
                            .entry(key)
                            .or_insert_with(|| mesh.push_vertex(pos, ln, st))
                    });
                    mesh.triangles.push(tri);
                }
            }
        }
    }
}

/// The shadow polygons of every caster on one receiver, in the receiver's
/// object space, as a mesh drawn with the receiver's state: those of each
/// light at its world place in `places` (one per light of the scene, in
/// the scene's order; None: that light casts nothing). None when the
/// receiver has no plane.
pub fn shadow_mesh(scene: &Scene, receiver: &Shape, places: &[Option<LightPlace>]) -> Option<Mesh> {
    let casting = Casting::new(scene, receiver)?;
    let mut mesh = Mesh::default();
    for place in places.iter().flatten() {
        casting.cast(*place, &mut mesh);
    }
    Some(mesh)
}

/// Appends `part` (polygons of [`Casting::cast`], corners of the same
/// bits sharing one vertex) to `mesh`.
fn append(mesh: &mut Mesh, part: &Mesh) {
    let base = mesh.positions.len() as u32;
    mesh.positions.extend_from_slice(&part.positions);
    mesh.normals.extend_from_slice(&part.normals);
    mesh.texcoords.extend_from_slice(&part.texcoords);
    mesh.triangles
        .extend(part.triangles.iter().map(|t| t.map(|i| i + base)));
}

/// One receiver's shadow polygons, ready to draw: the receiver's own state
/// (material, texture, CT) with the polygons as its mesh.
#[derive(Clone, Debug)]
pub struct ProjectedShadow {
    /// The receiver's index in `scene.shapes`.
    pub receiver: usize,
    /// The receiver's stencil value (1, 2, … in scene order).
    pub id: u32,
    pub shape: Shape,
}

/// Every receiver's shadow polygons (receivers with no plane or no
/// shadow are left out), from the lights fixed in the world (a light that
/// moves with the camera is cast per camera: [`ReceiverParts`]).
pub fn build(scene: &Scene) -> Vec<ProjectedShadow> {
    let places: Vec<Option<LightPlace>> = scene.lights.iter().map(LightPlace::fixed).collect();
    let ids = receiver_ids(scene);
    scene
        .shapes
        .iter()
        .enumerate()
        .filter(|(_, s)| s.shadow_receiver)
        .filter_map(|(i, s)| {
            let mesh = shadow_mesh(scene, s, &places)?;
            (!mesh.triangles.is_empty()).then(|| ProjectedShadow {
                receiver: i,
                id: ids[i],
                shape: Shape {
                    mesh: Arc::new(mesh),
                    is_plane: false,
                    ..s.clone()
                },
            })
        })
        .collect()
}

/// One receiver of a scene with a light that moves with the camera: the
/// polygons of each light fixed in the world, made once; those of the
/// others are cast for each camera ([`ReceiverParts::for_places`]).
#[derive(Clone, Debug)]
pub struct ReceiverParts {
    /// The receiver's index in `scene.shapes`.
    pub receiver: usize,
    /// The receiver's stencil value.
    pub id: u32,
    /// Per light of the scene: its polygons, or None for a light that
    /// moves with the camera.
    pub lights: Vec<Option<Mesh>>,
}

impl ReceiverParts {
    /// Every receiver's fixed parts (receivers with no plane are left out).
    pub fn build(scene: &Scene) -> Vec<ReceiverParts> {
        let ids = receiver_ids(scene);
        scene
            .shapes
            .iter()
            .enumerate()
            .filter(|(_, s)| s.shadow_receiver)
            .filter_map(|(i, s)| {
                let casting = Casting::new(scene, s)?;
                let lights = scene
                    .lights
                    .iter()
                    .map(|l| {
                        LightPlace::fixed(l).map(|place| {
                            let mut mesh = Mesh::default();
                            casting.cast(place, &mut mesh);
                            mesh
                        })
                    })
                    .collect();
                Some(ReceiverParts {
                    receiver: i,
                    id: ids[i],
                    lights,
                })
            })
            .collect()
    }

    /// The receiver's polygons with the lights that move with the camera at
    /// their world `places` for one camera (one per light; None for the
    /// lights fixed in the world), every light's in the scene's order, as
    /// [`build`] makes them. None when there are none.
    pub fn for_places(
        &self,
        scene: &Scene,
        places: &[Option<LightPlace>],
    ) -> Option<ProjectedShadow> {
        let receiver = scene.shapes.get(self.receiver)?;
        let casting = Casting::new(scene, receiver)?;
        let mut mesh = Mesh::default();
        for (part, place) in self.lights.iter().zip(places) {
            match (part, place) {
                (Some(part), _) => append(&mut mesh, part),
                (None, Some(place)) => casting.cast(*place, &mut mesh),
                (None, None) => {}
            }
        }
        (!mesh.triangles.is_empty()).then(|| ProjectedShadow {
            receiver: self.receiver,
            id: self.id,
            shape: Shape {
                mesh: Arc::new(mesh),
                is_plane: false,
                ..receiver.clone()
            },
        })
    }
}

/// The stencil value each shape writes where it is the visible surface:
/// receivers 1, 2, … in scene order, every other shape 0 (glref's).
pub fn receiver_ids(scene: &Scene) -> Vec<u32> {
    let mut next = 0;
    scene
        .shapes
        .iter()
        .map(|s| {
            if s.shadow_receiver {
                next += 1;
                next
            } else {
                0
            }
        })
        .collect()
}

/// The receiver's world normal (for tests and `probe`).
pub fn receiver_normal(shape: &Shape) -> Option<Vec3> {
    receiver_plane(shape).map(|p| p.n.as_vec3())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_projection_lands_on_the_plane_on_the_ray() {
        let s = DVec3::new(1.0, 5.0, 2.0);
        let (a, n) = (DVec3::ZERO, DVec3::Y);
        let v = DVec3::new(0.5, 1.0, 0.0);
        let p = Projector::Point(s).project(v, a, n);
        assert!(p.y.abs() < 1e-12);
        // V' − S is parallel to V − S.
        assert!((p - s).cross(v - s).length() < 1e-9);
        // The unit's formula, written out.
        let t = n.dot(a - s) / n.dot(v - s);
        assert!((p - (s + (v - s) * t)).length() < 1e-12);
    }

    #[test]
    fn directional_projection_follows_the_direction() {
        let d = DVec3::new(1.0, 2.0, 0.0).normalize();
        let v = DVec3::new(0.0, 2.0, 1.0);
        let p = Projector::Directional(d).project(v, DVec3::ZERO, DVec3::Y);
        assert!(p.y.abs() < 1e-12);
        assert!((v - p).cross(d).length() < 1e-12);
        assert!((p - DVec3::new(-1.0, 0.0, 1.0)).length() < 1e-12);
    }

    #[test]
    fn a_face_crossing_the_plane_keeps_only_the_part_above_it() {
        let tri = [
            DVec3::new(0.0, -1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
        ];
        let p = clip_half_space(&tri, DVec3::Y, 0.0);
        assert_eq!(p.len(), 4);
        assert!(p.iter().all(|v| v.y >= -1e-12));
        assert!(clip_half_space(&tri, DVec3::Y, 2.0).is_empty());
    }
}
