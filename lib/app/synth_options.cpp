#include "app/synth_options.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "base/error.hpp"

namespace fracfsi::rough {

SynthParams synth_params_from_options(const Options& o) {
  SynthParams p;
  const auto size = o.get_numbers("size", 2);
  const auto grid = o.get_numbers("grid", 2);
  p.lx = size[0], p.ly = size[1];
  for (double n : grid)
    if (n != std::floor(n) || n < 4 || n > 1e5) throw UsageError("option '--grid': integers between 4 and 100000 expected");
  p.nx = int(grid[0]), p.ny = int(grid[1]);
  p.fractal_dimension = o.get_double("fractal-dimension");
  p.anisotropy = o.get_double("anisotropy");
  p.roughness_std = o.get_double("roughness-std");
  p.transition_length = o.get_double("transition-length");
  p.mismatch_length = o.get_double("mismatch-length");
  p.mean_aperture = o.get_double("mean-aperture");
  const long seed = o.get_int("seed");
  if (seed < 0) throw UsageError("option '--seed': a non-negative integer expected");
  p.seed = std::uint64_t(seed);
  if (o.has("lower-seed")) {
    const long ls = o.get_int("lower-seed");
    if (ls <= 0) throw UsageError("option '--lower-seed': a positive integer expected");
    p.lower_seed = std::uint64_t(ls);
  }
  try {
    check_params(p);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    const auto colon = m.find(':');
    throw UsageError("option '--" + m.substr(0, colon) + "'" + m.substr(colon));
  }
  return p;
}

}  // namespace fracfsi::rough
