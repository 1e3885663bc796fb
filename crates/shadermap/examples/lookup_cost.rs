//! Cost of FELINE lookups on resident tiles, single thread, 4 channels, without criterion: run it
//! as is for nanoseconds, or under `valgrind --tool=callgrind` for instruction counts that do not
//! depend on machine load. `cargo run --release -p shadermap --example lookup_cost [aniso…]`
//!
//! Three ways per anisotropy: `reused`, 1 024 lookups of equal derivatives one by one (the
//! sampler reuses the first plan); `planned`, each turned 1e-4 rad from the last so that every
//! lookup plans afresh, one by one; `batch`, those as one batch (`lookup_batch_with_age`, the
//! renderer's call, which plans four lookups at a time).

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
        precision: TexelPrecision::Float,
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
        for way in ["reused", "planned", "batch"] {
            let turn = if way == "reused" { 0.0 } else { 1e-4 };
            let fps: Vec<Footprint> = (0..1024)
                .map(|k| {
                    let u = 0.25 + k as f32 * 0.7 / RES as f32;
                    let v = 0.5 + (k / 32) as f32 * 2.0 / RES as f32;
                    let (m, major) = (2.5 / RES as f32, 2.5 * aniso / RES as f32);
                    let a = 0.4 + k as f32 * turn;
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
            let (mut out, mut ages) = (vec![0.0f32; 4 * fps.len()], vec![0.0f32; fps.len()]);
            let mut round = |s: &mut Sampler| {
                if way == "batch" {
                    s.lookup_batch_with_age(map, &filter, &fps, &mut out, 4, &mut ages);
                } else {
                    for (fp, o) in fps.iter().zip(out.chunks_mut(4)) {
                        s.lookup(map, &filter, fp, o);
                    }
                }
                out[0]
            };
            round(&mut s);
            let before = s.stats(map).map_or((0, 0), |st| (st.probes, st.lookups));
            let rounds = 200;
            let start = Instant::now();
            let mut check = 0.0;
            for _ in 0..rounds {
                check += round(&mut s);
            }
            let ns = start.elapsed().as_nanos() as f64 / (rounds * fps.len()) as f64;
            let st = s.stats(map).expect("map stats");
            let probes = (st.probes - before.0) as f64 / (st.lookups - before.1) as f64;
            println!(
                "anisotropy {aniso:5} {way:7}: {probes:.2} probes/lookup, {ns:7.1} ns/lookup (check {check})"
            );
        }
    }
}
