//! # labyrint
//!
//! The Labyrint command line. `labyrint maze ...` reads, checks, shows, renders and generates
//! maze files. Run `labyrint --help` for the commands.

mod maze_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Labyrint: control software for autonomous maze rescue robots.
#[derive(Parser)]
#[command(name = "labyrint", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Maze files: check, show, render, generate.
    #[command(subcommand)]
    Maze(maze_cmd::MazeCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Maze(cmd) => maze_cmd::run(cmd),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("labyrint: {message}");
            ExitCode::FAILURE
        }
    }
}
