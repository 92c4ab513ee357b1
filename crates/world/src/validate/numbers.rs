//! Range checks of every number of a world file: the top-level ranges and times, and the
//! robot, radio and fault sections. Each message names what the number is, what is
//! allowed, and what was given.

use crate::diagnostics::Problem;
use crate::limits::{
    MAX_LATENCY_TICKS, MAX_LIST_ENTRIES, MAX_NOISE_STD, MAX_ODOMETRY_FACTOR, MAX_QUEUE_PACKETS,
    MAX_RANGE_M, MAX_RAYS_PER_BEAM, MAX_ROBOT_RADIUS_M, MAX_SONAR_RANGE_M, MAX_SPEED_M_S,
    MAX_TIME_LIMIT_S, MIN_ROBOT_RADIUS_M, MIN_TIME_LIMIT_S,
};
use crate::spans::{child_index, child_key};
use crate::spec::{
    FaultsSpec, LossSpec, RadioSpec, RobotSpec, RobotTimeSpec, RobotWindowSpec, WorldFile,
};

/// Collects range problems.
pub(crate) struct Numbers<'a> {
    pub problems: &'a mut Vec<Problem>,
}

/// A number as a message shows it: plain when short, in exponent form when huge or tiny
/// (`1e308`, not 309 digits).
pub(crate) fn show(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && value != 0.0 && !(1e-6..1e9).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// A computed length as a message shows it: to the millimetre, no trailing zeros.
pub(crate) fn metres(value: f64) -> String {
    let text = format!("{value:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

/// A computed point `[x, y]` as a message shows it.
pub(crate) fn point_text(p: crate::model::Point) -> String {
    format!("[{}, {}]", metres(p.x), metres(p.y))
}

fn with_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

impl Numbers<'_> {
    fn push(&mut self, path: &str, message: String) {
        self.problems.push(Problem::new(path, message));
    }

    /// Reports a non-finite value; true when the value is finite.
    pub fn finite(&mut self, path: &str, what: &str, value: f64) -> bool {
        if value.is_finite() {
            return true;
        }
        self.push(
            path,
            format!("{what} must be a finite number (got {})", show(value)),
        );
        false
    }

    pub fn positive(&mut self, path: &str, what: &str, unit: &str, value: f64) {
        if self.finite(path, what, value) && value <= 0.0 {
            let unit = with_unit(unit);
            self.push(
                path,
                format!("{what} must be > 0{unit} (got {})", show(value)),
            );
        }
    }

    pub fn non_negative(&mut self, path: &str, what: &str, unit: &str, value: f64) {
        if self.finite(path, what, value) && value < 0.0 {
            let unit = with_unit(unit);
            self.push(
                path,
                format!("{what} must be ≥ 0{unit} (got {})", show(value)),
            );
        }
    }

    /// `min` ≤ value ≤ `max`.
    pub fn between(&mut self, path: &str, what: &str, unit: &str, value: f64, min: f64, max: f64) {
        if self.finite(path, what, value) && !(min..=max).contains(&value) {
            let unit = with_unit(unit);
            self.push(
                path,
                format!(
                    "{what} must be ≥ {min}{unit} and ≤ {max}{unit} (got {})",
                    show(value)
                ),
            );
        }
    }

    /// 0 < value ≤ `max` (the upper limit of docs/world-format.md, "Limits").
    pub fn positive_at_most(&mut self, path: &str, what: &str, unit: &str, value: f64, max: f64) {
        if self.finite(path, what, value) && !(value > 0.0 && value <= max) {
            let unit = with_unit(unit);
            self.push(
                path,
                format!(
                    "{what} must be > 0{unit} and ≤ {max}{unit} (got {})",
                    show(value)
                ),
            );
        }
    }

    /// A noise standard deviation: 0 ≤ value ≤ [`MAX_NOISE_STD`].
    pub fn noise(&mut self, path: &str, what: &str, unit: &str, value: f64) {
        self.between(path, what, unit, value, 0.0, MAX_NOISE_STD);
    }

    /// A count between `min` and `max`.
    pub fn count_between(&mut self, path: &str, what: &str, value: u32, min: u32, max: u32) {
        if !(min..=max).contains(&value) {
            self.push(
                path,
                format!("{what} must be ≥ {min} and ≤ {max} (got {value})"),
            );
        }
    }

    /// A list of at most [`MAX_LIST_ENTRIES`] entries.
    pub fn list_length(&mut self, path: &str, len: usize) {
        if len > MAX_LIST_ENTRIES {
            self.push(
                path,
                format!("at most {MAX_LIST_ENTRIES} entries are allowed here (got {len})"),
            );
        }
    }

    /// A fraction in [0, 1): an error factor of 1 or more would let a wheel's turn be
    /// measured as nothing or as going backwards.
    pub fn fraction_below_one(&mut self, path: &str, what: &str, value: f64) {
        if self.finite(path, what, value) && !(0.0..1.0).contains(&value) {
            self.push(
                path,
                format!("{what} must be a fraction ≥ 0 and < 1 (got {value})"),
            );
        }
    }

    pub fn probability(&mut self, path: &str, what: &str, value: f64) {
        if self.finite(path, what, value) && !(0.0..=1.0).contains(&value) {
            self.push(
                path,
                format!(
                    "{what} must be a probability between 0 and 1 (got {})",
                    show(value)
                ),
            );
        }
    }

    pub fn count_at_least(&mut self, path: &str, what: &str, value: u32, min: u32) {
        if value < min {
            self.push(path, format!("{what} must be ≥ {min} (got {value})"));
        }
    }

    /// A time window `start_s` ≤ t < `end_s`, in seconds from the start of the run.
    pub fn window(&mut self, path: &str, start_s: f64, end_s: f64) {
        let start_path = child_key(path, "start_s");
        let end_path = child_key(path, "end_s");
        let start_ok = self.finite(&start_path, "start time", start_s);
        let end_ok = self.finite(&end_path, "end time", end_s);
        if start_ok && start_s < 0.0 {
            self.push(
                &start_path,
                format!("start time must be ≥ 0 s (got {start_s})"),
            );
        }
        if start_ok && end_ok && end_s <= start_s {
            self.push(
                &end_path,
                format!("end_s must be after start_s (got start {start_s} s, end {end_s} s)"),
            );
        }
    }

    pub fn robot_id(&mut self, path: &str, id: u32, count: Option<usize>) {
        if let Some(count) = count.filter(|c| id as usize >= *c) {
            self.push(
                path,
                format!(
                    "robot id {id} does not exist: ids are 0-based, so with {count} robots they run from 0 to {}",
                    count.saturating_sub(1)
                ),
            );
        }
    }

    pub fn time(&mut self, path: &str, value: f64) {
        self.non_negative(path, "time", "s", value);
    }
}

/// Checks every number of the file. `robot_count` is the team size when known (it is
/// not when `robots` itself is bad), for the robot ids of radio and fault entries.
pub(crate) fn check(file: &WorldFile, robot_count: Option<usize>, problems: &mut Vec<Problem>) {
    let mut n = Numbers { problems };
    if let Some(v) = file.grid_side_m {
        n.positive("grid_side_m", "grid side r", "m", v);
    }
    if let Some(v) = file.comm_range_m {
        let what = "communication range r_c";
        n.positive_at_most("comm_range_m", what, "m", v, MAX_RANGE_M);
    }
    if let Some(v) = file.sensing_range_m {
        let what = "sensing range r_s";
        n.positive_at_most("sensing_range_m", what, "m", v, MAX_RANGE_M);
    }
    if let Some(v) = file.max_speed_m_s {
        n.positive_at_most("max_speed_m_s", "maximum speed", "m/s", v, MAX_SPEED_M_S);
    }
    if let Some(v) = file.time_limit_s {
        // Below one control tick a run would report a tick it did not ask for.
        let (lo, hi) = (MIN_TIME_LIMIT_S, MAX_TIME_LIMIT_S);
        n.between("time_limit_s", "time limit", "s", v, lo, hi);
    }
    if let Some(robot) = &file.robot {
        check_robot(&mut n, robot);
    }
    if let Some(radio) = &file.radio {
        check_radio(&mut n, radio, robot_count);
    }
    if let Some(faults) = &file.faults {
        check_faults(&mut n, faults, robot_count);
    }
}

fn check_robot(n: &mut Numbers<'_>, robot: &RobotSpec) {
    check_body_and_drive(n, robot);
    check_sonar(n, robot);
    check_odometry(n, robot);
    check_sensor_noise(n, robot);
}

fn check_body_and_drive(n: &mut Numbers<'_>, robot: &RobotSpec) {
    let (lo, hi) = (MIN_ROBOT_RADIUS_M, MAX_ROBOT_RADIUS_M);
    n.between(
        "robot.radius_m",
        "robot radius",
        "m",
        robot.radius_m,
        lo,
        hi,
    );
    n.positive("robot.mass_kg", "mass", "kg", robot.mass_kg);
    n.positive("robot.wheel_base_m", "wheel base", "m", robot.wheel_base_m);
    let turn = robot.max_turn_rate_deg_s;
    n.positive(
        "robot.max_turn_rate_deg_s",
        "maximum turn rate",
        "°/s",
        turn,
    );
    let accel = robot.acceleration_m_s2;
    n.positive("robot.acceleration_m_s2", "acceleration", "m/s²", accel);
    let decel = robot.deceleration_m_s2;
    n.positive("robot.deceleration_m_s2", "deceleration", "m/s²", decel);
    let rot = robot.rot_acceleration_deg_s2;
    n.positive(
        "robot.rot_acceleration_deg_s2",
        "rotational acceleration",
        "°/s²",
        rot,
    );
}

fn check_sonar(n: &mut Numbers<'_>, robot: &RobotSpec) {
    let sonar = &robot.sonar;
    let (min_m, max_m) = (sonar.min_range_m, sonar.max_range_m);
    let path = "robot.sonar.min_range_m";
    n.between(
        path,
        "sonar minimum range",
        "m",
        min_m,
        0.0,
        MAX_SONAR_RANGE_M,
    );
    let path = "robot.sonar.max_range_m";
    n.positive_at_most(path, "sonar maximum range", "m", max_m, MAX_SONAR_RANGE_M);
    if sonar.min_range_m.is_finite()
        && sonar.max_range_m.is_finite()
        && sonar.max_range_m <= sonar.min_range_m
    {
        n.push(
            "robot.sonar.max_range_m",
            format!(
                "sonar maximum range must be greater than its minimum range {} m (got {} m)",
                sonar.min_range_m, sonar.max_range_m
            ),
        );
    }
    let beam = sonar.beam_width_deg;
    if n.finite("robot.sonar.beam_width_deg", "beam width", beam) && !(beam > 0.0 && beam <= 360.0)
    {
        n.push(
            "robot.sonar.beam_width_deg",
            format!("beam width must be > 0° and ≤ 360° (got {beam})"),
        );
    }
    let rays = sonar.rays_per_beam;
    let path = "robot.sonar.rays_per_beam";
    n.count_between(path, "rays per beam", rays, 1, MAX_RAYS_PER_BEAM);
    let noise = sonar.range_noise_std_m;
    let path = "robot.sonar.range_noise_std_m";
    n.noise(path, "noise standard deviation", "m", noise);
}

fn check_odometry(n: &mut Numbers<'_>, robot: &RobotSpec) {
    let odo = &robot.odometry;
    let what = "odometry error bound";
    for (path, value) in [
        ("robot.odometry.distance_error", odo.distance_error),
        ("robot.odometry.heading_error", odo.heading_error),
    ] {
        if let Some(value) = value {
            n.fraction_below_one(path, what, value);
        }
    }
    n.non_negative(
        "robot.odometry.heading_drift_deg_per_m",
        "odometry drift standard deviation",
        "°/m",
        odo.heading_drift_deg_per_m,
    );
}

/// The range-and-bearing sensor's and the target detector's noise.
fn check_sensor_noise(n: &mut Numbers<'_>, robot: &RobotSpec) {
    let what = "noise standard deviation";
    let rb = &robot.range_bearing;
    let path = "robot.range_bearing.range_noise_std_m";
    n.noise(path, what, "m", rb.range_noise_std_m);
    let path = "robot.range_bearing.bearing_noise_std_deg";
    n.noise(path, what, "°", rb.bearing_noise_std_deg);
    let td = &robot.target_detector;
    let path = "robot.target_detector.range_noise_std_m";
    n.noise(path, what, "m", td.range_noise_std_m);
    let path = "robot.target_detector.bearing_noise_std_deg";
    n.noise(path, what, "°", td.bearing_noise_std_deg);
}

fn check_radio(n: &mut Numbers<'_>, radio: &RadioSpec, robot_count: Option<usize>) {
    check_path_loss(n, radio);
    check_loss_model(n, radio);
    check_blackouts_and_partitions(n, radio, robot_count);
    check_delivery(n, radio);
}

fn check_path_loss(n: &mut Numbers<'_>, radio: &RadioSpec) {
    if let Some(pl) = &radio.path_loss {
        n.finite(
            "radio.path_loss.tx_power_dbm",
            "transmit power",
            pl.tx_power_dbm,
        );
        n.positive(
            "radio.path_loss.exponent",
            "path-loss exponent",
            "",
            pl.exponent,
        );
        n.finite(
            "radio.path_loss.threshold_dbm",
            "reception threshold",
            pl.threshold_dbm,
        );
        let shadow = pl.shadowing_std_db;
        n.non_negative(
            "radio.path_loss.shadowing_std_db",
            "shadowing standard deviation",
            "dB",
            shadow,
        );
    }
}

fn check_loss_model(n: &mut Numbers<'_>, radio: &RadioSpec) {
    match &radio.loss {
        Some(LossSpec::Bernoulli { probability }) => {
            n.probability(
                "radio.loss.bernoulli.probability",
                "loss probability",
                *probability,
            );
        }
        Some(LossSpec::GilbertElliott {
            p_good_to_bad,
            p_bad_to_good,
            loss_good,
            loss_bad,
        }) => {
            let base = "radio.loss.gilbert_elliott";
            for (key, value) in [
                ("p_good_to_bad", p_good_to_bad),
                ("p_bad_to_good", p_bad_to_good),
                ("loss_good", loss_good),
                ("loss_bad", loss_bad),
            ] {
                n.probability(&child_key(base, key), key, *value);
            }
        }
        None => {}
    }
}

fn check_blackouts_and_partitions(
    n: &mut Numbers<'_>,
    radio: &RadioSpec,
    robot_count: Option<usize>,
) {
    n.list_length("radio.blackouts", radio.blackouts.len());
    n.list_length("radio.partitions", radio.partitions.len());
    for (i, window) in radio.blackouts.iter().enumerate() {
        n.window(
            &child_index("radio.blackouts", i),
            window.start_s,
            window.end_s,
        );
    }
    for (i, partition) in radio.partitions.iter().enumerate() {
        let path = child_index("radio.partitions", i);
        n.window(&path, partition.start_s, partition.end_s);
        let mut seen: Vec<(u32, usize)> = Vec::new();
        for (g, group) in partition.groups.iter().enumerate() {
            let group_path = child_index(&child_key(&path, "groups"), g);
            if group.is_empty() {
                n.push(
                    &group_path,
                    "a group must name at least one robot id".to_owned(),
                );
            }
            for (k, id) in group.iter().enumerate() {
                let id_path = child_index(&group_path, k);
                n.robot_id(&id_path, *id, robot_count);
                if let Some((_, first)) = seen.iter().find(|(other, _)| other == id) {
                    n.push(
                        &id_path,
                        format!("robot {id} is already in group {first}; a robot is in at most one group"),
                    );
                } else {
                    seen.push((*id, g));
                }
            }
        }
    }
}

/// Latency, bandwidth, the send queue, duplicates, reordering and corruption.
fn check_delivery(n: &mut Numbers<'_>, radio: &RadioSpec) {
    if let Some(latency) = &radio.latency {
        let min = latency.min_ticks;
        let path = "radio.latency.min_ticks";
        n.count_between(path, "minimum latency", min, 1, MAX_LATENCY_TICKS);
        match latency.max_ticks {
            Some(max) if max < min => n.push(
                "radio.latency.max_ticks",
                format!("maximum latency must be ≥ min_ticks {min} (got {max})"),
            ),
            Some(max) => {
                let path = "radio.latency.max_ticks";
                n.count_between(path, "maximum latency", max, min, MAX_LATENCY_TICKS);
            }
            None => {}
        }
    }
    if let Some(budget) = radio.bandwidth_bytes_per_tick {
        n.count_at_least("radio.bandwidth_bytes_per_tick", "bandwidth", budget, 1);
    }
    if let Some(queue) = radio.queue_packets {
        let path = "radio.queue_packets";
        n.count_between(path, "send queue bound", queue, 1, MAX_QUEUE_PACKETS);
    }
    n.probability(
        "radio.duplicate_probability",
        "duplicate_probability",
        radio.duplicate_probability,
    );
    n.probability(
        "radio.reorder_probability",
        "reorder_probability",
        radio.reorder_probability,
    );
    n.probability(
        "radio.corrupt_probability",
        "corrupt_probability",
        radio.corrupt_probability,
    );
}

fn check_robot_times(
    n: &mut Numbers<'_>,
    base: &str,
    entries: &[RobotTimeSpec],
    robot_count: Option<usize>,
) {
    n.list_length(base, entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let path = child_index(base, i);
        n.robot_id(&child_key(&path, "robot"), entry.robot, robot_count);
        n.time(&child_key(&path, "at_s"), entry.at_s);
    }
}

fn check_faults(n: &mut Numbers<'_>, faults: &FaultsSpec, robot_count: Option<usize>) {
    check_robot_times(n, "faults.crashes", &faults.crashes, robot_count);
    check_robot_times(n, "faults.stuck", &faults.stuck, robot_count);
    check_robot_times(n, "faults.mute", &faults.mute, robot_count);
    let rate = faults.crash_rate_per_h;
    n.non_negative("faults.crash_rate_per_h", "crash rate", "per hour", rate);
    n.list_length("faults.sonar_dropouts", faults.sonar_dropouts.len());
    n.list_length("faults.odometry_noise", faults.odometry_noise.len());
    for (
        i,
        RobotWindowSpec {
            robot,
            start_s,
            end_s,
        },
    ) in faults.sonar_dropouts.iter().enumerate()
    {
        let path = child_index("faults.sonar_dropouts", i);
        n.robot_id(&child_key(&path, "robot"), *robot, robot_count);
        n.window(&path, *start_s, *end_s);
    }
    for (i, fault) in faults.odometry_noise.iter().enumerate() {
        let path = child_index("faults.odometry_noise", i);
        n.robot_id(&child_key(&path, "robot"), fault.robot, robot_count);
        n.time(&child_key(&path, "from_s"), fault.from_s);
        let path = child_key(&path, "factor");
        n.between(
            &path,
            "noise factor",
            "",
            fault.factor,
            1.0,
            MAX_ODOMETRY_FACTOR,
        );
    }
}
