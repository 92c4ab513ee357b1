//! The wire format of the search controller: one kind byte, then varints (LEB128, signed
//! ones zigzag-mapped) and little-endian `f32`s. Decoding is total: garbage gives `None`,
//! never a panic, and never allocates more than the input justifies.
//!
//! ```text
//! Beacon  0x31  tick, anchor, flags:u8, pose x,y,heading:f32, grid origin x,y:f32,
//!               grid angle:f32, origin name i,j (zigzag), leader, leader hops:u8,
//!               stage-1 round ticks,
//!               reference origin x,y:f32, reference angle:f32,
//!               n, n × (id, bearing:i16 1e-4 rad)
//! Map     0x32  anchor, map entries (lattice codec, version byte first)
//! Digest  0x33  anchor, digest:u64 LE, vertex count
//! Intent  0x34  anchor, target i,j (zigzag), cost in decimetres
//! Targets 0x35  n, n × target id
//! Walled  0x36  anchor, n, n × vertex i,j (zigzag)
//! Struck  0x37  anchor, n, n × vertex i,j (zigzag)
//! Covered 0x38  anchor, n, n × sub-lattice point i,j (zigzag)
//! ```

use trisearch_lattice::codec::varint::{put_u64, take_u64, unzigzag, zigzag};
use trisearch_lattice::{VertexIndex, VertexRecord, decode_entries_prefix, encode_entries_into};

use crate::observation::RobotId;

const KIND_BEACON: u8 = 0x31;
const KIND_MAP: u8 = 0x32;
const KIND_DIGEST: u8 = 0x33;
const KIND_INTENT: u8 = 0x34;
const KIND_TARGETS: u8 = 0x35;
const KIND_WALLED: u8 = 0x36;
const KIND_STRUCK: u8 = 0x37;
const KIND_COVERED: u8 = 0x38;

/// Bearings travel as i16 multiples of this (±3.2767 rad covers (−π, π]).
const BEARING_UNIT_RAD: f64 = 1e-4;
/// Beacon flag: the sender has ended stage 1 (its grid is frozen).
pub const FLAG_SETTLED: u8 = 0b01;

/// Stage-1 consensus values and stage-2 naming gossip, in the sender's odometry frame, with
/// its pose at `tick` and the bearings at which it saw its neighbours at that tick
/// (Remark 3.1): the receiver needs both to convert into its own frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Beacon {
    pub tick: u64,
    /// The robot whose vertex naming the sender uses.
    pub anchor: RobotId,
    pub flags: u8,
    pub pose_x_m: f32,
    pub pose_y_m: f32,
    pub pose_heading_rad: f32,
    /// The sender's grid, its origin moved to a vertex near the sender (short lever arm).
    pub origin_x_m: f32,
    pub origin_y_m: f32,
    pub angle_rad: f32,
    /// The sender's name of that origin vertex.
    pub origin_name: VertexIndex,
    /// Stage 1: the lowest robot id the sender knows of in its part of the team, and how
    /// many hops away it is (the leader's reference spreads hop by hop).
    pub leader: RobotId,
    pub leader_hops: u8,
    /// Stage 1: the sender's round length in ticks (rounds are paced to the slowest
    /// link; [`crate::search::rounds`]).
    pub round_ticks: u64,
    /// Stage 1: the sender's copy of the leader's grid (the reference that picks the
    /// lattice representatives of rule (1)), origin moved near the sender.
    pub ref_origin_x_m: f32,
    pub ref_origin_y_m: f32,
    pub ref_angle_rad: f32,
    /// Stage 2 (trisearch): hops from the sender to its naming anchor along neighbours it
    /// can align to ([`NO_ALIGN_HOPS`] when it has no such path); grids align down this
    /// gradient.
    pub align_hops: u8,
    /// (neighbour id, bearing at which the sender sees it).
    pub bearings: Vec<(RobotId, f32)>,
}

/// `Beacon::align_hops` of a robot with no alignment path to its anchor.
pub const NO_ALIGN_HOPS: u8 = u8::MAX;

/// Everything a search controller sends.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    Beacon(Beacon),
    /// Map entries (a delta, or one chunk of a full map) under the anchor's naming.
    Map {
        anchor: RobotId,
        entries: Vec<(VertexIndex, VertexRecord)>,
    },
    /// Anti-entropy: the sender's map fingerprint.
    Digest {
        anchor: RobotId,
        digest: u64,
        vertices: u32,
    },
    /// Rule (4) coordination (trisearch): the vertex the sender heads for and its cost.
    Intent {
        anchor: RobotId,
        target: VertexIndex,
        cost_dm: u32,
    },
    /// Rule (5): the ids of the targets the sender knows to be found.
    Targets {
        ids: Vec<u32>,
    },
    /// trisearch: vertices some robot's sonar showed a wall within the margin of (a grow-only
    /// set, relayed like the map), so that nobody retries them.
    Walled {
        anchor: RobotId,
        vertices: Vec<VertexIndex>,
    },
    /// trisearch: vertices whose retry failed away from them once (a grow-only set; a
    /// second failure walls them). See `verdicts`.
    Struck {
        anchor: RobotId,
        vertices: Vec<VertexIndex>,
    },
    /// trisearch: places the sender sensed from within r_s (`fill-holes`), as points of the
    /// lattice subdivided [`COVER_SUBDIVISION`] times per side under the anchor's naming.
    Covered {
        anchor: RobotId,
        points: Vec<VertexIndex>,
    },
}

/// `Message::Covered`'s points lie on the lattice with sides this many times shorter.
pub const COVER_SUBDIVISION: i32 = 16;

fn put_index(out: &mut Vec<u8>, idx: VertexIndex) {
    put_u64(out, zigzag(i64::from(idx.i)));
    put_u64(out, zigzag(i64::from(idx.j)));
}

/// anchor, n, n × vertex: the body of the vertex-set messages.
fn put_vertex_set(out: &mut Vec<u8>, anchor: RobotId, vertices: &[VertexIndex]) {
    put_u64(out, u64::from(anchor));
    put_u64(out, vertices.len() as u64);
    for v in vertices {
        put_index(out, *v);
    }
}

fn take_vertex_set(bytes: &[u8], pos: &mut usize) -> Option<(RobotId, Vec<VertexIndex>)> {
    let anchor = take_u32(bytes, pos)?;
    let n = take_u64(bytes, pos).ok()?;
    // Each vertex takes at least 2 bytes: bound the allocation by the input.
    let n = usize::try_from(n)
        .ok()
        .filter(|&n| n <= (bytes.len() - *pos) / 2)?;
    let mut vertices = Vec::with_capacity(n);
    for _ in 0..n {
        vertices.push(take_index(bytes, pos)?);
    }
    Some((anchor, vertices))
}

fn take_index(bytes: &[u8], pos: &mut usize) -> Option<VertexIndex> {
    let i = i32::try_from(unzigzag(take_u64(bytes, pos).ok()?)).ok()?;
    let j = i32::try_from(unzigzag(take_u64(bytes, pos).ok()?)).ok()?;
    Some(VertexIndex::new(i, j))
}

fn take_u32(bytes: &[u8], pos: &mut usize) -> Option<u32> {
    u32::try_from(take_u64(bytes, pos).ok()?).ok()
}

fn take_f32(bytes: &[u8], pos: &mut usize) -> Option<f32> {
    let raw: [u8; 4] = bytes.get(*pos..*pos + 4)?.try_into().ok()?;
    *pos += 4;
    let value = f32::from_le_bytes(raw);
    value.is_finite().then_some(value)
}

fn take_byte(bytes: &[u8], pos: &mut usize) -> Option<u8> {
    let b = *bytes.get(*pos)?;
    *pos += 1;
    Some(b)
}

/// A beacon, its kind byte first.
fn put_beacon(out: &mut Vec<u8>, b: &Beacon) {
    out.push(KIND_BEACON);
    put_u64(out, b.tick);
    put_u64(out, u64::from(b.anchor));
    out.push(b.flags);
    for v in [
        b.pose_x_m,
        b.pose_y_m,
        b.pose_heading_rad,
        b.origin_x_m,
        b.origin_y_m,
        b.angle_rad,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    put_index(out, b.origin_name);
    put_u64(out, u64::from(b.leader));
    out.push(b.leader_hops);
    put_u64(out, b.round_ticks);
    for v in [b.ref_origin_x_m, b.ref_origin_y_m, b.ref_angle_rad] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.push(b.align_hops);
    put_u64(out, b.bearings.len() as u64);
    for (id, bearing) in &b.bearings {
        put_u64(out, u64::from(*id));
        let units = (f64::from(*bearing) / BEARING_UNIT_RAD)
            .round()
            .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
        out.extend_from_slice(&units.to_le_bytes());
    }
}

/// A beacon after its kind byte.
fn take_beacon(bytes: &[u8], pos: &mut usize) -> Option<Beacon> {
    let tick = take_u64(bytes, pos).ok()?;
    let anchor = take_u32(bytes, pos)?;
    let flags = take_byte(bytes, pos)?;
    let mut f = [0f32; 6];
    for v in &mut f {
        *v = take_f32(bytes, pos)?;
    }
    let origin_name = take_index(bytes, pos)?;
    let leader = take_u32(bytes, pos)?;
    let leader_hops = take_byte(bytes, pos)?;
    let round_ticks = take_u64(bytes, pos).ok()?;
    let mut r = [0f32; 3];
    for v in &mut r {
        *v = take_f32(bytes, pos)?;
    }
    let align_hops = take_byte(bytes, pos)?;
    let n = take_u64(bytes, pos).ok()?;
    // Each bearing takes at least 3 bytes: bound the allocation by the input.
    let n = usize::try_from(n)
        .ok()
        .filter(|&n| n <= (bytes.len() - *pos) / 3)?;
    let mut bearings = Vec::with_capacity(n);
    for _ in 0..n {
        let id = take_u32(bytes, pos)?;
        let raw: [u8; 2] = bytes.get(*pos..*pos + 2)?.try_into().ok()?;
        *pos += 2;
        let bearing = f64::from(i16::from_le_bytes(raw)) * BEARING_UNIT_RAD;
        bearings.push((id, bearing as f32));
    }
    Some(Beacon {
        tick,
        anchor,
        flags,
        pose_x_m: f[0],
        pose_y_m: f[1],
        pose_heading_rad: f[2],
        origin_x_m: f[3],
        origin_y_m: f[4],
        angle_rad: f[5],
        origin_name,
        leader,
        leader_hops,
        round_ticks,
        ref_origin_x_m: r[0],
        ref_origin_y_m: r[1],
        ref_angle_rad: r[2],
        align_hops,
        bearings,
    })
}

impl Message {
    /// The payload bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(48);
        match self {
            Message::Beacon(b) => put_beacon(&mut out, b),
            Message::Map { anchor, entries } => {
                out.push(KIND_MAP);
                put_u64(&mut out, u64::from(*anchor));
                encode_entries_into(entries, &mut out);
            }
            Message::Digest {
                anchor,
                digest,
                vertices,
            } => {
                out.push(KIND_DIGEST);
                put_u64(&mut out, u64::from(*anchor));
                out.extend_from_slice(&digest.to_le_bytes());
                put_u64(&mut out, u64::from(*vertices));
            }
            Message::Intent {
                anchor,
                target,
                cost_dm,
            } => {
                out.push(KIND_INTENT);
                put_u64(&mut out, u64::from(*anchor));
                put_index(&mut out, *target);
                put_u64(&mut out, u64::from(*cost_dm));
            }
            Message::Targets { ids } => {
                out.push(KIND_TARGETS);
                put_u64(&mut out, ids.len() as u64);
                for id in ids {
                    put_u64(&mut out, u64::from(*id));
                }
            }
            Message::Walled { anchor, vertices } => {
                out.push(KIND_WALLED);
                put_vertex_set(&mut out, *anchor, vertices);
            }
            Message::Struck { anchor, vertices } => {
                out.push(KIND_STRUCK);
                put_vertex_set(&mut out, *anchor, vertices);
            }
            Message::Covered { anchor, points } => {
                out.push(KIND_COVERED);
                put_vertex_set(&mut out, *anchor, points);
            }
        }
        out
    }

    /// Reads a payload; `None` for anything that is not exactly one well-formed message.
    pub fn decode(bytes: &[u8]) -> Option<Message> {
        let mut pos = 0;
        let kind = take_byte(bytes, &mut pos)?;
        let message = match kind {
            KIND_BEACON => Message::Beacon(take_beacon(bytes, &mut pos)?),
            KIND_MAP => {
                let anchor = take_u32(bytes, &mut pos)?;
                let (entries, used) = decode_entries_prefix(bytes.get(pos..)?).ok()?;
                pos += used;
                Message::Map { anchor, entries }
            }
            KIND_DIGEST => {
                let anchor = take_u32(bytes, &mut pos)?;
                let raw: [u8; 8] = bytes.get(pos..pos + 8)?.try_into().ok()?;
                pos += 8;
                let vertices = take_u32(bytes, &mut pos)?;
                Message::Digest {
                    anchor,
                    digest: u64::from_le_bytes(raw),
                    vertices,
                }
            }
            KIND_INTENT => {
                let anchor = take_u32(bytes, &mut pos)?;
                let target = take_index(bytes, &mut pos)?;
                let cost_dm = take_u32(bytes, &mut pos)?;
                Message::Intent {
                    anchor,
                    target,
                    cost_dm,
                }
            }
            KIND_TARGETS => {
                let n = take_u64(bytes, &mut pos).ok()?;
                let n = usize::try_from(n)
                    .ok()
                    .filter(|&n| n <= bytes.len() - pos)?;
                let mut ids = Vec::with_capacity(n);
                for _ in 0..n {
                    ids.push(take_u32(bytes, &mut pos)?);
                }
                Message::Targets { ids }
            }
            KIND_WALLED => {
                let (anchor, vertices) = take_vertex_set(bytes, &mut pos)?;
                Message::Walled { anchor, vertices }
            }
            KIND_STRUCK => {
                let (anchor, vertices) = take_vertex_set(bytes, &mut pos)?;
                Message::Struck { anchor, vertices }
            }
            KIND_COVERED => {
                let (anchor, points) = take_vertex_set(bytes, &mut pos)?;
                Message::Covered { anchor, points }
            }
            _ => return None,
        };
        (pos == bytes.len()).then_some(message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_round_trips() {
        let messages = vec![
            Message::Beacon(Beacon {
                tick: 1234,
                anchor: 3,
                flags: FLAG_SETTLED,
                pose_x_m: 1.5,
                pose_y_m: -2.25,
                pose_heading_rad: 0.5,
                origin_x_m: 1.0,
                origin_y_m: -2.0,
                angle_rad: 0.25,
                origin_name: VertexIndex::new(-4, 7),
                leader: 1,
                leader_hops: 2,
                round_ticks: 15,
                ref_origin_x_m: 0.5,
                ref_origin_y_m: -1.5,
                ref_angle_rad: 0.3,
                align_hops: 4,
                bearings: vec![(1, 0.5), (9, -3.0)],
            }),
            Message::Map {
                anchor: 0,
                entries: vec![
                    (VertexIndex::new(1, 2), VertexRecord::DETECTED),
                    (VertexIndex::new(-1, 0), VertexRecord::visited(77)),
                ],
            },
            Message::Digest {
                anchor: 2,
                digest: u64::MAX - 5,
                vertices: 140,
            },
            Message::Intent {
                anchor: 0,
                target: VertexIndex::new(-3, 3),
                cost_dm: 62,
            },
            Message::Targets { ids: vec![0, 2, 5] },
            Message::Walled {
                anchor: 1,
                vertices: vec![VertexIndex::new(-3, 4), VertexIndex::new(70, -1)],
            },
            Message::Struck {
                anchor: 3,
                vertices: vec![VertexIndex::new(2, -9)],
            },
            Message::Covered {
                anchor: 0,
                points: vec![VertexIndex::new(-300, 41), VertexIndex::new(5, 5)],
            },
        ];
        for message in messages {
            let bytes = message.encode();
            assert!(bytes.len() < 64, "{message:?} takes {} bytes", bytes.len());
            assert_eq!(Message::decode(&bytes), Some(message));
        }
    }

    #[test]
    fn truncations_and_trailing_bytes_are_rejected() {
        let bytes = Message::Intent {
            anchor: 1,
            target: VertexIndex::new(2, -2),
            cost_dm: 30,
        }
        .encode();
        for len in 0..bytes.len() {
            assert_eq!(Message::decode(&bytes[..len]), None);
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert_eq!(Message::decode(&longer), None);
    }
}
