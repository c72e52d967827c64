//! Architecture invariants that a grep can check (ARCHITECTURE.md, "Invariants"):
//! the pure core reads no clock, draws no randomness, opens no socket and starts no thread, and
//! only the format owners (`*/file.rs`) touch the file system. The simulator is held to the
//! same rules except that it draws seeded randomness (its seed is passed in). The pose maths of
//! the Robot Localisation Module is core too, and imports no OpenCV.

use std::path::{Path, PathBuf};

const CORE: &[&str] = &[
    "src/geometry.rs",
    "src/map",
    "src/mission",
    "src/plan",
    "src/control",
    "src/sim",
    "src/supervise",
    "src/toml_position.rs",
    // The Robot Localisation Module's pose maths; its OpenCV edge is the other files there.
    "src/vision/camera.rs",
    "src/vision/floor.rs",
    "src/vision/marker.rs",
    "src/vision/dictionary.rs",
    "src/vision/reference.rs",
];
const NEVER_IN_CORE: &[&str] = &[
    "Instant::now",
    "SystemTime",
    "std::net",
    "std::thread",
    "tokio",
    "rand::",
    "thread_rng",
    "from_entropy",
    "OsRng",
    "rand::rng()",
    "ratatui",
    "crossterm",
    "println!",
    "eprintln!",
    "opencv::",
];

fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            rust_files(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_owned());
    }
}

#[test]
fn the_core_does_no_io_and_reads_no_clock() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in CORE {
        rust_files(&root.join(dir), &mut files);
    }
    assert!(files.len() >= 10, "the core moved? found {files:?}");
    let mut breaches = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let is_format_owner = file.file_name().is_some_and(|n| n == "file.rs");
        let seeded_randomness_allowed = file.starts_with(root.join("src/sim"));
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for word in NEVER_IN_CORE {
                if *word == "rand::" && seeded_randomness_allowed {
                    continue;
                }
                if code.contains(word) {
                    breaches.push(format!("{}:{}: {word}", file.display(), i + 1));
                }
            }
            if !is_format_owner && code.contains("std::fs") {
                breaches.push(format!(
                    "{}:{}: std::fs outside a format owner",
                    file.display(),
                    i + 1
                ));
            }
        }
    }
    assert!(
        breaches.is_empty(),
        "core breaches:\n{}",
        breaches.join("\n")
    );
}

/// The console's state, update, key table and drawing, and the console model below it, are
/// pure too (ARCHITECTURE.md, invariant 10): only `tui::shell`, `tui::replay` and
/// `tui::engine` (which times replans) touch the clock, files or threads.
#[test]
fn the_console_core_does_no_io() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for file in [
        "src/tui/app.rs",
        "src/tui/action.rs",
        "src/tui/keymap.rs",
        "src/tui/view",
        "src/console",
    ] {
        rust_files(&root.join(file), &mut files);
    }
    assert!(files.len() >= 7, "the console moved? found {files:?}");
    let mut breaches = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for word in [
                "std::fs",
                "Instant",
                "SystemTime",
                "tokio",
                "std::thread",
                "std::env",
            ] {
                if code.contains(word) {
                    breaches.push(format!("{}:{}: {word}", file.display(), i + 1));
                }
            }
        }
    }
    assert!(breaches.is_empty(), "{}", breaches.join("\n"));
}

/// The module dependency table that ARCHITECTURE.md states ("Module dependencies"): for each
/// top-level module under `src/`, the modules it may name as `crate::...`. Read from the
/// document, so the page and the check cannot drift apart.
fn stated_dependencies(root: &Path) -> std::collections::BTreeMap<String, Vec<String>> {
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let section = text
        .split("## Module dependencies")
        .nth(1)
        .expect("ARCHITECTURE.md has a \"Module dependencies\" section");
    let block = section
        .split("```")
        .nth(1)
        .expect("the section holds its table in a fenced block");
    let mut table = std::collections::BTreeMap::new();
    for line in block.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let (module, uses) = line.split_once(':').unwrap_or_else(|| {
            panic!("ARCHITECTURE.md table line {line:?}: expected `module: uses`")
        });
        let uses = uses
            .split(',')
            .map(str::trim)
            .filter(|u| !u.is_empty() && *u != "-")
            .map(String::from)
            .collect();
        table.insert(module.trim().to_string(), uses);
    }
    table
}

/// The top-level modules that each line of `code` names as `crate::module` (also inside a
/// grouped `crate::{a::X, b}`); comments are not code.
fn crate_paths_in(code: &str) -> Vec<String> {
    let code = code.split("//").next().unwrap_or("");
    let mut names = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        let after = &rest[at + "crate::".len()..];
        if let Some(group) = after.strip_prefix('{') {
            let mut depth = 1;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    _ => {}
                }
                if depth == 0 || (depth == 1 && c == ',') {
                    names.push(item.trim().split("::").next().unwrap_or("").to_string());
                    item.clear();
                    if depth == 0 {
                        break;
                    }
                } else if depth >= 1 {
                    item.push(c);
                }
            }
        } else {
            let name: String = after
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            names.push(name);
        }
        rest = after;
    }
    names.retain(|n| !n.is_empty());
    names
}

/// Every `crate::` path in a module names only a module the table lets it use, every module
/// has a line, every stated use is a real one (the table is the graph, not a wish), and the
/// table has no cycle, so dependencies point one way (the issue "The console an operator can
/// run a shift on": `net` and `tui` once imported each other).
#[test]
fn module_imports_follow_the_dependency_table_in_architecture_md() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let table = stated_dependencies(root);
    let mut modules = Vec::new();
    for entry in std::fs::read_dir(root.join("src")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if name != "lib" && name != "main" {
            modules.push((name, path));
        }
    }
    modules.sort();
    let mut problems = Vec::new();
    for (module, path) in &modules {
        let Some(allowed) = table.get(module) else {
            problems.push(format!("module `{module}` has no line in the table"));
            continue;
        };
        let mut files = Vec::new();
        rust_files(path, &mut files);
        let mut used = std::collections::BTreeSet::new();
        for file in &files {
            let text = std::fs::read_to_string(file).unwrap();
            for (i, line) in text.lines().enumerate() {
                for name in crate_paths_in(line) {
                    if name == *module {
                        continue;
                    }
                    if !allowed.contains(&name) {
                        problems.push(format!(
                            "{}:{}: `{module}` uses `{name}`, which the table does not allow",
                            file.display(),
                            i + 1
                        ));
                    }
                    used.insert(name);
                }
            }
        }
        for stated in allowed {
            if !used.contains(stated) {
                problems.push(format!(
                    "the table lets `{module}` use `{stated}`, which it does not"
                ));
            }
        }
    }
    for module in table.keys() {
        if !modules.iter().any(|(m, _)| m == module) {
            problems.push(format!("the table names `{module}`, which is no module"));
        }
    }
    // No cycle: repeatedly take out the modules whose uses are all taken out already.
    let mut left: Vec<&String> = table.keys().collect();
    let mut placed: Vec<&String> = Vec::new();
    while !left.is_empty() {
        let ready: Vec<&String> = left
            .iter()
            .copied()
            .filter(|m| {
                table[*m]
                    .iter()
                    .all(|u| placed.contains(&u) || !table.contains_key(u))
            })
            .collect();
        if ready.is_empty() {
            problems.push(format!("the table has a cycle among {left:?}"));
            break;
        }
        left.retain(|m| !ready.contains(m));
        placed.extend(ready);
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn crate_paths_are_read_from_plain_and_grouped_imports() {
    assert_eq!(crate_paths_in("use crate::map::{Map, NodeIdx};"), ["map"]);
    assert_eq!(
        crate_paths_in("use crate::{central::Central, sim::{World, Floor}, geometry};"),
        ["central", "sim", "geometry"]
    );
    assert_eq!(
        crate_paths_in("let x = crate::plan::verify(a); // crate::tui"),
        ["plan"]
    );
    assert!(crate_paths_in("//! see crate::net").is_empty());
}
