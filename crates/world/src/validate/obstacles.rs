//! The file's obstacles as the model's: a polygon or a circle is one obstacle, a wall as
//! many rectangles as it has stretches and doors (crate::walls). Each must have some area
//! inside the region; messages name the file's obstacle, whatever it became.

use crate::diagnostics::Problem;
use crate::model::{Obstacle, Point, Polygon};
use crate::spans::{child_index, child_key};
use crate::spec::{DoorSpec, ObstacleSpec, PointSpec};
use crate::validate::numbers::point_text;
use crate::validate::shapes;
use crate::validate::walls::{self, WallInput};

/// The model's obstacles and where each came from.
pub(crate) struct Expanded {
    pub obstacles: Vec<Obstacle>,
    /// For each model obstacle, the index of the file's obstacle it is (part of).
    pub owners: Vec<usize>,
    /// Whether every obstacle of the file was valid.
    pub all_valid: bool,
}

/// Checks every obstacle and expands the walls; `region` is `None` when it is invalid
/// (then obstacles are not checked against it).
pub(crate) fn expand(
    specs: &[ObstacleSpec],
    region: Option<&Polygon>,
    problems: &mut Vec<Problem>,
) -> Expanded {
    let mut expanded = Expanded {
        obstacles: Vec::with_capacity(specs.len()),
        owners: Vec::with_capacity(specs.len()),
        all_valid: true,
    };
    for (index, spec) in specs.iter().enumerate() {
        let Some(pieces) = pieces(index, spec, problems) else {
            expanded.all_valid = false;
            continue;
        };
        if let Some(region) = region {
            check_inside(index, spec, region, &pieces, problems);
        }
        expanded
            .owners
            .extend(std::iter::repeat_n(index, pieces.len()));
        expanded.obstacles.extend(pieces);
    }
    expanded
}

fn pieces(index: usize, spec: &ObstacleSpec, problems: &mut Vec<Problem>) -> Option<Vec<Obstacle>> {
    let path = child_index("obstacles", index);
    let wall = |input: WallInput<'_>, problems: &mut Vec<Problem>| {
        walls::wall(&input, problems)
            .map(|rectangles| rectangles.into_iter().map(Obstacle::Polygon).collect())
    };
    match spec {
        ObstacleSpec::Polygon(points) => {
            let path = child_key(&path, "polygon");
            shapes::polygon(&path, "an obstacle polygon", points, problems)
                .map(|p| vec![Obstacle::Polygon(p)])
        }
        ObstacleSpec::Circle(circle) => {
            shapes::circle(&child_key(&path, "circle"), circle, problems).map(|c| vec![c])
        }
        ObstacleSpec::Wall(spec) => {
            let path = child_key(&path, "wall");
            let points = vec![
                (spec.from, child_key(&path, "from")),
                (spec.to, child_key(&path, "to")),
            ];
            wall(
                wall_input(path, points, spec.thickness_m, &spec.doors),
                problems,
            )
        }
        ObstacleSpec::Walls(spec) => {
            let path = child_key(&path, "walls");
            let points_path = child_key(&path, "path");
            let points = spec
                .path
                .iter()
                .enumerate()
                .map(|(i, p)| (*p, child_index(&points_path, i)))
                .collect();
            wall(
                wall_input(path, points, spec.thickness_m, &spec.doors),
                problems,
            )
        }
    }
}

fn wall_input(
    path: String,
    points: Vec<(PointSpec, String)>,
    thickness_m: Option<f64>,
    doors: &[DoorSpec],
) -> WallInput<'_> {
    WallInput {
        path,
        points,
        thickness_m,
        doors,
    }
}

/// An obstacle with no area inside the region is a mistake; so is each stretch of a wall
/// that has none (written back as polygons, World::to_file, it would be one).
fn check_inside(
    index: usize,
    spec: &ObstacleSpec,
    region: &Polygon,
    pieces: &[Obstacle],
    problems: &mut Vec<Problem>,
) {
    let path = child_index("obstacles", index);
    let outside = pieces
        .iter()
        .filter(|o| !shapes::has_area_inside(region, o));
    match spec {
        ObstacleSpec::Polygon(_) | ObstacleSpec::Circle(_) => {
            if outside.count() > 0 {
                problems.push(Problem::new(
                    path,
                    "the obstacle lies wholly outside the region; move it inside (it may cross the boundary) or remove it",
                ));
            }
        }
        ObstacleSpec::Wall(_) | ObstacleSpec::Walls(_) => {
            for piece in outside {
                let Obstacle::Polygon(rectangle) = piece else {
                    continue;
                };
                let [a, b, c, d] = [0, 1, 2, 3].map(|k| rectangle.vertices[k]);
                let middle =
                    |p: Point, q: Point| point_text(Point::from((p.coords + q.coords) / 2.0));
                problems.push(Problem::new(
                    &path,
                    format!(
                        "the stretch of wall from {} to {} lies wholly outside the region; a wall may cross the region's boundary, but every stretch (between corners and doors) needs some area inside it",
                        middle(a, d),
                        middle(b, c)
                    ),
                ));
            }
        }
    }
}
