//! Fills spread over slices (the chip's control ticks) against the same fills in one go: the
//! same callbacks in the same order, the same numbers, the same result.

use labyrint_core::{Cell, CellSet, Fill, FillMode, Flood, Knowledge, Map, Visit};
use proptest::prelude::*;
use std::task::Poll;

mod common;
use common::map_strategy;

/// A visit that prunes some cells, stops at `stop` and logs every call.
fn visit<'a>(
    log: &'a mut Vec<(u16, bool, u16)>,
    stop: u16,
) -> impl FnMut(Cell, bool, u16) -> Visit + 'a {
    move |c, unexplored, d| {
        log.push((c.index() as u16, unexplored, d));
        if c.index() as u16 == stop {
            Visit::Stop
        } else if (c.index() as u16 + d) % 7 == 0 {
            Visit::Prune
        } else {
            Visit::Pass
        }
    }
}

fn mode(optimistic: bool) -> FillMode {
    if optimistic {
        FillMode::Optimistic
    } else {
        FillMode::Known
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A fill in slices of a few cells gives what the whole fill gives, and pauses as often
    /// as its slices say.
    #[test]
    fn a_sliced_fill_is_the_whole_fill(
        (map, source) in map_strategy(),
        optimistic in any::<bool>(),
        pops in 1u16..40,
        stop in 0u16..1024,
    ) {
        let (mut whole_map, mut sliced_map) = (map.clone(), map);
        let (mut whole_log, mut sliced_log) = (Vec::new(), Vec::new());
        let whole = Flood::new()
            .fill_with(&mut whole_map, source, mode(optimistic), &mut visit(&mut whole_log, stop))
            .unwrap();
        let mut flood = Flood::new();
        let mut calls = 0u32;
        let sliced: Fill = loop {
            flood.begin_slice(pops);
            calls += 1;
            let poll = flood
                .fill_sliced(9, &mut sliced_map, source, mode(optimistic), &mut visit(&mut sliced_log, stop))
                .unwrap();
            if let Poll::Ready(f) = poll {
                break f;
            }
            prop_assert!(flood.is_paused());
        };
        prop_assert!(!flood.is_paused());
        prop_assert_eq!(sliced, whole);
        prop_assert_eq!(&sliced_log, &whole_log);
        prop_assert_eq!(sliced_map.bytes(), whole_map.bytes());
        // A pop a cell numbered before the last level, at most: every slice but the last
        // was spent.
        prop_assert!(calls <= whole.reached as u32 / pops as u32 + 2, "{calls} calls");
    }

    /// A search (marks in a set, the map read only) in slices: the same marks and result.
    #[test]
    fn a_sliced_search_is_the_whole_search(
        (map, source) in map_strategy(),
        optimistic in any::<bool>(),
        pops in 1u16..40,
    ) {
        let (mut whole_set, mut sliced_set) = (CellSet::new(), CellSet::new());
        let (mut whole_log, mut sliced_log) = (Vec::new(), Vec::new());
        let whole = Flood::new()
            .search(&map, &mut whole_set, source, mode(optimistic), &mut visit(&mut whole_log, 2000))
            .unwrap();
        let mut flood = Flood::new();
        let sliced = loop {
            flood.begin_slice(pops);
            let poll = flood
                .search_sliced(3, &map, &mut sliced_set, source, mode(optimistic), &mut visit(&mut sliced_log, 2000))
                .unwrap();
            if let Poll::Ready(f) = poll {
                break f;
            }
        };
        prop_assert_eq!(sliced, whole);
        prop_assert_eq!(&sliced_log, &whole_log);
        for i in 0..1024u16 {
            let c = Cell::from_index(i);
            prop_assert_eq!(sliced_set.contains(c), whole_set.contains(c));
        }
    }
}

/// An open torus: a fill of it takes many slices.
fn open_torus() -> Map {
    let mut map = Map::new();
    for i in 0..1024 {
        map.set(Cell::from_index(i), Knowledge::Open);
    }
    map
}

#[test]
fn another_fill_or_another_tag_starts_afresh() {
    let source = Cell::new(3, 4);
    let mut reference = open_torus();
    let whole = Flood::new()
        .fill_with(&mut reference, source, FillMode::Known, |_, _, _| {
            Visit::Pass
        })
        .unwrap();
    for interloper in 0..3 {
        let mut map = open_torus();
        let mut flood = Flood::new();
        flood.begin_slice(50);
        let first = flood
            .fill_sliced(1, &mut map, source, FillMode::Known, &mut |_, _, _| {
                Visit::Pass
            })
            .unwrap();
        assert!(first.is_pending() && flood.is_paused());
        match interloper {
            // A whole fill from elsewhere overwrites queue and numbers.
            0 => {
                flood
                    .fill_with(&mut map, Cell::new(20, 20), FillMode::Known, |_, _, _| {
                        Visit::Pass
                    })
                    .unwrap();
            }
            // A sliced fill of another site, from the same source but pruning other cells:
            // were it taken for the first, the first would go on with its numbers.
            1 => {
                flood.begin_slice(10);
                let other = flood
                    .fill_sliced(2, &mut map, source, FillMode::Known, &mut |c, _, _| {
                        if c.col() % 2 == 1 {
                            Visit::Prune
                        } else {
                            Visit::Pass
                        }
                    })
                    .unwrap();
                assert!(other.is_pending());
            }
            // The caller gives it up.
            _ => flood.abandon(),
        }
        let mut calls = 0;
        let again = loop {
            flood.begin_slice(50);
            calls += 1;
            if let Poll::Ready(f) = flood
                .fill_sliced(1, &mut map, source, FillMode::Known, &mut |_, _, _| {
                    Visit::Pass
                })
                .unwrap()
            {
                break f;
            }
        };
        assert_eq!(again, whole, "interloper {interloper}");
        assert_eq!(map.bytes(), reference.bytes(), "interloper {interloper}");
        // All 1024 cells again from the start, not the rest of the first.
        assert!(calls >= 1024 / 50, "interloper {interloper}: {calls} calls");
    }
}

#[test]
fn whole_fills_charge_the_slice_and_unsliced_work_does_not_pause() {
    let mut map = open_torus();
    let mut flood = Flood::new();
    assert!(flood.fresh_slice());
    flood.begin_slice(100);
    assert!(flood.fresh_slice());
    flood
        .fill(
            &mut map,
            Cell::new(0, 0),
            FillMode::Known,
            labyrint_core::Stop::Full,
        )
        .unwrap();
    // 1024 cells of the fast fill: 256 pops charged, the slice spent.
    assert!(!flood.fresh_slice());
    let next = flood
        .fill_sliced(
            1,
            &mut map,
            Cell::new(0, 0),
            FillMode::Known,
            &mut |_, _, _| Visit::Pass,
        )
        .unwrap();
    assert!(
        next.is_pending(),
        "a spent slice pauses a sliced fill at once"
    );
    let whole = flood.unsliced(|f| {
        f.fill_sliced(
            1,
            &mut map,
            Cell::new(0, 0),
            FillMode::Known,
            &mut |_, _, _| Visit::Pass,
        )
    });
    assert!(whole.unwrap().is_ready(), "no limit: one call");
    assert!(!flood.fresh_slice(), "the slice stands as it was");
}
