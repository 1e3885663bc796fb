//! The graphics state machine (RISpec 3.2 ch. 4): options, the camera, and one `FrameBegin …
//! FrameEnd` world at a time as a plain [`Frame`].
//!
//! Transforms follow RISpec: the current transformation (CTM) before `WorldBegin` is
//! `camera_from_world`; inside the world it restarts at the identity and each primitive keeps
//! its `world_from_object`. RIB matrices are row-major for row vectors (p' = p·M), stored here
//! as glam column-vector matrices (the transpose), so `Translate` and friends post-multiply.
//! RIB camera space is left-handed (+z into the screen); the content layer flips it.
//!
//! Options given inside a frame block last until its `FrameEnd`; those outside frames last
//! for the rest of the file. A file without `FrameBegin` is one frame, numbered `None`.
//! Unsupported requests, options and attributes are reported once per name as
//! [`Warning`]s; more than [`MAX_UNKNOWN_NAMES`] names that are no requests at all, or
//! [`MAX_UNKNOWN_REQUESTS`] such requests, mean the input is not RIB (an error, so garbage
//! stops early).

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat4, Vec3};

use crate::diag::{Location, RibError, Warning};
use crate::param::{ClassCounts, ParamList, Values};
use crate::reader::RibReader;
use crate::request::{BasisMatrix, Geometry, Request};
use crate::{MAX_FRAME_VALUES, MAX_NESTING, MAX_UNKNOWN_NAMES, MAX_UNKNOWN_REQUESTS, MAX_WARNINGS};

/// The options a frame is rendered with.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// `Format` width, height, pixel aspect (RISpec default 640 × 480, 1).
    pub format: (u32, u32, f32),
    /// `PixelSamples` (default 2 × 2).
    pub pixel_samples: (f32, f32),
    /// `ShadingRate` (default 1), the last one given before `WorldBegin`.
    pub shading_rate: f32,
    /// `Projection`: name and its `fov` (default `orthographic`; `perspective` fov 90°).
    pub projection: (String, Option<f32>),
    /// `Clipping` near, far.
    pub clipping: (f32, f32),
    /// `Display` name, type, mode.
    pub display: Option<(String, String, String)>,
    /// `Option "searchpath" "shader"` entries.
    pub shader_path: Vec<PathBuf>,
    /// `Option "searchpath" "texture"` entries.
    pub texture_path: Vec<PathBuf>,
    /// `Option "shadermaps" …`: our exact-scene extension (the exporter's camera pose and
    /// background; see `scenes::rib::export`).
    pub extension: ParamList,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            format: (640, 480, 1.0),
            pixel_samples: (2.0, 2.0),
            shading_rate: 1.0,
            projection: ("orthographic".into(), None),
            clipping: (f32::EPSILON, f32::INFINITY),
            display: None,
            shader_path: Vec::new(),
            texture_path: Vec::new(),
            extension: ParamList::default(),
        }
    }
}

/// A shader request (`Surface`, `LightSource`): name, parameters, where.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaderCall {
    /// Shader name.
    pub name: String,
    /// Its parameters.
    pub params: ParamList,
    /// Where the request is.
    pub at: Location,
}

/// The attributes a primitive is made with.
#[derive(Debug, Clone, PartialEq)]
pub struct Attributes {
    /// `Color`.
    pub color: [f32; 3],
    /// `Surface` (none: RISpec's default, a `defaultsurface`).
    pub surface: Option<ShaderCall>,
    /// `Attribute "identifier" "name"`.
    pub identifier: Option<String>,
    /// `Attribute "shadermap" …` (our extension: static/dynamic shaders, resolution, tile
    /// size, binding).
    pub shadermap: ParamList,
    /// `Basis` u and v.
    pub basis: (BasisMatrix, BasisMatrix),
    /// `world_from_shader`: the CTM at the `Surface` request (the shader's own space).
    pub world_from_shader: Mat4,
    /// `Attribute "shadermaps" …`: our exact-scene extension (poses, wrap modes, surfaces
    /// with no RIB form; see `scenes::rib::export`).
    pub extension: ParamList,
}

impl Default for Attributes {
    fn default() -> Self {
        Attributes {
            color: [1.0; 3],
            surface: None,
            identifier: None,
            shadermap: ParamList::default(),
            basis: (BasisMatrix::BEZIER, BasisMatrix::BEZIER),
            world_from_shader: Mat4::IDENTITY,
            extension: ParamList::default(),
        }
    }
}

/// A light in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct LightItem {
    /// The light shader request.
    pub shader: ShaderCall,
    /// The CTM at the request (its "shader" space).
    pub world_from_light: Mat4,
}

/// A geometric primitive in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// Its arguments.
    pub geometry: Geometry,
    /// Its parameter list.
    pub params: ParamList,
    /// The CTM at the request.
    pub world_from_object: Mat4,
    /// Its attributes (shared by the primitives of one attribute block).
    pub attributes: Arc<Attributes>,
    /// Where the request is.
    pub at: Location,
}

/// One world block.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct World {
    /// Lights, in order.
    pub lights: Vec<LightItem>,
    /// Primitives, in order (their index is their position in the world block).
    pub primitives: Vec<Primitive>,
}

/// One frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// `FrameBegin`'s number (`None` when the file has no frame blocks).
    pub number: Option<i32>,
    /// Where the frame (or world) begins.
    pub at: Location,
    /// Options in force at `WorldBegin`.
    pub options: Options,
    /// The CTM at `WorldBegin`.
    pub camera_from_world: Mat4,
    /// The world.
    pub world: World,
}

/// Reads frames one at a time.
pub struct FrameReader {
    reader: RibReader,
    /// Options outside any frame block.
    options: Options,
    warned: HashSet<String>,
    /// Distinct unknown names, and unknown requests in all.
    unknown_names: HashSet<String>,
    unknown_requests: usize,
    warnings: Vec<Warning>,
    done: bool,
}

/// The state inside one frame block.
struct FrameState {
    number: Option<i32>,
    at: Location,
    options: Options,
    ctm: Mat4,
    attributes: Attributes,
    /// Saved (ctm, attributes or none for a transform block, where it opened).
    stack: Vec<(Mat4, Option<Attributes>, Location)>,
    camera_from_world: Mat4,
    world: Option<(World, Location)>,
    values_at_start: u64,
}

impl FrameReader {
    /// Frames of `reader`'s requests.
    pub fn new(reader: RibReader) -> Self {
        FrameReader {
            reader,
            options: Options::default(),
            warned: HashSet::new(),
            unknown_names: HashSet::new(),
            unknown_requests: 0,
            warnings: Vec::new(),
            done: false,
        }
    }

    /// The warnings met since the last call.
    pub fn take_warnings(&mut self) -> Vec<Warning> {
        std::mem::take(&mut self.warnings)
    }

    /// The options set outside any frame block so far.
    pub fn file_options(&self) -> &Options {
        &self.options
    }

    /// The directory the top-level file is in.
    pub fn base_dir(&self) -> &std::path::Path {
        self.reader.base_dir()
    }

    fn warn_once(&mut self, key: String, at: &Location, message: String) {
        if self.warned.len() > MAX_WARNINGS || self.warned.contains(&key) {
            return;
        }
        let message = if self.warned.len() == MAX_WARNINGS {
            format!("{message} (and more warnings, not shown)")
        } else {
            message
        };
        self.warned.insert(key);
        self.warnings.push(Warning {
            at: at.clone(),
            message,
        });
    }

    /// The next frame, `None` at the end of the file. After an error the reader is done.
    pub fn next_frame(&mut self) -> Result<Option<Frame>, RibError> {
        if self.done {
            return Ok(None);
        }
        let r = self.read_frame();
        if !matches!(r, Ok(Some(_))) {
            self.done = true;
        }
        r
    }

    fn read_frame(&mut self) -> Result<Option<Frame>, RibError> {
        let mut frame: Option<FrameState> = None;
        loop {
            let Some((request, at)) = self.reader.next_request()? else {
                return match frame {
                    None => Ok(None),
                    Some(f) => Err(match &f.world {
                        Some((_, w)) => RibError::at(w, "the file ends inside this WorldBegin"),
                        None => RibError::at(&f.at, "the file ends inside this FrameBegin"),
                    }),
                };
            };
            if let Some(f) = &frame {
                if self.reader.values_read() - f.values_at_start > MAX_FRAME_VALUES as u64 {
                    return Err(RibError::at(
                        &at,
                        format!("the frame has more than {MAX_FRAME_VALUES} values"),
                    ));
                }
            }
            match request {
                Request::FrameBegin(n) => {
                    if let Some(f) = &frame {
                        return Err(nested(&at, "FrameBegin", &f.at));
                    }
                    frame = Some(self.begin(Some(n), &at));
                }
                Request::FrameEnd => match frame.take() {
                    Some(f) if f.number.is_some() => {
                        if let Some((_, w)) = &f.world {
                            return Err(RibError::at(
                                &at,
                                format!("FrameEnd inside the world block opened at {w}"),
                            ));
                        }
                        return Err(RibError::at(&f.at, "frame block has no WorldBegin"));
                    }
                    _ => return Err(RibError::at(&at, "FrameEnd without FrameBegin")),
                },
                Request::WorldBegin => {
                    let f = frame.get_or_insert_with(|| self.begin(None, &at));
                    if let Some((_, w)) = &f.world {
                        return Err(nested(&at, "WorldBegin", w));
                    }
                    f.camera_from_world = f.ctm;
                    f.ctm = Mat4::IDENTITY;
                    f.stack.clear();
                    f.world = Some((World::default(), at.clone()));
                }
                Request::WorldEnd => {
                    let Some((mut f, (world, _))) = frame
                        .take()
                        .and_then(|mut f| f.world.take().map(|w| (f, w)))
                    else {
                        return Err(RibError::at(&at, "WorldEnd without WorldBegin"));
                    };
                    if let Some((_, _, open)) = f.stack.pop() {
                        return Err(RibError::at(&open, "this block is still open at WorldEnd"));
                    }
                    if f.number.is_some() {
                        self.expect_frame_end(&f.at)?;
                    }
                    return Ok(Some(Frame {
                        number: f.number,
                        at: f.at,
                        options: f.options,
                        camera_from_world: f.camera_from_world,
                        world,
                    }));
                }
                other if frame.is_none() && is_global(&other) => {
                    // Options outside any frame block last for the rest of the file.
                    let mut global = self.begin(None, &at);
                    self.apply(&mut global, other, &at)?;
                    self.options = global.options;
                }
                other => {
                    let f = frame.get_or_insert_with(|| self.begin(None, &at));
                    self.apply(f, other, &at)?;
                }
            }
        }
    }

    /// After a frame's `WorldEnd`: only options (ignored) until its `FrameEnd`.
    fn expect_frame_end(&mut self, begin: &Location) -> Result<(), RibError> {
        loop {
            match self.reader.next_request()? {
                Some((Request::FrameEnd, _)) => return Ok(()),
                Some((Request::Declare(..) | Request::Version, _)) => {}
                Some((other, at)) => {
                    return Err(RibError::at(
                        &at,
                        format!(
                            "expected FrameEnd after WorldEnd, found {}",
                            name_of(&other)
                        ),
                    ))
                }
                None => {
                    return Err(RibError::at(
                        begin,
                        "the file ends before this frame's FrameEnd",
                    ))
                }
            }
        }
    }

    fn begin(&self, number: Option<i32>, at: &Location) -> FrameState {
        FrameState {
            number,
            at: at.clone(),
            options: self.options.clone(),
            ctm: Mat4::IDENTITY,
            attributes: Attributes::default(),
            stack: Vec::new(),
            camera_from_world: Mat4::IDENTITY,
            world: None,
            values_at_start: self.reader.values_read(),
        }
    }

    fn apply(
        &mut self,
        f: &mut FrameState,
        request: Request,
        at: &Location,
    ) -> Result<(), RibError> {
        let in_world = f.world.is_some();
        let options_request = matches!(
            request,
            Request::Format { .. }
                | Request::PixelSamples(..)
                | Request::Projection(..)
                | Request::Clipping(..)
                | Request::Display { .. }
                | Request::Option(..)
        );
        if options_request && in_world {
            return Err(RibError::at(
                at,
                format!(
                    "{} is an option: it must come before WorldBegin",
                    name_of(&request)
                ),
            ));
        }
        match request {
            Request::Version | Request::Declare(..) => {}
            Request::Format {
                width,
                height,
                aspect,
            } => f.options.format = (width, height, aspect),
            Request::PixelSamples(x, y) => f.options.pixel_samples = (x, y),
            Request::ShadingRate(r) => {
                if !in_world {
                    f.options.shading_rate = r;
                } else {
                    self.warn_once(
                        "ShadingRate in world".into(),
                        at,
                        "ShadingRate inside the world is not supported per object: the rate before WorldBegin applies".into(),
                    );
                }
            }
            Request::Projection(name, params) => {
                let fov = params.floats("fov").and_then(|v| v.first().copied());
                f.options.projection = (name, fov);
            }
            Request::Clipping(near, far) => f.options.clipping = (near, far),
            // RISpec: a name starting with `+` adds a display beside the first; we write one
            // image, the first display's (or the added one's name, stripped, if it is alone).
            Request::Display { name, kind, mode } => match name.strip_prefix('+') {
                Some(added) => {
                    if f.options.display.is_none() {
                        f.options.display = Some((added.to_string(), kind, mode));
                    }
                }
                None => f.options.display = Some((name, kind, mode)),
            },
            Request::Option(name, params) => self.option(f, &name, &params, at),
            Request::AttributeBegin | Request::TransformBegin => {
                if f.stack.len() >= MAX_NESTING {
                    return Err(RibError::at(at, format!("blocks nest deeper than {MAX_NESTING}")));
                }
                let attrs = matches!(request, Request::AttributeBegin)
                    .then(|| f.attributes.clone());
                f.stack.push((f.ctm, attrs, at.clone()));
            }
            Request::AttributeEnd | Request::TransformEnd => {
                let want_attrs = matches!(request, Request::AttributeEnd);
                match f.stack.pop() {
                    Some((ctm, attrs, open)) => {
                        if attrs.is_some() != want_attrs {
                            return Err(RibError::at(
                                at,
                                format!(
                                    "{} closes the {} opened at {open}",
                                    name_of(&request),
                                    if want_attrs { "TransformBegin" } else { "AttributeBegin" }
                                ),
                            ));
                        }
                        f.ctm = ctm;
                        if let Some(a) = attrs {
                            f.attributes = a;
                        }
                    }
                    None => {
                        return Err(RibError::at(
                            at,
                            format!("{} without its Begin", name_of(&request)),
                        ))
                    }
                }
            }
            Request::Identity => f.ctm = Mat4::IDENTITY,
            Request::Transform(m) => f.ctm = Mat4::from_cols_array(&m),
            Request::ConcatTransform(m) => f.ctm *= Mat4::from_cols_array(&m),
            Request::Translate(t) => f.ctm *= Mat4::from_translation(Vec3::from(t)),
            Request::Scale(s) => f.ctm *= Mat4::from_scale(Vec3::from(s)),
            Request::Rotate(angle, axis) => {
                let axis = Vec3::from(axis);
                if axis.length_squared() == 0.0 {
                    return Err(RibError::at(at, "Rotate: the axis is zero"));
                }
                f.ctm *= Mat4::from_axis_angle(axis.normalize(), angle.to_radians());
            }
            Request::CoordinateSystem(name) => self.warn_once(
                format!("CoordinateSystem {name}"),
                at,
                format!("CoordinateSystem {name:?} is recorded nowhere: shaders here do not look spaces up by name"),
            ),
            Request::Color(c) => f.attributes.color = c,
            Request::Surface(name, params) => {
                f.attributes.surface = Some(ShaderCall {
                    name,
                    params,
                    at: at.clone(),
                });
                f.attributes.world_from_shader = f.ctm;
            }
            Request::Basis(u, v) => f.attributes.basis = (u, v),
            Request::Attribute(name, params) => self.attribute(f, &name, params, at),
            Request::LightSource(name, params) => {
                let Some((world, _)) = &mut f.world else {
                    return Err(RibError::at(at, "LightSource before WorldBegin"));
                };
                world.lights.push(LightItem {
                    shader: ShaderCall {
                        name,
                        params,
                        at: at.clone(),
                    },
                    world_from_light: f.ctm,
                });
            }
            Request::Geometry(geometry, params) => {
                let Some((world, _)) = &mut f.world else {
                    return Err(RibError::at(at, "geometry before WorldBegin"));
                };
                if let Geometry::PatchMesh {
                    bicubic,
                    nu,
                    uwrap,
                    nv,
                    vwrap,
                } = geometry
                {
                    let (bu, bv) = f.attributes.basis;
                    let u = patch_count(bicubic, nu, uwrap, bu.step)
                        .ok_or_else(|| RibError::at(at, format!("PatchMesh: nu = {nu} fits no whole number of patches")))?;
                    let v = patch_count(bicubic, nv, vwrap, bv.step)
                        .ok_or_else(|| RibError::at(at, format!("PatchMesh: nv = {nv} fits no whole number of patches")))?;
                    let vary = |n: u32, wrap: bool, c: u32| if bicubic { if wrap { c } else { c + 1 } } else { n };
                    let (vu, vv) = (vary(nu, uwrap, u), vary(nv, vwrap, v));
                    params.check_counts(ClassCounts {
                        uniform: (u * v) as usize,
                        varying: (vu * vv) as usize,
                        vertex: (nu as usize) * (nv as usize),
                        facevarying: (u * v * 4) as usize,
                    })?;
                }
                let attributes = match world.primitives.last() {
                    Some(p) if *p.attributes == f.attributes => p.attributes.clone(),
                    _ => Arc::new(f.attributes.clone()),
                };
                world.primitives.push(Primitive {
                    geometry,
                    params,
                    world_from_object: f.ctm,
                    attributes,
                    at: at.clone(),
                });
            }
            Request::Unsupported(name) => self.warn_once(
                name.clone(),
                at,
                format!("{name} is not supported (ignored)"),
            ),
            Request::Unknown(name) => {
                self.unknown_requests += 1;
                if self.unknown_requests > MAX_UNKNOWN_REQUESTS {
                    return Err(RibError::at(
                        at,
                        format!("more than {MAX_UNKNOWN_REQUESTS} unknown requests: this is not RIB"),
                    ));
                }
                if self.unknown_names.insert(name.clone())
                    && self.unknown_names.len() > MAX_UNKNOWN_NAMES
                {
                    return Err(RibError::at(
                        at,
                        format!("more than {MAX_UNKNOWN_NAMES} unknown request names: this is not RIB"),
                    ));
                }
                self.warn_once(name.clone(), at, format!("unknown request {name} (ignored)"));
            }
            Request::FrameBegin(_)
            | Request::FrameEnd
            | Request::WorldBegin
            // The frame structure is `read_frame`'s; it never passes these here.
            | Request::WorldEnd => {}
        }
        Ok(())
    }

    fn option(&mut self, f: &mut FrameState, name: &str, params: &ParamList, at: &Location) {
        if name == "shadermaps" {
            f.options.extension.0.extend(params.0.iter().cloned());
            return;
        }
        if name != "searchpath" {
            self.warn_once(
                format!("Option {name}"),
                at,
                format!("Option {name:?} is not supported (ignored)"),
            );
            return;
        }
        for p in &params.0 {
            let Values::Strings(v) = &p.values else {
                continue;
            };
            let text = v.first().map_or("", String::as_str);
            let target = match p.name.as_str() {
                "shader" => &mut f.options.shader_path,
                "texture" => &mut f.options.texture_path,
                "archive" => continue, // the reader resolves archives
                other => {
                    self.warn_once(
                        format!("searchpath {other}"),
                        &p.at,
                        format!("search path {other:?} is not used (ignored)"),
                    );
                    continue;
                }
            };
            let previous = std::mem::take(target);
            for entry in text.split(':').filter(|e| !e.is_empty()) {
                match entry {
                    "&" => target.extend(previous.iter().cloned()),
                    "@" => {}
                    e => target.push(PathBuf::from(e)),
                }
            }
        }
    }

    fn attribute(&mut self, f: &mut FrameState, name: &str, params: ParamList, at: &Location) {
        match name {
            "identifier" => {
                if let Some(n) = params.string("name") {
                    f.attributes.identifier = Some(n.to_string());
                }
            }
            "shadermap" => f.attributes.shadermap.0.extend(params.0),
            "shadermaps" => f.attributes.extension.0.extend(params.0),
            other => self.warn_once(
                format!("Attribute {other}"),
                at,
                format!("Attribute {other:?} is not supported (ignored)"),
            ),
        }
    }
}

/// Patches along one direction of a patch mesh of `n` vertices, or `None` if `n` does not fit.
fn patch_count(bicubic: bool, n: u32, wrap: bool, step: u32) -> Option<u32> {
    match (bicubic, wrap) {
        (false, false) => (n >= 2).then(|| n - 1),
        (false, true) => (n >= 2).then_some(n),
        (true, false) => (n >= 4 && (n - 4) % step == 0).then(|| (n - 4) / step + 1),
        (true, true) => (n >= step && n % step == 0).then(|| n / step),
    }
}

/// Whether a request outside any frame block sets what lasts for the file (options,
/// declarations, and what is only warned about) rather than starting a frame.
fn is_global(r: &Request) -> bool {
    matches!(
        r,
        Request::Version
            | Request::Declare(..)
            | Request::Format { .. }
            | Request::PixelSamples(..)
            | Request::ShadingRate(_)
            | Request::Projection(..)
            | Request::Clipping(..)
            | Request::Display { .. }
            | Request::Option(..)
            | Request::Unsupported(_)
            | Request::Unknown(_)
    )
}

fn nested(at: &Location, what: &str, open: &Location) -> RibError {
    RibError::at(at, format!("{what} inside the block opened at {open}"))
}

fn name_of(r: &Request) -> String {
    let s = format!("{r:?}");
    s.split(['(', ' ', '{']).next().unwrap_or("").to_string()
}
