//! # xtask
//!
//! Automation for Labyrint, run as `cargo xtask <command>`:
//!
//! - `ci`: installs the system packages the checks need (apt-get, only what is missing),
//!   then runs every check: format, clippy with warnings denied, the firmware build, all tests,
//!   docs with warnings denied, the main command (`cargo run --release -- run`), `avr-check`
//!   and `avr-bench`. `.ci/run` calls exactly this.
//! - `avr-check`: builds `labyrint-core` for the ATmega1284P (`avr-none`) with Debian's Rust
//!   toolchain and prints its code size with `avr-size`.
//! - `firmware [--json] [--robot FILE]`: builds the firmware ELF for the robot description
//!   `FILE` (the built-in `robots/default.toml` if left out: its settings and geometry
//!   compiled in as constants, see `labyrint-core`'s `build.rs`) (and the benchmark ELF, and the firmware with
//!   the test-only feature `inject-overrun` as profile `inject`, and for the built-in robot,
//!   which turns in arcs, the same robot turning on the spot, without the `arcs` feature, as
//!   profile `spot`), prints `avr-size` and checks the budgets:
//!   flash <= 96 KB (the spot firmware too), `.data + .bss` <= 6 KB; fails when `avr-size`
//!   fails or prints what it cannot read (`AVR_SIZE` names another program). `--json` prints
//!   `flash_bytes`, `data_bss_bytes` and `flash_spot_bytes` (`null` with `--robot`).
//! - `avr-bench [--json] [--decisions] [--budget KEY=CYCLES]`: runs the cycle benchmarks on the
//!   simulated chip (simavr, 20 MHz) and the firmware's whole tick over a mission; fails when a
//!   budget is broken or a measurement is missing; `--decisions` lists the cycles of every
//!   planner decision; `--budget` sets a budget (lower one to see the gate fail).
//! - `flash --port PORT [--programmer P]`: writes the firmware to a real board with avrdude.
//! - `fuzz [--runs N] [--target NAME]`: the cargo-fuzz targets (the link decoder, `Robot::step`,
//!   the sensor-frame reader, the maze parser), each for N runs (default a million).
//! - `layering`: fails if any two sibling modules of a crate import each other (see
//!   [`layering`]); part of `ci`.

mod layering;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// Debian packages the checks need: the AVR toolchain (Debian's Rust with its source, for
/// `build-std`), what `simavr-ffi` needs to build simavr, and Chromium with its WebDriver
/// for the ground station's browser tests (and OpenSSL's headers for the WebDriver client).
const SYSTEM_PACKAGES: &[&str] = &[
    "rustc-web",
    "cargo-web",
    "rust-web-src",
    "gcc-avr",
    "binutils-avr",
    "avr-libc",
    "libclang-dev",
    "libelf-dev",
    "libzstd-dev",
    "zlib1g-dev",
    "pkg-config",
    "chromium",
    "chromium-driver",
    "libssl-dev",
];

/// Whether a Debian package is installed.
fn installed(pkg: &str) -> bool {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Status}", pkg])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("install ok installed"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("ci") => ci(),
        Some("avr-check") => avr_check(),
        Some("firmware") => firmware_cmd(&args[1..]),
        Some("avr-bench") => avr_bench(&args[1..]),
        Some("hil-speed") => hil_speed(&args[1..]),
        Some("flash") => flash(&args[1..]),
        Some("install-deps") => install_deps(),
        Some("fuzz") => fuzz(&args[1..]),
        Some("layering") => layering_check(),
        _ => {
            eprintln!(
                "usage: cargo xtask <ci | avr-check | firmware [--json] [--robot FILE] | avr-bench [--json] [--decisions] [--budget KEY=CYCLES] | hil-speed [--runs N] [--min-factor X] [--json] [--elf ELF] | flash --port PORT [--programmer P] | install-deps | fuzz [--runs N] [--target NAME] | layering>"
            );
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// Runs a command in `dir`, failing with its name if it fails.
fn run(dir: &Path, program: &str, args: &[&str], envs: &[(&str, &str)]) -> Result<(), String> {
    eprintln!("+ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(dir)
        .envs(envs.iter().copied())
        .status()
        .map_err(|e| format!("cannot start {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

/// A command for Debian's toolchain, free of the outer cargo's and rustup's variables.
fn debian_cargo(dir: &Path) -> Command {
    let mut cmd = Command::new("/usr/bin/cargo");
    for (k, _) in std::env::vars() {
        if k.starts_with("CARGO")
            || k.starts_with("RUSTUP")
            || k == "RUSTC"
            || k == "RUSTDOC"
            || k == "RUSTFLAGS"
            || k == "RUSTC_WRAPPER"
        {
            cmd.env_remove(k);
        }
    }
    cmd.current_dir(dir)
        .env("RUSTC_BOOTSTRAP", "1")
        .env("RUSTC", "/usr/bin/rustc");
    cmd
}

fn install_deps() -> Result<(), String> {
    let missing: Vec<&str> = SYSTEM_PACKAGES
        .iter()
        .copied()
        .filter(|pkg| !installed(pkg))
        .collect();
    if missing.is_empty() {
        eprintln!("system packages: all present");
        return Ok(());
    }
    eprintln!("system packages missing: {}", missing.join(" "));
    let apt = |args: &[&str]| {
        run(
            &root(),
            "apt-get",
            args,
            &[("DEBIAN_FRONTEND", "noninteractive")],
        )
    };
    apt(&["update"])?;
    let mut args = vec!["install", "-y", "--no-install-recommends"];
    args.extend(&missing);
    apt(&args).map_err(|e| {
        format!(
            "{e}; install as root: apt-get install -y {}",
            missing.join(" ")
        )
    })
}

fn ci() -> Result<(), String> {
    let root = root();
    install_deps()?;
    run(&root, "cargo", &["fmt", "--all", "--check"], &[])?;
    run(
        &root,
        "cargo",
        &[
            "fmt",
            "--all",
            "--check",
            "--manifest-path",
            "firmware/Cargo.toml",
        ],
        &[],
    )?;
    run(
        &root,
        "cargo",
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--all-features",
            "--",
            "-D",
            "warnings",
        ],
        &[],
    )?;
    layering_check()?;
    // The firmware first: the hardware-in-the-loop tests run its ELF.
    firmware(Report::Text)?;
    let (passed, failed) = cargo_test(&root)?;
    run(
        &root,
        "cargo",
        &["doc", "--workspace", "--all-features", "--no-deps"],
        &[("RUSTDOCFLAGS", "-D warnings")],
    )?;
    // The README's main command, as a user types it.
    run(&root, "cargo", &["run", "--release", "--", "run"], &[])?;
    avr_check()?;
    avr_bench(&[])?;
    // Alone, after everything else: a figure of wall time. The machine is shared: the same
    // mission measured 22.6x to 28.5x idle, and a whole CI run's six tries once 15.4x to
    // 17.9x. CI holds a floor of 12x, which the busy-waiting firmware (3.6x to 4.4x) and any
    // regression like it fail; the 20x is `cargo xtask hil-speed` (its default) on
    // the idle machine, in docs/firmware.md.
    hil_speed(&["--min-factor".into(), "12".into()])?;
    eprintln!("xtask ci: all checks passed");
    // The plain closing line CI reads: every test of every test binary, summed.
    println!("tests: {passed} passed, {failed} failed");
    Ok(())
}

/// Every crate of both workspaces (and this one): no two sibling modules import each other.
fn layering_check() -> Result<(), String> {
    let root = root();
    let mut crates = Vec::new();
    for group in ["crates", "firmware"] {
        let dir = root.join(group);
        let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for e in entries.filter_map(Result::ok) {
            let src = e.path().join("src");
            if src.is_dir() {
                crates.push(src);
            }
        }
    }
    crates.push(root.join("xtask/src"));
    crates.sort();
    let mut circles = 0;
    for src in &crates {
        for c in layering::check(src)? {
            let name = src.strip_prefix(&root).unwrap_or(src).display().to_string();
            eprintln!("{name}: {c}");
            circles += 1;
        }
    }
    eprintln!(
        "layering: {} crates, {circles} import circles",
        crates.len()
    );
    if circles > 0 {
        return Err(format!("{circles} import circles between sibling modules"));
    }
    Ok(())
}

/// Runs `cargo test --workspace --release`, passing its output through, and sums the
/// "test result" lines of all test binaries.
fn cargo_test(root: &Path) -> Result<(u64, u64), String> {
    use std::io::{BufRead, BufReader};
    eprintln!("+ cargo test --workspace --all-features --release");
    let mut child = Command::new("cargo")
        .args(["test", "--workspace", "--all-features", "--release"])
        .current_dir(root)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start cargo test: {e}"))?;
    let (mut passed, mut failed) = (0, 0);
    if let Some(out) = child.stdout.take() {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            println!("{line}");
            if let Some(rest) = line.strip_prefix("test result: ") {
                let count = |word: &str| -> u64 {
                    rest.split(';')
                        .find_map(|part| {
                            part.trim()
                                .strip_suffix(word)?
                                .trim()
                                .rsplit(' ')
                                .next()?
                                .parse()
                                .ok()
                        })
                        .unwrap_or(0)
                };
                passed += count("passed");
                failed += count("failed");
            }
        }
    }
    let status = child.wait().map_err(|e| e.to_string())?;
    if !status.success() || failed > 0 {
        println!("tests: {passed} passed, {failed} failed");
        return Err(format!("cargo test failed ({status})"));
    }
    if passed == 0 {
        return Err("cargo test ran no test".into());
    }
    Ok((passed, failed))
}

/// Fails, naming the package, if a system package is missing.
fn require_packages() -> Result<(), String> {
    match SYSTEM_PACKAGES.iter().find(|p| !installed(p)) {
        Some(pkg) => Err(format!(
            "Debian package {pkg} is missing: run `cargo xtask install-deps` (as root)"
        )),
        None => Ok(()),
    }
}

fn avr_check() -> Result<(), String> {
    require_packages()?;
    let fw = root().join("firmware");
    eprintln!("+ /usr/bin/cargo build --release -p core-check (avr-none, atmega1284p)");
    // The built-in robot compiled in, as for the firmware (the core is then built once).
    let (robot_rs, _) = robot_rs(None, false)?;
    let status = debian_cargo(&fw)
        .env("LABYRINT_ROBOT_RS", &robot_rs)
        .args(["build", "--release", "-p", "core-check"])
        .status()
        .map_err(|e| format!("cannot start /usr/bin/cargo: {e}"))?;
    if !status.success() {
        return Err("labyrint-core does not build for the ATmega1284P".into());
    }
    let elf = fw.join("target/avr-none/release/core-check.elf");
    run(
        &fw,
        "avr-size",
        &["-C", "--mcu=atmega1284p", &elf.display().to_string()],
        &[],
    )
}

/// The firmware workspace and its ELF files.
fn firmware_dir() -> PathBuf {
    root().join("firmware")
}

fn firmware_elf(name: &str) -> PathBuf {
    firmware_dir().join(format!("target/avr-none/release/{name}.elf"))
}

/// Flash budget: 96 KB of the chip's 128 KB (the rest for a bootloader and growth).
const FLASH_BUDGET: u64 = 96 * 1024;
/// Static RAM budget, `.data + .bss`: 6 KB; with the peak stack it must stay within 8 KB,
/// which the hardware-in-the-loop tests check.
const DATA_BSS_BUDGET: u64 = 6 * 1024;

/// `avr-size`, or the program named by `AVR_SIZE` (to see the gate fail: `AVR_SIZE=true`).
fn avr_size() -> String {
    std::env::var("AVR_SIZE").unwrap_or_else(|_| "avr-size".into())
}

/// The sizes `avr-size -A` prints: `(.text, .data, .bss)`.
///
/// # Errors
///
/// If a section is missing or its size is not a number: an empty or garbled output is an
/// error, never a size of 0.
fn parse_avr_size(text: &str) -> Result<(u64, u64, u64), String> {
    let section = |name: &str| -> Result<u64, String> {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .ok_or_else(|| format!("avr-size printed no {name} section"))?;
        line.split_whitespace()
            .nth(1)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| format!("avr-size: cannot read the size of {name} in {line:?}"))
    };
    Ok((section(".text")?, section(".data")?, section(".bss")?))
}

/// How `firmware` reports the sizes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Report {
    Text,
    Json,
    Quiet,
}

impl Report {
    fn from_json(json: bool) -> Report {
        if json {
            Report::Json
        } else {
            Report::Text
        }
    }
}

/// `cargo xtask firmware [--json] [--robot FILE]`.
fn firmware_cmd(args: &[String]) -> Result<(), String> {
    let mut robot = None;
    let mut json = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--json" => json = true,
            "--robot" => {
                robot = Some(PathBuf::from(
                    it.next().ok_or("--robot needs a file (robots/*.toml)")?,
                ))
            }
            other => return Err(format!("firmware: unknown option {other}")),
        }
    }
    firmware_for(Report::from_json(json), robot.as_deref()).map(|_| ())
}

/// The robot the firmware is built for, as the Rust constants `labyrint-core`'s build script
/// compiles in (`LABYRINT_ROBOT_RS`): written to `firmware/target/robot.rs`, or with `spot`
/// the same robot turning on the spot to `robot-spot.rs`. Also whether the robot turns in
/// arcs (`control.arc_turns`): the firmware is then built with its `arcs` feature (3.9 KB of
/// flash more than without).
fn robot_rs(robot: Option<&Path>, spot: bool) -> Result<(PathBuf, bool), String> {
    let (mut d, source) = match robot {
        Some(p) => (
            labyrint_robot::Description::load(p).map_err(|e| e.to_string())?,
            p.display().to_string(),
        ),
        None => (
            labyrint_robot::Description::builtin().clone(),
            "robots/default.toml (built in)".to_string(),
        ),
    };
    if spot {
        d.control.arc_turns = Some(false);
    }
    let arcs = d.params().arc_turns;
    let dir = firmware_dir().join("target");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(if spot { "robot-spot.rs" } else { "robot.rs" });
    let text = d.firmware_rs(&source);
    // Written only when it changes: the core is rebuilt only for another robot.
    if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    eprintln!(
        "+ robot {:?} from {source} compiled in ({}){}",
        d.name,
        path.display(),
        if arcs { ", with its arcs" } else { "" }
    );
    Ok((path, arcs))
}

/// Builds the firmware for the built-in robot and checks its sizes.
fn firmware(report: Report) -> Result<(u64, u64), String> {
    firmware_for(report, None)
}

/// Builds the firmware for `robot` (the built-in one if `None`) and checks its sizes.
/// Returns (flash, data + bss).
fn firmware_for(report: Report, robot: Option<&Path>) -> Result<(u64, u64), String> {
    require_packages()?;
    let (robot_path, arcs) = robot_rs(robot, false)?;
    let robot_path = robot_path.display().to_string();
    // A robot that turns in arcs gets the core's arcs (without them it would silently turn
    // on the spot); the others go without their code.
    let (features, inject) = if arcs {
        ("arcs", "inject-overrun,inject-corrupt-save,arcs")
    } else {
        ("", "inject-overrun,inject-corrupt-save")
    };
    eprintln!(
        "+ /usr/bin/cargo build --release -p labyrint-firmware{}{features} (avr-none, atmega1284p)",
        if arcs { " --features " } else { "" }
    );
    let status = debian_cargo(&firmware_dir())
        .env("LABYRINT_ROBOT_RS", &robot_path)
        .args(["build", "--release", "-p", "labyrint-firmware"])
        .args(["--features", features])
        .status()
        .map_err(|e| format!("cannot start /usr/bin/cargo: {e}"))?;
    if !status.success() {
        return Err("the firmware does not build".into());
    }
    // The same firmware with a test-only overrun, for the tests that must see it fail.
    eprintln!("+ /usr/bin/cargo build --profile inject -p labyrint-firmware --features {inject} (avr-none, atmega1284p)");
    let status = debian_cargo(&firmware_dir())
        .env("LABYRINT_ROBOT_RS", &robot_path)
        .args([
            "build",
            "--profile",
            "inject",
            "-p",
            "labyrint-firmware",
            "--bin",
            "labyrint-firmware",
            "--features",
            inject,
        ])
        .status()
        .map_err(|e| format!("cannot start /usr/bin/cargo: {e}"))?;
    if !status.success() {
        return Err("the firmware with feature inject-overrun does not build".into());
    }
    // For the built-in robot (which turns in arcs), the same robot turning on the spot, for
    // the test of the turns on the spot on the chip (profile `spot`, its own build of the
    // core without the arcs' code): it must fit the budget too. (Another robot's firmware is
    // built as it asks, arcs or not.)
    let spot_flash = if robot.is_none() {
        let (spot_rs, _) = robot_rs(robot, true)?;
        eprintln!(
            "+ /usr/bin/cargo build --profile spot -p labyrint-firmware (avr-none, atmega1284p)"
        );
        let status = debian_cargo(&firmware_dir())
            .env("LABYRINT_ROBOT_RS", &spot_rs)
            .args(["build", "--profile", "spot", "-p", "labyrint-firmware"])
            .args(["--bin", "labyrint-firmware"])
            .status()
            .map_err(|e| format!("cannot start /usr/bin/cargo: {e}"))?;
        if !status.success() {
            return Err("the firmware turning on the spot does not build".into());
        }
        let spot_elf = firmware_dir().join("target/avr-none/spot/labyrint-firmware.elf");
        Some(elf_sizes(&spot_elf)?.0)
    } else {
        None
    };
    let spot_text = spot_flash.map_or("null".to_string(), |f| f.to_string());
    let elf = firmware_elf("labyrint-firmware");
    let (flash, data_bss) = elf_sizes(&elf)?;
    if report == Report::Json {
        println!("{{\"flash_bytes\":{flash},\"data_bss_bytes\":{data_bss},\"flash_spot_bytes\":{spot_text}}}");
    } else if report == Report::Text {
        run(
            &firmware_dir(),
            &avr_size(),
            &["-C", "--mcu=atmega1284p", &elf.display().to_string()],
            &[],
        )?;
        let spot = spot_flash.map_or(String::new(), |f| format!("; turning on the spot {f} B"));
        eprintln!("flash {flash} B (budget {FLASH_BUDGET}), .data + .bss {data_bss} B (budget {DATA_BSS_BUDGET}){spot}");
    }
    if flash > FLASH_BUDGET || data_bss > DATA_BSS_BUDGET {
        return Err(format!(
            "firmware over budget: flash {flash} B, .data + .bss {data_bss} B"
        ));
    }
    if let Some(spot_flash) = spot_flash.filter(|&f| f > FLASH_BUDGET) {
        return Err(format!(
            "firmware turning on the spot over budget: flash {spot_flash} B of {FLASH_BUDGET}"
        ));
    }
    Ok((flash, data_bss))
}

/// (flash, `.data + .bss`) of an ELF, as `avr-size -A` gives them.
fn elf_sizes(elf: &Path) -> Result<(u64, u64), String> {
    let size = avr_size();
    let out = Command::new(&size)
        .args(["-A", &elf.display().to_string()])
        .output()
        .map_err(|e| format!("cannot start {size}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "`{size} -A {}` failed ({}): {}",
            elf.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let (text, data, bss) = parse_avr_size(&String::from_utf8_lossy(&out.stdout))?;
    Ok((text + data, data + bss))
}

/// The chip benchmarks in simavr, and the firmware's whole tick over a mission on the
/// benchmark's maze; `options` (`--json`, `--decisions`, `--budget KEY=CYCLES`) go to the
/// runner, which fails on any budget broken or measurement missing.
fn avr_bench(options: &[String]) -> Result<(), String> {
    firmware(Report::Quiet)?;
    let elf = firmware_elf("avr-bench").display().to_string();
    let fw = firmware_elf("labyrint-firmware").display().to_string();
    // The decision benchmark's mazes, in the order the benchmark ELF embeds them.
    let mazes: Vec<String> = ["tsea56-000", "tsea56-001", "tsea56-004"]
        .iter()
        .map(|m| {
            firmware_dir()
                .join(format!("labyrint-firmware/benches/{m}.maze"))
                .display()
                .to_string()
        })
        .collect();
    let known = firmware_dir()
        .join("labyrint-firmware/benches/micromouse-13ye.maze")
        .display()
        .to_string();
    let mut args: Vec<&str> = vec![&elf, "--firmware", &fw, "--known-maze", &known];
    for m in &mazes {
        args.extend(["--maze", m.as_str()]);
    }
    args.extend(options.iter().map(String::as_str));
    hil_bin("avr-bench", &args)
}

/// Runs `bin` of labyrint-hil (release) with `args`.
fn hil_bin(bin: &str, args: &[&str]) -> Result<(), String> {
    let mut all = vec![
        "run",
        "--quiet",
        "--release",
        "-p",
        "labyrint-hil",
        "--bin",
        bin,
        "--",
    ];
    all.extend(args);
    run(&root(), "cargo", &all, &[])
}

/// The firmware's mission on `tsea56-006` in simavr against the wall clock: at least 20 times
/// faster than real time (`hil-speed` in labyrint-hil; `--elf` for another firmware, e.g. to
/// see the gate fail).
fn hil_speed(options: &[String]) -> Result<(), String> {
    firmware(Report::Quiet)?;
    let mut elf = firmware_elf("labyrint-firmware").display().to_string();
    let mut rest = Vec::new();
    let mut it = options.iter();
    while let Some(a) = it.next() {
        if a == "--elf" {
            elf = it.next().ok_or("--elf needs a file")?.clone();
        } else {
            rest.push(a.as_str());
        }
    }
    let root = root();
    let maze = root
        .parent()
        .unwrap_or(&root)
        .join("shared/mazes/tsea56/tsea56-006.maze")
        .display()
        .to_string();
    let mut args = vec![elf.as_str(), "--maze", &maze];
    args.extend(rest);
    hil_bin("hil-speed", &args)
}

/// The cargo-fuzz (libFuzzer) targets, each for a fixed number of runs.
fn fuzz(args: &[String]) -> Result<(), String> {
    let runs = match args.iter().position(|a| a == "--runs") {
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse::<u64>().ok())
            .ok_or("usage: cargo xtask fuzz [--runs N] [--target NAME]")?,
        None => 1_000_000,
    };
    let has_fuzz = Command::new("cargo")
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_fuzz {
        return Err("cargo-fuzz is missing: cargo install cargo-fuzz".into());
    }
    let only = args
        .iter()
        .position(|a| a == "--target")
        .and_then(|i| args.get(i + 1))
        .cloned();
    let runs = format!("-runs={runs}");
    // libFuzzer's instrumentation needs unstable flags: the stable toolchain allows them with
    // RUSTC_BOOTSTRAP. `-a`: overflow checks and debug assertions on.
    let targets = [
        ("crates/labyrint-proto", "decode", "-max_len=512"),
        ("fuzz", "robot_step", "-max_len=1024"),
        ("fuzz", "sensor_frames", "-max_len=4096"),
        ("fuzz", "maze_parse", "-max_len=4096"),
    ];
    let mut ran = 0;
    for (dir, target, max_len) in targets {
        if only.as_deref().is_some_and(|o| o != target) {
            continue;
        }
        run(
            &root().join(dir),
            "cargo",
            &["fuzz", "run", "-a", target, "--", &runs, max_len],
            &[("RUSTC_BOOTSTRAP", "1")],
        )?;
        ran += 1;
    }
    if ran == 0 {
        return Err(format!(
            "no fuzz target {:?}: decode, robot_step, sensor_frames, maze_parse",
            only.unwrap_or_default()
        ));
    }
    Ok(())
}

/// Writes the firmware to a real board with avrdude.
fn flash(args: &[String]) -> Result<(), String> {
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let port = value("--port").ok_or("usage: cargo xtask flash --port PORT [--programmer P]")?;
    let programmer = value("--programmer").unwrap_or_else(|| "avrisp2".into());
    if !installed("avrdude") {
        return Err("avrdude is missing: apt-get install -y avrdude".into());
    }
    firmware(Report::Text)?;
    let elf = firmware_elf("labyrint-firmware");
    run(
        &root(),
        "avrdude",
        &[
            "-p",
            "atmega1284p",
            "-c",
            &programmer,
            "-P",
            &port,
            "-U",
            &format!("flash:w:{}:e", elf.display()),
        ],
        &[],
    )
}

#[cfg(test)]
mod tests {
    use super::parse_avr_size;

    const SIZES: &str = "labyrint-firmware.elf  :\nsection     size      addr\n.data         22   8388864\n.text      56384         0\n.bss         411   8388886\n.comment      19         0\nTotal      56836\n";

    #[test]
    fn avr_size_output_is_read() {
        assert_eq!(parse_avr_size(SIZES), Ok((56384, 22, 411)));
    }

    #[test]
    fn empty_or_garbled_avr_size_output_is_an_error() {
        assert!(parse_avr_size("").is_err());
        assert!(parse_avr_size(&SIZES.replace(".bss         411", ".bss         x")).is_err());
        assert!(parse_avr_size(&SIZES.replace(".text", ".txt")).is_err());
    }
}
