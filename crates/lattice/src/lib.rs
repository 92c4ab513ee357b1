//! Triangular-grid math (grid `T[q, θ]` with side r, nearest vertex `C[q, θ](p)`, integer
//! vertex indices, neighbours, frame transforms) and the topological map as a join
//! semilattice. Pure math: no I/O, no randomness, no robots.
//!
//! Modules, one purpose each:
//! - [`angle`]: angle wrapping and the 60° symmetry of θ (rule (1) averaging);
//! - [`index`]: integer vertex names, the six neighbours, step counts;
//! - [`grid`]: `T[q, θ]`, `C[q, θ](p)` (Definition 3.1, rule (2)), disc queries;
//! - [`symmetry`]: lattice-equivalent descriptions, canonical forms, re-indexing;
//! - [`frame`]: rigid frame changes and Remark 3.1's relative pose from range and bearing;
//! - [`consensus`]: the rule (1) update of θ and q with meaningful representatives;
//! - [`map`]: the topological map (Definitions 4.1–4.5) as a mergeable join semilattice;
//! - [`codec`]: the compact binary form of map entries for packets;
//! - [`path`]: nearest targets (rule (4)) and shortest routes over the map graph;
//! - [`raster`]: the moves of a square-raster walk without corner cutting.

pub mod angle;
pub mod codec;
pub mod consensus;
pub mod frame;
pub mod grid;
pub mod index;
pub mod map;
pub mod path;
pub mod raster;
pub mod symmetry;

pub use angle::{
    SYMMETRY_RAD, angle_representative_near, canonical_angle, lattice_angle_difference,
    normalize_angle,
};
pub use codec::{
    DecodeError, decode_entries, decode_entries_prefix, encode_entries, encode_entries_into,
    encode_map,
};
pub use consensus::OriginAveraging;
pub use frame::{Frame2, odometry_frame_from_neighbour, relative_frame_from_range_bearing};
pub use grid::{Grid, GridError};
pub use index::{DIRECTIONS, VertexIndex};
pub use map::{ChangeSet, TopoMap, VertexRecord, VertexState};
pub use path::{Route, nearest_by_path, nearest_by_straight_line, shortest_path};
pub use symmetry::{IndexMap, reindex};
