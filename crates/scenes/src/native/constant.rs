//! RISpec `constant` as a dynamic phase: `Ci = Cs`, unlit, with `Cs` from three static channels.
//! The filter torture test uses it so that only reconstruction shows in the image. Its SL twin
//! is `crates/sl/shaders/constant_dynamic.sl`, which shares its colour with the standard
//! `constant.sl` (`constant.h`); it has no parameters.

use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase};

/// `constant` reading `Cs` from a shadermap.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ConstantDynamic;

impl DynamicPhase for ConstantDynamic {
    fn name(&self) -> &str {
        "constant"
    }

    fn static_channels(&self) -> usize {
        3
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(super::CS)
    }

    fn shade(&self, _: &DynamicInputs, s: &[f32]) -> Vec3 {
        Vec3::new(s[0], s[1], s[2])
    }
}
