// OutputFile, fields, operators and results round trips; writes sample files for the Python
// reader tests (test_xdmf_readers.py) into $FRACFSI_SAMPLES when set.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "io/output_file.hpp"
#include "mesh/box.hpp"

using namespace fracfsi;

namespace {

std::string dir() {
  const char* d = std::getenv("FRACFSI_SAMPLES");
  return d ? d : ".";
}

bool exists(const std::string& p) { return std::ifstream(p).good(); }

Field point_field(const Mesh& m, const std::string& name, int comps, const char* units) {
  Field f;
  f.name = name, f.units = units, f.location = Location::Point;
  f.values.resize(m.num_points(), comps);
  for (Index i = 0; i < m.num_points(); ++i)
    for (int c = 0; c < comps; ++c) f.values(i, c) = m.points(i, 0) + 10 * c + m.points(i, 1);
  return f;
}

Field cell_field(const Mesh& m, const std::string& name, int comps) {
  Field f;
  f.name = name, f.units = "Pa", f.location = Location::Cell;
  f.values.resize(m.num_cells(), comps);
  for (Index i = 0; i < m.num_cells(); ++i)
    for (int c = 0; c < comps; ++c) f.values(i, c) = double(i) + c;
  return f;
}

void write_sample(const std::string& name, const BoxSpec& spec) {
  Mesh m = make_box(spec);
  OutputFile out(dir() + "/" + name + ".h5");
  write_mesh(out.h5(), m);
  write_field(out.h5(), point_field(m, "pressure", 1, "Pa"));
  write_field(out.h5(), point_field(m, "velocity", spec.dim, "m/s"));
  write_field(out.h5(), cell_field(m, "von_mises", 1));
  write_field(out.h5(), cell_field(m, "stress", spec.dim == 3 ? 6 : 3));
  CsrMatrix T(m.num_points(), m.num_points());
  T.setIdentity();
  write_operator(out.h5(), "T", T, {"nodes", "nodes", {}, {}});
  write_result(out.h5(), "force/solid", {1.0, 2.0, 3.0}, "N");
  Provenance p;
  p.tool = "test_output_file";
  p.command = "test_output_file " + name;
  out.commit(p);
}

}  // namespace

TEST(OutputFile, WritesSamplesWithSidecars) {
  write_sample("quad2d", {2, {0, 0, 0}, {2, 1, 0}, {4, 2, 1}, false});
  write_sample("tri2d", {2, {0, 0, 0}, {2, 1, 0}, {4, 2, 1}, true});
  write_sample("hex3d", {3, {0, 0, 0}, {1, 1, 1}, {2, 3, 2}, false});
  write_sample("tet3d", {3, {0, 0, 0}, {1, 1, 1}, {2, 2, 2}, true});
  for (const char* n : {"quad2d", "tri2d", "hex3d", "tet3d"}) {
    EXPECT_TRUE(exists(dir() + "/" + n + ".h5"));
    EXPECT_TRUE(exists(dir() + "/" + n + ".xdmf"));
    EXPECT_TRUE(exists(dir() + "/" + n + "_boundaries.xdmf"));
  }
}

TEST(OutputFile, RoundTripMeshFieldsOperators) {
  BoxSpec s{3, {0, 0, 0}, {1, 2, 3}, {2, 2, 3}, true};
  Mesh m = make_box(s);
  const std::string path = dir() + "/roundtrip.h5";
  {
    OutputFile out(path);
    write_mesh(out.h5(), m);
    write_field(out.h5(), point_field(m, "velocity", 3, "m/s"));
    CsrMatrix A(3, 5);
    A.insert(0, 1) = 2.5;
    A.insert(2, 4) = -1;
    write_operator(out.h5(), "B", A, {"rows", "cols", {{"note", "x"}}, {{"pairs", 7}}});
    out.commit(Provenance{"t", "t", {}, {}});
  }
  auto f = h5::File::open_read(path);
  Mesh r = read_mesh_h5(f);
  EXPECT_EQ(r.dim, 3);
  EXPECT_EQ(r.points, m.points);
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0].conn, m.cells[0].conn);
  EXPECT_EQ(r.regions, m.regions);
  EXPECT_EQ(r.boundaries, m.boundaries);
  ASSERT_EQ(r.facets.size(), 1u);
  EXPECT_EQ(r.facets[0].conn, m.facets[0].conn);
  Field v = read_field(f, "velocity", r);
  EXPECT_EQ(v.values, point_field(m, "velocity", 3, "m/s").values);
  EXPECT_EQ(v.units, "m/s");
  CsrMatrix B = read_operator(f, "B");
  EXPECT_EQ(B.rows(), 3);
  EXPECT_EQ(B.cols(), 5);
  EXPECT_EQ(B.coeff(0, 1), 2.5);
  EXPECT_EQ(B.coeff(2, 4), -1);
  EXPECT_EQ(B.nonZeros(), 2);
  EXPECT_THROW(read_field(f, "nothing", r), InputError);
  EXPECT_THROW(region_cells(r, "nothing", path), InputError);
  EXPECT_THROW(boundary_facets(r, "nothing", path), InputError);
  EXPECT_NO_THROW(boundary_facets(r, "left", path));
}

TEST(OutputFile, UncommittedLeavesNothing) {
  const std::string path = dir() + "/aborted.h5";
  {
    OutputFile out(path);
    write_mesh(out.h5(), make_box({2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1}, false}));
  }  // destroyed without commit, as when a tool throws
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(dir() + "/aborted.xdmf"));
}

TEST(OutputFile, RefusesNaNField) {
  Mesh m = make_box({2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1}, false});
  OutputFile out(dir() + "/nan.h5");
  Field f = point_field(m, "p", 1, "Pa");
  f.values(2, 0) = std::nan("");
  EXPECT_THROW(write_field(out.h5(), f), SolverError);
}
