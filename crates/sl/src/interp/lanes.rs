//! Lane storage of the batched interpreter: a value is either *uniform* (stored once) or
//! *varying* (one entry per lane, structure-of-arrays), and [`Reg`] is one such value of any IR
//! type.
//!
//! Varying lanes live behind an [`Rc`]: loading a variable, passing a value to a built-in or
//! storing a whole value into a variable shares the array instead of copying it, and a masked
//! store copies only when the destination is shared (copy on write). Lane-wise operations run
//! over plain slices, specialised on which operands are uniform, so the inner loops carry no
//! per-lane dispatch.
//!
//! Invariants: a varying [`Lanes`] has exactly the batch length; reading a lane of a uniform
//! value returns the single value; masked stores only touch active lanes and turn a uniform
//! destination varying only when lanes would diverge.

use std::rc::Rc;

use glam::{Mat4, Vec3};

use super::builtins::{octave_flops, Arg, Kernel};
use super::Value;

/// One value per batch or per lane.
#[derive(Clone, Debug, PartialEq)]
pub enum Lanes<T> {
    /// Same on every lane.
    U(T),
    /// One per lane (shared until written; one allocation).
    V(Rc<[T]>),
}

/// An operand of a lane-wise operation: one value or one per lane.
#[derive(Clone, Copy)]
pub enum Src<'a, T> {
    /// Same on every lane.
    U(T),
    /// One per lane.
    V(&'a [T]),
}

impl<T: Copy> Src<'_, T> {
    /// The value on lane `i` (`i` below the batch length).
    #[inline(always)]
    pub fn at(self, i: usize) -> T {
        match self {
            Src::U(x) => x,
            Src::V(v) => v[i],
        }
    }
}

impl<T: Copy + Default> Lanes<T> {
    /// Varying lanes from a vector (of the batch length). Prefer collecting an iterator into
    /// [`Lanes`] directly, which allocates once.
    pub fn varying(v: Vec<T>) -> Self {
        Lanes::V(Rc::from(v))
    }

    /// The value on lane `i`.
    #[inline]
    pub fn at(&self, i: usize) -> T {
        match self {
            Lanes::U(x) => *x,
            Lanes::V(v) => v.get(i).copied().unwrap_or_default(),
        }
    }

    /// As an operand.
    #[inline]
    pub fn src(&self) -> Src<'_, T> {
        match self {
            Lanes::U(x) => Src::U(*x),
            Lanes::V(v) => Src::V(v),
        }
    }

    /// Stored once.
    pub fn is_uniform(&self) -> bool {
        matches!(self, Lanes::U(_))
    }

    /// Applies `f` lane by lane (once if uniform).
    #[inline]
    pub fn map<R>(&self, f: impl Fn(T) -> R) -> Lanes<R> {
        match self {
            Lanes::U(x) => Lanes::U(f(*x)),
            Lanes::V(v) => v.iter().map(|&x| f(x)).collect(),
        }
    }

    /// Applies `f` on the active lanes of `mask` (all if `None`; others get the default), or
    /// once if uniform.
    #[inline]
    pub fn map_active(&self, mask: Option<&[bool]>, f: impl Fn(T) -> T) -> Lanes<T> {
        match (self, mask) {
            (Lanes::V(v), Some(m)) => v
                .iter()
                .zip(m)
                .map(|(&x, &m)| if m { f(x) } else { T::default() })
                .collect(),
            _ => self.map(f),
        }
    }

    /// Writes `src` into the active lanes of `self`; `all` says every lane is active.
    pub fn store(&mut self, src: &Lanes<T>, mask: &[bool], all: bool) {
        if all {
            *self = src.clone();
            return;
        }
        if let Lanes::U(x) = *self {
            *self = mask.iter().map(|_| x).collect();
        }
        if let Lanes::V(v) = self {
            let v = Rc::make_mut(v);
            match src.src() {
                Src::U(x) => {
                    for (d, &m) in v.iter_mut().zip(mask) {
                        if m {
                            *d = x;
                        }
                    }
                }
                Src::V(s) => {
                    for ((d, &m), &x) in v.iter_mut().zip(mask).zip(s) {
                        if m {
                            *d = x;
                        }
                    }
                }
            }
        }
    }
}

/// Varying lanes, one allocation for exact-size iterators.
impl<T> FromIterator<T> for Lanes<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        Lanes::V(iter.into_iter().collect())
    }
}

/// Lane-wise combination of two values over `n` lanes (uniform if both are).
#[inline]
pub fn zip<A: Copy + Default, B: Copy + Default, R>(
    a: &Lanes<A>,
    b: &Lanes<B>,
    n: usize,
    f: impl Fn(A, B) -> R,
) -> Lanes<R> {
    match (a.src(), b.src()) {
        (Src::U(x), Src::U(y)) => Lanes::U(f(x, y)),
        (Src::V(x), Src::V(y)) => x.iter().zip(y).map(|(&x, &y)| f(x, y)).collect(),
        (Src::U(x), Src::V(y)) => y.iter().map(|&y| f(x, y)).collect(),
        (Src::V(x), Src::U(y)) => x.iter().map(|&x| f(x, y)).collect(),
    }
    .fit(n)
}

/// Not shared: [`Rc::get_mut`] will succeed.
fn unique<T: ?Sized>(rc: &Rc<T>) -> bool {
    Rc::strong_count(rc) == 1 && Rc::weak_count(rc) == 0
}

/// [`zip`] for an operation closed over `T`, writing into the lanes of `a` or `b` in place when
/// that operand is a temporary (its array is not shared), so chains of arithmetic reuse one
/// array instead of allocating one per operation.
#[inline]
pub fn zip_in_place<T: Copy + Default>(
    a: Lanes<T>,
    b: Lanes<T>,
    n: usize,
    f: impl Fn(T, T) -> T,
) -> Lanes<T> {
    match (a, b) {
        (Lanes::V(mut x), b) if unique(&x) => {
            if let Some(xs) = Rc::get_mut(&mut x) {
                match b.src() {
                    Src::U(y) => xs.iter_mut().for_each(|x| *x = f(*x, y)),
                    Src::V(ys) => xs.iter_mut().zip(ys).for_each(|(x, &y)| *x = f(*x, y)),
                }
            }
            Lanes::V(x)
        }
        (a, Lanes::V(mut y)) if unique(&y) => {
            if let Some(ys) = Rc::get_mut(&mut y) {
                match a.src() {
                    Src::U(x) => ys.iter_mut().for_each(|y| *y = f(x, *y)),
                    Src::V(xs) => ys.iter_mut().zip(xs).for_each(|(y, &x)| *y = f(x, *y)),
                }
            }
            Lanes::V(y)
        }
        (a, b) => zip(&a, &b, n, f),
    }
    .fit(n)
}

impl<T> Lanes<T> {
    /// Debug check of the length invariant; the value itself.
    #[inline]
    fn fit(self, n: usize) -> Self {
        debug_assert!(match &self {
            Lanes::U(_) => true,
            Lanes::V(v) => v.len() == n,
        });
        self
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
    pub fn store(&mut self, src: &Reg, mask: &[bool], all: bool) {
        match (self, src) {
            (Reg::F(d), Reg::F(s)) => d.store(s, mask, all),
            (Reg::V(d), Reg::V(s)) => d.store(s, mask, all),
            (Reg::M(d), Reg::M(s)) => d.store(s, mask, all),
            (Reg::B(d), Reg::B(s)) => d.store(s, mask, all),
            (d, s) => *d = s.clone(),
        }
    }
}

/// A float operand, if `r` is one.
fn float_src(r: &Reg) -> Option<Src<'_, f32>> {
    match r {
        Reg::F(l) => Some(l.src()),
        _ => None,
    }
}

/// A triple operand, if `r` is one.
fn triple_src(r: &Reg) -> Option<Src<'_, Vec3>> {
    match r {
        Reg::V(l) => Some(l.src()),
        _ => None,
    }
}

/// `f` on every lane (on the active ones of `mask` if given; others get the default), or once
/// if every operand is uniform.
#[inline]
fn each<R: Copy + Default>(
    n: usize,
    uniform: bool,
    mask: Option<&[bool]>,
    f: impl Fn(usize) -> R,
) -> Lanes<R> {
    if uniform {
        return Lanes::U(f(0));
    }
    match mask {
        None => (0..n).map(f).collect(),
        Some(m) => (0..n)
            .map(|i| if m[i] { f(i) } else { R::default() })
            .collect(),
    }
}

/// Runs a pure built-in's kernel over `n` lanes (the active lanes of `mask`, or all), adding
/// its data-dependent cost over the active lanes to `flops`; `None` when an operand is not of
/// the kernel's kind (the caller falls back to lane-by-lane calls).
pub(crate) fn run_kernel(
    k: Kernel,
    regs: &[Reg],
    n: usize,
    mask: Option<&[bool]>,
    flops: &mut u64,
) -> Option<Reg> {
    let u = regs.iter().all(Reg::is_uniform);
    let f = |i: usize| regs.get(i).and_then(float_src);
    let v = |i: usize| regs.get(i).and_then(triple_src);
    Some(match k {
        Kernel::FtoF(k) => {
            let a = f(0)?;
            Reg::F(each(n, u, mask, |i| k(a.at(i))))
        }
        Kernel::FFtoF(k) => {
            let (a, b) = (f(0)?, f(1)?);
            Reg::F(each(n, u, mask, |i| k(a.at(i), b.at(i))))
        }
        Kernel::FFFtoF(k) => {
            let (a, b, c) = (f(0)?, f(1)?, f(2)?);
            Reg::F(each(n, u, mask, |i| k(a.at(i), b.at(i), c.at(i))))
        }
        Kernel::FFFFtoF(k) => {
            let (a, b, c, d) = (f(0)?, f(1)?, f(2)?, f(3)?);
            Reg::F(each(n, u, mask, |i| k(a.at(i), b.at(i), c.at(i), d.at(i))))
        }
        Kernel::FtoV(k) => {
            let a = f(0)?;
            Reg::V(each(n, u, mask, |i| k(a.at(i))))
        }
        Kernel::VtoF(k) => {
            let a = v(0)?;
            Reg::F(each(n, u, mask, |i| k(a.at(i))))
        }
        Kernel::VtoV(k) => {
            let a = v(0)?;
            Reg::V(each(n, u, mask, |i| k(a.at(i))))
        }
        Kernel::VFtoF(k) => {
            let (a, b) = (v(0)?, f(1)?);
            Reg::F(each(n, u, mask, |i| k(a.at(i), b.at(i))))
        }
        Kernel::VVtoF(k) => {
            let (a, b) = (v(0)?, v(1)?);
            Reg::F(each(n, u, mask, |i| k(a.at(i), b.at(i))))
        }
        Kernel::VVtoV(k) => {
            let (a, b) = (v(0)?, v(1)?);
            Reg::V(each(n, u, mask, |i| k(a.at(i), b.at(i))))
        }
        Kernel::VVFtoV(k) => {
            let (a, b, c) = (v(0)?, v(1)?, f(2)?);
            Reg::V(each(n, u, mask, |i| k(a.at(i), b.at(i), c.at(i))))
        }
        Kernel::VFFtoV(k) => {
            let (a, b, c) = (v(0)?, f(1)?, f(2)?);
            Reg::V(each(n, u, mask, |i| k(a.at(i), b.at(i), c.at(i))))
        }
        Kernel::VVVtoV(k) => {
            let (a, b, c) = (v(0)?, v(1)?, v(2)?);
            Reg::V(each(n, u, mask, |i| k(a.at(i), b.at(i), c.at(i))))
        }
        Kernel::Octaves { f: k, per_octave } => {
            let (p, w, o, l, g) = (v(0)?, f(1)?, f(2)?, f(3)?, f(4)?);
            let cost = |i: usize| octave_flops(per_octave, w.at(i), o.at(i), l.at(i), g.at(i));
            *flops += match (u, mask) {
                (true, None) => cost(0) * n as u64,
                (true, Some(m)) => cost(0) * m.iter().filter(|&&m| m).count() as u64,
                (false, None) => (0..n).map(cost).sum(),
                (false, Some(m)) => (0..n).filter(|&i| m[i]).map(cost).sum(),
            };
            Reg::F(each(n, u, mask, |i| {
                k(p.at(i), w.at(i), o.at(i), l.at(i), g.at(i))
            }))
        }
    })
}
