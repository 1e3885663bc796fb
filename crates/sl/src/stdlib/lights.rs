//! The RISpec standard light sources (`ambientlight`, `distantlight`, `pointlight`, `spotlight`)
//! evaluated at a surface point, producing the [`LightSample`] the lighting terms consume.
//!
//! Parameter names and defaults are RISpec 3.2 Appendix A's. All points are in one space
//! (the caller transforms `from`/`to` into the space of the surface point). Semantics:
//! - ambientlight: `Cl = intensity·lightcolor`, ambient;
//! - distantlight: `Cl = intensity·lightcolor`, `L = from − to` (light arrives along `to − from`);
//! - pointlight: `Cl = intensity·lightcolor / |from − P|²`, `L = from − P`;
//! - spotlight: `Cl = intensity·lightcolor·cosⁿ/|L|²·smoothstep(cos(coneangle),
//!   cos(coneangle − conedeltaangle), cos)`, `n = beamdistribution`, `cos` the angle between the
//!   spot axis and the direction from the light to `P`; zero outside the cone.
//!
//! Invariant: a surface point at a point light's position receives no light (not infinity), so
//! the samples are always finite for finite parameters.

use glam::Vec3;

use super::lighting::LightSample;
use super::math::{radians, smoothstep};

/// RISpec `ambientlight`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientLight {
    /// `float intensity = 1`.
    pub intensity: f32,
    /// `color lightcolor = 1`.
    pub lightcolor: Vec3,
}

/// RISpec `distantlight`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistantLight {
    /// `float intensity = 1`.
    pub intensity: f32,
    /// `color lightcolor = 1`.
    pub lightcolor: Vec3,
    /// `point from = point "shader" (0,0,0)`.
    pub from: Vec3,
    /// `point to = point "shader" (0,0,1)`.
    pub to: Vec3,
}

/// RISpec `pointlight`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// `float intensity = 1`.
    pub intensity: f32,
    /// `color lightcolor = 1`.
    pub lightcolor: Vec3,
    /// `point from = point "shader" (0,0,0)`.
    pub from: Vec3,
}

/// RISpec `spotlight`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// `float intensity = 1`.
    pub intensity: f32,
    /// `color lightcolor = 1`.
    pub lightcolor: Vec3,
    /// `point from = point "shader" (0,0,0)`.
    pub from: Vec3,
    /// `point to = point "shader" (0,0,1)`.
    pub to: Vec3,
    /// `float coneangle = radians(30)`.
    pub coneangle: f32,
    /// `float conedeltaangle = radians(5)`.
    pub conedeltaangle: f32,
    /// `float beamdistribution = 2`.
    pub beamdistribution: f32,
}

impl Default for AmbientLight {
    fn default() -> Self {
        Self {
            intensity: 1.0,
            lightcolor: Vec3::ONE,
        }
    }
}

impl Default for DistantLight {
    fn default() -> Self {
        Self {
            intensity: 1.0,
            lightcolor: Vec3::ONE,
            from: Vec3::ZERO,
            to: Vec3::Z,
        }
    }
}

impl Default for PointLight {
    fn default() -> Self {
        Self {
            intensity: 1.0,
            lightcolor: Vec3::ONE,
            from: Vec3::ZERO,
        }
    }
}

impl Default for SpotLight {
    fn default() -> Self {
        Self {
            intensity: 1.0,
            lightcolor: Vec3::ONE,
            from: Vec3::ZERO,
            to: Vec3::Z,
            coneangle: radians(30.0),
            conedeltaangle: radians(5.0),
            beamdistribution: 2.0,
        }
    }
}

impl AmbientLight {
    /// The light's sample (independent of the point).
    #[inline]
    pub fn sample(&self, _p: Vec3) -> LightSample {
        LightSample {
            cl: self.intensity * self.lightcolor,
            l: Vec3::ZERO,
            ambient: true,
        }
    }
}

impl DistantLight {
    /// The light's sample at surface point `p` (`l` has unit length).
    #[inline]
    pub fn sample(&self, _p: Vec3) -> LightSample {
        LightSample {
            cl: self.intensity * self.lightcolor,
            l: (self.from - self.to).normalize_or_zero(),
            ambient: false,
        }
    }
}

impl PointLight {
    /// The light's sample at surface point `p`, with inverse-square falloff.
    #[inline]
    pub fn sample(&self, p: Vec3) -> LightSample {
        let l = self.from - p;
        let d2 = l.length_squared();
        let cl = if d2 > 0.0 {
            self.intensity * self.lightcolor / d2
        } else {
            Vec3::ZERO
        };
        LightSample {
            cl,
            l,
            ambient: false,
        }
    }
}

impl SpotLight {
    /// The light's sample at surface point `p`: inverse-square falloff, `cosⁿ` beam and a
    /// smoothstep edge between the cone and the cone minus its delta.
    #[inline]
    pub fn sample(&self, p: Vec3) -> LightSample {
        let l = self.from - p;
        let d2 = l.length_squared();
        let axis = (self.to - self.from).normalize_or_zero();
        let cl = if d2 > 0.0 {
            let cosangle = (-l).dot(axis) / d2.sqrt();
            let cosoutside = self.coneangle.cos();
            let cosinside = (self.coneangle - self.conedeltaangle).cos();
            if cosangle > 0.0 {
                let atten = cosangle.powf(self.beamdistribution) / d2
                    * smoothstep(cosoutside, cosinside, cosangle);
                atten * self.intensity * self.lightcolor
            } else {
                Vec3::ZERO
            }
        } else {
            Vec3::ZERO
        };
        LightSample {
            cl,
            l,
            ambient: false,
        }
    }
}

/// Any standard light, for callers that hold a list of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StandardLight {
    /// See [`AmbientLight`].
    Ambient(AmbientLight),
    /// See [`DistantLight`].
    Distant(DistantLight),
    /// See [`PointLight`].
    Point(PointLight),
    /// See [`SpotLight`].
    Spot(SpotLight),
}

impl StandardLight {
    /// The light's sample at surface point `p`.
    #[inline]
    pub fn sample(&self, p: Vec3) -> LightSample {
        match self {
            Self::Ambient(l) => l.sample(p),
            Self::Distant(l) => l.sample(p),
            Self::Point(l) => l.sample(p),
            Self::Spot(l) => l.sample(p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ambient_and_distant() {
        let a = AmbientLight {
            intensity: 0.5,
            ..Default::default()
        }
        .sample(Vec3::ONE);
        assert!(a.ambient);
        assert_eq!(a.cl, Vec3::splat(0.5));
        let d = DistantLight::default().sample(Vec3::ONE);
        // Light travels along +z, so towards the light is −z.
        assert_eq!(d.l, -Vec3::Z);
        assert_eq!(d.cl, Vec3::ONE);
    }

    #[test]
    fn point_light_inverse_square() {
        let light = PointLight {
            intensity: 8.0,
            ..Default::default()
        };
        let s = light.sample(Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(s.cl, Vec3::splat(2.0));
        assert_eq!(s.l, Vec3::new(0.0, 0.0, -2.0));
        assert_eq!(light.sample(Vec3::ZERO).cl, Vec3::ZERO);
    }

    #[test]
    fn spotlight_cone() {
        let spot = SpotLight::default();
        let on_axis = spot.sample(Vec3::new(0.0, 0.0, 1.0));
        assert!((on_axis.cl.x - 1.0).abs() < 1e-6);
        // 40° off axis: outside the 30° cone.
        let a = radians(40.0);
        assert_eq!(spot.sample(Vec3::new(a.sin(), 0.0, a.cos())).cl, Vec3::ZERO);
        // 27.5°: inside the smoothstep edge, dimmer than cos² alone.
        let a = radians(27.5);
        let edge = spot.sample(Vec3::new(a.sin(), 0.0, a.cos())).cl.x;
        assert!(edge > 0.0 && edge < a.cos().powi(2), "{edge}");
        // Behind the light.
        assert_eq!(spot.sample(Vec3::new(0.0, 0.0, -1.0)).cl, Vec3::ZERO);
        let any = StandardLight::Spot(spot);
        assert_eq!(any.sample(Vec3::Z), on_axis);
    }
}
