//! Loader for the Utah teapot: 32 bicubic Bézier patches.
//!
//! File format (`data/teapot.txt`, embedded as [`TEAPOT_DATA`]): lines starting with `#` are
//! comments; then a line with the patch count N, N lines of 16 comma-separated **one-based**
//! control-point indices (4 × 4 row-major: index `[i·4 + j]`, u along j, v along i, with
//! `dPdu × dPdv` pointing outwards), a line with the point count M, and M lines `x,y,z`.
//! z is up; the teapot is 3.15 high. Patches 0–3 rim, 4–11 body, 12–15 handle, 16–19 spout,
//! 20–27 lid, 28–31 bottom.
//!
//! Degeneracies: lid patches 20–23 and bottom patches 28–31 collapse their v = 0 row to one point
//! (knob apex, bottom centre). There `BezierPatch::eval` ([`super::Surface::eval`]) returns the limit normal, which is
//! (0, 0, +1) at the apex and (0, 0, −1) at the bottom centre (tested below).
//!
//! The renderer gives each patch its own shadermap, so the loader returns the patches separately.
//! Tessellate them together with [`super::tessellate_patch_set`] (not one by one) so the
//! shared edges match and no cracks open between patches.

use std::path::Path;

use glam::Vec3;

use super::BezierPatch;
use crate::error::SurfaceError;

/// The teapot data file, embedded so the crate is self-contained.
pub const TEAPOT_DATA: &str = include_str!("../../data/teapot.txt");

/// The 32 teapot patches, in file order.
pub type TeapotPatches = Vec<BezierPatch>;

/// Parses the embedded teapot.
pub fn teapot_patches() -> Result<TeapotPatches, SurfaceError> {
    parse_bezier_patches(TEAPOT_DATA, "teapot.txt")
}

/// Loads a patch file in the teapot format from `path`.
pub fn load_bezier_patches(path: &Path) -> Result<Vec<BezierPatch>, SurfaceError> {
    let text = std::fs::read_to_string(path).map_err(|source| SurfaceError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_bezier_patches(&text, &path.display().to_string())
}

/// Parses patch data in the teapot format; `source_name` labels errors.
pub fn parse_bezier_patches(
    text: &str,
    source_name: &str,
) -> Result<Vec<BezierPatch>, SurfaceError> {
    let err = |line: usize, message: String| SurfaceError::Parse {
        source_name: source_name.to_string(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let mut next = |what: &str| {
        lines
            .next()
            .ok_or_else(|| err(0, format!("unexpected end of file, expected {what}")))
    };

    let (line, text_count) = next("patch count")?;
    let patch_count: usize = text_count.parse().map_err(|_| {
        err(
            line,
            format!("expected a patch count, found {text_count:?}"),
        )
    })?;
    let mut index_rows = Vec::with_capacity(patch_count.min(4096));
    for _ in 0..patch_count {
        let (line, row) = next("16 control-point indices")?;
        let indices: Vec<usize> = row
            .split(',')
            .map(|s| s.trim().parse::<usize>())
            .collect::<Result<_, _>>()
            .map_err(|_| err(line, format!("expected 16 integers, found {row:?}")))?;
        if indices.len() != 16 {
            return Err(err(
                line,
                format!("expected 16 indices, found {}", indices.len()),
            ));
        }
        index_rows.push((line, indices));
    }

    let (line, text_count) = next("point count")?;
    let point_count: usize = text_count.parse().map_err(|_| {
        err(
            line,
            format!("expected a point count, found {text_count:?}"),
        )
    })?;
    let mut points = Vec::with_capacity(point_count.min(1 << 20));
    for _ in 0..point_count {
        let (line, row) = next("a point x,y,z")?;
        let xyz: Vec<f32> = row
            .split(',')
            .map(|s| s.trim().parse::<f32>())
            .collect::<Result<_, _>>()
            .map_err(|_| err(line, format!("expected x,y,z, found {row:?}")))?;
        if xyz.len() != 3 || xyz.iter().any(|c| !c.is_finite()) {
            return Err(err(
                line,
                format!("expected three finite numbers, found {row:?}"),
            ));
        }
        points.push(Vec3::new(xyz[0], xyz[1], xyz[2]));
    }
    if let Some((line, extra)) = lines.next() {
        return Err(err(line, format!("unexpected trailing data {extra:?}")));
    }

    index_rows
        .into_iter()
        .map(|(line, indices)| {
            let mut cp = [[Vec3::ZERO; 4]; 4];
            for (k, &index) in indices.iter().enumerate() {
                if index == 0 || index > points.len() {
                    return Err(err(
                        line,
                        format!("index {index} outside 1..={}", points.len()),
                    ));
                }
                cp[k / 4][k % 4] = points[index - 1];
            }
            Ok(BezierPatch::new(cp))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::test_util::check_mesh_orientation;
    use super::super::{Surface, TessQuality};
    use super::*;

    #[test]
    fn loads_32_patches_of_the_right_height() {
        let patches = teapot_patches().unwrap();
        assert_eq!(patches.len(), 32);
        let zmax = patches
            .iter()
            .flat_map(|p| p.control_points().iter().flatten())
            .map(|p| p.z)
            .fold(f32::MIN, f32::max);
        assert!((zmax - 3.15).abs() < 1e-5, "{zmax}");
    }

    #[test]
    fn lid_and_bottom_limit_normals() {
        let patches = teapot_patches().unwrap();
        for (k, sign) in [(20..24, 1.0f32), (28..32, -1.0)] {
            for p in &patches[k] {
                for u in [0.0, 0.5, 1.0] {
                    let n = p.eval(u, 0.0).n;
                    assert!((n - Vec3::Z * sign).length() < 1e-3, "{n}");
                }
            }
        }
    }

    #[test]
    fn body_normals_point_outwards() {
        let patches = teapot_patches().unwrap();
        for p in &patches[4..12] {
            let sp = p.eval(0.5, 0.5);
            let radial = Vec3::new(sp.p.x, sp.p.y, 0.0);
            assert!(sp.n.dot(radial) > 0.0);
        }
        for p in &patches {
            let m = p.tessellate(TessQuality::default());
            check_mesh_orientation(&m);
            for n in &m.normals {
                assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn malformed_files_are_typed_errors() {
        let cases = [
            "",
            "x",
            "1\n1,2,3\n",
            "1\n1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16\n1\n0,0,0\n",
            "0\n1\n0,0\n",
            "0\n1\n0,0,nan\n",
            "0\n0\nextra\n",
        ];
        for c in cases {
            assert!(
                matches!(
                    parse_bezier_patches(c, "t"),
                    Err(SurfaceError::Parse { .. })
                ),
                "{c:?}"
            );
        }
        assert!(matches!(
            load_bezier_patches(Path::new("/nonexistent/teapot.txt")),
            Err(SurfaceError::Io { .. })
        ));
    }
}
