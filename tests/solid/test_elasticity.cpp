// Linear elasticity of solid/: patch tests (affine displacements are exact for P1), plane-strain
// compression against the closed form, two materials in series, von Mises of a known stress.
#include <gtest/gtest.h>

#include <cmath>

#include "contact_test_util.hpp"
#include "fe/dirichlet.hpp"
#include "la/linear_solver.hpp"
#include "solid/contact_problem.hpp"
#include "solid/elasticity.hpp"

using namespace fracfsi;
using namespace fracfsi::solid;

namespace {

Mesh box(int dim, int n) {
  BoxSpec s;
  s.dim = dim;
  s.simplex = true;
  s.n = {n, n, n};
  return make_box(s);
}

// Solve K u = f with u = g on the given dofs.
Vector solve(const SparseMatrix& K, const Vector& f, const DirichletBC& bc) {
  SparseMatrix A = K;
  Vector b = f;
  apply_dirichlet(A, b, bc);
  return solve_linear(A, b, "cholmod");
}

}  // namespace

TEST(Elasticity, AffinePatchIsExact) {
  for (int dim : {2, 3}) {
    Mesh m = box(dim, 4);
    for (Index p = 0; p < m.num_points(); ++p)  // distort the interior
      for (int k = 0; k < dim; ++k) {
        const double x = m.points(p, k);
        if (x > 1e-12 && x < 1 - 1e-12) m.points(p, k) += 0.05 * std::sin(7.0 * p + k);
      }
    MaterialMap mat(m, Material{2e10, 0.25});
    const SparseMatrix K = assemble_stiffness(m, mat);
    Eigen::Matrix3d G;
    G << 1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, 0, 3e-4, 1e-3;
    auto exact = [&](Index p) { return Eigen::Vector3d(G * m.points.row(p).transpose()); };
    DirichletBC bc;
    for (Index p : boundary_nodes(m, std::vector<std::string>{"left", "right", "bottom", "top"}))
      for (int c = 0; c < dim; ++c) bc.set(p * dim + c, exact(p)[c]);
    if (dim == 3)
      for (Index p : boundary_nodes(m, std::vector<std::string>{"front", "back"}))
        for (int c = 0; c < dim; ++c) bc.set(p * dim + c, exact(p)[c]);
    const Vector u = solve(K, Vector::Zero(K.rows()), bc);
    double err = 0;
    for (Index p = 0; p < m.num_points(); ++p)
      for (int c = 0; c < dim; ++c) err = std::max(err, std::abs(u[p * dim + c] - exact(p)[c]));
    EXPECT_LT(err, 1e-14) << dim << "D";
    // the stress is Hooke's of the constant strain in every cell
    const Eigen::MatrixXd S = cell_stress(m, mat, u);
    Eigen::Matrix3d Gd = G;
    if (dim == 2) Gd.row(2).setZero(), Gd.col(2).setZero();
    const Eigen::Matrix3d eps = 0.5 * (Gd + Gd.transpose());
    const Material& mm = mat[0];
    const Eigen::Matrix3d sig = mm.lambda() * eps.trace() * Eigen::Matrix3d::Identity() + 2 * mm.mu() * eps;
    for (Index c = 0; c < m.num_cells(); ++c) {
      EXPECT_NEAR(S(c, 0), sig(0, 0), 1e-6 * sig.norm());
      EXPECT_NEAR(S(c, 2), sig(2, 2), 1e-6 * sig.norm());
      EXPECT_NEAR(S(c, 5), sig(0, 1), 1e-6 * sig.norm());
    }
  }
}

TEST(Elasticity, PlaneStrainCompressionClosedForm) {
  // free lateral expansion: sigma_yy = E eps / (1 - nu^2) in plane strain, E eps in 3D uniaxial stress
  for (int dim : {2, 3}) {
    const Mesh m = box(dim, 3);
    const double E = 1e10, nu = 0.33, delta = 1e-4;
    MaterialMap mat(m, Material{E, nu});
    LoadCase loads;
    loads.displace.push_back(parse_displacement("displace", dim == 2 ? "bottom=free,0" : "bottom=free,0,free", dim));
    loads.displace.push_back(parse_displacement("displace", dim == 2 ? "left=0,free" : "left=0,free,free", dim));
    loads.displace.push_back(parse_displacement("displace", dim == 2 ? "top=free,-1e-4" : "top=free,-1e-4,free", dim));
    if (dim == 3) loads.displace.push_back(parse_displacement("displace", "front=free,free,0", dim));
    ContactProblem pb(m);
    pb.setup(mat, loads, {}, {});
    pb.assemble();
    pb.solve(NewtonOptions{});
    const double p = dim == 2 ? E * delta / (1 - nu * nu) : E * delta;
    const auto& r = pb.reactions();
    ASSERT_EQ(r.size(), dim == 2 ? 3u : 4u);
    EXPECT_NEAR(r[2].force[1], -p * 1.0, 1e-9 * p) << "top reaction, " << dim << "D";   // face area 1
    EXPECT_NEAR(r[0].force[1], p * 1.0, 1e-9 * p) << "bottom reaction, " << dim << "D";
    const Eigen::VectorXd vm = pb.von_mises_stress();
    const double vm_exact = dim == 2 ? p * std::sqrt(1 - nu + nu * nu) : p;  // (sxx, syy, szz) = (0, -p, -nu p) in 2D
    EXPECT_NEAR(vm.maxCoeff(), vm_exact, 1e-8 * p);
    EXPECT_NEAR(vm.minCoeff(), vm_exact, 1e-8 * p);
    std::printf("plane-strain compression %dD: reaction %.10g, closed form %.10g\n", dim, -r[2].force[1], p);
  }
}

TEST(Elasticity, TwoMaterialsInSeries) {
  // two glued bodies? No: two bodies of a conforming box split by region, one mesh, E1 and E2.
  Mesh m = box(2, 4);
  std::vector<Index> lower, upper;
  Index cell = 0;
  for (const CellBlock& b : m.cells)
    for (Index r = 0; r < b.size(); ++r, ++cell) {
      double y = 0;
      for (Index a = 0; a < b.conn.cols(); ++a) y += m.points(b.conn(r, a), 1) / double(b.conn.cols());
      (y < 0.5 ? lower : upper).push_back(cell);
    }
  m.regions["lower"] = lower;
  m.regions["upper"] = upper;
  MaterialMap mat(m, Material{1e10, 0.0});
  mat.set_young(m, "upper", 1e16, "test");  // stiffness ratio 1e6
  LoadCase loads;
  loads.displace = {parse_displacement("d", "bottom=free,0", 2), parse_displacement("d", "left=0,free", 2),
                    parse_displacement("d", "top=free,-1e-4", 2)};
  ContactProblem pb(m);
  pb.setup(mat, loads, {}, {});
  pb.assemble();
  pb.solve(NewtonOptions{});
  // springs in series, nu = 0: p = delta / (H1/E1 + H2/E2)
  const double p = 1e-4 / (0.5 / 1e10 + 0.5 / 1e16);
  EXPECT_NEAR(-pb.reactions()[2].force[1], p, 1e-8 * p);
}

TEST(Elasticity, BodiesAreConnectedParts) {
  const Mesh m = test::two_blocks(2, 3, 4, 0.0);
  const Bodies b = find_bodies(m);
  ASSERT_EQ(b.size(), 2);
  EXPECT_EQ(b.list[0].name, "body 1 (region 'lower')");
  EXPECT_EQ(b.list[1].name, "body 2 (region 'upper')");
}
