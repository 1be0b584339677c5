//! Booleans read from SDL: mesh leaves must be closed solids (a hole, a
//! face wound the other way, no volume are errors at the mesh statement);
//! a closed mesh wound inside out as a whole is accepted.

use std::path::PathBuf;

use tiler_sdl::parse_str;

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("tiler-sdl-csg-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    // a tetrahedron, counter-clockwise seen from outside
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
    std::fs::write(
        d.join("tet.obj"),
        format!("{v}f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"),
    )
    .unwrap();
    // the same, one face missing (a hole)
    std::fs::write(
        d.join("open.obj"),
        format!("{v}f 1 3 2\nf 1 2 4\nf 1 4 3\n"),
    )
    .unwrap();
    // one face wound the other way
    std::fs::write(
        d.join("flip.obj"),
        format!("{v}f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 4 3\n"),
    )
    .unwrap();
    // every face wound the other way: inside out, but closed
    std::fs::write(
        d.join("inside.obj"),
        format!("{v}f 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n"),
    )
    .unwrap();
    d
}

fn error(src: &str) -> String {
    match parse_str(src, "t.sdl", &dir()) {
        Ok(_) => panic!("{src:?} read without an error"),
        Err(e) => format!("{}:{}: {}", e.line, e.column, e.message),
    }
}

#[test]
fn mesh_leaves_must_be_closed_solids() {
    let e = error("union cube\nmesh open.obj");
    assert!(
        e.starts_with(
            "2:1: 'mesh open.obj' cannot be an object of a boolean: \
             its triangles do not close (3 edges"
        ),
        "{e}"
    );
    let e = error("difference cube mesh flip.obj");
    assert!(
        e.contains(
            "'mesh flip.obj' cannot be an object of a boolean: its triangles do not close (6 edges"
        ),
        "{e}"
    );
    let e = error("intersection cube push scale 1 1 1e-30 scale 1 1 1e-30 sphere pop");
    assert!(e.contains("it encloses no volume"), "{e}");
    for ok in ["union cube mesh tet.obj", "difference cube mesh inside.obj"] {
        let s = parse_str(ok, "t.sdl", &dir()).unwrap_or_else(|e| panic!("{ok}: {}", e.render()));
        assert_eq!(s.booleans.len(), 1);
    }
    // the same mesh outside a boolean is drawn as it is
    assert!(parse_str("mesh open.obj", "t.sdl", &dir()).is_ok());
}
