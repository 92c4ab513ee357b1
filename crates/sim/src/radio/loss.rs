//! Random loss models of a link: independent (Bernoulli) loss and Gilbert–Elliott burst
//! loss. Each directed link (sender, receiver) has its own Gilbert–Elliott chain.
//!
//! The chain moves one step per tick. Stepping every link every tick would cost O(N²) per
//! tick for a thousand robots, so a link's state is advanced lazily, when a packet uses it,
//! by drawing from the exact n-step transition probability of the two-state chain:
//! with p = P(good→bad), q = P(bad→good), π_bad = p/(p+q) and λ = 1 − p − q,
//! P(bad after n | bad) = π_bad + (1 − π_bad)·λⁿ and P(bad after n | good) = π_bad·(1 − λⁿ).
//! The draws happen in a deterministic order (sender id, then receiver id), so the same
//! seed gives the same losses.

use std::collections::HashMap;

use rand::RngExt;
use rand_pcg::Pcg64;
use trisearch_control::RobotId;
use trisearch_world::spec::LossSpec;

/// The state of every link's loss process.
#[derive(Debug, Clone)]
pub enum LossModel {
    None,
    Bernoulli {
        probability: f64,
    },
    GilbertElliott {
        p_good_to_bad: f64,
        p_bad_to_good: f64,
        loss_good: f64,
        loss_bad: f64,
        /// Per directed link: (is bad, tick the state refers to). Lookups only; never
        /// iterated, so the map's order cannot leak into results.
        links: HashMap<(RobotId, RobotId), (bool, u64)>,
    },
}

impl LossModel {
    pub fn from_spec(spec: Option<&LossSpec>) -> LossModel {
        match spec {
            None => LossModel::None,
            Some(LossSpec::Bernoulli { probability }) => LossModel::Bernoulli {
                probability: *probability,
            },
            Some(LossSpec::GilbertElliott {
                p_good_to_bad,
                p_bad_to_good,
                loss_good,
                loss_bad,
            }) => LossModel::GilbertElliott {
                p_good_to_bad: *p_good_to_bad,
                p_bad_to_good: *p_bad_to_good,
                loss_good: *loss_good,
                loss_bad: *loss_bad,
                links: HashMap::new(),
            },
        }
    }

    /// Whether a packet on the link from `sender` to `receiver` at `tick` is lost.
    pub fn is_lost(
        &mut self,
        sender: RobotId,
        receiver: RobotId,
        tick: u64,
        rng: &mut Pcg64,
    ) -> bool {
        match self {
            LossModel::None => false,
            LossModel::Bernoulli { probability } => rng.random::<f64>() < *probability,
            LossModel::GilbertElliott {
                p_good_to_bad,
                p_bad_to_good,
                loss_good,
                loss_bad,
                links,
            } => {
                let stationary_bad = stationary_bad(*p_good_to_bad, *p_bad_to_good);
                let lambda = 1.0 - *p_good_to_bad - *p_bad_to_good;
                let entry = links.entry((sender, receiver)).or_insert_with(|| {
                    // A link first used starts in the stationary distribution.
                    (rng.random::<f64>() < stationary_bad, tick)
                });
                let steps = tick.saturating_sub(entry.1);
                if steps > 0 {
                    let decay = lambda.powf(steps as f64);
                    let p_bad = if entry.0 {
                        stationary_bad + (1.0 - stationary_bad) * decay
                    } else {
                        stationary_bad * (1.0 - decay)
                    };
                    *entry = (rng.random::<f64>() < p_bad, tick);
                }
                let loss = if entry.0 { *loss_bad } else { *loss_good };
                rng.random::<f64>() < loss
            }
        }
    }
}

/// Long-run fraction of ticks a Gilbert–Elliott link spends in the bad state.
pub fn stationary_bad(p_good_to_bad: f64, p_bad_to_good: f64) -> f64 {
    let total = p_good_to_bad + p_bad_to_good;
    if total <= 0.0 {
        0.0
    } else {
        p_good_to_bad / total
    }
}

/// Long-run loss rate of a link under a loss model.
pub fn expected_loss_rate(spec: &LossSpec) -> f64 {
    match spec {
        LossSpec::Bernoulli { probability } => *probability,
        LossSpec::GilbertElliott {
            p_good_to_bad,
            p_bad_to_good,
            loss_good,
            loss_bad,
        } => {
            let bad = stationary_bad(*p_good_to_bad, *p_bad_to_good);
            bad * loss_bad + (1.0 - bad) * loss_good
        }
    }
}
