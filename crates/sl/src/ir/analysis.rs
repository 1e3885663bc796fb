//! Analyses over verified IR that return side tables (the IR is never mutated).
//!
//! [`shadermap_layout`] derives the channel layout of the shadermaps a static phase writes —
//! the paper's "number and type of each element of the shadermap" (Appendix A) — from its
//! `shadermap_store` calls; [`shadermap_lookups`] lists what a dynamic phase reads, and
//! [`check_compatible`] holds the two to each other so a mismatch is found before rendering.
//!
//! [`differences_grid`] tells whether a shader reads neighbouring points of its batch (`Du`,
//! `area`, a `texture()` lowered to its `Du`/`Dv` axes): a shader that does not shades each point
//! from its own inputs alone, so a shadermap tile may copy its texels from neighbouring tiles.
//!
//! Invariants: channels are reported in increasing index order; a float channel is one f32,
//! a triple three; a channel stored with two different types, or with a non-constant index,
//! is a [`LayoutError`].

use thiserror::Error;

use super::{Block, Builtin, Const, Expr, Handle, LocalOrigin, Shader, Stmt, Ty};
use crate::source::Span;

/// How a shadermap is named in a call.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum MapName {
    /// A string literal.
    Literal(String),
    /// A shader parameter (the paper's `shadermap_name`), by parameter name.
    Param(String),
    /// Anything else (computed at run time).
    Dynamic,
}

/// One channel of a shadermap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channel {
    /// Channel index as written in `shadermap_store`/`shadermap`.
    pub index: u32,
    /// `Float` or a triple type.
    pub ty: Ty,
}

impl Channel {
    /// Number of f32 values the channel occupies.
    pub fn width(&self) -> usize {
        if self.ty.is_triple() {
            3
        } else {
            1
        }
    }
}

/// The channels of one shadermap.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapLayout {
    /// Which map.
    pub map: MapName,
    /// Channels in index order.
    pub channels: Vec<Channel>,
}

impl MapLayout {
    /// Total f32 values per texel (e.g. `float dist; color Ci` = 4).
    pub fn floats(&self) -> usize {
        self.channels.iter().map(Channel::width).sum()
    }
}

/// Why a layout cannot be derived or two layouts disagree.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum LayoutError {
    /// The channel index is not a constant.
    #[error("shadermap channel index is not a constant")]
    DynamicChannel {
        /// Where.
        span: Span,
    },
    /// One channel stored (or read) with two types.
    #[error("shadermap channel {index} used as both {first} and {second}")]
    Conflict {
        /// Channel.
        index: u32,
        /// First type seen.
        first: &'static str,
        /// Other type.
        second: &'static str,
        /// Where the second use is.
        span: Span,
    },
    /// The dynamic phase reads a channel the static phase never writes.
    #[error("shadermap channel {index} is read but never stored")]
    Missing {
        /// Channel.
        index: u32,
        /// Where it is read.
        span: Span,
    },
}

fn map_name(s: &Shader, h: Handle<Expr>) -> MapName {
    match s.exprs.get(h) {
        Some(Expr::Const(Const::Str(t))) => MapName::Literal(t.clone()),
        Some(Expr::Load(l)) => match s.locals.get(*l) {
            Some(local) if matches!(local.origin, LocalOrigin::Param(_)) => {
                MapName::Param(local.name.clone())
            }
            _ => MapName::Dynamic,
        },
        _ => MapName::Dynamic,
    }
}

fn channel_index(s: &Shader, h: Handle<Expr>) -> Option<u32> {
    match s.exprs.get(h) {
        Some(Expr::Const(Const::Float(f))) if *f >= 0.0 && f.fract() == 0.0 => Some(*f as u32),
        _ => None,
    }
}

/// Every (map, channel, type, span) use among the given calls.
fn uses(
    s: &Shader,
    calls: impl Iterator<Item = Handle<Expr>>,
    stores: bool,
) -> Result<Vec<(MapName, Channel, Span)>, LayoutError> {
    let mut out = Vec::new();
    for h in calls {
        let Some(Expr::Call(b, args)) = s.exprs.get(h) else {
            continue;
        };
        let span = s.info(h).span;
        let ty = match (b, stores) {
            (Builtin::ShadermapStore, true) | (Builtin::Shadermap, false) => Ty::Float,
            (Builtin::ShadermapStoreV, true) => args.get(2).map_or(Ty::Color, |&a| s.info(a).ty),
            (Builtin::ShadermapV, false) => s.info(h).ty,
            _ => continue,
        };
        let (Some(&name), Some(&ch)) = (args.first(), args.get(1)) else {
            continue;
        };
        let index = channel_index(s, ch).ok_or(LayoutError::DynamicChannel { span })?;
        out.push((map_name(s, name), Channel { index, ty }, span));
    }
    Ok(out)
}

fn group(uses: Vec<(MapName, Channel, Span)>) -> Result<Vec<MapLayout>, LayoutError> {
    let mut maps: Vec<MapLayout> = Vec::new();
    for (map, ch, span) in uses {
        let layout = match maps.iter_mut().position(|m| m.map == map) {
            Some(i) => &mut maps[i],
            None => {
                maps.push(MapLayout {
                    map,
                    channels: Vec::new(),
                });
                let last = maps.len() - 1;
                &mut maps[last]
            }
        };
        match layout.channels.iter().find(|c| c.index == ch.index) {
            // Triples of different kinds (a colour read as a point) share a layout.
            Some(c) if c.ty != ch.ty && !(c.ty.is_triple() && ch.ty.is_triple()) => {
                return Err(LayoutError::Conflict {
                    index: ch.index,
                    first: c.ty.name(),
                    second: ch.ty.name(),
                    span,
                })
            }
            Some(_) => {}
            None => layout.channels.push(ch),
        }
    }
    for m in &mut maps {
        m.channels.sort_by_key(|c| c.index);
    }
    Ok(maps)
}

fn store_calls(b: &Block, out: &mut Vec<Handle<Expr>>) {
    for st in b {
        match &st.kind {
            Stmt::Eval(e) => out.push(*e),
            Stmt::If { accept, reject, .. } => {
                store_calls(accept, out);
                store_calls(reject, out);
            }
            Stmt::Loop {
                header, body, step, ..
            } => {
                store_calls(header, out);
                store_calls(body, out);
                store_calls(step, out);
            }
            Stmt::Scope(b)
            | Stmt::Illuminance { body: b, .. }
            | Stmt::Illuminate { body: b, .. }
            | Stmt::Solar { body: b, .. } => store_calls(b, out),
            _ => {}
        }
    }
}

/// Whether `s` calls a built-in that differences its batch's grid ([`Builtin::is_grid_op`]);
/// such built-ins have no output arguments, so they are all expressions.
pub fn differences_grid(s: &Shader) -> bool {
    s.exprs
        .iter()
        .any(|(_, e)| matches!(e, Expr::Call(b, _) if b.is_grid_op()))
}

/// The layouts of the shadermaps a static phase stores into.
pub fn shadermap_layout(s: &Shader) -> Result<Vec<MapLayout>, LayoutError> {
    let mut calls = Vec::new();
    store_calls(&s.body, &mut calls);
    group(uses(s, calls.into_iter(), true)?)
}

/// The channels a dynamic phase reads, per map.
pub fn shadermap_lookups(s: &Shader) -> Result<Vec<MapLayout>, LayoutError> {
    group(uses(s, s.exprs.iter().map(|(h, _)| h), false)?)
}

/// Checks that every channel `reads` uses is stored by `writes` with a compatible type.
pub fn check_compatible(writes: &MapLayout, reads: &MapLayout) -> Result<(), LayoutError> {
    for r in &reads.channels {
        match writes.channels.iter().find(|w| w.index == r.index) {
            None => {
                return Err(LayoutError::Missing {
                    index: r.index,
                    span: Span::default(),
                })
            }
            Some(w) if w.width() != r.width() => {
                return Err(LayoutError::Conflict {
                    index: r.index,
                    first: w.ty.name(),
                    second: r.ty.name(),
                    span: Span::default(),
                })
            }
            Some(_) => {}
        }
    }
    Ok(())
}
