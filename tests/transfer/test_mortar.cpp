// Acceptance of the surface (mortar) transfer: exact gap between parallel planar faces at a
// known distance and exact normals of tilted faces, on non-matching meshes; T_C reproduces
// constants on fully projected nodes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <iostream>

#include "mesh/box.hpp"
#include "transfer/mortar.hpp"

using namespace fracfsi;

namespace {

Mesh block(int dim, bool simplex, std::array<int, 3> n, std::array<double, 3> lo, std::array<double, 3> hi) {
  BoxSpec s;
  s.dim = dim, s.simplex = simplex, s.lo = lo, s.hi = hi, s.n = n;
  return make_box(s);
}

void rotate(Mesh& m, const Eigen::Matrix3d& R) {
  for (Index i = 0; i < m.num_points(); ++i) m.points.row(i) = (R * m.points.row(i).transpose()).transpose();
}

}  // namespace

TEST(Mortar, ExactGapAndNormalParallelFacesNonMatching) {
  for (int dim : {2, 3})
    for (bool simplex : {true, false})
      for (double angle : {0.0, 0.4}) {
        const double gap = 0.0123;
        // lower block: top face at y = 1; upper block: bottom face at y = 1 + gap; non-matching
        Mesh lower = block(dim, simplex, {5, 3, 4}, {0, 0, 0}, {1, 1, 1});
        Mesh upper = block(dim, simplex, {7, 2, 3}, {0.1, 1 + gap, 0.1}, {0.9, 2, 0.9});
        Eigen::Matrix3d R = Eigen::AngleAxisd(angle, dim == 2 ? Eigen::Vector3d::UnitZ()
                                                              : Eigen::Vector3d(1, 0, 1).normalized()).toRotationMatrix();
        rotate(lower, R);
        rotate(upper, R);
        MortarOptions o;
        o.mortar_boundary = "top";        // of the lower block
        o.nonmortar_boundary = "bottom";  // of the upper block
        const MortarOperator op = assemble_mortar(lower, upper, o);
        const Eigen::Vector3d n_exact = R * Eigen::Vector3d(0, -1, 0);  // outward normal of the upper block's bottom
        double gerr = 0, nerr = 0, terr = 0;
        const Eigen::VectorXd one = op.T * Eigen::VectorXd::Ones(Index(op.mortar_nodes.size()));
        for (size_t k = 0; k < op.nonmortar_nodes.size(); ++k) {
          ASSERT_TRUE(op.projected[k]);
          gerr = std::max(gerr, std::abs(op.gap(Index(k)) - gap));
          nerr = std::max(nerr, (op.normals.row(Index(k)).transpose() - n_exact).norm());
          terr = std::max(terr, std::abs(one(Index(k)) - 1.0));
        }
        std::cout << dim << "D " << (simplex ? "simplex" : "quad") << " angle " << angle << ": gap error " << gerr
                  << ", normal error " << nerr << ", |T_C 1 - 1| " << terr << "\n";
        EXPECT_LT(gerr, 1e-12 * gap + 1e-15);
        EXPECT_LT(nerr, 1e-12);
        EXPECT_LT(terr, 1e-12);
        // the total mortar area is the non-mortar face's
        EXPECT_NEAR(op.stats.overlap_measure, std::pow(0.8, dim - 1), 1e-12);
      }
}

TEST(Mortar, PenetrationGivesNegativeGap) {
  Mesh lower = block(2, true, {4, 2, 1}, {0, 0, 0}, {1, 1, 1});
  Mesh upper = block(2, true, {5, 2, 1}, {0, 0.99, 0}, {1, 2, 1});
  const MortarOperator op = assemble_mortar(lower, upper, {"top", "bottom", -1, -1});
  for (Index k = 0; k < op.gap.size(); ++k) EXPECT_NEAR(op.gap(k), -0.01, 1e-12);
}

TEST(Mortar, UnknownBoundaryIsInputError) {
  Mesh a = block(2, true, {2, 2, 1}, {0, 0, 0}, {1, 1, 1});
  EXPECT_THROW(assemble_mortar(a, a, {"nope", "bottom", -1, -1}), std::runtime_error);
}
