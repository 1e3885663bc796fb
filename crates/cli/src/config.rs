//! Command-line flags of `shadermaps render` and `shadermaps compare`, and their validation into
//! a [`RenderConfig`] / [`CompareConfig`] before any work starts (ripgrep style: every bad value
//! is a one-line error). Both commands share one validator per flag.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use render::film::PixelFilter;
use render::renderer::{LookupRate, Mode, RenderSettings};
use render::scene::{Binding, Scene};
use scenes::sl_adapter::{
    count_static_flops, use_auto_factored_shaders, use_sl_shaders, ShaderPath,
};
use shadermap::{EwaParams, FelineParams, Filter, ProbeSpacing, TexelPrecision};
use std::path::PathBuf;

/// Shading mode flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ModeArg {
    /// Static phase in shadermaps, read through the filter.
    Shadermap,
    /// Unfactored: static and dynamic phase at every sample.
    Direct,
}

/// Reconstruction filter flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum FilterArg {
    /// FELINE anisotropic probes (the paper's).
    Feline,
    /// One trilinear probe (isotropic).
    Trilinear,
    /// Elliptical weighted average (reference quality, slow).
    Ewa,
    /// Nearest level-0 texel (no filtering).
    Point,
}

/// FELINE probe spacing flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq, Default)]
pub enum SpacingArg {
    /// `2M/m − 1` probes, one texel apart (the paper's FELINE).
    #[default]
    Texel,
    /// `M/m` probes, two texels apart: about half the probes.
    Minor,
    /// `texel` where the probe budget holds its probes, `minor` where it would blur.
    Adaptive,
}

impl SpacingArg {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        self.spacing().name()
    }

    /// The library's spacing.
    pub fn spacing(self) -> ProbeSpacing {
        match self {
            SpacingArg::Texel => ProbeSpacing::Texel,
            SpacingArg::Minor => ProbeSpacing::Minor,
            SpacingArg::Adaptive => ProbeSpacing::Adaptive,
        }
    }
}

impl FilterArg {
    /// The library filter with default parameters.
    pub fn filter(self) -> Filter {
        self.with_feline(FelineParams::default())
    }

    /// The library filter, FELINE with parameters `p`.
    pub fn with_feline(self, p: FelineParams) -> Filter {
        match self {
            FilterArg::Feline => Filter::Feline(p),
            FilterArg::Trilinear => Filter::Trilinear,
            FilterArg::Ewa => Filter::Ewa(EwaParams::default()),
            FilterArg::Point => Filter::Point,
        }
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            FilterArg::Feline => "feline",
            FilterArg::Trilinear => "trilinear",
            FilterArg::Ewa => "ewa",
            FilterArg::Point => "point",
        }
    }
}

/// Shader implementation flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ShadersArg {
    /// The native Rust shaders.
    Native,
    /// The SL twin of every native phase that has one, phase by phase (the rest stay native),
    /// and the RISpec standard light shaders for the scene's lights.
    Sl,
    /// Like `sl`, but each object whose native pair has an unfactored SL original is shaded
    /// by that original, factored automatically (`sl factor`).
    SlAuto,
}

impl ShadersArg {
    /// Put these shaders in `scene`: for `Sl`, every SL twin found on `shader_path` (searched
    /// before `SHADERMAPS_SHADER_PATH` and the standard shaders), with a note on stderr when the
    /// scene has none. Every `--shader-path` must be a directory, and is refused with
    /// `Native` (it would be ignored).
    pub fn apply(self, scene: &mut Scene, shader_path: &[PathBuf]) -> Result<()> {
        if let (ShadersArg::Native, Some(dir)) = (self, shader_path.first()) {
            bail!(
                "--shader-path `{}` needs --shaders sl or sl-auto (native shaders read no SL files)",
                dir.display()
            );
        }
        check_shader_dirs(shader_path)?;
        let mut path = ShaderPath::default();
        path.dirs.splice(0..0, shader_path.iter().cloned());
        match self {
            ShadersArg::Native => {}
            ShadersArg::Sl => {
                if use_sl_shaders(scene, &path)? == 0 {
                    eprintln!(
                        "shadermaps: note: scene `{}` has no shader with an SL equivalent",
                        scene.name
                    );
                }
            }
            ShadersArg::SlAuto => {
                let done = use_auto_factored_shaders(scene, &path)?;
                eprintln!(
                    "shadermaps: note: scene `{}`: {} objects factored automatically, {} phases kept their hand-factored SL twins",
                    scene.name, done.factored, done.twins
                );
            }
        }
        Ok(())
    }
}

/// Lookup-rate flag: how often shadermap lookups run.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum LookupRateArg {
    /// Once per pixel and stretch of surface, at its covered samples' (u, v) centroid.
    Pixel,
    /// At every sample.
    Sample,
}

impl LookupRateArg {
    /// The renderer's lookup rate.
    pub fn rate(self) -> LookupRate {
        match self {
            LookupRateArg::Pixel => LookupRate::Pixel,
            LookupRateArg::Sample => LookupRate::Sample,
        }
    }
}

/// Texel precision flag: how shadermap tiles store their texels.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum PrecisionArg {
    /// Each static phase's own.
    Auto,
    /// IEEE single, 4 bytes a channel.
    Float,
    /// IEEE half, 2 bytes a channel.
    Half,
}

impl PrecisionArg {
    /// The renderer's override (`None`: each static phase's own).
    pub fn precision(self) -> Option<TexelPrecision> {
        match self {
            PrecisionArg::Auto => None,
            PrecisionArg::Float => Some(TexelPrecision::Float),
            PrecisionArg::Half => Some(TexelPrecision::Half),
        }
    }
}

/// Binding flag: how objects' static phases reach their dynamic phases in shadermap mode.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum BindingArg {
    /// Each object decided from its measured counts and its static phase's FLOPs.
    Auto,
    /// Every object through its shadermap.
    Shadermap,
    /// Every object's static phase at every sample (like `--mode direct`).
    Direct,
}

impl BindingArg {
    /// The renderer's binding.
    pub fn binding(self) -> Binding {
        match self {
            BindingArg::Auto => Binding::Auto,
            BindingArg::Shadermap => Binding::Shadermap,
            BindingArg::Direct => Binding::Direct,
        }
    }

    /// The renderer's binding, with each static phase's FLOPs counted for `auto`.
    pub fn apply(self, scene: &mut Scene) -> Result<Binding> {
        if self == BindingArg::Auto {
            count_static_flops(scene, &ShaderPath::default())?;
        }
        Ok(self.binding())
    }
}

impl ModeArg {
    /// The renderer's mode.
    pub fn mode(self) -> Mode {
        match self {
            ModeArg::Shadermap => Mode::Shadermap,
            ModeArg::Direct => Mode::Direct,
        }
    }
}

/// `--tile-size`: 8, 16, 32 or 64 when given.
pub(crate) fn check_tile_size(tile_size: Option<u32>) -> Result<()> {
    match tile_size {
        Some(t) if !matches!(t, 8 | 16 | 32 | 64) => {
            bail!("bad --tile-size {t}: must be 8, 16, 32 or 64")
        }
        _ => Ok(()),
    }
}

/// Every `--shader-path` is a directory.
pub(crate) fn check_shader_dirs(dirs: &[PathBuf]) -> Result<()> {
    for dir in dirs {
        match std::fs::metadata(dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => bail!("bad --shader-path `{}`: not a directory", dir.display()),
            Err(e) => bail!("bad --shader-path `{}`: {e}", dir.display()),
        }
    }
    Ok(())
}

/// The flags `render` and `compare` share on how the static phase is filtered and bound.
#[derive(Args, Debug, Clone, Copy)]
pub struct ShadingArgs {
    /// Shading rate: the footprint area in pixels that shadermap lookups and direct shading filter
    /// over (RenderMan `ShadingRate`; 1 = the pixel, independent of --spp).
    #[arg(long, default_value_t = 1.0)]
    pub shading_rate: f32,
    /// How static phases reach dynamic phases in shadermap mode: auto (shadermap only where
    /// the paper's cost model says it pays), shadermap, or direct.
    #[arg(long, value_enum, default_value_t = BindingArg::Auto)]
    pub binding: BindingArg,
    /// How often shadermap lookups filter the static channels: once per pixel and stretch of surface,
    /// shared by its samples there, or at every sample (the paper's).
    #[arg(long, value_enum, default_value_t = LookupRateArg::Pixel)]
    pub lookup_rate: LookupRateArg,
    /// How shadermap tiles store their texels: auto (each static phase's choice: half for
    /// colours, float otherwise), float (the static phase's values exactly) or half (half the
    /// memory and memory traffic, 11 significant bits, at most ±65504).
    #[arg(long, value_enum, default_value_t = PrecisionArg::Auto)]
    pub texel_precision: PrecisionArg,
}

impl ShadingArgs {
    /// The validated shading rate and the renderer's binding (FLOPs counted for `auto`).
    pub fn apply(self, scene: &mut Scene) -> Result<(f32, Binding)> {
        Ok((
            check_shading_rate(self.shading_rate)?,
            self.binding.apply(scene)?,
        ))
    }
}

/// The FELINE flags `render` and `compare` share.
#[derive(Args, Debug, Clone, Copy)]
pub struct FelineArgs {
    /// Most FELINE probes per lookup (1 to 64); fewer probes blur along the minor axis at
    /// grazing angles but select coarser levels (fewer static evaluations).
    #[arg(long, default_value_t = FelineParams::default().max_probes())]
    pub max_probes: u32,
    /// FELINE probe spacing along the footprint's major axis.
    #[arg(long, value_enum, default_value_t = SpacingArg::default())]
    pub probe_spacing: SpacingArg,
    /// The fraction (0 to 1) of each mip-level interval over which a FELINE probe blends two
    /// levels: 1 is the paper's trilinear probe, smaller reads one level alone near each level
    /// (GPUs' "brilinear"), reading fewer texels and producing fewer tiles.
    #[arg(long, default_value_t = FelineParams::default().level_blend())]
    pub level_blend: f32,
}

impl FelineArgs {
    /// The validated FELINE parameters (the library's α).
    pub fn params(self) -> Result<FelineParams> {
        let (n, blend) = (self.max_probes, self.level_blend);
        FelineParams::new(n, FelineParams::default().alpha())
            .map_err(|e| anyhow::anyhow!("bad --max-probes {n}: {e}"))?
            .with_spacing(self.probe_spacing.spacing())
            .with_level_blend(blend)
            .map_err(|e| anyhow::anyhow!("bad --level-blend {blend}: {e}"))
    }
}

/// Image format flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum FormatArg {
    /// 8-bit sRGB PNG.
    Png,
    /// Linear float OpenEXR.
    Exr,
}

/// `shadermaps render` flags.
#[derive(Args, Debug, Clone)]
pub struct RenderArgs {
    /// Built-in scene (see `shadermaps scenes`), or a RenderMan RIB file (`*.rib`).
    pub scene: String,
    /// Frames to render: `A..B` (B excluded), or one frame `N` (default: all); for a RIB,
    /// `FrameBegin` numbers.
    #[arg(long)]
    pub frames: Option<String>,
    /// Image size `WxH` (default: the scene's).
    #[arg(long)]
    pub size: Option<String>,
    /// Samples per pixel: 1, 4, 16 or 64.
    #[arg(long, default_value_t = 4)]
    pub spp: u32,
    /// Shading rate and binding.
    #[command(flatten)]
    pub shading: ShadingArgs,
    /// Shading mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shadermap)]
    pub mode: ModeArg,
    /// Shadermap tile size (8, 16, 32, 64; default: each object's own).
    #[arg(long)]
    pub tile_size: Option<u32>,
    /// Shadermap memory budget in MiB (default: unlimited).
    #[arg(long)]
    pub cache_mb: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Shadermap reconstruction filter.
    #[arg(long, value_enum, default_value_t = FilterArg::Feline)]
    pub filter: FilterArg,
    /// FELINE's probes.
    #[command(flatten)]
    pub feline: FelineArgs,
    /// Output directory (default: out/SCENE).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Image format.
    #[arg(long, value_enum, default_value_t = FormatArg::Png)]
    pub format: FormatArg,
    /// Shader implementation: native Rust, or the SL interpreter where an SL equivalent exists.
    #[arg(long, value_enum, default_value_t = ShadersArg::Native)]
    pub shaders: ShadersArg,
    /// Extra SL shader directories, searched before `SHADERMAPS_SHADER_PATH` and the standard
    /// shaders (repeatable).
    #[arg(long)]
    pub shader_path: Vec<PathBuf>,
}

/// A validated render request.
pub struct RenderConfig {
    /// The scene.
    pub scene: Scene,
    /// First frame.
    pub first: u32,
    /// One past the last frame.
    pub end: u32,
    /// Renderer settings.
    pub settings: RenderSettings,
    /// Worker threads.
    pub threads: usize,
    /// Filter flag (for stats).
    pub filter: FilterArg,
    /// Output directory (exists and is writable).
    pub out: PathBuf,
    /// Image format.
    pub format: FormatArg,
}

/// Parse `WxH`.
pub fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .with_context(|| format!("bad --size `{s}`: expected WIDTHxHEIGHT, e.g. 640x360"))?;
    let parse = |t: &str| -> Result<u32> {
        let n: u32 = t
            .trim()
            .parse()
            .with_context(|| format!("bad --size `{s}`: `{t}` is not a whole number"))?;
        if n == 0 || n > 16384 {
            bail!("bad --size `{s}`: each side must be between 1 and 16384");
        }
        Ok(n)
    };
    Ok((parse(w)?, parse(h)?))
}

/// Parse `A..B` or `N` against an animation of `frames` frames.
pub fn parse_frames(s: &str, frames: u32) -> Result<(u32, u32)> {
    let number = |t: &str| -> Result<u32> {
        t.trim()
            .parse()
            .with_context(|| format!("bad --frames `{s}`: `{t}` is not a frame number"))
    };
    let (a, b) = match s.split_once("..") {
        Some((a, b)) => (number(a)?, number(b)?),
        None => {
            let n = number(s)?;
            (n, n.saturating_add(1))
        }
    };
    if a >= b {
        bail!("bad --frames `{s}`: the range is empty (write A..B with A < B)");
    }
    if b > frames {
        bail!("bad --frames `{s}`: the scene has frames 0..{frames}");
    }
    Ok((a, b))
}

/// Make sure `dir` exists and a file can be written in it.
pub fn writable_dir(dir: &std::path::Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output directory `{}`", dir.display()))?;
    let probe = dir.join(".shadermaps-write-test");
    std::fs::write(&probe, b"")
        .with_context(|| format!("output directory `{}` is not writable", dir.display()))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// Samples per pixel must be 1, 4, 16 or 64.
pub(crate) fn check_spp(flag: &str, spp: u32) -> Result<()> {
    if !matches!(spp, 1 | 4 | 16 | 64) {
        bail!("bad {flag} {spp}: must be 1, 4, 16 or 64");
    }
    Ok(())
}

/// `--shading-rate`: a footprint area in pixels, in (0, 1024].
pub(crate) fn check_shading_rate(rate: f32) -> Result<f32> {
    if !(rate > 0.0 && rate <= render::raster::MAX_SHADING_RATE) {
        bail!("bad --shading-rate {rate}: must be a positive area in pixels, at most 1024");
    }
    Ok(rate)
}

/// `--threads`: 1 to 1024, all cores by default.
pub(crate) fn thread_count(threads: Option<usize>) -> Result<usize> {
    Ok(match threads {
        Some(0) => bail!("bad --threads 0: need at least one thread"),
        Some(n) if n > 1024 => bail!("bad --threads {n}: at most 1024"),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    })
}

impl RenderArgs {
    /// The renderer's settings from these flags and the values validated from them.
    pub(crate) fn settings(
        &self,
        (width, height): (u32, u32),
        shading_rate: f32,
        cache_budget_bytes: Option<usize>,
        binding: Binding,
    ) -> Result<RenderSettings> {
        Ok(RenderSettings {
            width,
            height,
            spp: self.spp,
            shading_rate,
            lookup_rate: self.shading.lookup_rate.rate(),
            mode: self.mode.mode(),
            filter: self.filter.with_feline(self.feline.params()?),
            tile_size: self.tile_size,
            texel_precision: self.shading.texel_precision.precision(),
            cache_budget_bytes,
            pixel_filter: PixelFilter::GAUSSIAN,
            binding: Some(binding),
        })
    }
}

/// `--cache-mb`: a positive number of MiB holding at least one tile of the scene's largest per
/// worker thread (each thread keeps the tiles it is reading resident), or unlimited.
fn cache_budget(
    mb: Option<f64>,
    scene: &Scene,
    tile_size: Option<u32>,
    threads: usize,
) -> Result<Option<usize>> {
    let Some(mb) = mb else { return Ok(None) };
    if !(mb.is_finite() && mb > 0.0) {
        bail!("bad --cache-mb {mb}: must be a positive number of MiB");
    }
    let largest_tile = scene
        .objects
        .iter()
        .map(|o| {
            let side = tile_size.unwrap_or(o.binding.shadermap.tile_size) as usize;
            side * side * o.binding.shader.static_phase.channels().len() * 4
        })
        .max()
        .unwrap_or(0);
    let least = largest_tile * threads;
    let bytes = mb * 1024.0 * 1024.0;
    if bytes < least as f64 {
        bail!(
            "bad --cache-mb {mb}: below one tile per thread ({least} bytes = {threads} threads × \
             {largest_tile} bytes, the scene's largest tile)"
        );
    }
    Ok(Some(bytes as usize))
}

/// Look up a built-in scene, listing the known ones when it is unknown.
pub fn builtin_scene(name: &str) -> Result<Scene> {
    match scenes::find(name) {
        Some(s) => Ok((s.build)()),
        None => {
            let known: Vec<&str> = scenes::builtin::SCENES.iter().map(|s| s.name).collect();
            bail!("unknown scene `{name}`; known scenes: {}", known.join(", "))
        }
    }
}

impl RenderConfig {
    /// Validate flags into a configuration.
    pub fn from_args(a: RenderArgs) -> Result<Self> {
        let mut scene = builtin_scene(&a.scene)?;
        let (shading_rate, binding) = a.shading.apply(&mut scene)?;
        a.shaders.apply(&mut scene, &a.shader_path)?;
        let (width, height) = match &a.size {
            Some(s) => parse_size(s)?,
            None => (scene.camera.width(), scene.camera.height()),
        };
        let (first, end) = match &a.frames {
            Some(s) => parse_frames(s, scene.frames)?,
            None => (0, scene.frames),
        };
        check_spp("--spp", a.spp)?;
        check_tile_size(a.tile_size)?;
        let threads = thread_count(a.threads)?;
        let cache_budget_bytes = cache_budget(a.cache_mb, &scene, a.tile_size, threads)?;
        let settings = a.settings((width, height), shading_rate, cache_budget_bytes, binding)?;
        let out = a
            .out
            .unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
        writable_dir(&out)?;
        Ok(RenderConfig {
            settings,
            scene,
            first,
            end,
            threads,
            filter: a.filter,
            out,
            format: a.format,
        })
    }
}

/// `shadermaps compare` flags.
#[derive(Args, Debug, Clone)]
pub struct CompareArgs {
    /// Built-in scene.
    pub scene: String,
    /// Output directory (default: out/compare-SCENE).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Image size `WxH` (default: a quarter of the scene's size in each direction; see --full).
    #[arg(long)]
    pub size: Option<String>,
    /// Render at the scene's full size (e.g. 1280x720).
    #[arg(long)]
    pub full: bool,
    /// Frames `A..B` (default: all).
    #[arg(long)]
    pub frames: Option<String>,
    /// Samples per pixel for both modes.
    #[arg(long, default_value_t = 4)]
    pub spp: u32,
    /// Shading rate and binding.
    #[command(flatten)]
    pub shading: ShadingArgs,
    /// Samples per pixel of the direct reference.
    #[arg(long, default_value_t = 64)]
    pub reference_spp: u32,
    /// Number of frames rendered as reference (the scene's figure frames where it names them,
    /// else spread over the animation).
    #[arg(long, default_value_t = 3)]
    pub reference_frames: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// FELINE's probes.
    #[command(flatten)]
    pub feline: FelineArgs,
    /// Skip the tile-size, probe-budget, complexity, lookup-rate and baking studies.
    #[arg(long)]
    pub no_studies: bool,
    /// Time the comparison and the complexity study as the fastest of N interleaved runs of
    /// each mode (a busy machine only ever slows a run down).
    #[arg(long, default_value_t = 1)]
    pub repeat: u32,
}

/// Most runs of each mode `--repeat` asks for.
const MAX_REPEAT: u32 = 20;

/// A validated compare request.
pub struct CompareConfig {
    /// The scene.
    pub scene: Scene,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// First frame.
    pub first: u32,
    /// One past the last frame.
    pub end: u32,
    /// Samples per pixel of both modes.
    pub spp: u32,
    /// Shading rate of both modes (the reference's is one sample's, 1/reference_spp).
    pub shading_rate: f32,
    /// How often the shadermap runs' lookups run.
    pub lookup_rate: LookupRate,
    /// How the shadermap runs' tiles store their texels (`None`: each static phase's own).
    pub texel_precision: Option<TexelPrecision>,
    /// Binding of the shadermap runs.
    pub binding: Binding,
    /// Samples per pixel of the direct reference.
    pub reference_spp: u32,
    /// Frames rendered as reference (at least one).
    pub reference_frames: u32,
    /// Worker threads.
    pub threads: usize,
    /// FELINE with the requested probe bound.
    pub filter: Filter,
    /// Skip the studies.
    pub no_studies: bool,
    /// Timed runs of each mode (the fastest counts), 1 to [`MAX_REPEAT`].
    pub repeat: u32,
    /// Output directory (exists and is writable).
    pub out: PathBuf,
}

impl CompareConfig {
    /// Validate flags into a configuration.
    pub fn from_args(a: CompareArgs) -> Result<Self> {
        let mut scene = builtin_scene(&a.scene)?;
        let (shading_rate, binding) = a.shading.apply(&mut scene)?;
        let (width, height) = match (&a.size, a.full) {
            (Some(_), true) => bail!("--size and --full exclude each other"),
            (Some(s), false) => parse_size(s)?,
            (None, true) => (scene.camera.width(), scene.camera.height()),
            (None, false) => (
                (scene.camera.width() / 4).max(16),
                (scene.camera.height() / 4).max(16),
            ),
        };
        let (first, end) = match &a.frames {
            Some(s) => parse_frames(s, scene.frames)?,
            None => (0, scene.frames),
        };
        check_spp("--spp", a.spp)?;
        check_spp("--reference-spp", a.reference_spp)?;
        if a.reference_frames == 0 {
            bail!("bad --reference-frames 0: need at least one");
        }
        if !(1..=MAX_REPEAT).contains(&a.repeat) {
            bail!("bad --repeat {}: need 1 to {MAX_REPEAT} runs", a.repeat);
        }
        let threads = thread_count(a.threads)?;
        let out = a
            .out
            .unwrap_or_else(|| PathBuf::from("out").join(format!("compare-{}", scene.name)));
        writable_dir(&out)?;
        Ok(CompareConfig {
            filter: Filter::Feline(a.feline.params()?),
            scene,
            width,
            height,
            first,
            end,
            spp: a.spp,
            shading_rate,
            lookup_rate: a.shading.lookup_rate.rate(),
            texel_precision: a.shading.texel_precision.precision(),
            binding,
            reference_spp: a.reference_spp,
            reference_frames: a.reference_frames,
            threads,
            no_studies: a.no_studies,
            repeat: a.repeat,
            out,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_frames_parse_or_explain() {
        assert_eq!(parse_size("640x360").unwrap(), (640, 360));
        assert!(parse_size("640").is_err());
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("axb").is_err());
        assert_eq!(parse_frames("3..7", 48).unwrap(), (3, 7));
        assert_eq!(parse_frames("5", 48).unwrap(), (5, 6));
        assert!(parse_frames("7..3", 48).is_err());
        assert!(parse_frames("0..49", 48).is_err());
        assert!(parse_frames("x..3", 48).is_err());
    }
}
