// Unit tests of lib/rough: the matching function, heightfield sampling and gridding, the
// synthesis' invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "base/error.hpp"
#include "rough/heightfield.hpp"
#include "rough/spectral.hpp"

using namespace fracfsi;

TEST(MatchingFraction, RaisedCosineBetweenTheBands) {
  const double lm = 0.01, lt = 0.004;
  EXPECT_EQ(rough::matching_fraction(0.007, lm, lt), 0.0);
  EXPECT_EQ(rough::matching_fraction(0.008, lm, lt), 0.0);
  EXPECT_NEAR(rough::matching_fraction(0.010, lm, lt), 0.5, 1e-15);
  EXPECT_EQ(rough::matching_fraction(0.012, lm, lt), 1.0);
  EXPECT_EQ(rough::matching_fraction(0.5, lm, lt), 1.0);
  double prev = 0;
  for (double l = 0.0079; l < 0.0121; l += 1e-5) {  // monotone and continuous
    const double g = rough::matching_fraction(l, lm, lt);
    EXPECT_GE(g, prev - 1e-15);
    EXPECT_LT(g - prev, 0.02);
    prev = g;
  }
  EXPECT_EQ(rough::matching_fraction(0.0099, lm, 0), 0.0);  // LT = 0: Brown's sharp switch
  EXPECT_EQ(rough::matching_fraction(0.0101, lm, 0), 1.0);
}

TEST(Synthesis, StdMeanAndSeeds) {
  rough::SynthParams p;
  p.lx = 0.03, p.ly = 0.02, p.nx = 61, p.ny = 40;
  p.roughness_std = 2e-4, p.mean_aperture = 3e-4, p.seed = 3;
  const auto g = rough::synthesize_pair(p);
  const auto st = rough::pair_stats(g);
  EXPECT_NEAR(st.std_upper, 2e-4, 1e-15);
  EXPECT_NEAR(st.std_lower, 2e-4, 1e-15);
  EXPECT_NEAR(st.mean_aperture_unclipped, 3e-4, 1e-15);
  const auto g2 = rough::synthesize_pair(p);
  EXPECT_EQ(g.upper, g2.upper);
  EXPECT_EQ(g.lower, g2.lower);
  p.lower_seed = 77;
  const auto g3 = rough::synthesize_pair(p);
  EXPECT_EQ(g.upper, g3.upper);
  EXPECT_NE(g.lower, g3.lower);
  EXPECT_NE(rough::derived_lower_seed(5), 5u);
  p.lower_seed = p.seed;  // equal seeds must not give a fully matched pair
  const auto g4 = rough::synthesize_pair(p);
  double dmax = 0;
  for (std::size_t k = 0; k < g4.upper.size(); ++k) dmax = std::max(dmax, std::fabs(g4.upper[k] - g4.lower[k] - p.mean_aperture));
  EXPECT_GT(dmax, 1e-5);
  p.fractal_dimension = 3.2;
  EXPECT_THROW(rough::check_params(p), std::invalid_argument);
}

TEST(Synthesis, FullyMatchedPairIsAShift) {
  rough::SynthParams p;
  p.nx = p.ny = 32;
  p.mismatch_length = 0, p.transition_length = 0;  // matched at every wavelength
  const auto g = rough::synthesize_pair(p);
  for (std::size_t k = 0; k < g.upper.size(); ++k) EXPECT_NEAR(g.upper[k] - g.lower[k], p.mean_aperture, 1e-15);
}

TEST(Heightfield, PiecewiseLinearAndExactAtNodes) {
  rough::Heightfield h;
  h.nx = 3, h.ny = 2, h.x0 = 1, h.y0 = 2, h.dx = 0.5, h.dy = 0.25, h.source = "test";
  h.z = {0, 1, 4, 2, 3, 5};
  EXPECT_EQ(h.sample(1.5, 2.0), 1.0);
  EXPECT_EQ(h.sample(2.0, 2.25), 5.0);
  // triangle (00,10,11) below the diagonal: z = z00 + s (z10-z00) + t (z11-z10)
  EXPECT_NEAR(h.sample(1.25, 2.0625), 0 + 0.5 * 1 + 0.25 * 2, 1e-14);
  // triangle (00,11,01) above it
  EXPECT_NEAR(h.sample(1.125, 2.1875), 0 + 0.75 * 2 + 0.25 * 1, 1e-14);
  EXPECT_THROW(h.sample(0.9, 2.0), InputError);
  EXPECT_TRUE(h.covers(1, 2, 2, 2.25));
  EXPECT_FALSE(h.covers(1, 2, 2.1, 2.25));
}

TEST(Heightfield, GridFromShuffledAndScatteredPoints) {
  std::vector<std::array<double, 3>> pts;
  auto f = [](double x, double y) { return 0.3 * x - 0.2 * y + 0.1; };  // a plane: exact under any interpolation
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 9; ++i) pts.push_back({0.1 * i, 0.05 * j, f(0.1 * i, 0.05 * j)});
  std::mt19937 rng(1);
  std::shuffle(pts.begin(), pts.end(), rng);
  const auto g = rough::heightfield_from_points(pts, "grid");
  EXPECT_EQ(g.nx, 9);
  EXPECT_EQ(g.ny, 7);
  EXPECT_TRUE(g.note.empty());
  EXPECT_NEAR(g.sample(0.3, 0.1), f(0.3, 0.1), 1e-14);
  std::vector<std::array<double, 3>> sc;
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 400; ++k) {
    const double x = u(rng), y = u(rng);
    sc.push_back({x, y, f(x, y)});
  }
  for (double x : {0.0, 1.0})
    for (double y : {0.0, 1.0}) sc.push_back({x, y, f(x, y)});  // corners: the hull is the square
  const auto s = rough::heightfield_from_points(sc, "scattered");
  EXPECT_FALSE(s.note.empty());
  for (double x : {0.05, 0.5, 0.93}) EXPECT_NEAR(s.sample(x, 0.37), f(x, 0.37), 1e-12);
}

TEST(Heightfield, TrianglesMustBeAGraph) {
  std::vector<std::array<double, 3>> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  EXPECT_NO_THROW(rough::heightfield_from_triangles(p, {{0, 1, 2}}, "one"));
  EXPECT_THROW(rough::heightfield_from_triangles(p, {{0, 1, 2}, {3, 4, 5}}, "stacked"), InputError);
}
