//! The mission at cell level (SPEC 1, 4.1): the robot's decisions from cell to cell.
//!
//! [`Mission::step`] is handed what the robot observes where it stands and answers with the
//! next [`Motion`]. The top of the seed's hierarchy is the [`Task`] (Explore, Return, PickUp,
//! Deliver, Return again); the motions are what the lower states (driving a cell, turning,
//! stopping) carry out. The same code is driven by the cell-level simulator, the physics
//! simulator and the firmware.
//!
//! The mission keeps the robot's pose in map terms: it starts at [`Cell::ORIGIN`] facing map
//! north (see the crate docs: the map is a torus, so this is no loss), and assumes each motion
//! it asks for is carried out.

use crate::cell::{Cell, Heading, Turn};
use crate::cellset::CellSet;
use crate::explore::{BestParams, Follower, StopRule, Strategy};
use crate::flood::{FillMode, Flood, FloodError, Stop};
use crate::map::{Knowledge, Map};
use crate::observe::{close_extent, Extent, Observation};
use crate::proof::Proof;
use crate::route::{walk, RouteError};

/// The task, the middle level of the seed's state machine (SPEC 4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Task {
    /// Explore until the stop rule holds (avsöka).
    Explore,
    /// Drive back to the start on the known shortest path (återvända).
    Return,
    /// Wait at the start for the package (upphämta).
    PickUp,
    /// Drive the package to the goal on the proven shortest path (avlämna).
    Deliver,
    /// The mission is over.
    Done,
}

/// The five timed phases of a mission, for reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Phase {
    /// Exploring.
    Explore,
    /// Back to the start after exploring.
    Return,
    /// Loading the package at the start.
    PickUp,
    /// To the goal with the package.
    Deliver,
    /// Back to the start after the drop.
    ReturnHome,
}

impl Phase {
    /// All phases in mission order.
    pub const ALL: [Phase; 5] = [
        Phase::Explore,
        Phase::Return,
        Phase::PickUp,
        Phase::Deliver,
        Phase::ReturnHome,
    ];

    /// Report name: `explore`, `return`, `pickup`, `deliver`, `return_home`.
    pub const fn name(self) -> &'static str {
        match self {
            Phase::Explore => "explore",
            Phase::Return => "return",
            Phase::PickUp => "pickup",
            Phase::Deliver => "deliver",
            Phase::ReturnHome => "return_home",
        }
    }
}

/// What the robot is asked to do next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Motion {
    /// Drive one cell forward.
    Forward,
    /// Turn on the spot.
    Turn(Turn),
    /// Stand at the start until the package is loaded.
    Load,
    /// Leave the package in the goal cell.
    Drop,
    /// Stop: the mission is over.
    Done,
}

/// Why a mission failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Failure {
    /// A wall follower came back to the same cell with the same heading: it is going round
    /// in circles and will never find (or prove) more.
    Loop {
        /// Where the loop closed.
        cell: Cell,
        /// Moves driven until it was detected.
        moves: u32,
        /// Whether the goal had been found.
        goal_found: bool,
    },
    /// Everything reachable was explored and no goal was seen.
    GoalNotFound,
    /// Everything reachable was explored and the path still cannot be proven shortest.
    Unprovable,
    /// A target cell could not be reached through known cells.
    NoRoute(Cell),
    /// A flood fill failed.
    Flood(FloodError),
    /// A route could not be read back.
    Route(RouteError),
}

impl core::fmt::Display for Failure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Failure::Loop {
                cell,
                moves,
                goal_found,
            } => write!(
                f,
                "wall follower went round in a loop (back at map cell ({}, {}) with the same heading after {moves} moves) {}",
                cell.row(),
                cell.col(),
                if *goal_found {
                    "without proving the shortest path"
                } else {
                    "without finding the goal"
                }
            ),
            Failure::GoalNotFound => write!(f, "explored everything reachable: no goal found"),
            Failure::Unprovable => write!(f, "explored everything reachable: shortest path not proven"),
            Failure::NoRoute(c) => write!(f, "no known route to map cell ({}, {})", c.row(), c.col()),
            Failure::Flood(e) => write!(f, "{e}"),
            Failure::Route(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for Failure {}

impl From<FloodError> for Failure {
    fn from(e: FloodError) -> Self {
        Failure::Flood(e)
    }
}

impl From<RouteError> for Failure {
    fn from(e: RouteError) -> Self {
        Failure::Route(e)
    }
}

/// The robot's mind at cell level: map, flood engine, pose, task and strategy.
///
/// Memory: map 1024 B, flood engine 1032 B, three cell sets of 128 B (visited, and two for the
/// proof-relevance search), and some 100 B of pose, task, proof and strategy state: at most
/// 2.5 KB on the chip, the map's 1 KB and 1.5 KB for the rest (the `size` test pins it).
pub struct Mission {
    pub(crate) map: Map,
    pub(crate) flood: Flood,
    pub(crate) visited: CellSet,
    pub(crate) extent: Extent,
    pub(crate) cell: Cell,
    pub(crate) heading: Heading,
    pub(crate) start: Cell,
    pub(crate) goal: Option<Cell>,
    task: Task,
    delivered: bool,
    loaded: bool,
    pub(crate) strategy: Strategy,
    pub(crate) stop: StopRule,
    pub(crate) follower: Follower,
    pub(crate) params: BestParams,
    /// The cell [`Strategy::Best`] is heading for, kept until it is resolved so that the
    /// choice does not swing back and forth as the robot moves.
    pub(crate) target: Option<Cell>,
    pub(crate) relevant: CellSet,
    pub(crate) reached: CellSet,
    pub(crate) proof: Option<Proof>,
    /// [`Flood::fills`] when the proof was computed: while it is unchanged, the map holds the
    /// proof's start distances.
    pub(crate) proof_fill: u16,
    pub(crate) moves: u32,
    failure: Option<Failure>,
}

impl Mission {
    /// A mission about to start: the robot at [`Cell::ORIGIN`], facing map north.
    pub fn new(strategy: Strategy, stop: StopRule) -> Mission {
        Mission {
            map: Map::new(),
            flood: Flood::new(),
            visited: CellSet::new(),
            extent: Extent::default(),
            cell: Cell::ORIGIN,
            heading: Heading::North,
            start: Cell::ORIGIN,
            goal: None,
            task: Task::Explore,
            delivered: false,
            loaded: false,
            strategy,
            stop,
            follower: Follower::default(),
            params: BestParams::default(),
            target: None,
            relevant: CellSet::new(),
            reached: CellSet::new(),
            proof: None,
            proof_fill: 0,
            moves: 0,
            failure: None,
        }
    }

    /// The same mission with other tuning of [`Strategy::Best`].
    pub fn with_params(mut self, params: BestParams) -> Mission {
        self.params = params;
        self
    }

    /// The current task.
    pub fn task(&self) -> Task {
        self.task
    }

    /// The current phase (the task, with the two returns told apart).
    pub fn phase(&self) -> Phase {
        match self.task {
            Task::Explore => Phase::Explore,
            Task::Return if !self.delivered => Phase::Return,
            Task::PickUp => Phase::PickUp,
            Task::Deliver => Phase::Deliver,
            Task::Return | Task::Done => Phase::ReturnHome,
        }
    }

    /// The robot's cell and heading in map terms.
    pub fn pose(&self) -> (Cell, Heading) {
        (self.cell, self.heading)
    }

    /// The start cell (map terms).
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The cell [`Strategy::Best`] is heading for, if it has chosen one.
    pub fn target(&self) -> Option<Cell> {
        self.target
    }

    /// The goal, once seen.
    pub fn goal(&self) -> Option<Cell> {
        self.goal
    }

    /// The map as the robot knows it.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// Cells the robot has stood in.
    pub fn visited(&self) -> &CellSet {
        &self.visited
    }

    /// The strategy.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The failure, if the mission failed.
    pub fn failure(&self) -> Option<Failure> {
        self.failure
    }

    /// Moves (cells driven) so far.
    pub fn moves(&self) -> u32 {
        self.moves
    }

    /// The start-goal proof for the current map (cached until the map changes).
    ///
    /// # Errors
    ///
    /// If a fill fails.
    pub fn proof(&mut self) -> Result<Option<Proof>, Failure> {
        let Some(goal) = self.goal else {
            return Ok(None);
        };
        if self.proof.is_none() {
            self.proof = Some(Proof::check(
                &mut self.flood,
                &mut self.map,
                self.start,
                goal,
            )?);
            self.proof_fill = self.flood.fills();
        }
        Ok(self.proof)
    }

    /// Takes in what the robot sees where it stands and answers with the next motion. The
    /// pose is advanced as if the motion were carried out.
    ///
    /// # Errors
    ///
    /// A [`Failure`] ends the mission; every later call returns it again.
    pub fn step(&mut self, obs: &Observation) -> Result<Motion, Failure> {
        if let Some(f) = self.failure {
            return Err(f);
        }
        self.observe(obs);
        let motion = self.decide();
        if let Err(f) = motion {
            self.failure = Some(f);
        }
        motion
    }

    fn observe(&mut self, obs: &Observation) {
        let (mut changed, mut closed) = (false, (None, None));
        let extent = &mut self.extent;
        obs.apply(&mut self.map, self.cell, self.heading, |c, k| {
            changed = true;
            if k == Knowledge::Open {
                let (r, col) = extent.note_open(c);
                closed = (closed.0.or(r), closed.1.or(col));
            }
        });
        changed |= close_extent(&mut self.map, closed);
        if changed {
            self.proof = None;
        }
        self.visited.insert(self.cell);
        if obs.on_goal && self.goal.is_none() {
            self.goal = Some(self.cell);
            self.proof = None;
        }
    }

    fn decide(&mut self) -> Result<Motion, Failure> {
        loop {
            match self.task {
                Task::Explore => match self.explore()? {
                    Some(h) => return Ok(self.go(h)),
                    None => self.task = Task::Return,
                },
                Task::Return if self.cell == self.start => {
                    if self.delivered {
                        self.task = Task::Done;
                    } else {
                        self.task = Task::PickUp;
                    }
                }
                Task::Return => {
                    let h = self.toward(self.start)?;
                    return Ok(self.go(h));
                }
                Task::PickUp if !self.loaded => {
                    self.loaded = true;
                    return Ok(Motion::Load);
                }
                Task::PickUp => self.task = Task::Deliver,
                Task::Deliver => {
                    let goal = self.goal.ok_or(Failure::GoalNotFound)?;
                    if self.cell == goal {
                        self.delivered = true;
                        self.task = Task::Return;
                        return Ok(Motion::Drop);
                    }
                    let h = self.toward(goal)?;
                    return Ok(self.go(h));
                }
                Task::Done => return Ok(Motion::Done),
            }
        }
    }

    /// The motion that heads for `heading`: a turn if not facing it, else a cell forward.
    fn go(&mut self, heading: Heading) -> Motion {
        if heading == self.heading {
            self.cell = self.cell.step(heading);
            self.moves += 1;
            Motion::Forward
        } else {
            let turn = self.heading.turn_to(heading);
            self.heading = heading;
            Motion::Turn(turn)
        }
    }

    /// The first step of a shortest known route from the robot to `target`, with the number
    /// of quarter turns and the length of the whole route.
    pub(crate) fn route_to(
        &mut self,
        target: Cell,
    ) -> Result<Option<(Heading, u16, u16)>, Failure> {
        let fill = self.flood.fill(
            &mut self.map,
            target,
            FillMode::Known,
            Stop::Target(self.cell),
        )?;
        let Some((_, dist)) = fill.found else {
            return Ok(None);
        };
        let (mut first, mut last, mut turns) = (None, self.heading, 0);
        walk(&self.map, self.cell, self.heading, dist, |_, h| {
            first.get_or_insert(h);
            turns += crate::route::quarter_turns(last, h);
            last = h;
            false
        })?;
        Ok(first.map(|h| (h, turns, dist)))
    }

    /// The heading of the first step toward `target` on a shortest known route.
    pub(crate) fn toward(&mut self, target: Cell) -> Result<Heading, Failure> {
        self.route_to(target)?
            .map(|(h, _, _)| h)
            .ok_or(Failure::NoRoute(target))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::FRONT_RANGE_CELLS;

    /// A toy world in map coordinates: open cells listed, everything else blocked.
    struct World {
        open: &'static [(u16, u16)],
        goal: (u16, u16),
    }

    impl World {
        fn is_open(&self, c: Cell) -> bool {
            self.open.iter().any(|&(r, col)| Cell::new(r, col) == c)
        }

        fn observe(&self, cell: Cell, h: Heading) -> Observation {
            let mut ahead = 0;
            while ahead < FRONT_RANGE_CELLS && self.is_open(cell.steps(h, ahead as u16 + 1)) {
                ahead += 1;
            }
            Observation {
                left_blocked: !self.is_open(cell.step(h.turned(Turn::Left))),
                right_blocked: !self.is_open(cell.step(h.turned(Turn::Right))),
                ahead_open: ahead,
                ahead_blocked: !self.is_open(cell.steps(h, ahead as u16 + 1)),
                on_goal: cell == Cell::new(self.goal.0, self.goal.1),
            }
        }

        /// Runs a mission, returning the (task, motion) of every step.
        fn run(&self, strategy: Strategy) -> (Vec<(Task, Motion)>, Result<(), Failure>) {
            let mut m = Mission::new(strategy, StopRule::Proven);
            let mut log = Vec::new();
            for _ in 0..500 {
                let (c, h) = m.pose();
                assert!(self.is_open(c), "the mission drove into a wall");
                match m.step(&self.observe(c, h)) {
                    Ok(Motion::Done) => {
                        log.push((m.task(), Motion::Done));
                        return (log, Ok(()));
                    }
                    Ok(motion) => log.push((m.task(), motion)),
                    Err(f) => return (log, Err(f)),
                }
            }
            (log, Err(Failure::GoalNotFound))
        }
    }

    extern crate std;
    use std::vec::Vec;

    /// Start (16, 16) facing north, a corridor north to the goal at (13, 16).
    const CORRIDOR: World = World {
        open: &[(16, 16), (15, 16), (14, 16), (13, 16)],
        goal: (13, 16),
    };

    #[test]
    fn every_task_transition_happens_in_order() {
        for s in [Strategy::Nearest, Strategy::Full, Strategy::Best] {
            let (log, result) = CORRIDOR.run(s);
            assert_eq!(result, Ok(()), "{s:?}");
            let mut tasks: Vec<Task> = log.iter().map(|(t, _)| *t).collect();
            tasks.dedup();
            assert_eq!(
                tasks,
                [
                    Task::Explore,
                    Task::Return,
                    Task::PickUp,
                    Task::Deliver,
                    Task::Return,
                    Task::Done
                ],
                "{s:?}"
            );
            let loads = log.iter().filter(|(_, m)| *m == Motion::Load).count();
            let drops = log.iter().filter(|(_, m)| *m == Motion::Drop).count();
            assert_eq!((loads, drops), (1, 1));
        }
    }

    #[test]
    fn deliver_follows_the_proven_route() {
        let (log, _) = CORRIDOR.run(Strategy::Best);
        let forwards = log
            .iter()
            .filter(|(t, m)| *t == Task::Deliver && *m == Motion::Forward)
            .count();
        assert_eq!(forwards, 3);
    }

    #[test]
    fn explored_stop_rule_stops_at_the_goal() {
        let mut m = Mission::new(Strategy::Nearest, StopRule::Explored);
        let goal = Cell::new(13, 16);
        let mut steps = 0;
        while m.task() == Task::Explore {
            let (c, h) = m.pose();
            m.step(&CORRIDOR.observe(c, h)).unwrap();
            steps += 1;
            assert!(steps < 50);
        }
        assert_eq!(m.goal(), Some(goal));
        assert_eq!(m.task(), Task::Return);
    }

    #[test]
    fn a_wall_follower_around_an_island_reports_a_loop() {
        // A ring of 8 cells around a blocked centre; the goal is not on it.
        const RING: World = World {
            open: &[
                (16, 16),
                (15, 16),
                (14, 16),
                (14, 17),
                (14, 18),
                (15, 18),
                (16, 18),
                (16, 17),
            ],
            goal: (0, 0),
        };
        for s in [Strategy::WallLeft, Strategy::WallRight] {
            let (log, result) = RING.run(s);
            assert!(
                matches!(
                    result,
                    Err(Failure::Loop {
                        goal_found: false,
                        ..
                    })
                ),
                "{s:?} {result:?}"
            );
            assert!(log.len() < 60, "detected within two laps: {}", log.len());
        }
        // The planners see that nothing is left and say the goal is not there.
        assert_eq!(RING.run(Strategy::Nearest).1, Err(Failure::GoalNotFound));
    }

    #[test]
    fn a_failure_sticks() {
        const DEAD: World = World {
            open: &[(16, 16)],
            goal: (0, 0),
        };
        let mut m = Mission::new(Strategy::Nearest, StopRule::Proven);
        let obs = DEAD.observe(Cell::ORIGIN, Heading::North);
        let mut first = None;
        for _ in 0..5 {
            if let Err(f) = m.step(&obs) {
                first.get_or_insert(f);
                assert_eq!(Some(f), first);
            }
        }
        assert_eq!(m.failure(), first);
        assert!(first.is_some());
    }
}

#[cfg(test)]
mod size {
    /// The planner's whole state is static and small: map 1024 B, flood engine 1032 B (511
    /// cells and a spare slot, two counter words of the chip's loop, the ring's size and a
    /// fill counter), three cell sets 384 B, and a few words: within the budget of the map's
    /// 1 KB plus 1.5 KB.
    #[test]
    fn mission_fits_its_memory_budget() {
        let size = core::mem::size_of::<super::Mission>();
        assert!(size <= 1024 + 1536, "Mission is {size} bytes");
        assert_eq!(core::mem::size_of::<crate::Map>(), 1024);
        assert_eq!(core::mem::size_of::<crate::Flood>(), 1032);
    }
}
