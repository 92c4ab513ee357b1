//! The bytes a packet really travels as: a small header, the controller's payload and a
//! CRC-32 checksum. The medium only ever delivers payloads whose checksum verifies, so a
//! corrupted packet is dropped and counted instead of reaching a controller as garbage.

use trisearch_control::RobotId;

/// Header: sender id (u32), sequence number (u32), payload length (u16).
const HEADER_BYTES: usize = 10;
const CHECKSUM_BYTES: usize = 4;

/// Bytes a frame adds around a payload; they count against bandwidth like the payload.
pub const FRAME_OVERHEAD_BYTES: usize = HEADER_BYTES + CHECKSUM_BYTES;

/// Largest payload a frame can carry.
pub const MAX_PAYLOAD_BYTES: usize = u16::MAX as usize;

/// Serializes a payload into a frame. Payloads longer than [`MAX_PAYLOAD_BYTES`] are
/// refused by the caller before they get here.
pub fn encode(sender: RobotId, sequence: u32, payload: &[u8]) -> Vec<u8> {
    let length = u16::try_from(payload.len()).unwrap_or(u16::MAX);
    let mut bytes = Vec::with_capacity(FRAME_OVERHEAD_BYTES + payload.len());
    bytes.extend_from_slice(&sender.to_le_bytes());
    bytes.extend_from_slice(&sequence.to_le_bytes());
    bytes.extend_from_slice(&length.to_le_bytes());
    bytes.extend_from_slice(&payload[..usize::from(length)]);
    let checksum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes
}

/// A frame that passed its checksum.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodedFrame {
    pub sender: RobotId,
    pub sequence: u32,
    pub payload: Vec<u8>,
}

/// Checks and parses a frame; `None` when it is truncated, inconsistent or fails its
/// checksum.
pub fn decode(bytes: &[u8]) -> Option<DecodedFrame> {
    if bytes.len() < FRAME_OVERHEAD_BYTES {
        return None;
    }
    let (body, checksum) = bytes.split_at(bytes.len() - CHECKSUM_BYTES);
    let expected = u32::from_le_bytes(checksum.try_into().ok()?);
    if crc32fast::hash(body) != expected {
        return None;
    }
    let sender = u32::from_le_bytes(body[0..4].try_into().ok()?);
    let sequence = u32::from_le_bytes(body[4..8].try_into().ok()?);
    let length = usize::from(u16::from_le_bytes(body[8..10].try_into().ok()?));
    let payload = &body[HEADER_BYTES..];
    (payload.len() == length).then(|| DecodedFrame {
        sender,
        sequence,
        payload: payload.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_sender_sequence_and_payload() {
        let frame = encode(7, 42, b"hello map");
        assert_eq!(frame.len(), FRAME_OVERHEAD_BYTES + 9);
        let decoded = decode(&frame).expect("valid frame decodes");
        assert_eq!(decoded.sender, 7);
        assert_eq!(decoded.sequence, 42);
        assert_eq!(decoded.payload, b"hello map");
    }

    #[test]
    fn every_single_bit_flip_is_detected() {
        let frame = encode(3, 9, &[1, 2, 3, 4, 5, 6, 7, 8]);
        for bit in 0..frame.len() * 8 {
            let mut corrupted = frame.clone();
            corrupted[bit / 8] ^= 1 << (bit % 8);
            assert!(
                decode(&corrupted).is_none(),
                "bit {bit} flip went undetected"
            );
        }
    }

    #[test]
    fn truncated_frames_are_rejected() {
        let frame = encode(1, 1, b"abc");
        for len in 0..frame.len() {
            assert!(
                decode(&frame[..len]).is_none(),
                "truncated to {len} accepted"
            );
        }
    }
}
