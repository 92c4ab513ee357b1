//! Stage-2 map making and completeness rules without physics: the verdicts of the sonar
//! evidence near walls, aiming a transducer into the ring's gaps, given-up retries, the
//! finish rule and an idle robot making way.

use nalgebra::Point2;
use trisearch_control::ControllerContext;
use trisearch_control::search::mapping::{EDGE_MARGIN_EXTRA_M, Mapper, Verdict, aim_heading};
use trisearch_control::search::planner::GoalRule;
use trisearch_control::search::{Variant, free_margin_m, mission, motion};
use trisearch_control::{MissionKind, NeighbourReading, OdometryPose, SonarReading};
use trisearch_lattice::{Grid, TopoMap, VertexIndex, VertexRecord, normalize_angle};

const SONAR_DEG: [f64; 16] = [
    90.0, 50.0, 30.0, 10.0, -10.0, -30.0, -50.0, -90.0, -90.0, -130.0, -150.0, -170.0, 170.0,
    150.0, 130.0, 90.0,
];
const RADIUS: f64 = 0.25;
const MAX_RANGE: f64 = 5.0;

/// Sonar readings at `pose` against one horizontal wall `y = wall_y` (below the robot),
/// ranges from the body surface, no noise.
fn sonar_against_wall(pose: &OdometryPose, wall_y: f64) -> Vec<SonarReading> {
    SONAR_DEG
        .iter()
        .map(|d| {
            let b = d.to_radians();
            let a = pose.heading_rad + b;
            let dy = a.sin();
            let oy = pose.y_m + dy * RADIUS;
            let range_m = if dy < -1e-9 {
                ((wall_y - oy) / dy).clamp(0.1, MAX_RANGE)
            } else {
                MAX_RANGE
            };
            SonarReading {
                bearing_rad: b,
                range_m,
            }
        })
        .collect()
}

fn record(mapper: &mut Mapper, tick: u64, pose: &OdometryPose, wall_y: f64) {
    let sonar = sonar_against_wall(pose, wall_y);
    mapper.record(tick, pose, &sonar, &[], RADIUS, MAX_RANGE, 40, 12, None);
}

fn pose(x: f64, y: f64, heading_deg: f64) -> OdometryPose {
    OdometryPose {
        x_m: x,
        y_m: y,
        heading_rad: heading_deg.to_radians(),
    }
}

#[test]
fn aiming_points_one_transducer_exactly_at_the_direction() {
    let sonar: Vec<SonarReading> = SONAR_DEG
        .iter()
        .map(|d| SonarReading {
            bearing_rad: d.to_radians(),
            range_m: MAX_RANGE,
        })
        .collect();
    for direction_deg in [0.0, 70.0, 110.0, -70.0, 180.0, 33.0] {
        let direction = f64::to_radians(direction_deg);
        let heading = aim_heading(0.2, direction, &sonar);
        let best = SONAR_DEG
            .iter()
            .map(|d| normalize_angle(heading + d.to_radians() - direction).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(best < 1e-9, "{direction_deg}°: off by {best}");
        // Never more than half the widest gap (40°) of rotation.
        assert!(normalize_angle(heading - 0.2).abs() <= 20f64.to_radians() + 1e-9);
    }
}

#[test]
fn a_vertex_in_a_beam_gap_is_unknown_until_a_beam_is_aimed_at_it() {
    // Robot on vertex (0, 0) of a side-2 grid, heading 0; the neighbour at 60° lies in
    // the 50°–90° gap of the ring. No walls anywhere near.
    let grid = Grid::new(Point2::origin(), 0.0, 2.0);
    let at = VertexIndex::new(0, 0);
    let from = grid.point(at);
    let candidate = grid
        .vertices_within(from, 2.01)
        .into_iter()
        .find(|v| {
            let d = grid.point(*v) - from;
            *v != at && (d.y.atan2(d.x).to_degrees() - 60.0).abs() < 1.0
        })
        .expect("the 60° neighbour");
    let margin = free_margin_m(RADIUS);
    let edge = RADIUS + EDGE_MARGIN_EXTRA_M;
    let mut mapper = Mapper::default();
    record(&mut mapper, 0, &pose(0.0, 0.0, 0.0), -100.0);
    assert_eq!(
        mapper.verdict(&grid, from, candidate, margin, edge, 0.3),
        Verdict::Unknown
    );
    let d = grid.point(candidate) - from;
    let sonar = sonar_against_wall(&pose(0.0, 0.0, 0.0), -100.0);
    let heading = aim_heading(0.0, d.y.atan2(d.x), &sonar);
    record(
        &mut mapper,
        1,
        &pose(0.0, 0.0, heading.to_degrees()),
        -100.0,
    );
    assert_eq!(
        mapper.verdict(&grid, from, candidate, margin, edge, 0.3),
        Verdict::Free
    );
}

#[test]
fn an_edge_along_a_wall_needs_less_clearance_than_its_vertex() {
    // Wall at y = -0.6: the vertex (2, 0) has 0.6 m of clearance (ample: the margin is
    // 0.35 m), and so has the edge from (0, 0); a vertex at 0.3 m from the wall is blocked.
    let grid = Grid::new(Point2::origin(), 0.0, 2.0);
    let margin = free_margin_m(RADIUS);
    let edge = RADIUS + EDGE_MARGIN_EXTRA_M;
    let mut mapper = Mapper::default();
    for (k, h) in [0.0, -10.0, 10.0, -30.0, 30.0, -45.0, 45.0]
        .iter()
        .enumerate()
    {
        record(&mut mapper, k as u64, &pose(0.0, 0.0, *h), -0.6);
    }
    let right = VertexIndex::new(1, 0);
    assert_eq!(
        mapper.verdict(&grid, Point2::origin(), right, margin, edge, 0.3),
        Verdict::Free
    );
    // The same wall at 0.3 m, seen right below the vertex (the robot passed there):
    // the vertex is within the margin.
    let mut close = Mapper::default();
    record(&mut close, 0, &pose(0.0, 0.0, 0.0), -0.3);
    record(&mut close, 1, &pose(2.0, 0.0, 90.0), -0.3);
    assert_eq!(
        close.verdict(&grid, Point2::origin(), right, margin, edge, 0.3),
        Verdict::Blocked
    );
}

#[test]
fn the_search_is_finished_when_nothing_reachable_is_unvisited() {
    use MissionKind::{Explore, Patrol, Targets};
    let done = |mission, map: &TopoMap, out_of_reach, known, total| {
        mission::finished(mission, map, out_of_reach, known, total)
    };
    let mut map = TopoMap::new();
    map.mark_visited(VertexIndex::new(0, 0), 3);
    map.give_up(VertexIndex::new(1, 0), 4);
    assert!(
        done(Explore, &map, false, 0, 0),
        "a given-up vertex is not unvisited"
    );
    assert!(
        !done(Targets, &map, false, 0, 2),
        "rule (5): targets still missing"
    );
    assert!(
        done(Targets, &map, false, 2, 2),
        "rule (5): every target found"
    );
    // An unvisited vertex keeps the robot going, unless it found no way to it.
    map.insert_detected(VertexIndex::new(2, 0));
    assert!(!done(Explore, &map, false, 0, 0));
    assert!(
        !done(Targets, &map, false, 0, 0),
        "no targets: the explore rule"
    );
    assert!(done(Explore, &map, true, 0, 0));
    assert!(
        !done(Patrol, &map, true, 0, 0),
        "patrol never ends by itself"
    );
}

#[test]
fn the_retry_rule_takes_given_up_vertices_only() {
    let rule = GoalRule {
        patrol_period_ticks: 0,
        now_tick: 100,
        given_up: true,
    };
    assert!(rule.accepts(&VertexRecord::given_up(5)));
    assert!(!rule.accepts(&VertexRecord::DETECTED));
    assert!(!rule.accepts(&VertexRecord::visited(5)));
    let normal = GoalRule {
        given_up: false,
        ..rule
    };
    assert!(normal.accepts(&VertexRecord::DETECTED));
    assert!(!normal.accepts(&VertexRecord::given_up(5)));
}

#[test]
fn an_idle_robot_makes_way_for_a_close_one_only() {
    let params = Variant::Trisearch.params(&ControllerContext::pioneer(0, 0));
    let limits = motion::Limits {
        radius_m: RADIUS,
        max_speed_m_s: 0.4,
        max_turn_rad_s: 100f64.to_radians(),
        sonar_max_m: MAX_RANGE,
    };
    let me = pose(0.0, 0.0, 0.0);
    let sonar = sonar_against_wall(&me, -100.0);
    let far = [NeighbourReading {
        id: 1,
        range_m: 2.0,
        bearing_rad: 0.0,
    }];
    assert!(motion::make_way(&me, &sonar, &far, motion::YIELD_RANGE_M, &params, &limits).is_none());
    // Someone right behind: the robot drives ahead (away), it does not turn around.
    let behind = [NeighbourReading {
        id: 1,
        range_m: 0.6,
        bearing_rad: std::f64::consts::PI,
    }];
    let c = motion::make_way(
        &me,
        &sonar,
        &behind,
        motion::YIELD_RANGE_M,
        &params,
        &limits,
    )
    .expect("makes way");
    assert!(c.linear_m_s > 0.0 && c.angular_rad_s.abs() < 0.2, "{c:?}");
}
