//! Unit tests of the fill.

use super::*;
use crate::mapping::map::Knowledge;

fn open_all(map: &mut Map) {
    for i in 0..1024 {
        map.set(Cell::from_index(i), Knowledge::Open);
    }
}

#[test]
fn full_fill_of_open_torus() {
    let mut map = Map::new();
    open_all(&mut map);
    let mut flood = Flood::new();
    let fill = flood
        .fill(&mut map, Cell::new(0, 0), FillMode::Known, Stop::Full)
        .unwrap();
    assert_eq!(fill.reached, 1024);
    assert_eq!(fill.max_dist, 32);
    assert_eq!(map.number(Cell::new(16, 16)), Some(32));
    assert_eq!(map.number(Cell::new(31, 31)), Some(2));
}

#[test]
fn early_stop_reaches_nearest_unexplored() {
    let mut map = Map::new();
    for col in 0..5 {
        map.set(Cell::new(3, col), Knowledge::Open);
    }
    for col in 0..6 {
        map.set(Cell::new(2, col), Knowledge::Blocked);
        map.set(Cell::new(4, col), Knowledge::Blocked);
    }
    map.set(Cell::new(3, 31), Knowledge::Blocked);
    let mut flood = Flood::new();
    let fill = flood
        .fill(
            &mut map,
            Cell::new(3, 0),
            FillMode::Known,
            Stop::FirstUnexplored,
        )
        .unwrap();
    assert_eq!(fill.found, Some((Cell::new(3, 5), 5)));
    assert!(map.is_unexplored(Cell::new(3, 5)));
}

#[test]
fn blocked_source_is_an_error() {
    let mut map = Map::new();
    map.set(Cell::new(1, 1), Knowledge::Blocked);
    let err = Flood::new()
        .fill(&mut map, Cell::new(1, 1), FillMode::Known, Stop::Full)
        .unwrap_err();
    assert_eq!(err, FloodError::SourceBlocked(Cell::new(1, 1)));
}

#[test]
fn target_unexplored_in_known_mode() {
    let mut map = Map::new();
    map.set(Cell::new(0, 0), Knowledge::Open);
    let mut flood = Flood::new();
    let d = flood
        .distance(&mut map, Cell::new(0, 0), Cell::new(0, 1), FillMode::Known)
        .unwrap();
    assert_eq!(d, Some(1));
    let d = flood
        .distance(&mut map, Cell::new(0, 0), Cell::new(0, 2), FillMode::Known)
        .unwrap();
    assert_eq!(d, None);
    let d = flood
        .distance(
            &mut map,
            Cell::new(0, 0),
            Cell::new(5, 5),
            FillMode::Optimistic,
        )
        .unwrap();
    assert_eq!(d, Some(10));
}
