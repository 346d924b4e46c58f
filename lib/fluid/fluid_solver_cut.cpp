// FluidSolver under the cut coupling (docs/fluid.md "Cut cells"): setup of the active unknowns, the
// pattern with the ghost-penalty faces, the wall and face terms of the residual and Jacobian, the
// per-region force. The volume terms are ns_element's on the fluid part (fluid_solver.cpp).
#include <algorithm>
#include <cmath>
#include <set>

#include "base/error.hpp"
#include "base/format.hpp"
#include "fe/assembly.hpp"
#include "fe/dirichlet.hpp"
#include "fe/geometry.hpp"
#include "fluid/cut_boundary.hpp"
#include "fluid/cut_force.hpp"
#include "fluid/cut_quadrature.hpp"
#include "fluid/diagnostics.hpp"
#include "fluid/fluid_solver.hpp"
#include "fluid/ghost_penalty.hpp"
#include "fluid/nitsche.hpp"

namespace fracfsi {

namespace {

// Wall points on a face of their cell whose normal (into the fluid) leaves the cell through that face
// border no fluid of the cell: the end faces of a solid that reaches the fluid mesh's boundary
// (the inlet of a slot between rock slabs). Removed; returns their number.
Index drop_outward_wall_points(const Mesh& mesh, CutCells& cc) {
  const double tol = 1e-9;
  size_t kept = 0;  // the kept points move forward in cc.wall (no second copy)
  std::vector<Index> offset(cc.wall_offset.size(), 0);
  Index dropped = 0;
  for (Index cell = 0; cell < mesh.num_cells(); ++cell) {
    const Index w0 = cc.wall_offset[size_t(cell)], w1 = cc.wall_offset[size_t(cell) + 1];
    if (w1 > w0) {
      const auto [blk, row] = mesh.locate_cell(cell);
      const CellBlock& b = mesh.cells[size_t(blk)];
      const NodeCoords X = cell_coordinates(mesh, b, row);
      const Jacobian Jinv = jacobian_inverse(jacobian(b.type, X, reference_centroid(b.type)));
      for (Index q = w0; q < w1; ++q) {
        const WallPoint& wp = cc.wall[size_t(q)];
        const Eigen::VectorXd dxi = Jinv * wp.normal.head(mesh.dim);  // d xi / ds along the normal
        bool out = false;
        for (int k = 0; k < mesh.dim; ++k)
          out = out || (wp.ref[k] < tol && dxi[k] < -tol) || (wp.ref[k] > 1 - tol && dxi[k] > tol);
        if (out) ++dropped;
        else cc.wall[kept++] = wp;
      }
    }
    offset[size_t(cell) + 1] = Index(kept);
  }
  cc.wall.resize(kept);
  cc.wall_offset = std::move(offset);
  return dropped;
}

NitscheSettings nitsche_settings(const FluidParameters& prm, const CouplingParameters& cp, bool picard, double dt) {
  NitscheSettings s;
  s.rho = prm.density, s.mu = prm.viscosity, s.stokes = prm.stokes, s.picard = picard, s.dt = dt;
  s.gamma = cp.nitsche_penalty;
  return s;
}

}  // namespace

void FluidSolver::setup_cut() {
  if (coupling_prm_.kind != CouplingKind::Cut)
    throw InputError("cut cells given but --coupling is " + std::string(coupling_kind_name(coupling_prm_.kind)));
  if (distributed_) throw InputError("--coupling cut runs on one rank (not with --linear-solver petsc, nor fieldsplit under mpirun)");
  coupling_prm_.check();
  CutCells& cc = cut_->cells;
  const Index nc = mesh_.num_cells();
  if (Index(cc.state.size()) != nc || Index(cc.volume_offset.size()) != nc + 1 || Index(cc.wall_offset.size()) != nc + 1)
    throw InputError("cut cells: " + std::to_string(cc.state.size()) + " cell states for a fluid mesh of " +
                     std::to_string(nc) + " cells (computed for another mesh?)");
  const Index dropped = drop_outward_wall_points(mesh_, cc);
  // Exact sizes: the quadrature is kept for every assembly (its growth left up to half unused).
  cc.volume.shrink_to_fit(), cc.wall.shrink_to_fit(), cc.ghost_faces.shrink_to_fit();
  for (const CellBlock& b : mesh_.cells)
    if (b.type != CellType::Quadrilateral && b.type != CellType::Hexahedron)
      throw InputError("--coupling cut needs a quadrilateral / hexahedral fluid mesh");
  // Seeds of the cut-off test: the nodes of every boundary that is not a wall (inlets, outlets,
  // do-nothing boundaries).
  std::set<std::string> walls(bc_.no_slip.begin(), bc_.no_slip.end());
  walls.insert(bc_.free_slip.begin(), bc_.free_slip.end());
  std::vector<Index> seeds;
  for (const auto& [name, facets] : mesh_.boundaries)
    if (!walls.count(name))
      for (Index p : boundary_nodes(mesh_, name)) seeds.push_back(p);
  cut_dofs_ = fracfsi::cut_dofs(mesh_, cc.state, seeds);
  // The unknowns: the nodes with some (cut_dofs.hpp), compact; Solid cells leave the element sets.
  node_index_ = cut_dofs_.index;
  ndofs_ = cut_dofs_.num_unknown_nodes * components();
  for (ElementSet& set : local_sets_) {
    const Index offset = block_offset(mesh_, set.block);
    std::vector<Index> rows;
    for (Index r : set.rows)
      if (cc.state[size_t(offset + r)] != CutState::Solid) rows.push_back(r);
    set.rows = std::move(rows);
  }

  // Solid velocity at the wall points.
  wall_velocity_ = Eigen::MatrixXd::Zero(Index(cc.wall.size()), 3);
  const Mesh* solid = cut_->solid;
  const Eigen::MatrixXd& us = cut_->solid_velocity;
  if (solid && us.size()) {
    if (us.rows() != solid->num_points() || us.cols() < dim_) throw InputError("solid velocity has the wrong shape");
    for (size_t q = 0; q < cc.wall.size(); ++q) {
      const WallPoint& wp = cc.wall[q];
      if (wp.solid_cell < 0) continue;
      const auto [blk, row] = solid->locate_cell(wp.solid_cell);
      const Connectivity& conn = solid->cells[size_t(blk)].conn;
      for (Index a = 0; a < conn.cols(); ++a)
        wall_velocity_.row(Index(q)).head(dim_) += wp.bary[a] * us.row(conn(row, a)).head(dim_);
    }
  }

  Index n[3] = {0, 0, 0};
  double fmin = 1;
  for (size_t k = 0; k < cc.state.size(); ++k) {
    ++n[int(cc.state[k])];
    if (cc.state[k] == CutState::Cut) fmin = std::min(fmin, cc.fluid_fraction[k]);
  }
  auto fmt = [](double v) { return format_number(v); };
  decide("fsi coupling",
         "cut cells (docs/fluid.md \"Cut cells\"): " + std::to_string(n[0]) + " fluid, " + std::to_string(n[1]) +
             " cut, " + std::to_string(n[2]) + " solid cells; smallest fluid fraction of a cut cell " +
             (n[1] ? fmt(fmin) : std::string("-")) + "; " + std::to_string(cc.wall.size()) + " wall points, " +
             std::to_string(cc.ghost_faces.size()) + " ghost-penalty faces");
  decide("cut wall", "Nitsche, symmetric (adjoint consistent), gamma_N = " + fmt(coupling_prm_.nitsche_penalty) +
                         " of gamma_N mu / h (--nitsche-penalty)" + (prm_.stokes ? "" : ", with the inflow term") +
                         (dropped ? "; " + std::to_string(dropped) +
                                        " wall points on cell faces facing away from the fluid (solid ends on the "
                                        "mesh boundary) dropped"
                                  : std::string()));
  decide("ghost penalty", "gradient jumps on the faces of cut cells: gamma_u = " +
                              fmt(coupling_prm_.ghost_penalty_velocity) + ", gamma_p = " +
                              fmt(coupling_prm_.ghost_penalty_pressure) + " (--ghost-penalty)");
  decide("inactive unknowns", std::to_string(mesh_.num_points() - cut_dofs_.num_active) + " of " +
                                  std::to_string(mesh_.num_points()) +
                                  " fluid nodes lie in Solid cells only: no unknowns, no matrix rows (the system has " +
                                  std::to_string(ndofs_) + " unknowns on " + std::to_string(cut_dofs_.num_unknown_nodes) +
                                  " nodes; Solid cells are not assembled)");
  if (cut_dofs_.num_isolated)
    decide("cut-off fluid", std::to_string(cut_dofs_.isolated_regions) + " fluid region(s) of " +
                                std::to_string(cut_dofs_.num_isolated) +
                                " nodes reach no inlet or outlet: v = 0, p = 0 there, no unknowns");
}

// Pattern over the unknowns: the active cells plus the two cells of every ghost face, in the compact
// node numbering; a node without unknowns (isolated, or a hanging node whose masters have none)
// stands in for the first node of its row that has some (no new entry), a row without any is left out.
// Built per assembly: kept, it would be a third copy of the matrix next to the Jacobian and the
// condensed one (the largest item of a cut solve's memory, docs/fluid.md "Cut cells").
SparseMatrix FluidSolver::cut_pattern() const {
  const CutCells& cc = cut_->cells;
  const int nn = nodes_per_cell(mesh_.cells[0].type);
  CellBlock rows;
  rows.type = mesh_.cells[0].type;
  Index n_rows = Index(cc.ghost_faces.size());
  for (const ElementSet& set : local_sets_) n_rows += Index(set.rows.size());
  rows.conn.resize(n_rows, 2 * nn);
  Index used = 0;
  auto add_row = [&](const std::vector<Index>& nodes) {
    Index first = -1;
    for (Index p : nodes)
      if (node_index_[size_t(p)] >= 0) {
        first = node_index_[size_t(p)];
        break;
      }
    if (first < 0) return;
    for (size_t a = 0; a < 2 * size_t(nn); ++a) {
      const Index k = a < nodes.size() ? node_index_[size_t(nodes[a])] : -1;
      rows.conn(used, Index(a)) = k >= 0 ? k : first;
    }
    ++used;
  };
  std::vector<Index> nodes;
  for (const ElementSet& set : local_sets_)
    for (Index r : set.rows) {
      nodes.clear();
      for (Index a = 0; a < set.block->conn.cols(); ++a) nodes.push_back(set.block->conn(r, a));
      add_row(nodes);
    }
  for (const GhostFace& f : cc.ghost_faces) {
    nodes.clear();
    for (int s = 0; s < 2; ++s) {
      const auto [blk, row] = mesh_.locate_cell(f.cell[s]);
      for (int a = 0; a < nn; ++a) nodes.push_back(mesh_.cells[size_t(blk)].conn(row, a));
    }
    add_row(nodes);
  }
  rows.conn.conservativeResize(used, 2 * nn);
  ElementSet all;
  all.block = &rows;
  for (Index r = 0; r < used; ++r) all.rows.push_back(r);
  return sparsity_pattern(cut_dofs_.num_unknown_nodes, components(), {all});

}

NsElementState FluidSolver::cell_state(const CellBlock& b, Index row, const Vector& x) const {
  const int d = dim_, nn = int(b.conn.cols());
  NsElementState st;
  st.v.resize(nn, d);
  st.p.resize(nn);
  for (int a = 0; a < nn; ++a) {
    for (int i = 0; i < d; ++i) st.v(a, i) = value(x, b.conn(row, a), i);
    st.p[a] = value(x, b.conn(row, a), d);
  }
  return st;
}

void FluidSolver::assemble_cut_terms(const Vector& x, bool matrix, bool picard, SparseMatrix* J, Vector& R) const {
  const CutCells& cc = cut_->cells;
  const NitscheSettings ns = nitsche_settings(prm_, coupling_prm_, picard, dt_);
  Eigen::VectorXd Fe;
  Eigen::MatrixXd Ke;
  std::vector<Index> dofs, dofs1;
  // Nitsche on the wall of every active cell that carries wall points.
  for_each_cut_wall_cell(mesh_, cc, [&](const WallCell& wc) {
    const NsElementState st = cell_state(*wc.block, wc.row, x);
    const NsElementState fst = wc.split() ? cell_state(*wc.flux_block, wc.flux_row, x) : NsElementState{};
    nitsche_wall(*wc.ev, wc.split() ? wc.flux_ev : nullptr, &cc.wall[size_t(wc.w0)],
                 wall_velocity_.middleRows(wc.w0, wc.w1 - wc.w0), ns, st, wc.split() ? &fst : nullptr, Fe,
                 matrix ? &Ke : nullptr);
    cell_dofs(*wc.block, wc.row, dofs);
    if (wc.split()) {  // the flux cell's dofs after the cell's (nitsche.hpp)
      cell_dofs(*wc.flux_block, wc.flux_row, dofs1);
      dofs.insert(dofs.end(), dofs1.begin(), dofs1.end());
    }
    add_vector(R, dofs, Fe);
    if (matrix) add_matrix(*J, dofs, Ke);
  });
  // Ghost penalty on the faces of cut cells.
  GhostPenaltySettings gs;
  gs.rho = prm_.density, gs.mu = prm_.viscosity, gs.stokes = prm_.stokes, gs.dt = dt_;
  gs.gamma_u = coupling_prm_.ghost_penalty_velocity, gs.gamma_p = coupling_prm_.ghost_penalty_pressure;
  if (gs.gamma_u == 0 && gs.gamma_p == 0) return;
  for (const GhostFace& f : cc.ghost_faces) {
    const auto [b0, r0] = mesh_.locate_cell(f.cell[0]);
    const auto [b1, r1] = mesh_.locate_cell(f.cell[1]);
    const CellBlock &B0 = mesh_.cells[size_t(b0)], &B1 = mesh_.cells[size_t(b1)];
    cell_dofs(B0, r0, dofs);
    cell_dofs(B1, r1, dofs1);
    dofs.insert(dofs.end(), dofs1.begin(), dofs1.end());
    Eigen::VectorXd xl(Index(dofs.size()));
    for (size_t k = 0; k < dofs.size(); ++k) xl[Index(k)] = dofs[k] < 0 ? 0.0 : x[dofs[k]];
    ghost_penalty_face(f, B0.type, cell_coordinates(mesh_, B0, r0), cell_coordinates(mesh_, B1, r1), xl, gs, Fe,
                       matrix ? &Ke : nullptr);
    add_vector(R, dofs, Fe);
    if (matrix) add_matrix(*J, dofs, Ke);
  }
}

std::map<std::string, Eigen::Vector3d> FluidSolver::cut_region_forces() const {
  const CutCells& cc = cut_->cells;
  const NitscheSettings ns = nitsche_settings(prm_, coupling_prm_, false, dt_);
  std::map<std::string, Eigen::Vector3d> F;
  for (const std::string& name : cc.region_names) F[name].setZero();
  for_each_cut_wall_cell(mesh_, cc, [&](const WallCell& wc) {
    const NsElementState fst = wc.split() ? cell_state(*wc.flux_block, wc.flux_row, x_) : NsElementState{};
    const Eigen::MatrixXd t = wall_cell_traction(wc, cc, wall_velocity_, ns, cell_state(*wc.block, wc.row, x_), &fst);
    for (Index q = 0; q < wc.w1 - wc.w0; ++q) {
      const WallPoint& wp = cc.wall[size_t(wc.w0 + q)];
      const std::string name = wp.region >= 0 && size_t(wp.region) < cc.region_names.size()
                                   ? cc.region_names[size_t(wp.region)]
                                   : std::string("solid");
      auto it = F.try_emplace(name, Eigen::Vector3d::Zero()).first;
      it->second += wp.w * t.row(q).transpose();
    }
  });
  return F;
}

SparseMatrix FluidSolver::unknowns_block(SparseMatrix nodal) const {
  if (!cut_) return nodal;
  // Pairs of nodes that share only Solid cells are not in the pattern (nor in the Jacobian the
  // fieldsplit's S_p is built on): left out.
  const int C = components(), d = dim_;
  const SparseMatrix pattern = cut_pattern();
  auto in_pattern = [&](Index r, Index c) {
    const int* begin = pattern.innerIndexPtr() + pattern.outerIndexPtr()[c * C + d];
    const int* end = pattern.innerIndexPtr() + pattern.outerIndexPtr()[c * C + d + 1];
    return std::binary_search(begin, end, int(r * C + d));
  };
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < nodal.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(nodal, j); it; ++it) {
      const Index r = node_index_[size_t(it.row())], c = node_index_[size_t(j)];
      if (r >= 0 && c >= 0 && in_pattern(r, c)) t.emplace_back(int(r), int(c), it.value());
    }
  SparseMatrix M(cut_dofs_.num_unknown_nodes, cut_dofs_.num_unknown_nodes);
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

double FluidSolver::boundary_flow_rate(const std::string& name) const {
  if (cut_) return cut_boundary_flow_rate(mesh_, cut_->cells, velocity(), name);
  return fracfsi::boundary_flow_rate(mesh_, velocity(), name, orientation_);
}

Eigen::Vector3d FluidSolver::fluid_velocity_integral() const {
  if (cut_) return fracfsi::fluid_velocity_integral(mesh_, cut_->cells, velocity(), prm_.quadrature_order);
  CutCells all;
  all.state.assign(size_t(mesh_.num_cells()), CutState::Fluid);
  return fracfsi::fluid_velocity_integral(mesh_, all, velocity(), prm_.quadrature_order);
}

}  // namespace fracfsi
