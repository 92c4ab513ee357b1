//! Property tests of the topological map: join laws, convergence of replicas under
//! delta loss, duplication and reordering, relaying, digests, and the packet encoding.

use proptest::prelude::*;
use trisearch_lattice::{
    ChangeSet, IndexMap, TopoMap, VertexIndex, VertexRecord, decode_entries, decode_entries_prefix,
    encode_entries, encode_map,
};

fn small_index() -> impl Strategy<Value = VertexIndex> {
    (-4i32..=4, -4i32..=4).prop_map(|(i, j)| VertexIndex::new(i, j))
}

fn record() -> impl Strategy<Value = VertexRecord> {
    (
        proptest::option::of(0u64..50),
        proptest::option::of(0u64..50),
    )
        .prop_map(|(last_visit_tick, given_up_tick)| VertexRecord {
            last_visit_tick,
            given_up_tick,
        })
}

fn small_map() -> impl Strategy<Value = TopoMap> {
    proptest::collection::vec((small_index(), record()), 0..30).prop_map(TopoMap::from_entries)
}

fn joined(a: &TopoMap, b: &TopoMap) -> TopoMap {
    let mut out = a.clone();
    out.join(b);
    out
}

/// One thing that happens in a simulated team of replicas.
#[derive(Debug, Clone)]
enum Event {
    /// A robot's own map update.
    Local {
        robot: usize,
        idx: VertexIndex,
        record: VertexRecord,
    },
    /// A robot broadcasts its changes since its previous broadcast to every other robot.
    Broadcast { robot: usize },
    /// The medium handles the queued message at position `pick` (modulo the queue length):
    /// delivers it, drops it, or delivers it and keeps a duplicate queued.
    Medium { pick: usize, fate: u8 },
}

fn event(robots: usize) -> impl Strategy<Value = Event> {
    prop_oneof![
        3 => (0..robots, small_index(), record())
            .prop_map(|(robot, idx, record)| Event::Local { robot, idx, record }),
        2 => (0..robots).prop_map(|robot| Event::Broadcast { robot }),
        4 => (any::<usize>(), 0u8..3).prop_map(|(pick, fate)| Event::Medium { pick, fate }),
    ]
}

const ROBOTS: usize = 4;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn join_is_commutative(a in small_map(), b in small_map()) {
        let (ab, ba) = (joined(&a, &b), joined(&b, &a));
        prop_assert_eq!(ab.digest(), ba.digest());
        prop_assert_eq!(ab, ba);
    }

    #[test]
    fn join_is_associative(a in small_map(), b in small_map(), c in small_map()) {
        prop_assert_eq!(joined(&joined(&a, &b), &c), joined(&a, &joined(&b, &c)));
    }

    #[test]
    fn join_is_idempotent_and_an_upper_bound(a in small_map(), b in small_map()) {
        let mut again = a.clone();
        prop_assert!(again.join(&a).is_empty());
        prop_assert_eq!(&again, &a);
        let ab = joined(&a, &b);
        for (idx, r) in a.iter().chain(b.iter()) {
            let top = ab.get(idx);
            prop_assert!(top.is_some_and(|t| r.leq(t)));
            prop_assert!(top.is_some_and(|t| r.state() <= t.state()), "state order is monotone");
        }
        prop_assert_eq!(ab.len(), a.iter().chain(b.iter()).map(|(i, _)| i).collect::<std::collections::BTreeSet<_>>().len());
    }

    #[test]
    fn change_set_lists_exactly_the_changed_vertices(a in small_map(), b in small_map()) {
        let mut merged = a.clone();
        let before = merged.version();
        let changes = merged.join(&b);
        for (idx, r) in merged.iter() {
            prop_assert_eq!(changes.contains(idx), a.get(idx) != Some(r));
        }
        prop_assert_eq!(merged.changed_since(before), changes.clone());
        prop_assert_eq!(merged.delta_since(before), merged.entries_of(&changes));
    }

    #[test]
    fn reindexing_a_map_is_reversible(m in small_map(), rot in 0u8..6, oi in -100i32..100, oj in -100i32..100) {
        let rename = IndexMap { rotation_sixths: rot, offset: VertexIndex::new(oi, oj) };
        let there = m.reindexed(&rename);
        prop_assert_eq!(there.len(), m.len());
        for (idx, r) in m.iter() {
            prop_assert_eq!(there.get(rename.apply(idx)), Some(r));
        }
        prop_assert_eq!(there.reindexed(&rename.inverse()), m);
    }

    #[test]
    fn digest_is_incremental_and_content_only(entries in proptest::collection::vec((small_index(), record()), 0..40)) {
        let forward = TopoMap::from_entries(entries.clone());
        let backward = TopoMap::from_entries(entries.iter().rev().copied());
        prop_assert_eq!(forward.digest(), backward.digest());
        prop_assert_eq!(&forward, &backward);
        // A map rebuilt from its own entries has the same digest as one built step by step.
        prop_assert_eq!(TopoMap::from_entries(forward.entries()).digest(), forward.digest());
    }

    #[test]
    fn replicas_converge_after_lossy_deltas_and_one_full_sync(
        events in proptest::collection::vec(event(ROBOTS), 0..200),
    ) {
        let mut maps = vec![TopoMap::new(); ROBOTS];
        let mut sent_version = [0u64; ROBOTS];
        let mut truth = TopoMap::new();
        let mut queue: Vec<(usize, Vec<(VertexIndex, VertexRecord)>)> = Vec::new();
        for e in events {
            match e {
                Event::Local { robot, idx, record } => {
                    maps[robot].merge_record(idx, record);
                    truth.merge_record(idx, record);
                }
                Event::Broadcast { robot } => {
                    let delta = maps[robot].delta_since(sent_version[robot]);
                    sent_version[robot] = maps[robot].version();
                    // Deltas travel encoded, as on the radio.
                    let bytes = encode_entries(&delta);
                    let decoded = decode_entries(&bytes);
                    prop_assert_eq!(decoded.as_ref(), Ok(&delta));
                    for to in (0..ROBOTS).filter(|&to| to != robot) {
                        queue.push((to, delta.clone()));
                    }
                }
                Event::Medium { pick, fate } => {
                    if queue.is_empty() {
                        continue;
                    }
                    let k = pick % queue.len();
                    let (to, delta) = if fate == 2 { queue[k].clone() } else { queue.swap_remove(k) };
                    if fate != 0 {
                        maps[to].join_entries(delta);
                    }
                }
            }
            // Safety: no replica ever knows more than the team's joined updates.
            for m in &maps {
                for (idx, r) in m.iter() {
                    prop_assert!(truth.get(idx).is_some_and(|t| r.leq(t)));
                }
            }
        }
        // Anti-entropy: each robot sends its full map once, in any order; nothing lost.
        let snapshots: Vec<Vec<u8>> = maps.iter().map(encode_map).collect();
        for (from, bytes) in snapshots.iter().enumerate() {
            let entries = decode_entries(bytes);
            prop_assert!(entries.is_ok());
            for to in (0..ROBOTS).filter(|&to| to != from) {
                maps[to].join_entries(entries.clone().unwrap_or_default());
            }
        }
        for m in &maps {
            prop_assert_eq!(m.digest(), truth.digest());
            prop_assert_eq!(m, &truth);
        }
    }

    #[test]
    fn relaying_deltas_along_a_chain_converges_without_full_sync(
        updates in proptest::collection::vec((0..ROBOTS, small_index(), record()), 0..60),
    ) {
        // Robots in a line 0 - 1 - 2 - 3, each hearing only its neighbours (Sect. 4.1: every
        // robot is a hub). A robot relays whatever changed in its map, received or its own.
        let mut maps = vec![TopoMap::new(); ROBOTS];
        let mut truth = TopoMap::new();
        for (robot, idx, record) in updates {
            maps[robot].merge_record(idx, record);
            truth.merge_record(idx, record);
        }
        let mut sent_version = [0u64; ROBOTS];
        let mut rounds = 0;
        loop {
            let deltas: Vec<_> = (0..ROBOTS)
                .map(|r| {
                    let d = maps[r].delta_since(sent_version[r]);
                    sent_version[r] = maps[r].version();
                    d
                })
                .collect();
            if deltas.iter().all(Vec::is_empty) {
                break;
            }
            for (from, delta) in deltas.iter().enumerate() {
                for to in [from.wrapping_sub(1), from + 1] {
                    if let Some(m) = maps.get_mut(to) {
                        m.join_entries(delta.iter().copied());
                    }
                }
            }
            rounds += 1;
            prop_assert!(rounds <= 2 * ROBOTS, "relaying did not quiesce");
        }
        for m in &maps {
            prop_assert_eq!(m, &truth);
        }
    }

    #[test]
    fn encoding_round_trips(
        entries in proptest::collection::vec(
            (any::<(i32, i32)>(), proptest::option::of(any::<u64>()), proptest::option::of(any::<u64>())),
            0..50,
        ),
        trailer in proptest::collection::vec(any::<u8>(), 0..8),
    ) {
        let entries: Vec<_> = entries
            .into_iter()
            .map(|((i, j), v, g)| (VertexIndex::new(i, j), VertexRecord { last_visit_tick: v, given_up_tick: g }))
            .collect();
        let mut bytes = encode_entries(&entries);
        let len = bytes.len();
        prop_assert_eq!(decode_entries(&bytes), Ok(entries.clone()));
        bytes.extend_from_slice(&trailer);
        prop_assert_eq!(decode_entries_prefix(&bytes), Ok((entries, len)));
    }

    #[test]
    fn decoding_random_bytes_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let _ = decode_entries(&bytes);
        let mut versioned = bytes;
        versioned.insert(0, trisearch_lattice::codec::FORMAT_VERSION);
        if let Ok(entries) = decode_entries(&versioned) {
            // Whatever decodes is a valid map and re-encodes to something that decodes alike.
            prop_assert_eq!(decode_entries(&encode_entries(&entries)), Ok(entries));
        }
    }

    #[test]
    fn decoding_corrupted_encodings_never_panics(
        m in small_map(), flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..6),
    ) {
        let mut bytes = encode_map(&m);
        for (at, x) in flips {
            let k = at % bytes.len();
            bytes[k] ^= x;
        }
        let _ = decode_entries(&bytes);
        let cut = bytes.len() / 2;
        let _ = decode_entries(&bytes[..cut]);
    }
}

#[test]
fn change_sets_accumulate() {
    let mut a = TopoMap::new();
    let mut pending = ChangeSet::default();
    pending.extend(&a.join_entries([(VertexIndex::new(2, 2), VertexRecord::DETECTED)]));
    pending.extend(&a.join_entries([
        (VertexIndex::new(0, 0), VertexRecord::visited(4)),
        (VertexIndex::new(2, 2), VertexRecord::DETECTED),
    ]));
    assert_eq!(
        pending.as_slice(),
        &[VertexIndex::new(0, 0), VertexIndex::new(2, 2)]
    );
}
