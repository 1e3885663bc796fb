//! RISpec `constant`, factored: [`ConstantStatic`] stores a constant colour (the bowling
//! gutters' steel grey, tests), [`ConstantDynamic`] is `Ci = Cs`, unlit, with `Cs` from three
//! static channels — the filter torture test uses it so that only reconstruction shows in the
//! image. Their SL twins are `constant_static.sl` and `constant_dynamic.sl`
//! (`crates/sl/shaders`); the latter shares its colour with the standard `constant.sl`
//! (`constant.h`) and has no parameters.

use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase, StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use sl::interp::Value;

/// A constant colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantStatic {
    /// The colour.
    pub color: Vec3,
}

impl StaticPhase for ConstantStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// A colour (within half's ±65504): half keeps it finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "constant"
    }

    fn channels(&self) -> &[&'static str] {
        &["Cs.r", "Cs.g", "Cs.b"]
    }

    fn eval(&self, _: &StaticInputs, out: &mut [f32]) {
        out[..3].copy_from_slice(&self.color.to_array());
    }

    /// `constantcolor` of `constant_static.sl`.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![("constantcolor", Value::Triple(self.color))]
    }
}

/// `constant` reading `Cs` from a shadermap.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ConstantDynamic;

impl DynamicPhase for ConstantDynamic {
    fn name(&self) -> &str {
        "constant"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(super::CS)
    }

    fn shade(&self, _: &DynamicInputs, s: &[f32]) -> Vec3 {
        Vec3::new(s[0], s[1], s[2])
    }
}
