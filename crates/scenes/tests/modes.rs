//! The same scene in {direct, shadermap} × {1 thread, 2 threads} × {unlimited, tiny cache}
//! (issue 3): thread count and cache budget never change a bit of the image; shadermap quality
//! against a 64-spp direct reference is no worse than direct's at the same spp; a static view
//! produces no new tiles on its second frame; a constant shader renders the constant; half
//! tiles take half the memory and leave the image within half's rounding.

use glam::Vec3;
use render::animation::Animated;
use render::camera::Camera;
use render::image::Image;
use render::metrics::{psnr, Space};
use render::renderer::{Mode, RenderSettings, Renderer};
use render::scene::Scene;
use render::shading::FactoredShader;
use render::transform::Transform;
use scenes::native::{ConstantDynamic, ConstantStatic};
use shadermap::TexelPrecision;
use std::sync::Arc;

fn settings(mode: Mode, spp: u32, budget: Option<usize>) -> RenderSettings {
    RenderSettings {
        cache_budget_bytes: budget,
        ..RenderSettings::new(64, 36, spp, mode)
    }
}

/// Frames `frames` of `scene` rendered on `threads` threads.
fn render(
    scene: Scene,
    s: RenderSettings,
    threads: usize,
    frames: &[u32],
) -> (Vec<Image>, Renderer) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut r = Renderer::new(scene, s).unwrap();
    let images = frames
        .iter()
        .map(|&f| pool.install(|| r.render_frame(f)).unwrap().image)
        .collect();
    (images, r)
}

#[test]
fn threads_and_cache_budget_never_change_a_bit() {
    let frames = [0, 20, 21];
    let (reference, r) = render(
        scenes::builtin::rings::scene(),
        settings(Mode::Shadermap, 4, None),
        1,
        &frames,
    );
    let full = r.cache().stats();
    assert!(full.total.texels_shared > 0, "{full}");
    for (threads, budget) in [(2, None), (1, Some(64 * 1024)), (3, Some(64 * 1024))] {
        let (images, r) = render(
            scenes::builtin::rings::scene(),
            settings(Mode::Shadermap, 4, budget),
            threads,
            &frames,
        );
        assert!(images == reference, "{threads} threads, budget {budget:?}");
        let st = r.cache().stats();
        if budget.is_some() {
            assert!(st.total.evictions > 0 && st.total.reproductions > 0, "{st}");
        } else {
            // Static evaluations are exact whatever the threads' order, texels copied from
            // neighbouring tiles included (they are copied from earlier frames' tiles only).
            assert_eq!(
                (st.total.texels(), st.total.texels_shared),
                (full.total.texels(), full.total.texels_shared)
            );
        }
        assert_eq!(st.total.lookups, full.total.lookups);
    }
    let (d1, _) = render(
        scenes::builtin::rings::scene(),
        settings(Mode::Direct, 4, None),
        1,
        &frames,
    );
    let (d2, _) = render(
        scenes::builtin::rings::scene(),
        settings(Mode::Direct, 4, None),
        2,
        &frames,
    );
    assert!(d1 == d2, "direct mode depends on the thread count");
}

#[test]
fn half_tiles_halve_the_memory_and_keep_the_image() {
    let frames = [0, 20];
    let with = |precision, threads| {
        let s = RenderSettings {
            texel_precision: Some(precision),
            ..settings(Mode::Shadermap, 4, None)
        };
        render(scenes::builtin::rings::scene(), s, threads, &frames)
    };
    // The rings phase keeps its "dist" channel in float unless told otherwise.
    let (auto, ra) = render(
        scenes::builtin::rings::scene(),
        settings(Mode::Shadermap, 4, None),
        1,
        &frames,
    );
    assert!(ra
        .report()
        .objects
        .iter()
        .all(|o| o.precision == TexelPrecision::Float));
    let (float, rf) = with(TexelPrecision::Float, 1);
    assert!(auto == float);
    let (half, rh) = with(TexelPrecision::Half, 1);
    let (half2, _) = with(TexelPrecision::Half, 2);
    assert!(half == half2, "half tiles depend on the thread count");
    let (sf, sh) = (rf.cache().stats(), rh.cache().stats());
    // The same tiles, produced from the same evaluations, in half the bytes.
    assert_eq!(sh.resident_tiles, sf.resident_tiles);
    assert_eq!(sh.total.texels(), sf.total.texels());
    assert_eq!(2 * sh.current_bytes, sf.current_bytes);
    for (h, f) in half.iter().zip(&float) {
        // 11 significant bits against 8-bit sRGB output: the images differ by rounding only
        // (measured 96 dB here); a wrong texel or channel would cost tens of dB.
        let p = psnr(h, f, Space::Srgb).unwrap();
        eprintln!("half against float: {p:.1} dB");
        assert!(p > 50.0, "half against float: {p} dB");
    }
}

#[test]
fn shadermap_quality_is_no_worse_than_direct_at_the_same_spp() {
    let frames = [6, 30];
    // The ground truth of the pixel: each sample band-limited to its own footprint.
    let (truth, _) = render(
        scenes::builtin::rings::scene(),
        RenderSettings {
            shading_rate: 1.0 / 64.0,
            ..settings(Mode::Direct, 64, None)
        },
        2,
        &frames,
    );
    // The paper's rings shader does not band-limit itself (Appendix A: "no code to handle
    // antialiasing"), so direct mode point-samples it whatever the footprint; shadermap mode is
    // compared with it at one sample's footprint (shading rate 1/spp), where neither blurs more
    // than the other. At the default pixel footprint FELINE integrates a whole pixel per sample
    // and loses 1.25 dB to the point-sampled direct image here (measured; `tests/scenes.rs`
    // compares the band-limited animations at the default).
    let per_sample = |mode| RenderSettings {
        shading_rate: 0.25,
        ..settings(mode, 4, None)
    };
    let (direct, _) = render(
        scenes::builtin::rings::scene(),
        per_sample(Mode::Direct),
        2,
        &frames,
    );
    let (sm, r) = render(
        scenes::builtin::rings::scene(),
        per_sample(Mode::Shadermap),
        2,
        &frames,
    );
    for k in 0..frames.len() {
        let p_direct = psnr(&direct[k], &truth[k], Space::Srgb).unwrap();
        let p_sm = psnr(&sm[k], &truth[k], Space::Srgb).unwrap();
        eprintln!(
            "frame {}: PSNR direct {p_direct:.2} dB, shadermap {p_sm:.2} dB",
            frames[k]
        );
        // Documented tolerance: shadermap may lose at most 0.5 dB to direct shading.
        assert!(
            p_sm >= p_direct - 0.5,
            "frame {}: {p_sm} vs {p_direct}",
            frames[k]
        );
        assert!(p_sm > 25.0, "frame {}: shadermap PSNR {p_sm}", frames[k]);
    }
    // Table 1 counters: every covered sample ran the dynamic phase once.
    let report = r.report();
    let counts: Vec<_> = report.objects.iter().map(|o| o.tally.counts).collect();
    assert!(counts
        .iter()
        .all(|c| c.dynamic_evals > 0 && c.static_evals > 0));
    assert!(counts.iter().all(|c| c.mean_probes() >= 1.0));
}

/// The rings scene with the camera and every object frozen at t = 1.
fn frozen_rings() -> Scene {
    let mut scene = scenes::builtin::rings::scene();
    let eye = Vec3::new(6.5, -3.5, 2.8);
    scene.camera = Camera::look_at(eye, Vec3::new(0.0, 0.6, 0.8), Vec3::Z, 40.0, 64, 36).unwrap();
    for o in &mut scene.objects {
        o.world_from_object = Animated::Constant(o.world_from_object.at(1.0));
    }
    scene
}

#[test]
fn a_static_view_produces_no_new_tiles_on_its_second_frame() {
    for spp in [1, 4] {
        let mut r = Renderer::new(frozen_rings(), settings(Mode::Shadermap, spp, None)).unwrap();
        r.render_frame(0).unwrap();
        let first = r.cache().stats().total.tiles();
        let out = r.render_frame(1).unwrap();
        let second = r.cache().stats().total.tiles() - first;
        // Jitter moves samples within their strata; a footprint may graze a new tile's edge.
        assert!(
            second * 20 <= first,
            "spp {spp}: frame 1 produced {second} tiles after {first}"
        );
        // Data age: almost all the data the second frame read is one frame old.
        let ages = out.ages.unwrap();
        let seen: Vec<f32> = ages.into_iter().filter(|a| !a.is_nan()).collect();
        let mean = seen.iter().sum::<f32>() / seen.len() as f32;
        assert!(mean > 0.95, "mean age {mean}");
        // The report's per-object mean data age over both frames: the first read age 0, the
        // second almost all 1, on about as many lookups.
        for o in r.report().objects {
            let age = o.tally.mean_age();
            assert!((0.4..0.55).contains(&age), "{}: mean age {age}", o.name);
        }
    }
}

#[test]
fn a_constant_shader_renders_the_constant() {
    let c = Vec3::new(0.2, 0.5, 0.8);
    let mut scene = frozen_rings();
    for o in &mut scene.objects {
        o.binding.shader = FactoredShader {
            static_phase: Arc::new(ConstantStatic { color: c }),
            dynamic_phase: Arc::new(ConstantDynamic),
        };
        o.binding.shader_from_object = Transform::IDENTITY;
    }
    for mode in [Mode::Direct, Mode::Shadermap] {
        let (images, r) = render(scene.clone(), settings(mode, 4, None), 2, &[0]);
        // A colour phase's shadermap stores halves (its own choice, the default `auto`): the
        // constant rounded once, to 11 significant bits.
        let tolerance = match mode {
            Mode::Direct => Vec3::splat(1e-5),
            Mode::Shadermap => {
                let report = r.report();
                assert!(report
                    .objects
                    .iter()
                    .all(|o| o.precision == TexelPrecision::Half));
                c * 2f32.powi(-11) + 1e-5
            }
        };
        // The floor fills the bottom rows: every pixel there is the constant.
        let img = &images[0];
        for y in 30..36 {
            for x in 0..64 {
                let p = img.get(x, y);
                assert!(
                    (p - c).abs().cmple(tolerance).all(),
                    "{mode:?} ({x},{y}) = {p}"
                );
            }
        }
    }
}

#[test]
fn mismatched_phases_are_a_typed_error() {
    let mut scene = scenes::builtin::rings::scene();
    scene.objects[0].binding.shader.dynamic_phase = Arc::new(ConstantDynamic);
    let err = Renderer::new(scene, settings(Mode::Shadermap, 4, None))
        .err()
        .unwrap();
    assert!(err.to_string().contains("writes 4 channels"), "{err}");
}
