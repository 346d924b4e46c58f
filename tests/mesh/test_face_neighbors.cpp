// Face adjacency of Q1 meshes (lib/mesh/face_neighbors.hpp): interior face counts of conforming
// boxes, unit normals from cell[0] into cell[1], and on 2:1 refined meshes the hanging sub-faces,
// whose measures add up to the coarse face and which together with the conforming faces cover
// every interior face of every cell exactly once.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>

#include "base/error.hpp"
#include "mesh/box.hpp"
#include "mesh/face_neighbors.hpp"
#include "mesh/refine.hpp"

using namespace fracfsi;

namespace {

Mesh box(int dim, std::array<int, 3> n, bool simplex = false) {
  BoxSpec s;
  s.dim = dim, s.n = n, s.simplex = simplex;
  s.hi = {1.0, 0.7, 1.3};
  return make_box(s);
}

Eigen::Vector3d centroid(const Mesh& m, Index c) {
  const auto& conn = m.cells[0].conn;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int i = 0; i < conn.cols(); ++i) x += m.points.row(conn(c, i)).transpose();
  return x / double(conn.cols());
}

// Measure of local face f of cell c.
double face_measure(const Mesh& m, Index c, int f) {
  const CellType t = m.cells[0].type;
  const int* fn = q1_face_nodes(t, f);
  const auto& conn = m.cells[0].conn;
  auto p = [&](int i) { return Eigen::Vector3d(m.points.row(conn(c, fn[i])).transpose()); };
  if (q1_face_size(t) == 2) return (p(1) - p(0)).norm();
  return 0.5 * (p(2) - p(0)).cross(p(3) - p(1)).norm();
}

void check_pairs(const Mesh& m, const std::vector<FaceNeighbor>& pairs) {
  for (const FaceNeighbor& f : pairs) {
    EXPECT_LT(f.cell[0], f.cell[1]);
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-14);
    EXPECT_GT(f.normal.dot(centroid(m, f.cell[1]) - centroid(m, f.cell[0])), 0);
    EXPECT_GT(f.measure, 0);
    // the shared face lies on both cells' faces: its centre is in the plane of both
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < f.num_corners; ++i) c += f.corners[std::size_t(i)];
    c /= f.num_corners;
    const CellType t = m.cells[0].type;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d a = m.points.row(m.cells[0].conn(f.cell[s], q1_face_nodes(t, f.face[s])[0])).transpose();
      EXPECT_NEAR(f.normal.dot(c - a), 0.0, 1e-14);
    }
  }
}

}  // namespace

TEST(FaceNeighbors, ConformingBoxes) {
  const Mesh m2 = box(2, {3, 2, 1});
  const auto p2 = face_neighbors(m2);
  EXPECT_EQ(p2.size(), 7u);  // 2 * 2 vertical + 3 horizontal
  check_pairs(m2, p2);
  for (const FaceNeighbor& f : p2) EXPECT_FALSE(f.hanging);
  const Mesh m3 = box(3, {3, 2, 2});
  const auto p3 = face_neighbors(m3);
  EXPECT_EQ(p3.size(), std::size_t(2 * 2 * 2 + 3 * 1 * 2 + 3 * 2 * 1));
  check_pairs(m3, p3);
  double area = 0;
  for (const FaceNeighbor& f : p3) area += f.measure;
  // interior faces: 2 planes x = const (0.7 x 1.3), 1 plane y (1 x 1.3), 1 plane z (1 x 0.7)
  EXPECT_NEAR(area, 2 * 0.7 * 1.3 + 1.3 + 0.7, 1e-14);
  EXPECT_THROW(face_neighbors(box(2, {2, 2, 1}, true)), InputError);
}

TEST(FaceNeighbors, HangingSubFaces) {
  for (int dim : {2, 3}) {
    RefinementForest f(box(dim, {2, 2, 2}));
    std::vector<char> flag(std::size_t(f.num_leaves()), 0);
    flag[0] = 1;  // refine one coarse cell
    f.refine(flag);
    f.balance();
    const Mesh m = f.mesh();
    ASSERT_FALSE(m.constraints.empty());
    const auto pairs = face_neighbors(m);
    check_pairs(m, pairs);
    // every face of every cell is covered by its pairs either fully or not at all (boundary)
    std::map<std::pair<Index, int>, double> covered;
    int hanging = 0;
    for (const FaceNeighbor& p : pairs) {
      covered[{p.cell[0], p.face[0]}] += p.measure;
      covered[{p.cell[1], p.face[1]}] += p.measure;
      hanging += p.hanging;
      if (p.hanging) {
        const int s = p.smaller;
        EXPECT_NEAR(p.measure, face_measure(m, p.cell[s], p.face[s]), 1e-15);
        EXPECT_NEAR(p.measure * (dim == 2 ? 2 : 4), face_measure(m, p.cell[1 - s], p.face[1 - s]), 1e-14);
      }
    }
    const int children = dim == 2 ? 4 : 8;
    // the refined corner cell has `dim` coarse neighbours, each sharing 2 (2D) / 4 (3D) sub-faces
    EXPECT_EQ(hanging, dim * (dim == 2 ? 2 : 4));
    for (const auto& [key, a] : covered) EXPECT_NEAR(a, face_measure(m, key.first, key.second), 1e-14);
    // interior face count: conforming (children among themselves) + hanging + coarse-coarse
    const std::size_t coarse_pairs = dim == 2 ? 4 - 2 : 12 - 3;
    const std::size_t inner = dim == 2 ? 4 : 12;
    EXPECT_EQ(pairs.size(), coarse_pairs + inner + std::size_t(hanging));
    (void)children;
  }
}
