//! The kinds of shader, as the IR, the verifier and the interpreter know them (the front end
//! parses them from their keywords).

/// The kinds of shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShaderKind {
    /// `surface`
    Surface,
    /// `light`
    Light,
    /// `displacement`
    Displacement,
    /// `volume`
    Volume,
    /// `imager`
    Imager,
    /// `shadermap_shader`: the static phase (paper Appendix A).
    ShadermapShader,
}

impl ShaderKind {
    /// The kind for a keyword.
    pub fn from_keyword(s: &str) -> Option<Self> {
        Some(match s {
            "surface" => Self::Surface,
            "light" => Self::Light,
            "displacement" => Self::Displacement,
            "volume" => Self::Volume,
            "imager" => Self::Imager,
            "shadermap_shader" => Self::ShadermapShader,
            _ => return None,
        })
    }

    /// The keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            Self::Surface => "surface",
            Self::Light => "light",
            Self::Displacement => "displacement",
            Self::Volume => "volume",
            Self::Imager => "imager",
            Self::ShadermapShader => "shadermap_shader",
        }
    }
}
