//! The shared maze corpus (`../shared/mazes/` beside the repository) parses, and the
//! micromouse originals convert to exactly the whole-cell copies.

use labyrint_maze::{parse_file, Maze};
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes");
    assert!(
        dir.is_dir(),
        "the maze corpus is missing: expected {} (shared/ beside the repository)",
        dir.display()
    );
    dir
}

fn files(sub: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(corpus().join(sub))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// The "shortest start-goal path: N cells" comment of a corpus file.
fn stated_shortest(path: &Path) -> Option<u32> {
    std::fs::read_to_string(path).ok()?.lines().find_map(|l| {
        l.strip_prefix("; shortest start-goal path: ")?
            .strip_suffix(" cells")?
            .parse()
            .ok()
    })
}

#[test]
fn every_corpus_file_parses() {
    let mut n = 0;
    for sub in [
        "handmade",
        "tsea56",
        "generated",
        "micromouse",
        "micromouse-raw",
    ] {
        for f in files(sub) {
            let m: Maze = parse_file(&f).unwrap_or_else(|e| panic!("{e}"));
            assert!(m.shortest_path().is_some());
            if let Some(s) = stated_shortest(&f) {
                assert_eq!(m.shortest_path(), Some(s), "{}", f.display());
            }
            n += 1;
        }
    }
    assert_eq!(n, 395);
}

#[test]
fn micromouse_originals_convert_to_their_copies() {
    let raw = files("micromouse-raw");
    assert_eq!(raw.len(), 10);
    for f in raw {
        let name = f.file_stem().unwrap().to_str().unwrap();
        let copy = corpus().join("micromouse").join(format!("{name}.maze"));
        let (a, b) = (parse_file(&f).unwrap(), parse_file(&copy).unwrap());
        assert_eq!(a.to_text(), b.to_text(), "{name}");
        assert_eq!(a.shortest_path(), b.shortest_path());
        assert_eq!(a.open_cells(), b.open_cells());
    }
}
