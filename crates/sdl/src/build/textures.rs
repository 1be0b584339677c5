//! The texture state of the current material: Hill's `makePixmap` slots and
//! texture numbers, `texture` forms, `parameters`, the texture settings and
//! the environment and bump maps; pictures are read once per file.

use std::sync::Arc;

use glam::Vec3;
use tiler_scene::{BumpMap, Image, ProceduralKind, TextureSource};

use super::{is_int, v3, Args, Reader, Result, TexSel};
use crate::lex::parse_number;
use crate::picture::load_picture;
use crate::statements::{self, TextureForm, TextureOp, TEXTURE_FORMS};

impl Reader<'_> {
    pub(super) fn texture_statement(&mut self, op: TextureOp, a: &Args) -> Result<()> {
        let t = &mut self.texturing;
        match op {
            TextureOp::MakePixmap => {
                let slot = a.f[0] as i64;
                let found = self.picture(a.tok[1]);
                match self.skip_file(found, "the slot stays empty (its shapes untextured)")? {
                    Some(image) => {
                        self.pixmaps.insert(slot, image);
                        self.missing_pixmaps.remove(&slot);
                    }
                    None => {
                        self.pixmaps.remove(&slot);
                        self.missing_pixmaps.insert(slot);
                    }
                }
            }
            TextureOp::Select => self.texture(a.stmt)?,
            TextureOp::Parameters => {
                let usage = "k p1 ... pk";
                let (lo, hi) = statements::PARAMETER_COUNT;
                let k = self.want_int(a.stmt, usage, 1, lo, hi)?;
                let mut params = Vec::with_capacity(k as usize);
                for i in 0..k as usize {
                    params.push(self.want_number(a.stmt, usage, i + 2)?.0);
                }
                self.params = params;
            }
            TextureOp::Mode => t.mode = statements::TEXTURE_MODE.nth(a.word(0)),
            TextureOp::Filter => t.filter = statements::TEXTURE_FILTER.nth(a.word(0)),
            TextureOp::Wrap => t.wrap = statements::TEXTURE_WRAP.nth(a.word(0)),
            TextureOp::PerspectiveCorrect => t.perspective_correct = a.flag(0),
            TextureOp::EnvMap => {
                self.texturing.env_map = if self.toks[a.tok[0]].text == "none" {
                    None
                } else {
                    let found = self.picture(a.tok[0]);
                    self.skip_file(found, "no environment map")?
                };
            }
            TextureOp::BumpMap => {
                let t = self.next_tok(a.stmt, "a file name or none (bumpMap FILE strength)")?;
                self.texturing.bump_map = if self.toks[t].text == "none" {
                    None
                } else {
                    let found = self.picture(t);
                    let image = self.skip_file(found, "no bump map")?;
                    let strength = self.want_number(a.stmt, "FILE strength", 2)?.0 as f32;
                    image.map(|image| BumpMap { image, strength })
                };
            }
        }
        Ok(())
    }

    fn texture(&mut self, stmt: usize) -> Result<()> {
        let forms =
            "none, image FILE, checker N r1 g1 b1 r2 g2 b2, fakesphere, or a number n (Hill)";
        let k = self.next_tok(stmt, forms)?;
        let text = self.toks[k].text.clone();
        if let Some(n) = parse_number(&text) {
            if !is_int(n) || !n.is_finite() {
                return Err(self.bad(
                    k,
                    format!("texture: Hill's texture number must be an integer, got '{text}'"),
                    "an integer",
                ));
            }
            self.texture = match n as i64 {
                0 => TexSel::None,
                -1 => TexSel::HillChecker,
                -2 => TexSel::Source(TextureSource::Procedural(ProceduralKind::FakeSphere)),
                -3 => TexSel::Source(TextureSource::Procedural(ProceduralKind::Wood)),
                -4 => TexSel::Source(TextureSource::Procedural(ProceduralKind::Marble)),
                slot if slot > 0 => match self.pixmaps.get(&slot) {
                    Some(im) => TexSel::Source(TextureSource::Image(im.clone())),
                    // its picture was not found: said at its makePixmap
                    None if self.missing_pixmaps.contains(&slot) => TexSel::None,
                    None => {
                        let e = super::skippable(self.bad(
                            k,
                            format!(
                                "texture {slot}: slot {slot} holds no picture (load one with \
                                 'makePixmap {slot} FILE')"
                            ),
                            "a slot filled by makePixmap",
                        ));
                        self.skip_file::<()>(Err(e), "the shapes after it are untextured")?;
                        TexSel::None
                    }
                },
                _ => {
                    return Err(self.bad(
                        k,
                        format!(
                            "texture {text}: Hill's procedural textures are -1 checkerboard, \
                             -2 fakesphere, -3 wood, -4 marble"
                        ),
                        "-1, -2, -3 or -4",
                    ))
                }
            };
            return Ok(());
        }
        match TEXTURE_FORMS.find(&text) {
            Some(TextureForm::None) => self.texture = TexSel::None,
            Some(TextureForm::Image) => {
                let f = self.next_tok(stmt, "a file name (texture image FILE)")?;
                let found = self.picture(f);
                self.texture = match self.skip_file(found, "the shapes after it are untextured")? {
                    Some(image) => TexSel::Source(TextureSource::Image(image)),
                    None => TexSel::None,
                };
            }
            Some(TextureForm::Checker) => {
                let usage = "checker N r1 g1 b1 r2 g2 b2";
                let (lo, hi) = statements::CHECKER_SIZE;
                let n = self.want_int(stmt, usage, 2, lo, hi)? as u32;
                let mut c = [0.0; 6];
                for (i, x) in c.iter_mut().enumerate() {
                    *x = self.want_number(stmt, usage, 3 + i)?.0;
                }
                self.texture = TexSel::Source(TextureSource::Procedural(ProceduralKind::Checker {
                    n,
                    color1: v3(&c[0..3]),
                    color2: v3(&c[3..6]),
                }));
            }
            Some(TextureForm::FakeSphere) => {
                self.texture = TexSel::Source(TextureSource::Procedural(ProceduralKind::FakeSphere))
            }
            None => {
                let hint = statements::nearest_word(&text, &TEXTURE_FORMS.words)
                    .map(|s| format!(" (did you mean '{s}'?)"))
                    .unwrap_or_default();
                return Err(self.bad(
                    k,
                    format!("texture: expected {forms}; got '{text}'{hint}"),
                    forms,
                ));
            }
        }
        Ok(())
    }

    fn picture(&mut self, tok: usize) -> Result<Arc<Image>> {
        let path = self.resolve(tok, "picture")?;
        if let Some(im) = self.images.get(&path) {
            return Ok(im.clone());
        }
        let name = self.toks[tok].text.clone();
        let left = self.limits.texels - self.texels;
        let image = load_picture(&path, &name, left).map_err(|why| {
            self.bad(
                tok,
                format!("cannot read picture '{}': {why}", path.display()),
                "a PNG, JPEG, BMP or PPM picture",
            )
        })?;
        self.texels += u64::from(image.width) * u64::from(image.height);
        let image = Arc::new(image);
        self.scene.files_read.push(path.clone());
        self.images.insert(path, image.clone());
        Ok(image)
    }

    /// `texture -1`: `parameters 7 N r1 g1 b1 r2 g2 b2`, else 8 × 8 white and black.
    pub(super) fn hill_checker(&self) -> ProceduralKind {
        let p = &self.params;
        let (lo, hi) = statements::CHECKER_SIZE;
        if p.len() == 7 && is_int(p[0]) && (lo as f64..=hi as f64).contains(&p[0]) {
            ProceduralKind::Checker {
                n: p[0] as u32,
                color1: v3(&p[1..4]),
                color2: v3(&p[4..7]),
            }
        } else {
            ProceduralKind::Checker {
                n: 8,
                color1: Vec3::ONE,
                color2: Vec3::ZERO,
            }
        }
    }
}
