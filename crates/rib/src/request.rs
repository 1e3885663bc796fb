//! One request: its name and arguments checked into a [`Request`] (RISpec 3.2 ch. 4–5).
//!
//! Fixed arguments may be given one by one or as an array (`Translate [1 2 3]`), as RIB
//! writers do both. Each geometry request checks its parameter list's value counts against its
//! storage classes here (`P` of a `Polygon` is 3 × vertices, `st` of a `Sphere` four pairs);
//! `PatchMesh`'s classes depend on the current `Basis` steps, so the frame reader checks them.
//! A RISpec request this reader does not implement is [`Request::Unsupported`]; a name that is
//! no RISpec request at all is [`Request::Unknown`] (the frame reader warns once per name).

use crate::diag::{Location, RibError};
use crate::param::{Arg, ClassCounts, Declaration, Declarations, ParamList};

/// A 4×4 spline basis matrix (row-major, as RIB writes it) and its step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisMatrix {
    /// The matrix.
    pub m: [f32; 16],
    /// Control points between consecutive patches of a patch mesh.
    pub step: u32,
}

impl BasisMatrix {
    /// The Bézier basis, step 3 (RISpec's default).
    pub const BEZIER: BasisMatrix = BasisMatrix {
        m: [
            -1.0, 3.0, -3.0, 1.0, 3.0, -6.0, 3.0, 0.0, -3.0, 3.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
        ],
        step: 3,
    };

    /// A basis by its RISpec name, with `step`.
    pub fn named(name: &str, step: u32) -> Option<BasisMatrix> {
        let s = 1.0 / 6.0;
        let m = match name {
            "bezier" => BasisMatrix::BEZIER.m,
            "b-spline" => [
                -s,
                3.0 * s,
                -3.0 * s,
                s,
                3.0 * s,
                -6.0 * s,
                3.0 * s,
                0.0,
                -3.0 * s,
                0.0,
                3.0 * s,
                0.0,
                s,
                4.0 * s,
                s,
                0.0,
            ],
            "catmull-rom" => [
                -0.5, 1.5, -1.5, 0.5, 1.0, -2.5, 2.0, -0.5, -0.5, 0.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0,
            ],
            "hermite" => [
                2.0, 1.0, -2.0, 1.0, -3.0, -2.0, 3.0, -1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
            ],
            "power" => [
                1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
            ],
            _ => return None,
        };
        Some(BasisMatrix { m, step })
    }
}

/// A geometric primitive's own arguments (its parameter list travels beside it).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// `Sphere radius zmin zmax thetamax`.
    Sphere {
        /// Radius.
        radius: f32,
        /// Lower cut.
        zmin: f32,
        /// Upper cut.
        zmax: f32,
        /// Sweep in degrees.
        thetamax: f32,
    },
    /// `Cylinder radius zmin zmax thetamax`.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Bottom.
        zmin: f32,
        /// Top.
        zmax: f32,
        /// Sweep in degrees.
        thetamax: f32,
    },
    /// `Cone height radius thetamax`.
    Cone {
        /// Apex height.
        height: f32,
        /// Base radius.
        radius: f32,
        /// Sweep in degrees.
        thetamax: f32,
    },
    /// `Disk height radius thetamax`.
    Disk {
        /// Height on z.
        height: f32,
        /// Radius.
        radius: f32,
        /// Sweep in degrees.
        thetamax: f32,
    },
    /// `Torus majorradius minorradius phimin phimax thetamax`.
    Torus {
        /// Ring radius.
        major: f32,
        /// Tube radius.
        minor: f32,
        /// Start of the tube's sweep, degrees.
        phimin: f32,
        /// End of the tube's sweep, degrees.
        phimax: f32,
        /// Sweep about z in degrees.
        thetamax: f32,
    },
    /// `Hyperboloid x1 y1 z1 x2 y2 z2 thetamax`: the line from point 1 to point 2 swept.
    Hyperboloid {
        /// First end.
        point1: [f32; 3],
        /// Second end.
        point2: [f32; 3],
        /// Sweep in degrees.
        thetamax: f32,
    },
    /// `Paraboloid rmax zmin zmax thetamax`.
    Paraboloid {
        /// Radius at zmax.
        rmax: f32,
        /// Lower cut.
        zmin: f32,
        /// Upper cut.
        zmax: f32,
        /// Sweep in degrees.
        thetamax: f32,
    },
    /// `Patch "bilinear"|"bicubic"`.
    Patch {
        /// Bicubic (16 vertices, the current basis) or bilinear (4).
        bicubic: bool,
    },
    /// `PatchMesh type nu uwrap nv vwrap`.
    PatchMesh {
        /// Bicubic or bilinear.
        bicubic: bool,
        /// Vertices along u.
        nu: u32,
        /// Periodic along u.
        uwrap: bool,
        /// Vertices along v.
        nv: u32,
        /// Periodic along v.
        vwrap: bool,
    },
    /// `Polygon` with `vertices` corners.
    Polygon {
        /// Corners.
        vertices: u32,
    },
    /// `PointsPolygons nverts vertices`.
    PointsPolygons {
        /// Corners per polygon.
        nverts: Vec<u32>,
        /// Vertex index per corner.
        verts: Vec<u32>,
    },
    /// `PointsGeneralPolygons nloops nverts vertices` (the first loop of each polygon is its
    /// outline, the others holes).
    PointsGeneralPolygons {
        /// Loops per polygon.
        nloops: Vec<u32>,
        /// Corners per loop.
        nverts: Vec<u32>,
        /// Vertex index per corner.
        verts: Vec<u32>,
    },
}

/// A checked request.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// `version n` (ignored).
    Version,
    /// `FrameBegin n`.
    FrameBegin(i32),
    /// `FrameEnd`.
    FrameEnd,
    /// `WorldBegin`.
    WorldBegin,
    /// `WorldEnd`.
    WorldEnd,
    /// `AttributeBegin`.
    AttributeBegin,
    /// `AttributeEnd`.
    AttributeEnd,
    /// `TransformBegin`.
    TransformBegin,
    /// `TransformEnd`.
    TransformEnd,
    /// `Format xres yres pixelaspect`.
    Format {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// Pixel aspect ratio.
        aspect: f32,
    },
    /// `PixelSamples x y`.
    PixelSamples(f32, f32),
    /// `ShadingRate area`.
    ShadingRate(f32),
    /// `Projection name params`.
    Projection(String, ParamList),
    /// `Clipping near far`.
    Clipping(f32, f32),
    /// `Display name type mode params`.
    Display {
        /// File name.
        name: String,
        /// Display type (`file`, `tiff`, `framebuffer`).
        kind: String,
        /// Channels (`rgb`, `rgba`).
        mode: String,
    },
    /// `Identity`.
    Identity,
    /// `Transform m` (row-major, row vectors: p' = p·M).
    Transform([f32; 16]),
    /// `ConcatTransform m`.
    ConcatTransform([f32; 16]),
    /// `Translate dx dy dz`.
    Translate([f32; 3]),
    /// `Rotate angle dx dy dz` (degrees).
    Rotate(f32, [f32; 3]),
    /// `Scale sx sy sz`.
    Scale([f32; 3]),
    /// `CoordinateSystem name`.
    CoordinateSystem(String),
    /// `Color c`.
    Color([f32; 3]),
    /// `Surface name params`.
    Surface(String, ParamList),
    /// `LightSource name handle params`.
    LightSource(String, ParamList),
    /// `Declare name declaration` (already applied by the reader).
    Declare(String, Declaration),
    /// `Option name params`.
    Option(String, ParamList),
    /// `Attribute name params`.
    Attribute(String, ParamList),
    /// `Basis ubasis ustep vbasis vstep`.
    Basis(BasisMatrix, BasisMatrix),
    /// A geometric primitive.
    Geometry(Geometry, ParamList),
    /// A RISpec request this reader does not implement (ignored with a warning).
    Unsupported(String),
    /// A name that is not a RISpec request.
    Unknown(String),
}

/// RISpec requests read but not implemented.
const UNSUPPORTED: &[&str] = &[
    "ArchiveBegin",
    "ArchiveEnd",
    "AreaLightSource",
    "Atmosphere",
    "Bound",
    "ClippingPlane",
    "ColorSamples",
    "CropWindow",
    "CoordSysTransform",
    "Curves",
    "Deformation",
    "DepthOfField",
    "Detail",
    "DetailRange",
    "Displacement",
    "Exposure",
    "Exterior",
    "FrameAspectRatio",
    "GeneralPolygon",
    "GeometricApproximation",
    "Geometry",
    "Hider",
    "Illuminate",
    "Imager",
    "Interior",
    "MakeBump",
    "MakeCubeFaceEnvironment",
    "MakeLatLongEnvironment",
    "MakeShadow",
    "MakeTexture",
    "Matte",
    "MotionBegin",
    "MotionEnd",
    "NuPatch",
    "ObjectBegin",
    "ObjectEnd",
    "ObjectInstance",
    "Opacity",
    "Orientation",
    "Perspective",
    "PixelFilter",
    "PixelVariance",
    "Points",
    "Procedural",
    "Quantize",
    "RelativeDetail",
    "ReverseOrientation",
    "ScreenWindow",
    "ShadingInterpolation",
    "Shutter",
    "Sides",
    "Skew",
    "SolidBegin",
    "SolidEnd",
    "SubdivisionMesh",
    "TextureCoordinates",
    "TrimCurve",
    "Blobby",
    "Resource",
    "ResourceBegin",
    "ResourceEnd",
    "IfBegin",
    "IfEnd",
    "Else",
    "ElseIf",
    "Camera",
    "DisplayChannel",
    "Shader",
    "System",
    "MotionEnd",
    "Integrator",
    "Bxdf",
    "Pattern",
    "Light",
    "DisplayFilter",
    "SampleFilter",
    "PixelSampleImager",
    "Volume",
    "HierarchicalSubdivisionMesh",
    "MakeBrickMap",
    "ErrorHandler",
];

/// A request's arguments as read, with their locations.
pub struct RawRequest<'a> {
    /// The request name.
    pub name: &'a str,
    /// Where the name is.
    pub at: &'a Location,
    /// The arguments.
    pub args: Vec<Arg>,
    /// Where each argument is.
    pub locs: Vec<Location>,
}

impl RawRequest<'_> {
    fn err(&self, message: impl Into<String>) -> RibError {
        RibError::at(self.at, format!("{}: {}", self.name, message.into()))
    }

    /// The leading numbers (single or in arrays) before the first string, and the index of
    /// the first argument after them.
    fn leading_numbers(&self, n: usize) -> Result<(Vec<f32>, usize), RibError> {
        let mut out = Vec::with_capacity(n);
        let mut k = 0;
        while out.len() < n && k < self.args.len() {
            match &self.args[k] {
                Arg::Num(x) => out.push(*x),
                Arg::Nums(v) => out.extend_from_slice(v),
                _ => break,
            }
            k += 1;
        }
        if out.len() != n {
            return Err(self.err(format!(
                "expected {n} numbers, found {}{}",
                out.len(),
                self.args
                    .get(k)
                    .map(|a| format!(" then {}", a.kind()))
                    .unwrap_or_default()
            )));
        }
        Ok((out, k))
    }

    /// Exactly `n` numbers and nothing else.
    fn numbers(&self, n: usize) -> Result<Vec<f32>, RibError> {
        let (v, k) = self.leading_numbers(n)?;
        self.no_more(k)?;
        Ok(v)
    }

    fn no_more(&self, k: usize) -> Result<(), RibError> {
        match self.args.get(k) {
            None => Ok(()),
            Some(a) => Err(RibError::at(
                &self.locs[k],
                format!("{}: unexpected extra argument ({})", self.name, a.kind()),
            )),
        }
    }

    fn string_at(&self, k: usize, what: &str) -> Result<String, RibError> {
        match self.args.get(k) {
            Some(Arg::Str(s)) => Ok(s.clone()),
            Some(Arg::Strs(v)) if v.len() == 1 => Ok(v[0].clone()),
            Some(a) => Err(RibError::at(
                &self.locs[k],
                format!(
                    "{}: expected {what} (a string), found {}",
                    self.name,
                    a.kind()
                ),
            )),
            None => Err(self.err(format!("missing {what}"))),
        }
    }

    fn params_from(&mut self, k: usize, decls: &Declarations) -> Result<ParamList, RibError> {
        let args = self.args.split_off(k.min(self.args.len()));
        let locs = self.locs.split_off(k.min(self.locs.len()));
        if args.is_empty() {
            return Ok(ParamList::default());
        }
        ParamList::parse(args, &locs, decls)
    }

    fn index_array(&self, k: usize, what: &str) -> Result<Vec<u32>, RibError> {
        let v: Vec<f32> = match self.args.get(k) {
            Some(Arg::Nums(v)) => v.clone(),
            Some(Arg::Num(x)) => vec![*x],
            Some(a) => {
                return Err(RibError::at(
                    &self.locs[k],
                    format!(
                        "{}: expected {what} (integers), found {}",
                        self.name,
                        a.kind()
                    ),
                ))
            }
            None => return Err(self.err(format!("missing {what}"))),
        };
        v.iter()
            .map(|&x| {
                if x >= 0.0 && x.fract() == 0.0 && x < (1u32 << 24) as f32 {
                    Ok(x as u32)
                } else {
                    Err(RibError::at(
                        &self.locs[k],
                        format!(
                            "{}: {what} must be non-negative integers, found {x}",
                            self.name
                        ),
                    ))
                }
            })
            .collect()
    }

    fn matrix(&self) -> Result<[f32; 16], RibError> {
        let v = self.numbers(16)?;
        let mut m = [0.0; 16];
        m.copy_from_slice(&v);
        Ok(m)
    }

    fn vec3(&self) -> Result<[f32; 3], RibError> {
        let v = self.numbers(3)?;
        Ok([v[0], v[1], v[2]])
    }

    fn basis(&self, k: usize) -> Result<(BasisMatrix, usize), RibError> {
        let step_at = |j: usize| -> Result<u32, RibError> {
            match self.args.get(j) {
                Some(Arg::Num(x)) if *x >= 1.0 && x.fract() == 0.0 && *x <= 16.0 => Ok(*x as u32),
                _ => Err(self.err("expected a basis step (an integer 1..16)")),
            }
        };
        match self.args.get(k) {
            Some(Arg::Str(name)) => {
                let step = step_at(k + 1)?;
                let b = BasisMatrix::named(name, step)
                    .ok_or_else(|| self.err(format!("unknown basis {name:?}")))?;
                Ok((b, k + 2))
            }
            Some(Arg::Nums(v)) if v.len() == 16 => {
                let mut m = [0.0; 16];
                m.copy_from_slice(v);
                Ok((
                    BasisMatrix {
                        m,
                        step: step_at(k + 1)?,
                    },
                    k + 2,
                ))
            }
            _ => Err(self.err("expected a basis name or 16 numbers")),
        }
    }

    /// The request checked, with `decls` for its parameter list.
    pub fn check(mut self, decls: &Declarations) -> Result<Request, RibError> {
        let quadric = ClassCounts {
            uniform: 1,
            varying: 4,
            vertex: 4,
            facevarying: 4,
        };
        let r = match self.name {
            "version" => Request::Version,
            "FrameBegin" => {
                let v = self.numbers(1)?;
                if v[0].fract() != 0.0 || v[0].abs() > 1e9 {
                    return Err(self.err(format!("frame number {} is not an integer", v[0])));
                }
                Request::FrameBegin(v[0] as i32)
            }
            "FrameEnd" | "WorldBegin" | "WorldEnd" | "AttributeBegin" | "AttributeEnd"
            | "TransformBegin" | "TransformEnd" | "Identity" => {
                self.no_more(0)?;
                match self.name {
                    "FrameEnd" => Request::FrameEnd,
                    "WorldBegin" => Request::WorldBegin,
                    "WorldEnd" => Request::WorldEnd,
                    "AttributeBegin" => Request::AttributeBegin,
                    "AttributeEnd" => Request::AttributeEnd,
                    "TransformBegin" => Request::TransformBegin,
                    "TransformEnd" => Request::TransformEnd,
                    _ => Request::Identity,
                }
            }
            "Format" => {
                let v = self.numbers(3)?;
                let size = |x: f32| (1.0..=65536.0).contains(&x) && x.fract() == 0.0;
                if !size(v[0]) || !size(v[1]) {
                    return Err(self.err(format!(
                        "image size {}×{} must be integers in 1..=65536",
                        v[0], v[1]
                    )));
                }
                Request::Format {
                    width: v[0] as u32,
                    height: v[1] as u32,
                    aspect: v[2],
                }
            }
            "PixelSamples" => {
                let v = self.numbers(2)?;
                Request::PixelSamples(v[0], v[1])
            }
            "ShadingRate" => Request::ShadingRate(self.numbers(1)?[0]),
            "Clipping" => {
                let v = self.numbers(2)?;
                Request::Clipping(v[0], v[1])
            }
            "Projection" => {
                let name = self.string_at(0, "a projection name")?;
                Request::Projection(name, self.params_from(1, decls)?)
            }
            "Display" => {
                let name = self.string_at(0, "a file name")?;
                let kind = self.string_at(1, "a display type")?;
                let mode = self.string_at(2, "a display mode")?;
                // Display parameters (quantization, compression) are read and not used.
                self.params_from(3, decls)?;
                Request::Display { name, kind, mode }
            }
            "Transform" => Request::Transform(self.matrix()?),
            "ConcatTransform" => Request::ConcatTransform(self.matrix()?),
            "Translate" => Request::Translate(self.vec3()?),
            "Scale" => Request::Scale(self.vec3()?),
            "Rotate" => {
                let v = self.numbers(4)?;
                Request::Rotate(v[0], [v[1], v[2], v[3]])
            }
            "Color" => Request::Color(self.vec3()?),
            "CoordinateSystem" => {
                let name = self.string_at(0, "a space name")?;
                self.no_more(1)?;
                Request::CoordinateSystem(name)
            }
            "Surface" | "Option" | "Attribute" => {
                let name = self.string_at(0, "a name")?;
                let params = self.params_from(1, decls)?;
                match self.name {
                    "Surface" => Request::Surface(name, params),
                    "Option" => Request::Option(name, params),
                    _ => Request::Attribute(name, params),
                }
            }
            "LightSource" => {
                let name = self.string_at(0, "a light shader name")?;
                // The handle is a number (RISpec 3.2) or a string (3.3): either is accepted.
                if !matches!(self.args.get(1), Some(Arg::Num(_) | Arg::Str(_))) {
                    return Err(self.err("expected a light handle (a number or a string)"));
                }
                Request::LightSource(name, self.params_from(2, decls)?)
            }
            "Declare" => {
                let name = self.string_at(0, "a parameter name")?;
                let text = self.string_at(1, "a declaration")?;
                self.no_more(2)?;
                let (decl, extra) =
                    Declaration::parse(&text).map_err(|m| RibError::at(&self.locs[1], m))?;
                if extra.is_some() {
                    return Err(RibError::at(
                        &self.locs[1],
                        "Declare: the declaration must not repeat the name",
                    ));
                }
                Request::Declare(name, decl)
            }
            "Basis" => {
                let (u, k) = self.basis(0)?;
                let (v, k) = self.basis(k)?;
                self.no_more(k)?;
                Request::Basis(u, v)
            }
            "Sphere" | "Cylinder" | "Paraboloid" | "Cone" | "Disk" | "Torus" | "Hyperboloid" => {
                let n = match self.name {
                    "Sphere" | "Cylinder" | "Paraboloid" => 4,
                    "Cone" | "Disk" => 3,
                    "Torus" => 5,
                    _ => 7,
                };
                let (v, k) = self.leading_numbers(n)?;
                let params = self.params_from(k, decls)?;
                params.check_counts(quadric)?;
                let g = match self.name {
                    "Sphere" => Geometry::Sphere {
                        radius: v[0],
                        zmin: v[1],
                        zmax: v[2],
                        thetamax: v[3],
                    },
                    "Cylinder" => Geometry::Cylinder {
                        radius: v[0],
                        zmin: v[1],
                        zmax: v[2],
                        thetamax: v[3],
                    },
                    "Paraboloid" => Geometry::Paraboloid {
                        rmax: v[0],
                        zmin: v[1],
                        zmax: v[2],
                        thetamax: v[3],
                    },
                    "Cone" => Geometry::Cone {
                        height: v[0],
                        radius: v[1],
                        thetamax: v[2],
                    },
                    "Disk" => Geometry::Disk {
                        height: v[0],
                        radius: v[1],
                        thetamax: v[2],
                    },
                    "Torus" => Geometry::Torus {
                        major: v[0],
                        minor: v[1],
                        phimin: v[2],
                        phimax: v[3],
                        thetamax: v[4],
                    },
                    _ => Geometry::Hyperboloid {
                        point1: [v[0], v[1], v[2]],
                        point2: [v[3], v[4], v[5]],
                        thetamax: v[6],
                    },
                };
                Request::Geometry(g, params)
            }
            "Patch" => {
                let kind = self.string_at(0, "a patch type")?;
                let bicubic = self.patch_kind(&kind)?;
                let params = self.params_from(1, decls)?;
                let n = if bicubic { 16 } else { 4 };
                require_points(&params, self.at, self.name)?;
                params.check_counts(ClassCounts {
                    uniform: 1,
                    varying: 4,
                    vertex: n,
                    facevarying: 4,
                })?;
                Request::Geometry(Geometry::Patch { bicubic }, params)
            }
            "PatchMesh" => {
                let kind = self.string_at(0, "a patch type")?;
                let bicubic = self.patch_kind(&kind)?;
                let nu = self.index_array(1, "nu")?;
                let uwrap = self.wrap(2)?;
                let nv = self.index_array(3, "nv")?;
                let vwrap = self.wrap(4)?;
                let (nu, nv) = match (nu.as_slice(), nv.as_slice()) {
                    ([nu], [nv]) => (*nu, *nv),
                    _ => return Err(self.err("nu and nv must be single integers")),
                };
                let params = self.params_from(5, decls)?;
                require_points(&params, self.at, self.name)?;
                Request::Geometry(
                    Geometry::PatchMesh {
                        bicubic,
                        nu,
                        uwrap,
                        nv,
                        vwrap,
                    },
                    params,
                )
            }
            "Polygon" => {
                let params = self.params_from(0, decls)?;
                let n = require_points(&params, self.at, self.name)?;
                if n < 3 {
                    return Err(self.err(format!("a polygon needs 3 vertices, found {n}")));
                }
                params.check_counts(ClassCounts {
                    uniform: 1,
                    varying: n,
                    vertex: n,
                    facevarying: n,
                })?;
                Request::Geometry(Geometry::Polygon { vertices: n as u32 }, params)
            }
            "PointsPolygons" | "PointsGeneralPolygons" => {
                let general = self.name == "PointsGeneralPolygons";
                let mut k = 0;
                let nloops = if general {
                    k = 1;
                    Some(self.index_array(0, "nloops")?)
                } else {
                    None
                };
                let nverts = self.index_array(k, "nverts")?;
                let verts = self.index_array(k + 1, "vertices")?;
                let params = self.params_from(k + 2, decls)?;
                let points = require_points(&params, self.at, self.name)?;
                let faces = nloops.as_ref().map_or(nverts.len(), Vec::len);
                if let Some(nloops) = &nloops {
                    let loops: u64 = nloops.iter().map(|&n| n as u64).sum();
                    if loops != nverts.len() as u64 || nloops.contains(&0) {
                        return Err(self.err(format!(
                            "nloops add up to {loops} loops but nverts has {}",
                            nverts.len()
                        )));
                    }
                }
                let corners: u64 = nverts.iter().map(|&n| n as u64).sum();
                if corners != verts.len() as u64 {
                    return Err(self.err(format!(
                        "nverts add up to {corners} corners but {} vertex indices are given",
                        verts.len()
                    )));
                }
                if let Some(n) = nverts.iter().find(|&&n| n < 3) {
                    return Err(
                        self.err(format!("a polygon (loop) has {n} vertices, fewer than 3"))
                    );
                }
                let used = verts.iter().max().map_or(0, |&m| m as usize + 1);
                if used > points {
                    return Err(self.err(format!(
                        "vertex index {} is beyond the {points} points given",
                        used - 1
                    )));
                }
                params.check_counts(ClassCounts {
                    uniform: faces,
                    varying: points,
                    vertex: points,
                    facevarying: verts.len(),
                })?;
                let g = match nloops {
                    Some(nloops) => Geometry::PointsGeneralPolygons {
                        nloops,
                        nverts,
                        verts,
                    },
                    None => Geometry::PointsPolygons { nverts, verts },
                };
                Request::Geometry(g, params)
            }
            name if UNSUPPORTED.contains(&name) => Request::Unsupported(name.to_string()),
            name => Request::Unknown(name.to_string()),
        };
        Ok(r)
    }

    fn patch_kind(&self, kind: &str) -> Result<bool, RibError> {
        match kind {
            "bilinear" => Ok(false),
            "bicubic" => Ok(true),
            other => Err(self.err(format!(
                "unknown patch type {other:?} (bilinear or bicubic)"
            ))),
        }
    }

    fn wrap(&self, k: usize) -> Result<bool, RibError> {
        match self.string_at(k, "a wrap mode")?.as_str() {
            "periodic" => Ok(true),
            "nonperiodic" => Ok(false),
            other => Err(RibError::at(
                &self.locs[k],
                format!("{}: unknown wrap mode {other:?}", self.name),
            )),
        }
    }
}

/// The number of points `P` gives; `P` is required.
fn require_points(params: &ParamList, at: &Location, name: &str) -> Result<usize, RibError> {
    let p = params
        .get("P")
        .ok_or_else(|| RibError::at(at, format!("{name}: no \"P\" given (Pw is not supported)")))?;
    let n = p.values.len();
    if n % 3 != 0 || p.decl.is_none_or(|d| d.width() != 3) {
        return Err(RibError::at(
            &p.at,
            format!("{name}: \"P\" must be points (3 numbers each), found {n} values"),
        ));
    }
    Ok(n / 3)
}
