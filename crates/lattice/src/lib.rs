//! Triangular-grid math (grid `T[q, θ]` with side r, nearest vertex `C[q, θ](p)`, integer
//! vertex indices, neighbours, frame transforms) and the topological map as a join
//! semilattice. Pure math: no I/O, no randomness, no robots.
