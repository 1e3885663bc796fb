//! Crack-free tessellation of a set of Bézier patches that share edges (the Utah teapot).
//!
//! Owns [`tessellate_patch_set`]. Tessellating each patch alone picks segment counts from its own
//! curvature, so two patches sharing an edge can disagree (teapot rim 12 vs upper body 13 along
//! u), leaving T-junction cracks through which the background shows. Here:
//! 1. **Shared edges are found exactly**: a patch's four boundary curves (rows 0 and 3 run along
//!    u, columns 0 and 3 along v) are keyed by their control points' bit patterns, in a canonical
//!    direction; equal keys are the same curve.
//! 2. **Counts are unified**: each patch has two count variables (segments along u and along v);
//!    variables of patches sharing an edge are merged (union–find) and every class takes the
//!    maximum count of its members, so both sides of every shared edge have the same vertices.
//! 3. **Positions are welded**: vertices along a shared edge are copied bit for bit from the first
//!    patch owning the edge (accounting for reversed direction), so rasterized edges coincide
//!    exactly. Normals and uv stay each patch's own.
//!
//! Invariant: for every shared edge, each boundary vertex of one patch has a bitwise-equal
//! vertex on the other (tested below on the teapot).

use std::collections::HashMap;

use glam::Vec3;

use super::{polyline_turning, tessellate_grid, BezierPatch, TessQuality, TriMesh};

type EdgeKey = [[u32; 3]; 4];

fn key_of(points: [Vec3; 4]) -> (EdgeKey, bool) {
    let bits = |p: &Vec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let fwd = [
        bits(&points[0]),
        bits(&points[1]),
        bits(&points[2]),
        bits(&points[3]),
    ];
    let rev = [fwd[3], fwd[2], fwd[1], fwd[0]];
    if rev < fwd {
        (rev, true)
    } else {
        (fwd, false)
    }
}

/// The four boundary curves of a patch: (control points, along u?).
fn edges(p: &BezierPatch) -> [([Vec3; 4], bool); 4] {
    let cp = p.control_points();
    [
        (cp[0], true),
        (cp[3], true),
        ([cp[0][0], cp[1][0], cp[2][0], cp[3][0]], false),
        ([cp[0][3], cp[1][3], cp[2][3], cp[3][3]], false),
    ]
}

/// Grid vertex index of vertex `k` along edge `e` for a patch tessellated `nu × nv`.
fn edge_vertex(e: usize, k: u32, nu: u32, nv: u32) -> usize {
    let (i, j) = match e {
        0 => (k, 0),
        1 => (k, nv),
        2 => (0, k),
        _ => (nu, k),
    };
    (j * (nu + 1) + i) as usize
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Tessellates patches so that shared edges match exactly (see the module doc). Returns one
/// mesh per patch, in order; each is the same kind of grid as `BezierPatch::tessellate` ([`super::Surface::tessellate`]).
pub fn tessellate_patch_set(patches: &[BezierPatch], quality: TessQuality) -> Vec<TriMesh> {
    // Initial counts from each patch's own control net (as BezierPatch::tessellate).
    let mut counts: Vec<u32> = Vec::with_capacity(2 * patches.len());
    for p in patches {
        let cp = p.control_points();
        let rows = (0..4)
            .map(|i| polyline_turning(&cp[i]))
            .fold(0.0f32, f32::max);
        let cols = (0..4)
            .map(|j| polyline_turning(&[cp[0][j], cp[1][j], cp[2][j], cp[3][j]]))
            .fold(0.0f32, f32::max);
        counts.push(quality.segments_for_angle(rows).max(2));
        counts.push(quality.segments_for_angle(cols).max(2));
    }

    // Shared edges: key → list of (patch, edge, reversed).
    let mut owners: HashMap<EdgeKey, Vec<(usize, usize, bool)>> = HashMap::new();
    for (pi, p) in patches.iter().enumerate() {
        for (e, (points, _)) in edges(p).into_iter().enumerate() {
            let (key, reversed) = key_of(points);
            owners.entry(key).or_default().push((pi, e, reversed));
        }
    }

    // Unify count variables across shared edges; var = 2·patch + (0 for u, 1 for v).
    let var = |pi: usize, e: usize| 2 * pi + usize::from(e >= 2);
    let mut parent: Vec<usize> = (0..counts.len()).collect();
    let mut groups: Vec<&Vec<(usize, usize, bool)>> =
        owners.values().filter(|g| g.len() > 1).collect();
    // Deterministic order (HashMap iteration is not).
    groups.sort_by_key(|g| g[0]);
    for g in &groups {
        let first = var(g[0].0, g[0].1);
        for &(pi, e, _) in g.iter().skip(1) {
            let (a, b) = (find(&mut parent, first), find(&mut parent, var(pi, e)));
            if a != b {
                parent[b] = a;
            }
        }
    }
    let mut class_max = vec![0u32; counts.len()];
    for (v, &count) in counts.iter().enumerate() {
        let r = find(&mut parent, v);
        class_max[r] = class_max[r].max(count);
    }
    let unified: Vec<u32> = (0..counts.len())
        .map(|v| class_max[find(&mut parent, v)])
        .collect();

    let mut meshes: Vec<TriMesh> = patches
        .iter()
        .enumerate()
        .map(|(pi, p)| tessellate_grid(p, unified[2 * pi], unified[2 * pi + 1]))
        .collect();

    // Weld shared edge vertices to the first owner's positions.
    for g in &groups {
        let (mp, me, mrev) = g[0];
        let (mnu, mnv) = (unified[2 * mp], unified[2 * mp + 1]);
        let n = if me < 2 { mnu } else { mnv };
        for &(pi, e, rev) in g.iter().skip(1) {
            let (nu, nv) = (unified[2 * pi], unified[2 * pi + 1]);
            for k in 0..=n {
                let canonical = if rev { n - k } else { k };
                let master_k = if mrev { n - canonical } else { canonical };
                let src = meshes[mp].positions[edge_vertex(me, master_k, mnu, mnv)];
                meshes[pi].positions[edge_vertex(e, k, nu, nv)] = src;
            }
        }
    }
    meshes
}

#[cfg(test)]
mod tests {
    use super::super::{teapot_patches, Surface};
    use super::*;

    #[test]
    fn teapot_shared_edges_have_bitwise_equal_vertices() {
        let patches = teapot_patches().unwrap();
        let meshes = tessellate_patch_set(&patches, TessQuality::default());
        assert_eq!(meshes.len(), 32);
        let mut shared_edges = 0;
        for (pi, p) in patches.iter().enumerate() {
            for (e, (points, _)) in edges(p).into_iter().enumerate() {
                let (key, _) = key_of(points);
                for (qi, q) in patches.iter().enumerate() {
                    if qi == pi {
                        continue;
                    }
                    for (f, (other, _)) in edges(q).into_iter().enumerate() {
                        if key_of(other).0 != key {
                            continue;
                        }
                        shared_edges += 1;
                        // Every vertex on p's edge appears bit for bit on q's edge.
                        let on_edge = |m: &TriMesh, edge: usize| -> Vec<[u32; 3]> {
                            m.uvs
                                .iter()
                                .zip(&m.positions)
                                .filter(|(t, _)| match edge {
                                    0 => t.y == 0.0,
                                    1 => t.y == 1.0,
                                    2 => t.x == 0.0,
                                    _ => t.x == 1.0,
                                })
                                .map(|(_, p)| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                                .collect()
                        };
                        let (a, b) = (on_edge(&meshes[pi], e), on_edge(&meshes[qi], f));
                        assert_eq!(a.len(), b.len(), "patches {pi}/{qi}");
                        for v in &a {
                            assert!(
                                b.contains(v),
                                "patch {pi} edge {e} vertex not on patch {qi} edge {f}"
                            );
                        }
                    }
                }
            }
        }
        // Rim/body/bottom rings, lid rings, handle and spout halves all share edges.
        assert!(shared_edges >= 64, "{shared_edges}");
    }

    #[test]
    fn unshared_patches_keep_their_own_counts() {
        let patches = teapot_patches().unwrap();
        let single = tessellate_patch_set(&patches[12..13], TessQuality::default());
        assert_eq!(single[0], patches[12].tessellate(TessQuality::default()));
    }
}
