// OutputFile, fields, operators and results round trips; writes sample files for the Python
// reader tests (test_xdmf_readers.py) into $FRACFSI_SAMPLES when set.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "io/h5file.hpp"
#include "io/output_file.hpp"
#include "io/temp_files.hpp"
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

// ---- the output set, temporaries and their clean-up (issue 16: outputs atomic in every case) ----
namespace {
std::string fresh_dir(const std::string& name) {
  const std::string d = dir() + "/" + name;
  if (std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str()) != 0)
    throw std::runtime_error("cannot make the scratch directory " + d);
  return d;
}
void touch(const std::string& p) { std::ofstream(p) << "x"; }
std::string host() {
  char h[256] = {0};
  gethostname(h, sizeof h - 1);
  for (char* c = h; *c; ++c)
    if (*c == '/' || *c == '.') *c = '_';
  return h;
}
Mesh unit_square() { return make_box({2, {0, 0, 0}, {1, 1, 0}, {1, 1, 1}, false}); }
}  // namespace

TEST(OutputSet, RefusesOutputsThatNameTheSameFileOrSidecar) {
  const std::string d = fresh_dir("outset_same");
  EXPECT_THROW(validate_output_paths({{"--output", d + "/a.h5"}, {"--solid-output", d + "/a.h5"}}), UsageError);
  EXPECT_THROW(validate_output_paths({{"--output", d + "/a.h5"}, {"--solid-output", d + "/./a.h5"}}), UsageError);
  // a.h5 and a.hdf5 share the sidecar a.xdmf
  EXPECT_THROW(validate_output_paths({{"--output", d + "/a.h5"}, {"--solid-output", d + "/a.hdf5"}}), UsageError);
  EXPECT_NO_THROW(validate_output_paths({{"--output", d + "/a.h5"}, {"--solid-output", d + "/b.h5"}}));
  try {
    validate_output_paths({{"--output", d + "/a.h5"}, {"--solid-output", d + "/a.h5"}});
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--solid-output"), std::string::npos) << e.what();
  }
}

TEST(OutputSet, RefusesDirectoriesMissingDirectoriesAndSiblingSidecars) {
  const std::string d = fresh_dir("outset_paths");
  EXPECT_THROW(validate_output_paths({{"--output", d}}), UsageError);
  EXPECT_THROW(validate_output_paths({{"--fluid-mesh", d + "/nosuchdir/f.h5"}}), InputError);
  touch(d + "/x.h5");
  EXPECT_THROW(validate_output_paths({{"--output", d + "/x_boundaries.h5"}}), UsageError);  // x.h5's sidecar
  EXPECT_THROW(validate_output_paths({{"--output", d + "/x_fluid.h5"}}), UsageError);
  EXPECT_NO_THROW(validate_output_paths({{"--output", d + "/y_boundaries.h5"}}));  // no y.h5
}

// Nothing of the set is renamed into place until all are written.
TEST(OutputSet, CommitsAllOrNothing) {
  const std::string d = fresh_dir("outset_commit");
  touch(d + "/a.h5");  // an earlier result that a failed run must leave as it is
  {
    OutputSet outs({{"--output", d + "/a.h5"}, {"--solid-output", d + "/b.h5"}});
    write_mesh(outs.open(d + "/a.h5").h5(), unit_square());
    // the run fails before b.h5 is complete: the set is destroyed uncommitted
  }
  EXPECT_EQ(std::ifstream(d + "/a.h5").get(), 'x');
  EXPECT_FALSE(exists(d + "/b.h5"));
  {
    OutputSet outs({{"--output", d + "/a.h5"}, {"--solid-output", d + "/b.h5"}});
    write_mesh(outs.open(d + "/a.h5").h5(), unit_square());
    write_mesh(outs.open(d + "/b.h5").h5(), unit_square());
    Provenance p;
    p.tool = "test_output_file";
    outs.commit(p);
  }
  EXPECT_TRUE(h5::is_hdf5(d + "/a.h5"));
  EXPECT_TRUE(exists(d + "/b.xdmf"));
  EXPECT_EQ(std::system(("test -z \"$(ls '" + d + "' | grep tmp)\"").c_str()), 0) << "temporaries left";
}

// SIGKILL leaves a temporary: a later run of the same output removes it when its PID is dead and
// its host is this one, and leaves a live process's and another host's alone.
TEST(OutputFile, RemovesStaleTemporariesOfDeadProcessesOnThisHost) {
  const std::string d = fresh_dir("stale");
  const std::string out = d + "/r.h5";
  pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = out + ".tmp." + host() + "." + std::to_string(dead);
  const std::string stale_x = d + "/r.xdmf.tmp." + host() + "." + std::to_string(dead);
  const std::string live = out + ".tmp." + host() + "." + std::to_string(getppid());
  const std::string other_host = out + ".tmp.otherhost." + std::to_string(dead);
  for (const auto& p : {stale, stale_x, live, other_host}) touch(p);
  {
    OutputFile f(out);
    write_mesh(f.h5(), unit_square());
    Provenance p;
    p.tool = "test_output_file";
    f.commit(p);
  }
  EXPECT_FALSE(exists(stale));
  EXPECT_FALSE(exists(stale_x));
  EXPECT_TRUE(exists(live));
  EXPECT_TRUE(exists(other_host));
}

// SIGINT / SIGTERM / SIGHUP while the temporary is open: the process dies by the signal, and no
// temporary remains.
TEST(OutputFile, RemovesItsTemporaryWhenEndedBySignal) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const std::string d = fresh_dir("signal" + std::to_string(sig));
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    pid_t child = fork();
    if (child == 0) {
      OutputFile f(d + "/s.h5");
      write_mesh(f.h5(), unit_square());
      (void)!write(ready[1], "r", 1);
      for (;;) pause();
    }
    char c;
    ASSERT_EQ(read(ready[0], &c, 1), 1);
    EXPECT_EQ(std::system(("ls '" + d + "' | grep -q tmp").c_str()), 0) << "the temporary exists while writing";
    kill(child, sig);
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig;
    EXPECT_NE(std::system(("ls '" + d + "' | grep -q .").c_str()), 0) << "left behind after signal " << sig;
    close(ready[0]);
    close(ready[1]);
  }
}

TEST(TempFiles, FinalOutputNameStripsAnyHostAndPid) {
  EXPECT_EQ(final_output_name("out/a.h5.tmp.node7.12345"), "out/a.h5");
  EXPECT_EQ(final_output_name("a.h5" + temp_suffix_for_this_process()), "a.h5");
  EXPECT_EQ(final_output_name("a.h5"), "a.h5");
  EXPECT_EQ(final_output_name("a.tmp.h5"), "a.tmp.h5");          // no pid
  EXPECT_EQ(final_output_name("a.h5.tmp.123"), "a.h5.tmp.123");  // no host
  EXPECT_EQ(final_output_name("a.h5.tmp.host.12x"), "a.h5.tmp.host.12x");
}
