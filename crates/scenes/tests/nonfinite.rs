//! Non-finite shader results (division by zero, `sqrt(-1)`) are counted per shader in the
//! run's report, static and dynamic phase apart, in both modes; a clean run counts none.

use render::renderer::{Mode, RenderSettings, Renderer, RunReport};
use render::shading::{DynamicInputs, DynamicPhase, StaticInputs, StaticPhase};
use scenes::native::rings::RINGS_CHANNELS;
use std::sync::Arc;

/// The rings layout, with `sqrt(u - 0.5)` as `dist`: NaN on half the surface.
struct HalfNan;

impl StaticPhase for HalfNan {
    fn name(&self) -> &str {
        "half_nan"
    }
    fn channels(&self) -> &[&'static str] {
        RINGS_CHANNELS
    }
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        out.copy_from_slice(&[(x.u - 0.5).sqrt(), 0.5, 0.5, 0.5]);
    }
}

/// Divides by zero at every sample.
struct DivideByZero;

impl DynamicPhase for DivideByZero {
    fn name(&self) -> &str {
        "divide_by_zero"
    }
    fn static_channels(&self) -> usize {
        4
    }
    fn shade(&self, _: &DynamicInputs, s: &[f32]) -> glam::Vec3 {
        glam::Vec3::splat(s[1] / 0.0)
    }
}

fn run(
    mode: Mode,
    st: Option<Arc<dyn StaticPhase>>,
    dy: Option<Arc<dyn DynamicPhase>>,
) -> RunReport {
    let mut scene = scenes::builtin::rings::scene();
    for o in &mut scene.objects {
        if let Some(st) = &st {
            o.binding.shader.static_phase = st.clone();
        }
        if let Some(dy) = &dy {
            o.binding.shader.dynamic_phase = dy.clone();
        }
    }
    let mut r = Renderer::new(scene, RenderSettings::new(32, 18, 1, mode)).unwrap();
    r.render_frame(0).unwrap();
    r.report()
}

#[test]
fn non_finite_results_are_counted_per_shader_and_phase() {
    for mode in [Mode::Shadermap, Mode::Direct] {
        let clean = run(mode, None, None);
        assert!(clean.nonfinite().is_empty(), "{:?}", clean.nonfinite());

        let report = run(mode, Some(Arc::new(HalfNan)), None);
        let n = report.nonfinite();
        let total = report.total().counts;
        assert_eq!(n.len(), 2, "{n:?}");
        assert_eq!((n[0].shader.as_str(), n[0].phase), ("half_nan", "static"));
        assert_eq!(n[0].results, total.static_nonfinite);
        assert!(total.static_nonfinite > 0 && total.static_nonfinite < total.static_evals);
        // The rings' dynamic phase turns the NaN `dist` into a NaN colour.
        assert_eq!(
            (n[1].shader.as_str(), n[1].phase),
            ("rings_dynamic", "dynamic")
        );
        assert!(total.dynamic_nonfinite > 0 && total.dynamic_nonfinite < total.dynamic_evals);

        let report = run(mode, None, Some(Arc::new(DivideByZero)));
        let total = report.total().counts;
        assert_eq!(total.static_nonfinite, 0, "{}", mode.name());
        assert_eq!(
            total.dynamic_nonfinite,
            total.dynamic_evals,
            "{}",
            mode.name()
        );
        let n = report.nonfinite();
        assert_eq!(n.len(), 1, "{n:?}");
        assert_eq!(
            (n[0].shader.as_str(), n[0].phase),
            ("divide_by_zero", "dynamic")
        );
    }
}
