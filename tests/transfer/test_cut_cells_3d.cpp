// Cut-cell geometry in 3D (lib/transfer/cut_cells.hpp): half-space cuts of a hexahedron at many
// offsets and tilted (fraction, wall area, normals, moments against closed forms), the divergence
// theorem tying the volume and wall rules together for planar and faceted solids, agreement with
// the exact cell-tet intersection kernel (one body; two overlapping bodies by inclusion-exclusion),
// touching and overlapping bodies, mesh-level totals on conforming and hanging-node meshes.
// Every case runs both volume decompositions and compares them (cuttest::cut).
#include <gtest/gtest.h>

#include <random>

#include "geom/cell_intersect.hpp"
#include "mesh/refine.hpp"
#include "test_cut_cells_util.hpp"

using namespace fracfsi;
using namespace cuttest;

namespace {

// Solid half-space {z <= c + tx x + ty y}: a sheared Kuhn box.
Mesh half_space(double c, double tx, double ty) {
  Mesh m = box(3, {-2, -2, c - 3}, {3, 3, c}, {2, 2, 1}, true);
  for (Index p = 0; p < m.num_points(); ++p) m.points(p, 2) += tx * m.points(p, 0) + ty * m.points(p, 1);
  m.regions.clear();
  return m;
}

double divergence_mismatch(const CutCells& cc, Index cell, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto f = [&](const Eigen::Vector3d& x, int j) { return (x(j) - lo(j)) * (hi(j) - x(j)); };
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    double vol = 0, wall = 0;
    for (Index q = cc.volume_offset[std::size_t(cell)]; q < cc.volume_offset[std::size_t(cell) + 1]; ++q) {
      const CutPoint& p = cc.volume[std::size_t(q)];
      double g = hi(i) + lo(i) - 2 * p.x(i);
      for (int j = 0; j < 3; ++j)
        if (j != i) g *= f(p.x, j);
      vol += p.w * g;
    }
    for (Index q = cc.wall_offset[std::size_t(cell)]; q < cc.wall_offset[std::size_t(cell) + 1]; ++q) {
      const WallPoint& p = cc.wall[std::size_t(q)];
      wall += p.w * f(p.x, 0) * f(p.x, 1) * f(p.x, 2) * p.normal(i);
    }
    worst = std::max(worst, std::abs(vol + wall));
  }
  return worst;
}

// Octahedron |x - c|_1 <= r as 8 tets about its centre.
Mesh octahedron(const Eigen::Vector3d& c, double r) {
  std::vector<std::vector<Eigen::Vector3d>> tets;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1})
        tets.push_back({c, c + Eigen::Vector3d(sx * r, 0, 0), c + Eigen::Vector3d(0, sy * r, 0),
                        c + Eigen::Vector3d(0, 0, sz * r)});
  return simplices(3, tets, "octahedron");
}

}  // namespace

TEST(CutCells3D, HalfSpaceAtManyOffsets) {
  const Mesh fluid = box(3, {0.25, -0.5, 0.1}, {1.25, 0.5, 1.1}, {1, 1, 1});
  CutOptions o;
  o.volume_order = 4;
  for (int k = 0; k <= 24; ++k) {
    const double c = 0.1 + k / 24.0;
    const CutCells cc = cut(fluid, half_space(c, 0, 0), o);
    if (k == 24) {
      EXPECT_EQ(cc.state[0], CutState::Solid);
      continue;
    }
    ASSERT_EQ(cc.state[0], CutState::Cut) << c;
    EXPECT_NEAR(cc.fluid_fraction[0], 1.1 - c, 1e-14) << c;
    EXPECT_NEAR(volume_sum(cc, 0), 1.1 - c, 1e-14) << c;
    EXPECT_NEAR(wall_sum(cc, 0), 1.0, 1e-14) << c;
    EXPECT_EQ(cc.region_names.size(), 0u);
    for (const WallPoint& p : cc.wall) {
      EXPECT_NEAR(p.normal.z(), 1.0, 1e-15);
      EXPECT_NEAR(p.x.z(), c, 1e-15);
      EXPECT_NEAR(p.ref.z(), c - 0.1, 1e-14);
      EXPECT_EQ(p.region, -1);
      EXPECT_NEAR(p.bary.sum(), 1.0, 1e-14);
    }
    // moment int x^2 y z over [0.25,1.25] x [-0.5,0.5] x [c,1.1]: the y integral vanishes; use y^2
    double m = 0;
    for (const CutPoint& p : cc.volume) m += p.w * p.x.x() * p.x.x() * p.x.y() * p.x.y() * p.x.z();
    const double ix = (std::pow(1.25, 3) - std::pow(0.25, 3)) / 3, iy = 2 * std::pow(0.5, 3) / 3,
                 iz = (1.1 * 1.1 - c * c) / 2;
    EXPECT_NEAR(m, ix * iy * iz, 1e-14);
  }
}

TEST(CutCells3D, SmallCutsDownTo1e9) {
  // slivers of fluid (and of solid) keep their exact fractions and a full wall
  const Mesh fluid = box(3, {0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  for (double eps : {1e-3, 1e-6, 1e-9}) {
    for (double c : {1 - eps, eps}) {
      const CutCells cc = cut(fluid, half_space(c, 0, 0));
      ASSERT_EQ(cc.state[0], CutState::Cut);
      EXPECT_NEAR(cc.fluid_fraction[0], 1 - c, 1e-15 + 1e-15 * (1 - c));
      EXPECT_NEAR(volume_sum(cc, 0), 1 - c, 1e-15 + 1e-15 * (1 - c));
      EXPECT_NEAR(wall_sum(cc, 0), 1.0, 1e-14);
      for (const CutPoint& p : cc.volume) EXPECT_GE(p.x.z(), c - 1e-15);
    }
  }
}

TEST(CutCells3D, TiltedPlane) {
  const Mesh fluid = box(3, {0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  CutOptions o;
  o.volume_order = 6, o.wall_order = 6;
  for (double tx : {0.05, -0.2})
    for (double ty : {0.1, 0.03})
      for (double c : {0.3, 0.55}) {
        const CutCells cc = cut(fluid, half_space(c, tx, ty), o);
        EXPECT_NEAR(cc.fluid_fraction[0], 1 - c - tx / 2 - ty / 2, 1e-14);
        EXPECT_NEAR(wall_sum(cc, 0), std::sqrt(1 + tx * tx + ty * ty), 1e-14);
        const Eigen::Vector3d n = Eigen::Vector3d(-tx, -ty, 1).normalized();
        for (const WallPoint& p : cc.wall) EXPECT_LT((p.normal - n).norm(), 1e-14);
        EXPECT_LT(divergence_mismatch(cc, 0, {0, 0, 0}, {1, 1, 1}), 1e-14);
      }
}

TEST(CutCells3D, DivergenceTheoremFacetedSolids) {
  const Mesh fluid = box(3, {0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  CutOptions o;
  o.volume_order = 6, o.wall_order = 6;
  const Mesh tet = simplices(3, {{Eigen::Vector3d(0.2, 0.1, -0.3), Eigen::Vector3d(1.4, 0.3, 0.4),
                                  Eigen::Vector3d(0.5, 1.2, 0.6), Eigen::Vector3d(0.4, 0.5, 1.3)}});
  for (const Mesh* m : {&tet}) {
    const CutCells cc = cut(fluid, *m, o);
    ASSERT_EQ(cc.state[0], CutState::Cut);
    EXPECT_LT(divergence_mismatch(cc, 0, {0, 0, 0}, {1, 1, 1}), 1e-14);
    CutCells bad = cc;
    for (WallPoint& p : bad.wall) p.normal = -p.normal;
    EXPECT_GT(divergence_mismatch(bad, 0, {0, 0, 0}, {1, 1, 1}), 1e-4);
  }
  for (double r : {0.4, 0.7}) {
    const CutCells cc = cut(fluid, octahedron({0.3, 0.6, 0.45}, r), o);
    EXPECT_LT(divergence_mismatch(cc, 0, {0, 0, 0}, {1, 1, 1}), 1e-14) << r;
  }
}

TEST(CutCells3D, AgreesWithIntersectionKernelOneAndTwoBodies) {
  Mesh fluid = box(3, {0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  {  // a parallelepiped
    const auto& q = fluid.cells[0].conn;
    const Eigen::Vector3d e0(1, 0.2, 0.1), e1(0.3, 0.9, -0.1), e2(-0.1, 0.2, 1.1);
    static const int kRef[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (int i = 0; i < 8; ++i) fluid.points.row(q(0, i)) = (kRef[i][0] * e0 + kRef[i][1] * e1 + kRef[i][2] * e2).transpose();
  }
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  auto body = [&](std::array<double, 3> lo, std::array<double, 3> hi) {
    Mesh m = box(3, lo, hi, {3, 2, 2}, true);
    for (Index p = 0; p < m.num_points(); ++p)
      for (int d = 0; d < 3; ++d) m.points(p, d) += U(gen);
    return m;
  };
  using namespace fracfsi::geom;
  CellPieces3 K, S, T;
  cell_pieces(fluid, 0, K);
  double measure = 0;
  auto overlap = [&](const Mesh& m) { return kernel_overlap(fluid, 0, m, &measure); };
  const Mesh A = body({-0.3, 0.1, 0.2}, {0.8, 0.7, 0.9}), B = body({0.4, -0.2, -0.1}, {1.5, 0.5, 0.6});
  const double kA = overlap(A), kB = overlap(B);
  ASSERT_GT(kA, 0.1);
  // round-off of sums over ~4000 fluid sub-tets and ~100 intersection polyhedra: ~100 eps
  const double tol = 3e-14;
  EXPECT_NEAR(cut(fluid, A).fluid_fraction[0] * K.volume + kA, K.volume, tol);
  double kAB = 0;
  for (Index a = 0; a < A.num_cells(); ++a)
    for (Index b = 0; b < B.num_cells(); ++b) {
      cell_pieces(A, a, S);
      cell_pieces(B, b, T);
      Polyhedron p;
      p.init_hex(K.p[0].v);
      if (p.clip(S.p[0].pl, 4) && p.clip(T.p[0].pl, 4)) kAB += p.volume();
    }
  ASSERT_GT(kAB, 0.01);
  const CutCells cc = cut(fluid, merge({A, B}, {"a", "b"}));
  EXPECT_NEAR(cc.fluid_fraction[0] * K.volume, K.volume - kA - kB + kAB, tol);
  EXPECT_NEAR(volume_sum(cc, 0), K.volume - kA - kB + kAB, tol);
}

TEST(CutCells3D, TouchingAndOverlappingBodiesCarryOneWall) {
  const Mesh fluid = box(3, {0, 0, 0}, {1, 1, 1}, {1, 1, 1});
  struct Case {
    double a1, b0, b1, fluid, wall, down;
  };
  const Case cases[] = {
      {0.5, 0.5, 0.8, 0.2, 1.0, 0.0},  // touching: no wall on the common face z = 0.5
      {0.5, 0.3, 0.7, 0.3, 1.0, 0.0},  // overlapping
      {0.6, 0.2, 0.6, 0.4, 1.0, 0.0},  // common top face, same normal: one wall
      {0.3, 0.6, 0.9, 0.4, 3.0, 1.0},  // apart
  };
  for (const Case& k : cases) {
    const Mesh A = box(3, {-1, -1, -1}, {3, 2, k.a1}, {2, 3, 2}, true);
    const Mesh B = box(3, {-0.5, -0.7, k.b0}, {2, 2.5, k.b1}, {3, 2, 1}, true);
    const CutCells cc = cut(fluid, merge({A, B}, {"A", "B"}));
    EXPECT_NEAR(cc.fluid_fraction[0], k.fluid, 1e-14) << k.b0;
    EXPECT_NEAR(wall_sum(cc, 0), k.wall, 1e-14) << k.b0;
    double down = 0;
    for (const WallPoint& p : cc.wall) down += p.normal.z() < 0 ? p.w : 0;
    EXPECT_NEAR(down, k.down, 1e-14);
  }
}

TEST(CutCells3D, MeshTotalsConformingAndHanging) {
  const Mesh solid = box(3, {-0.1, -0.1, -0.1}, {1.1, 1.1, 0.37}, {3, 2, 2}, true);
  const CutCells cu = cut(box(3, {0, 0, 0}, {1, 1, 1}, {4, 4, 4}), solid);
  EXPECT_NEAR(cu.fluid_volume, 0.63, 1e-12 * 0.63);
  EXPECT_NEAR(cu.wall_measure, 1.0, 1e-12);
  EXPECT_EQ(cu.count(CutState::Solid), 16);
  EXPECT_EQ(cu.count(CutState::Cut), 16);
  EXPECT_EQ(cu.count(CutState::Fluid), 32);
  EXPECT_EQ(cu.ghost_faces.size(), std::size_t(2 * 4 * 3 + 16));  // within the cut layer + cut-fluid

  RefinementForest f(box(3, {0, 0, 0}, {1, 1, 1}, {2, 2, 2}));
  std::vector<char> flag(std::size_t(f.num_leaves()), 0);
  flag[0] = 1;  // the corner cell (0, 0, 0) is cut by z = 0.37
  f.refine(flag);
  f.balance();
  const Mesh fine = f.mesh();
  const CutCells ch = cut(fine, solid);
  EXPECT_NEAR(ch.fluid_volume, 0.63, 1e-12 * 0.63);
  EXPECT_NEAR(ch.wall_measure, 1.0, 1e-12);
  int hanging = 0;
  for (const GhostFace& g : ch.ghost_faces) {
    ASSERT_EQ(g.x.size(), 4u);
    double w = 0;
    for (double x : g.w) w += x;
    const auto& conn = fine.cells[0].conn;
    auto size = [&](Index c) { return (fine.points.row(conn(c, 1)) - fine.points.row(conn(c, 0))).norm(); };
    if (std::abs(size(g.cell[0]) - size(g.cell[1])) > 1e-12) {
      ++hanging;
      EXPECT_NEAR(w, 0.25 * 0.25, 1e-14);
      EXPECT_NEAR(g.h, 0.25, 1e-14);
    }
    for (std::size_t q = 0; q < g.x.size(); ++q)
      for (int side = 0; side < 2; ++side) {
        const Index c = g.cell[side];
        const Eigen::Vector3d r = side == 0 ? g.ref0[q] : g.ref1[q];
        const Eigen::Vector3d x0 = fine.points.row(conn(c, 0)).transpose();
        const Eigen::Vector3d x = x0 + r(0) * (fine.points.row(conn(c, 1)).transpose() - x0) +
                                  r(1) * (fine.points.row(conn(c, 3)).transpose() - x0) +
                                  r(2) * (fine.points.row(conn(c, 4)).transpose() - x0);
        EXPECT_LT((x - g.x[q]).norm(), 1e-14);
      }
  }
  // the refined corner's upper (cut) children face the cut coarse cells in x and y (2 sub-faces
  // each) and the fluid coarse cell above (4 sub-faces); its lower children are solid
  EXPECT_EQ(hanging, 2 + 2 + 4);
}

TEST(CutCells3D, RoughSurfaceVolumeWallAndDivergencePerCell) {
  // a rock block whose top is a random height field (many non-coplanar facets per fluid cell),
  // in 2D and 3D: per cell, the fluid volume matches |K| - sum |K ∩ S| of the intersection kernel
  // and (3D) the divergence theorem holds; the wall area exceeds the flat cross-section
  for (int dim : {2, 3}) {
    Mesh rock = box(dim, {-0.05, -0.05, -0.05}, {1.05, dim == 2 ? 0.5 : 1.05, dim == 3 ? 0.5 : 0.0}, {7, dim == 2 ? 2 : 6, 2}, true);
    std::mt19937 gen(17);
    std::uniform_real_distribution<double> U(-0.06, 0.06);
    const int up = dim - 1;
    for (Index p = 0; p < rock.num_points(); ++p)
      if (rock.points(p, up) > 0.49) rock.points(p, up) += U(gen);
    const Mesh fluid = box(dim, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, {3, 3, dim == 3 ? 3 : 1});
    CutOptions o;
    o.volume_order = 6, o.wall_order = 6;
    const CutCells cc = cut(fluid, rock, o);
    const auto& conn = fluid.cells[0].conn;
    double kernel_fluid = 0;
    for (Index c = 0; c < fluid.num_cells(); ++c) {
      double vol = 0;
      const double inter = kernel_overlap(fluid, c, rock, &vol);
      kernel_fluid += vol - inter;
      EXPECT_NEAR(cc.fluid_fraction[std::size_t(c)] * vol, vol - inter, 1e-15) << dim << " " << c;
      if (cc.state[std::size_t(c)] != CutState::Cut) continue;
      if (dim == 2) continue;  // (2D: the divergence theorem in test_cut_cells.cpp)
      const Eigen::Vector3d lo = fluid.points.row(conn(c, 0)).transpose(), hi = fluid.points.row(conn(c, 6)).transpose();
      EXPECT_LT(divergence_mismatch(cc, c, lo, hi), 1e-15) << c;
    }
    EXPECT_NEAR(cc.fluid_volume, kernel_fluid, 1e-14);
    EXPECT_GT(cc.wall_measure, 1.0);
    EXPECT_GT(cc.count(CutState::Cut), 0);
  }
}
