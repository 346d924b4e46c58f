// Local transfer matrix B_loc(k, i) = sum_q w_q phi^W_k(x_q) phi^V_i(x_q) over the simplices of one
// cell-cell intersection, for two *affine* P1/Q1 cells (simplices, parallelograms,
// parallelepipeds). Their reference coordinates are affine in x, so each simplex's vertices are
// mapped once and the quadrature points are their barycentric combinations: no per-point inverse
// map, shape values inline (fixed sizes per cell-type pair).
#pragma once

#include <cstddef>

#include "fe/lagrange.hpp"
#include "geom/polygon.hpp"
#include "geom/polyhedron.hpp"
#include "geom/simplex_quadrature.hpp"
#include "transfer/cell_evaluator.hpp"

namespace fracfsi {

// acc (kMaxCellNodes x kMaxCellNodes, row k = W node, column i = V node) is added to, not cleared.
// w, v: affine evaluators (CellEvaluator::affine()); rule: the simplex rule (tet_rule or
// triangle_rule). Tet weights carry Tet::w's sign (as geom::append_quadrature).
void affine_local_matrix(const CellEvaluator& w, const CellEvaluator& v, const geom::Tet* s, std::size_t n,
                         const geom::SimplexRule& rule, double acc[kMaxCellNodes][kMaxCellNodes]);
void affine_local_matrix(const CellEvaluator& w, const CellEvaluator& v, const geom::Triangle2* s, std::size_t n,
                         const geom::SimplexRule& rule, double acc[kMaxCellNodes][kMaxCellNodes]);

}  // namespace fracfsi
