//! Robot threads: every robot's controller lives on its own OS thread for the whole run.
//!
//! Each tick the scheduler sends every live robot its (Observation, inbox) over that robot's
//! channel and waits until every one has replied (Command, outbox) on a shared reply
//! channel; replies are put back in robot-id order, so nothing downstream depends on which
//! thread answered first. A controller that panics is contained: its thread reports the
//! panic message and ends, and the robot is marked failed; the others go on.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam_channel::{Receiver, Sender, bounded, unbounded};
use trisearch_control::{
    Controller, ControllerContext, ControllerFactory, Observation, Received, Reply, RobotId,
    Telemetry,
};

use crate::SimError;

/// Stack of each robot thread. Controllers keep their maps on the heap, so a small stack
/// lets a thousand robots run in little memory.
pub const ROBOT_STACK_BYTES: usize = 256 * 1024;

/// How the threads are started.
#[derive(Debug, Clone, Copy, Default)]
pub struct AgentOptions {
    /// Each robot thread sleeps a random time up to this before replying, to shake the
    /// thread timing in determinism tests. 0 in real runs.
    pub timing_jitter_us: u32,
}

enum Request {
    Step {
        observation: Observation,
        inbox: Vec<Received>,
    },
    Stop,
}

enum Response {
    Stepped(Reply, Telemetry),
    Panicked(String),
}

struct Worker {
    requests: Sender<Request>,
    handle: Option<JoinHandle<()>>,
}

/// What happened to one robot in one tick.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Stepped(Reply, Telemetry),
    /// The controller panicked this tick, with its message; it never runs again.
    Panicked(String),
    /// The robot was not stepped (already failed or crashed).
    Skipped,
}

/// The robot threads of one run.
pub struct AgentPool {
    workers: Vec<Worker>,
    responses: Receiver<(RobotId, Response)>,
    running: Vec<bool>,
}

impl std::fmt::Debug for AgentPool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AgentPool")
            .field("robots", &self.workers.len())
            .field("running", &self.running.iter().filter(|r| **r).count())
            .finish()
    }
}

impl AgentPool {
    /// Starts one thread per context; each builds its own controller with `factory`, so
    /// the controller's state never leaves its thread.
    pub fn spawn(
        factory: ControllerFactory,
        contexts: Vec<ControllerContext>,
        options: AgentOptions,
    ) -> Result<AgentPool, SimError> {
        let (response_tx, responses) = unbounded();
        let mut pool = AgentPool {
            workers: Vec::with_capacity(contexts.len()),
            responses,
            running: vec![true; contexts.len()],
        };
        for context in contexts {
            let (requests, request_rx) = bounded(1);
            let response_tx = response_tx.clone();
            let id = context.id;
            let handle = std::thread::Builder::new()
                .name(format!("robot-{id}"))
                .stack_size(ROBOT_STACK_BYTES)
                .spawn(move || robot_thread(factory, context, request_rx, response_tx, options))
                .map_err(|e| SimError::Thread(format!("cannot start robot {id}'s thread: {e}")))?;
            // On error the pool built so far is dropped, which stops and joins its threads.
            pool.workers.push(Worker {
                requests,
                handle: Some(handle),
            });
        }
        Ok(pool)
    }

    pub fn len(&self) -> usize {
        self.workers.len()
    }

    pub fn is_empty(&self) -> bool {
        self.workers.is_empty()
    }

    /// Whether a robot's controller still runs.
    pub fn is_running(&self, id: RobotId) -> bool {
        self.running.get(id as usize).copied().unwrap_or(false)
    }

    /// Stops a robot's controller for good (a crash fault); its thread ends.
    pub fn halt(&mut self, id: RobotId) {
        if let Some(running) = self.running.get_mut(id as usize)
            && *running
        {
            *running = false;
            let _ = self.workers[id as usize].requests.send(Request::Stop);
        }
    }

    /// One lockstep tick. `work[id]` is `Some((observation, inbox))` for each robot to step;
    /// returns one outcome per robot, in id order, once every stepped robot has replied.
    pub fn step(
        &mut self,
        work: Vec<Option<(Observation, Vec<Received>)>>,
    ) -> Result<Vec<Outcome>, SimError> {
        let mut outcomes = vec![Outcome::Skipped; self.workers.len()];
        let mut waiting = 0usize;
        for (id, item) in work.into_iter().enumerate() {
            let Some((observation, inbox)) = item else {
                continue;
            };
            if !self.running.get(id).copied().unwrap_or(false) {
                continue;
            }
            let request = Request::Step { observation, inbox };
            if self.workers[id].requests.send(request).is_err() {
                return Err(SimError::Thread(format!("robot {id}'s thread is gone")));
            }
            waiting += 1;
        }
        for _ in 0..waiting {
            let (id, response) = self
                .responses
                .recv()
                .map_err(|_| SimError::Thread("every robot thread is gone".into()))?;
            let index = id as usize;
            outcomes[index] = match response {
                Response::Stepped(reply, telemetry) => Outcome::Stepped(reply, telemetry),
                Response::Panicked(message) => {
                    self.running[index] = false;
                    Outcome::Panicked(message)
                }
            };
        }
        Ok(outcomes)
    }
}

impl Drop for AgentPool {
    fn drop(&mut self) {
        for worker in &self.workers {
            let _ = worker.requests.send(Request::Stop);
        }
        for worker in &mut self.workers {
            if let Some(handle) = worker.handle.take() {
                // A robot thread never panics past catch_unwind; joining only waits.
                let _ = handle.join();
            }
        }
    }
}

fn robot_thread(
    factory: ControllerFactory,
    context: ControllerContext,
    requests: Receiver<Request>,
    responses: Sender<(RobotId, Response)>,
    options: AgentOptions,
) {
    let id = context.id;
    let mut controller: Option<Box<dyn Controller>> = None;
    let mut jitter_state = u64::from(id).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    while let Ok(Request::Step { observation, inbox }) = requests.recv() {
        if options.timing_jitter_us > 0 {
            // Deliberately not from the run's seed: the point is timing nobody controls.
            jitter_state ^= std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| u64::from(d.subsec_nanos()));
            jitter_state = jitter_state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1);
            let sleep_us = (jitter_state >> 33) % u64::from(options.timing_jitter_us);
            std::thread::sleep(Duration::from_micros(sleep_us));
        }
        let result = catch_unwind(AssertUnwindSafe(|| {
            let controller = controller.get_or_insert_with(|| factory(&context));
            let reply = controller.step(&observation, &inbox);
            (reply, controller.telemetry())
        }));
        match result {
            Ok((reply, telemetry)) => {
                if responses
                    .send((id, Response::Stepped(reply, telemetry)))
                    .is_err()
                {
                    return;
                }
            }
            Err(payload) => {
                let _ = responses.send((id, Response::Panicked(panic_message(&*payload))));
                return;
            }
        }
    }
}

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_string()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "controller panicked with a non-text payload".to_string()
    }
}
