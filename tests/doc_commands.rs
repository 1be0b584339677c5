//! Every example command of README.md and docs/*.md runs as written, from
//! the repository's folder, so that none drifts from the program again.
//!
//! A command is a line of a code block (indented or fenced) that starts with
//! `tiler ` (or `$ tiler `, or `cargo run --release -- `), with its `\`
//! continuations; the synopsis lines (with `[`, `...` or ` | `) are not
//! commands. Each is run through the built binary with its output (`-o`,
//! or the default one) moved into a scratch folder, and must succeed; where
//! the output it names is a file committed in the repository (the pictures
//! of docs/first-scene.md, docs/teapot-fly.gif, …), the new one must equal
//! it byte for byte — on a mismatch, run the command, look at the picture
//! and commit it. The scene, path and mesh files a command names must
//! exist. `tiler view` cannot open a window here: it is run without a
//! display and must say so (its options and scene checked on the way);
//! tests/window.rs flies it under Xvfb. A command that is a line of
//! scripts/gallery.sh or scripts/unit-figures.sh is not run again: it must
//! be that line word for word, and tests/gallery.rs and tests/compare.rs
//! re-render those.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

const TILER: &str = env!("CARGO_BIN_EXE_tiler");

/// A command found in a document.
#[derive(Debug)]
struct DocCommand {
    place: String,
    args: Vec<String>,
}

/// Splits a command line into words as a shell would for these commands:
/// blanks separate, single and double quotes group.
fn shell_words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let (mut quote, mut any) = (None, false);
    for c in line.chars() {
        match (quote, c) {
            (None, '"' | '\'') => {
                quote = Some(c);
                any = true;
            }
            (Some(q), c) if c == q => quote = None,
            (None, c) if c.is_whitespace() => {
                if any {
                    out.push(std::mem::take(&mut word));
                    any = false;
                }
            }
            (_, c) => {
                word.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(word);
    }
    out
}

/// `line` without a trailing `# comment` (a `#` after a blank, outside
/// quotes).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut prev_blank = false;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') if prev_blank => return line[..i].trim_end(),
            _ => {}
        }
        prev_blank = c.is_whitespace();
    }
    line
}

/// The commands of one Markdown document.
fn commands_in(name: &str, text: &str) -> Vec<DocCommand> {
    let mut out = Vec::new();
    let mut fenced = false;
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        i += 1;
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced && !line.starts_with("    ") {
            continue;
        }
        let mut command = line.trim().trim_start_matches("$ ").to_string();
        let Some(rest) = command
            .strip_prefix("tiler ")
            .or_else(|| command.strip_prefix("cargo run --release -- "))
            .map(str::to_string)
        else {
            continue;
        };
        command = rest;
        let place = format!("{name}:{i}");
        while command.ends_with('\\') && i < lines.len() {
            command.pop();
            command.push(' ');
            command.push_str(lines[i].trim());
            i += 1;
        }
        let command = strip_comment(&command);
        if command.contains('[') || command.contains("...") || command.contains(" | ") {
            continue; // a synopsis
        }
        out.push(DocCommand {
            place,
            args: shell_words(command),
        });
    }
    out
}

/// The `$tiler …` lines of a script, as words with its variables replaced.
fn script_commands(script: &str, vars: &[(&str, &str)]) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(common::root().join(script)).unwrap();
    text.lines()
        .filter_map(|l| l.strip_prefix("$tiler "))
        .map(|l| {
            let mut l = l.to_string();
            for (var, value) in vars {
                l = l.replace(var, value);
            }
            shell_words(&l)
        })
        .collect()
}

/// Whether `path` is a file git tracks (committed, or at least added).
fn tracked(root: &Path, path: &str) -> bool {
    Command::new("git")
        .args(["ls-files", "--error-unmatch", path])
        .current_dir(root)
        .output()
        .map(|o| o.status.success())
        .unwrap_or_else(|_| root.join(path).is_file())
}

#[test]
fn every_example_command_runs_as_written() {
    let root = common::root();
    let mut docs = vec![root.join("README.md")];
    let mut more: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    more.sort();
    docs.extend(more);
    let mut scripted = script_commands(
        "scripts/gallery.sh",
        &[("$g/", "tests/scenes/gallery/"), ("$o/", "docs/gallery/")],
    );
    scripted.extend(script_commands(
        "scripts/unit-figures.sh",
        &[("$f/", "docs/unit-figures/")],
    ));
    let scratch = common::scratch("doc_commands", "out");
    let (mut failures, mut ran, mut compared, mut via_scripts) = (Vec::new(), 0, 0, 0);
    let mut seen = std::collections::HashSet::new();
    for doc in &docs {
        let name = doc.strip_prefix(&root).unwrap().display().to_string();
        let text = std::fs::read_to_string(doc).unwrap();
        for cmd in commands_in(&name, &text) {
            // The same command in two documents runs once.
            if !seen.insert(cmd.args.clone()) {
                continue;
            }
            let start = std::time::Instant::now();
            let result = check(&root, &scratch, &cmd, &scripted, &mut compared);
            if start.elapsed().as_secs_f64() > 0.5 {
                eprintln!("{:.1} s: {}", start.elapsed().as_secs_f64(), cmd.place);
            }
            if let Err(why) = result {
                failures.push(format!(
                    "{}: tiler {}\n  {why}",
                    cmd.place,
                    cmd.args.join(" ")
                ));
            } else if scripted.contains(&cmd.args) {
                via_scripts += 1;
            } else {
                ran += 1;
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        ran >= 15 && via_scripts >= 14 && compared >= 7,
        "only {ran} commands run, {via_scripts} found in the scripts and {compared} pictures \
         compared: is the extractor blind?"
    );
}

/// Runs (or, for a script's line, finds) one command.
fn check(
    root: &Path,
    scratch: &Path,
    cmd: &DocCommand,
    scripted: &[Vec<String>],
    compared: &mut usize,
) -> Result<(), String> {
    let mut args = cmd.args.clone();
    let sub = args.first().cloned().unwrap_or_default();
    // The input files it names exist.
    let output_at = args.iter().position(|a| a == "-o" || a == "--output");
    for (k, a) in args.iter().enumerate() {
        let input = [".sdl", ".dat", ".path", ".obj", ".3vn"]
            .iter()
            .any(|e| a.ends_with(e));
        if input && Some(k) != output_at.map(|o| o + 1) && !root.join(a).is_file() {
            return Err(format!("'{a}' does not exist"));
        }
    }
    if scripted.contains(&args) {
        return Ok(());
    }
    if sub == "compare"
        && args
            .iter()
            .any(|a| a.starts_with("docs/gallery/") || a.starts_with("docs/unit-figures/"))
    {
        if let Some(o) = output_at {
            if args[o + 1].starts_with("docs/") {
                return Err(
                    "a gallery or unit figure command that is not the script's line: \
                            copy it from scripts/gallery.sh or scripts/unit-figures.sh"
                        .into(),
                );
            }
        }
    }
    if sub == "view" {
        let out = Command::new(TILER)
            .args(&args)
            .current_dir(root)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        return if out.status.code() == Some(1) && err.contains("no display") {
            Ok(())
        } else {
            Err(format!(
                "without a display: exit {:?}, {err}",
                out.status.code()
            ))
        };
    }
    // Where the picture goes: into the scratch folder.
    let mut named = None;
    match output_at {
        Some(o) if o + 1 < args.len() && args[o + 1] != "-" => {
            let given = args[o + 1].clone();
            if Path::new(&given).is_absolute() {
                return Err("an absolute output path".into());
            }
            args[o + 1] = scratch.join(&given).to_string_lossy().into_owned();
            named = Some(given);
        }
        Some(_) => {}
        None if sub == "render" || sub == "compare" => {
            args.push("-o".into());
            args.push(
                scratch
                    .join(format!("default-{sub}.png"))
                    .to_string_lossy()
                    .into_owned(),
            );
        }
        None => {}
    }
    let out = Command::new(TILER)
        .args(&args)
        .current_dir(root)
        .output()
        .unwrap();
    if !out.status.success() {
        return Err(format!(
            "exit {:?}: {}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    // A committed output must be what the command makes today.
    if let Some(given) = named.filter(|g| !g.contains('%') && tracked(root, g)) {
        let want = std::fs::read(root.join(&given)).unwrap();
        let got = std::fs::read(scratch.join(&given)).map_err(|e| e.to_string())?;
        if want != got {
            return Err(format!(
                "{given} is out of step with the code: \
                 run the command, look at the picture, commit it"
            ));
        }
        *compared += 1;
    }
    Ok(())
}

#[test]
fn the_extractor_reads_blocks_continuations_and_comments() {
    let doc = concat!(
        "text\n\n    tiler render a.sdl -o b.png\n\n```\n",
        "tiler compare s.sdl --vary \"x=a b,c\" \\\n    --size 8x8   # note\n```\n",
        "    tiler render [SCENE]\n    $ tiler probe --pixel 1,2\n  tiler not code\n",
    );
    let cmds = commands_in("d.md", doc);
    let args: Vec<String> = cmds.iter().map(|c| c.args.join("|")).collect();
    assert_eq!(
        args,
        [
            "render|a.sdl|-o|b.png",
            "compare|s.sdl|--vary|x=a b,c|--size|8x8",
            "probe|--pixel|1,2"
        ]
    );
    assert_eq!(cmds[0].place, "d.md:3");
    assert_eq!(shell_words("a 'b c' \"d\"e"), ["a", "b c", "de"]);
}
