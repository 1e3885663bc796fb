//! The screen footprint's ellipse in level-0 texels (DESIGN.md §5 step 2, Heckbert 1989).
//!
//! The Jacobian `J = [[ux, uy], [vx, vy]]` maps a pixel offset to a level-0 texel offset; the
//! image of the unit pixel circle is an ellipse whose radii are the singular values of `J`:
//! `M, m = (√p ± √q)/2` with `p = (ux + vy)² + (uy − vx)²`, `q = (ux − vy)² + (uy + vx)²`
//! (so `M·m = |det J|`; the two roots are independent, so they run side by side instead of
//! one after the other as `sqrt(λmax(J·Jᵀ))` would have them). The major direction is the
//! eigenvector of `J·Jᵀ` for `λmax = M²`, which equals `θ = ½·atan2(Bnn, Ann − Cnn) + π/2`
//! with Heckbert's unnormalized coefficients `Ann = vx² + vy²`, `Bnn = −2(ux·vx + uy·vy)`,
//! `Cnn = ux² + uy²`, without the trigonometry.

/// Radii and major direction of a footprint ellipse, in level-0 texels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Major radius `M`.
    pub major: f32,
    /// Minor radius `m` (0 when `M` is 0).
    pub minor: f32,
    /// Unit vector along the major axis, in level-0 texel space.
    pub dir: [f32; 2],
}

impl Ellipse {
    /// The ellipse of the texel Jacobian `(ux, vx, uy, vy)`; `None` if any entry is not finite.
    #[inline]
    pub fn from_jacobian(j: [f32; 4]) -> Option<Ellipse> {
        let axes = Axes::from_jacobian(j)?;
        Some(Ellipse {
            major: axes.major,
            minor: axes.minor,
            dir: axes.dir(),
        })
    }
}

/// [`Ellipse`] with the major direction left unnormalized, so that callers that need only the
/// radii (one probe) skip its square root and divisions.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axes {
    pub(crate) major: f32,
    pub(crate) minor: f32,
    /// Eigenvector of `J·Jᵀ` for `λmax`, any length (0 when the ellipse is a point).
    axis: [f64; 2],
}

impl Axes {
    /// As [`Ellipse::from_jacobian`].
    #[inline(always)]
    pub(crate) fn from_jacobian([ux, vx, uy, vy]: [f32; 4]) -> Option<Axes> {
        if !(ux.is_finite() && vx.is_finite() && uy.is_finite() && vy.is_finite()) {
            return None;
        }
        // In f64: squares of huge derivatives overflow f32; f64 squares of f32 inputs cannot
        // overflow, so plain sqrt replaces the slower hypot.
        let (ux, vx, uy, vy) = (ux as f64, vx as f64, uy as f64, vy as f64);
        let p = ((ux + vy) * (ux + vy) + (uy - vx) * (uy - vx)).sqrt();
        let q = ((ux - vy) * (ux - vy) + (uy + vx) * (uy + vx)).sqrt();
        let (major, minor) = (0.5 * (p + q), 0.5 * (p - q).abs());
        let lambda = major * major;
        // Cnn, Ann and −Bnn/2; the eigenvector for λmax from the better-conditioned of its two
        // equivalent forms.
        let (a, c, b) = (ux * ux + uy * uy, vx * vx + vy * vy, ux * vx + uy * vy);
        let axis = if a >= c {
            [lambda - c, b]
        } else {
            [b, lambda - a]
        };
        Some(Axes {
            major: major as f32,
            minor: (minor as f32).min(major as f32),
            axis,
        })
    }

    /// Unit vector along the major axis, in level-0 texel space ((1, 0) for a point).
    #[inline(always)]
    pub(crate) fn dir(&self) -> [f32; 2] {
        let [ex, ey] = self.axis;
        let len = (ex * ex + ey * ey).sqrt();
        if len > 0.0 {
            [(ex / len) as f32, (ey / len) as f32]
        } else {
            [1.0, 0.0]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn radii_are_singular_values(
            ux in -50.0f32..50.0, vx in -50.0f32..50.0, uy in -50.0f32..50.0, vy in -50.0f32..50.0,
        ) {
            let e = Ellipse::from_jacobian([ux, vx, uy, vy]).unwrap();
            let det = (ux * vy - uy * vx).abs();
            // M·m = |det J| before clamping.
            prop_assert!((e.major * e.minor - det).abs() <= 1e-3 * (1.0 + det));
            prop_assert!(e.minor <= e.major);
            // M is the largest stretch of J: |J·dir| = M, and no unit vector stretches further.
            let stretch = |x: f32, y: f32| (ux * x + uy * y).hypot(vx * x + vy * y);
            // J·Jᵀ's eigenvector lives in texel space; J's stretch lives in pixel space, so check
            // via Jᵀ: |Jᵀ·dir| = M.
            let jt = (ux * e.dir[0] + vx * e.dir[1]).hypot(uy * e.dir[0] + vy * e.dir[1]);
            prop_assert!((jt - e.major).abs() <= 1e-3 * (1.0 + e.major));
            for k in 0..16 {
                let a = k as f32 * std::f32::consts::PI / 16.0;
                prop_assert!(stretch(a.cos(), a.sin()) <= e.major * (1.0 + 1e-4) + 1e-4);
            }
        }

        #[test]
        fn major_direction_matches_design_angle(
            ux in -50.0f32..50.0, vx in -50.0f32..50.0, uy in -50.0f32..50.0, vy in -50.0f32..50.0,
        ) {
            let e = Ellipse::from_jacobian([ux, vx, uy, vy]).unwrap();
            let (ann, cnn) = (vx * vx + vy * vy, ux * ux + uy * uy);
            let bnn = -2.0 * (ux * vx + uy * vy);
            prop_assume!((ann - cnn).hypot(bnn) > 1e-2 * (ann + cnn));
            let theta = 0.5 * bnn.atan2(ann - cnn) + std::f32::consts::FRAC_PI_2;
            // Same axis up to sign.
            let dot = (theta.cos() * e.dir[0] + theta.sin() * e.dir[1]).abs();
            prop_assert!(dot > 0.999, "dot {dot}");
        }
    }

    #[test]
    fn degenerate_jacobians() {
        assert_eq!(Ellipse::from_jacobian([f32::NAN, 0.0, 0.0, 1.0]), None);
        let zero = Ellipse::from_jacobian([0.0; 4]).unwrap();
        assert_eq!((zero.major, zero.minor), (0.0, 0.0));
        // Parallel derivatives: a line, minor radius 0.
        let line = Ellipse::from_jacobian([3.0, 4.0, 6.0, 8.0]).unwrap();
        assert!(line.minor.abs() < 1e-4 && (line.major - 125f32.sqrt()).abs() < 1e-3);
        let huge = Ellipse::from_jacobian([1e30, 0.0, 0.0, 1e30]).unwrap();
        assert!((huge.major / 1e30 - 1.0).abs() < 1e-5 && (huge.minor / 1e30 - 1.0).abs() < 1e-5);
    }
}
