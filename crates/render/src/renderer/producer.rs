//! The tile producer: one object's static phase over a shadermap tile's texel grid, timed as the
//! paper's Table 2 splits it (surface evaluation = factoring overhead O, the phase itself = G),
//! and the texels whose channels came out non-finite counted. A pointwise static phase is run on
//! the texels the cache asks for alone (those it did not copy from neighbouring tiles).

use crate::shading::{nonfinite_rows, StaticInputs, StaticPhase};
use crate::surface::Surface;
use crate::transform::Transform;
use shadermap::{Producer, ProducerError, TileGrid};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Time spent producing one object's shadermap tiles (summed over threads).
#[derive(Debug, Default)]
pub(super) struct ProducerClock {
    /// Evaluating the surface at texel centres (factoring overhead O).
    overhead_ns: AtomicU64,
    /// Running the static phase (G).
    static_ns: AtomicU64,
    /// Texels whose static channels came out non-finite.
    nonfinite: AtomicU64,
}

impl ProducerClock {
    /// (G, O) so far, in seconds.
    pub(super) fn seconds(&self) -> (f64, f64) {
        (
            self.static_ns.load(Ordering::Relaxed) as f64 * 1e-9,
            self.overhead_ns.load(Ordering::Relaxed) as f64 * 1e-9,
        )
    }

    /// Texels produced with a non-finite channel so far.
    pub(super) fn nonfinite(&self) -> u64 {
        self.nonfinite.load(Ordering::Relaxed)
    }
}

/// The producer of one object's shadermap: its static phase over a tile's texel grid.
pub(super) struct StaticProducer {
    pub(super) surface: Arc<dyn Surface>,
    pub(super) phase: Arc<dyn StaticPhase>,
    pub(super) shader_from_object: Transform,
    pub(super) clock: Arc<ProducerClock>,
}

impl StaticProducer {
    /// The static phase at the texel centres `uvs` of grid `g`, into `out` (a row per texel),
    /// timed as G and O.
    fn run(
        &self,
        g: &TileGrid,
        uvs: impl Iterator<Item = (f32, f32)>,
        out: &mut [f32],
    ) -> Result<(), ProducerError> {
        let t0 = Instant::now();
        let xs: Vec<StaticInputs> = uvs
            .map(|uv| {
                StaticInputs::on_surface(&*self.surface, &self.shader_from_object, uv, (g.du, g.dv))
            })
            .collect();
        let t1 = Instant::now();
        let result = self.phase.try_eval_batch(&xs, out);
        let t2 = Instant::now();
        if result.is_ok() {
            let bad = nonfinite_rows(out, self.phase.channels().len());
            self.clock.nonfinite.fetch_add(bad, Ordering::Relaxed);
        }
        let ns = |d: Duration| d.as_nanos() as u64;
        self.clock
            .overhead_ns
            .fetch_add(ns(t1 - t0), Ordering::Relaxed);
        self.clock
            .static_ns
            .fetch_add(ns(t2 - t1), Ordering::Relaxed);
        result
    }
}

impl Producer for StaticProducer {
    fn produce(&self, g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
        self.run(g, g.centres(), out)
    }

    fn pointwise(&self) -> bool {
        self.phase.pointwise()
    }

    fn produce_texels(
        &self,
        g: &TileGrid,
        texels: &[u32],
        out: &mut [f32],
    ) -> Result<(), ProducerError> {
        let uvs = texels.iter().map(|&t| (g.u(t % g.nx), g.v(t / g.nx)));
        self.run(g, uvs, out)
    }
}
