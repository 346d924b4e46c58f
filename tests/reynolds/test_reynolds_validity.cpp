// The validity figures of the local cubic law (reynolds/reynolds_validity): for a sinusoidal aperture
// a0 (1 + e sin(2 pi y / lambda)) the rms slope a0 e (2 pi / lambda) / sqrt(2) and the field's
// correlation length 2 pi sigma_a / rms|grad a| = lambda, to second order; for parallel plates the
// Reynolds number rho q / mu of the cubic law's q = a^3 dp / (12 mu L) and no length scale.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reynolds/reynolds_solver.hpp"
#include "reynolds/reynolds_validity.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

constexpr double kPi = 3.14159265358979323846;

ReynoldsValidity validity_of(const FractureSurface& s, double dp, double lambda_given) {
  ReynoldsParameters prm;
  prm.viscosity = 1e-3;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"left", dp}, {"right", 0.0}};
  bc.no_flow = {"bottom", "top"};
  const ReynoldsSolution sol = solve_reynolds(s, prm, bc, "test");
  return reynolds_validity(s, sol, 1000.0, prm.viscosity, lambda_given);
}

}  // namespace

TEST(ReynoldsValidity, SinusoidalApertureSlopeAndCorrelationLength) {
  const double a0 = 1e-3, e = 0.5, lambda = 0.02, lx = 0.03;
  const double slope = a0 * e * 2 * kPi / lambda / std::sqrt(2.0);
  double prev_s = 0, prev_l = 0;
  for (int n : {16, 32, 64, 128}) {
    const FractureSurface s = test::box_surface(n, n, lx, lambda, [&](double, double y) {
      return a0 * (1 + e * std::sin(2 * kPi * y / lambda));
    });
    const ReynoldsValidity v = validity_of(s, 1.0, 0.0);
    const double err_s = std::abs(v.slope / slope - 1), err_l = std::abs(v.correlation_length / lambda - 1);
    std::printf("%d cells per wavelength: slope error %.3g, correlation length error %.3g\n", n, err_s, err_l);
    if (prev_s > 0) {
      EXPECT_NEAR(std::log2(prev_s / err_s), 2.0, 0.15) << "slope, n = " << n;
      EXPECT_NEAR(std::log2(prev_l / err_l), 2.0, 0.15) << "correlation length, n = " << n;
    }
    prev_s = err_s, prev_l = err_l;
  }
  EXPECT_LT(prev_s, 1e-3);
  EXPECT_LT(prev_l, 1e-3);
}

TEST(ReynoldsValidity, ParallelPlatesReynoldsNumberAndNoLengthScale) {
  const double a = 2e-4, dp = 50.0, lx = 0.05, mu = 1e-3;
  const FractureSurface s = test::box_surface(20, 8, lx, 0.02, [&](double, double) { return a; });
  const ReynoldsValidity v = validity_of(s, dp, 0.01);  // a given lambda does not apply to a constant aperture
  EXPECT_NEAR(v.reynolds / (1000.0 * a * a * a * dp / (12 * mu * lx) / mu), 1.0, 1e-10);
  EXPECT_TRUE(std::isinf(v.correlation_length));
  EXPECT_EQ(v.reduced_reynolds, 0.0);
  EXPECT_EQ(v.slope, 0.0);
}
