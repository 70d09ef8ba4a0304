//! The library's top-level modules import downwards only: every `crate::` and `super::` path in
//! the non-test code of src/ (in `use` lines and inline), resolved to the top-level module it
//! names (`crate::Error` through lib.rs's re-exports), must point to a module on a lower line of
//! ARCHITECTURE.md's layer diagram. Strict layers admit no cycle; a cycle is reported by name.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The top-level module of each library file, and the module path of the file within the crate.
fn library_files(src: &Path) -> Vec<(String, Vec<String>, PathBuf)> {
    let mut files = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let relative = path.strip_prefix(src).unwrap();
            let mut parts: Vec<String> = relative
                .iter()
                .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_owned())
                .collect();
            let name = parts.last().unwrap().clone();
            if parts.len() == 1 && (name == "lib" || name == "main") {
                continue;
            }
            // Test files are test code: they may reach up.
            if name == "tests" || name.ends_with("_tests") {
                continue;
            }
            if name == "mod" {
                parts.pop();
            }
            if parts[0] == "cli" {
                continue; // the binary's modules, which import the library as `afford::`
            }
            files.push((parts[0].clone(), parts, path));
        }
    }
    files.sort();
    files
}

/// `text` without its `#[cfg(test)]` items (a module or function, braces matched) and comments.
fn without_tests(text: &str) -> String {
    let text: String = text
        .lines()
        .map(|line| match line.find("//") {
            Some(i) if !line[..i].contains('"') => &line[..i],
            _ => line,
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = String::new();
    let mut rest = text.as_str();
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        let open = after.find('{');
        let semi = after.find(';');
        match (open, semi) {
            (Some(open), Some(semi)) if semi < open => rest = &after[semi + 1..],
            (Some(open), _) => {
                let mut depth = 0usize;
                let mut end = after.len();
                for (i, c) in after[open..].char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = open + i + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                rest = &after[end..];
            }
            _ => rest = "",
        }
    }
    out.push_str(rest);
    out
}

fn identifier_at(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// The first path segments after `crate::` or a chain of `super::` in `text`, resolved against
/// the file's module path, with `crate::{a, b::c}` groups split.
fn named_roots(text: &str, module_path: &[String]) -> BTreeSet<String> {
    let mut roots = BTreeSet::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < text.len() {
        let boundary = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if boundary && text[i..].starts_with("crate::") {
            let after = &text[i + "crate::".len()..];
            for root in group_roots(after) {
                roots.insert(root);
            }
            i += "crate::".len();
        } else if boundary && text[i..].starts_with("super::") {
            // `super::` k times from module path P names P without its last k segments (a
            // mod.rs is its folder's module).
            let mut depth = module_path.len();
            let mut after = &text[i..];
            while let Some(next) = after.strip_prefix("super::") {
                depth = depth.saturating_sub(1);
                after = next;
            }
            let mut resolved: Vec<String> = module_path[..depth.min(module_path.len())].to_vec();
            if resolved.is_empty() {
                resolved = group_roots(after).into_iter().collect();
                roots.extend(resolved);
            } else {
                roots.insert(resolved[0].clone());
            }
            i += text[i..].len() - after.len();
        } else {
            i += text[i..].chars().next().unwrap().len_utf8();
        }
    }
    roots
}

fn group_roots(after: &str) -> Vec<String> {
    if let Some(group) = after.strip_prefix('{') {
        // Items at depth 0 of the group, each up to its first `::`.
        let mut roots = Vec::new();
        let mut depth = 0usize;
        let mut start = true;
        for (i, c) in group.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => break,
                '}' => depth -= 1,
                ',' if depth == 0 => start = true,
                c if start && (c.is_alphanumeric() || c == '_') => {
                    roots.push(identifier_at(&group[i..]).to_owned());
                    start = false;
                }
                _ => {}
            }
        }
        roots
    } else {
        vec![identifier_at(after).to_owned()]
    }
}

/// lib.rs's `pub use module::...::Name;`: the module each re-exported name comes from.
fn reexports(lib: &str) -> BTreeMap<String, String> {
    lib.lines()
        .filter_map(|line| line.trim().strip_prefix("pub use "))
        .filter_map(|path| {
            let path = path.trim_end_matches(';');
            let module = path.split("::").next()?.to_owned();
            let name = path.rsplit("::").next()?.to_owned();
            Some((name, module))
        })
        .collect()
}

fn import_graph(root: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let src = root.join("src");
    let files = library_files(&src);
    let modules: BTreeSet<String> = files.iter().map(|(m, _, _)| m.clone()).collect();
    let renamed = reexports(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    let mut graph: BTreeMap<String, BTreeSet<String>> = modules
        .iter()
        .map(|m| (m.clone(), BTreeSet::new()))
        .collect();
    for (module, path_in_crate, file) in &files {
        let text = without_tests(&std::fs::read_to_string(file).unwrap());
        for root in named_roots(&text, path_in_crate) {
            let target = renamed.get(&root).cloned().unwrap_or(root);
            if modules.contains(&target) && &target != module {
                graph.get_mut(module).unwrap().insert(target);
            }
        }
    }
    graph
}

/// ARCHITECTURE.md's layers: the code block after the `<!-- layers -->` marker, one layer a line,
/// top first, each line's modules separated by spaces (a `(...)` note ignored).
fn documented_layers(root: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let after = text
        .split_once("<!-- layers -->")
        .expect("ARCHITECTURE.md has a <!-- layers --> block")
        .1;
    let block = after
        .split_once("```")
        .and_then(|(_, rest)| rest.split_once("```"))
        .expect("a code block after the marker")
        .0;
    block
        .lines()
        .map(|line| match line.find('(') {
            Some(i) => &line[..i],
            None => line,
        })
        .map(|line| {
            line.split(|c: char| c.is_whitespace() || c == '─' || c == '▶' || c == '│')
                .filter(|w| !w.is_empty())
                .map(str::to_owned)
                .collect::<Vec<_>>()
        })
        .filter(|layer| !layer.is_empty())
        .collect()
}

#[test]
fn top_level_modules_import_only_the_layers_below_them() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let graph = import_graph(root);
    let layers = documented_layers(root);
    let mut level = BTreeMap::new();
    for (depth, layer) in layers.iter().enumerate() {
        for module in layer {
            assert!(
                level.insert(module.clone(), depth).is_none(),
                "ARCHITECTURE.md lists {module} twice"
            );
        }
    }
    for module in graph.keys() {
        assert!(
            level.contains_key(module),
            "ARCHITECTURE.md's layers do not list src/{module}"
        );
    }
    for module in level.keys() {
        assert!(
            graph.contains_key(module),
            "ARCHITECTURE.md lists {module}, which is not a module of src/"
        );
    }
    let mut upward = Vec::new();
    for (module, imports) in &graph {
        for target in imports {
            if level[target] <= level[module] {
                upward.push(format!("{module} -> {target}"));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports that do not point to a lower layer of ARCHITECTURE.md: {upward:?}"
    );
}

#[test]
fn the_import_reader_sees_inline_grouped_super_and_reexported_paths() {
    let text = without_tests(
        "use crate::{a::X, b};\nfn f() { crate::c::g(); super::d::h(); let e: crate::Error; }\n\
         // crate::comment\n#[cfg(test)]\nmod tests { use crate::t; }\n",
    );
    let roots = named_roots(&text, &["m".to_owned(), "n".to_owned()]);
    let roots: Vec<&str> = roots.iter().map(String::as_str).collect();
    // super:: from src/m/n.rs names m, the file's own top-level module.
    assert_eq!(roots, ["Error", "a", "b", "c", "m"]);
    let top = named_roots("super::d::h();", &["m".to_owned()]);
    assert_eq!(top.into_iter().collect::<Vec<_>>(), ["d"]);
    assert_eq!(
        reexports("pub use error::Error;\n")
            .get("Error")
            .map(String::as_str),
        Some("error")
    );
}
