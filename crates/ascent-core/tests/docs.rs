//! Repository documentation checks: every equation cited in the sources has
//! its entry in `docs/equations.md`, the document's own links resolve, and
//! the vehicle file embedded in the crate is the one users see in
//! `vehicles/`.
//!
//! These read the repository at test time (from `CARGO_MANIFEST_DIR`), so
//! they belong to the repository, not to the published crate: the package
//! excludes this file.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The repository root: two levels above this crate's manifest.
fn repo_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    assert!(
        root.join("docs/equations.md").is_file() && root.join("crates/ascent-core/Cargo.toml").is_file(),
        "not inside the ascent repository: {} has no docs/equations.md",
        root.display()
    );
    root
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Every citation `S0-n`, `S2-n` or `S2-c.n` in `text`, as the shell's
/// `grep -oE "S[02]-[0-9]+(\.[0-9]+)?"` finds them: in "S2-4.22…4.27" only
/// the first is a citation token.
fn citations(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let digits = |mut i: usize| {
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        (i > start).then_some(i)
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i + 3 < b.len() {
        if b[i] == b'S' && (b[i + 1] == b'0' || b[i + 1] == b'2') && b[i + 2] == b'-' {
            if let Some(mut end) = digits(i + 3) {
                if end < b.len() && b[end] == b'.' {
                    if let Some(e) = digits(end + 1) {
                        end = e;
                    }
                }
                out.push(text[i..end].to_string());
                i = end;
                continue;
            }
        }
        i += 1;
    }
    out
}

/// All `.rs` files under `dir`, skipping build output and hidden folders.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = fs::read_dir(dir).unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()));
    for entry in entries {
        let path = entry.expect("directory entry").path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_dir() {
            if name != "target" && !name.starts_with('.') {
                rust_files(&path, out);
            }
        } else if name.ends_with(".rs") {
            out.push(path);
        }
    }
}

/// The citations that have an entry: headings `### S2-4.9 — title`.
fn entries(doc: &str) -> BTreeMap<String, usize> {
    let mut found = BTreeMap::new();
    for (n, line) in doc.lines().enumerate() {
        if let Some(rest) = line.strip_prefix("### ") {
            let id = rest.split_whitespace().next().unwrap_or("");
            if citations(id).first().map(String::as_str) == Some(id) {
                let before = found.insert(id.to_string(), n + 1);
                assert!(before.is_none(), "docs/equations.md: two entries for {id}");
            }
        }
    }
    found
}

/// GitHub's anchor for a heading: lower case, punctuation other than `-`
/// and `_` dropped, spaces to `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == '-' || *c == '_' || *c == ' ')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

#[test]
fn citation_tokens_are_read_as_grep_reads_them() {
    assert_eq!(
        citations("(S0-14) and S2-4.9, S2-4.22…4.27, S2-1.10; not S1-3 nor S2- nor S2-x"),
        ["S0-14", "S2-4.9", "S2-4.22", "S2-1.10"]
    );
    assert_eq!(citations("S2-5.30."), ["S2-5.30"]);
}

#[test]
fn every_cited_equation_has_an_entry_in_docs_equations_md() {
    let root = repo_root();
    let doc = read(&root.join("docs/equations.md"));
    let have = entries(&doc);

    let mut files = Vec::new();
    rust_files(&root, &mut files);
    files.sort();
    let mut cited: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in &files {
        let rel = file.strip_prefix(&root).unwrap_or(file).display().to_string();
        for c in citations(&read(file)) {
            cited.entry(c).or_default().insert(rel.clone());
        }
    }
    // The scan must have seen the core's sources, or the check is empty.
    assert!(
        cited.get("S2-4.9").is_some_and(|f| f.iter().any(|p| p.contains("estimate"))),
        "the scan of {} found no citation in the estimators ({} .rs files)",
        root.display(),
        files.len()
    );

    let missing: Vec<String> = cited
        .iter()
        .filter(|(c, _)| !have.contains_key(*c))
        .map(|(c, f)| format!("{c} (cited in {})", f.iter().cloned().collect::<Vec<_>>().join(", ")))
        .collect();
    assert!(missing.is_empty(), "docs/equations.md has no `### <id> — title` entry for:\n  {}", missing.join("\n  "));
}

#[test]
fn links_inside_docs_equations_md_resolve() {
    let doc = read(&repo_root().join("docs/equations.md"));
    let mut in_code = false;
    let mut anchors = BTreeSet::new();
    for line in doc.lines() {
        if line.starts_with("```") {
            in_code = !in_code;
        } else if !in_code && line.starts_with('#') {
            anchors.insert(anchor(line.trim_start_matches('#')));
        }
    }
    let mut broken = Vec::new();
    for part in doc.split("](#").skip(1) {
        let target = part.split(')').next().unwrap_or("");
        if !anchors.contains(target) {
            broken.push(target.to_string());
        }
    }
    assert!(broken.is_empty(), "docs/equations.md links to missing headings: {broken:?}");
}

#[test]
fn embedded_default_vehicle_is_the_users_vehicles_zmap_toml() {
    let root = repo_root();
    let user = fs::read(root.join("vehicles/zmap.toml")).expect("vehicles/zmap.toml");
    let crate_copy = fs::read(root.join("crates/ascent-core/vehicles/zmap.toml")).expect("crate copy");
    assert!(
        user == crate_copy,
        "crates/ascent-core/vehicles/zmap.toml (embedded as file::ZMAP_TOML) differs from \
         vehicles/zmap.toml: copy one over the other"
    );
    assert_eq!(ascent_core::ZMAP_TOML.as_bytes(), &user[..]);
}

/// The packaged crate's tests read their vehicle files from
/// `crates/ascent-core/tests/data/` (inside the crate, so that the unpacked
/// `.crate` builds and runs them); each is a copy of a repository file that
/// the binary's tests, the benches and the documents use. The copies must not
/// drift from the originals; nor may the crate's copies of the license texts.
#[test]
fn the_crates_test_data_are_the_repositorys_files() {
    let root = repo_root();
    let copies = [
        ("crates/ascent-core/tests/data/falcon9.toml", "vehicles/falcon9.toml"),
        ("crates/ascent-core/tests/data/falcon9-like.toml", "tests/data/falcon9-like.toml"),
        ("crates/ascent-core/tests/data/zmap-weak-kick.toml", "tests/data/zmap-weak-kick.toml"),
        ("crates/ascent-core/tests/data/reference-flight.toml", "tests/data/reference-flight.toml"),
        ("crates/ascent-core/LICENSE-MIT", "LICENSE-MIT"),
        ("crates/ascent-core/LICENSE-APACHE", "LICENSE-APACHE"),
    ];
    let mut differ = Vec::new();
    for (copy, original) in copies {
        let a = fs::read(root.join(copy)).unwrap_or_else(|e| panic!("cannot read {copy}: {e}"));
        let b = fs::read(root.join(original)).unwrap_or_else(|e| panic!("cannot read {original}: {e}"));
        if a != b {
            differ.push(format!("{copy} differs from {original}: cp {original} {copy}"));
        }
    }
    // Every file in the crate's data directory is one of the listed copies.
    let listed: BTreeSet<&str> =
        copies.iter().filter_map(|(c, _)| c.strip_prefix("crates/ascent-core/tests/data/")).collect();
    for entry in fs::read_dir(root.join("crates/ascent-core/tests/data")).expect("tests/data") {
        let name = entry.expect("entry").file_name().to_string_lossy().into_owned();
        if !listed.contains(name.as_str()) {
            differ.push(format!("crates/ascent-core/tests/data/{name} is not listed as a copy here"));
        }
    }
    assert!(differ.is_empty(), "{differ:#?}");
}
