// synth-fracture's options (docs/geometry.md), mapped to the plain SynthParams of rough/spectral.hpp.
#pragma once

#include "app/options.hpp"
#include "rough/spectral.hpp"

namespace fracfsi::rough {

// --size, --grid, --fractal-dimension, ... of synth-fracture; UsageError naming the option.
SynthParams synth_params_from_options(const Options& o);

}  // namespace fracfsi::rough
