//! The radio medium behaves as configured: range, line of sight, loss models, partitions,
//! blackouts, latency, bandwidth, queues, corruption and duplication.

use rand::SeedableRng;
use rand_pcg::Pcg64;
use trisearch_control::{Outgoing, Received, RobotId};
use trisearch_sim::radio::{LineOfSight, Medium, OpenSpace, frame};
use trisearch_world::Point;
use trisearch_world::spec::{
    LatencySpec, LossSpec, PartitionSpec, PathLossSpec, RadioSpec, TimeWindowSpec,
};

const TICK_S: f64 = 0.1;
const SEEDS: [u64; 4] = [1, 2, 3, 99];

fn medium(spec: &RadioSpec, range_m: f64, robots: usize, seed: u64) -> Medium {
    Medium::new(spec, range_m, TICK_S, robots, Pcg64::seed_from_u64(seed))
}

fn packet(bytes: &[u8]) -> Vec<Outgoing> {
    vec![Outgoing {
        payload: bytes.to_vec(),
    }]
}

/// Runs one tick: `sender` broadcasts `payload`, the medium transmits and delivers at the
/// next tick; returns each robot's inbox.
fn exchange(
    medium: &mut Medium,
    tick: u64,
    positions: &[Point],
    sender: RobotId,
    payload: &[u8],
    line_of_sight: &dyn LineOfSight,
) -> Vec<Vec<Received>> {
    medium.send(sender, packet(payload));
    let listening = vec![true; positions.len()];
    medium.transmit(tick, positions, &listening, line_of_sight);
    let mut inboxes = vec![Vec::new(); positions.len()];
    medium.deliver(tick + 1, &mut inboxes);
    inboxes
}

#[test]
fn packets_reach_exactly_the_robots_within_range() {
    let range_m = 10.0;
    let eps = 1e-6;
    let positions = vec![
        Point::new(0.0, 0.0),
        Point::new(range_m - eps, 0.0),
        Point::new(range_m + eps, 0.0),
        Point::new(0.0, -(range_m - eps)),
        Point::new(7.0, 7.2),
        Point::new(-3.0, 4.0),
    ];
    let mut medium = medium(&RadioSpec::default(), range_m, positions.len(), 1);
    let inboxes = exchange(&mut medium, 0, &positions, 0, b"hi", &OpenSpace);
    let reached: Vec<usize> = (0..positions.len())
        .filter(|&i| !inboxes[i].is_empty())
        .collect();
    assert_eq!(reached, vec![1, 3, 5], "inboxes: {inboxes:?}");
    assert_eq!(inboxes[1][0].from, 0);
    assert_eq!(inboxes[1][0].payload, b"hi");
    let total = medium.stats().total();
    assert_eq!(total.sent_packets, 1);
    assert_eq!(total.delivered_packets, 3);
    assert_eq!(total.sent_bytes, (frame::FRAME_OVERHEAD_BYTES + 2) as u64);
}

/// A wall along x = 5 between y = -100 and y = 100.
struct WallAtFive;

impl LineOfSight for WallAtFive {
    fn blocked(&self, from: Point, to: Point) -> bool {
        (from.x - 5.0) * (to.x - 5.0) < 0.0
    }
}

#[test]
fn nothing_passes_a_wall_when_line_of_sight_is_on() {
    let positions = vec![
        Point::new(4.0, 0.0),
        Point::new(6.0, 0.0),
        Point::new(3.0, 1.0),
    ];
    let spec = RadioSpec {
        line_of_sight: true,
        ..RadioSpec::default()
    };
    let mut radio = medium(&spec, 10.0, 3, 1);
    let inboxes = exchange(&mut radio, 0, &positions, 0, b"x", &WallAtFive);
    assert!(inboxes[1].is_empty(), "packet went through the wall");
    assert_eq!(inboxes[2].len(), 1, "same side still hears");
    assert_eq!(radio.stats().per_robot[1].dropped.line_of_sight, 1);

    // The same geometry without the option delivers through the wall.
    let mut open = medium(&RadioSpec::default(), 10.0, 3, 1);
    let inboxes = exchange(&mut open, 0, &positions, 0, b"x", &WallAtFive);
    assert_eq!(inboxes[1].len(), 1);
}

/// Sends `count` packets from robot 0 to robot 1 (one per tick, 1 m apart) and returns
/// which ones arrived.
fn arrivals(spec: &RadioSpec, seed: u64, count: u64) -> Vec<bool> {
    let positions = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
    let mut radio = medium(spec, 10.0, 2, seed);
    (0..count)
        .map(|tick| !exchange(&mut radio, tick, &positions, 0, b"p", &OpenSpace)[1].is_empty())
        .collect()
}

fn within_binomial_tolerance(observed: f64, p: f64, n: f64) -> bool {
    // Five standard deviations: a false alarm is practically impossible.
    (observed - p).abs() <= 5.0 * (p * (1.0 - p) / n).sqrt() + 1e-9
}

#[test]
fn bernoulli_loss_rate_matches_its_probability() {
    for seed in SEEDS {
        for p in [0.1, 0.3, 0.7] {
            let spec = RadioSpec {
                loss: Some(LossSpec::Bernoulli { probability: p }),
                ..RadioSpec::default()
            };
            let n = 20_000;
            let lost = arrivals(&spec, seed, n).iter().filter(|ok| !**ok).count();
            let rate = lost as f64 / n as f64;
            assert!(
                within_binomial_tolerance(rate, p, n as f64),
                "seed {seed}: p = {p}, measured {rate}"
            );
        }
    }
}

#[test]
fn gilbert_elliott_matches_steady_state_and_burst_length() {
    let (p_gb, p_bg) = (0.05, 0.25);
    for seed in SEEDS {
        let spec = RadioSpec {
            loss: Some(LossSpec::GilbertElliott {
                p_good_to_bad: p_gb,
                p_bad_to_good: p_bg,
                loss_good: 0.0,
                loss_bad: 1.0,
            }),
            ..RadioSpec::default()
        };
        let n = 40_000;
        let got = arrivals(&spec, seed, n);
        let lost = got.iter().filter(|ok| !**ok).count() as f64;
        let expected = p_gb / (p_gb + p_bg);
        // Losses are correlated, so allow a wider band than the binomial one.
        assert!(
            (lost / n as f64 - expected).abs() < 0.03,
            "seed {seed}: loss rate {} vs steady state {expected}",
            lost / n as f64
        );
        let mut bursts = Vec::new();
        let mut run = 0u32;
        for ok in &got {
            if *ok {
                if run > 0 {
                    bursts.push(run);
                }
                run = 0;
            } else {
                run += 1;
            }
        }
        let mean = f64::from(bursts.iter().sum::<u32>()) / bursts.len() as f64;
        assert!(
            (mean - 1.0 / p_bg).abs() < 0.4,
            "seed {seed}: mean burst {mean} ticks, expected {}",
            1.0 / p_bg
        );
    }
}

#[test]
fn partitions_block_and_then_heal_at_the_given_times() {
    let spec = RadioSpec {
        partitions: vec![PartitionSpec {
            start_s: 1.0,
            end_s: 2.0,
            groups: vec![vec![0], vec![1]],
        }],
        ..RadioSpec::default()
    };
    let got = arrivals(&spec, 1, 30);
    for (tick, ok) in got.iter().enumerate() {
        let t_s = tick as f64 * TICK_S;
        let partitioned = (1.0..2.0).contains(&(t_s + 1e-9)) && t_s + 1e-9 < 2.0;
        assert_eq!(*ok, !partitioned, "tick {tick} (t = {t_s} s)");
    }
}

#[test]
fn blackouts_deliver_nothing() {
    let spec = RadioSpec {
        blackouts: vec![TimeWindowSpec {
            start_s: 0.5,
            end_s: 1.5,
        }],
        ..RadioSpec::default()
    };
    let got = arrivals(&spec, 1, 25);
    for (tick, ok) in got.iter().enumerate() {
        let in_window = (5..15).contains(&tick);
        assert_eq!(*ok, !in_window, "tick {tick}");
    }
}

#[test]
fn path_loss_fades_links_near_the_edge() {
    let spec = RadioSpec {
        path_loss: Some(PathLossSpec {
            tx_power_dbm: -40.0,
            exponent: 3.0,
            threshold_dbm: -67.0,
            shadowing_std_db: 4.0,
        }),
        ..RadioSpec::default()
    };
    // Median range: 10^((-40 + 67) / 30) ≈ 7.9 m.
    let rate_at = |distance_m: f64| {
        let positions = vec![Point::new(0.0, 0.0), Point::new(distance_m, 0.0)];
        let mut radio = medium(&spec, 10.0, 2, 5);
        let n = 2000;
        let ok = (0..n)
            .filter(|&t| !exchange(&mut radio, t, &positions, 0, b"p", &OpenSpace)[1].is_empty())
            .count();
        ok as f64 / n as f64
    };
    let (near, middle, far) = (rate_at(2.0), rate_at(7.9), rate_at(9.9));
    assert!(near > 0.99, "near link delivers {near}");
    assert!(
        (middle - 0.5).abs() < 0.1,
        "median-range link delivers {middle}"
    );
    assert!(
        far < middle,
        "edge link ({far}) fades below the middle ({middle})"
    );
}

#[test]
fn latency_delays_delivery_by_whole_ticks() {
    for (min, max) in [(1, 1), (3, 3), (2, 5)] {
        let spec = RadioSpec {
            latency: Some(LatencySpec {
                min_ticks: min,
                max_ticks: Some(max),
            }),
            ..RadioSpec::default()
        };
        let positions = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        let mut radio = medium(&spec, 10.0, 2, 3);
        let listening = [true, true];
        let mut delays = Vec::new();
        for sent in 0..40u64 {
            radio.send(0, packet(&sent.to_le_bytes()));
            radio.transmit(sent * 10, &positions, &listening, &OpenSpace);
            for wait in 1..=10 {
                let mut inboxes = vec![Vec::new(); 2];
                radio.deliver(sent * 10 + wait, &mut inboxes);
                if !inboxes[1].is_empty() {
                    delays.push(wait);
                    break;
                }
            }
        }
        assert_eq!(delays.len(), 40, "every packet arrives ({min}..={max})");
        assert!(
            delays
                .iter()
                .all(|d| (u64::from(min)..=u64::from(max)).contains(d)),
            "delays {delays:?} outside {min}..={max}"
        );
        if max > min {
            assert!(
                delays.iter().any(|d| *d != delays[0]),
                "random latency varies"
            );
        }
    }
}

#[test]
fn bandwidth_caps_bytes_per_tick_and_full_queues_drop() {
    let payload = [7u8; 36]; // 50 bytes on the air with the frame overhead
    let frame_bytes = (payload.len() + frame::FRAME_OVERHEAD_BYTES) as u64;
    let spec = RadioSpec {
        bandwidth_bytes_per_tick: Some(100),
        queue_packets: Some(5),
        ..RadioSpec::default()
    };
    let positions = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
    let mut radio = medium(&spec, 10.0, 2, 1);
    let listening = [true, true];
    // Ten packets at once: five fit the queue, five overflow.
    radio.send(
        0,
        (0..10)
            .map(|_| Outgoing {
                payload: payload.to_vec(),
            })
            .collect(),
    );
    assert_eq!(radio.stats().per_robot[0].dropped.queue_overflow, 5);
    let mut per_tick = Vec::new();
    for tick in 0..5 {
        let before = radio.stats().per_robot[0].sent_bytes;
        radio.transmit(tick, &positions, &listening, &OpenSpace);
        per_tick.push(radio.stats().per_robot[0].sent_bytes - before);
    }
    assert!(
        per_tick.iter().all(|b| *b <= 100),
        "bytes per tick {per_tick:?}"
    );
    assert_eq!(
        per_tick.iter().sum::<u64>(),
        5 * frame_bytes,
        "queued packets all go out"
    );
    let mut inboxes = vec![Vec::new(); 2];
    radio.deliver(10, &mut inboxes);
    assert_eq!(inboxes[1].len(), 5);
}

#[test]
fn corrupted_packets_are_never_delivered_and_duplicates_are_counted() {
    for seed in SEEDS {
        let spec = RadioSpec {
            corrupt_probability: 0.3,
            duplicate_probability: 0.2,
            ..RadioSpec::default()
        };
        let positions = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        let mut radio = medium(&spec, 10.0, 2, seed);
        let mut delivered = 0u64;
        for tick in 0..2000u64 {
            let payload = tick.to_le_bytes();
            for received in &exchange(&mut radio, tick, &positions, 0, &payload, &OpenSpace)[1] {
                assert_eq!(received.payload, payload, "seed {seed}: garbage delivered");
                assert_eq!(received.from, 0);
                delivered += 1;
            }
        }
        let stats = radio.stats().per_robot[1];
        assert!(stats.dropped.corrupted > 400, "seed {seed}: {stats:?}");
        assert!(stats.duplicates > 200, "seed {seed}: {stats:?}");
        assert_eq!(stats.delivered_packets, delivered);
        // Every copy is either delivered or dropped as corrupted.
        assert_eq!(
            delivered + stats.dropped.corrupted,
            2000 + stats.duplicates,
            "seed {seed}"
        );
    }
}

#[test]
fn reordering_delivers_later_packets_first_sometimes() {
    let spec = RadioSpec {
        reorder_probability: 0.3,
        ..RadioSpec::default()
    };
    let positions = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
    let mut radio = medium(&spec, 10.0, 2, 4);
    let listening = [true, true];
    let mut order = Vec::new();
    for tick in 0..200u64 {
        radio.send(0, packet(&tick.to_le_bytes()));
        radio.transmit(tick, &positions, &listening, &OpenSpace);
        let mut inboxes = vec![Vec::new(); 2];
        radio.deliver(tick + 1, &mut inboxes);
        for r in &inboxes[1] {
            order.push(u64::from_le_bytes(
                r.payload[..8].try_into().expect("8 bytes"),
            ));
        }
    }
    assert!(order.windows(2).any(|w| w[0] > w[1]), "never reordered");
    let mut sorted = order.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert!(sorted.len() >= 199, "packets lost by reordering");
}

#[test]
fn same_seed_same_deliveries() {
    let spec = RadioSpec {
        loss: Some(LossSpec::Bernoulli { probability: 0.4 }),
        duplicate_probability: 0.1,
        reorder_probability: 0.1,
        ..RadioSpec::default()
    };
    assert_eq!(arrivals(&spec, 8, 500), arrivals(&spec, 8, 500));
    assert_ne!(arrivals(&spec, 8, 500), arrivals(&spec, 9, 500));
}

/// The components the medium reports: what a packet could cross, hop by hop.
#[test]
fn components_join_robots_in_range_over_relays_and_nothing_else() {
    // 0 - 1 - 2 in a chain of 8 m hops (0 and 2 are 16 m apart), 3 alone 30 m out, 4 next
    // to 0 but crashed or mute (it passes nothing on), 5 beyond the wall at x = 5 from 6.
    let positions = vec![
        Point::new(-4.0, 0.0),
        Point::new(4.0, 0.0),
        Point::new(12.0, 0.0),
        Point::new(40.0, 0.0),
        Point::new(-4.0, 1.0),
        Point::new(4.0, -20.0),
        Point::new(6.0, -20.0),
    ];
    let mut listening = vec![true; positions.len()];
    listening[4] = false;
    let mut spec = RadioSpec::default();
    let labels = |spec: &RadioSpec, tick: u64| {
        medium(spec, 10.0, positions.len(), 1).components(tick, &positions, &listening, &WallAtFive)
    };
    assert_eq!(labels(&spec, 0), vec![0, 0, 0, 3, 4, 5, 5]);
    spec.line_of_sight = true;
    // The wall parts 5 from 6, and the chain between 1 and 2.
    assert_eq!(labels(&spec, 0), vec![0, 0, 2, 3, 4, 5, 6]);
    spec.line_of_sight = false;
    spec.partitions.push(PartitionSpec {
        start_s: 1.0,
        end_s: 2.0,
        groups: vec![vec![0], vec![1, 2]],
    });
    assert_eq!(labels(&spec, 15), vec![0, 1, 1, 3, 4, 5, 5], "partitioned");
    assert_eq!(labels(&spec, 20), vec![0, 0, 0, 3, 4, 5, 5], "healed");
    spec.blackouts.push(TimeWindowSpec {
        start_s: 3.0,
        end_s: 4.0,
    });
    assert_eq!(labels(&spec, 30), vec![0, 1, 2, 3, 4, 5, 6], "blackout");
    spec.loss = Some(LossSpec::Bernoulli { probability: 0.97 });
    assert_eq!(
        labels(&spec, 0),
        vec![0, 0, 0, 3, 4, 5, 5],
        "lossy, not cut"
    );
    spec.loss = Some(LossSpec::Bernoulli { probability: 1.0 });
    assert_eq!(labels(&spec, 0), vec![0, 1, 2, 3, 4, 5, 6], "radio cut");
    spec.loss = None;
    spec.bandwidth_bytes_per_tick = Some(0);
    assert_eq!(labels(&spec, 0), vec![0, 1, 2, 3, 4, 5, 6], "no bandwidth");
    spec.bandwidth_bytes_per_tick = None;
    spec.queue_packets = Some(0);
    assert_eq!(labels(&spec, 0), vec![0, 1, 2, 3, 4, 5, 6], "no queue");
}
