//! The README's gallery (docs/gallery/*.png) is in step with the code: every
//! `$tiler compare …` line of scripts/gallery.sh is run again here through
//! the built binary, exactly as the script runs it but writing into a
//! temporary folder, and each picture must equal the committed one byte for
//! byte. On a mismatch, regenerate with `scripts/gallery.sh`, look at the
//! pictures, and commit them.

use std::path::{Path, PathBuf};
use std::process::Command;

const TILER: &str = env!("CARGO_BIN_EXE_tiler");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Splits a line of the script into words: blanks separate, double quotes
/// group (the script uses nothing else).
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quoted = false;
    let mut any = false;
    for c in line.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any {
                    out.push(std::mem::take(&mut word));
                    any = false;
                }
            }
            c => {
                word.push(c);
                any = true;
            }
        }
    }
    assert!(!quoted, "unbalanced quote in scripts/gallery.sh: {line}");
    if any {
        out.push(word);
    }
    out
}

/// The script's `$tiler compare` commands, as argument lists for tiler, with
/// `$g` the scene folder and `$o` the picture folder given.
fn commands(g: &str, o: &str) -> Vec<Vec<String>> {
    let script = std::fs::read_to_string(root().join("scripts/gallery.sh")).unwrap();
    script
        .lines()
        .filter(|l| l.starts_with("$tiler compare "))
        .map(|l| {
            words(l)
                .into_iter()
                .skip(1)
                .map(|w| {
                    w.replace("$g/", &format!("{g}/"))
                        .replace("$o/", &format!("{o}/"))
                })
                .collect()
        })
        .collect()
}

fn output_of(args: &[String]) -> &str {
    let i = args
        .iter()
        .position(|a| a == "-o")
        .expect("-o in each command");
    &args[i + 1]
}

#[test]
fn script_covers_every_gallery_picture() {
    let cmds = commands("tests/scenes/gallery", "docs/gallery");
    assert!(
        cmds.len() >= 6,
        "scripts/gallery.sh has {} commands",
        cmds.len()
    );
    let made: Vec<String> = cmds.iter().map(|c| output_of(c).to_string()).collect();
    for entry in std::fs::read_dir(root().join("docs/gallery")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".png") {
            let path = format!("docs/gallery/{name}");
            assert!(
                made.contains(&path),
                "{path} is not made by scripts/gallery.sh"
            );
        }
    }
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    for path in &made {
        assert!(
            readme.contains(path.as_str()),
            "README.md does not show {path}"
        );
    }
}

#[test]
fn gallery_pictures_are_in_step_with_the_code() {
    let out = std::env::temp_dir().join(format!("tiler-gallery-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let out_str = out.to_str().unwrap().to_string();
    let committed = commands("tests/scenes/gallery", "docs/gallery");
    let fresh = commands("tests/scenes/gallery", &out_str);
    let mut stale = Vec::new();
    for (want, args) in committed.iter().zip(&fresh) {
        let run = Command::new(TILER)
            .current_dir(root())
            .args(args)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "tiler {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&run.stderr)
        );
        let want = output_of(want);
        let got = std::fs::read(output_of(args)).unwrap();
        let have = std::fs::read(root().join(want))
            .unwrap_or_else(|e| panic!("{want}: {e} (run scripts/gallery.sh)"));
        if got != have {
            let keep = root().join("target/test-output/gallery");
            std::fs::create_dir_all(&keep).unwrap();
            let name = Path::new(want).file_name().unwrap();
            std::fs::write(keep.join(name), &got).unwrap();
            stale.push(format!(
                "{want} (fresh picture in target/test-output/gallery/)"
            ));
        }
    }
    std::fs::remove_dir_all(&out).ok();
    assert!(
        stale.is_empty(),
        "gallery pictures out of step with the code: {}.\n\
         Regenerate with scripts/gallery.sh, look at them, and commit docs/gallery/.",
        stale.join(", ")
    );
}
