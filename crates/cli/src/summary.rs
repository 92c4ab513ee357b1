//! The summary of a run: one JSON object (`--json`) with the keys researchers script
//! against, and a short human-readable version. Fields an algorithm does not produce are
//! `null`, never invented.

use serde::Serialize;
use trisearch_control::algorithm;
use trisearch_sim::ContactCounts;
use trisearch_sim::radio::{DropCounts, RadioStats, RobotRadioStats};
use trisearch_sim::scheduler::{FailedRobot, GridScore, RunOutcome, RunReport};
use trisearch_world::searchable::RasterRegion;
use trisearch_world::{Mission, World};

use crate::curve;

/// Missed regions listed in a summary, largest first (the rest are counted in
/// `missed_area_m2`).
const MISSED_REGIONS_LISTED: usize = 20;
/// Missed regions the human summary names.
const MISSED_REGIONS_NAMED: usize = 3;

/// When the area coverage first reached 90 %, 99 %, 99.9 % and 100 %: null if never, and
/// then `censored_at_s` says when the run stopped watching (its end: the time limit or
/// when the robots stopped), so a threshold not reached reads "> censored_at_s", never as
/// that time itself.
#[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct CoverageTimes {
    #[serde(rename = "90")]
    pub p90: Option<f64>,
    #[serde(rename = "99")]
    pub p99: Option<f64>,
    #[serde(rename = "99.9")]
    pub p99_9: Option<f64>,
    #[serde(rename = "100")]
    pub p100: Option<f64>,
    /// The run's end when some threshold above was not reached; null when all were.
    #[serde(default)]
    pub censored_at_s: Option<f64>,
}

impl CoverageTimes {
    /// The thresholds in percent with their times, lowest first.
    pub fn thresholds(&self) -> [(&'static str, Option<f64>); 4] {
        [
            ("90", self.p90),
            ("99", self.p99),
            ("99.9", self.p99_9),
            ("100", self.p100),
        ]
    }
}

/// A connected part of the searchable area nobody sensed.
#[derive(Debug, Serialize)]
pub struct MissedRegion {
    pub area_m2: f64,
    /// `[x, y]` in world metres.
    pub centroid: [f64; 2],
}

/// Packet counters of the whole team, and of each robot (`per_robot`, in robot order).
#[derive(Debug, Serialize)]
pub struct PacketSummary {
    #[serde(flatten)]
    pub total: PacketCounts,
    pub per_robot: Vec<PacketCounts>,
}

/// Packet counters of one robot or of the team. A broadcast counts once as sent by its
/// sender; each copy counts as delivered, or dropped by its cause, at its receiver.
#[derive(Debug, Serialize)]
pub struct PacketCounts {
    pub sent: u64,
    pub delivered: u64,
    pub dropped: u64,
    /// Frame bytes put on the air.
    pub bytes: u64,
    pub delivered_bytes: u64,
    pub duplicates: u64,
    pub dropped_by_cause: DropCounts,
}

impl PacketSummary {
    fn new(radio: &RadioStats) -> PacketSummary {
        PacketSummary {
            total: PacketCounts::new(&radio.total()),
            per_robot: radio.per_robot.iter().map(PacketCounts::new).collect(),
        }
    }
}

impl PacketCounts {
    fn new(total: &RobotRadioStats) -> PacketCounts {
        PacketCounts {
            sent: total.sent_packets,
            delivered: total.delivered_packets,
            dropped: total.dropped.total(),
            bytes: total.sent_bytes,
            delivered_bytes: total.delivered_bytes,
            duplicates: total.duplicates,
            dropped_by_cause: total.dropped,
        }
    }
}

/// The `--json` object; field order is the order printed.
#[derive(Debug, Serialize)]
pub struct Summary {
    pub world: String,
    pub seed: u64,
    pub robots: usize,
    pub algorithm: &'static str,
    /// The algorithm's pieces left out (`--without`), empty for the full algorithm.
    pub without: Vec<&'static str>,
    /// Every tunable of the algorithm with the value it ran with (`--param`, the world's
    /// `algorithm.params`, else its default); empty for an algorithm without tunables.
    pub params: std::collections::BTreeMap<&'static str, f64>,
    pub mission: Mission,
    pub outcome: RunOutcome,
    pub sim_time_s: f64,
    pub consensus_time_s: Option<f64>,
    pub grids: Option<usize>,
    pub grids_final: Option<usize>,
    /// Free area of the world, m².
    pub free_area_m2: f64,
    /// The part of it some robot could sense: within r_s and in line of sight of a place a
    /// robot can reach from the starts, m².
    pub searchable_area_m2: f64,
    /// Fraction of the searchable area sensed (within r_s and in line of sight of a robot).
    pub area_coverage: f64,
    pub area_coverage_times_s: CoverageTimes,
    /// The area coverage over time: `[time_s, fraction]` at 101 evenly spaced times from
    /// the start to the end of the run (the full curve is coverage.csv of `--out`).
    pub area_coverage_curve: Vec<[f64; 2]>,
    /// Searchable area never sensed, m².
    pub missed_area_m2: f64,
    /// The largest connected parts of it, largest first (at most 20).
    pub missed_regions: Vec<MissedRegion>,
    /// How many connected parts were missed in all.
    pub missed_regions_total: usize,
    /// Free area no robot could sense (not counted against the team), m².
    pub unsearchable_area_m2: f64,
    pub vertices_total: Option<usize>,
    pub vertices_visited: Option<usize>,
    pub vertex_coverage: Option<f64>,
    pub coverage_complete_time_s: Option<f64>,
    /// Ground-truth vertices no robot stood on, `[x, y]` in world metres.
    pub vertices_missed: Option<Vec<[f64; 2]>>,
    /// Vertex figures per grid the team ended on, largest team first.
    pub vertex_grids: Option<Vec<GridScore>>,
    pub targets_total: usize,
    pub targets_found: usize,
    pub target_times_s: Vec<Option<f64>>,
    pub idleness_mean_s: Option<f64>,
    pub idleness_worst_s: Option<f64>,
    pub distance_m: Vec<f64>,
    /// Per robot, how far its belief (its own estimate, else its odometry) lies from its
    /// true position at the end, metres; and the mean and the largest of these.
    pub belief_error_m: Vec<f64>,
    pub belief_error_mean_m: Option<f64>,
    pub belief_error_max_m: Option<f64>,
    /// Contacts of robots with walls (`robot_wall`) and with each other (`robot_robot`).
    pub collisions: ContactCounts,
    pub packets: PacketSummary,
    pub failed_robots: Vec<FailedRobot>,
    pub faults: usize,
    pub wall_time_s: f64,
    pub real_time_factor: f64,
    /// The world as run, every default filled in: save it as a file to rerun this run.
    pub config: serde_json::Value,
}

/// The mean of `values`; None when there are none.
fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// A length for a person: `0.12 m`, or `—` when there is none.
fn metres(value: Option<f64>) -> String {
    value.map_or_else(|| "—".to_owned(), |m| format!("{m:.2} m"))
}

/// Rounds a fraction down for printing, so that a figure just below a threshold (0.99895
/// against 99.9 %) never prints as reaching it.
fn round_down(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (value * scale).floor() / scale
}

/// Rounds a figure for printing so that summaries stay readable and stable.
fn round(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (value * scale).round() / scale
}

impl Summary {
    pub fn new(report: &RunReport, world: &World) -> Summary {
        let vertices = report.vertices.as_ref();
        let patrol = report.mission == Mission::Patrol;
        Summary {
            world: report.world.clone(),
            seed: report.seed,
            robots: report.robots,
            algorithm: report.algorithm,
            without: report.without.to_vec(),
            params: report.params.iter().copied().collect(),
            mission: report.mission,
            outcome: report.outcome,
            sim_time_s: round(report.sim_time_s, 1),
            consensus_time_s: report.consensus_time_s.map(|t| round(t, 1)),
            grids: report.grids,
            grids_final: report.grids_final,
            free_area_m2: round(report.free_area_m2, 2),
            searchable_area_m2: round(report.searchable_area_m2, 2),
            area_coverage: round_down(report.area_coverage, 4),
            area_coverage_times_s: coverage_times(report),
            area_coverage_curve: curve::decimated(&report.area_coverage_curve, report.sim_time_s),
            missed_area_m2: round(area_of(&report.missed_regions), 2),
            missed_regions: report
                .missed_regions
                .iter()
                .take(MISSED_REGIONS_LISTED)
                .map(missed_region)
                .collect(),
            missed_regions_total: report.missed_regions.len(),
            unsearchable_area_m2: round(area_of(&report.unsearchable_regions), 2),
            vertices_total: vertices.map(|v| v.total),
            vertices_visited: vertices.map(|v| v.visited),
            vertex_coverage: vertices.map(|v| round(v.coverage, 4)),
            coverage_complete_time_s: vertices
                .and_then(|v| v.complete_time_s)
                .map(|t| round(t, 1)),
            vertices_missed: vertices.map(|v| v.missed.iter().map(|p| rounded_point(*p)).collect()),
            vertex_grids: vertices.map(|v| v.grids.iter().map(rounded_grid).collect()),
            targets_total: report.targets_total,
            targets_found: report.targets_found(),
            target_times_s: report
                .target_times_s
                .iter()
                .map(|t| t.map(|t| round(t, 1)))
                .collect(),
            idleness_mean_s: vertices
                .filter(|_| patrol)
                .map(|v| round(v.idleness_mean_s, 1)),
            idleness_worst_s: vertices
                .filter(|_| patrol)
                .map(|v| round(v.idleness_worst_s, 1)),
            distance_m: report.distance_m.iter().map(|d| round(*d, 2)).collect(),
            belief_error_m: report.belief_error_m.iter().map(|e| round(*e, 3)).collect(),
            belief_error_mean_m: mean(&report.belief_error_m).map(|e| round(e, 3)),
            belief_error_max_m: report
                .belief_error_m
                .iter()
                .copied()
                .reduce(f64::max)
                .map(|e| round(e, 3)),
            collisions: report.contacts,
            packets: PacketSummary::new(&report.radio),
            failed_robots: report.failed_robots.clone(),
            faults: report.faults.len(),
            wall_time_s: round(report.wall_time_s, 3),
            real_time_factor: round(report.real_time_factor(), 1),
            config: serde_json::to_value(world.to_file()).unwrap_or(serde_json::Value::Null),
        }
    }

    /// A few lines for a person.
    pub fn human(&self) -> String {
        let mut lines = vec![self.title_line(), self.outcome_line()];
        if self.outcome == RunOutcome::FinishedIncomplete {
            lines.push(format!("             {}", self.shortfall()));
        }
        lines.push(self.stage_one_line());
        lines.extend(self.vertex_line());
        if let (Some(mean), Some(worst)) = (self.idleness_mean_s, self.idleness_worst_s) {
            lines.push(format!(
                "  idleness   mean {}, worst {}",
                minutes(mean),
                minutes(worst)
            ));
        }
        lines.extend(self.area_lines());
        lines.extend(self.target_line());
        lines.extend(self.activity_lines());
        lines.join("\n")
    }
}

impl Summary {
    fn title_line(&self) -> String {
        format!(
            "{}: {} with {} robot{} ({}, seed {})",
            self.world,
            mission_name(self.mission),
            self.robots,
            if self.robots == 1 { "" } else { "s" },
            self.algorithm_label(),
            self.seed
        )
    }

    /// The algorithm with its dropped pieces and every tunable it ran with:
    /// `trisearch without intents+peeling`, `levy with alpha=1.5,step_m=…`.
    fn algorithm_label(&self) -> String {
        let mut label = self.algorithm.to_owned();
        if !self.without.is_empty() {
            label.push_str(&format!(" without {}", self.without.join("+")));
        }
        if !self.params.is_empty() {
            let values: Vec<String> = self
                .params
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect();
            label.push_str(&format!(" with {}", values.join(",")));
        }
        label
    }

    fn outcome_line(&self) -> String {
        format!(
            "  outcome    {} after {} simulated ({:.0}× real time)",
            outcome_name(self.outcome),
            minutes(self.sim_time_s),
            self.real_time_factor
        )
    }

    fn stage_one_line(&self) -> String {
        let builds_grid = algorithm(self.algorithm).is_some_and(|a| a.builds_grid);
        let grids = |g: usize| format!("{g} grid{}", if g == 1 { "" } else { "s" });
        let ended = if self.outcome == RunOutcome::TimeLimit {
            "at the time limit"
        } else {
            "when the run ended"
        };
        match (self.consensus_time_s, self.grids) {
            (Some(t), Some(g)) => format!("  stage 1    {}, {}", minutes(t), grids(g)),
            _ if !builds_grid => "  stage 1    — (the algorithm builds no grid)".to_string(),
            (_, None) => format!("  stage 1    not finished {ended}"),
            (_, Some(g)) => format!(
                "  stage 1    not finished by every robot {ended} ({} among those that did)",
                grids(g)
            ),
        }
    }

    /// The paper's vertex coverage, when the algorithm builds a grid.
    fn vertex_line(&self) -> Option<String> {
        let total = self.vertices_total?;
        let visited = self.vertices_visited?;
        let coverage = self.vertex_coverage?;
        let complete = self
            .coverage_complete_time_s
            .map_or(String::new(), |t| format!(", complete at {}", minutes(t)));
        let grids = match self.vertex_grids.as_ref().map_or(0, Vec::len) {
            0 | 1 => String::new(),
            n => format!(" over {n} grids, each scored on its own vertices"),
        };
        Some(format!(
            "  vertices   {visited}/{total} visited ({:.1} %){complete}{grids}",
            coverage * 100.0
        ))
    }

    fn target_line(&self) -> Option<String> {
        if self.targets_total == 0 {
            return None;
        }
        let times: Vec<String> = self
            .target_times_s
            .iter()
            .map(|t| t.map_or("not found".to_string(), minutes))
            .collect();
        Some(format!(
            "  targets    {}/{} found: {}",
            self.targets_found,
            self.targets_total,
            times.join(", ")
        ))
    }

    /// Distance, contacts, packets and failures.
    fn activity_lines(&self) -> Vec<String> {
        let total_m: f64 = self.distance_m.iter().sum();
        let mut lines = vec![
            format!(
                "  distance   {total_m:.1} m in all, {:.1} m per robot",
                total_m / self.robots.max(1) as f64
            ),
            format!(
                "  belief     {} from the truth at the end, mean; {} at worst",
                metres(self.belief_error_mean_m),
                metres(self.belief_error_max_m)
            ),
            format!(
                "  contacts   robot–wall {}, robot–robot {}",
                self.collisions.robot_wall, self.collisions.robot_robot
            ),
            format!(
                "  packets    {} sent, {} delivered, {} dropped, {:.1} kB on the air",
                self.packets.total.sent,
                self.packets.total.delivered,
                self.packets.total.dropped,
                self.packets.total.bytes as f64 / 1000.0
            ),
        ];
        if self.failed_robots.is_empty() {
            lines.push("  failures   none".to_string());
        }
        for failed in &self.failed_robots {
            lines.push(format!(
                "  failure    robot {} at {}: {}",
                failed.robot,
                minutes(failed.time_s),
                failed.reason
            ));
        }
        lines
    }
}

impl Summary {
    /// What the ground truth found missing when the robots stopped by themselves.
    fn shortfall(&self) -> String {
        let mut missing = Vec::new();
        if self.missed_area_m2 > 0.0 || self.area_coverage < 0.999 {
            missing.push(format!(
                "{:.2} m² of the searchable area ({:.2} %) was never sensed",
                self.missed_area_m2,
                (1.0 - self.area_coverage) * 100.0
            ));
        }
        if let (Some(total), Some(visited)) = (self.vertices_total, self.vertices_visited)
            && visited < total
        {
            missing.push(format!(
                "{} required vertices were never visited",
                total - visited
            ));
        }
        format!("the robots stopped; {}", missing.join(" and "))
    }

    /// The area figures: coverage of the searchable area, when it reached 99.9 %, and the
    /// largest places missed.
    fn area_lines(&self) -> Vec<String> {
        let mut lines = vec![format!(
            "  area       {:.2} % of the searchable {:.1} m² sensed (free {:.1} m², {:.1} m² of it out of every robot's reach or sight)",
            self.area_coverage * 100.0,
            self.searchable_area_m2,
            self.free_area_m2,
            self.unsearchable_area_m2
        )];
        lines.push(format!("  reached    {}", self.threshold_times()));
        if !self.missed_regions.is_empty() {
            let named: Vec<String> = self
                .missed_regions
                .iter()
                .take(MISSED_REGIONS_NAMED)
                .map(|r| {
                    format!(
                        "{:.1} m² near ({:.1}, {:.1})",
                        r.area_m2, r.centroid[0], r.centroid[1]
                    )
                })
                .collect();
            let more = self
                .missed_regions_total
                .saturating_sub(MISSED_REGIONS_NAMED);
            let tail = if more > 0 {
                format!(" and {more} smaller")
            } else {
                String::new()
            };
            lines.push(format!("  missed     {}{tail}", named.join(", ")));
        }
        lines
    }
}

impl Summary {
    /// "90 % at 4 min 10 s, 99 % at 9 min 02 s, 99.9 % and 100 % not by 60 min 00 s".
    fn threshold_times(&self) -> String {
        let times = &self.area_coverage_times_s;
        let mut parts: Vec<String> = times
            .thresholds()
            .iter()
            .filter_map(|(name, t)| t.map(|t| format!("{name} % at {}", minutes(t))))
            .collect();
        let missing: Vec<String> = times
            .thresholds()
            .iter()
            .filter(|(_, t)| t.is_none())
            .map(|(name, _)| format!("{name} %"))
            .collect();
        if let (false, Some(censored)) = (missing.is_empty(), times.censored_at_s) {
            parts.push(format!(
                "{} not by {} (the run's end)",
                missing.join(", "),
                minutes(censored)
            ));
        }
        parts.join(", ")
    }
}

fn coverage_times(report: &RunReport) -> CoverageTimes {
    let times = report.area_coverage_times_s.map(|t| t.map(|t| round(t, 1)));
    let [p90, p99, p99_9, p100] = times;
    CoverageTimes {
        p90,
        p99,
        p99_9,
        p100,
        censored_at_s: times
            .iter()
            .any(Option::is_none)
            .then(|| round(report.sim_time_s, 1)),
    }
}

fn rounded_point(p: [f64; 2]) -> [f64; 2] {
    [round(p[0], 2), round(p[1], 2)]
}

fn rounded_grid(grid: &GridScore) -> GridScore {
    GridScore {
        coverage: round(grid.coverage, 4),
        complete_time_s: grid.complete_time_s.map(|t| round(t, 1)),
        ..grid.clone()
    }
}

fn area_of(regions: &[RasterRegion]) -> f64 {
    regions.iter().fold(0.0, |sum, r| sum + r.area_m2)
}

fn missed_region(region: &RasterRegion) -> MissedRegion {
    MissedRegion {
        area_m2: round(region.area_m2, 2),
        centroid: [round(region.centroid.x, 2), round(region.centroid.y, 2)],
    }
}

fn minutes(seconds: f64) -> String {
    let whole = seconds.max(0.0).round() as u64;
    if whole >= 60 {
        format!("{} min {:02} s", whole / 60, whole % 60)
    } else {
        format!("{seconds:.1} s")
    }
}

fn mission_name(mission: Mission) -> &'static str {
    match mission {
        Mission::Explore => "explore",
        Mission::Targets => "targets",
        Mission::Patrol => "patrol",
    }
}

fn outcome_name(outcome: RunOutcome) -> &'static str {
    match outcome {
        RunOutcome::Complete => "search complete",
        RunOutcome::FinishedIncomplete => "finished incomplete",
        RunOutcome::TargetsFound => "all targets found",
        RunOutcome::TimeLimit => "time limit reached",
        RunOutcome::Stopped => "stopped (every robot failed)",
    }
}
