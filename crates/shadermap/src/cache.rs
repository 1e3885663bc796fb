//! The concurrent tile cache (DESIGN.md §6, after OpenImageIO's ImageCache).
//!
//! Tiles live in a sharded hash map keyed by [`TileId`]. A request that misses inserts a
//! *pending* slot under the shard lock, releases the lock, and produces the tile itself; other
//! threads that want the same tile find the pending slot and wait on it. With an optional memory
//! budget, room for a new tile is made before it is produced by a clock (second-chance) sweep over
//! the resident tiles, skipping tiles whose "used" bit is set (clearing it) and tiles in use
//! (referenced outside the cache: by a sampler's micro-cache or a lookup in progress).
//!
//! Architecture invariant: each tile is produced at most once while it is resident; the only way
//! a tile is produced again is after it was evicted, and that is counted as a re-production.
//! Architecture invariant: no lock is held while a producer runs, and lock order is clock → shard
//! (the request path takes a shard lock alone, then the clock lock alone).
//! Architecture invariant: a producer that fails or panics poisons only its own tile, and only
//! once: the slot keeps the failure, so waiters and every later request get the stored error at
//! once without calling the producer again (a tile's content is a pure function of the tile, so a
//! retry would fail the same way, at full cost — an SL static phase spinning to fuel exhaustion).
//!
//! Samplers, the readers of this cache, are made by [`TileCache::sampler`] (in `sampler.rs`).

use crate::error::Error;
use crate::level::MapLevels;
use crate::map::{Producer, ShadermapDesc, TileGrid};
use crate::pyramid::Wrap;
use crate::share::{Neighbour, SharePlan};
use crate::stats::{CacheStats, Stats};
use crate::texels::Texels;
use crate::tile::{lane_padding, Tile};
use crate::tile_id::{TileId, MAX_MAPS};
use rustc_hash::{FxHashMap, FxHashSet, FxHasher};
use std::hash::{Hash, Hasher};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::Instant;

const SHARDS: usize = 64;

/// A handle to a registered shadermap; valid only for the cache that issued it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MapId(pub(crate) u32);

impl MapId {
    /// Registration index of the map.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Cache settings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CacheConfig {
    /// Most bytes of tile data to keep resident; `None` keeps every tile.
    pub budget_bytes: Option<usize>,
}

pub(crate) struct MapEntry {
    pub(crate) desc: ShadermapDesc,
    /// Read geometry of every level, for the sampler.
    pub(crate) levels: MapLevels,
    producer: Box<dyn Producer>,
}

enum Slot {
    Ready(Arc<Tile>),
    Pending(Arc<Pending>),
    /// The producer failed for this tile; never retried.
    Failed(Arc<Error>),
}

/// What a request for a tile gets: the tile, or its producer's failure (shared, so handing it to
/// every later request allocates nothing).
pub(crate) type TileResult = Result<Arc<Tile>, Arc<Error>>;

/// A tile being produced by one thread, awaited by others.
#[derive(Default)]
struct Pending {
    result: Mutex<Option<TileResult>>,
    done: Condvar,
}

impl Pending {
    fn complete(&self, r: TileResult) {
        *lock(&self.result) = Some(r);
        self.done.notify_all();
    }

    fn wait(&self) -> TileResult {
        let mut g = lock(&self.result);
        loop {
            if let Some(r) = g.as_ref() {
                return r.clone();
            }
            g = self.done.wait(g).unwrap_or_else(|e| e.into_inner());
        }
    }
}

/// Completes a pending slot with an error if the producing thread leaves without completing it,
/// so waiters never hang.
struct PendingGuard<'a> {
    cache: &'a TileCache,
    id: TileId,
    pending: Arc<Pending>,
    armed: bool,
}

impl Drop for PendingGuard<'_> {
    fn drop(&mut self) {
        if self.armed {
            lock(self.cache.shard(self.id)).remove(&self.id);
            self.pending.complete(Err(Arc::new(Error::ProducerFailed {
                map: self.cache.maps[self.id.map as usize].desc.name.clone(),
                tile: self.id,
                message: "the producing thread stopped before finishing the tile".into(),
            })));
        }
    }
}

/// Resident tiles in clock order, and the clock hand.
#[derive(Default)]
struct Clock {
    ring: Vec<TileId>,
    hand: usize,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The shared store of every shadermap's resident tiles.
pub struct TileCache {
    pub(crate) maps: Vec<MapEntry>,
    names: FxHashMap<String, MapId>,
    shards: Box<[Mutex<FxHashMap<TileId, Slot>>]>,
    clock: Mutex<Clock>,
    /// Every tile produced so far, to count re-productions (kept only under a budget).
    ever_produced: Mutex<FxHashSet<TileId>>,
    bytes: AtomicUsize,
    peak: AtomicUsize,
    budget: Option<usize>,
    frame: AtomicU32,
    merged: Mutex<Vec<Stats>>,
}

impl TileCache {
    /// An empty cache.
    pub fn new(config: CacheConfig) -> Self {
        TileCache {
            maps: Vec::new(),
            names: FxHashMap::default(),
            shards: (0..SHARDS).map(|_| Mutex::default()).collect(),
            clock: Mutex::default(),
            ever_produced: Mutex::default(),
            bytes: AtomicUsize::new(0),
            peak: AtomicUsize::new(0),
            budget: config.budget_bytes,
            frame: AtomicU32::new(0),
            merged: Mutex::default(),
        }
    }

    /// Register a shadermap with the producer that fills its tiles (its static phase).
    pub fn register(
        &mut self,
        desc: ShadermapDesc,
        producer: impl Producer + 'static,
    ) -> Result<MapId, Error> {
        if self.names.contains_key(&desc.name) {
            return Err(Error::DuplicateMap(desc.name));
        }
        if self.maps.len() >= MAX_MAPS {
            return Err(Error::TooManyMaps(MAX_MAPS));
        }
        let id = MapId(self.maps.len() as u32);
        self.names.insert(desc.name.clone(), id);
        self.maps.push(MapEntry {
            levels: MapLevels::new(id.0, &desc.pyramid),
            desc,
            producer: Box::new(producer),
        });
        lock(&self.merged).push(Stats::default());
        Ok(id)
    }

    /// The handle of a map by name.
    pub fn map_id(&self, name: &str) -> Result<MapId, Error> {
        self.names
            .get(name)
            .copied()
            .ok_or_else(|| Error::UnknownMap(name.to_string()))
    }

    /// The description of a map.
    pub fn desc(&self, map: MapId) -> Result<&ShadermapDesc, Error> {
        self.maps
            .get(map.index())
            .map(|m| &m.desc)
            .ok_or(Error::InvalidMapId(map.0))
    }

    /// Number of registered maps.
    pub fn map_count(&self) -> usize {
        self.maps.len()
    }

    /// Set the current frame; tiles produced from now on record it.
    pub fn set_frame(&self, frame: u32) {
        self.frame.store(frame, Ordering::Relaxed);
    }

    /// The current frame.
    #[inline]
    pub fn frame(&self) -> u32 {
        self.frame.load(Ordering::Relaxed)
    }

    /// Bytes of tile data resident now.
    pub fn current_bytes(&self) -> usize {
        self.bytes.load(Ordering::Relaxed)
    }

    /// Whether a tile is resident (produced and not evicted).
    pub fn is_resident(&self, id: TileId) -> bool {
        matches!(lock(self.shard(id)).get(&id), Some(Slot::Ready(_)))
    }

    /// A snapshot of the merged statistics (samplers add theirs when dropped or flushed).
    pub fn stats(&self) -> CacheStats {
        let per_map = lock(&self.merged).clone();
        let mut total = Stats::default();
        per_map.iter().for_each(|s| total.merge(s));
        CacheStats {
            map_names: self.maps.iter().map(|m| m.desc.name.clone()).collect(),
            per_map,
            total,
            current_bytes: self.current_bytes(),
            peak_bytes: self.peak.load(Ordering::Relaxed),
            resident_tiles: lock(&self.clock).ring.len(),
            budget_bytes: self.budget,
        }
    }

    pub(crate) fn merge_stats(&self, per_map: &[Stats]) {
        let mut merged = lock(&self.merged);
        for (m, s) in merged.iter_mut().zip(per_map) {
            m.merge(s);
        }
    }

    fn shard(&self, id: TileId) -> &Mutex<FxHashMap<TileId, Slot>> {
        let mut h = FxHasher::default();
        id.hash(&mut h);
        &self.shards[(h.finish() >> 32) as usize % SHARDS]
    }

    /// The tile `id`, producing it on this thread if no thread has. `per_map` is the requesting
    /// sampler's counters, indexed by map.
    pub(crate) fn get(&self, id: TileId, per_map: &mut [Stats]) -> TileResult {
        let stats = &mut per_map[id.map as usize];
        let pending = {
            let mut shard = lock(self.shard(id));
            match shard.get(&id) {
                Some(Slot::Ready(t)) => {
                    t.touch();
                    stats.cache_hits += 1;
                    return Ok(t.clone());
                }
                Some(Slot::Failed(e)) => return Err(e.clone()),
                Some(Slot::Pending(p)) => {
                    let p = p.clone();
                    drop(shard);
                    let start = Instant::now();
                    let result = p.wait();
                    stats.waits += 1;
                    stats.wait_ns += start.elapsed().as_nanos() as u64;
                    return result;
                }
                None => {
                    let p = Arc::new(Pending::default());
                    shard.insert(id, Slot::Pending(p.clone()));
                    p
                }
            }
        };
        stats.misses += 1;
        let mut guard = PendingGuard {
            cache: self,
            id,
            pending,
            armed: true,
        };
        let result = self.produce(id, per_map).map_err(Arc::new);
        let mut shard = lock(self.shard(id));
        match &result {
            Ok(tile) => {
                shard.insert(id, Slot::Ready(tile.clone()));
                drop(shard);
                lock(&self.clock).ring.push(id);
            }
            Err(e) => {
                shard.insert(id, Slot::Failed(e.clone()));
                drop(shard);
            }
        }
        guard.armed = false;
        guard.pending.complete(result.clone());
        result
    }

    /// Run the producer for one tile, outside any lock, after making room for it.
    fn produce(&self, id: TileId, per_map: &mut [Stats]) -> Result<Arc<Tile>, Error> {
        let entry = &self.maps[id.map as usize];
        let pyr = entry.desc.pyramid;
        let channels = entry.desc.channels.len();
        let grid = TileGrid::of_tile(&pyr, id.level, (id.tx, id.ty), channels);
        let bytes = pyr.tile_bytes(id.level, channels, entry.desc.precision);
        self.reserve(bytes, per_map);
        let stats = &mut per_map[id.map as usize];
        let len = grid.texels() * channels;
        let mut data = vec![0.0f32; len + lane_padding(channels)].into_boxed_slice();
        let frame = self.frame();
        let start = Instant::now();
        // A pointwise producer's tile copies what its neighbours of earlier frames hold.
        let (neighbours, plan) = if entry.producer.pointwise() {
            let neighbours = self.resident_neighbours(id);
            let plan = SharePlan::new(&grid, &neighbours);
            (neighbours, Some(plan))
        } else {
            (Vec::new(), None)
        };
        let outcome = catch_unwind(AssertUnwindSafe(|| match &plan {
            Some(plan) if plan.shared() > 0 => {
                let mut produced = vec![0.0f32; plan.produce.len() * channels];
                entry
                    .producer
                    .produce_texels(&grid, &plan.produce, &mut produced)?;
                plan.fill(channels, &neighbours, &produced, &mut data[..len]);
                Ok(())
            }
            _ => entry.producer.produce(&grid, &mut data[..len]),
        }));
        stats.produce_ns += start.elapsed().as_nanos() as u64;
        let message = match outcome {
            Ok(Ok(())) => None,
            Ok(Err(e)) => Some(e.to_string()),
            Err(panic) => Some(
                panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "the producer panicked".into()),
            ),
        };
        if let Some(message) = message {
            self.bytes.fetch_sub(bytes, Ordering::Relaxed);
            stats.producer_failures += 1;
            return Err(Error::ProducerFailed {
                map: entry.desc.name.clone(),
                tile: id,
                message,
            });
        }
        stats.tiles_produced[id.level as usize] += 1;
        let shared = plan.as_ref().map_or(0, SharePlan::shared);
        stats.texels_produced[id.level as usize] += (grid.texels() - shared) as u64;
        stats.texels_shared += shared as u64;
        // Without a budget nothing is evicted, so nothing can be produced twice: skip the set.
        if self.budget.is_some() && !lock(&self.ever_produced).insert(id) {
            stats.reproductions += 1;
        }
        let (data, overflows) = Texels::store(entry.desc.precision, data);
        stats.half_overflows += overflows;
        Ok(Arc::new(Tile {
            id,
            stride: grid.nx,
            channels,
            frame,
            used: Default::default(),
            data,
        }))
    }

    /// The tiles left of, right of, above and below `id` at its level (across a periodic edge,
    /// not across a clamped one) that were produced in an earlier frame and are resident. Not
    /// this frame's: which of those are resident yet depends on the threads' order, and a
    /// tile's count of static evaluations must not.
    fn resident_neighbours(&self, id: TileId) -> Vec<Neighbour> {
        let entry = &self.maps[id.map as usize];
        let pyr = &entry.desc.pyramid;
        let (w, h) = pyr.tiles(id.level);
        let step = |t: u32, d: i32, n: u32, wrap: Wrap| match wrap {
            Wrap::Periodic => Some((t as i32 + d).rem_euclid(n as i32) as u32),
            Wrap::Clamp => t.checked_add_signed(d).filter(|&t| t < n),
        };
        let at = [(-1, 0), (1, 0), (0, -1), (0, 1)]
            .into_iter()
            .filter_map(|(dx, dy)| {
                Some((
                    step(id.tx, dx, w, pyr.wrap_u)?,
                    step(id.ty, dy, h, pyr.wrap_v)?,
                ))
            });
        let (channels, frame) = (entry.desc.channels.len(), self.frame());
        at.filter(|&(tx, ty)| (tx, ty) != (id.tx, id.ty))
            .filter_map(|(tx, ty)| {
                let n = TileId { tx, ty, ..id };
                match lock(self.shard(n)).get(&n) {
                    Some(Slot::Ready(t)) if t.frame < frame => Some(t.clone()),
                    _ => None,
                }
                .map(|t| (TileGrid::of_tile(pyr, id.level, (tx, ty), channels), t))
            })
            .collect()
    }

    /// Account `bytes` for a tile about to be produced, evicting to stay within the budget.
    fn reserve(&self, bytes: usize, per_map: &mut [Stats]) {
        let now = self.bytes.fetch_add(bytes, Ordering::Relaxed) + bytes;
        if let Some(budget) = self.budget {
            if now > budget {
                self.evict_until(budget, per_map);
            }
        }
        self.peak.fetch_max(self.current_bytes(), Ordering::Relaxed);
    }

    /// Clock sweep: evict unused tiles not in use until resident bytes ≤ `target`, or until two
    /// full turns found nothing more to evict.
    fn evict_until(&self, target: usize, per_map: &mut [Stats]) {
        let mut clock = lock(&self.clock);
        let mut budget_steps = 2 * clock.ring.len();
        while self.current_bytes() > target && budget_steps > 0 && !clock.ring.is_empty() {
            budget_steps -= 1;
            let hand = clock.hand % clock.ring.len();
            let id = clock.ring[hand];
            let mut shard = lock(self.shard(id));
            let evict = match shard.get(&id) {
                Some(Slot::Ready(t)) => {
                    if t.used.swap(false, Ordering::Relaxed) {
                        false
                    } else {
                        Arc::strong_count(t) == 1
                    }
                }
                _ => false,
            };
            if evict {
                if let Some(Slot::Ready(t)) = shard.remove(&id) {
                    self.bytes.fetch_sub(t.bytes(), Ordering::Relaxed);
                }
                drop(shard);
                clock.ring.swap_remove(hand);
                clock.hand = hand;
                per_map[id.map as usize].evictions += 1;
            } else {
                clock.hand = hand + 1;
            }
        }
    }
}
