//! `probe`: the lighting equation taken apart at one pixel.
//!
//! The frame is drawn by the same pipeline as every other frame; the tile
//! holding the probed pixel also records the fragment that finally won the
//! depth test there (its draw, its mesh triangle, its side). This module
//! then explains that fragment: the triangle's three vertices through the
//! vertex stage again, the perspective-correct weights of the pixel in the
//! triangle, and for the point(s) where the equation was evaluated — the
//! pixel's own point under Phong, the provoking vertex under flat shading,
//! the three vertices under Gouraud — the unit's vectors m, s, v, h, r and
//! every term of the equation per light and per channel.

use std::fmt::Write as _;

use glam::{Mat3, Vec2, Vec3, Vec4};
use tiler_scene::{Material, Mesh, Scene, ShadeModel, Shape, TextureMode};

use crate::csg::SceneCsg;
use crate::draw::Frame;
use crate::lighting::{
    clamp_color, light_terms, point, shade, shade_separate, sum, Gate, LightTerms,
};
use crate::state::{FrameState, LightingState};
use crate::texture::program::FragParts;
use crate::vertex::{transform_vertices, EyeVertex};

/// What the tile stage recorded at the probed pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Captured {
    pub draw: u32,
    pub triangle: u32,
    pub back: bool,
    /// A projected-shadow polygon was drawn over it.
    pub projected_shadow: bool,
    /// For a textured draw, what its fragment program computed there.
    pub texture: Option<FragParts>,
}

/// One light's part of the equation at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct LightReport {
    pub index: usize,
    /// Unit vector to the light.
    pub s: Vec3,
    /// Halfway vector normalize(s + v) (Blinn) and mirror direction
    /// −s + 2(s·m)m (the unit's r).
    pub h: Vec3,
    pub r: Vec3,
    pub lambert: f32,
    /// phong^f as the specular model computes it (0 where s·m ≤ 0).
    pub phong_f: f32,
    pub attenuation: f32,
    pub spot: f32,
    /// `None` without shadows; else the fraction of this light that reaches
    /// the pixel's point (1 lit, 0 in shadow; between with `shadowSoftness`).
    pub visibility: Option<f32>,
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
}

/// The equation at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct LitPoint {
    /// "pixel", "provoking vertex", "vertex 0"…
    pub label: String,
    pub pos_eye: Vec3,
    /// The unit normal used (reversed for a back face under two-sided lighting).
    pub m: Vec3,
    /// The unit vector to the viewer.
    pub v: Vec3,
    pub emission: Vec3,
    /// ambient · globalAmbient.
    pub global_ambient: Vec3,
    pub lights: Vec<LightReport>,
    /// emission + global ambient + Σ lights, unclamped.
    pub sum: Vec3,
    /// The sum clamped to [0, 1] (OpenGL).
    pub clamped: Vec3,
    /// emission + ambient terms + diffuse terms, clamped (OpenGL's primary
    /// color under `GL_SEPARATE_SPECULAR_COLOR`).
    pub primary: Vec3,
    /// The specular terms, clamped (the secondary color).
    pub secondary: Vec3,
}

/// Everything `tiler probe` says about a pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    pub pixel: (u32, u32),
    /// What the frame shows there.
    pub rendered: [u8; 3],
    pub hit: Option<ProbeHit>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ProbeHit {
    pub shape: usize,
    pub shape_name: String,
    pub origin: String,
    pub triangle: u32,
    pub vertices: [u32; 3],
    pub back_face: bool,
    pub shade_model: ShadeModel,
    /// Perspective-correct weights of the pixel's point in the triangle.
    pub weights: [f32; 3],
    pub point_eye: Vec3,
    pub point_world: Vec3,
    pub texcoord: Vec2,
    /// Clamped vertex colors of the face's side (flat and Gouraud).
    pub vertex_colors: [Vec3; 3],
    /// Where the equation was evaluated.
    pub lit: Vec<LitPoint>,
    /// Σ weights · vertex colors (Gouraud), the provoking vertex's color
    /// (flat), or the clamped sum at the pixel (Phong), with each light
    /// gated by its shadow: what the equation predicts for the pixel before
    /// texturing.
    pub predicted: Vec3,
    /// A projected shadow covers the point: every light's diffuse and
    /// specular are removed (their ambient terms stay).
    pub projected_shadow: bool,
    /// For a textured (env-, bump-mapped) shape, what its fragment program
    /// found here: texture coordinates, λ, the texture's color, the primary
    /// and secondary colors it combined, the env map's color and weight.
    pub texture: Option<FragParts>,
    /// The shape is a leaf of a boolean: which, and where in it.
    pub boolean: Option<String>,
}

/// The probe's gate on the equation: each light's visibility at the
/// pixel's point as the frame found it (`None`, without shadows: lit).
struct Found<'a>(&'a [Option<f32>]);

impl Gate for Found<'_> {
    const GATED: bool = true;
    fn gate(&mut self, i: usize, _: Vec3, _: &LightTerms) -> Option<f32> {
        Some(self.0.get(i).copied().flatten().unwrap_or(1.0))
    }
}

fn lit_point(
    label: String,
    lighting: &LightingState,
    material: &Material,
    pos: Vec4,
    m: Vec3,
    visibility: &[Option<f32>],
) -> LitPoint {
    let p = point(pos);
    let v = if lighting.local_viewer {
        (-p).normalize_or_zero()
    } else {
        Vec3::Z
    };
    // The sums the renderer makes: gated where the frame tested shadows.
    let (total, (primary, secondary)) = if visibility.iter().any(Option::is_some) {
        let found = || Found(visibility);
        (
            sum::<false, _>(lighting, material, pos, m, found()).0,
            sum::<true, _>(lighting, material, pos, m, found()),
        )
    } else {
        (
            shade(lighting, material, pos, m),
            shade_separate(lighting, material, pos, m),
        )
    };
    let lights = (lighting.lights.iter().enumerate())
        .map(|(index, light)| {
            let t = light_terms(lighting, light, material, pos, m);
            let vis = visibility.get(index).copied().flatten();
            let k = vis.unwrap_or(1.0);
            LightReport {
                index,
                s: t.s,
                h: (t.s + v).normalize_or_zero(),
                r: -t.s + 2.0 * t.s.dot(m) * m,
                lambert: t.lambert,
                phong_f: t.specular_power,
                attenuation: t.attenuation,
                spot: t.spot,
                visibility: vis,
                ambient: t.ambient,
                diffuse: t.diffuse * k,
                specular: t.specular * k,
            }
        })
        .collect();
    LitPoint {
        label,
        pos_eye: p,
        m,
        v,
        emission: material.emission,
        global_ambient: material.ambient * lighting.global_ambient,
        lights,
        sum: total,
        clamped: clamp_color(total),
        primary: clamp_color(primary),
        secondary: clamp_color(secondary),
    }
}

/// Perspective-correct weights of the image point (x, y) (pixel units,
/// y down) in the triangle with clip-space corners `p`.
fn weights(p: [Vec4; 3], x: f32, y: f32, width: u32, height: u32) -> [f32; 3] {
    let xn = 2.0 * x / width as f32 - 1.0;
    let yn = 1.0 - 2.0 * y / height as f32;
    let m = Mat3::from_cols(
        Vec3::new(p[0].x, p[0].y, p[0].w),
        Vec3::new(p[1].x, p[1].y, p[1].w),
        Vec3::new(p[2].x, p[2].y, p[2].w),
    );
    if m.determinant() == 0.0 {
        return [1.0 / 3.0; 3];
    }
    let b = m.inverse() * Vec3::new(xn, yn, 1.0);
    let s = b.x + b.y + b.z;
    if s == 0.0 {
        return [1.0 / 3.0; 3];
    }
    [b.x / s, b.y / s, b.z / s]
}

/// Explains the fragment captured at `pixel` of `frame` (`size` pixels),
/// with the frame's own state and shadows.
pub fn explain(
    scene: &Scene,
    frame: &Frame,
    (width, height): (u32, u32),
    pixel: (u32, u32),
    c: Captured,
    csg: &SceneCsg,
) -> Option<ProbeHit> {
    let shape = csg.shape(c.draw as usize, scene.shapes.get(c.draw as usize)?);
    let tri = *shape.mesh.triangles.get(c.triangle as usize)?;
    let ev = corners(shape, tri, &frame.state);
    let b = weights(
        [ev[0].pos_clip, ev[1].pos_clip, ev[2].pos_clip],
        pixel.0 as f32 + 0.5,
        pixel.1 as f32 + 0.5,
        width,
        height,
    );
    let mix4 =
        |f: &dyn Fn(&EyeVertex) -> Vec4| f(&ev[0]) * b[0] + f(&ev[1]) * b[1] + f(&ev[2]) * b[2];
    let pos = mix4(&|e| e.pos_eye);
    let normal = mix4(&|e| e.normal_eye.extend(0.0))
        .truncate()
        .normalize_or_zero();
    let texcoord = ev[0].texcoord * b[0] + ev[1].texcoord * b[1] + ev[2].texcoord * b[2];
    let settings = &scene.settings;
    let flip = c.back && settings.two_sided;
    let material = if flip {
        &shape.material.back
    } else {
        &shape.material.front
    };
    let side = |m: Vec3| if flip { -m } else { m };
    let lighting = &frame.state.lighting;
    let shade_model = settings.shade_model;
    // Each light's visibility at the pixel's point gates it everywhere the
    // equation is evaluated for this pixel (per pixel, as the renderer does).
    let point = point(pos);
    let visibility: Vec<Option<f32>> = (0..lighting.lights.len())
        .map(|i| {
            if c.projected_shadow {
                Some(0.0)
            } else {
                frame.shadows.as_ref().map(|f| f.visibility(i, point))
            }
        })
        .collect();
    let vertex_point = |k: usize, label: String| {
        lit_point(
            label,
            lighting,
            material,
            ev[k].pos_eye,
            side(ev[k].normal_eye),
            &visibility,
        )
    };
    let vertex_colors = [0, 1, 2].map(|k| vertex_point(k, String::new()).clamped);
    let per_pixel = shade_model == ShadeModel::Phong || shape.texturing.bump_map.is_some();
    let (lit, predicted) = match shade_model {
        _ if per_pixel => {
            // A bump map perturbs the normal: take the program's.
            let m = c.texture.map_or(normal, |t| t.normal);
            let p = lit_point(
                "pixel".into(),
                lighting,
                material,
                pos,
                side(m),
                &visibility,
            );
            let parts = (p.clamped, p.primary, p.secondary);
            (vec![p], parts)
        }
        ShadeModel::Flat => {
            let p = vertex_point(2, "provoking vertex (the last)".into());
            let parts = (p.clamped, p.primary, p.secondary);
            (vec![p], parts)
        }
        _ => gouraud_points(b, vertex_point),
    };
    Some(ProbeHit {
        shape: c.draw as usize,
        shape_name: shape.name.clone(),
        origin: shape.origin.clone(),
        triangle: c.triangle,
        vertices: tri,
        back_face: c.back,
        shade_model,
        weights: b,
        point_eye: point,
        point_world: world_point(shape, tri, b),
        texcoord,
        vertex_colors,
        lit,
        predicted: textured_prediction(&c.texture, per_pixel, predicted),
        projected_shadow: c.projected_shadow,
        texture: c.texture,
        boolean: boolean_text(scene, c.draw as usize),
    })
}

/// The three corners of mesh triangle `tri` of `shape` through the vertex
/// stage again, unlit.
fn corners(shape: &Shape, tri: [u32; 3], frame: &FrameState) -> Vec<EyeVertex> {
    let eye_from_object =
        (frame.eye_from_world.as_dmat4() * shape.world_from_object.as_dmat4()).as_mat4();
    let mesh = &shape.mesh;
    let corners = Mesh {
        positions: tri.iter().map(|&i| mesh.positions[i as usize]).collect(),
        normals: tri.iter().map(|&i| mesh.normals[i as usize]).collect(),
        texcoords: tri.iter().map(|&i| mesh.texcoords[i as usize]).collect(),
        triangles: vec![[0, 1, 2]],
    };
    transform_vertices(&corners, eye_from_object, frame.clip_from_eye, None)
}

/// Under Gouraud: the equation at each vertex, and the (full, primary,
/// secondary) colors mixed with the pixel's weights `b`.
fn gouraud_points(
    b: [f32; 3],
    vertex_point: impl Fn(usize, String) -> LitPoint,
) -> (Vec<LitPoint>, (Vec3, Vec3, Vec3)) {
    let pts: Vec<LitPoint> = (0..3)
        .map(|k| vertex_point(k, format!("vertex {k}")))
        .collect();
    let mix =
        |f: &dyn Fn(&LitPoint) -> Vec3| f(&pts[0]) * b[0] + f(&pts[1]) * b[1] + f(&pts[2]) * b[2];
    let parts = (
        mix(&|p| p.clamped),
        mix(&|p| p.primary),
        mix(&|p| p.secondary),
    );
    (pts, parts)
}

/// Which boolean shape `i` is a leaf of, and where in it: "of `difference(cube
/// (f:2), sphere (f:3))`: the right operand of `difference` (f:1),
/// subtracted: seen from inside, its normal reversed".
fn boolean_text(scene: &Scene, i: usize) -> Option<String> {
    let e = scene.booleans.iter().find(|e| e.leaves().contains(&i))?;
    let name = |s: usize| {
        scene
            .shapes
            .get(s)
            .map_or_else(String::new, |sh| format!("{} ({})", sh.name, sh.origin))
    };
    let place = e.describe_leaf(i)?;
    let subtracted = e.polarities().iter().any(|&(s, neg)| s == i && neg);
    Some(format!(
        "of `{}`: {place}{}",
        e.to_text(&name),
        if subtracted {
            ", subtracted: seen from inside, its normal reversed"
        } else {
            ""
        }
    ))
}

/// With a texture: the fragment program's texture color combined with the
/// (full, primary, secondary) colors as its mode says (modulate:
/// texture·primary + secondary), clamped, then the env map.
fn textured_prediction(
    texture: &Option<FragParts>,
    per_pixel: bool,
    (full, primary, secondary): (Vec3, Vec3, Vec3),
) -> Vec3 {
    let Some(t) = texture else {
        return full;
    };
    let separate = per_pixel || (t.texel.is_some() && t.mode == TextureMode::Modulate);
    let (p, s) = if separate {
        (primary, secondary)
    } else {
        (full, Vec3::ZERO)
    };
    let col = match t.texel {
        None => p + s,
        Some(tc) => match t.mode {
            TextureMode::Modulate => tc * p + s,
            TextureMode::Replace => tc,
        },
    };
    let col = clamp_color(col);
    match t.env {
        Some((_, e, k)) => col.lerp(e, k),
        None => col,
    }
}

/// The world point at weights `b` of mesh triangle `tri` of `shape`.
fn world_point(shape: &Shape, tri: [u32; 3], b: [f32; 3]) -> Vec3 {
    let world = shape.world_from_object.as_dmat4()
        * ((shape.mesh.positions[tri[0] as usize] * b[0]
            + shape.mesh.positions[tri[1] as usize] * b[1]
            + shape.mesh.positions[tri[2] as usize] * b[2])
            .as_dvec4());
    if world.w != 0.0 {
        (world.truncate() / world.w).as_vec3()
    } else {
        world.truncate().as_vec3()
    }
}

/// The equation's terms at one point, as `to_text` prints them.
fn write_lit_point(o: &mut String, p: &LitPoint) {
    let _ = writeln!(
        o,
        "at the {}: position {}  m {}  v {}",
        p.label,
        v3(p.pos_eye),
        v3(p.m),
        v3(p.v)
    );
    let _ = writeln!(o, "  emission            {}", v3(p.emission));
    let _ = writeln!(o, "  ambient·global      {}", v3(p.global_ambient));
    for l in &p.lights {
        let _ = writeln!(
            o,
            "  light {}: s {}  h {}  r {}",
            l.index,
            v3(l.s),
            v3(l.h),
            v3(l.r)
        );
        let shadow = match l.visibility {
            None => "no shadows".to_string(),
            Some(v) if v >= 1.0 => "lit (shadow test passed)".to_string(),
            Some(v) if v <= 0.0 => "in shadow: diffuse and specular removed".to_string(),
            Some(v) => format!("{:.0}% lit (percentage-closer filtering)", v * 100.0),
        };
        let _ = writeln!(
            o,
            "    lambert {:.4}  phong^f {:.4}  attenuation {:.4}  spot {:.4}  ({shadow})",
            l.lambert, l.phong_f, l.attenuation, l.spot
        );
        let _ = writeln!(o, "    ambient  {}", v3(l.ambient));
        let _ = writeln!(o, "    diffuse  {}", v3(l.diffuse));
        let _ = writeln!(o, "    specular {}", v3(l.specular));
    }
    let _ = writeln!(o, "  sum {}  clamped {}", v3(p.sum), v3(p.clamped));
}

fn to8(c: f32) -> u8 {
    crate::framebuffer::to_unorm8(c)
}

fn v3(v: Vec3) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

fn tex_json(t: &Option<FragParts>) -> String {
    let Some(t) = t else {
        return "null".into();
    };
    let texel = t.texel.map_or("null".into(), j3);
    let env = t.env.map_or("null".into(), |(st, e, k)| {
        format!(
            "{{\"st\":[{},{}],\"color\":{},\"k\":{}}}",
            jf(st.x),
            jf(st.y),
            j3(e),
            jf(k)
        )
    });
    let mode = match t.mode {
        TextureMode::Modulate => "modulate",
        TextureMode::Replace => "replace",
    };
    format!(
        "{{\"st\":[{},{}],\"lambda\":{},\"texel\":{texel},\"mode\":\"{mode}\",\
         \"primary\":{},\"secondary\":{},\"env\":{env},\"color\":{}}}",
        jf(t.st.x),
        jf(t.st.y),
        jf(t.lambda),
        j3(t.primary),
        j3(t.secondary),
        j3(t.color)
    )
}

/// A JSON number (null when not finite).
fn jf(x: f32) -> String {
    if x.is_finite() {
        x.to_string()
    } else {
        "null".into()
    }
}

fn j3(v: Vec3) -> String {
    format!("[{},{},{}]", jf(v.x), jf(v.y), jf(v.z))
}

fn jstr(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

impl Probe {
    /// The report as text, one fact a line.
    pub fn to_text(&self) -> String {
        let mut o = String::new();
        let (x, y) = self.pixel;
        let r = self.rendered;
        let _ = writeln!(
            o,
            "pixel {x},{y}: rendered rgb ({}, {}, {})",
            r[0], r[1], r[2]
        );
        let Some(h) = &self.hit else {
            let _ = writeln!(o, "background: no surface is seen through this pixel");
            return o;
        };
        let _ = writeln!(
            o,
            "shape {} `{}` ({}), triangle {} (vertices {:?}), {} face",
            h.shape,
            h.shape_name,
            h.origin,
            h.triangle,
            h.vertices,
            if h.back_face { "back" } else { "front" }
        );
        if let Some(b) = &h.boolean {
            let _ = writeln!(o, "a leaf of a boolean, {b}");
        }
        let _ = writeln!(
            o,
            "point: eye {}  world {}  texture (s, t) = ({:.4}, {:.4})",
            v3(h.point_eye),
            v3(h.point_world),
            h.texcoord.x,
            h.texcoord.y
        );
        let _ = writeln!(
            o,
            "shading {:?}; weights of the pixel in the triangle {:.4} {:.4} {:.4}",
            h.shade_model, h.weights[0], h.weights[1], h.weights[2]
        );
        if h.shade_model != ShadeModel::Phong {
            for (k, c) in h.vertex_colors.iter().enumerate() {
                let _ = writeln!(o, "  vertex {k} color {}", v3(*c));
            }
        }
        for p in &h.lit {
            write_lit_point(&mut o, p);
        }
        if h.projected_shadow {
            let _ = writeln!(
                o,
                "in a projected shadow: drawn again with ambient light only"
            );
        }
        if let Some(t) = &h.texture {
            let _ = writeln!(
                o,
                "fragment program: primary {}  secondary {}",
                v3(t.primary),
                v3(t.secondary)
            );
            if let Some(tc) = t.texel {
                let how = match t.mode {
                    TextureMode::Modulate => "modulate: texture·primary + secondary",
                    TextureMode::Replace => "replace: the texture alone",
                };
                let _ = writeln!(
                    o,
                    "texture at (s, t) = ({:.4}, {:.4}), λ {:.3}: {}  ({how})",
                    t.st.x,
                    t.st.y,
                    t.lambda,
                    v3(tc)
                );
            }
            if let Some((st, e, k)) = t.env {
                let _ = writeln!(
                    o,
                    "env map at ({:.4}, {:.4}): {}, blended with weight {k:.3}: \
                     (1 − k)·color + k·env",
                    st.x,
                    st.y,
                    v3(e)
                );
            }
        }
        let p = h.predicted;
        let _ = writeln!(
            o,
            "predicted by the equation {} = 8 bits ({}, {}, {}); rendered ({}, {}, {})",
            v3(p),
            to8(p.x),
            to8(p.y),
            to8(p.z),
            r[0],
            r[1],
            r[2]
        );
        o
    }

    /// The report as one JSON object.
    pub fn to_json(&self) -> String {
        let mut o = String::new();
        let r = self.rendered;
        let _ = write!(
            o,
            "{{\"pixel\":[{},{}],\"rendered\":[{},{},{}],\"hit\":",
            self.pixel.0, self.pixel.1, r[0], r[1], r[2]
        );
        match &self.hit {
            None => o.push_str("null"),
            Some(h) => hit_json(&mut o, h),
        }
        o.push('}');
        o
    }
}

/// `h` as a JSON object, its points' equations in `lit`.
fn hit_json(o: &mut String, h: &ProbeHit) {
    let [a, b, c] = h.vertices;
    let [w0, w1, w2] = h.weights.map(jf);
    let [c0, c1, c2] = h.vertex_colors.map(j3);
    let shading = jstr(&format!("{:?}", h.shade_model).to_lowercase());
    let boolean = h
        .boolean
        .as_deref()
        .map_or_else(|| "null".to_string(), jstr);
    let _ = write!(
        o,
        "{{\"shape\":{},\"shape_name\":{},\"origin\":{},\"triangle\":{},",
        h.shape,
        jstr(&h.shape_name),
        jstr(&h.origin),
        h.triangle
    );
    let _ = write!(
        o,
        "\"vertices\":[{a},{b},{c}],\"back_face\":{},\"shading\":{shading},",
        h.back_face
    );
    let _ = write!(
        o,
        "\"weights\":[{w0},{w1},{w2}],\"point_eye\":{},\"point_world\":{},",
        j3(h.point_eye),
        j3(h.point_world)
    );
    let _ = write!(
        o,
        "\"texcoord\":[{},{}],\"vertex_colors\":[{c0},{c1},{c2}],\"predicted\":{},",
        jf(h.texcoord.x),
        jf(h.texcoord.y),
        j3(h.predicted)
    );
    let _ = write!(
        o,
        "\"projected_shadow\":{},\"texture\":{},\"boolean\":{boolean},\"lit\":[",
        h.projected_shadow,
        tex_json(&h.texture)
    );
    for (i, p) in h.lit.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        lit_json(o, p);
    }
    o.push_str("]}");
}

/// The equation at one point as a JSON object.
fn lit_json(o: &mut String, p: &LitPoint) {
    let _ = write!(
        o,
        "{{\"at\":{},\"position\":{},\"m\":{},\"v\":{},\"emission\":{},",
        jstr(&p.label),
        j3(p.pos_eye),
        j3(p.m),
        j3(p.v),
        j3(p.emission)
    );
    let _ = write!(
        o,
        "\"global_ambient\":{},\"sum\":{},\"clamped\":{},\"lights\":[",
        j3(p.global_ambient),
        j3(p.sum),
        j3(p.clamped)
    );
    for (k, l) in p.lights.iter().enumerate() {
        if k > 0 {
            o.push(',');
        }
        let shadow = match l.visibility {
            None => "null".to_string(),
            Some(v) => jf(v),
        };
        let _ = write!(
            o,
            "{{\"light\":{},\"s\":{},\"h\":{},\"r\":{},\"lambert\":{},\"phong_f\":{},",
            l.index,
            j3(l.s),
            j3(l.h),
            j3(l.r),
            jf(l.lambert),
            jf(l.phong_f)
        );
        let _ = write!(
            o,
            "\"attenuation\":{},\"spot\":{},\"visibility\":{shadow},\"ambient\":{},",
            jf(l.attenuation),
            jf(l.spot),
            j3(l.ambient)
        );
        let _ = write!(
            o,
            "\"diffuse\":{},\"specular\":{}}}",
            j3(l.diffuse),
            j3(l.specular)
        );
    }
    o.push_str("]}");
}
