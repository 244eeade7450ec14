//! The page names every state the robot reports, in the order of their codes
//! (`State::ALL`): a state added to the core without its name on the page would show as
//! `undefined` on the station.

use labyrint_core::control::robot::State;

/// `DriveAndMap` as the page writes it: `drive_and_map`.
fn snake(s: State) -> String {
    let mut out = String::new();
    for (i, c) in format!("{s:?}").chars().enumerate() {
        if c.is_ascii_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_lowercase());
    }
    out
}

#[test]
fn the_page_names_every_state_in_code_order() {
    let page = include_str!("../page/index.html");
    let start = page
        .find("const STATES = [")
        .expect("the page's STATES list")
        + 16;
    let end = start + page[start..].find(']').expect("the end of STATES");
    let names: Vec<String> = page[start..end]
        .split(',')
        .map(|s| s.trim().trim_matches('"').to_string())
        .filter(|s| !s.is_empty())
        .collect();
    let want: Vec<String> = State::ALL.iter().map(|&s| snake(s)).collect();
    assert_eq!(names, want);
}
