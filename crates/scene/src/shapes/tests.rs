//! Properties every generic shape must have, and triangle counts checked
//! against the reference renderer glref.

use super::*;
use glam::Vec3;

const ALL: [GenericShape; 15] = [
    GenericShape::Cube,
    GenericShape::Sphere,
    GenericShape::Cylinder,
    GenericShape::Cone,
    GenericShape::TaperedCylinder(0.5),
    GenericShape::Torus,
    GenericShape::Teapot,
    GenericShape::Square,
    GenericShape::Plane,
    GenericShape::Tetrahedron,
    GenericShape::Octahedron,
    GenericShape::Dodecahedron,
    GenericShape::Icosahedron,
    GenericShape::Buckyball,
    GenericShape::Diamond,
];

/// Triangle counts printed by `glref SCENE.sdl --frames 1` ("triangles")
/// for scenes `camera 3 3 3 0 0 0 0 1 0`, `tessellation SL ST`, `SHAPE`,
/// at (32, 16), (3, 2), (7, 5), (12, 9), (64, 3).
const GLREF_TRIANGLES: [(GenericShape, [usize; 5]); 15] = [
    (GenericShape::Sphere, [960, 6, 56, 192, 256]),
    (GenericShape::Cylinder, [1088, 18, 84, 240, 512]),
    (GenericShape::Cone, [1024, 12, 70, 216, 384]),
    (GenericShape::TaperedCylinder(0.5), [1088, 18, 84, 240, 512]),
    (GenericShape::Torus, [1024, 12, 70, 216, 384]),
    (GenericShape::Teapot, [4032, 240, 240, 552, 16256]),
    (GenericShape::Cube, [12; 5]),
    (GenericShape::Square, [2; 5]),
    (GenericShape::Plane, [4; 5]),
    (GenericShape::Tetrahedron, [4; 5]),
    (GenericShape::Octahedron, [8; 5]),
    (GenericShape::Dodecahedron, [36; 5]),
    (GenericShape::Icosahedron, [20; 5]),
    (GenericShape::Buckyball, [116; 5]),
    (GenericShape::Diamond, [30; 5]),
];
const TESSELLATIONS: [(u32, u32); 5] = [(32, 16), (3, 2), (7, 5), (12, 9), (64, 3)];

#[test]
fn triangle_counts_equal_glrefs() {
    for (shape, counts) in GLREF_TRIANGLES {
        for ((slices, stacks), want) in TESSELLATIONS.into_iter().zip(counts) {
            let got = tessellate(shape, slices, stacks).triangle_count();
            assert_eq!(got, want, "{shape:?} at {slices} {stacks}");
        }
    }
}

#[test]
fn meshes_are_valid_with_unit_normals() {
    for shape in ALL {
        let m = tessellate(shape, 12, 7);
        m.validate().unwrap();
        assert!(m.triangle_count() > 0, "{shape:?}");
        for n in &m.normals {
            assert!((n.length() - 1.0).abs() < 1e-5, "{shape:?}: normal {n}");
        }
    }
}

/// Every triangle is counter-clockwise seen from outside: its geometric
/// normal agrees with the stored normals of its corners. (The teapot at
/// coarse tessellations has triangles on the handle and spout whose corner
/// normals lean across them, so it is checked at the default only.)
#[test]
fn triangles_are_counter_clockwise_from_outside() {
    let cases = ALL
        .into_iter()
        .filter(|s| *s != GenericShape::Plane)
        .flat_map(|s| [(s, 32, 16), (s, 12, 7)])
        .filter(|&(s, slices, _)| s != GenericShape::Teapot || slices == 32);
    for (shape, slices, stacks) in cases {
        let m = tessellate(shape, slices, stacks);
        for t in &m.triangles {
            let p = t.map(|k| m.positions[k as usize].truncate().as_dvec3());
            let g = (p[1] - p[0]).cross(p[2] - p[0]);
            for &k in t {
                let n = m.normals[k as usize].as_dvec3();
                assert!(g.dot(n) > 0.0, "{shape:?}: triangle {t:?}");
            }
        }
    }
}

#[test]
fn plane_is_counter_clockwise_toward_plus_z() {
    let m = tessellate(GenericShape::Plane, 32, 16);
    for t in &m.triangles {
        // O at the origin, then two directions: their cross product is +z.
        let d1 = m.positions[t[1] as usize].truncate();
        let d2 = m.positions[t[2] as usize].truncate();
        assert_eq!(d1.cross(d2), Vec3::Z);
        assert_eq!(m.positions[t[0] as usize].w, 1.0);
    }
}

/// Closed shapes enclose volume on the side opposite their normals: the
/// signed volume (divergence theorem) is positive and close to the exact one.
#[test]
fn closed_shapes_have_positive_volume() {
    use std::f64::consts::PI;
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let cases = [
        (GenericShape::Cube, 8.0, 1e-9),
        (GenericShape::Tetrahedron, 8.0 / 3.0, 1e-6),
        (GenericShape::Octahedron, 4.0 / 3.0, 1e-6),
        // Edge 2/φ² ... the dodecahedron of edge a has volume (15 + 7√5)/4·a³.
        (
            GenericShape::Dodecahedron,
            (15.0 + 7.0 * 5f64.sqrt()) / 4.0 * (2.0 / (phi * phi)).powi(3),
            1e-5,
        ),
        // Icosahedron of edge a = 2/φ: 5(3 + √5)/12·a³.
        (
            GenericShape::Icosahedron,
            5.0 * (3.0 + 5f64.sqrt()) / 12.0 * (2.0 / phi).powi(3),
            1e-5,
        ),
        (GenericShape::Sphere, 4.0 / 3.0 * PI, 0.02),
        (GenericShape::Cylinder, PI, 0.02),
        (GenericShape::Cone, PI / 3.0, 0.02),
        (GenericShape::Torus, 2.0 * PI * PI * 0.04, 0.02),
    ];
    for (shape, exact, tol) in cases {
        let m = tessellate(shape, 256, 128);
        let vol: f64 = m
            .triangles
            .iter()
            .map(|t| {
                let p = t.map(|k| m.positions[k as usize].truncate().as_dvec3());
                p[0].dot(p[1].cross(p[2])) / 6.0
            })
            .sum();
        assert!(
            (vol - exact).abs() <= tol * exact,
            "{shape:?}: volume {vol}, exact {exact}"
        );
    }
}

#[test]
fn keywords() {
    let words: Vec<_> = ALL.iter().map(|s| s.keyword()).collect();
    assert_eq!(
        words,
        [
            "cube",
            "sphere",
            "cylinder",
            "cone",
            "taperedCylinder",
            "torus",
            "teapot",
            "square",
            "plane",
            "tetrahedron",
            "octahedron",
            "dodecahedron",
            "icosahedron",
            "buckyball",
            "diamond"
        ]
    );
}

/// FNV-1a (64 bit) over each vertex's x, y, z, w, normal, s, t as f32 bits
/// (little-endian bytes), then every triangle's indices as u32.
fn fnv_hash(m: &Mesh) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    let mut eat = |x: u32| {
        for byte in x.to_le_bytes() {
            h ^= u64::from(byte);
            h = h.wrapping_mul(0x100000001b3);
        }
    };
    for v in 0..m.vertex_count() {
        let (p, n, t) = (m.positions[v], m.normals[v], m.texcoords[v]);
        for f in [p.x, p.y, p.z, p.w, n.x, n.y, n.z, t.x, t.y] {
            eat(f.to_bits());
        }
    }
    for &k in m.triangles.iter().flatten() {
        eat(k);
    }
    h
}

/// Bit-exact agreement with glref: (shape, slices, stacks, vertices,
/// triangles, hash) computed by linking glref's src/shapes.c into a small
/// C program that hashes its `TriMesh` (floats 0..=8 of each vertex, then
/// the indices) the same way as `fnv_hash`. For the plane, glref stores
/// (s·w, t·w) as we do.
const GLREF_HASHES: [(GenericShape, u32, u32, usize, usize, u64); 39] = [
    (GenericShape::Sphere, 32, 16, 561, 960, 0x8fc8b2ab4328912b),
    (
        GenericShape::Cylinder,
        32,
        16,
        629,
        1088,
        0x8f942084a314b910,
    ),
    (GenericShape::Cone, 32, 16, 595, 1024, 0x473c064b6c9f1cc6),
    (
        GenericShape::TaperedCylinder(0.5),
        32,
        16,
        629,
        1088,
        0x702cf19af9ea78d1,
    ),
    (GenericShape::Torus, 32, 16, 561, 1024, 0xdcc29893f7109c75),
    (GenericShape::Teapot, 32, 16, 2592, 4032, 0xf55b595d564ffeb3),
    (GenericShape::Sphere, 3, 2, 12, 6, 0xb23514d10cbd2cf8),
    (GenericShape::Cylinder, 3, 2, 22, 18, 0x1cc38f0f4511d5c9),
    (GenericShape::Cone, 3, 2, 17, 12, 0x90547f0d0389f409),
    (
        GenericShape::TaperedCylinder(0.5),
        3,
        2,
        22,
        18,
        0x91950740eab5a8a4,
    ),
    (GenericShape::Torus, 3, 2, 12, 12, 0x2a6b4032dcccc691),
    (GenericShape::Teapot, 3, 2, 288, 240, 0x8b67ef5dd42ad82a),
    (GenericShape::Sphere, 7, 5, 48, 56, 0xa1af660b080567d5),
    (GenericShape::Cylinder, 7, 5, 66, 84, 0xff55ceecdc62a550),
    (GenericShape::Cone, 7, 5, 57, 70, 0x2ebcb43eda6afc59),
    (
        GenericShape::TaperedCylinder(0.5),
        7,
        5,
        66,
        84,
        0x9b76ec5a377c0c0c,
    ),
    (GenericShape::Torus, 7, 5, 48, 70, 0xe9d91bb0b93f07be),
    (GenericShape::Teapot, 7, 5, 288, 240, 0x8b67ef5dd42ad82a),
    (GenericShape::Sphere, 12, 9, 130, 192, 0x52d5acbb13633dca),
    (GenericShape::Cylinder, 12, 9, 158, 240, 0x3c57a7bd9cd924c5),
    (GenericShape::Cone, 12, 9, 144, 216, 0xc2eb3612454efce0),
    (
        GenericShape::TaperedCylinder(0.5),
        12,
        9,
        158,
        240,
        0x4dec09a57892b2f7,
    ),
    (GenericShape::Torus, 12, 9, 130, 216, 0xe8af03e9eda49f77),
    (GenericShape::Teapot, 12, 9, 512, 552, 0x35ad90cd04167493),
    (GenericShape::Sphere, 64, 3, 260, 256, 0x452569cb413182b3),
    (GenericShape::Cylinder, 64, 3, 392, 512, 0x4ed93733f10d8922),
    (GenericShape::Cone, 64, 3, 326, 384, 0x0c8657b9b8066837),
    (
        GenericShape::TaperedCylinder(0.5),
        64,
        3,
        392,
        512,
        0xab758a148faa51b6,
    ),
    (GenericShape::Torus, 64, 3, 260, 384, 0x605ba809d58c827d),
    (GenericShape::Teapot, 64, 3, 9248, 16256, 0xc5b874897a536902),
    (GenericShape::Cube, 32, 16, 24, 12, 0xe4ea92956b3e3625),
    (GenericShape::Square, 32, 16, 4, 2, 0x2aa1effede1270c7),
    (GenericShape::Plane, 32, 16, 5, 4, 0x5437eac763b4ddd5),
    (GenericShape::Tetrahedron, 32, 16, 12, 4, 0xb05e0857186996ed),
    (GenericShape::Octahedron, 32, 16, 24, 8, 0x16991c0178182d55),
    (
        GenericShape::Icosahedron,
        32,
        16,
        60,
        20,
        0x8764757a4ca3dbad,
    ),
    (
        GenericShape::Dodecahedron,
        32,
        16,
        60,
        36,
        0xf73e55fa20f12ba5,
    ),
    (
        GenericShape::Buckyball,
        32,
        16,
        180,
        116,
        0xe2693703aead7cd9,
    ),
    (GenericShape::Diamond, 32, 16, 64, 30, 0xc1ffcf93219f6e98),
];

#[test]
fn meshes_are_bit_identical_to_glrefs() {
    let mut wrong = Vec::new();
    for (shape, slices, stacks, nv, nt, hash) in GLREF_HASHES {
        let m = tessellate(shape, slices, stacks);
        let got = (m.vertex_count(), m.triangle_count(), fnv_hash(&m));
        if got != (nv, nt, hash) {
            wrong.push(format!(
                "{shape:?} {slices} {stacks}: {got:x?}, glref {:x?}",
                (nv, nt, hash)
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn triangle_bounds_hold_and_are_tight() {
    for shape in ALL {
        for (slices, stacks) in TESSELLATIONS.into_iter().chain([(100, 50), (5000, 1)]) {
            let got = tessellate(shape, slices, stacks).triangle_count() as u64;
            let bound = shape.triangle_bound(slices, stacks);
            assert!(
                got <= bound,
                "{shape:?} at {slices} {stacks}: {got} > {bound}"
            );
            // only the dropped degenerate triangles (poles, apex, teapot lid) differ
            let slack = 4 * u64::from(slices.clamp(3, 4096)) + 256;
            assert!(
                bound <= got + slack,
                "{shape:?} at {slices} {stacks}: {bound} ≫ {got}"
            );
        }
    }
    // counted without tessellating: the largest teapot is 64·1024² triangles
    assert_eq!(GenericShape::Teapot.triangle_bound(4096, 2), 64 << 20);
}

#[test]
fn the_tessellation_key_names_what_the_shape_uses() {
    for shape in ALL {
        for (a, b) in [
            ((32, 16), (32, 3)),
            ((32, 16), (33, 16)),
            ((12, 9), (13, 2)),
        ] {
            if shape.tessellation_key(a.0, a.1) == shape.tessellation_key(b.0, b.1) {
                assert_eq!(
                    tessellate(shape, a.0, a.1),
                    tessellate(shape, b.0, b.1),
                    "{shape:?}"
                );
            }
        }
    }
    // the teapot ignores stacks
    let t = GenericShape::Teapot;
    assert_eq!(t.tessellation_key(32, 2), t.tessellation_key(32, 4096));
    assert_ne!(t.tessellation_key(32, 2), t.tessellation_key(64, 2));
    assert_eq!(
        GenericShape::Cube.tessellation_key(3, 2),
        GenericShape::Cube.tessellation_key(99, 99)
    );
}
