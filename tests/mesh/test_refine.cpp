// RefinementForest (lib/mesh/refine.hpp): 2:1 balance across faces and edges (brute force over
// all pairs of leaves), hanging-node constraints exact for linear fields and making the Q1
// interpolant continuous across hanging edges/faces, regions/boundaries with the coarse measures,
// uniform node counts, invariance under the coarse cells' local numbering and mapping.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "base/error.hpp"
#include "mesh/box.hpp"
#include "mesh/quality.hpp"
#include "mesh/refine.hpp"
#include "mesh/validate.hpp"

using namespace fracfsi;

namespace {

Mesh box(int dim, std::array<int, 3> n, std::array<double, 3> hi = {1, 1, 1}) {
  BoxSpec s;
  s.dim = dim;
  s.hi = hi;
  s.n = n;
  return make_box(s);
}

struct Box {
  std::array<double, 3> lo, hi;
};

Box cell_box(const Mesh& m, Index c) {
  const auto& b = m.cell_block();
  Box r{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (Index a = 0; a < b.conn.cols(); ++a)
    for (int d = 0; d < 3; ++d) {
      r.lo[d] = std::min(r.lo[d], m.points(b.conn(c, a), d));
      r.hi[d] = std::max(r.hi[d], m.points(b.conn(c, a), d));
    }
  return r;
}

std::array<double, 3> centroid(const Mesh& m, Index c) {
  const auto& b = m.cell_block();
  std::array<double, 3> x{0, 0, 0};
  for (Index a = 0; a < b.conn.cols(); ++a)
    for (int d = 0; d < 3; ++d) x[d] += m.points(b.conn(c, a), d) / double(b.conn.cols());
  return x;
}

// Distance from x to the bounding box of cell c (0 inside).
double distance_to_cell(const Mesh& m, Index c, const std::array<double, 3>& x) {
  const Box b = cell_box(m, c);
  double s = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({b.lo[d] - x[d], 0.0, x[d] - b.hi[d]});
    s += e * e;
  }
  return std::sqrt(s);
}

// Refines `levels` times the leaves for which pred(mesh, cell) holds, balancing after each pass.
using CellPredicate = std::function<bool(const Mesh&, Index)>;
void refine_where(RefinementForest& f, int levels, const CellPredicate& pred) {
  for (int l = 0; l < levels; ++l) {
    const Mesh m = f.mesh();
    std::vector<char> flags(size_t(f.num_leaves()), 0);
    for (Index c = 0; c < m.num_cells(); ++c) flags[size_t(c)] = pred(m, c);
    f.refine(flags);
    f.balance();
  }
}
// Cells within r of the point p (2D distance in x, y when p[2] is NaN: a line along z).
CellPredicate near(std::array<double, 3> p, double r) {
  return [p, r](const Mesh& m, Index c) {
    std::array<double, 3> q = p;
    if (std::isnan(q[2])) q[2] = centroid(m, c)[2];
    return distance_to_cell(m, c, q) < r;
  };
}

// Pairs of leaves in contact with positive measure of dimension >= 1 (2D: edges; 3D: faces and
// edges), with the level difference; brute force on the axis-aligned cells.
struct Contact {
  Index a, b;
  int dim;  // dimension of the shared piece
};
std::vector<Contact> contacts(const Mesh& m, double tol) {
  std::vector<Contact> out;
  std::vector<Box> boxes;
  for (Index c = 0; c < m.num_cells(); ++c) boxes.push_back(cell_box(m, c));
  for (Index a = 0; a < m.num_cells(); ++a)
    for (Index b = a + 1; b < m.num_cells(); ++b) {
      int positive = 0;
      bool touch = true;
      for (int d = 0; d < m.dim; ++d) {
        const double ov = std::min(boxes[a].hi[d], boxes[b].hi[d]) - std::max(boxes[a].lo[d], boxes[b].lo[d]);
        if (ov < -tol) touch = false;
        if (ov > tol) ++positive;
      }
      if (touch && positive >= 1 && positive < m.dim) out.push_back({a, b, positive});
    }
  return out;
}

int max_level_jump(const Mesh& m, const RefinementForest& f) {
  int worst = 0;
  for (const auto& c : contacts(m, 1e-12))
    worst = std::max(worst, std::abs(f.leaves()[size_t(c.a)].level - f.leaves()[size_t(c.b)].level));
  return worst;
}

// Q1 interpolant of nodal values u on axis-aligned cell c at x.
double q1(const Mesh& m, Index c, const Eigen::VectorXd& u, const std::array<double, 3>& x) {
  const Box bx = cell_box(m, c);
  const auto& b = m.cell_block();
  double s = 0;
  for (Index a = 0; a < b.conn.cols(); ++a) {
    double w = 1;
    for (int d = 0; d < m.dim; ++d) {
      const double xi = (x[d] - bx.lo[d]) / (bx.hi[d] - bx.lo[d]);
      const bool upper = m.points(b.conn(c, a), d) > 0.5 * (bx.lo[d] + bx.hi[d]);
      w *= upper ? xi : 1 - xi;
    }
    s += w * u(b.conn(c, a));
  }
  return s;
}

// Random values on free nodes, constrained nodes from their masters.
Eigen::VectorXd constrained_random(const Mesh& m, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXd u(m.num_points());
  for (Index i = 0; i < m.num_points(); ++i) u(i) = U(gen);
  for (const auto& c : m.constraints) {
    double v = 0;
    for (size_t k = 0; k < c.masters.size(); ++k) v += c.weights[k] * u(c.masters[k]);
    u(c.node) = v;
  }
  return u;
}

void check_constraints_linear(const Mesh& m) {
  std::set<Index> constrained;
  for (const auto& c : m.constraints) constrained.insert(c.node);
  double scale = 0;
  for (Index i = 0; i < m.num_points(); ++i) scale = std::max(scale, m.points.row(i).cwiseAbs().maxCoeff());
  auto f = [&](Index i) { return 0.3 + 1.7 * m.points(i, 0) / scale - 0.9 * m.points(i, 1) / scale + 2.3 * m.points(i, 2) / scale; };
  for (const auto& c : m.constraints) {
    ASSERT_EQ(c.masters.size(), c.weights.size());
    ASSERT_GE(c.masters.size(), 2u);
    double sw = 0, v = 0;
    for (size_t k = 0; k < c.masters.size(); ++k) {
      EXPECT_FALSE(constrained.count(c.masters[k])) << "master " << c.masters[k] << " of " << c.node << " is constrained";
      EXPECT_NE(c.masters[k], c.node);
      sw += c.weights[k];
      v += c.weights[k] * f(c.masters[k]);
    }
    EXPECT_NEAR(sw, 1.0, 1e-15);
    EXPECT_NEAR(v, f(c.node), 1e-14) << "node " << c.node;
  }
}

// Continuity of the constrained Q1 interpolant across every face (and edge) shared by leaves.
double continuity_defect(const Mesh& m, unsigned seed) {
  const Eigen::VectorXd u = constrained_random(m, seed);
  std::mt19937 gen(seed + 1);
  std::uniform_real_distribution<double> U(0, 1);
  double worst = 0;
  for (const auto& ct : contacts(m, 1e-12)) {
    const Box A = cell_box(m, ct.a), B = cell_box(m, ct.b);
    for (int s = 0; s < 8; ++s) {
      std::array<double, 3> x{0, 0, 0};
      for (int d = 0; d < m.dim; ++d) {
        const double lo = std::max(A.lo[d], B.lo[d]), hi = std::min(A.hi[d], B.hi[d]);
        x[d] = lo + (hi - lo) * U(gen);
      }
      worst = std::max(worst, std::abs(q1(m, ct.a, u, x) - q1(m, ct.b, u, x)));
    }
  }
  return worst;
}

double total_measure(const Mesh& m, const std::vector<CellBlock>& blocks, const std::vector<Index>& ids, bool facets) {
  double s = 0;
  for (Index id : ids) {
    const auto [bk, r] = facets ? m.locate_facet(id) : m.locate_cell(id);
    s += cell_measure(m, blocks[size_t(bk)], r);
  }
  return s;
}

void check_sets(const Mesh& coarse, const Mesh& fine) {
  ASSERT_EQ(coarse.regions.size(), fine.regions.size());
  for (const auto& [name, ids] : coarse.regions) {
    ASSERT_TRUE(fine.regions.count(name)) << name;
    EXPECT_FALSE(fine.regions.at(name).empty()) << name;
    EXPECT_NEAR(total_measure(fine, fine.cells, fine.regions.at(name), false),
                total_measure(coarse, coarse.cells, ids, false), 1e-12)
        << name;
  }
  ASSERT_EQ(coarse.boundaries.size(), fine.boundaries.size());
  for (const auto& [name, ids] : coarse.boundaries) {
    ASSERT_TRUE(fine.boundaries.count(name)) << name;
    EXPECT_FALSE(fine.boundaries.at(name).empty()) << name;
    EXPECT_NEAR(total_measure(fine, fine.facets, fine.boundaries.at(name), true),
                total_measure(coarse, coarse.facets, ids, true), 1e-12)
        << name;
  }
}

// Outward orientation of the box sides: facet normal . (facet centroid - box centre) > 0.
void check_outward(const Mesh& m, std::array<double, 3> centre) {
  const auto& fb = m.facets.at(0);
  for (Index r = 0; r < fb.size(); ++r) {
    Eigen::Vector3d x0 = m.points.row(fb.conn(r, 0)), x1 = m.points.row(fb.conn(r, 1)), n, c;
    if (m.dim == 2) {
      const Eigen::Vector3d t = x1 - x0;
      n = {t.y(), -t.x(), 0};
      c = 0.5 * (x0 + x1);
    } else {
      const Eigen::Vector3d x2 = m.points.row(fb.conn(r, 2)), x3 = m.points.row(fb.conn(r, 3));
      n = (x2 - x0).cross(x3 - x1);
      c = 0.25 * (x0 + x1 + x2 + x3);
    }
    EXPECT_GT(n.dot(c - Eigen::Vector3d(centre[0], centre[1], centre[2])), 0) << "facet " << r;
  }
}

}  // namespace

TEST(Refine, UniformRefinementMatchesTheStructuredCount) {
  for (int dim : {2, 3}) {
    const Mesh coarse = box(dim, {3, 2, 2});
    RefinementForest f(coarse);
    for (int l = 0; l < (dim == 2 ? 3 : 2); ++l) f.refine(std::vector<char>(size_t(f.num_leaves()), 1));
    EXPECT_THROW(f.mesh(), std::logic_error);  // balance() first
    EXPECT_EQ(f.balance(), 0);
    const Mesh m = f.mesh();
    const int L = dim == 2 ? 3 : 2;
    Index want = (3 * (1 << L) + 1) * (2 * (1 << L) + 1) * (dim == 3 ? 2 * (1 << L) + 1 : 1);
    EXPECT_EQ(m.num_points(), want);
    EXPECT_EQ(f.uniform_node_count(L), want);
    EXPECT_TRUE(m.constraints.empty());
    EXPECT_TRUE(f.unbalanced_leaves().empty());
    validate_mesh(m, "uniform");
    check_sets(coarse, m);
  }
}

TEST(Refine, Balance2DAcrossEdges) {
  const Mesh coarse = box(2, {4, 3, 1}, {4, 3, 1});
  RefinementForest f(coarse);
  // Refine toward the point (1.3, 1.1) five times: without balance the level jumps by 5.
  refine_where(f, 5, near({1.3, 1.1, 0}, 0.02));
  const Mesh m = f.mesh();
  EXPECT_EQ(f.finest_level(), 5);
  EXPECT_TRUE(f.unbalanced_leaves().empty());
  EXPECT_LE(max_level_jump(m, f), 1);
  EXPECT_FALSE(m.constraints.empty());
  validate_mesh(m, "balanced 2D");
  check_constraints_linear(m);
  EXPECT_LT(continuity_defect(m, 7), 1e-13);
  check_sets(coarse, m);
  check_outward(m, {2, 1.5, 0});
}

TEST(Refine, UnbalancedForestIsDetected) {
  // Two cells side by side; the child of cell 0 touching cell 1 is split again: cell 1 is then two
  // levels coarser than its neighbours and must be the one leaf reported and split by balance().
  const Mesh coarse = box(2, {2, 1, 1});
  RefinementForest g(coarse);
  g.refine({1, 0});
  EXPECT_TRUE(g.unbalanced_leaves().empty());
  std::vector<char> fl(size_t(g.num_leaves()), 0);
  fl[1] = 1;  // child bits (1,0) of cell 0: touches cell 1
  g.refine(fl);
  const auto bad = g.unbalanced_leaves();
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(g.leaves()[size_t(bad[0])].coarse, 1);
  EXPECT_EQ(g.balance(), 1);
  EXPECT_TRUE(g.unbalanced_leaves().empty());
  EXPECT_LE(max_level_jump(g.mesh(), g), 1);
}

TEST(Refine, Balance3DAcrossFacesAndEdges) {
  const Mesh coarse = box(3, {3, 3, 2}, {3, 3, 2});
  RefinementForest f(coarse);
  // A thin needle along z at the shared edge of four coarse cells: edge neighbours matter.
  refine_where(f, 3, near({1.0, 1.0, NAN}, 0.01));
  Mesh m = f.mesh();
  EXPECT_EQ(f.finest_level(), 3);
  EXPECT_TRUE(f.unbalanced_leaves().empty());
  const auto cts = contacts(m, 1e-12);
  int worst_face = 0, worst_edge = 0;
  for (const auto& c : cts) {
    const int j = std::abs(f.leaves()[size_t(c.a)].level - f.leaves()[size_t(c.b)].level);
    (c.dim == 2 ? worst_face : worst_edge) = std::max(c.dim == 2 ? worst_face : worst_edge, j);
  }
  EXPECT_LE(worst_face, 1);
  EXPECT_LE(worst_edge, 1);
  validate_mesh(m, "balanced 3D");
  size_t edge_hanging = 0, face_hanging = 0;
  for (const auto& c : m.constraints) (c.masters.size() == 2 ? edge_hanging : face_hanging)++;
  EXPECT_GT(edge_hanging, 0u);
  EXPECT_GT(face_hanging, 0u);
  check_constraints_linear(m);
  EXPECT_LT(continuity_defect(m, 11), 1e-13);
  check_sets(coarse, m);
  check_outward(m, {1.5, 1.5, 1});
}

TEST(Refine, EdgeOnlyNeighboursAreBalancedIn3D) {
  // Three levels deep at the corner (1, 1) of cell 0 along z: the diagonal cell shares only the
  // z-edge with the finest leaves, so only edge balance forces it to level 2.
  const Mesh coarse = box(3, {2, 2, 1}, {2, 2, 1});
  RefinementForest f(coarse);
  refine_where(f, 3, [](const Mesh& m, Index c) {
    const auto x = centroid(m, c);
    return x[0] < 1 && x[1] < 1 && distance_to_cell(m, c, {0.95, 0.95, x[2]}) < 1e-9;
  });
  const Mesh m = f.mesh();
  EXPECT_TRUE(f.unbalanced_leaves().empty());
  EXPECT_LE(max_level_jump(m, f), 1);
  // The coarse cell diagonally across the z-edge (1, 1, z) must have been split.
  int diag_level = 99;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto x = centroid(m, c);
    if (x[0] > 1 && x[1] > 1 && distance_to_cell(m, c, {1, 1, x[2]}) < 1e-12)
      diag_level = std::min(diag_level, f.leaves()[size_t(c)].level);
  }
  EXPECT_GE(diag_level, 2);  // face balance alone would give 1
  check_constraints_linear(m);
  EXPECT_LT(continuity_defect(m, 5), 1e-13);
}

TEST(Refine, MastersAreNeverHangingUnderBalance) {
  // A deep graded corner: with 2:1 balance across faces and edges a master never hangs itself
  // (the fine leaves at a hanging node touch its masters, so a hanging master would mean a jump
  // of two levels); the chain resolution in mesh() is a guard only.
  for (int dim : {2, 3}) {
    const Mesh coarse = box(dim, {2, 2, 2});
    RefinementForest f(coarse);
    refine_where(f, dim == 2 ? 7 : 4, near({0.0, 0.52, 0.3}, 1e-3));
    const Mesh m = f.mesh();
    size_t direct = 0;
    for (const auto& c : m.constraints) direct += c.masters.size() == 2 || c.masters.size() == 4;
    EXPECT_EQ(direct, m.constraints.size());
    check_constraints_linear(m);
    EXPECT_LT(continuity_defect(m, 3), 1e-13);
  }
}

// The coarse cells' local numbering rotated cell by cell and the geometry mapped: the same
// refinement (by position) must give the same counts; constraints stay exact.
TEST(Refine, InvariantUnderLocalNumberingAndMapping) {
  for (int dim : {2, 3}) {
    Mesh plain = box(dim, {3, 2, 2}, {3, 2, 2});
    Mesh turned = plain;
    std::mt19937 gen(42);
    auto& conn = turned.cells[0].conn;
    for (Index c = 0; c < conn.rows(); ++c) {
      const Eigen::Matrix<Index, 1, Eigen::Dynamic> old = conn.row(c);
      int nrot = int(gen() % 4), xrot = dim == 3 ? int(gen() % 4) : 0;
      auto idx = [](int bx, int by, int bz) { return (by ? (bx ? 2 : 3) : (bx ? 1 : 0)) + 4 * bz; };
      Eigen::Matrix<Index, 1, Eigen::Dynamic> cur = old;
      for (int r = 0; r < nrot + xrot; ++r) {
        Eigen::Matrix<Index, 1, Eigen::Dynamic> nxt = cur;
        for (int bz = 0; bz < (dim == 3 ? 2 : 1); ++bz)
          for (int by = 0; by < 2; ++by)
            for (int bx = 0; bx < 2; ++bx) {
              // proper rotations of the reference cell: about z (x,y,z)->(1-y,x,z), about x (x,1-z,y)
              const int src = r < nrot ? idx(1 - by, bx, bz) : idx(bx, 1 - bz, by);
              nxt(idx(bx, by, bz)) = cur(src);
            }
        cur = nxt;
      }
      conn.row(c) = cur;
    }
    validate_mesh(turned, "turned");
    // Shear + rotation of the points (affine, so the cells stay parallelograms/parallelepipeds).
    Mesh mapped = turned;
    for (Index p = 0; p < mapped.num_points(); ++p) {
      const double x = mapped.points(p, 0), y = mapped.points(p, 1), z = mapped.points(p, 2);
      mapped.points(p, 0) = 0.8 * x - 0.5 * y + 0.1 * z + 0.2;
      mapped.points(p, 1) = 0.6 * x + 0.7 * y - 0.05 * z - 0.1;
      if (dim == 3) mapped.points(p, 2) = 0.1 * x + 0.2 * y + 0.9 * z;
    }
    validate_mesh(mapped, "mapped");
    const CellPredicate pred = near({1.4, 0.9, dim == 3 ? 0.34 : 0.0}, 0.05);
    RefinementForest a(plain), b(turned);
    refine_where(a, 3, pred);
    refine_where(b, 3, pred);
    // Mapped mesh: flag the same leaves (leaf order follows the coarse cells, and b's leaves are
    // the children of the same coarse cells: refine by b's flags through positions in `turned`).
    RefinementForest c(mapped);
    for (int l = 0; l < 3; ++l) {
      const Mesh mt = c.mesh();
      Mesh unmapped = mt;  // invert the affine map for the predicate
      Eigen::Matrix3d A;
      A << 0.8, -0.5, 0.1, 0.6, 0.7, -0.05, 0.1, 0.2, 0.9;
      if (dim == 2) A.row(2) = Eigen::RowVector3d(0, 0, 1);  // z stays 0
      const Eigen::Matrix3d Ai = A.inverse();
      for (Index p = 0; p < mt.num_points(); ++p) {
        Eigen::Vector3d y = mt.points.row(p).transpose() - Eigen::Vector3d(0.2, -0.1, 0);
        unmapped.points.row(p) = (Ai * y).transpose();
      }
      std::vector<char> flags(size_t(c.num_leaves()), 0);
      for (Index k = 0; k < mt.num_cells(); ++k) flags[size_t(k)] = pred(unmapped, k);
      c.refine(flags);
      c.balance();
    }
    const Mesh ma = a.mesh(), mb = b.mesh(), mc = c.mesh();
    EXPECT_GT(a.finest_level(), 1);
    EXPECT_EQ(ma.num_points(), mb.num_points()) << dim << "D";
    EXPECT_EQ(ma.num_cells(), mb.num_cells());
    EXPECT_EQ(ma.constraints.size(), mb.constraints.size());
    EXPECT_EQ(mb.num_points(), mc.num_points()) << dim << "D";
    EXPECT_EQ(mb.constraints.size(), mc.constraints.size());
    EXPECT_TRUE(b.unbalanced_leaves().empty());
    validate_mesh(mb, "turned refined");
    validate_mesh(mc, "mapped refined");
    check_constraints_linear(mb);
    check_constraints_linear(mc);
    check_sets(turned, mb);
    check_sets(mapped, mc);
    EXPECT_LT(continuity_defect(mb, 9), 1e-13);
  }
}

TEST(Refine, DistortedQuadsKeepHangingNodesOnStraightEdges) {
  Mesh coarse = box(2, {3, 3, 1});
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(-0.08, 0.08);
  for (Index p = 0; p < coarse.num_points(); ++p) {
    const double x = coarse.points(p, 0), y = coarse.points(p, 1);
    if (x > 1e-9 && x < 1 - 1e-9 && y > 1e-9 && y < 1 - 1e-9) coarse.points(p, 0) += U(gen), coarse.points(p, 1) += U(gen);
  }
  RefinementForest f(coarse);
  refine_where(f, 4, [](const Mesh& m, Index c) {
    const auto x = centroid(m, c);
    return std::hypot(x[0] - 0.5, x[1] - 0.5) < 0.3;
  });
  const Mesh m = f.mesh();
  validate_mesh(m, "distorted");
  EXPECT_FALSE(m.constraints.empty());
  check_constraints_linear(m);
  check_sets(coarse, m);
}

TEST(Refine, RejectsSimplicesAndConstrainedInput) {
  BoxSpec s;
  s.dim = 2;
  s.n = {2, 2, 1};
  s.simplex = true;
  EXPECT_THROW(RefinementForest{make_box(s)}, InputError);
  Mesh m = box(2, {2, 1, 1});
  m.constraints.push_back({0, {1, 2}, {0.5, 0.5}});
  EXPECT_THROW(RefinementForest{m}, InputError);
}
