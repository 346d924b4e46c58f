// gmsh .msh reader: shipped meshes (data/meshes, made by data/meshes/make_meshes.sh) in MSH 2.2
// ASCII and binary, 4.1 ASCII and binary; hand-written files for the mapping rules; malformed inputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "io/gmsh_reader.hpp"
#include "mesh/validate.hpp"

using namespace fracfsi;

namespace {

std::string data_path(const std::string& file) { return std::string(FRACFSI_SOURCE_DIR) + "/data/meshes/" + file; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file in the test temp dir, unique per test and process (ctest runs tests in parallel).
std::string write_temp(const std::string& label, const std::string& content) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string path =
      ::testing::TempDir() + "fracfsi_gmsh_" + info->name() + "_" + std::to_string(getpid()) + "_" + label + ".msh";
  for (char& c : path)
    if (c == '/' && &c > path.data() + ::testing::TempDir().size()) c = '_';
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// Length / area / volume of row r of a block, from the coordinates.
double measure(const Mesh& m, const CellBlock& b, Index r) {
  auto P = [&](int a) { return Eigen::Vector3d(m.points.row(b.conn(r, a)).transpose()); };
  auto tet = [&](int a, int c, int d, int e) { return (P(c) - P(a)).dot((P(d) - P(a)).cross(P(e) - P(a))) / 6.0; };
  switch (b.type) {
    case CellType::Line: return (P(1) - P(0)).norm();
    case CellType::Triangle: return 0.5 * (P(1) - P(0)).cross(P(2) - P(0)).norm();
    case CellType::Quadrilateral: return 0.5 * (P(2) - P(0)).cross(P(3) - P(1)).norm();
    case CellType::Tetrahedron: return tet(0, 1, 2, 3);
    case CellType::Hexahedron:  // six tets around the 0-6 diagonal (exact for planar faces)
      return tet(0, 1, 2, 6) + tet(0, 2, 3, 6) + tet(0, 3, 7, 6) + tet(0, 7, 4, 6) + tet(0, 4, 5, 6) + tet(0, 5, 1, 6);
    default: return 0;
  }
}

// Signed area (2D) / volume (3D) of a cell: positive when the cell is positively oriented.
double signed_measure(const Mesh& m, const CellBlock& b, Index r) {
  if (m.dim == 3) return measure(m, b, r);
  auto P = [&](int a) { return m.points.row(b.conn(r, a)); };
  double s = 0;
  const int n = int(b.conn.cols());
  for (int k = 0; k < n; ++k) s += P(k)(0) * P((k + 1) % n)(1) - P((k + 1) % n)(0) * P(k)(1);
  return 0.5 * s;
}

// Facets on exactly one cell whose right-hand-rule normal points into that cell.
int inward_boundary_facets(const Mesh& m) {
  auto P = [&](Index n) { return Eigen::Vector3d(m.points.row(n).transpose()); };
  int inward = 0;
  for (const auto& fb : m.facets)
    for (Index r = 0; r < fb.size(); ++r) {
      const CellBlock* cb = nullptr;
      Index cell = -1;
      int on = 0;
      for (const auto& b : m.cells)
        for (Index c = 0; c < b.size(); ++c) {
          int shared = 0;
          for (Index a = 0; a < fb.conn.cols(); ++a)
            for (Index k = 0; k < b.conn.cols(); ++k) shared += b.conn(c, k) == fb.conn(r, a);
          if (shared == fb.conn.cols()) ++on, cb = &b, cell = c;
        }
      if (on != 1) continue;
      Eigen::Vector3d cc = Eigen::Vector3d::Zero(), fc = Eigen::Vector3d::Zero();
      for (Index k = 0; k < cb->conn.cols(); ++k) cc += P(cb->conn(cell, k)) / double(cb->conn.cols());
      for (Index a = 0; a < fb.conn.cols(); ++a) fc += P(fb.conn(r, a)) / double(fb.conn.cols());
      const Eigen::Vector3d t = P(fb.conn(r, 1)) - P(fb.conn(r, 0));
      const Eigen::Vector3d n =
          fb.type == CellType::Line ? Eigen::Vector3d(t.y(), -t.x(), 0) : t.cross(P(fb.conn(r, 2)) - P(fb.conn(r, 1)));
      inward += n.dot(fc - cc) < 0;
    }
  return inward;
}

double total(const Mesh& m, const std::vector<CellBlock>& blocks, const std::vector<Index>* ids = nullptr) {
  double s = 0;
  auto add = [&](Index id) {
    for (const auto& b : blocks) {
      if (id < b.size()) {
        s += &blocks == &m.cells ? signed_measure(m, b, id) : measure(m, b, id);
        return;
      }
      id -= b.size();
    }
    ADD_FAILURE() << "id out of range";
  };
  if (ids) {
    for (Index id : *ids) add(id);
  } else {
    Index n = 0;
    for (const auto& b : blocks) n += b.size();
    for (Index id = 0; id < n; ++id) add(id);
  }
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT AN InputError: ") + e.what();
  }
  return "NO ERROR";
}

// read_gmsh(path) must throw an InputError naming the file and containing every `parts`.
void expect_input_error(const std::string& path, const std::vector<std::string>& parts) {
  const std::string msg = error_of([&] { read_gmsh(path); });
  EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << "message does not start with the file name: " << msg;
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

void expect_same(const Mesh& a, const Mesh& b, double tol) {
  ASSERT_EQ(a.dim, b.dim);
  ASSERT_EQ(a.num_points(), b.num_points());
  EXPECT_LE((a.points - b.points).cwiseAbs().maxCoeff(), tol);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (size_t k = 0; k < a.cells.size(); ++k) {
    EXPECT_EQ(a.cells[k].type, b.cells[k].type);
    EXPECT_TRUE(a.cells[k].conn == b.cells[k].conn) << "cell block " << k << " differs";
  }
  ASSERT_EQ(a.facets.size(), b.facets.size());
  for (size_t k = 0; k < a.facets.size(); ++k) {
    EXPECT_EQ(a.facets[k].type, b.facets[k].type);
    EXPECT_TRUE(a.facets[k].conn == b.facets[k].conn) << "facet block " << k << " differs";
  }
  EXPECT_EQ(a.regions, b.regions);
  EXPECT_EQ(a.boundaries, b.boundaries);
}

// ------------------------------------------------------------------------------------------------
// Shipped meshes: expected counts (of the files made by gmsh 4.8.4) and measures (exact geometry).
struct Case {
  std::string stem;
  int dim;
  Index points, cells, facets;
  std::vector<CellType> cell_types;
  CellType facet_type;
  double measure;
  std::map<std::string, std::pair<size_t, double>> regions;     // name -> (count, area/volume)
  std::map<std::string, std::pair<size_t, double>> boundaries;  // name -> (count, length/area)
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"channel2d_tri",
       2,
       56,
       86,
       28,
       {CellType::Triangle},
       CellType::Line,
       2.0,
       {{"fluid", {64, 1.5}}, {"rock", {22, 0.5}}},
       {{"inlet", {4, 1.0}}, {"outlet", {4, 1.0}}, {"walls", {16, 4.0}}, {"top", {8, 2.0}}, {"boundary_42", {4, 1.0}}}},
      {"channel2d_quad",
       2,
       45,
       32,
       24,
       {CellType::Quadrilateral},
       CellType::Line,
       2.0,
       {{"fluid", {32, 2.0}}},
       {{"inlet", {4, 1.0}}, {"outlet", {4, 1.0}}, {"walls", {16, 4.0}}, {"top", {8, 2.0}}}},
      {"box3d_tet",
       3,
       62,
       144,
       116,
       {CellType::Tetrahedron},
       CellType::Triangle,
       2.0,
       {{"fluid", {144, 2.0}}},
       {{"inlet", {14, 1.0}}, {"outlet", {14, 1.0}}, {"walls", {88, 8.0}}, {"top", {22, 2.0}}}},
      {"box3d_hex",
       3,
       45,
       16,
       40,
       {CellType::Hexahedron},
       CellType::Quadrilateral,
       2.0,
       {{"fluid", {16, 2.0}}},
       {{"inlet", {4, 1.0}}, {"outlet", {4, 1.0}}, {"walls", {32, 8.0}}, {"top", {8, 2.0}}}},
  };
  return c;
}

const char* const kEncodings[] = {"v22", "v22bin", "v41", "v41bin"};

class ShippedMesh : public ::testing::TestWithParam<std::tuple<int, int>> {
 protected:
  const Case& c() const { return cases()[size_t(std::get<0>(GetParam()))]; }
  std::string path() const { return data_path(c().stem + "_" + kEncodings[std::get<1>(GetParam())] + ".msh"); }
};

TEST_P(ShippedMesh, CountsNamesAndMeasures) {
  const Mesh m = read_gmsh(path());
  EXPECT_NO_THROW(validate_mesh(m, path()));
  EXPECT_EQ(m.dim, c().dim);
  EXPECT_EQ(m.num_points(), c().points);
  EXPECT_EQ(m.num_cells(), c().cells);
  EXPECT_EQ(m.num_facets(), c().facets);
  ASSERT_EQ(m.cells.size(), c().cell_types.size());
  for (size_t k = 0; k < m.cells.size(); ++k) EXPECT_EQ(m.cells[k].type, c().cell_types[k]);
  ASSERT_EQ(m.facets.size(), 1u);
  EXPECT_EQ(m.facets[0].type, c().facet_type);
  if (m.dim == 2) {
    EXPECT_EQ(m.points.col(2).cwiseAbs().maxCoeff(), 0.0);
  }

  // every cell positively oriented; measures from coordinates
  for (const auto& b : m.cells)
    for (Index r = 0; r < b.size(); ++r) ASSERT_GT(signed_measure(m, b, r), 0) << "cell " << r;
  EXPECT_NEAR(total(m, m.cells), c().measure, 1e-12);
  ASSERT_EQ(m.regions.size(), c().regions.size());
  for (const auto& [name, want] : c().regions) {
    ASSERT_EQ(m.regions.count(name), 1u) << name;
    EXPECT_EQ(m.regions.at(name).size(), want.first) << name;
    EXPECT_NEAR(total(m, m.cells, &m.regions.at(name)), want.second, 1e-12) << name;
  }
  ASSERT_EQ(m.boundaries.size(), c().boundaries.size());
  for (const auto& [name, want] : c().boundaries) {
    ASSERT_EQ(m.boundaries.count(name), 1u) << name;
    const auto& ids = m.boundaries.at(name);
    EXPECT_EQ(ids.size(), want.first) << name;
    EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    EXPECT_NEAR(total(m, m.facets, &ids), want.second, 1e-12) << name;
  }
  // boundary facets outward (gmsh writes the z = 0 face of the boxes inward)
  EXPECT_EQ(inward_boundary_facets(m), 0);
  // every point is used by a cell (facets lie on cells here)
  std::vector<char> used(size_t(m.num_points()), 0);
  for (const auto& b : m.cells)
    for (Index i = 0; i < b.conn.size(); ++i) used[size_t(b.conn.data()[i])] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 1), m.num_points());
  // "top" is a subset of "walls" (an element in two physical groups is in both)
  const auto& walls = m.boundaries.at("walls");
  for (Index f : m.boundaries.at("top")) EXPECT_TRUE(std::binary_search(walls.begin(), walls.end(), f));
}

TEST_P(ShippedMesh, SameAsGmshApi) {
  // the gmsh C++ API as an independent reference reader
  expect_same(read_gmsh(path()), read_gmsh_with_api(path()), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Msh, ShippedMesh, ::testing::Combine(::testing::Range(0, 4), ::testing::Range(0, 4)),
                         [](const ::testing::TestParamInfo<std::tuple<int, int>>& i) {
                           return cases()[size_t(std::get<0>(i.param))].stem + "_" + kEncodings[std::get<1>(i.param)];
                         });

TEST(GmshReader, EncodingsGiveTheSameMesh) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.stem);
    const Mesh v22 = read_gmsh(data_path(c.stem + "_v22.msh"));
    const Mesh v41 = read_gmsh(data_path(c.stem + "_v41.msh"));
    const Mesh bin = read_gmsh(data_path(c.stem + "_v41bin.msh"));
    const Mesh bin22 = read_gmsh(data_path(c.stem + "_v22bin.msh"));
    expect_same(v22, v41, 0.0);
    expect_same(v41, bin, 1e-15);  // ASCII holds 16 significant digits
    expect_same(bin, bin22, 0.0);
  }
}

TEST(GmshReader, TriangulationSatisfiesEuler) {
  // planar triangulation of a disk: F = 2 V - E_boundary - 2
  const Mesh m = read_gmsh(data_path("channel2d_tri_v41.msh"));
  const Index outer =
      Index(m.boundaries.at("inlet").size() + m.boundaries.at("outlet").size() + m.boundaries.at("walls").size());
  EXPECT_EQ(m.num_cells(), 2 * m.num_points() - outer - 2);
}

TEST(GmshReader, StreamAndBytesOverloads) {
  const std::string path = data_path("box3d_hex_v41bin.msh");
  std::ifstream in(path, std::ios::binary);
  expect_same(read_gmsh(in, "stream.msh"), read_gmsh(path), 0.0);
  expect_same(read_gmsh_bytes(slurp(path), "bytes.msh"), read_gmsh(path), 0.0);
}

// ------------------------------------------------------------------------------------------------
// Hand-written files: mapping rules.

// Sparse node tags, an unused node (90), a surface in two physical groups (one unnamed), a named
// boundary with a space in its name.
const std::string kSmall41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
1 1 "no slip"
2 7 "fluid"
$EndPhysicalNames
$Entities
0 1 1 0
3 0 0 0 1 0 0 1 1 0
5 0 0 0 1 1 0 2 7 8 0
$EndEntities
$Nodes
1 5 10 90
2 5 0 5
10
20
30
40
90
0 0 0
1 0 0
1 1 0
0 1 0
5 5 0
$EndNodes
$Elements
2 3 1 3
2 5 2 2
1 10 20 30
2 10 30 40
1 3 1 1
3 10 20
$EndElements
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(GmshReader, SparseTagsUnusedNodesAndGroups) {
  const Mesh m = read_gmsh_bytes(kSmall41, "small.msh");
  EXPECT_EQ(m.dim, 2);
  ASSERT_EQ(m.num_points(), 4);  // node 90 is not used by any element
  Points want(4, 3);
  want << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  EXPECT_EQ(m.points, want);
  ASSERT_EQ(m.cells.size(), 1u);
  Connectivity tri(2, 3);
  tri << 0, 1, 2, 0, 2, 3;
  EXPECT_EQ(m.cells[0].conn, tri);
  ASSERT_EQ(m.facets.size(), 1u);
  EXPECT_EQ(m.facets[0].type, CellType::Line);
  EXPECT_EQ(m.regions, (std::map<std::string, std::vector<Index>>{{"fluid", {0, 1}}, {"region_8", {0, 1}}}));
  EXPECT_EQ(m.boundaries, (std::map<std::string, std::vector<Index>>{{"no slip", {0}}}));
  // the boundary line is oriented outward (counter-clockwise around the domain) even if the file
  // lists it the other way
  Connectivity line(1, 2);
  line << 0, 1;
  EXPECT_EQ(m.facets[0].conn, line);
  EXPECT_EQ(read_gmsh_bytes(replace(kSmall41, "3 10 20\n", "3 20 10\n"), "flipped.msh").facets[0].conn, line);
}

TEST(GmshReader, NoPhysicalGroupsGiveDomain) {
  // MSH 4.1 without $Entities (as meshio writes it) and MSH 2.2 without tags
  std::string s = kSmall41;
  s.erase(s.find("$PhysicalNames"), s.find("$Nodes") - s.find("$PhysicalNames"));
  const Mesh m = read_gmsh_bytes(s, "nogroups.msh");
  EXPECT_EQ(m.regions, (std::map<std::string, std::vector<Index>>{{"domain", {0, 1}}}));
  EXPECT_TRUE(m.boundaries.empty());
  EXPECT_EQ(m.num_facets(), 1);

  const std::string v2 =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
      "$Elements\n1\n1 2 0 1 2 3\n$EndElements\n";
  const Mesh m2 = read_gmsh_bytes(v2, "v2.msh");
  EXPECT_EQ(m2.regions, (std::map<std::string, std::vector<Index>>{{"domain", {0}}}));
}

TEST(GmshReader, Msh2CopiesPerPhysicalGroupAreMerged) {
  const std::string v2 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
3
1 1 "walls"
1 2 "top"
2 3 "fluid"
$EndPhysicalNames
$Nodes
4
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
$EndNodes
$Elements
6
1 1 2 1 1 1 2
2 1 2 1 3 3 4
3 1 2 2 3 3 4
4 2 2 3 1 1 2 3
5 2 2 3 1 1 3 4
6 15 2 9 1 1
$EndElements
)";
  const Mesh m = read_gmsh_bytes(v2, "dup.msh");
  EXPECT_EQ(m.num_facets(), 2);  // element 3 is element 2 again, in another group
  EXPECT_EQ(m.boundaries, (std::map<std::string, std::vector<Index>>{{"walls", {0, 1}}, {"top", {1}}}));
  EXPECT_EQ(m.regions, (std::map<std::string, std::vector<Index>>{{"fluid", {0, 1}}}));
}

TEST(GmshReader, MixedTrianglesAndQuadrilaterals) {
  const std::string v2 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
5
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
5 2 0 0
$EndNodes
$Elements
2
7 3 2 4 1 1 2 3 4
8 2 2 5 1 2 5 3
$EndElements
)";
  const Mesh m = read_gmsh_bytes(v2, "mixed.msh");
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_EQ(m.cells[0].type, CellType::Triangle);  // blocks in CellType order, not file order
  EXPECT_EQ(m.cells[1].type, CellType::Quadrilateral);
  EXPECT_EQ(m.regions, (std::map<std::string, std::vector<Index>>{{"region_4", {1}}, {"region_5", {0}}}));
  EXPECT_NEAR(total(m, m.cells), 1.5, 1e-15);
}

TEST(GmshReader, InvertedCellsAreReoriented) {
  const std::string tri =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n"
      "$EndNodes\n$Elements\n2\n1 2 0 1 3 2\n2 3 0 1 4 3 2\n$EndElements\n";
  const std::string tet =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
      "$EndNodes\n$Elements\n1\n1 4 0 1 3 2 4\n$EndElements\n";
  std::string hex = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n";
  const int xyz[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int k = 0; k < 8; ++k)
    hex += std::to_string(k + 1) + " " + std::to_string(xyz[k][0]) + " " + std::to_string(xyz[k][1]) + " " +
           std::to_string(xyz[k][2]) + "\n";
  hex += "$EndNodes\n$Elements\n1\n1 5 0 5 6 7 8 1 2 3 4\n$EndElements\n";  // top layer first: inverted
  for (const auto& [label, s] : {std::make_pair("tri", tri), std::make_pair("tet", tet), std::make_pair("hex", hex)}) {
    SCOPED_TRACE(label);
    const Mesh m = read_gmsh_bytes(s, "inverted.msh");
    for (const auto& b : m.cells)
      for (Index r = 0; r < b.size(); ++r) EXPECT_GT(signed_measure(m, b, r), 0);
    EXPECT_NO_THROW(validate_mesh(m, "inverted.msh"));
  }
}

TEST(GmshReader, PlanarZNoiseIsZeroedButSurfaceMeshIsRejected) {
  const Mesh m = read_gmsh_bytes(replace(kSmall41, "\n1 1 0\n", "\n1 1 1e-12\n"), "noise.msh");
  EXPECT_EQ(m.points.col(2).cwiseAbs().maxCoeff(), 0.0);
  const std::string path = write_temp("tilted", replace(kSmall41, "\n1 1 0\n", "\n1 1 0.5\n"));
  expect_input_error(path, {"2D mesh", "z = 0", "0.5"});
}

TEST(GmshReader, SkipsUnknownSectionsAndAcceptsCrlf) {
  std::string s = replace(kSmall41, "$Nodes\n", "$Comments\nanything $Nodes 1 2\n$EndComments\n$Nodes\n");
  s += "$NodeData\n1\n\"p\"\n1\n0.0\n3\n0\n1\n5\n10 1.0\n20 2.0\n30 3.0\n40 4.0\n90 5.0\n$EndNodeData\n";
  const Mesh ref = read_gmsh_bytes(kSmall41, "a.msh");
  expect_same(read_gmsh_bytes(s, "sections.msh"), ref, 0.0);
  std::string crlf;
  for (char c : kSmall41) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  expect_same(read_gmsh_bytes(crlf, "crlf.msh"), ref, 0.0);
}

// MSH 2.2 binary built byte by byte, in either byte order (the reader detects it from the int 1).
std::string binary22(bool big_endian, double z) {
  std::string s = "$MeshFormat\n2.2 1 8\n";
  auto put = [&](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big_endian) std::reverse(b.begin(), b.end());  // the test host is little-endian
    s += b;
  };
  auto i32 = [&](std::int32_t v) { put(&v, 4); };
  auto f64 = [&](double v) { put(&v, 8); };
  i32(1);
  s += "\n$EndMeshFormat\n$Nodes\n3\n";
  const double xyz[3][3] = {{0, 0, z}, {2, 0, z}, {0, 1, z}};
  for (int k = 0; k < 3; ++k) {
    i32(k + 1);
    for (double x : xyz[k]) f64(x);
  }
  s += "\n$EndNodes\n$Elements\n1\n";
  for (std::int32_t v : {2, 1, 2, 7, 5, 7, 1, 2, 3}) i32(v);  // type 2, 1 element, 2 tags; tag 7, phys 5 ...
  s += "\n$EndElements\n";
  return s;
}

TEST(GmshReader, BinaryOfEitherByteOrder) {
  const Mesh le = read_gmsh_bytes(binary22(false, 0), "le.msh");
  const Mesh be = read_gmsh_bytes(binary22(true, 0), "be.msh");
  expect_same(le, be, 0.0);
  EXPECT_EQ(le.regions, (std::map<std::string, std::vector<Index>>{{"region_5", {0}}}));
  EXPECT_NEAR(total(le, le.cells), 1.0, 1e-15);
  const std::string msg = error_of([&] { read_gmsh_bytes(binary22(true, std::nan("")), "be.msh"); });
  EXPECT_NE(msg.find("be.msh: byte "), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

// ------------------------------------------------------------------------------------------------
// Malformed inputs: InputError naming the file (and the line, where there is one).

TEST(GmshReaderErrors, MissingFile) {
  const std::string path = ::testing::TempDir() + "fracfsi_no_such_file.msh";
  expect_input_error(path, {"cannot open"});
  expect_input_error(::testing::TempDir(), {"directory"});
}

TEST(GmshReaderErrors, EmptyFile) { expect_input_error(write_temp("empty", ""), {"line 1", "$MeshFormat"}); }

TEST(GmshReaderErrors, TruncatedFile) {
  const std::string s = slurp(data_path("channel2d_tri_v41.msh"));
  expect_input_error(write_temp("half", s.substr(0, s.size() / 2)), {"line ", "end of file"});
  expect_input_error(write_temp("noend", s.substr(0, s.rfind("$EndElements"))), {"$EndElements"});
  expect_input_error(write_temp("cutbin", slurp(data_path("box3d_hex_v41bin.msh")).substr(0, 3000)), {"byte "});
}

TEST(GmshReaderErrors, EveryTruncationIsAnInputError) {
  for (const auto& c : cases())
    for (const char* enc : kEncodings) {
      const std::string name = c.stem + "_" + enc + ".msh";
      const std::string s = slurp(data_path(name));
      const size_t end = s.rfind("$End") + 4;  // cutting inside the last "$End..." keeps it malformed
      for (size_t n = 0; n < end; n += 7) {
        const std::string msg = error_of([&] { read_gmsh_bytes(std::string_view(s).substr(0, n), name); });
        ASSERT_EQ(msg.rfind(name + ": ", 0), 0u) << "cut at " << n << ": " << msg;
      }
    }
}

TEST(GmshReaderErrors, CorruptBytesNeverCrash) {
  // every byte of a binary and an ASCII file overwritten in turn: a mesh or an InputError
  for (const char* file : {"channel2d_quad_v41bin.msh", "channel2d_quad_v22bin.msh", "channel2d_quad_v22.msh"}) {
    const std::string s = slurp(data_path(file));
    for (size_t i = 0; i < s.size(); ++i)
      for (char c : {'\xff', '9', '\0'}) {
        std::string t = s;
        t[i] = c;
        const std::string msg = error_of([&] { read_gmsh_bytes(t, file); });
        ASSERT_TRUE(msg == "NO ERROR" || msg.rfind(std::string(file) + ": ", 0) == 0) << "byte " << i << ": " << msg;
      }
  }
}

TEST(GmshReaderErrors, Garbage) {
  expect_input_error(write_temp("text", "hello world\n"), {"line 1", "$MeshFormat", "'hello'"});
  std::mt19937 rng(7);
  std::string bytes(4096, '\0');
  for (char& c : bytes) c = char(rng() & 0xff);
  expect_input_error(write_temp("random", bytes), {"$MeshFormat"});
  expect_input_error(write_temp("geo", slurp(data_path("box3d_hex.geo"))), {"$MeshFormat"});
  expect_input_error(write_temp("binheader", "$MeshFormat\n4.1 1 8\nXXXX\n$EndMeshFormat\n"), {"endianness"});
}

TEST(GmshReaderErrors, UnsupportedVersion) {
  expect_input_error(write_temp("v40", replace(kSmall41, "4.1 0 8", "4.0 0 8")), {"line 2", "unsupported MSH version"});
  expect_input_error(write_temp("v3", replace(kSmall41, "4.1 0 8", "3 0 8")), {"unsupported MSH version '3'"});
  expect_input_error(write_temp("vx", replace(kSmall41, "4.1 0 8", "four 0 8")), {"expected the MSH version"});
  expect_input_error(write_temp("ds", replace(kSmall41, "4.1 0 8", "4.1 1 4")), {"data size 4"});
}

TEST(GmshReaderErrors, UnknownElementType) {
  expect_input_error(write_temp("t999", replace(kSmall41, "2 5 2 2\n", "2 5 999 2\n")),
                     {"line 30", "unknown element type 999"});
}

TEST(GmshReaderErrors, UnsupportedElementTypesAreNamed) {
  const std::string head =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n6\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 .5 0 0\n"
      "5 .5 .5 0\n6 0 .5 0\n$EndNodes\n$Elements\n1\n";
  expect_input_error(write_temp("tri6", head + "1 9 0 1 2 3 4 5 6\n$EndElements\n"),
                     {"line 15", "element 1", "Triangle 6", "order 2"});
  expect_input_error(write_temp("prism", head + "1 6 0 1 2 3 4 5 6\n$EndElements\n"), {"Prism 6"});
  expect_input_error(write_temp("polygon", head + "1 34 0 1 2 3\n$EndElements\n"), {"Polygon"});
  // 1D meshes are not fracfsi meshes
  expect_input_error(write_temp("lines", head + "1 1 0 1 2\n$EndElements\n"), {"no 2D or 3D elements"});
  // lower-dimensional unsupported elements are ignored (a 2nd-order edge in a 3D mesh would be)
  EXPECT_NO_THROW(read_gmsh_bytes(
      replace(head, "$Elements\n1\n", "$Elements\n2\n") + "1 2 0 1 2 3\n2 15 0 6\n$EndElements\n", "point.msh"));
}

TEST(GmshReaderErrors, NodeIndexOutOfRange) {
  expect_input_error(write_temp("node41", replace(kSmall41, "2 10 30 40\n", "2 10 30 41\n")),
                     {"line 32", "element 2 refers to node 41", "$Nodes does not define"});
  const std::string v2 =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
      "$Elements\n1\n1 2 0 1 2 4\n$EndElements\n";
  expect_input_error(write_temp("node22", v2), {"line 12", "refers to node 4"});
  expect_input_error(write_temp("neg", replace(v2, "1 2 4", "1 2 -3")), {"line 12", "node 3 of element 1"});
}

TEST(GmshReaderErrors, NonFiniteCoordinate) {
  expect_input_error(write_temp("nan", replace(kSmall41, "\n1 1 0\n", "\n1 nan 0\n")),
                     {"line 24", "node 30", "coordinate 2", "not finite"});
  expect_input_error(write_temp("inf", replace(kSmall41, "\n1 1 0\n", "\n1 1 -inf\n")), {"line 24", "not finite"});
  expect_input_error(write_temp("big", replace(kSmall41, "\n1 1 0\n", "\n1 1e999 0\n")), {"line 24", "floating-point"});
}

TEST(GmshReaderErrors, BadCounts) {
  // bogus counts are caught before anything is allocated for them
  expect_input_error(write_temp("huge", replace(kSmall41, "1 5 10 90\n", "1 1000000000000000000 10 90\n")),
                     {"line 15", "number of nodes", "at most"});
  expect_input_error(write_temp("neg", replace(kSmall41, "1 5 10 90\n", "1 -5 10 90\n")),
                     {"line 15", "number of nodes"});
  expect_input_error(write_temp("short", replace(kSmall41, "1 5 10 90\n", "1 6 10 90\n")), {"announces 6 nodes"});
  expect_input_error(write_temp("long", replace(kSmall41, "1 5 10 90\n", "1 4 10 90\n")),
                     {"line 16", "the header announces 4 nodes"});
  expect_input_error(write_temp("elems", replace(kSmall41, "2 3 1 3\n", "2 4 1 3\n")), {"announces 4 elements"});
  expect_input_error(write_temp("names", replace(kSmall41, "$PhysicalNames\n2\n", "$PhysicalNames\n3\n")),
                     {"line 8", "'$EndPhysicalNames'"});
  expect_input_error(write_temp("ents", replace(kSmall41, "0 1 1 0\n", "0 1 99999 0\n")),
                     {"number of entities of dimension 2"});
}

TEST(GmshReaderErrors, StructuralErrors) {
  expect_input_error(write_temp("noelems", kSmall41.substr(0, kSmall41.find("$Elements"))), {"$Elements section"});
  expect_input_error(write_temp("noendnodes", replace(kSmall41, "$EndNodes\n", "")), {"'$EndNodes'", "'$Elements'"});
  expect_input_error(write_temp("twice", replace(kSmall41, "30\n40\n", "30\n30\n")),
                     {"line 20: node 30 is defined twice (first at line 19)"});
  expect_input_error(write_temp("stray", kSmall41 + "junk\n"), {"section header", "'junk'"});
  expect_input_error(write_temp("dupsec", kSmall41 + "$Nodes\n"), {"second $Nodes"});
  expect_input_error(
      write_temp("part", replace(kSmall41, "$Nodes\n", "$PartitionedEntities\n$EndPartitionedEntities\n$Nodes\n")),
      {"partitioned"});
  expect_input_error(write_temp("quote", replace(kSmall41, "\"fluid\"", "\"fluid")), {"closing '\"'"});
  expect_input_error(write_temp("unterminated", kSmall41 + "$NodeData\n1\n"), {"'$EndNodeData'"});
  expect_input_error(write_temp("dim", replace(kSmall41, "2 5 2 2\n", "3 5 2 2\n")), {"entity dimension 3"});
  expect_input_error(write_temp("repeat", replace(kSmall41, "2 10 30 40\n", "2 10 30 10\n")), {"lists node 10 twice"});
}

// ------------------------------------------------------------------------------------------------
// A mesh from outside (tests/io/test_meshio_convert.py): FRACFSI_MSH=path and the expected values
// FRACFSI_EXPECT_{DIM,POINTS,CELLS,FACETS,MEASURE,REGIONS} (REGIONS: "name=count,name=count").
TEST(GmshReaderExternal, ReadsFileFromEnvironment) {
  const char* path = std::getenv("FRACFSI_MSH");
  if (!path) GTEST_SKIP() << "FRACFSI_MSH not set";
  const Mesh m = read_gmsh(path);
  EXPECT_NO_THROW(validate_mesh(m, path));
  auto expect = [](const char* var) -> const char* { return std::getenv(var); };
  if (auto v = expect("FRACFSI_EXPECT_DIM")) {
    EXPECT_EQ(m.dim, std::atoi(v));
  }
  if (auto v = expect("FRACFSI_EXPECT_POINTS")) {
    EXPECT_EQ(m.num_points(), std::atoll(v));
  }
  if (auto v = expect("FRACFSI_EXPECT_CELLS")) {
    EXPECT_EQ(m.num_cells(), std::atoll(v));
  }
  if (auto v = expect("FRACFSI_EXPECT_FACETS")) {
    EXPECT_EQ(m.num_facets(), std::atoll(v));
  }
  if (auto v = expect("FRACFSI_EXPECT_MEASURE")) {
    EXPECT_NEAR(total(m, m.cells), std::atof(v), 1e-9 * std::atof(v));
  }
  if (auto v = expect("FRACFSI_EXPECT_REGIONS")) {
    std::map<std::string, size_t> want, got;
    std::stringstream ss(v);
    for (std::string item; std::getline(ss, item, ',');) {
      const auto eq = item.find('=');
      ASSERT_NE(eq, std::string::npos) << item;
      want[item.substr(0, eq)] = size_t(std::stoull(item.substr(eq + 1)));
    }
    for (const auto& [name, ids] : m.regions) got[name] = ids.size();
    EXPECT_EQ(got, want);
  }
  for (const auto& b : m.cells)
    for (Index r = 0; r < b.size(); ++r) ASSERT_GT(signed_measure(m, b, r), 0) << "cell " << r;
}

}  // namespace
