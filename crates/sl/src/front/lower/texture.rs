//! Lowering of `texture()` (RISpec 3.2 §15.7, with OSL's wrap options) to the one built-in the
//! host answers, `texture(name, channel, swrap, twrap, s, t, ds_u, dt_u, ds_v, dt_v)`: the
//! filter region is the parallelogram centred on (s, t) whose axes are (ds_u, dt_u), the change
//! of (s, t) over one `du` step, and (ds_v, dt_v), over one `dv` step — the renderer's footprint.
//!
//! The accepted forms (`name` may be `"file"[c]` or `stringvar[c]`, selecting the first channel
//! `c` read; channel 0 otherwise):
//! - `texture(name)`: at the globals (s, t), region as in the next form;
//! - `texture(name, s, t)`: axes `(Du(s)·du, Du(t)·du)` and `(Dv(s)·dv, Dv(t)·dv)`, RSL's
//!   derivative-defined region, differenced over the shading grid (zero without a grid, e.g. a
//!   single sample: a bilinear lookup of the finest level);
//! - `texture(name, s, t, ds_u, dt_u, ds_v, dt_v)`: the axes given (an extension for shaders
//!   that know their derivatives analytically and may run without a grid, like a static phase
//!   in direct mode);
//! - `texture(name, s1, t1, s2, t2, s3, t3, s4, t4)`: RSL's quadrilateral with corners in the
//!   order (s, t), one step along u, one along v, one along both: the centre is the mean of the
//!   corners and the axes are the means of the two u edges and of the two v edges.
//!
//! Optional `"name", value` pairs follow: `"wrap"`, `"swrap"`, `"twrap"` with the literal
//! `"clamp"` (the default) or `"periodic"`; `"width"`, `"swidth"`, `"twidth"` (RISpec's
//! filter-width multipliers) scale the s and t components of both axes; other options
//! (`"blur"`, `"fill"`, `"samples"`, …) are accepted and ignored with a warning.
//!
//! `environment()` (RISpec §15.7.2) is lowered in the same shape to
//! `environment(name, channel, D, dD_u, dD_v)`, a lat-long lookup in direction D over the region
//! with axes dD_u, dD_v (the interpreter maps it to (s, t) and calls the host's `texture()`):
//! - `environment(name, D)`: axes `Du(D)·du` and `Dv(D)·dv`;
//! - `environment(name, D1, D2, D3, D4)`: the quadrilateral of directions, corners in
//!   `texture()`'s order, centre and axes as there.
//!
//! Options are `texture()`'s pairs: `"width"` scales both axes of the region of directions
//! (`"swidth"`/`"twidth"` have no meaning there and are errors); the wrap modes are the map's
//! own (s periodic, t clamped), so they are accepted and ignored, as the other options are
//! with a warning.
//!
//! Invariant: a lowered `texture` call has the built-in's ten arguments, the name a string and
//! both wrap modes names of [`TextureWrap`] modes.

use crate::diag::Diagnostic;
use crate::ir::builtin::TextureWrap;
use crate::ir::{Builtin, Global, Handle, Local, LocalOrigin, Stmt, Ty};
use crate::source::Span;

use super::{Lowerer, H};
use crate::front::ast::{self, BinaryOp, ExprKind};

/// The options of a `texture()` or `environment()` call.
struct TextureOptions {
    /// The wrap modes of s and t, as string constants.
    swrap: H,
    twrap: H,
    /// The filter-width multipliers of s and t (`"swidth"`, `"twidth"`, both `"width"`),
    /// each in a temporary.
    width: [Option<Handle<Local>>; 2],
}

impl Lowerer<'_> {
    /// Lowers a `texture(…)` call in any of the module's forms.
    pub(super) fn texture(
        &mut self,
        name: &ast::Ident,
        args: &[ast::Expr],
        hint: Option<Ty>,
        span: Span,
    ) -> Option<H> {
        let (tex, channel, opts, options) =
            self.lookup_head(args, "texture() needs a texture name", span)?;
        let coords = args[1..opts]
            .iter()
            .map(|a| {
                let h = self.expr(a, Some(Ty::Float))?;
                self.coerce(h, Ty::Float, a.span)
            })
            .collect::<Option<Vec<H>>>()?;
        let region = match coords.len() {
            0 => {
                let s = self.global(Global::S, span)?;
                let t = self.global(Global::T, span)?;
                self.derivative_region(s, t, span)?
            }
            2 => {
                let (s, t) = (self.temp(coords[0], span), self.temp(coords[1], span));
                self.derivative_region(s, t, span)?
            }
            6 => coords,
            8 => {
                let corners: Vec<_> = coords.iter().map(|&c| self.temp(c, span)).collect();
                self.quadrilateral_region(&corners, span)?
            }
            n => {
                self.error(
                    format!("texture() takes 0, 2, 6 or 8 coordinates, not {n}"),
                    span,
                );
                return None;
            }
        };
        // "swidth" scales the s components of both axes, "twidth" the t components.
        let region = region
            .into_iter()
            .enumerate()
            .map(|(k, h)| match (k, options.width) {
                (2..=5, [ws, wt]) => self.scaled(h, if k % 2 == 0 { ws } else { wt }, span),
                _ => Some(h),
            })
            .collect::<Option<Vec<H>>>()?;
        let mut lowered = vec![tex, channel, options.swrap, options.twrap];
        lowered.extend(region);
        self.builtin_call(name, lowered, hint, span)
    }

    /// `h · w` for a width multiplier `w`, `h` itself without one.
    fn scaled(&mut self, h: H, w: Option<Handle<Local>>, span: Span) -> Option<H> {
        match w {
            Some(w) => {
                let w = self.load(w, span);
                self.binary(BinaryOp::Mul, h, w, span)
            }
            None => Some(h),
        }
    }

    /// Lowers an `environment(…)` call in either of the module's forms.
    pub(super) fn environment(
        &mut self,
        name: &ast::Ident,
        args: &[ast::Expr],
        hint: Option<Ty>,
        span: Span,
    ) -> Option<H> {
        let (map, channel, opts, options) =
            self.lookup_head(args, "environment() needs a map name", span)?;
        let width = match options.width {
            [None, None] => None,
            [Some(a), Some(b)] if a == b => Some(a),
            _ => {
                self.error(
                    "environment() takes \"width\" (both axes), not \"swidth\" or \"twidth\"",
                    span,
                );
                return None;
            }
        };
        let dirs = args[1..opts]
            .iter()
            .map(|a| {
                let h = self.expr(a, Some(Ty::Vector))?;
                let h = self.coerce(h, Ty::Vector, a.span)?;
                Some(self.temp_of(h, Ty::Vector, span))
            })
            .collect::<Option<Vec<_>>>()?;
        let region = match dirs.len() {
            1 => self.derivative_region_of(&dirs, span)?,
            4 => self.quadrilateral_region_of(&dirs, 1, span)?,
            n => {
                self.error(
                    format!("environment() takes 1 or 4 directions, not {n}"),
                    span,
                );
                return None;
            }
        };
        let mut lowered = vec![map, channel];
        for (k, h) in region.into_iter().enumerate() {
            lowered.push(if k == 0 {
                h
            } else {
                self.scaled(h, width, span)?
            });
        }
        self.builtin_call(name, lowered, hint, span)
    }

    /// The texture name and channel of `texture()`'s first argument.
    /// What every map lookup (`texture`, `environment`) begins with: the map name and channel
    /// from the first argument, where the `"name", value` options start, and the options
    /// (`missing`: the error when there are no arguments).
    fn lookup_head(
        &mut self,
        args: &[ast::Expr],
        missing: &str,
        span: Span,
    ) -> Option<(H, H, usize, TextureOptions)> {
        let Some(first) = args.first() else {
            self.error(missing, span);
            return None;
        };
        let (map, channel) = self.texture_name(first)?;
        let opts = args
            .iter()
            .skip(1)
            .position(|a| matches!(a.kind, ExprKind::Str(_)))
            .map_or(args.len(), |k| k + 1);
        let options = self.texture_options(&args[opts..], span)?;
        Some((map, channel, opts, options))
    }

    fn texture_name(&mut self, e: &ast::Expr) -> Option<(H, H)> {
        let (tex, channel) = match &e.kind {
            ExprKind::Channel(s, c) => (Some(self.const_s(s, e.span)), Some(&**c)),
            ExprKind::Index(id, c) if self.is_string_variable(id) => {
                let l = self.resolve(id)?;
                (Some(self.load(l, id.span)), Some(&**c))
            }
            _ => (self.expr(e, Some(Ty::String)), None),
        };
        let tex = tex?;
        if self.ty(tex) != Ty::String {
            self.error_label(
                "texture()'s first argument must be a string",
                e.span,
                "the texture name",
            );
            return None;
        }
        let channel = match channel {
            Some(c) => {
                let h = self.expr(c, Some(Ty::Float))?;
                self.coerce(h, Ty::Float, c.span)?
            }
            None => self.const_f(0.0, e.span),
        };
        Some((tex, channel))
    }

    fn is_string_variable(&self, id: &ast::Ident) -> bool {
        self.scopes
            .lookup(&id.name)
            .and_then(|l| self.local(l))
            .is_some_and(|x| x.ty == Ty::String && x.array.is_none())
    }

    /// The wraps and widths of the `"name", value` option pairs.
    fn texture_options(&mut self, opts: &[ast::Expr], span: Span) -> Option<TextureOptions> {
        if opts.len() % 2 != 0 {
            self.error("texture options come in \"name\", value pairs", span);
            return None;
        }
        let mut wrap = [TextureWrap::Clamp; 2];
        let mut width = [None; 2];
        for pair in opts.chunks_exact(2) {
            let (ExprKind::Str(key), value) = (&pair[0].kind, &pair[1]) else {
                self.error(
                    "a texture option name must be a string literal",
                    pair[0].span,
                );
                return None;
            };
            let widths: &[usize] = match key.as_str() {
                "width" => &[0, 1],
                "swidth" => &[0],
                "twidth" => &[1],
                _ => &[],
            };
            if !widths.is_empty() {
                let h = self.expr(value, Some(Ty::Float))?;
                let h = self.coerce(h, Ty::Float, value.span)?;
                let w = self.temp(h, value.span);
                for &a in widths {
                    width[a] = Some(w);
                }
                continue;
            }
            let axes: &[usize] = match key.as_str() {
                "wrap" => &[0, 1],
                "swrap" => &[0],
                "twrap" => &[1],
                _ => {
                    if self.quiet == 0 {
                        self.diags.push(
                            Diagnostic::error_at(
                                format!("texture option \"{key}\" is ignored"),
                                self.map,
                                pair[0].span,
                            )
                            .warning(),
                        );
                    }
                    continue;
                }
            };
            let mode = match &value.kind {
                ExprKind::Str(m) => TextureWrap::from_name(m),
                _ => None,
            };
            let Some(mode) = mode else {
                self.error_label(
                    format!("texture option \"{key}\" must be \"clamp\" or \"periodic\""),
                    value.span,
                    "a literal wrap mode",
                );
                return None;
            };
            for &a in axes {
                wrap[a] = mode;
            }
        }
        Some(TextureOptions {
            swrap: self.const_s(wrap[0].name(), span),
            twrap: self.const_s(wrap[1].name(), span),
            width,
        })
    }

    /// `h` stored in a fresh float temporary (the IR is a tree: a value used twice is re-loaded).
    fn temp(&mut self, h: H, span: Span) -> Handle<Local> {
        self.temp_of(h, Ty::Float, span)
    }

    /// `h` of type `ty` stored in a fresh temporary.
    fn temp_of(&mut self, h: H, ty: Ty, span: Span) -> Handle<Local> {
        let l = self.new_local(
            "texture coordinate",
            ty,
            None,
            false,
            LocalOrigin::Temp,
            span,
        );
        self.emit(
            Stmt::Store {
                local: l,
                index: None,
                value: h,
            },
            span,
        );
        l
    }

    /// `[s, t, Du(s)·du, Du(t)·du, Dv(s)·dv, Dv(t)·dv]`.
    fn derivative_region(
        &mut self,
        s: Handle<Local>,
        t: Handle<Local>,
        span: Span,
    ) -> Option<Vec<H>> {
        self.derivative_region_of(&[s, t], span)
    }

    /// `[x…, Du(x)·du…, Dv(x)·dv…]` of the coordinates `xs` (floats or triples).
    fn derivative_region_of(&mut self, xs: &[Handle<Local>], span: Span) -> Option<Vec<H>> {
        let du = self.global(Global::Du, span)?;
        let dv = self.global(Global::Dv, span)?;
        let mut out: Vec<H> = xs.iter().map(|&x| self.load(x, span)).collect();
        for (step, float_d, triple_d) in [
            (du, Builtin::DuF, Builtin::DuV),
            (dv, Builtin::DvF, Builtin::DvV),
        ] {
            for &x in xs {
                let x = self.load(x, span);
                let ty = self.ty(x);
                let d = if ty == Ty::Float { float_d } else { triple_d };
                let dx = self.call(d, vec![x], ty, span);
                let step = self.load(step, span);
                out.push(self.binary(BinaryOp::Mul, dx, step, span)?);
            }
        }
        Some(out)
    }

    /// `[s, t, ds_u, dt_u, ds_v, dt_v]` of the quadrilateral `c` = s1, t1, …, s4, t4.
    fn quadrilateral_region(&mut self, c: &[Handle<Local>], span: Span) -> Option<Vec<H>> {
        self.quadrilateral_region_of(c, 2, span)
    }

    /// The centre and the u and v axes of the quadrilateral whose four corners are `c`, `per`
    /// coordinates each (2: s, t; 1: a direction), each part `per` values.
    fn quadrilateral_region_of(
        &mut self,
        c: &[Handle<Local>],
        per: usize,
        span: Span,
    ) -> Option<Vec<H>> {
        let mut out = Vec::with_capacity(3 * per);
        let at = |l: &mut Self, k: usize| l.load(c[k], span);
        // Centre: ¼·(x1 + x2 + x3 + x4).
        for k in 0..per {
            let (c1, c2, c3, c4) = (
                at(self, k),
                at(self, per + k),
                at(self, 2 * per + k),
                at(self, 3 * per + k),
            );
            let a = self.binary(BinaryOp::Add, c1, c2, span)?;
            let b = self.binary(BinaryOp::Add, c3, c4, span)?;
            let sum = self.binary(BinaryOp::Add, a, b, span)?;
            let quarter = self.const_f(0.25, span);
            out.push(self.binary(BinaryOp::Mul, sum, quarter, span)?);
        }
        // u axis: ½·((x2 − x1) + (x4 − x3)); v axis: ½·((x3 − x1) + (x4 − x2)).
        for (p, q, r, w) in [(1, 0, 3, 2), (2, 0, 3, 1)] {
            for k in 0..per {
                let (a, b) = (at(self, per * p + k), at(self, per * q + k));
                let e1 = self.binary(BinaryOp::Sub, a, b, span)?;
                let (a, b) = (at(self, per * r + k), at(self, per * w + k));
                let e2 = self.binary(BinaryOp::Sub, a, b, span)?;
                let sum = self.binary(BinaryOp::Add, e1, e2, span)?;
                let half = self.const_f(0.5, span);
                out.push(self.binary(BinaryOp::Mul, sum, half, span)?);
            }
        }
        Some(out)
    }
}
