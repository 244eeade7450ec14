//! The shared maze corpus for the integration tests (`../shared/mazes/` beside the
//! repository; a test fails loudly where it is missing).

use labyrint_core::{Heading, Mission, Motion};
use labyrint_maze::{parse_file, Maze};
use labyrint_sim::cell::Run;
use labyrint_sim::goal::Briefing;
use labyrint_sim::physics::PhysicsRun;
use std::path::{Path, PathBuf};

/// `p` driven as the built-in robot was before its known routes were run fast and in arcs:
/// its known routes at the exploring speed, every turn on the spot.
#[allow(dead_code)] // not every test crate that shares this module runs the physics
pub fn careful(p: labyrint_core::Params) -> labyrint_core::Params {
    labyrint_core::Params {
        arc_turns: false,
        run_speed_mm_s: p.speed_mm_s,
        ..p
    }
}

/// Whether a physics run delivered from the start to the goal on a true shortest path.
#[allow(dead_code)] // not every test crate that shares this module runs the physics
pub fn on_shortest(maze: &Maze, r: &PhysicsRun) -> bool {
    r.route.first() == Some(&maze.start())
        && r.route.last() == Some(&maze.goal())
        && (r.route.len() - 1) as u32 == maze.shortest_path().unwrap()
}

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

/// The delivered route is a path of open, adjacent cells from the start to a cell of the goal
/// as `brief` has it, as long as the true shortest path to its nearest cell.
#[allow(dead_code)] // not every test crate that shares this module checks routes
pub fn assert_true_shortest(name: &str, maze: &Maze, brief: &Briefing, r: &Run) {
    assert!(r.completed, "{name}: {:?}", r.failure);
    assert_eq!(r.route.first(), Some(&maze.start()), "{name}");
    assert!(
        r.route.last().is_some_and(|&p| brief.is_goal(maze, p)),
        "{name}"
    );
    assert!(r.route.iter().all(|&p| maze.is_open(p)), "{name}");
    for w in r.route.windows(2) {
        let adjacent = Heading::ALL.iter().any(|&h| w[0].step(h) == Some(w[1]));
        assert!(adjacent, "{name}: {:?} -> {:?}", w[0], w[1]);
    }
    assert_eq!(
        (r.route.len() - 1) as u32,
        brief.shortest(maze).unwrap(),
        "{name}: not a true shortest path"
    );
}

/// `mission` driven call by call on `maze` (a new observation, then `resume` while
/// pending), as the chip spreads its decisions over ticks: its motions, the calls it took
/// and the most calls one decision took.
#[allow(dead_code)] // not every test crate that shares this module drives slices
pub fn drive_sliced(maze: &Maze, mut mission: Mission) -> (Vec<String>, u32, u32) {
    use std::task::Poll;
    let (mut pos, mut heading) = (maze.start(), maze.heading());
    let (mut log, mut calls, mut most) = (Vec::new(), 0, 0);
    for _ in 0..labyrint_sim::cell::STEP_LIMIT {
        let mut poll = mission.begin(&labyrint_sim::cell::observe(maze, pos, heading));
        let mut parts = 1;
        let motion = loop {
            if let Poll::Ready(r) = poll {
                break r;
            }
            poll = mission.resume();
            parts += 1;
        };
        calls += parts;
        most = most.max(parts);
        log.push(format!("{motion:?}"));
        match motion {
            Ok(Motion::Forward) => pos = pos.step(heading).expect("inside the maze"),
            Ok(Motion::Turn(t)) => heading = heading.turned(t),
            Ok(Motion::Done) | Err(_) => break,
            Ok(_) => {}
        }
    }
    (log, calls, most)
}
