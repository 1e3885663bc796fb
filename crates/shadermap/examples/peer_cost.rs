//! Cost of the peer workload's lookups (`benches/peer.rs`: OpenImageIO `testtex --warp`), one
//! thread, resident tiles, without criterion, for instruction counts that do not depend on
//! machine load: `valgrind --tool=callgrind target/release/examples/peer_cost FILTER ROUNDS`
//! (`feline` or `trilinear`); the difference between two round counts, over the lookups it
//! adds, is the cost of one lookup with the tiles resident.

#[path = "../benches/common/peer_workload.rs"]
mod peer_workload;

use shadermap::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let filter = match args.get(1).map(String::as_str) {
        Some("trilinear") => Filter::Trilinear,
        _ => Filter::Feline(FelineParams::default()),
    };
    let rounds: usize = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(1);
    let (cache, map) = peer_workload::peer_cache();
    let fps = peer_workload::warped_plane();
    let mut s = cache.sampler();
    let mut out = [0.0f32; 4];
    for fp in &fps {
        s.lookup(map, &filter, fp, &mut out);
    }
    let mut check = 0.0;
    for _ in 0..rounds {
        for fp in &fps {
            s.lookup(map, &filter, fp, &mut out);
            check += out[0];
        }
    }
    let st = s.stats(map).expect("map stats");
    let probes = st.probes as f64 / st.lookups as f64;
    println!(
        "{} lookups after warm-up, {probes:.2} probes/lookup (check {check})",
        rounds * fps.len()
    );
}
