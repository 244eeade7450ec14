//! What the HIL tests share: the firmware ELFs `cargo xtask firmware` builds.

use std::path::{Path, PathBuf};

/// The firmware ELF of build profile `profile` (`release`, or `inject` with the test-only
/// faults); the test fails loudly where it is missing.
pub fn firmware(profile: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../firmware/target/avr-none")
        .join(profile)
        .join("labyrint-firmware.elf");
    assert!(
        p.is_file(),
        "firmware ELF missing at {}: run `cargo xtask firmware` first",
        p.display()
    );
    p
}
