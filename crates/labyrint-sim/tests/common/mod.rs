//! The shared maze corpus for the integration tests (`../shared/mazes/` beside the
//! repository; a test fails loudly where it is missing).

use labyrint_maze::{parse_file, Maze};
use std::path::{Path, PathBuf};

/// The corpus folder.
pub fn corpus() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mazes");
    assert!(dir.is_dir(), "maze corpus missing at {}", dir.display());
    dir
}

/// Every maze of a corpus subfolder, sorted by file name, with its path.
pub fn mazes(sub: &str) -> Vec<(String, Maze)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus().join(sub))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|f| (f.display().to_string(), parse_file(&f).unwrap()))
        .collect()
}
