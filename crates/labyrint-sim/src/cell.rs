//! The cell-level simulator: a point robot in a maze, driven by the core's mission.
//!
//! Each step the robot observes its cell exactly as the observation model says
//! ([`observe`]), the mission answers with a motion, and the simulator carries it out and
//! times it with the [`TimeModel`], per phase. A forward motion into a blocked cell would be
//! a crash; it is reported as a failure (the mission never asks for one).

use crate::frame::Frame;
use labyrint_core::{
    Mission, Motion, Observation, Phase, StopRule, Strategy, Tally, TimeModel, Turn,
    FRONT_RANGE_CELLS,
};
use labyrint_maze::{Maze, Pos};

/// Steps after which a run is stopped as a failure (no strategy needs nearly as many).
pub const STEP_LIMIT: u32 = 100_000;

/// What the robot at `pos` facing `heading` (maze terms) sees.
pub fn observe(maze: &Maze, pos: Pos, heading: labyrint_core::Heading) -> Observation {
    let blocked = |h| !pos.step(h).is_some_and(|p| maze.is_open(p));
    let mut ahead_open = 0;
    let mut ahead_blocked = false;
    let mut p = pos;
    for _ in 0..FRONT_RANGE_CELLS {
        match p.step(heading).filter(|&n| maze.is_open(n)) {
            Some(n) => {
                ahead_open += 1;
                p = n;
            }
            None => {
                ahead_blocked = true;
                break;
            }
        }
    }
    Observation {
        left_blocked: blocked(heading.turned(Turn::Left)),
        right_blocked: blocked(heading.turned(Turn::Right)),
        ahead_open,
        ahead_blocked,
        on_goal: pos == maze.goal(),
        blind: (false, false),
    }
}

/// The result of one mission run.
#[derive(Clone, Debug)]
pub struct Run {
    /// The mission ended with the robot back at the start after the drop.
    pub completed: bool,
    /// Why it did not, if it did not.
    pub failure: Option<String>,
    /// Time of each phase in [`Phase::ALL`] order, ms.
    pub phase_ms: [u64; 5],
    /// Cells driven, all phases.
    pub moves: u32,
    /// Cells driven in each phase, in [`Phase::ALL`] order.
    pub phase_moves: [u32; 5],
    /// Turns on the spot (of 90 or 180 degrees), all phases.
    pub turns: u32,
    /// Distinct cells stood in by the end of exploration.
    pub cells_visited: u32,
    /// Exploration time until the goal was seen, ms (the rest of exploration proves the
    /// path); `None` if it never was.
    pub goal_found_ms: Option<u64>,
    /// The cells of the delivery, start first (maze terms).
    pub route: Vec<Pos>,
    /// Every cell the robot stood in, in order (maze terms).
    pub path: Vec<Pos>,
    /// For each maze cell (row-major), whether the robot knew it at the end.
    pub known: Vec<bool>,
    /// What the robot knew of each maze cell at the moment it stopped exploring (`None`:
    /// it never did), for the picture of its proof ([`crate::proof`]).
    pub at_stop: Option<Vec<crate::proof::Seen>>,
}

impl Run {
    /// Total mission time, ms.
    pub fn mission_ms(&self) -> u64 {
        self.phase_ms.iter().sum()
    }
}

/// Runs a whole mission of `strategy` with `stop` on `maze`.
pub fn run(maze: &Maze, strategy: Strategy, stop: StopRule, time: &TimeModel) -> Run {
    run_with(maze, Mission::new(strategy, stop), time)
}

/// Runs a whole mission on `maze`, from `mission` as given (e.g. with its
/// [`Mission::with_params`] tuning).
pub fn run_with(maze: &Maze, mut mission: Mission, time: &TimeModel) -> Run {
    let frame = Frame::of(maze);
    let (mut pos, mut heading) = (maze.start(), maze.heading());
    let mut tallies = [Tally::default(); 5];
    let mut current = Phase::Explore;
    let mut out = Run {
        completed: false,
        failure: None,
        phase_ms: [0; 5],
        moves: 0,
        phase_moves: [0; 5],
        turns: 0,
        cells_visited: 0,
        goal_found_ms: None,
        route: Vec::new(),
        path: vec![pos],
        known: Vec::new(),
        at_stop: None,
    };
    let slot = |p: Phase| Phase::ALL.iter().position(|&q| q == p).unwrap_or(0);
    for _ in 0..STEP_LIMIT {
        let motion = mission.step(&observe(maze, pos, heading));
        let phase = mission.phase();
        if out.goal_found_ms.is_none() && mission.goal().is_some() {
            let mut t = tallies[0];
            t.stop(time);
            out.goal_found_ms = Some(t.ms);
        }
        if phase != current {
            tallies[slot(current)].stop(time);
            if current == Phase::Explore {
                out.cells_visited = mission.visited().len() as u32;
                out.at_stop = Some(frame.seen(maze, mission.map()));
            }
            if phase == Phase::Deliver {
                out.route.push(pos);
            }
            current = phase;
        }
        let tally = &mut tallies[slot(phase)];
        match motion {
            Ok(Motion::Forward) => {
                match pos.step(heading).filter(|&n| maze.is_open(n)) {
                    Some(n) => pos = n,
                    None => {
                        out.failure = Some(format!(
                            "crashed: asked to drive into a wall at row {}, col {}",
                            pos.row, pos.col
                        ));
                        break;
                    }
                }
                if phase == Phase::Explore {
                    tally.forward();
                } else {
                    tally.forward_on_route();
                }
                out.moves += 1;
                out.phase_moves[slot(phase)] += 1;
                out.path.push(pos);
                if phase == Phase::Deliver {
                    out.route.push(pos);
                }
            }
            Ok(Motion::Turn(t)) => {
                heading = heading.turned(t);
                tally.turn(time, t.quarter_turns_clockwise());
                out.turns += 1;
            }
            Ok(Motion::Load) => tally.wait(time, time.load_ms),
            Ok(Motion::Drop) => tally.stop(time),
            Ok(Motion::Done) => {
                tally.stop(time);
                out.completed = pos == maze.start();
                if !out.completed {
                    out.failure = Some("stopped away from the start".into());
                }
                break;
            }
            Err(f) => {
                out.failure = Some(frame.failure_text(&f, maze));
                break;
            }
        }
    }
    if !out.completed && out.failure.is_none() {
        out.failure = Some(format!("step limit of {STEP_LIMIT} reached"));
    }
    if out.cells_visited == 0 {
        out.cells_visited = mission.visited().len() as u32;
    }
    for (i, t) in tallies.iter_mut().enumerate() {
        t.stop(time);
        out.phase_ms[i] = t.ms;
    }
    out.known = (0..maze.rows())
        .flat_map(|r| (0..maze.cols()).map(move |c| Pos::new(r, c)))
        .map(|p| !mission.map().is_unexplored(frame.to_map(p)))
        .collect();
    out
}

/// The mission after `steps` steps of `strategy` on `maze` (for benchmarks that need a
/// map as a robot really has it half way through exploring).
pub fn mission_after(maze: &Maze, strategy: Strategy, stop: StopRule, steps: u32) -> Mission {
    let mut mission = Mission::new(strategy, stop);
    let (mut pos, mut heading) = (maze.start(), maze.heading());
    for _ in 0..steps {
        match mission.step(&observe(maze, pos, heading)) {
            Ok(Motion::Forward) => {
                if let Some(n) = pos.step(heading).filter(|&n| maze.is_open(n)) {
                    pos = n;
                }
            }
            Ok(Motion::Turn(t)) => heading = heading.turned(t),
            _ => break,
        }
    }
    mission
}

/// The time of the mission's lower bound: four legs of the true shortest distance, each a
/// straight run from rest to rest (no turns), the first at the exploring speed (the way to
/// the goal is not known yet) and the three others on known routes at the run speed, plus
/// loading the package. No mission can be faster.
pub fn lower_bound_ms(maze: &Maze, time: &TimeModel) -> u64 {
    let d = maze.shortest_path().unwrap_or(0);
    time.run_ms(d) as u64 + 3 * time.route_run_ms(d) as u64 + time.load_ms as u64
}

/// The time model of a robot driven with `p`: its speeds and accelerations
/// ([`TimeModel::for_robot`]), and its arcs' speed where it turns in arcs.
pub fn model_of(p: &labyrint_core::Params) -> TimeModel {
    let arcs = if p.arc_turns {
        p.arc_speed_mm_s() as u32
    } else {
        0
    };
    TimeModel::for_robot(p.speed_mm_s, p.run_speed_mm_s, p.accel_mm_s2, p.brake_mm_s2)
        .with_arcs(arcs)
}

/// The robot's fastest profile: the default robot's speeds and accelerations with its known
/// routes run at the top of their range, 9/10 of its wheels' speed at full duty (540 mm/s),
/// and their quarter turns driven as arcs (`--turns arc`, at the arcs' speed).
pub fn fastest_profile() -> TimeModel {
    let p = labyrint_core::Params::default();
    model_of(&labyrint_core::Params {
        run_speed_mm_s: p.full_speed_mm_s * 9 / 10,
        arc_turns: true,
        ..p
    })
}

/// The mission's second bound: one true shortest route (`Maze::shortest_route`, straight on
/// where it can) driven four times (to the goal, back, with the package, back) as it is, its
/// straights at the run speed and braking of `fastest` and its turns (those within the
/// route; not the turn-arounds) as `fastest` takes them (arcs, or stops and turns on the
/// spot), plus loading. It counts what
/// [`lower_bound_ms`] leaves out, the route's turns and stops, at the robot's fastest
/// profile ([`fastest_profile`]).
pub fn route_bound_ms(maze: &Maze, fastest: &TimeModel) -> u64 {
    let route = maze.shortest_route();
    let mut leg = Tally::default();
    let mut heading = None;
    for w in route.windows(2) {
        let Some(h) = labyrint_core::Heading::ALL
            .into_iter()
            .find(|&h| w[0].step(h) == Some(w[1]))
        else {
            continue;
        };
        if let Some(last) = heading.filter(|&l| l != h) {
            let last: labyrint_core::Heading = last;
            leg.turn(fastest, last.turn_to(h).quarter_turns_clockwise());
        }
        heading = Some(h);
        leg.forward_on_route();
    }
    leg.stop(fastest);
    4 * leg.ms + fastest.load_ms as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maze(text: &str) -> Maze {
        labyrint_maze::parse("t", text).unwrap()
    }

    #[test]
    fn observation_sees_the_cell_ahead() {
        let m = maze("#######\n#>....G\n#######\n");
        let o = observe(&m, m.start(), m.heading());
        assert_eq!((o.ahead_open, o.ahead_blocked), (1, false));
        assert!(o.left_blocked && o.right_blocked && !o.on_goal);
        let o = observe(&m, Pos::new(1, 6), m.heading());
        assert_eq!((o.ahead_open, o.ahead_blocked), (0, true));
    }

    #[test]
    fn tiny_mission_completes_for_every_strategy() {
        let m = maze("#####\n#>.G#\n#####\n");
        for s in Strategy::ALL {
            let r = run(&m, s, StopRule::Proven, &TimeModel::DEFAULT);
            assert!(r.completed, "{}: {:?}", s.name(), r.failure);
            assert_eq!(r.route.len(), 3, "{}", s.name());
            assert!(r.mission_ms() >= lower_bound_ms(&m, &TimeModel::DEFAULT));
            assert!(r.mission_ms() >= route_bound_ms(&m, &fastest_profile()));
        }
    }

    /// `TimeModel::DEFAULT` is the built-in robot's (robots/default.toml): its speeds,
    /// accelerations and arcs.
    #[test]
    fn the_default_time_model_is_the_built_in_robots() {
        assert_eq!(
            TimeModel::DEFAULT,
            model_of(&labyrint_core::Params::default())
        );
    }

    #[test]
    fn the_route_bound_drives_the_route_four_times_with_its_turns() {
        let m = maze("#####\n#>..#\n###.#\n###G#\n#####\n");
        let f = fastest_profile();
        assert_eq!((f.run_mm_s, f.arc_mm_s), (540, 300));
        // Two cells east, a right turn, two cells south: on the spot, ...
        let spot = f.with_arcs(0);
        let leg = 2 * (spot.route_run_ms(2) + spot.stop_ms) + spot.turn90_ms;
        assert_eq!(route_bound_ms(&m, &spot), 4 * leg as u64 + f.load_ms as u64);
        // ... and in an arc, faster.
        assert!(route_bound_ms(&m, &f) < route_bound_ms(&m, &spot));
        // An arc is still slower than no turn at all: four cells straight at the run speed.
        assert!(route_bound_ms(&m, &f) > 4 * f.route_run_ms(4) as u64 + f.load_ms as u64);
    }
}
