//! The peer workload (OpenImageIO `testtex --warp`), shared by `benches/peer.rs` and
//! `examples/peer_cost.rs`: see `benches/peer.rs` for its description.

use shadermap::*;

const RES: u32 = 1024;
const SCREEN: usize = 256;

pub fn pattern(g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
    for (t, (u, v)) in out.chunks_exact_mut(4).zip(g.centres()) {
        let checker = ((u * 16.0) as i32 + (v * 16.0) as i32) & 1;
        let ring = (40.0 * ((u - 0.5).powi(2) + (v - 0.5).powi(2)).sqrt()).sin();
        t.copy_from_slice(&[u, checker as f32, 0.5 + 0.5 * ring, 1.0]);
    }
    Ok(())
}

/// The warped plane's footprints, row by row.
pub fn warped_plane() -> Vec<Footprint> {
    let (t, su, px) = (15.0 / 16.0, 0.5f32, 1.0 / SCREEN as f32);
    (0..SCREEN * SCREEN)
        .map(|k| {
            let sx = ((k % SCREEN) as f32 + 0.5) * px;
            let sy = ((k / SCREEN) as f32 + 0.5) * px;
            let q = 1.0 / (1.0 - t * sy);
            let (u, v) = (0.5 + su * (sx - 0.5) * q, su / t * (q - 1.0));
            let (dudx, dudy, dvdy) = (
                su * q * px,
                su * (sx - 0.5) * t * q * q * px,
                su * q * q * px,
            );
            Footprint::new(u, v, dudx, 0.0, dudy, dvdy)
        })
        .collect()
}

/// A cache holding the peer texture: 1024² texels, 4 channels, 64² tiles, periodic.
pub fn peer_cache() -> (TileCache, MapId) {
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "testtex".into(),
        channels: ChannelLayout::new(["r", "g", "b", "a"]).expect("valid channels"),
        pyramid: Pyramid::new(RES, RES, 64, Wrap::Periodic, Wrap::Periodic).expect("valid pyramid"),
        precision: TexelPrecision::Float,
    };
    let map = cache.register(desc, pattern).expect("registered");
    (cache, map)
}
