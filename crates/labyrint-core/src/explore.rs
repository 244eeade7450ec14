//! Exploration strategies and stop rules (SPEC 4.5), as decisions of the [`Mission`].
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
//! pessimistic start-goal lengths agree (see [`crate::proof`]): the delivered path is then a
//! true shortest path. [`StopRule::Explored`] is the 2015 contest rule: stop when the goal is
//! found; the path delivered is the shortest within the explored area.

use crate::cell::{Cell, Heading, Turn};
use crate::cellset::CellSet;
use crate::flood::{FillMode, Visit};
use crate::map::DIST_MOD;
use crate::mission::{Failure, Mission};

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
            far_permille: 900,
            turn_permille: 700,
            home_permille: 500,
            prove_slack_cells: 4,
        }
    }
}

impl Mission {
    /// The exploration decision: the heading to go, or `None` when exploration is over.
    pub(crate) fn explore(&mut self) -> Result<Option<Heading>, Failure> {
        if self.goal.is_some() && self.strategy != Strategy::Full {
            match self.stop {
                StopRule::Explored => return Ok(None),
                StopRule::Proven => {
                    if self.proof()?.is_some_and(|p| p.proven()) {
                        return Ok(None);
                    }
                }
            }
        }
        let next = match self.strategy {
            Strategy::WallLeft => return self.follow_wall(Turn::Left).map(Some),
            Strategy::WallRight => return self.follow_wall(Turn::Right).map(Some),
            Strategy::Nearest | Strategy::Full => self.nearest()?,
            Strategy::Best => self.best()?,
        };
        match next {
            Some(h) => Ok(Some(h)),
            None => self.exhausted().map(|()| None),
        }
    }

    /// Nothing left to explore: over, or failed.
    fn exhausted(&mut self) -> Result<(), Failure> {
        if self.goal.is_none() {
            return Err(Failure::GoalNotFound);
        }
        if self.stop == StopRule::Explored || self.proof()?.is_some_and(|p| p.proven()) {
            Ok(())
        } else {
            Err(Failure::Unprovable)
        }
    }

    /// Whether `cell` may still hold something to learn: not visited, not known blocked.
    fn unvisited(&self, cell: Cell) -> bool {
        !self.visited.contains(cell) && self.map.knowledge(cell) != crate::Knowledge::Blocked
    }

    /// The seed's method: an adjacent unvisited cell (straight on first), else the route to
    /// the nearest one.
    fn nearest(&mut self) -> Result<Option<Heading>, Failure> {
        let h = self.heading;
        for d in [h, h.turned(Turn::Right), h.turned(Turn::Left), h.reversed()] {
            if self.unvisited(self.cell.step(d)) {
                return Ok(Some(d));
            }
        }
        let visited = &self.visited;
        let fill =
            self.flood
                .fill_until(&mut self.map, self.cell, FillMode::Known, |c, _, _| {
                    !visited.contains(c)
                })?;
        match fill.found {
            Some((target, _)) => Ok(Some(self.toward(target)?)),
            None => Ok(None),
        }
    }

    /// [`Strategy::Best`]: keep going for the chosen target while it still matters, else
    /// choose a new one.
    fn best(&mut self) -> Result<Option<Heading>, Failure> {
        if let Some(t) = self.target {
            let matters = if self.goal.is_none() {
                self.unvisited(t)
            } else {
                self.map.is_unexplored(t)
            };
            if matters && t != self.cell {
                if let Some((h, _, _)) = self.route_to(t)? {
                    return Ok(Some(h));
                }
            }
            self.target = None;
        }
        let choice = if self.goal.is_none() {
            self.search_step()?
        } else {
            self.prove_step()?
        };
        Ok(choice.map(|(t, h)| {
            self.target = Some(t);
            h
        }))
    }

    /// Before the goal is seen: an adjacent unvisited cell, the side opening before straight
    /// on (right, straight, left, back), so that no side pocket is left behind to be fetched
    /// later with a long drive back; else, among the nearest unvisited cells, the one cheapest
    /// in time (cells and turns), with a bonus for lying deep in the maze, far from the start:
    /// the goal is rarely near the entrance (in the corpus its distance from the start is past
    /// 70 % of all cells' on average), so shallow pockets are left for last and often never
    /// needed. Side first gained 8.6 % over straight first on 500 generated course mazes,
    /// with either hand (right 243.6 s, left 243.2 s, straight 254.4 s mean).
    fn search_step(&mut self) -> Result<Option<(Cell, Heading)>, Failure> {
        let h = self.heading;
        for d in [h.turned(Turn::Right), h, h.turned(Turn::Left), h.reversed()] {
            let n = self.cell.step(d);
            if self.unvisited(n) {
                return Ok(Some((n, d)));
            }
        }
        let (mut cands, count) = self.candidates(false)?;
        let cands = &mut cands[..count];
        // Depth of each candidate: its known distance from the start (the fill stops once
        // every candidate has one).
        let mut left = cands.len();
        self.flood
            .fill_until(&mut self.map, self.start, FillMode::Known, |c, _, d| {
                if let Some(slot) = cands.iter_mut().find(|x| x.cell == c && x.depth == 0) {
                    slot.depth = d;
                    left -= 1;
                }
                left == 0
            })?;
        Ok(self.cheapest(cands, self.params.far_permille as i64))
    }

    /// Up to [`BestParams::candidates`] cells, nearest first, at most
    /// [`BestParams::slack_cells`] (with `relevant`, [`BestParams::prove_slack_cells`])
    /// farther than the nearest, reached through known cells:
    /// unvisited cells, or with `relevant` the unexplored cells of the relevant set. Each with
    /// its distance, the quarter turns of a shortest route to it and that route's first
    /// heading, all read from the one fill (depth 0, for the caller's use).
    fn candidates(&mut self, relevant: bool) -> Result<([Candidate; CANDIDATES], usize), Failure> {
        let (visited, set) = (&self.visited, &self.relevant);
        let wanted = |c: Cell, unexplored: bool| {
            if relevant {
                unexplored && set.contains(c)
            } else {
                !visited.contains(c)
            }
        };
        let p = self.params;
        let none = Candidate {
            cell: self.cell,
            dist: 0,
            turns: 0,
            first: self.heading,
            depth: 0,
        };
        let mut cands = [none; CANDIDATES];
        let mut count = 0;
        let mut nearest = None;
        let max = (p.candidates as usize).clamp(1, CANDIDATES);
        self.flood.fill_until(
            &mut self.map,
            self.cell,
            FillMode::Known,
            |c, unexplored, d| {
                if !wanted(c, unexplored) {
                    return false;
                }
                // Unexplored cells are offered once per numbered neighbour: count each once.
                if cands[..count].iter().any(|x| x.cell == c) {
                    return false;
                }
                let dmin = *nearest.get_or_insert(d);
                let slack = if relevant {
                    p.prove_slack_cells
                } else {
                    p.slack_cells
                };
                if d > dmin + slack || count == max {
                    return true;
                }
                cands[count] = Candidate {
                    cell: c,
                    dist: d,
                    ..none
                };
                count += 1;
                false
            },
        )?;
        // The numbers are distances from the robot: walk each candidate's route backwards.
        let mut kept = 0;
        for i in 0..count {
            if let Some((first, turns)) = self.back_route(cands[i].cell, cands[i].dist) {
                cands[kept] = Candidate {
                    first,
                    turns,
                    ..cands[i]
                };
                kept += 1;
            }
        }
        Ok((cands, kept))
    }

    /// A shortest known route from the robot to `target`, `dist` away, read backwards from
    /// `target` down the numbers of a fill from the robot's cell (keeping the heading where it
    /// can): its first heading and its quarter turns, counting the turn onto it.
    fn back_route(&self, target: Cell, dist: u16) -> Option<(Heading, u16)> {
        let (mut cell, mut d) = (target, dist);
        let mut last: Option<Heading> = None;
        let mut turns = 0;
        while d > 0 {
            d -= 1;
            let want = (d % DIST_MOD as u16) as u8;
            let order = match last {
                Some(h) => [h, h.turned(Turn::Right), h.turned(Turn::Left), h.reversed()],
                None => Heading::ALL,
            };
            let h = order
                .into_iter()
                .find(|&h| self.map.number(cell.step(h)) == Some(want))?;
            if let Some(l) = last {
                turns += crate::route::quarter_turns(l, h);
            }
            last = Some(h);
            cell = cell.step(h);
        }
        let first = last?.reversed();
        Some((
            first,
            turns + crate::route::quarter_turns(self.heading, first),
        ))
    }

    /// The candidate cheapest to reach in time (cells and turns), less `far_permille` of a
    /// cell for each unit of its depth.
    fn cheapest(&self, cands: &[Candidate], far_permille: i64) -> Option<(Cell, Heading)> {
        let turn = self.params.turn_permille as i64;
        cands
            .iter()
            .min_by_key(|c| {
                c.dist as i64 * 1000 + c.turns as i64 * turn - c.depth as i64 * far_permille
            })
            .map(|c| (c.cell, c.first))
    }

    /// After the goal is seen: the nearest unexplored cell that could still lie on a
    /// start-goal path shorter than the known one, `d_start(c) + d_goal(c) < known`, both
    /// distances optimistic. Cells known open, dead ends included, are never visited again.
    ///
    /// Memory: the start distances are the map's numbers (modulo 126); the goal distances
    /// come from a second search that marks a 128-byte set instead of writing numbers. The
    /// true start distance of a cell `c` at goal distance `k` lies in
    /// `[optimistic - k, known - k)` if `c` is relevant at all (triangle inequality), a window
    /// narrower than 126 whenever the proof's gap is, so the residue modulo 126 decides.
    ///
    /// The way home: the proof is done only to go home and deliver, so of the nearest
    /// candidates the one is taken that is cheapest counting [`BestParams::home_permille`] per
    /// cell of its distance from the start (an optimistic fill from the start that stops once
    /// every candidate has its distance). Without it `best` gained 3.2 % on `tsea56/`; with
    /// it, and a wider choice before the goal is seen, 7.1 % (see docs/bench.md).
    fn prove_step(&mut self) -> Result<Option<(Cell, Heading)>, Failure> {
        let Some(goal) = self.goal else {
            return Ok(None);
        };
        if self.proof.is_some() && self.proof_fill != self.flood.fills() {
            // The proof's start distances were overwritten since: compute it again.
            self.proof = None;
        }
        let Some(proof) = self.proof()? else {
            return Ok(None);
        };
        let (Some(lo_len), Some(known)) = (proof.optimistic, proof.pessimistic) else {
            return Ok(None);
        };
        // The map now holds the proof's start distances, pruned A*-style: a cell that even
        // the open torus cannot join to the goal in under `known` steps is not relevant, nor
        // is any cell behind it only.
        let relevant = &mut self.relevant;
        *relevant = CellSet::new();
        let map = &self.map;
        let modulus = DIST_MOD as u16;
        // Goal distances, through relevant cells only: every cell on a shortest path from the
        // goal to a relevant cell is itself within the bound, so pruning the rest loses none.
        // `lo % 126` changes once a level: kept, so that a cell costs no division (software
        // on the AVR, some 200 cycles each).
        let mut level = (u16::MAX, 0u16);
        self.flood.search(
            map,
            &mut self.reached,
            goal,
            FillMode::Optimistic,
            |c, unexplored, k| {
                let within = match map.number(c) {
                    Some(v) if k < known => {
                        let lo = lo_len.saturating_sub(k);
                        let hi = known - k;
                        if level.0 != k {
                            level = (k, lo % modulus);
                        }
                        // The smallest x >= lo with x = v (mod 126).
                        let mut step = v as u16 + modulus - level.1;
                        if step >= modulus {
                            step -= modulus;
                        }
                        let x = lo + step;
                        x < hi || hi - lo >= modulus
                    }
                    _ => false,
                };
                if !within {
                    return Visit::Prune;
                }
                if unexplored {
                    relevant.insert(c);
                }
                Visit::Pass
            },
        )?;
        let (mut cands, count) = self.candidates(true)?;
        let cands = &mut cands[..count];
        if self.params.home_permille > 0 && cands.len() > 1 {
            let mut left = cands.len();
            let relevant = &self.relevant;
            self.flood.fill_with(
                &mut self.map,
                self.start,
                FillMode::Optimistic,
                |c, _, d| {
                    if relevant.contains(c) {
                        if let Some(x) = cands.iter_mut().find(|x| x.cell == c && x.depth == 0) {
                            x.depth = d;
                            left -= 1;
                            if left == 0 {
                                return Visit::Stop;
                            }
                        }
                    }
                    // Relevant cells lie under `known` from the start (`d_start + d_goal <
                    // known`): nothing farther needs a number.
                    if d >= known {
                        Visit::Prune
                    } else {
                        Visit::Pass
                    }
                },
            )?;
            // A candidate the fill did not number (only where the residue window was
            // ambiguous) is at least `known` away.
            for x in cands.iter_mut().filter(|x| x.depth == 0) {
                x.depth = known;
            }
        }
        Ok(self.cheapest(cands, -(self.params.home_permille as i64)))
    }

    /// A wall follower: the first open of (hand side, straight, other side, back) relative to
    /// the heading it entered the cell with.
    fn follow_wall(&mut self, hand: Turn) -> Result<Heading, Failure> {
        let arrived = self.follower.at.is_none_or(|(c, _)| c != self.cell);
        if arrived {
            self.follower.at = Some((self.cell, self.heading));
            self.check_cycle()?;
            let h = self.heading;
            let other = if hand == Turn::Left {
                Turn::Right
            } else {
                Turn::Left
            };
            let order = [h.turned(hand), h, h.turned(other), h.reversed()];
            let want = order
                .into_iter()
                .find(|&d| self.map.knowledge(self.cell.step(d)) != crate::Knowledge::Blocked)
                .unwrap_or(h.reversed());
            self.follower.want = Some(want);
        }
        Ok(self.follower.want.unwrap_or(self.heading))
    }

    /// Brent's cycle detection on the follower's (cell, entry heading) sequence.
    fn check_cycle(&mut self) -> Result<(), Failure> {
        let key = self.cell.index() as u16 * 4 + self.heading.code() as u16;
        let f = &mut self.follower;
        if f.power == 0 {
            (f.saved, f.power, f.lam) = (key, 1, 0);
            return Ok(());
        }
        f.lam += 1;
        if key == f.saved {
            return Err(Failure::Loop {
                cell: self.cell,
                moves: self.moves,
                goal_found: self.goal.is_some(),
            });
        }
        if f.lam == f.power {
            (f.saved, f.power, f.lam) = (key, f.power * 2, 0);
        }
        Ok(())
    }
}
