//! The property-test twin of the fuzz target `maze_parse` (fuzz/): the maze reader fed any
//! text, made of the characters of both formats or of anything at all, never panics; a maze it
//! accepts has its start and goal open, and its shortest path and pictures are computed; a
//! rejection names the file.

use proptest::prelude::*;

fn check(text: &str) -> Result<(), TestCaseError> {
    match labyrint_maze::parse("p.maze", text) {
        Ok(m) => {
            prop_assert!(m.is_open(m.start()) && m.is_open(m.goal()));
            let _ = m.shortest_path();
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
    fn maze_characters(text in "[#.G^>v<S;o|\\- \n]{0,400}") {
        check(&text)?;
    }

    #[test]
    fn anything(text in any::<String>()) {
        check(&text)?;
    }

    #[test]
    fn small_grids(rows in proptest::collection::vec("[#.#.#.G>]{1,12}", 1..12)) {
        check(&rows.join("\n"))?;
    }
}
