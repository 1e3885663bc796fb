//! The SL twins of the scenes' static phases agree with the native phases tile by tile: for
//! each static shader (and instance) of the `bowling`, `spinning`, `walking` and `filtertest`
//! scenes, a 16×16 tile of its shadermap at level 0 and at level 5 (where frequency clamping,
//! the fade of per-plank and per-tile variation, the filtered grooves and grout and the box
//! filter of the checker act), native `eval_batch` against its SL twin (`SL_STATIC_TWINS`,
//! compiled from the shader path, reading textures from the scene's texture path — the
//! hallway's painting) with the native `sl_parameters`.
//!
//! Tolerance: the twins call the same stdlib built-ins with the same f32 operations in the same
//! order, so they are bit-identical (measured max |Δ| = 0 on every tile); the assertion leaves
//! 1e-5 of room for a future interpreter that reassociates f32 arithmetic.

use glam::Vec3;
use render::scene::Scene;
use render::shading::StaticPhase;
use scenes::native::{MarbleStatic, OakplankStatic};
use scenes::sl_adapter::{
    static_phase_flops, ShaderPath, SlStaticPhase, SlTextures, SL_STATIC_TWINS,
};
use std::sync::Arc;

/// Max |native − SL| over one tile of `object` of `scene` at `level`, tile origin (`i0`, `j0`)
/// in level-0 texels (scaled down to the level).
fn tile_difference(scene: &Scene, object: &str, level: u32, (i0, j0): (u32, u32)) -> f32 {
    let obj = scene
        .objects
        .iter()
        .find(|o| o.name == object)
        .unwrap_or_else(|| panic!("no object {object}"));
    let native = &obj.binding.shader.static_phase;
    let (_, twin) = SL_STATIC_TWINS
        .iter()
        .find(|(n, _)| *n == native.name())
        .unwrap_or_else(|| panic!("{} has no SL twin", native.name()));
    let sl = SlStaticPhase::new(
        ShaderPath::default().compile(twin).unwrap(),
        &native.sl_parameters(),
    )
    .unwrap()
    .with_textures(Arc::new(SlTextures::new(scene.texture_path.clone())));
    let xs = obj.tile_inputs(level, (i0 >> level, j0 >> level), 16);
    let c = native.channels().len();
    assert_eq!(sl.channels().len(), c, "{object}: channel count");
    let (mut a, mut b) = (vec![0.0; xs.len() * c], vec![0.0; xs.len() * c]);
    native.eval_batch(&xs, &mut a);
    sl.run(&xs, &mut b).unwrap();
    // The tile holds a real pattern (every colour channel varies), unless the shader is a
    // constant.
    if native.name() != "constant" {
        for ch in 0..3 {
            let vals = a.iter().skip(ch).step_by(c);
            let (lo, hi) = vals.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
            assert!(hi - lo > 1e-4, "{object} level {level}: flat channel {ch}");
        }
    }
    let max = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max);
    println!(
        "{} on {object}, level {level}: max |native − SL| = {max:e}",
        native.name()
    );
    max
}

fn check(scene: &Scene, object: &str, origin: (u32, u32)) {
    for level in [0, 5] {
        let d = tile_difference(scene, object, level, origin);
        assert!(d < 1e-5, "{object} level {level}: max diff {d}");
    }
}

#[test]
fn oakplank_static_matches_native_on_the_lane_side_floor_and_panelling() {
    let bowling = scenes::builtin::bowling::approach();
    // Mid-lane, across a groove (the lane's u runs across the 10 planks).
    check(&bowling, "lane", (1000, 16000));
    check(&bowling, "side_floor_left", (2000, 9000));
    check(
        &scenes::builtin::walking::scene(),
        "wainscot_left",
        (16000, 1000),
    );
}

#[test]
fn marble_static_matches_native_on_walls_and_teapot() {
    // Eight knots (white marble) and six (china).
    check(
        &scenes::builtin::walking::scene(),
        "wall_left",
        (16000, 2000),
    );
    check(&scenes::builtin::spinning::scene(), "teapot_00", (500, 500));
}

#[test]
fn marble_colour_static_matches_native_on_ceiling_and_backdrop() {
    // The plaster (six knots, no polish: the colour channels alone, for matte).
    let walking = scenes::builtin::walking::scene();
    assert_eq!(
        walking
            .objects
            .iter()
            .find(|o| o.name == "ceiling")
            .unwrap()
            .binding
            .shader
            .static_phase
            .name(),
        "marble_colour_static"
    );
    check(&walking, "ceiling", (16000, 2000));
    check(
        &scenes::builtin::bowling::approach(),
        "backdrop",
        (2000, 1000),
    );
}

#[test]
fn tiles_static_matches_native_on_both_floors() {
    // Across grout lines: the hallway's 30 cm tiles, the teapot floor's 1-unit tiles.
    check(&scenes::builtin::walking::scene(), "floor", (700, 1000));
    check(&scenes::builtin::spinning::scene(), "floor", (4090, 4090));
}

#[test]
fn paintedplastic_static_matches_native_on_the_painting() {
    // Level 0 across the gilt frame and its dark lip into the sky; level 5, the right half of
    // the canvas (sun, hills).
    check(&scenes::builtin::walking::scene(), "painting", (500, 30));
}

#[test]
fn constant_static_matches_native_on_the_gutter() {
    check(
        &scenes::builtin::bowling::approach(),
        "gutter_left",
        (100, 2000),
    );
}

#[test]
fn checker_static_matches_native_on_both_planes_filtered_and_exact() {
    // Across check edges near the camera (16 texels a check at level 0) and on the tilted
    // plane; the exact pattern is the filter test's ground truth.
    for filtered in [true, false] {
        let scene = scenes::builtin::filtertest::scene(64, filtered);
        check(&scene, "ground", (16380, 100));
        check(&scene, "tilted", (100, 100));
    }
}

/// FLOPs per evaluation the interpreter counts for the floor (the paper's Table 2 counts by
/// hand: Floor, 280 static FLOPs) on a level-0 tile of the bowling lane, beside the native
/// shader's noise evaluations there (frequency clamping decides how many warp octaves run).
#[test]
fn interpreter_flop_count_of_oakplank_static_on_the_lane() {
    let scene = scenes::builtin::bowling::approach();
    let lane = scene.objects.iter().find(|o| o.name == "lane").unwrap();
    let native = &lane.binding.shader.static_phase;
    let sl = SlStaticPhase::new(
        ShaderPath::default().compile("oakplank_static").unwrap(),
        &native.sl_parameters(),
    )
    .unwrap();
    let xs = lane.tile_inputs(0, (1000, 16000), 16);
    let mut out = vec![0.0; xs.len() * 4];
    let flops = sl.run(&xs, &mut out).unwrap().flops_per_evaluation();
    // The lane keeps the default warp and grain frequencies and octaves, which alone decide
    // the count.
    let noise_evals = OakplankStatic::default().noise_evals(&xs[0]);
    println!(
        "oakplank_static: {flops} FLOPs per evaluation at the lane's level-0 spacing \
         ({noise_evals} noise evaluations; paper Table 2: Floor 280)"
    );
    // The interpreter's cost model (`Builtin` costs): the warp's 3 fBm of 6 octaves (the knob;
    // the clamp would admit ≈ 9 here) and the one grain octave the clamp admits, at 60 each,
    // and the three filteredsnoise at 56 are 1308 of the 1727. Update when the cost model
    // changes.
    assert_eq!(noise_evals, 22);
    assert_eq!(flops, 1727.0);
}

#[test]
fn table_2_flops_are_measured_for_every_static_phase_with_a_twin() {
    // `static_phase_flops` (the compare report's G FLOPs column) finds each phase's twin by the
    // twin table, not by file name: the gutters' native `constant` has the twin
    // `constant_static.sl`, while `constant.sl` is the standard surface shader.
    let scene = scenes::builtin::bowling::approach();
    let path = ShaderPath::default();
    for o in &scene.objects {
        let flops = static_phase_flops(o, &scene.texture_path, &path)
            .unwrap()
            .unwrap_or_else(|| panic!("{}: no SL twin", o.name));
        let expected_zero = o.name.starts_with("gutter");
        assert_eq!(flops == 0.0, expected_zero, "{}: {flops} FLOPs", o.name);
    }
    let lane = scene.objects.iter().find(|o| o.name == "lane").unwrap();
    let at_lane = static_phase_flops(lane, &scene.texture_path, &path).unwrap();
    assert_eq!(at_lane, Some(1727.0));
}

#[test]
fn marble_knot_counts_the_sl_twin_cannot_take_fail_the_swap() {
    let path = ShaderPath::default();
    let twin = path.compile("marble_static").unwrap();
    let mut marble = MarbleStatic::default();
    assert!(SlStaticPhase::new(twin.clone(), &marble.sl_parameters()).is_ok());
    marble.knots.extend([Vec3::ONE; 2]);
    assert_eq!(marble.knots.len(), 10);
    assert!(SlStaticPhase::new(twin, &marble.sl_parameters()).is_err());
}
