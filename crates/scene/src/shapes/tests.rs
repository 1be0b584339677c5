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
