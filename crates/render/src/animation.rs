//! Values animated over time `t` (seconds or frames — the caller's unit).
//!
//! Owns [`Animated<T>`] (constant, keyframed, or a closure of `t`), [`Keyframes<T>`] and the
//! [`Interpolate`] trait that defines how a keyframed value blends between two keys: lerp for
//! `f32`/`Vec3`, shortest-arc slerp for `Quat`, and [`Transform::lerp`] (slerp rotation, lerp
//! scale and translation) for transforms.
//!
//! Invariants: keys are sorted by strictly increasing finite time (checked at construction);
//! evaluation outside the key range holds the first/last key (clamping), and a non-finite `t`
//! evaluates to the first key, so [`Animated::at`] never panics. Closures must be pure functions
//! of `t` (they are `Send + Sync` and may be called from any thread, any number of times).

use std::fmt;
use std::sync::Arc;

use glam::{Quat, Vec3};

use crate::error::AnimationError;
use crate::transform::Transform;

/// How a keyframed value blends between two keys (`alpha` in [0, 1]).
pub trait Interpolate: Clone {
    /// The value at fraction `alpha` from `a` to `b`.
    fn interpolate(a: &Self, b: &Self, alpha: f32) -> Self;
}

impl Interpolate for f32 {
    fn interpolate(a: &Self, b: &Self, alpha: f32) -> Self {
        a + (b - a) * alpha
    }
}

impl Interpolate for Vec3 {
    fn interpolate(a: &Self, b: &Self, alpha: f32) -> Self {
        a.lerp(*b, alpha)
    }
}

impl Interpolate for Quat {
    fn interpolate(a: &Self, b: &Self, alpha: f32) -> Self {
        a.slerp(*b, alpha).normalize()
    }
}

impl Interpolate for Transform {
    fn interpolate(a: &Self, b: &Self, alpha: f32) -> Self {
        a.lerp(b, alpha)
    }
}

/// A keyframed curve: `(time, value)` pairs with strictly increasing times.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyframes<T> {
    keys: Vec<(f32, T)>,
}

impl<T: Interpolate> Keyframes<T> {
    /// Builds a curve; fails when `keys` is empty or times are not finite and strictly increasing.
    pub fn new(keys: Vec<(f32, T)>) -> Result<Self, AnimationError> {
        if keys.is_empty() {
            return Err(AnimationError::NoKeys);
        }
        let mut previous = f32::NEG_INFINITY;
        for (index, (time, _)) in keys.iter().enumerate() {
            if !time.is_finite() || *time <= previous {
                return Err(AnimationError::BadKeyTime { index, time: *time });
            }
            previous = *time;
        }
        Ok(Self { keys })
    }

    /// The keys, sorted by time.
    pub fn keys(&self) -> &[(f32, T)] {
        &self.keys
    }

    /// The value at time `t`: interpolated between the two surrounding keys, clamped outside.
    pub fn at(&self, t: f32) -> T {
        let first = &self.keys[0];
        let last = &self.keys[self.keys.len() - 1];
        if !t.is_finite() || t <= first.0 {
            return first.1.clone();
        }
        if t >= last.0 {
            return last.1.clone();
        }
        // First key strictly after t; t > first.0 so next >= 1, and t < last.0 so next < len.
        let next = self.keys.partition_point(|(time, _)| *time <= t);
        let (t0, v0) = &self.keys[next - 1];
        let (t1, v1) = &self.keys[next];
        T::interpolate(v0, v1, (t - t0) / (t1 - t0))
    }
}

/// A value of time: constant, keyframed, or computed by a closure.
pub enum Animated<T> {
    /// The same value at all times.
    Constant(T),
    /// Interpolated between keys (see [`Interpolate`]).
    Keyframed(Keyframes<T>),
    /// Any pure function of time.
    Func(Arc<dyn Fn(f32) -> T + Send + Sync>),
}

impl<T: Clone> Clone for Animated<T> {
    fn clone(&self) -> Self {
        match self {
            Self::Constant(v) => Self::Constant(v.clone()),
            Self::Keyframed(k) => Self::Keyframed(k.clone()),
            Self::Func(f) => Self::Func(Arc::clone(f)),
        }
    }
}

impl<T: fmt::Debug> fmt::Debug for Animated<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Constant(v) => f.debug_tuple("Constant").field(v).finish(),
            Self::Keyframed(k) => f.debug_tuple("Keyframed").field(k).finish(),
            Self::Func(_) => f.write_str("Func(..)"),
        }
    }
}

impl<T: Interpolate> Animated<T> {
    /// Wraps a closure of time.
    pub fn from_fn(f: impl Fn(f32) -> T + Send + Sync + 'static) -> Self {
        Self::Func(Arc::new(f))
    }

    /// Builds a keyframed value (see [`Keyframes::new`]).
    pub fn keyframed(keys: Vec<(f32, T)>) -> Result<Self, AnimationError> {
        Keyframes::new(keys).map(Self::Keyframed)
    }

    /// The value at time `t`.
    pub fn at(&self, t: f32) -> T {
        match self {
            Self::Constant(v) => v.clone(),
            Self::Keyframed(k) => k.at(t),
            Self::Func(f) => f(t),
        }
    }

    /// Whether the value can change with time (closures are assumed to).
    pub fn is_constant(&self) -> bool {
        matches!(self, Self::Constant(_))
    }
}

impl<T> From<T> for Animated<T> {
    fn from(value: T) -> Self {
        Self::Constant(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyframes_interpolate_and_clamp() {
        let a = Animated::keyframed(vec![(0.0, 0.0f32), (1.0, 10.0), (3.0, 30.0)]).unwrap();
        assert_eq!(a.at(-1.0), 0.0);
        assert_eq!(a.at(0.5), 5.0);
        assert_eq!(a.at(1.0), 10.0);
        assert_eq!(a.at(2.0), 20.0);
        assert_eq!(a.at(99.0), 30.0);
        assert_eq!(a.at(f32::NAN), 0.0);
    }

    #[test]
    fn bad_keys_are_rejected() {
        assert_eq!(Keyframes::<f32>::new(vec![]), Err(AnimationError::NoKeys));
        assert!(matches!(
            Keyframes::new(vec![(0.0, 1.0f32), (0.0, 2.0)]),
            Err(AnimationError::BadKeyTime { index: 1, .. })
        ));
        assert!(Keyframes::new(vec![(f32::NAN, 1.0f32)]).is_err());
    }

    #[test]
    fn quaternion_keys_slerp() {
        let a = Animated::keyframed(vec![
            (0.0, Quat::IDENTITY),
            (1.0, Quat::from_rotation_z(std::f32::consts::PI * 0.5)),
        ])
        .unwrap();
        let q = a.at(0.5);
        let expected = Quat::from_rotation_z(std::f32::consts::PI * 0.25);
        assert!(q.angle_between(expected) < 1e-4);
    }

    #[test]
    fn closure_and_constant() {
        let f = Animated::from_fn(|t: f32| Vec3::new(t, 2.0 * t, 0.0));
        assert_eq!(f.at(2.0), Vec3::new(2.0, 4.0, 0.0));
        assert!(!f.is_constant());
        let c: Animated<f32> = 3.0.into();
        assert_eq!(c.at(100.0), 3.0);
        assert!(c.is_constant());
        let _ = format!("{:?}", f.clone());
    }
}
