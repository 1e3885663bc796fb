//! RIB patches and patch meshes as one surface: `Patch "bicubic"` under any `Basis`, and
//! `PatchMesh` (bilinear or bicubic, periodic or not) with (u, v) spanning the whole mesh, as
//! RISpec parameterizes it.
//!
//! Each bicubic patch is converted to Bézier form, `G_bez = M_bez⁻¹ · M_basis · G` along u and
//! along v (the geometry is kept as given when the basis is Bézier already), and evaluated by
//! the engine's [`BezierPatch`]; bilinear ones by [`BilinearPatch`]. On a mesh of
//! `nu_p × nv_p` patches the mesh's u selects patch `⌊u·nu_p⌋` at local `u·nu_p − i`, so the
//! partials scale by `nu_p` and `nv_p`.

use glam::Vec3;
use render::surface::{
    tessellate_grid, BezierPatch, BilinearPatch, Sidedness, Surface, SurfacePoint, TessQuality,
    TriMesh,
};
use rib::BasisMatrix;

/// `M_bez⁻¹`, row-major.
const BEZIER_INVERSE: [[f32; 4]; 4] = [
    [0.0, 0.0, 0.0, 1.0],
    [0.0, 0.0, 1.0 / 3.0, 1.0],
    [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
];

/// One patch of a grid.
#[derive(Debug, Clone)]
enum Patch {
    Bilinear(BilinearPatch),
    Bezier(BezierPatch),
}

impl Patch {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        match self {
            Patch::Bilinear(p) => p.eval(u, v),
            Patch::Bezier(p) => p.eval(u, v),
        }
    }
}

/// A grid of patches evaluated as one surface.
#[derive(Debug, Clone)]
pub struct PatchGrid {
    /// Row-major: `patches[j · nu + i]`, i along u.
    patches: Vec<Patch>,
    nu: usize,
    nv: usize,
    bicubic: bool,
}

/// Where a patch mesh's vertices are and how they are joined.
pub struct MeshLayout<'a> {
    /// Points, u varying fastest.
    pub points: &'a [Vec3],
    /// Vertices along u.
    pub nu: usize,
    /// Vertices along v.
    pub nv: usize,
    /// Periodic along u.
    pub uwrap: bool,
    /// Periodic along v.
    pub vwrap: bool,
}

/// The Bézier control points of the cubic segment `g` in basis `b`.
fn to_bezier(b: &BasisMatrix, g: [Vec3; 4]) -> [Vec3; 4] {
    if b.m == BasisMatrix::BEZIER.m {
        return g;
    }
    let m = |r: usize, c: usize| b.m[r * 4 + c];
    let mut out = [Vec3::ZERO; 4];
    for (k, o) in out.iter_mut().enumerate() {
        for (l, gl) in g.iter().enumerate() {
            let c: f32 = (0..4).map(|x| BEZIER_INVERSE[k][x] * m(x, l)).sum();
            *o += *gl * c;
        }
    }
    out
}

impl PatchGrid {
    /// The patches of a mesh (`Patch` is a 2 × 2 or 4 × 4 mesh); the layout's counts were
    /// checked by the reader.
    pub fn new(layout: &MeshLayout<'_>, bicubic: bool, basis: (BasisMatrix, BasisMatrix)) -> Self {
        let (nu, nv) = (layout.nu, layout.nv);
        let at = |i: usize, j: usize| layout.points[(j % nv) * nu + (i % nu)];
        let count = |n: usize, wrap: bool, step: usize| match (bicubic, wrap) {
            (false, false) => n - 1,
            (false, true) => n,
            (true, false) => (n - 4) / step + 1,
            (true, true) => n / step,
        };
        let (su, sv) = (basis.0.step as usize, basis.1.step as usize);
        let (pu, pv) = (
            count(nu, layout.uwrap, su.max(1)),
            count(nv, layout.vwrap, sv.max(1)),
        );
        let mut patches = Vec::with_capacity(pu * pv);
        for j in 0..pv {
            for i in 0..pu {
                let p = if bicubic {
                    let mut g = [[Vec3::ZERO; 4]; 4];
                    for (r, row) in g.iter_mut().enumerate() {
                        let along_u = [0, 1, 2, 3].map(|c| at(i * su + c, j * sv + r));
                        *row = to_bezier(&basis.0, along_u);
                    }
                    let mut cp = [[Vec3::ZERO; 4]; 4];
                    for c in 0..4 {
                        let along_v = to_bezier(&basis.1, [g[0][c], g[1][c], g[2][c], g[3][c]]);
                        for r in 0..4 {
                            cp[r][c] = along_v[r];
                        }
                    }
                    Patch::Bezier(BezierPatch::new(cp))
                } else {
                    Patch::Bilinear(BilinearPatch::new(
                        at(i, j),
                        at(i + 1, j),
                        at(i, j + 1),
                        at(i + 1, j + 1),
                    ))
                };
                patches.push(p);
            }
        }
        PatchGrid {
            patches,
            nu: pu,
            nv: pv,
            bicubic,
        }
    }
}

/// The patch index and local coordinate of mesh coordinate `x` over `n` patches.
fn locate(x: f32, n: usize) -> (usize, f32) {
    let s = render::surface::clamp01(x) * n as f32;
    let i = (s.floor() as usize).min(n - 1);
    (i, s - i as f32)
}

impl Surface for PatchGrid {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let (i, lu) = locate(u, self.nu);
        let (j, lv) = locate(v, self.nv);
        let mut sp = self.patches[j * self.nu + i].eval(lu, lv);
        sp.dpdu *= self.nu as f32;
        sp.dpdv *= self.nv as f32;
        sp
    }

    fn tessellate(&self, quality: TessQuality) -> TriMesh {
        let per = if self.bicubic {
            quality
                .segments_for_angle(std::f32::consts::FRAC_PI_2)
                .max(4)
        } else {
            1
        };
        let cap = quality.max_segments.max(1) as usize;
        let nu = (self.nu * per as usize).min(cap.max(self.nu));
        let nv = (self.nv * per as usize).min(cap.max(self.nv));
        tessellate_grid(self, nu as u32, nv as u32)
    }

    fn sidedness(&self) -> Sidedness {
        Sidedness::TwoSided
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_points(nu: usize, nv: usize) -> Vec<Vec3> {
        (0..nv)
            .flat_map(|j| {
                (0..nu).map(move |i| {
                    let (x, y) = (i as f32, j as f32);
                    Vec3::new(x, y, (0.7 * x).sin() * (0.5 * y).cos())
                })
            })
            .collect()
    }

    #[test]
    fn a_bspline_mesh_is_continuous_across_patches_and_its_partials_are_derivatives() {
        let points = grid_points(7, 6);
        let layout = MeshLayout {
            points: &points,
            nu: 7,
            nv: 6,
            uwrap: false,
            vwrap: false,
        };
        let b = BasisMatrix::named("b-spline", 1).unwrap();
        let g = PatchGrid::new(&layout, true, (b, b));
        assert_eq!((g.nu, g.nv), (4, 3));
        // Continuity at a patch boundary (u = 0.25) and partials against differences.
        let h = 1e-3;
        for &(u, v) in &[(0.25, 0.4), (0.6, 0.7), (0.1, 0.2)] {
            let a = g.eval(u - 1e-5, v).p;
            let c = g.eval(u + 1e-5, v).p;
            assert!((a - c).length() < 1e-3, "jump at u = {u}");
            let sp = g.eval(u + 0.01, v + 0.01);
            let fu =
                (g.eval(u + 0.01 + h, v + 0.01).p - g.eval(u + 0.01 - h, v + 0.01).p) / (2.0 * h);
            assert!(
                (fu - sp.dpdu).length() < 2e-2 * (1.0 + fu.length()),
                "{fu} vs {}",
                sp.dpdu
            );
        }
    }

    #[test]
    fn a_bezier_patch_is_the_engines_bezier_patch() {
        let points = grid_points(4, 4);
        let layout = MeshLayout {
            points: &points,
            nu: 4,
            nv: 4,
            uwrap: false,
            vwrap: false,
        };
        let g = PatchGrid::new(&layout, true, (BasisMatrix::BEZIER, BasisMatrix::BEZIER));
        let mut cp = [[Vec3::ZERO; 4]; 4];
        for (r, row) in cp.iter_mut().enumerate() {
            for (c, p) in row.iter_mut().enumerate() {
                *p = points[r * 4 + c];
            }
        }
        let b = BezierPatch::new(cp);
        assert_eq!(g.eval(0.3, 0.8), b.eval(0.3, 0.8));
    }
}
