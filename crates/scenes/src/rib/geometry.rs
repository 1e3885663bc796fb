//! A RIB primitive as an engine surface in object space, with the wrap modes its shadermap
//! takes: quadrics ([`Quadric`]), patches and patch meshes ([`PatchGrid`]), polygons
//! ([`polygon_surface`]).
//!
//! A whole sphere (`zmin ≤ −r`, `zmax ≥ r`, θmax 360) is the engine's [`Sphere`], whose
//! (u, v) are RISpec's and which is closed; partial spheres are quadrics.
//!
//! The engine moves objects by similarities only. A point-based primitive under another
//! transform (non-uniform scale, shear) has that transform baked into its points and sits at
//! the world origin (it then has no rigid motion to keep: a changed transform is changed
//! geometry); a quadric under one is an error naming the request.

use std::sync::Arc;

use glam::{Mat4, Vec3};
use render::surface::{BilinearPatch, Quadric, QuadricKind, Sphere, Surface};
use render::transform::Transform;
use rib::{Geometry, Primitive};
use shadermap::Wrap;

use super::patch_mesh::{MeshLayout, PatchGrid};
use super::polygons::{polygon_surface, St};
use super::space::similarity;
use crate::error::RibSceneError;

/// A primitive ready to become an object.
pub struct ObjectGeometry {
    /// The surface, in object space.
    pub surface: Arc<dyn Surface>,
    /// `world_from_object`.
    pub world_from_object: Transform,
    /// Wrap modes of its shadermap (periodic where the surface closes on itself).
    pub wrap: (Wrap, Wrap),
}

fn full_turn(deg: f32) -> bool {
    deg.abs() >= 360.0
}

/// The surface of `prim`; `warn` receives one message per lossy conversion.
pub fn object_geometry(
    prim: &Primitive,
    warn: &mut dyn FnMut(&str),
) -> Result<ObjectGeometry, RibSceneError> {
    let rigid = similarity(&prim.world_from_object);
    let err = |m: String| RibSceneError::at(&prim.at, m);
    // Point primitives: bake a transform that is no similarity.
    let (bake, world_from_object) = match rigid {
        Some(t) => (Mat4::IDENTITY, t),
        None => (prim.world_from_object, Transform::IDENTITY),
    };
    let points = || -> Vec<Vec3> {
        prim.params
            .floats("P")
            .unwrap_or(&[])
            .chunks_exact(3)
            .map(|c| bake.transform_point3(Vec3::new(c[0], c[1], c[2])))
            .collect()
    };
    let clamp = (Wrap::Clamp, Wrap::Clamp);
    for unused in ["N", "Cs", "Os", "s", "t"] {
        if prim.params.get(unused).is_some() {
            warn(&format!(
                "\"{unused}\" on primitives is not used (normals and colours come from the surface and Color)"
            ));
        }
    }
    let quadric = |kind: QuadricKind, thetamax: f32, wrap_v: bool| {
        if rigid.is_none() {
            return Err(err(
                "a quadric under a non-uniform scale, shear or mirror is not supported".into(),
            ));
        }
        let q = Quadric::new(kind, thetamax).map_err(|e| err(e.to_string()))?;
        let wrap = |periodic: bool| {
            if periodic {
                Wrap::Periodic
            } else {
                Wrap::Clamp
            }
        };
        Ok(ObjectGeometry {
            surface: Arc::new(q),
            world_from_object,
            wrap: (wrap(full_turn(thetamax)), wrap(wrap_v)),
        })
    };
    match &prim.geometry {
        &Geometry::Sphere {
            radius,
            zmin,
            zmax,
            thetamax,
        } if radius > 0.0 && zmin <= -radius && zmax >= radius && thetamax == 360.0 => {
            // The whole sphere: the engine's own (RISpec's u, v; closed).
            Ok(ObjectGeometry {
                surface: Arc::new(Sphere::new(radius)),
                world_from_object: rigid.ok_or_else(|| {
                    err(
                        "a quadric under a non-uniform scale, shear or mirror is not supported"
                            .into(),
                    )
                })?,
                wrap: (Wrap::Periodic, Wrap::Clamp),
            })
        }
        &Geometry::Sphere {
            radius,
            zmin,
            zmax,
            thetamax,
        } => quadric(QuadricKind::Sphere { radius, zmin, zmax }, thetamax, false),
        &Geometry::Cylinder {
            radius,
            zmin,
            zmax,
            thetamax,
        } => quadric(
            QuadricKind::Cylinder { radius, zmin, zmax },
            thetamax,
            false,
        ),
        &Geometry::Cone {
            height,
            radius,
            thetamax,
        } => quadric(QuadricKind::Cone { height, radius }, thetamax, false),
        &Geometry::Disk {
            height,
            radius,
            thetamax,
        } => quadric(QuadricKind::Disk { height, radius }, thetamax, false),
        &Geometry::Torus {
            major,
            minor,
            phimin,
            phimax,
            thetamax,
        } => quadric(
            QuadricKind::Torus {
                major,
                minor,
                phimin,
                phimax,
            },
            thetamax,
            full_turn(phimax - phimin),
        ),
        &Geometry::Hyperboloid {
            point1,
            point2,
            thetamax,
        } => quadric(
            QuadricKind::Hyperboloid {
                point1: Vec3::from(point1),
                point2: Vec3::from(point2),
            },
            thetamax,
            false,
        ),
        &Geometry::Paraboloid {
            rmax,
            zmin,
            zmax,
            thetamax,
        } => quadric(
            QuadricKind::Paraboloid { rmax, zmin, zmax },
            thetamax,
            false,
        ),
        &Geometry::Patch { bicubic } => {
            let p = points();
            let surface: Arc<dyn Surface> = if bicubic {
                let layout = MeshLayout {
                    points: &p,
                    nu: 4,
                    nv: 4,
                    uwrap: false,
                    vwrap: false,
                };
                Arc::new(PatchGrid::new(&layout, true, prim.attributes.basis))
            } else {
                Arc::new(BilinearPatch::new(p[0], p[1], p[2], p[3]))
            };
            Ok(ObjectGeometry {
                surface,
                world_from_object,
                wrap: clamp,
            })
        }
        &Geometry::PatchMesh {
            bicubic,
            nu,
            uwrap,
            nv,
            vwrap,
        } => {
            let p = points();
            let layout = MeshLayout {
                points: &p,
                nu: nu as usize,
                nv: nv as usize,
                uwrap,
                vwrap,
            };
            let wrap = |w: bool| if w { Wrap::Periodic } else { Wrap::Clamp };
            Ok(ObjectGeometry {
                surface: Arc::new(PatchGrid::new(&layout, bicubic, prim.attributes.basis)),
                world_from_object,
                wrap: (wrap(uwrap), wrap(vwrap)),
            })
        }
        Geometry::Polygon { vertices } => {
            let face: Vec<u32> = (0..*vertices).collect();
            polygons(prim, &points(), &[&face], world_from_object)
        }
        Geometry::PointsPolygons { nverts, verts } => {
            let faces = split(verts, nverts);
            polygons(prim, &points(), &faces, world_from_object)
        }
        Geometry::PointsGeneralPolygons {
            nloops,
            nverts,
            verts,
        } => {
            let loops = split(verts, nverts);
            let mut faces = Vec::with_capacity(nloops.len());
            let mut k = 0;
            for &n in nloops {
                faces.push(loops[k]);
                if n > 1 {
                    warn("PointsGeneralPolygons: holes are filled (only outlines are used)");
                }
                k += n as usize;
            }
            polygons(prim, &points(), &faces, world_from_object)
        }
    }
}

/// `verts` cut into runs of `counts`.
fn split<'a>(verts: &'a [u32], counts: &[u32]) -> Vec<&'a [u32]> {
    let mut out = Vec::with_capacity(counts.len());
    let mut k = 0;
    for &n in counts {
        out.push(&verts[k..k + n as usize]);
        k += n as usize;
    }
    out
}

fn polygons(
    prim: &Primitive,
    points: &[Vec3],
    faces: &[&[u32]],
    world_from_object: Transform,
) -> Result<ObjectGeometry, RibSceneError> {
    let st = match prim.params.get("st") {
        Some(p) => match (&p.values, p.decl.map(|d| d.class)) {
            (rib::Values::Floats(v), Some(rib::Class::FaceVarying)) => St::PerCorner(v),
            (rib::Values::Floats(v), _) => St::PerPoint(v),
            _ => St::None,
        },
        None => St::None,
    };
    let surface = polygon_surface(points, faces, st).map_err(|m| RibSceneError::at(&prim.at, m))?;
    Ok(ObjectGeometry {
        surface: Arc::new(surface),
        world_from_object,
        wrap: (Wrap::Clamp, Wrap::Clamp),
    })
}
