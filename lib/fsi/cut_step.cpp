// The cut mode's pieces of a coupled step (docs/fsi.md "Cut mode"): the BDF2 history of fluid nodes
// that the moving solid uncovers, and the fluid's mass balance over the step.
#include <algorithm>
#include <cmath>
#include <limits>

#include "fluid/cut_dofs.hpp"
#include "fluid/cut_force.hpp"
#include "fsi/staggered_solver.hpp"
#include "transfer/refine_indicator.hpp"

namespace fracfsi {

// The cut is a discontinuous function of the solid's position where a solid face crosses a fluid
// grid plane: on the one side the cells the face leaves fluid slivers in are active, with their
// ghost-penalty faces; on the other they are Solid and the cells next to them carry the wall on their
// face, with theirs. The wall terms are continuous there (a sliver's are its root cell's,
// cut_force.hpp), the ghost penalty is not: the nodal force jumps by 6.4e-3 relative on
// test_coupled_cut_stiffness' plate (5e-5 without ghost penalty), and the coupling iteration has no
// fixed point where a face's displacement changes sign (a 2-cycle). The deformed solid's coordinates
// within kSnap h_min of a coordinate of the fluid nodes (per axis) are therefore set to it: the
// geometry moves by <= kSnap h_min (below the discretisation error), and a face near a grid plane
// stays on it. The jump then sits at the band's edge; 3e-3 measured (docs/fsi.md "Cut mode": the
// plate converges for E = 7e2 ... 1e14; 1e-3 and 5e-3 each leave one E of 1e3, 5e2 in a 2-cycle).
constexpr double kSnap = 3e-3;

Mesh StaggeredSolver::cut_solid(const Eigen::MatrixXd& u, const Mesh& fluid) const {
  Mesh m = state_.solid;
  const int d = m.dim;
  m.points.leftCols(d) += u;
  const double hmin = shortest_cell_edge(fluid);
  if (!std::isfinite(hmin)) return m;
  const double tol = kSnap * hmin;
  for (int k = 0; k < d; ++k) {
    std::vector<double> grid(fluid.points.col(k).data(), fluid.points.col(k).data() + fluid.num_points());
    std::sort(grid.begin(), grid.end());
    grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
    for (Index i = 0; i < m.num_points(); ++i) {
      double& x = m.points(i, k);
      const auto it = std::lower_bound(grid.begin(), grid.end(), x);
      double best = x, dist = tol;
      if (it != grid.end() && std::abs(*it - x) <= dist) best = *it, dist = std::abs(*it - x);
      if (it != grid.begin() && std::abs(*(it - 1) - x) <= dist) best = *(it - 1);
      x = best;
    }
  }
  return m;
}

// A node active now but not at the step start was inside the solid at t_n: its history v_n = v_{n-1}
// is the solid's velocity there, taken at the nearest wall point of the current cut (among the wall
// points of the node's cells; all wall points if they have none). Returns the number of such nodes.
Index StaggeredSolver::fill_new_fluid_history(const FluidSolver& s, const Eigen::MatrixXd& solid_velocity,
                                              Eigen::MatrixXd& v, Eigen::MatrixXd& v_old) const {
  const Mesh& m = s.mesh();
  const CutCells& cc = *s.cut_cells();
  const std::vector<char> active = cut_dofs(m, cc.state, {}).active;
  if (active_start_.size() != active.size()) return 0;
  std::vector<Index> fresh;
  for (size_t k = 0; k < active.size(); ++k)
    if (active[k] && !active_start_[k]) fresh.push_back(Index(k));
  if (fresh.empty()) return 0;
  const Eigen::MatrixXd g = cut_wall_velocity(cc, deformed_, solid_velocity);
  std::vector<std::vector<Index>> cells_of(size_t(m.num_points()));
  for (Index cell = 0; cell < m.num_cells(); ++cell) {
    const auto [blk, row] = m.locate_cell(cell);
    const Connectivity& conn = m.cells[size_t(blk)].conn;
    for (Index a = 0; a < conn.cols(); ++a) cells_of[size_t(conn(row, a))].push_back(cell);
  }
  const int d = m.dim;
  for (Index k : fresh) {
    const Eigen::Vector3d x = m.points.row(k).transpose();
    Index best = -1;
    double dmin = std::numeric_limits<double>::infinity();
    auto visit = [&](Index q0, Index q1) {
      for (Index q = q0; q < q1; ++q) {
        const double dq = (cc.wall[size_t(q)].x - x).squaredNorm();
        if (dq < dmin) dmin = dq, best = q;
      }
    };
    for (Index cell : cells_of[size_t(k)]) visit(cc.wall_offset[size_t(cell)], cc.wall_offset[size_t(cell) + 1]);
    if (best < 0) visit(0, Index(cc.wall.size()));
    if (best < 0) continue;  // no wall at all: keep the stored (zero) history
    v.row(k) = g.row(best).head(d);
    v_old.row(k) = g.row(best).head(d);
  }
  return Index(fresh.size());
}

void StaggeredSolver::measure_cut_mass(const FluidSolver& s) {
  cut_mass_ = CutMassBalance{};
  if (!(prm_.time_step > 0)) return;
  const CutCells& cc = *s.cut_cells();
  for (const auto& [name, facets] : s.mesh().boundaries) cut_mass_.outflow += s.boundary_flow_rate(name);
  cut_mass_.volume_rate = (cc.fluid_volume - fluid_volume_start_) / prm_.time_step;
  const Eigen::MatrixXd g = cut_wall_velocity(cc, deformed_, (state_.displacement - u_start_) / prm_.time_step);
  for (size_t q = 0; q < cc.wall.size(); ++q)
    cut_mass_.wall_flux -= cc.wall[q].w * g.row(Index(q)).dot(cc.wall[q].normal);
  if (state_start_.size() == cc.state.size())
    for (size_t c = 0; c < cc.state.size(); ++c) cut_mass_.changed_cells += cc.state[c] != state_start_[c];
}

}  // namespace fracfsi
