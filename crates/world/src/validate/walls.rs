//! `wall` and `walls` obstacles: thickness, points and doors checked, then cut into
//! rectangles (crate::walls). A door must lie on the wall, fit in one straight stretch
//! clear of its corners and ends, and keep its distance from the other doors; each problem
//! says by how much it misses.

use crate::diagnostics::Problem;
use crate::limits::{
    MAX_LIST_ENTRIES, MAX_POLYGON_VERTICES, MAX_WALL_THICKNESS_M, MIN_WALL_THICKNESS_M,
};
use crate::model::{Point, Polygon};
use crate::spans::{child_index, child_key};
use crate::spec::{DoorSpec, PointSpec, defaults};
use crate::validate::numbers::{metres, point_text, show};
use crate::validate::shapes::{MAX_COORD_M, coordinate_ok};
use crate::walls::{Gap, locate, pieces, segment_length_m};

/// A wall as the file gives it: its JSON path (`obstacles[2].walls`), its points with the
/// path of each, its thickness and doors.
pub(crate) struct WallInput<'a> {
    pub path: String,
    pub points: Vec<(PointSpec, String)>,
    pub thickness_m: Option<f64>,
    pub doors: &'a [DoorSpec],
}

/// The wall's rectangles, or `None` after reporting why it has none.
pub(crate) fn wall(input: &WallInput<'_>, problems: &mut Vec<Problem>) -> Option<Vec<Polygon>> {
    let thickness_m = thickness(input, problems);
    let path = centre_line(input, problems);
    let (thickness_m, path) = (thickness_m?, path?);
    let wall = Wall {
        input,
        path: &path,
        thickness_m,
        closed: path.len() > 2 && path.first() == path.last(),
    };
    let gaps = wall.gaps(problems)?;
    let rectangles = pieces(&path, thickness_m, &gaps);
    // Written back as polygons (World::to_file), every corner must be a valid vertex.
    let inside_limits = |p: &Point| coordinate_ok(p.x) && coordinate_ok(p.y);
    if !rectangles
        .iter()
        .all(|r| r.vertices.iter().all(inside_limits))
    {
        problems.push(Problem::new(
            &input.path,
            format!(
                "the wall, with its thickness, reaches beyond ±{} m, the limit of every coordinate",
                show(MAX_COORD_M)
            ),
        ));
        return None;
    }
    Some(rectangles)
}

fn thickness(input: &WallInput<'_>, problems: &mut Vec<Problem>) -> Option<f64> {
    let value = input.thickness_m.unwrap_or(defaults::WALL_THICKNESS_M);
    if value.is_finite() && (MIN_WALL_THICKNESS_M..=MAX_WALL_THICKNESS_M).contains(&value) {
        return Some(value);
    }
    problems.push(Problem::new(
        child_key(&input.path, "thickness_m"),
        format!(
            "wall thickness must be ≥ {MIN_WALL_THICKNESS_M} m and ≤ {} m (got {})",
            show(MAX_WALL_THICKNESS_M),
            show(value)
        ),
    ));
    None
}

/// The centre line: at least 2 finite points, consecutive ones distinct.
fn centre_line(input: &WallInput<'_>, problems: &mut Vec<Problem>) -> Option<Vec<Point>> {
    let count = input.points.len();
    if !(2..=MAX_POLYGON_VERTICES).contains(&count) {
        problems.push(Problem::new(
            child_key(&input.path, "path"),
            format!("a wall path needs 2 to {MAX_POLYGON_VERTICES} points [x, y] (got {count})"),
        ));
        return None;
    }
    let mut ok = true;
    let mut path = Vec::with_capacity(count);
    for (i, ([x, y], at)) in input.points.iter().enumerate() {
        if !(coordinate_ok(*x) && coordinate_ok(*y)) {
            problems.push(Problem::new(
                at,
                format!(
                    "wall coordinates must be finite numbers within ±{} m (got [{}, {}])",
                    show(MAX_COORD_M),
                    show(*x),
                    show(*y)
                ),
            ));
            ok = false;
            continue;
        }
        let p = Point::new(*x, *y);
        if i > 0 && path.last() == Some(&p) {
            problems.push(Problem::new(
                at,
                format!(
                    "[{}, {}] repeats the point before it: a wall's stretches need a length; remove it",
                    show(*x),
                    show(*y)
                ),
            ));
            ok = false;
        }
        path.push(p);
    }
    ok.then_some(path)
}

/// A wall whose thickness and centre line are valid, for checking its doors.
struct Wall<'a> {
    input: &'a WallInput<'a>,
    path: &'a [Point],
    thickness_m: f64,
    /// Whether the last point is the first: then both ends are corners too.
    closed: bool,
}

impl Wall<'_> {
    fn door_path(&self, index: usize) -> String {
        child_index(&child_key(&self.input.path, "doors"), index)
    }

    /// Every door's gap, or `None` when a door is bad.
    fn gaps(&self, problems: &mut Vec<Problem>) -> Option<Vec<Gap>> {
        let doors = self.input.doors;
        if doors.len() > MAX_LIST_ENTRIES {
            problems.push(Problem::new(
                child_key(&self.input.path, "doors"),
                format!(
                    "at most {MAX_LIST_ENTRIES} doors per wall are allowed (got {})",
                    doors.len()
                ),
            ));
            return None;
        }
        let before = problems.len();
        let gaps: Vec<Option<Gap>> = doors
            .iter()
            .enumerate()
            .map(|(i, door)| self.gap(i, door, problems))
            .collect();
        let gaps: Vec<Gap> = gaps.into_iter().flatten().collect();
        if problems.len() == before {
            self.check_apart(&gaps, problems);
        }
        (problems.len() == before).then_some(gaps)
    }

    /// One door's gap: on the wall, and clear of the ends of its stretch by half the
    /// thickness (there the next stretch's square end, or the wall's own, begins).
    fn gap(&self, index: usize, door: &DoorSpec, problems: &mut Vec<Problem>) -> Option<Gap> {
        let path = self.door_path(index);
        let [x, y] = door.at;
        if !(coordinate_ok(x) && coordinate_ok(y)) {
            problems.push(Problem::new(
                child_key(&path, "at"),
                format!(
                    "door coordinates must be finite numbers (got [{}, {}])",
                    show(x),
                    show(y)
                ),
            ));
            return None;
        }
        let width_m = door.width_m;
        if !(width_m.is_finite() && width_m > 0.0) {
            problems.push(Problem::new(
                child_key(&path, "width_m"),
                format!(
                    "door width must be a finite number > 0 m (got {})",
                    show(width_m)
                ),
            ));
            return None;
        }
        let at = Point::new(x, y);
        let on = locate(self.path, at);
        let half_m = self.thickness_m / 2.0;
        // A nanometre of slack: a door written on the wall's edge is on it.
        if on.off_m > half_m + 1e-9 {
            let (a, b) = (self.path[on.segment], self.path[on.segment + 1]);
            let nearest = a + (b - a) / (b - a).norm() * on.along_m;
            problems.push(Problem::new(
                child_key(&path, "at"),
                format!(
                    "the door at [{}, {}] is {} m off the wall: a door must lie on it, within half its thickness ({} m) of its centre line; the nearest point of the wall is {}",
                    show(x),
                    show(y),
                    metres(on.off_m),
                    metres(half_m),
                    point_text(nearest)
                ),
            ));
            return None;
        }
        let gap = Gap {
            segment: on.segment,
            start_m: on.along_m - width_m / 2.0,
            end_m: on.along_m + width_m / 2.0,
        };
        self.check_fits(&path, door, gap, problems).then_some(gap)
    }

    fn stretch_text(&self, segment: usize) -> String {
        format!(
            "the stretch from {} to {}",
            point_text(self.path[segment]),
            point_text(self.path[segment + 1])
        )
    }

    fn is_corner(&self, vertex: usize) -> bool {
        let last = self.path.len() - 1;
        (vertex > 0 && vertex < last) || self.closed
    }

    /// Whether the gap lies within its stretch, half the thickness from both ends.
    fn check_fits(
        &self,
        path: &str,
        door: &DoorSpec,
        gap: Gap,
        problems: &mut Vec<Problem>,
    ) -> bool {
        let half_m = self.thickness_m / 2.0;
        let length_m = segment_length_m(self.path, gap.segment);
        let room_m = length_m - self.thickness_m;
        if door.width_m > room_m {
            problems.push(Problem::new(
                child_key(path, "width_m"),
                format!(
                    "a {} m door does not fit in {}, which is {} m long: the wall keeps half its thickness ({} m) at each end of a stretch, so a door there is at most {} m wide",
                    show(door.width_m),
                    self.stretch_text(gap.segment),
                    metres(length_m),
                    metres(half_m),
                    metres(room_m.max(0.0))
                ),
            ));
            return false;
        }
        let (vertex, shift_m) = if gap.start_m < half_m {
            (gap.segment, half_m - gap.start_m)
        } else if gap.end_m > length_m - half_m {
            (gap.segment + 1, gap.end_m - (length_m - half_m))
        } else {
            return true;
        };
        let what = if self.is_corner(vertex) {
            "the corner"
        } else {
            "the end of the wall"
        };
        let [x, y] = door.at;
        problems.push(Problem::new(
            child_key(path, "at"),
            format!(
                "the {} m door at [{}, {}] reaches over {what} at {}: a door must lie within one straight stretch of a wall, at least half the thickness ({} m) from its corners and ends; move it {} m along the wall, away from {what}",
                show(door.width_m),
                show(x),
                show(y),
                point_text(self.path[vertex]),
                metres(half_m),
                metres(shift_m)
            ),
        ));
        false
    }

    /// Doors in one stretch may not overlap, and keep at least the thickness of wall between
    /// them (a thinner jamb would be a sliver, not a wall).
    fn check_apart(&self, gaps: &[Gap], problems: &mut Vec<Problem>) {
        let mut order: Vec<usize> = (0..gaps.len()).collect();
        order.sort_by(|&i, &j| {
            (gaps[i].segment, gaps[i].start_m)
                .partial_cmp(&(gaps[j].segment, gaps[j].start_m))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        for pair in order.windows(2) {
            let (first, second) = (gaps[pair[0]], gaps[pair[1]]);
            if first.segment != second.segment {
                continue;
            }
            let apart_m = second.start_m - first.end_m;
            if apart_m >= self.thickness_m {
                continue;
            }
            let (i, j) = (pair[0].min(pair[1]), pair[0].max(pair[1]));
            let how = if apart_m < 0.0 {
                format!("overlaps doors[{i}] by {} m", metres(-apart_m))
            } else {
                format!(
                    "leaves only {} m of wall between it and doors[{i}], less than the wall's thickness ({} m)",
                    metres(apart_m),
                    metres(self.thickness_m)
                )
            };
            problems.push(Problem::new(
                child_key(&self.door_path(j), "at"),
                format!(
                    "doors[{j}] {how} in {}: doors may not overlap, and keep at least the thickness of wall between them",
                    self.stretch_text(first.segment)
                ),
            ));
        }
    }
}
