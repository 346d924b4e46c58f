// 3D kernels: convex polyhedron clipping (r3d-style), tet/hex pieces, degenerate configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_geom_util.hpp"

using namespace geomtest;

namespace {

const Vec3 kUnitTet[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const Vec3 kCube[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                       {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

void scaled_cube(Vec3 lo, Vec3 hi, Vec3 out[8]) {
  for (int i = 0; i < 8; ++i)
    out[i] = {lo.x + kCube[i].x * (hi.x - lo.x), lo.y + kCube[i].y * (hi.y - lo.y),
              lo.z + kCube[i].z * (hi.z - lo.z)};
}

double tet_hex(const Vec3 t[4], const Vec3 h[8], std::vector<Tet>* out = nullptr) {
  CellPieces3 a, b;
  make_pieces_tet(t, a);
  make_pieces_hex(h, b);
  return intersect(a, b, out);
}

// Euler's formula and degree-3 consistency of the clipped graph.
void expect_valid_graph(const Polyhedron& p) {
  const int V = p.num_vertices(), F = p.num_faces(), E = 3 * V / 2;
  EXPECT_EQ(3 * V % 2, 0);
  EXPECT_EQ(V - E + F, 2);
  for (int v = 0; v < V; ++v)
    for (int k = 0; k < 3; ++k) {
      const int w = p.neighbor(v, k);
      ASSERT_GE(w, 0);
      ASSERT_LT(w, V);
      EXPECT_TRUE(p.neighbor(w, 0) == v || p.neighbor(w, 1) == v || p.neighbor(w, 2) == v);
    }
}

}  // namespace

TEST(GeomPolyhedron, InitVolumes) {
  Polyhedron p;
  p.init_tet(kUnitTet);
  EXPECT_NEAR(p.volume(), 1.0 / 6.0, 1e-16);
  EXPECT_EQ(p.num_faces(), 4);
  const Vec3 flipped[4] = {kUnitTet[0], kUnitTet[2], kUnitTet[1], kUnitTet[3]};
  p.init_tet(flipped);
  EXPECT_NEAR(p.volume(), 1.0 / 6.0, 1e-16);
  p.init_hex(kCube);
  EXPECT_NEAR(p.volume(), 1.0, 1e-15);
  EXPECT_EQ(p.num_faces(), 6);
  expect_valid_graph(p);
}

TEST(GeomPolyhedron, ClipCubeByPlanes) {
  Polyhedron p;
  // through four vertices: x + y >= 1 keeps half the cube
  p.init_hex(kCube);
  ASSERT_TRUE(p.clip(plane_from_normal({1, 1, 0}, {1, 0, 0})));
  EXPECT_NEAR(p.volume(), 0.5, 1e-15);
  expect_valid_graph(p);
  // clipping again by the same plane changes nothing
  ASSERT_TRUE(p.clip(plane_from_normal({1, 1, 0}, {1, 0, 0})));
  EXPECT_NEAR(p.volume(), 0.5, 1e-15);
  // corner cut through a single vertex's neighbours: x + y + z <= 1 leaves the unit tet
  p.init_hex(kCube);
  ASSERT_TRUE(p.clip(plane_from_normal({-1, -1, -1}, {1, 0, 0})));
  EXPECT_NEAR(p.volume(), 1.0 / 6.0, 1e-15);
  expect_valid_graph(p);
  // plane touching only vertex (1,1,1) from outside: keeps a point -> empty/zero volume
  p.init_hex(kCube);
  const bool left = p.clip(plane_from_normal({1, 1, 1}, {1, 1, 1}));
  EXPECT_NEAR(left ? p.volume() : 0.0, 0.0, 1e-15);
  // plane containing a face: no change
  p.init_hex(kCube);
  ASSERT_TRUE(p.clip(plane_from_normal({0, 0, 1}, {0, 0, 0})));
  EXPECT_NEAR(p.volume(), 1.0, 1e-15);
  // a hexagonal cross-section: x + y + z >= 1.5 keeps half
  p.init_hex(kCube);
  ASSERT_TRUE(p.clip(plane_from_normal({1, 1, 1}, {0.5, 0.5, 0.5})));
  EXPECT_NEAR(p.volume(), 0.5, 1e-15);
  expect_valid_graph(p);
  // all outside
  p.init_hex(kCube);
  EXPECT_FALSE(p.clip(plane_from_normal({1, 0, 0}, {2, 0, 0})));
  EXPECT_TRUE(p.empty());
}

TEST(GeomPolyhedron, RandomSlabsAreConsistent) {
  // clip random convex hulls by many random planes; the pieces on both sides always add up
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int it = 0; it < 2000; ++it) {
    Polyhedron p, q;
    p.init_hex(kCube);
    const Vec3 n{U(gen), U(gen), U(gen)}, x{0.5 + 0.4 * U(gen), 0.5 + 0.4 * U(gen), 0.5 + 0.4 * U(gen)};
    q = p;
    const double v0 = p.volume();
    const bool a = p.clip(plane_from_normal(n, x));
    const bool b = q.clip(plane_from_normal(-1.0 * n, x));
    const double va = a ? p.volume() : 0.0, vb = b ? q.volume() : 0.0;
    EXPECT_NEAR(va + vb, v0, 1e-14);
    if (a) expect_valid_graph(p);
    // a second generation of cuts
    const Vec3 n2{U(gen), U(gen), U(gen)};
    Polyhedron r = p, s = p;
    const bool c = a && r.clip(plane_from_normal(n2, x));
    const bool d = a && s.clip(plane_from_normal(-1.0 * n2, x));
    EXPECT_NEAR((c ? r.volume() : 0.0) + (d ? s.volume() : 0.0), va, 1e-14);
  }
}

TEST(GeomPolyhedron, TetrahedralizeIsPositive) {
  Polyhedron p;
  p.init_hex(kCube);
  p.clip(plane_from_normal({1, 2, 3}, {0.5, 0.5, 0.5}));
  p.clip(plane_from_normal({-1, 0.5, 0.2}, {0.6, 0.5, 0.5}));
  std::vector<Tet> tets;
  const double v = p.tetrahedralize(tets);
  EXPECT_NEAR(v, p.volume(), 1e-15);
  for (const Tet& t : tets) {
    EXPECT_GT(t.w, 0.0);
    EXPECT_NEAR(t.w, det3(t.v[0], t.v[1], t.v[2], t.v[3]) / 6.0, 1e-16);
  }
}

TEST(GeomTetHex, ContainedTouchingDisjoint) {
  Vec3 h[8];
  scaled_cube({0, 0, 0}, {1, 1, 1}, h);
  // tet inside the hex with three faces on the hex faces (coplanar faces)
  EXPECT_NEAR(tet_hex(kUnitTet, h), 1.0 / 6.0, 1e-16);
  // tet touching the hex from outside on a shared face plane z = 0
  const Vec3 below[4] = {{0.2, 0.2, 0}, {0.6, 0.2, 0}, {0.2, 0.6, 0}, {0.3, 0.3, -0.5}};
  EXPECT_EQ(tet_hex(below, h), 0.0);
  // tet with a single vertex on a hex face, the rest outside
  const Vec3 apex[4] = {{0.5, 0.5, 1}, {0, 0, 2}, {1, 0, 2}, {0, 1, 2}};
  EXPECT_EQ(tet_hex(apex, h), 0.0);
  // tet vertex on the hex face plane from inside: whole tet
  const Vec3 in[4] = {{0.5, 0.5, 1}, {0.1, 0.1, 0.1}, {0.9, 0.1, 0.1}, {0.1, 0.9, 0.1}};
  EXPECT_NEAR(tet_hex(in, h), std::abs(det3(in[0], in[1], in[2], in[3])) / 6, 1e-16);
  // disjoint
  const Vec3 far[4] = {{3, 3, 3}, {4, 3, 3}, {3, 4, 3}, {3, 3, 4}};
  EXPECT_EQ(tet_hex(far, h), 0.0);
}

TEST(GeomTetHex, StraddlingTet) {
  // tet (0,0,0),(2,0,0),(0,2,0),(0,0,2) against the unit cube: the cube part of the simplex
  // x + y + z <= 2 is 1 - 1/6 (the corner (1,1,1) cut off)
  Vec3 h[8];
  scaled_cube({0, 0, 0}, {1, 1, 1}, h);
  const Vec3 t[4] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  std::vector<Tet> tets;
  EXPECT_NEAR(tet_hex(t, h, &tets), 5.0 / 6.0, 1e-15);
  double s = 0;
  for (const Tet& x : tets) s += x.w;
  EXPECT_NEAR(s, 5.0 / 6.0, 1e-15);
}

TEST(GeomTetHex, CoincidentAndOffset) {
  // identical tets
  CellPieces3 a, b;
  make_pieces_tet(kUnitTet, a);
  make_pieces_tet(kUnitTet, b);
  EXPECT_NEAR(intersect(a, b, nullptr), 1.0 / 6.0, 1e-15);
  // tets sharing a face, on opposite sides
  const Vec3 other[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  make_pieces_tet(other, b);
  EXPECT_NEAR(intersect(a, b, nullptr), 0.0, 1e-16);
  EXPECT_GE(intersect(a, b, nullptr), 0.0);
  // identical hexes, and offset by 1e-14
  Vec3 h[8], g[8];
  scaled_cube({0, 0, 0}, {1, 1, 1}, h);
  scaled_cube({1e-14, -1e-14, 1e-14}, {1 + 1e-14, 1 - 1e-14, 1 + 1e-14}, g);
  CellPieces3 ha, hb;
  make_pieces_hex(h, ha);
  make_pieces_hex(h, hb);
  EXPECT_NEAR(intersect(ha, hb, nullptr), 1.0, 1e-15);
  make_pieces_hex(g, hb);
  EXPECT_NEAR(intersect(ha, hb, nullptr), 1.0, 1e-13);
  // neighbour cube sharing a face, offset by 1e-14 into the first: sliver ~1e-14, never negative
  scaled_cube({1 - 1e-14, 0, 0}, {2 - 1e-14, 1, 1}, g);
  make_pieces_hex(g, hb);
  const double v = intersect(ha, hb, nullptr);
  EXPECT_GE(v, 0.0);
  EXPECT_LE(v, 2e-14);
  // tet with coincident nodes: no volume, no NaN
  const Vec3 degenerate[4] = {{0, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  make_pieces_tet(degenerate, b);
  EXPECT_EQ(b.n, 0);
  EXPECT_EQ(intersect(a, b, nullptr), 0.0);
}

TEST(GeomHex, AffineIsOnePieceWarpedIs24) {
  CellPieces3 p;
  make_pieces_hex(kCube, p);
  EXPECT_EQ(p.n, 1);
  EXPECT_FALSE(p.split);
  // a sheared parallelepiped is still planar and convex
  Vec3 h[8];
  for (int i = 0; i < 8; ++i) h[i] = {kCube[i].x + 0.3 * kCube[i].z, kCube[i].y + 0.2 * kCube[i].x, 2 * kCube[i].z};
  make_pieces_hex(h, p);
  EXPECT_EQ(p.n, 1);
  EXPECT_NEAR(p.volume, trilinear_hex_volume(h), 1e-14);
  // lift one node: warped faces
  h[6].z += 0.2;
  make_pieces_hex(h, p);
  EXPECT_TRUE(p.split);
  EXPECT_EQ(p.n, 24);
  // mirrored node order is re-oriented
  const Vec3 m[8] = {kCube[0], kCube[3], kCube[2], kCube[1], kCube[4], kCube[7], kCube[6], kCube[5]};
  make_pieces_hex(m, p);
  EXPECT_NEAR(p.volume, 1.0, 1e-15);
}

TEST(GeomHex, StarVolumeEqualsTrilinearVolume) {
  // the analysis in cell_intersect.hpp: 24-tet star volume == int det J for any (warped) hex
  std::mt19937 gen(99);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  for (int it = 0; it < 200; ++it) {
    Vec3 h[8];
    for (int i = 0; i < 8; ++i) h[i] = kCube[i] + Vec3{U(gen), U(gen), U(gen)};
    CellPieces3 p;
    make_pieces_hex(h, p, HexMode::Split24);
    const double tri = trilinear_hex_volume(h);
    EXPECT_NEAR(p.volume, tri, 1e-14 * std::abs(tri));
    // and the volume of the pieces clipped by a big box is the same
    Vec3 big[8];
    scaled_cube({-2, -2, -2}, {3, 3, 3}, big);
    CellPieces3 q;
    make_pieces_hex(big, q);
    EXPECT_NEAR(intersect(p, q, nullptr), tri, 1e-13);
  }
}

TEST(GeomHex, SeverelyDistortedHexKeepsVolumeIdentity) {
  // large perturbations: some sub-tets are inverted (sign -1); the signed identity still holds
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> U(-0.45, 0.45);
  int inverted = 0;
  for (int it = 0; it < 500; ++it) {
    Vec3 h[8];
    for (int i = 0; i < 8; ++i) h[i] = kCube[i] + Vec3{U(gen), U(gen), U(gen)};
    CellPieces3 p;
    make_pieces_hex(h, p);
    const double tri = std::abs(trilinear_hex_volume(h));
    EXPECT_NEAR(p.volume, tri, 1e-13);
    for (int k = 0; k < p.n; ++k) inverted += p.p[k].sign < 0;
    Vec3 big[8];
    scaled_cube({-2, -2, -2}, {3, 3, 3}, big);
    CellPieces3 q;
    make_pieces_hex(big, q);
    std::vector<Tet> tets;
    EXPECT_NEAR(intersect(p, q, &tets), tri, 1e-13);
    double w = 0;
    for (const Tet& t : tets) w += t.w;
    EXPECT_NEAR(w, tri, 1e-13);
  }
  EXPECT_GT(inverted, 0);
}

TEST(GeomHex, WarpedHexAgainstTetMeshGivesTrilinearVolume) {
  // per-cell: sum over a covering tet mesh of |tet ^ hex| == trilinear volume of the hex
  Mesh hex = box(3, {0, 0, 0}, {1, 1, 1}, {3, 3, 3}, false);
  perturb_interior(hex, {0, 0, 0}, {1, 1, 1}, 0.1);
  Mesh tet = box(3, {-0.01, -0.02, -0.03}, {1.02, 1.01, 1.04}, {5, 4, 6}, true);
  BucketGrid grid(cell_boxes(tet));
  CellPieces3 ph, pt;
  for (Index c = 0; c < hex.num_cells(); ++c) {
    cell_pieces(hex, c, ph);
    Vec3 v[8];
    for (int k = 0; k < 8; ++k) {
      const Index p = hex.cell_block().conn(c, k);
      v[k] = {hex.points(p, 0), hex.points(p, 1), hex.points(p, 2)};
    }
    double sum = 0;
    grid.for_each(ph.box, [&](Index j) {
      cell_pieces(tet, j, pt);
      sum += intersect(ph, pt, nullptr);
    });
    EXPECT_NEAR(sum, trilinear_hex_volume(v), 1e-12 * trilinear_hex_volume(v)) << "cell " << c;
  }
}

TEST(GeomHex, CapacityIsNeverExceeded) {
  // hex clipped by many random planes through its centre region: vertex count stays bounded
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int it = 0; it < 200; ++it) {
    Polyhedron p;
    p.init_hex(kCube);
    for (int k = 0; k < 12; ++k) {
      const Vec3 n{U(gen), U(gen), U(gen)};
      if (!p.clip(plane_from_normal(n, Vec3{0.5, 0.5, 0.5} + 0.45 * (1.0 / norm(n)) * n))) break;
    }
    EXPECT_LE(p.num_vertices(), kMaxPolyhedronVertices);
    if (!p.empty()) expect_valid_graph(p);
  }
}
