// surf2solid's scene options (docs/geometry.md), mapped to the plain SceneRequest of solidgeo/scene.hpp.
#pragma once

#include "app/options.hpp"
#include "solidgeo/scene.hpp"

namespace fracfsi::solid {

// Declares surf2solid's scene options (with their defaults as documented) on `o`.
void declare_scene_options(Options& o);
// Reads them, applying the scene's defaults; UsageError naming the option.
SceneRequest scene_request_from_options(const Options& o);

}  // namespace fracfsi::solid
