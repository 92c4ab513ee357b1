//! The compact binary form of map entries that robots broadcast (deltas and full maps).
//!
//! Format, version 1 (all integers LEB128 varints, signed ones zigzag-mapped first):
//!
//! ```text
//! u8      format version (1)
//! varint  entry count n
//! varint  base tick B (the largest tick in the entries, 0 if none)
//! n × entry:
//!   varint  (zigzag(i) << 2) | flags      flags bit 0: has last visit, bit 1: has give-up
//!   varint  zigzag(j)
//!   varint  B − last_visit_tick           if flags bit 0
//!   varint  B − given_up_tick             if flags bit 1
//! ```
//!
//! Ticks are sent as offsets below the newest tick because deltas carry recent events, so
//! the offsets are small. With the indices of a paper-sized map (|i|, |j| < 32) a detected
//! vertex costs 2 bytes and a visited one 3–5. Decoding never panics and never allocates
//! more than the input can justify: every problem is a [`DecodeError`].

use thiserror::Error;

use crate::index::VertexIndex;
use crate::map::{TopoMap, VertexRecord};

/// The format version this build writes and reads.
pub const FORMAT_VERSION: u8 = 1;

const FLAG_VISIT: u64 = 0b01;
const FLAG_GIVE_UP: u64 = 0b10;
/// The smallest possible encoded entry (two one-byte varints); bounds the claimed count.
const MIN_ENTRY_BYTES: usize = 2;

/// Why bytes could not be read as map entries.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DecodeError {
    #[error("map data ends early: a value starting at byte {offset} is incomplete")]
    Truncated { offset: usize },
    #[error("map data has format version {found}; this build reads version {FORMAT_VERSION}")]
    UnsupportedVersion { found: u8 },
    #[error("varint at byte {offset} does not fit in 64 bits")]
    VarintOverflow { offset: usize },
    #[error("vertex index at byte {offset} does not fit in 32 bits")]
    IndexOutOfRange { offset: usize },
    #[error("tick offset at byte {offset} is larger than the base tick")]
    TickOutOfRange { offset: usize },
    #[error("map data claims {claimed} entries but only {remaining} bytes follow")]
    TooManyEntries { claimed: u64, remaining: usize },
    #[error("{extra} unexpected bytes after the map data")]
    TrailingBytes { extra: usize },
}

/// LEB128 varints and zigzag mapping, shared with other packet sections.
pub mod varint {
    use super::DecodeError;

    /// Appends `value` as an LEB128 varint (1–10 bytes).
    pub fn put_u64(out: &mut Vec<u8>, mut value: u64) {
        while value >= 0x80 {
            out.push((value as u8 & 0x7f) | 0x80);
            value >>= 7;
        }
        out.push(value as u8);
    }

    /// Reads an LEB128 varint from `bytes` at `*pos`, advancing `*pos`.
    pub fn take_u64(bytes: &[u8], pos: &mut usize) -> Result<u64, DecodeError> {
        let start = *pos;
        let mut value = 0u64;
        for shift in (0..64).step_by(7) {
            let Some(&byte) = bytes.get(*pos) else {
                return Err(DecodeError::Truncated { offset: start });
            };
            *pos += 1;
            let payload = u64::from(byte & 0x7f);
            // The tenth byte may only carry the top bit of a u64.
            if shift == 63 && payload > 1 {
                return Err(DecodeError::VarintOverflow { offset: start });
            }
            value |= payload << shift;
            if byte & 0x80 == 0 {
                return Ok(value);
            }
        }
        Err(DecodeError::VarintOverflow { offset: start })
    }

    /// Maps a signed value to an unsigned one so that small magnitudes stay small.
    pub fn zigzag(value: i64) -> u64 {
        ((value << 1) ^ (value >> 63)) as u64
    }

    /// The inverse of [`zigzag`].
    pub fn unzigzag(value: u64) -> i64 {
        ((value >> 1) as i64) ^ -((value & 1) as i64)
    }
}

/// Appends the encoding of `entries` to `out` (so a map section can sit inside a larger
/// packet). Entries are written in the given order; [`TopoMap`] outputs are index-sorted.
pub fn encode_entries_into(entries: &[(VertexIndex, VertexRecord)], out: &mut Vec<u8>) {
    let base = entries
        .iter()
        .flat_map(|(_, r)| [r.last_visit_tick, r.given_up_tick])
        .flatten()
        .max()
        .unwrap_or(0);
    out.push(FORMAT_VERSION);
    varint::put_u64(out, entries.len() as u64);
    varint::put_u64(out, base);
    for (idx, record) in entries {
        let mut flags = 0;
        if record.last_visit_tick.is_some() {
            flags |= FLAG_VISIT;
        }
        if record.given_up_tick.is_some() {
            flags |= FLAG_GIVE_UP;
        }
        varint::put_u64(out, (varint::zigzag(i64::from(idx.i)) << 2) | flags);
        varint::put_u64(out, varint::zigzag(i64::from(idx.j)));
        for tick in [record.last_visit_tick, record.given_up_tick]
            .into_iter()
            .flatten()
        {
            // base is the maximum of these ticks, so the subtraction cannot underflow.
            varint::put_u64(out, base - tick);
        }
    }
}

/// The encoding of `entries` as a new buffer.
pub fn encode_entries(entries: &[(VertexIndex, VertexRecord)]) -> Vec<u8> {
    let mut out = Vec::new();
    encode_entries_into(entries, &mut out);
    out
}

/// The encoding of a whole map (a full-map packet for anti-entropy).
pub fn encode_map(map: &TopoMap) -> Vec<u8> {
    encode_entries(&map.entries())
}

/// An index component from its zigzag value, read from the varint at byte `offset`.
fn index_component(raw: u64, offset: usize) -> Result<i32, DecodeError> {
    i32::try_from(varint::unzigzag(raw)).map_err(|_| DecodeError::IndexOutOfRange { offset })
}

fn take_tick(bytes: &[u8], pos: &mut usize, base: u64) -> Result<u64, DecodeError> {
    let offset = *pos;
    let below = varint::take_u64(bytes, pos)?;
    base.checked_sub(below)
        .ok_or(DecodeError::TickOutOfRange { offset })
}

/// Reads map entries from the start of `bytes`; returns them and the number of bytes
/// consumed, so that other data may follow in the same packet.
pub fn decode_entries_prefix(
    bytes: &[u8],
) -> Result<(Vec<(VertexIndex, VertexRecord)>, usize), DecodeError> {
    let version = *bytes.first().ok_or(DecodeError::Truncated { offset: 0 })?;
    if version != FORMAT_VERSION {
        return Err(DecodeError::UnsupportedVersion { found: version });
    }
    let mut pos = 1;
    let count = varint::take_u64(bytes, &mut pos)?;
    let base = varint::take_u64(bytes, &mut pos)?;
    let remaining = bytes.len() - pos;
    let fits = usize::try_from(count)
        .ok()
        .filter(|&n| n <= remaining / MIN_ENTRY_BYTES);
    let Some(count) = fits else {
        return Err(DecodeError::TooManyEntries {
            claimed: count,
            remaining,
        });
    };
    let mut entries = Vec::with_capacity(count);
    for _ in 0..count {
        let start = pos;
        let head = varint::take_u64(bytes, &mut pos)?;
        let i = index_component(head >> 2, start)?;
        let j_start = pos;
        let j = index_component(varint::take_u64(bytes, &mut pos)?, j_start)?;
        let mut record = VertexRecord::DETECTED;
        if head & FLAG_VISIT != 0 {
            record.last_visit_tick = Some(take_tick(bytes, &mut pos, base)?);
        }
        if head & FLAG_GIVE_UP != 0 {
            record.given_up_tick = Some(take_tick(bytes, &mut pos, base)?);
        }
        entries.push((VertexIndex::new(i, j), record));
    }
    Ok((entries, pos))
}

/// Reads map entries that fill `bytes` exactly.
pub fn decode_entries(bytes: &[u8]) -> Result<Vec<(VertexIndex, VertexRecord)>, DecodeError> {
    let (entries, used) = decode_entries_prefix(bytes)?;
    match bytes.len() - used {
        0 => Ok(entries),
        extra => Err(DecodeError::TrailingBytes { extra }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_per_vertex_are_small() {
        let detected = [(VertexIndex::new(3, -5), VertexRecord::DETECTED)];
        // version + count + base + 2 bytes of entry.
        assert_eq!(encode_entries(&detected).len(), 3 + 2);
        let many: Vec<_> = (0..10)
            .map(|k| {
                (
                    VertexIndex::new(k, -k),
                    VertexRecord::visited(36_000 + k as u64),
                )
            })
            .collect();
        let bytes = encode_entries(&many);
        // Header: 1 + 1 + 3 bytes; entries: 2 index bytes + 1 tick-offset byte.
        assert_eq!(bytes.len(), 5 + 10 * 3);
        assert_eq!(decode_entries(&bytes), Ok(many));
    }

    #[test]
    fn bad_bytes_are_errors() {
        assert_eq!(
            decode_entries(&[]),
            Err(DecodeError::Truncated { offset: 0 })
        );
        assert_eq!(
            decode_entries(&[9]),
            Err(DecodeError::UnsupportedVersion { found: 9 })
        );
        assert!(matches!(
            decode_entries(&[1, 0xff, 0xff, 0xff, 0xff, 0x0f, 0]),
            Err(DecodeError::TooManyEntries { .. })
        ));
        assert!(matches!(
            decode_entries(&[
                1, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01
            ]),
            Err(DecodeError::VarintOverflow { .. })
        ));
        // One visited entry whose tick offset (5) exceeds the base tick (2).
        assert_eq!(
            decode_entries(&[1, 1, 2, 0b01, 0, 5]),
            Err(DecodeError::TickOutOfRange { offset: 5 })
        );
        // i = zigzag^-1(2^33) does not fit in i32.
        let mut bytes = vec![1, 1, 0];
        varint::put_u64(&mut bytes, 1 << 35);
        bytes.push(0);
        assert!(matches!(
            decode_entries(&bytes),
            Err(DecodeError::IndexOutOfRange { offset: 3 })
        ));
        let mut ok = encode_entries(&[(VertexIndex::ORIGIN, VertexRecord::DETECTED)]);
        ok.push(7);
        assert_eq!(
            decode_entries(&ok),
            Err(DecodeError::TrailingBytes { extra: 1 })
        );
    }

    #[test]
    fn varint_round_trips_extremes() {
        for v in [0, 1, 127, 128, 300, u64::MAX / 3, u64::MAX] {
            let mut out = Vec::new();
            varint::put_u64(&mut out, v);
            let mut pos = 0;
            assert_eq!(varint::take_u64(&out, &mut pos), Ok(v));
            assert_eq!(pos, out.len());
        }
        for v in [0, -1, 1, i64::MIN, i64::MAX, i64::from(i32::MIN)] {
            assert_eq!(varint::unzigzag(varint::zigzag(v)), v);
        }
    }
}
