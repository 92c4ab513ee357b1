//! Controllers by name, so that a world file or a command-line flag picks the algorithm.

use std::sync::RwLock;

use crate::algorithm_params::{ParamSpec, ParamValues, check_params};
use crate::baselines::{Idle, Wander, levy, random_walk};
use crate::broken::Deaf;
use crate::controller::ControllerFactory;
use crate::frontier::{self, Frontier};
use crate::search::{Search, pieces};

/// A controller that can be picked by name.
#[derive(Debug, Clone, Copy)]
pub struct Algorithm {
    pub name: &'static str,
    pub summary: &'static str,
    /// Whether it runs the paper's stage 1 (agrees on a grid), so that a summary can tell
    /// "stage 1 not finished" from "no stage 1 at all".
    pub builds_grid: bool,
    pub factory: ControllerFactory,
    /// The pieces `--without` may drop (docs/algorithm.md); empty for an algorithm that is
    /// not made of pieces.
    pub pieces: fn() -> Vec<&'static str>,
    /// The pieces dropped from this instance (`--without`).
    pub without: &'static [&'static str],
    /// The tunables this algorithm declares (`--param`, the world file's
    /// `algorithm.params`); empty when it has none.
    pub params: &'static [ParamSpec],
    /// The values this instance runs with (checked against `params`, sorted by name);
    /// a tunable not listed keeps its default.
    pub param_values: ParamValues,
}

fn no_pieces() -> Vec<&'static str> {
    Vec::new()
}

/// Every algorithm built into trisearch, in the order `--help` lists them.
pub const ALGORITHMS: &[Algorithm] = &[
    Algorithm {
        name: "trisearch",
        summary: "two-stage grid search, improved: path-length targets, lattice-edge driving, announced targets (default)",
        builds_grid: true,
        factory: Search::trisearch,
        pieces: pieces::names,
        without: &[],
        params: &[],
        param_values: &[],
    },
    Algorithm {
        name: "trisearch-holes",
        summary: "trisearch, then the holes: drives to where its sonar saw space no robot sensed from within r_s (issue 15, experimental)",
        builds_grid: true,
        factory: Search::trisearch_holes,
        pieces: pieces::names_with_holes,
        without: &[],
        params: &[],
        param_values: &[],
    },
    Algorithm {
        name: "paper",
        summary: "two-stage grid search as in the paper: consensus grid, nearest unvisited vertex in straight line",
        builds_grid: true,
        factory: Search::paper,
        pieces: no_pieces,
        without: &[],
        params: &[],
        param_values: &[],
    },
    Algorithm {
        name: "random-grid",
        summary: "the authors' earlier grid search (ref. [31]): stage 1, then a random unvisited neighbouring vertex, else a random free one (baseline)",
        builds_grid: true,
        factory: Search::random_grid,
        pieces: no_pieces,
        without: &[],
        params: &[],
        param_values: &[],
    },
    Algorithm {
        name: "frontier",
        summary: "nearest-frontier exploration (Yamauchi 1998) on a shared sonar occupancy grid, in the frame of stage 1's grid (baseline)",
        builds_grid: true,
        factory: Frontier::boxed,
        pieces: no_pieces,
        without: &[],
        params: frontier::PARAMS,
        param_values: &[],
    },
    Algorithm {
        name: "idle",
        summary: "stands still and never transmits (baseline)",
        builds_grid: false,
        factory: Idle::boxed,
        pieces: no_pieces,
        without: &[],
        params: &[],
        param_values: &[],
    },
    Algorithm {
        name: "wander",
        summary: "random walk with sonar avoidance and a 1 Hz heartbeat (baseline)",
        builds_grid: false,
        factory: Wander::boxed,
        pieces: no_pieces,
        without: &[],
        params: &[],
        param_values: &[],
    },
    Algorithm {
        name: "random-walk",
        summary: "fixed-length random walk with a potential field, the paper's ref. [40] (baseline)",
        builds_grid: false,
        factory: random_walk::boxed,
        pieces: no_pieces,
        without: &[],
        params: random_walk::PARAMS,
        param_values: &[],
    },
    Algorithm {
        name: "levy",
        summary: "Lévy-flight walk with a potential field (Sutantyo et al. 2010), the paper's ref. [40] (baseline)",
        builds_grid: false,
        factory: levy::boxed,
        pieces: no_pieces,
        without: &[],
        params: levy::PARAMS,
        param_values: &[],
    },
    Algorithm {
        name: "broken-deaf",
        summary: "TEST ONLY, deliberately broken: trisearch dropping every packet it receives (shows that the stress checks catch it)",
        builds_grid: true,
        factory: Deaf::boxed,
        pieces: no_pieces,
        without: &[],
        params: &[],
        param_values: &[],
    },
];

/// Algorithms a program added to the built-in ones ([`register`]): a researcher's own
/// controllers, in a binary of their own that calls trisearch's command line.
static REGISTERED: RwLock<Vec<&'static Algorithm>> = RwLock::new(Vec::new());

/// Adds `algorithm` to those `--algorithm` and a world's `algorithm` section can name,
/// after the built-in ones. Call it before parsing the command line (`trisearch::main_with`
/// does). An error when the name is taken (built-in or registered before).
pub fn register(algorithm: &'static Algorithm) -> Result<(), String> {
    if self::algorithm(algorithm.name).is_some() {
        return Err(format!(
            "an algorithm named `{}` exists already; the algorithms are: {}",
            algorithm.name,
            algorithm_names().join(", ")
        ));
    }
    registered_mut().push(algorithm);
    Ok(())
}

/// Every algorithm this program knows: the built-in ones, then the registered ones.
pub fn algorithms() -> Vec<&'static Algorithm> {
    let mut all: Vec<&'static Algorithm> = ALGORITHMS.iter().collect();
    all.extend(registered().iter().copied());
    all
}

// A panic while the lock is held cannot leave the list half-written (push is the only
// write), so a poisoned lock's data is still good.
fn registered() -> std::sync::RwLockReadGuard<'static, Vec<&'static Algorithm>> {
    REGISTERED
        .read()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn registered_mut() -> std::sync::RwLockWriteGuard<'static, Vec<&'static Algorithm>> {
    REGISTERED
        .write()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The algorithm of that name, built in or registered.
pub fn algorithm(name: &str) -> Option<&'static Algorithm> {
    ALGORITHMS
        .iter()
        .find(|a| a.name == name)
        .or_else(|| registered().iter().copied().find(|a| a.name == name))
}

impl Algorithm {
    /// An algorithm with no stage 1, no pieces and no tunables: the shape of a baseline or
    /// of a controller a test or a user's own binary registers.
    pub const fn simple(
        name: &'static str,
        summary: &'static str,
        factory: ControllerFactory,
    ) -> Algorithm {
        Algorithm {
            name,
            summary,
            builds_grid: false,
            factory,
            pieces: no_pieces,
            without: &[],
            params: &[],
            param_values: &[],
        }
    }

    /// This algorithm with the pieces named in `without` dropped; an error naming the
    /// pieces there are when a name is not one of them. The instance lives as long as the
    /// program (a sweep makes a handful).
    pub fn without(&'static self, without: &[String]) -> Result<&'static Algorithm, String> {
        if without.is_empty() {
            return Ok(self);
        }
        let known = (self.pieces)();
        if known.is_empty() {
            return Err(format!(
                "`{}` is not made of pieces: --without works with `trisearch` only",
                self.name
            ));
        }
        let mut names: Vec<&'static str> = Vec::new();
        for name in without {
            let Some(&piece) = known.iter().find(|k| **k == name.as_str()) else {
                return Err(format!(
                    "`{name}` is not a piece of `{}`; the pieces are: {}",
                    self.name,
                    known.join(", ")
                ));
            };
            if !names.contains(&piece) {
                names.push(piece);
            }
        }
        Ok(Box::leak(Box::new(Algorithm {
            without: Box::leak(names.into_boxed_slice()),
            ..*self
        })))
    }

    /// This algorithm with its tunables set to `given` (name, value); an error naming the
    /// allowed tunables and their ranges when a name or a value is not allowed. Like
    /// [`Algorithm::without`], the instance lives as long as the program.
    pub fn with_params(
        &'static self,
        given: &[(String, f64)],
    ) -> Result<&'static Algorithm, String> {
        if given.is_empty() {
            return Ok(self);
        }
        let values = check_params(self.name, self.params, given)?;
        Ok(Box::leak(Box::new(Algorithm {
            param_values: Box::leak(values.into_boxed_slice()),
            ..*self
        })))
    }

    /// The name, with the dropped pieces and the tunables set:
    /// `trisearch without intents+peeling`, `levy with alpha=1.2,step_m=3` (what a sweep's
    /// tables call it; [`resolve`] reads it back).
    pub fn label(&self) -> String {
        let mut label = self.name.to_owned();
        if !self.without.is_empty() {
            label = format!("{label}{LABEL_WITHOUT}{}", self.without.join("+"));
        }
        if !self.param_values.is_empty() {
            let values: Vec<String> = self
                .param_values
                .iter()
                .map(|(name, value)| format!("{name}={value}"))
                .collect();
            label = format!("{label}{LABEL_WITH}{}", values.join(","));
        }
        label
    }
}

const LABEL_WITHOUT: &str = " without ";
const LABEL_WITH: &str = " with ";

/// The algorithm a [`Algorithm::label`] names.
pub fn resolve(label: &str) -> Result<&'static Algorithm, String> {
    let (rest, values) = label.split_once(LABEL_WITH).unwrap_or((label, ""));
    let (name, dropped) = rest.split_once(LABEL_WITHOUT).unwrap_or((rest, ""));
    let chosen = algorithm(name).ok_or_else(|| format!("unknown algorithm `{name}`"))?;
    let without: Vec<String> = dropped
        .split('+')
        .filter(|n| !n.is_empty())
        .map(String::from)
        .collect();
    let given = values
        .split(',')
        .filter(|v| !v.is_empty())
        .map(parse_param)
        .collect::<Result<Vec<_>, _>>()?;
    chosen.without(&without)?.with_params(&given)
}

/// `key=value`, as `--param` and a label write a tunable.
pub fn parse_param(text: &str) -> Result<(String, f64), String> {
    let (key, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}` is not key=value (for example alpha=1.5)"))?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{text}`: the value `{value}` is not a number"))?;
    Ok((key.trim().to_owned(), value))
}

/// The names, for `--help` and error messages.
pub fn algorithm_names() -> Vec<&'static str> {
    algorithms().iter().map(|a| a.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    static OWN: Algorithm = Algorithm::simple(
        "own-test-controller",
        "a user's controller",
        crate::baselines::Idle::boxed,
    );

    #[test]
    fn a_registered_algorithm_is_found_like_a_built_in_one_and_names_stay_unique() {
        register(&OWN).expect("a new name");
        assert_eq!(
            algorithm("own-test-controller").map(|a| a.summary),
            Some("a user's controller")
        );
        assert!(algorithm_names().contains(&"own-test-controller"));
        assert!(resolve("own-test-controller").is_ok());
        let again = register(&OWN).expect_err("taken");
        assert!(again.contains("exists already"), "{again}");
        static CLASH: Algorithm =
            Algorithm::simple("paper", "a clash", crate::baselines::Idle::boxed);
        assert!(register(&CLASH).is_err());
        assert_eq!(algorithm("paper").map(|a| a.builds_grid), Some(true));
    }

    #[test]
    fn names_are_unique_and_found() {
        let names = algorithm_names();
        for name in &names {
            assert_eq!(algorithm(name).map(|a| a.name), Some(*name));
            assert_eq!(names.iter().filter(|n| *n == name).count(), 1);
        }
        assert!(algorithm("no-such-algorithm").is_none());
    }

    #[test]
    fn without_keeps_known_pieces_and_refuses_the_rest() {
        let trisearch = algorithm("trisearch").expect("registered");
        let dropped = trisearch
            .without(&["intents".into(), "peeling".into(), "intents".into()])
            .expect("known pieces");
        assert_eq!(dropped.without, ["intents", "peeling"]);
        assert_eq!(dropped.label(), "trisearch without intents+peeling");
        let again = resolve(&dropped.label()).expect("a label reads back");
        assert_eq!((again.name, again.without), ("trisearch", dropped.without));
        assert!(resolve("trisearch without nope").is_err());
        let error = trisearch
            .without(&["nope".into()])
            .expect_err("unknown piece");
        assert!(
            error.contains("`nope`") && error.contains("raster-planning"),
            "{error}"
        );
        let paper = algorithm("paper").expect("registered");
        let error = paper.without(&["intents".into()]).expect_err("no pieces");
        assert!(error.contains("works with `trisearch` only"), "{error}");
        assert_eq!(
            paper.without(&[]).map(|a| a.label()),
            Ok("paper".to_owned())
        );
    }
}
