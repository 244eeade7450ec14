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
use crate::mapping::map::{Knowledge, DIST_MOD};
use crate::mapping::proof::Proof;
use crate::mapping::route::quarter_turns;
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

/// A strategy with its state: the wall follower's cycle detector, [`Strategy::Best`]'s
/// tuning, the target it keeps, and two cell sets for its proof-relevance search.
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
    /// Where a decision left pending stands (see [`Resume`]).
    resume: Resume,
}

/// How far a decision left pending has got. A decision yields where its work is kept in
/// state that outlives it (the proof in [`Known`], the relevant set here), so that the chip
/// can spread its fills over control ticks: after the stop rule's proof, if it had to be
/// computed, and after [`Strategy::Best`]'s relevance search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Resume {
    /// A fresh decision.
    #[default]
    Fresh,
    /// The stop rule's proof is computed (and not proven).
    Proved,
    /// [`Strategy::Best`]'s relevance search is done: candidates and the way home are next.
    Relevant,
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

    fn explore_part(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        if self.resume == Resume::Fresh && k.goal.is_some() && self.strategy != Strategy::Full {
            match self.stop {
                StopRule::Explored => return Ok(Poll::Ready(None)),
                StopRule::Proven => {
                    let fills = k.flood.fills();
                    if k.proof()?.is_some_and(|p| p.proven()) {
                        return Ok(Poll::Ready(None));
                    }
                    if k.flood.fills() != fills {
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
            Strategy::Nearest | Strategy::Full => Explorer::nearest(k)?,
            Strategy::Best => match self.best(k)? {
                Poll::Ready(h) => h,
                Poll::Pending => return Ok(Poll::Pending),
            },
        };
        match next {
            Some(h) => Ok(Poll::Ready(Some(h))),
            None => self.exhausted(k).map(|()| Poll::Ready(None)),
        }
    }

    /// Nothing left to explore: over, or failed.
    fn exhausted(&self, k: &mut Known) -> Result<(), Failure> {
        if k.goal.is_none() {
            return Err(Failure::GoalNotFound);
        }
        if self.stop == StopRule::Explored || k.proof()?.is_some_and(|p| p.proven()) {
            Ok(())
        } else {
            Err(Failure::Unprovable)
        }
    }

    /// The seed's method: an adjacent unvisited cell (straight on first), else the route to
    /// the nearest one.
    fn nearest(k: &mut Known) -> Result<Option<Heading>, Failure> {
        let h = k.heading;
        for d in [h, h.turned(Turn::Right), h.turned(Turn::Left), h.reversed()] {
            if k.unvisited(k.cell.step(d)) {
                return Ok(Some(d));
            }
        }
        let visited = &k.visited;
        let fill = k
            .flood
            .fill_until(&mut k.map, k.cell, FillMode::Known, |c, _, _| {
                !visited.contains(c)
            })?;
        match fill.found {
            Some((target, _)) => Ok(Some(k.toward(target)?)),
            None => Ok(None),
        }
    }

    /// [`Strategy::Best`]: keep going for the chosen target while it still matters, else
    /// choose a new one.
    fn best(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        if self.resume == Resume::Relevant {
            // The target was dropped before the relevance search.
        } else if let Some(t) = self.target {
            let matters = if k.goal.is_none() {
                k.unvisited(t)
            } else {
                k.map.is_unexplored(t)
            };
            if matters && t != k.cell {
                if let Some((h, _, _)) = k.route_to(t)? {
                    return Ok(Poll::Ready(Some(h)));
                }
            }
            self.target = None;
        }
        let choice = if k.goal.is_none() {
            self.search_step(k)?
        } else {
            match self.prove_step(k)? {
                Poll::Ready(c) => c,
                Poll::Pending => return Ok(Poll::Pending),
            }
        };
        Ok(Poll::Ready(choice.map(|(t, h)| {
            self.target = Some(t);
            h
        })))
    }

    /// Before the goal is seen: an adjacent unvisited cell, the side opening before straight
    /// on (right, straight, left, back), so that no side pocket is left behind to be fetched
    /// later with a long drive back; else, among the nearest unvisited cells, the one cheapest
    /// in time (cells and turns), with a bonus for lying deep in the maze, far from the start:
    /// the goal is rarely near the entrance (in the corpus its distance from the start is past
    /// 70 % of all cells' on average), so shallow pockets are left for last and often never
    /// needed. Side first gained 8.6 % over straight first on 500 generated course mazes,
    /// with either hand (right 243.6 s, left 243.2 s, straight 254.4 s mean).
    fn search_step(&mut self, k: &mut Known) -> Result<Option<(Cell, Heading)>, Failure> {
        let h = k.heading;
        for d in [h.turned(Turn::Right), h, h.turned(Turn::Left), h.reversed()] {
            let n = k.cell.step(d);
            if k.unvisited(n) {
                return Ok(Some((n, d)));
            }
        }
        let (mut cands, count) = self.candidates(k, false)?;
        let cands = &mut cands[..count];
        // Depth of each candidate: its known distance from the start (the fill stops once
        // every candidate has one).
        let mut left = cands.len();
        k.flood
            .fill_until(&mut k.map, k.start, FillMode::Known, |c, _, d| {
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
    fn candidates(
        &self,
        k: &mut Known,
        relevant: bool,
    ) -> Result<([Candidate; CANDIDATES], usize), Failure> {
        let (visited, set) = (&k.visited, &self.relevant);
        let wanted = |c: Cell, unexplored: bool| {
            if relevant {
                unexplored && set.contains(c)
            } else {
                !visited.contains(c)
            }
        };
        let p = self.params;
        let none = Candidate {
            cell: k.cell,
            dist: 0,
            turns: 0,
            first: k.heading,
            depth: 0,
        };
        let mut cands = [none; CANDIDATES];
        let mut count = 0;
        let mut nearest = None;
        let max = (p.candidates as usize).clamp(1, CANDIDATES);
        k.flood
            .fill_until(&mut k.map, k.cell, FillMode::Known, |c, unexplored, d| {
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
            })?;
        // The numbers are distances from the robot: walk each candidate's route backwards.
        let mut kept = 0;
        for i in 0..count {
            if let Some((first, turns)) = Explorer::back_route(k, cands[i].cell, cands[i].dist) {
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
    fn back_route(k: &Known, target: Cell, dist: u16) -> Option<(Heading, u16)> {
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
                .find(|&h| k.map.number(cell.step(h)) == Some(want))?;
            if let Some(l) = last {
                turns += quarter_turns(l, h);
            }
            last = Some(h);
            cell = cell.step(h);
        }
        let first = last?.reversed();
        Some((first, turns + quarter_turns(k.heading, first)))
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
    ///
    /// In two parts: the relevance search, then (`Pending` in between) the candidates and the
    /// way home.
    fn prove_step(&mut self, k: &mut Known) -> Result<Poll<Option<(Cell, Heading)>>, Failure> {
        let Some(goal) = k.goal else {
            return Ok(Poll::Ready(None));
        };
        if self.resume == Resume::Relevant {
            // The relevance search of the proof in `k` is done; nothing changed the map since.
            let Some(Proof {
                pessimistic: Some(known),
                ..
            }) = k.proof
            else {
                return Ok(Poll::Ready(None));
            };
            return self.prove_choice(k, known).map(Poll::Ready);
        }
        if k.proof.is_some() && k.proof_fill != k.flood.fills() {
            // The proof's start distances were overwritten since: compute it again.
            k.proof = None;
        }
        let Some(proof) = k.proof()? else {
            return Ok(Poll::Ready(None));
        };
        let (Some(lo_len), Some(known)) = (proof.optimistic, proof.pessimistic) else {
            return Ok(Poll::Ready(None));
        };
        // The map now holds the proof's start distances, pruned A*-style: a cell that even
        // the open torus cannot join to the goal in under `known` steps is not relevant, nor
        // is any cell behind it only.
        let relevant = &mut self.relevant;
        *relevant = CellSet::new();
        let map = &k.map;
        let modulus = DIST_MOD as u16;
        // Goal distances, through relevant cells only: every cell on a shortest path from the
        // goal to a relevant cell is itself within the bound, so pruning the rest loses none.
        // `lo % 126` changes once a level: kept, so that a cell costs no division (software
        // on the AVR, some 200 cycles each).
        let mut level = (u16::MAX, 0u16);
        k.flood.search(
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
        self.resume = Resume::Relevant;
        Ok(Poll::Pending)
    }

    /// The second part of [`Explorer::prove_step`]: of the nearest relevant cells, the one
    /// cheapest counting the way home; `known` is the proof's pessimistic length.
    fn prove_choice(
        &mut self,
        k: &mut Known,
        known: u16,
    ) -> Result<Option<(Cell, Heading)>, Failure> {
        let (mut cands, count) = self.candidates(k, true)?;
        let cands = &mut cands[..count];
        if self.params.home_permille > 0 && cands.len() > 1 {
            let mut left = cands.len();
            let relevant = &self.relevant;
            // Every candidate lies within `reach` of the robot on the torus.
            let robot = k.cell;
            let reach = cands
                .iter()
                .map(|x| robot.torus_distance(x.cell))
                .max()
                .unwrap_or(0);
            k.flood
                .fill_with(&mut k.map, k.start, FillMode::Optimistic, |c, _, d| {
                    if relevant.contains(c) {
                        if let Some(x) = cands.iter_mut().find(|x| x.cell == c && x.depth == 0) {
                            x.depth = d;
                            left -= 1;
                            if left == 0 {
                                return Visit::Stop;
                            }
                        }
                    }
                    // A candidate lies under `known` from the start (`d_start + d_goal <
                    // known`), so a cell on a shortest way to it has `d` plus its distance to
                    // the candidate under `known`; that distance is at least its torus
                    // distance to the robot less `reach`. The rest is pruned, A*-style toward
                    // the robot: one torus distance a cell.
                    if d + robot.torus_distance(c).saturating_sub(reach) >= known {
                        Visit::Prune
                    } else {
                        Visit::Pass
                    }
                })?;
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
                goal_found: k.goal.is_some(),
            });
        }
        if f.lam == f.power {
            (f.saved, f.power, f.lam) = (key, f.power * 2, 0);
        }
        Ok(())
    }
}
