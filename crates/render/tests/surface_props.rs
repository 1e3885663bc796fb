//! Property tests of the `Surface::eval` contract over every surface kind: for any (u, v),
//! including out-of-range, edge, pole and NaN parameters, every field is finite and `n` is unit
//! length; where `dpdu × dpdv` is well defined, `n` agrees with it.

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use render::surface::{
    teapot_patches, BilinearPatch, MeshSurface, Profile, ProfileKind, Sidedness, Sphere, Surface,
    SurfaceOfRevolution, TessQuality,
};

fn surfaces() -> Vec<Box<dyn Surface>> {
    let mut v: Vec<Box<dyn Surface>> = Vec::new();
    for p in teapot_patches().unwrap() {
        v.push(Box::new(p));
    }
    v.push(Box::new(Sphere::new(0.5)));
    let pin = Profile::new(
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.4, 0.02),
            Vec2::new(0.8, 1.0),
            Vec2::new(0.4, 2.5),
            Vec2::new(0.0, 2.6),
        ],
        ProfileKind::CatmullRom,
    )
    .unwrap();
    v.push(Box::new(SurfaceOfRevolution::new(pin)));
    // A bilinear patch with a collapsed edge (a triangle).
    v.push(Box::new(BilinearPatch::new(
        Vec3::ZERO,
        Vec3::X,
        Vec3::Y,
        Vec3::X,
    )));
    let mesh = Sphere::new(1.0).tessellate(TessQuality::default());
    v.push(Box::new(MeshSurface::new(mesh, Sidedness::Closed).unwrap()));
    v
}

fn check(s: &dyn Surface, u: f32, v: f32) {
    let sp = s.eval(u, v);
    for x in [sp.p, sp.dpdu, sp.dpdv, sp.n] {
        assert!(x.is_finite(), "non-finite at ({u}, {v}): {sp:?}");
    }
    assert!(
        (sp.n.length() - 1.0).abs() < 1e-4,
        "normal not unit at ({u}, {v})"
    );
    let c = sp.dpdu.cross(sp.dpdv);
    if c.length() > 1e-3 * (1.0 + sp.dpdu.length() * sp.dpdv.length()) {
        assert!(
            c.normalize().dot(sp.n) > 0.0,
            "normal flipped at ({u}, {v})"
        );
    }
}

#[test]
fn special_parameters_give_finite_unit_normals() {
    let specials = [
        0.0,
        1.0,
        0.5,
        -0.0,
        -1.0,
        2.0,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        1e-7,
        1.0 - 1e-7,
    ];
    for s in surfaces() {
        for &u in &specials {
            for &v in &specials {
                check(s.as_ref(), u, v);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn eval_is_finite_everywhere(u in -0.5f32..1.5, v in -0.5f32..1.5) {
        for s in surfaces() {
            check(s.as_ref(), u, v);
        }
    }
}
