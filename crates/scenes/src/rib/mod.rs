//! RIB animations as the engine's scenes, frame by frame, with shadermaps kept across frames.
//!
//! [`RibAnimation`] reads one `FrameBegin … FrameEnd` world at a time (`rib::FrameReader`
//! streams) and applies it to one [`Renderer`] through its between-frames calls
//! (`set_camera`, `set_lights`, `set_pose`, `add_object`, `set_visible`), so a long animation
//! is rendered in constant memory apart from the shadermaps themselves.
//!
//! **Identity across frames** (the paper keeps a shadermap while the static inputs stay):
//! a primitive is the same object as in the previous frame when it has the same
//! `Attribute "identifier" "name"` (the n-th primitive of that name), or, without one, the same
//! position in the world block; it keeps its shadermap when its static inputs are unchanged —
//! the same geometry in object space (request, arguments, parameter list), the same shaders and
//! parameter values, the same shader space relative to the object and shadermap settings
//! (compared as a 64-bit hash of their exact text). Then only its pose is updated: rigid motion
//! keeps the shadermap. Otherwise the old object is hidden and a new one, with a new shadermap,
//! takes its place ([`IdentityStats::replaced`]). Objects missing from a frame are hidden.
//! Decision: a changed *dynamic* shader or parameter also makes a new object (the engine binds
//! one shader per object); lights and camera change freely.
//!
//! Sub-modules: [`space`] (RIB matrices and camera), [`geometry`] (primitives as surfaces;
//! [`patch_mesh`], [`polygons`]), [`shading`] (shaders and lights by name).

pub mod export;
pub mod geometry;
pub mod patch_mesh;
pub mod polygons;
pub mod shading;
pub mod space;

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};

use glam::Vec3;
use render::animation::Animated;
use render::camera::{Camera, CameraPose};
use render::renderer::{RenderSettings, Renderer};
use render::scene::{Object, Scene, ShaderBinding};
use render::surface::TessQuality;
use rib::{Frame, FrameReader, Primitive, RibReader, Warning};

use crate::error::RibSceneError;
use crate::sl_adapter::sl_phase_flops;
use geometry::object_geometry;
use shading::ShaderLibrary;
use space::{camera_space, similarity};

/// How objects fared across the frames read so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IdentityStats {
    /// Frames read.
    pub frames: u32,
    /// Objects created (each with a new shadermap), first frame included.
    pub created: u32,
    /// Primitives matched to the previous frame's object with unchanged static inputs.
    pub kept: u32,
    /// Primitives whose static inputs changed: a new object and shadermap replaced the old.
    pub replaced: u32,
}

/// What a frame read from the RIB says beyond its scene.
#[derive(Debug, Clone, PartialEq)]
pub struct RibFrameInfo {
    /// `FrameBegin`'s number (`None` without frame blocks).
    pub number: Option<i32>,
    /// The `Display` file name in force, and whether the frame block set it (a per-frame
    /// name) rather than the file.
    pub display: Option<(String, bool)>,
    /// Whether the image must be flipped left to right (a left-handed RIB camera).
    pub mirrored: bool,
    /// `Format` width and height.
    pub format: (u32, u32),
    /// `PixelSamples` x × y and `ShadingRate`.
    pub samples: (f32, f32),
}

/// One object slot of the identity rule.
struct Slot {
    object: usize,
    key: u64,
    /// Objects made for this identity so far (names the next one).
    generation: u32,
}

/// A RIB animation being rendered.
pub struct RibAnimation {
    name: String,
    reader: FrameReader,
    library: ShaderLibrary,
    base: PathBuf,
    slots: HashMap<String, Slot>,
    stats: IdentityStats,
    /// Warnings of the conversion (once per message), beside the reader's.
    warnings: Vec<Warning>,
    warned: std::collections::HashSet<String>,
}

/// A hasher fed by `Debug` text, so keys are hashed without building the text.
struct HashWriter(std::collections::hash_map::DefaultHasher);

impl std::fmt::Write for HashWriter {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        s.hash(&mut self.0);
        Ok(())
    }
}

fn hash_of(parts: &[&dyn std::fmt::Debug]) -> u64 {
    let mut w = HashWriter(Default::default());
    for p in parts {
        let _ = std::fmt::write(&mut w, format_args!("{p:?}\u{1f}"));
    }
    w.0.finish()
}

impl RibAnimation {
    /// Opens a RIB file; shaders are searched on its search path, then `shader_dirs`.
    pub fn open(path: &Path, shader_dirs: Vec<PathBuf>) -> Result<Self, RibSceneError> {
        let reader = FrameReader::new(RibReader::open(path)?);
        Ok(Self::with(reader, path, shader_dirs))
    }

    /// RIB text in memory (tests), resolved relative to the current directory.
    pub fn from_text(label: &str, text: &str, shader_dirs: Vec<PathBuf>) -> Self {
        let reader = FrameReader::new(RibReader::from_text(label, text));
        Self::with(reader, Path::new(label), shader_dirs)
    }

    fn with(reader: FrameReader, path: &Path, shader_dirs: Vec<PathBuf>) -> Self {
        RibAnimation {
            name: path
                .file_stem()
                .map_or_else(|| "rib".into(), |s| s.to_string_lossy().into_owned()),
            base: reader.base_dir().to_path_buf(),
            reader,
            library: ShaderLibrary::new(shader_dirs),
            slots: HashMap::new(),
            stats: IdentityStats::default(),
            warnings: Vec::new(),
            warned: Default::default(),
        }
    }

    /// The scene name (the file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// How objects fared so far.
    pub fn stats(&self) -> IdentityStats {
        self.stats
    }

    /// Warnings met since the last call (unsupported requests, once per name).
    pub fn take_warnings(&mut self) -> Vec<Warning> {
        let mut w = self.reader.take_warnings();
        w.append(&mut self.warnings);
        w
    }

    /// Reads the first frame and makes a renderer for it with `settings` (`width`/`height`
    /// of 0 take the RIB's `Format`); `None` for a file without frames.
    pub fn start(
        &mut self,
        mut settings: RenderSettings,
    ) -> Result<Option<(Renderer, RibFrameInfo)>, RibSceneError> {
        let Some(frame) = self.reader.next_frame()? else {
            return Ok(None);
        };
        if settings.width == 0 || settings.height == 0 {
            (settings.width, settings.height) = (frame.options.format.0, frame.options.format.1);
        }
        let (camera, info) = self.camera(&frame)?;
        let scene = Scene {
            name: self.name.clone(),
            camera,
            lights: Vec::new(),
            objects: Vec::new(),
            // A streamed animation does not know its length.
            frames: u32::MAX,
            fps: 24.0,
            background: frame
                .options
                .extension
                .floats("background")
                .filter(|v| v.len() == 3)
                .map_or(Vec3::ZERO, |v| Vec3::new(v[0], v[1], v[2])),
            texture_path: frame
                .options
                .texture_path
                .iter()
                .map(|d| self.base.join(d))
                .collect(),
        };
        let mut renderer = Renderer::new(scene, settings)?;
        self.apply(&frame, &mut renderer)?;
        Ok(Some((renderer, info)))
    }

    /// Reads the next frame and applies it to `renderer`; `None` at the end of the file.
    pub fn advance(
        &mut self,
        renderer: &mut Renderer,
    ) -> Result<Option<RibFrameInfo>, RibSceneError> {
        let Some(frame) = self.reader.next_frame()? else {
            return Ok(None);
        };
        let (camera, info) = self.camera(&frame)?;
        renderer.set_camera(camera)?;
        self.apply(&frame, renderer)?;
        Ok(Some(info))
    }

    fn camera(&self, frame: &Frame) -> Result<(Camera, RibFrameInfo), RibSceneError> {
        let o = &frame.options;
        let (w, h, _) = o.format;
        let (projection, fov) = &o.projection;
        if projection != "perspective" {
            return Err(RibSceneError::at(
                &frame.at,
                format!("Projection \"{projection}\" is not supported (only \"perspective\")"),
            ));
        }
        // RISpec's fov spans the shorter image side; the engine's is vertical.
        let fov = fov.unwrap_or(90.0);
        let fov_y = if w >= h {
            fov
        } else {
            (2.0 * ((fov.to_radians() * 0.5).tan() * h as f32 / w as f32).atan()).to_degrees()
        };
        let ext = &o.extension;
        let point = |n: &str| {
            ext.floats(n)
                .filter(|v| v.len() == 3)
                .map(|v| Vec3::new(v[0], v[1], v[2]))
        };
        let exact_pose = match (point("eye"), point("target"), point("up")) {
            (Some(eye), Some(target), Some(up)) => Some(CameraPose::LookAt {
                eye: Animated::Constant(eye),
                target: Animated::Constant(target),
                up,
            }),
            _ => match (ext.floats("camerarotation"), point("cameraposition")) {
                (Some(&[x, y, z, w]), Some(p)) => Some(CameraPose::Transform(Animated::Constant(
                    render::transform::Transform {
                        rotation: glam::Quat::from_xyzw(x, y, z, w),
                        scale: 1.0,
                        translation: p,
                    },
                ))),
                _ => None,
            },
        };
        let space = camera_space(&frame.camera_from_world).ok_or_else(|| {
            RibSceneError::at(
                &frame.at,
                "the camera transform is not a rotation, uniform scale and translation",
            )
        })?;
        let mirrored = space.mirrored && exact_pose.is_none();
        let pose = exact_pose.unwrap_or(CameraPose::Transform(Animated::Constant(
            space.world_from_camera,
        )));
        let mut camera = Camera::new(pose, fov_y, w, h)
            .map_err(|e| RibSceneError::at(&frame.at, e.to_string()))?;
        let near = o.clipping.0;
        if near.is_finite() && near > render::camera::DEFAULT_NEAR {
            camera = camera
                .with_near(near)
                .map_err(|e| RibSceneError::at(&frame.at, e.to_string()))?;
        }
        let per_frame = o.display != self.reader.file_options().display;
        Ok((
            camera,
            RibFrameInfo {
                number: frame.number,
                display: o.display.as_ref().map(|(n, _, _)| (n.clone(), per_frame)),
                mirrored,
                format: (w, h),
                samples: (o.pixel_samples.0 * o.pixel_samples.1, o.shading_rate),
            },
        ))
    }

    /// Matches the frame's primitives to the objects (the identity rule) and updates the
    /// renderer.
    fn apply(&mut self, frame: &Frame, renderer: &mut Renderer) -> Result<(), RibSceneError> {
        let o = &frame.options;
        let lights = self
            .library
            .lights(&frame.world.lights, &o.shader_path, &self.base)?;
        renderer.set_lights(lights);
        let mut seen = vec![false; renderer.scene().objects.len()];
        let mut occurrences: HashMap<&str, u32> = HashMap::new();
        // Patch sets (our extension): each member's position in its set, and the set's meshes
        // tessellated together once a member is new.
        let mut set_members: HashMap<&str, Vec<usize>> = HashMap::new();
        for (k, prim) in frame.world.primitives.iter().enumerate() {
            if let Some(set) = prim.attributes.extension.string("patchset") {
                set_members.entry(set).or_default().push(k);
            }
        }
        let mut set_meshes: HashMap<&str, Vec<std::sync::Arc<render::surface::TriMesh>>> =
            HashMap::new();
        for (k, prim) in frame.world.primitives.iter().enumerate() {
            let id = match &prim.attributes.identifier {
                Some(name) => {
                    let n = occurrences.entry(name.as_str()).or_insert(0);
                    *n += 1;
                    if *n == 1 {
                        name.clone()
                    } else {
                        format!("{name}.{n}")
                    }
                }
                None => format!("{} {k}", geometry_name(prim)),
            };
            let shading = self.library.shading(
                &prim.attributes,
                &o.shader_path,
                &o.texture_path,
                &self.base,
                &prim.at,
            )?;
            let ext = &prim.attributes.extension;
            // Our extension's exact pose wins over the CTM's decomposition (`export`).
            let rigid = match exact_similarity(ext, "", &prim.at)? {
                Some(t) => Some(t),
                None => similarity(&prim.world_from_object),
            };
            // Shader space relative to the object (RISpec: the CTM at `Surface`): exactly the
            // identity when the CTM did not change since `Surface` (no rounding noise that
            // would differ from frame to frame as the object moves); relative to the world
            // when the object's transform is baked into its points.
            let world_from_shader = prim.attributes.world_from_shader;
            let shader_from_object = if world_from_shader == prim.world_from_object {
                glam::Mat4::IDENTITY
            } else if rigid.is_none() {
                world_from_shader.inverse()
            } else {
                world_from_shader.inverse() * prim.world_from_object
            };
            // Parameter lists without their locations (a later frame is elsewhere in the
            // file), and without the pose, which may change.
            let strip = |l: &rib::ParamList| -> Vec<_> {
                l.0.iter()
                    .filter(|p| !POSE.contains(&p.name.as_str()))
                    .map(|p| (p.name.clone(), p.decl, p.values.clone()))
                    .collect()
            };
            let key = hash_of(&[
                &prim.geometry,
                &strip(&prim.params),
                &strip(ext),
                &rigid.is_none().then_some(prim.world_from_object),
                &shader_from_object,
                &shading.key,
                &prim.attributes.basis,
            ]);
            match self.slots.get_mut(&id) {
                Some(slot) if slot.key == key => {
                    if let Some(t) = rigid {
                        renderer.set_pose(slot.object, Animated::Constant(t));
                    }
                    renderer.set_visible(slot.object, true);
                    seen[slot.object] = true;
                    self.stats.kept += 1;
                    continue;
                }
                _ => {}
            }
            let mut lossy = Vec::new();
            let mut g = object_geometry(prim, &mut |m| lossy.push(m.to_string()))?;
            if let Some(t) = rigid {
                g.world_from_object = t;
            }
            extension_geometry(ext, &prim.at, &mut g)?;
            let mut mesh = None;
            if let Some(set) = ext.string("patchset") {
                let members = &set_members[set];
                if !set_meshes.contains_key(set) {
                    let patches = members
                        .iter()
                        .map(|&m| bezier_patch(&frame.world.primitives[m]))
                        .collect::<Result<Vec<_>, _>>()?;
                    let meshes =
                        render::surface::tessellate_patch_set(&patches, TessQuality::default());
                    set_meshes.insert(set, meshes.into_iter().map(std::sync::Arc::new).collect());
                }
                let at = members.iter().position(|&m| m == k).unwrap_or(0);
                g.surface = std::sync::Arc::new(bezier_patch(prim)?);
                mesh = set_meshes[set].get(at).cloned();
            }
            for message in lossy {
                if self.warned.insert(message.clone()) {
                    self.warnings.push(Warning {
                        at: prim.at.clone(),
                        message,
                    });
                }
            }
            let exact_shader = exact_similarity(ext, "shader", &prim.at)?;
            let shader_from_object = exact_shader
                .or_else(|| similarity(&shader_from_object))
                .ok_or_else(|| {
                    RibSceneError::at(
                    &prim.at,
                    "shader space is not a rotation, uniform scale and translation of the object",
                )
                })?;
            let generation = self.slots.get(&id).map_or(0, |s| s.generation + 1);
            let name = if generation == 0 {
                id.clone()
            } else {
                format!("{id} ({})", generation + 1)
            };
            let mut shadermap = shading.shadermap;
            (shadermap.wrap_u, shadermap.wrap_v) = g.wrap;
            let mut binding = ShaderBinding::new(shading.shader, shader_from_object, shadermap);
            binding.binding = shading.binding;
            let mut object = Object {
                name,
                group: prim
                    .attributes
                    .identifier
                    .clone()
                    .unwrap_or_else(|| id.clone()),
                surface: g.surface,
                tessellation: TessQuality::default(),
                mesh,
                world_from_object: Animated::Constant(g.world_from_object),
                binding,
            };
            // What the auto binding weighs (counted once per new object).
            let flops = sl_phase_flops(&shading.static_phase, &object).map_err(|source| {
                RibSceneError::Shader {
                    at: prim.at.clone(),
                    source,
                }
            })?;
            object.binding.static_flops = Some(flops);
            let index = renderer.add_object(object)?;
            seen.push(true);
            if let Some(old) = self.slots.insert(
                id,
                Slot {
                    object: index,
                    key,
                    generation,
                },
            ) {
                renderer.set_visible(old.object, false);
                seen[old.object] = false;
                self.stats.replaced += 1;
            } else {
                self.stats.created += 1;
            }
            if generation > 0 {
                self.stats.created += 1;
            }
        }
        for (k, s) in seen.iter().enumerate() {
            if !s {
                renderer.set_visible(k, false);
            }
        }
        self.stats.frames += 1;
        Ok(())
    }
}

/// The request name of a primitive (names objects without an identifier).
fn geometry_name(prim: &Primitive) -> &'static str {
    match prim.geometry {
        rib::Geometry::Sphere { .. } => "Sphere",
        rib::Geometry::Cylinder { .. } => "Cylinder",
        rib::Geometry::Cone { .. } => "Cone",
        rib::Geometry::Disk { .. } => "Disk",
        rib::Geometry::Torus { .. } => "Torus",
        rib::Geometry::Hyperboloid { .. } => "Hyperboloid",
        rib::Geometry::Paraboloid { .. } => "Paraboloid",
        rib::Geometry::Patch { .. } => "Patch",
        rib::Geometry::PatchMesh { .. } => "PatchMesh",
        rib::Geometry::Polygon { .. } => "Polygon",
        rib::Geometry::PointsPolygons { .. } => "PointsPolygons",
        rib::Geometry::PointsGeneralPolygons { .. } => "PointsGeneralPolygons",
    }
}

/// The extension's names of an object's pose (not part of its identity).
const POSE: &[&str] = &["rotation", "scale", "translation"];

/// The similarity our extension gives with names prefixed by `prefix` (`rotation`, `scale`,
/// `translation`), taken as is (no renormalization, so it is the engine's bit for bit).
fn exact_similarity(
    ext: &rib::ParamList,
    prefix: &str,
    at: &rib::Location,
) -> Result<Option<render::transform::Transform>, RibSceneError> {
    let get = |n: &str| ext.floats(&format!("{prefix}{n}"));
    match (get("rotation"), get("scale"), get("translation")) {
        (None, None, None) => Ok(None),
        (Some(&[x, y, z, w]), Some(&[s]), Some(&[tx, ty, tz])) => {
            let rotation = glam::Quat::from_xyzw(x, y, z, w);
            if !(rotation.is_normalized() && s > 0.0) {
                return Err(RibSceneError::at(at, format!("shadermaps {prefix}rotation must be a unit quaternion and {prefix}scale positive")));
            }
            Ok(Some(render::transform::Transform {
                rotation,
                scale: s,
                translation: Vec3::new(tx, ty, tz),
            }))
        }
        _ => Err(RibSceneError::at(
            at,
            format!("shadermaps {prefix}rotation, {prefix}scale and {prefix}translation take 4, 1 and 3 numbers, all three"),
        )),
    }
}

/// Our extension's wrap modes and surface of revolution, over the primitive's.
fn extension_geometry(
    ext: &rib::ParamList,
    at: &rib::Location,
    g: &mut geometry::ObjectGeometry,
) -> Result<(), RibSceneError> {
    use render::surface::revolution::{Profile, ProfileKind, SurfaceOfRevolution};
    use shadermap::Wrap;
    if let Some(rib::Param {
        values: rib::Values::Strings(w),
        ..
    }) = ext.get("wrap")
    {
        let mode = |s: &str| match s {
            "periodic" => Ok(Wrap::Periodic),
            "clamp" => Ok(Wrap::Clamp),
            other => Err(RibSceneError::at(
                at,
                format!("shadermaps wrap {other:?}: periodic or clamp"),
            )),
        };
        match w.as_slice() {
            [u, v] => g.wrap = (mode(u)?, mode(v)?),
            _ => return Err(RibSceneError::at(at, "shadermaps wrap takes two modes")),
        }
    }
    if let Some(p) = ext.floats("profile") {
        let kind = match ext.string("profilekind") {
            None | Some("linear") => ProfileKind::Linear,
            Some("catmull-rom") => ProfileKind::CatmullRom,
            Some(other) => {
                return Err(RibSceneError::at(
                    at,
                    format!("shadermaps profilekind {other:?}"),
                ))
            }
        };
        if p.len() % 2 != 0 {
            return Err(RibSceneError::at(
                at,
                "shadermaps profile takes (r, z) pairs",
            ));
        }
        let points = p
            .chunks_exact(2)
            .map(|c| glam::Vec2::new(c[0], c[1]))
            .collect();
        let profile =
            Profile::new(points, kind).map_err(|e| RibSceneError::at(at, e.to_string()))?;
        g.surface = std::sync::Arc::new(SurfaceOfRevolution::new(profile));
    }
    Ok(())
}

/// A patch-set member as the engine's Bézier patch: a `Patch "bicubic"` under the Bézier
/// basis (`cp[i][j]`, u along j: RIB's points, u fastest).
fn bezier_patch(prim: &Primitive) -> Result<render::surface::BezierPatch, RibSceneError> {
    let bezier = prim.attributes.basis == (rib::BasisMatrix::BEZIER, rib::BasisMatrix::BEZIER);
    match (&prim.geometry, prim.params.floats("P")) {
        (rib::Geometry::Patch { bicubic: true }, Some(p)) if bezier && p.len() == 48 => {
            let mut cp = [[Vec3::ZERO; 4]; 4];
            for (k, c) in p.chunks_exact(3).enumerate() {
                cp[k / 4][k % 4] = Vec3::new(c[0], c[1], c[2]);
            }
            Ok(render::surface::BezierPatch::new(cp))
        }
        _ => Err(RibSceneError::at(
            &prim.at,
            "a shadermaps patchset member must be a bicubic Bézier Patch",
        )),
    }
}
