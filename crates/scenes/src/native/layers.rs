//! Independent noise layers: the complexity study's cost knob (`StaticPhase::with_complexity`).
//!
//! Octaves are no knob of cost: frequency clamping drops those finer than the footprint, so a
//! shader with 16 octaves costs little more than one with 4 at any ordinary texel size. A layer
//! is the same noise function again at a fixed far-away offset of its domain; `layers` of them
//! averaged cost `layers` times the work at any footprint and keep the noise's range. One layer
//! is the function itself, bit for bit.

use glam::Vec3;

/// The domain offset between consecutive layers (far beyond any noise lattice correlation).
const LAYER_OFFSET: Vec3 = Vec3::new(113.7, -71.3, 59.9);

/// The mean of `f` over `layers` layers at `p` (`layers` ≥ 1; 0 counts as 1).
#[inline]
pub fn layered(layers: u32, p: Vec3, f: impl Fn(Vec3) -> f32) -> f32 {
    let mut sum = f(p);
    for l in 1..layers {
        sum += f(p + LAYER_OFFSET * l as f32);
    }
    sum / layers.max(1) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_layer_is_the_function_and_more_layers_call_it_more() {
        let f = |p: Vec3| (p.x * 1.7).sin() + p.y;
        let p = Vec3::new(0.3, -0.2, 0.9);
        assert_eq!(layered(1, p, f).to_bits(), f(p).to_bits());
        let calls = std::cell::Cell::new(0);
        let counted = |q: Vec3| {
            calls.set(calls.get() + 1);
            f(q)
        };
        layered(8, p, counted);
        assert_eq!(calls.get(), 8);
    }
}
