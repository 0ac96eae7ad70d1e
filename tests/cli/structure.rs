//! The size rules of ARCHITECTURE.md, held against the code (issue 17): no
//! non-test source file over 800 lines, no function over 100 lines, in the
//! binary (`src/`), the core (`crates/ascent-core/src/`) and the Python bindings (`python/src/`).
//!
//! A function's length runs from the line of its `fn` to the line of its
//! closing brace. Test code is left out: files named `tests.rs` or under a
//! `tests/` folder, and any item marked `#[cfg(test)]`. The scanner knows
//! Rust's comments, strings (raw too), character literals and lifetimes, so
//! braces inside them are not counted.

use std::path::{Path, PathBuf};

const MAX_FILE_LINES: usize = 800;
const MAX_FN_LINES: usize = 100;

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> =
        std::fs::read_dir(dir).expect("source folder readable").flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if p.is_dir() {
            if name != "tests" {
                sources(&p, out);
            }
        } else if name.ends_with(".rs") && name != "tests.rs" {
            out.push(p);
        }
    }
}

/// The code with comments removed and the insides of string and character
/// literals blanked, newlines kept (so line numbers stay right).
fn code_only(text: &str) -> Vec<char> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::with_capacity(c.len());
    let mut i = 0;
    let keep_newlines = |out: &mut Vec<char>, s: &[char]| out.extend(s.iter().filter(|&&ch| ch == '\n'));
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let (start, mut depth) = (i, 0usize);
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            keep_newlines(&mut out, &c[start..i.min(c.len())]);
        } else if c[i] == 'r' && (next == Some('"') || next == Some('#')) && (i == 0 || !is_ident(c[i - 1])) {
            // A raw string r"…", r#"…"#: ends at a quote followed by as many #.
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let start = j;
            j += 1;
            while j < c.len() && !(c[j] == '"' && (0..hashes).all(|k| c.get(j + 1 + k) == Some(&'#'))) {
                j += 1;
            }
            keep_newlines(&mut out, &c[start..j.min(c.len())]);
            out.extend(['"', '"']);
            i = j + 1 + hashes;
        } else if c[i] == '"' {
            let start = i;
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            keep_newlines(&mut out, &c[start..i.min(c.len())]);
            out.extend(['"', '"']);
            i += 1;
        } else if c[i] == '\'' {
            // A character literal ('x', '\n', '\u{7f}') or a lifetime ('a).
            if next == Some('\\') {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                out.extend(['\'', '\'']);
                i += 1;
            } else if c.get(i + 2) == Some(&'\'') {
                out.extend(['\'', '\'']);
                i += 3;
            } else {
                out.push(c[i]);
                i += 1;
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn is_ident(ch: char) -> bool {
    ch.is_alphanumeric() || ch == '_'
}

/// The index just past the brace that closes the one at `open`.
fn matching(code: &[char], open: usize) -> usize {
    let mut depth = 0usize;
    for (k, &ch) in code.iter().enumerate().skip(open) {
        match ch {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return k + 1;
                }
            }
            _ => {}
        }
    }
    code.len()
}

fn line_of(code: &[char], at: usize) -> usize {
    1 + code[..at.min(code.len())].iter().filter(|&&ch| ch == '\n').count()
}

/// (name, first line, length in lines) of every non-test function.
fn functions(code: &[char]) -> Vec<(String, usize, usize)> {
    let mut found = Vec::new();
    let mut i = 0;
    while i < code.len() {
        let rest: String = code[i..(i + 12).min(code.len())].iter().collect();
        let boundary = i == 0 || !is_ident(code[i - 1]);
        if boundary && rest.starts_with("#[cfg(test)]") {
            // Skip the marked item whole: up to its body's closing brace or its `;`.
            let mut j = i + 12;
            while j < code.len() && code[j] != '{' && code[j] != ';' {
                j += 1;
            }
            i = if j < code.len() && code[j] == '{' { matching(code, j) } else { j + 1 };
            continue;
        }
        if boundary && rest.starts_with("fn") && code.get(i + 2).is_some_and(|c| c.is_whitespace()) {
            let name: String =
                code[i + 2..].iter().skip_while(|c| c.is_whitespace()).take_while(|&&c| is_ident(c)).collect();
            let mut j = i + 2;
            while j < code.len() && code[j] != '{' && code[j] != ';' {
                j += 1;
            }
            if j < code.len() && code[j] == '{' && !name.is_empty() {
                let end = matching(code, j);
                let (first, last) = (line_of(code, i), line_of(code, end.saturating_sub(1)));
                found.push((name, first, last - first + 1));
            }
            i += 2;
            continue;
        }
        i += 1;
    }
    found
}

#[test]
fn the_scanner_measures_what_it_should() {
    let src = "fn a() {\n  let s = \"}}}\";\n  let c = '}';\n  // }\n}\n#[cfg(test)]\nmod t {\n fn long() {\n\n\n }\n}\nfn b<'x>(v: &'x str) -> &'x str {\n  /* { */ r#\"{\"# ;\n  v\n}\n";
    let f = functions(&code_only(src));
    assert_eq!(f, vec![("a".to_string(), 1, 5), ("b".to_string(), 13, 4)]);
}

#[test]
fn no_source_file_over_800_lines_and_no_function_over_100() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["src", "crates/ascent-core/src", "python/src"] {
        sources(&root.join(dir), &mut files);
    }
    assert!(files.len() > 50, "the scan found the sources ({} files)", files.len());
    let mut faults = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).expect("source readable");
        let shown = path.strip_prefix(root).unwrap_or(path).display().to_string();
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            faults.push(format!("{shown}: {lines} lines (at most {MAX_FILE_LINES})"));
        }
        for (name, line, length) in functions(&code_only(&text)) {
            if length > MAX_FN_LINES {
                faults.push(format!("{shown}:{line}: fn {name} is {length} lines (at most {MAX_FN_LINES})"));
            }
        }
    }
    assert!(faults.is_empty(), "{} size faults:\n{}", faults.len(), faults.join("\n"));
}
