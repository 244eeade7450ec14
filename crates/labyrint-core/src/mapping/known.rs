//! What the robot knows at a moment (SPEC 4.4, 4.5): the map, the flood engine that numbers
//! it, its pose, the cells it has stood in, the goal once seen, and the start-goal proof of
//! the map as it is.
//!
//! The [`crate::Mission`] owns one and writes each observation into it; the strategies
//! ([`crate::mapping::explore`]) are handed it to choose where to go. Both ask it for routes:
//! `Known::route_to` fills from a target and reads the route back down the numbers.
//!
//! The pose is in map terms: the robot starts at [`Cell::ORIGIN`] facing map north (see the
//! crate docs: the map is a torus, so this is no loss).

use crate::mapping::cell::{Cell, Heading};
use crate::mapping::cellset::CellSet;
use crate::mapping::failure::Failure;
use crate::mapping::flood::{FillMode, Flood, Stop};
use crate::mapping::goal::{Bounds, Goal};
use crate::mapping::map::{Knowledge, Map};
use crate::mapping::observe::{close_extent, Extent, Observation};
use crate::mapping::proof::{Proof, ProofWork};
use crate::mapping::route::{quarter_turns, walk};
use core::task::Poll;

/// The robot's knowledge of the maze and of where it is.
///
/// Memory: map 1024 B, flood engine 1060 B, the visited set 128 B, and some 50 B of pose,
/// extent, proof and the proof's work under way.
pub struct Known {
    pub(crate) map: Map,
    pub(crate) flood: Flood,
    pub(crate) visited: CellSet,
    pub(crate) extent: Extent,
    pub(crate) cell: Cell,
    pub(crate) heading: Heading,
    pub(crate) start: Cell,
    /// Where the goal is: seen (one cell), or told before the start.
    pub(crate) goal: Option<Goal>,
    /// The goal cell the robot has stood on, once it has.
    pub(crate) found: Option<Cell>,
    /// The proof of the current map, `None` until asked for and whenever the map changes.
    pub(crate) proof: Option<Proof>,
    /// [`Flood::fills`] when the proof was computed: while it is unchanged, the map holds the
    /// proof's start distances.
    pub(crate) proof_fill: u16,
    /// The proof being computed over several calls ([`Known::proof_poll`]).
    proof_work: ProofWork,
    /// Cells driven so far.
    pub(crate) moves: u32,
    /// Observations that contradicted what was known (a known cell seen otherwise, the goal
    /// seen elsewhere or missed on its cell).
    pub(crate) contradictions: u16,
}

impl Known {
    /// Nothing known yet: the robot at [`Cell::ORIGIN`], facing map north.
    pub fn new() -> Known {
        Known {
            map: Map::new(),
            flood: Flood::new(),
            visited: CellSet::new(),
            extent: Extent::default(),
            cell: Cell::ORIGIN,
            heading: Heading::North,
            start: Cell::ORIGIN,
            goal: None,
            found: None,
            proof: None,
            proof_fill: 0,
            proof_work: ProofWork::default(),
            moves: 0,
            contradictions: 0,
        }
    }

    /// The map as the robot knows it.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// The robot's cell and heading in map terms.
    pub fn pose(&self) -> (Cell, Heading) {
        (self.cell, self.heading)
    }

    /// The start cell (map terms).
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The goal cell the robot has stood on, once it has (in the seed's mode, where it saw
    /// the goal).
    pub fn goal(&self) -> Option<Cell> {
        self.found
    }

    /// Where the goal is as far as the robot knows: seen, or told before the start.
    pub fn goal_cells(&self) -> Option<&Goal> {
        self.goal.as_ref()
    }

    /// Told before the start: the goal (any of its cells counts) and, if given, the
    /// micromouse bounds, which are written into the map as blocked cells. The robot's
    /// goal sensor is then not needed: standing on a goal cell is reaching the goal.
    pub(crate) fn tell(&mut self, goal: Goal, bounds: Option<Bounds>) {
        self.goal = Some(goal);
        if let Some(b) = bounds {
            b.apply(&mut self.map);
        }
        self.proof = None;
    }

    /// Cells the robot has stood in.
    pub fn visited(&self) -> &CellSet {
        &self.visited
    }

    /// Observations so far that contradicted what was known.
    pub fn contradictions(&self) -> u16 {
        self.contradictions
    }

    /// Cells driven so far.
    pub fn moves(&self) -> u32 {
        self.moves
    }

    /// A new decision begins: work left paused by the last one (if it was never finished)
    /// is forgotten.
    pub(crate) fn begin_decision(&mut self) {
        self.flood.abandon();
        self.proof_work = ProofWork::default();
    }

    /// Writes what the robot sees where it stands into the map (closing the spare torus row
    /// or column once the maze's extent allows it), notes the cell visited and the goal if it
    /// stands on it. A change drops the cached proof.
    pub(crate) fn observe(&mut self, obs: &Observation) {
        let (mut changed, mut closed) = (false, (None, None));
        let extent = &mut self.extent;
        let contradictions = &mut self.contradictions;
        obs.apply(&mut self.map, self.cell, self.heading, |c, _, k, contra| {
            changed = true;
            if contra {
                // Seen otherwise before, near: a sensor or the pose is wrong, now or then.
                *contradictions = contradictions.saturating_add(1);
            }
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
        match self.goal {
            // Told: standing on a goal cell is reaching it, whatever the floor sensor says.
            Some(g) if g.is_told() && self.found.is_none() && g.contains(self.cell) => {
                self.found = Some(self.cell);
            }
            Some(g) if g.is_told() => {}
            None if obs.on_goal => {
                self.goal = Some(Goal::seen(self.cell));
                self.found = Some(self.cell);
                self.proof = None;
            }
            // The goal seen in another cell, or not seen on the goal cell.
            Some(g) if obs.on_goal != g.contains(self.cell) => {
                self.contradictions = self.contradictions.saturating_add(1);
            }
            _ => {}
        }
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
            // In one go: whatever was paused is overwritten.
            self.proof_work = ProofWork::default();
            self.proof = Some(Proof::check_goal(
                &mut self.flood,
                &mut self.map,
                self.start,
                &goal,
            )?);
            self.proof_fill = self.flood.fills();
        }
        Ok(self.proof)
    }

    /// [`Known::proof`] spread over calls within the flood engine's slices: `Pending` while
    /// it is being computed (the map must not change until it is `Ready`).
    ///
    /// # Errors
    ///
    /// If a fill fails.
    pub(crate) fn proof_poll(&mut self) -> Result<Poll<Option<Proof>>, Failure> {
        let Some(goal) = self.goal else {
            return Ok(Poll::Ready(None));
        };
        if self.proof.is_none() {
            let work = self
                .proof_work
                .poll(&mut self.flood, &mut self.map, self.start, &goal)?;
            let Poll::Ready(p) = work else {
                return Ok(Poll::Pending);
            };
            self.proof = Some(p);
            self.proof_fill = self.flood.fills();
        }
        Ok(Poll::Ready(self.proof))
    }

    /// Whether `cell` may still hold something to learn: not visited, not known blocked.
    pub(crate) fn unvisited(&self, cell: Cell) -> bool {
        !self.visited.contains(cell) && self.map.knowledge(cell) != Knowledge::Blocked
    }

    /// The first step of a shortest known route from the robot to `target`, with the number
    /// of quarter turns, the length of the whole route and the steps of its first straight
    /// (those on the first step's heading before the route turns or ends).
    pub(crate) fn route_to(
        &mut self,
        target: Cell,
    ) -> Result<Option<(Heading, u16, u16, u8)>, Failure> {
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
        let mut run = 0u8;
        walk(&self.map, self.cell, self.heading, dist, |_, h| {
            let f = *first.get_or_insert(h);
            if h == f && turns == quarter_turns(self.heading, f) {
                run = run.saturating_add(1);
            }
            turns += quarter_turns(last, h);
            last = h;
            false
        })?;
        Ok(first.map(|h| (h, turns, dist, run)))
    }

    /// The heading of the first step toward `target` on a shortest known route, and how many
    /// steps the route goes on that heading before it first turns (or ends).
    pub(crate) fn toward(&mut self, target: Cell) -> Result<(Heading, u8), Failure> {
        self.route_to(target)?
            .map(|(h, _, _, run)| (h, run))
            .ok_or(Failure::NoRoute(target))
    }
}

impl Default for Known {
    fn default() -> Self {
        Known::new()
    }
}
