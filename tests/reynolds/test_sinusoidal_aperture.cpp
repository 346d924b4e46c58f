// A 1D sinusoidal aperture a = a0 (1 + e sin(2 pi s / lambda)), e = 0.5, over one wavelength
// (docs/reynolds.md, "Verification"). Flow across the variation (s = x, along the pressure drop):
// the effective transmissivity Q L / (dp W) is <a^3>_harmonic / (12 mu), with
// <(1 + e sin)^-3> = (2 + e^2) / (2 (1 - e^2)^(5/2)); along it (s = y): the arithmetic mean,
// <(1 + e sin)^3> = 1 + 3 e^2 / 2. The P1 error is O(h^2): the observed order over four
// refinements must be 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "reynolds/hydraulic_aperture.hpp"
#include "reynolds/reynolds_solver.hpp"
#include "reynolds_test_util.hpp"

using namespace fracfsi;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double a0 = 1e-4, e = 0.5, lambda = 0.02, mu = 1e-3;

// Relative error of the effective transmissivity on n x n/4 cells of [0, lambda] x [0, lambda/4]
// (across) or n/4 x n cells of [0, lambda/4] x [0, lambda] (along), flow in x.
double transmissivity_error(int n, bool across) {
  const double lx = across ? lambda : lambda / 4, ly = across ? lambda / 4 : lambda;
  const int nx = across ? n : n / 4, ny = across ? n / 4 : n;
  const FractureSurface s = test::box_surface(nx, ny, lx, ly, [&](double x, double y) {
    return a0 * (1 + e * std::sin(2 * kPi * (across ? x : y) / lambda));
  });
  ReynoldsParameters prm;
  prm.viscosity = mu;
  ReynoldsBoundaryConditions bc;
  bc.pressure = {{"left", 1000.0}, {"right", 0.0}};
  bc.no_flow = {"bottom", "top"};
  const ReynoldsSolution sol = solve_reynolds(s, prm, bc, "sinusoid");
  EXPECT_LT(sol.imbalance, 1e-11);
  EXPECT_EQ(sol.flow_rate.at("top"), 0.0);
  const HydraulicAperture h = hydraulic_aperture(s, prm, bc, sol);
  const double mean = across ? 1 / ((2 + e * e) / (2 * std::pow(1 - e * e, 2.5))) : 1 + 1.5 * e * e;
  const double exact = a0 * a0 * a0 * mean / (12 * mu);
  return std::abs(h.transmissivity - exact) / exact;
}

void expect_second_order(bool across) {
  std::vector<double> err;
  for (int n : {16, 32, 64, 128}) err.push_back(transmissivity_error(n, across));
  for (size_t k = 1; k < err.size(); ++k) {
    const double rate = std::log2(err[k - 1] / err[k]);
    std::printf("%s  h/%d -> h/%d: error %.3e -> %.3e, order %.3f\n", across ? "across" : "along ",
                16 << (k - 1), 16 << k, err[k - 1], err[k], rate);
    EXPECT_NEAR(rate, 2.0, 0.1) << "refinement " << k;
  }
  EXPECT_LT(err.back(), 1e-3);
}

}  // namespace

TEST(ReynoldsSinusoidalAperture, AcrossTheVariationHarmonicMean) { expect_second_order(true); }

TEST(ReynoldsSinusoidalAperture, AlongTheVariationArithmeticMean) { expect_second_order(false); }
