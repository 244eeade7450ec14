//! Routes read back from the flood numbers (SPEC 4.5).
//!
//! After a fill from a target cell, the robot finds its way there by stepping, from its own
//! cell, to the neighbour with the next lower number, until it reaches 0: the seed's "step
//! back to cells with lower numbers". Where several neighbours qualify, the route keeps its
//! heading (no turn); failing that it turns right, then left. A [`Route`] records the
//! headings of the steps in a fixed-capacity buffer.
//!
//! A route longer than its capacity keeps its first `N` steps and says so
//! ([`Route::is_truncated`]): the robot drives those and reads the rest later. Nothing is lost
//! silently.

use crate::mapping::cell::{Cell, Heading};
use crate::mapping::flood::{FillMode, Flood, FloodError, Stop};
use crate::mapping::map::{Map, DIST_MOD};

/// Why a route could not be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum RouteError {
    /// The start of the route holds no number from the last fill, or the number does not
    /// match the distance given.
    NotReached(Cell),
    /// No neighbour with the next lower number at this cell: the map was changed after the
    /// fill.
    Broken(Cell),
    /// The fill failed.
    Flood(FloodError),
}

impl From<FloodError> for RouteError {
    fn from(e: FloodError) -> Self {
        RouteError::Flood(e)
    }
}

impl core::fmt::Display for RouteError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RouteError::NotReached(c) => {
                write!(
                    f,
                    "cell ({}, {}) was not reached by the fill",
                    c.row(),
                    c.col()
                )
            }
            RouteError::Broken(c) => write!(
                f,
                "no lower-numbered neighbour at ({}, {}): map changed after the fill",
                c.row(),
                c.col()
            ),
            RouteError::Flood(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for RouteError {}

/// A route of at most `N` recorded steps: the heading of each step from [`Route::start`].
#[derive(Clone, PartialEq, Eq)]
pub struct Route<const N: usize> {
    start: Cell,
    steps: [u8; N],
    recorded: u16,
    total: u16,
    turns: u16,
}

impl<const N: usize> core::fmt::Debug for Route<N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Route")
            .field("start", &self.start)
            .field("total", &self.total)
            .field("recorded", &self.recorded)
            .finish()
    }
}

impl<const N: usize> Route<N> {
    /// An empty route at `start`.
    pub const fn empty(start: Cell) -> Route<N> {
        Route {
            start,
            steps: [0; N],
            recorded: 0,
            total: 0,
            turns: 0,
        }
    }

    /// Reads the route from `from` down the numbers of the last fill to its source.
    ///
    /// `dist` is the true distance of `from` from the fill's source (the fill knows it, see
    /// [`crate::mapping::flood::Fill::found`]); `heading` is the robot's heading at `from`, so that
    /// the first step goes straight on where it can.
    ///
    /// # Errors
    ///
    /// [`RouteError::NotReached`] if `from` does not hold the number `dist` (modulo 126);
    /// [`RouteError::Broken`] if the numbers do not lead down to the source.
    pub fn descend(
        map: &Map,
        from: Cell,
        heading: Heading,
        dist: u16,
    ) -> Result<Route<N>, RouteError> {
        let mut route = Route::empty(from);
        let mut last = heading;
        walk(map, from, heading, dist, |_, h| {
            route.push(h);
            route.turns += quarter_turns(last, h);
            last = h;
            false
        })?;
        Ok(route)
    }

    /// The shortest route through known-open cells from `from` (heading `heading`) to `to`,
    /// or `None` if there is none. `to` may itself be unexplored. Fills from `to`.
    ///
    /// # Errors
    ///
    /// As [`Flood::fill`] and [`Route::descend`].
    pub fn plan(
        flood: &mut Flood,
        map: &mut Map,
        from: Cell,
        heading: Heading,
        to: Cell,
    ) -> Result<Option<Route<N>>, RouteError> {
        let fill = flood.fill(map, to, FillMode::Known, Stop::Target(from))?;
        match fill.found {
            Some((_, d)) => Route::descend(map, from, heading, d).map(Some),
            None => Ok(None),
        }
    }

    fn push(&mut self, heading: Heading) {
        if (self.recorded as usize) < N {
            self.steps[self.recorded as usize] = heading.code();
            self.recorded += 1;
        }
        self.total += 1;
    }

    /// Where the route starts.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The number of steps of the whole route (recorded or not).
    pub fn total_len(&self) -> u16 {
        self.total
    }

    /// The number of steps recorded (at most `N`).
    pub fn len(&self) -> usize {
        self.recorded as usize
    }

    /// Whether the route has no steps.
    pub fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// Whether steps beyond the capacity `N` were not recorded.
    pub fn is_truncated(&self) -> bool {
        self.total as usize > self.recorded as usize
    }

    /// The heading of step `i`, if recorded.
    pub fn get(&self, i: usize) -> Option<Heading> {
        (i < self.len()).then(|| Heading::from_code(self.steps[i]))
    }

    /// The headings of the recorded steps.
    pub fn headings(&self) -> impl Iterator<Item = Heading> + '_ {
        self.steps[..self.len()]
            .iter()
            .map(|&c| Heading::from_code(c))
    }

    /// The cells visited by the recorded steps, `start` first.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        core::iter::once(self.start).chain(self.headings().scan(self.start, |c, h| {
            *c = c.step(h);
            Some(*c)
        }))
    }

    /// The last cell of the recorded steps.
    pub fn end(&self) -> Cell {
        self.cells().last().unwrap_or(self.start)
    }

    /// Quarter turns along the whole route, recorded or not, for the heading given to
    /// [`Route::descend`]: a 90-degree turn counts 1, a turn around 2.
    pub fn turns(&self) -> u16 {
        self.turns
    }
}

/// The residue modulo 126 before `r`.
#[inline]
pub(crate) fn prev_residue(r: u8) -> u8 {
    if r == 0 {
        DIST_MOD - 1
    } else {
        r - 1
    }
}

/// Walks from `from` down the numbers of the last fill, `dist` steps, preferring to keep the
/// heading (then right, left, back), and calls `visit(cell, heading)` with each cell entered
/// and the heading it is entered with. Stops early, returning that cell, when `visit` returns
/// true; returns `None` when it reached the fill's source. Nothing is stored: this is how a
/// route is read on the chip without a route buffer.
///
/// # Errors
///
/// As [`Route::descend`].
pub fn walk(
    map: &Map,
    from: Cell,
    heading: Heading,
    dist: u16,
    mut visit: impl FnMut(Cell, Heading) -> bool,
) -> Result<Option<Cell>, RouteError> {
    if map.number(from) != Some((dist % DIST_MOD as u16) as u8) {
        return Err(RouteError::NotReached(from));
    }
    let (mut cell, mut heading, mut d) = (from, heading, dist);
    // The residue of `d` modulo 126, counted down with it (no division a step: a software
    // one on the AVR, some 200 cycles).
    let mut want = (dist % DIST_MOD as u16) as u8;
    while d > 0 {
        d -= 1;
        want = prev_residue(want);
        let next = [
            heading,
            heading.turned(crate::Turn::Right),
            heading.turned(crate::Turn::Left),
            heading.reversed(),
        ]
        .into_iter()
        .find(|&h| map.number(cell.step(h)) == Some(want));
        let Some(h) = next else {
            return Err(RouteError::Broken(cell));
        };
        heading = h;
        cell = cell.step(h);
        if visit(cell, h) {
            return Ok(Some(cell));
        }
    }
    Ok(None)
}

/// Quarter turns from heading `from` to heading `to`: 0, 1 or 2.
pub fn quarter_turns(from: Heading, to: Heading) -> u16 {
    match from.turn_to(to) {
        crate::Turn::Straight => 0,
        crate::Turn::Left | crate::Turn::Right => 1,
        crate::Turn::Around => 2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::map::Knowledge;

    #[test]
    fn route_prefers_straight_in_open_room() {
        let mut map = Map::new();
        for r in 0..6 {
            for c in 0..6 {
                map.set(Cell::new(r, c), Knowledge::Open);
            }
        }
        let mut flood = Flood::new();
        let route: Route<64> = Route::plan(
            &mut flood,
            &mut map,
            Cell::new(5, 0),
            Heading::North,
            Cell::new(0, 5),
        )
        .unwrap()
        .unwrap();
        assert_eq!(route.total_len(), 10);
        assert_eq!(route.turns(), 1);
        assert_eq!(route.end(), Cell::new(0, 5));
    }

    #[test]
    fn truncated_route_keeps_its_first_steps() {
        let mut map = Map::new();
        for c in 0..20 {
            map.set(Cell::new(0, c), Knowledge::Open);
        }
        let mut flood = Flood::new();
        let route: Route<4> = Route::plan(
            &mut flood,
            &mut map,
            Cell::new(0, 0),
            Heading::East,
            Cell::new(0, 19),
        )
        .unwrap()
        .unwrap();
        assert!(route.is_truncated());
        assert_eq!(route.len(), 4);
        assert_eq!(route.total_len(), 19);
        assert_eq!(route.end(), Cell::new(0, 4));
    }

    #[test]
    fn stale_map_is_reported() {
        let mut map = Map::new();
        for c in 0..5 {
            map.set(Cell::new(0, c), Knowledge::Open);
        }
        let mut flood = Flood::new();
        flood
            .fill(&mut map, Cell::new(0, 4), FillMode::Known, Stop::Full)
            .unwrap();
        map.set(Cell::new(0, 2), Knowledge::Blocked);
        let err = Route::<8>::descend(&map, Cell::new(0, 0), Heading::East, 4).unwrap_err();
        assert_eq!(err, RouteError::Broken(Cell::new(0, 1)));
        let err = Route::<8>::descend(&map, Cell::new(0, 0), Heading::East, 3).unwrap_err();
        assert_eq!(err, RouteError::NotReached(Cell::new(0, 0)));
    }
}
