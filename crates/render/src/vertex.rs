//! The vertex stage: each mesh vertex transformed once (not once per
//! triangle corner) — position by the modelview and projection matrices,
//! normal by the inverse transpose of the modelview (then renormalized, as
//! `GL_NORMALIZE`) — and, under flat and Gouraud shading, lit once per face
//! side with the equation of `lighting`, the color clamped as OpenGL does.

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use tiler_scene::{MaterialPair, Mesh};

use crate::assembly::{screen_vertex, ScreenVertex};
use crate::lanes::{shade_batch_parts, SoaLight, BATCH};
use crate::lighting::{clamp_color, shade, shade_separate};
use crate::state::LightingState;

/// A mesh vertex after the vertex stage.
#[derive(Clone, Copy, Debug, Default)]
pub struct EyeVertex {
    pub pos_eye: Vec4,
    pub normal_eye: Vec3,
    pub pos_clip: Vec4,
    pub texcoord: Vec2,
    /// The clamped color lit with the front material (flat/Gouraud only).
    pub front: Vec3,
    /// The clamped color lit with the back material and the reversed normal
    /// (two-sided lighting only).
    pub back: Vec3,
    /// With `separate_specular`: `front`/`back` are the clamped primary
    /// colors and these the clamped secondary (specular) ones.
    pub front_specular: Vec3,
    pub back_specular: Vec3,
}

/// What assembly reads of every vertex of a draw: its clip position and
/// its clamped colors (flat/Gouraud), 40 bytes, apart from the rest of
/// its [`EyeVertex`]. A plain flat or Gouraud draw reads nothing else
/// after the vertex stage, so its vertices are made in a scratch run and
/// only these go to memory (`transform_vertices_into` with `full` false):
/// a big mesh's vertex buffers are written by the vertex stage and read
/// back by assembly from memory, and grown by 64 bytes a vertex they cost
/// the 1080p OBJ about 7 % at 1 thread and 16 % at 2 (session 20).
#[derive(Clone, Copy, Debug, Default)]
pub struct HotVertex {
    pub pos_clip: [f32; 4],
    /// `EyeVertex::front`.
    pub front: [f32; 3],
    /// `EyeVertex::back`.
    pub back: [f32; 3],
}

impl HotVertex {
    #[inline(always)]
    fn of(v: &EyeVertex) -> HotVertex {
        HotVertex {
            pos_clip: v.pos_clip.to_array(),
            front: v.front.to_array(),
            back: v.back.to_array(),
        }
    }
}

/// Vertices of a run of the vertex stage.
const RUN: usize = 1024;

thread_local! {
    /// The scratch run of a draw whose whole vertices are not kept.
    static SCRATCH: std::cell::RefCell<Vec<EyeVertex>> =
        std::cell::RefCell::new(vec![EyeVertex::default(); RUN]);
}

/// What the vertex stage needs to light vertices.
pub struct VertexLighting<'a> {
    pub state: &'a LightingState,
    pub material: &'a MaterialPair,
    pub two_sided: bool,
    /// `GL_SEPARATE_SPECULAR_COLOR` (texture modulate): primary and
    /// secondary colors clamped separately.
    pub separate_specular: bool,
}

/// The normal matrix: the inverse transpose of the modelview's upper 3×3.
/// A singular modelview (`scale 1 0 1`, legal as `glScalef(1, 0, 1)`) has
/// no inverse: Mesa then takes the identity (`matrix_invert` in
/// `main/m_matrix.c`, singular when det² < 1e-25), so the object's normals
/// are used as eye normals, and so they are here (a glref fixture checks).
pub fn normal_matrix(eye_from_object: Mat4) -> Mat3 {
    let m = Mat3::from_mat4(eye_from_object);
    let det = m.determinant();
    if det * det < 1e-25 {
        return Mat3::IDENTITY;
    }
    m.inverse().transpose()
}

/// Vertices from which a draw's vertex stage is cut into runs of 1024 that
/// threads share (a small scene's one big mesh, a teapot of a few thousand
/// vertices, was otherwise one thread's work while the other waited).
const PAR_THRESHOLD: usize = 2048;

/// The matrices of [`unlit_run_body`].
struct Matrices {
    eye_from_object: Mat4,
    normal_from_object: Mat3,
    clip_from_eye: Mat4,
}

/// The vertices from `start` of `mesh` transformed into `out` (all of
/// each written; the colors zero), inlined into [`vertex_run`]'s
/// variants (the same operations in the same order: the same bits).
#[inline(always)]
fn unlit_run_body(mesh: &Mesh, m: &Matrices, start: usize, out: &mut [EyeVertex]) {
    let end = start + out.len();
    let (positions, normals, texcoords) = (
        &mesh.positions[start..end],
        &mesh.normals[start..end],
        &mesh.texcoords[start..end],
    );
    for (((v, &p), &n), &t) in out.iter_mut().zip(positions).zip(normals).zip(texcoords) {
        let pos_eye = m.eye_from_object * p;
        *v = EyeVertex {
            pos_eye,
            normal_eye: (m.normal_from_object * n).normalize_or_zero(),
            pos_clip: m.clip_from_eye * pos_eye,
            texcoord: t,
            ..EyeVertex::default()
        };
    }
}

/// Which worker a run of a draw's vertex stage is for: the one that will
/// assemble the wave ([`crate::waves`]) whose triangles use the run's
/// vertices, so that assembly reads them from its own core's cache —
/// as far as the mesh's order tells: the run's vertices are taken to be
/// used by the triangles at the same place in the triangle list (a mesh
/// made row by row or read from a file is so ordered; any other order
/// costs only speed). Workers are the pool's threads (their index).
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOwners {
    /// The frame's index of the draw's first triangle.
    pub first_triangle: usize,
    /// The draw's triangles.
    pub triangles: usize,
    /// Triangles of the frame a wave holds (0 or beyond the frame: one
    /// wave). Taken as the waves' exact cut: a draw's last chunk may be
    /// short, which moves the cut of the later draws' waves a little
    /// (their runs' owners then are a guess a little off: only speed).
    pub wave_triangles: usize,
    /// Threads of the pool.
    pub workers: usize,
}

impl RunOwners {
    /// The worker of run `run` of a draw of `vertices` vertices.
    pub fn of(&self, run: usize, vertices: usize) -> usize {
        if self.workers <= 1 || vertices == 0 || self.wave_triangles == 0 {
            return 0;
        }
        // In 128 bits: vertices × triangles may pass 2⁶⁴.
        let v = (run * RUN + RUN / 2).min(vertices) as u128;
        let t = self.first_triangle as u128 + v * self.triangles as u128 / vertices as u128;
        let wave = (t / self.wave_triangles as u128).min(usize::MAX as u128) as usize;
        crate::waves::owner(wave, self.workers)
    }
}

/// Transforms (and lights, when `lighting` is given) every vertex of `mesh`.
pub fn transform_vertices(
    mesh: &Mesh,
    eye_from_object: Mat4,
    clip_from_eye: Mat4,
    lighting: Option<&VertexLighting>,
) -> Vec<EyeVertex> {
    let (mut out, mut hot, mut screen) = (Vec::new(), Vec::new(), Vec::new());
    // Its callers read no screen vertices (any size would do).
    let size = (1, 1);
    transform_vertices_into(
        mesh,
        (eye_from_object, clip_from_eye),
        lighting,
        (&mut out, true),
        &mut hot,
        (&mut screen, size),
        RunOwners::default(),
    );
    out
}

/// What a run of the vertex stage reads besides its vertices.
struct RunInput<'a> {
    mesh: &'a Mesh,
    matrices: Matrices,
    lighting: Option<&'a VertexLighting<'a>>,
    /// The target's size, for the screen vertices.
    size: (u32, u32),
}

/// Where a run of the vertex stage writes: its whole vertices, their
/// parts for assembly, their screen vertices (as many of each).
struct RunOut<'a> {
    v: &'a mut [EyeVertex],
    h: &'a mut [HotVertex],
    s: &'a mut [ScreenVertex],
}

crate::simd::dispatch! {
    /// One run of the vertex stage, compiled for each `simd` variant:
    /// the vertices from `start` of the mesh transformed into `out.v`
    /// ([`unlit_run_body`]), lit ([`light_run`]), and their parts for
    /// assembly into `out.h` and `out.s`.
    fn vertex_run(input: &RunInput<'_>, start: usize, out: RunOut<'_>) -> () = vertex_run_body;
}

#[inline(always)]
fn vertex_run_body(input: &RunInput<'_>, start: usize, RunOut { v, h, s }: RunOut<'_>) {
    unlit_run_body(input.mesh, &input.matrices, start, v);
    if let Some(l) = input.lighting {
        light_run(l, v);
    }
    for ((s, h), v) in s.iter_mut().zip(h.iter_mut()).zip(v.iter()) {
        *h = HotVertex::of(v);
        *s = screen_vertex(v.pos_clip, input.size);
    }
}

/// A run's vertices lit a `BATCH` at a time (`lanes`, the same bits as
/// the scalar equation; a short last batch padded with copies of its last
/// vertex, whose lanes are not read back), a batch with a point at
/// infinity (w = 0) one by one ([`light_one`]).
#[inline(always)]
fn light_run(l: &VertexLighting, out: &mut [EyeVertex]) {
    let mut light = SoaLight::<BATCH>::new();
    let sep = l.separate_specular;
    for batch in out.chunks_mut(BATCH) {
        if batch.iter().any(|v| v.pos_eye.w == 0.0) {
            for v in batch.iter_mut() {
                light_one(l, v);
            }
            continue;
        }
        let last = batch.len() - 1;
        let pos: [Vec4; BATCH] = std::array::from_fn(
            #[inline(always)]
            |k| batch[k.min(last)].pos_eye,
        );
        let m: [Vec3; BATCH] = std::array::from_fn(
            #[inline(always)]
            |k| batch[k.min(last)].normal_eye,
        );
        shade_batch_parts(l.state, &l.material.front, (&pos, &m), sep, &mut light);
        side(batch, &light, false, sep);
        if l.two_sided {
            let back_m = m.map(
                #[inline(always)]
                |n| -n,
            );
            shade_batch_parts(l.state, &l.material.back, (&pos, &back_m), sep, &mut light);
            side(batch, &light, true, sep);
        }
    }
}

/// The clamped colors of one side of a batch: its color and, with `sep`
/// (`separate_specular`), its secondary color.
#[inline(always)]
fn side(batch: &mut [EyeVertex], light: &SoaLight<BATCH>, back: bool, sep: bool) {
    for (k, v) in batch.iter_mut().enumerate() {
        let (c, cs) = match back {
            false => (&mut v.front, &mut v.front_specular),
            true => (&mut v.back, &mut v.back_specular),
        };
        *c = clamp_color(light.primary_at(k));
        if sep {
            *cs = clamp_color(light.secondary_at(k));
        }
    }
}

/// One vertex lit by the scalar equation.
fn light_one(l: &VertexLighting, v: &mut EyeVertex) {
    let (pos_eye, normal_eye) = (v.pos_eye, v.normal_eye);
    if l.separate_specular {
        let (p, s) = shade_separate(l.state, &l.material.front, pos_eye, normal_eye);
        (v.front, v.front_specular) = (clamp_color(p), clamp_color(s));
        if l.two_sided {
            let (p, s) = shade_separate(l.state, &l.material.back, pos_eye, -normal_eye);
            (v.back, v.back_specular) = (clamp_color(p), clamp_color(s));
        }
    } else {
        v.front = clamp_color(shade(l.state, &l.material.front, pos_eye, normal_eye));
        if l.two_sided {
            v.back = clamp_color(shade(l.state, &l.material.back, pos_eye, -normal_eye));
        }
    }
}

/// As [`transform_vertices`], into `out` when `full` (else `out` is left
/// empty, each run made in a scratch buffer), always into `hot` (the
/// part assembly reads, [`HotVertex`]), and each vertex's screen vertex
/// (`assembly::screen_vertex`) for a target of the given size into
/// `screen`, computed run by run while the run's vertices are still in
/// cache. The buffers' memory is reused from frame to frame. A big mesh's
/// runs are made in parallel, each first by the thread `owners` names.
pub fn transform_vertices_into(
    mesh: &Mesh,
    (eye_from_object, clip_from_eye): (Mat4, Mat4),
    lighting: Option<&VertexLighting>,
    (out, full): (&mut Vec<EyeVertex>, bool),
    hot: &mut Vec<HotVertex>,
    (screen, size): (&mut Vec<ScreenVertex>, (u32, u32)),
    owners: RunOwners,
) {
    let input = RunInput {
        mesh,
        matrices: Matrices {
            eye_from_object,
            normal_from_object: normal_matrix(eye_from_object),
            clip_from_eye,
        },
        lighting,
        size,
    };
    let n = mesh.positions.len();
    // Every vertex is written whole below: last frame's values are not
    // cleared first (a mesh's ~100 MB of vertices would be written twice;
    // `resize` keeps them, and only fills what it adds).
    out.resize(if full { n } else { 0 }, EyeVertex::default());
    hot.resize(n, HotVertex::default());
    screen.resize(n, ScreenVertex::default());
    // A run from `start` (at most `RUN` vertices): in `v` when the whole
    // vertices are kept, else in this thread's scratch run (borrowed
    // here, outside the run's kernel: a `LocalKey::with` closure is
    // compiled for the baseline; nothing in a run goes back to rayon, so
    // the borrow is never taken twice on one thread).
    let both = |start: usize, v: &mut [EyeVertex], h: &mut [HotVertex], s: &mut [ScreenVertex]| {
        if full {
            vertex_run(&input, start, RunOut { v, h, s });
            return;
        }
        SCRATCH.with_borrow_mut(|scratch| {
            for (k, (h, s)) in h.chunks_mut(RUN).zip(s.chunks_mut(RUN)).enumerate() {
                let v = &mut scratch[..h.len()];
                vertex_run(&input, start + k * RUN, RunOut { v, h, s });
            }
        });
    };
    let parallel = n >= PAR_THRESHOLD;
    let owner = |run: usize| owners.of(run, n);
    match (parallel, full) {
        (true, true) => {
            let runs = out
                .chunks_mut(RUN)
                .zip(hot.chunks_mut(RUN))
                .zip(screen.chunks_mut(RUN))
                .collect();
            crate::waves::for_each_owned(runs, owner, |c, ((v, h), s)| both(c * RUN, v, h, s))
        }
        (true, false) => {
            let runs = hot.chunks_mut(RUN).zip(screen.chunks_mut(RUN)).collect();
            crate::waves::for_each_owned(runs, owner, |c, (h, s)| both(c * RUN, &mut [], h, s))
        }
        (false, _) => both(0, out, hot, screen),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_goes_to_the_worker_of_the_wave_at_its_place() {
        // 4 runs of 1024 vertices, 2 triangles a vertex, waves of 4096
        // triangles: run r's middle vertex 1024 r + 512 is at triangle
        // 2048 r + 1024, in wave 0, 0, 1, 1; the draw's first triangle
        // moves them on.
        let owners = RunOwners {
            first_triangle: 0,
            triangles: 8192,
            wave_triangles: 4096,
            workers: 2,
        };
        let of = |o: RunOwners| (0..4).map(|r| o.of(r, 4096)).collect::<Vec<_>>();
        assert_eq!(of(owners), [0, 0, 1, 1]);
        let later = RunOwners {
            first_triangle: 4096,
            ..owners
        };
        assert_eq!(of(later), [1, 1, 0, 0]);
        // One worker, one wave, no vertex: all the first worker's.
        assert_eq!(
            of(RunOwners {
                workers: 1,
                ..owners
            }),
            [0; 4]
        );
        assert_eq!(
            of(RunOwners {
                wave_triangles: 0,
                ..owners
            }),
            [0; 4]
        );
        assert_eq!(owners.of(0, 0), 0);
    }
}
