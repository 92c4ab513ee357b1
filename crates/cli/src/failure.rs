//! How a subcommand fails, and the one place that turns that into a message and an exit
//! code: 2 for input the user can fix (a world file, a flag), 1 for a run that could not be
//! carried out or written. Output goes through [`emit`], so that a reader that closes the
//! pipe early (`trisearch run … | head`) ends the program quietly instead of panicking.

use std::fmt;
use std::io::{self, Write};
use std::process::ExitCode;

#[derive(Debug)]
pub enum Failure {
    /// Bad input: the message names the file or flag and what is allowed. Exit code 2.
    BadInput(String),
    /// Everything was valid but the work could not be done. Exit code 1.
    Failed(String),
    /// Whoever read stdout stopped reading: nothing more to say. Exit code 0.
    ReaderGone,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::BadInput(message) | Failure::Failed(message) => f.write_str(message),
            Failure::ReaderGone => f.write_str("stdout closed"),
        }
    }
}

/// The exit code for a subcommand's result, printing its message on stderr.
pub fn exit_code(result: Result<(), Failure>) -> ExitCode {
    match result {
        Ok(()) | Err(Failure::ReaderGone) => ExitCode::SUCCESS,
        Err(Failure::BadInput(message)) => {
            eprintln!("{message}");
            ExitCode::from(2)
        }
        Err(Failure::Failed(message)) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}

/// Writes `text` and a newline to stdout.
pub fn emit_line(text: &str) -> Result<(), Failure> {
    emit(&format!("{text}\n"))
}

/// Writes `text` to stdout as it is.
pub fn emit(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|error| match error.kind() {
            io::ErrorKind::BrokenPipe => Failure::ReaderGone,
            _ => Failure::Failed(format!("trisearch: cannot write to stdout: {error}")),
        })
}
