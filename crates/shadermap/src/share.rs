//! The texels a tile shares with its resident neighbours, copied instead of produced when its
//! producer is pointwise (see [`crate::Producer::pointwise`]).
//!
//! A tile's grid is its own texels plus an apron column and row (see [`crate::Tile`]), so it
//! overlaps each neighbour at the same level by one column or row: its first column is the apron
//! of the tile to its left, its apron column the first column of the tile to its right, and the
//! same down the rows. A 16² tile produces 17² texels, 64 of them on the border it shares with
//! its four neighbours; with all of them resident it produces only its 15² interior. Over a
//! level produced whole that is 16² texels a tile instead of 17² (11 % fewer). At a clamped level edge the apron repeats
//! the tile's own last column or row, which is copied within the tile.
//!
//! The cache copies only from neighbours produced in an earlier frame (`TileCache::produce`):
//! which of this frame's tiles are resident when another is produced depends on the threads'
//! order, and the count of static evaluations (paper Table 1) must not (without a memory
//! budget; under one, which old tiles are still resident depends on the order of evictions,
//! as re-productions already do). A tile produced beside
//! this frame's other new tiles evaluates the texels it shares with them, as before.
//!
//! [`SharePlan`] sorts each texel of a grid into one of three: copied from a neighbour (its
//! level index is in that neighbour's grid), copied from another texel of the same grid (an
//! alias), or produced. Only the grid's border can be in a neighbour, since tiles partition their
//! level.

use crate::map::TileGrid;
use crate::tile::Tile;
use std::sync::Arc;

/// A resident neighbour: its grid and its texels.
pub(crate) type Neighbour = (TileGrid, Arc<Tile>);

/// Where each texel of one tile's grid comes from.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct SharePlan {
    /// Grid texels (`y * nx + x`) the producer evaluates, in storage order.
    pub(crate) produce: Vec<u32>,
    /// (grid texel, neighbour, the neighbour's grid texel) copied from a neighbour.
    copies: Vec<(u32, usize, u32)>,
    /// (grid texel, grid texel it repeats) copied within the tile once the rest is filled.
    aliases: Vec<(u32, u32)>,
}

impl SharePlan {
    /// The plan of `grid` with `neighbours` resident.
    pub(crate) fn new(grid: &TileGrid, neighbours: &[Neighbour]) -> Self {
        let mut plan = SharePlan::default();
        for y in 0..grid.ny {
            for x in 0..grid.nx {
                let t = y * grid.nx + x;
                let (i, j) = (grid.i(x), grid.j(y));
                let own = grid.position(i, j);
                if own != Some((x, y)) {
                    if let Some((ox, oy)) = own {
                        plan.aliases.push((t, oy * grid.nx + ox));
                        continue;
                    }
                }
                // Only the border can be in a neighbour.
                let border = x == 0 || y == 0 || x + 1 == grid.nx || y + 1 == grid.ny;
                let from = if border {
                    neighbours.iter().enumerate().find_map(|(n, (g, _))| {
                        let (nx, ny) = g.position(i, j)?;
                        Some((n, ny * g.nx + nx))
                    })
                } else {
                    None
                };
                match from {
                    Some((n, at)) => plan.copies.push((t, n, at)),
                    None => plan.produce.push(t),
                }
            }
        }
        plan
    }

    /// Texels the plan does not produce (copied from neighbours or within the tile).
    pub(crate) fn shared(&self) -> usize {
        self.copies.len() + self.aliases.len()
    }

    /// The tile's data (`(y * nx + x) * channels`) from the producer's texels `produced` (one
    /// per [`SharePlan::produce`] entry, compact) and the neighbours' copies.
    pub(crate) fn fill(
        &self,
        channels: usize,
        neighbours: &[Neighbour],
        produced: &[f32],
        data: &mut [f32],
    ) {
        let c = channels;
        for (&t, texel) in self.produce.iter().zip(produced.chunks_exact(c)) {
            data[t as usize * c..][..c].copy_from_slice(texel);
        }
        for &(t, n, at) in &self.copies {
            neighbours[n]
                .1
                .data
                .read(at as usize * c, &mut data[t as usize * c..][..c]);
        }
        for &(t, from) in &self.aliases {
            data.copy_within(from as usize * c..(from as usize + 1) * c, t as usize * c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pyramid::{Pyramid, Wrap};
    use crate::texels::{TexelPrecision, Texels};
    use crate::tile_id::TileId;

    /// A pointwise grid's texels: each holds its level index, i + 1000 j.
    fn expected(g: &TileGrid) -> Vec<f32> {
        (0..g.ny)
            .flat_map(|y| (0..g.nx).map(move |x| (g.i(x) + 1000 * g.j(y)) as f32))
            .collect()
    }

    fn tile(pyr: &Pyramid, level: u32, at: (u32, u32)) -> Neighbour {
        let g = TileGrid::of_tile(pyr, level, at, 1);
        let data = expected(&g).into_iter().chain([0.0; 3]).collect();
        let t = Tile {
            id: TileId {
                map: 0,
                level,
                tx: at.0,
                ty: at.1,
            },
            stride: g.nx,
            channels: 1,
            frame: 0,
            used: Default::default(),
            data: Texels::store(TexelPrecision::Float, data).0,
        };
        (g, Arc::new(t))
    }

    /// The plan's tile, its produced texels computed as the neighbours' were.
    fn filled(grid: &TileGrid, neighbours: &[Neighbour]) -> (SharePlan, Vec<f32>) {
        let plan = SharePlan::new(grid, neighbours);
        let produced: Vec<f32> = plan
            .produce
            .iter()
            .map(|&t| (grid.i(t % grid.nx) + 1000 * grid.j(t / grid.nx)) as f32)
            .collect();
        let mut data = vec![-1.0; grid.texels()];
        plan.fill(1, neighbours, &produced, &mut data);
        (plan, data)
    }

    #[test]
    fn every_texel_is_its_own_whichever_neighbours_are_resident() {
        let pyr = Pyramid::new(64, 64, 16, Wrap::Periodic, Wrap::Clamp).unwrap();
        let centre = TileGrid::of_tile(&pyr, 0, (3, 1), 1);
        let full = expected(&centre);
        let around = [(2, 1), (0, 1), (3, 0), (3, 2)].map(|at| tile(&pyr, 0, at));
        for mask in 0..16u32 {
            let ns: Vec<_> = (0..4)
                .filter(|k| mask & (1 << k) != 0)
                .map(|k| around[k].clone())
                .collect();
            let (plan, data) = filled(&centre, &ns);
            assert_eq!(data, full, "neighbours {mask:04b}");
            assert_eq!(plan.produce.len() + plan.shared(), centre.texels());
        }
        // All four resident: only the 15² interior is produced (the right neighbour is tile 0
        // across the periodic edge).
        let (plan, _) = filled(&centre, &around);
        assert_eq!(plan.produce.len(), 15 * 15);
    }

    #[test]
    fn a_clamped_edge_apron_repeats_the_last_row_without_producing_it() {
        let pyr = Pyramid::new(64, 32, 16, Wrap::Periodic, Wrap::Clamp).unwrap();
        let last = TileGrid::of_tile(&pyr, 0, (0, 1), 1);
        let (plan, data) = filled(&last, &[]);
        assert_eq!(plan.produce.len(), 17 * 16);
        assert_eq!(data, expected(&last));
        assert_eq!(data[16 * 17..], data[15 * 17..16 * 17]);
    }
}
