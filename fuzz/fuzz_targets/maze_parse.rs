//! The maze reader fed any bytes, both formats (told apart by content), text or not: no
//! panic; a maze it accepts has a start and a goal inside it, a route from every numbered
//! start, reads back the same from its own text, and its shortest path, places in the file,
//! rules check and pictures are computed without panic. The reader for pictures (a goal out
//! of reach allowed) takes what the strict one takes.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let strict = labyrint_maze::parse_bytes("fuzz.maze", data);
    let lenient = labyrint_maze::parse_bytes_unrouted("fuzz.maze", data);
    match strict {
        Ok(m) => {
            assert_eq!(lenient.as_ref(), Ok(&m));
            assert!(m.is_open(m.start()) && m.is_open(m.goal()));
            assert!(m.shortest_path().is_some());
            for s in m.starts() {
                let run = m.from_start(s.number).expect("a listed start");
                assert!(run.shortest_path().is_some(), "start {}", s.number);
            }
            assert!(m.place(m.start()).is_some());
            let again = labyrint_maze::parse("again.maze", &m.to_text()).expect("its own text");
            assert_eq!(again, m);
            let _ = labyrint_maze::rules::tsea56(&m);
            let _ = labyrint_maze::render::text(&m, &m.shortest_route(), None);
            let _ = labyrint_maze::render::Svg::new(&m).finish("fuzz");
        }
        Err(e) => {
            let _ = e.to_string();
            if let Ok(m) = lenient {
                let _ = labyrint_maze::render::Svg::new(&m).finish("fuzz");
            }
        }
    }
});
