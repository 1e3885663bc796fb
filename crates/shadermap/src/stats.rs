//! Exact statistics, counted per thread and merged (DESIGN.md §6), printed like OpenImageIO's
//! `getstats`.
//!
//! Each [`crate::Sampler`] counts into plain integers it owns (no atomics on the hot path) and adds
//! them into the cache's totals when dropped or flushed, so the merged counts are exact for any
//! number of threads. Average anisotropy `A` (paper Table 3) is `probes / lookups`.

use crate::tile_id::MAX_LEVELS;
use std::fmt;
use std::time::Duration;

/// Counters for one map (or, merged, for a whole cache).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stats {
    /// Filter lookups (one per dynamic-phase read of a map).
    pub lookups: u64,
    /// Trilinear probes taken by FELINE and trilinear lookups; texels read by EWA and point.
    pub probes: u64,
    /// Tile requests answered by the thread's micro-cache.
    pub micro_hits: u64,
    /// Tile requests answered by a resident tile in the shared cache.
    pub cache_hits: u64,
    /// Tile requests that waited for another thread producing the same tile.
    pub waits: u64,
    /// Wall time those requests waited, in nanoseconds: a thread idle on another's production.
    pub wait_ns: u64,
    /// Tile requests that produced the tile (misses).
    pub misses: u64,
    /// Tiles produced, per level.
    pub tiles_produced: [u64; MAX_LEVELS],
    /// Texels produced (static-phase evaluations), per level.
    pub texels_produced: [u64; MAX_LEVELS],
    /// Texels of produced tiles copied instead of produced: from neighbouring tiles of earlier
    /// frames, or within the tile where a clamped edge's apron repeats its last column or row
    /// (pointwise producers only; see [`crate::Producer::pointwise`]).
    pub texels_shared: u64,
    /// Finite channel values a half map's tiles stored as ±∞ (beyond half's ±65504: such a
    /// map's static phase wants float; see [`crate::TexelPrecision`]).
    pub half_overflows: u64,
    /// Tiles produced again after having been evicted.
    pub reproductions: u64,
    /// Tiles evicted to stay within the memory budget.
    pub evictions: u64,
    /// Producer calls that failed or panicked.
    pub producer_failures: u64,
    /// Wall time spent inside producers, in nanoseconds.
    pub produce_ns: u64,
}

impl Default for Stats {
    fn default() -> Self {
        Stats {
            lookups: 0,
            probes: 0,
            micro_hits: 0,
            cache_hits: 0,
            waits: 0,
            wait_ns: 0,
            misses: 0,
            tiles_produced: [0; MAX_LEVELS],
            texels_produced: [0; MAX_LEVELS],
            texels_shared: 0,
            half_overflows: 0,
            reproductions: 0,
            evictions: 0,
            producer_failures: 0,
            produce_ns: 0,
        }
    }
}

impl Stats {
    /// Add another set of counters into this one.
    pub fn merge(&mut self, o: &Stats) {
        self.lookups += o.lookups;
        self.probes += o.probes;
        self.micro_hits += o.micro_hits;
        self.cache_hits += o.cache_hits;
        self.waits += o.waits;
        self.wait_ns += o.wait_ns;
        self.misses += o.misses;
        for l in 0..MAX_LEVELS {
            self.tiles_produced[l] += o.tiles_produced[l];
            self.texels_produced[l] += o.texels_produced[l];
        }
        self.texels_shared += o.texels_shared;
        self.half_overflows += o.half_overflows;
        self.reproductions += o.reproductions;
        self.evictions += o.evictions;
        self.producer_failures += o.producer_failures;
        self.produce_ns += o.produce_ns;
    }

    /// Tiles produced over all levels.
    pub fn tiles(&self) -> u64 {
        self.tiles_produced.iter().sum()
    }

    /// Texels produced over all levels: the static-phase evaluations of paper Table 1.
    pub fn texels(&self) -> u64 {
        self.texels_produced.iter().sum()
    }

    /// Mean probes per lookup: the average anisotropy `A` (0 when there were no lookups).
    pub fn mean_probes(&self) -> f64 {
        ratio(self.probes, self.lookups)
    }

    /// Tile requests of any outcome.
    pub fn tile_requests(&self) -> u64 {
        self.micro_hits + self.cache_hits + self.waits + self.misses
    }

    /// Time spent producing tiles.
    pub fn produce_time(&self) -> Duration {
        Duration::from_nanos(self.produce_ns)
    }

    /// Time tile requests spent waiting for other threads' production.
    pub fn wait_time(&self) -> Duration {
        Duration::from_nanos(self.wait_ns)
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

fn percent(a: u64, b: u64) -> f64 {
    100.0 * ratio(a, b)
}

/// A snapshot of a cache's statistics: merged counters per map and in total, plus memory.
#[derive(Debug, Clone, PartialEq)]
pub struct CacheStats {
    /// Map names, in registration order.
    pub map_names: Vec<String>,
    /// Counters per map, in registration order.
    pub per_map: Vec<Stats>,
    /// Counters over all maps.
    pub total: Stats,
    /// Bytes of tile data resident now.
    pub current_bytes: usize,
    /// Most bytes of tile data resident at any time.
    pub peak_bytes: usize,
    /// Tiles resident now.
    pub resident_tiles: usize,
    /// Memory budget in bytes, if any.
    pub budget_bytes: Option<usize>,
}

fn mb(b: usize) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

impl fmt::Display for CacheStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = &self.total;
        writeln!(f, "Shadermap cache statistics")?;
        writeln!(f, "  Maps: {}", self.map_names.len())?;
        writeln!(
            f,
            "  Lookups: {}   probes: {}   mean probes/lookup (A): {:.2}",
            t.lookups,
            t.probes,
            t.mean_probes()
        )?;
        let req = t.tile_requests();
        writeln!(
            f,
            "  Tile requests: {req}   micro-cache hits {:.1}%   cache hits {:.1}%   waited {:.2}% ({:.3} s)   misses {:.2}%",
            percent(t.micro_hits, req),
            percent(t.cache_hits, req),
            percent(t.waits, req),
            t.wait_time().as_secs_f64(),
            percent(t.misses, req)
        )?;
        writeln!(
            f,
            "  Tiles produced: {}   texels produced: {} (and {} shared with neighbours)   time producing: {:.3} s",
            t.tiles(),
            t.texels(),
            t.texels_shared,
            t.produce_time().as_secs_f64()
        )?;
        writeln!(
            f,
            "  Evictions: {}   re-productions after eviction: {}   producer failures: {}",
            t.evictions, t.reproductions, t.producer_failures
        )?;
        if t.half_overflows > 0 {
            writeln!(
                f,
                "  Half tiles: {} channel values beyond ±65504 stored as ±inf (store those maps in float)",
                t.half_overflows
            )?;
        }
        let budget = match self.budget_bytes {
            Some(b) => format!("{:.1} MB", mb(b)),
            None => "unlimited".to_string(),
        };
        writeln!(
            f,
            "  Memory: {:.1} MB now in {} tiles, peak {:.1} MB, budget {budget}",
            mb(self.current_bytes),
            self.resident_tiles,
            mb(self.peak_bytes)
        )?;
        writeln!(f, "  Produced per level:")?;
        for (l, (&tiles, &texels)) in t
            .tiles_produced
            .iter()
            .zip(&t.texels_produced)
            .enumerate()
            .filter(|(_, (&n, _))| n > 0)
        {
            writeln!(f, "    level {l:2}: {tiles:8} tiles {texels:12} texels")?;
        }
        writeln!(f, "  Per map:")?;
        for (name, s) in self.map_names.iter().zip(&self.per_map) {
            writeln!(
                f,
                "    {name:24} lookups {:10}  A {:5.2}  tiles {:7}  texels {:10}  lookups per texel {:6.1}",
                s.lookups,
                s.mean_probes(),
                s.tiles(),
                s.texels(),
                ratio(s.lookups, s.texels())
            )?;
        }
        Ok(())
    }
}
