//! Architecture invariants, checked on the source tree: the layers of `server/src` (imports point
//! down only, no import circle between files), the pure core's freedom from IO crates, a `//!`
//! paragraph atop every module, and no function of the server or the benchmarks over 100 lines
//! outside tests.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers of `server/src`, bottom first: a folder's modules may import their own folder and
/// the folders of lower layers, nothing else. (The same table stands in `lib.rs` and
/// `ARCHITECTURE.md`.)
const LAYERS: &[(&str, u8)] = &[
    ("logic", 1),
    ("guest", 2),
    ("domain", 3),
    ("store", 4),
    ("llm", 4),
    ("app", 5),
    ("edge", 6),
];

fn server_src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn imports_point_down_the_layers() {
    let found = Tree::read(&server_src()).layer_violations();
    assert!(
        found.is_empty(),
        "imports that point up or across the layers (see the table in lib.rs):\n{}",
        found.join("\n")
    );
}

#[test]
fn no_import_circle_between_the_servers_files() {
    let circles = Tree::read(&server_src()).circles();
    assert!(
        circles.is_empty(),
        "import circles between files (a module and its own submodules excepted):\n{}",
        circles
            .iter()
            .map(|c| c.join(" -> "))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn every_folder_of_the_server_is_a_layer() {
    for entry in std::fs::read_dir(server_src()).expect("server/src") {
        let path = entry.expect("entry").path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            assert!(
                LAYERS.iter().any(|(folder, _)| *folder == name),
                "server/src/{name} is in no layer: add it to the table (and to lib.rs)"
            );
        } else {
            assert!(
                name == "lib.rs" || name == "main.rs",
                "server/src/{name}: every module lives in a layer's folder"
            );
        }
    }
}

/// The checks themselves catch what they are for: an upward import planted in a small tree,
/// one across a layer, and a circle between two files.
#[test]
fn the_layer_check_finds_a_planted_upward_import_and_a_circle() {
    let dir = tempfile::tempdir().unwrap();
    let write = |path: &str, text: &str| {
        let path = dir.path().join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write(
        "lib.rs",
        "//! root\npub mod logic;\npub mod app;\npub mod store;\npub mod llm;\n",
    );
    write("logic/mod.rs", "//! core\npub mod a;\npub mod b;\n");
    // A pure module reaching up for a use case's constant.
    write(
        "logic/a.rs",
        "//! a\nuse crate::app::jobs::CAP; // crate::edge in a comment is no import\n\
         const S: &str = \"crate::edge::x\";\nfn f() -> u8 { super::b::g() }\n",
    );
    write("logic/b.rs", "//! b\npub fn g() -> u8 { super::a::f() }\n");
    write("app/mod.rs", "//! app\npub mod jobs;\n");
    write(
        "app/jobs.rs",
        "//! jobs\nuse crate::{logic::b::g, store::Row};\npub const CAP: u8 = 1;\n",
    );
    write("store/mod.rs", "//! store\nuse crate::llm::Client;\n");
    write("llm/mod.rs", "//! llm\npub struct Client;\n");
    let tree = Tree::read(dir.path());
    let violations = tree.layer_violations();
    assert_eq!(violations.len(), 2, "{violations:?}");
    assert!(violations[0].contains("logic/a.rs") && violations[0].contains("crate::app"));
    assert!(violations[1].contains("store/mod.rs") && violations[1].contains("crate::llm"));
    let circles = tree.circles();
    assert_eq!(circles.len(), 1, "{circles:?}");
    // a -> app/jobs.rs -> b -> a: the circle's first file stands again at its end.
    let circle = &circles[0];
    assert_eq!(circle.first(), circle.last(), "{circle:?}");
    for file in ["logic/a.rs", "logic/b.rs", "app/jobs.rs"] {
        assert!(circle.iter().any(|f| f == file), "{file} in {circle:?}");
    }
}

/// The server's source files as module paths, with the module paths each one names.
struct Tree {
    /// File (relative path) → its module path (`app::sessions::live`).
    modules: BTreeMap<String, Vec<String>>,
    /// File → the module paths it refers to (`crate::…`, `super::…`, `self::…`), resolved.
    references: BTreeMap<String, Vec<Vec<String>>>,
}

impl Tree {
    fn read(root: &Path) -> Tree {
        let mut modules = BTreeMap::new();
        let mut references = BTreeMap::new();
        let mut stack = vec![root.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).expect("dir") {
                let path = entry.expect("entry").path();
                if path.is_dir() {
                    stack.push(path);
                    continue;
                }
                if path.extension().is_none_or(|e| e != "rs") {
                    continue;
                }
                let relative = path
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                let module = module_path(&relative);
                let text = std::fs::read_to_string(&path).expect("readable");
                let named = paths_named(&code_only(&text))
                    .into_iter()
                    .filter_map(|p| resolve(&module, &p))
                    .collect();
                references.insert(relative.clone(), named);
                modules.insert(relative, module);
            }
        }
        Tree {
            modules,
            references,
        }
    }

    /// Every reference from a file to a folder it may not import, as `file: path (why)`.
    fn layer_violations(&self) -> Vec<String> {
        let layer = |folder: &str| LAYERS.iter().find(|(f, _)| *f == folder).map(|(_, l)| *l);
        let mut found = Vec::new();
        for (file, module) in &self.modules {
            let Some(own) = module.first() else { continue };
            let Some(own_layer) = layer(own) else {
                continue; // lib.rs and main.rs sit above the layers
            };
            let mut seen = BTreeSet::new();
            for target in &self.references[file] {
                let Some(top) = target.first() else { continue };
                if top == own || !seen.insert(top.clone()) {
                    continue;
                }
                match layer(top) {
                    Some(l) if l < own_layer => {}
                    Some(l) => found.push(format!(
                        "{file}: crate::{top} ({top} is layer {l}, {own} layer {own_layer})"
                    )),
                    None => {}
                }
            }
        }
        found
    }

    /// Import circles between files, each as the files around it. A module's references to its
    /// own ancestors and descendants (`mod.rs` and the files of its folder) are not counted:
    /// they are one module's parts.
    fn circles(&self) -> Vec<Vec<String>> {
        let by_module: BTreeMap<&Vec<String>, &String> =
            self.modules.iter().map(|(f, m)| (m, f)).collect();
        // The file that defines the longest prefix of a path.
        let file_of = |path: &[String]| {
            (1..=path.len())
                .rev()
                .find_map(|n| by_module.get(&path[..n].to_vec()).copied())
        };
        let mut edges: BTreeMap<&String, BTreeSet<&String>> = BTreeMap::new();
        for (file, module) in &self.modules {
            let out = edges.entry(file).or_default();
            for target in &self.references[file] {
                if let Some(to) = file_of(target) {
                    let theirs = &self.modules[to];
                    let nested = theirs.starts_with(module) || module.starts_with(theirs);
                    if to != file && !nested {
                        out.insert(to);
                    }
                }
            }
        }
        // The files each file reaches; two files that reach each other are on one circle.
        let reach = |from: &String| {
            let mut seen: BTreeSet<&String> = BTreeSet::new();
            let mut todo = vec![from];
            while let Some(v) = todo.pop() {
                for w in edges.get(v).into_iter().flatten() {
                    if seen.insert(*w) {
                        todo.push(*w);
                    }
                }
            }
            seen
        };
        let reached: BTreeMap<&String, BTreeSet<&String>> =
            edges.keys().map(|v| (*v, reach(v))).collect();
        let mut placed: BTreeSet<&String> = BTreeSet::new();
        let mut components: Vec<Vec<&String>> = Vec::new();
        for (v, from_v) in &reached {
            if placed.contains(v) || !from_v.contains(v) {
                continue;
            }
            let component: Vec<&String> = from_v
                .iter()
                .copied()
                .filter(|w| reached[w].contains(v))
                .collect();
            placed.extend(component.iter().copied());
            components.push(component);
        }
        components
            .into_iter()
            .filter(|c| c.len() > 1)
            .map(|c| {
                let members: BTreeSet<&String> = c.iter().copied().collect();
                // Walk from the first member along edges inside the component until a file
                // repeats: that walk is a cycle.
                let start = *members.iter().next().unwrap();
                let mut walk = vec![start.clone()];
                let mut at = start;
                loop {
                    let next = edges[at].iter().find(|w| members.contains(*w)).unwrap();
                    if let Some(i) = walk.iter().position(|f| f == *next) {
                        let mut cycle = walk[i..].to_vec();
                        cycle.push((*next).clone());
                        return cycle;
                    }
                    walk.push((*next).clone());
                    at = next;
                }
            })
            .collect()
    }
}

/// `app/sessions/live.rs` → `[app, sessions, live]`; `app/mod.rs` → `[app]`; `lib.rs` → `[]`.
fn module_path(relative: &str) -> Vec<String> {
    let mut parts: Vec<String> = relative
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_string)
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// A path as written (`crate::a::b`, `super::super::x`, `self::y`) made absolute from the module
/// it is written in; paths that start elsewhere (other crates, locals) are not this check's.
fn resolve(module: &[String], path: &[String]) -> Option<Vec<String>> {
    let mut base: Vec<String> = match path.first()?.as_str() {
        "crate" => Vec::new(),
        "super" | "self" => module.to_vec(),
        _ => return None,
    };
    let mut rest = &path[1..];
    if path[0] == "super" {
        base.pop()?;
    }
    while rest.first().is_some_and(|s| s == "super") {
        base.pop()?;
        rest = &rest[1..];
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

/// The source without comments, string and character literals (which may spell paths that are
/// no imports, such as generated source).
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c == 'r'
            && (next == Some('"') || next == Some('#'))
            && !chars
                .get(i.wrapping_sub(1))
                .is_some_and(|p| p.is_alphanumeric() || *p == '_')
        {
            // A raw string: r"…", r#"…"#, …
            let mut j = i + 1;
            let mut hashes = 0;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= chars.len() {
                    break;
                }
                if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // A character literal ('x', '\n', '\u{1F600}') or a lifetime ('a).
            if next == Some('\\') {
                i += 2;
                while i < chars.len() && chars[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push_str("' '");
            } else if chars.get(i + 2) == Some(&'\'') {
                i += 3;
                out.push_str("' '");
            } else {
                out.push(c);
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// Every path that starts with `crate`, `super` or `self` followed by `::`, with `use` groups
/// (`crate::{a::b, c}`) expanded one level deep.
fn paths_named(code: &str) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let ident = |i: usize| -> Option<(String, usize)> {
        let start = i;
        let mut j = i;
        while j < chars.len() && (chars[j].is_alphanumeric() || chars[j] == '_') {
            j += 1;
        }
        (j > start).then(|| (chars[start..j].iter().collect(), j))
    };
    let skip_space = |mut i: usize| {
        while i < chars.len() && chars[i].is_whitespace() {
            i += 1;
        }
        i
    };
    let sep = |i: usize| {
        let i = skip_space(i);
        (chars.get(i) == Some(&':') && chars.get(i + 1) == Some(&':')).then(|| skip_space(i + 2))
    };
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let boundary = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        let preceded_by_path = i >= 2 && chars[i - 1] == ':' && chars[i - 2] == ':';
        match ident(i) {
            Some((word, end)) if boundary && !preceded_by_path => {
                if matches!(word.as_str(), "crate" | "super" | "self") {
                    // Read `word(::segment)*`, stopping at a `{` group or a non-identifier.
                    let mut path = vec![word];
                    let mut at = end;
                    while let Some(next) = sep(at) {
                        if chars.get(next) == Some(&'{') {
                            // One level of the group: its members' first segments.
                            let mut depth = 0;
                            let mut j = next;
                            let mut member_start = true;
                            while j < chars.len() {
                                match chars[j] {
                                    '{' => {
                                        depth += 1;
                                        member_start = depth == 1;
                                        j += 1;
                                    }
                                    '}' => {
                                        depth -= 1;
                                        j += 1;
                                        if depth == 0 {
                                            break;
                                        }
                                    }
                                    ',' => {
                                        member_start = depth == 1;
                                        j += 1;
                                    }
                                    c if c.is_whitespace() => j += 1,
                                    _ => {
                                        if member_start {
                                            if let Some((name, e)) = ident(j) {
                                                let mut member = path.clone();
                                                if name != "self" {
                                                    member.push(name);
                                                }
                                                j = e;
                                                while let Some((s, e)) = sep(j).and_then(&ident) {
                                                    member.push(s);
                                                    j = e;
                                                }
                                                found.push(member);
                                            } else {
                                                j += 1;
                                            }
                                            member_start = false;
                                        } else {
                                            j += 1;
                                        }
                                    }
                                }
                            }
                            at = j;
                            path.clear();
                            break;
                        }
                        match ident(next) {
                            Some((segment, e)) => {
                                path.push(segment);
                                at = e;
                            }
                            None => break,
                        }
                    }
                    if path.len() > 1 {
                        found.push(path);
                    }
                    i = at.max(end);
                } else {
                    i = end;
                }
            }
            Some((_, end)) => i = end,
            None => i += 1,
        }
    }
    found
}

/// The pure core does no IO: no web, database, sandbox, HTTP client or async runtime crates.
#[test]
fn the_pure_core_names_no_io_crates() {
    let core = server_src().join("logic");
    let forbidden = ["axum", "sqlx", "wasmtime", "reqwest", "tokio"];
    let mut checked = 0;
    let mut stack = vec![core];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("the pure core's folder exists") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let text = std::fs::read_to_string(&path).expect("readable");
            for word in forbidden {
                assert!(
                    !text.contains(word),
                    "{} mentions `{word}`: the pure core must stay free of IO crates",
                    path.display()
                );
            }
            checked += 1;
        }
    }
    assert!(
        checked >= 10,
        "expected the files of the pure core, found {checked}"
    );
}

/// Every module starts with a `//!` paragraph saying what lives there. (`tests/domains/` holds
/// domain folders, data whose programs may not have inner attributes.)
#[test]
fn every_module_has_a_doc_paragraph() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut stack = vec![
        root.join("server/src"),
        root.join("guest-sdk/src"),
        root.join("tests"),
    ];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                if path != root.join("tests/domains") {
                    stack.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("readable");
                assert!(
                    text.trim_start().starts_with("//!"),
                    "{} does not start with a //! paragraph",
                    path.display()
                );
            }
        }
    }
}

/// The longest a function outside test code may be: lines from its `fn` to its closing brace.
const MAX_FUNCTION_LINES: usize = 100;

/// Functions still over [`MAX_FUNCTION_LINES`], as (file, name): being split (issue 33); remove
/// as they are.
const KNOWN_LONG: &[(&str, &str)] = &[];

/// No function of the server or the benchmarks, outside `#[cfg(test)]` code, is longer than
/// [`MAX_FUNCTION_LINES`]: a longer one is split at its seams (layout and drawing, checks and
/// assembly, one phase each). The allow-list only shrinks: an entry no longer long fails too.
#[test]
fn no_function_outside_tests_is_over_a_hundred_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut long = Vec::new();
    for folder in ["server/src", "bench/src"] {
        for mut function in long_functions(&root.join(folder), MAX_FUNCTION_LINES) {
            function.file = format!("{folder}/{}", function.file);
            long.push(function);
        }
    }
    let known = |f: &LongFunction| KNOWN_LONG.contains(&(f.file.as_str(), f.name.as_str()));
    let offenders: Vec<String> = long
        .iter()
        .filter(|f| !known(f))
        .map(LongFunction::to_string)
        .collect();
    assert!(
        offenders.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines (split each at its seams):\n{}",
        offenders.join("\n")
    );
    let split: Vec<String> = KNOWN_LONG
        .iter()
        .filter(|(file, name)| !long.iter().any(|f| f.file == *file && f.name == *name))
        .map(|(file, name)| format!("{file}: `{name}`"))
        .collect();
    assert!(
        split.is_empty(),
        "no longer over {MAX_FUNCTION_LINES} lines (or gone): remove them from KNOWN_LONG:\n{}",
        split.join("\n")
    );
}

/// The length check catches what it is for: a function, a method and a trait's default body
/// one line over the limit, and nothing at the limit, in `#[cfg(test)]` code (an inline module,
/// a file module and its folder) or in a `#[test]`.
#[test]
fn the_length_check_finds_planted_long_functions_outside_tests() {
    let dir = tempfile::tempdir().unwrap();
    let write = |path: &str, text: &str| {
        let path = dir.path().join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    // A function of `lines` lines, `fn` line and closing brace included.
    let function = |name: &str, lines: usize| {
        let body: String = (0..lines - 2)
            .map(|i| format!("    let _x{i} = {i};\n"))
            .collect();
        format!("fn {name}() {{\n{body}}}\n")
    };
    let mut lib = String::from("//! root\npub mod a;\n#[cfg(test)]\nmod tests;\n");
    lib.push_str(&function("at_the_limit", 100));
    lib.push_str(&format!(
        "/// Documented.\n#[inline]\npub {}",
        function("over", 101)
    ));
    write("lib.rs", &lib);
    write(
        "a.rs",
        &format!(
            "//! a\n#[cfg(test)]\nmod helpers;\npub struct S;\nimpl S {{\n    pub {}}}\n\
             pub trait T {{\n    {}}}\n#[test]\n{}#[cfg(test)]\nmod tests {{\n{}}}\n",
            function("method", 101),
            function("provided", 101),
            function("a_test", 150),
            function("in_tests", 150),
        ),
    );
    write(
        "a/helpers.rs",
        &format!("//! helpers\n{}", function("helper", 150)),
    );
    write(
        "tests.rs",
        &format!("//! tests\npub mod more;\n{}", function("t", 150)),
    );
    write(
        "tests/more.rs",
        &format!("//! more\n{}", function("deeper", 150)),
    );
    let found: Vec<String> = long_functions(dir.path(), MAX_FUNCTION_LINES)
        .iter()
        .map(LongFunction::to_string)
        .collect();
    assert_eq!(
        found,
        [
            "a.rs:6: `method` is 101 lines",
            "a.rs:109: `provided` is 101 lines",
            "lib.rs:107: `over` is 101 lines",
        ],
        "{found:?}"
    );
}

/// A function longer than the limit.
struct LongFunction {
    /// Its file, relative to the folder searched.
    file: String,
    name: String,
    /// The line of its `fn`.
    line: usize,
    lines: usize,
}

impl std::fmt::Display for LongFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let LongFunction {
            file,
            name,
            line,
            lines,
        } = self;
        write!(f, "{file}:{line}: `{name}` is {lines} lines")
    }
}

/// The functions (free, methods, trait defaults) of the `.rs` files under `root` longer than
/// `limit` lines, by file and line; those in `#[cfg(test)]` code (inline modules, file modules
/// and their folders) and `#[test]` functions left out.
fn long_functions(root: &Path, limit: usize) -> Vec<LongFunction> {
    let mut files = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    // Each file's functions, and the modules its `#[cfg(test)] mod name;` lines leave out
    // (`name.rs` and the folder `name/` beside it, or under the file's own folder).
    let mut test_only: Vec<PathBuf> = Vec::new();
    let mut found = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).expect("readable");
        let parsed = syn::parse_file(&text)
            .unwrap_or_else(|e| panic!("{} does not parse: {e}", path.display()));
        let mut lengths = Lengths::default();
        syn::visit::Visit::visit_file(&mut lengths, &parsed);
        let own_folder = match path.file_stem().and_then(|s| s.to_str()) {
            Some("mod" | "lib" | "main") => path.parent().unwrap().to_path_buf(),
            _ => path.with_extension(""),
        };
        test_only.extend(lengths.test_modules.iter().map(|m| own_folder.join(m)));
        found.push((path, lengths.functions));
    }
    let mut long = Vec::new();
    for (path, functions) in found {
        if test_only
            .iter()
            .any(|m| path.with_extension("") == *m || path.starts_with(m))
        {
            continue;
        }
        let file = path
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        for (name, line, lines) in functions {
            if lines > limit {
                long.push(LongFunction {
                    file: file.clone(),
                    name,
                    line,
                    lines,
                });
            }
        }
    }
    long
}

/// One file's functions outside test code, as (name, line of `fn`, lines), and the names of
/// the file modules it declares under `#[cfg(test)]`.
#[derive(Default)]
struct Lengths {
    functions: Vec<(String, usize, usize)>,
    test_modules: Vec<String>,
}

impl Lengths {
    fn record(&mut self, sig: &syn::Signature, block: &syn::Block) {
        let first = sig.fn_token.span.start().line;
        let last = block.brace_token.span.close().end().line;
        self.functions
            .push((sig.ident.to_string(), first, last + 1 - first));
    }
}

/// `#[cfg(test)]`, `#[test]` or another test attribute (`#[tokio::test]`).
fn test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().segments.last().is_some_and(|s| s.ident == "test")
            || matches!(&a.meta, syn::Meta::List(l)
                if l.path.is_ident("cfg") && l.tokens.to_string() == "test")
    })
}

impl<'a> syn::visit::Visit<'a> for Lengths {
    fn visit_item_mod(&mut self, m: &'a syn::ItemMod) {
        if !test_only(&m.attrs) {
            syn::visit::visit_item_mod(self, m);
        } else if m.content.is_none() {
            self.test_modules.push(m.ident.to_string());
        }
    }

    fn visit_item_impl(&mut self, i: &'a syn::ItemImpl) {
        if !test_only(&i.attrs) {
            syn::visit::visit_item_impl(self, i);
        }
    }

    fn visit_item_fn(&mut self, f: &'a syn::ItemFn) {
        if !test_only(&f.attrs) {
            self.record(&f.sig, &f.block);
            syn::visit::visit_item_fn(self, f);
        }
    }

    fn visit_impl_item_fn(&mut self, f: &'a syn::ImplItemFn) {
        if !test_only(&f.attrs) {
            self.record(&f.sig, &f.block);
            syn::visit::visit_impl_item_fn(self, f);
        }
    }

    fn visit_trait_item_fn(&mut self, f: &'a syn::TraitItemFn) {
        if let (false, Some(block)) = (test_only(&f.attrs), &f.default) {
            self.record(&f.sig, block);
        }
        if !test_only(&f.attrs) {
            syn::visit::visit_trait_item_fn(self, f);
        }
    }
}
