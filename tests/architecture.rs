//! The walls of `src/` (docs/architecture.md): every `crate::`, `super::` and `self::` path of
//! every file is mapped to the file that defines it (through the re-exports of `mod.rs`), and
//!
//! - a top-level folder or file imports only from lower layers ([`LAYERS`]);
//! - inside a folder with an order ([`FOLDER_LAYERS`]) the same holds between its parts;
//! - inside every folder, the import graph of its files and subfolders has no circle (Tarjan).
//!
//! Test modules (`#[cfg(test)] mod … { … }`) and comments are not read: the walls are the
//! shipped code's.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The top-level layers of `src/`, lowest first: a unit imports only from layers below its own.
const LAYERS: &[&[&str]] = &[
    &["math", "limits", "bounded_text"],
    &["error_code", "vocabulary"],
    &["geometry"],
    &["kinematics"],
    &["collision", "scenarios"],
    &["optimize"],
    &["motion"],
    &["pipeline"],
    &["benchmark", "mbm"],
    &["jobs", "plots"],
    &["view"],
    &["api"],
    &["cli"],
    &["lib", "main"],
];

/// Folders whose parts are layered too, lowest first (`mod` is the folder's `mod.rs`); parts
/// not named here are only held to the no-circle rule.
const FOLDER_LAYERS: &[(&str, &[&[&str]])] = &[
    ("kinematics", &[&["error"], &["robot"], &["ik"], &["resolved"], &["reach"], &["workspace"], &["mod"]]),
    ("motion", &[&["error", "trajectory"], &["timing"], &["endpoint"], &["search", "delivery"], &["mod"]]),
    (
        "api",
        &[
            &["errors"],
            &["arm_store"],
            &["http"],
            &["routes"],
            &["openapi_exact"],
            &["openapi"],
            &["http_metrics"],
            &["mod"],
        ],
    ),
];

/// A source tree: module path (`["motion", "timing"]`; `[]` is the crate root) → its file's
/// text and whether the file is a folder's `mod.rs` (or the crate root).
#[derive(Default)]
struct Tree {
    files: BTreeMap<Vec<String>, (String, bool)>,
}

impl Tree {
    /// Reads every `.rs` file under `src`.
    fn read(src: &Path) -> Tree {
        let mut tree = Tree::default();
        let mut stack = vec![src.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).expect("read src") {
                let path = entry.expect("entry").path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let rel = path.strip_prefix(src).expect("under src").with_extension("");
                    let mut segs: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
                    let face = matches!(segs.last().map(String::as_str), Some("mod" | "lib"));
                    if face {
                        segs.pop();
                    }
                    if segs == ["main"] {
                        // The binary: a crate of its own that sees the library as `eyrie::`.
                        continue;
                    }
                    let text = std::fs::read_to_string(&path).expect("read file");
                    tree.files.insert(segs, (text, face));
                }
            }
        }
        tree
    }

    /// From `(path, text)` pairs, paths as under `src/` (`"motion/mod.rs"`).
    fn from_files(files: &[(&str, &str)]) -> Tree {
        let mut tree = Tree::default();
        for (path, text) in files {
            let mut segs: Vec<String> = path.trim_end_matches(".rs").split('/').map(str::to_owned).collect();
            let face = matches!(segs.last().map(String::as_str), Some("mod" | "lib"));
            if face {
                segs.pop();
            }
            tree.files.insert(segs, ((*text).to_owned(), face));
        }
        tree
    }
}

/// The text without comments and without `#[cfg(test)]` modules.
fn shipped_code(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("#[cfg(test)]")
            && let Some(next) = lines.peek()
            && {
                let next = next.trim_start();
                (next.starts_with("mod ") || next.starts_with("pub mod ")) && next.ends_with('{')
            }
        {
            let indent = lines.peek().map_or(0, |l| l.len() - l.trim_start().len());
            lines.next();
            // Skip to the module's closing brace at the same indentation (rustfmt's layout).
            for inner in lines.by_ref() {
                let ind = inner.len() - inner.trim_start().len();
                if ind == indent && inner.trim_start().starts_with('}') {
                    break;
                }
            }
            continue;
        }
        if trimmed.starts_with("//") {
            continue;
        }
        let code = match line.find("//") {
            // A `//` inside a string (a URL) is rare in paths' lines; cutting there is harmless.
            Some(i) => &line[..i],
            None => line,
        };
        out.push_str(code);
        out.push('\n');
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Every path that starts with `crate`, `self`, `super` or (in a folder's face) a child module,
/// with `{a, b::c}` groups expanded, as segments.
fn paths_in(code: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if !(c.is_ascii_alphabetic() || c == '_') || (i > 0 && (is_ident(chars[i - 1]) || chars[i - 1] == ':')) {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && is_ident(chars[i]) {
            i += 1;
        }
        let word: String = chars[start..i].iter().collect();
        let rooted = matches!(word.as_str(), "crate" | "self" | "super") || children.contains(&word);
        if !(rooted && i + 1 < chars.len() && chars[i] == ':' && chars[i + 1] == ':') {
            continue;
        }
        let (paths, end) = parse_tail(&chars, i, vec![word]);
        out.extend(paths);
        i = end;
    }
    out
}

/// Reads `::seg::seg…` (and `::{…}` groups) after `prefix`; returns the paths and the end.
fn parse_tail(chars: &[char], mut i: usize, mut prefix: Vec<String>) -> (Vec<Vec<String>>, usize) {
    loop {
        if !(i + 1 < chars.len() && chars[i] == ':' && chars[i + 1] == ':') {
            return (vec![prefix], i);
        }
        i += 2;
        while i < chars.len() && chars[i].is_whitespace() {
            i += 1;
        }
        if i < chars.len() && chars[i] == '{' {
            let mut out = Vec::new();
            i += 1;
            loop {
                while i < chars.len() && (chars[i].is_whitespace() || chars[i] == ',') {
                    i += 1;
                }
                if i >= chars.len() || chars[i] == '}' {
                    return (if out.is_empty() { vec![prefix] } else { out }, i + 1);
                }
                let start = i;
                while i < chars.len() && (is_ident(chars[i]) || chars[i] == '*') {
                    i += 1;
                }
                let word: String = chars[start..i].iter().collect();
                let empty = word.is_empty();
                let mut inner = prefix.clone();
                if word != "self" && !word.is_empty() {
                    inner.push(word);
                }
                let (paths, end) = parse_tail(chars, i, inner);
                out.extend(paths);
                i = end;
                // Skip `as name` and anything else up to the next `,` or `}`.
                let mut depth = 0;
                while i < chars.len() {
                    match chars[i] {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => break,
                        _ => {}
                    }
                    i += 1;
                }
                if start == i && empty {
                    i += 1;
                }
            }
        }
        let start = i;
        while i < chars.len() && (is_ident(chars[i]) || chars[i] == '*') {
            i += 1;
        }
        if start == i {
            return (vec![prefix], i);
        }
        prefix.push(chars[start..i].iter().collect());
    }
}

/// The module's declared child modules (`mod x;` / `pub mod x;`).
fn children_of(code: &str) -> BTreeSet<String> {
    code.lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l.strip_prefix("pub ").or_else(|| l.strip_prefix("pub(crate) ")).unwrap_or(l);
            l.strip_prefix("mod ").and_then(|r| r.strip_suffix(';')).map(str::to_owned)
        })
        .collect()
}

/// Absolute segments of `path` as seen from module `at` (`face`: `at` is a folder's face).
fn absolute(at: &[String], path: &[String], children: &BTreeSet<String>) -> Option<Vec<String>> {
    let mut base: Vec<String> = at.to_vec();
    let mut rest = path;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            rest = &rest[1..];
        }
        Some("self") => rest = &rest[1..],
        Some("super") => {
            while rest.first().map(String::as_str) == Some("super") {
                base.pop()?;
                rest = &rest[1..];
            }
        }
        Some(first) if children.contains(first) => {}
        _ => return None,
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

/// Files that import each other: `from` module → `to` modules (each a file of the tree).
struct Graph {
    edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
}

impl Graph {
    fn of(tree: &Tree) -> Graph {
        // Re-exports of each face: name → absolute path of what it names.
        let mut reexports: BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>> = BTreeMap::new();
        let mut code_of = BTreeMap::new();
        for (module, (text, face)) in &tree.files {
            let code = shipped_code(text);
            let children = if *face { children_of(&code) } else { BTreeSet::new() };
            let mut names = BTreeMap::new();
            for stmt in code.split(';') {
                let stmt = stmt.trim();
                let Some(body) = stmt.strip_prefix("pub use ").or_else(|| stmt.strip_prefix("pub(crate) use ")) else {
                    continue;
                };
                for path in paths_in(body, &children) {
                    if let (Some(last), Some(abs)) = (path.last(), absolute(module, &path, &children))
                        && last != "*"
                    {
                        names.insert(last.clone(), abs);
                    }
                }
                // `pub use x::y as z` names `z`.
                if let Some((_, alias)) = body.rsplit_once(" as ")
                    && let Some(path) = paths_in(body, &children).last()
                    && let Some(abs) = absolute(module, path, &children)
                {
                    names.insert(alias.trim().to_owned(), abs);
                }
            }
            reexports.insert(module.clone(), names);
            code_of.insert(module.clone(), (code, children, *face));
        }
        let resolve = |abs: &[String]| -> Option<Vec<String>> {
            let mut abs = abs.to_vec();
            for _ in 0..8 {
                let k = (0..=abs.len()).rev().find(|&k| tree.files.contains_key(&abs[..k]))?;
                let module = abs[..k].to_vec();
                match abs.get(k).and_then(|name| reexports.get(&module)?.get(name)) {
                    Some(target) if target.as_slice() != abs.as_slice() => {
                        let mut next = target.clone();
                        next.extend(abs[k + 1..].iter().cloned());
                        abs = next;
                    }
                    _ => return Some(module),
                }
            }
            None
        };
        let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
        for (module, (code, children, face)) in &code_of {
            let mut to = BTreeSet::new();
            for stmt in code.split_inclusive(';') {
                // A face's own `pub use` only hands names on: resolved through it, not from it.
                let trimmed = stmt.trim_start();
                if *face && (trimmed.starts_with("pub use ") || trimmed.starts_with("pub(crate) use ")) {
                    continue;
                }
                for path in paths_in(stmt, children) {
                    if let Some(target) = absolute(module, &path, children).and_then(|abs| resolve(&abs)) {
                        // A path that stops at a face names something defined in that `mod.rs`.
                        if &target != module {
                            to.insert(target);
                        }
                    }
                }
            }
            edges.insert(module.clone(), to);
        }
        Graph { edges }
    }
}

/// The part of `folder` that module `m` lies in (a child file, a child folder, or `mod`).
fn part_of(folder: &[String], m: &[String]) -> Option<String> {
    if !m.starts_with(folder) {
        return None;
    }
    match m.get(folder.len()) {
        None => Some(if folder.is_empty() { "lib".to_owned() } else { "mod".to_owned() }),
        Some(child) => Some(child.clone()),
    }
}

/// Circles (strongly connected components of two or more) of a directed graph (Tarjan).
fn circles(nodes: &BTreeSet<String>, edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        next: usize,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(v: &'a str, s: &mut State<'a>) {
        s.index.insert(v, s.next);
        s.low.insert(v, s.next);
        s.next += 1;
        s.stack.push(v);
        s.on_stack.insert(v);
        if let Some(targets) = s.edges.get(v) {
            for w in targets {
                let w = w.as_str();
                if !s.index.contains_key(w) {
                    visit(w, s);
                    let low = s.low[v].min(s.low[w]);
                    s.low.insert(v, low);
                } else if s.on_stack.contains(w) {
                    let low = s.low[v].min(s.index[w]);
                    s.low.insert(v, low);
                }
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.to_owned());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.out.push(component);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in nodes {
        if !s.index.contains_key(v.as_str()) {
            visit(v, &mut s);
        }
    }
    s.out
}

fn layer_of(layers: &[&[&str]], part: &str) -> Option<usize> {
    layers.iter().position(|l| l.contains(&part))
}

/// Every broken wall of `tree`, one line each.
fn violations(tree: &Tree, layers: &[&[&str]], folder_layers: &[(&str, &[&[&str]])]) -> Vec<String> {
    let graph = Graph::of(tree);
    let mut out = Vec::new();
    // Every folder: the parts' graph has no circle; where layered, no import runs up.
    let folders: BTreeSet<Vec<String>> =
        tree.files.iter().filter(|(_, (_, face))| *face).map(|(m, _)| m.clone()).collect();
    for folder in &folders {
        let mut nodes = BTreeSet::new();
        let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        let name = folder.join("/");
        let order: Option<&[&[&str]]> = if folder.is_empty() {
            Some(layers)
        } else {
            folder_layers.iter().find(|(f, _)| *f == name).map(|(_, l)| *l)
        };
        for (from, targets) in &graph.edges {
            let Some(a) = part_of(folder, from) else { continue };
            nodes.insert(a.clone());
            for to in targets {
                let Some(b) = part_of(folder, to) else { continue };
                if a == b {
                    continue;
                }
                nodes.insert(b.clone());
                edges.entry(a.clone()).or_default().insert(b.clone());
                if let Some(order) = order {
                    match (layer_of(order, &a), layer_of(order, &b)) {
                        (Some(la), Some(lb)) if lb >= la => out.push(format!(
                            "{} imports {} in {}/: `{b}` is not below `{a}`",
                            from.join("::"),
                            to.join("::"),
                            if name.is_empty() { "src" } else { &name }
                        )),
                        (None, _) | (_, None) if folder.is_empty() => {
                            out.push(format!("src/: `{a}` or `{b}` has no layer in the architecture"))
                        }
                        _ => {}
                    }
                }
            }
        }
        for circle in circles(&nodes, &edges) {
            out.push(format!("circle in {}/: {}", if name.is_empty() { "src" } else { &name }, circle.join(" ↔ ")));
        }
    }
    out.sort();
    out.dedup();
    out
}

#[test]
fn src_keeps_its_walls() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let tree = Tree::read(&src);
    assert!(tree.files.len() > 100, "read {} files under src/", tree.files.len());
    let broken = violations(&tree, LAYERS, FOLDER_LAYERS);
    assert!(broken.is_empty(), "docs/architecture.md's walls are broken:\n{}", broken.join("\n"));
}

#[test]
fn tarjan_finds_exactly_the_planted_circles() {
    let nodes: BTreeSet<String> = ["a", "b", "c", "d", "e", "f"].iter().map(|s| (*s).to_owned()).collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (x, y) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "e"), ("e", "d"), ("f", "a")] {
        edges.entry(x.to_owned()).or_default().insert(y.to_owned());
    }
    let mut found = circles(&nodes, &edges);
    found.sort();
    assert_eq!(found, vec![vec!["a", "b", "c"], vec!["d", "e"]]);
    edges.get_mut("c").expect("c").remove("a");
    edges.get_mut("e").expect("e").remove("d");
    assert!(circles(&nodes, &edges).is_empty());
}

/// A small synthetic crate: `low/` below `high/`, with a planted upward import, a planted
/// circle inside `low/` that runs through a face's re-export, and clean imports around them.
#[test]
fn the_checker_reports_planted_violations_and_nothing_else() {
    let layers: &[&[&str]] = &[&["low"], &["high"], &["lib"]];
    let clean = [
        ("lib.rs", "pub mod high;\npub mod low;\n"),
        ("low/mod.rs", "pub mod a;\npub mod b;\npub use a::Alpha;\n"),
        ("low/a.rs", "pub struct Alpha;\n"),
        ("low/b.rs", "use super::Alpha;\n// use crate::high::Top; (a comment is not an import)\npub struct Beta;\n"),
        ("high/mod.rs", "pub mod top;\n"),
        ("high/top.rs", "use crate::low::{Alpha, b::Beta};\npub struct Top;\n"),
    ];
    let tree = Tree::from_files(&clean);
    assert_eq!(violations(&tree, layers, &[]), Vec::<String>::new());
    let graph = Graph::of(&tree);
    let s = |v: &[&str]| v.iter().map(|x| (*x).to_owned()).collect::<Vec<_>>();
    assert_eq!(graph.edges[&s(&["high", "top"])], BTreeSet::from([s(&["low", "a"]), s(&["low", "b"])]));
    assert_eq!(graph.edges[&s(&["low", "b"])], BTreeSet::from([s(&["low", "a"])]), "through the re-export");

    // Planted: `low/a.rs` takes from `high/` (up a layer) and from `b` (a circle a ↔ b).
    let mut planted = clean;
    planted[2] = ("low/a.rs", "use crate::high::top::Top;\nuse super::b::Beta;\npub struct Alpha;\n");
    let broken = violations(&Tree::from_files(&planted), layers, &[]);
    assert_eq!(
        broken,
        vec![
            "circle in low/: a ↔ b".to_owned(),
            "circle in src/: high ↔ low".to_owned(),
            "low::a imports high::top in src/: `high` is not below `low`".to_owned(),
        ]
    );

    // Planted inside a test module only: not the shipped code, not a wall.
    let mut in_tests = clean;
    in_tests[2] = ("low/a.rs", "pub struct Alpha;\n\n#[cfg(test)]\nmod tests {\n    use crate::high::top::Top;\n}\n");
    assert_eq!(violations(&Tree::from_files(&in_tests), layers, &[]), Vec::<String>::new());

    // A folder's own order: `b` may not import `a` when `a` is layered above it.
    let order: &[(&str, &[&[&str]])] = &[("low", &[&["b"], &["a"]])];
    let broken = violations(&tree, layers, order);
    assert_eq!(broken, vec!["low::b imports low::a in low/: `a` is not below `b`".to_owned()]);
}
