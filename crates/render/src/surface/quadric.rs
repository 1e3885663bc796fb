//! The RISpec quadrics (RenderMan Interface 3.2 §5.4) with their own (u, v) and partial sweeps:
//! sphere, cylinder, cone, disk, torus, hyperboloid, paraboloid.
//!
//! Every quadric sweeps a profile about z: `θ = u·θmax` (θmax in radians, may be negative),
//! and v runs along the profile as RISpec defines it:
//! - sphere `r, zmin, zmax`: `φ = φmin + v(φmax − φmin)`, `φ = asin(z/r)`;
//!   `P = (r cosθ cosφ, r sinθ cosφ, r sinφ)`;
//! - cylinder `r, zmin, zmax`: `P = (r cosθ, r sinθ, zmin + v(zmax − zmin))`;
//! - cone `h, r`: `P = (r(1−v) cosθ, r(1−v) sinθ, v·h)`;
//! - disk `h, r`: `P = (r(1−v) cosθ, r(1−v) sinθ, h)`;
//! - torus `R, a, φmin, φmax`: `φ = φmin + v(φmax − φmin)`, `ρ = R + a cosφ`,
//!   `P = (ρ cosθ, ρ sinθ, a sinφ)`;
//! - hyperboloid `p1, p2`: the line `L(v) = p1 + v(p2 − p1)` rotated by θ about z;
//! - paraboloid `rmax, zmin, zmax`: `z = zmin + v(zmax − zmin)`, `ρ = rmax·√(z/zmax)`,
//!   `P = (ρ cosθ, ρ sinθ, z)`.
//!
//! `∂P/∂u` and `∂P/∂v` are the exact derivatives of those formulas; `∂²P/∂u∂v` feeds
//! [`normal_from_partials`] for the limit normal at a collapsed edge (cone apex, disk centre,
//! sphere poles). RIB surfaces are two-sided (RISpec's default `Sides 2`), so orientation never
//! culls them.
//!
//! Invariant: [`Quadric::new`] refuses non-finite or degenerate arguments, so `eval` is the
//! total, finite function the [`Surface`] contract asks for.

use glam::Vec3;

use super::{
    clamp01, normal_from_partials, tessellate_grid, Sidedness, Surface, SurfacePoint, TessQuality,
    TriMesh,
};
use crate::error::SurfaceError;

/// Which quadric, with its RISpec arguments (angles in degrees, as RIB writes them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QuadricKind {
    /// `Sphere radius zmin zmax thetamax`.
    Sphere {
        /// Radius.
        radius: f32,
        /// Lower cut.
        zmin: f32,
        /// Upper cut.
        zmax: f32,
    },
    /// `Cylinder radius zmin zmax thetamax`.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Bottom.
        zmin: f32,
        /// Top.
        zmax: f32,
    },
    /// `Cone height radius thetamax`.
    Cone {
        /// Apex height.
        height: f32,
        /// Base radius.
        radius: f32,
    },
    /// `Disk height radius thetamax`.
    Disk {
        /// Height on z.
        height: f32,
        /// Radius.
        radius: f32,
    },
    /// `Torus major minor phimin phimax thetamax`.
    Torus {
        /// Ring radius.
        major: f32,
        /// Tube radius.
        minor: f32,
        /// Tube sweep start, degrees.
        phimin: f32,
        /// Tube sweep end, degrees.
        phimax: f32,
    },
    /// `Hyperboloid point1 point2 thetamax`.
    Hyperboloid {
        /// First end of the swept line.
        point1: Vec3,
        /// Second end.
        point2: Vec3,
    },
    /// `Paraboloid rmax zmin zmax thetamax`.
    Paraboloid {
        /// Radius at zmax.
        rmax: f32,
        /// Lower cut.
        zmin: f32,
        /// Upper cut.
        zmax: f32,
    },
}

/// A quadric surface in its object space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadric {
    kind: QuadricKind,
    /// θmax in radians.
    theta_max: f32,
    /// Sphere and torus: φ at v = 0 and its range, radians.
    phi: (f32, f32),
    /// A length typical of the surface (for degeneracy thresholds).
    scale: f32,
}

/// Position and first and mixed partials at (u, v).
struct Partials {
    p: Vec3,
    dpdu: Vec3,
    dpdv: Vec3,
    d2: Vec3,
}

impl Quadric {
    /// A quadric swept through `theta_max_deg` degrees; fails on non-finite arguments, a zero
    /// sweep, or a profile of zero extent.
    pub fn new(kind: QuadricKind, theta_max_deg: f32) -> Result<Self, SurfaceError> {
        let bad = |why: &str| Err(SurfaceError::Invalid(format!("{kind:?}: {why}")));
        let theta_max = theta_max_deg.clamp(-360.0, 360.0).to_radians();
        if !theta_max_deg.is_finite() || theta_max == 0.0 {
            return bad("thetamax must be finite and non-zero");
        }
        let finite = match kind {
            QuadricKind::Sphere { radius, zmin, zmax }
            | QuadricKind::Cylinder { radius, zmin, zmax }
            | QuadricKind::Paraboloid {
                rmax: radius,
                zmin,
                zmax,
            } => [radius, zmin, zmax, 0.0].iter().all(|x| x.is_finite()),
            QuadricKind::Cone { height, radius } | QuadricKind::Disk { height, radius } => {
                height.is_finite() && radius.is_finite()
            }
            QuadricKind::Torus {
                major,
                minor,
                phimin,
                phimax,
            } => [major, minor, phimin, phimax].iter().all(|x| x.is_finite()),
            QuadricKind::Hyperboloid { point1, point2 } => point1.is_finite() && point2.is_finite(),
        };
        if !finite {
            return bad("arguments must be finite");
        }
        let (phi, scale) = match kind {
            QuadricKind::Sphere { radius, zmin, zmax } => {
                if radius == 0.0 {
                    return bad("radius is zero");
                }
                let r = radius.abs();
                let asin = |z: f32| (z.clamp(-r, r) / r).asin();
                let (p0, p1) = (asin(zmin.min(zmax)), asin(zmax.max(zmin)));
                if p1 <= p0 {
                    return bad("zmin and zmax leave nothing of the sphere");
                }
                ((p0, p1 - p0), r)
            }
            QuadricKind::Cylinder { radius, zmin, zmax } => {
                if radius == 0.0 || zmin == zmax {
                    return bad("zero radius or height");
                }
                ((0.0, 0.0), radius.abs().max((zmax - zmin).abs()))
            }
            QuadricKind::Cone { height, radius } => {
                if radius == 0.0 {
                    return bad("radius is zero");
                }
                ((0.0, 0.0), radius.abs().max(height.abs()))
            }
            QuadricKind::Disk { radius, .. } => {
                if radius == 0.0 {
                    return bad("radius is zero");
                }
                ((0.0, 0.0), radius.abs())
            }
            QuadricKind::Torus {
                major,
                minor,
                phimin,
                phimax,
            } => {
                if minor == 0.0 || phimin == phimax {
                    return bad("zero tube radius or sweep");
                }
                let (p0, p1) = (phimin.to_radians(), phimax.to_radians());
                ((p0, p1 - p0), major.abs() + minor.abs())
            }
            QuadricKind::Hyperboloid { point1, point2 } => {
                let scale = point1.length().max(point2.length());
                if point1 == point2 || scale == 0.0 {
                    return bad("the swept line is a point");
                }
                ((0.0, 0.0), scale)
            }
            QuadricKind::Paraboloid { rmax, zmin, zmax } => {
                if rmax == 0.0 || zmax <= 0.0 || zmin < 0.0 || zmin >= zmax {
                    return bad("needs rmax ≠ 0 and 0 ≤ zmin < zmax");
                }
                ((0.0, 0.0), rmax.abs().max(zmax))
            }
        };
        Ok(Quadric {
            kind,
            theta_max,
            phi,
            scale,
        })
    }

    /// The quadric's kind and arguments.
    pub fn kind(&self) -> QuadricKind {
        self.kind
    }

    /// θmax in degrees.
    pub fn theta_max_deg(&self) -> f32 {
        self.theta_max.to_degrees()
    }

    fn partials(&self, u: f32, v: f32) -> Partials {
        let t = self.theta_max;
        let (sin_t, cos_t) = (u * t).sin_cos();
        // The unit circle direction and its θ-derivative.
        let around = Vec3::new(cos_t, sin_t, 0.0);
        let tangent = Vec3::new(-sin_t, cos_t, 0.0);
        match self.kind {
            QuadricKind::Sphere { radius: r, .. } => {
                let (p0, dp) = self.phi;
                let (sin_p, cos_p) = (p0 + v * dp).sin_cos();
                Partials {
                    p: Vec3::new(r * cos_t * cos_p, r * sin_t * cos_p, r * sin_p),
                    dpdu: tangent * (t * r * cos_p),
                    dpdv: Vec3::new(-r * cos_t * sin_p, -r * sin_t * sin_p, r * cos_p) * dp,
                    d2: -tangent * (t * dp * r * sin_p),
                }
            }
            QuadricKind::Cylinder {
                radius: r,
                zmin,
                zmax,
            } => Partials {
                p: around * r + Vec3::Z * (zmin + v * (zmax - zmin)),
                dpdu: tangent * (t * r),
                dpdv: Vec3::Z * (zmax - zmin),
                d2: Vec3::ZERO,
            },
            QuadricKind::Cone { height, radius: r } => Partials {
                p: around * (r * (1.0 - v)) + Vec3::Z * (v * height),
                dpdu: tangent * (t * r * (1.0 - v)),
                dpdv: -around * r + Vec3::Z * height,
                d2: -tangent * (t * r),
            },
            QuadricKind::Disk { height, radius: r } => Partials {
                p: around * (r * (1.0 - v)) + Vec3::Z * height,
                dpdu: tangent * (t * r * (1.0 - v)),
                dpdv: -around * r,
                d2: -tangent * (t * r),
            },
            QuadricKind::Torus { major, minor, .. } => {
                let (p0, dp) = self.phi;
                let (sin_p, cos_p) = (p0 + v * dp).sin_cos();
                let rho = major + minor * cos_p;
                Partials {
                    p: around * rho + Vec3::Z * (minor * sin_p),
                    dpdu: tangent * (t * rho),
                    dpdv: (-around * (minor * sin_p) + Vec3::Z * (minor * cos_p)) * dp,
                    d2: -tangent * (t * dp * minor * sin_p),
                }
            }
            QuadricKind::Hyperboloid { point1, point2 } => {
                let d = point2 - point1;
                let l = point1 + d * v;
                let rot =
                    |a: Vec3| Vec3::new(a.x * cos_t - a.y * sin_t, a.x * sin_t + a.y * cos_t, a.z);
                let rot_du = |a: Vec3| {
                    Vec3::new(-a.x * sin_t - a.y * cos_t, a.x * cos_t - a.y * sin_t, 0.0) * t
                };
                Partials {
                    p: rot(l),
                    dpdu: rot_du(l),
                    dpdv: rot(d),
                    d2: rot_du(d),
                }
            }
            QuadricKind::Paraboloid { rmax, zmin, zmax } => {
                let dz = zmax - zmin;
                let z = zmin + v * dz;
                let rho = rmax * (z / zmax).max(0.0).sqrt();
                // dρ/dv = rmax·dz / (2√(z·zmax)); at the apex (z = 0) it is unbounded, and the
                // normal there is the limit one (the neighbour).
                let zz = z * zmax;
                let drho = if zz > 0.0 {
                    rmax * dz / (2.0 * zz.sqrt())
                } else {
                    0.0
                };
                Partials {
                    p: around * rho + Vec3::Z * z,
                    dpdu: tangent * (t * rho),
                    dpdv: around * drho + Vec3::Z * dz,
                    d2: tangent * (t * drho),
                }
            }
        }
    }
}

impl Surface for Quadric {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let (u, v) = (clamp01(u), clamp01(v));
        let d = self.partials(u, v);
        let n = normal_from_partials(d.dpdu, d.dpdv, d.d2, u, v, self.scale, || {
            // A little way into the interior.
            let q = self.partials(u + (0.5 - u) * 1e-3, v + (0.5 - v) * 1e-3);
            Some(q.dpdu.cross(q.dpdv))
        });
        SurfacePoint {
            p: d.p,
            dpdu: d.dpdu,
            dpdv: d.dpdv,
            n,
        }
    }

    fn tessellate(&self, quality: TessQuality) -> TriMesh {
        let nu = quality.segments_for_angle(self.theta_max.abs()).max(2);
        let nv = match self.kind {
            QuadricKind::Sphere { .. } | QuadricKind::Torus { .. } => {
                quality.segments_for_angle(self.phi.1.abs())
            }
            QuadricKind::Paraboloid { .. } => {
                quality.segments_for_angle(std::f32::consts::FRAC_PI_2)
            }
            // Straight along v; a hyperboloid's line sweeps a curved surface, so split it.
            QuadricKind::Hyperboloid { .. } => quality.segments_for_angle(self.theta_max.abs()),
            _ => quality.min_segments.max(1),
        };
        tessellate_grid(self, nu, nv.max(1))
    }

    fn sidedness(&self) -> Sidedness {
        Sidedness::TwoSided
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{check_derivatives, check_mesh_orientation};
    use super::*;

    fn all() -> Vec<Quadric> {
        let kinds = [
            (
                QuadricKind::Sphere {
                    radius: 1.5,
                    zmin: -1.5,
                    zmax: 1.5,
                },
                360.0,
            ),
            (
                QuadricKind::Sphere {
                    radius: 1.0,
                    zmin: -0.5,
                    zmax: 0.8,
                },
                270.0,
            ),
            (
                QuadricKind::Cylinder {
                    radius: 0.7,
                    zmin: -1.0,
                    zmax: 2.0,
                },
                300.0,
            ),
            (
                QuadricKind::Cone {
                    height: 2.0,
                    radius: 1.0,
                },
                360.0,
            ),
            (
                QuadricKind::Disk {
                    height: 0.5,
                    radius: 2.0,
                },
                -180.0,
            ),
            (
                QuadricKind::Torus {
                    major: 2.0,
                    minor: 0.5,
                    phimin: 0.0,
                    phimax: 360.0,
                },
                360.0,
            ),
            (
                QuadricKind::Torus {
                    major: 2.0,
                    minor: 0.5,
                    phimin: -90.0,
                    phimax: 90.0,
                },
                90.0,
            ),
            (
                QuadricKind::Hyperboloid {
                    point1: Vec3::new(1.0, -0.5, -1.0),
                    point2: Vec3::new(1.0, 0.5, 1.0),
                },
                360.0,
            ),
            (
                QuadricKind::Paraboloid {
                    rmax: 1.0,
                    zmin: 0.2,
                    zmax: 2.0,
                },
                360.0,
            ),
        ];
        kinds
            .iter()
            .map(|&(k, t)| Quadric::new(k, t).unwrap())
            .collect()
    }

    #[test]
    fn partials_are_the_derivatives_of_p() {
        for q in all() {
            check_derivatives(&q, 5e-3);
            check_mesh_orientation(&q.tessellate(TessQuality::default()));
        }
    }

    #[test]
    fn rispec_parameterization() {
        // A sphere's v runs from zmin to zmax; u sweeps θmax from +x towards +y.
        let s = Quadric::new(
            QuadricKind::Sphere {
                radius: 2.0,
                zmin: -1.0,
                zmax: 1.0,
            },
            90.0,
        )
        .unwrap();
        assert!((s.eval(0.0, 0.0).p.z + 1.0).abs() < 1e-5);
        assert!((s.eval(0.0, 1.0).p.z - 1.0).abs() < 1e-5);
        let end = s.eval(1.0, 0.5).p;
        assert!(end.x.abs() < 1e-5 && (end.y - 2.0).abs() < 1e-5, "{end}");
        // A cone's apex is at v = 1, height h; its normal there is finite and unit.
        let c = Quadric::new(
            QuadricKind::Cone {
                height: 3.0,
                radius: 1.0,
            },
            360.0,
        )
        .unwrap();
        let apex = c.eval(0.3, 1.0);
        assert!((apex.p - Vec3::new(0.0, 0.0, 3.0)).length() < 1e-5);
        assert!((apex.n.length() - 1.0).abs() < 1e-4);
        // A disk's u = 0, v = 0 is (r, 0, h).
        let d = Quadric::new(
            QuadricKind::Disk {
                height: 0.5,
                radius: 2.0,
            },
            360.0,
        )
        .unwrap();
        assert_eq!(d.eval(0.0, 0.0).p, Vec3::new(2.0, 0.0, 0.5));
        let tip = d.eval(0.0, 1.0);
        assert!(tip.n.is_finite() && (tip.n.z.abs() - 1.0).abs() < 1e-4);
    }

    #[test]
    fn degenerate_arguments_are_refused() {
        let bad = [
            (
                QuadricKind::Sphere {
                    radius: 0.0,
                    zmin: -1.0,
                    zmax: 1.0,
                },
                360.0,
            ),
            (
                QuadricKind::Sphere {
                    radius: 1.0,
                    zmin: 2.0,
                    zmax: 3.0,
                },
                360.0,
            ),
            (
                QuadricKind::Cylinder {
                    radius: 1.0,
                    zmin: 1.0,
                    zmax: 1.0,
                },
                360.0,
            ),
            (
                QuadricKind::Disk {
                    height: f32::NAN,
                    radius: 1.0,
                },
                360.0,
            ),
            (
                QuadricKind::Paraboloid {
                    rmax: 1.0,
                    zmin: 0.0,
                    zmax: 0.0,
                },
                360.0,
            ),
            (
                QuadricKind::Cone {
                    height: 1.0,
                    radius: 1.0,
                },
                0.0,
            ),
            (
                QuadricKind::Cone {
                    height: 1.0,
                    radius: 1.0,
                },
                f32::INFINITY,
            ),
        ];
        for (k, t) in bad {
            assert!(Quadric::new(k, t).is_err(), "{k:?} {t}");
        }
    }
}
