//! Command-line arguments of every subcommand.

use std::path::PathBuf;

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand};
use trisearch_control::algorithm_names;
use trisearch_world::Overrides;
use trisearch_world::spec::Mission;

/// Simulate a team of robots searching an area with the triangular-grid algorithm.
#[derive(Debug, Parser)]
#[command(name = "trisearch", version)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check world files and print a one-line summary of each good one, or every problem
    /// of each bad one (exit code 2 if any is bad).
    Validate(ValidateArgs),
    /// Print the JSON Schema of the world-file format.
    Schema,
    /// Simulate a world and print a summary (or one JSON object with --json).
    Run(RunArgs),
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// World files (JSON).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// World file (JSON).
    #[arg(value_name = "FILE")]
    pub world: PathBuf,
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// Controller every robot runs.
    #[arg(long, value_name = "NAME", default_value = DEFAULT_ALGORITHM,
          value_parser = PossibleValuesParser::new(algorithm_names()))]
    pub algorithm: String,
    /// Bernoulli radio loss probability per packet and receiver, 0 to 1 (replaces the
    /// world's `radio.loss`).
    #[arg(long, value_name = "P", value_parser = parse_probability, allow_negative_numbers = true)]
    pub loss: Option<f64>,
    /// Print exactly one JSON object on stdout instead of the human summary.
    #[arg(long)]
    pub json: bool,
}

/// The algorithm `run` uses without `--algorithm`.
pub const DEFAULT_ALGORITHM: &str = "wander";

fn parse_probability(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number; expected a probability from 0 to 1"))?;
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "{value} is not a probability; expected a number from 0 to 1"
        ))
    }
}

/// Values that replace the world file's, validated like the file's own.
#[derive(Debug, Clone, Args)]
pub struct OverrideArgs {
    /// Number of robots, placed at random from the seed (replaces the file's `robots`).
    #[arg(long, value_name = "N")]
    pub robots: Option<u32>,
    /// Seed of every random stream (replaces `seed`).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Simulated time limit in seconds (replaces `time_limit_s`).
    #[arg(
        long = "time-limit",
        value_name = "SECONDS",
        allow_negative_numbers = true
    )]
    pub time_limit_s: Option<f64>,
    /// Mission: explore, targets or patrol (replaces `mission`).
    #[arg(long, value_name = "MISSION", value_parser = parse_mission)]
    pub mission: Option<Mission>,
}

fn parse_mission(text: &str) -> Result<Mission, String> {
    text.parse::<Mission>().map_err(|e| e.to_string())
}

impl OverrideArgs {
    pub fn to_overrides(&self) -> Overrides {
        Overrides {
            robots: self.robots,
            seed: self.seed,
            time_limit_s: self.time_limit_s,
            mission: self.mission,
        }
    }
}
