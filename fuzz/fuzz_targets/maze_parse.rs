//! The maze reader fed any text, both formats (told apart by content): no panic; a maze it
//! accepts has a start and a goal inside it, and its shortest path and pictures are computed
//! without panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match labyrint_maze::parse("fuzz.maze", text) {
        Ok(m) => {
            assert!(m.is_open(m.start()) && m.is_open(m.goal()));
            let _ = m.shortest_path();
            let _ = labyrint_maze::render::text(&m, &[], None);
            let _ = labyrint_maze::render::Svg::new(&m).finish("fuzz");
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
