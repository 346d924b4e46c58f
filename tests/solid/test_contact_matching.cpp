// Semismooth Newton for frictionless contact on conforming interfaces (T_C = permutation,
// solid::matching_mortar): patch test, gap closure, extremes, and the failure messages.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "contact_test_util.hpp"
#include "solid/contact_problem.hpp"

using namespace fracfsi;
using namespace fracfsi::solid;

namespace {

struct Case {
  int dim = 2;
  int n_lower = 4, n_upper = 4;
  double gap = 0;
  double delta = 1e-4;         // downward displacement of the top
  double E_lower = 1e10, E_upper = 1e10, nu = 0.33;
  bool roller_top = true;      // x (and z) free on the top
};

struct Outcome {
  PairResult pair;
  int iterations;
  double pressure_min, pressure_max, max_penetration_active;
  double h;
};

Outcome run(const Case& s, const Eigen::MatrixXd* initial = nullptr, Eigen::MatrixXd* displacement = nullptr) {
  const Mesh m = test::two_blocks(s.dim, s.n_lower, s.n_upper, s.gap);
  MaterialMap mat(m, Material{s.E_lower, s.nu});
  mat.set_young(m, "upper", s.E_upper, "test");
  const int d = s.dim;
  auto spec = [d](const std::string& name, const std::string& two, const std::string& three) {
    return parse_displacement("displace", name + "=" + (d == 2 ? two : three), d);
  };
  LoadCase loads;
  loads.displace.push_back(spec("bottom", "free,0", "free,0,free"));
  loads.displace.push_back(spec("left", "0,free", "0,free,free"));
  if (d == 3) loads.displace.push_back(spec("front", "free,free,0", "free,free,0"));
  char dy_text[32];
  std::snprintf(dy_text, sizeof dy_text, "%.17g", -s.delta);
  const std::string dy = dy_text;
  loads.displace.push_back(s.roller_top ? spec("top", "free," + dy, "free," + dy + ",free")
                                        : spec("top", "0," + dy, "0," + dy + ",0"));
  const std::vector<ContactPair> pairs{{"lower_top", "upper_bottom"}};
  ContactProblem pb(m);
  pb.setup(mat, loads, pairs, {matching_mortar(m, "lower_top", "upper_bottom")});
  pb.assemble();
  if (initial) pb.set_initial_displacement(*initial);
  pb.solve(NewtonOptions{});
  if (displacement) *displacement = pb.displacement();
  Outcome o;
  o.pair = pb.pair_results()[0];
  o.iterations = pb.solution().iterations;
  o.h = 1.0 / std::max(s.n_lower, s.n_upper);
  o.pressure_min = 1e300, o.pressure_max = -1e300, o.max_penetration_active = 0;
  const Eigen::VectorXd p = pb.contact_pressure();
  for (std::size_t k = 0; k < pb.contact().nodes.size(); ++k) {
    if (!pb.solution().active[k]) continue;
    const double pk = p[pb.contact().nodes[k].node];
    o.pressure_min = std::min(o.pressure_min, pk), o.pressure_max = std::max(o.pressure_max, pk);
    o.max_penetration_active =
        std::max(o.max_penetration_active, std::abs(pb.solution().jump[k] - pb.contact().nodes[k].gap));
  }
  return o;
}

double closed_form(const Case& s) {  // plane strain / 3D uniaxial, layers in series, H = 0.5 + 0.5
  const double c = s.dim == 2 ? 1 - s.nu * s.nu : 1.0;
  return std::max(0.0, s.delta - s.gap) / (0.5 * c / s.E_lower + 0.5 * c / s.E_upper);
}

}  // namespace

TEST(ContactMatching, PatchTestUniformPressure) {
  for (int dim : {2, 3}) {
    Case s;
    s.dim = dim;
    s.n_lower = s.n_upper = dim == 2 ? 6 : 3;
    const Outcome o = run(s);
    const double p = closed_form(s);
    EXPECT_EQ(o.pair.active, o.pair.nodes);
    EXPECT_LT((o.pressure_max - p) / p, 1e-8);
    EXPECT_LT((p - o.pressure_min) / p, 1e-8);
    EXPECT_LT(o.max_penetration_active, 1e-10 * o.h);
    EXPECT_NEAR(o.pair.force[1], p, 1e-8 * p);  // on the upper (non-mortar) body, face area 1
    EXPECT_LE(o.iterations, 3);
    std::printf("matching patch %dD: pressure %.12g .. %.12g, closed form %.12g, %d iterations\n", dim,
                o.pressure_min, o.pressure_max, p, o.iterations);
  }
}

TEST(ContactMatching, GapClosesThenForceGrowsLinearly) {
  Case s;
  s.gap = 1e-4;
  std::printf("gap 1e-4: delta -> force\n");
  for (double f : {0.0, 0.5, 0.99, 1.0, 1.5, 2.0, 3.0}) {
    s.delta = f * s.gap;
    const Outcome o = run(s);
    const double p = closed_form(s);
    std::printf("  %.3g -> %.6g (closed form %.6g), %d iterations\n", s.delta, o.pair.force[1], p, o.iterations);
    if (f < 1) {
      EXPECT_EQ(o.pair.active, 0);
      EXPECT_EQ(o.pair.force.norm(), 0.0);
    } else {
      EXPECT_NEAR(o.pair.force[1], p, 1e-8 * std::max(p, 1.0));
    }
    EXPECT_LT(o.max_penetration_active, 1e-10 * o.h) << "delta " << s.delta;
  }
}

TEST(ContactMatching, WarmStartFromThePreviousLoadStep) {
  // load steps delta = 1.5, 2, 3 gap on an open gap: each warm-started from the previous displacement
  // (set_initial_displacement) gives the cold-start solution in fewer or as many steps
  Case s;
  s.gap = 1e-4;
  Eigen::MatrixXd prev;
  s.delta = 1.5 * s.gap;
  run(s, nullptr, &prev);
  for (double f : {2.0, 3.0}) {
    s.delta = f * s.gap;
    Eigen::MatrixXd u_cold, u_warm;
    const Outcome cold = run(s, nullptr, &u_cold);
    const Outcome warm = run(s, &prev, &u_warm);
    std::printf("load step delta = %g gap: %d Newton iterations cold, %d warm\n", f, cold.iterations, warm.iterations);
    EXPECT_LE(warm.iterations, cold.iterations);
    EXPECT_LE(warm.iterations, 2);
    EXPECT_EQ(warm.pair.active, warm.pair.nodes);
    EXPECT_LT((u_warm - u_cold).cwiseAbs().maxCoeff(), 1e-12 * u_cold.cwiseAbs().maxCoeff());
    EXPECT_NEAR(warm.pair.force[1], closed_form(s), 1e-8 * closed_form(s));
    EXPECT_LT(warm.max_penetration_active, 1e-10 * warm.h);
    prev = u_warm;
  }
  // a wrong shape is a programming error
  const Mesh m = test::two_blocks(2, 4, 4);
  ContactProblem pb(m);
  EXPECT_THROW(pb.set_initial_displacement(Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
}

TEST(ContactMatching, Extremes) {
  Case s;
  s.nu = 0.49;
  Outcome o = run(s);
  EXPECT_NEAR(o.pressure_max, closed_form(s), 1e-8 * closed_form(s)) << "nu = 0.49";
  EXPECT_NEAR(o.pressure_min, closed_form(s), 1e-8 * closed_form(s)) << "nu = 0.49";
  EXPECT_LT(o.max_penetration_active, 1e-10 * o.h) << "nu = 0.49";
  s = Case{};
  s.E_upper = 1e16;  // stiffness ratio 1e6
  o = run(s);
  EXPECT_NEAR(o.pressure_max, closed_form(s), 1e-8 * closed_form(s)) << "ratio 1e6";
  EXPECT_NEAR(o.pressure_min, closed_form(s), 1e-8 * closed_form(s)) << "ratio 1e6";
  EXPECT_LT(o.max_penetration_active, 1e-10 * o.h) << "ratio 1e6";
  for (double g : {1e-9, 1e-5, 1e-1}) {
    s = Case{};
    s.gap = g;
    s.delta = 2 * g;
    o = run(s);
    EXPECT_NEAR(o.pair.force[1], closed_form(s), 1e-7 * closed_form(s)) << "gap " << g;
    EXPECT_LT(o.max_penetration_active, 1e-10 * o.h) << "gap " << g;
  }
  s = Case{};
  s.gap = 1e-6;
  s.delta = 1e-2;  // 1e4 x the gap, beyond any linearisation
  o = run(s);
  EXPECT_NEAR(o.pair.force[1], closed_form(s), 1e-8 * closed_form(s)) << "far beyond closure";
  EXPECT_LT(o.max_penetration_active, 1e-10 * o.h) << "far beyond closure";
}

TEST(ContactMatching, FloatingBodyIsNamed) {
  // open gap, nothing on the upper body: no Dirichlet condition and no active contact
  const Mesh m = test::two_blocks(2, 4, 4, 1e-3);
  MaterialMap mat(m, Material{});
  LoadCase loads;
  loads.displace = {parse_displacement("d", "bottom=0,0", 2)};
  loads.traction = {parse_traction("t", "upper_top=0,-1e6", 2)};
  ContactProblem pb(m);
  pb.setup(mat, loads, {{"lower_top", "upper_bottom"}}, {matching_mortar(m, "lower_top", "upper_bottom")});
  pb.assemble();
  try {
    pb.solve(NewtonOptions{});
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    std::printf("floating body: %s\n", msg.c_str());
    EXPECT_NE(msg.find("body 2 (region 'upper') is not held against rigid motion"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no Dirichlet boundary and no active contact"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("body 1"), std::string::npos) << msg;
  }
}

TEST(ContactMatching, SlidingBodyIsNamed) {
  // The upper body is pressed down by a roller top but frictionless contact cannot hold it in x
  // once the left roller is gone from it: here the left roller holds both, so remove it for upper only.
  const Mesh m = test::two_blocks(2, 4, 4, 0.0);
  MaterialMap mat(m, Material{});
  LoadCase loads;
  loads.displace = {parse_displacement("d", "bottom=0,0", 2), parse_displacement("d", "top=free,-1e-4", 2)};
  ContactProblem pb(m);
  pb.setup(mat, loads, {{"lower_top", "upper_bottom"}}, {matching_mortar(m, "lower_top", "upper_bottom")});
  pb.assemble();
  try {
    pb.solve(NewtonOptions{});
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    std::printf("sliding body: %s\n", msg.c_str());
    EXPECT_NE(msg.find("body 2 (region 'upper') is not held against rigid motion (translation x"), std::string::npos)
        << msg;
  }
}

TEST(ContactMatching, CyclingActiveSetIsReported) {
  // An SPD 3x3 obstacle problem u <= 0 on which the plain primal-dual active set method cycles
  // from the all-active start (found by search; cf. Ben Gharbia & Gilbert, Math. Prog. 2012).
  Eigen::Matrix3d A;
  A << 3.1, 3.4, -3.2, 3.4, 5.7, -6.1, -3.2, -6.1, 6.8;
  SparseMatrix K = A.sparseView();
  const Vector f = Eigen::Vector3d(0.05, 1.55, -1.76);
  ContactSystem cs;
  for (int k = 0; k < 3; ++k) {
    ContactNode c;
    c.node = k;
    c.normal = Eigen::Vector3d::UnitX();
    c.weight = 1;
    c.component = 0;
    cs.nodes.push_back(c);
  }
  cs.pairs.push_back({"a", "b"});
  try {
    solve_contact(K, f, DirichletBC{}, cs, 1, NewtonOptions{});
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    std::printf("cycling: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("active set cycles"), std::string::npos);
  }
}
