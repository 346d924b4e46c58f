// Spatial search: bucket grid and AABB tree return exactly the brute-force set of overlapping
// (padded) boxes, each once.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "test_geom_util.hpp"

using namespace geomtest;

namespace {

std::vector<Aabb> random_boxes(int n, double size, unsigned seed, bool flat) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(0, 1), S(0.2, 1.0);
  std::vector<Aabb> boxes;
  for (int i = 0; i < n; ++i) {
    const Vec3 lo{U(gen), U(gen), flat ? 0.0 : U(gen)};
    const Vec3 e{size * S(gen), size * S(gen), flat ? 0.0 : size * S(gen)};
    boxes.emplace_back(lo, lo + e);
  }
  return boxes;
}

template <class Index_>
void check_against_brute_force(const std::vector<Aabb>& stored, const std::vector<Aabb>& queries) {
  const Index_ idx(stored);
  std::vector<Index> got;
  for (const Aabb& q : queries) {
    got.clear();
    idx.query(q, got);
    std::sort(got.begin(), got.end());
    EXPECT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end()) << "duplicate candidate";
    std::vector<Index> want;
    for (std::size_t i = 0; i < stored.size(); ++i)
      if (overlaps(stored[i].padded(kSearchPad), q)) want.push_back(Index(i));
    EXPECT_EQ(got, want);
  }
}

}  // namespace

TEST(GeomSearch, MatchesBruteForce3D) {
  const auto stored = random_boxes(3000, 0.05, 1, false), queries = random_boxes(300, 0.08, 2, false);
  check_against_brute_force<BucketGrid>(stored, queries);
  check_against_brute_force<AabbTree>(stored, queries);
}

TEST(GeomSearch, MatchesBruteForce2DAndGraded) {
  auto stored = random_boxes(2000, 0.03, 3, true);
  // a few huge boxes and a cluster of tiny ones (graded mesh)
  for (int i = 0; i < 5; ++i) stored.emplace_back(Vec3{0.1 * i, 0, 0}, Vec3{0.1 * i + 0.9, 0.8, 0});
  for (int i = 0; i < 500; ++i) stored.emplace_back(Vec3{0.5 + 1e-5 * i, 0.5, 0}, Vec3{0.5 + 1e-5 * (i + 1), 0.5 + 1e-5, 0});
  const auto queries = random_boxes(300, 0.05, 4, true);
  check_against_brute_force<BucketGrid>(stored, queries);
  check_against_brute_force<AabbTree>(stored, queries);
}

TEST(GeomSearch, TouchingCellsOfAMeshAreFound) {
  const Mesh m = box(3, {0, 0, 0}, {1, 1, 1}, {4, 4, 4}, false);
  const BucketGrid grid(cell_boxes(m));
  // the box of an interior cell touches 27 cells (itself and all neighbours)
  const Aabb q(Vec3{0.25, 0.25, 0.25}, Vec3{0.5, 0.5, 0.5});
  std::vector<Index> got;
  grid.query(q, got);
  EXPECT_EQ(got.size(), 27u);
  // pairs over a whole mesh: linear in the number of cells
  const auto pairs = candidate_pairs(cell_boxes(m), grid);
  std::size_t want = 0;  // every cell touches itself and its face/edge/corner neighbours
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        want += std::size_t((1 + (i > 0) + (i < 3)) * (1 + (j > 0) + (j < 3)) * (1 + (k > 0) + (k < 3)));
  EXPECT_EQ(pairs.size(), want);
}
