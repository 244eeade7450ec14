//! The maze type read back from the parser: routes and distances of a small text maze, and
//! the micromouse wall format converted to whole cells (with located errors). These tests
//! use the parser, so they live here, beside the crate, rather than in the modules they
//! test (which the parser itself uses).

use labyrint_maze::parse;

#[test]
fn route_and_distance_agree() {
    let m = parse("t", "#####\n#>..#\n##.G#\n#####\n").unwrap();
    assert_eq!(m.shortest_path(), Some(3));
    let r = m.shortest_route();
    assert_eq!(r.len(), 4);
    assert_eq!(r[0], m.start());
    assert_eq!(*r.last().unwrap(), m.goal());
    assert_eq!(m.extent(), (2, 3));
}

#[test]
fn small_wall_maze_converts() {
    let text = "o---o---o\n| G     |\no   o---o\n| S     |\no---o---o\n";
    let m = parse("m", text).unwrap();
    assert_eq!((m.rows(), m.cols()), (3, 3));
    assert_eq!(m.to_text(), "G..\n.##\n^..\n");
    assert_eq!(m.shortest_path(), Some(2));
}

#[test]
fn bad_wall_maze_names_the_place() {
    let e = parse("m", "o---o---o\n| G  x  |\no---o---o\n").unwrap_err();
    assert_eq!((e.line, e.col), (2, 6));
    let e = parse("m", "o---o---o\n| G     |\n").unwrap_err();
    assert_eq!(e.line, 2);
}
