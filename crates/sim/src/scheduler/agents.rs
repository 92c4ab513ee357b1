//! Robot threads: every robot's controller lives on its own OS thread for the whole run.
//!
//! Each tick the scheduler leaves every live robot its (Observation, inbox) in that robot's
//! mailbox, then wakes the first robot of each of k wake chains (k = the number of cores).
//! A robot thread runs its controller, wakes the robot k places after it in the tick's
//! list, replies and parks again. So about k robot threads are runnable at any time:
//! waking all of them from the scheduler (measured: 15-30 µs per robot and tick at 10 000
//! threads) or through a wake tree (more runnable threads than cores, so each is
//! preempted and switched back to once more) fills the run queue with thousands of
//! threads, and every switch gets dearer. Each robot writes its reply into its own mailbox
//! and counts down a shared atomic counter; only the last one wakes the scheduler. Replies
//! are read back in robot-id order, so nothing downstream depends on which thread answered
//! first or who woke whom. A controller that panics is contained: its thread reports the
//! panic message and ends, and the robot is marked failed; the others go on (a failed
//! robot is in no chain again).
//!
//! Waking is `Thread::unpark` on a generation counter: a robot thread waits until its
//! mailbox's generation moves, so a wake-up that comes before the thread parks is not lost.
//! How it waits, a short spin first or parking at once, depends on the team's size
//! ([`Waiting`]).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU32, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::{JoinHandle, Thread};
use std::time::Duration;

use trisearch_control::{
    Controller, ControllerContext, ControllerEvent, ControllerFactory, Observation, Received,
    Reply, RobotId, Telemetry,
};

use crate::SimError;
use crate::scheduler::controller_clock::{ControllerTime, Sampler, thread_cpu_time};
use crate::scheduler::waiting::Waiting;

/// Stack of each robot thread. Controllers keep their maps on the heap (the search
/// controller's planning is iterative: Dijkstra over a bucket queue, no recursion), so a
/// small stack lets ten thousand robots run in little memory: only the pages a thread
/// touches become resident.
pub const ROBOT_STACK_BYTES: usize = 256 * 1024;

/// Wake chains when the machine's core count cannot be read.
pub const DEFAULT_WAKE_CHAINS: usize = 2;

/// One wake chain per core: as many robot threads run at once as there are cores.
pub fn wake_chains_per_core() -> usize {
    std::thread::available_parallelism().map_or(DEFAULT_WAKE_CHAINS, |n| n.get())
}

/// How the threads are started.
#[derive(Debug, Clone, Copy)]
pub struct AgentOptions {
    /// Each robot thread sleeps a random time up to this before replying, to shake the
    /// thread timing in determinism tests. 0 in real runs.
    pub timing_jitter_us: u32,
    /// How many wake chains run at once; 0: the scheduler wakes every robot itself, one
    /// by one (for comparison in `trisearch bench`).
    pub wake_chains: usize,
    /// How the threads wait for their turn; None: [`Waiting::for_team`] with the team's
    /// size, the machine's cores and `runs_at_once`.
    pub waiting: Option<Waiting>,
    /// How many runs share the machine's cores (a sweep's `--jobs`).
    pub runs_at_once: usize,
    /// Whether each robot thread measures the CPU time its controller spends
    /// ([`AgentPool::controller_time`]; `trisearch bench` asks for it). Off otherwise:
    /// the thread's CPU clock is a system call that takes the run queue's lock, not a
    /// vDSO read ([`crate::scheduler::controller_clock`]).
    pub measure_controllers: bool,
}

impl Default for AgentOptions {
    fn default() -> Self {
        AgentOptions {
            timing_jitter_us: 0,
            wake_chains: wake_chains_per_core(),
            waiting: None,
            runs_at_once: 1,
            measure_controllers: false,
        }
    }
}

enum Request {
    Step {
        observation: Observation,
        inbox: Vec<Received>,
        /// This robot's position in the tick's wake order.
        position: usize,
    },
    Stop,
}

// One slot per robot, reused every tick: boxing the large variant would only add an
// allocation per robot and tick.
#[allow(clippy::large_enum_variant)]
enum Response {
    /// The reply, the controller's telemetry and events, and the CPU time spent in the
    /// controller if this step was timed.
    Stepped(Reply, Telemetry, Vec<ControllerEvent>, Option<Duration>),
    Panicked(String),
}

/// One robot's side of the handshake.
#[derive(Default)]
struct Mailbox {
    request: Mutex<Option<Request>>,
    reply: Mutex<Option<Response>>,
    /// Moves once per request; the robot thread parks until it does.
    generation: AtomicU64,
    thread: OnceLock<Thread>,
}

/// What the scheduler and every robot thread share.
#[derive(Default)]
struct Shared {
    mailboxes: Vec<Mailbox>,
    /// The robots stepped this tick, in wake order (the first `stepped` entries count).
    /// Written by the scheduler before it posts the requests, whose mailbox locks publish
    /// it to the robot threads.
    order: Vec<AtomicU32>,
    stepped: AtomicUsize,
    chains: usize,
    /// Replies still missing this tick.
    missing: AtomicUsize,
    /// The thread waiting for the replies.
    scheduler: Mutex<Option<Thread>>,
    waiting: Waiting,
}

impl Shared {
    /// Leaves `request` in robot `id`'s mailbox (without waking it).
    fn post(&self, id: usize, request: Request) {
        if let Ok(mut slot) = self.mailboxes[id].request.lock() {
            *slot = Some(request);
        }
    }

    /// Tells robot `id` its mailbox holds a new request.
    fn wake(&self, id: usize) {
        let mailbox = &self.mailboxes[id];
        mailbox.generation.fetch_add(1, Ordering::Release);
        if let Some(thread) = mailbox.thread.get() {
            thread.unpark();
        }
    }

    /// Wakes the robot after `position` in its chain, if there is one. Called before the
    /// reply: a robot with a successor cannot be the tick's last reply, so the order it
    /// reads is still this tick's.
    fn wake_next(&self, position: usize) {
        let next = position + self.chains;
        if next < self.stepped.load(Ordering::Relaxed) {
            self.wake(self.order[next].load(Ordering::Relaxed) as usize);
        }
    }

    /// Robot `id`'s reply; the last reply of the tick wakes the scheduler.
    fn reply(&self, id: usize, response: Response) {
        if let Ok(mut slot) = self.mailboxes[id].reply.lock() {
            *slot = Some(response);
        }
        if self.missing.fetch_sub(1, Ordering::AcqRel) == 1
            && let Ok(scheduler) = self.scheduler.lock()
            && let Some(thread) = scheduler.as_ref()
        {
            thread.unpark();
        }
    }

    /// Waits (the scheduler thread) until every reply of the tick is in.
    fn wait_for_replies(&self) {
        self.waiting
            .until(|| self.missing.load(Ordering::Acquire) == 0);
    }
}

/// What happened to one robot in one tick.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The reply, the telemetry after the step and the events the step logged.
    Stepped(Reply, Telemetry, Vec<ControllerEvent>),
    /// The controller panicked this tick, with its message; it never runs again.
    Panicked(String),
    /// The robot was not stepped (already failed or crashed).
    Skipped,
}

/// The robot threads of one run.
pub struct AgentPool {
    shared: Arc<Shared>,
    handles: Vec<Option<JoinHandle<()>>>,
    running: Vec<bool>,
    /// CPU time spent inside the controllers' `step`, sampled.
    controller_time: ControllerTime,
}

impl std::fmt::Debug for AgentPool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AgentPool")
            .field("robots", &self.handles.len())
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
        let waiting = options.waiting.unwrap_or_else(|| {
            Waiting::for_team(contexts.len(), wake_chains_per_core(), options.runs_at_once)
        });
        let shared = Arc::new(Shared {
            mailboxes: contexts.iter().map(|_| Mailbox::default()).collect(),
            order: contexts.iter().map(|_| AtomicU32::new(0)).collect(),
            chains: options.wake_chains,
            waiting,
            ..Shared::default()
        });
        let mut pool = AgentPool {
            shared: Arc::clone(&shared),
            handles: Vec::with_capacity(contexts.len()),
            running: vec![true; contexts.len()],
            controller_time: ControllerTime::default(),
        };
        for (index, context) in contexts.into_iter().enumerate() {
            let id = context.id;
            let shared = Arc::clone(&shared);
            let handle = std::thread::Builder::new()
                .name(format!("robot-{id}"))
                .stack_size(ROBOT_STACK_BYTES)
                .spawn(move || robot_thread(factory, context, index, &shared, options))
                .map_err(|e| SimError::Thread(format!("cannot start robot {id}'s thread: {e}")))?;
            // On error the pool built so far is dropped, which stops and joins its threads.
            let _ = pool.shared.mailboxes[index]
                .thread
                .set(handle.thread().clone());
            pool.handles.push(Some(handle));
        }
        Ok(pool)
    }

    pub fn len(&self) -> usize {
        self.handles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.handles.is_empty()
    }

    /// Whether a robot's controller still runs.
    pub fn is_running(&self, id: RobotId) -> bool {
        self.running.get(id as usize).copied().unwrap_or(false)
    }

    /// CPU time spent inside the controllers' `step` since the start, summed over every
    /// robot thread, with [`AgentOptions::measure_controllers`] (zero without): one step
    /// in [`SAMPLE_EVERY`](crate::scheduler::controller_clock::SAMPLE_EVERY) timed and
    /// scaled up. For `trisearch bench`, never part of anything simulated.
    pub fn controller_time(&self) -> Duration {
        self.controller_time.estimate()
    }

    /// Stops a robot's controller for good (a crash fault); its thread ends.
    pub fn halt(&mut self, id: RobotId) {
        if let Some(running) = self.running.get_mut(id as usize)
            && *running
        {
            *running = false;
            self.shared.post(id as usize, Request::Stop);
            self.shared.wake(id as usize);
        }
    }

    /// One lockstep tick. `work[id]` is `Some((observation, inbox))` for each robot to step;
    /// returns one outcome per robot, in id order, once every stepped robot has replied.
    pub fn step(
        &mut self,
        work: Vec<Option<(Observation, Vec<Received>)>>,
    ) -> Result<Vec<Outcome>, SimError> {
        let mut outcomes = vec![Outcome::Skipped; self.handles.len()];
        let stepped: Vec<usize> = work
            .iter()
            .enumerate()
            .filter(|(id, item)| item.is_some() && self.is_running(*id as RobotId))
            .map(|(id, _)| id)
            .collect();
        if stepped.is_empty() {
            return Ok(outcomes);
        }
        self.post_requests(work, &stepped)?;
        let first_wakes = match self.shared.chains {
            0 => stepped.len(),
            chains => chains.min(stepped.len()),
        };
        for &id in &stepped[..first_wakes] {
            self.shared.wake(id);
        }
        self.shared.wait_for_replies();
        for id in stepped {
            let response = self.shared.mailboxes[id]
                .reply
                .lock()
                .map_err(|_| SimError::Thread(format!("robot {id}'s reply slot was poisoned")))?
                .take();
            outcomes[id] = match response {
                Some(Response::Stepped(reply, telemetry, events, spent)) => {
                    self.controller_time.add(spent);
                    Outcome::Stepped(reply, telemetry, events)
                }
                Some(Response::Panicked(message)) => {
                    self.running[id] = false;
                    Outcome::Panicked(message)
                }
                None => return Err(SimError::Thread(format!("robot {id} did not reply"))),
            };
        }
        Ok(outcomes)
    }

    /// Leaves each stepped robot its request and its position in the wake order: with k
    /// chains, the robot at position p of `stepped` wakes position p + k.
    fn post_requests(
        &mut self,
        work: Vec<Option<(Observation, Vec<Received>)>>,
        stepped: &[usize],
    ) -> Result<(), SimError> {
        {
            let mut scheduler = self
                .shared
                .scheduler
                .lock()
                .map_err(|_| SimError::Thread("the scheduler's slot was poisoned".into()))?;
            if scheduler.as_ref().map(Thread::id) != Some(std::thread::current().id()) {
                *scheduler = Some(std::thread::current());
            }
        }
        // Armed before the first request goes out, so no early reply can be missed.
        self.shared.missing.store(stepped.len(), Ordering::Release);
        for (slot, &id) in self.shared.order.iter().zip(stepped) {
            slot.store(id as u32, Ordering::Relaxed);
        }
        self.shared.stepped.store(stepped.len(), Ordering::Relaxed);
        let mut work = work;
        for (position, &id) in stepped.iter().enumerate() {
            let Some((observation, inbox)) = work[id].take() else {
                continue;
            };
            let request = Request::Step {
                observation,
                inbox,
                position,
            };
            self.shared.post(id, request);
        }
        Ok(())
    }
}

impl Drop for AgentPool {
    fn drop(&mut self) {
        for (id, handle) in self.handles.iter().enumerate() {
            if handle.is_some() {
                self.shared.post(id, Request::Stop);
                self.shared.wake(id);
            }
        }
        for handle in &mut self.handles {
            if let Some(handle) = handle.take() {
                // A robot thread never panics past catch_unwind; joining only waits.
                let _ = handle.join();
            }
        }
    }
}

/// Sleeps a random time below `max_us` (timing nobody controls, for determinism tests).
fn jitter(state: &mut u64, max_us: u32) {
    // Deliberately not from the run's seed: the point is timing nobody controls.
    *state ^= std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| u64::from(d.subsec_nanos()));
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
    let sleep_us = (*state >> 33) % u64::from(max_us);
    std::thread::sleep(Duration::from_micros(sleep_us));
}

/// Waits until robot `index`'s mailbox holds a request newer than `seen`, and takes it
/// (None: the mailbox was poisoned).
fn next_request(shared: &Shared, index: usize, seen: &mut u64) -> Option<Request> {
    let mailbox = &shared.mailboxes[index];
    let mut request = None;
    shared.waiting.until(|| {
        let generation = mailbox.generation.load(Ordering::Acquire);
        if generation == *seen {
            return false;
        }
        *seen = generation;
        match mailbox.request.lock() {
            Ok(mut slot) => {
                request = slot.take();
                request.is_some()
            }
            Err(_) => true,
        }
    });
    request
}

fn robot_thread(
    factory: ControllerFactory,
    context: ControllerContext,
    index: usize,
    shared: &Shared,
    options: AgentOptions,
) {
    let mut controller: Option<Box<dyn Controller>> = None;
    let mut jitter_state = u64::from(context.id).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut sampler = Sampler::new(context.id);
    let mut seen = 0;
    while let Some(Request::Step {
        observation,
        inbox,
        position,
    }) = next_request(shared, index, &mut seen)
    {
        if options.timing_jitter_us > 0 {
            jitter(&mut jitter_state, options.timing_jitter_us);
        }
        let result = catch_unwind(AssertUnwindSafe(|| {
            let controller = controller.get_or_insert_with(|| factory(&context));
            let timed = options.measure_controllers && sampler.due();
            let started = timed.then(thread_cpu_time);
            let reply = controller.step(&observation, &inbox);
            let telemetry = controller.telemetry();
            let events = controller.drain_events();
            let spent = started.map(|s| thread_cpu_time().saturating_sub(s));
            (reply, telemetry, events, spent)
        }));
        if shared.chains > 0 {
            shared.wake_next(position);
        }
        match result {
            Ok((reply, telemetry, events, spent)) => {
                shared.reply(index, Response::Stepped(reply, telemetry, events, spent));
            }
            Err(payload) => {
                shared.reply(index, Response::Panicked(panic_message(&*payload)));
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
