//! A peer's per-maze figures (`labyrint bench --peer FILE.csv`), to print beside ours: a CSV
//! with a header, a `maze` column (the maze file's name without its extension) and a column
//! of whole numbers (`total_steps` by default), as in `../shared/peers/`.

use std::collections::HashMap;
use std::path::Path;

/// A peer's figure per maze name.
#[derive(Clone, Debug, Default)]
pub struct Peer {
    /// What the figures are called (the column's name).
    pub column: String,
    figures: HashMap<String, u32>,
}

impl Peer {
    /// Reads `path`, taking `column` as the figure.
    ///
    /// # Errors
    ///
    /// `FILE:LINE: what` for a missing column, a row of another width, a figure that is not
    /// a whole number or a maze named twice; `FILE: what` if it cannot be read or is empty.
    pub fn read(path: &Path, column: &str) -> Result<Peer, String> {
        let name = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(format!("{name}: empty, no header"));
        };
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |c: &str| {
            cols.iter().position(|&h| h == c).ok_or_else(|| {
                format!(
                    "{name}:1: no column {c:?} (the header has {})",
                    cols.join(", ")
                )
            })
        };
        let (maze_at, figure_at) = (find("maze")?, find(column)?);
        let mut figures = HashMap::new();
        for (n, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != cols.len() {
                return Err(format!(
                    "{name}:{n}: {} fields where the header has {}",
                    cells.len(),
                    cols.len()
                ));
            }
            let figure: u32 = cells[figure_at].parse().map_err(|_| {
                format!(
                    "{name}:{n}: {column} {:?} is not a whole number",
                    cells[figure_at]
                )
            })?;
            if figures.insert(cells[maze_at].to_string(), figure).is_some() {
                return Err(format!(
                    "{name}:{n}: maze {:?} a second time",
                    cells[maze_at]
                ));
            }
        }
        if figures.is_empty() {
            return Err(format!("{name}: a header and no rows"));
        }
        Ok(Peer {
            column: column.to_string(),
            figures,
        })
    }

    /// The figure for the maze file `file` (matched by its name without the extension).
    pub fn figure(&self, file: &str) -> Option<u32> {
        let stem = Path::new(file).file_stem()?.to_str()?;
        self.figures.get(stem).copied()
    }

    /// How many mazes it has figures for.
    pub fn len(&self) -> usize {
        self.figures.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peer(text: &str) -> Result<Peer, String> {
        let dir = std::env::temp_dir().join(format!("labyrint-peer-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("p.csv");
        std::fs::write(&f, text).unwrap();
        let r =
            Peer::read(&f, "total_steps").map_err(|e| e.replace(&f.display().to_string(), "p.csv"));
        std::fs::remove_dir_all(&dir).unwrap();
        r
    }

    #[test]
    fn figures_are_read_and_bad_rows_named() {
        let p = peer("maze,search_steps,total_steps\n13ye,243,290\n86,151,172\n").unwrap();
        assert_eq!(p.figure("../x/13ye.maze"), Some(290));
        assert_eq!(p.figure("86.maze"), Some(172));
        assert_eq!(p.figure("other.maze"), None);
        assert_eq!(p.len(), 2);
        assert_eq!(
            peer("maze,steps\na,1\n").unwrap_err(),
            "p.csv:1: no column \"total_steps\" (the header has maze, steps)"
        );
        assert_eq!(
            peer("maze,total_steps\na,1,2\n").unwrap_err(),
            "p.csv:2: 3 fields where the header has 2"
        );
        assert_eq!(
            peer("maze,total_steps\na,x\n").unwrap_err(),
            "p.csv:2: total_steps \"x\" is not a whole number"
        );
        assert_eq!(
            peer("maze,total_steps\na,1\na,2\n").unwrap_err(),
            "p.csv:3: maze \"a\" a second time"
        );
        assert_eq!(peer("").unwrap_err(), "p.csv: empty, no header");
        assert_eq!(
            peer("maze,total_steps\n").unwrap_err(),
            "p.csv: a header and no rows"
        );
    }
}
