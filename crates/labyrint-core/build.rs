//! The robot compiled in, for the firmware: `cargo xtask firmware [--robot FILE]` writes the
//! description's control settings and geometry as Rust constants and names the file in
//! `LABYRINT_ROBOT_RS`; this copies it where `control::robot::io` includes it, so that on the
//! chip `Params::default()` is that robot's and its geometry a constant the compiler folds
//! into the step (no multiplication or division by a value from memory). Without the
//! variable (every host build: the simulators, tests, fuzzing) nothing is compiled in and
//! the geometry is `Params`' own field, set at run time from a description.

use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-env-changed=LABYRINT_ROBOT_RS");
    println!("cargo:rerun-if-changed=build.rs");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("robot.rs");
    let text = match std::env::var("LABYRINT_ROBOT_RS") {
        Ok(path) => {
            println!("cargo:rerun-if-changed={path}");
            std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("LABYRINT_ROBOT_RS={path}: cannot read: {e}"))
        }
        Err(_) => "/// No robot compiled in: the geometry is `Params`' own field.\n\
                   pub const BUILT: Option<Params> = None;\n\
                   /// No robot compiled in.\n\
                   pub const BUILT_UBRR: Option<(u16, u16)> = None;\n"
            .to_string(),
    };
    std::fs::write(&out, text).unwrap_or_else(|e| panic!("{}: cannot write: {e}", out.display()));
}
