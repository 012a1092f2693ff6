//! No import circle between the modules of any crate of the workspace.
//!
//! A module is one `.rs` file (a `mod.rs` or a crate root holds its directory's module); an
//! inline `mod x { … }` block belongs to its file. Module A depends on module B when A's file
//! names B, or an item of B, in a `use` tree or in a path in code: `crate::…`, `super::…`,
//! `self::…`, a child module's name, or a name a `use` bound to a module. A path resolves to
//! the longest prefix that is a module (`crate::sim::plant::Plant` → `sim::plant`). Comments,
//! strings and `mod x;` declarations are not dependencies. The crates are the workspace's
//! members (read from the workspace `Cargo.toml`), each crate root being `src/lib.rs`,
//! `src/main.rs` or `src/bin/*.rs`; the module tree is followed from the root by its
//! `mod x;` declarations.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// A module's path inside its crate (`[]` is the crate root).
type ModPath = Vec<String>;

/// One token of Rust source: identifiers (keywords included), `::`, and single punctuation.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    PathSep,
    Punct(char),
    /// The target of an intra-doc link in a `///` or `//!` line, split at `::`.
    DocLink(Vec<String>),
}

/// The targets of the intra-doc links of one doc line: ``[`a::b`]``, ``[text](`a::b`)`` and
/// `[text](a::b)`, without a trailing `()` or `!` (a URL or an anchor is no target).
fn doc_links(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        rest = &rest[open + 1..];
        let Some(close) = rest.find(']') else { break };
        let label = &rest[..close];
        let after = &rest[close + 1..];
        let target = match after.strip_prefix('(') {
            Some(t) => t.split(')').next().unwrap_or(""),
            None => label,
        };
        let target = target
            .trim_matches('`')
            .trim_end_matches("()")
            .trim_end_matches('!');
        let is_path = !target.is_empty()
            && target.contains("::") == target.contains(':')
            && target
                .chars()
                .all(|ch| ch.is_alphanumeric() || ch == '_' || ch == ':');
        if is_path {
            out.push(target.split("::").map(str::to_string).collect());
        }
        rest = after;
    }
    out
}

/// Tokens with their 1-based line numbers; comments, strings, chars, lifetimes and numbers
/// are dropped (a lifetime or a number cannot name a module).
fn tokenize(src: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = src.chars().collect();
    let (mut i, mut line, mut out) = (0, 1, Vec::new());
    let at = |k: usize| c.get(k).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            let start = i;
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
            let text: String = c[start..i].iter().collect();
            if text.starts_with("///") || text.starts_with("//!") {
                out.extend(
                    doc_links(&text)
                        .into_iter()
                        .map(|p| (Tok::DocLink(p), line)),
                );
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if i >= c.len() {
                    break;
                }
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(c[i] == '\n');
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = skip_string(&c, i + 1, &mut line);
        } else if ch == '\'' {
            i = skip_char_or_lifetime(&c, i);
        } else if ch.is_ascii_digit() {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            let raw_string = matches!(word.as_str(), "r" | "br" | "cr")
                && (at(i) == '"' || (at(i) == '#' && matches!(at(i + 1), '#' | '"')));
            if raw_string {
                i = skip_raw_string(&c, i, &mut line);
            } else if matches!(word.as_str(), "b" | "c") && at(i) == '"' {
                i = skip_string(&c, i + 1, &mut line);
            } else if word == "b" && at(i) == '\'' {
                i = skip_char_or_lifetime(&c, i);
            } else if word == "r" && at(i) == '#' {
                i += 1; // a raw identifier: the next word is the identifier itself
            } else {
                out.push((Tok::Ident(word), line));
            }
        } else if ch == ':' && at(i + 1) == ':' {
            out.push((Tok::PathSep, line));
            i += 2;
        } else {
            out.push((Tok::Punct(ch), line));
            i += 1;
        }
    }
    out
}

/// Skips a string body that starts at `i` (after the opening quote); returns the index after it.
fn skip_string(c: &[char], mut i: usize, line: &mut usize) -> usize {
    while i < c.len() && c[i] != '"' {
        *line += usize::from(c[i] == '\n');
        i += if c[i] == '\\' { 2 } else { 1 };
    }
    i + 1
}

/// Skips `#…#"…"#…#` starting at the first `#` or quote after the `r`.
fn skip_raw_string(c: &[char], mut i: usize, line: &mut usize) -> usize {
    let mut hashes = 0;
    while i < c.len() && c[i] == '#' {
        hashes += 1;
        i += 1;
    }
    i += 1; // the opening quote
    while i < c.len() {
        if c[i] == '"' && (1..=hashes).all(|k| c.get(i + k) == Some(&'#')) {
            return i + 1 + hashes;
        }
        *line += usize::from(c[i] == '\n');
        i += 1;
    }
    i
}

/// Skips a char literal (`'x'`, `'\n'`) or a lifetime (`'a`) starting at the quote `c[i]`.
fn skip_char_or_lifetime(c: &[char], i: usize) -> usize {
    if c.get(i + 1) == Some(&'\\') {
        let mut k = i + 2;
        while k < c.len() && c[k] != '\'' {
            k += 1;
        }
        k + 1
    } else if c.get(i + 2) == Some(&'\'') {
        i + 3
    } else {
        let mut k = i + 1;
        while k < c.len() && (c[k].is_alphanumeric() || c[k] == '_') {
            k += 1;
        }
        k
    }
}

fn ident(t: Option<&(Tok, usize)>) -> Option<&str> {
    match t {
        Some((Tok::Ident(s), _)) => Some(s),
        _ => None,
    }
}

/// The paths of one `use` tree (`a::{b, c::{self, D}}` → `a::b`, `a::c`, `a::c::D`), each
/// with the name it binds (`None` for a glob). `i` points after `use`; returns the index
/// after the tree.
fn use_tree(
    toks: &[(Tok, usize)],
    mut i: usize,
    prefix: &[String],
    out: &mut Vec<(Vec<String>, Option<String>)>,
) -> usize {
    let mut path = prefix.to_vec();
    loop {
        match toks.get(i).map(|t| &t.0) {
            Some(Tok::PathSep) => i += 1,
            Some(Tok::Ident(s)) if s == "as" => {
                let alias = ident(toks.get(i + 1)).map(str::to_string);
                out.push((path.clone(), alias));
                return i + 2;
            }
            Some(Tok::Ident(s)) => {
                path.push(s.clone());
                i += 1;
            }
            Some(Tok::Punct('*')) => {
                out.push((path, None));
                return i + 1;
            }
            Some(Tok::Punct('{')) => {
                i += 1;
                while !matches!(toks.get(i).map(|t| &t.0), Some(Tok::Punct('}')) | None) {
                    i = use_tree(toks, i, &path, out);
                    if toks.get(i).map(|t| &t.0) == Some(&Tok::Punct(',')) {
                        i += 1;
                    }
                }
                return i + 1;
            }
            _ => {
                if path.len() > prefix.len() {
                    if path.last().map(String::as_str) == Some("self") {
                        path.pop();
                    }
                    let name = path.last().cloned();
                    out.push((path, name));
                }
                return i;
            }
        }
    }
}

/// What one file says: its `mod x;` children and the paths it names (with their lines),
/// each relative to the (possibly inline) module it appears in.
#[derive(Debug, Default)]
struct FileFacts {
    children: Vec<String>,
    /// (inline-module path below the file's module, path as written, line)
    uses: Vec<(Vec<String>, Vec<String>, usize)>,
    paths: Vec<(Vec<String>, Vec<String>, usize)>,
    docs: Vec<(Vec<String>, Vec<String>, usize)>,
}

fn scan(src: &str) -> FileFacts {
    let toks = tokenize(src);
    let mut facts = FileFacts::default();
    let mut inline: Vec<(String, usize)> = Vec::new(); // (name, brace depth at its `{`)
    let mut depth = 0usize;
    let mut i = 0;
    while i < toks.len() {
        let here: Vec<String> = inline.iter().map(|(n, _)| n.clone()).collect();
        match &toks[i].0 {
            Tok::Punct('{') => depth += 1,
            Tok::Punct('}') => {
                depth = depth.saturating_sub(1);
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
            }
            Tok::Ident(k) if k == "mod" => {
                if let Some(name) = ident(toks.get(i + 1)) {
                    match toks.get(i + 2).map(|t| &t.0) {
                        Some(Tok::Punct(';')) if inline.is_empty() => {
                            facts.children.push(name.to_string())
                        }
                        Some(Tok::Punct('{')) => inline.push((name.to_string(), depth)),
                        _ => {}
                    }
                    i += 2;
                    continue;
                }
            }
            Tok::Ident(k) if k == "use" => {
                let line = toks[i].1;
                let mut paths = Vec::new();
                i = use_tree(&toks, i + 1, &[], &mut paths);
                for (p, _) in paths {
                    facts.uses.push((here.clone(), p, line));
                }
                continue;
            }
            Tok::DocLink(path) => facts.docs.push((here, path.clone(), toks[i].1)),
            Tok::Ident(first) if toks.get(i + 1).map(|t| &t.0) == Some(&Tok::PathSep) => {
                let after_sep = i > 0 && toks[i - 1].0 == Tok::PathSep;
                if !after_sep {
                    let line = toks[i].1;
                    let mut path = vec![first.clone()];
                    let mut k = i + 1;
                    while toks.get(k).map(|t| &t.0) == Some(&Tok::PathSep) {
                        match ident(toks.get(k + 1)) {
                            Some(s) => path.push(s.to_string()),
                            None => break,
                        }
                        k += 2;
                    }
                    facts.paths.push((here, path, line));
                    i = k;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    facts
}

/// One crate's modules: path → (file, facts).
struct Crate {
    name: String,
    modules: BTreeMap<ModPath, (PathBuf, FileFacts)>,
}

/// Follows `mod x;` from `root`; `read` returns a file's text or `None` if it does not exist.
fn load_crate(name: &str, root: &Path, read: &dyn Fn(&Path) -> Option<String>) -> Crate {
    let mut modules = BTreeMap::new();
    let mut todo = vec![(Vec::new(), root.to_path_buf())];
    while let Some((path, file)) = todo.pop() {
        let src = read(&file).unwrap_or_else(|| panic!("{} is not readable", file.display()));
        let facts = scan(&src);
        let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        let dir = if path.is_empty() || stem == "mod" {
            file.parent().unwrap_or(Path::new("")).to_path_buf()
        } else {
            file.with_extension("")
        };
        for child in &facts.children {
            let flat = dir.join(format!("{child}.rs"));
            let nested = dir.join(child).join("mod.rs");
            let child_file = if read(&flat).is_some() { flat } else { nested };
            let mut child_path = path.clone();
            child_path.push(child.clone());
            todo.push((child_path, child_file));
        }
        modules.insert(path, (file, facts));
    }
    Crate {
        name: name.to_string(),
        modules,
    }
}

/// An edge of the module graph with where it comes from (file and line).
type Graph = BTreeMap<ModPath, BTreeMap<ModPath, String>>;

/// Resolves `path`, written in module `module` (the file's module plus inline modules), to the
/// longest module prefix, or `None` if it names nothing of this crate.
fn resolve(
    krate: &Crate,
    file_module: &ModPath,
    inline: &[String],
    path: &[String],
    aliases: &HashMap<String, ModPath>,
) -> Option<ModPath> {
    let mut here: ModPath = file_module.iter().chain(inline).cloned().collect();
    let mut rest = path;
    let mut base = match rest.first()?.as_str() {
        "crate" => {
            rest = &rest[1..];
            Vec::new()
        }
        "self" | "super" => {
            while let Some(seg) = rest.first() {
                match seg.as_str() {
                    "self" => {}
                    "super" => {
                        here.pop()?;
                    }
                    _ => break,
                }
                rest = &rest[1..];
            }
            here
        }
        first => {
            let mut child = here.clone();
            child.push(first.to_string());
            if krate.modules.contains_key(&child) {
                rest = &rest[1..];
                child
            } else {
                let m = aliases.get(first)?.clone();
                rest = &rest[1..];
                m
            }
        }
    };
    let mut best = base.clone();
    for seg in rest {
        base.push(seg.clone());
        if krate.modules.contains_key(&base) {
            best = base.clone();
        }
    }
    Some(best)
}

fn module_graph(krate: &Crate) -> Graph {
    let mut graph = Graph::new();
    for (module, (file, facts)) in &krate.modules {
        let edges = graph.entry(module.clone()).or_default();
        let mut aliases = HashMap::new();
        let mut add = |target: Option<ModPath>, line: usize, what: &str| {
            if let Some(t) = target.filter(|t| t != module) {
                edges
                    .entry(t)
                    .or_insert_with(|| format!("{}:{line}{what}", file.display()));
            }
        };
        for (inline, path, line) in &facts.uses {
            let target = resolve(krate, module, inline, path, &HashMap::new());
            if let (Some(t), Some(name)) = (&target, path.last()) {
                // `use crate::sim::plant;` binds `plant` to a module for later paths
                if t.last() == Some(name) && inline.is_empty() {
                    aliases.insert(name.clone(), t.clone());
                }
            }
            add(target, *line, "");
        }
        for (inline, path, line) in &facts.paths {
            add(resolve(krate, module, inline, path, &aliases), *line, "");
        }
        for (inline, path, line) in &facts.docs {
            add(
                resolve(krate, module, inline, path, &aliases),
                *line,
                " (doc link)",
            );
        }
    }
    graph
}

/// A strongly connected component of more than one module, with one cycle through it.
#[derive(Debug, PartialEq)]
struct Circle {
    /// Every module of the component, sorted.
    members: Vec<ModPath>,
    /// A shortest cycle through its first member: `[a, b, c]` means a → b → c → a.
    cycle: Vec<ModPath>,
}

fn circles(graph: &Graph) -> Vec<Circle> {
    let nodes: Vec<&ModPath> = graph.keys().collect();
    let index: HashMap<&ModPath, usize> = nodes.iter().enumerate().map(|(k, n)| (*n, k)).collect();
    let succ: Vec<Vec<usize>> = nodes
        .iter()
        .map(|n| {
            graph[*n]
                .keys()
                .filter_map(|t| index.get(t).copied())
                .collect()
        })
        .collect();
    tarjan(&succ)
        .into_iter()
        .filter(|c| c.len() > 1)
        .map(|comp| {
            let set: BTreeSet<usize> = comp.iter().copied().collect();
            let start = *set.iter().next().unwrap_or(&0);
            Circle {
                members: set.iter().map(|&k| nodes[k].clone()).collect(),
                cycle: shortest_cycle(&succ, &set, start)
                    .into_iter()
                    .map(|k| nodes[k].clone())
                    .collect(),
            }
        })
        .collect()
}

/// Tarjan's strongly connected components (recursive; module graphs are small).
fn tarjan(succ: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        succ: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for k in 0..s.succ[v].len() {
            let w = s.succ[v][k];
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            s.out.push(comp);
        }
    }
    let n = succ.len();
    let mut s = State {
        succ,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The shortest cycle through `start` inside the component `set` (breadth-first).
fn shortest_cycle(succ: &[Vec<usize>], set: &BTreeSet<usize>, start: usize) -> Vec<usize> {
    let mut parent: HashMap<usize, usize> = HashMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in &succ[v] {
            if w == start {
                let mut cycle = vec![v];
                while let Some(&p) = parent.get(cycle.last().unwrap_or(&start)) {
                    cycle.push(p);
                }
                cycle.reverse();
                return cycle;
            }
            if set.contains(&w) && w != start && !parent.contains_key(&w) {
                parent.insert(w, v);
                queue.push_back(w);
            }
        }
    }
    vec![start]
}

fn name(m: &ModPath) -> String {
    if m.is_empty() {
        "crate".to_string()
    } else {
        m.join("::")
    }
}

fn show(krate: &Crate, graph: &Graph, circle: &Circle) -> String {
    let members: Vec<String> = circle.members.iter().map(name).collect();
    let mut text = format!(
        "in crate {}, {} modules in a circle ({}); one cycle:",
        krate.name,
        members.len(),
        members.join(", ")
    );
    let cycle = &circle.cycle;
    for (k, m) in cycle.iter().enumerate() {
        let next = &cycle[(k + 1) % cycle.len()];
        let site = graph[m].get(next).map(String::as_str).unwrap_or("?");
        text += &format!("\n  {} -> {}   ({site})", name(m), name(next));
    }
    text += "\n  every edge inside it:";
    for m in &circle.members {
        for (to, site) in &graph[m] {
            if circle.members.contains(to) {
                text += &format!("\n    {} -> {}   ({site})", name(m), name(to));
            }
        }
    }
    text
}

/// The crate roots of the workspace's members.
fn workspace_crates() -> Vec<Crate> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).expect("workspace Cargo.toml");
    let members_line = manifest
        .lines()
        .find(|l| l.trim_start().starts_with("members"))
        .expect("a `members = [...]` line in the workspace Cargo.toml");
    let members: Vec<&str> = members_line
        .split('"')
        .skip(1)
        .step_by(2)
        .collect::<Vec<_>>();
    assert!(
        !members.is_empty(),
        "no workspace members in {members_line}"
    );
    let read = |p: &Path| std::fs::read_to_string(p).ok();
    let mut crates = Vec::new();
    for member in members {
        let src = root.join(member).join("src");
        let mut roots = vec![src.join("lib.rs"), src.join("main.rs")];
        if let Ok(bins) = std::fs::read_dir(src.join("bin")) {
            roots.extend(bins.filter_map(|e| e.ok()).map(|e| e.path()));
        }
        for file in roots.into_iter().filter(|f| f.is_file()) {
            let name = format!(
                "{member}/{}",
                file.strip_prefix(&src).unwrap_or(&file).display()
            );
            crates.push(load_crate(&name, &file, &read));
        }
    }
    crates
}

#[test]
fn no_module_of_the_workspace_imports_itself_through_others() {
    let crates = workspace_crates();
    assert!(
        crates.len() >= 4,
        "expected gains, toolkit (lib, bin), bindings, test-support: {}",
        crates.len()
    );
    let mut report = Vec::new();
    for krate in &crates {
        // A crate whose modules were not followed would show one module; the binary, the
        // code-free workspace-hack crate and the one-file test-support crate have one by design.
        assert!(
            krate.modules.len() > 1
                || krate.name.contains("bin")
                || krate.name.starts_with("workspace-hack/")
                || krate.name.starts_with("test-support/"),
            "{}",
            krate.name
        );
        let graph = module_graph(krate);
        for circle in circles(&graph) {
            report.push(show(krate, &graph, &circle));
        }
    }
    assert!(report.is_empty(), "import circles:\n{}", report.join("\n"));
}

#[cfg(test)]
mod finder {
    use super::*;

    /// Loads a synthetic crate from (file, text) pairs rooted at `src/lib.rs`.
    fn synthetic(files: &[(&str, &str)]) -> (Crate, Graph) {
        let map: HashMap<PathBuf, String> = files
            .iter()
            .map(|(p, t)| (PathBuf::from(p), t.to_string()))
            .collect();
        let krate = load_crate("synthetic", Path::new("src/lib.rs"), &|p| {
            map.get(p).cloned()
        });
        let graph = module_graph(&krate);
        (krate, graph)
    }

    fn m(path: &str) -> ModPath {
        path.split("::")
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect()
    }

    fn edges(graph: &Graph, from: &str) -> Vec<String> {
        graph[&m(from)].keys().map(|t| t.join("::")).collect()
    }

    #[test]
    fn finds_a_circle_through_use_super_and_a_qualified_path() {
        let (krate, graph) = synthetic(&[
            ("src/lib.rs", "pub mod sim;"),
            ("src/sim/mod.rs", "pub mod a;\npub mod b;\npub mod c;"),
            ("src/sim/a.rs", "use super::b::Thing;\nfn f() {}"),
            ("src/sim/b.rs", "fn g() -> crate::sim::c::Other { todo!() }"),
            ("src/sim/c.rs", "use crate::sim::{a::{self, X}, b};"),
        ]);
        let found = circles(&graph);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].members, [m("sim::a"), m("sim::b"), m("sim::c")]);
        assert_eq!(found[0].cycle, [m("sim::a"), m("sim::b"), m("sim::c")]);
        let text = show(&krate, &graph, &found[0]);
        assert!(
            text.contains("sim::a -> sim::b   (src/sim/a.rs:1)"),
            "{text}"
        );
        assert!(
            text.contains("sim::c -> sim::a   (src/sim/c.rs:1)"),
            "{text}"
        );
    }

    #[test]
    fn a_two_module_circle_and_an_acyclic_tree() {
        let (_, graph) = synthetic(&[
            ("src/lib.rs", "mod x;\nmod y;\nmod z;"),
            ("src/x.rs", "use crate::y::Y;"),
            ("src/y.rs", "pub struct Y(crate::x::X);"),
            ("src/z.rs", "use crate::x;\nuse crate::y::Y;"),
        ]);
        let found = circles(&graph);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].cycle, [m("x"), m("y")]);

        let (_, graph) = synthetic(&[
            ("src/lib.rs", "mod x;\nmod y;\nmod z;"),
            ("src/x.rs", "use crate::y::Y;\nfn f() -> crate::z::Z {}"),
            ("src/y.rs", "use crate::z;"),
            ("src/z.rs", "pub struct Z;"),
        ]);
        assert!(circles(&graph).is_empty());
        assert_eq!(edges(&graph, "x"), ["y", "z"]);
    }

    #[test]
    fn comments_strings_tests_and_declarations_are_not_edges() {
        let (_, graph) = synthetic(&[
            ("src/lib.rs", "pub mod a;\npub mod b;\nuse a::A;"),
            (
                "src/a.rs",
                "/// see crate::b::B and [b](https://b.org/crate::b)\n// use crate::b;\n/* crate::b::B /* nested */ */\n\
                 const S: &str = \"crate::b::B\";\nconst R: &str = r#\"crate::b\"#;\n\
                 fn f<'a>(x: &'a str) -> char { 'b' }\n\
                 #[cfg(test)]\nmod tests {\n    use super::*;\n    use super::super::a::A;\n}",
            ),
            ("src/b.rs", "use crate::a::A;\nfn g() { a::not_a_module(); }"),
        ]);
        assert!(edges(&graph, "a").is_empty(), "{:?}", edges(&graph, "a"));
        assert_eq!(edges(&graph, ""), ["a"]);
        assert!(circles(&graph).is_empty());
    }

    #[test]
    fn a_use_bound_module_name_and_a_child_name_resolve() {
        let (_, graph) = synthetic(&[
            ("src/lib.rs", "pub mod sim;\npub mod report;"),
            (
                "src/sim/mod.rs",
                "pub mod run;\npub mod plant;\npub fn f() { run::go(); }",
            ),
            ("src/sim/run.rs", "pub fn go() {}"),
            ("src/sim/plant.rs", "pub struct P;"),
            (
                "src/report/mod.rs",
                "use crate::sim;\nfn h() { let _ = sim::plant::P; }",
            ),
        ]);
        assert_eq!(edges(&graph, "sim"), ["sim::run"]);
        assert_eq!(edges(&graph, "report"), ["sim", "sim::plant"]);
    }

    #[test]
    fn a_child_that_reaches_back_into_its_parent_is_a_circle() {
        let (_, graph) = synthetic(&[
            ("src/lib.rs", "pub mod sim;"),
            (
                "src/sim/mod.rs",
                "pub mod run;\npub use run::Run;\npub struct Shared;",
            ),
            ("src/sim/run.rs", "use super::Shared;\npub struct Run;"),
        ]);
        assert_eq!(circles(&graph)[0].members, [m("sim"), m("sim::run")]);
    }

    #[test]
    fn an_intra_doc_link_is_an_edge() {
        let (krate, graph) = synthetic(&[
            ("src/lib.rs", "pub mod a;\npub mod b;\npub mod c;"),
            ("src/a.rs", "//! See [`crate::b::limit`].\npub struct A;"),
            (
                "src/b.rs",
                "/// Named after [the limit](`super::c::C`) of [`crate::a::A`]\nfn f() {}",
            ),
            ("src/c.rs", "/// [`C`]: [`Vec`], [x](b::B)\npub struct C;"),
        ]);
        assert_eq!(edges(&graph, "a"), ["b"]);
        assert_eq!(edges(&graph, "b"), ["a", "c"]);
        assert!(edges(&graph, "c").is_empty());
        let found = circles(&graph);
        assert_eq!(found.len(), 1, "{found:?}");
        let text = show(&krate, &graph, &found[0]);
        assert!(text.contains("a -> b   (src/a.rs:1 (doc link))"), "{text}");
    }
}
