//! Standard output as Unix tools use it: a closed pipe (`labyrint bench --csv | head -1`)
//! ends the program quietly with status 0 instead of a panic, and a panic, should one happen,
//! is one line naming it, never a backtrace.

use std::fmt::Arguments;
use std::io::{ErrorKind, Write};

/// Writes `args` and a newline to standard output (the `outln!` macro).
pub fn line(args: Arguments) {
    let mut out = std::io::stdout().lock();
    let r = out.write_fmt(args).and_then(|()| out.write_all(b"\n"));
    handle(r);
}

/// Writes `args` to standard output (the `out!` macro).
pub fn text(args: Arguments) {
    handle(std::io::stdout().lock().write_fmt(args));
}

/// Flushes standard output before the program ends, a closed pipe handled as by [`line()`].
pub fn flush() {
    handle(std::io::stdout().lock().flush());
}

fn handle(r: std::io::Result<()>) {
    match r {
        Ok(()) => {}
        Err(e) if e.kind() == ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => {
            eprintln!("labyrint: writing to standard output: {e}");
            std::process::exit(1);
        }
    }
}

/// A panic prints one line (what and where) and asks for a report; no backtrace unless
/// `RUST_BACKTRACE` asks for one.
pub fn quiet_panics() {
    if std::env::var_os("RUST_BACKTRACE").is_some() {
        return;
    }
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "labyrint: internal error{at}: {what} (a bug: please report it, with the command)"
        );
    }));
}
