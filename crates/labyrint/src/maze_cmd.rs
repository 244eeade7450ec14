//! `labyrint maze`: check, show, render and generate maze files.

use crate::common::{load_unrouted, maze_files, read_maze};
use clap::Subcommand;
use labyrint_maze::generate;
use labyrint_maze::render::{self, Svg};
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// Subcommands of `labyrint maze`.
#[derive(Subcommand)]
pub enum MazeCommand {
    /// Validate maze files; exit status 1 if any is bad (the error on stderr).
    Check {
        /// Print one JSON object per good file per line.
        #[arg(long)]
        json: bool,
        /// Also check the course's rules (tsea56: three start squares outside an enclosure
        /// of at most 15 x 15 cells, the goal inside, one-cell corridors); a file that breaks
        /// one is bad.
        #[arg(long, value_name = "SET", value_parser = labyrint_maze::rules::RULE_SETS)]
        rules: Option<String>,
        /// Maze files (text format or micromouse classic format), folders of them (searched
        /// for .maze and .txt files) or `-` for standard input.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Print a maze with start, goal and the shortest route.
    Show {
        /// Maze file (`-`: standard input); the built-in maze if left out.
        file: Option<PathBuf>,
        /// Print the flood-fill numbers (distance from the start) in every cell.
        #[arg(long)]
        flood: bool,
    },
    /// Draw a maze with its shortest route as SVG.
    Render {
        /// Maze file (`-`: standard input); the built-in maze if left out.
        file: Option<PathBuf>,
        /// Output SVG file.
        #[arg(short, long)]
        output: PathBuf,
        /// Write the flood-fill numbers into the cells.
        #[arg(long)]
        flood: bool,
    },
    /// Generate course-like mazes (the 2015 TSEA56 rules), or micromouse mazes.
    Gen {
        /// Seed of the first maze.
        #[arg(long)]
        seed: u64,
        /// Contest courses that follow the rules (`maze check --rules tsea56`): three
        /// numbered start squares outside the enclosure, one-cell corridors, loops.
        #[arg(long)]
        course: bool,
        /// Micromouse mazes of SIDE x SIDE cells (2 to 16) in whole cells, the start in the
        /// south-west corner, for `--rules micromouse`.
        #[arg(long, value_name = "SIDE", conflicts_with = "course", value_parser = clap::value_parser!(u8).range(2..=16))]
        micromouse: Option<u8>,
        /// How many mazes (seeds seed, seed + 1, ...), 1 to 100000.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        count: u64,
        /// Folder to write `course-SEED.maze` (`micromouse-SEED.maze`) files into (made if missing), or with one maze
        /// a file ending in `.maze` or `.txt`; stdout if left out.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// Why a maze that parsed has no route, in the file's places.
fn no_route(m: &labyrint_maze::Maze) -> String {
    let at = |p| match m.place(p) {
        Some((l, c)) => format!(" at {l}:{c}"),
        None => String::new(),
    };
    format!(
        "the goal{} cannot be reached from the start{}",
        at(m.goal()),
        at(m.start())
    )
}

#[derive(Serialize)]
struct CheckReport<'a> {
    file: &'a str,
    rows: usize,
    cols: usize,
    open_cells: usize,
    shortest_path: u32,
    /// The numbered start squares.
    starts: Vec<StartReport>,
    /// The rules broken, with `--rules` (empty: none).
    #[serde(skip_serializing_if = "Option::is_none")]
    rules_broken: Option<Vec<String>>,
}

#[derive(Serialize)]
struct StartReport {
    number: u8,
    line: usize,
    column: usize,
    heading: &'static str,
    shortest_path: u32,
}

fn heading_name(h: labyrint_core::Heading) -> &'static str {
    match h {
        labyrint_core::Heading::North => "north",
        labyrint_core::Heading::East => "east",
        labyrint_core::Heading::South => "south",
        labyrint_core::Heading::West => "west",
    }
}

/// Where in the file a cell is, as `LINE:COLUMN: ` (empty when not known).
fn at(m: &labyrint_maze::Maze, p: Option<labyrint_maze::Pos>) -> String {
    p.and_then(|p| m.place(p))
        .map_or(String::new(), |(l, c)| format!("{l}:{c}: "))
}

/// Runs a `labyrint maze` subcommand.
pub fn run(cmd: MazeCommand) -> Result<ExitCode, String> {
    match cmd {
        MazeCommand::Check { json, rules, files } => {
            let files = maze_files(&files)?;
            if files.is_empty() {
                return Err("no maze files found".into());
            }
            let mut bad = 0;
            for f in &files {
                match read_maze(f) {
                    Ok((name, m)) => {
                        let broken = match &rules {
                            Some(set) => Some(labyrint_maze::rules::check(&m, set)?),
                            None => None,
                        };
                        let report = CheckReport {
                            file: &name,
                            rows: m.rows(),
                            cols: m.cols(),
                            open_cells: m.open_cells(),
                            shortest_path: m.shortest_path().unwrap_or(0),
                            starts: m
                                .starts()
                                .iter()
                                .map(|s| {
                                    let (line, column) = m.place(s.pos).unwrap_or((0, 0));
                                    StartReport {
                                        number: s.number,
                                        line,
                                        column,
                                        heading: heading_name(s.heading),
                                        shortest_path: m
                                            .from_start(s.number)
                                            .and_then(|r| r.shortest_path())
                                            .unwrap_or(0),
                                    }
                                })
                                .collect(),
                            rules_broken: broken.as_ref().map(|b| {
                                b.iter().map(|v| format!("{}{v}", at(&m, v.at))).collect()
                            }),
                        };
                        if let Some(b) = broken.as_ref().filter(|b| !b.is_empty()) {
                            for v in b {
                                match v.at.and_then(|p| m.place(p)) {
                                    Some((l, c)) => eprintln!("{name}:{l}:{c}: {v}"),
                                    None => eprintln!("{name}: {v}"),
                                }
                            }
                            bad += 1;
                        }
                        if json {
                            outln!(
                                "{}",
                                serde_json::to_string(&report).map_err(|e| e.to_string())?
                            );
                        } else {
                            let starts = if report.starts.is_empty() {
                                String::new()
                            } else {
                                let each: Vec<String> = report
                                    .starts
                                    .iter()
                                    .map(|s| format!("{} ({} moves)", s.number, s.shortest_path))
                                    .collect();
                                format!(", starts {}", each.join(", "))
                            };
                            let verdict = match (&report.rules_broken, &rules) {
                                (Some(b), Some(set)) if b.is_empty() => {
                                    format!(", follows the {set} rules")
                                }
                                (Some(b), _) => format!(", breaks {} rules", b.len()),
                                _ => String::new(),
                            };
                            outln!(
                                "{name}: {}, {} x {}, {} open cells, shortest path {} moves{starts}{verdict}",
                                if report.rules_broken.as_ref().is_some_and(|b| !b.is_empty()) {
                                    "reads"
                                } else {
                                    "ok"
                                },
                                report.rows,
                                report.cols,
                                report.open_cells,
                                report.shortest_path
                            );
                        }
                    }
                    Err(e) => {
                        eprintln!("{e}");
                        bad += 1;
                    }
                }
            }
            if bad > 0 {
                eprintln!("labyrint: {bad} of {} files bad", files.len());
                return Ok(ExitCode::FAILURE);
            }
            Ok(ExitCode::SUCCESS)
        }
        MazeCommand::Show { file, flood } => {
            let (name, m) = load_unrouted(file.as_deref())?;
            let route = m.shortest_route();
            let numbers = flood.then(|| m.distances_from(m.start()));
            outln!(
                "{name}: {} x {}, {} open cells",
                m.rows(),
                m.cols(),
                m.open_cells()
            );
            out!("{}", render::text(&m, &route, numbers.as_deref()));
            if route.is_empty() {
                outln!(
                    "no route: {} ({} = start, G = goal)",
                    no_route(&m),
                    labyrint_maze::maze::heading_char(m.heading())
                );
                return Ok(ExitCode::FAILURE);
            }
            outln!(
                "shortest path: {} moves ({} = start, G = goal, * = route)",
                route.len().saturating_sub(1),
                labyrint_maze::maze::heading_char(m.heading())
            );
            Ok(ExitCode::SUCCESS)
        }
        MazeCommand::Render {
            file,
            output,
            flood,
        } => {
            let (name, m) = load_unrouted(file.as_deref())?;
            let route = m.shortest_route();
            if route.is_empty() {
                eprintln!("labyrint: {name}: drawn without a route: {}", no_route(&m));
            }
            let mut svg = Svg::new(&m);
            if flood {
                svg = svg.numbers(&m.distances_from(m.start()));
            }
            let svg = svg.route(&route, "#d1242f", 4.0).finish(&name);
            std::fs::write(&output, svg).map_err(|e| format!("{}: {e}", output.display()))?;
            eprintln!("wrote {}", output.display());
            Ok(ExitCode::SUCCESS)
        }
        MazeCommand::Gen {
            seed,
            course,
            micromouse,
            count,
            output,
        } => {
            let Some(last) = seed.checked_add(count - 1) else {
                return Err(format!(
                    "--seed {seed} --count {count}: the seeds would pass {}",
                    u64::MAX
                ));
            };
            // `-o FILE.maze` (or .txt) for one maze is that file; any other name a folder.
            let one_file = output
                .as_ref()
                .filter(|o| o.extension().is_some_and(|e| e == "maze" || e == "txt"));
            if let Some(file) = one_file {
                if count != 1 {
                    return Err(format!(
                        "-o {}: one file holds one maze; for --count {count} name a folder",
                        file.display()
                    ));
                }
            } else if let Some(dir) = &output {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            for s in seed..=last {
                let side = micromouse.map(usize::from);
                let gen = side.and_then(|n| generate::micromouse(s, n).map(|m| (m, n)));
                let (m, kind, what, flag) = if let Some((m, n)) = gen {
                    (
                        m,
                        "micromouse",
                        "micromouse maze",
                        format!(" --micromouse {n}"),
                    )
                } else if course {
                    (
                        generate::contest(s),
                        "contest",
                        "contest course",
                        " --course".to_string(),
                    )
                } else {
                    (
                        generate::course(s),
                        "course",
                        "course-like maze",
                        String::new(),
                    )
                };
                let text = format!(
                    "; generated {what}, labyrint maze gen{flag} --seed {s}\n; shortest start-goal path: {} cells\n{}",
                    m.shortest_path().unwrap_or(0),
                    m.to_text()
                );
                match &output {
                    Some(dir) => {
                        let path = match one_file {
                            Some(f) => f.clone(),
                            None => dir.join(format!("{kind}-{s}.maze")),
                        };
                        std::fs::write(&path, text)
                            .map_err(|e| format!("{}: {e}", path.display()))?;
                        outln!("{}", path.display());
                    }
                    None => out!("{text}"),
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
