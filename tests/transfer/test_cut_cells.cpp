// Cut-cell geometry in 2D (lib/transfer/cut_cells.hpp): fluid fraction, wall and normals of a
// half-plane cut at many offsets and tilted, polynomial moments against closed forms, the
// divergence theorem tying the volume and wall rules together, agreement with the exact
// cell-simplex intersection kernel (one body; two overlapping bodies by inclusion-exclusion),
// touching and overlapping bodies, mesh-level totals on conforming and hanging-node meshes, errors.
// Every case runs both volume decompositions and compares them (cuttest::cut).
#include <gtest/gtest.h>

#include <random>

#include "base/error.hpp"
#include "geom/cell_intersect.hpp"
#include "mesh/refine.hpp"
#include "transfer/refine_indicator.hpp"
#include "test_cut_cells_util.hpp"

using namespace fracfsi;
using namespace cuttest;

namespace {

// Solid half-plane {y <= c + t x} over [-2, 3] in x, as two triangles reaching y = -3.
Mesh half_plane(double c, double t) {
  const Eigen::Vector3d a(-2, c - 2 * t, 0), b(3, c + 3 * t, 0), p(-2, -3, 0), q(3, -3, 0);
  return simplices(2, {{p, q, b}, {p, b, a}}, "rock");
}

// Divergence theorem on the cell [lo, hi]: int_F d_i bubble = -int_wall bubble n_i (bubble = 0 on
// the cell boundary, n out of the solid). Returns the largest mismatch over i.
double divergence_mismatch(const CutCells& cc, Index cell, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const int d = cc.dim;
  auto f = [&](const Eigen::Vector3d& x, int j) { return (x(j) - lo(j)) * (hi(j) - x(j)); };
  double worst = 0;
  for (int i = 0; i < d; ++i) {
    double vol = 0, wall = 0;
    for (Index q = cc.volume_offset[std::size_t(cell)]; q < cc.volume_offset[std::size_t(cell) + 1]; ++q) {
      const CutPoint& p = cc.volume[std::size_t(q)];
      double g = hi(i) + lo(i) - 2 * p.x(i);
      for (int j = 0; j < d; ++j)
        if (j != i) g *= f(p.x, j);
      vol += p.w * g;
    }
    for (Index q = cc.wall_offset[std::size_t(cell)]; q < cc.wall_offset[std::size_t(cell) + 1]; ++q) {
      const WallPoint& p = cc.wall[std::size_t(q)];
      double b = 1;
      for (int j = 0; j < d; ++j) b *= f(p.x, j);
      wall += p.w * b * p.normal(i);
    }
    worst = std::max(worst, std::abs(vol + wall));
  }
  return worst;
}

}  // namespace

TEST(CutCells2D, HalfPlaneAtManyOffsets) {
  const Mesh fluid = box(2, {0.25, -0.5, 0}, {1.25, 0.5, 0}, {1, 1, 1});
  for (int k = 0; k <= 40; ++k) {
    const double c = -0.5 + k / 40.0;
    const CutCells cc = cut(fluid, half_plane(c, 0.0));
    const double frac = 0.5 - c;
    if (k == 40) {
      EXPECT_EQ(cc.state[0], CutState::Solid);
      continue;
    }
    EXPECT_EQ(cc.state[0], CutState::Cut) << c;  // k = 0: the wall lies on the cell's bottom face
    EXPECT_NEAR(cc.fluid_fraction[0], frac, 1e-14) << c;
    EXPECT_NEAR(volume_sum(cc, 0), frac, 1e-14) << c;
    EXPECT_NEAR(wall_sum(cc, 0), 1.0, 1e-14) << c;
    EXPECT_NEAR(cc.wall_measure, 1.0, 1e-14);
    for (const WallPoint& p : cc.wall) {
      EXPECT_NEAR(p.normal.y(), 1.0, 1e-15);
      EXPECT_NEAR(p.x.y(), c, 1e-15);
      EXPECT_NEAR(p.ref.y(), c + 0.5, 1e-14);
      EXPECT_EQ(p.region, 0);
      EXPECT_NEAR(p.bary.sum(), 1.0, 1e-14);
      EXPECT_GE(p.bary.minCoeff(), -1e-14);
    }
    for (const CutPoint& p : cc.volume) {
      EXPECT_GT(p.w, 0);
      EXPECT_GE(p.x.y(), c - 1e-15);
      EXPECT_NEAR(p.ref.x(), p.x.x() - 0.25, 1e-15);
    }
  }
}

TEST(CutCells2D, TiltedPlaneClosedForms) {
  const Mesh fluid = box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1});
  for (double t : {0.05, -0.1, 0.3})
    for (double c : {0.2, 0.45, 0.6}) {
      CutOptions o;
      o.volume_order = 6, o.wall_order = 6;
      const CutCells cc = cut(fluid, half_plane(c, t), o);
      // the line crosses the left and right sides: solid area c + t / 2
      EXPECT_NEAR(cc.fluid_fraction[0], 1 - c - t / 2, 1e-14);
      EXPECT_NEAR(wall_sum(cc, 0), std::sqrt(1 + t * t), 1e-14);
      const Eigen::Vector3d n = Eigen::Vector3d(-t, 1, 0).normalized();
      for (const WallPoint& p : cc.wall) EXPECT_LT((p.normal - n).norm(), 1e-15);
      // moment int_F x^2 y over {c + t x <= y <= 1}: int_0^1 x^2 (1 - (c + t x)^2) / 2 dx
      double m = 0;
      for (const CutPoint& p : cc.volume) m += p.w * p.x.x() * p.x.x() * p.x.y();
      const double exact = 0.5 * (1.0 / 3 - c * c / 3 - c * t / 2 - t * t / 5);
      EXPECT_NEAR(m, exact, 1e-14);
      EXPECT_LT(divergence_mismatch(cc, 0, {0, 0, 0}, {1, 1, 0}), 1e-14);
    }
}

TEST(CutCells2D, DivergenceTheoremPolygonalDisc) {
  const Mesh fluid = box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1});
  CutOptions o;
  o.volume_order = 6, o.wall_order = 6;
  for (double phase : {0.0, 0.37, 1.1}) {
    const Mesh disc = polygon_disc({0.3, 0.6, 0}, 0.45, 7, phase);
    const CutCells cc = cut(fluid, disc, o);
    ASSERT_EQ(cc.state[0], CutState::Cut);
    EXPECT_LT(divergence_mismatch(cc, 0, {0, 0, 0}, {1, 1, 0}), 1e-14) << phase;
    // wrong normals or missing wall pieces break the identity
    CutCells bad = cc;
    for (WallPoint& p : bad.wall) p.normal = -p.normal;
    EXPECT_GT(divergence_mismatch(bad, 0, {0, 0, 0}, {1, 1, 0}), 1e-3);
  }
}

TEST(CutCells2D, AgreesWithIntersectionKernelOneAndTwoBodies) {
  // an affine (parallelogram) fluid cell against perturbed, rotated triangle meshes
  Mesh fluid = box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1});
  const auto& q = fluid.cells[0].conn;
  fluid.points.row(q(0, 0)) << 0.0, 0.0, 0;
  fluid.points.row(q(0, 1)) << 1.0, 0.2, 0;
  fluid.points.row(q(0, 3)) << 0.3, 0.9, 0;
  fluid.points.row(q(0, 2)) = fluid.points.row(q(0, 1)) + fluid.points.row(q(0, 3));
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  auto body = [&](std::array<double, 3> lo, std::array<double, 3> hi, double angle) {
    Mesh m = box(2, lo, hi, {4, 3, 1}, true);
    const double c = std::cos(angle), s = std::sin(angle);
    for (Index p = 0; p < m.num_points(); ++p) {
      const double x = m.points(p, 0) + U(gen), y = m.points(p, 1) + U(gen);
      m.points(p, 0) = c * x - s * y, m.points(p, 1) = s * x + c * y;
    }
    return m;
  };
  using namespace fracfsi::geom;
  CellPieces2 K, S, T;
  cell_pieces(fluid, 0, K);
  double measure = 0;
  auto overlap = [&](const Mesh& m) { return kernel_overlap(fluid, 0, m, &measure); };
  const Mesh A = body({-0.3, 0.1, 0}, {0.8, 0.7, 0}, 0.2), B = body({0.4, -0.2, 0}, {1.5, 0.5, 0}, -0.15);
  const double kA = overlap(A), kB = overlap(B);
  ASSERT_GT(kA, 0.1);
  EXPECT_NEAR(cut(fluid, A).fluid_fraction[0] * K.area + kA, K.area, 1e-14);
  // |K ∩ A ∩ B| by clipping K with every pair of triangles
  double kAB = 0;
  for (Index a = 0; a < A.num_cells(); ++a)
    for (Index b = 0; b < B.num_cells(); ++b) {
      cell_pieces(A, a, S);
      cell_pieces(B, b, T);
      Polygon2 ka, kab;
      clip_convex(K.p[0].poly.v, K.p[0].poly.n, S.p[0].poly.v, 3, ka);
      if (ka.n >= 3) kAB += clip_convex(ka.v, ka.n, T.p[0].poly.v, 3, kab);
    }
  ASSERT_GT(kAB, 0.01);
  const Mesh AB = merge({A, B}, {"a", "b"});
  const CutCells cc = cut(fluid, AB);
  EXPECT_NEAR(cc.fluid_fraction[0] * K.area, K.area - kA - kB + kAB, 1e-14);
  EXPECT_NEAR(volume_sum(cc, 0), K.area - kA - kB + kAB, 1e-14);
  EXPECT_EQ(cc.region_names, (std::vector<std::string>{"a", "b"}));
}

TEST(CutCells2D, TouchingAndOverlappingBodiesCarryOneWall) {
  const Mesh fluid = box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1});
  struct Case {
    double a0, a1, b0, b1, fluid, wall, down;
  };
  // A = [-1, 3] x [a0, a1], B = [-0.5, 2] x [b0, b1] (non-matching meshes)
  const Case cases[] = {
      {-1, 0.5, 0.5, 0.8, 0.2, 1.0, 0.0},  // touching: no wall on the common face y = 0.5
      {-1, 0.5, 0.3, 0.7, 0.3, 1.0, 0.0},  // overlapping
      {-1, 0.6, 0.2, 0.6, 0.4, 1.0, 0.0},  // common top face, same normal: one wall
      {-1, 0.3, 0.6, 0.9, 0.4, 3.0, 1.0},  // apart: top of A, bottom and top of B
  };
  for (const Case& k : cases) {
    const Mesh A = box(2, {-1, k.a0, 0}, {3, k.a1, 0}, {3, 2, 1}, true);
    const Mesh B = box(2, {-0.5, k.b0, 0}, {2, k.b1, 0}, {5, 1, 1}, true);
    const CutCells cc = cut(fluid, merge({A, B}, {"A", "B"}));
    EXPECT_NEAR(cc.fluid_fraction[0], k.fluid, 1e-14) << k.b0;
    EXPECT_NEAR(wall_sum(cc, 0), k.wall, 1e-14) << k.b0;
    double n_down = 0;
    for (const WallPoint& p : cc.wall) n_down += p.normal.y() < 0 ? p.w : 0;
    EXPECT_NEAR(n_down, k.down, 1e-14);
  }
}

TEST(CutCells2D, MeshTotalsConformingAndHanging) {
  const Mesh solid = box(2, {-0.1, -0.1, 0}, {1.1, 0.37, 0}, {5, 3, 1}, true);
  const Mesh uniform = box(2, {0, 0, 0}, {1, 1, 0}, {8, 8, 1});
  const CutCells cu = cut(uniform, solid);
  EXPECT_NEAR(cu.fluid_volume, 0.63, 1e-12 * 0.63);
  EXPECT_NEAR(cu.wall_measure, 1.0, 1e-12);
  EXPECT_EQ(cu.count(CutState::Solid), 16);
  EXPECT_EQ(cu.count(CutState::Cut), 8);
  EXPECT_EQ(cu.count(CutState::Fluid), 40);
  EXPECT_EQ(cu.ghost_faces.size(), 15u);  // 7 between cut cells, 8 cut-fluid
  EXPECT_NEAR(cu.min_cut_fraction(), 1 - 0.96, 1e-12);

  // refine the cells of the left half twice (hanging nodes), the rest stays coarse
  RefinementForest f(box(2, {0, 0, 0}, {1, 1, 0}, {4, 4, 1}));
  for (int l = 0; l < 2; ++l) {
    const Mesh m = f.mesh();
    std::vector<char> flag(std::size_t(m.num_cells()), 0);
    for (Index c = 0; c < m.num_cells(); ++c) flag[std::size_t(c)] = m.points(m.cells[0].conn(c, 0), 0) < 0.49;
    f.refine(flag);
    f.balance();
  }
  const Mesh fine = f.mesh();
  ASSERT_FALSE(fine.constraints.empty());
  const CutCells ch = cut(fine, solid);
  EXPECT_NEAR(ch.fluid_volume, 0.63, 1e-12 * 0.63);
  EXPECT_NEAR(ch.wall_measure, 1.0, 1e-12);
  double gsum = 0;
  int hanging = 0;
  for (const GhostFace& g : ch.ghost_faces) {
    EXPECT_TRUE(ch.state[std::size_t(g.cell[0])] == CutState::Cut || ch.state[std::size_t(g.cell[1])] == CutState::Cut);
    EXPECT_NE(ch.state[std::size_t(g.cell[0])], CutState::Solid);
    EXPECT_NE(ch.state[std::size_t(g.cell[1])], CutState::Solid);
    EXPECT_NEAR(g.normal.norm(), 1.0, 1e-15);
    ASSERT_EQ(g.x.size(), 2u);
    // the reference coordinates of both cells map back to the point
    for (std::size_t q = 0; q < g.x.size(); ++q)
      for (int side = 0; side < 2; ++side) {
        const auto& conn = fine.cells[0].conn;
        const Index c = g.cell[side];
        const Eigen::Vector3d r = side == 0 ? g.ref0[q] : g.ref1[q];
        const Eigen::Vector3d x0 = fine.points.row(conn(c, 0)).transpose();
        const Eigen::Vector3d x = x0 + r(0) * (fine.points.row(conn(c, 1)).transpose() - x0) +
                                  r(1) * (fine.points.row(conn(c, 3)).transpose() - x0);
        EXPECT_LT((x - g.x[q]).norm(), 1e-14);
        EXPECT_GE(r.minCoeff(), -1e-14);
        EXPECT_LE(r.maxCoeff(), 1 + 1e-14);
      }
    double w = 0;
    for (double x : g.w) w += x;
    gsum += w;
    const Index c0 = g.cell[0], c1 = g.cell[1];
    const auto& conn = fine.cells[0].conn;
    const double h0 = (fine.points.row(conn(c0, 1)) - fine.points.row(conn(c0, 0))).norm();
    const double h1 = (fine.points.row(conn(c1, 1)) - fine.points.row(conn(c1, 0))).norm();
    if (std::abs(h0 - h1) > 1e-12) {
      ++hanging;
      EXPECT_NEAR(w, std::min(h0, h1), 1e-14);
      EXPECT_NEAR(g.h, std::min(h0, h1), 1e-14);
    }
  }
  EXPECT_GT(hanging, 0);  // the cut row crosses the refinement boundary
  EXPECT_GT(gsum, 1.0);
}

TEST(CutCells2D, PolygonalDiscInBox) {
  const Mesh fluid = box(2, {0, 0, 0}, {1, 1, 0}, {13, 11, 1});
  const int n = 9;
  const double r = 0.31;
  const Mesh disc = polygon_disc({0.47, 0.52, 0}, r, n, 0.2);
  const CutCells cc = cut(fluid, disc);
  const double area = 0.5 * n * r * r * std::sin(2 * M_PI / n), perimeter = 2 * n * r * std::sin(M_PI / n);
  EXPECT_NEAR(cc.fluid_volume, 1 - area, 1e-12);
  EXPECT_NEAR(cc.wall_measure, perimeter, 1e-12);
  EXPECT_GT(cc.count(CutState::Solid), 0);
  EXPECT_GT(cc.count(CutState::Cut), 0);
  // wall quadrature only on cut cells, volume quadrature sums to the fractions
  for (Index c = 0; c < fluid.num_cells(); ++c) {
    if (cc.state[std::size_t(c)] != CutState::Cut) {
      EXPECT_EQ(cc.wall_offset[std::size_t(c)], cc.wall_offset[std::size_t(c) + 1]);
      EXPECT_EQ(cc.volume_offset[std::size_t(c)], cc.volume_offset[std::size_t(c) + 1]);
    } else {
      EXPECT_NEAR(volume_sum(cc, c), cc.fluid_fraction[std::size_t(c)] / (13.0 * 11.0), 1e-15);
    }
  }
}

TEST(CutCells2D, Errors) {
  const Mesh solid = box(2, {0, 0, 0}, {0.5, 0.5, 0}, {1, 1, 1}, true);
  EXPECT_THROW(compute_cut_cells(box(2, {0, 0, 0}, {1, 1, 0}, {2, 2, 1}, true), solid), InputError);
  Mesh bent = box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1});
  bent.points(2, 0) += 0.1;
  try {
    compute_cut_cells(bent, solid);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid mesh"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("affine"), std::string::npos);
  }
  EXPECT_THROW(compute_cut_cells(box(3, {0, 0, 0}, {1, 1, 1}, {1, 1, 1}), solid), InputError);
  EXPECT_THROW(compute_cut_cells(box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1}), box(2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1})),
               InputError);
}

TEST(CutCells2D, WallOnGridLineBelongsToTheFluidSide) {
  // the slab's top face lies on the grid line y (3D: z) = 3/8 and its side x = 4.5/8 halves a
  // column: the wall on the grid line goes to the cells above it only (also above the half-solid
  // column, whose cells are active too), once
  for (int dim : {2, 3}) {
    const double top = 0.375, side = 0.5625;
    const Mesh solid = box(dim, {-0.1, -0.1, -0.1}, {side, dim == 2 ? top : 1.1, dim == 3 ? top : 0}, {3, 2, 2}, true);
    const Mesh fluid = box(dim, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, {8, 8, dim == 3 ? 8 : 1});
    const CutCells cc = cut(fluid, solid);
    EXPECT_NEAR(cc.fluid_volume, 1 - side * top, 1e-13);
    EXPECT_NEAR(cc.wall_measure, side + top, 1e-13);
    EXPECT_EQ(cc.count(CutState::Solid), dim == 2 ? 4 * 3 : 4 * 8 * 3);
    for (const WallPoint& p : cc.wall) EXPECT_GT(p.normal(dim - 1) + p.normal(0), 0.5);
  }
}

TEST(CutCells2D, RefineByIndicatorMesh) {
  // the fluid mesh the solver uses: refined towards the solid by its indicator (hanging nodes)
  const Mesh solid = polygon_disc({0.5, 0.45, 0}, 0.3, 11, 0.1);
  IndicatorRefineOptions ro;
  ro.levels = 2;
  const Mesh fluid = refine_by_indicator(box(2, {0, 0, 0}, {1, 1, 0}, {6, 6, 1}), solid, ro).mesh;
  ASSERT_FALSE(fluid.constraints.empty());
  const CutCells cc = cut(fluid, solid);
  const double area = 0.5 * 11 * 0.09 * std::sin(2 * M_PI / 11), perimeter = 2 * 11 * 0.3 * std::sin(M_PI / 11);
  EXPECT_NEAR(cc.fluid_volume, 1 - area, 1e-12);
  EXPECT_NEAR(cc.wall_measure, perimeter, 1e-12);
  // every cut cell has a ghost face to each active face neighbour
  std::vector<int> ghost(std::size_t(fluid.num_cells()), 0);
  for (const GhostFace& g : cc.ghost_faces) ++ghost[std::size_t(g.cell[0])], ++ghost[std::size_t(g.cell[1])];
  for (Index c = 0; c < fluid.num_cells(); ++c) {
    if (cc.state[std::size_t(c)] == CutState::Cut) {
      EXPECT_GE(ghost[std::size_t(c)], 2) << c;
    }
  }
}

TEST(CutCells2D, SolidAlignedWithTheGrid) {
  // solid nodes on fluid nodes, facets on grid lines and on the domain boundary: the only wall is
  // the face x = 1/2 (the solid's faces on the box boundary face out of every fluid cell)
  for (int dim : {2, 3}) {
    const Mesh solid = box(dim, {0, 0, 0}, {0.5, 1, dim == 3 ? 1.0 : 0.0}, {2, 4, 2}, true);
    const Mesh fluid = box(dim, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, {4, 4, dim == 3 ? 4 : 1});
    const CutCells cc = cut(fluid, solid);
    const Index layer = dim == 2 ? 4 : 16;
    EXPECT_NEAR(cc.fluid_volume, 0.5, 1e-14);
    EXPECT_NEAR(cc.wall_measure, 1.0, 1e-14);
    EXPECT_EQ(cc.count(CutState::Solid), 2 * layer);
    EXPECT_EQ(cc.count(CutState::Cut), layer);
    for (const WallPoint& p : cc.wall) EXPECT_NEAR(p.normal.x(), 1.0, 1e-15);
  }
}
