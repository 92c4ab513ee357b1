//! The `trisearch` binary: one module per subcommand; this file only dispatches and turns
//! outcomes into exit codes (0 success, 2 bad input, as clap does for bad flags).

mod args;
mod bench;
mod run;
mod schema;
mod summary;
mod sweep;
mod validate;

use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Validate(args) => validate::main(&args),
        Command::Schema => schema::main(),
        Command::Run(args) => run::main(&args),
        Command::Sweep(args) => sweep::main(&args),
        Command::Bench(args) => bench::main(&args),
    }
}
