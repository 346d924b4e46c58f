// Connected components and reachability (mesh/components.hpp).
#include <gtest/gtest.h>

#include "mesh/box.hpp"
#include "mesh/components.hpp"

using namespace fracfsi;

TEST(Components, PathAndIsolatedVertices) {
  // 0-1-2   3   4-5 ; vertex 6 inactive splits 7 from 8 (7-6-8)
  const Graph g = graph_from_edges(9, {{0, 1}, {2, 1}, {4, 5}, {7, 6}, {6, 8}, {1, 1}, {0, 1}});
  std::vector<char> active(9, 1);
  active[6] = 0;
  const Components c = connected_components(g, active);
  EXPECT_EQ(c.count, 5);  // {0,1,2} {3} {4,5} {7} {8}
  EXPECT_EQ(c.label[0], c.label[2]);
  EXPECT_NE(c.label[0], c.label[3]);
  EXPECT_NE(c.label[7], c.label[8]);
  EXPECT_EQ(c.label[6], -1);
  EXPECT_EQ(c.sizes[size_t(c.label[0])], 3);
  const Components all = connected_components(g);
  EXPECT_EQ(all.count, 4);  // {0,1,2} {3} {4,5} {6,7,8}
}

TEST(Components, ReachedFromSeeds) {
  const Graph g = graph_from_edges(6, {{0, 1}, {1, 2}, {3, 4}});
  const std::vector<char> r = reached_from(g, {2});
  EXPECT_EQ(std::vector<char>(r.begin(), r.end()), (std::vector<char>{1, 1, 1, 0, 0, 0}));
  std::vector<char> active(6, 1);
  active[1] = 0;
  const std::vector<char> r2 = reached_from(g, {0, 5}, active);
  EXPECT_EQ(std::vector<char>(r2.begin(), r2.end()), (std::vector<char>{1, 0, 0, 0, 0, 1}));
  EXPECT_THROW(reached_from(g, {6}), std::out_of_range);
}

TEST(Components, NodeGraphOfACutBox) {
  // 4 x 1 quads; dropping the middle column of cells leaves the two end cells apart.
  BoxSpec spec;
  spec.dim = 2;
  spec.n = {4, 1, 1};
  spec.hi = {4.0, 1.0, 1.0};
  const Mesh m = make_box(spec);
  const Components whole = connected_components(node_graph(m));
  EXPECT_EQ(whole.count, 1);
  const Components split = connected_components(node_graph(m, {0, 3}));
  // the nodes at x = 2 belong to no listed cell: isolated vertices, so 4 components in all
  EXPECT_EQ(split.count, 4);
  EXPECT_EQ(split.label[0], split.label[1]);
  EXPECT_NE(split.label[0], split.label[4]);
}
