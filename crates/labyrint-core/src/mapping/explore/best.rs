//! [`Strategy::Best`](super::Strategy::Best)'s choice of a new target: before the goal is seen, the nearest
//! candidates weighed by time and depth ([`Explorer::search_step`]); after, the cells that
//! can still shorten the path weighed by time and the way home ([`Explorer::prove_step`]).
//!
//! Each choice is a chain of fills, all of them sliced (see [`crate::mapping::flood`]): it may
//! pause in any of them, and the next call goes on there, [`Resume`] saying which.

use super::{tag, Candidate, Explorer, Resume, CANDIDATES};
use crate::mapping::cell::{Cell, Heading, Turn};
use crate::mapping::cellset::CellSet;
use crate::mapping::failure::Failure;
use crate::mapping::flood::{FillMode, Visit};
use crate::mapping::known::Known;
use crate::mapping::map::{Knowledge, DIST_MOD};
use crate::mapping::proof::Proof;
use crate::mapping::route::{prev_residue, quarter_turns};
use core::task::Poll;

impl Explorer {
    /// Before the goal is seen: an adjacent unvisited cell, the side opening before straight
    /// on (right, straight, left, back), so that no side pocket is left behind to be fetched
    /// later with a long drive back; else, among the nearest unvisited cells, the one cheapest
    /// in time (cells and turns), with a bonus for lying deep in the maze, far from the start:
    /// the goal is rarely near the entrance (in the corpus its distance from the start is past
    /// 70 % of all cells' on average), so shallow pockets are left for last and often never
    /// needed. Side first gained 8.6 % over straight first on 500 generated course mazes,
    /// with either hand (right 243.6 s, left 243.2 s, straight 254.4 s mean).
    pub(super) fn search_step(
        &mut self,
        k: &mut Known,
    ) -> Result<Poll<Option<(Cell, Heading)>>, Failure> {
        if matches!(self.resume, Resume::Fresh | Resume::Proved) {
            let h = k.heading;
            for d in [h.turned(Turn::Right), h, h.turned(Turn::Left), h.reversed()] {
                let n = k.cell.step(d);
                if k.unvisited(n) {
                    return Ok(Poll::Ready(Some((n, d))));
                }
            }
            self.start_candidates(k);
        }
        if self.resume == Resume::Candidates {
            if self.candidates(k, false)?.is_pending() {
                return Ok(Poll::Pending);
            }
            self.resume = Resume::Weighing;
        }
        // Depth of each candidate: its known distance from the start (the fill stops once
        // every candidate has one).
        let cands = &mut self.cands[..self.count as usize];
        let mut left = cands.iter().filter(|x| x.depth == 0).count();
        let visited = &k.visited;
        let fill = k.flood.fill_sliced(
            tag::DEPTH,
            &mut k.map,
            k.start,
            FillMode::Known,
            &mut |c, _, d| {
                // Candidates are unvisited: most cells are not, and cost no scan of the slots.
                if visited.contains(c) {
                    return Visit::Pass;
                }
                if let Some(slot) = cands.iter_mut().find(|x| x.cell == c && x.depth == 0) {
                    slot.depth = d;
                    left -= 1;
                }
                if left == 0 {
                    Visit::Stop
                } else {
                    Visit::Pass
                }
            },
        )?;
        if fill.is_pending() {
            return Ok(Poll::Pending);
        }
        let far = self.params.far_permille as i64;
        Ok(Poll::Ready(self.cheapest(far)))
    }

    /// A told goal not reached yet: the first step of a shortest optimistic route (unexplored
    /// cells taken open) to the nearest goal cell, the micromouse's classic flood toward the
    /// centre. Each cell seen on the way changes the route as needed; once a goal cell is
    /// reached, [`Explorer::prove_step`] takes over. `None` if even the open unexplored
    /// cells join the robot to no goal cell.
    pub(super) fn goalward(&mut self, k: &mut Known) -> Result<Poll<Option<Heading>>, Failure> {
        let Some(goal) = k.goal else {
            return Ok(Poll::Ready(None));
        };
        let fill = k.flood.fill_sliced(
            tag::GOALWARD,
            &mut k.map,
            k.cell,
            FillMode::Optimistic,
            &mut |c, _, _| {
                if goal.contains(c) {
                    Visit::Stop
                } else {
                    Visit::Pass
                }
            },
        )?;
        let Poll::Ready(fill) = fill else {
            self.resume = Resume::Goalward;
            return Ok(Poll::Pending);
        };
        let Some((g, dist)) = fill.found else {
            return Ok(Poll::Ready(None));
        };
        k.flood.charge(dist / 2);
        Ok(Poll::Ready(
            Explorer::back_route(k, g, dist).map(|(first, _)| first),
        ))
    }

    /// Empties the candidate slots: a candidate search begins.
    fn start_candidates(&mut self, k: &Known) {
        self.cands = [Candidate {
            cell: k.cell,
            first: k.heading,
            ..Candidate::NONE
        }; CANDIDATES];
        self.count = 0;
        self.nearest = None;
        self.resume = Resume::Candidates;
    }

    /// Up to [`super::BestParams::candidates`] cells, nearest first, at most
    /// [`super::BestParams::slack_cells`] (with `relevant`,
    /// [`super::BestParams::prove_slack_cells`]) farther than the nearest, reached through
    /// known cells: unvisited cells, or with `relevant` the unexplored cells of the relevant
    /// set. Each with its distance, the quarter turns of a shortest route to it and that
    /// route's first heading, all read from the one fill (depth 0, for the caller's use).
    /// They go into the candidate slots, which [`Explorer::start_candidates`] emptied.
    fn candidates(&mut self, k: &mut Known, relevant: bool) -> Result<Poll<()>, Failure> {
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
            first: k.heading,
            ..Candidate::NONE
        };
        let max = (p.candidates as usize).clamp(1, CANDIDATES);
        let (cands, count, nearest) = (&mut self.cands, &mut self.count, &mut self.nearest);
        let fill = k.flood.fill_sliced(
            tag::CANDIDATES,
            &mut k.map,
            k.cell,
            FillMode::Known,
            &mut |c, unexplored, d| {
                let n = *count as usize;
                // Unexplored cells are offered once per numbered neighbour: count each once.
                if !wanted(c, unexplored) || cands[..n].iter().any(|x| x.cell == c) {
                    return Visit::Pass;
                }
                let dmin = *nearest.get_or_insert(d);
                let slack = if relevant {
                    p.prove_slack_cells
                } else {
                    p.slack_cells
                };
                if d > dmin + slack || n == max {
                    return Visit::Stop;
                }
                cands[n] = Candidate {
                    cell: c,
                    dist: d,
                    ..none
                };
                *count += 1;
                Visit::Pass
            },
        )?;
        if fill.is_pending() {
            return Ok(Poll::Pending);
        }
        // The numbers are distances from the robot: walk each candidate's route backwards
        // (charged to the slice, two steps a pop).
        let mut kept = 0;
        for i in 0..self.count as usize {
            let c = self.cands[i];
            k.flood.charge(c.dist / 2);
            if let Some((first, turns)) = Explorer::back_route(k, c.cell, c.dist) {
                self.cands[kept] = Candidate { first, turns, ..c };
                kept += 1;
            }
        }
        self.count = kept as u8;
        Ok(Poll::Ready(()))
    }

    /// A shortest known route from the robot to `target`, `dist` away, read backwards from
    /// `target` down the numbers of a fill from the robot's cell (keeping the heading where it
    /// can): its first heading and its quarter turns, counting the turn onto it.
    fn back_route(k: &Known, target: Cell, dist: u16) -> Option<(Heading, u16)> {
        let (mut cell, mut d) = (target, dist);
        let mut last: Option<Heading> = None;
        let mut turns = 0;
        // The residue of `d`, counted down with it: no division a step.
        let mut want = (dist % DIST_MOD as u16) as u8;
        while d > 0 {
            d -= 1;
            want = prev_residue(want);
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

    /// Of the candidate slots, the one cheapest to reach in time (cells and turns), less
    /// `far_permille` of a cell for each unit of its depth.
    fn cheapest(&self, far_permille: i64) -> Option<(Cell, Heading)> {
        let turn = self.params.turn_permille as i64;
        self.cands[..self.count as usize]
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
    /// candidates the one is taken that is cheapest counting [`super::BestParams::home_permille`]
    /// per cell of its distance from the start (an optimistic fill from the start that stops
    /// once every candidate has its distance). Without it `best` gained 3.2 % on `tsea56/`;
    /// with it, and a wider choice before the goal is seen, 7.1 % (see docs/bench.md).
    ///
    /// In parts, each of which may pause: the proof, the relevance search, the candidates,
    /// the way home.
    pub(super) fn prove_step(
        &mut self,
        k: &mut Known,
    ) -> Result<Poll<Option<(Cell, Heading)>>, Failure> {
        let Some(goal) = k.goal else {
            return Ok(Poll::Ready(None));
        };
        if !matches!(
            self.resume,
            Resume::Searching | Resume::Candidates | Resume::Weighing
        ) {
            if k.proof.is_some() && k.proof_fill != k.flood.fills() {
                // The proof's start distances were overwritten since: compute it again.
                k.proof = None;
            }
            let Poll::Ready(proof) = k.proof_poll()? else {
                self.resume = Resume::Proving;
                return Ok(Poll::Pending);
            };
            if Explorer::bound(proof).is_none() {
                return Ok(Poll::Ready(None));
            }
            self.relevant = CellSet::new();
            self.rel_at = 0;
            self.resume = Resume::Searching;
        }
        // The relevance search, the candidates and the way home all work on the proof
        // computed above; nothing changed the map since.
        let Some((lo_len, bound)) = Explorer::bound(k.proof) else {
            return Ok(Poll::Ready(None));
        };
        if self.resume == Resume::Searching {
            // One search from each goal cell: a cell is relevant to the goal if it is to one
            // of its cells (the nearest goal cell is one of them).
            while let Some(&g) = goal.cells().get(self.rel_at as usize) {
                if k.map.knowledge(g) != Knowledge::Blocked
                    && self.relevance(k, g, lo_len, bound)?.is_pending()
                {
                    return Ok(Poll::Pending);
                }
                self.rel_at += 1;
            }
            self.start_candidates(k);
        }
        if self.resume == Resume::Candidates {
            if self.candidates(k, true)?.is_pending() {
                return Ok(Poll::Pending);
            }
            self.resume = Resume::Weighing;
        }
        self.way_home(k, bound)
    }

    /// The optimistic and the known length of `proof`, if it has both: the bounds of
    /// the relevance search.
    fn bound(proof: Option<Proof>) -> Option<(u16, u16)> {
        let p = proof?;
        Some((p.optimistic?, p.pessimistic?))
    }

    /// The relevance search from goal cell `goal`: the map holds the proof's start
    /// distances, pruned A*-style: a cell that even the open torus cannot join to the goal
    /// in under `known` steps is not relevant, nor is any cell behind it only. The
    /// unexplored relevant cells go into the relevant set.
    fn relevance(
        &mut self,
        k: &mut Known,
        goal: Cell,
        lo_len: u16,
        known: u16,
    ) -> Result<Poll<()>, Failure> {
        let relevant = &mut self.relevant;
        let map = &k.map;
        let modulus = DIST_MOD as u16;
        // The smallest start distance `x >= lo` with the residue `v` lies under `hi`: `v`
        // is the residue of a start distance known to be at least `lo`.
        let under = |v: u8, lo: u16, lo_mod: u16, hi: u16| {
            let mut step = v as u16 + modulus - lo_mod;
            if step >= modulus {
                step -= modulus;
            }
            lo + step < hi || hi - lo >= modulus
        };
        // The goal cell itself, unexplored (a told goal): relevant if a path under the
        // bound may end there (the search offers every cell but its source).
        if map.is_unexplored(goal) {
            if let Some(v) = map.number(goal) {
                if under(v, lo_len, lo_len % modulus, known) {
                    relevant.insert(goal);
                }
            }
        }
        // Goal distances, through relevant cells only: every cell on a shortest path from the
        // goal to a relevant cell is itself within the bound, so pruning the rest loses none.
        // `lo % 126` changes once a level: kept, so that a cell costs no division (software
        // on the AVR, some 200 cycles each).
        let mut level = (u16::MAX, 0u16);
        let fill = k.flood.search_sliced(
            tag::RELEVANT,
            map,
            &mut self.reached,
            goal,
            FillMode::Optimistic,
            &mut |c, unexplored, k| {
                let within = match map.number(c) {
                    Some(v) if k < known => {
                        let lo = lo_len.saturating_sub(k);
                        let hi = known - k;
                        if level.0 != k {
                            level = (k, lo % modulus);
                        }
                        under(v, lo, level.1, hi)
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
        Ok(fill.map(|_| ()))
    }

    /// The last part of [`Explorer::prove_step`]: of the nearest relevant cells, the one
    /// cheapest counting the way home; `known` is the proof's pessimistic length.
    fn way_home(
        &mut self,
        k: &mut Known,
        known: u16,
    ) -> Result<Poll<Option<(Cell, Heading)>>, Failure> {
        let cands = &mut self.cands[..self.count as usize];
        if self.params.home_permille > 0 && cands.len() > 1 {
            let mut left = cands.iter().filter(|x| x.depth == 0).count();
            let relevant = &self.relevant;
            // Every candidate lies within `reach` of the robot on the torus.
            let robot = k.cell;
            let reach = cands
                .iter()
                .map(|x| robot.torus_distance(x.cell))
                .max()
                .unwrap_or(0);
            let fill = k.flood.fill_sliced(
                tag::HOME,
                &mut k.map,
                k.start,
                FillMode::Optimistic,
                &mut |c, _, d| {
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
                },
            )?;
            if fill.is_pending() {
                return Ok(Poll::Pending);
            }
            // A candidate the fill did not number (only where the residue window was
            // ambiguous) is at least `known` away.
            for x in cands.iter_mut().filter(|x| x.depth == 0) {
                x.depth = known;
            }
        }
        Ok(Poll::Ready(
            self.cheapest(-(self.params.home_permille as i64)),
        ))
    }
}
