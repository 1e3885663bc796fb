//! The paper's animations as built-in scenes (issue 4): `bowling` (and its stress shot
//! `bowling-approach`), `spinning` and `walking` render in both modes with sane paper-Table-1
//! counts and are composed like the paper's Table 1 (shares of shader evaluations); shadermap quality against a 16-spp
//! direct reference is within [`PSNR_TOLERANCE_DB`] of direct shading at the same spp; every
//! static phase is pure (same inputs, same bits; batch = one by one) and survives bad input; the
//! noise work follows octaves and frequency clamping; the pin textures load and show.

use glam::Vec3;
use render::image::Image;
use render::metrics::{psnr, Space};
use render::renderer::{Mode, RenderSettings, Renderer};
use render::shading::{StaticInputs, StaticPhase};
use scenes::native::{
    BowlingBallStatic, BowlingPinStatic, MarbleStatic, OakplankStatic, PinTextures, TilesStatic,
};
use std::sync::Arc;

/// How much worse (dB) shadermap shading may be than direct shading at the same spp (4) and
/// shading rate (1, the pixel), both against a 16-spp direct reference whose samples keep their
/// own footprint (shading rate 1/16: the ground truth of the pixel) at 64×36. Measured with the
/// pixel-footprint shading rate (direct / shadermap): bowling 31.3 / 32.8, bowling-approach
/// 37.5 / 38.1, spinning 24.4 / 28.0, walking 29.0 / 32.0 — shadermaps are *better*,
/// because FELINE integrates each sample's whole footprint while direct shading band-limits to
/// it but still point-samples. The tolerance only guards against regressions that make
/// shadermap mode blur or alias beyond direct shading; 0.5 dB is well above the run-to-run noise
/// (none: rendering is deterministic) and below any visible change.
const PSNR_TOLERANCE_DB: f64 = 0.5;

const NEW_SCENES: [&str; 4] = ["bowling", "bowling-approach", "spinning", "walking"];

fn settings(mode: Mode, width: u32, height: u32, spp: u32) -> RenderSettings {
    RenderSettings::new(width, height, spp, mode)
}

fn build(name: &str) -> render::scene::Scene {
    let s = scenes::find(name).unwrap_or_else(|| panic!("scene {name} is registered"));
    (s.build)()
}

/// Renders `frames` of scene `name`.
fn render(name: &str, s: RenderSettings, frames: &[u32]) -> (Vec<Image>, Renderer) {
    let mut r = Renderer::new(build(name), s).unwrap();
    let images = frames
        .iter()
        .map(|&f| r.render_frame(f).unwrap().image)
        .collect();
    (images, r)
}

#[test]
fn scenes_are_registered_with_descriptions_and_groups() {
    for name in NEW_SCENES {
        let b = scenes::find(name).unwrap();
        assert!(!b.description.is_empty());
        let scene = (b.build)();
        assert_eq!(scene.name, name);
        assert_eq!((scene.camera.width(), scene.camera.height()), (1280, 720));
        assert!(
            (72..=96).contains(&scene.frames),
            "{name}: {}",
            scene.frames
        );
        let count = |g: &str| scene.objects.iter().filter(|o| o.group == g).count();
        match name {
            "bowling" | "bowling-approach" => {
                assert_eq!(count("pins"), 10);
                assert_eq!(count("ball"), 1);
                assert_eq!(count("lane"), 1);
                for g in ["gutters", "side_floor", "backdrop"] {
                    assert!(count(g) > 0, "{name}: {g}");
                }
            }
            "spinning" => assert_eq!(count("teapot"), 32),
            _ => {
                for g in ["floor", "ceiling", "wainscot", "walls", "painting"] {
                    assert!(count(g) > 0, "{g}");
                }
            }
        }
    }
}

#[test]
fn every_scene_renders_in_both_modes_with_sane_counts() {
    for name in NEW_SCENES {
        let frames = build(name).frames;
        let picks = [0, frames / 2, frames - 6];
        let bg = build(name).background;
        let mut direct_images = Vec::new();
        for mode in [Mode::Direct, Mode::Shadermap] {
            let (images, r) = render(name, settings(mode, 128, 72, 1), &picks);
            for img in &images {
                assert!(img.pixels().iter().all(|p| p.is_finite()), "{name}");
                let lit = img.pixels().iter().filter(|&&p| p != bg).count();
                assert!(
                    lit > img.pixels().len() / 2,
                    "{name} {mode:?}: {lit} pixels"
                );
            }
            for g in r.report().groups {
                let (group, c) = (g.name, g.tally.counts);
                // The strike close-up keeps the set around the deck, out of its frame.
                let out_of_frame =
                    name == "bowling" && ["backdrop", "side_floor"].contains(&&*group);
                if out_of_frame {
                    continue;
                }
                assert!(c.dynamic_evals > 0, "{name}/{group} {mode:?}: {c:?}");
                match mode {
                    Mode::Direct => assert_eq!(c.static_evals, c.dynamic_evals, "{name}/{group}"),
                    Mode::Shadermap => {
                        assert!(c.static_evals > 0 && c.tiles_produced > 0, "{name}/{group}");
                        assert_eq!(c.lookups, c.dynamic_evals, "{name}/{group}");
                    }
                }
            }
            if mode == Mode::Direct {
                direct_images = images;
            } else {
                // Same scene, same samples: the two modes agree closely.
                for (d, s) in direct_images.iter().zip(&images) {
                    let db = psnr(d, s, Space::Srgb).unwrap();
                    assert!(db > 20.0, "{name}: direct vs shadermap {db:.1} dB");
                }
            }
        }
    }
}

#[test]
fn shadermap_quality_is_within_tolerance_of_direct() {
    for name in NEW_SCENES {
        let frame = [build(name).frames / 2];
        // The ground truth of the pixel: each sample band-limited to its own footprint.
        let truth = RenderSettings {
            shading_rate: 1.0 / 16.0,
            ..settings(Mode::Direct, 64, 36, 16)
        };
        let (reference, _) = render(name, truth, &frame);
        let (direct, _) = render(name, settings(Mode::Direct, 64, 36, 4), &frame);
        let (shadermap, _) = render(name, settings(Mode::Shadermap, 64, 36, 4), &frame);
        let d = psnr(&reference[0], &direct[0], Space::Srgb).unwrap();
        let s = psnr(&reference[0], &shadermap[0], Space::Srgb).unwrap();
        eprintln!("{name}: PSNR vs 16-spp direct: direct {d:.2} dB, shadermap {s:.2} dB");
        assert!(
            s >= d - PSNR_TOLERANCE_DB,
            "{name}: shadermap {s:.2} dB vs direct {d:.2} dB"
        );
    }
}

/// Shares of shader evaluations (dynamic-phase evaluations, i.e. shaded samples, summed over
/// `frames`) per report group, in percent of all of them, and each group's mean FELINE probes.
fn composition(name: &str, frames: impl Iterator<Item = u32>) -> Vec<(String, f64, f64)> {
    let mut r = Renderer::new(build(name), settings(Mode::Shadermap, 64, 36, 1)).unwrap();
    for f in frames {
        r.render_frame(f).unwrap();
    }
    let report = r.report();
    let total = report.total().counts.dynamic_evals;
    report
        .groups
        .into_iter()
        .map(|g| {
            let c = g.tally.counts;
            let share = 100.0 * c.dynamic_evals as f64 / total as f64;
            (g.name, share, c.mean_probes())
        })
        .collect()
}

fn share(shares: &[(String, f64, f64)], group: &str) -> (f64, f64) {
    let (_, s, a) = shares.iter().find(|(g, ..)| g == group).unwrap();
    (*s, *a)
}

/// `bowling` is the paper's shot (Table 1: pins 61%, floor 29%, ball 11% of the shader
/// evaluations; Table 3: mean anisotropy 2.5 on the floor): counted exactly at 64×36, 1 spp,
/// every fourth frame (the shares do not depend on the image size: 320×180 over all frames
/// gives pins 61.8%, lane 32.5%, ball 5.7%, A 2.75; here 61.8 / 32.5 / 5.6, A 2.76). Each share within
/// 8 points of the paper's, the rest (gutters, side floors, backdrop) at most 15%, and the
/// lane's mean probes between 2 and 3. The approach is not: its floors dominate.
#[test]
fn bowling_is_composed_like_the_papers_table_1() {
    let shares = composition("bowling", (0..96).step_by(4));
    eprintln!("bowling: {shares:.2?}");
    let (pins, _) = share(&shares, "pins");
    let (lane, a) = share(&shares, "lane");
    let (ball, _) = share(&shares, "ball");
    let main = pins + lane + ball;
    for (group, s, paper) in [
        ("pins", pins, 61.0),
        ("lane", lane, 29.0),
        ("ball", ball, 11.0),
    ] {
        let s = 100.0 * s / main;
        assert!(
            (s - paper).abs() <= 8.0,
            "{group}: {s:.1}% (paper {paper}%)"
        );
    }
    assert!(100.0 - main <= 15.0, "others {:.1}%", 100.0 - main);
    assert!((2.0..=3.0).contains(&a), "lane A {a:.2}");

    let approach = composition("bowling-approach", (0..96).step_by(12));
    eprintln!("bowling-approach: {approach:.2?}");
    let (pins, _) = share(&approach, "pins");
    let (lane, _) = share(&approach, "lane");
    assert!(pins < 5.0 && lane > 5.0 * pins, "{approach:?}");
}

/// `spinning`: teapot 68%, floor 32% (Table 1), within 8 points; `walking`: the walls (with
/// the wainscot) take most of the shader evaluations (the paper lists only the walls).
#[test]
fn spinning_and_walking_are_composed_like_the_papers_table_1() {
    let shares = composition("spinning", (0..72).step_by(6));
    eprintln!("spinning: {shares:.2?}");
    let (teapot, _) = share(&shares, "teapot");
    let (floor, _) = share(&shares, "floor");
    assert!((teapot - 68.0).abs() <= 8.0, "teapot {teapot:.1}%");
    assert!((floor - 32.0).abs() <= 8.0, "floor {floor:.1}%");

    let shares = composition("walking", (0..96).step_by(8));
    eprintln!("walking: {shares:.2?}");
    let (walls, _) = share(&shares, "walls");
    let (wainscot, _) = share(&shares, "wainscot");
    assert!(walls + wainscot > 50.0, "{shares:?}");
    for (g, s, _) in &shares {
        assert!(
            g == "walls" || *s < walls,
            "{g} {s:.1}% vs walls {walls:.1}%"
        );
    }
}

/// A spread of static inputs: planes, tilted frames, fine and coarse spacings.
fn inputs() -> Vec<StaticInputs> {
    let mut xs = Vec::new();
    for k in 0..40 {
        let f = k as f32;
        let p = Vec3::new(0.37 * f - 3.0, 0.113 * f * f % 5.0 - 1.0, 0.05 * (f % 7.0));
        let du = [1e-6, 1e-4, 1e-2, 0.3][k % 4];
        xs.push(StaticInputs {
            u: (0.013 * f) % 1.0,
            v: (0.029 * f) % 1.0,
            p,
            n: Vec3::Z,
            dpdu: Vec3::new(1.0, 0.1 * (f % 3.0), 0.02),
            dpdv: Vec3::new(-0.05, 1.0, 0.1),
            du,
            dv: du * 1.7,
        });
    }
    xs
}

fn static_phases() -> Vec<Arc<dyn StaticPhase>> {
    let textures = Arc::new(PinTextures::load(&scenes::texture::texture_dir()).unwrap());
    vec![
        Arc::new(OakplankStatic::default()),
        Arc::new(OakplankStatic::panelling()),
        Arc::new(BowlingBallStatic::default()),
        Arc::new(BowlingPinStatic::new(textures)),
        Arc::new(TilesStatic::default()),
        Arc::new(MarbleStatic::default()),
        Arc::new(MarbleStatic::plaster()),
        Arc::new(MarbleStatic::china()),
    ]
}

#[test]
fn static_phases_are_pure_and_batches_match_single_points() {
    let xs = inputs();
    for phase in static_phases() {
        let c = phase.channels().len();
        let mut batch = vec![0.0; xs.len() * c];
        phase.eval_batch(&xs, &mut batch);
        let mut again = vec![0.0; xs.len() * c];
        phase.eval_batch(&xs, &mut again);
        assert_eq!(batch, again, "{}", phase.name());
        for (x, b) in xs.iter().zip(batch.chunks_exact(c)) {
            let mut one = vec![0.0; c];
            phase.eval(x, &mut one);
            assert_eq!(one, b, "{} at {x:?}", phase.name());
            assert!(
                one.iter().all(|v| v.is_finite()),
                "{}: {one:?}",
                phase.name()
            );
        }
    }
}

#[test]
fn static_phases_do_not_panic_on_bad_input() {
    let bad = [f32::NAN, f32::INFINITY, -f32::INFINITY, 0.0, 1e30, -1e30];
    for phase in static_phases() {
        let c = phase.channels().len();
        for &b in &bad {
            let x = StaticInputs {
                u: b,
                v: b,
                p: Vec3::splat(b),
                n: Vec3::splat(b),
                dpdu: Vec3::new(b, 0.0, 1.0),
                dpdv: Vec3::splat(b),
                du: b,
                dv: b,
            };
            let mut out = vec![0.0; c];
            phase.eval(&x, &mut out);
            // A too-short buffer is tolerated too.
            phase.eval(&x, &mut out[..c - 1]);
        }
    }
}

#[test]
fn noise_work_follows_octaves_and_frequency_clamping() {
    let fine = StaticInputs {
        p: Vec3::new(0.3, 0.2, 0.0),
        n: Vec3::Z,
        dpdu: Vec3::X,
        dpdv: Vec3::Y,
        du: 1e-7,
        dv: 1e-7,
        ..StaticInputs::default()
    };
    let oak = |o| OakplankStatic::default().with_octaves(o).noise_evals(&fine);
    let ball = |o| {
        BowlingBallStatic::default()
            .with_octaves(o)
            .noise_evals(&fine)
    };
    let marble = |o| {
        MarbleStatic {
            octaves: o,
            ..MarbleStatic::default()
        }
        .noise_evals(&fine)
    };
    for cost in [&oak as &dyn Fn(f32) -> u32, &ball, &marble] {
        let counts: Vec<u32> = [2.0, 4.0, 8.0, 16.0].iter().map(|&o| cost(o)).collect();
        assert!(counts.windows(2).all(|w| w[1] > w[0]), "{counts:?}");
        // Roughly proportional: 16 octaves cost at least 4× what 2 do (fixed terms included).
        assert!(counts[3] >= 4 * counts[0], "{counts:?}");
    }
    assert_eq!(oak(16.0) - oak(2.0), 3 * 14, "three warp fBm calls");
    assert_eq!(ball(16.0) - ball(2.0), 14);
    // Frequency clamping: a coarse texel evaluates fewer octaves than a fine one.
    let coarse = StaticInputs {
        du: 1e-2,
        dv: 1e-2,
        ..fine
    };
    let o16 = OakplankStatic::default().with_octaves(16.0);
    assert!(o16.noise_evals(&coarse) < o16.noise_evals(&fine));
}

#[test]
fn pin_textures_load_and_the_label_shows_on_the_front() {
    let textures = Arc::new(PinTextures::load(&scenes::texture::texture_dir()).unwrap());
    let pin = BowlingPinStatic::new(textures);
    let h = pin.height;
    let at = |phi: f32, frac: f32| {
        let r = 0.05;
        StaticInputs {
            u: 0.5,
            v: frac,
            p: Vec3::new(r * phi.cos(), r * phi.sin(), frac * h),
            n: Vec3::new(phi.cos(), phi.sin(), 0.0),
            dpdu: Vec3::new(-phi.sin(), phi.cos(), 0.0) * (std::f32::consts::TAU * r),
            dpdv: Vec3::Z * h,
            du: 1.0 / 512.0,
            dv: 1.0 / 512.0,
        }
    };
    let eval = |x: StaticInputs| {
        let mut o = [0.0; 3];
        pin.eval(&x, &mut o);
        Vec3::from_array(o)
    };
    let front = -std::f32::consts::FRAC_PI_2;
    // Label ink is red: over the label's rows the front has much less green than the back.
    let (mut front_g, mut back_g) = (0.0, 0.0);
    for k in 0..32 {
        let frac = pin.label_bottom + pin.label_height * (k as f32 + 0.5) / 32.0;
        for s in [-0.3, -0.1, 0.1, 0.3] {
            front_g += eval(at(front + s, frac)).y;
            back_g += eval(at(front + std::f32::consts::PI + s, frac)).y;
        }
    }
    assert!(front_g < 0.85 * back_g, "front {front_g} back {back_g}");
    // Neck stripes are red, the body between label and stripes is white-ish.
    let stripe = eval(at(0.0, 0.59));
    let body = eval(at(0.0, 0.52));
    assert!(stripe.x > 2.0 * stripe.y && body.y > 0.5, "{stripe} {body}");
    // Blank textures: no label, so the front looks like the back.
    let blank = BowlingPinStatic::new(Arc::new(PinTextures::blank()));
    let mut o = [0.0; 3];
    blank.eval(
        &at(front, pin.label_bottom + 0.5 * pin.label_height),
        &mut o,
    );
    assert!(o[1] > 0.5, "{o:?}");
}
