//! The topological map of Sect. 4.1 (Definitions 4.1–4.5) as a join semilattice, so that
//! robots' maps converge whatever the order, loss or duplication of map packets.
//!
//! A map is a set of detected vertices, each with a [`VertexRecord`]. Every field of the
//! record only grows (a `max`), so the merge of two maps, per vertex the field-wise max and
//! over vertices the union, is commutative, associative and idempotent. States the paper
//! changes back (patrolling "resets visited to unvisited", Sect. 4.3) are instead derived
//! from the grown fields and the current time ([`TopoMap::is_due`]), which keeps the laws.

use std::collections::BTreeMap;

use crate::index::VertexIndex;

/// The state of a detected vertex, ordered as the join orders it:
/// `Detected < GivenUp < Visited`.
///
/// GivenUp (the ET timeout of Sect. 4.1: a robot could not reach the vertex in time, so it
/// leaves the search) sits below Visited because a visit proves the vertex reachable: if
/// one robot gave up a vertex that another one reached, the team's map says "visited".
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum VertexState {
    /// In the map (Definition 4.2), never visited, still a target of rule (4).
    Detected,
    /// Abandoned after the ET timeout and never visited; no longer a target.
    GivenUp,
    /// Stood on by some robot (`V_τ = 1`, Definition 4.5).
    Visited,
}

/// What the team knows about one detected vertex. Each field is a max-semilattice
/// (`None < Some(t)`, larger ticks later); [`VertexRecord::join`] is the field-wise max.
///
/// Ticks are the lockstep tick counter, which all robots share. Any combination of fields
/// is meaningful, so the fields are public.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct VertexRecord {
    /// The latest tick at which some robot reached the vertex.
    pub last_visit_tick: Option<u64>,
    /// The latest tick at which some robot gave the vertex up.
    pub given_up_tick: Option<u64>,
}

impl VertexRecord {
    /// Detected only: the bottom of the per-vertex order.
    pub const DETECTED: VertexRecord = VertexRecord {
        last_visit_tick: None,
        given_up_tick: None,
    };

    /// Visited at `tick`.
    pub const fn visited(tick: u64) -> Self {
        Self {
            last_visit_tick: Some(tick),
            given_up_tick: None,
        }
    }

    /// Given up at `tick`.
    pub const fn given_up(tick: u64) -> Self {
        Self {
            last_visit_tick: None,
            given_up_tick: Some(tick),
        }
    }

    /// The derived state; monotone: `a ≤ b` implies `a.state() ≤ b.state()`.
    pub fn state(&self) -> VertexState {
        if self.last_visit_tick.is_some() {
            VertexState::Visited
        } else if self.given_up_tick.is_some() {
            VertexState::GivenUp
        } else {
            VertexState::Detected
        }
    }

    /// The least upper bound: field-wise max.
    pub fn join(&self, other: &VertexRecord) -> VertexRecord {
        VertexRecord {
            last_visit_tick: self.last_visit_tick.max(other.last_visit_tick),
            given_up_tick: self.given_up_tick.max(other.given_up_tick),
        }
    }

    /// The semilattice order: `self ≤ other` iff joining `self` into `other` changes nothing.
    pub fn leq(&self, other: &VertexRecord) -> bool {
        self.join(other) == *other
    }

    /// Patrol (Sect. 4.3): visited, the last visit at least `period_ticks` before
    /// `now_tick`, and not given up within the last period after that visit (so a robot
    /// that could not reach a due vertex does not send the team back at once).
    pub fn is_due(&self, now_tick: u64, period_ticks: u64) -> bool {
        let Some(visit) = self.last_visit_tick else {
            return false;
        };
        let old = |t: u64| now_tick.saturating_sub(t) >= period_ticks;
        old(visit)
            && match self.given_up_tick {
                Some(gave_up) if gave_up >= visit => old(gave_up),
                _ => true,
            }
    }

    /// An order-independent fingerprint contribution of this entry (see [`TopoMap::digest`]).
    fn fingerprint(&self, idx: VertexIndex) -> u64 {
        let tick_word = |t: Option<u64>| t.map_or(0, |t| mix(t ^ 0x5bd1_e995_0000_0001));
        // The index packs losslessly into 64 bits; the ticks are mixed in separately so
        // that an entry's fields cannot cancel each other.
        let key = (u64::from(idx.i as u32) << 32) | u64::from(idx.j as u32);
        let h = mix(key ^ 0x243f_6a88_85a3_08d3);
        let h = mix(h ^ tick_word(self.last_visit_tick));
        mix(h.rotate_left(17) ^ tick_word(self.given_up_tick))
    }
}

/// The splitmix64 finaliser: a fixed, portable 64-bit mixing function.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The vertices whose record changed in one operation, sorted, without duplicates; the
/// content of the delta a robot relays after merging a packet.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ChangeSet {
    changed: Vec<VertexIndex>,
}

impl ChangeSet {
    fn from_unsorted(mut changed: Vec<VertexIndex>) -> Self {
        changed.sort_unstable();
        changed.dedup();
        Self { changed }
    }

    pub fn is_empty(&self) -> bool {
        self.changed.is_empty()
    }

    pub fn len(&self) -> usize {
        self.changed.len()
    }

    pub fn contains(&self, idx: VertexIndex) -> bool {
        self.changed.binary_search(&idx).is_ok()
    }

    pub fn iter(&self) -> impl Iterator<Item = VertexIndex> + '_ {
        self.changed.iter().copied()
    }

    pub fn as_slice(&self) -> &[VertexIndex] {
        &self.changed
    }

    /// Adds the vertices of `other` (e.g. to accumulate changes between two broadcasts).
    pub fn extend(&mut self, other: &ChangeSet) {
        let mut all = std::mem::take(&mut self.changed);
        all.extend_from_slice(&other.changed);
        *self = Self::from_unsorted(all);
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Slot {
    record: VertexRecord,
    /// The local change counter value of this entry's latest change.
    version: u64,
}

/// A robot's topological map `M_i(k)` (Definition 4.4): detected vertices with their
/// records, merged by [`TopoMap::join`].
///
/// Besides the content the map keeps local bookkeeping for incremental sharing: a change
/// counter ([`TopoMap::version`]) and, per vertex, the counter value of its latest change,
/// so [`TopoMap::delta_since`] lists what changed since the last broadcast, and a digest of
/// the content for anti-entropy. Equality compares the content only. Iteration is by index
/// order (a `BTreeMap`), so every output is deterministic.
#[derive(Debug, Clone, Default)]
pub struct TopoMap {
    slots: BTreeMap<VertexIndex, Slot>,
    /// version → vertex, holding only each vertex's latest version.
    log: BTreeMap<u64, VertexIndex>,
    version: u64,
    digest: u64,
}

impl PartialEq for TopoMap {
    fn eq(&self, other: &Self) -> bool {
        self.slots.len() == other.slots.len()
            && self
                .slots
                .iter()
                .zip(other.slots.iter())
                .all(|((ia, a), (ib, b))| ia == ib && a.record == b.record)
    }
}

impl Eq for TopoMap {}

impl TopoMap {
    pub fn new() -> Self {
        Self::default()
    }

    /// A map holding the given entries (joined, so duplicates are fine).
    pub fn from_entries(entries: impl IntoIterator<Item = (VertexIndex, VertexRecord)>) -> Self {
        let mut map = Self::new();
        map.join_entries(entries);
        map
    }

    /// Number of detected vertices.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    pub fn contains(&self, idx: VertexIndex) -> bool {
        self.slots.contains_key(&idx)
    }

    pub fn get(&self, idx: VertexIndex) -> Option<&VertexRecord> {
        self.slots.get(&idx).map(|s| &s.record)
    }

    pub fn state(&self, idx: VertexIndex) -> Option<VertexState> {
        self.get(idx).map(VertexRecord::state)
    }

    /// All entries in index order.
    pub fn iter(&self) -> impl Iterator<Item = (VertexIndex, &VertexRecord)> + '_ {
        self.slots.iter().map(|(idx, s)| (*idx, &s.record))
    }

    /// All entries in index order, as owned pairs (a full-map packet's content).
    pub fn entries(&self) -> Vec<(VertexIndex, VertexRecord)> {
        self.iter().map(|(idx, r)| (idx, *r)).collect()
    }

    /// The vertices in the given state, in index order.
    pub fn in_state(&self, state: VertexState) -> impl Iterator<Item = VertexIndex> + '_ {
        self.iter()
            .filter(move |(_, r)| r.state() == state)
            .map(|(idx, _)| idx)
    }

    /// `M̂_i(k)` of rule (4): the detected vertices nobody visited or gave up.
    pub fn unvisited(&self) -> impl Iterator<Item = VertexIndex> + '_ {
        self.in_state(VertexState::Detected)
    }

    /// Whether any vertex is still a target of rule (4) (the `explore` stop test).
    pub fn has_unvisited(&self) -> bool {
        self.unvisited().next().is_some()
    }

    /// Patrol: whether vertex `idx` is due again (see [`VertexRecord::is_due`]); `false`
    /// for a vertex not in the map.
    pub fn is_due(&self, idx: VertexIndex, now_tick: u64, period_ticks: u64) -> bool {
        self.get(idx)
            .is_some_and(|r| r.is_due(now_tick, period_ticks))
    }

    /// Patrol: all vertices due again, in index order.
    pub fn due(&self, now_tick: u64, period_ticks: u64) -> impl Iterator<Item = VertexIndex> + '_ {
        self.iter()
            .filter(move |(_, r)| r.is_due(now_tick, period_ticks))
            .map(|(idx, _)| idx)
    }

    /// Joins one record into the map; returns whether the map changed.
    ///
    /// All mutation goes through here, so the change log and digest stay consistent.
    pub fn merge_record(&mut self, idx: VertexIndex, record: VertexRecord) -> bool {
        let old = self.slots.get(&idx).copied();
        let joined = old.map_or(record, |s| s.record.join(&record));
        if old.is_some_and(|s| s.record == joined) {
            return false;
        }
        self.version += 1;
        if let Some(s) = old {
            self.log.remove(&s.version);
            self.digest = self.digest.wrapping_sub(s.record.fingerprint(idx));
        }
        self.digest = self.digest.wrapping_add(joined.fingerprint(idx));
        self.log.insert(self.version, idx);
        self.slots.insert(
            idx,
            Slot {
                record: joined,
                version: self.version,
            },
        );
        true
    }

    /// Map making (Sect. 4.1): adds a free vertex found by the sonar. Returns whether it
    /// was new.
    pub fn insert_detected(&mut self, idx: VertexIndex) -> bool {
        self.merge_record(idx, VertexRecord::DETECTED)
    }

    /// A robot reached `idx` at `tick` (adds the vertex if it was not in the map).
    pub fn mark_visited(&mut self, idx: VertexIndex, tick: u64) -> bool {
        self.merge_record(idx, VertexRecord::visited(tick))
    }

    /// A robot gave `idx` up at `tick` (the ET rule of Sect. 4.1).
    pub fn give_up(&mut self, idx: VertexIndex, tick: u64) -> bool {
        self.merge_record(idx, VertexRecord::given_up(tick))
    }

    /// Joins received entries (a delta or a full map); returns the vertices that changed,
    /// which are exactly what to relay (Sect. 4.1: every robot is a hub). Entries that
    /// change nothing are not relayed, so relaying stops by itself.
    pub fn join_entries(
        &mut self,
        entries: impl IntoIterator<Item = (VertexIndex, VertexRecord)>,
    ) -> ChangeSet {
        let changed = entries
            .into_iter()
            .filter(|(idx, r)| self.merge_record(*idx, *r))
            .map(|(idx, _)| idx)
            .collect();
        ChangeSet::from_unsorted(changed)
    }

    /// Joins another map into this one (the least upper bound of the two contents).
    pub fn join(&mut self, other: &TopoMap) -> ChangeSet {
        self.join_entries(other.iter().map(|(idx, r)| (idx, *r)))
    }

    /// The same content under other vertex names (after re-expressing the grid, see
    /// [`crate::Grid::reexpressed_near`]). The result's change log starts afresh with every
    /// vertex changed, so a following [`TopoMap::delta_since`]`(0)` lists the whole map.
    pub fn reindexed(&self, rename: &crate::IndexMap) -> TopoMap {
        TopoMap::from_entries(self.iter().map(|(idx, r)| (rename.apply(idx), *r)))
    }

    /// The local change counter: increases by one with every change. Remember it after a
    /// broadcast and pass it to [`TopoMap::delta_since`] before the next.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// The vertices changed after counter value `version`, in index order.
    pub fn changed_since(&self, version: u64) -> ChangeSet {
        let changed = self
            .log
            .range(version.saturating_add(1)..)
            .map(|(_, idx)| *idx)
            .collect();
        ChangeSet::from_unsorted(changed)
    }

    /// The current records of the vertices changed after `version`, in index order: the
    /// delta to broadcast. Its cost is proportional to the number of changes.
    pub fn delta_since(&self, version: u64) -> Vec<(VertexIndex, VertexRecord)> {
        self.entries_of(&self.changed_since(version))
    }

    /// The current records of the given vertices (those in the map), in index order.
    pub fn entries_of(&self, changes: &ChangeSet) -> Vec<(VertexIndex, VertexRecord)> {
        changes
            .iter()
            .filter_map(|idx| self.get(idx).map(|r| (idx, *r)))
            .collect()
    }

    /// An order-independent 64-bit fingerprint of the content (the wrapping sum of a hash
    /// per entry), maintained incrementally. Equal maps have equal digests, on any robot;
    /// robots exchange digests and send a full map when they differ (anti-entropy).
    pub fn digest(&self) -> u64 {
        self.digest
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visit_beats_give_up_and_detection() {
        let v = VertexIndex::new(1, 2);
        let mut a = TopoMap::new();
        assert!(a.insert_detected(v));
        assert!(!a.insert_detected(v));
        assert!(a.give_up(v, 10));
        assert_eq!(a.state(v), Some(VertexState::GivenUp));
        assert!(a.mark_visited(v, 5));
        assert_eq!(a.state(v), Some(VertexState::Visited));
        assert!(!a.mark_visited(v, 4));
        assert_eq!(a.get(v).and_then(|r| r.last_visit_tick), Some(5));
    }

    #[test]
    fn delta_tracks_latest_changes_only() {
        let mut m = TopoMap::new();
        m.insert_detected(VertexIndex::new(0, 0));
        m.insert_detected(VertexIndex::new(0, 1));
        let sent = m.version();
        m.mark_visited(VertexIndex::new(0, 0), 3);
        m.insert_detected(VertexIndex::new(5, 5));
        let delta = m.delta_since(sent);
        assert_eq!(
            delta,
            vec![
                (VertexIndex::new(0, 0), VertexRecord::visited(3)),
                (VertexIndex::new(5, 5), VertexRecord::DETECTED),
            ]
        );
        assert!(m.delta_since(m.version()).is_empty());
        assert_eq!(m.delta_since(0).len(), 3);
    }

    #[test]
    fn digest_is_content_only() {
        let a = TopoMap::from_entries([
            (VertexIndex::new(0, 0), VertexRecord::visited(3)),
            (VertexIndex::new(1, 0), VertexRecord::DETECTED),
        ]);
        let mut b = TopoMap::new();
        b.insert_detected(VertexIndex::new(1, 0));
        b.insert_detected(VertexIndex::new(0, 0));
        assert_ne!(a.digest(), b.digest());
        b.mark_visited(VertexIndex::new(0, 0), 3);
        assert_eq!(a, b);
        assert_eq!(a.digest(), b.digest());
        assert_eq!(TopoMap::new().digest(), 0);
    }

    #[test]
    fn patrol_due_after_period_and_after_give_up_period() {
        let r = VertexRecord::visited(100);
        assert!(!r.is_due(150, 100));
        assert!(r.is_due(200, 100));
        let gave_up_later = r.join(&VertexRecord::given_up(180));
        assert!(!gave_up_later.is_due(200, 100));
        assert!(gave_up_later.is_due(280, 100));
        let gave_up_before = r.join(&VertexRecord::given_up(50));
        assert!(gave_up_before.is_due(200, 100));
        assert!(!VertexRecord::given_up(1).is_due(1000, 10));
        assert!(!VertexRecord::DETECTED.is_due(1000, 10));
    }
}
