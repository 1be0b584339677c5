//! Lighting state (Mesa's `main/light.c`): `glShadeModel`, `glLight`,
//! `glLightModel`, `glMaterial`, `glColorMaterial`. Light positions and spot directions are
//! carried to eye space at the call, through the modelview in effect.

use glam::{DVec4, Vec3, Vec4};
use tiler_scene::{Material, MaterialPair};

use crate::{
    Face, Gl, GlError, Light, LightModelParam, LightParam, MaterialParam, ShadeModel, MAX_LIGHTS,
};

/// One GL light's state, position and spot direction already in eye space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LightState {
    pub(crate) enabled: bool,
    pub(crate) light: tiler_scene::Light,
}

impl LightState {
    pub(crate) fn default_for(i: u32) -> LightState {
        let white = if i == 0 { Vec3::ONE } else { Vec3::ZERO };
        LightState {
            enabled: false,
            light: tiler_scene::Light {
                position: Vec4::new(0.0, 0.0, 1.0, 0.0),
                ambient: Vec3::ZERO,
                diffuse: white,
                specular: white,
                spot_direction: Vec3::new(0.0, 0.0, -1.0),
                spot_cutoff: 180.0,
                spot_exponent: 0.0,
                attenuation: [1.0, 0.0, 0.0],
                moves_with_camera: true,
            },
        }
    }
}

/// OpenGL's default material: ambient 0.2, diffuse 0.8, specular and
/// emission black, shininess 0.
fn gl_default_material() -> Material {
    Material {
        ambient: Vec3::splat(0.2),
        diffuse: Vec3::splat(0.8),
        specular: Vec3::ZERO,
        emission: Vec3::ZERO,
        shininess: 0.0,
    }
}

/// The lighting state (Mesa's `gl_light_attrib`): `GL_LIGHTING`, the
/// lights, the light model, the current material and the shade model.
pub(crate) struct LightingState {
    /// `GL_LIGHTING`.
    pub(crate) enabled: bool,
    pub(crate) lights: Vec<LightState>,
    pub(crate) global_ambient: Vec3,
    pub(crate) local_viewer: bool,
    pub(crate) two_side: bool,
    pub(crate) material: MaterialPair,
    pub(crate) shade_model: ShadeModel,
    /// `GL_COLOR_MATERIAL` and `glColorMaterial`'s face and mode.
    pub(crate) color_material: bool,
    color_material_face: Face,
    color_material_mode: MaterialParam,
    /// `glColor` changed between the vertices of the primitive being
    /// specified while `GL_COLOR_MATERIAL` was on.
    pub(crate) color_material_varies: bool,
}

impl LightingState {
    /// GL's initial state: lighting off, light 0 white, ambient 0.2.
    pub(crate) fn new() -> LightingState {
        LightingState {
            enabled: false,
            lights: (0..MAX_LIGHTS).map(LightState::default_for).collect(),
            global_ambient: Vec3::splat(0.2),
            local_viewer: false,
            two_side: false,
            material: MaterialPair {
                front: gl_default_material(),
                back: gl_default_material(),
            },
            shade_model: ShadeModel::Smooth,
            color_material: false,
            color_material_face: Face::FrontAndBack,
            color_material_mode: MaterialParam::AmbientAndDiffuse,
            color_material_varies: false,
        }
    }

    /// Under `GL_COLOR_MATERIAL`: `color` into the material components
    /// `glColorMaterial` names.
    pub(crate) fn apply_color_material(&mut self, c: Vec3) {
        let mode = self.color_material_mode;
        let set = |m: &mut Material| match mode {
            MaterialParam::Ambient => m.ambient = c,
            MaterialParam::Diffuse => m.diffuse = c,
            MaterialParam::Specular => m.specular = c,
            MaterialParam::Emission => m.emission = c,
            MaterialParam::AmbientAndDiffuse => {
                m.ambient = c;
                m.diffuse = c;
            }
            MaterialParam::Shininess => {}
        };
        match self.color_material_face {
            Face::Front => set(&mut self.material.front),
            Face::Back => set(&mut self.material.back),
            Face::FrontAndBack => {
                set(&mut self.material.front);
                set(&mut self.material.back);
            }
        }
    }
}

impl Gl {
    /// `glColorMaterial(face, mode)`: which material components follow
    /// `glColor` while `GL_COLOR_MATERIAL` is enabled (`GL_AMBIENT`,
    /// `GL_DIFFUSE`, `GL_SPECULAR`, `GL_EMISSION` or
    /// `GL_AMBIENT_AND_DIFFUSE`, the initial one, of `GL_FRONT_AND_BACK`).
    pub fn color_material(&mut self, face: Face, mode: MaterialParam) {
        if self.in_begin() {
            return;
        }
        if mode == MaterialParam::Shininess {
            self.record(GlError::InvalidEnum);
            return;
        }
        self.light.color_material_face = face;
        self.light.color_material_mode = mode;
        if self.light.color_material {
            self.light.apply_color_material(self.immediate.color);
        }
    }
}

impl Gl {
    /// `glShadeModel`.
    pub fn shade_model(&mut self, model: ShadeModel) {
        if !self.in_begin() {
            self.light.shade_model = model;
        }
    }

    /// `glLightfv`. Colors take 4 numbers (alpha ignored), the position 4,
    /// the spot direction 3, the scalars 1.
    pub fn light_fv(&mut self, light: Light, pname: LightParam, params: &[f32]) {
        if self.in_begin() {
            return;
        }
        let need = match pname {
            LightParam::Ambient
            | LightParam::Diffuse
            | LightParam::Specular
            | LightParam::Position => 4,
            LightParam::SpotDirection => 3,
            _ => 1,
        };
        let Some(i) = (light.0 < MAX_LIGHTS).then_some(light.0 as usize) else {
            self.record(GlError::InvalidEnum);
            return;
        };
        if params.len() < need || !params[..need].iter().all(|x| x.is_finite()) {
            self.record(GlError::InvalidValue);
            return;
        }
        let p = params;
        let mv = self.modelview_matrix();
        let color = Vec3::new(p[0], p[1.min(need - 1)], p[2.min(need - 1)]);
        let value = p[0];
        let bad = match pname {
            LightParam::SpotExponent => !(0.0..=128.0).contains(&value),
            LightParam::SpotCutoff => !((0.0..=90.0).contains(&value) || value == 180.0),
            LightParam::ConstantAttenuation
            | LightParam::LinearAttenuation
            | LightParam::QuadraticAttenuation => value < 0.0,
            _ => false,
        };
        if bad {
            self.record(GlError::InvalidValue);
            return;
        }
        let l = &mut self.light.lights[i].light;
        match pname {
            LightParam::Ambient => l.ambient = color,
            LightParam::Diffuse => l.diffuse = color,
            LightParam::Specular => l.specular = color,
            LightParam::Position => {
                let pos = DVec4::new(p[0].into(), p[1].into(), p[2].into(), p[3].into());
                // As the renderer carries world lights to eye space (f64).
                l.position = (mv * pos).as_vec4();
            }
            LightParam::SpotDirection => {
                let d = Vec3::new(p[0], p[1], p[2]).as_dvec3();
                l.spot_direction = mv.transform_vector3(d).as_vec3();
            }
            LightParam::SpotExponent => l.spot_exponent = value,
            LightParam::SpotCutoff => l.spot_cutoff = value,
            LightParam::ConstantAttenuation => l.attenuation[0] = value,
            LightParam::LinearAttenuation => l.attenuation[1] = value,
            LightParam::QuadraticAttenuation => l.attenuation[2] = value,
        }
    }

    /// `glLightf`: a scalar parameter (a vector one records `GL_INVALID_ENUM`).
    pub fn light_f(&mut self, light: Light, pname: LightParam, value: f32) {
        match pname {
            LightParam::SpotExponent
            | LightParam::SpotCutoff
            | LightParam::ConstantAttenuation
            | LightParam::LinearAttenuation
            | LightParam::QuadraticAttenuation => self.light_fv(light, pname, &[value]),
            _ => {
                self.calls += 1;
                self.record(GlError::InvalidEnum)
            }
        }
    }

    /// `glLightModelfv` / `glLightModeli`: the ambient takes 4 numbers,
    /// local viewer and two side one (nonzero = `GL_TRUE`).
    pub fn light_model(&mut self, pname: LightModelParam, params: &[f32]) {
        if self.in_begin() {
            return;
        }
        let need = if pname == LightModelParam::Ambient {
            4
        } else {
            1
        };
        if params.len() < need || !params[..need].iter().all(|x| x.is_finite()) {
            self.record(GlError::InvalidValue);
            return;
        }
        match pname {
            LightModelParam::Ambient => {
                self.light.global_ambient = Vec3::new(params[0], params[1], params[2])
            }
            LightModelParam::LocalViewer => self.light.local_viewer = params[0] != 0.0,
            LightModelParam::TwoSide => self.light.two_side = params[0] != 0.0,
        }
    }

    /// `glMaterialfv`: colors take 4 numbers (alpha ignored), shininess 1
    /// (0–128). Allowed between `glBegin` and `glEnd`; a primitive takes
    /// the material current at its `glEnd`.
    pub fn material_fv(&mut self, face: Face, pname: MaterialParam, params: &[f32]) {
        self.calls += 1;
        let need = if pname == MaterialParam::Shininess {
            1
        } else {
            4
        };
        if params.len() < need || !params[..need].iter().all(|x| x.is_finite()) {
            self.record(GlError::InvalidValue);
            return;
        }
        if pname == MaterialParam::Shininess && !(0.0..=128.0).contains(&params[0]) {
            self.record(GlError::InvalidValue);
            return;
        }
        let c = Vec3::new(params[0], params[1.min(need - 1)], params[2.min(need - 1)]);
        let set = |m: &mut Material| match pname {
            MaterialParam::Ambient => m.ambient = c,
            MaterialParam::Diffuse => m.diffuse = c,
            MaterialParam::Specular => m.specular = c,
            MaterialParam::Emission => m.emission = c,
            MaterialParam::AmbientAndDiffuse => {
                m.ambient = c;
                m.diffuse = c
            }
            MaterialParam::Shininess => m.shininess = params[0],
        };
        match face {
            Face::Front => set(&mut self.light.material.front),
            Face::Back => set(&mut self.light.material.back),
            Face::FrontAndBack => {
                set(&mut self.light.material.front);
                set(&mut self.light.material.back);
            }
        }
    }

    /// `glMaterialf`: `GL_SHININESS`.
    pub fn material_f(&mut self, face: Face, pname: MaterialParam, value: f32) {
        if pname != MaterialParam::Shininess {
            self.calls += 1;
            self.record(GlError::InvalidEnum);
            return;
        }
        self.material_fv(face, pname, &[value]);
    }
}
