//! Robot threads: a thousand start, run and stop cleanly; a panicking controller is
//! contained; replies come back in robot-id order whatever the thread timing.

use trisearch_control::{
    Command, Controller, ControllerContext, Observation, Outgoing, Received, Reply,
};
use trisearch_sim::scheduler::agents::{AgentOptions, AgentPool, Outcome};

fn context(id: u32) -> ControllerContext {
    ControllerContext::pioneer(id, u64::from(id))
}

/// Counts its ticks and echoes (id, tick, count, inbox size) so the test can check that each
/// reply is the right robot's answer to the right request.
struct Echo {
    id: u32,
    steps: u64,
}

impl Controller for Echo {
    fn step(&mut self, observation: &Observation, inbox: &[Received]) -> Reply {
        self.steps += 1;
        if self.id == 1 && observation.tick == 5 {
            panic!("robot 1 trips over its own wheels");
        }
        let mut payload = Vec::new();
        payload.extend_from_slice(&self.id.to_le_bytes());
        payload.extend_from_slice(&observation.tick.to_le_bytes());
        payload.extend_from_slice(&self.steps.to_le_bytes());
        payload.extend_from_slice(&(inbox.len() as u64).to_le_bytes());
        Reply {
            command: Command {
                linear_m_s: f64::from(self.id),
                angular_rad_s: observation.tick as f64,
            },
            outbox: vec![Outgoing { payload }],
        }
    }
}

fn echo(context: &ControllerContext) -> Box<dyn Controller> {
    Box::new(Echo {
        id: context.id,
        steps: 0,
    })
}

fn work(robots: u32, tick: u64) -> Vec<Option<(Observation, Vec<Received>)>> {
    (0..robots)
        .map(|id| {
            let observation = Observation {
                tick,
                tick_s: 0.1,
                ..Observation::default()
            };
            let inbox = (0..id % 3)
                .map(|k| Received {
                    from: k,
                    payload: vec![1],
                })
                .collect();
            Some((observation, inbox))
        })
        .collect()
}

fn check_echo(outcomes: &[Outcome], tick: u64, skip: Option<u32>) {
    for (id, outcome) in outcomes.iter().enumerate() {
        if Some(id as u32) == skip {
            continue;
        }
        let Outcome::Stepped(reply, _, _) = outcome else {
            panic!("robot {id} at tick {tick}: {outcome:?}");
        };
        assert_eq!(
            reply.command.linear_m_s, id as f64,
            "reply order at tick {tick}"
        );
        assert_eq!(reply.command.angular_rad_s, tick as f64);
        let payload = &reply.outbox[0].payload;
        let steps = u64::from_le_bytes(payload[12..20].try_into().expect("8 bytes"));
        assert_eq!(steps, tick + 1, "robot {id} kept its own state");
        let inbox = u64::from_le_bytes(payload[20..28].try_into().expect("8 bytes"));
        assert_eq!(
            inbox,
            u64::from(id as u32 % 3),
            "robot {id} got its own inbox"
        );
    }
}

#[test]
fn a_thousand_robot_threads_run_100_ticks_and_stop() {
    let robots = 1000;
    let mut pool = AgentPool::spawn(
        |c| {
            // Robot 1's panic belongs to the other test.
            Box::new(Echo {
                id: c.id + 10_000,
                steps: 0,
            })
        },
        (0..robots).map(context).collect(),
        AgentOptions::default(),
    )
    .expect("threads start");
    assert_eq!(pool.len(), 1000);
    for tick in 0..100 {
        let outcomes = pool.step(work(robots, tick)).expect("tick runs");
        assert_eq!(outcomes.len(), 1000);
        for (id, outcome) in outcomes.iter().enumerate() {
            let Outcome::Stepped(reply, _, _) = outcome else {
                panic!("robot {id} at tick {tick}: {outcome:?}");
            };
            assert_eq!(reply.command.linear_m_s, (id + 10_000) as f64);
        }
    }
    drop(pool); // joins every thread; the test would hang here if one did not stop
}

#[test]
fn a_panicking_controller_is_contained() {
    let robots = 4;
    let mut pool = AgentPool::spawn(
        echo,
        (0..robots).map(context).collect(),
        AgentOptions::default(),
    )
    .expect("threads start");
    for tick in 0..5 {
        check_echo(&pool.step(work(robots, tick)).expect("tick"), tick, None);
    }
    let outcomes = pool
        .step(work(robots, 5))
        .expect("tick 5 survives the panic");
    match &outcomes[1] {
        Outcome::Panicked(message) => assert!(message.contains("trips over its own wheels")),
        other => panic!("expected robot 1 to fail, got {other:?}"),
    }
    assert!(!pool.is_running(1));
    check_echo(&outcomes, 5, Some(1));
    for tick in 6..20 {
        let outcomes = pool.step(work(robots, tick)).expect("run goes on");
        assert_eq!(outcomes[1], Outcome::Skipped);
        check_echo(&outcomes, tick, Some(1));
    }
}

#[test]
fn replies_are_in_id_order_under_timing_jitter() {
    let robots = 16;
    let mut pool = AgentPool::spawn(
        |c| {
            Box::new(Echo {
                id: c.id + 100,
                steps: 0,
            })
        },
        (0..robots).map(context).collect(),
        AgentOptions {
            timing_jitter_us: 300,
            ..AgentOptions::default()
        },
    )
    .expect("threads start");
    for tick in 0..30 {
        let outcomes = pool.step(work(robots, tick)).expect("tick");
        for (id, outcome) in outcomes.iter().enumerate() {
            let Outcome::Stepped(reply, _, _) = outcome else {
                panic!("robot {id}: {outcome:?}");
            };
            assert_eq!(reply.command.linear_m_s, (id + 100) as f64);
        }
    }
}

#[test]
fn halted_robots_are_skipped() {
    let mut pool = AgentPool::spawn(
        |c| {
            Box::new(Echo {
                id: c.id + 100,
                steps: 0,
            })
        },
        (0..3).map(context).collect(),
        AgentOptions::default(),
    )
    .expect("threads start");
    pool.halt(2);
    let outcomes = pool.step(work(3, 0)).expect("tick");
    assert!(matches!(outcomes[0], Outcome::Stepped(..)));
    assert_eq!(outcomes[2], Outcome::Skipped);
}

/// Every number of wake chains (0: the scheduler wakes every robot itself; 1: one chain
/// through all robots; more chains than robots) gives every robot its own request and its
/// reply in id order, also once robots have panicked or been halted and the chains run
/// through the robots still running only.
#[test]
fn every_number_of_wake_chains_steps_every_running_robot() {
    let robots = 40;
    for chains in [0, 1, 2, 3, 7, 50] {
        let options = AgentOptions {
            wake_chains: chains,
            ..AgentOptions::default()
        };
        let mut pool = AgentPool::spawn(echo, (0..robots).map(context).collect(), options)
            .expect("threads start");
        for tick in 0..12 {
            if tick == 8 {
                pool.halt(0);
                pool.halt(17);
            }
            let outcomes = pool.step(work(robots, tick)).expect("tick runs");
            for (id, outcome) in outcomes.iter().enumerate() {
                let failed = (id == 1 && tick >= 5) || ((id == 0 || id == 17) && tick >= 8);
                if failed {
                    assert!(
                        !matches!(outcome, Outcome::Stepped(..)),
                        "chains {chains}: robot {id} at tick {tick}: {outcome:?}"
                    );
                    continue;
                }
                let Outcome::Stepped(reply, _, _) = outcome else {
                    panic!("chains {chains}: robot {id} at tick {tick}: {outcome:?}");
                };
                assert_eq!(reply.command.linear_m_s, id as f64, "chains {chains}");
                assert_eq!(reply.command.angular_rad_s, tick as f64, "chains {chains}");
            }
        }
    }
}

/// Burns some CPU in every step, so that its time can be measured.
struct Busy;

impl Controller for Busy {
    fn step(&mut self, observation: &Observation, _inbox: &[Received]) -> Reply {
        let mut x = observation.tick as f64;
        for k in 0..20_000 {
            x = std::hint::black_box(x * 1.000_000_1 + f64::from(k % 7));
        }
        std::hint::black_box(x);
        Reply::default()
    }
}

/// The controllers' CPU time is summed only when asked for (`trisearch bench`): reading a
/// thread's CPU clock is a system call, twice a step, that other runs do without.
#[test]
fn controller_time_is_measured_only_when_asked() {
    for measure_controllers in [false, true] {
        let options = AgentOptions {
            measure_controllers,
            ..AgentOptions::default()
        };
        let mut pool = AgentPool::spawn(|_| Box::new(Busy), (0..2).map(context).collect(), options)
            .expect("threads start");
        // A step in four is timed: 40 steps leave none untimed only by a fluke the fixed
        // samplers do not make.
        for tick in 0..20 {
            pool.step(work(2, tick)).expect("tick");
        }
        let measured = pool.controller_time();
        assert_eq!(
            measured.is_zero(),
            !measure_controllers,
            "measure_controllers {measure_controllers}: {measured:?}"
        );
    }
}
