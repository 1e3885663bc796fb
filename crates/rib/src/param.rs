//! Request arguments and parameter lists: `Declare` and inline declarations
//! (`"uniform float Kd"`, `"varying float[2] st"`), typed values, count checks.
//!
//! A parameter list is `"name" value "name" value …`, each value a number, a string or a
//! `[ … ]` array of either. The name may carry its declaration inline; otherwise it is looked
//! up in the [`Declarations`] (the RISpec standard names plus every `Declare`). A name declared
//! nowhere keeps its values undeclared ([`Param::decl`] `None`): shader parameters are then
//! typed by the shader that reads them (the content layer checks them there).

use std::collections::HashMap;

use crate::diag::{Location, RibError};

/// One argument of a request, as read.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// A number.
    Num(f32),
    /// A string.
    Str(String),
    /// `[ numbers ]` (also the empty `[ ]`).
    Nums(Vec<f32>),
    /// `[ strings ]`.
    Strs(Vec<String>),
}

impl Arg {
    /// What the argument is, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Arg::Num(_) => "a number",
            Arg::Str(_) => "a string",
            Arg::Nums(_) => "an array of numbers",
            Arg::Strs(_) => "an array of strings",
        }
    }

    /// How many values it holds.
    pub fn len(&self) -> usize {
        match self {
            Arg::Num(_) | Arg::Str(_) => 1,
            Arg::Nums(v) => v.len(),
            Arg::Strs(v) => v.len(),
        }
    }

    /// Whether it holds no value (`[ ]`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A storage class (RISpec 3.2 §5.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// One value for the whole primitive.
    Constant,
    /// One value per face (patch, polygon).
    Uniform,
    /// One value per corner, interpolated bilinearly.
    Varying,
    /// One value per control vertex, interpolated as the surface.
    Vertex,
    /// One value per face corner.
    FaceVarying,
}

/// A value type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Type {
    /// `float`.
    Float,
    /// `integer` (stored as a float).
    Integer,
    /// `string`.
    String,
    /// `color` (three floats).
    Color,
    /// `point`.
    Point,
    /// `vector`.
    Vector,
    /// `normal`.
    Normal,
    /// `hpoint` (four floats).
    HPoint,
    /// `matrix` (sixteen floats).
    Matrix,
}

impl Type {
    /// Floats (or strings) per value.
    pub fn components(self) -> usize {
        match self {
            Type::Float | Type::Integer | Type::String => 1,
            Type::Color | Type::Point | Type::Vector | Type::Normal => 3,
            Type::HPoint => 4,
            Type::Matrix => 16,
        }
    }

    fn parse(word: &str) -> Option<Type> {
        Some(match word {
            "float" => Type::Float,
            "integer" | "int" => Type::Integer,
            "string" => Type::String,
            "color" => Type::Color,
            "point" => Type::Point,
            "vector" => Type::Vector,
            "normal" => Type::Normal,
            "hpoint" => Type::HPoint,
            "matrix" => Type::Matrix,
            _ => return None,
        })
    }
}

/// A parameter's declaration: class, type and array length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Declaration {
    /// Storage class (`uniform` when not said).
    pub class: Class,
    /// Value type.
    pub ty: Type,
    /// Array length (1 when not an array).
    pub array: usize,
}

impl Declaration {
    /// Parses `[class] type[[n]] [name]`, returning the declaration and the name if one ends
    /// it.
    pub fn parse(text: &str) -> Result<(Declaration, Option<String>), String> {
        let mut words = text.split_whitespace().peekable();
        let class = match words.peek().copied() {
            Some("constant") => Some(Class::Constant),
            Some("uniform") => Some(Class::Uniform),
            Some("varying") => Some(Class::Varying),
            Some("vertex") => Some(Class::Vertex),
            Some("facevarying") => Some(Class::FaceVarying),
            _ => None,
        };
        if class.is_some() {
            words.next();
        }
        let Some(word) = words.next() else {
            return Err(format!("declaration {text:?} has no type"));
        };
        let (ty_word, array) = match word.split_once('[') {
            None => (word, 1),
            Some((t, rest)) => {
                let n = rest
                    .strip_suffix(']')
                    .and_then(|n| n.trim().parse::<usize>().ok())
                    .filter(|&n| (1..=1 << 16).contains(&n))
                    .ok_or_else(|| format!("bad array length in declaration {text:?}"))?;
                (t, n)
            }
        };
        let ty = Type::parse(ty_word)
            .ok_or_else(|| format!("unknown type {ty_word:?} in declaration {text:?}"))?;
        let name = words.next().map(str::to_string);
        if words.next().is_some() {
            return Err(format!("declaration {text:?} has extra words"));
        }
        let decl = Declaration {
            class: class.unwrap_or(Class::Uniform),
            ty,
            array,
        };
        Ok((decl, name))
    }

    /// Floats (or strings) one item of this declaration holds.
    pub fn width(&self) -> usize {
        self.ty.components() * self.array
    }
}

/// The names declared so far: RISpec's standard ones and every `Declare`.
#[derive(Debug, Clone)]
pub struct Declarations {
    map: HashMap<String, Declaration>,
}

impl Default for Declarations {
    fn default() -> Self {
        let standard = [
            ("P", "vertex point"),
            ("Pw", "vertex hpoint"),
            ("Pz", "vertex float"),
            ("N", "varying normal"),
            ("Np", "uniform normal"),
            ("Cs", "varying color"),
            ("Os", "varying color"),
            ("s", "varying float"),
            ("t", "varying float"),
            ("st", "varying float[2]"),
            ("fov", "float"),
            ("Ka", "float"),
            ("Kd", "float"),
            ("Ks", "float"),
            ("Kr", "float"),
            ("roughness", "float"),
            ("specularcolor", "color"),
            ("texturename", "string"),
            ("intensity", "float"),
            ("lightcolor", "color"),
            ("from", "point"),
            ("to", "point"),
            ("coneangle", "float"),
            ("conedeltaangle", "float"),
            ("beamdistribution", "float"),
            ("name", "string"),
        ];
        let map = standard
            .iter()
            .map(|(n, d)| {
                let (decl, _) = Declaration::parse(d).unwrap_or((
                    Declaration {
                        class: Class::Uniform,
                        ty: Type::Float,
                        array: 1,
                    },
                    None,
                ));
                (n.to_string(), decl)
            })
            .collect();
        Declarations { map }
    }
}

impl Declarations {
    /// Declares `name` (a `Declare` request); `false` when that would make more than
    /// [`MAX_DECLARATIONS`](crate::MAX_DECLARATIONS) names.
    pub fn declare(&mut self, name: &str, decl: Declaration) -> bool {
        if self.map.len() >= crate::MAX_DECLARATIONS && !self.map.contains_key(name) {
            return false;
        }
        self.map.insert(name.to_string(), decl);
        true
    }

    /// The declaration of `name`.
    pub fn get(&self, name: &str) -> Option<Declaration> {
        self.map.get(name).copied()
    }
}

/// The values of one parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Numbers.
    Floats(Vec<f32>),
    /// Strings.
    Strings(Vec<String>),
}

impl Values {
    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Values::Floats(v) => v.len(),
            Values::Strings(v) => v.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One parameter of a list.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Its name (the declaration stripped).
    pub name: String,
    /// Its declaration, inline or from `Declare`; `None` when declared nowhere.
    pub decl: Option<Declaration>,
    /// The values.
    pub values: Values,
    /// Where its name is.
    pub at: Location,
}

/// How many items each storage class holds on one primitive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClassCounts {
    /// `uniform`: faces.
    pub uniform: usize,
    /// `varying`: corners.
    pub varying: usize,
    /// `vertex`: control vertices.
    pub vertex: usize,
    /// `facevarying`: face corners.
    pub facevarying: usize,
}

impl ClassCounts {
    /// The items of `class`.
    pub fn of(&self, class: Class) -> usize {
        match class {
            Class::Constant => 1,
            Class::Uniform => self.uniform,
            Class::Varying => self.varying,
            Class::Vertex => self.vertex,
            Class::FaceVarying => self.facevarying,
        }
    }
}

/// A request's parameter list, in the order given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamList(pub Vec<Param>);

impl ParamList {
    /// Reads `"name" value …` pairs from `args` (located at `locs`).
    pub fn parse(
        args: Vec<Arg>,
        locs: &[Location],
        declarations: &Declarations,
    ) -> Result<ParamList, RibError> {
        if args.len() % 2 != 0 {
            let at = locs.last().cloned().unwrap_or_else(|| locs[0].clone());
            return Err(RibError::at(
                &at,
                "parameter list has a name without a value",
            ));
        }
        let mut list = Vec::with_capacity(args.len() / 2);
        let mut args = args.into_iter().zip(locs);
        while let (Some((name, at)), Some((value, vat))) = (args.next(), args.next()) {
            let Arg::Str(token) = name else {
                return Err(RibError::at(
                    at,
                    format!(
                        "expected a parameter name (a string), found {}",
                        name.kind()
                    ),
                ));
            };
            let (name, decl) = if token.split_whitespace().count() > 1 {
                let (decl, name) = Declaration::parse(&token).map_err(|m| RibError::at(at, m))?;
                let name = name.ok_or_else(|| {
                    RibError::at(
                        at,
                        format!("inline declaration {token:?} names no parameter"),
                    )
                })?;
                (name, Some(decl))
            } else {
                let name = token.trim().to_string();
                let decl = declarations.get(&name);
                (name, decl)
            };
            let values = match value {
                Arg::Num(x) => Values::Floats(vec![x]),
                Arg::Nums(v) => Values::Floats(v),
                Arg::Str(s) => Values::Strings(vec![s]),
                Arg::Strs(v) => Values::Strings(v),
            };
            if let Some(d) = decl {
                let strings = matches!(values, Values::Strings(_));
                if strings != (d.ty == Type::String) && !values.is_empty() {
                    return Err(RibError::at(
                        vat,
                        format!(
                            "parameter {name:?} is declared {:?} but given {}",
                            d.ty,
                            if strings { "strings" } else { "numbers" }
                        ),
                    ));
                }
            }
            list.push(Param {
                name,
                decl,
                values,
                at: at.clone(),
            });
        }
        Ok(ParamList(list))
    }

    /// The parameter named `name` (the last one given).
    pub fn get(&self, name: &str) -> Option<&Param> {
        self.0.iter().rev().find(|p| p.name == name)
    }

    /// The numbers of `name`, if given as numbers.
    pub fn floats(&self, name: &str) -> Option<&[f32]> {
        match &self.get(name)?.values {
            Values::Floats(v) => Some(v),
            Values::Strings(_) => None,
        }
    }

    /// The first string of `name`, if given as strings.
    pub fn string(&self, name: &str) -> Option<&str> {
        match &self.get(name)?.values {
            Values::Strings(v) => v.first().map(String::as_str),
            Values::Floats(_) => None,
        }
    }

    /// Checks that every declared parameter has the values its class holds on a primitive with
    /// `counts` items per class (`P` of a polygon: 3 × vertices).
    pub fn check_counts(&self, counts: ClassCounts) -> Result<(), RibError> {
        for p in &self.0 {
            let Some(d) = p.decl else { continue };
            let want = counts.of(d.class).saturating_mul(d.width());
            if p.values.len() != want {
                return Err(RibError::at(
                    &p.at,
                    format!(
                        "parameter {:?} has {} values, expected {want} ({:?} {:?}{})",
                        p.name,
                        p.values.len(),
                        d.class,
                        d.ty,
                        if d.array > 1 {
                            format!("[{}]", d.array)
                        } else {
                            String::new()
                        }
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations_parse() {
        let (d, n) = Declaration::parse("varying float[2] st").unwrap();
        assert_eq!(
            (d.class, d.ty, d.array, n.as_deref()),
            (Class::Varying, Type::Float, 2, Some("st"))
        );
        let (d, n) = Declaration::parse("color").unwrap();
        assert_eq!((d.class, d.ty, n), (Class::Uniform, Type::Color, None));
        assert!(Declaration::parse("uniform banana x").is_err());
        assert!(Declaration::parse("float[0] x").is_err());
        assert!(Declaration::parse("float x y").is_err());
    }
}
