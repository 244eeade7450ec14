//! The robot descriptions of `robots/` and descriptions made from the default by changing
//! one dimension: each runs the whole physics mission clean on every `tsea56/` maze, with no
//! code changed between them (the control module takes the geometry from the description).

use labyrint_maze::Maze;
use labyrint_robot::Description;
use labyrint_sim::physics::model::Model;
use labyrint_sim::physics::{run, Config};
use std::path::Path;

mod common;
use common::mazes;

/// Every `tsea56/` maze at `seeds`, +-10 % mismatch, robot `d`: all complete with no
/// contact on a true shortest path, claimed proven. Two threads (the CI machine's cores).
fn clean_everywhere(what: &str, d: &Description, seeds: u64) {
    let all = mazes("tsea56");
    let jobs: Vec<(&(String, Maze), u64)> = all
        .iter()
        .flat_map(|m| (1..=seeds).map(move |s| (m, s)))
        .collect();
    let base = Config {
        mismatch: 0.10,
        model: Model::of(d),
        params: d.params(),
        ..Config::default()
    };
    let failures: Vec<String> = std::thread::scope(|scope| {
        let halves: Vec<_> = jobs
            .chunks(jobs.len().div_ceil(2))
            .map(|chunk| {
                scope.spawn(move || {
                    let mut bad = Vec::new();
                    for &((name, maze), seed) in chunk {
                        let r = run(maze, &Config { seed, ..base });
                        let shortest = r.route.len().saturating_sub(1) as u32
                            == maze.shortest_path().unwrap_or(0);
                        if !(r.completed && r.collisions == 0 && shortest && r.proven_claimed)
                            || r.false_proof
                        {
                            bad.push(format!(
                                "{name} seed {seed}: {} contacts, {:?}",
                                r.collisions, r.failure
                            ));
                        }
                    }
                    bad
                })
            })
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(
        failures.is_empty(),
        "robot {what}: {} of {} runs not clean:\n{}",
        failures.len(),
        jobs.len(),
        failures.join("\n")
    );
}

fn robot(file: &str) -> Description {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots")
        .join(file);
    Description::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_narrow_robot_runs_clean_on_tsea56() {
    clean_everywhere("narrow", &robot("narrow.toml"), 3);
}

#[test]
fn the_large_robot_runs_clean_on_tsea56() {
    clean_everywhere("large", &robot("large.toml"), 3);
}

/// One change to a description.
type Change = fn(&mut Description);

/// The default robot with one dimension changed, the control defaults left as they are (but
/// the known routes' speed, within what slower motors allow).
#[test]
fn the_default_with_another_track_scale_speed_or_spacing_runs_clean() {
    let base = Description::builtin();
    let variants: [(&str, Change); 8] = [
        ("track 140 mm", |d| d.body.track_mm = 140),
        ("track 195 mm", |d| d.body.track_mm = 195),
        ("320 um a tick", |d| d.encoders.um_per_tick = 320),
        ("900 um a tick", |d| d.encoders.um_per_tick = 900),
        // Its known routes' speed (540) held to 9/10 of the slower motors'.
        ("motors 450 mm/s", |d| {
            d.motors.top_speed_mm_s = 450;
            d.control.run_speed_mm_s = Some(405);
        }),
        ("motors 900 mm/s", |d| d.motors.top_speed_mm_s = 900),
        ("d = 80 mm", |d| d.sensors.side.spacing_mm = 80),
        ("d = 180 mm", |d| d.sensors.side.spacing_mm = 180),
    ];
    for (what, change) in variants {
        let mut d = base.clone();
        change(&mut d);
        // Still a valid description.
        Description::parse(&d.to_toml(), what).unwrap_or_else(|e| panic!("{e}"));
        clean_everywhere(what, &d, 1);
    }
}
