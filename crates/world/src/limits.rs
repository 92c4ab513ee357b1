//! Limits on every number of a world file whose cost (memory, time) grows with it, and on
//! the sizes of its lists. A world beyond a limit is refused at validation with the
//! limit's value, so that no world that validates can make a run abort, hang or overflow.
//! docs/world-format.md ("Limits") lists them; keep the two in step.

pub use crate::placement::MAX_ROBOTS;

/// Largest world file read, bytes (the largest shipped world is 19 KB).
pub const MAX_FILE_BYTES: usize = 1 << 20;
/// Most vertices of one polygon (the region or an obstacle): simplicity is checked
/// pairwise, so this bounds validation time.
pub const MAX_POLYGON_VERTICES: usize = 4096;
/// Most vertices of the region and every obstacle polygon together (clearance queries are
/// linear in them and run thousands of times per tick).
pub const MAX_TOTAL_VERTICES: usize = 8192;
/// Most obstacles.
pub const MAX_OBSTACLES: usize = 1000;
/// Most targets.
pub const MAX_TARGETS: usize = 1000;
/// Most entries of each list of the `radio` and `faults` sections.
pub const MAX_LIST_ENTRIES: usize = 1000;
/// Most sonar rays per beam (16 beams per robot per tick are cast).
pub const MAX_RAYS_PER_BEAM: u32 = 64;
/// Smallest and largest robot radius, metres.
pub const MIN_ROBOT_RADIUS_M: f64 = 0.02;
pub const MAX_ROBOT_RADIUS_M: f64 = 5.0;
/// Thinnest and thickest `wall` / `walls` obstacle, metres: thinner is a sheet, not a wall
/// (and every piece keeps an area of at least its square); a thicker one is a block, to be
/// drawn as a polygon.
pub const MIN_WALL_THICKNESS_M: f64 = 0.01;
pub const MAX_WALL_THICKNESS_M: f64 = 100.0;
/// Longest sonar range, metres.
pub const MAX_SONAR_RANGE_M: f64 = 100.0;
/// Largest communication and sensing range, metres (the largest region fits in it).
pub const MAX_RANGE_M: f64 = 1e6;
/// Largest noise standard deviation of a sensor, metres or degrees.
pub const MAX_NOISE_STD: f64 = 100.0;
/// Most grid vertices (free area over the area of a grid cell): a robot's map and the
/// ground truth grow with them.
pub const MAX_GRID_VERTICES: u64 = 100_000;
/// Shortest time limit, seconds: one control tick.
pub const MIN_TIME_LIMIT_S: f64 = 0.1;
/// Longest time limit, seconds (a day).
pub const MAX_TIME_LIMIT_S: f64 = 86_400.0;
/// Most robots times the time limit, robot-seconds: the recorded trajectory grows with it
/// (1000 robots for an hour).
pub const MAX_ROBOT_SECONDS: f64 = 3.6e6;
/// Fastest maximum speed, m/s.
pub const MAX_SPEED_M_S: f64 = 10.0;
/// Largest odometry-noise fault factor.
pub const MAX_ODOMETRY_FACTOR: f64 = 1000.0;
/// Longest radio latency, ticks (packets in flight are kept that long).
pub const MAX_LATENCY_TICKS: u32 = 10_000;
/// Largest send queue, packets.
pub const MAX_QUEUE_PACKETS: u32 = 65_536;
