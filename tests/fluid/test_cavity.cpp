// Lid-driven cavity at Re = 100 on 64 x 64 Q1 cells against Ghia, Ghia & Shin (1982), Tables I/II
// (data/reference/ghia1982_re100_*.csv): max deviation of the centreline velocities <= 0.01.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "fluid_test_util.hpp"

using namespace fracfsi;

namespace {

std::vector<std::pair<double, double>> read_csv(const std::string& name) {
  std::ifstream in(std::string(FRACFSI_SOURCE_DIR) + "/data/reference/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || !(std::isdigit(line[0]) || line[0] == '-')) continue;
    std::istringstream s(line);
    double a, b;
    char comma;
    s >> a >> comma >> b;
    rows.push_back({a, b});
  }
  return rows;
}

}  // namespace

TEST(Cavity, GhiaRe100On64x64) {
  const int n = 64;
  const Mesh m = test::box2(1, 1, n, n);
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 0.01;  // Re = U L / nu = 100
  FluidBoundaryConditions bc;
  bc.no_slip = {"left", "right", "bottom"};
  bc.velocity["top"] = Eigen::Vector3d(1, 0, 0);
  FluidSolver s(m, prm, bc);
  s.setup();
  const NonlinearReport rep = s.solve_steady();
  ASSERT_TRUE(rep.converged);
  std::cout << "cavity Re 100, 64x64: " << rep.iterations << " Newton iterations, residuals";
  for (double r : rep.residuals) std::cout << " " << std::scientific << std::setprecision(1) << r;
  std::cout << std::fixed << "\n";
  const Eigen::MatrixXd v = s.velocity();
  double dev_u = 0, dev_v = 0;
  for (const auto& [y, u] : read_csv("ghia1982_re100_u_vertical_centreline.csv"))
    dev_u = std::max(dev_u, std::abs(test::sample_line(m, v.col(0), 0, 0.5, y) - u));
  for (const auto& [x, vv] : read_csv("ghia1982_re100_v_horizontal_centreline.csv"))
    dev_v = std::max(dev_v, std::abs(test::sample_line(m, v.col(1), 1, 0.5, x) - vv));
  std::cout << "  max |u - u_Ghia| on x = 0.5: " << std::setprecision(4) << dev_u
            << ", max |v - v_Ghia| on y = 0.5: " << dev_v << "\n";
  EXPECT_LE(dev_u, 0.01);
  EXPECT_LE(dev_v, 0.01);
}
