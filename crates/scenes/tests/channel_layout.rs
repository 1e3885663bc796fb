//! Channel layouts are checked when the renderer is built: a dynamic phase reading the static
//! phase's floats with another order or other types (same float count) is a typed error naming
//! both shaders and the channel, for SL phases, native phases and mixed pairs.

use render::renderer::{Mode, RenderError, RenderSettings, Renderer};
use render::shading::{DynamicPhase, FactoredShader, StaticPhase};
use scenes::native::glossy::GlossyDynamic;
use scenes::sl_adapter::{ShaderPath, SlDynamicPhase, SlStaticPhase};
use std::sync::Arc;

fn compile(name: &'static str, text: &'static str) -> Arc<sl::CompiledShader> {
    Arc::new(sl::compile(sl::Input::Source { name, text }, &[]).unwrap())
}

/// Stores channel 0 as a colour and channel 1 as a float: the reverse of rings.
fn colour_then_float() -> Arc<dyn StaticPhase> {
    let shader = compile(
        "colour_then_float.sl",
        "shadermap_shader colour_then_float(string shadermap_name;) {
            shadermap_store(shadermap_name, 0, color(u, v, 0));
            shadermap_store(shadermap_name, 1, u);
        }",
    );
    Arc::new(SlStaticPhase::new(shader, &[]).unwrap())
}

fn sl_rings_dynamic() -> Arc<dyn DynamicPhase> {
    let path = ShaderPath::default();
    Arc::new(SlDynamicPhase::new(path.compile("rings_dynamic").unwrap(), &[]).unwrap())
}

fn build(
    static_phase: Arc<dyn StaticPhase>,
    dynamic_phase: Arc<dyn DynamicPhase>,
) -> Result<Renderer, RenderError> {
    let mut scene = scenes::builtin::rings::scene();
    for o in &mut scene.objects {
        o.binding.shader = FactoredShader {
            static_phase: static_phase.clone(),
            dynamic_phase: dynamic_phase.clone(),
        };
    }
    Renderer::new(scene, RenderSettings::new(16, 9, 1, Mode::Shadermap))
}

fn assert_layout_error(result: Result<Renderer, RenderError>, st: &str, dy: &str) {
    match result {
        Err(e @ RenderError::ChannelLayoutMismatch(_)) => {
            let text = e.to_string();
            for needle in [st, dy, "channel 0"] {
                assert!(text.contains(needle), "`{text}` lacks `{needle}`");
            }
        }
        other => panic!("expected a layout mismatch, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn sl_phases_that_disagree_on_channel_types_are_refused() {
    assert_layout_error(
        build(colour_then_float(), sl_rings_dynamic()),
        "colour_then_float",
        "rings_dynamic",
    );
}

#[test]
fn native_phases_that_disagree_on_channel_order_are_refused() {
    let rings = scenes::builtin::rings::scene().objects[0]
        .binding
        .shader
        .static_phase
        .clone();
    assert_layout_error(
        build(rings, Arc::new(GlossyDynamic::default())),
        "rings",
        "glossy",
    );
}

#[test]
fn a_mixed_pair_is_checked_and_agreeing_pairs_build() {
    assert_layout_error(
        build(
            colour_then_float(),
            scenes::builtin::rings::scene().objects[0]
                .binding
                .shader
                .dynamic_phase
                .clone(),
        ),
        "colour_then_float",
        "rings_dynamic",
    );
    // The SL rings static phase with the native dynamic phase, and the reverse, agree.
    let path = ShaderPath::default();
    let sl_static: Arc<dyn StaticPhase> =
        Arc::new(SlStaticPhase::new(path.compile("rings_static").unwrap(), &[]).unwrap());
    let native = scenes::builtin::rings::scene().objects[0]
        .binding
        .shader
        .clone();
    assert!(build(sl_static.clone(), native.dynamic_phase.clone()).is_ok());
    assert!(build(native.static_phase.clone(), sl_rings_dynamic()).is_ok());
    assert!(build(sl_static, sl_rings_dynamic()).is_ok());
}
