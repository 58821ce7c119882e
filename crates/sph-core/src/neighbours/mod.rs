//! Neighbour search: a cell-linked list built by counting sort, and neighbour lists in CSR form, each index
//! coded as its difference from the one before it (16 bits for nearly all of them: see [`NeighbourList`]).
//!
//! Cells are cubes of edge `SUPPORT · h_max / 2` (h_max for the cubic spline; larger for sparse clouds), so
//! every neighbour of a particle lies in the 5^D cells around its own. Particles j are neighbours of i when
//! `|xᵢ − xⱼ| < SUPPORT · hᵢⱼ` with `hᵢⱼ = (hᵢ + hⱼ)/2`, a symmetric relation, so pair forces can be made
//! antisymmetric and momentum is conserved. The lists are rebuilt each step in parallel over blocks of
//! particles; the order inside a list is the cell order, which does not depend on
//! the number of threads. There is no fixed neighbour limit: the arrays grow as needed and are reused.
//! Each block of 512 query particles writes into its own reused buffer; the buffers are joined in order.
//!
//! With a skin ([`CellList::set_skin`]) a build makes Verlet lists of the pairs within the range plus the
//! skin, and [`CellList::refine`] marks in them the exact lists of the current positions with one distance
//! test per listed pair, at every step until the particles have moved too far for the skin. The exact lists
//! are a bit per Verlet candidate, not a second copy of the indices (BENCH.md's log measures the two). A
//! pass reads them as
//! [`Exact`] rows, the marked candidates in the Verlet lists' order. A pass that is the only one to read the
//! lists can instead apply the same test ([`Within`]) to each candidate as it reads it: the same pairs in
//! the same order, without even the bits.
//!
//! The candidates of a row of 5 cells along the first axis are one contiguous range of the cell order. Their
//! positions and smoothing lengths are read through that order, with no copy of them kept in it: the solver
//! renumbers its particles in cell order before a rebuild (every NCBS steps), so these reads are close to
//! contiguous. The distance test writes every candidate and advances the write position only for a
//! neighbour, so it has no data-dependent branch. The same numbering makes consecutive entries of a row
//! close in index, which is what lets the lists store most of them in 16 bits; a row is decoded a piece
//! at a time into a small stack buffer ([`RowBuf`]) that the pass then loops over.

mod cells;
mod coded;
mod exact;
mod oracle;
#[cfg(test)]
mod tests;

pub use cells::CellList;
pub use coded::{Cursor, NeighbourList, RowBuf, Rows, ROW_BUF};
pub use exact::{Exact, Within};
pub use oracle::{brute_force, brute_force_with_skin};
