// mesh/topology (facet <-> cell adjacency), mesh/orientation (positive cells, outward facets) and
// mesh/lookup (sets by name, one error message) on box meshes of every cell type.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "mesh/box.hpp"
#include "mesh/lookup.hpp"
#include "mesh/orientation.hpp"
#include "mesh/topology.hpp"
#include "mesh/validate.hpp"

using namespace fracfsi;

namespace {

Mesh box(int dim, bool simplex) {
  BoxSpec s;
  s.dim = dim;
  s.n = {3, 2, 2};
  s.hi = {1.5, 1.0, 0.5};
  s.simplex = simplex;
  return make_box(s);
}

struct Case {
  int dim;
  bool simplex;
  const char* name;
};
const Case kCases[] = {{2, false, "quad"}, {2, true, "tri"}, {3, false, "hex"}, {3, true, "tet"}};

Eigen::Vector3d P(const Mesh& m, Index n) { return m.points.row(n).transpose(); }

// Right-hand-rule normal of facet row r (Line: (t_y, -t_x); Triangle/Quadrilateral: cross products).
Eigen::Vector3d normal_of(const Mesh& m, const CellBlock& fb, Index r) {
  const auto f = [&](int a) { return P(m, fb.conn(r, a)); };
  if (fb.type == CellType::Line) return {f(1).y() - f(0).y(), -(f(1).x() - f(0).x()), 0};
  if (fb.type == CellType::Triangle) return (f(1) - f(0)).cross(f(2) - f(0));
  return (f(2) - f(0)).cross(f(3) - f(1));
}

// Every facet of a box points away from the box centre iff it is outward.
int inward_facets(const Mesh& m) {
  const Eigen::Vector3d centre = 0.5 * (m.points.colwise().minCoeff() + m.points.colwise().maxCoeff()).transpose();
  int inward = 0;
  for (const CellBlock& fb : m.facets)
    for (Index r = 0; r < fb.size(); ++r) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (Index a = 0; a < fb.conn.cols(); ++a) c += P(m, fb.conn(r, a)) / double(fb.conn.cols());
      inward += normal_of(m, fb, r).dot(c - centre) < 0;
    }
  return inward;
}

void reverse_facets(Mesh& m) {
  for (CellBlock& fb : m.facets)
    for (Index r = 0; r < fb.size(); ++r) fb.conn.row(r).reverseInPlace();
}

// Does global cell c hold every node of facet row r?
bool holds(const Mesh& m, Index c, const CellBlock& fb, Index r) {
  const auto [b, row] = m.locate_cell(c);
  for (Index a = 0; a < fb.conn.cols(); ++a) {
    bool in = false;
    for (Index k = 0; k < m.cells[b].conn.cols(); ++k) in = in || m.cells[b].conn(row, k) == fb.conn(r, a);
    if (!in) return false;
  }
  return true;
}

}  // namespace

TEST(Topology, BoundaryFacetsHaveOneCellHoldingTheirNodes) {
  for (const Case& c : kCases) {
    const Mesh m = box(c.dim, c.simplex);
    const std::vector<FacetCells> adj = facet_cells(m);
    ASSERT_EQ(Index(adj.size()), m.num_facets()) << c.name;
    Index id = 0;
    for (const CellBlock& fb : m.facets)
      for (Index r = 0; r < fb.size(); ++r, ++id) {
        EXPECT_EQ(adj[id].count, 1) << c.name << " facet " << id;
        ASSERT_GE(adj[id].first(), 0) << c.name;
        EXPECT_TRUE(holds(m, adj[id].first(), fb, r)) << c.name << " facet " << id;
        // no other cell holds it
        for (Index cell = 0; cell < m.num_cells(); ++cell)
          if (cell != adj[id].first()) {
            EXPECT_FALSE(holds(m, cell, fb, r)) << c.name << " facet " << id;
          }
      }
  }
}

TEST(Topology, InterfaceFacetHasTwoCellsAscendingAndStrayFacetNone) {
  Mesh m = box(2, false);  // 3 x 2 quads; cells 0 and 1 share the edge x = 0.5, y in [0, 0.5]
  const Connectivity& q = m.cells[0].conn;
  CellBlock extra;
  extra.type = CellType::Line;
  extra.conn.resize(2, 2);
  extra.conn.row(0) << q(0, 2), q(0, 1);  // the shared edge, listed from cell 1's side
  extra.conn.row(1) << q(0, 0), q(5, 2);  // a diagonal of the box: on no cell
  m.facets.push_back(extra);
  const Index base = m.facets[0].size();
  const std::vector<FacetCells> adj = facet_cells(m, {base, base + 1});
  ASSERT_EQ(adj.size(), 2u);
  EXPECT_EQ(adj[0].count, 2);
  EXPECT_EQ(adj[0].cell[0], 0);
  EXPECT_EQ(adj[0].cell[1], 1);
  EXPECT_EQ(adj[1].count, 0);
  EXPECT_EQ(adj[1].first(), -1);
  // the interface keeps its order (outward of neither side), the stray facet too
  const Connectivity before = m.facets[1].conn;
  orient_facets_outward(m);
  EXPECT_EQ(m.facets[1].conn, before);
  // orientation against the first cell (0): the edge at x = 0.5 listed downward has normal -x,
  // i.e. into cell 0
  const std::vector<double> s = outward_signs(m, {base, base + 1});
  EXPECT_EQ(s[0], -1.0);
  EXPECT_EQ(s[1], 1.0);  // no cell: +1
  EXPECT_THROW(facet_orientation(m), InputError);
}

TEST(Topology, FacetNodesSortedUnique) {
  const Mesh m = box(2, false);
  const std::vector<Index> n = facet_nodes(m, boundary_facets(m, m.boundaries.begin()->first));
  ASSERT_FALSE(n.empty());
  for (std::size_t i = 1; i < n.size(); ++i) EXPECT_LT(n[i - 1], n[i]);
}

TEST(Orientation, BoxFacetsAreOutwardAndReversedOnesAreRestored) {
  for (const Case& c : kCases) {
    Mesh m = box(c.dim, c.simplex);
    EXPECT_EQ(inward_facets(m), 0) << c.name;
    for (double s : facet_orientation(m)) EXPECT_EQ(s, 1.0) << c.name;
    reverse_facets(m);
    EXPECT_EQ(inward_facets(m), m.num_facets()) << c.name;
    for (double s : facet_orientation(m)) EXPECT_EQ(s, -1.0) << c.name;
    orient_facets_outward(m);
    EXPECT_EQ(inward_facets(m), 0) << c.name;
    for (double s : facet_orientation(m)) EXPECT_EQ(s, 1.0) << c.name;
  }
}

TEST(Orientation, InvertedCellsAreRenumberedPositive) {
  for (const Case& c : kCases) {
    Mesh m = box(c.dim, c.simplex);
    CellBlock& b = m.cells[0];
    for (Index r = 0; r < b.size(); r += 2) {  // invert every other cell
      Index* n = b.conn.row(r).data();
      if (b.type == CellType::Hexahedron)
        for (int k = 0; k < 4; ++k) std::swap(n[k], n[k + 4]);
      else if (b.type == CellType::Quadrilateral)
        std::swap(n[1], n[3]);
      else
        std::swap(n[0], n[1]);
    }
    int negative = 0;
    for (Index r = 0; r < b.size(); ++r) negative += signed_measure(m.points, b.type, b.conn.row(r).data()) < 0;
    EXPECT_EQ(negative, (b.size() + 1) / 2) << c.name;
    EXPECT_THROW(validate_mesh(m, c.name), InputError) << c.name;
    orient_cells_positive(m.points, b);
    for (Index r = 0; r < b.size(); ++r)
      EXPECT_GT(signed_measure(m.points, b.type, b.conn.row(r).data()), 0) << c.name << " cell " << r;
    EXPECT_NO_THROW(validate_mesh(m, c.name)) << c.name;
  }
}

TEST(Lookup, ReturnsTheSetAndNamesTheKnownOnesWhenAbsent) {
  const Mesh m = box(3, false);
  std::string known;
  for (const auto& [name, ids] : m.boundaries) known += (known.empty() ? "" : ", ") + name;
  ASSERT_GE(m.boundaries.size(), 6u);
  for (const auto& [name, ids] : m.boundaries) EXPECT_EQ(&boundary_facets(m, name), &ids);
  EXPECT_EQ(&region_cells(m, "domain"), &m.regions.at("domain"));
  try {
    boundary_facets(m, "nope");
    FAIL() << "no error for an unknown boundary";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown boundary 'nope' (known: " + known + ")");
  }
  try {
    region_cells(m, "solid", "in.h5");
    FAIL() << "no error for an unknown region";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in.h5: unknown region 'solid' (known: domain)");
  }
  Mesh empty;
  try {
    boundary_facets(empty, "top");
    FAIL() << "no error for a mesh without boundaries";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown boundary 'top' (known: none)");
  }
}
