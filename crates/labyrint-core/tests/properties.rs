//! Property tests of the flood fill, routes and proof against a plain reference BFS.

use labyrint_core::mapping::flood::{PROVEN_CAPACITY, QUEUE_CAPACITY};
use labyrint_core::{
    Cell, CellSet, FillMode, Flood, Heading, Knowledge, Map, Proof, Route, Stop, Visit,
};
use proptest::prelude::*;
use std::collections::VecDeque;

mod common;
use common::map_strategy;

/// Reference breadth-first distances on the torus; `passable` decides per cell.
fn reference_bfs(passable: &dyn Fn(Cell) -> bool, source: Cell) -> Vec<Option<u32>> {
    let mut dist = vec![None; 1024];
    dist[source.index()] = Some(0);
    let mut queue = VecDeque::from([source]);
    while let Some(c) = queue.pop_front() {
        let d = dist[c.index()].unwrap();
        for h in Heading::ALL {
            let n = c.step(h);
            if dist[n.index()].is_none() && passable(n) {
                dist[n.index()] = Some(d + 1);
                queue.push_back(n);
            }
        }
    }
    dist
}

/// Reference distances of a fill of `map` from `source`, unexplored cells passable when
/// `optimistic`.
fn reference_fill(map: &Map, optimistic: bool, source: Cell) -> Vec<Option<u32>> {
    let passable = |c: Cell| match map.knowledge(c) {
        Knowledge::Open => true,
        Knowledge::Unexplored => optimistic,
        Knowledge::Blocked => false,
    };
    reference_bfs(&passable, source)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn full_fill_matches_reference((map, source) in map_strategy(), optimistic in any::<bool>()) {
        let mut map = map;
        let mode = if optimistic { FillMode::Optimistic } else { FillMode::Known };
        let snapshot = map.clone();
        let reference = reference_fill(&snapshot, optimistic, source);
        let fill = Flood::new().fill(&mut map, source, mode, Stop::Full).unwrap();
        prop_assert!(fill.peak_queue as usize <= PROVEN_CAPACITY);
        let mut reached = 0;
        for i in 0..1024u16 {
            let c = Cell::from_index(i);
            prop_assert_eq!(map.number(c), reference[c.index()].map(|d| (d % 126) as u8));
            prop_assert_eq!(map.knowledge(c), snapshot.knowledge(c), "fill changed knowledge");
            reached += reference[c.index()].is_some() as u16;
        }
        prop_assert_eq!(fill.reached, reached);
        prop_assert_eq!(fill.max_dist as u32, reference.iter().flatten().copied().max().unwrap());
    }

    #[test]
    fn early_stop_finds_a_nearest_unexplored((map, source) in map_strategy()) {
        let mut map = map;
        let snapshot = map.clone();
        let reference = reference_bfs(&|c| snapshot.is_open(c), source);
        // Nearest unexplored: one step beyond the nearest known-open cell next to it.
        let nearest = (0..1024u16)
            .map(Cell::from_index)
            .filter(|&u| snapshot.is_unexplored(u))
            .filter_map(|u| Heading::ALL.iter().filter_map(|&h| reference[u.step(h).index()]).min().map(|d| d + 1))
            .min();
        let fill = Flood::new().fill(&mut map, source, FillMode::Known, Stop::FirstUnexplored).unwrap();
        match (fill.found, nearest) {
            (None, None) => {}
            (Some((cell, d)), Some(n)) => {
                prop_assert!(snapshot.is_unexplored(cell));
                prop_assert_eq!(d as u32, n);
                prop_assert_eq!(map.number(cell), Some((n % 126) as u8));
            }
            (found, nearest) => prop_assert!(false, "found {:?}, reference {:?}", found, nearest),
        }
    }

    #[test]
    fn routes_are_valid_shortest_and_straight(
        (map, source) in map_strategy(),
        target in 0u16..1024,
        heading in 0u8..4,
    ) {
        let mut map = map;
        let target = Cell::from_index(target);
        prop_assume!(map.is_open(target));
        let snapshot = map.clone();
        let heading = Heading::from_code(heading);
        let to_target = reference_bfs(&|c| snapshot.is_open(c), target);
        let route: Option<Route<1024>> =
            Route::plan(&mut Flood::new(), &mut map, source, heading, target).unwrap();
        let Some(route) = route else {
            prop_assert!(to_target[source.index()].is_none());
            return Ok(());
        };
        prop_assert_eq!(Some(route.total_len() as u32), to_target[source.index()]);
        prop_assert!(!route.is_truncated());
        let cells: Vec<Cell> = route.cells().collect();
        prop_assert_eq!(cells.len(), route.len() + 1);
        prop_assert_eq!(*cells.last().unwrap(), target);
        let mut h = heading;
        for (i, step) in route.headings().enumerate() {
            let (here, next) = (cells[i], cells[i + 1]);
            prop_assert_eq!(here.step(step), next, "steps are adjacent");
            prop_assert!(snapshot.is_open(next), "no blocked or unknown cell on a route");
            let remaining = to_target[here.index()].unwrap();
            prop_assert_eq!(to_target[next.index()], Some(remaining - 1));
            // Ties go straight: if straight on was also a shortest step, it was taken.
            let straight = here.step(h);
            if snapshot.is_open(straight) && to_target[straight.index()] == Some(remaining - 1) {
                prop_assert_eq!(step, h, "a straight shortest step was not taken");
            }
            h = step;
        }
    }

    #[test]
    fn proven_means_optimistic_equals_true_length(
        truth in prop::collection::vec(0u8..100, 1024),
        hidden in prop::collection::vec(0u8..100, 1024),
        wall in 0u8..55,
        hide in 0u8..80,
        s in 0u16..1024,
        g in 0u16..1024,
    ) {
        let (start, goal) = (Cell::from_index(s), Cell::from_index(g));
        let open = |c: Cell| c == start || c == goal || truth[c.index()] >= wall;
        let true_len = reference_bfs(&open, start)[goal.index()];
        let mut map = Map::new();
        for i in 0..1024u16 {
            let c = Cell::from_index(i);
            if c == start || c == goal || hidden[c.index()] >= hide {
                map.set(c, if open(c) { Knowledge::Open } else { Knowledge::Blocked });
            }
        }
        // The shortest path through the cells known open, and through every cell not known
        // blocked, by the reference BFS.
        let known_len = reference_fill(&map, false, start)[goal.index()];
        let optimistic_len = reference_fill(&map, true, start)[goal.index()];
        let proof = Proof::check(&mut Flood::new(), &mut map, start, goal).unwrap();
        prop_assert_eq!(proof.optimistic.map(u32::from), optimistic_len);
        prop_assert_eq!(proof.pessimistic.map(u32::from), known_len);
        if let (Some(o), Some(t)) = (proof.optimistic, true_len) {
            prop_assert!(o as u32 <= t, "optimistic is a lower bound");
        }
        if let Some(p) = proof.pessimistic {
            prop_assert!(true_len.is_some());
            prop_assert!(p as u32 >= true_len.unwrap(), "pessimistic is a real path");
        }
        if proof.proven() {
            prop_assert_eq!(proof.optimistic.map(u32::from), true_len);
            prop_assert_eq!(proof.pessimistic.map(u32::from), true_len);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The proof's pruned optimistic fill loses nothing: both lengths equal plain BFS, and
    /// every cell that could lie on a path shorter than the known one keeps its start distance.
    #[test]
    fn pruned_proof_matches_plain_fills((map, start) in map_strategy(), g in 0u16..1024) {
        let mut map = map;
        let goal = Cell::from_index(g);
        map.set(goal, Knowledge::Open);
        let known = |c: Cell| map.knowledge(c) == Knowledge::Open;
        let optimistic = |c: Cell| map.knowledge(c) != Knowledge::Blocked;
        let pess = reference_bfs(&known, start)[goal.index()];
        let opt_field = reference_bfs(&optimistic, start);
        let proof = Proof::check(&mut Flood::new(), &mut map, start, goal).unwrap();
        prop_assert_eq!(proof.pessimistic.map(u32::from), pess);
        prop_assert_eq!(proof.optimistic.map(u32::from), opt_field[goal.index()]);
        if let Some(p) = pess {
            for i in 0..1024u16 {
                let c = Cell::from_index(i);
                if let Some(d) = opt_field[c.index()] {
                    if d + (c.torus_distance(goal) as u32) < p {
                        prop_assert_eq!(map.number(c).map(u32::from), Some(d % 126));
                    }
                }
            }
        }
    }
}

/// A comb of long teeth reached at the same depth: a wide BFS frontier, well within the bound.
#[test]
fn comb_frontier_stays_within_the_proven_bound() {
    let mut map = Map::new();
    for r in 0..32 {
        for c in 0..32 {
            let cell = Cell::new(r, c);
            let open = r == 0 || c % 2 == 0;
            map.set(
                cell,
                if open {
                    Knowledge::Open
                } else {
                    Knowledge::Blocked
                },
            );
        }
    }
    let fill = Flood::new()
        .fill(&mut map, Cell::new(0, 0), FillMode::Known, Stop::Full)
        .unwrap();
    assert_eq!(fill.reached, 32 + 16 * 31);
    assert!(
        fill.peak_queue >= 16,
        "the frontier is wide: {}",
        fill.peak_queue
    );
    assert!(fill.peak_queue as usize <= QUEUE_CAPACITY);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A queue of a few cells runs full on almost every map: the fill then goes on level by
    /// level, and must still number every cell by its true distance.
    #[test]
    fn a_full_queue_goes_on_level_by_level(
        (map, source) in map_strategy(),
        optimistic in any::<bool>(),
        limit in 1u16..40,
    ) {
        let mut map = map;
        let mode = if optimistic { FillMode::Optimistic } else { FillMode::Known };
        let snapshot = map.clone();
        let reference = reference_fill(&snapshot, optimistic, source);
        let fill = Flood::with_queue_limit(limit).fill(&mut map, source, mode, Stop::Full).unwrap();
        let wide = Flood::new().fill(&mut snapshot.clone(), source, mode, Stop::Full).unwrap();
        let mut reached = 0;
        for i in 0..1024u16 {
            let c = Cell::from_index(i);
            prop_assert_eq!(map.number(c), reference[c.index()].map(|d| (d % 126) as u8));
            reached += reference[c.index()].is_some() as u16;
        }
        prop_assert_eq!(fill.reached, reached);
        prop_assert_eq!(fill.max_dist, wide.max_dist);
        prop_assert_eq!(fill.peak_queue, wide.peak_queue);
    }

    /// Early stops and targets with a tiny queue: the same distance found, a cell at it.
    #[test]
    fn a_full_queue_finds_the_same_distance(
        (map, source) in map_strategy(),
        optimistic in any::<bool>(),
        limit in 1u16..40,
        target in 0u16..1024,
    ) {
        let mode = if optimistic { FillMode::Optimistic } else { FillMode::Known };
        for stop in [Stop::FirstUnexplored, Stop::Target(Cell::from_index(target))] {
            let (mut a, mut b) = (map.clone(), map.clone());
            let small = Flood::with_queue_limit(limit).fill(&mut a, source, mode, stop).unwrap();
            let wide = Flood::new().fill(&mut b, source, mode, stop).unwrap();
            prop_assert_eq!(small.found.map(|f| f.1), wide.found.map(|f| f.1));
            if let (Some((c, d)), Stop::FirstUnexplored) = (small.found, stop) {
                prop_assert!(map.is_unexplored(c));
                prop_assert_eq!(a.number(c), Some((d % 126) as u8));
            }
            if let Stop::Target(t) = stop {
                prop_assert_eq!(small.found.map(|f| f.0), wide.found.map(|f| f.0));
                prop_assert!(small.found.is_none_or(|f| f.0 == t));
            }
        }
    }

    /// A pruned search (marks in a set, the map read only) with a tiny queue: the same cells.
    #[test]
    fn a_full_queue_prunes_the_same_cells(
        (map, source) in map_strategy(),
        limit in 1u16..40,
        radius in 1u16..40,
    ) {
        let prune = |c: Cell, _: bool, d: u16| {
            if d + c.torus_distance(source) > radius + (c.index() as u16 % 3) {
                Visit::Prune
            } else {
                Visit::Pass
            }
        };
        let (mut small, mut wide) = (CellSet::new(), CellSet::new());
        let a = Flood::with_queue_limit(limit)
            .search(&map, &mut small, source, FillMode::Optimistic, prune)
            .unwrap();
        let b = Flood::new()
            .search(&map, &mut wide, source, FillMode::Optimistic, prune)
            .unwrap();
        prop_assert_eq!(a.reached, b.reached);
        for i in 0..1024u16 {
            let c = Cell::from_index(i);
            prop_assert_eq!(small.contains(c), wide.contains(c));
        }
    }
}

/// Every open cell unexplored except the source: the optimistic wave covers the whole torus.
#[test]
fn all_unexplored_optimistic_fill() {
    let mut map = Map::new();
    let src = Cell::new(7, 9);
    map.set(src, Knowledge::Open);
    let fill = Flood::new()
        .fill(&mut map, src, FillMode::Optimistic, Stop::Full)
        .unwrap();
    assert_eq!(fill.reached, 1024);
    assert_eq!(fill.max_dist, 32);
    assert!(map.is_unexplored(Cell::new(0, 0)));
}
