//! `avr-bench ELF [--json] [--decisions]`: the chip benchmarks' cycle counts (simavr, 20 MHz),
//! as a table or one JSON object; `--decisions` first lists every planner decision's cycles.
//! `cargo xtask avr-bench` builds the ELF and calls this.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json = args.iter().any(|a| a == "--json");
    let Some(elf) = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .map(PathBuf::from)
    else {
        eprintln!("usage: avr-bench ELF [--json] [--decisions]");
        return ExitCode::from(2);
    };
    let r = match labyrint_hil::bench(&elf, 2_000_000_000) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("avr-bench: {e}");
            return ExitCode::FAILURE;
        }
    };
    if args.iter().any(|a| a == "--decisions") {
        // Every decision of the mission, in order: where the planner's time goes.
        for (i, c) in r.of(4).iter().enumerate() {
            println!("decision {i:3}: {c:7} cycles");
        }
    }
    let max = |id: u8| r.of(id).iter().copied().max().unwrap_or(0);
    let mean = |id: u8| {
        let v = r.of(id);
        v.iter().sum::<u64>() as f64 / v.len().max(1) as f64
    };
    // The chip's assembly fill against the portable one (see the benchmark ELF).
    let (checked, differ) = (r.of(7).len(), r.of(8).len());
    if checked == 0 || differ > 0 {
        eprintln!(
            "avr-bench: the chip's flood fill differs from the portable one on {differ} of {checked} random maps"
        );
        return ExitCode::FAILURE;
    }
    let rows = [
        (
            "flood_full_cycles",
            "full flood fill, empty 32 x 32 map",
            max(1),
            100_000,
        ),
        (
            "flood_early_cycles",
            "early-stop flood, half-explored map",
            max(2),
            100_000,
        ),
        (
            "proof_cycles",
            "proof check (two fills), same map",
            max(3),
            200_000,
        ),
        (
            "decision_max_cycles",
            "planner decision at a cell, worst",
            max(4),
            200_000,
        ),
        (
            "control_step_max_cycles",
            "control step, corridor and junction, worst",
            max(5).max(max(6)),
            20_000,
        ),
    ];
    if json {
        let mut s = String::from("{");
        for (i, (key, _, v, _)) in rows.iter().enumerate() {
            s.push_str(&format!("{}\"{key}\":{v}", if i > 0 { "," } else { "" }));
        }
        s.push_str(&format!(
            ",\"decision_mean_cycles\":{:.0},\"decisions\":{},\"control_corridor_max_cycles\":{},\"control_junction_max_cycles\":{},\"fill_checks\":{checked}}}",
            mean(4),
            r.of(4).len(),
            max(5),
            max(6)
        ));
        println!("{s}");
    } else {
        println!(
            "{:<45} {:>12} {:>9} {:>12}",
            "benchmark (ATmega1284P, 20 MHz)", "cycles", "ms", "budget"
        );
        for (_, what, v, budget) in rows {
            println!(
                "{what:<45} {v:>12} {:>9.2} {budget:>12} {}",
                v as f64 / 20_000.0,
                if v <= budget { "ok" } else { "OVER" }
            );
        }
        println!(
            "(decision: mean {:.0} cycles over {} cells of a whole tsea56-000 mission)",
            mean(4),
            r.of(4).len()
        );
        println!("(the chip's assembly fill equals the portable one on {checked} random fills)");
    }
    ExitCode::SUCCESS
}
