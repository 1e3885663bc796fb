//! The built-in reference for shader writers, generated from the overload table
//! ([`SIGNATURES`]) and the cost model ([`Builtin::flops`]) so it cannot drift from what the
//! compiler accepts and the interpreter counts: one line per overload with its RSL signature,
//! the FLOPs it is charged per evaluation, and where it may be used (`shadermaps sl builtins`).

use super::builtin::{Builtin, ParamKind, RetKind, SIGNATURES};
use crate::stdlib::SplineBasis;
use std::fmt::Write;

fn param(p: ParamKind) -> &'static str {
    match p {
        ParamKind::F => "float",
        ParamKind::S => "string",
        ParamKind::M => "matrix",
        ParamKind::C => "color",
        ParamKind::P => "point|vector|normal",
        ParamKind::T => "triple",
    }
}

fn ret(r: RetKind) -> &'static str {
    match r {
        RetKind::F => "float",
        RetKind::C => "color",
        RetKind::V => "vector",
        RetKind::P => "point",
        RetKind::SameAsTriple => "(type of the triple argument)",
        RetKind::Triple => "(triple chosen by a cast; point by default)",
        RetKind::M => "matrix",
        RetKind::Void => "void",
    }
}

/// The FLOPs an evaluation is charged, in words.
fn cost(b: Builtin) -> String {
    match (b.flops(), b.flops_per_unit()) {
        (_, 0) if matches!(b, Builtin::Shadermap | Builtin::ShadermapV) => {
            "0 (the renderer's lookup)".into()
        }
        (_, 0) if matches!(b, Builtin::Texture | Builtin::TextureV) => {
            "0 (the renderer's filtering)".into()
        }
        (f, 0) => f.to_string(),
        (f, u) => {
            let unit = if matches!(b, Builtin::Fbm | Builtin::Turbulence) {
                "evaluated octave"
            } else {
                "light"
            };
            match f {
                0 => format!("{u} per {unit}"),
                f => format!("{f} + {u} per {unit}"),
            }
        }
    }
}

/// Where the built-in may be used, if restricted.
fn restriction(b: Builtin) -> &'static str {
    if b.is_lighting() || b.is_shadermap_lookup() {
        "not in a shadermap_shader"
    } else if b.is_shadermap_store() {
        "shadermap_shader only"
    } else if b.is_grid_op() {
        "differences the batch's grid (0 without one)"
    } else {
        ""
    }
}

/// Built-ins whose table entries are lowered forms, described by a line of their own.
const SPECIAL_FORMS: [&str; 2] = ["texture", "environment"];

/// The reference text: a header, then `name(params) -> result | FLOPs | restriction` per
/// overload, then the built-ins with special forms (`spline`, `texture`), whose overloads the
/// lowering resolves itself (the table holds `texture`'s lowered form, not what shaders write).
pub fn builtin_reference() -> String {
    let mut out = String::from(
        "# Built-in functions (generated from the compiler's overload table)\n\
         # signature -> result | FLOPs charged per evaluation | where\n",
    );
    for s in SIGNATURES
        .iter()
        .filter(|s| !SPECIAL_FORMS.contains(&s.name))
    {
        let params: Vec<&str> = s.params.iter().map(|&p| param(p)).collect();
        let sig = format!("{}({}) -> {}", s.name, params.join(", "), ret(s.ret));
        let _ = writeln!(
            out,
            "{sig:<60} | {:<28} | {}",
            cost(s.builtin),
            restriction(s.builtin)
        );
    }
    let spline = |triple| {
        Builtin::Spline {
            basis: SplineBasis::default(),
            knots: 0,
            triple,
        }
        .flops()
    };
    let bases: Vec<&str> = SplineBasis::ALL.iter().map(|b| b.name()).collect();
    let _ = writeln!(
        out,
        "spline([string basis,] float x, k1, k2, k3, k4, ...) -> float or color | {} ({} for \
         colours) + 1 per knot | bases: {} ({} by default); the knots may be one array",
        spline(false),
        spline(true),
        bases.join(", "),
        SplineBasis::default().name()
    );
    let _ = writeln!(
        out,
        "texture(name[, s, t]) / texture(name, s, t, ds_u, dt_u, ds_v, dt_v) / \
         texture(name, s1, t1, s2, t2, s3, t3, s4, t4), each with options \
         (\"wrap\"|\"swrap\"|\"twrap\", \"clamp\"|\"periodic\"; \"width\"|\"swidth\"|\"twidth\", \
         float) -> float or color | {} | \
         the renderer answers it in static phases; name \"file\"[c] picks the first channel; files only from the \
         scene's texture path",
        cost(Builtin::Texture)
    );
    let _ = writeln!(
        out,
        "environment(name, D) / environment(name, D1, D2, D3, D4), with texture()'s options \
         (\"width\" scales the region) -> float or color | {} + the renderer's filtering | a \
         lat-long map (+z up, s from +x; s periodic, t clamped) or a cube map (six square \
         faces side by side: +x, -x, +y, -y, +z, -z) read as texture() reads it",
        Builtin::Environment.flops()
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_overload_is_listed_once_with_its_cost() {
        let text = builtin_reference();
        assert_eq!(
            text.lines().filter(|l| !l.starts_with('#')).count(),
            SIGNATURES
                .iter()
                .filter(|s| !SPECIAL_FORMS.contains(&s.name))
                .count()
                + 3
        );
        let fbm = text.lines().find(|l| l.starts_with("fbm(")).unwrap();
        assert!(
            fbm.contains("(point|vector|normal, float, float, float, float) -> float"),
            "{fbm}"
        );
        assert!(fbm.contains("60 per evaluated octave"), "{fbm}");
        let store = text
            .lines()
            .find(|l| l.starts_with("shadermap_store("))
            .unwrap();
        assert!(store.contains("shadermap_shader only"), "{store}");
        let diffuse = text.lines().find(|l| l.starts_with("diffuse(")).unwrap();
        assert!(diffuse.contains("per light") && diffuse.contains("not in a shadermap_shader"));
    }
}
