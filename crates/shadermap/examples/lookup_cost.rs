//! Cost of FELINE lookups on resident tiles, single thread, 4 channels, without criterion: run it
//! as is for nanoseconds, or under `valgrind --tool=callgrind` for instruction counts that do not
//! depend on machine load. `cargo run --release -p shadermap --example lookup_cost [aniso…]`

use shadermap::*;
use std::time::Instant;

const RES: u32 = 2048;

fn main() {
    let anisotropies: Vec<f32> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let anisotropies = if anisotropies.is_empty() {
        vec![1.0, 4.0, 16.0]
    } else {
        anisotropies
    };
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "constant".into(),
        channels: ChannelLayout::new(["a", "b", "c", "d"]).expect("valid channels"),
        pyramid: Pyramid::new(RES, RES, 16, Wrap::Periodic, Wrap::Periodic).expect("valid pyramid"),
    };
    let map = cache
        .register(desc, |_: &TileGrid, out: &mut [f32]| {
            out.fill(0.5);
            Ok(())
        })
        .expect("registered");
    let filter = Filter::Feline(FelineParams::default());
    let mut s = cache.sampler();
    for aniso in anisotropies {
        let fps: Vec<Footprint> = (0..1024)
            .map(|k| {
                let u = 0.25 + k as f32 * 0.7 / RES as f32;
                let v = 0.5 + (k / 32) as f32 * 2.0 / RES as f32;
                let (m, major, a) = (2.5 / RES as f32, 2.5 * aniso / RES as f32, 0.4f32);
                Footprint::new(
                    u,
                    v,
                    major * a.cos(),
                    major * a.sin(),
                    -m * a.sin(),
                    m * a.cos(),
                )
            })
            .collect();
        let mut out = [0.0f32; 4];
        for fp in &fps {
            s.lookup(map, &filter, fp, &mut out);
        }
        let before = s.stats(map).map_or((0, 0), |st| (st.probes, st.lookups));
        let rounds = 200;
        let start = Instant::now();
        let mut check = 0.0;
        for _ in 0..rounds {
            for fp in &fps {
                s.lookup(map, &filter, fp, &mut out);
                check += out[0];
            }
        }
        let ns = start.elapsed().as_nanos() as f64 / (rounds * fps.len()) as f64;
        let st = s.stats(map).expect("map stats");
        let probes = (st.probes - before.0) as f64 / (st.lookups - before.1) as f64;
        println!(
            "anisotropy {aniso:5}: {probes:.2} probes/lookup, {ns:7.1} ns/lookup (check {check})"
        );
    }
}
