//! Exploration strategies and stop rules (SPEC 4.5): the [`Explorer`], which the mission
//! owns and hands what the robot knows ([`Known`]) at each decision.
//!
//! Each decision returns the heading the robot should go next, or `None` when exploration is
//! over. The strategies:
//!
//! - [`Strategy::WallLeft`], [`Strategy::WallRight`]: keep a hand on the wall. The seed
//!   rejects them because the maze has loops and islands; they are kept as the baseline that
//!   fails there. Their choice depends only on the cell and the heading they entered it with,
//!   so when that pair repeats they are in a cycle for ever: Brent's cycle detection (two
//!   words of state) notices it within two laps and the mission fails with
//!   [`Failure::Loop`].
//! - [`Strategy::Nearest`]: the seed's method: an adjacent cell not yet visited if there is
//!   one (straight on first), else flood fill to the nearest one and follow that route.
//! - [`Strategy::Full`]: like `Nearest`, but goes on until every reachable cell has been
//!   visited and every cell next to one is known: the upper baseline.
//! - [`Strategy::Best`]: ours, aimed at the whole mission's time. Before the goal is seen it
//!   takes side openings before going straight on, and otherwise chooses among the nearest
//!   candidate cells by travel *time* (turns cost) with a bonus for depth (distance from the
//!   start). Once the goal is seen, only unexplored cells that could still make the
//!   start-goal path shorter matter (`d_start + d_goal < known`, optimistic distances): it
//!   drives to the cheapest of the nearest such cells counting the way home (a cell near the
//!   start costs less: the robot must go back there anyway), and never into a known dead
//!   end. It keeps a chosen target until it is resolved, so its choice does not swing back
//!   and forth.
//!
//! The stop rules: [`StopRule::Proven`] (the default) stops when the optimistic and the
//! pessimistic start-goal lengths agree (see [`crate::mapping::proof`]): the delivered path is then a
//! true shortest path. [`StopRule::Explored`] is the 2015 contest rule: stop when the goal is
//! found; the path delivered is the shortest within the explored area.

use crate::mapping::cell::{Cell, Heading, Turn};
use crate::mapping::cellset::CellSet;
use crate::mapping::failure::Failure;
use crate::mapping::flood::{FillMode, Visit};
use crate::mapping::known::Known;
use crate::mapping::map::Knowledge;
use core::task::Poll;

/// An exploration strategy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Strategy {
    /// Left-hand wall follower (baseline, fails on islands and loops).
    WallLeft,
    /// Right-hand wall follower (baseline, fails on islands and loops).
    WallRight,
    /// The seed's nearest-unexplored method.
    Nearest,
    /// Explore every reachable cell, then go on.
    Full,
    /// Time-aware frontier choice; after the goal, only cells that can shorten the path.
    Best,
}

impl Strategy {
    /// All strategies, in report order.
    pub const ALL: [Strategy; 5] = [
        Strategy::WallLeft,
        Strategy::WallRight,
        Strategy::Nearest,
        Strategy::Full,
        Strategy::Best,
    ];

    /// The name used on the command line: `wall-left`, `wall-right`, `nearest`, `full`, `best`.
    pub const fn name(self) -> &'static str {
        match self {
            Strategy::WallLeft => "wall-left",
            Strategy::WallRight => "wall-right",
            Strategy::Nearest => "nearest",
            Strategy::Full => "full",
            Strategy::Best => "best",
        }
    }

    /// The strategy with this name.
    pub fn from_name(name: &str) -> Option<Strategy> {
        Strategy::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// When exploration may stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StopRule {
    /// When the known path is proven shortest (SPEC 4.5).
    Proven,
    /// When the goal is found (the 2015 contest rule: shortest within the explored area).
    Explored,
}

impl StopRule {
    /// The name used on the command line: `proven` or `explored`.
    pub const fn name(self) -> &'static str {
        match self {
            StopRule::Proven => "proven",
            StopRule::Explored => "explored",
        }
    }

    /// The rule with this name.
    pub fn from_name(name: &str) -> Option<StopRule> {
        [StopRule::Proven, StopRule::Explored]
            .into_iter()
            .find(|s| s.name() == name)
    }
}

/// Wall-follower state: the heading it entered its cell with, and Brent's cycle detector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Follower {
    at: Option<(Cell, Heading)>,
    want: Option<Heading>,
    saved: u16,
    power: u32,
    lam: u32,
}

mod best;

/// How many candidate cells [`Strategy::Best`] weighs before the goal is seen.
const CANDIDATES: usize = 8;

/// A cell [`Strategy::Best`] weighs going to.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    cell: Cell,
    /// Cells from the robot through known cells.
    dist: u16,
    /// Quarter turns on the way, the turn onto it included.
    turns: u16,
    /// The way's first heading.
    first: Heading,
    /// Known distance from the start (0 where not used).
    depth: u16,
}

impl Candidate {
    /// An empty slot.
    const NONE: Candidate = Candidate {
        cell: Cell::ORIGIN,
        dist: 0,
        turns: 0,
        first: Heading::North,
        depth: 0,
    };
}

/// Tuning of [`Strategy::Best`] (the defaults are what the corpus benchmark chose).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BestParams {
    /// Before the goal is seen: how much farther than the nearest a candidate may be, in cells.
    pub slack_cells: u16,
    /// Candidates weighed, at most 8.
    pub candidates: u8,
    /// Bonus per cell of a candidate's distance from the start, per mille of a cell.
    pub far_permille: u32,
    /// Cost of a quarter turn, per mille of a cell.
    pub turn_permille: u32,
    /// While proving: cost per cell of a candidate's (optimistic) distance from the start, per
    /// mille of a cell, so that the cells proved first are those on the way home.
    pub home_permille: u32,
    /// While proving: how much farther than the nearest a candidate may be, in cells.
    pub prove_slack_cells: u16,
}

impl Default for BestParams {
    fn default() -> Self {
        BestParams {
            slack_cells: 16,
            candidates: 8,
            far_permille: 800,
            turn_permille: 700,
            home_permille: 600,
            prove_slack_cells: 4,
        }
    }
}

/// A strategy with its state: the wall follower's cycle detector, [`Strategy::Best`]'s
/// tuning, the target it keeps, two cell sets for its proof-relevance search, and the
/// candidates of a decision under way.
pub struct Explorer {
    strategy: Strategy,
    stop: StopRule,
    follower: Follower,
    pub(crate) params: BestParams,
    /// The cell [`Strategy::Best`] is heading for, kept until it is resolved so that the
    /// choice does not swing back and forth as the robot moves.
    target: Option<Cell>,
    relevant: CellSet,
    reached: CellSet,
    /// Which goal cell's relevance search is under way (one a cell of a told goal).
    rel_at: u8,
    /// The candidates of the decision under way (the first `count`), and the distance of the
    /// nearest one, kept here so that their fills can pause between calls.
    cands: [Candidate; CANDIDATES],
    count: u8,
    nearest: Option<u16>,
    /// Where a decision left pending stands (see [`Resume`]).
    resume: Resume,
}

/// How far a decision left pending has got. A decision yields when its flood engine's slice
/// runs out (see [`crate::mapping::flood`]): in the middle of a sliced fill, which goes on at
/// the next call, or before a whole fill that is to have a call of its own. Everything a
/// part leaves for the next is kept (the proof in [`Known`], the relevant set and the
/// candidates here), so that the chip can spread a decision over control ticks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Resume {
    /// A fresh decision.
    #[default]
    Fresh,
    /// The proof is being computed ([`Known::proof_poll`]).
    Proving,
    /// The stop rule's proof is computed (and not proven).
    Proved,
    /// The fill of [`Strategy::Nearest`], or [`Strategy::Best`]'s relevance search, is under
    /// way.
    Searching,
    /// [`Strategy::Best`]'s candidates are being found.
    Candidates,
    /// [`Strategy::Best`]'s candidates are being weighed (their depth, or the way home).
    Weighing,
    /// [`Strategy::Nearest`] found the cell to go to: the route to it is next.
    Toward(Cell),
    /// Nothing is left to explore: the proof says whether that is the end or a failure.
    Exhausted,
    /// [`Strategy::Best`] is finding the way to a told goal not reached yet.
    Goalward,
}

/// The tags of the explorer's sliced fills (see [`crate::mapping::flood::Flood::fill_sliced`]).
mod tag {
    pub(super) const NEAREST: u8 = 2;
    pub(super) const RELEVANT: u8 = 3;
    pub(super) const CANDIDATES: u8 = 4;
    pub(super) const DEPTH: u8 = 5;
    pub(super) const HOME: u8 = 6;
    pub(super) const GOALWARD: u8 = 8;
}

impl Explorer {
    /// A strategy about to explore under a stop rule, with [`Strategy::Best`]'s defaults.
    pub fn new(strategy: Strategy, stop: StopRule) -> Explorer {
        Explorer {
            strategy,
            stop,
            follower: Follower::default(),
            params: BestParams::default(),
            target: None,
            relevant: CellSet::new(),
            reached: CellSet::new(),
            rel_at: 0,
            cands: [Candidate::NONE; CANDIDATES],
            count: 0,
            nearest: None,
            resume: Resume::Fresh,
        }
    }

    /// The strategy.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The cell [`Strategy::Best`] is heading for, if it has chosen one.
    pub fn target(&self) -> Option<Cell> {
        self.target
    }

    /// The exploration decision: the heading to go, or `None` when exploration is over.
    ///
    /// `Pending` when the decision yields (see [`Resume`]): the next call goes on where it
    /// stopped, with the map unchanged in between.
    pub(crate) fn explore(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        let r = self.explore_part(k);
        if !matches!(r, Ok(Poll::Pending)) {
            self.resume = Resume::Fresh;
        }
        r
    }

    /// A new decision begins: whatever the last one left pending is forgotten.
    pub(crate) fn begin_decision(&mut self) {
        self.resume = Resume::Fresh;
    }

    fn explore_part(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        match self.resume {
            Resume::Exhausted => return self.exhausted(k),
            Resume::Toward(t) => return Ok(Poll::Ready(Some(k.toward(t)?.0))),
            _ => {}
        }
        if matches!(self.resume, Resume::Fresh | Resume::Proving)
            && k.goal.is_some()
            && self.strategy != Strategy::Full
        {
            match self.stop {
                // Found: stood on (a told goal is known before it is found).
                StopRule::Explored if k.found.is_some() => return Ok(Poll::Ready(None)),
                StopRule::Explored => {}
                StopRule::Proven => {
                    let cached = k.proof.is_some();
                    let Poll::Ready(proof) = k.proof_poll()? else {
                        self.resume = Resume::Proving;
                        return Ok(Poll::Pending);
                    };
                    if proof.is_some_and(|p| p.proven()) {
                        return Ok(Poll::Ready(None));
                    }
                    if !cached {
                        // The proof was computed now: the rest in the next call.
                        self.resume = Resume::Proved;
                        return Ok(Poll::Pending);
                    }
                }
            }
        }
        let next = match self.strategy {
            Strategy::WallLeft => {
                return self.follow_wall(k, Turn::Left).map(Some).map(Poll::Ready)
            }
            Strategy::WallRight => {
                return self.follow_wall(k, Turn::Right).map(Some).map(Poll::Ready)
            }
            Strategy::Nearest | Strategy::Full => self.nearest(k)?,
            Strategy::Best => self.best(k)?,
        };
        match next {
            Poll::Pending => Ok(Poll::Pending),
            Poll::Ready(Some(h)) => Ok(Poll::Ready(Some(h))),
            Poll::Ready(None) => self.exhausted(k),
        }
    }

    /// Nothing left to explore: over (`None`), or failed.
    fn exhausted(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        if k.goal.is_none() || (self.stop == StopRule::Explored && k.found.is_none()) {
            return Err(Failure::GoalNotFound);
        }
        if self.stop == StopRule::Explored {
            return Ok(Poll::Ready(None));
        }
        let Poll::Ready(proof) = k.proof_poll()? else {
            self.resume = Resume::Exhausted;
            return Ok(Poll::Pending);
        };
        if proof.is_some_and(|p| p.proven()) {
            Ok(Poll::Ready(None))
        } else {
            Err(Failure::Unprovable)
        }
    }

    /// The seed's method: an adjacent unvisited cell (straight on first), else the route to
    /// the nearest one.
    fn nearest(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        let h = k.heading;
        for d in [h, h.turned(Turn::Right), h.turned(Turn::Left), h.reversed()] {
            if k.unvisited(k.cell.step(d)) {
                return Ok(Poll::Ready(Some(d)));
            }
        }
        let visited = &k.visited;
        let fill = k.flood.fill_sliced(
            tag::NEAREST,
            &mut k.map,
            k.cell,
            FillMode::Known,
            &mut |c, _, _| {
                if visited.contains(c) {
                    Visit::Pass
                } else {
                    Visit::Stop
                }
            },
        )?;
        let Poll::Ready(fill) = fill else {
            self.resume = Resume::Searching;
            return Ok(Poll::Pending);
        };
        match fill.found {
            // The route is a whole fill: in a call of its own unless this one is fresh.
            Some((target, _)) if !k.flood.fresh_slice() => {
                self.resume = Resume::Toward(target);
                Ok(Poll::Pending)
            }
            Some((target, _)) => Ok(Poll::Ready(Some(k.toward(target)?.0))),
            None => Ok(Poll::Ready(None)),
        }
    }

    /// [`Strategy::Best`]: keep going for the chosen target while it still matters, else
    /// choose a new one.
    fn best(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        if k.goal.is_some_and(|g| g.is_told()) && k.found.is_none() {
            return self.goalward(k);
        }
        if matches!(self.resume, Resume::Fresh | Resume::Proved) {
            if let Some(t) = self.target {
                let matters = if k.goal.is_none() {
                    k.unvisited(t)
                } else {
                    k.map.is_unexplored(t)
                };
                if matters && t != k.cell {
                    if let Some((h, _, _, _)) = k.route_to(t)? {
                        return Ok(Poll::Ready(Some(h)));
                    }
                }
                self.target = None;
            }
        }
        let choice = if k.goal.is_none() {
            self.search_step(k)?
        } else {
            self.prove_step(k)?
        };
        let Poll::Ready(choice) = choice else {
            return Ok(Poll::Pending);
        };
        Ok(Poll::Ready(choice.map(|(t, h)| {
            self.target = Some(t);
            h
        })))
    }

    /// A wall follower: the first open of (hand side, straight, other side, back) relative to
    /// the heading it entered the cell with.
    fn follow_wall(&mut self, k: &Known, hand: Turn) -> Result<Heading, Failure> {
        let arrived = self.follower.at.is_none_or(|(c, _)| c != k.cell);
        if arrived {
            self.follower.at = Some((k.cell, k.heading));
            self.check_cycle(k)?;
            let h = k.heading;
            let other = if hand == Turn::Left {
                Turn::Right
            } else {
                Turn::Left
            };
            let order = [h.turned(hand), h, h.turned(other), h.reversed()];
            let want = order
                .into_iter()
                .find(|&d| k.map.knowledge(k.cell.step(d)) != Knowledge::Blocked)
                .unwrap_or(h.reversed());
            self.follower.want = Some(want);
        }
        Ok(self.follower.want.unwrap_or(k.heading))
    }

    /// Brent's cycle detection on the follower's (cell, entry heading) sequence.
    fn check_cycle(&mut self, k: &Known) -> Result<(), Failure> {
        let key = k.cell.index() as u16 * 4 + k.heading.code() as u16;
        let f = &mut self.follower;
        if f.power == 0 {
            (f.saved, f.power, f.lam) = (key, 1, 0);
            return Ok(());
        }
        f.lam += 1;
        if key == f.saved {
            return Err(Failure::Loop {
                cell: k.cell,
                moves: k.moves,
                goal_found: k.found.is_some(),
            });
        }
        if f.lam == f.power {
            (f.saved, f.power, f.lam) = (key, f.power * 2, 0);
        }
        Ok(())
    }
}
