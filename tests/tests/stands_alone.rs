//! The repository stands alone: nothing in it sends a reader to a file outside
//! it, and every numbered section of `docs/model.md` that the code cites is a section there.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_owned()
}

/// Every text file of the repository, without build output, virtual envs or git.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            if !matches!(
                name.as_str(),
                "target" | ".git" | ".venv" | "results" | "__pycache__" | "node_modules"
            ) {
                files(&path, out);
            }
        } else if std::fs::read_to_string(&path).is_ok() {
            out.push(path);
        }
    }
}

fn texts() -> Vec<(PathBuf, String)> {
    let mut all = Vec::new();
    files(&root(), &mut all);
    all.into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

#[test]
fn nothing_points_outside_the_repository() {
    // Spelled in pieces so that this file does not match itself.
    let outside = [
        ["MODEL", ".md"].concat(),
        ["ARCHITECTURE", ".md"].concat(),
        ["../", "shared"].concat(),
        ["shared", "/"].concat(),
    ];
    let mut found = Vec::new();
    for (path, text) in texts() {
        for (n, line) in text.lines().enumerate() {
            if outside.iter().any(|o| line.contains(o.as_str())) {
                found.push(format!("{}:{}: {line}", path.display(), n + 1));
            }
        }
    }
    assert!(
        found.is_empty(),
        "outside references:\n{}",
        found.join("\n")
    );
}

#[test]
fn every_cited_section_of_the_model_exists() {
    let model = std::fs::read_to_string(root().join("docs/model.md")).unwrap();
    let sections: Vec<u32> = model
        .lines()
        .filter_map(|l| l.strip_prefix("## "))
        .filter_map(|l| l.split_once(". "))
        .filter_map(|(n, _)| n.parse().ok())
        .collect();
    assert_eq!(sections, (1..=7).collect::<Vec<_>>(), "docs/model.md §1–§7");
    let mut cited = 0;
    for (path, text) in texts() {
        for part in text.split(["model.md ", "§"].concat().as_str()).skip(1) {
            let n: String = part.chars().take_while(char::is_ascii_digit).collect();
            let n: u32 = n
                .parse()
                .unwrap_or_else(|_| panic!("{}: a § without a number: {part:.40}", path.display()));
            assert!(sections.contains(&n), "{}: §{n}", path.display());
            cited += 1;
        }
    }
    assert!(cited > 30, "the code cites the model's sections ({cited})");
}

#[test]
fn the_science_does_no_io() {
    // `core` is what every product shares: it reads no argument, file or
    // environment and prints nothing.
    let mut all = Vec::new();
    files(&root().join("core/src"), &mut all);
    let io = [
        "std::fs",
        "std::env",
        "std::io",
        "std::process",
        "println!",
        "eprintln!",
    ];
    for path in all {
        let text = std::fs::read_to_string(&path).unwrap();
        for word in io {
            assert!(!text.contains(word), "{} uses {word}", path.display());
        }
    }
}
