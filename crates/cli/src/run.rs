//! `trisearch run`: a placeholder until the simulator lands; it says so and does nothing.

use std::process::ExitCode;

use crate::args::RunArgs;

pub fn main(_args: &RunArgs) -> ExitCode {
    eprintln!("trisearch run: the simulator is not built yet");
    ExitCode::from(2)
}
