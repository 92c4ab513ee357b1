//! `trisearch-holes`: the robot calibrates its odometry's heading scale against its sonar.
//!
//! Wheel odometry may measure every turn as (1 + ε) of the true one, ε a per-robot constant
//! (Stage's position model draws it within ±5 %; a tyre's diameter, the wheel base). Unlike
//! a distance error, a heading error grows the position error with every metre driven
//! afterwards: 5 % of a half turn is 0.16 rad, 0.8 m off after 5 m. The sonar sees turns
//! without that error: the normal of a flat wall, in the robot's body frame, turns by
//! exactly minus the robot's true turn, whatever the robot's translation. So a wall tracked
//! through a turn (from ring to ring, by the pairs of neighbouring transducers that see it,
//! each sighting backed by a third echo on the line) gives the true turn from its first and
//! last solid sightings alone, and the odometry gives its measured one. Each such run (cut
//! where a turn ends) gives a ratio; the weighted median of all of them is the scale
//! applied to the odometry's turns. The noise of a run is that of its two end sightings
//! only (the turns in between telescope), so a run weighs its turn squared.
//!
//! The scale is applied only once the runs put it beyond doubt away from 1 (`significant`):
//! until then the odometry passes through untouched, so a robot whose odometry has no
//! heading-scale error (MobileSim's default) drives exactly as without this piece. While
//! the robot has turned little, a new estimate applies to every turn since the start, so
//! that the turns made before the scale was known leave no lasting error; afterwards, to
//! the turns from then on. The corrected pose is integrated from the incoming pose's
//! increments: each turn scaled, each displacement turned by the heading difference the
//! correction has built up.

use nalgebra::{Point2, Rotation2, Vector2};
use trisearch_lattice::normalize_angle;

use crate::search::calibration::{
    WallSighting, neighbour_points, neighbouring_pairs, wall_echo, wall_through,
};
use crate::search::ratio_histogram::RatioHistogram;
use crate::{NeighbourReading, OdometryPose, SonarReading};

/// The scale stays within this of 1: Stage's ±5 %, and some room.
const MAX_CORRECTION: f64 = 0.08;
/// Per-run ratios are binned this finely between 1 ± [`MAX_CORRECTION`].
const RATIO_BIN: f64 = 0.001;
/// A run must turn at least this much (odometry): the end sightings' direction noise, a few
/// hundredths of a radian, is then a few percent of the turn.
const MIN_TURN_RAD: f64 = 0.5;
/// The scale is applied once its runs put it this many standard errors from 1 ...
const SIGNIFICANCE: f64 = 4.0;
/// ... a run's error being at least this over its turn (the noise of its two end
/// sightings; measured: 10–90 % of the runs' ratios within 0.974–1.013, over turns of
/// 1–3 rad, in room-corridor with the default odometry, whose true scale is 1) ...
const END_NOISE_RAD: f64 = 0.03;
/// ... and once there are at least this many runs.
const MIN_RUNS: u32 = 3;
/// Until the robot has turned this much (either way, by its odometry), each new estimate
/// applies to every turn since the start; afterwards to the turns from then on (late
/// re-estimates applied to the whole history would make the heading jump by their change
/// times every turn the robot ever made).
const LEARNING_RAD: f64 = 8.0 * std::f64::consts::PI;
/// A sighting continues a tracked wall when its normal lies this close to where the
/// odometry's turn since the last sighting puts it (two transducer pairs fit the same wall
/// a few hundredths of a radian apart; the heading error adds at most
/// [`MAX_CORRECTION`] of a tick's turn).
const SAME_WALL_RAD: f64 = 0.06;
/// ... and its distance this close to where the odometry's displacement puts it.
const JUMP_M: f64 = 0.05;
/// A run weighs as if it turned at most this much.
const MAX_WEIGHED_TURN_RAD: f64 = 2.0;
/// A tick turning less than this ends a turn (and the run measured on it).
const STILL_RAD: f64 = 0.002;
/// A tracked wall unseen for more ticks than this ends its run (pairs see a wall on and
/// off as the beams sweep over its ends).
const MAX_UNSEEN_TICKS: u32 = 3;
/// Sightings fitted through echoes closer together than this are not used: 1 cm of range
/// noise turns the normal of a 0.4 m span by up to about 0.035 rad.
const MIN_SPAN_M: f64 = 0.4;
/// A third echo supports a sighting when it lies this close to the fitted line (three
/// times the range noise).
const ON_LINE_M: f64 = 0.03;
/// A tick's sighting of a wall counts towards a run when at least this many transducer
/// pairs saw the wall.
const MIN_FITS: usize = 3;
/// Two transducers this close in direction look the same way.
const SAME_DIRECTION_RAD: f64 = 0.01;
/// Most walls tracked at once (a ring sees at most a few).
const MAX_TRACKS: usize = 32;

/// A wall followed from ring to ring.
#[derive(Debug, Clone, Copy)]
struct Track {
    /// The body-frame normal's turn since the first sighting (unwrapped).
    body_turn_rad: f64,
    /// The odometry's heading (unwrapped) at the last sighting.
    last_heading_rad: f64,
    /// (odometry heading, body turn) at the first and at the last tick on which at least
    /// [`MIN_FITS`] pairs saw the wall: a run is measured between those only. A wall seen
    /// by one or two pairs is usually coming into view or leaving it past a corner, where
    /// an echo on the next wall lies within millimetres of the line and tilts the fit.
    first_solid: Option<(f64, f64)>,
    last_solid: (f64, f64),
    /// The last sighting, and the incoming position it was made at.
    last: WallSighting,
    last_at: Point2<f64>,
    unseen_ticks: u32,
}

impl Track {
    /// Whether `seen` is this wall, seen from `at` with the odometry's heading at
    /// `heading_rad` (unwrapped); Some(how far off its normal is, radians).
    fn offset_rad(&self, seen: &WallSighting, at: Point2<f64>, heading_rad: f64) -> Option<f64> {
        let turned_rad = heading_rad - self.last_heading_rad;
        let predicted_rad = self.last.normal_body_rad - turned_rad;
        let off_rad = normalize_angle(seen.normal_body_rad - predicted_rad);
        let normal =
            Rotation2::new(self.last_heading_rad + self.last.normal_body_rad) * Vector2::x();
        let predicted_m = self.last.distance_m - (at - self.last_at).dot(&normal);
        (off_rad.abs() <= SAME_WALL_RAD && (seen.distance_m - predicted_m).abs() <= JUMP_M)
            .then_some(off_rad)
    }

    fn new(seen: &WallSighting, at: Point2<f64>, heading_rad: f64) -> Track {
        Track {
            body_turn_rad: 0.0,
            last_heading_rad: heading_rad,
            first_solid: None,
            last_solid: (heading_rad, 0.0),
            last: *seen,
            last_at: at,
            unseen_ticks: 0,
        }
    }

    /// The sightings (index, offset) that fit this wall; `Taken` when an older track took
    /// one of them.
    fn fits(
        &self,
        sightings: &[WallSighting],
        taken: &[bool],
        at: Point2<f64>,
        heading_rad: f64,
    ) -> Fits {
        let all: Vec<(usize, f64)> = sightings
            .iter()
            .enumerate()
            .filter_map(|(i, s)| self.offset_rad(s, at, heading_rad).map(|off| (i, off)))
            .collect();
        if all.is_empty() {
            Fits::Unseen
        } else if all.iter().any(|(i, _)| taken[*i]) {
            Fits::Taken
        } else {
            Fits::Seen(all)
        }
    }

    /// Moves the track on to the mean of the sightings `fits`, each weighted by the
    /// inverse of its direction variance, its span squared.
    fn follow_fits(
        &mut self,
        sightings: &[WallSighting],
        fits: &[(usize, f64)],
        at: Point2<f64>,
        heading_rad: f64,
    ) {
        let weight = |i: usize| sightings[i].span_m * sightings[i].span_m;
        let total: f64 = fits.iter().map(|(i, _)| weight(*i)).sum();
        let off_rad = fits.iter().map(|(i, off)| weight(*i) * off).sum::<f64>() / total;
        let mut seen = sightings[fits[0].0];
        seen.distance_m = fits
            .iter()
            .map(|(i, _)| weight(*i) * sightings[*i].distance_m)
            .sum::<f64>()
            / total;
        seen.normal_body_rad = normalize_angle(
            self.last.normal_body_rad - (heading_rad - self.last_heading_rad) + off_rad,
        );
        self.follow(&seen, off_rad, fits.len(), at, heading_rad);
    }

    /// Moves the track on to `seen` (the mean of `fit_count` sightings), `off_rad` from its
    /// prediction.
    fn follow(
        &mut self,
        seen: &WallSighting,
        off_rad: f64,
        fit_count: usize,
        at: Point2<f64>,
        heading_rad: f64,
    ) {
        self.body_turn_rad += -(heading_rad - self.last_heading_rad) + off_rad;
        self.last_heading_rad = heading_rad;
        self.last = *seen;
        self.last_at = at;
        self.unseen_ticks = 0;
        if fit_count >= MIN_FITS {
            let now = (heading_rad, self.body_turn_rad);
            self.first_solid.get_or_insert(now);
            self.last_solid = now;
        }
    }

    /// The odometry's turn over the run, and the true one the wall shows.
    fn turns_rad(&self) -> (f64, f64) {
        let (start_heading, start_body) = self.first_solid.unwrap_or(self.last_solid);
        let (end_heading, end_body) = self.last_solid;
        (end_heading - start_heading, start_body - end_body)
    }
}

/// What a tick's sightings are to a tracked wall.
enum Fits {
    Unseen,
    /// A sighting that fits it was taken by an older track.
    Taken,
    Seen(Vec<(usize, f64)>),
}

/// The heading-scale calibration of one robot, and its corrected odometry pose.
#[derive(Debug, Clone)]
pub struct HeadingCalibration {
    radius_m: f64,
    sonar_max_m: f64,
    scale: f64,
    /// The runs' ratios, each weighing its (capped) turn squared, rad².
    ratios: RatioHistogram,
    runs: u32,
    /// Whether the runs have shown a scale other than 1 (see `significant`); until then the
    /// odometry passes through untouched.
    active: bool,
    last_in: Option<OdometryPose>,
    /// The incoming heading, unwrapped.
    heading_in_rad: f64,
    /// The incoming heading (unwrapped) on the first tick.
    first_heading_in_rad: f64,
    /// How much the incoming heading has turned, either way, since the first tick.
    turned_in_rad: f64,
    corrected: OdometryPose,
    pairs: Vec<SonarPair>,
    tracks: Vec<Track>,
}

impl HeadingCalibration {
    pub fn new(radius_m: f64, sonar_max_m: f64) -> Self {
        Self {
            radius_m,
            sonar_max_m,
            scale: 1.0,
            ratios: RatioHistogram::new(MAX_CORRECTION, RATIO_BIN),
            runs: 0,
            active: false,
            last_in: None,
            heading_in_rad: 0.0,
            first_heading_in_rad: 0.0,
            turned_in_rad: 0.0,
            corrected: OdometryPose::default(),
            pairs: Vec::new(),
            tracks: Vec::new(),
        }
    }

    /// The factor applied to the odometry's turns (1 until there is evidence).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Takes this tick's odometry and sonar in and returns the corrected pose.
    pub fn update(
        &mut self,
        odometry: &OdometryPose,
        sonar: &[SonarReading],
        neighbours: &[NeighbourReading],
    ) -> OdometryPose {
        let finite = odometry.x_m.is_finite()
            && odometry.y_m.is_finite()
            && odometry.heading_rad.is_finite();
        if !finite {
            return self.corrected;
        }
        let Some(last) = self.last_in.replace(*odometry) else {
            self.heading_in_rad = odometry.heading_rad;
            self.first_heading_in_rad = odometry.heading_rad;
            self.corrected = *odometry;
            return self.corrected;
        };
        let turn_rad = normalize_angle(odometry.heading_rad - last.heading_rad);
        self.heading_in_rad += turn_rad;
        self.turned_in_rad += turn_rad.abs();
        self.corrected = if self.active {
            self.corrected_step(odometry, &last, turn_rad)
        } else {
            *odometry
        };
        let at = Point2::new(odometry.x_m, odometry.y_m);
        let sightings = self.sightings(sonar, neighbours);
        self.track(&sightings, at, turn_rad);
        self.corrected
    }

    /// The corrected pose after the incoming one moved from `last` to `odometry`, turning
    /// by `turn_rad`: the turn scaled, the displacement turned by the heading difference
    /// the correction has built up.
    fn corrected_step(
        &self,
        odometry: &OdometryPose,
        last: &OdometryPose,
        turn_rad: f64,
    ) -> OdometryPose {
        let step = Vector2::new(odometry.x_m - last.x_m, odometry.y_m - last.y_m);
        let moved = Rotation2::new(self.corrected.heading_rad - last.heading_rad) * step;
        let heading_rad = if self.turned_in_rad < LEARNING_RAD {
            // Still learning: every turn since the start at the latest scale, so that the
            // turns made before the scale was known leave no lasting heading error.
            self.first_heading_in_rad
                + self.scale * (self.heading_in_rad - self.first_heading_in_rad)
        } else {
            self.corrected.heading_rad + self.scale * turn_rad
        };
        OdometryPose {
            x_m: self.corrected.x_m + moved.x,
            y_m: self.corrected.y_m + moved.y,
            heading_rad: normalize_angle(heading_rad),
        }
    }

    /// The walls this ring shows, one per pair of neighbouring transducers that both
    /// echoed off something other than a robot.
    fn sightings(
        &mut self,
        sonar: &[SonarReading],
        neighbours: &[NeighbourReading],
    ) -> Vec<WallSighting> {
        if self.pairs.is_empty() {
            self.pairs = distinct_pairs(sonar);
        }
        let robots = neighbour_points(neighbours);
        let echoes: Vec<Option<Point2<f64>>> = sonar
            .iter()
            .map(|s| wall_echo(s, &robots, self.radius_m, self.sonar_max_m))
            .collect();
        let on_line = |seen: &WallSighting, p: &Point2<f64>| {
            let normal = Rotation2::new(seen.normal_body_rad) * Vector2::x();
            (normal.dot(&p.coords) - seen.distance_m).abs() <= ON_LINE_M
        };
        self.pairs
            .iter()
            .filter_map(|pair| match (echoes.get(pair.a), echoes.get(pair.b)) {
                (Some(Some(pa)), Some(Some(pb))) => wall_through(*pa, *pb).map(|s| (pair, s)),
                _ => None,
            })
            .filter(|(pair, seen)| {
                // A third echo on the line: two echoes on either side of a corner fit a
                // line that is no wall, and no third echo lies on it.
                seen.span_m >= MIN_SPAN_M
                    && pair.others.iter().any(|&k| {
                        echoes
                            .get(k)
                            .is_some_and(|e| e.as_ref().is_some_and(|p| on_line(seen, p)))
                    })
            })
            .map(|(_, seen)| seen)
            .collect()
    }

    /// Follows the tracked walls to this tick's sightings (the odometry turned by `turn_rad`
    /// since the last), ends the runs of walls unseen too long or of turns that ended, and
    /// starts tracks for the sightings no wall took.
    fn track(&mut self, sightings: &[WallSighting], at: Point2<f64>, turn_rad: f64) {
        let heading_rad = self.heading_in_rad;
        let mut taken = vec![false; sightings.len()];
        let mut ended = Vec::new();
        for mut track in std::mem::take(&mut self.tracks) {
            match track.fits(sightings, &taken, at, heading_rad) {
                // An older track took this wall's sightings: the same wall, tracked twice
                // since it was seen once off its prediction. The older one keeps it.
                Fits::Taken => continue,
                Fits::Unseen => track.unseen_ticks += 1,
                Fits::Seen(fits) => {
                    track.follow_fits(sightings, &fits, at, heading_rad);
                    for (i, _) in fits {
                        taken[i] = true;
                    }
                    // A turn that has ended is a run: measured now, not when the wall
                    // leaves the ring (a robot drives on straight after turning, and
                    // until then the scale learned from the turn would not be used).
                    if turn_rad.abs() < STILL_RAD && track.turns_rad().0.abs() >= MIN_TURN_RAD {
                        ended.push(track);
                        track.first_solid = Some(track.last_solid);
                    }
                }
            }
            if track.unseen_ticks > MAX_UNSEEN_TICKS {
                ended.push(track);
            } else {
                self.tracks.push(track);
            }
        }
        for track in ended {
            self.commit(&track);
        }
        for (seen, _) in sightings.iter().zip(taken).filter(|(_, taken)| !taken) {
            let known = self
                .tracks
                .iter()
                .any(|t| t.offset_rad(seen, at, heading_rad).is_some());
            if !known && self.tracks.len() < MAX_TRACKS {
                self.tracks.push(Track::new(seen, at, heading_rad));
            }
        }
    }

    fn commit(&mut self, track: &Track) {
        let (odometry_rad, true_rad) = track.turns_rad();
        if odometry_rad.abs() < MIN_TURN_RAD {
            return;
        }
        // A run weighs its turn squared (its ends' noise over its turn), up to a cap: a
        // long run that tracked something other than one flat wall would outweigh many.
        let weight = odometry_rad.abs().min(MAX_WEIGHED_TURN_RAD).powi(2);
        if !self.ratios.add(true_rad / odometry_rad, weight) {
            return;
        }
        self.runs += 1;
        let median = self.ratios.median();
        self.active = self.active || self.significant(median);
        if self.active {
            // The estimate changes only here (it takes effect from the next tick on).
            self.scale = median;
        }
    }

    /// Whether the runs show a scale other than 1 beyond doubt: the weighted median
    /// `median` lies more than [`SIGNIFICANCE`] standard errors from 1, the error the larger
    /// of what the runs' spread (their median absolute deviation) and what the noise of
    /// their ends give. Until then the odometry passes through untouched: a robot whose
    /// odometry has no heading scale error (MobileSim's default draws a fresh error every
    /// tick, of mean 0) would otherwise trade it for the estimate's noise.
    fn significant(&self, median: f64) -> bool {
        if self.runs < MIN_RUNS {
            return false;
        }
        // A median's error is √(π/2) times a mean's. From the runs' spread: σ ≈ 1.4826 ·
        // MAD over the effective number of runs; from the ends' noise alone: a run of turn
        // T is off by END_NOISE_RAD / T, and the runs weigh T².
        let median_factor = (std::f64::consts::PI / 2.0).sqrt();
        let from_spread =
            1.4826 * self.ratios.median_deviation(median) / self.ratios.effective_count().sqrt();
        let from_ends = END_NOISE_RAD / self.ratios.weight_sum().sqrt();
        let standard_error = median_factor * from_spread.max(from_ends);
        (median - 1.0).abs() > SIGNIFICANCE * standard_error
    }
}

/// Whether two transducers look the same way (the Pioneer has two at each side).
fn same_direction(a: &SonarReading, b: &SonarReading) -> bool {
    normalize_angle(a.bearing_rad - b.bearing_rad).abs() < SAME_DIRECTION_RAD
}

/// A pair of neighbouring transducers, and the transducers whose echoes may back its
/// sightings: those looking another way than either of the two (the Pioneer's duplicated
/// side transducers echo off the same spot as their twins).
#[derive(Debug, Clone)]
struct SonarPair {
    a: usize,
    b: usize,
    others: Vec<usize>,
}

/// The pairs of neighbouring transducers, one for each pair of directions: a duplicated
/// side transducer would make one view of a wall count as two.
fn distinct_pairs(sonar: &[SonarReading]) -> Vec<SonarPair> {
    let same = |i: usize, j: usize| same_direction(&sonar[i], &sonar[j]);
    let mut pairs: Vec<SonarPair> = Vec::new();
    for (a, b) in neighbouring_pairs(sonar) {
        let seen = pairs
            .iter()
            .any(|p| (same(a, p.a) && same(b, p.b)) || (same(a, p.b) && same(b, p.a)));
        if !seen {
            let others = (0..sonar.len())
                .filter(|&k| !same(a, k) && !same(b, k))
                .collect();
            pairs.push(SonarPair { a, b, others });
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::synthetic_room::{MAX_RANGE_M, RADIUS_M, noisy_ring, room};
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    /// A robot turning in place back and forth by a half turn at 40 spots of the room, its
    /// odometry measuring every turn as `1 + error` of the true one; returns the
    /// calibration and whether the odometry passed through untouched on every tick.
    fn turning(error: f64, seed: u64) -> (HeadingCalibration, bool) {
        let walls = room();
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut cal = HeadingCalibration::new(RADIUS_M, MAX_RANGE_M);
        let mut untouched = true;
        let (mut heading, mut raw_heading) = (0.0, 0.0);
        for spot in 0..40 {
            let x_m = 1.5 + 0.15 * f64::from(spot);
            let y_m = 1.2 + 0.3 * f64::from(spot % 5);
            let sign = if spot % 2 == 0 { 1.0 } else { -1.0 };
            for _ in 0..60 {
                heading += sign * 0.05;
                raw_heading += sign * 0.05 * (1.0 + error);
                let truth = OdometryPose {
                    x_m,
                    y_m,
                    heading_rad: heading,
                };
                let raw = OdometryPose {
                    heading_rad: raw_heading,
                    ..truth
                };
                let ring = noisy_ring(&truth, &walls, 0.01, &mut rng);
                untouched &= cal.update(&raw, &ring, &[]) == raw;
            }
        }
        (cal, untouched)
    }

    #[test]
    fn a_robot_turning_between_walls_learns_its_heading_scale() {
        for (seed, error) in [(1, -0.05), (2, -0.03), (3, 0.03), (4, 0.05)] {
            let (cal, _) = turning(error, seed);
            let wanted = 1.0 / (1.0 + error);
            assert!(
                (cal.scale() - wanted).abs() < 0.005,
                "seed {seed}, heading error {error}: scale {} against {wanted}",
                cal.scale()
            );
        }
    }

    #[test]
    fn odometry_without_a_heading_error_passes_through_untouched() {
        for seed in 1..=5 {
            let (cal, untouched) = turning(0.0, seed);
            assert!(untouched, "seed {seed}: scale {}", cal.scale());
        }
    }
}
