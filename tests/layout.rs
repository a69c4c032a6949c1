//! The code's shape, checked like its physics (docs/design.md, "Layout"): sph-core's top-level
//! modules import each other without a cycle, no non-test function is longer than 150 lines,
//! and no source cites a document outside the repository.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const LONGEST_FUNCTION: usize = 150;

/// Every file under `dir` whose extension is one of `extensions`, sorted (none if `dir` is
/// missing).
fn files_under(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| extensions.iter().any(|x| e == *x)) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    files_under(dir, &["rs"])
}

/// The workspace's source folders: every crate's src/, the facade's src/, tests/, examples/
/// and benches/.
fn workspace_sources() -> Vec<PathBuf> {
    let root = Path::new(ROOT);
    let mut dirs: Vec<PathBuf> = ["src", "tests", "examples", "benches"].iter().map(|d| root.join(d)).collect();
    for entry in std::fs::read_dir(root.join("crates")).unwrap() {
        dirs.push(entry.unwrap().path().join("src"));
    }
    dirs.iter().filter(|d| d.is_dir()).flat_map(|d| rust_files(d)).collect()
}

/// `src` with comments, string and char literals blanked (lines kept), so that braces and
/// paths are only the code's.
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let blank = |out: &mut Vec<u8>, s: &[u8]| out.extend(s.iter().map(|&c| if c == b'\n' { b'\n' } else { b' ' }));
    let mut i = 0;
    while i < b.len() {
        let rest = &b[i..];
        let end = if rest.starts_with(b"//") {
            rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len())
        } else if rest.starts_with(b"/*") {
            rest.windows(2).position(|w| w == b"*/").map_or(rest.len(), |k| k + 2)
        } else if rest[0] == b'r' && (rest.starts_with(b"r\"") || rest.starts_with(b"r#")) && !ident_before(b, i) {
            let hashes = rest[1..].iter().take_while(|&&c| c == b'#').count();
            if rest.get(1 + hashes) != Some(&b'"') {
                0
            } else {
                let close: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
                let start = 2 + hashes;
                rest[start..]
                    .windows(close.len())
                    .position(|w| w == close)
                    .map_or(rest.len(), |k| start + k + close.len())
            }
        } else if rest[0] == b'"' {
            let mut k = 1;
            while k < rest.len() && rest[k] != b'"' {
                k += if rest[k] == b'\\' { 2 } else { 1 };
            }
            k + 1
        } else if rest[0] == b'\'' && rest.get(1) == Some(&b'\\') {
            rest[2..].iter().position(|&c| c == b'\'').map_or(rest.len(), |k| k + 3)
        } else if rest[0] == b'\'' && rest.get(2) == Some(&b'\'') {
            3
        } else {
            0
        };
        if end == 0 {
            out.push(b[i]);
            i += 1;
        } else {
            let end = end.min(rest.len());
            blank(&mut out, &rest[..end]);
            i += end;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn ident_before(b: &[u8], i: usize) -> bool {
    i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')
}

/// The code of `path` before its `#[cfg(test)] mod …` (the unit tests are left out).
fn non_test_code(path: &Path) -> String {
    let code = code_only(&std::fs::read_to_string(path).unwrap());
    let lines: Vec<&str> = code.lines().collect();
    let cut = (0..lines.len()).find(|&k| {
        lines[k].trim() == "#[cfg(test)]" && lines.get(k + 1).is_some_and(|l| l.trim_start().starts_with("mod "))
    });
    lines[..cut.unwrap_or(lines.len())].join("\n")
}

/// The name a function definition on `line` declares, if any.
fn function_name(line: &str) -> Option<&str> {
    let mut words = line.split_whitespace().peekable();
    while let Some(&w) = words.peek() {
        if w == "pub" || w.starts_with("pub(") || matches!(w, "const" | "async" | "unsafe" | "extern") {
            words.next();
        } else {
            break;
        }
    }
    if words.next()? != "fn" {
        return None;
    }
    let name = words.next()?;
    Some(&name[..name.find(['(', '<']).unwrap_or(name.len())])
}

/// (lines, function, file:line) of every non-test function with a body.
fn function_lengths(path: &Path) -> Vec<(usize, String, String)> {
    let code = non_test_code(path);
    let lines: Vec<&str> = code.lines().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        let Some(name) = function_name(lines[k]) else {
            k += 1;
            continue;
        };
        let (mut depth, mut opened, mut j) = (0i32, false, k);
        'scan: while j < lines.len() {
            for c in lines[j].chars() {
                match c {
                    '{' => (depth, opened) = (depth + 1, true),
                    '}' => depth -= 1,
                    ';' if !opened => break 'scan,
                    _ => {}
                }
                if opened && depth == 0 {
                    break 'scan;
                }
            }
            j += 1;
        }
        if opened {
            out.push((j - k + 1, name.to_owned(), format!("{}:{}", path.display(), k + 1)));
        }
        k = if opened { j + 1 } else { k + 1 };
    }
    out
}

#[test]
fn no_function_is_longer_than_150_lines() {
    let mut lengths: Vec<_> = workspace_sources().iter().flat_map(|p| function_lengths(p)).collect();
    lengths.sort_by_key(|l| std::cmp::Reverse(l.0));
    assert!(lengths.len() > 500, "the scan found only {} functions", lengths.len());
    println!("longest functions:");
    for (n, name, at) in lengths.iter().take(5) {
        println!("  {n:4} lines  {name}  ({at})");
    }
    let long: Vec<_> = lengths.iter().filter(|l| l.0 > LONGEST_FUNCTION).collect();
    assert!(long.is_empty(), "functions longer than {LONGEST_FUNCTION} lines: {long:?}");
}

/// sph-core's top-level module of each file, and the top-level modules it names through
/// `crate::` or `super::` paths.
fn module_imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(ROOT).join("crates/sph-core/src");
    let mut modules: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let tops: BTreeSet<String> = std::fs::read_dir(&src)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir() || p.file_name().is_some_and(|n| n != "lib.rs"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for path in rust_files(&src) {
        let rel = path.strip_prefix(&src).unwrap();
        let mut parts: Vec<String> =
            rel.iter().map(|s| s.to_string_lossy().trim_end_matches(".rs").to_owned()).collect();
        if parts.len() == 1 && parts[0] == "lib" {
            continue;
        }
        let top = parts[0].clone();
        if parts.last().is_some_and(|p| p == "mod") {
            parts.pop();
        }
        let code = non_test_code(&path);
        let imports = modules.entry(top.clone()).or_default();
        for (k, _) in code.match_indices("crate::") {
            let tail = &code[k + 7..];
            let name: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if name.is_empty() {
                // `crate::{a, b::c}`: every name in the braces.
                let group = &tail[1..tail.find('}').unwrap_or(tail.len())];
                for item in group.split(',') {
                    let name = item.trim().split("::").next().unwrap_or("").to_owned();
                    if tops.contains(&name) {
                        imports.insert(name);
                    }
                }
            } else if tops.contains(&name) {
                imports.insert(name);
            }
        }
        // `super::` from a file directly in src/ is the crate root: its names are top-level.
        if parts.len() == 1 {
            for (k, _) in code.match_indices("super::") {
                let name: String = code[k + 7..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if tops.contains(&name) {
                    imports.insert(name);
                }
            }
        }
        imports.remove(&top);
    }
    modules
}

#[test]
fn the_engine_modules_import_each_other_without_a_cycle() {
    let imports = module_imports();
    assert!(imports.len() > 10 && imports["model"].contains("scene"), "the scan misread the crate: {imports:?}");
    // Depth-first search with colours: a grey module met again closes a cycle.
    fn visit<'a>(
        m: &'a str,
        imports: &'a BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<&'a str, bool>,
        path: &mut Vec<&'a str>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(true) => return None,
            Some(false) => {
                let start = path.iter().position(|&p| p == m).unwrap();
                return Some(path[start..].iter().chain([&m]).map(|s| s.to_string()).collect());
            }
            None => {}
        }
        state.insert(m, false);
        path.push(m);
        for next in imports.get(m).into_iter().flatten() {
            if let Some(cycle) = visit(next, imports, state, path) {
                return Some(cycle);
            }
        }
        path.pop();
        state.insert(m, true);
        None
    }
    let mut state = BTreeMap::new();
    for m in imports.keys() {
        if let Some(cycle) = visit(m, &imports, &mut state, &mut Vec::new()) {
            panic!("import cycle among sph-core's modules: {}", cycle.join(" → "));
        }
    }
    println!("sph-core's modules, each after what it imports:");
    for (m, deps) in &imports {
        println!("  {m:<12} ← {}", deps.iter().cloned().collect::<Vec<_>>().join(", "));
    }
}

#[test]
fn no_source_cites_a_document_outside_the_repository() {
    let root = Path::new(ROOT);
    let mut files = workspace_sources();
    for dir in ["scenes", "scripts", "docs", "shaders", "crates/sph-py/python", "crates/sph-py/tests"] {
        files.extend(files_under(&root.join(dir), &["toml", "sh", "md", "py", "pyi", "wgsl"]));
    }
    files.push(root.join("README.md"));
    // This file names the patterns it looks for.
    let this = root.join("tests/layout.rs");
    let patterns = [concat!("SPEC", " §"), concat!("SPEC", ".md"), concat!("validation", " notes §")];
    let offenders: Vec<String> = files
        .iter()
        .filter(|p| **p != this)
        .flat_map(|p| {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            let rel = p.strip_prefix(root).unwrap().display().to_string();
            text.lines()
                .enumerate()
                .filter(|(_, l)| patterns.iter().any(|pat| l.contains(pat)))
                .map(move |(n, _)| format!("{rel}:{}", n + 1))
                .collect::<Vec<_>>()
        })
        .collect();
    assert!(files.len() > 100, "the scan found only {} files", files.len());
    assert!(offenders.is_empty(), "these lines cite a document that is not in the repository: {offenders:?}");
}
