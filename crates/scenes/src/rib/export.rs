//! A scene written as one RIB file, all frames (`shadermaps export SCENE`), which this reader
//! renders to the same images bit for bit.
//!
//! Standard RIB says what any renderer needs: `Format`, `Projection`, per frame the camera
//! (`Scale 1 1 -1` then the right-handed `camera_from_world`), standard lights, and per object
//! its transform, `Surface` and a primitive. Where RIB cannot say something *exactly* as the
//! engine holds it, our namespaced extension `Option "shadermaps"` / `Attribute "shadermaps"`
//! says it beside the standard request (other renderers warn and ignore it):
//! - the camera's look-at points (`"point eye"`, `"point target"`, `"vector up"`) or pose
//!   (`"float[4] camerarotation"`, `"point cameraposition"`), and the background colour;
//! - an object's pose and shader space as the engine's similarities (`"float[4] rotation"`,
//!   `"float scale"`, `"point translation"`, and the same with a `shader` prefix), since a
//!   4×4 matrix decomposes back to a quaternion only up to rounding;
//! - its shadermap's wrap modes (`"string wrap" ["periodic" "clamp"]`);
//! - a surface of revolution, which RIB has no form for: `"float profile" [r z …]` and
//!   `"string profilekind"`, followed by a stand-in `Cylinder` through the profile's extent;
//! - Bézier patches tessellated together, crack-free, as a set (the teapot):
//!   `"string patchset" ["teapot"]` on each member.
//!
//! Shaders are the SL twins of the native phases (`SL_STATIC_TWINS` / `SL_DYNAMIC_TWINS`,
//! bit-identical to them), named by `Attribute "shadermap"`, with the natives' parameters.
//! Numbers are written in Rust's shortest round-trip form and read as f32, so they read back
//! bit for bit. A scene this cannot write exactly (any other scene-provided mesh or
//! tessellation, a mesh surface, a phase without an SL twin, an SL light) is an error naming
//! the object.

use std::io::Write;

use glam::{Quat, Vec3};
use render::camera::CameraPose;
use render::light::Light;
use render::scene::{Binding, Object, Scene};
use render::surface::{
    tessellate_patch_set, BezierPatch, BilinearPatch, ProfileKind, Sphere, SurfaceOfRevolution,
    TessQuality,
};
use render::transform::Transform;
use shadermap::Wrap;
use sl::interp::Value;
use sl::stdlib::StandardLight;

use crate::error::RibExportError;
use crate::sl_adapter::library::{twin_in, SL_DYNAMIC_TWINS, SL_STATIC_TWINS};

/// Numbers in brackets, shortest round-trip form.
fn nums(v: &[f32]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", items.join(" "))
}

fn v3(v: Vec3) -> String {
    nums(&v.to_array())
}

fn quat(q: Quat) -> String {
    nums(&q.to_array())
}

/// The extension parameters of a similarity, names prefixed by `prefix`.
fn similarity(prefix: &str, t: &Transform) -> String {
    format!(
        "\"float[4] {prefix}rotation\" {} \"float {prefix}scale\" [{}] \"point {prefix}translation\" {}",
        quat(t.rotation),
        t.scale,
        v3(t.translation)
    )
}

/// An SL parameter value as a RIB parameter.
fn param(name: &str, v: &Value) -> String {
    match v {
        Value::Float(x) => format!("\"float {name}\" [{x}]"),
        Value::Triple(t) => format!("\"color {name}\" {}", v3(*t)),
        Value::Matrix(m) => format!("\"matrix {name}\" {}", nums(&m.to_cols_array())),
        Value::Str(s) => format!(
            "\"string {name}\" [\"{}\"]",
            s.replace('\\', "\\\\").replace('"', "\\\"")
        ),
        Value::Bool(b) => format!("\"float {name}\" [{}]", u8::from(*b)),
    }
}

fn wrap(w: Wrap) -> &'static str {
    match w {
        Wrap::Periodic => "periodic",
        _ => "clamp",
    }
}

/// Whether `o`'s scene-provided mesh is its group's patch set tessellated together (as the
/// teapot is), so the reader can make it again from the patches.
fn is_patch_set_member(scene: &Scene, o: &Object) -> bool {
    let Some(mesh) = &o.mesh else { return false };
    let bezier = |x: &Object| {
        x.surface
            .as_any()
            .and_then(|a| a.downcast_ref::<BezierPatch>())
            .cloned()
    };
    let members: Vec<&Object> = scene
        .objects
        .iter()
        .filter(|x| x.group == o.group)
        .collect();
    let patches: Option<Vec<BezierPatch>> = members.iter().map(|x| bezier(x)).collect();
    let Some(patches) = patches else { return false };
    let meshes = tessellate_patch_set(&patches, TessQuality::default());
    members
        .iter()
        .zip(&meshes)
        .any(|(x, m)| std::ptr::eq(*x, o) && **mesh == *m)
}

/// The primitive request of an object's surface (with the extension it needs).
fn primitive(scene: &Scene, o: &Object) -> Result<(String, String), RibExportError> {
    let unsupported = |what: &str| RibExportError::Unsupported {
        object: o.name.clone(),
        what: what.into(),
    };
    // A scene-provided mesh is written only as a patch set (whose members are Bézier patches).
    if o.tessellation != TessQuality::default()
        || (o.mesh.is_some() && !is_patch_set_member(scene, o))
    {
        return Err(unsupported("a scene-provided tessellation"));
    }
    let any = o
        .surface
        .as_any()
        .ok_or_else(|| unsupported("a surface without a RIB form"))?;
    if let Some(s) = any.downcast_ref::<Sphere>() {
        let r = s.radius();
        return Ok((String::new(), format!("Sphere {r} {} {r} 360", -r)));
    }
    if let Some(b) = any.downcast_ref::<BilinearPatch>() {
        let p: Vec<f32> = [b.p00, b.p10, b.p01, b.p11]
            .iter()
            .flat_map(|p| p.to_array())
            .collect();
        return Ok((
            String::new(),
            format!("Patch \"bilinear\" \"P\" {}", nums(&p)),
        ));
    }
    if let Some(b) = any.downcast_ref::<BezierPatch>() {
        let p: Vec<f32> = b
            .control_points()
            .iter()
            .flat_map(|row| row.iter().flat_map(|p| p.to_array()))
            .collect();
        let patch_set = match o.mesh {
            Some(_) => format!("\"string patchset\" [\"{}\"]", o.group.replace('"', "\\\"")),
            None => String::new(),
        };
        return Ok((
            patch_set,
            format!(
                "Basis \"bezier\" 3 \"bezier\" 3\n      Patch \"bicubic\" \"P\" {}",
                nums(&p)
            ),
        ));
    }
    if let Some(s) = any.downcast_ref::<SurfaceOfRevolution>() {
        let profile = s.profile();
        let pts: Vec<f32> = profile.points().iter().flat_map(|p| p.to_array()).collect();
        let kind = match profile.kind() {
            ProfileKind::Linear => "linear",
            ProfileKind::CatmullRom => "catmull-rom",
        };
        let (r, z0, z1) = profile
            .points()
            .iter()
            .fold((0.0f32, f32::MAX, f32::MIN), |(r, lo, hi), p| {
                (r.max(p.x), lo.min(p.y), hi.max(p.y))
            });
        let ext = format!(
            "\"float profile\" {} \"string profilekind\" [\"{kind}\"]",
            nums(&pts)
        );
        return Ok((
            ext,
            format!("Cylinder {} {z0} {z1} 360", r.max(f32::MIN_POSITIVE)),
        ));
    }
    Err(unsupported("a surface without a RIB form"))
}

fn light(l: &Light, handle: usize) -> Result<String, RibExportError> {
    let Light::Standard(s) = l else {
        return Err(RibExportError::Unsupported {
            object: l.name().to_string(),
            what: "a light shader (only the standard lights are written)".into(),
        });
    };
    let base = |name: &str, i: f32, c: Vec3| {
        format!(
            "LightSource \"{name}\" {handle} \"intensity\" [{i}] \"lightcolor\" {}",
            v3(c)
        )
    };
    Ok(match s {
        StandardLight::Ambient(a) => base("ambientlight", a.intensity, a.lightcolor),
        StandardLight::Distant(d) => format!(
            "{} \"from\" {} \"to\" {}",
            base("distantlight", d.intensity, d.lightcolor),
            v3(d.from),
            v3(d.to)
        ),
        StandardLight::Point(p) => format!(
            "{} \"from\" {}",
            base("pointlight", p.intensity, p.lightcolor),
            v3(p.from)
        ),
        StandardLight::Spot(s) => format!(
            "{} \"from\" {} \"to\" {} \"coneangle\" [{}] \"conedeltaangle\" [{}] \"beamdistribution\" [{}]",
            base("spotlight", s.intensity, s.lightcolor),
            v3(s.from),
            v3(s.to),
            s.coneangle,
            s.conedeltaangle,
            s.beamdistribution
        ),
    })
}

/// The `Attribute "shadermap"` and `Surface` of an object.
fn shader(o: &Object) -> Result<String, RibExportError> {
    let b = &o.binding;
    let (st, dy) = (&b.shader.static_phase, &b.shader.dynamic_phase);
    let missing = |phase: &str| RibExportError::Unsupported {
        object: o.name.clone(),
        what: format!("the native phase {phase} (it has no SL twin)"),
    };
    let st_name = twin_in(SL_STATIC_TWINS, st.name()).ok_or_else(|| missing(st.name()))?;
    let dy_name = twin_in(SL_DYNAMIC_TWINS, dy.name()).ok_or_else(|| missing(dy.name()))?;
    let sm = &b.shadermap;
    let binding = match b.binding {
        Binding::Shadermap => "shadermap",
        Binding::Direct => "direct",
        Binding::Auto => "auto",
    };
    let params: Vec<String> = st
        .sl_parameters()
        .iter()
        .chain(&dy.sl_parameters())
        .map(|(n, v)| param(n, v))
        .collect();
    Ok(format!(
        "Attribute \"shadermap\" \"string static\" [\"{st_name}\"] \"string dynamic\" [\"{dy_name}\"] \
         \"resolution\" [{} {}] \"tilesize\" [{}] \"binding\" [\"{binding}\"]\n      \
         Surface \"{dy_name}\" {}",
        sm.width,
        sm.height,
        sm.tile_size,
        params.join(" ")
    ))
}

/// Writes frames `0..scene.frames` of `scene` as RIB to `out`.
pub fn export_rib(scene: &Scene, out: &mut dyn Write) -> Result<(), RibExportError> {
    let cam = &scene.camera;
    let mut w = |s: String| out.write_all(s.as_bytes()).map_err(RibExportError::Io);
    w(format!(
        "##RenderMan RIB\n## the built-in scene `{}` written by `shadermaps export`\nversion 3.04\n\
         Format {} {} 1\nProjection \"perspective\" \"fov\" [{}]\n\
         Option \"shadermaps\" \"color background\" {}\n",
        scene.name,
        cam.width(),
        cam.height(),
        cam.fov_y_deg(),
        v3(scene.background)
    ))?;
    if !scene.texture_path.is_empty() {
        let dirs: Vec<String> = scene
            .texture_path
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        w(format!(
            "Option \"searchpath\" \"texture\" [\"{}\"]\n",
            dirs.join(":").replace('\\', "\\\\").replace('"', "\\\"")
        ))?;
    }
    // Objects' shaders and primitives do not change from frame to frame.
    let fixed: Vec<(String, String, String)> = scene
        .objects
        .iter()
        .map(|o| {
            let (ext, prim) = primitive(scene, o)?;
            Ok((shader(o)?, ext, prim))
        })
        .collect::<Result<_, RibExportError>>()?;
    let lights: Vec<String> = scene
        .lights
        .iter()
        .enumerate()
        .map(|(k, l)| light(l, k + 1))
        .collect::<Result<_, _>>()?;
    for frame in 0..scene.frames {
        let t = scene.time(frame);
        let camera = cam.at(t).map_err(|e| RibExportError::Unsupported {
            object: "camera".into(),
            what: e.to_string(),
        })?;
        let pose = match cam.pose() {
            CameraPose::LookAt { eye, target, up } => format!(
                "\"point eye\" {} \"point target\" {} \"vector up\" {}",
                v3(eye.at(t)),
                v3(target.at(t)),
                v3(*up)
            ),
            CameraPose::Transform(a) => {
                let x = a.at(t);
                format!(
                    "\"float[4] camerarotation\" {} \"point cameraposition\" {}",
                    quat(x.rotation),
                    v3(x.translation)
                )
            }
        };
        w(format!(
            "FrameBegin {frame}\n  Option \"shadermaps\" {pose}\n  Scale 1 1 -1\n  ConcatTransform {}\n  WorldBegin\n",
            nums(&camera.camera_from_world.to_mat4().to_cols_array())
        ))?;
        for l in &lights {
            w(format!("    {l}\n"))?;
        }
        for (o, (shader, ext, prim)) in scene.objects.iter().zip(&fixed) {
            let pose = o.world_from_object.at(t);
            let b = &o.binding;
            w(format!(
                "    AttributeBegin\n      Attribute \"identifier\" \"name\" [\"{}\"]\n      \
                 Attribute \"shadermaps\" {} {} \"string wrap\" [\"{}\" \"{}\"] {ext}\n      \
                 ConcatTransform {}\n      {shader}\n      {prim}\n    AttributeEnd\n",
                o.name,
                similarity("", &pose),
                similarity("shader", &b.shader_from_object),
                wrap(b.shadermap.wrap_u),
                wrap(b.shadermap.wrap_v),
                nums(&pose.to_mat4().to_cols_array()),
            ))?;
        }
        w("  WorldEnd\nFrameEnd\n".into())?;
    }
    Ok(())
}
