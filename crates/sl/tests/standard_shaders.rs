//! The RISpec standard shaders written in our SL agree with the stdlib's native evaluation:
//! SL lights produce the same samples as `stdlib::lights`, and SL surfaces the same colours as
//! the stdlib lighting formulas (so the renderer's native shaders and SL shaders match).

use std::path::Path;

use proptest::prelude::*;
use sl::glam::Vec3;
use sl::interp::light::{is_ambient, light_samples};
use sl::interp::{BatchInterpreter, ShadingBatch, StandardHost, Value};
use sl::stdlib::{self, AmbientLight, DistantLight, PointLight, SpotLight, StandardLight};

fn shader(name: &str) -> sl::CompiledShader {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    sl::compile(sl::Input::Path(&dir.join(name)), std::slice::from_ref(&dir))
        .unwrap_or_else(|d| panic!("{}", d.render_to_string()))
}

fn host(lights: Vec<StandardLight>) -> StandardHost {
    StandardHost::identity_spaces(lights)
}

fn v3(a: [f32; 3]) -> Value {
    Value::Triple(Vec3::from_array(a))
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol * (1.0 + b.abs().max_element())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn sl_lights_match_stdlib_lights(px in -3.0f32..3.0, py in -3.0f32..3.0, pz in 0.5f32..4.0,
                                     intensity in 0.1f32..5.0) {
        let p = Vec3::new(px, py, pz);
        let mut h = host(Vec::new());
        let from = [0.2, -0.1, 0.0];
        let to = [0.1, 0.0, 1.0];

        let amb = shader("ambientlight.sl");
        prop_assert!(is_ambient(&amb.ir));
        let i = BatchInterpreter::new(&amb, &[("intensity", Value::Float(intensity))]).unwrap();
        let s = light_samples(&i, &[p], &mut h).unwrap()[0];
        let want = AmbientLight { intensity, ..Default::default() }.sample(p);
        prop_assert!(s.ambient && close(s.cl, want.cl, 1e-5));

        let point = shader("pointlight.sl");
        prop_assert!(!is_ambient(&point.ir));
        let i = BatchInterpreter::new(&point, &[("intensity", Value::Float(intensity)), ("from", v3(from))]).unwrap();
        let s = light_samples(&i, &[p], &mut h).unwrap()[0];
        let want = PointLight { intensity, from: Vec3::from_array(from), ..Default::default() }.sample(p);
        prop_assert!(close(s.cl, want.cl, 1e-4) && close(s.l, want.l, 1e-5), "{:?} {:?}", s, want);

        let distant = shader("distantlight.sl");
        let i = BatchInterpreter::new(&distant, &[("from", v3(from)), ("to", v3(to))]).unwrap();
        let s = light_samples(&i, &[p], &mut h).unwrap()[0];
        let want = DistantLight { from: Vec3::from_array(from), to: Vec3::from_array(to), ..Default::default() }.sample(p);
        prop_assert!(close(s.cl, want.cl, 1e-5));
        prop_assert!(close(s.l.normalize(), want.l, 1e-5));

        let spot = shader("spotlight.sl");
        let i = BatchInterpreter::new(&spot, &[("intensity", Value::Float(intensity)), ("from", v3(from)), ("to", v3(to))]).unwrap();
        let s = light_samples(&i, &[p], &mut h).unwrap()[0];
        let want = SpotLight { intensity, from: Vec3::from_array(from), to: Vec3::from_array(to), ..Default::default() }.sample(p);
        prop_assert!(close(s.cl, want.cl, 1e-3), "spot {:?} vs {:?}", s.cl, want.cl);
    }

    #[test]
    fn sl_surfaces_match_stdlib(nx in -0.5f32..0.5, ny in -0.5f32..0.5, ix in -0.5f32..0.5,
                                r in 0.05f32..0.5, cs in 0.0f32..1.0) {
        let lights = vec![
            StandardLight::Ambient(AmbientLight { intensity: 0.2, ..Default::default() }),
            StandardLight::Point(PointLight { intensity: 3.0, from: Vec3::new(1.0, 1.0, 2.0), ..Default::default() }),
            StandardLight::Distant(DistantLight { to: Vec3::new(0.3, -0.2, -1.0), ..Default::default() }),
        ];
        let mut h = host(lights.clone());
        let mut b = ShadingBatch::new(1);
        b.n[0] = Vec3::new(nx, ny, 1.0).normalize();
        b.ng[0] = Vec3::Z;
        b.i[0] = Vec3::new(ix, 0.1, -1.0);
        b.cs[0] = Vec3::new(cs, 0.5, 1.0 - cs);
        b.os[0] = Vec3::ONE;
        let samples: Vec<_> = lights.iter().map(|l| l.sample(b.p[0])).collect();
        let nf = stdlib::faceforward(b.n[0].normalize(), b.i[0], b.ng[0]);
        let v = -b.i[0].normalize();
        let amb = stdlib::ambient(&samples);
        let dif = stdlib::diffuse(&samples, nf);
        let spec = stdlib::specular(&samples, nf, v, r);

        let mut run = |name: &str, params: &[(&str, Value)]| {
            let s = shader(name);
            let mut bb = b.clone();
            BatchInterpreter::new(&s, params).unwrap().run(&mut bb, &mut h).unwrap();
            bb.ci[0]
        };
        let plastic = run("plastic.sl", &[("roughness", Value::Float(r))]);
        let want = b.cs[0] * (amb + 0.5 * dif) + 0.5 * spec;
        prop_assert!(close(plastic, want, 1e-4), "{:?} vs {:?}", plastic, want);
        let painted = run("paintedplastic.sl", &[("roughness", Value::Float(r))]);
        prop_assert!(close(painted, want, 1e-4));
        let matte = run("matte.sl", &[]);
        prop_assert!(close(matte, b.cs[0] * (amb + dif), 1e-4));
        let metal = run("metal.sl", &[("roughness", Value::Float(r))]);
        prop_assert!(close(metal, b.cs[0] * (amb + spec), 1e-4));
        let constant = run("constant.sl", &[]);
        prop_assert_eq!(constant, b.cs[0]);
    }
}
