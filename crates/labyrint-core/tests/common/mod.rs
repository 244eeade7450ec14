//! Random maps for the property tests: every cell blocked, unexplored or open by chance, the
//! source open.

use labyrint_core::{Cell, Knowledge, Map};
use proptest::prelude::*;

fn knowledge_of(code: u8, wall_pct: u8, unknown_pct: u8) -> Knowledge {
    if code < wall_pct {
        Knowledge::Blocked
    } else if code < wall_pct.saturating_add(unknown_pct) {
        Knowledge::Unexplored
    } else {
        Knowledge::Open
    }
}

/// A random map (up to 60 % walls, 40 % unexplored) and an open source cell in it.
pub fn map_strategy() -> impl Strategy<Value = (Map, Cell)> {
    (
        prop::collection::vec(0u8..100, 1024),
        0u8..60,
        0u8..40,
        0u16..1024,
    )
        .prop_map(|(codes, wall, unknown, src)| {
            let mut map = Map::new();
            for (i, &code) in codes.iter().enumerate() {
                map.set(
                    Cell::from_index(i as u16),
                    knowledge_of(code, wall, unknown),
                );
            }
            let source = Cell::from_index(src);
            map.set(source, Knowledge::Open);
            (map, source)
        })
}
