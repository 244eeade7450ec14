//! The property-test twin of the fuzz target `maze_parse` (fuzz/): the maze reader fed any
//! text or bytes, made of the characters of both formats or of anything at all, never
//! panics; a maze it accepts has its start and goal open, a route from every numbered start,
//! reads back the same from its own text, and its shortest path, rules check and pictures
//! are computed; a rejection names the file. Seen to fail with a lone `2` written back as
//! `>` (the fuzzer's find).

use proptest::prelude::*;

fn check(text: &str) -> Result<(), TestCaseError> {
    check_bytes(text.as_bytes())
}

fn check_bytes(bytes: &[u8]) -> Result<(), TestCaseError> {
    match labyrint_maze::parse_bytes("p.maze", bytes) {
        Ok(m) => {
            prop_assert!(m.is_open(m.start()) && m.is_open(m.goal()));
            prop_assert!(m.shortest_path().is_some());
            for s in m.starts() {
                prop_assert!(m
                    .from_start(s.number)
                    .and_then(|r| r.shortest_path())
                    .is_some());
            }
            let again = labyrint_maze::parse("again.maze", &m.to_text());
            prop_assert_eq!(again.as_ref(), Ok(&m));
            let _ = labyrint_maze::rules::tsea56(&m);
            let _ = labyrint_maze::render::text(&m, &[], None);
            let _ = labyrint_maze::render::Svg::new(&m).finish("p");
        }
        Err(e) => prop_assert!(e.to_string().starts_with("p.maze:"), "{e}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        check_bytes(&bytes)?;
    }

    #[test]
    fn maze_characters(text in "[#.G^>v<S123;o|\\- \t\r\n]{0,400}") {
        check(&text)?;
    }

    #[test]
    fn anything(text in any::<String>()) {
        check(&text)?;
    }

    #[test]
    fn small_grids(rows in proptest::collection::vec("[#.#.#.G>123]{1,12}", 1..12)) {
        check(&rows.join("\n"))?;
    }
}
