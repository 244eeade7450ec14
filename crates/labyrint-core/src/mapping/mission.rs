//! The mission at cell level (SPEC 1, 4.1): the robot's decisions from cell to cell.
//!
//! [`Mission::step`] is handed what the robot observes where it stands and answers with the
//! next [`Motion`]. The top of the seed's hierarchy is the [`Task`] (Explore, Return, PickUp,
//! Deliver, Return again); the motions are what the lower states (driving a cell, turning,
//! stopping) carry out. The same code is driven by the cell-level simulator, the physics
//! simulator and the firmware.
//!
//! The mission owns what the robot knows ([`Known`]: map, pose, goal, proof) and the
//! exploration strategy ([`Explorer`]), and hands the one to the other at each decision. It
//! keeps the robot's pose in map terms and assumes each motion it asks for is carried out.

use crate::mapping::cell::{Cell, Heading, Turn};
use crate::mapping::cellset::CellSet;
use crate::mapping::explore::{BestParams, Explorer, StopRule, Strategy};
use crate::mapping::failure::Failure;
use crate::mapping::goal::{Bounds, Goal};
use crate::mapping::known::Known;
use crate::mapping::map::Map;
use crate::mapping::observe::Observation;
use crate::mapping::proof::Proof;
use core::task::Poll;

/// Cells of flood fill a call of [`Mission::begin`] or [`Mission::resume`] may do (cells
/// popped from the portable loop's queue; the chip's assembly fill counts a quarter of that a
/// cell): the slice after which a decision yields.
///
/// Measured on the chip (`cargo xtask avr-bench --decisions`, docs/firmware.md): a pop with
/// its callbacks costs 1,000 to 1,300 cycles in the dearest fills, so a slice is at most some
/// 100,000 cycles of a tick's 400,000 and its 200,000 budget, beside some 70,000 of the rest
/// of the tick.
pub const SLICE_POPS: u16 = 80;

pub use crate::mapping::failure::{CLAIM_CONTRADICTIONS, MAX_CONTRADICTIONS};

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

/// The robot's mind at cell level: what it knows, how it explores, and the task.
///
/// Memory: map 1024 B, flood engine 1060 B (its queue, and where a paused fill stands), four
/// cell sets of 128 B (visited, the cells known only from far readings, and two for the
/// proof-relevance search), the candidate slots of [`Strategy::Best`] (80 B: kept here, not
/// on the stack, so that a decision can pause in their fills) and some 130 B of pose, task,
/// proof and strategy state: at most 2.75 KB on the chip, the map's 1 KB and 1.75 KB for the
/// rest (the `size` test pins it).
pub struct Mission {
    known: Known,
    explorer: Explorer,
    task: Task,
    delivered: bool,
    loaded: bool,
    failure: Option<Failure>,
    /// Cells of fill a call may do ([`SLICE_POPS`] unless set).
    slice: u16,
    /// Exploring ended with the stop rule met: the route is claimed the shortest.
    claimed: bool,
    /// The goal and the known start-goal length when the claim was made.
    claim: Option<(Cell, Option<u16>)>,
    /// On a known route: the steps of the route's first straight at the last decision.
    straight: u8,
}

impl Mission {
    /// A mission about to start: the robot at [`Cell::ORIGIN`], facing map north.
    pub fn new(strategy: Strategy, stop: StopRule) -> Mission {
        Mission {
            known: Known::new(),
            explorer: Explorer::new(strategy, stop),
            task: Task::Explore,
            delivered: false,
            loaded: false,
            failure: None,
            slice: SLICE_POPS,
            claimed: false,
            claim: None,
            straight: 0,
        }
    }

    /// The same mission told where the goal is before it starts (known-goal mode): reaching
    /// any of `goal`'s cells counts, the proof is to the nearest of them, and the
    /// strategies plan toward it from the first cell. With `bounds`, the robot also knows
    /// the micromouse maze's size and posts (see [`Bounds`]).
    pub fn with_goal(mut self, goal: Goal, bounds: Option<Bounds>) -> Mission {
        self.known.tell(goal, bounds);
        self
    }

    /// [`Mission::with_goal`] on a mission in place, as the link tells it: taken only before
    /// the first observation (`false`, and nothing changed, after it).
    pub fn tell(&mut self, goal: Goal, bounds: Option<Bounds>) -> bool {
        if !self.known.visited().is_empty() {
            return false;
        }
        self.known.tell(goal, bounds);
        true
    }

    /// The same mission with other tuning of [`Strategy::Best`].
    pub fn with_params(mut self, params: BestParams) -> Mission {
        self.explorer.params = params;
        self
    }

    /// The same mission with another slice: at most `pops` cells of fill a call (at least
    /// 1; [`crate::mapping::flood::UNSLICED`] for whole decisions in one call). The decisions
    /// are the same whatever the slice; only the number of calls they take changes.
    pub fn with_slice(mut self, pops: u16) -> Mission {
        self.slice = pops.max(1);
        self
    }

    /// On a known route (returning, delivering, going home), how many cells the route ran
    /// straight on from the cell of the last decision: its first step's heading kept that many
    /// steps before the route turns or ends. 0 while exploring (the route is not known ahead),
    /// and before any decision on the route.
    ///
    /// A `Forward` decided at cell `C` with `straight() == n` means the robot will stop on
    /// the centre `n` cells from `C`, so it may run and brake for that one; the decisions
    /// between repeat the count less one (the same fill, the same walk down its numbers),
    /// unless the map changed.
    pub fn straight(&self) -> u8 {
        if self.task == Task::Explore {
            0
        } else {
            self.straight
        }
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

    /// What the robot knows: map, pose, visited cells, goal.
    pub fn known(&self) -> &Known {
        &self.known
    }

    /// The robot's cell and heading in map terms.
    pub fn pose(&self) -> (Cell, Heading) {
        self.known.pose()
    }

    /// The start cell (map terms).
    pub fn start(&self) -> Cell {
        self.known.start()
    }

    /// The cell [`Strategy::Best`] is heading for, if it has chosen one.
    pub fn target(&self) -> Option<Cell> {
        self.explorer.target()
    }

    /// The goal cell the robot has stood on, once it has (in the seed's mode, where it saw
    /// the goal).
    pub fn goal(&self) -> Option<Cell> {
        self.known.goal()
    }

    /// The map as the robot knows it.
    pub fn map(&self) -> &Map {
        self.known.map()
    }

    /// Cells the robot has stood in.
    pub fn visited(&self) -> &CellSet {
        self.known.visited()
    }

    /// The strategy.
    pub fn strategy(&self) -> Strategy {
        self.explorer.strategy()
    }

    /// The failure, if the mission failed.
    pub fn failure(&self) -> Option<Failure> {
        self.failure
    }

    /// Whether exploring ended with the stop rule met, so that the route the robot returns
    /// and delivers on is claimed a shortest path (proven, or everything reachable
    /// explored). Taken back if the known map then has no route home or to the goal: it
    /// cannot be the maze ([`Failure::Inconsistent`]).
    pub fn claimed(&self) -> bool {
        self.claimed
    }

    /// What was claimed, while the claim stands: the goal and the known start-goal length
    /// when it was made (`None` if no proof of that map was at hand).
    pub fn claim(&self) -> Option<(Cell, Option<u16>)> {
        self.claim.filter(|_| self.claimed)
    }

    /// Whether `obs`, seen where the mission's pose is, contradicts what the map knows
    /// (the robot may look again before it hands the observation in).
    pub fn contradicts(&self, obs: &Observation) -> bool {
        let (cell, heading) = self.pose();
        obs.contradicts(self.map(), cell, heading)
    }

    /// Moves (cells driven) so far.
    pub fn moves(&self) -> u32 {
        self.known.moves()
    }

    /// The start-goal proof for the current map (cached until the map changes).
    ///
    /// # Errors
    ///
    /// If a fill fails.
    pub fn proof(&mut self) -> Result<Option<Proof>, Failure> {
        self.known.proof()
    }

    /// Takes in what the robot sees where it stands and answers with the next motion, the
    /// whole decision at once ([`Mission::begin`] and [`Mission::resume`] until it is
    /// ready). The pose is advanced as if the motion were carried out.
    ///
    /// # Errors
    ///
    /// A [`Failure`] ends the mission; every later call returns it again.
    pub fn step(&mut self, obs: &Observation) -> Result<Motion, Failure> {
        let mut poll = self.begin(obs);
        loop {
            if let Poll::Ready(r) = poll {
                return r;
            }
            poll = self.resume();
        }
    }

    /// Takes in what the robot sees where it stands and starts the decision: the next motion
    /// if it is ready, else `Pending`, and [`Mission::resume`] goes on with it. Each call
    /// does at most [`SLICE_POPS`] cells of flood fill (and one whole fill of the chip's
    /// fast loop, see [`crate::mapping::flood`]): a decision yields when that slice is used,
    /// keeping its work so far, so that the chip spreads its fills over control ticks and no
    /// tick runs past its budget. The map does not change while a decision is pending; the
    /// result is the same as [`Mission::step`]'s.
    pub fn begin(&mut self, obs: &Observation) -> Poll<Result<Motion, Failure>> {
        if let Some(f) = self.failure {
            return Poll::Ready(Err(f));
        }
        self.begin_decision(obs);
        self.resume()
    }

    /// Takes in what the robot sees where it stands and starts the decision without working
    /// on it: [`Mission::resume`] does, from the next call on ([`Mission::begin`] is this and
    /// a first `resume`). After a failure it does nothing (`resume` returns the failure).
    pub fn begin_decision(&mut self, obs: &Observation) {
        if self.failure.is_none() {
            self.known.begin_decision();
            self.explorer.begin_decision();
            self.known.observe(obs);
        }
    }

    /// Goes on with the decision [`Mission::begin`] left pending (without one, decides
    /// afresh from the map as it is), within a new slice (of [`SLICE_POPS`] unless
    /// [`Mission::with_slice`] set another).
    pub fn resume(&mut self) -> Poll<Result<Motion, Failure>> {
        if let Some(f) = self.failure {
            return Poll::Ready(Err(f));
        }
        self.known.flood.begin_slice(self.slice);
        match self.decide() {
            Ok(Poll::Pending) => Poll::Pending,
            Ok(Poll::Ready(m)) => Poll::Ready(Ok(m)),
            Err(f) => {
                // After the claim, no known route back, or to the goal: the map the claim was
                // made on cannot be the maze (the robot drove here from the start). The claim
                // is taken back and the failure says why.
                let f = match f {
                    Failure::NoRoute(_) | Failure::Route(_) if self.claimed && !self.delivered => {
                        self.claimed = false;
                        Failure::Inconsistent {
                            contradictions: self.known.contradictions,
                        }
                    }
                    f => f,
                };
                self.failure = Some(f);
                Poll::Ready(Err(f))
            }
        }
    }

    fn decide(&mut self) -> Result<Poll<Motion>, Failure> {
        let k = &mut self.known;
        // A map that keeps contradicting itself means the robot's pose, not one reading, is
        // wrong: no route on it can be backed.
        if k.contradictions > MAX_CONTRADICTIONS {
            return Err(Failure::Inconsistent {
                contradictions: k.contradictions,
            });
        }
        loop {
            match self.task {
                Task::Explore => match self.explorer.explore(k)? {
                    Poll::Pending => return Ok(Poll::Pending),
                    Poll::Ready(Some(h)) => return Ok(Poll::Ready(go(k, h))),
                    Poll::Ready(None) if k.contradictions > CLAIM_CONTRADICTIONS => {
                        // The stop rule is met, but on a map that contradicted itself this
                        // often the robot has likely been lost on the way: no claim.
                        return Err(Failure::Inconsistent {
                            contradictions: k.contradictions,
                        });
                    }
                    Poll::Ready(None) => {
                        self.claimed = true;
                        // The proof the stop rule was met on, if the explorer left it.
                        let length = k.proof.and_then(|p| p.pessimistic);
                        // The goal cell the known route ends on (the one stood on, with no
                        // proof at hand).
                        let end = k.proof.and_then(|p| p.end).or(k.found);
                        self.claim = end.map(|g| (g, length));
                        self.task = Task::Return;
                    }
                },
                Task::Return if k.cell == k.start => {
                    if self.delivered {
                        self.task = Task::Done;
                    } else {
                        self.task = Task::PickUp;
                    }
                }
                // A route is a whole fill: in a call of its own unless this one is fresh.
                Task::Return | Task::Deliver if !k.flood.fresh_slice() => return Ok(Poll::Pending),
                Task::Return => {
                    let (h, run) = k.toward(k.start)?;
                    self.straight = run;
                    return Ok(Poll::Ready(go(k, h)));
                }
                Task::PickUp if !self.loaded => {
                    self.loaded = true;
                    return Ok(Poll::Ready(Motion::Load));
                }
                Task::PickUp => self.task = Task::Deliver,
                Task::Deliver => {
                    let goal = self
                        .claim
                        .map(|(g, _)| g)
                        .or(k.found)
                        .ok_or(Failure::GoalNotFound)?;
                    if k.cell == goal {
                        self.delivered = true;
                        self.task = Task::Return;
                        return Ok(Poll::Ready(Motion::Drop));
                    }
                    let (h, run) = k.toward(goal)?;
                    self.straight = run;
                    return Ok(Poll::Ready(go(k, h)));
                }
                Task::Done => return Ok(Poll::Ready(Motion::Done)),
            }
        }
    }
}

/// The motion that heads for `heading`: a turn if not facing it, else a cell forward (the
/// pose advanced as if it were carried out).
///
/// Forward into a cell that is unexplored while the robot faces it (it has just read it, so
/// the reading contradicted what was known and the cell went back to unexplored) is not
/// driven blind: the robot looks again instead (a turn by nothing, then a decision at rest),
/// and that reading is written.
fn go(k: &mut Known, heading: Heading) -> Motion {
    if heading == k.heading && k.map.is_unexplored(k.cell.step(heading)) {
        Motion::Turn(Turn::Straight)
    } else if heading == k.heading {
        k.cell = k.cell.step(heading);
        k.moves += 1;
        Motion::Forward
    } else {
        let turn = k.heading.turn_to(heading);
        k.heading = heading;
        Motion::Turn(turn)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::observe::FRONT_RANGE_CELLS;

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
                ahead_blocked: ahead < FRONT_RANGE_CELLS
                    && !self.is_open(cell.steps(h, ahead as u16 + 1)),
                on_goal: cell == Cell::new(self.goal.0, self.goal.1),
                blind: (false, false),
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
    use std::vec;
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
            let mut expected = vec![
                Task::Explore,
                Task::Return,
                Task::PickUp,
                Task::Deliver,
                Task::Return,
                Task::Done,
            ];
            if s == Strategy::Full {
                // Full looks at the cell behind the start last (the robot set off facing
                // away from it): exploring ends at the start, there is nothing to return.
                expected.remove(1);
            }
            assert_eq!(tasks, expected, "{s:?}");
            let loads = log.iter().filter(|(_, m)| *m == Motion::Load).count();
            let drops = log.iter().filter(|(_, m)| *m == Motion::Drop).count();
            assert_eq!((loads, drops), (1, 1));
        }
    }

    /// Start (16, 16) facing north, three cells north, then two east to the goal (13, 18).
    const ELL: World = World {
        open: &[(16, 16), (15, 16), (14, 16), (13, 16), (13, 17), (13, 18)],
        goal: (13, 18),
    };

    #[test]
    fn on_a_known_route_each_forward_says_how_far_the_straight_runs() {
        let mut m = Mission::new(Strategy::Best, StopRule::Proven);
        let mut runs = Vec::new();
        for _ in 0..500 {
            let (c, h) = m.pose();
            let motion = m.step(&ELL.observe(c, h)).unwrap();
            if m.task() == Task::Explore {
                assert_eq!(m.straight(), 0, "not known ahead while exploring");
            }
            if m.task() == Task::Deliver && motion == Motion::Forward {
                runs.push(m.straight());
            }
            if motion == Motion::Done {
                break;
            }
        }
        // North three cells, turn, east two: each forward counts the cells left to the
        // straight's end from where it was decided.
        assert_eq!(runs, vec![3, 2, 1, 2, 1]);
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

    /// Drives `m` through `world` until done or failed: the cells of the delivery, and how
    /// it ended.
    fn drive(world: &World, mut m: Mission) -> (Mission, Vec<Cell>, Result<(), Failure>) {
        let mut route = Vec::new();
        for _ in 0..2000 {
            let (c, h) = m.pose();
            assert!(world.is_open(c), "the mission drove into a wall at {c:?}");
            if m.task() == Task::Deliver && route.last() != Some(&c) {
                route.push(c);
            }
            match m.step(&world.observe(c, h)) {
                Ok(Motion::Done) => return (m, route, Ok(())),
                Ok(_) => {}
                Err(f) => return (m, route, Err(f)),
            }
        }
        (m, route, Err(Failure::GoalNotFound))
    }

    /// From the start (16, 16) north to (13, 16), east to (13, 18) and south to (15, 18);
    /// a pocket west of the start at (16, 15) holds the floor mark (the seed's goal).
    const TWO_WAYS: World = World {
        open: &[
            (16, 16),
            (16, 15),
            (15, 16),
            (14, 16),
            (13, 16),
            (13, 17),
            (13, 18),
            (14, 18),
            (15, 18),
        ],
        goal: (16, 15),
    };

    #[test]
    fn a_told_goal_set_is_proven_to_its_nearest_cell() {
        // Told two cells: (15, 18), seven moves away, and (13, 17), four.
        let goal = Goal::told(&[Cell::new(15, 18), Cell::new(13, 17)]).unwrap();
        for s in [Strategy::Nearest, Strategy::Full, Strategy::Best] {
            let m = Mission::new(s, StopRule::Proven).with_goal(goal, None);
            let (m, route, end) = drive(&TWO_WAYS, m);
            assert_eq!(end, Ok(()), "{s:?}");
            let (g, len) = m.claim().expect("claimed");
            assert_eq!((g, len), (Cell::new(13, 17), Some(4)), "{s:?}");
            assert_eq!(route.len(), 5, "{s:?}: {route:?}");
            assert_eq!(route.last(), Some(&g));
        }
    }

    #[test]
    fn a_told_goal_ignores_the_floor_mark_and_the_explored_rule_stops_on_it() {
        let goal = Goal::told(&[Cell::new(13, 18)]).unwrap();
        let m = Mission::new(Strategy::Best, StopRule::Explored).with_goal(goal, None);
        let (m, route, end) = drive(&TWO_WAYS, m);
        assert_eq!(end, Ok(()));
        assert_eq!(m.goal(), Some(Cell::new(13, 18)), "found where it was told");
        assert_eq!(route.last(), Some(&Cell::new(13, 18)));
        assert_eq!(
            m.known().contradictions(),
            0,
            "the floor mark is not a contradiction"
        );
    }

    #[test]
    fn a_told_goal_that_is_a_wall_is_never_claimed() {
        // (14, 17) is blocked: no known route can end there, whatever was told.
        let goal = Goal::told(&[Cell::new(14, 17)]).unwrap();
        for s in [Strategy::Nearest, Strategy::Best] {
            let m = Mission::new(s, StopRule::Proven).with_goal(goal, None);
            let (m, _, end) = drive(&TWO_WAYS, m);
            assert!(end.is_err(), "{s:?}");
            assert!(!m.claimed(), "{s:?}");
        }
    }

    #[test]
    fn bounds_are_known_blocked_from_the_start() {
        let goal = Goal::micromouse_centre(4).unwrap();
        let m =
            Mission::new(Strategy::Best, StopRule::Proven).with_goal(goal, Bounds::micromouse(4));
        // Behind the start and to its left: outside; ahead-right: a post.
        for c in [Goal::offset(-1, 0), Goal::offset(0, -1), Goal::offset(1, 1)] {
            assert_eq!(m.map().knowledge(c), crate::Knowledge::Blocked);
        }
        assert!(m.map().is_unexplored(Goal::offset(1, 0)));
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

    #[test]
    fn forward_into_a_cell_left_unexplored_is_a_look_again() {
        // Facing a cell a contradicting reading sent back to unexplored: no blind drive.
        let mut k = Known::new();
        let ahead = k.cell.step(k.heading);
        assert!(k.map.is_unexplored(ahead));
        let (cell, moves) = (k.cell, k.moves);
        let h = k.heading;
        assert_eq!(go(&mut k, h), Motion::Turn(Turn::Straight));
        assert_eq!((k.cell, k.moves), (cell, moves), "the pose moved");
        // Seen open: forward.
        k.map.set(ahead, crate::mapping::map::Knowledge::Open);
        assert_eq!(go(&mut k, h), Motion::Forward);
        assert_eq!(k.cell, ahead);
    }
}

#[cfg(test)]
mod size {
    /// The planner's whole state is static and small: map 1024 B, flood engine 1060 B (511
    /// cells and a spare slot, two counter words of the chip's loop, the ring's size, a fill
    /// counter, the slice and a paused fill's 24 B), four cell sets 512 B, the candidate
    /// slots 80 B, and a few words: within the budget of the map's 1 KB plus 1.75 KB.
    #[test]
    fn mission_fits_its_memory_budget() {
        let size = core::mem::size_of::<super::Mission>();
        assert!(size <= 1024 + 1792, "Mission is {size} bytes");
        assert_eq!(core::mem::size_of::<crate::Map>(), 1024);
        assert_eq!(core::mem::size_of::<crate::Flood>(), 1060);
    }
}
