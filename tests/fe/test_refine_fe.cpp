// The refined meshes of RefinementForest with the FE core: a Laplace patch test. With the
// hanging-node constraints of Mesh::constraints eliminated (fe/hanging_constraints.hpp) and
// linear Dirichlet data on the box sides, the discrete solution is the linear function itself,
// at every node (free, hanging and boundary), in 2D and 3D. Without the constraints it is not.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "fe/assembly.hpp"
#include "fe/hanging_constraints.hpp"
#include "la/linear_solver.hpp"
#include "mesh/box.hpp"
#include "mesh/refine.hpp"

using namespace fracfsi;

namespace {

Mesh graded(int dim) {
  BoxSpec s;
  s.dim = dim;
  s.hi = {2, 1, 1};
  s.n = {4, 2, 2};
  RefinementForest f(make_box(s));
  for (int l = 0; l < (dim == 2 ? 4 : 2); ++l) {
    const Mesh m = f.mesh();
    const auto& b = m.cell_block();
    std::vector<char> flags(size_t(f.num_leaves()), 0);
    for (Index c = 0; c < b.size(); ++c) {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (Index a = 0; a < b.conn.cols(); ++a) x += m.points.row(b.conn(c, a)).transpose() / double(b.conn.cols());
      flags[size_t(c)] = (x - Eigen::Vector3d(0.7, 0.4, dim == 3 ? 0.45 : 0)).norm() < 0.5;
    }
    f.refine(flags);
    f.balance();
  }
  return f.mesh();
}

double u_exact(const Mesh& m, Index i) { return 1.0 + 2.0 * m.points(i, 0) - 3.0 * m.points(i, 1) + 0.5 * m.points(i, 2); }

// Solves -Laplace u = 0 with u = u_exact on the box sides; returns max |u - u_exact| over all nodes.
double patch_error(const Mesh& m, bool with_hanging) {
  SparseMatrix K = stiffness_matrix(m);
  Vector b = Vector::Zero(m.num_points());
  DofConstraints dc;
  if (with_hanging) dc.add_mesh_constraints(m, 1);
  for (const auto& [name, ids] : m.boundaries)
    for (Index id : ids) {
      const auto [blk, r] = m.locate_facet(id);
      for (Index a = 0; a < m.facets[size_t(blk)].conn.cols(); ++a) {
        const Index n = m.facets[size_t(blk)].conn(r, a);
        dc.add_line(n, {}, u_exact(m, n));  // hanging boundary nodes keep their constraint
      }
    }
  dc.close();
  dc.condense(K, b);
  Vector u = solve_linear(K, b, "umfpack");
  dc.distribute(u);
  double err = 0;
  for (Index i = 0; i < m.num_points(); ++i) err = std::max(err, std::abs(u(i) - u_exact(m, i)));
  return err;
}

}  // namespace

TEST(RefineFe, LaplacePatchTestWithHangingNodes) {
  for (int dim : {2, 3}) {
    const Mesh m = graded(dim);
    ASSERT_FALSE(m.constraints.empty());
    const double err = patch_error(m, true), err_raw = patch_error(m, false);
    std::cout << dim << "D: " << m.num_points() << " nodes, " << m.constraints.size() << " hanging; max error "
              << err << " with the constraints, " << err_raw << " without\n";
    EXPECT_LT(err, 1e-11) << dim << "D, " << m.num_points() << " nodes, " << m.constraints.size() << " hanging";
    // Control: ignoring the constraints leaves the hanging nodes uncoupled from the coarse side.
    EXPECT_GT(err_raw, 1e-6) << dim << "D";
  }
}
