//! Command-line overrides of a world file (`--robots`, `--seed`, `--time-limit`,
//! `--mission`), applied to the parsed file before validation so that an overridden value
//! is checked like any other.

use crate::load::SourceMap;
use crate::spec::{Mission, RobotsSpec, WorldFile};

/// Values given on the command line that replace the file's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// `--robots N`: N robots at random poses drawn from the seed, replacing the file's
    /// count (in the file's start area, if it has one) or its explicit poses.
    pub robots: Option<u32>,
    /// `--seed S`.
    pub seed: Option<u64>,
    /// `--time-limit S`, seconds.
    pub time_limit_s: Option<f64>,
    /// `--mission M`.
    pub mission: Option<Mission>,
}

impl Overrides {
    pub fn is_empty(&self) -> bool {
        self == &Self::default()
    }

    /// Replaces the overridden values in `file` and records them in `source`, so that a
    /// problem with one names the flag instead of a line of the file.
    pub fn apply(&self, file: &mut WorldFile, source: &mut SourceMap) {
        if let Some(count) = self.robots {
            let flag = format!("--robots {count}");
            if file.robots.poses.is_some() {
                file.robots = RobotsSpec::random(count);
                source.mark_overridden("robots", flag);
            } else {
                // Only the count is the flag's: a start area stays the file's, where its
                // problems are shown.
                file.robots.count = Some(count);
                source.mark_overridden("robots.count", flag);
            }
        }
        if let Some(seed) = self.seed {
            file.seed = Some(seed);
            source.mark_overridden("seed", format!("--seed {seed}"));
        }
        if let Some(limit) = self.time_limit_s {
            file.time_limit_s = Some(limit);
            source.mark_overridden("time_limit_s", format!("--time-limit {limit}"));
        }
        if let Some(mission) = self.mission {
            file.mission = mission;
            source.mark_overridden("mission", format!("--mission {}", mission.as_str()));
        }
    }
}

impl Mission {
    /// The name used in world files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Mission::Explore => "explore",
            Mission::Targets => "targets",
            Mission::Patrol => "patrol",
        }
    }

    /// Every mission, in the order the docs list them.
    pub const ALL: [Mission; 3] = [Mission::Explore, Mission::Targets, Mission::Patrol];
}

impl std::fmt::Display for Mission {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An unknown mission name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown mission `{0}`: expected one of `explore`, `targets`, `patrol`")]
pub struct UnknownMission(pub String);

impl std::str::FromStr for Mission {
    type Err = UnknownMission;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Mission::ALL
            .into_iter()
            .find(|m| m.as_str() == text)
            .ok_or_else(|| UnknownMission(text.to_owned()))
    }
}
