//! Lane storage of the batched interpreter: a value is either *uniform* (stored once) or
//! *varying* (one entry per lane, structure-of-arrays), and [`Reg`] is one such value of any IR
//! type.
//!
//! Invariants: a varying [`Lanes`] has exactly the batch length; reading a lane of a uniform
//! value returns the single value; masked stores only touch active lanes and turn a uniform
//! destination varying only when lanes would diverge.

use glam::{Mat4, Vec3};

use super::builtins::Arg;
use super::Value;

/// One value per batch or per lane.
#[derive(Clone, Debug, PartialEq)]
pub enum Lanes<T> {
    /// Same on every lane.
    U(T),
    /// One per lane.
    V(Vec<T>),
}

impl<T: Copy + Default> Lanes<T> {
    /// The value on lane `i`.
    #[inline]
    pub fn at(&self, i: usize) -> T {
        match self {
            Lanes::U(x) => *x,
            Lanes::V(v) => v.get(i).copied().unwrap_or_default(),
        }
    }

    /// Stored once.
    pub fn is_uniform(&self) -> bool {
        matches!(self, Lanes::U(_))
    }

    /// Applies `f` lane by lane (once if uniform).
    pub fn map<R>(&self, f: impl Fn(T) -> R) -> Lanes<R> {
        match self {
            Lanes::U(x) => Lanes::U(f(*x)),
            Lanes::V(v) => Lanes::V(v.iter().map(|&x| f(x)).collect()),
        }
    }

    /// Writes `src` into the active lanes of `self`.
    pub fn store(&mut self, src: &Lanes<T>, mask: &[bool]) {
        if mask.iter().all(|&m| m) {
            *self = src.clone();
            return;
        }
        if let Lanes::U(x) = *self {
            *self = Lanes::V(vec![x; mask.len()]);
        }
        if let Lanes::V(v) = self {
            for (i, (d, &m)) in v.iter_mut().zip(mask).enumerate() {
                if m {
                    *d = src.at(i);
                }
            }
        }
    }
}

/// Lane-wise combination of two values (uniform if both are).
pub fn zip<A: Copy + Default, B: Copy + Default, R>(
    a: &Lanes<A>,
    b: &Lanes<B>,
    n: usize,
    f: impl Fn(A, B) -> R,
) -> Lanes<R> {
    match (a, b) {
        (Lanes::U(x), Lanes::U(y)) => Lanes::U(f(*x, *y)),
        _ => Lanes::V((0..n).map(|i| f(a.at(i), b.at(i))).collect()),
    }
}

/// A value of any IR type.
#[derive(Clone, Debug, PartialEq)]
pub enum Reg {
    /// float
    F(Lanes<f32>),
    /// triple
    V(Lanes<Vec3>),
    /// matrix
    M(Lanes<Mat4>),
    /// string (always uniform)
    S(String),
    /// bool
    B(Lanes<bool>),
}

impl Reg {
    /// A uniform register holding `v`.
    pub fn from_value(v: &Value) -> Reg {
        match v {
            Value::Float(f) => Reg::F(Lanes::U(*f)),
            Value::Triple(t) => Reg::V(Lanes::U(*t)),
            Value::Matrix(m) => Reg::M(Lanes::U(*m)),
            Value::Str(s) => Reg::S(s.clone()),
            Value::Bool(b) => Reg::B(Lanes::U(*b)),
        }
    }

    /// Whether stored once.
    pub fn is_uniform(&self) -> bool {
        match self {
            Reg::F(l) => l.is_uniform(),
            Reg::V(l) => l.is_uniform(),
            Reg::M(l) => l.is_uniform(),
            Reg::S(_) => true,
            Reg::B(l) => l.is_uniform(),
        }
    }

    /// Lane `i` as a built-in argument.
    pub fn arg(&self, i: usize) -> Arg<'_> {
        match self {
            Reg::F(l) => Arg::F(l.at(i)),
            Reg::V(l) => Arg::V(l.at(i)),
            Reg::M(l) => Arg::M(l.at(i)),
            Reg::S(s) => Arg::S(s),
            Reg::B(l) => Arg::B(l.at(i)),
        }
    }

    /// Lane `i` as an owned value.
    pub fn value(&self, i: usize) -> Value {
        match self {
            Reg::F(l) => Value::Float(l.at(i)),
            Reg::V(l) => Value::Triple(l.at(i)),
            Reg::M(l) => Value::Matrix(l.at(i)),
            Reg::S(s) => Value::Str(s.clone()),
            Reg::B(l) => Value::Bool(l.at(i)),
        }
    }

    /// Masked store of `src` (same variant) into `self`; a mismatched variant replaces it.
    pub fn store(&mut self, src: &Reg, mask: &[bool]) {
        match (self, src) {
            (Reg::F(d), Reg::F(s)) => d.store(s, mask),
            (Reg::V(d), Reg::V(s)) => d.store(s, mask),
            (Reg::M(d), Reg::M(s)) => d.store(s, mask),
            (Reg::B(d), Reg::B(s)) => d.store(s, mask),
            (d, s) => *d = s.clone(),
        }
    }
}
