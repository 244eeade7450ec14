//! `avr-bench BENCH_ELF --firmware ELF --maze FILE... --known-maze FILE [--json] [--decisions] [--budget KEY=CYCLES]...`:
//! the chip benchmarks' cycle counts (simavr, 20 MHz), and the firmware's whole tick over a
//! mission on each of the decision benchmark's mazes (named in its order), as a table or one
//! JSON object; `--decisions` first lists every planner decision's cycles, part by part.
//! `--known-maze` is the micromouse maze whose mission the benchmark ELF runs with the goal
//! told (the micromouse rules: centre and bounds), timed apart from the others.
//! `cargo xtask avr-bench` builds the ELFs and calls this.
//!
//! It exits non-zero, after printing what it measured, when a figure is over its budget, a
//! benchmark produced no measurement, the decision benchmark's mission did not finish or
//! timed another number of decisions than the same mission makes on the PC, the chip's flood
//! fill differs from the portable one, or the firmware's mission overran a tick or missed
//! one. `--budget KEY=CYCLES` sets a budget (lower one to see the gate fail).

use labyrint_core::{Mission, StopRule, Strategy, TimeModel};
use labyrint_hil::BenchCycles;
use labyrint_sim::goal::{Briefing, Rules};
use labyrint_sim::physics::Config;
use std::path::PathBuf;
use std::process::ExitCode;

/// One figure with its budget.
struct Row {
    key: &'static str,
    what: &'static str,
    value: u64,
    budget: u64,
}

/// The default budgets, cycles (ATmega1284P, 20 MHz: 20,000 cycles a millisecond).
const BUDGETS: [(&str, u64); 9] = [
    ("flood_full_cycles", 100_000),
    ("flood_early_cycles", 100_000),
    ("proof_cycles", 200_000),
    ("decision_max_cycles", 200_000),
    ("decision_known_max_cycles", 200_000),
    ("control_step_max_cycles", 20_000),
    ("tick_max_cycles", 200_000),
    ("tick_overruns", 0),
    ("ticks_missed", 0),
];

struct Args {
    bench_elf: PathBuf,
    firmware: PathBuf,
    mazes: Vec<PathBuf>,
    known_maze: PathBuf,
    json: bool,
    decisions: bool,
    budgets: Vec<(&'static str, u64)>,
}

const USAGE: &str = "usage: avr-bench BENCH_ELF --firmware ELF --maze FILE... --known-maze FILE [--json] [--decisions] [--budget KEY=CYCLES]...";

fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut budgets = BUDGETS.to_vec();
    let (mut bench_elf, mut firmware, mut mazes) = (None, None, Vec::new());
    let mut known_maze = None;
    let (mut json, mut decisions) = (false, false);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match a.as_str() {
            "--json" => json = true,
            "--decisions" => decisions = true,
            "--firmware" => firmware = Some(PathBuf::from(value("--firmware")?)),
            "--maze" => mazes.push(PathBuf::from(value("--maze")?)),
            "--known-maze" => known_maze = Some(PathBuf::from(value("--known-maze")?)),
            "--budget" => {
                let v = value("--budget")?;
                let (key, cycles) = v
                    .split_once('=')
                    .ok_or_else(|| format!("--budget {v}: expected KEY=CYCLES"))?;
                let cycles: u64 = cycles
                    .parse()
                    .map_err(|_| format!("--budget {v}: {cycles:?} is not a whole number"))?;
                let slot = budgets.iter_mut().find(|(k, _)| *k == key).ok_or_else(|| {
                    let keys: Vec<&str> = BUDGETS.iter().map(|(k, _)| *k).collect();
                    format!(
                        "--budget {v}: no budget {key:?}; one of {}",
                        keys.join(", ")
                    )
                })?;
                slot.1 = cycles;
            }
            other if other.starts_with("--") => return Err(format!("unknown option {other}")),
            other => bench_elf = Some(PathBuf::from(other)),
        }
    }
    if mazes.is_empty() {
        return Err(
            "--maze FILE is required (the decision benchmark's mazes, in its order)".into(),
        );
    }
    Ok(Args {
        bench_elf: bench_elf.ok_or("no benchmark ELF given")?,
        firmware: firmware.ok_or("--firmware ELF is required (the whole tick)")?,
        mazes,
        known_maze: known_maze.ok_or(
            "--known-maze FILE is required (the micromouse maze of the told-goal decisions)",
        )?,
        json,
        decisions,
        budgets,
    })
}

fn budget(args: &Args, key: &str) -> u64 {
    args.budgets
        .iter()
        .find(|(k, _)| *k == key)
        .map_or(0, |(_, b)| *b)
}

/// What went wrong with the benchmark run itself, apart from budgets: a benchmark with no
/// pulse, a mission that did not finish or timed another number of decisions, fills that
/// differ. `missions` and `expected`: what the PC makes of the same mazes, the number of
/// missions and their decisions with the goal seen and told.
fn run_errors(r: &BenchCycles, missions: usize, expected: (usize, usize)) -> Vec<String> {
    let (expected_decisions, expected_known) = expected;
    let mut errors = Vec::new();
    for (id, what) in [
        (1, "full flood fill"),
        (2, "early-stop flood"),
        (3, "proof check"),
        (4, "planner decisions"),
        (12, "planner decisions with a told goal"),
        (5, "Robot::step in a corridor"),
        (6, "Robot::step at a junction"),
    ] {
        if r.of(id).is_empty() {
            errors.push(format!("benchmark {id} ({what}) produced no measurement"));
        }
    }
    if r.of(9).len() != missions || !r.of(10).is_empty() {
        errors.push(format!(
            "the decision benchmark's missions did not all finish ({} of {missions} finished, {} failed)",
            r.of(9).len(),
            r.of(10).len()
        ));
    }
    if r.of(4).len() != expected_decisions {
        errors.push(format!(
            "the decision benchmark timed {} decisions; the same mission makes {expected_decisions} on the PC",
            r.of(4).len()
        ));
    }
    if r.of(12).len() != expected_known {
        errors.push(format!(
            "the told-goal benchmark timed {} decisions; the same mission makes {expected_known} on the PC",
            r.of(12).len()
        ));
    }
    let (checked, differ) = (r.of(7).len(), r.of(8).len());
    if checked == 0 || differ > 0 {
        errors.push(format!(
            "the chip's flood fill differs from the portable one on {differ} of {checked} random maps"
        ));
    }
    errors
}

/// The rows over their budgets.
fn over_budget(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .filter(|r| r.value > r.budget)
        .map(|r| format!("{} = {} is over its budget of {}", r.key, r.value, r.budget))
        .collect()
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse_args(&argv) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("avr-bench: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match bench(&args) {
        Ok(errors) if errors.is_empty() => ExitCode::SUCCESS,
        Ok(errors) => {
            for e in errors {
                eprintln!("avr-bench: FAILED: {e}");
            }
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("avr-bench: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The largest sum of a decision's parts: a pulse of id `first` and the pulses of id
/// `later` after it (4 and 11 with the goal seen, 12 and 13 told).
fn whole_decision_max(r: &BenchCycles, (first, later): (u8, u8)) -> u64 {
    let (mut max, mut sum) = (0, 0);
    for &(id, c) in &r.pulses {
        if id == first {
            sum = c;
        } else if id == later {
            sum += c;
        } else {
            continue;
        }
        max = u64::max(max, sum);
    }
    max
}

/// Measures, prints, and returns every failure.
fn bench(args: &Args) -> Result<Vec<String>, String> {
    let cfg = Config {
        time_limit_s: 600.0,
        ..Config::default()
    };
    let mut expected = 0;
    let mut mazes = Vec::new();
    for file in &args.mazes {
        let maze = labyrint_maze::parse_file(file).map_err(|e| e.to_string())?;
        // The decision benchmark's mission on the PC: one decision per motion, the last
        // `Done`.
        let pc =
            labyrint_sim::cell::run(&maze, Strategy::Best, StopRule::Proven, &TimeModel::DEFAULT);
        if !pc.completed {
            return Err(format!(
                "{}: the PC mission did not finish: {:?}",
                file.display(),
                pc.failure
            ));
        }
        // Forward and turn motions, then Load, Drop and Done.
        expected += (pc.moves + pc.turns + 3) as usize;
        mazes.push(maze);
    }
    let known = {
        let file = &args.known_maze;
        let maze = labyrint_maze::parse_file(file).map_err(|e| e.to_string())?;
        let brief = Briefing::new(&maze, None, Rules::Micromouse)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let mission = brief.brief(&maze, Mission::new(Strategy::Best, StopRule::Proven));
        let pc = labyrint_sim::cell::run_with(&maze, mission, &TimeModel::DEFAULT);
        if !pc.completed {
            return Err(format!(
                "{}: the PC mission with the goal told did not finish: {:?}",
                file.display(),
                pc.failure
            ));
        }
        (pc.moves + pc.turns + 3) as usize
    };
    // The firmware's missions, each in its own simavr, side by side.
    let ticks = std::thread::scope(|scope| {
        let runs: Vec<_> = mazes
            .iter()
            .map(|maze| scope.spawn(|| labyrint_hil::run(maze, &cfg, &args.firmware)))
            .collect();
        runs.into_iter()
            .map(|r| r.join().map_err(|_| "a HIL run panicked".to_string())?)
            .collect::<Result<Vec<_>, String>>()
    })?;
    let r = labyrint_hil::bench(&args.bench_elf, 2_000_000_000)?;
    if args.decisions {
        // Every decision of the missions, part by part, in order: where the planner's time
        // goes.
        let mut n = 0;
        for &(id, c) in &r.pulses {
            match id {
                4 | 12 => {
                    let told = if id == 12 { " (goal told)" } else { "" };
                    println!("decision {n:3}{told}: {c:7} cycles");
                    n += 1;
                }
                11 | 13 => println!("   its next part: {c:7} cycles"),
                _ => {}
            }
        }
    }
    let worst = |f: fn(&labyrint_hil::HilRun) -> u64| ticks.iter().map(f).max().unwrap_or(0);
    let tick_max = worst(|h| h.tick_max_cycles);
    let overruns = worst(|h| h.tick_overruns as u64);
    let missed = worst(|h| h.ticks_missed as u64);
    let hil_step_max = worst(|h| h.cycles_per_step_max);
    let max = |id: u8| r.of(id).iter().copied().max().unwrap_or(0);
    let mean = |id: u8| {
        let v = r.of(id);
        v.iter().sum::<u64>() as f64 / v.len().max(1) as f64
    };
    let row = |key: &'static str, what: &'static str, value: u64| Row {
        key,
        what,
        value,
        budget: budget(args, key),
    };
    let rows = [
        row(
            "flood_full_cycles",
            "full flood fill, empty 32 x 32 map",
            max(1),
        ),
        row(
            "flood_early_cycles",
            "early-stop flood, half-explored map",
            max(2),
        ),
        row("proof_cycles", "proof check (two fills), same map", max(3)),
        row(
            "decision_max_cycles",
            "planner decision, the part one tick runs, worst",
            max(4).max(max(11)),
        ),
        row(
            "decision_known_max_cycles",
            "the same with the goal told (micromouse), worst",
            max(12).max(max(13)),
        ),
        row(
            "control_step_max_cycles",
            "Robot::step alone, 60 synthetic frames, worst",
            max(5).max(max(6)),
        ),
        row(
            "tick_max_cycles",
            "whole tick of the firmware, HIL missions, worst",
            tick_max,
        ),
        row(
            "tick_overruns",
            "ticks that ran into the next, HIL missions",
            overruns,
        ),
        row(
            "ticks_missed",
            "timer periods with no step, HIL missions",
            missed,
        ),
    ];
    let mut errors = run_errors(&r, args.mazes.len() + 1, (expected, known));
    for (file, h) in args.mazes.iter().zip(&ticks) {
        if !h.physics.completed {
            errors.push(format!(
                "{}: the firmware's mission did not complete: {:?}",
                file.display(),
                h.physics.failure
            ));
        }
    }
    errors.extend(over_budget(&rows));
    if args.json {
        let mut s = String::from("{");
        for (i, row) in rows.iter().enumerate() {
            s.push_str(&format!(
                "{}\"{}\":{}",
                if i > 0 { "," } else { "" },
                row.key,
                row.value
            ));
        }
        s.push_str(&format!(
            ",\"decision_mean_cycles\":{:.0},\"decisions\":{},\"decisions_expected\":{expected},\"decision_parts_later\":{},\"decision_whole_max_cycles\":{},\"decisions_known\":{},\"decisions_known_expected\":{known},\"decision_known_whole_max_cycles\":{},\"control_corridor_max_cycles\":{},\"control_junction_max_cycles\":{},\"fill_checks\":{},\"hil_step_max_cycles\":{hil_step_max},\"ok\":{}}}",
            mean(4),
            r.of(4).len(),
            r.of(11).len(),
            whole_decision_max(&r, (4, 11)),
            r.of(12).len(),
            whole_decision_max(&r, (12, 13)),
            max(5),
            max(6),
            r.of(7).len(),
            errors.is_empty()
        ));
        println!("{s}");
    } else {
        println!(
            "{:<50} {:>10} {:>8} {:>10}",
            "benchmark (ATmega1284P, 20 MHz)", "cycles", "ms", "budget"
        );
        for row in &rows {
            println!(
                "{:<50} {:>10} {:>8.2} {:>10} {}",
                row.what,
                row.value,
                row.value as f64 / 20_000.0,
                row.budget,
                if row.value <= row.budget {
                    "ok"
                } else {
                    "OVER"
                }
            );
        }
        let names: Vec<String> = args
            .mazes
            .iter()
            .map(|m| {
                m.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        println!(
            "(decisions: {} over whole missions on {} ({expected} expected), first parts {:.0} cycles on average; {} later parts; a whole decision {} cycles at worst, spread over ticks)",
            r.of(4).len(),
            names.join(", "),
            mean(4),
            r.of(11).len(),
            whole_decision_max(&r, (4, 11))
        );
        println!(
            "(with the goal told, micromouse rules: {} decisions on {} ({known} expected), first parts {:.0} cycles on average; {} later parts; a whole decision {} cycles at worst)",
            r.of(12).len(),
            args.known_maze
                .file_name()
                .unwrap_or_default()
                .to_string_lossy(),
            mean(12),
            r.of(13).len(),
            whole_decision_max(&r, (12, 13))
        );
        println!(
            "(whole tick: from the timer period's start to the end of all the main loop did; the step inside it, frame to motors, {hil_step_max} cycles at worst)"
        );
        println!(
            "(the chip's assembly fill equals the portable one on {} random fills)",
            r.of(7).len()
        );
    }
    Ok(errors)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycles(runs: &[(u8, usize)]) -> BenchCycles {
        BenchCycles {
            pulses: runs
                .iter()
                .flat_map(|&(id, n)| std::iter::repeat_n((id, 100), n))
                .collect(),
        }
    }

    fn complete() -> Vec<(u8, usize)> {
        vec![
            (1, 1),
            (2, 1),
            (3, 1),
            (4, 121),
            (9, 1),
            (12, 40),
            (9, 1),
            (5, 30),
            (6, 30),
            (7, 448),
        ]
    }

    #[test]
    fn a_whole_run_has_no_errors() {
        assert_eq!(
            run_errors(&cycles(&complete()), 2, (121, 40)),
            Vec::<String>::new()
        );
    }

    #[test]
    fn a_decision_is_its_parts_together() {
        let r = BenchCycles {
            pulses: vec![
                (4, 10),
                (11, 20),
                (11, 30),
                (4, 50),
                (9, 1),
                (4, 5),
                (11, 1),
            ],
        };
        assert_eq!(whole_decision_max(&r, (4, 11)), 60);
    }

    #[test]
    fn a_missing_benchmark_a_failed_mission_and_a_wrong_count_are_errors() {
        let mut runs = complete();
        runs.retain(|(id, _)| *id != 3);
        assert_eq!(run_errors(&cycles(&runs), 2, (121, 40)).len(), 1);
        let mut runs = complete();
        runs.retain(|(id, _)| *id != 9);
        runs.push((10, 1));
        assert_eq!(run_errors(&cycles(&runs), 2, (121, 40)).len(), 1);
        assert_eq!(run_errors(&cycles(&complete()), 2, (122, 40)).len(), 1);
        assert_eq!(run_errors(&cycles(&complete()), 2, (121, 41)).len(), 1);
        let mut runs = complete();
        runs.retain(|(id, _)| *id != 12);
        // No told-goal measurement, and its count wrong.
        assert_eq!(run_errors(&cycles(&runs), 2, (121, 40)).len(), 2);
        assert_eq!(run_errors(&cycles(&complete()), 3, (121, 40)).len(), 1);
        let mut runs = complete();
        runs.push((8, 1));
        assert_eq!(run_errors(&cycles(&runs), 2, (121, 40)).len(), 1);
    }

    #[test]
    fn a_figure_over_its_budget_is_an_error() {
        let row = |value| Row {
            key: "decision_max_cycles",
            what: "",
            value,
            budget: 200_000,
        };
        assert!(over_budget(&[row(200_000)]).is_empty());
        assert_eq!(over_budget(&[row(200_001)]).len(), 1);
    }

    #[test]
    fn budgets_are_set_by_name_and_checked() {
        let a = |v: &[&str]| parse_args(&v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        let ok = a(&[
            "b.elf",
            "--firmware",
            "f.elf",
            "--maze",
            "m.maze",
            "--known-maze",
            "k.maze",
            "--budget",
            "tick_max_cycles=150000",
        ])
        .unwrap();
        assert_eq!(budget(&ok, "tick_max_cycles"), 150_000);
        assert!(a(&[
            "b.elf",
            "--firmware",
            "f",
            "--maze",
            "m",
            "--budget",
            "nope=1"
        ])
        .is_err());
        assert!(a(&[
            "b.elf",
            "--firmware",
            "f",
            "--maze",
            "m",
            "--budget",
            "proof_cycles=x"
        ])
        .is_err());
        assert!(a(&["b.elf", "--maze", "m"]).is_err());
    }
}
