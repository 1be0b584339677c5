//! `tiler export`: the scene's triangles as OBJ in world coordinates, one
//! object per shape, normals by the CT's inverse transpose, the booleans as
//! comments; the plane left out; errors as every command's.

use crate::common;

#[test]
fn export_writes_world_triangles_and_the_booleans() {
    let dir = common::scratch("export", "world");
    std::fs::write(
        dir.join("s.sdl"),
        "push translate 1 2 3 scale 2 1 1 cube pop\nplane\n\
         difference sphere push scale .5 .5 .5 cone pop\nlight 0 5 5 1 1 1\n",
    )
    .unwrap();
    let out = common::run_tiler(&dir, &["export", "s.sdl", "-o", "s.obj"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.starts_with("wrote s.obj (3 shapes, "), "{stderr}");
    let obj = std::fs::read_to_string(dir.join("s.obj")).unwrap();
    assert!(obj.contains("# boolean 0 difference(2, 3)\n"), "{obj}");
    assert!(obj.contains("# shape 0 s.sdl:1 cube\no 0_cube\n"), "{obj}");
    assert!(obj.contains("# shape 1 s.sdl:2 plane: left out"), "{obj}");
    assert!(obj.contains("o 3_cone\n"));
    // the cube's 24 corners after the CT: x in {-1, 3}, y in {1, 3}, z in {2, 4}
    let cube: Vec<&str> = obj
        .split("o 0_cube\n")
        .nth(1)
        .unwrap()
        .lines()
        .take_while(|l| !l.starts_with('#'))
        .collect();
    let vs: Vec<[f64; 3]> = cube
        .iter()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let f: Vec<f64> = l.split(' ').map(|w| w.parse().unwrap()).collect();
            [f[0], f[1], f[2]]
        })
        .collect();
    assert_eq!(vs.len(), 24);
    for v in &vs {
        assert!(v[0] == -1.0 || v[0] == 3.0, "{v:?}");
        assert!(v[1] == 1.0 || v[1] == 3.0, "{v:?}");
        assert!(v[2] == 2.0 || v[2] == 4.0, "{v:?}");
    }
    // unit normals, still axis-aligned after the non-uniform scale
    for l in cube.iter().filter_map(|l| l.strip_prefix("vn ")) {
        let n: Vec<f64> = l.split(' ').map(|w| w.parse().unwrap()).collect();
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-6, "{l}");
        assert_eq!(n.iter().filter(|c| c.abs() > 1e-9).count(), 1, "{l}");
    }
    assert_eq!(cube.iter().filter(|l| l.starts_with("f ")).count(), 12);
    // indices count over the whole file: the sphere's first face refers
    // past the cube's 24 vertices
    let sphere = obj.split("o 2_sphere\n").nth(1).unwrap();
    let first = sphere.lines().find(|l| l.starts_with("f ")).unwrap();
    let k: usize = first[2..].split('/').next().unwrap().parse().unwrap();
    assert!(k > 24, "{first}");
}

#[test]
fn export_errors_are_located_and_usage_errors_exit_2() {
    let dir = common::scratch("export", "errors");
    std::fs::write(dir.join("bad.sdl"), "difference cube square\n").unwrap();
    let out = common::run_tiler(&dir, &["export", "bad.sdl", "-o", "x.obj"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("bad.sdl:1:17: error: 'square' cannot be an object of a boolean"),
        "{stderr}"
    );
    assert!(!dir.join("x.obj").exists());
    let out = common::run_tiler(&dir, &["export", "bad.sdl"]);
    assert_eq!(out.status.code(), Some(2), "-o is required");
    std::fs::write(dir.join("ok.sdl"), "cube\n").unwrap();
    let out = common::run_tiler(&dir, &["export", "ok.sdl", "-o", "ok.sdl"]);
    assert_eq!(out.status.code(), Some(2), "the output is the scene");
    assert_eq!(
        std::fs::read_to_string(dir.join("ok.sdl")).unwrap(),
        "cube\n"
    );
}
