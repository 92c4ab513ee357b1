//! Every tuning parameter of the two-stage search, with its default, including the
//! robot's own idea of a free vertex and of having arrived (margin, arrival tolerance). The
//! simulator's ground truth uses none of them (docs/metrics.md).

/// Clearance a vertex needs from walls and obstacles beyond the robot's radius to count as
/// free (the paper's margin, Sect. 4.1, "depends on the size of the robot").
pub const FREE_MARGIN_EXTRA_M: f64 = 0.1;

/// The free-vertex margin for a robot of this radius: a vertex is in the map only if no wall
/// or obstacle is closer than this, and a lattice edge is driven only if its segment keeps
/// this clearance. The ground truth has its own, fixed clearance (docs/metrics.md).
pub fn free_margin_m(radius_m: f64) -> f64 {
    radius_m + FREE_MARGIN_EXTRA_M
}

/// Fraction of the grid side within which a robot counts as standing on a vertex.
pub const ARRIVAL_TOLERANCE_FRACTION: f64 = 0.1;
/// Bounds of the arrival tolerance, metres.
pub const ARRIVAL_TOLERANCE_MIN_M: f64 = 0.1;
pub const ARRIVAL_TOLERANCE_MAX_M: f64 = 0.25;

/// The distance within which a robot counts as having reached a vertex (Sect. 4.1, "closer
/// than a specified distance"). The ground truth has its own visit tolerance.
pub fn arrival_tolerance_m(side_m: f64) -> f64 {
    (ARRIVAL_TOLERANCE_FRACTION * side_m).clamp(ARRIVAL_TOLERANCE_MIN_M, ARRIVAL_TOLERANCE_MAX_M)
}

/// All parameters of one controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    // ---- stage 1 ----
    /// Ticks of a stage-1 round (a rule (1) update) on a link without delay: the base the
    /// round length is paced up from ([`crate::search::rounds`]).
    pub consensus_round_ticks: u64,
    /// Ticks between grid broadcasts in stage 2 (naming gossip, late joiners).
    pub beacon_ticks: u64,
    /// Agreement tolerance of stage 1: origin gap, metres, and angle, radians.
    pub agree_tol_m: f64,
    pub agree_tol_rad: f64,
    /// Consecutive agreeing rounds before a robot ends stage 1.
    pub agree_rounds: u32,
    /// Rounds the stage-1 leader must have been unchanged before a robot ends stage 1
    /// (the lowest id spreads one hop per round: this covers teams this many hops wide).
    pub leader_rounds: u32,
    /// Agreement with the leader's grid as relayed hop by hop, in grid sides and radians.
    pub leader_tol_sides: f64,
    pub leader_tol_rad: f64,
    /// A robot that heard nobody for this long proceeds alone.
    pub alone_timeout_s: f64,
    /// Stage 1 never lasts longer than this (a robot in a flickering team proceeds).
    pub consensus_timeout_s: f64,
    /// Weight floor of the running mean of a neighbour's frame estimate (tracks drift).
    pub frame_filter_min_weight: f64,
    /// Tolerance for "same lattice" when adopting a naming in stage 2.
    pub naming_tol_m: f64,
    pub naming_tol_rad: f64,
    // ---- map making ----
    /// Candidates are the vertices within this many grid sides of the vertex.
    pub detect_radius_sides: f64,
    /// trisearch, map making while driving: candidates within this many sides of where the
    /// robot is (a room behind a narrow door at the end of a side passage is seen only in
    /// passing, from farther than two sides).
    pub drive_detect_radius_sides: f64,
    /// A ray counts as evidence for a candidate when it passes within this distance.
    pub evidence_width_m: f64,
    /// Rotation swept in place at a vertex to fill the gaps between transducers.
    pub scan_sweep_rad: f64,
    /// Ray samples kept for map making (ticks).
    pub ray_memory_ticks: u64,
    /// Sonar hits kept per 0.5 m cell.
    pub hits_per_cell: usize,
    // ---- sharing ----
    /// Ticks between delta broadcasts (when something changed).
    pub delta_ticks: u64,
    /// Ticks between digest broadcasts (anti-entropy).
    pub digest_ticks: u64,
    /// Minimum ticks between two full-map sends of one robot.
    pub full_map_cooldown_ticks: u64,
    /// Map entries per packet (keeps packets within a few hundred bytes).
    pub entries_per_packet: usize,
    // ---- rule (4), ET ----
    /// ET: give a target up when the trip takes longer than `et` × the estimate.
    pub et: f64,
    /// Seconds added to the ET estimate (accelerating, turning) and to the budget
    /// (scanning); the paper's budget is ET × length / speed (Sect. 4.1), both 0.
    pub et_estimate_extra_s: f64,
    pub et_slack_s: f64,
    /// Ticks between re-plans while travelling (0: never, as in the paper).
    pub replan_ticks: u64,
    /// An announced target is forgotten after this many ticks without renewal.
    pub intent_ttl_ticks: u64,
    /// Patrol: a visited vertex is due again after this long.
    pub patrol_period_s: f64,
    // ---- motion (Sect. 4.4) ----
    /// Fraction of the maximum speed used for cruising.
    pub cruise_fraction: f64,
    /// Sonar readings closer than this (from the body surface) repel.
    pub wall_influence_m: f64,
    /// Gain of the wall repulsion.
    pub wall_gain: f64,
    /// Other robots closer than this (centre to centre) repel.
    pub robot_influence_m: f64,
    /// Gain of the robot repulsion.
    pub robot_gain: f64,
    /// Lateral tolerance when passing an intermediate waypoint, metres.
    pub waypoint_tolerance_m: f64,
    /// Sideways (to the right) share of the repulsion from a robot ahead (0: none, as in
    /// the paper).
    pub keep_right_gain: f64,
    /// Distance from a target over which the walls' push fades out (0: never).
    pub wall_fade_m: f64,
}

impl Params {
    /// The paper's values (and ours where the paper gives none: docs/algorithm.md); the
    /// pieces of `trisearch` tune some of them.
    pub fn new() -> Params {
        Params {
            consensus_round_ticks: 5,
            beacon_ticks: 10,
            agree_tol_m: 0.05,
            agree_tol_rad: 1.5f64.to_radians(),
            agree_rounds: 6,
            leader_rounds: 10,
            leader_tol_sides: 0.05,
            leader_tol_rad: 2.5f64.to_radians(),
            alone_timeout_s: 8.0,
            consensus_timeout_s: 120.0,
            frame_filter_min_weight: 0.02,
            naming_tol_m: 0.4,
            naming_tol_rad: 6f64.to_radians(),
            detect_radius_sides: 2.01,
            drive_detect_radius_sides: 3.01,
            evidence_width_m: 0.3,
            scan_sweep_rad: 45f64.to_radians(),
            ray_memory_ticks: 40,
            hits_per_cell: 12,
            delta_ticks: 2,
            digest_ticks: 20,
            full_map_cooldown_ticks: 50,
            entries_per_packet: 64,
            et: 3.0,
            et_estimate_extra_s: 0.0,
            et_slack_s: 0.0,
            replan_ticks: 0,
            intent_ttl_ticks: 30,
            patrol_period_s: 180.0,
            cruise_fraction: 1.0,
            wall_influence_m: 0.6,
            wall_gain: 0.25,
            robot_influence_m: 1.3,
            robot_gain: 0.8,
            waypoint_tolerance_m: 0.35,
            keep_right_gain: 0.0,
            wall_fade_m: 0.0,
        }
    }
}

impl Default for Params {
    fn default() -> Params {
        Params::new()
    }
}
